/* rfcomp: the compiled form: a lookup table over the grid of split thresholds. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "rf.h"
#include "rfint.h"
#include "stats.h"

/* Nodes of a forest from which a refusal is first judged from one tree
 * (bound_refuses): below, sorting all thresholds takes a few ms. */
#define BOUND_NODES ((size_t)1 << 18)

/* Bytes of table cells filled by all trees at a time (rf_compile_work). */
#define TILE_BYTES ((size_t)256 << 10)

/* A node with the box of grid cells that reach it (inclusive ranges). */
struct box {
	size_t node;
	size_t lo[RF_COMPILE_MAXDIM], hi[RF_COMPILE_MAXDIM];
};

static void cuts_of(const struct rf_model *m, size_t t0, size_t t1,
    double **t, size_t *n);
static int table_size(const size_t *nt, size_t p, size_t rec,
    size_t *stride, size_t *cells, size_t *bytes);
static size_t rec_of(const struct rf_model *m);
static int kernel(const struct rf_model *m);
static int bound_refuses(struct rf_model *m, size_t max_bytes,
    size_t max_work);
static int thresholds(struct rf_model *m, struct rf_table *t);
static void keep_cuts(struct rf_model *m, struct rf_table *tb);
static void fill_leaf(struct rf_table *tb, const struct box *b, double v,
    double inv);
static void fill_sums(struct rf_table *tb, const struct box *b,
    const double *s);
static void fill_tree(struct rf_table *tb, const struct rf_model *m,
    size_t t, struct box *stack, size_t lo0, size_t hi0, double *tmp);

/* rf_collect_cuts over the trees [t0, t1) only. */
static void
cuts_of(const struct rf_model *m, size_t t0, size_t t1, double **t,
    size_t *n)
{
	size_t f, k, i;

	memset(n, 0, m->p * sizeof(*n));
	for (k = t0; k < t1; k++)
		for (i = 0; i < m->tree[k].nnodes; i++)
			if (m->tree[k].node[i].feat >= 0)
				n[m->tree[k].node[i].feat]++;
	for (f = 0; f < m->p; f++)
		t[f] = ereallocarray(NULL, n[f] + 1, sizeof(double));
	memset(n, 0, m->p * sizeof(*n));
	for (k = t0; k < t1; k++)
		for (i = 0; i < m->tree[k].nnodes; i++) {
			const struct rf_node *nd = m->tree[k].node + i;

			if (nd->feat >= 0)
				t[nd->feat][n[nd->feat]++] = nd->v;
		}
	for (f = 0; f < m->p; f++) {
		size_t u = 0;

		stats_sort(t[f], n[f]);
		for (i = 0; i < n[f]; i++)
			if (u == 0 || t[f][i] != t[f][u - 1])
				t[f][u++] = t[f][i];
		n[f] = u;
	}
}

void
rf_collect_cuts(const struct rf_model *m, double **t, size_t *n)
{
	cuts_of(m, 0, m->ntrees, t, n);
}

/* The doubles per cell of m's table: 1, or the sums of a local linear
 * or quadratic forest's moments, constant on a cell (every tree's leaf
 * is); 0: m has no table (the weights of a kernel-smoothed forest and
 * the leaves' own fits of a leaf-linear one are not constant on a cell). */
static size_t
rec_of(const struct rf_model *m)
{
	if (m->prm.smooth == RF_SMOOTH_NONE)
		return 1;
	if ((m->prm.smooth != RF_SMOOTH_LINEAR &&
	    m->prm.smooth != RF_SMOOTH_QUADRATIC) || kernel(m) ||
	    m->mom == NULL)
		return 0;
	return m->mom->nrec;
}

/* Whether m's smoothing has a kernel (as rf_kernel). */
static int
kernel(const struct rf_model *m)
{
	size_t f;

	for (f = 0; f < m->p && f < RF_SMOOTH_MAXP; f++)
		if (m->prm.bandwidth[f] > 0)
			return 1;
	return 0;
}

/* The cells and bytes of a table of nt[0..p) thresholds per input and rec
 * doubles per cell, and its strides (when not NULL); 0 when they
 * overflow a size_t. */
static int
table_size(const size_t *nt, size_t p, size_t rec, size_t *stride,
    size_t *cells, size_t *bytes)
{
	size_t f, tbytes = 0;

	*cells = 1;
	for (f = 0; f < p; f++)
		tbytes += nt[f] * sizeof(double);
	for (f = p; f-- > 0;) {
		if (stride != NULL)
			stride[f] = *cells;
		if (*cells > SIZE_MAX / sizeof(double) / (nt[f] + 1))
			return 0;
		*cells *= nt[f] + 1;
	}
	if (*cells > SIZE_MAX / sizeof(double) / rec ||
	    *cells * rec * sizeof(double) > SIZE_MAX - tbytes)
		return 0;
	*bytes = *cells * rec * sizeof(double) + tbytes;
	return 1;
}

/*
 * Whether the table surely exceeds the budget, judged from the largest
 * tree's thresholds alone (the forest has at least as many): on a large
 * forest that spares the sort of every threshold.  A refusal remembers
 * that lower bound of the size in m; it counts as a sort.
 */
static int
bound_refuses(struct rf_model *m, size_t max_bytes, size_t max_work)
{
	double *t[RF_COMPILE_MAXDIM];
	size_t nt[RF_COMPILE_MAXDIM], k, f, big = 0, all = 0, cells, bytes;
	int fits;

	for (k = 0; k < m->ntrees; k++) {
		all += m->tree[k].nnodes;
		if (m->tree[k].nnodes > m->tree[big].nnodes)
			big = k;
	}
	if (all < BOUND_NODES)
		return 0;
	m->table_sorts++;
	cuts_of(m, big, big + 1, t, nt);
	for (f = 0; f < m->p; f++)
		free(t[f]);
	if (!table_size(nt, m->p, rec_of(m), NULL, &cells, &bytes))
		cells = bytes = SIZE_MAX;
	fits = bytes <= max_bytes && cells <= max_work / m->ntrees / rec_of(m);
	if (!fits) {
		m->table_bytes = bytes;
		m->table_cells = cells;
	}
	return !fits;
}

/* The sorted distinct thresholds per input and the table's size, also
 * remembered in m (SIZE_MAX when it overflows); 0 on overflow. */
static int
thresholds(struct rf_model *m, struct rf_table *tb)
{
	m->table_sorts++;
	m->table_bytes = m->table_cells = SIZE_MAX;
	rf_collect_cuts(m, tb->t, tb->nt);
	if (!table_size(tb->nt, m->p, tb->rec, tb->stride, &tb->cells,
	    &tb->bytes))
		return 0;
	m->table_cells = tb->cells;
	m->table_bytes = tb->bytes;
	return 1;
}

/* A refused table's sorted thresholds become m's grid (rf_build_cuts)
 * when it has none: a caller asking for the grid next (mvem-sim) need
 * not sort them again. */
static void
keep_cuts(struct rf_model *m, struct rf_table *tb)
{
	size_t f;

	if (m->cut != NULL)
		return;
	m->cut = ecalloc(m->p, sizeof(*m->cut));
	m->ncut = ecalloc(m->p, sizeof(*m->ncut));
	for (f = 0; f < m->p; f++) {
		m->cut[f] = tb->t[f];
		m->ncut[f] = tb->nt[f];
		tb->t[f] = NULL;
	}
}

size_t
rf_lower_bound(const double *t, size_t n, double x)
{
	size_t lo = 0, hi = n;

	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;

		if (t[mid] < x)
			lo = mid + 1;
		else
			hi = mid;
	}
	return lo;
}

/* Add a leaf's value to the running mean of every cell in its box, in
 * the same arithmetic as rf_predict; the last input's cells are
 * contiguous, so the inner loop is a plain run. */
static void
fill_leaf(struct rf_table *tb, const struct box *b, double v, double inv)
{
	size_t i0, i1, d = tb->dim, last = d - 1, k;
	size_t lo1 = d > 2 ? b->lo[1] : 0, hi1 = d > 2 ? b->hi[1] : 0;

	for (i0 = d > 1 ? b->lo[0] : 0; i0 <= (d > 1 ? b->hi[0] : 0); i0++)
		for (i1 = lo1; i1 <= hi1; i1++) {
			double *c = tb->val + (d > 1 ? i0 * tb->stride[0] : 0) +
			    (d > 2 ? i1 * tb->stride[1] : 0) + b->lo[last];
			size_t n = b->hi[last] - b->lo[last] + 1;

			for (k = 0; k < n; k++)
				c[k] += (v - c[k]) * inv;
		}
}

/* Add a leaf's sums s to every cell in its box, as rf_smooth_predict
 * adds them (in tree order, from 0). */
static void
fill_sums(struct rf_table *tb, const struct box *b, const double *s)
{
	size_t i0, i1, i2, d = tb->dim, k, r = tb->rec;
	size_t lo[RF_COMPILE_MAXDIM] = { 0 }, hi[RF_COMPILE_MAXDIM] = { 0 };

	memcpy(lo, b->lo, d * sizeof(*lo));
	memcpy(hi, b->hi, d * sizeof(*hi));
	for (i0 = lo[0]; i0 <= hi[0]; i0++)
		for (i1 = lo[1]; i1 <= hi[1]; i1++)
			for (i2 = lo[2]; i2 <= hi[2]; i2++) {
				double *c = tb->val + r * (i0 * tb->stride[0] +
				    (d > 1 ? i1 * tb->stride[1] : 0) +
				    (d > 2 ? i2 * tb->stride[2] : 0));

				for (k = 0; k < r; k++)
					c[k] += s[k];
			}
}

/* Tree t's leaves into the cells whose first index is in [lo0, hi0]:
 * its boxes clipped to that slab; tmp: a leaf's sums (rec). */
static void
fill_tree(struct rf_table *tb, const struct rf_model *m, size_t t,
    struct box *stack, size_t lo0, size_t hi0, double *tmp)
{
	const struct rf_tree *tree = m->tree + t;
	size_t sp = 0, f;

	stack[0].node = 0;
	for (f = 0; f < tb->dim; f++) {
		stack[0].lo[f] = 0;
		stack[0].hi[f] = tb->nt[f];
	}
	stack[0].lo[0] = lo0;
	stack[0].hi[0] = hi0;
	sp = 1;
	while (sp > 0) {
		struct box b = stack[--sp];
		const struct rf_node *nd = tree->node + b.node;
		size_t k;

		if (nd->feat < 0 && tb->rec == 1)
			fill_leaf(tb, &b, nd->v, m->inv[t]);
		else if (nd->feat < 0)
			fill_sums(tb, &b, rf_mom_leaf(m, t, nd, tmp));
		if (nd->feat < 0)
			continue;
		f = (size_t)nd->feat;
		k = rf_lower_bound(tb->t[f], tb->nt[f], nd->v);
		if (b.hi[f] > k) {
			stack[sp] = b;
			stack[sp].node = (size_t)nd->right;
			if (stack[sp].lo[f] < k + 1)
				stack[sp].lo[f] = k + 1;
			sp++;
		}
		if (b.lo[f] <= k) {
			stack[sp] = b;
			stack[sp].node = b.node + 1;
			if (stack[sp].hi[f] > k)
				stack[sp].hi[f] = k;
			sp++;
		}
	}
}

int
rf_compile(struct rf_model *m, size_t max_bytes)
{
	return rf_compile_work(m, max_bytes, SIZE_MAX);
}

int
rf_compile_work(struct rf_model *m, size_t max_bytes, size_t max_work)
{
	struct rf_table *tb;
	struct box *stack;
	size_t t, big = 0, slab, i0, rec = rec_of(m);
	double *tmp;

	m->table_tries++;
	rf_table_free(m->table);
	m->table = NULL;
	if (max_bytes == 0 || rf_compile_refusal(m) != NULL)
		return 0;
	/* Once the size (or a bound of it) is known, a refusal costs no
	 * sort. */
	if (m->table_bytes > max_bytes || (m->table_bytes != 0 &&
	    m->table_cells > max_work / m->ntrees / rec) ||
	    bound_refuses(m, max_bytes, max_work))
		return 0;
	tb = ecalloc(1, sizeof(*tb));
	tb->dim = m->p;
	tb->rec = rec;
	if (!thresholds(m, tb) || tb->bytes > max_bytes ||
	    tb->cells > max_work / m->ntrees / rec) {
		keep_cuts(m, tb);
		rf_table_free(tb);
		return 0;
	}
	tb->val = ecalloc(tb->cells, rec * sizeof(double));
	tmp = ereallocarray(NULL, rec, sizeof(*tmp));
	for (t = 0; t < m->ntrees; t++)
		if (m->tree[t].nnodes > big)
			big = m->tree[t].nnodes;
	stack = ereallocarray(NULL, big + 1, sizeof(*stack));
	/* Slab by slab of the first input's cells, each slab small enough to
	 * stay in the cache while every tree adds to it (the whole table,
	 * tree after tree, would come from memory each time); every cell
	 * still takes the trees in order, so the values do not change. */
	slab = TILE_BYTES / sizeof(double) / rec / tb->stride[0];
	slab = slab > 0 ? slab : 1;
	for (i0 = 0; i0 <= tb->nt[0]; i0 += slab) {
		size_t hi0 = tb->nt[0] - i0 < slab ? tb->nt[0] : i0 + slab - 1;

		for (t = 0; t < m->ntrees; t++)
			fill_tree(tb, m, t, stack, i0, hi0, tmp);
	}
	free(stack);
	free(tmp);
	m->table = tb;
	return 1;
}

int
rf_compile_for(struct rf_model *m, size_t max_bytes, size_t rows)
{
	double walk;

	if (m->table != NULL)
		return 1;
	/* a table known too large needs no estimate: the size refuses it */
	if (m->walk_steps == 0 && m->table_bytes <= max_bytes)
		m->walk_steps = rf_walk_steps(m);
	/* a smooth forest's walk also adds every tree's sums */
	walk = (double)rows * (m->walk_steps * RF_STEP_CELLS +
	    (m->prm.smooth != RF_SMOOTH_NONE && rec_of(m) > 0 ?
	    (double)m->ntrees * (double)rec_of(m) : 0));
	if (rf_compile_work(m, max_bytes, walk < 0x1p63 ? (size_t)walk :
	    SIZE_MAX))
		return 1;
	return m->table_bytes > max_bytes || max_bytes == 0 ||
	    rf_compile_refusal(m) != NULL ? -1 : 0;
}

const char *
rf_compile_refusal(const struct rf_model *m)
{
	if (m->p > RF_COMPILE_MAXDIM)
		return "more inputs than a table takes";
	if (m->ntrees == 0)
		return "no trees";
	if (m->prm.smooth == RF_SMOOTH_LEAF)
		return "leaf-linear: each leaf's own fit is not constant on a cell";
	if (m->prm.smooth != RF_SMOOTH_NONE && kernel(m))
		return "kernel-smoothed: its weights are not constant on a cell";
	return rec_of(m) == 0 ? "no moments" : NULL;
}

double *
rf_table_cell(const struct rf_table *tb, const double *x)
{
	size_t f, c = 0;

	for (f = 0; f < tb->dim; f++)
		c += rf_lower_bound(tb->t[f], tb->nt[f], x[f]) * tb->stride[f];
	return tb->val + c * tb->rec;
}

double
rf_table_lookup(const struct rf_table *tb, const double *x)
{
	size_t f, c = 0;

	for (f = 0; f < tb->dim; f++)
		c += rf_lower_bound(tb->t[f], tb->nt[f], x[f]) * tb->stride[f];
	return tb->val[c];
}

size_t
rf_compiled_bytes(const struct rf_model *m)
{
	return m->table != NULL ? m->table->bytes : 0;
}

void
rf_table_free(struct rf_table *tb)
{
	size_t f;

	if (tb == NULL)
		return;
	for (f = 0; f < RF_COMPILE_MAXDIM; f++)
		free(tb->t[f]);
	free(tb->val);
	free(tb);
}
