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
 * misses overlap.
 */
void
rf_walk_block(const struct rf_node *tree, const double *x, size_t stride,
    size_t n, double *v, uint32_t *leaf)
{
	uint32_t ix[GROUP];
	size_t i, k;

	for (i = 0; i + GROUP <= n; i += GROUP) {
		const double *xr = x + i * stride;
		int busy;

		for (k = 0; k < GROUP; k++)
			ix[k] = 0;
		do {
			busy = 0;
			for (k = 0; k < GROUP; k++) {
				const struct rf_node *a = tree + ix[k];
				uint32_t go, msk;

				if (a->feat < 0)
					continue;
				busy = 1;
				/* Branch-free: the direction is a coin toss
				 * that a predictor would miss half the time. */
				go = xr[k * stride + (size_t)a->feat] <= a->v;
				msk = 0u - go;
				ix[k] = ((ix[k] + 1) & msk) |
				    ((uint32_t)a->right & ~msk);
			}
		} while (busy);
		for (k = 0; k < GROUP; k++) {
			if (v != NULL)
				v[i + k] = tree[ix[k]].v;
			if (leaf != NULL)
				leaf[i + k] = ix[k];
		}
	}
	for (; i < n; i++) {
		const struct rf_node *nd = rf_walk(tree, x + i * stride);

		if (v != NULL)
			v[i] = nd->v;
		if (leaf != NULL)
			leaf[i] = (uint32_t)(nd - tree);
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
