/* test-cmdlogic: the defaults the tools once worked out in cmd/. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bsfc.h"
#include "engine.h"
#include "mvemint.h"
#include "mvemrun.h"
#include "num.h"
#include "unit.h"

/* bsfc-grid's default ranges and propeller constant (bsfc_defaults). */
static void
test_bsfc(void)
{
	struct eng *e = eng_load(unit_datafile("paper-engine/engine.conf"));
	struct bsfc_opts o;
	double pmax = 0, k;
	size_t i;

	memset(&o, 0, sizeof o);
	o.eng = e;
	o.prop_k = NUM_NAN;
	o.mode = BSFC_PROPELLER;
	o.power.from = 100;
	o.power.to = 200;
	o.power.step = 50;
	bsfc_load_full_load(&o, NULL, "n_rpm");
	bsfc_defaults(&o);
	for (i = 0; i < o.full_load.n; i++)
		pmax = fmax(pmax, o.full_load.pe_kw[i]);
	CHECK(o.speed.from == o.full_load.n_rpm[0] &&
	    o.speed.to == o.full_load.n_rpm[o.full_load.n - 1] &&
	    o.speed.step == 10, "speeds: the full-load curve's, by 10 r/min");
	CHECK(o.power.from == 100 && o.power.to == 200 && o.power.step == 50,
	    "a power range given stays");
	k = eng_get(e, ENG_K_rated_power_kw) /
	    pow(eng_get(e, ENG_K_rated_speed_rpm), 3);
	CHECK(o.prop_k == k, "the propeller law through the rated point");
	o.power.step = 0;
	o.prop_k = 1e-7;
	bsfc_defaults(&o);
	CHECK(o.power.step == pmax / 50 && o.power.from == o.power.step &&
	    o.power.to == pmax, "powers: by 1/50 of the most, up to it");
	CHECK(o.prop_k == 1e-7, "a propeller constant given stays");
	eng_full_load_free(&o.full_load);
	eng_free(e);
}

/* mvem-sim's defaults, step per mode and interval check. */
static void
test_mvem(void)
{
	struct mvem_run_opts o;

	mvem_run_defaults(&o);
	CHECK(o.nspeeds == 5 && o.speeds[0] == 800 && o.speeds[4] == 1500 &&
	    o.speed_tol_rpm == 10 && o.interval_s == 0.1 && o.threads == 1 &&
	    o.header == 1 && o.load_dyno == 1 && o.h_s == 0,
	    "the run defaults");
	CHECK(mvem_run_finish(&o, 1) == NULL && o.h_s == MVEM_H_DEFAULT,
	    "a scenario's step");
	o.h_s = 0;
	CHECK(mvem_run_finish(&o, 0) == NULL && o.h_s == MVEM_H_STEADY,
	    "a steady run's step");
	o.h_s = 0.01;
	o.interval_s = 0.015;
	CHECK(mvem_run_finish(&o, 1) != NULL,
	    "an interval of 1.5 steps is refused");
	CHECK(mvem_run_finish(&o, 0) == NULL,
	    "the interval does not matter to a steady run");
	o.interval_s = 0.03;
	CHECK(mvem_run_finish(&o, 1) == NULL, "an interval of 3 steps");
}

int
main(void)
{
	test_bsfc();
	test_mvem();
	return unit_done();
}
