/* test-engine: engine definition, friction (Eq. 11-13), Eq. 4 by hand. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include "eta.h"
#include "num.h"
#include "unit.h"

/* Crank-angle mean of |Eq. 12| over one revolution, midpoint rule. */
static double
crank_torque_mean(double force, double radius, double ratio)
{
	int i, n = 200000;
	double sum = 0, th;

	for (i = 0; i < n; i++) {
		th = (i + 0.5) * 2 * NUM_PI / n;
		sum += fabs(eng_crank_torque_nm(force, radius, ratio, th));
	}
	return sum / n;
}

static void
test_paper_engine(void)
{
	struct eng *e = eng_load(unit_datafile("paper-engine/engine.conf"));
	double vd = 8 * NUM_PI / 4 * 0.17 * 0.17 * 0.185, pf, eta, area;
	struct eta_row row;

	CHECK_NEAR(e->vd_m3, vd, 1e-15, "swept volume 8 x 170 x 185 mm");
	CHECK_NEAR(e->vd_m3, 0.03359, 1e-4, "about 33.59 L");
	CHECK_NEAR(eng_fmep_mpa(e, 1500), 0.05 + 1.5e-5 * 1500 +
	    3.5e-8 * 1500 * 1500, 1e-15, "Eq. 11 at 1500 r/min");
	pf = 0.15125e6 * vd * 1500 / 120 / 1e3;
	CHECK_NEAR(eng_friction_kw(e, 1500), pf, 1e-13,
	    "Eq. 13: Pf = pf Vd n / 120");
	CHECK_NEAR(eng_friction_torque_nm(e, 1500), 0.15125e6 * vd /
	    (4 * NUM_PI), 1e-13, "cycle-mean friction torque pf Vd / 4 pi");
	/* Eq. 12 with the friction force spread over the four strokes
	 * (F = pf A / 4): its crank-angle mean is pf Vd / (4 pi) per
	 * cylinder, the torque the tools use. */
	area = NUM_PI / 4 * 0.17 * 0.17;
	CHECK_NEAR(8 * crank_torque_mean(0.15125e6 * area / 4, 0.185 / 2, 0.25),
	    eng_friction_torque_nm(e, 1500), 1e-8,
	    "Eq. 12 crank-angle mean equals the cycle-mean torque");
	eta = 3.6e6 * (647 + pf) / (206.5 * 647 * 42000);
	CHECK_NEAR(eng_eta_i(e, 1500, 647, 206.5), eta, 1e-14,
	    "Eq. 4 by hand at rated");
	CHECK_NEAR(eng_eta_i(e, 800, 25.84, 403.65), 3.6e6 * (25.84 +
	    (0.05 + 0.012 + 0.0224) * 1e6 * vd * 800 / 120 / 1e3) /
	    (403.65 * 25.84 * 42000), 1e-14, "Eq. 4 by hand, 800 r/min 10 %");
	CHECK_NEAR(eng_bsfc(e, 1500, 647, eng_eta_i(e, 1500, 647, 206.5)),
	    206.5, 1e-14, "Eq. 4 inverted gives the BSFC back");
	CHECK_NEAR(eng_eta_e(e, 206.5), 3.6e6 / (206.5 * 42000), 1e-15,
	    "eta_e = 3.6e6 / (bsfc Hu)");
	CHECK_NEAR(eng_bmep_bar(e, 647, 1500), 647e3 * 120 / (vd * 1500) /
	    1e5, 1e-13, "BMEP at rated");
	CHECK_NEAR(eng_bmep_bar(e, 647, 1500), 15.4, 0.01, "about 15.4 bar");
	CHECK_NEAR(eng_full_load_kw(e, 1500), 647, 0.002,
	    "full-load curve at rated");
	CHECK(isnan(eng_full_load_kw(e, 700)), "no full load below the curve");
	CHECK(eta_compute(e, 0, 1500, 647, 206.5, &row) == NULL &&
	    fabs(row.eta_m * row.eta_i - row.eta_e) < 1e-15,
	    "eta_e = eta_m eta_i");
	CHECK(eta_compute(e, 0, 1500, -1, 206.5, &row) != NULL,
	    "negative power is impossible");
	CHECK(eta_compute(e, 0, 1500, 647, 0, &row) != NULL,
	    "zero BSFC is impossible");
	CHECK(eta_compute(e, 0, 1500, 647, 50, &row) != NULL,
	    "eta_i above 1 is impossible");
	CHECK(eta_compute(e, 1, 1500, 647, 1.2, &row) != NULL,
	    "inverse: eta_i above 1 is impossible");
	CHECK(eta_compute(e, 0, NUM_NAN, 647, 206.5, &row) == NULL &&
	    isnan(row.eta_i), "missing input gives NaN results");
	CHECK(e->set[ENG_K_q_max_curve] && e->curve[ENG_K_q_max_curve].n == 8,
	    "curve values are read");
	eng_free(e);
}

static void
test_drag_engine(void)
{
	struct eng *e = eng_load(unit_datafile("tno-40t/engine.conf"));

	CHECK(e->friction == ENG_FRICTION_DRAG, "friction = drag");
	CHECK_NEAR(eng_friction_torque_nm(e, 560), 149.208, 1e-12,
	    "drag torque at a table speed");
	CHECK_NEAR(eng_friction_torque_nm(e, 580), (149.208 + 148.245) / 2,
	    1e-12, "drag torque interpolated");
	CHECK_NEAR(eng_fmep_mpa(e, 560), 149.208 * 4 * NUM_PI / 0.010 * 1e-6,
	    1e-12, "FMEP from the drag torque");
	eng_free(e);
}

/* The one full-load curve type of engine.c and bsfc-grid: linear in
 * torque between points, one edge tolerance for speed and power. */
static void
test_full_load(void)
{
	struct eng *e = eng_load(unit_datafile("tno-40t/engine.conf"));
	struct eng_full_load fl = { NULL, NULL, NULL, 0 }, kw = fl, none = fl;
	double t1040 = 1682.412 + 0.4 * (2291.831 - 1682.412), tol, p;

	eng_full_load_copy(&fl, &e->full_load);
	CHECK(fl.n == e->full_load.n && fl.n_rpm[0] == 498 &&
	    fl.torque_nm[0] == 1140.93, "a copy holds every point");
	CHECK(fl.pe_kw[1] == eng_power_kw(1179.168, 560),
	    "a point's power from its torque");
	CHECK_NEAR(eng_full_load_at_kw(&fl, 1040), eng_power_kw(t1040, 1040),
	    1e-14, "torque, not power, is linear between two points");
	CHECK(eng_full_load_at_kw(&fl, 1040) < 176.182 + 0.4 * (264.0 -
	    176.182) - 1, "hence below the power chord there");
	CHECK(eng_full_load_kw(e, 1040) == eng_full_load_at_kw(&fl, 1040),
	    "eng_full_load_kw reads the definition's curve");
	tol = 2000 * ENG_FULL_LOAD_TOL;
	CHECK(eng_full_load_at_kw(&fl, 2000 + tol / 2) ==
	    eng_power_kw(1471.2, 2000 + tol / 2),
	    "a speed within the tolerance past the end is on the curve");
	CHECK(isnan(eng_full_load_at_kw(&fl, 2000 + 2 * tol)) &&
	    isnan(eng_full_load_at_kw(&fl, 498 * (1 - 2 * ENG_FULL_LOAD_TOL))),
	    "further out there is no full load");
	p = eng_full_load_at_kw(&fl, 1200);
	CHECK(p == fl.pe_kw[8] && fl.n_rpm[8] == 1200, "at a point its power");
	CHECK(eng_full_load_inside(&fl, 1200, p * (1 + ENG_FULL_LOAD_TOL / 2),
	    0) && !eng_full_load_inside(&fl, 1200, p *
	    (1 + 2 * ENG_FULL_LOAD_TOL), 0), "inside up to the curve, to the "
	    "tolerance");
	CHECK(eng_full_load_inside(&fl, 1200, 0.1 * p * (1 -
	    ENG_FULL_LOAD_TOL / 2), 0.1) && !eng_full_load_inside(&fl, 1200,
	    0.1 * p * (1 - 2 * ENG_FULL_LOAD_TOL), 0.1) &&
	    !eng_full_load_inside(&fl, 1200, 0, 0),
	    "a minimum load is a lower edge; no power is never inside");
	CHECK(!eng_full_load_inside(&fl, 2100, 1, 0),
	    "beyond the curve's speeds is outside");
	CHECK(eng_full_load_inside(&none, 5000, 1e9, 0) &&
	    !eng_full_load_inside(&none, 5000, 0, 0) &&
	    isnan(eng_full_load_at_kw(&none, 1000)),
	    "no curve: every positive power is inside, no full-load power");
	eng_full_load_add_kw(&kw, 1000, 176.182);
	eng_full_load_add_kw(&kw, 1100, 264);
	CHECK(kw.pe_kw[1] == 264 && kw.torque_nm[1] == eng_torque_nm(264, 1100),
	    "a point given by its power keeps it, its torque worked out");
	eng_full_load_free(&kw);
	CHECK(kw.n == 0 && kw.n_rpm == NULL, "freed and zeroed");
	eng_full_load_free(&fl);
	eng_free(e);
}

int
main(void)
{
	test_paper_engine();
	test_drag_engine();
	test_full_load();
	return unit_done();
}
