/* rfsmooth: smooth forests: local linear or quadratic regression on the
 * forest's weights (of the trees or of the trees convolved with a
 * Gaussian kernel), and linear leaves; all chosen on OOB error. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>

#include "err.h"
#include "num.h"
#include "opt.h"
#include "rf.h"
#include "rfint.h"

/* Basis functions at most: 1, p slopes, p (p + 1) / 2 quadratic terms. */
#define MAXB (1 + RF_SMOOTH_MAXP + RF_SMOOTH_MAXP * (RF_SMOOTH_MAXP + 1) / 2)
/* A pivot below this fraction of its diagonal drops the term. */
#define PIVOT_EPS 1e-10
/* Rows per task of the OOB choice (threads take tasks in turn). */
#define CHUNK 64

/* The penalties tried on OOB error (relative to each term's weighted
 * second moment, so scale-free), the last one infinite. */
static const double grid[] = {
	0, 1e-4, 1e-3, 3e-3, 0.01, 0.03, 0.1, 0.3, 1, 3, HUGE_VAL
};
#define NGRID (sizeof(grid) / sizeof(grid[0]))
/* A local quadratic fit's quadratic terms get this many times the slopes'
 * penalty.  Measured in 5 x 5-fold CV on the four shipped maps (make
 * bench BENCH=smooth): with the same penalty on every term the held-out
 * error of --smooth is 2 to 6 % larger on each map; with a second
 * penalty chosen on OOB too it is 1 to 2 % smaller on two maps and 3 to
 * 7 % larger on the other two (121 candidates overfit the OOB rows). */
#define QUAD_FACTOR 100
/* The kernel's sd per input over the input's range, tried in turn for
 * each input on OOB error (0, no kernel, first). */
static const double bwgrid[] = { 0, 0.01, 0.02, 0.04, 0.08 };
#define NBW (sizeof(bwgrid) / sizeof(bwgrid[0]))
/* A kernel-smoothed tree leaves out the leaf boxes of less mass. */
#define KERNEL_EPS 1e-9
/* The normal tail beyond this many sds: 5.3e-10, below KERNEL_EPS. */
#define FAR_SD 6.1
/* Outside the data a local fit may run away (a quadratic one at
 * penalty 0 below a map's lowest load): a prediction past the training
 * targets' range widened by BAND of it either side falls back to the
 * local linear fit on the same moments, and that to the band's edge
 * (local_fit).  The OOB choice sees the fits as they are: measured in
 * make bench BENCH=smooth, with the band in the choice too (or 0.5) the
 * held-out error on the generic 12 t map rose (0.674 to 0.677 %, and
 * --split best's 0.693 to 0.702 %); as it is, no held-out number of the
 * four maps moves. */
#define BAND 0.25
/* OOB errors this close (relative) are a tie, which the earlier
 * candidate wins: they differ by rounding (on a step, leaf-linear fits
 * of pure leaves and the infinite penalties both give the plain forest). */
#define TIE 1e-12
/* A kernel wins by this many standard errors (clear_gain).  Measured in
 * 5 x 5-fold CV on the four shipped maps (make bench BENCH=smooth): with
 * one, kernels won on TNO's 82 rows by chance and its held-out p95 rose
 * from 2.85 to 3.19 %; with two no map is worse than without kernels. */
#define SE_RULE 2.0

/* Weighted moments of the basis around a point z0: the upper triangle of
 * M = sum w phi phi' and v = sum w phi y, and per term the least
 * diagonal or pivot that is not rounding (rf_mom_centre). */
struct mom {
	size_t nb;
	double M[MAXB * MAXB], v[MAXB], floor[MAXB];
};

static size_t nbasis(int kind, size_t p);
static void prepare(struct rf_model *m, int deg);
static void sums_add(double *s, const double *leaf, size_t n, double w);
static void centre(const struct rf_model *m, const double *s,
    const double *z0, int deg, struct mom *a);
static double ridge0(const struct mom *a, size_t nb, size_t p,
    double l1, double l2);
static double local_fit(const struct rf_model *m, const struct mom *a,
    size_t nb, double l1, double l2);
static void normalise(const struct rf_model *m, const double *x,
    double *z);
static double clamp_leaf(const struct rf_model *m, double v,
    const struct rf_leafrow *e, size_t k);

static const char *const smooth_name[RF_SMOOTH_LEAF + 1] = { "none",
    "local-linear", "local-quadratic", "leaf-linear" };

const char *
rf_smooth_name(int kind)
{
	return kind >= 0 && kind <= RF_SMOOTH_LEAF ? smooth_name[kind] : "?";
}

int
rf_smooth_kind(const char *s)
{
	return opt_name_index(s, smooth_name, RF_SMOOTH_LEAF + 1);
}

static size_t
nbasis(int kind, size_t p)
{
	return kind == RF_SMOOTH_QUADRATIC ? 1 + p + p * (p + 1) / 2 : 1 + p;
}

static void
normalise(const struct rf_model *m, const double *x, double *z)
{
	size_t f;

	for (f = 0; f < m->p; f++) {
		double r = m->xmax[f] - m->xmin[f];

		z[f] = r > 0 ? (x[f] - m->xmin[f]) / r : 0;
	}
}

/* zs, and the moments of degree deg (rf_mom_prepare); the size of a
 * table is to be found again (it holds other values). */
static void
prepare(struct rf_model *m, int deg)
{
	size_t i, f, p = m->p;
	double *x;

	if (m->table != NULL)
		die("a compiled forest cannot be smoothed");
	m->table_bytes = m->table_cells = 0;
	x = ereallocarray(NULL, p + 1, sizeof(*x));
	rf_mom_free(m->mom, m->ntrees);
	m->mom = NULL;
	free(m->zs);
	m->zs = ereallocarray(NULL, m->nrows, p * sizeof(*m->zs));
	for (i = 0; i < m->nrows; i++) {
		for (f = 0; f < p; f++)
			x[f] = m->vals[f][m->rank[i * p + f]];
		normalise(m, x, m->zs + i * p);
	}
	free(x);
	rf_mom_prepare(m, deg);
}

/* The degree of the moments kind's fit needs. */
static int
kind_deg(int kind)
{
	return kind == RF_SMOOTH_QUADRATIC ? 4 : 2;
}

void
rf_smooth_prepare(struct rf_model *m)
{
	prepare(m, kind_deg(m->prm.smooth));
}

/*
 * Add a leaf's sums (rf_mom_sums: its rows weighted by their count over
 * the leaf's) times w to s: w 1 adds one tree's share of the forest
 * weights alpha_i(x) of Friedberg et al. 2020, less the leaf's share of
 * a kernel-smoothed tree.  A compiled table adds in the same way.
 */
static void
sums_add(double *s, const double *leaf, size_t n, double w)
{
	size_t k;

	for (k = 0; k < n; k++)
		s[k] += w * leaf[k];
}

/* The moments a of the sums s centred at z0, for a fit of degree
 * deg / 2. */
static void
centre(const struct rf_model *m, const double *s, const double *z0,
    int deg, struct mom *a)
{
	a->nb = rf_mom_count(m->p, (size_t)deg / 2);
	rf_mom_centre(m->mom, s, z0, (size_t)deg, a->M, MAXB, a->v,
	    a->floor);
}

double
rf_smooth_sums(const struct rf_model *m, const double *s, const double *x)
{
	struct mom a;
	double z0[RF_SMOOTH_MAXP];

	normalise(m, x, z0);
	centre(m, s, z0, kind_deg(m->prm.smooth), &a);
	return local_fit(m, &a, a.nb, m->prm.penalty, m->prm.penalty2);
}

/*
 * The intercept of the ridge regression on the first nb terms of a:
 * argmin sum w (y - phi' b)^2 + sum_{j >= 1} lambda_j M_jj b_j^2, where
 * lambda_j is l1 for the p slopes and l2 for the quadratic terms (the
 * intercept unpenalised, as in Friedberg et al. 2020, with the penalty
 * scaled per term).  Gaussian elimination of the symmetric system; a
 * term whose pivot vanishes (too few distinct rows) or whose penalty is
 * infinite is dropped, which sets its coefficient to 0: both infinite
 * give the weighted mean.
 */
static double
ridge0(const struct mom *a, size_t nb, size_t p, double l1, double l2)
{
	double A[MAXB][MAXB], b[MAXB], x[MAXB];
	int drop[MAXB];
	size_t i, j, k;

	if (!(a->M[0] > 0))
		return NUM_NAN;
	for (i = 0; i < nb; i++) {
		for (j = i; j < nb; j++)
			A[i][j] = A[j][i] = a->M[i * MAXB + j];
		b[i] = a->v[i];
	}
	for (k = 0; k < nb; k++) {
		double l = k == 0 ? 0 : k <= p ? l1 : l2;

		drop[k] = isinf(l);
		if (!drop[k])
			A[k][k] *= 1 + l;
	}
	for (k = 0; k < nb; k++) {
		drop[k] = drop[k] || !(A[k][k] > PIVOT_EPS *
		    a->M[k * MAXB + k]) || !(a->M[k * MAXB + k] > a->floor[k]) ||
		    !(A[k][k] > a->floor[k]);
		if (drop[k])
			continue;
		for (i = k + 1; i < nb; i++) {
			double f = A[i][k] / A[k][k];

			for (j = k; j < nb; j++)
				A[i][j] -= f * A[k][j];
			b[i] -= f * b[k];
		}
	}
	for (k = nb; k-- > 0;) {
		double s = b[k];

		if (drop[k]) {
			x[k] = 0;
			continue;
		}
		for (j = k + 1; j < nb; j++)
			s -= A[k][j] * x[j];
		x[k] = s / A[k][k];
	}
	return x[0];
}

/* erfc(t / sqrt 2) (neg 0) or erfc(-t / sqrt 2) (neg 1) of a box's
 * bound t in kernel sds, kept in e[neg] (NaN: not yet made): a bound
 * is shared by the masses either side of its split and by the boxes
 * below. */
static double
erfc_bound(double t, int neg, double *e)
{
	const double r = 0.70710678118654752440;	/* 1 / sqrt(2) */

	if (isnan(e[neg]))
		e[neg] = erfc(neg ? -t * r : t * r);
	return e[neg];
}

/* The local fit's intercept (ridge0) on the first nb terms of a, kept
 * within BAND of the targets' range: else the linear fit's on the same
 * moments (with the slopes' penalty), else the band's nearer edge.  NaN
 * stays NaN. */
static double
local_fit(const struct rf_model *m, const struct mom *a, size_t nb,
    double l1, double l2)
{
	double w = BAND * (m->ymax - m->ymin), lo = m->ymin - w;
	double hi = m->ymax + w, v = ridge0(a, nb, m->p, l1, l2);

	if (!(v < lo || v > hi))
		return v;
	if (nb > 1 + m->p)
		v = ridge0(a, 1 + m->p, m->p, l1, l1);
	if (!(v < lo || v > hi))
		return v;
	return v < lo ? lo : hi;
}

/* The standard normal distribution's mass on (a, b], from the tail
 * either side that keeps the digits; ea, eb: their erfc_bound. */
static double
gauss_mass(double a, double *ea, double b, double *eb)
{
	if (a > 0)
		return 0.5 * (erfc_bound(a, 0, ea) - erfc_bound(b, 0, eb));
	return 0.5 * (erfc_bound(b, 1, eb) - erfc_bound(a, 1, ea));
}

/* One tree convolved with a Gaussian kernel (Liu et al., arXiv
 * 2505.06852): the walk goes down both sides of a split on an input the
 * kernel smooths, each leaf box weighted by the kernel's mass on it (a
 * product of differences of normal CDFs). */
/* One query's erfc_bound pairs of the kernel splits met so far, by input
 * and threshold: the trees share thresholds (a best split's midpoints;
 * a third of --split mixed's), so each is made once.  Direct-mapped, a
 * collision overwrites. */
#define ECACHE 1024
struct ecache {
	int32_t f[ECACHE];		/* -1: empty */
	double v[ECACHE], e[ECACHE][2];
};

static void
ecache_clear(struct ecache *c)
{
	memset(c->f, 0xff, sizeof(c->f));
}

/* The slot of threshold v on input f. */
static size_t
ecache_slot(double v, int32_t f)
{
	uint64_t b;

	memcpy(&b, &v, sizeof(b));
	b = (b ^ (uint64_t)f) * 0x9e3779b97f4a7c15u;
	return (size_t)(b >> 54) & (ECACHE - 1);
}

struct kwalk {
	struct ecache *ec;
	const struct rf_model *m;
	const struct rf_node *nd;
	const struct rf_leafrow *leaf;
	const double *x, *h;		/* h: sd per input, input units */
	size_t t;
	double *s, *tmp;		/* the sums, nrec scratch */
	double lo[RF_SMOOTH_MAXP], hi[RF_SMOOTH_MAXP], q[RF_SMOOTH_MAXP];
	double *elo[RF_SMOOTH_MAXP], *ehi[RF_SMOOTH_MAXP];	/* their
							   erfc_bound */
};

static void
kwalk(struct kwalk *k, size_t i)
{
	const struct rf_node *n = k->nd + i;
	double lo, hi, q, x, h, mass[2], ev[2] = { NUM_NAN, NUM_NAN };
	double *elo, *ehi;
	size_t f, g, s, slot;

	while (n->feat >= 0 && !(k->h[n->feat] > 0)) {
		i = k->x[n->feat] <= n->v ? i + 1 : (size_t)n->right;
		n = k->nd + i;
	}
	if (n->feat < 0) {
		for (g = 0, mass[0] = 1; g < k->m->p; g++)
			mass[0] *= k->q[g];
		sums_add(k->s, rf_mom_leaf(k->m, k->t, n, k->tmp),
		    k->m->mom->nrec, mass[0]);
		return;
	}
	f = (size_t)n->feat;
	slot = ecache_slot(n->v, n->feat);
	if (k->ec->f[slot] == n->feat && k->ec->v[slot] == n->v) {
		ev[0] = k->ec->e[slot][0];
		ev[1] = k->ec->e[slot][1];
	}
	lo = k->lo[f];
	hi = k->hi[f];
	q = k->q[f];
	x = k->x[f];
	h = k->h[f];
	elo = k->elo[f];
	ehi = k->ehi[f];
	for (s = 0; s < 2; s++) {
		/* a side beyond FAR_SD sds has less mass than KERNEL_EPS:
		 * skipped, as its mass would skip it */
		if (s == 0 ? (n->v - x) / h <= -FAR_SD : (n->v - x) / h >= FAR_SD)
			continue;
		k->q[f] = s == 0 ? gauss_mass((lo - x) / h, elo,
		    (n->v - x) / h, ev) : gauss_mass((n->v - x) / h, ev,
		    (hi - x) / h, ehi);
		for (g = 0, mass[s] = 1; g < k->m->p; g++)
			mass[s] *= k->q[g];
		if (!(mass[s] > KERNEL_EPS))
			continue;
		k->lo[f] = s == 0 ? lo : n->v;
		k->hi[f] = s == 0 ? n->v : hi;
		k->elo[f] = s == 0 ? elo : ev;
		k->ehi[f] = s == 0 ? ev : ehi;
		kwalk(k, s == 0 ? i + 1 : (size_t)n->right);
	}
	k->ec->f[slot] = n->feat;
	k->ec->v[slot] = n->v;
	k->ec->e[slot][0] = ev[0];
	k->ec->e[slot][1] = ev[1];
	k->lo[f] = lo;
	k->hi[f] = hi;
	k->elo[f] = elo;
	k->ehi[f] = ehi;
	k->q[f] = q;
}

/* Add tree t's weights at x to the sums s: its leaf's, or, with a
 * kernel (h not NULL, sd per input in input units), every leaf's by its
 * mass; tmp: nrec scratch. */
static void
tree_add(const struct rf_model *m, size_t t, const double *x,
    const double *h, struct ecache *ec, double *s, double *tmp)
{
	struct kwalk k;
	double e[RF_SMOOTH_MAXP][4];
	size_t f;

	if (h == NULL) {
		sums_add(s, rf_mom_leaf(m, t, rf_walk(m->tree[t].node, x),
		    tmp), m->mom->nrec, 1);
		return;
	}
	k.ec = ec;
	k.m = m;
	k.nd = m->tree[t].node;
	k.leaf = m->tree[t].leaf;
	k.x = x;
	k.h = h;
	k.t = t;
	k.s = s;
	k.tmp = tmp;
	for (f = 0; f < m->p; f++) {
		k.lo[f] = -HUGE_VAL;
		k.hi[f] = HUGE_VAL;
		k.q[f] = 1;
		e[f][0] = e[f][1] = e[f][2] = e[f][3] = NUM_NAN;
		k.elo[f] = e[f];
		k.ehi[f] = e[f] + 2;
	}
	kwalk(&k, 0);
}

int
rf_kernel(const struct rf_params *p, size_t np)
{
	size_t f;

	for (f = 0; f < np && f < RF_SMOOTH_MAXP; f++)
		if (p->bandwidth[f] > 0)
			return 1;
	return 0;
}

/* The kernel's sd per input in input units (h, p entries) from bw, the
 * sd over each input's range; NULL when bw is all 0. */
static const double *
kernel_sd(const struct rf_model *m, const double *bw, double *h)
{
	size_t f;
	int any = 0;

	for (f = 0; f < m->p; f++) {
		h[f] = bw[f] * (m->xmax[f] - m->xmin[f]);
		any |= h[f] > 0;
	}
	return any ? h : NULL;
}

/* A linear leaf's value within the range of its rows' targets: a leaf
 * fit must not run away where it extrapolates (M5 and Cubist bound it
 * alike). */
static double
clamp_leaf(const struct rf_model *m, double v, const struct rf_leafrow *e,
    size_t k)
{
	double lo = m->y[e[0].row], hi = lo;
	size_t i;

	for (i = 1; i < k; i++) {
		double y = m->y[e[i].row];

		lo = y < lo ? y : lo;
		hi = y > hi ? y : hi;
	}
	return v < lo ? lo : v > hi ? hi : v;
}

/* The mean over the trees of each leaf's own clamped ridge fit at z0
 * (leaf-linear), penalties l1 and l2; tmp: nrec scratch. */
static double
leaf_fit(const struct rf_model *m, size_t t, const double *x,
    const double *z0, double l1, double l2, double *tmp)
{
	const struct rf_node *nd = rf_walk(m->tree[t].node, x);
	struct mom a;

	centre(m, rf_mom_leaf(m, t, nd, tmp), z0, 2, &a);
	return clamp_leaf(m, ridge0(&a, a.nb, m->p, l1, l2), m->tree[t].leaf +
	    nd->right, (size_t)-nd->feat);
}

double
rf_smooth_leaves(const struct rf_model *m, const struct rf_node *const *leaf,
    const double *x)
{
	double s[RF_MOM_MAXREC], tmp[RF_MOM_MAXREC];
	size_t t;

	memset(s, 0, m->mom->nrec * sizeof(*s));
	for (t = 0; t < m->ntrees; t++)
		sums_add(s, rf_mom_leaf(m, t, leaf[t], tmp), m->mom->nrec, 1);
	return rf_smooth_sums(m, s, x);
}

double
rf_smooth_predict(const struct rf_model *m, const double *x)
{
	double z0[RF_SMOOTH_MAXP], hbuf[RF_SMOOTH_MAXP], mean = 0;
	double s[RF_MOM_MAXREC], tmp[RF_MOM_MAXREC];
	const double *h = kernel_sd(m, m->prm.bandwidth, hbuf);
	struct ecache ec;
	size_t t;

	if (h != NULL)
		ecache_clear(&ec);
	normalise(m, x, z0);
	if (m->prm.smooth == RF_SMOOTH_LEAF) {
		/* one ridge fit per leaf, the trees' mean */
		for (t = 0; t < m->ntrees; t++)
			mean += (leaf_fit(m, t, x, z0, m->prm.penalty,
			    m->prm.penalty2, tmp) - mean) / (double)(t + 1);
		return m->ntrees > 0 ? mean : (double)NUM_NAN;
	}
	memset(s, 0, m->mom->nrec * sizeof(*s));
	for (t = 0; t < m->ntrees; t++)
		tree_add(m, t, x, h, &ec, s, tmp);
	return rf_smooth_sums(m, s, x);
}

/* The OOB choice's shared state; threads take CHUNK rows in turn. */
struct choice {
	const struct rf_model *m;
	const unsigned char *inbag;	/* ntrees * n: row drawn by tree */
	int *ckind;			/* kind of candidate c */
	double *clam;			/* penalties of candidate c: 2 c, 2 c + 1 */
	const uint32_t *order;		/* the rows in Z-order */
	const double *h;		/* kernel sd per input (NULL: none) */
	int leaf;			/* a leaf-linear candidate is among them */
	int deg;			/* the moments' degree the others need */
	size_t ncand, next;
	double *pred;			/* n * ncand */
	mtx_t mu;
};

/* Row i's OOB predictions for every candidate: the sums of the local
 * fits are accumulated once, centred once, then solved for each
 * penalty (without local_fit's band: see BAND). */
static void
oob_row(struct choice *c, size_t i, double *x, double *lmean, size_t *nt)
{
	const struct rf_model *m = c->m;
	struct mom a;
	double z0[RF_SMOOTH_MAXP], s[RF_MOM_MAXREC], tmp[RF_MOM_MAXREC];
	struct ecache ec;
	size_t t, k, f, p = m->p, n = m->nrows;
	int any = 0;

	a.nb = 0;
	if (c->h != NULL)
		ecache_clear(&ec);
	for (f = 0; f < p; f++)
		x[f] = m->vals[f][m->rank[i * p + f]];
	normalise(m, x, z0);
	memset(s, 0, m->mom->nrec * sizeof(*s));
	for (k = 0; k < c->ncand; k++) {
		lmean[k] = 0;
		nt[k] = 0;
	}
	for (t = 0; t < m->ntrees; t++) {
		if (c->inbag[t * n + i])
			continue;
		any = 1;
		tree_add(m, t, x, c->h, &ec, s, tmp);
		for (k = 0; c->leaf && k < c->ncand; k++)
			if (c->ckind[k] == RF_SMOOTH_LEAF)
				lmean[k] += (leaf_fit(m, t, x, z0,
				    c->clam[2 * k], c->clam[2 * k + 1], tmp) -
				    lmean[k]) / (double)++nt[k];
	}
	if (any && c->deg > 0)
		centre(m, s, z0, c->deg, &a);
	for (k = 0; k < c->ncand; k++) {
		double *o = c->pred + i * c->ncand + k;

		if (!any)
			*o = NUM_NAN;
		else if (c->ckind[k] == RF_SMOOTH_LEAF)
			*o = lmean[k];
		else
			*o = ridge0(&a, nbasis(c->ckind[k], p), p,
			    c->clam[2 * k], c->clam[2 * k + 1]);
	}
}

static int
choice_run(void *arg)
{
	struct choice *c = *(struct choice **)arg;
	const struct rf_model *m = c->m;
	double *x = ereallocarray(NULL, m->p + 1, sizeof(*x));
	double *lmean = ereallocarray(NULL, c->ncand, sizeof(*lmean));
	size_t *nt = ereallocarray(NULL, c->ncand, sizeof(*nt));

	for (;;) {
		size_t b, i;

		mtx_lock(&c->mu);
		b = c->next;
		c->next = b < m->nrows ? b + CHUNK : b;
		mtx_unlock(&c->mu);
		if (b >= m->nrows)
			break;
		/* neighbours in turn: their walks share the cache */
		for (i = b; i < b + CHUNK && i < m->nrows; i++)
			oob_row(c, c->order[i], x, lmean, nt);
	}
	free(x);
	free(lmean);
	free(nt);
	return 0;
}

/* The training rows in Z-order of their inputs. */
static uint32_t *
train_zorder(const struct rf_model *m)
{
	size_t i, f, p = m->p;
	double *x = ereallocarray(NULL, m->nrows, p * sizeof(*x));
	uint32_t *o;

	for (i = 0; i < m->nrows; i++)
		for (f = 0; f < p; f++)
			x[i * p + f] = m->vals[f][m->rank[i * p + f]];
	o = rf_zorder(m, x, m->nrows);
	free(x);
	return o;
}

/* Which rows each tree drew: those in its leaves, and an honest tree's
 * structure half, drawn again from the seed (as training drew it). */
static unsigned char *
inbag_of(const struct rf_model *m)
{
	size_t t, i, n = m->nrows;
	unsigned char *b = ecalloc(m->ntrees * n + 1, 1);
	uint32_t *cnt = NULL, *est = NULL, *perm = NULL;

	if (m->prm.honest) {
		cnt = ereallocarray(NULL, n, sizeof(*cnt));
		est = ereallocarray(NULL, n, sizeof(*est));
		perm = ereallocarray(NULL, n, sizeof(*perm));
	}
	for (t = 0; t < m->ntrees; t++) {
		struct rng r;

		for (i = 0; i < m->tree[t].nleaf; i++)
			b[t * n + m->tree[t].leaf[i].row] = 1;
		if (!m->prm.honest)
			continue;
		rng_seed(&r, m->prm.seed, t);
		rf_tree_draw(&m->prm, n, cnt, est, perm, &r);
		for (i = 0; i < n; i++)
			b[t * n + i] |= cnt[i] > 0;
	}
	free(cnt);
	free(est);
	free(perm);
	return b;
}

/* The candidates of rf_smooth_choose: the kinds in kinds, each with
 * each slopes' penalty of the grid (the quadratic terms' QUAD_FACTOR
 * times it), or just (l1, l2) when l1 is not NaN; return their number. */
static size_t
candidates(unsigned kinds, double l1, double l2, int *ckind, double *clam)
{
	size_t n = 0, g, ng = isnan(l1) ? NGRID : 1;
	int kind;

	for (kind = RF_SMOOTH_LINEAR; kind <= RF_SMOOTH_LEAF; kind++) {
		if (!(kinds & (1u << kind)))
			continue;
		for (g = 0; g < ng; g++) {
			ckind[n] = kind;
			clam[2 * n] = isnan(l1) ? grid[g] : l1;
			clam[2 * n + 1] = !isnan(l1) ? l2 :
			    kind != RF_SMOOTH_QUADRATIC ? grid[g] :
			    grid[g] * QUAD_FACTOR;
			n++;
		}
	}
	return n;
}

/* The winner of the OOB choice so far. */
struct best {
	double mse;
	int kind;
	double l1, l2, bw[RF_SMOOTH_MAXP];
	double *pred;			/* nrows: its OOB predictions */
};

int
rf_clear_gain(const double *b, size_t stride, const double *a,
    const double *y, size_t n, double k)
{
	double s = 0, s2 = 0;
	size_t i, cnt = 0;

	for (i = 0; i < n; i++) {
		double e = b[i * stride] - y[i], o = a[i] - y[i];
		double d = e * e - o * o;

		if (!isnan(d)) {
			s += d;
			s2 += d * d;
			cnt++;
		}
	}
	if (cnt < 2)
		return 0;
	s /= (double)cnt;
	s2 = (s2 / (double)cnt - s * s) / (double)(cnt - 1);
	return s < 0 && s * s > s2 * k * k;
}

/* Whether candidate k's OOB squared errors are below b's by more than
 * SE_RULE standard errors of their paired differences (after the one-SE
 * rule of Breiman et al. 1984: a kernel must earn its place, for the OOB
 * rows of a small map choose among many candidates by chance). */
static int
clear_gain(const struct choice *c, size_t k, const struct best *b)
{
	return rf_clear_gain(c->pred + k, c->ncand, b->pred, c->m->y,
	    c->m->nrows, SE_RULE);
}

/* Every candidate's OOB predictions with the kernel bw (NULL: none);
 * a candidate better than b's becomes b (sums in row order, ties to the
 * earlier: the same choice for any thread count).  Return 1 when one
 * did. */
static int
choice_pass(struct choice *c, const double *bw, size_t nt, struct best *b)
{
	struct choice *arg[RF_MAXTHREADS];
	const struct rf_model *m = c->m;
	double hbuf[RF_SMOOTH_MAXP];
	size_t k, i, f, n = m->nrows, bestk = 0;
	double best = HUGE_VAL;

	c->h = bw != NULL ? kernel_sd(m, bw, hbuf) : NULL;
	c->next = 0;
	for (k = 0; k < nt; k++)
		arg[k] = c;
	thr_run(choice_run, arg, sizeof(*arg), nt);
	for (k = 0; k < c->ncand; k++) {
		double s = 0;
		size_t cnt = 0;

		for (i = 0; i < n; i++) {
			double e = c->pred[i * c->ncand + k] - m->y[i];

			if (!isnan(e)) {
				s += e * e;
				cnt++;
			}
		}
		s = cnt > 0 ? s / (double)cnt : (double)NUM_NAN;
		if (s < best * (1 - TIE)) {
			best = s;
			bestk = k;
		}
	}
	if (!(best < b->mse) || (bw != NULL && !clear_gain(c, bestk, b)))
		return 0;
	b->mse = best;
	b->kind = c->ckind[bestk];
	b->l1 = c->clam[2 * bestk];
	b->l2 = c->clam[2 * bestk + 1];
	for (f = 0; f < m->p; f++)
		b->bw[f] = bw != NULL ? bw[f] : 0;
	for (i = 0; i < n; i++)
		b->pred[i] = c->pred[i * c->ncand + bestk];
	return 1;
}

/* The kernel's sd for each input in turn (the others at their best so
 * far), every candidate but leaf-linear's with each; b keeps the best. */
static void
choose_kernel(struct choice *c, unsigned kinds, size_t nt, struct best *b)
{
	double bw[RF_SMOOTH_MAXP];
	size_t f, g, p = c->m->p;

	c->ncand = candidates(kinds & ~(1u << RF_SMOOTH_LEAF), NUM_NAN,
	    NUM_NAN, c->ckind, c->clam);
	c->leaf = 0;
	if (c->ncand == 0)
		return;
	for (f = 0; f < p; f++)
		bw[f] = 0;
	for (f = 0; f < p; f++) {
		double keep = bw[f];

		for (g = 1; g < NBW; g++) {
			bw[f] = bwgrid[g];
			if (choice_pass(c, bw, nt, b))
				keep = bwgrid[g];
		}
		bw[f] = keep;
	}
}

void
rf_smooth_set(struct rf_model *m, int kind, double l1, double l2,
    const double *bw)
{
	size_t f;

	if (m->p > RF_SMOOTH_MAXP)
		die("a smooth forest takes at most %d inputs, not %zu",
		    RF_SMOOTH_MAXP, m->p);
	prepare(m, kind_deg(kind));
	m->prm.smooth = kind;
	m->prm.penalty = l1;
	m->prm.penalty2 = l2;
	for (f = 0; f < m->p; f++)
		m->prm.bandwidth[f] = bw != NULL && kind != RF_SMOOTH_LEAF ?
		    bw[f] : 0;
	m->oob_mse = NUM_NAN;
}

int
rf_smooth_choose(struct rf_model *m, unsigned kinds, double penalty,
    double penalty2, int nthreads, double *oob)
{
	struct choice c;
	struct best b;
	int ckind[3 * NGRID];
	double clam[2 * 3 * NGRID];
	size_t i, nt, n = m->nrows;
	unsigned char *inbag;
	uint32_t *order;
	int plain;

	if (m->p > RF_SMOOTH_MAXP)
		die("a smooth forest takes at most %d inputs, not %zu",
		    RF_SMOOTH_MAXP, m->p);
	prepare(m, 4);
	c.ncand = candidates(kinds, penalty, penalty2, ckind, clam);
	if (c.ncand == 0)
		die("no smooth forest to choose from");
	c.m = m;
	c.deg = kinds & 1u << RF_SMOOTH_QUADRATIC ? 4 :
	    kinds & 1u << RF_SMOOTH_LINEAR ? 2 : 0;
	c.leaf = (kinds & 1u << RF_SMOOTH_LEAF) != 0;
	c.inbag = inbag = inbag_of(m);
	c.order = order = train_zorder(m);
	c.ckind = ckind;
	c.clam = clam;
	c.pred = ereallocarray(NULL, n, 3 * NGRID * sizeof(*c.pred));
	b.mse = HUGE_VAL;
	b.pred = ereallocarray(NULL, n + 1, sizeof(*b.pred));
	b.kind = ckind[0];
	b.l1 = clam[0];
	b.l2 = clam[1];
	for (i = 0; i < m->p; i++)
		b.bw[i] = 0;
	if (mtx_init(&c.mu, mtx_plain) != thrd_success)
		die("cannot create a mutex");
	nt = nthreads < 1 ? 1 : nthreads > RF_MAXTHREADS ? RF_MAXTHREADS :
	    (size_t)nthreads;
	choice_pass(&c, NULL, nt, &b);
	if (isnan(penalty) && n <= RF_SMOOTH_KERNEL_ROWS &&
	    m->p <= RF_SMOOTH_KERNEL_MAXP)
		choose_kernel(&c, kinds, nt, &b);
	mtx_destroy(&c.mu);
	/* infinite penalties and no kernel won: the plain forest, left as
	 * it is (with its compiled table and its faster walks) */
	plain = isnan(penalty) && isinf(b.l1) &&
	    (b.kind != RF_SMOOTH_QUADRATIC || isinf(b.l2));
	for (i = 0; i < m->p; i++)
		plain = plain && b.bw[i] == 0;
	if (!plain) {
		m->prm.smooth = b.kind;
		m->prm.penalty = b.l1;
		m->prm.penalty2 = b.l2;
		for (i = 0; i < m->p; i++)
			m->prm.bandwidth[i] = b.bw[i];
		m->oob_mse = b.mse < HUGE_VAL ? b.mse : (double)NUM_NAN;
		for (i = 0; oob != NULL && i < n; i++)
			oob[i] = b.pred[i];
		/* the moments the winner needs, no more */
		rf_mom_prepare(m, kind_deg(b.kind));
	} else {
		free(m->zs);
		m->zs = NULL;
		rf_mom_free(m->mom, m->ntrees);
		m->mom = NULL;
	}
	free(c.pred);
	free(b.pred);
	free(inbag);
	free(order);
	return !plain;
}
