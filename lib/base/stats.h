/* stats: small numerical helpers: sums, error metrics, interpolation. */
#ifndef STATS_H
#define STATS_H

#include <stddef.h>

/* Error metrics of predictions h against observations y (paper Eq. 6-8). */
struct stats_metrics {
	size_t n;
	double mse;	/* mean of (h - y)^2 */
	double rmse;	/* Eq. 6 */
	double r2;	/* Eq. 7: 1 - SSE/SST; NaN when SST is 0 */
	double mae;	/* mean |h - y| */
	double rel_mae;	/* Eq. 8: mean |1 - h/y| */
};

/*
 * Compute the metrics over the n pairs (h[i], y[i]); pairs where either
 * is NaN are skipped (m->n counts the rest).  With no pair every metric is
 * NaN.
 */
void stats_metrics(const double *h, const double *y, size_t n,
    struct stats_metrics *m);

/* The mse of stats_metrics alone, bit for bit (the same sum in the same
 * order), for callers that need it often (the OOB curve). */
double stats_mse(const double *h, const double *y, size_t n);

/* Kahan-Babuska (Neumaier) compensated running sum. */
struct stats_sum {
	double sum, c;
};

void stats_sum_add(struct stats_sum *s, double x);
double stats_sum_get(const struct stats_sum *s);

/*
 * Linear interpolation in the table (x[i], y[i]), i < n, n >= 1, x
 * strictly increasing; x outside [x[0], x[n-1]] takes the end value
 * (clamped).
 */
static inline double stats_interp(const double *x, const double *y,
    size_t n, double xq);

/* Index i of the interval x[i] <= xq < x[i+1] (0 or n-2 at the ends);
 * n >= 2, x strictly increasing; binary search.  Both inline: the engine
 * model interpolates its full-load fuel at every evaluation. */
static inline size_t stats_bracket(const double *x, size_t n, double xq);

static inline size_t
stats_bracket(const double *x, size_t n, double xq)
{
	size_t lo = 0, hi = n - 1;

	if (xq <= x[0])
		return 0;
	if (xq >= x[n - 1])
		return n - 2;
	while (hi - lo > 1) {
		size_t mid = lo + (hi - lo) / 2;

		if (x[mid] <= xq)
			lo = mid;
		else
			hi = mid;
	}
	return lo;
}

static inline double
stats_interp(const double *x, const double *y, size_t n, double xq)
{
	size_t i;
	double t;

	if (n == 1 || xq <= x[0])
		return y[0];
	if (xq >= x[n - 1])
		return y[n - 1];
	i = stats_bracket(x, n, xq);
	t = (xq - x[i]) / (x[i + 1] - x[i]);
	return y[i] + t * (y[i + 1] - y[i]);
}

/* Minimum and maximum of the non-NaN values of x[0..n); both NaN when
 * there is none. */
void stats_minmax(const double *x, size_t n, double *min, double *max);

/* Clamp x to [lo, hi]. */
double stats_clamp(double x, double lo, double hi);

/*
 * Sort x[0..n) ascending, stably: the order of qsort with a comparison
 * by < and >, where -0 and +0 are equal and keep their order.  x holds
 * no NaN.  An LSD radix sort on the bits (no comparison calls): some
 * 20 times faster than qsort on the 10,000 thresholds of a forest.
 */
void stats_sort(double *x, size_t n);

#endif
