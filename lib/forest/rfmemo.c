/* rfmemo: the forest's value with the grid cell around the query, and a
 * caller's memory of cells met before (a simulation's operating point). */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "err.h"
#include "num.h"
#include "rf.h"
#include "rfint.h"

static size_t lower_bound_near(const double *t, size_t n, double x,
    size_t i);
static int cell_box(const struct rf_model *m, const double *x, double *lo,
    double *hi, uint32_t *k, const uint32_t *near);
static void walk_box(const struct rf_model *m, size_t t, const double *x,
    struct rf_memo *c);
static double tracked_predict(const struct rf_model *m, const double *x,
    struct rf_memo *c);

void
rf_build_cuts(struct rf_model *m)
{
	if (m->cut != NULL)
		return;
	m->cut = ecalloc(m->p, sizeof(*m->cut));
	m->ncut = ecalloc(m->p, sizeof(*m->ncut));
	rf_collect_cuts(m, m->cut, m->ncut);
}

/* rf_lower_bound(t, n, x), searched outwards from index i (a query
 * close to the last one lands in a cell close to its cell): steps of 1,
 * 2, 4 ... until x is passed, then bisection within the last step. */
static size_t
lower_bound_near(const double *t, size_t n, double x, size_t i)
{
	size_t step = 1, lo, hi;

	if (i > n)
		i = n;
	if (i < n && t[i] < x) {	/* the answer is right of i */
		lo = i + 1;
		while (lo + step - 1 < n && t[lo + step - 1] < x) {
			lo += step;
			step *= 2;
		}
		hi = lo + step - 1 < n ? lo + step - 1 : n;
	} else if (i > 0 && t[i - 1] >= x) {	/* left of i */
		hi = i - 1;
		while (hi >= step && t[hi - step] >= x) {
			hi -= step;
			step *= 2;
		}
		lo = hi >= step ? hi - step + 1 : 0;
	} else
		return i;
	return lo + rf_lower_bound(t + lo, hi - lo, x);
}

/* The box of the grid cell holding x, its cell indices into k (when
 * not NULL; the search starts at near when that is not NULL); 0 when
 * there is no box (no cuts, or a NaN input). */
static int
cell_box(const struct rf_model *m, const double *x, double *lo, double *hi,
    uint32_t *k, const uint32_t *near)
{
	size_t f, i;
	int ok = m->cut != NULL;

	for (f = 0; f < m->p; f++) {
		if (!ok || isnan(x[f])) {
			lo[f] = hi[f] = NUM_NAN;
			ok = 0;
			continue;
		}
		i = near != NULL && f < RF_COMPILE_MAXDIM ?
		    lower_bound_near(m->cut[f], m->ncut[f], x[f], near[f]) :
		    rf_lower_bound(m->cut[f], m->ncut[f], x[f]);
		lo[f] = i > 0 ? m->cut[f][i - 1] : -HUGE_VAL;
		hi[f] = i < m->ncut[f] ? m->cut[f][i] : HUGE_VAL;
		if (k != NULL && f < RF_COMPILE_MAXDIM)
			k[f] = (uint32_t)i;
	}
	return ok;
}

double
rf_predict_box(const struct rf_model *m, const double *x, double *lo,
    double *hi)
{
	size_t f;

	if (m->prm.smooth != RF_SMOOTH_NONE) {
		/* not constant on a cell: an empty box */
		for (f = 0; f < m->p; f++)
			lo[f] = hi[f] = NUM_NAN;
		return rf_predict(m, x);
	}
	cell_box(m, x, lo, hi, NULL, NULL);
	return rf_predict(m, x);
}

void
rf_memo_clear(struct rf_memo *c)
{
	size_t i;

	memset(c->key, 0, sizeof(c->key));
	memset(c->near, 0, sizeof(c->near));
	for (i = 0; i < RF_MEMO_SIZE; i++)
		c->val[i] = NUM_NAN;
	c->of = NULL;
}

/* Walk tree t for x (rf_walk's path), keeping its leaf and the box of
 * points that reach it: lo < x <= hi on each input. */
static void
walk_box(const struct rf_model *m, size_t t, const double *x,
    struct rf_memo *c)
{
	const struct rf_node *tree = m->tree[t].node, *nd = tree;
	double *lo = c->leaf_lo[t], *hi = c->leaf_hi[t];
	size_t f;

	for (f = 0; f < m->p; f++) {
		lo[f] = -HUGE_VAL;
		hi[f] = HUGE_VAL;
	}
	while (nd->feat >= 0) {
		f = (size_t)nd->feat;
		if (x[f] <= nd->v) {
			if (nd->v < hi[f])
				hi[f] = nd->v;
			nd++;
		} else {
			if (nd->v > lo[f])
				lo[f] = nd->v;
			nd = tree + nd->right;
		}
	}
	c->leaf_v[t] = nd->v;
	c->leaf_n[t] = nd;
}

/* Walk the trees whose kept leaf box does not hold x (all when c keeps
 * another model's); return the first tree walked (ntrees: none). */
static size_t
track(const struct rf_model *m, const double *x, struct rf_memo *c)
{
	int kept = c->of == m;
	size_t t, f, first = kept ? m->ntrees : 0;

	for (t = 0; t < m->ntrees; t++) {
		for (f = 0; kept && f < m->p; f++)
			if (!(x[f] > c->leaf_lo[t][f] && x[f] <= c->leaf_hi[t][f]))
				break;
		if (!kept || f < m->p) {
			walk_box(m, t, x, c);
			if (t < first)
				first = t;
		}
	}
	c->of = m;
	return first;
}

/*
 * rf_predict(m, x) for a model without NaN in x, a table or smoothing:
 * a tree whose kept leaf box holds x gives that leaf again (each split
 * on its path decides as before), the others are walked; the mean adds
 * the trees in order, as rf_predict does, and up to the first tree
 * walked it is the one kept.
 */
static double
tracked_predict(const struct rf_model *m, const double *x, struct rf_memo *c)
{
	double mean;
	size_t t, first = track(m, x, c);

	mean = first > 0 ? c->leaf_mean[first - 1] : 0;
	for (t = first; t < m->ntrees; t++) {
		mean += (c->leaf_v[t] - mean) * m->inv[t];
		c->leaf_mean[t] = mean;
	}
	return mean;
}

double
rf_predict_memo(const struct rf_model *m, const double *x, double *lo,
    double *hi, struct rf_memo *memo)
{
	uint32_t k[RF_COMPILE_MAXDIM] = { 0 };
	uint64_t h = 0;
	size_t f, slot;

	/* the memo's leaf boxes hold RF_COMPILE_MAXDIM inputs */
	if (memo != NULL && m->table == NULL && m->ntrees <= RF_MEMO_TREES &&
	    m->p <= RF_COMPILE_MAXDIM &&
	    (m->prm.smooth == RF_SMOOTH_LINEAR ||
	    m->prm.smooth == RF_SMOOTH_QUADRATIC) &&
	    !rf_kernel(&m->prm, m->p) && !rf_any_nan(m, x)) {
		/* not constant on a cell: an empty box, and the leaves
		 * kept (a local fit on the same leaves, rf_smooth_leaves) */
		for (f = 0; f < m->p; f++)
			lo[f] = hi[f] = NUM_NAN;
		track(m, x, memo);
		return rf_smooth_leaves(m, (const struct rf_node *const *)
		    memo->leaf_n, x);
	}
	if (memo == NULL || m->p > RF_COMPILE_MAXDIM ||
	    m->prm.smooth != RF_SMOOTH_NONE ||
	    !cell_box(m, x, lo, hi, k, memo->near))
		return rf_predict_box(m, x, lo, hi);
	memcpy(memo->near, k, sizeof(k));
	/* neighbours along the last input share a run of slots: a sweep
	 * along it (a load ramp) reads few cache lines */
	for (f = 0; f < m->p; f++)
		h = h * 0x9e3779b97f4a7c15u + k[f];
	slot = (size_t)h & (RF_MEMO_SIZE - 1);
	if (!isnan(memo->val[slot]) &&
	    memcmp(memo->key[slot], k, sizeof(k)) == 0)
		return memo->val[slot];
	memcpy(memo->key[slot], k, sizeof(k));
	if (m->table == NULL && m->ntrees <= RF_MEMO_TREES)
		return memo->val[slot] = tracked_predict(m, x, memo);
	return memo->val[slot] = rf_predict(m, x);
}
