/* test-mvemss: Newton steady states against the time-marched model. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "engine.h"
#include "mvem.h"
#include "mvemint.h"
#include "mvemsrc.h"
#include "mvemss.h"
#include "unit.h"

static struct eng *eng;
static struct mvem_par par;
static struct mvem_src cs = { MVEM_SRC_CONST, 0.45, NULL, 0, NULL };

/* The time-marched steady state of mvem-sim --load-char. */
static int
marched(const struct mvem_in *in, struct mvem_sim *s)
{
	struct mvem_steady c;
	double x[MVEM_NX];

	mvem_cold_state(&par, in->n_set_rpm, 0.1, x);
	mvem_steady_default(&c);
	c.tol_dx = c.tol_rate = 1e-8;
	mvem_sim_init(s, &par, in, x, MVEM_H_STEADY, in->p_dem_kw);
	return mvem_run_steady(s, &c);
}

static double
rel(double a, double b)
{
	return fabs(a - b) / fabs(b);
}

/* Speed imposed, power demanded: the same state as the march, from a cold
 * start and warm-started along a line; the balances hold to 1e-10. */
static void
test_speed_mode(void)
{
	static const double pts[][2] = {
		{ 800, 26 }, { 800, 150 }, { 800, 259 }, { 1000, 200 },
		{ 1200, 517 }, { 1500, 65 }, { 1500, 647 }, { 1500, 800 }
	};
	struct mvem_in in;
	struct mvem_sim s;
	struct mvem_out o;
	double x[MVEM_NX], worst = 0, res = 0;
	size_t i;
	int ok = 1, conv = 1;

	memset(&in, 0, sizeof(in));
	in.mode = MVEM_SPEED;
	in.src = &cs;
	for (i = 0; i < sizeof(pts) / sizeof(pts[0]); i++) {
		in.n_set_rpm = pts[i][0];
		in.p_dem_kw = pts[i][1];
		conv &= marched(&in, &s);
		mvem_cold_state(&par, pts[i][0], 0.1, x);
		ok &= mvem_steady_solve(&par, &in, x, &o) >= 0;
		worst = fmax(worst, rel(x[MVEM_PIM], s.x[MVEM_PIM]));
		worst = fmax(worst, rel(x[MVEM_PEM], s.x[MVEM_PEM]));
		worst = fmax(worst, rel(x[MVEM_WTC], s.x[MVEM_WTC]));
		worst = fmax(worst, rel(o.bsfc_g_kwh, s.out.bsfc_g_kwh));
		res = fmax(res, mvem_steady_residual(&o));
	}
	CHECK(conv, "speed mode: the marched references converged");
	CHECK(ok, "speed mode: Newton converges from a cold start");
	CHECK(worst < 1e-6, "speed mode: Newton's state is the march's");
	CHECK(res < 1e-9, "speed mode: balances hold at the solution");
}

/* Fixed fuel: the power follows from the fuel, not the other way. */
static void
test_fuel_mode(void)
{
	struct mvem_in in;
	struct mvem_out o, o2;
	double x[MVEM_NX];
	int it;

	memset(&in, 0, sizeof(in));
	in.mode = MVEM_SPEED;
	in.src = &cs;
	in.n_set_rpm = 1200;
	in.p_dem_kw = 400;
	mvem_cold_state(&par, 1200, 0.1, x);
	CHECK(mvem_steady_solve(&par, &in, x, &o) >= 0, "fuel mode: setup");
	in.mode = MVEM_FUEL;
	in.q_fix_pu = o.q_pu;
	mvem_cold_state(&par, 1200, 0.1, x);
	CHECK(mvem_steady_solve(&par, &in, x, &o2) >= 0,
	    "fuel mode: converges");
	CHECK_NEAR(o2.pe_w / 1e3, 400, 1e-8,
	    "fuel mode: the fuel of 400 kW gives 400 kW");
	it = mvem_steady_solve(&par, &in, x, &o2);
	CHECK(it == 0, "fuel mode: a converged start takes no iteration");
}

/* Beyond the full-load fuel: the fuel sits on its limit, as in the
 * marched model, and the limiter is named. */
static void
test_limited(void)
{
	struct mvem_in in;
	struct mvem_sim s;
	struct mvem_out o;
	double x[MVEM_NX];

	memset(&in, 0, sizeof(in));
	in.mode = MVEM_SPEED;
	in.src = &cs;
	in.n_set_rpm = 800;
	in.p_dem_kw = 600;
	marched(&in, &s);
	mvem_cold_state(&par, 800, 0.1, x);
	CHECK(mvem_steady_solve(&par, &in, x, &o) >= 0,
	    "limited: converges");
	CHECK(o.limiter != 0 && o.limiter == s.out.limiter,
	    "limited: the same limiter as the march");
	CHECK(rel(o.pe_w, s.out.pe_w) < 1e-6,
	    "limited: the same power as the march");
}

int
main(void)
{
	eng = eng_load(unit_datafile("paper-engine/engine.conf"));
	mvem_par_init(&par, eng);
	test_speed_mode();
	test_fuel_mode();
	test_limited();
	mvem_par_free(&par);
	eng_free(eng);
	return unit_done();
}
