/* rf: the forest's queries: prediction, spread, quantiles, metadata. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "rf.h"
#include "rfint.h"
#include "rng.h"

/* Rows per block in rf_predict_rows: a tree's top stays in cache. */
#define BLOCK 256

struct qent {
	double y, w;
	uint32_t row;
};

static int any_nan(const struct rf_model *m, const double *x);
static int qent_cmp(const void *a, const void *b);

void
rf_params_default(struct rf_params *p)
{
	memset(p, 0, sizeof(*p));
	p->ntrees = 100;
	p->mtry = 0;
	p->minleaf = 1;
	p->leaf_rows = 0;
	p->max_depth = 0;
	p->mse_stop = 0;
	p->sample_fraction = 1;
	p->replace = 1;
	p->normalize = 1;
	p->seed = RNG_DEFAULT_SEED;
	p->nthreads = 1;
	p->importance = 1;
}

size_t
rf_mtry(const struct rf_params *prm, size_t p)
{
	if (prm->mtry > 0)
		return prm->mtry;
	return p / 3 > 1 ? p / 3 : 1;
}

const char *
rf_leafrule_name(int leaf_rows)
{
	return leaf_rows ? "rows" : "draws";
}

double
rf_leaf_value(const struct rf_leafrow *e, size_t k, const double *y)
{
	double sw = 0, swy = 0, y0 = y[e[0].row];
	size_t i;
	int same = 1;

	for (i = 0; i < k; i++) {
		double yi = y[e[i].row];

		same &= yi == y0;
		sw += e[i].count;
		swy += e[i].count * yi;
	}
	return same ? y0 : swy / sw;
}

const struct rf_node *
rf_walk(const struct rf_node *tree, const double *x)
{
	const struct rf_node *nd = tree;

	while (nd->feat >= 0)
		nd = x[nd->feat] <= nd->v ? nd + 1 : tree + nd->right;
	return nd;
}

void
rf_finish(struct rf_model *m)
{
	size_t t, i;

	free(m->inv);
	m->inv = ereallocarray(NULL, m->ntrees, sizeof(*m->inv));
	m->maxleaf_sum = 0;
	for (t = 0; t < m->ntrees; t++) {
		size_t big = 0;

		m->inv[t] = 1.0 / (double)(t + 1);
		for (i = 0; i < m->tree[t].nnodes; i++)
			if (m->tree[t].node[i].feat < 0 &&
			    (size_t)-m->tree[t].node[i].feat > big)
				big = (size_t)-m->tree[t].node[i].feat;
		m->maxleaf_sum += big;
	}
}

static int
any_nan(const struct rf_model *m, const double *x)
{
	size_t i;

	for (i = 0; i < m->p; i++)
		if (isnan(x[i]))
			return 1;
	return 0;
}

double
rf_predict(const struct rf_model *m, const double *x)
{
	double mean = 0;
	size_t t;

	if (any_nan(m, x))
		return NAN;
	if (m->table != NULL)
		return rf_table_lookup(m->table, x);
	for (t = 0; t < m->ntrees; t++) {
		double v = rf_walk(m->tree[t].node, x)->v;

		mean += (v - mean) * m->inv[t];
	}
	return mean;
}

void
rf_predict_rows(const struct rf_model *m, const double *x, size_t n,
    double *out)
{
	size_t b, i, t, p = m->p;

	if (m->table != NULL || m->ntrees == 0) {
		for (i = 0; i < n; i++)
			out[i] = rf_predict(m, x + i * p);
		return;
	}
	for (b = 0; b < n; b += BLOCK) {
		size_t e = b + BLOCK < n ? b + BLOCK : n;

		for (i = b; i < e; i++)
			out[i] = 0;
		for (t = 0; t < m->ntrees; t++) {
			const struct rf_node *tree = m->tree[t].node;
			double inv = m->inv[t];

			for (i = b; i < e; i++) {
				double v = rf_walk(tree, x + i * p)->v;

				out[i] += (v - out[i]) * inv;
			}
		}
		for (i = b; i < e; i++)
			if (any_nan(m, x + i * p))
				out[i] = NAN;
	}
}

double
rf_spread(const struct rf_model *m, const double *x, double *sd)
{
	double mean = 0, m2 = 0;
	size_t t;

	if (any_nan(m, x)) {
		*sd = NAN;
		return NAN;
	}
	for (t = 0; t < m->ntrees; t++) {
		double v = rf_walk(m->tree[t].node, x)->v;
		double d = v - mean;

		mean += d * m->inv[t];
		m2 += d * (v - mean);
	}
	*sd = sqrt(m2 / (double)m->ntrees);
	return mean;
}

size_t
rf_quantile_scratch(const struct rf_model *m)
{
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

	if (any_nan(m, x)) {
		for (k = 0; k < nq; k++)
			out[k] = NAN;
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

void
rf_free(struct rf_model *m)
{
	size_t i;

	if (m == NULL)
		return;
	for (i = 0; i < m->p; i++)
		free(m->names[i]);
	for (i = 0; i < m->nhull; i++)
		free(m->hull[i].pt);
	free(m->hull);
	free(m->names);
	free(m->target);
	free(m->xmin);
	free(m->xmax);
	free(m->y);
	for (i = 0; m->tree != NULL && i < m->ntrees; i++) {
		free(m->tree[i].node);
		free(m->tree[i].leaf);
	}
	free(m->tree);
	free(m->inv);
	rf_table_free(m->table);
	free(m);
}

size_t
rf_ninputs(const struct rf_model *m)
{
	return m->p;
}

const char *
rf_input_name(const struct rf_model *m, size_t i)
{
	return m->names[i];
}

const char *
rf_target_name(const struct rf_model *m)
{
	return m->target;
}

const struct rf_params *
rf_model_params(const struct rf_model *m)
{
	return &m->prm;
}

size_t
rf_ntrees(const struct rf_model *m)
{
	return m->ntrees;
}

size_t
rf_nnodes(const struct rf_model *m)
{
	size_t t, n = 0;

	for (t = 0; t < m->ntrees; t++)
		n += m->tree[t].nnodes;
	return n;
}

double
rf_oob_mse(const struct rf_model *m)
{
	return m->oob_mse;
}

void
rf_input_range(const struct rf_model *m, size_t i, double *min, double *max)
{
	*min = m->xmin[i];
	*max = m->xmax[i];
}

void
rf_target_range(const struct rf_model *m, double *min, double *max)
{
	*min = m->ymin;
	*max = m->ymax;
}

double
rf_tree_predict(const struct rf_model *m, size_t t, const double *x)
{
	return rf_walk(m->tree[t].node, x)->v;
}

long
rf_tree_root(const struct rf_model *m, size_t t, double *threshold)
{
	const struct rf_node *nd = m->tree[t].node;

	*threshold = nd->v;
	return nd->feat >= 0 ? nd->feat : -1;
}
