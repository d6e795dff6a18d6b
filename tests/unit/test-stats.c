/* test-stats: metrics (Eq. 6-8), sums, interpolation and sorting. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "num.h"
#include "rng.h"
#include "stats.h"
#include "unit.h"

static int dbl_cmp(const void *a, const void *b);
static int sorts_as_qsort(size_t n, int kind, uint64_t seed);
static void test_sort(void);

static int
dbl_cmp(const void *a, const void *b)
{
	double u = *(const double *)a, v = *(const double *)b;

	return (u > v) - (u < v);
}

/* stats_sort of n random values gives qsort's order; kind 0: spread
 * over the whole range of doubles (bit patterns, NaN left out), 1: few
 * distinct values with both zeros, infinities and subnormals.  The
 * zeros' signs must also keep their order (stable). */
static int
sorts_as_qsort(size_t n, int kind, uint64_t seed)
{
	static const double few[] = { 0.0, -0.0, 1.5, -1.5, 4.9e-324,
	    -4.9e-324, HUGE_VAL, -HUGE_VAL, 1e308, 800.24, 2.2250738585072014e-308 };
	double *a = ereallocarray(NULL, n + 1, sizeof(*a));
	double *b = ereallocarray(NULL, n + 1, sizeof(*b));
	char *zs = emalloc(n + 1), *zt = emalloc(n + 1);
	struct rng r;
	size_t i, nz = 0, mz = 0;
	int ok = 1;

	rng_seed(&r, seed, 0);
	for (i = 0; i < n; i++) {
		if (kind == 0) {
			uint64_t u = rng_next(&r);

			memcpy(&a[i], &u, sizeof(a[i]));
			if (isnan(a[i]))
				a[i] = (double)i;
		} else
			a[i] = few[rng_below(&r, sizeof(few) / sizeof(few[0]))];
		if (a[i] == 0)
			zs[nz++] = signbit(a[i]) ? '-' : '+';
	}
	memcpy(b, a, n * sizeof(*a));
	stats_sort(a, n);
	qsort(b, n, sizeof(*b), dbl_cmp);
	for (i = 0; i < n; i++) {
		ok &= a[i] == b[i];
		if (a[i] == 0)
			zt[mz++] = signbit(a[i]) ? '-' : '+';
	}
	ok &= nz == mz && memcmp(zs, zt, nz) == 0;
	free(a);
	free(b);
	free(zs);
	free(zt);
	return ok;
}

static void
test_sort(void)
{
	static const size_t n[] = { 0, 1, 2, 63, 64, 65, 5000, 100000 };
	double x[] = { 3, -0.0, 1, 0.0, -2 };
	size_t i;
	int ok = 1;

	for (i = 0; i < sizeof(n) / sizeof(n[0]); i++)
		ok &= sorts_as_qsort(n[i], 0, i) && sorts_as_qsort(n[i], 1, i);
	CHECK(ok, "sort: qsort's order on random bits and on repeated "
	    "specials, zeros' signs in their order, 0 to 100,000 values");
	stats_sort(x, 5);
	CHECK(x[0] == -2 && signbit(x[1]) && x[2] == 0 && !signbit(x[2]) &&
	    x[3] == 1 && x[4] == 3, "sort: a small case by hand");
}

int
main(void)
{
	double h[] = { 1.1, 1.9, 3.2, NUM_NAN }, y[] = { 1, 2, 3, 4 };
	double x[] = { 0, 1, 3 }, f[] = { 10, 20, 0 }, mn, mx;
	struct stats_metrics m;
	struct stats_sum s = { 0, 0 };
	int i;

	stats_metrics(h, y, 4, &m);
	CHECK(m.n == 3, "metrics skip NaN pairs");
	CHECK_NEAR(m.mse, (0.01 + 0.01 + 0.04) / 3, 1e-15, "MSE by hand");
	CHECK(stats_mse(h, y, 4) == m.mse, "stats_mse is the mse of stats_metrics");
	CHECK_NEAR(m.rmse, sqrt(0.06 / 3), 1e-15, "RMSE (Eq. 6) by hand");
	CHECK_NEAR(m.r2, 1 - 0.06 / 2, 1e-15, "R2 (Eq. 7) by hand");
	CHECK_NEAR(m.mae, 0.4 / 3, 1e-15, "MAE by hand");
	CHECK_NEAR(m.rel_mae, (0.1 + 0.05 + 0.2 / 3) / 3, 1e-15,
	    "relative MAE (Eq. 8) by hand");
	stats_metrics(h, y, 0, &m);
	CHECK(m.n == 0 && isnan(m.rmse), "no pairs gives NaN");
	for (i = 0; i < 10; i++)
		stats_sum_add(&s, 0.1);
	stats_sum_add(&s, 1e100);
	stats_sum_add(&s, -1e100);
	CHECK(stats_sum_get(&s) == 1.0, "compensated sum is exact here");
	CHECK(stats_interp(x, f, 3, 0.5) == 15, "interp inside");
	CHECK(stats_interp(x, f, 3, 2) == 10, "interp second interval");
	CHECK(stats_interp(x, f, 3, -1) == 10, "interp clamps low");
	CHECK(stats_interp(x, f, 3, 9) == 0, "interp clamps high");
	CHECK(stats_interp(x, f, 1, 9) == 10, "interp single point");
	CHECK(stats_bracket(x, 3, 1) == 1 && stats_bracket(x, 3, 3) == 1,
	    "bracket ends");
	stats_minmax(h, 4, &mn, &mx);
	CHECK(mn == 1.1 && mx == 3.2, "minmax skips NaN");
	CHECK(stats_clamp(5, 0, 1) == 1 && stats_clamp(-5, 0, 1) == 0,
	    "clamp");
	test_sort();
	return unit_done();
}
