/* rf: the forest's queries: prediction, spread, metadata. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>

#include "err.h"
#include "num.h"
#include "opt.h"
#include "rf.h"
#include "rfint.h"
#include "rng.h"
#include "thread.h"

/* Rows per block in rf_predict_rows: a tree's top stays in cache. */
#define BLOCK 4096
/* Trees of one rf_predict walked together. */
#define TGROUP 8

static void predict_block(const struct rf_model *m, const double *x,
    const struct rf_rowkey *idx, size_t n, double *xb, double *out);
static int share_run(void *arg);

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

static const char *const split_name[RF_SPLIT_MIXED + 1] = { "best",
    "random", "mixed" };

const char *
rf_split_name(int rule)
{
	return rule >= 0 && rule <= RF_SPLIT_MIXED ? split_name[rule] : "?";
}

int
rf_split_rule(const char *s)
{
	return opt_name_index(s, split_name, RF_SPLIT_MIXED + 1);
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

void
rf_finish(struct rf_model *m)
{
	size_t t;

	free(m->inv);
	m->inv = ereallocarray(NULL, m->ntrees, sizeof(*m->inv));
	m->maxleaf_sum = 0;
	for (t = 0; t < m->ntrees; t++) {
		m->inv[t] = 1.0 / (double)(t + 1);
		m->maxleaf_sum += m->tree[t].maxleaf;
	}
}

int
rf_any_nan(const struct rf_model *m, const double *x)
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

	if (rf_any_nan(m, x))
		return NUM_NAN;
	if (m->table != NULL && m->table->rec > 1)
		return rf_smooth_sums(m, rf_table_cell(m->table, x), x);
	if (m->table != NULL)
		return rf_table_lookup(m->table, x);
	if (m->prm.smooth != RF_SMOOTH_NONE)
		return rf_smooth_predict(m, x);
	/* TGROUP trees walked in lockstep, so that their node loads
	 * overlap; the mean still adds the trees in order */
	for (t = 0; t < m->ntrees; t += TGROUP) {
		const struct rf_node *nd[TGROUP];
		size_t k, g = m->ntrees - t < TGROUP ? m->ntrees - t : TGROUP;
		int busy;

		for (k = 0; k < g; k++)
			nd[k] = m->tree[t + k].node;
		do {
			busy = 0;
			for (k = 0; k < g; k++)
				if (nd[k]->feat >= 0) {
					nd[k] = x[nd[k]->feat] <= nd[k]->v ?
					    nd[k] + 1 : m->tree[t + k].node +
					    nd[k]->right;
					busy = 1;
				}
		} while (busy);
		for (k = 0; k < g; k++)
			mean += (nd[k]->v - mean) * m->inv[t + k];
	}
	return mean;
}

/* Predict rows x[idx[0..n)] (gathered into xb) tree-major. */
static void
predict_block(const struct rf_model *m, const double *x,
    const struct rf_rowkey *idx, size_t n, double *xb, double *out)
{
	double v[BLOCK], mean[BLOCK];
	size_t i, t, p = m->p;

	for (i = 0; i < n; i++) {
		for (t = 0; t < p; t++)
			xb[i * p + t] = x[idx[i].row * p + t];
		mean[i] = 0;
	}
	for (t = 0; t < m->ntrees; t++) {
		double inv = m->inv[t];

		rf_walk_block(m->tree[t].node, xb, p, n, v, NULL);
		for (i = 0; i < n; i++)
			mean[i] += (v[i] - mean[i]) * inv;
	}
	for (i = 0; i < n; i++)
		out[idx[i].row] = rf_any_nan(m, xb + i * p) ? (double)NAN :
		    mean[i];
}

/* The work of rf_predict_rows_mt, which its threads take block by block
 * (a slower core simply takes fewer). */
struct share {
	const struct rf_model *m;
	const double *x;
	const struct rf_rowkey *idx;	/* Z-order, or NULL: row by row */
	size_t n, next;		/* rows; the first row not yet taken */
	double *out;
	mtx_t mu;		/* guards next */
};

static int
share_run(void *arg)
{
	struct share *s = *(struct share **)arg;
	size_t p = s->m->p;
	double *xb = ereallocarray(NULL, BLOCK, p * sizeof(*xb));

	for (;;) {
		size_t b, i, len;

		mtx_lock(&s->mu);
		b = s->next;
		s->next = b < s->n ? b + BLOCK : b;
		mtx_unlock(&s->mu);
		if (b >= s->n)
			break;
		len = b + BLOCK < s->n ? BLOCK : s->n - b;
		if (s->idx != NULL && s->m->prm.smooth != RF_SMOOTH_NONE)
			/* row by row, neighbours in turn (their walks share
			 * the cache) */
			for (i = b; i < b + len; i++)
				s->out[s->idx[i].row] = rf_predict(s->m,
				    s->x + s->idx[i].row * p);
		else if (s->idx != NULL)
			predict_block(s->m, s->x, s->idx + b, len, xb, s->out);
		else
			for (i = b; i < b + len; i++)
				s->out[i] = rf_predict(s->m, s->x + i * p);
	}
	free(xb);
	return 0;
}

void
rf_predict_rows(const struct rf_model *m, const double *x, size_t n,
    double *out)
{
	rf_predict_rows_mt(m, x, n, out, 1);
}

void
rf_predict_rows_mt(const struct rf_model *m, const double *x, size_t n,
    double *out, int nthreads)
{
	struct share sh, *arg[RF_MAXTHREADS];
	struct rf_rowkey *idx = NULL;
	size_t k, nb = (n + BLOCK - 1) / BLOCK, nt;

	/* Visit the rows in Z-order, so that a block's walks share their
	 * paths through each tree and its nodes stay in cache (a compiled
	 * table goes row by row); threads take the blocks in turn, and
	 * every row's result is computed alone, so who took which changes
	 * nothing. */
	if (m->table == NULL && m->ntrees > 0)
		idx = rf_zorder_keys(m, x, n);
	nt = nthreads < 1 ? 1 : nthreads > RF_MAXTHREADS ? RF_MAXTHREADS :
	    (size_t)nthreads;
	if (nt > nb)
		nt = nb > 0 ? nb : 1;
	sh.m = m;
	sh.x = x;
	sh.idx = idx;
	sh.out = out;
	sh.n = n;
	sh.next = 0;
	if (mtx_init(&sh.mu, mtx_plain) != thrd_success)
		die("cannot create a mutex");
	for (k = 0; k < nt; k++)
		arg[k] = &sh;
	thr_run(share_run, arg, sizeof(*arg), nt);
	mtx_destroy(&sh.mu);
	free(idx);
}

double
rf_spread(const struct rf_model *m, const double *x, double *sd)
{
	double mean = 0, m2 = 0;
	size_t t;

	if (rf_any_nan(m, x)) {
		*sd = NUM_NAN;
		return NUM_NAN;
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
	free(m->source);
	free(m->xmin);
	free(m->xmax);
	free(m->y);
	for (i = 0; m->tree != NULL && i < m->ntrees; i++) {
		free(m->tree[i].node);
		free(m->tree[i].leaf);
		if (m->file == NULL) {
			free(m->tree[i].enc);
			free(m->tree[i].venc);
		}
	}
	for (i = 0; m->vals != NULL && i < m->p; i++)
		free(m->vals[i]);
	free(m->vals);
	free(m->nvals);
	free(m->rank);
	free(m->tree);
	free(m->inv);
	rf_table_free(m->table);
	for (i = 0; m->cut != NULL && i < m->p; i++)
		free(m->cut[i]);
	free(m->cut);
	free(m->ncut);
	rf_mom_free(m->mom, m->ntrees);
	free(m->zs);
	free(m->file);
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
