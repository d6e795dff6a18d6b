/* rfwalk: walking the trees: one row, a block of rows, and the Z-order
 * of rows that keeps a block's walks on shared paths. */
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "rf.h"
#include "rfint.h"

/* Walks interleaved by rf_walk_block. */
#define GROUP 8
/* Key bits per pass of the Z-order radix sort. */
#define RADIX_BITS 11
#define RADIX_MASK (((uint64_t)1 << RADIX_BITS) - 1)

static uint64_t spread_bits(uint64_t x, unsigned gap);
static uint64_t morton(const struct rf_model *m, const double *x);
static int key_cmp(const void *a, const void *b);
static void radix_sort(struct rf_rowkey *a, size_t n);

/*
 * Walking a deep tree is a chain of dependent loads that miss the cache,
 * so walk GROUP rows at once: their chains are independent and their
 * misses overlap.  A lane whose row reaches its leaf takes the next row
 * at once, so that no lane idles while the deepest walk of a group ends.
 */
void
rf_walk_block(const struct rf_node *tree, const double *x, size_t stride,
    size_t n, double *v, uint32_t *leaf)
{
	const double *xr[GROUP];
	uint32_t ix[GROUP];
	size_t row[GROUP], next, k, live;

	for (live = 0; live < GROUP && live < n; live++) {
		row[live] = live;
		xr[live] = x + live * stride;
		ix[live] = 0;
	}
	next = live;
	while (live > 0)
		for (k = 0; k < live; k++) {
			const struct rf_node *a = tree + ix[k];
			uint32_t go, msk;

			if (a->feat < 0) {
				if (v != NULL)
					v[row[k]] = a->v;
				if (leaf != NULL)
					leaf[row[k]] = ix[k];
				if (next < n) {
					row[k] = next;
					xr[k] = x + next++ * stride;
					ix[k] = 0;
					continue;
				}
				/* no row left: the last lane takes this one */
				live--;
				row[k] = row[live];
				xr[k] = xr[live];
				ix[k] = ix[live];
				k--;	/* wraps at 0: the loop's k++ undoes it */
				continue;
			}
			/* Branch-free: the direction is a coin toss that a
			 * predictor would miss half the time. */
			go = xr[k][a->feat] <= a->v;
			msk = 0u - go;
			ix[k] = ((ix[k] + 1) & msk) | ((uint32_t)a->right & ~msk);
		}
}

const struct rf_node *
rf_walk(const struct rf_node *tree, const double *x)
{
	const struct rf_node *nd = tree;

	while (nd->feat >= 0)
		nd = x[nd->feat] <= nd->v ? nd + 1 : tree + nd->right;
	return nd;
}

/* Spread the low bits of x so that there is a zero bit between
 * consecutive ones (for 2 inputs) or two (for 3 and 4, within 16 bits). */
static uint64_t
spread_bits(uint64_t x, unsigned gap)
{
	uint64_t r = 0;
	unsigned i;

	for (i = 0; i < 64 / (gap + 1); i++)
		r |= ((x >> i) & 1) << (i * (gap + 1));
	return r;
}

/* Morton (Z-order) key of row x over its first inputs (at most 4),
 * quantised in the training ranges: rows close in input space get close
 * keys. */
static uint64_t
morton(const struct rf_model *m, const double *x)
{
	size_t d = m->p < 4 ? m->p : 4, j;
	unsigned bits = (unsigned)(64 / d);
	uint64_t key = 0, top = ((uint64_t)1 << (bits > 32 ? 32 : bits)) - 1;

	for (j = 0; j < d; j++) {
		double r = m->xmax[j] - m->xmin[j], u;

		u = r > 0 ? (x[j] - m->xmin[j]) / r : 0;
		u = u > 0 ? (u < 1 ? u : 1) : 0;	/* NaN -> 0 */
		key |= spread_bits((uint64_t)(u * (double)top),
		    (unsigned)d - 1) << j;
	}
	return key;
}

static int
key_cmp(const void *a, const void *b)
{
	const struct rf_rowkey *u = a, *v = b;

	if (u->key != v->key)
		return u->key < v->key ? -1 : 1;
	return (u->row > v->row) - (u->row < v->row);
}

/*
 * Sort a[0..n) by key, rows of equal key in their order: an LSD radix
 * sort, RADIX_BITS of the key per pass, skipping a digit that all keys
 * share; small arrays go to qsort (same order: key_cmp breaks ties by
 * row, and the rows come in ascending).
 */
static void
radix_sort(struct rf_rowkey *a, size_t n)
{
	size_t cnt[1 << RADIX_BITS], i, d, sh;
	struct rf_rowkey *tmp, *src = a, *dst;

	if (n < 4096) {
		qsort(a, n, sizeof(*a), key_cmp);
		return;
	}
	tmp = ereallocarray(NULL, n, sizeof(*tmp));
	dst = tmp;
	for (sh = 0; sh < 64; sh += RADIX_BITS) {
		size_t sum = 0;

		memset(cnt, 0, sizeof(cnt));
		for (i = 0; i < n; i++)
			cnt[(src[i].key >> sh) & RADIX_MASK]++;
		if (cnt[(src[0].key >> sh) & RADIX_MASK] == n)
			continue;
		for (d = 0; d <= RADIX_MASK; d++) {
			size_t c = cnt[d];

			cnt[d] = sum;
			sum += c;
		}
		for (i = 0; i < n; i++)
			dst[cnt[(src[i].key >> sh) & RADIX_MASK]++] = src[i];
		dst = src;
		src = dst == a ? tmp : a;
	}
	if (src != a)
		memcpy(a, src, n * sizeof(*a));
	free(tmp);
}

struct rf_rowkey *
rf_zorder_keys(const struct rf_model *m, const double *x, size_t n)
{
	struct rf_rowkey *idx = ereallocarray(NULL, n + 1, sizeof(*idx));
	size_t i;

	for (i = 0; i < n; i++) {
		idx[i].key = morton(m, x + i * m->p);
		idx[i].row = i;
	}
	radix_sort(idx, n);
	return idx;
}

uint32_t *
rf_zorder(const struct rf_model *m, const double *x, size_t n)
{
	struct rf_rowkey *idx = rf_zorder_keys(m, x, n);
	uint32_t *r = ereallocarray(NULL, n + 1, sizeof(*r));
	size_t i;

	for (i = 0; i < n; i++)
		r[i] = (uint32_t)idx[i].row;
	free(idx);
	return r;
}

double
rf_walk_steps(const struct rf_model *m)
{
	size_t t, i, sp, leaves, sum;
	uint32_t *depth;
	double steps = 0;

	for (t = 0; t < m->ntrees; t++) {
		const struct rf_tree *tr = m->tree + t;
		uint32_t d = 0;

		/* pre-order: a split's left child follows at d + 1, its right
		 * one waits on the stack at the same depth */
		depth = ereallocarray(NULL, tr->nnodes + 1, sizeof(*depth));
		sp = leaves = sum = 0;
		for (i = 0; i < tr->nnodes; i++)
			if (tr->node[i].feat >= 0)
				depth[sp++] = ++d;
			else {
				sum += d;
				leaves++;
				d = sp > 0 ? depth[--sp] : 0;
			}
		free(depth);
		steps += leaves > 0 ? (double)sum / (double)leaves : 0;
	}
	return steps;
}
