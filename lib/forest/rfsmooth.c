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
/* A kernel wins by this many standard errors (clear_gain).  Measured in
 * 5 x 5-fold CV on the four shipped maps (make bench BENCH=smooth): with
 * one, kernels won on TNO's 82 rows by chance and its held-out p95 rose
 * from 2.85 to 3.19 %; with two no map is worse than without kernels. */
#define SE_RULE 2.0

/* Weighted moments of the basis around a point x0: the upper triangle of
 * M = sum w phi phi' and v = sum w phi y. */
struct mom {
	size_t nb;
	double M[MAXB * MAXB], v[MAXB];
};

static size_t nbasis(int kind, size_t p);
static void basis(const struct rf_model *m, int kind, const double *z0,
    uint32_t row, double *phi);
static void mom_add_leaf(const struct rf_model *m, int kind,
    const double *z0, const struct rf_leafrow *e, size_t k,
    struct mom *a, double scale);
static double ridge0(const struct mom *a, size_t nb, size_t p,
    double l1, double l2);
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

void
rf_smooth_prepare(struct rf_model *m)
{
	size_t i, f, p = m->p;
	double *x = ereallocarray(NULL, p + 1, sizeof(*x));

	free(m->zs);
	m->zs = ereallocarray(NULL, m->nrows, p * sizeof(*m->zs));
	for (i = 0; i < m->nrows; i++) {
		for (f = 0; f < p; f++)
			x[f] = m->vals[f][m->rank[i * p + f]];
		normalise(m, x, m->zs + i * p);
	}
	free(x);
}

/* phi(row) around z0: 1, the differences d, then d_i d_j for i <= j. */
static void
basis(const struct rf_model *m, int kind, const double *z0, uint32_t row,
    double *phi)
{
	const double *z = m->zs + (size_t)row * m->p;
	size_t i, j, k = 1 + m->p;

	phi[0] = 1;
	for (i = 0; i < m->p; i++)
		phi[1 + i] = z[i] - z0[i];
	if (kind == RF_SMOOTH_QUADRATIC)
		for (i = 0; i < m->p; i++)
			for (j = i; j < m->p; j++)
				phi[k++] = phi[1 + i] * phi[1 + j];
}

/*
 * Add a leaf's rows to the moments, row r weighted by scale times its
 * count over the leaf's total count (scale 1: one tree's share of the
 * forest weights alpha_i(x) of Friedberg et al. 2020; less: the leaf's
 * share of a kernel-smoothed tree) or by its count (scale 0).
 */
static void
mom_add_leaf(const struct rf_model *m, int kind, const double *z0,
    const struct rf_leafrow *e, size_t k, struct mom *a, double scale)
{
	double phi[MAXB], c = 0;
	size_t i, r, s, nb = a->nb;

	if (scale > 0)
		for (i = 0; i < k; i++)
			c += e[i].count;
	for (i = 0; i < k; i++) {
		double w = scale > 0 ? scale * e[i].count / c : e[i].count;
		double y = m->y[e[i].row];

		basis(m, kind, z0, e[i].row, phi);
		for (r = 0; r < nb; r++) {
			double wr = w * phi[r];

			a->v[r] += wr * y;
			for (s = r; s < nb; s++)
				a->M[r * MAXB + s] += wr * phi[s];
		}
	}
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
		    a->M[k * MAXB + k]) || !(a->M[k * MAXB + k] > 0);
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

/* The standard normal distribution's mass on (a, b], from the tail
 * either side that keeps the digits. */
static double
gauss_mass(double a, double b)
{
	const double r = 0.70710678118654752440;	/* 1 / sqrt(2) */

	if (a > 0)
		return 0.5 * (erfc(a * r) - erfc(b * r));
	return 0.5 * (erfc(-b * r) - erfc(-a * r));
}

/* One tree convolved with a Gaussian kernel (Liu et al., arXiv
 * 2505.06852): the walk goes down both sides of a split on an input the
 * kernel smooths, each leaf box weighted by the kernel's mass on it (a
 * product of differences of normal CDFs). */
struct kwalk {
	const struct rf_model *m;
	const struct rf_node *nd;
	const struct rf_leafrow *leaf;
	const double *x, *h, *z0;	/* h: sd per input, input units */
	int kind;
	struct mom *a;
	double lo[RF_SMOOTH_MAXP], hi[RF_SMOOTH_MAXP], q[RF_SMOOTH_MAXP];
};

static void
kwalk(struct kwalk *k, size_t i)
{
	const struct rf_node *n = k->nd + i;
	double lo, hi, q, x, h, mass[2];
	size_t f, g, s;

	while (n->feat >= 0 && !(k->h[n->feat] > 0)) {
		i = k->x[n->feat] <= n->v ? i + 1 : (size_t)n->right;
		n = k->nd + i;
	}
	if (n->feat < 0) {
		for (g = 0, mass[0] = 1; g < k->m->p; g++)
			mass[0] *= k->q[g];
		mom_add_leaf(k->m, k->kind, k->z0, k->leaf + n->right,
		    (size_t)-n->feat, k->a, mass[0]);
		return;
	}
	f = (size_t)n->feat;
	lo = k->lo[f];
	hi = k->hi[f];
	q = k->q[f];
	x = k->x[f];
	h = k->h[f];
	for (s = 0; s < 2; s++) {
		k->q[f] = s == 0 ? gauss_mass((lo - x) / h, (n->v - x) / h) :
		    gauss_mass((n->v - x) / h, (hi - x) / h);
		for (g = 0, mass[s] = 1; g < k->m->p; g++)
			mass[s] *= k->q[g];
		if (!(mass[s] > KERNEL_EPS))
			continue;
		k->lo[f] = s == 0 ? lo : n->v;
		k->hi[f] = s == 0 ? n->v : hi;
		kwalk(k, s == 0 ? i + 1 : (size_t)n->right);
	}
	k->lo[f] = lo;
	k->hi[f] = hi;
	k->q[f] = q;
}

/* Add tree t's weights at x (z0 in Eq. 5's units) to a: its leaf's, or,
 * with a kernel (h not NULL, sd per input in input units), every leaf's
 * by its mass. */
static void
tree_add(const struct rf_model *m, size_t t, const double *x,
    const double *h, int kind, const double *z0, struct mom *a)
{
	struct kwalk k;
	size_t f;

	if (h == NULL) {
		const struct rf_node *nd = rf_walk(m->tree[t].node, x);

		mom_add_leaf(m, kind, z0, m->tree[t].leaf + nd->right,
		    (size_t)-nd->feat, a, 1);
		return;
	}
	k.m = m;
	k.nd = m->tree[t].node;
	k.leaf = m->tree[t].leaf;
	k.x = x;
	k.h = h;
	k.z0 = z0;
	k.kind = kind;
	k.a = a;
	for (f = 0; f < m->p; f++) {
		k.lo[f] = -HUGE_VAL;
		k.hi[f] = HUGE_VAL;
		k.q[f] = 1;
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

/* The smooth prediction at x (z0 in Eq. 5's units), for kind and
 * penalties l1 (slopes) and l2 (quadratic terms). */
static double
smooth_at(const struct rf_model *m, const double *x, const double *z0,
    int kind, double l1, double l2)
{
	struct mom a;
	double mean = 0, hbuf[RF_SMOOTH_MAXP];
	const double *h = kernel_sd(m, m->prm.bandwidth, hbuf);
	size_t t, nt = 0;

	a.nb = nbasis(kind, m->p);
	memset(a.M, 0, sizeof(a.M));
	memset(a.v, 0, sizeof(a.v));
	for (t = 0; t < m->ntrees; t++) {
		const struct rf_node *nd;
		const struct rf_leafrow *e;
		size_t k;

		if (kind != RF_SMOOTH_LEAF) {
			tree_add(m, t, x, h, kind, z0, &a);
			continue;
		}
		/* one ridge fit per leaf, the trees' mean */
		nd = rf_walk(m->tree[t].node, x);
		e = m->tree[t].leaf + nd->right;
		k = (size_t)-nd->feat;
		memset(a.M, 0, sizeof(a.M));
		memset(a.v, 0, sizeof(a.v));
		mom_add_leaf(m, kind, z0, e, k, &a, 0);
		mean += (clamp_leaf(m, ridge0(&a, a.nb, m->p, l1, l2), e, k) -
		    mean) / (double)++nt;
	}
	if (kind == RF_SMOOTH_LEAF)
		return nt > 0 ? mean : (double)NUM_NAN;
	return ridge0(&a, a.nb, m->p, l1, l2);
}

double
rf_smooth_predict(const struct rf_model *m, const double *x)
{
	double z0[RF_SMOOTH_MAXP];

	normalise(m, x, z0);
	return smooth_at(m, x, z0, m->prm.smooth, m->prm.penalty,
	    m->prm.penalty2);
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
	size_t ncand, next;
	double *pred;			/* n * ncand */
	mtx_t mu;
};

/* Row i's OOB predictions for every candidate: the moments of the local
 * fits are accumulated once, then solved for each penalty. */
static void
oob_row(struct choice *c, size_t i, unsigned char *skip, double *x,
    double *lmean, size_t *nt)
{
	const struct rf_model *m = c->m;
	struct mom a, l;
	double z0[RF_SMOOTH_MAXP];
	size_t t, k, f, p = m->p, n = m->nrows;
	int any = 0;

	for (f = 0; f < p; f++)
		x[f] = m->vals[f][m->rank[i * p + f]];
	normalise(m, x, z0);
	a.nb = nbasis(RF_SMOOTH_QUADRATIC, p);
	l.nb = nbasis(RF_SMOOTH_LEAF, p);
	memset(a.M, 0, sizeof(a.M));
	memset(a.v, 0, sizeof(a.v));
	for (k = 0; k < c->ncand; k++) {
		lmean[k] = 0;
		nt[k] = 0;
	}
	for (t = 0; t < m->ntrees; t++) {
		const struct rf_node *nd;
		const struct rf_leafrow *e;

		skip[t] = c->inbag[t * n + i];
		if (skip[t])
			continue;
		any = 1;
		tree_add(m, t, x, c->h, RF_SMOOTH_QUADRATIC, z0, &a);
		if (!c->leaf)
			continue;
		nd = rf_walk(m->tree[t].node, x);
		e = m->tree[t].leaf + nd->right;
		memset(l.M, 0, sizeof(l.M));
		memset(l.v, 0, sizeof(l.v));
		mom_add_leaf(m, RF_SMOOTH_LEAF, z0, e, (size_t)-nd->feat, &l,
		    0);
		for (k = 0; k < c->ncand; k++)
			if (c->ckind[k] == RF_SMOOTH_LEAF)
				lmean[k] += (clamp_leaf(m, ridge0(&l, l.nb,
				    p, c->clam[2 * k], c->clam[2 * k + 1]), e,
				    (size_t)-nd->feat) - lmean[k]) /
				    (double)++nt[k];
	}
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
	unsigned char *skip = emalloc(m->ntrees + 1);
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
			oob_row(c, c->order[i], skip, x, lmean, nt);
	}
	free(skip);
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
		if (s < best) {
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
	rf_smooth_prepare(m);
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
	rf_smooth_prepare(m);
	c.ncand = candidates(kinds, penalty, penalty2, ckind, clam);
	if (c.ncand == 0)
		die("no smooth forest to choose from");
	c.m = m;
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
	} else {
		free(m->zs);
		m->zs = NULL;
	}
	free(c.pred);
	free(b.pred);
	free(inbag);
	free(order);
	return !plain;
}
