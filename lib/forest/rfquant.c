/* rfquant: the quantile regression forest (Meinshausen 2006). */
#include <math.h>
#include <stdlib.h>

#include "err.h"
#include "num.h"
#include "rf.h"
#include "rfint.h"

/* A training row in x's leaves: its target and weight. */
struct qent {
	double y, w;
	uint32_t row;
};

static int qent_cmp(const void *a, const void *b);

size_t
rf_quantile_scratch(struct rf_model *m)
{
	rf_leaf_rows(m);
	return (m->maxleaf_sum + 1) * sizeof(struct qent);
}

static int
qent_cmp(const void *a, const void *b)
{
	const struct qent *u = a, *v = b;

	if (u->y != v->y)
		return u->y < v->y ? -1 : 1;
	return (u->row > v->row) - (u->row < v->row);
}

void
rf_quantiles(const struct rf_model *m, const double *x, const double *q,
    size_t nq, double *out, void *scratch)
{
	struct qent *e = scratch;
	double cum = 0;
	size_t t, i, k, n = 0;

	if (m->rows_pending)	/* no rows: rf_quantile_scratch first */
		die("rf_quantiles: the leaves' rows are not rebuilt");

	if (rf_any_nan(m, x)) {
		for (k = 0; k < nq; k++)
			out[k] = NUM_NAN;
		return;
	}
	for (t = 0; t < m->ntrees; t++) {
		const struct rf_node *nd = rf_walk(m->tree[t].node,
		    x);
		const struct rf_leafrow *lr = m->tree[t].leaf + nd->right;
		size_t len = (size_t)-nd->feat;
		double sw = 0;

		for (i = 0; i < len; i++)
			sw += lr[i].count;
		for (i = 0; i < len; i++, n++) {
			e[n].y = m->y[lr[i].row];
			e[n].w = lr[i].count / sw / (double)m->ntrees;
			e[n].row = lr[i].row;
		}
	}
	qsort(e, n, sizeof(*e), qent_cmp);
	/* Levels in any order: scan once per level (nq is small). */
	for (k = 0; k < nq; k++) {
		cum = 0;
		for (i = 0; i + 1 < n; i++) {
			cum += e[i].w;
			if (cum >= q[k] * (1 - 1e-12))
				break;
		}
		out[k] = n > 0 ? e[i].y : (double)NAN;
	}
}
