/* test-stats: metrics (Eq. 6-8), sums and interpolation. */
#include <math.h>
#include <stdio.h>

#include "num.h"
#include "stats.h"
#include "unit.h"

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
	return unit_done();
}
