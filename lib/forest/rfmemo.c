/* rfmemo: the forest's value with the grid cell around the query, and a
 * caller's memory of cells met before (a simulation's operating point). */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "err.h"
#include "num.h"
#include "rf.h"
#include "rfint.h"

static int cell_box(const struct rf_model *m, const double *x, double *lo,
    double *hi, uint32_t *k);

void
rf_build_cuts(struct rf_model *m)
{
	if (m->cut != NULL)
		return;
	m->cut = ecalloc(m->p, sizeof(*m->cut));
	m->ncut = ecalloc(m->p, sizeof(*m->ncut));
	rf_collect_cuts(m, m->cut, m->ncut);
}

/* The box of the grid cell holding x, its cell indices into k (when
 * not NULL); 0 when there is no box (no cuts, or a NaN input). */
static int
cell_box(const struct rf_model *m, const double *x, double *lo, double *hi,
    uint32_t *k)
{
	size_t f, i;
	int ok = m->cut != NULL;

	for (f = 0; f < m->p; f++) {
		if (!ok || isnan(x[f])) {
			lo[f] = hi[f] = NUM_NAN;
			ok = 0;
			continue;
		}
		i = rf_lower_bound(m->cut[f], m->ncut[f], x[f]);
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
	cell_box(m, x, lo, hi, NULL);
	return rf_predict(m, x);
}

void
rf_memo_clear(struct rf_memo *c)
{
	size_t i;

	memset(c->key, 0, sizeof(c->key));
	for (i = 0; i < RF_MEMO_SIZE; i++)
		c->val[i] = NUM_NAN;
}

double
rf_predict_memo(const struct rf_model *m, const double *x, double *lo,
    double *hi, struct rf_memo *memo)
{
	uint32_t k[RF_COMPILE_MAXDIM] = { 0 };
	uint64_t h = 0;
	size_t f, slot;

	if (memo == NULL || m->p > RF_COMPILE_MAXDIM ||
	    m->prm.smooth != RF_SMOOTH_NONE || !cell_box(m, x, lo, hi, k))
		return rf_predict_box(m, x, lo, hi);
	for (f = 0; f < m->p; f++)
		h = (h ^ k[f]) * 0x9e3779b97f4a7c15u;
	slot = (size_t)(h >> 51) & (RF_MEMO_SIZE - 1);
	if (!isnan(memo->val[slot]) &&
	    memcmp(memo->key[slot], k, sizeof(k)) == 0)
		return memo->val[slot];
	memcpy(memo->key[slot], k, sizeof(k));
	return memo->val[slot] = rf_predict(m, x);
}
