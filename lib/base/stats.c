/* stats: small numerical helpers: sums, error metrics, interpolation,
 * sorting. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"

#include "num.h"
#include "stats.h"

void
stats_sum_add(struct stats_sum *s, double x)
{
	double t = s->sum + x;

	if (fabs(s->sum) >= fabs(x))
		s->c += (s->sum - t) + x;
	else
		s->c += (x - t) + s->sum;
	s->sum = t;
}

double
stats_sum_get(const struct stats_sum *s)
{
	return s->sum + s->c;
}

void
stats_metrics(const double *h, const double *y, size_t n,
    struct stats_metrics *m)
{
	struct stats_sum sy = { 0, 0 }, sse = { 0, 0 }, sst = { 0, 0 };
	struct stats_sum sae = { 0, 0 }, srel = { 0, 0 };
	double mean, d;
	size_t i, k = 0;

	for (i = 0; i < n; i++)
		if (!isnan(h[i]) && !isnan(y[i])) {
			stats_sum_add(&sy, y[i]);
			k++;
		}
	m->n = k;
	if (k == 0) {
		m->mse = m->rmse = m->r2 = m->mae = m->rel_mae = NUM_NAN;
		return;
	}
	mean = stats_sum_get(&sy) / (double)k;
	for (i = 0; i < n; i++) {
		if (isnan(h[i]) || isnan(y[i]))
			continue;
		d = h[i] - y[i];
		stats_sum_add(&sse, d * d);
		stats_sum_add(&sst, (y[i] - mean) * (y[i] - mean));
		stats_sum_add(&sae, fabs(d));
		stats_sum_add(&srel, fabs(1 - h[i] / y[i]));
	}
	m->mse = stats_sum_get(&sse) / (double)k;
	m->rmse = sqrt(m->mse);
	m->r2 = stats_sum_get(&sst) > 0 ?
	    1 - stats_sum_get(&sse) / stats_sum_get(&sst) : (double)NAN;
	m->mae = stats_sum_get(&sae) / (double)k;
	m->rel_mae = stats_sum_get(&srel) / (double)k;
}

double
stats_mse(const double *h, const double *y, size_t n)
{
	struct stats_sum sse = { 0, 0 };
	double d;
	size_t i, k = 0;

	for (i = 0; i < n; i++) {
		if (isnan(h[i]) || isnan(y[i]))
			continue;
		d = h[i] - y[i];
		stats_sum_add(&sse, d * d);
		k++;
	}
	return k > 0 ? stats_sum_get(&sse) / (double)k : (double)NAN;
}

void
stats_minmax(const double *x, size_t n, double *min, double *max)
{
	size_t i;

	*min = *max = NUM_NAN;
	for (i = 0; i < n; i++) {
		if (isnan(x[i]))
			continue;
		if (isnan(*min) || x[i] < *min)
			*min = x[i];
		if (isnan(*max) || x[i] > *max)
			*max = x[i];
	}
}

double
stats_clamp(double x, double lo, double hi)
{
	return x < lo ? lo : x > hi ? hi : x;
}

/* Digits of stats_sort: 11 bits, 6 passes over 64-bit keys. */
#define SORT_BITS 11
#define SORT_MASK (((uint64_t)1 << SORT_BITS) - 1)
/* Below this many values insertion sort is faster than the passes. */
#define SORT_SMALL 64

static uint64_t sort_key(double x);
static void insertion_sort(double *x, size_t n);

/* The bits of x as an unsigned key in the order of the doubles: the
 * sign bit flipped for positives, all bits for negatives; -0 as +0. */
static uint64_t
sort_key(double x)
{
	uint64_t u;

	if (x == 0)
		x = 0;	/* -0 sorts as +0 */
	memcpy(&u, &x, sizeof(u));
	return u >> 63 ? ~u : u | (uint64_t)1 << 63;
}

static void
insertion_sort(double *x, size_t n)
{
	size_t i, j;

	for (i = 1; i < n; i++) {
		double v = x[i];

		for (j = i; j > 0 && x[j - 1] > v; j--)
			x[j] = x[j - 1];
		x[j] = v;
	}
}

void
stats_sort(double *x, size_t n)
{
	size_t cnt[(size_t)1 << SORT_BITS], i, d, sh;
	double *tmp, *src = x, *dst;

	if (n < SORT_SMALL) {
		insertion_sort(x, n);
		return;
	}
	tmp = ereallocarray(NULL, n, sizeof(*tmp));
	dst = tmp;
	for (sh = 0; sh < 64; sh += SORT_BITS) {
		size_t sum = 0;

		memset(cnt, 0, sizeof(cnt));
		for (i = 0; i < n; i++)
			cnt[(sort_key(src[i]) >> sh) & SORT_MASK]++;
		if (cnt[(sort_key(src[0]) >> sh) & SORT_MASK] == n)
			continue;	/* a digit all share */
		for (d = 0; d <= SORT_MASK; d++) {
			size_t c = cnt[d];

			cnt[d] = sum;
			sum += c;
		}
		for (i = 0; i < n; i++)
			dst[cnt[(sort_key(src[i]) >> sh) & SORT_MASK]++] =
			    src[i];
		dst = src;
		src = dst == x ? tmp : x;
	}
	if (src != x)
		memcpy(x, src, n * sizeof(*x));
	free(tmp);
}
