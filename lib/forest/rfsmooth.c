/* rfsmooth: smooth forests: local linear or quadratic regression on the
 * forest's weights, and linear leaves; the penalty chosen on OOB error. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>

#include "err.h"
#include "num.h"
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
    struct mom *a, int scale);
static double ridge0(const struct mom *a, size_t nb, size_t p,
    double l1, double l2);
static void normalise(const struct rf_model *m, const double *x,
    double *z);
static double clamp_leaf(const struct rf_model *m, double v,
    const struct rf_leafrow *e, size_t k);

const char *
rf_smooth_name(int kind)
{
	static const char *const name[] = { "none", "local-linear",
	    "local-quadratic", "leaf-linear" };

	return kind >= 0 && kind <= RF_SMOOTH_LEAF ? name[kind] : "?";
}

int
rf_smooth_kind(const char *s)
{
	int k;

	for (k = 0; k <= RF_SMOOTH_LEAF; k++)
		if (strcmp(s, rf_smooth_name(k)) == 0)
			return k;
	return -1;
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
 * Add a leaf's rows to the moments, row r weighted by its count over the
 * leaf's total count (scale 1: one tree's share of the forest weights
 * alpha_i(x) of Friedberg et al. 2020) or by its count (scale 0).
 */
static void
mom_add_leaf(const struct rf_model *m, int kind, const double *z0,
    const struct rf_leafrow *e, size_t k, struct mom *a, int scale)
{
	double phi[MAXB], c = 0;
	size_t i, r, s, nb = a->nb;

	if (scale)
		for (i = 0; i < k; i++)
			c += e[i].count;
	for (i = 0; i < k; i++) {
		double w = scale ? e[i].count / c : e[i].count;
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
	double mean = 0;
	size_t t, nt = 0;

	a.nb = nbasis(kind, m->p);
	memset(a.M, 0, sizeof(a.M));
	memset(a.v, 0, sizeof(a.v));
	for (t = 0; t < m->ntrees; t++) {
		const struct rf_node *nd;
		const struct rf_leafrow *e;
		size_t k;

		nd = rf_walk(m->tree[t].node, x);
		e = m->tree[t].leaf + nd->right;
		k = (size_t)-nd->feat;
		if (kind == RF_SMOOTH_LEAF) {
			/* one ridge fit per leaf, the trees' mean */
			memset(a.M, 0, sizeof(a.M));
			memset(a.v, 0, sizeof(a.v));
			mom_add_leaf(m, kind, z0, e, k, &a, 0);
			mean += (clamp_leaf(m, ridge0(&a, a.nb, m->p, l1, l2), e,
			    k) - mean) / (double)++nt;
		} else
			mom_add_leaf(m, kind, z0, e, k, &a, 1);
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
	const int *ckind;		/* kind of candidate c */
	const double *clam;		/* penalties of candidate c: 2 c, 2 c + 1 */
	const uint32_t *order;		/* the rows in Z-order */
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
		nd = rf_walk(m->tree[t].node, x);
		e = m->tree[t].leaf + nd->right;
		mom_add_leaf(m, RF_SMOOTH_QUADRATIC, z0, e, (size_t)-nd->feat,
		    &a, 1);
		if (!c->leaf)
			continue;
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

/* Which rows each tree drew: those in its leaves. */
static unsigned char *
inbag_of(const struct rf_model *m)
{
	size_t t, i, n = m->nrows;
	unsigned char *b = ecalloc(m->ntrees * n + 1, 1);

	for (t = 0; t < m->ntrees; t++)
		for (i = 0; i < m->tree[t].nleaf; i++)
			b[t * n + m->tree[t].leaf[i].row] = 1;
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

int
rf_smooth_choose(struct rf_model *m, unsigned kinds, double penalty,
    double penalty2, int nthreads, double *oob)
{
	struct choice c, *arg[RF_MAXTHREADS];
	int ckind[3 * NGRID];
	double clam[2 * 3 * NGRID], best = HUGE_VAL;
	size_t k, i, nt, n = m->nrows, bestk = 0;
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
	c.next = 0;
	c.pred = ereallocarray(NULL, n, c.ncand * sizeof(*c.pred));
	if (mtx_init(&c.mu, mtx_plain) != thrd_success)
		die("cannot create a mutex");
	nt = nthreads < 1 ? 1 : nthreads > RF_MAXTHREADS ? RF_MAXTHREADS :
	    (size_t)nthreads;
	for (k = 0; k < nt; k++)
		arg[k] = &c;
	thr_run(choice_run, arg, sizeof(*arg), nt);
	mtx_destroy(&c.mu);
	/* sums in row order, ties to the first candidate: the same choice
	 * for any thread count */
	for (k = 0; k < c.ncand; k++) {
		double s = 0;
		size_t cnt = 0;

		for (i = 0; i < n; i++) {
			double e = c.pred[i * c.ncand + k] - m->y[i];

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
	/* infinite penalties won: the plain forest, left as it is (with
	 * its compiled table and its faster walks) */
	plain = isnan(penalty) && isinf(clam[2 * bestk]) &&
	    (ckind[bestk] != RF_SMOOTH_QUADRATIC || isinf(clam[2 * bestk + 1]));
	if (!plain) {
		m->prm.smooth = ckind[bestk];
		m->prm.penalty = clam[2 * bestk];
		m->prm.penalty2 = clam[2 * bestk + 1];
		m->oob_mse = best < HUGE_VAL ? best : (double)NUM_NAN;
		for (i = 0; oob != NULL && i < n; i++)
			oob[i] = c.pred[i * c.ncand + bestk];
	} else {
		free(m->zs);
		m->zs = NULL;
	}
	free(c.pred);
	free(inbag);
	free(order);
	return !plain;
}
