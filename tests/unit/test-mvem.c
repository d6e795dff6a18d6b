/* test-mvem: physics of the engine model: balances, BSFC, step, transients. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include "mvem.h"
#include "mvemint.h"
#include "mvemsrc.h"
#include "num.h"
#include "unit.h"

static struct eng *eng;
static struct mvem_par par;
static struct mvem_src cs = { MVEM_SRC_CONST, 0.45, NULL, 0, NULL };

/* Steady state with the speed imposed at (n, pe) from a cold start. */
static int
steady_point(double n_rpm, double pe_kw, double h, struct mvem_sim *s)
{
	struct mvem_in in;
	struct mvem_steady c;
	double x[MVEM_NX];

	memset(&in, 0, sizeof(in));
	in.mode = MVEM_SPEED;
	in.n_set_rpm = n_rpm;
	in.p_dem_kw = pe_kw;
	in.src = &cs;
	mvem_cold_state(&par, n_rpm, 0.1, x);
	mvem_steady_default(&c);
	/* tighter than the default window criterion, whose rate bound on
	 * the turbocharger leaves J w dw/dt of the compressor's power
	 * unbalanced (1e-3 of it at light load with the fitted inertia) */
	c.tol_dx = c.tol_rate = 1e-8;
	mvem_sim_init(s, &par, &in, x, h, pe_kw);
	return mvem_run_steady(s, &c);
}

/* Mass, power and BSFC balances at steady points over the map. */
static void
test_balances(void)
{
	static const double pts[][2] = {
		{ 800, 26 }, { 800, 259 }, { 1000, 200 }, { 1200, 517 },
		{ 1500, 65 }, { 1500, 647 }, { 1500, 800 }
	};
	struct mvem_sim s;
	const struct mvem_out *o = &s.out;
	double worst_m = 0, worst_t = 0, worst_p = 0, worst_b = 0, worst_pe = 0;
	size_t i;
	int conv = 1;

	for (i = 0; i < sizeof(pts) / sizeof(pts[0]); i++) {
		conv &= steady_point(pts[i][0], pts[i][1], MVEM_H_STEADY, &s);
		worst_m = fmax(worst_m, fabs(o->w_c - o->w_e) / o->w_e);
		worst_t = fmax(worst_t, fabs(o->w_e + o->mf_kg_s - o->w_t -
		    o->w_wg) / (o->w_t + o->w_wg));
		worst_p = fmax(worst_p, fabs(o->p_t_w - o->p_c_w) / o->p_c_w);
		worst_b = fmax(worst_b, fabs(3.6e6 * o->mf_kg_s /
		    (o->pe_w / 1e3) - o->bsfc_g_kwh) / o->bsfc_g_kwh);
		worst_pe = fmax(worst_pe, fabs(o->pe_w / 1e3 - pts[i][1]) /
		    pts[i][1]);
	}
	CHECK(conv, "steady: every point converged");
	CHECK(worst_m < 1e-5, "steady: compressor flow = cylinder air flow");
	CHECK(worst_t < 1e-5, "steady: turbine flow = air + fuel");
	CHECK(worst_p < 1e-4, "steady: compressor power = turbine power");
	CHECK(worst_b < 1e-12, "steady: BSFC = fuel flow / brake power");
	CHECK(worst_pe < 1e-5, "steady: brake power = demanded power");
	/* const eta: BSFC is Eq. 4 solved for it */
	CHECK_NEAR(o->bsfc_g_kwh, eng_bsfc(eng, 1500, 800, 0.45), 1e-6,
	    "steady: BSFC = eng_bsfc(eta_i) with a constant eta_i");
}

/* Halving the steady-sweep step changes steady values by < 1e-5. */
static void
test_step_halving(void)
{
	struct mvem_sim a, b;
	double d = 0;
	int i;

	steady_point(1200, 300, MVEM_H_STEADY, &a);
	steady_point(1200, 300, MVEM_H_STEADY / 2, &b);
	for (i = 1; i < MVEM_NX; i++)
		d = fmax(d, fabs(a.x[i] - b.x[i]) / fabs(b.x[i]));
	d = fmax(d, fabs(a.out.bsfc_g_kwh - b.out.bsfc_g_kwh) /
	    b.out.bsfc_g_kwh);
	d = fmax(d, fabs(a.out.t_em - b.out.t_em) / b.out.t_em);
	CHECK(d < 1e-5, "step halving: steady values change < 1e-5");
}

/* Free crank from a steady 1500 r/min, 50 % torque point. */
static void
free_start(struct mvem_sim *s, enum mvem_load load, double val)
{
	struct mvem_in in;
	struct mvem_steady c;
	double x[MVEM_NX];

	memset(&in, 0, sizeof(in));
	in.mode = MVEM_FREE;
	in.n_set_rpm = 1500;
	in.load = load;
	in.load_val = val;
	in.src = &cs;
	mvem_cold_state(&par, 1500, 0.5, x);
	mvem_steady_default(&c);
	mvem_sim_init(s, &par, &in, x, MVEM_H_DEFAULT, 0);
	mvem_run_steady(s, &c);
}

/* Zero fuel: crank and turbocharger decelerate monotonically. */
static void
test_zero_fuel(void)
{
	struct mvem_sim s;
	double we, wtc;
	int i, mono_e = 1, mono_tc = 1;

	free_start(&s, MVEM_LOAD_TORQUE, 2000);
	CHECK(fabs(s.x[MVEM_WE] * 30 / NUM_PI - 1500) < 0.5,
	    "governor: steady at the set point");
	s.in.fuel_cut = 1;
	s.in.load_val = 0;	/* friction alone brakes the crank */
	for (i = 0; i < 600; i++) {	/* 3 s */
		we = s.x[MVEM_WE];
		wtc = s.x[MVEM_WTC];
		if (mvem_step(&s) != NULL)
			break;
		mono_e &= s.x[MVEM_WE] < we;
		mono_tc &= s.x[MVEM_WTC] < wtc;
	}
	CHECK(i == 600, "zero fuel: stays in the domain for 3 s");
	CHECK(mono_e, "zero fuel: crank speed falls monotonically");
	CHECK(mono_tc, "zero fuel: turbocharger speed falls monotonically");
}

/*
 * A 10 % generator load step is held within the speed band of IACS UR M3
 * and ISO 8528-5: a momentary dip under 10 %, back within 1 % in 5 s.
 */
static void
test_generator_step(void)
{
	struct mvem_sim s;
	double n, nmin = 1e9, nmax = 0, t_out = 0, p_el = 0.5 * 647 * 0.95;
	int i;

	free_start(&s, MVEM_LOAD_GENERATOR, p_el);
	s.t_s = 0;
	s.in.load_val = p_el + 0.1 * 647 * 0.95;
	for (i = 0; i < 2000; i++) {	/* 10 s */
		mvem_step(&s);
		n = s.x[MVEM_WE] * 30 / NUM_PI;
		nmin = fmin(nmin, n);
		nmax = fmax(nmax, n);
		if (fabs(n - 1500) > 0.01 * 1500)
			t_out = s.t_s;
	}
	CHECK(nmin > 0.9 * 1500 && nmax < 1.1 * 1500,
	    "generator 10 % step: speed within +-10 %");
	CHECK(t_out < 5, "generator 10 % step: back within 1 % in 5 s");
	CHECK(fabs(n - 1500) < 0.5,
	    "generator 10 % step: isochronous after 10 s");
	CHECK(nmin < 1500 - 1, "generator 10 % step: the speed dips");
}

/*
 * The default transient step against a 0.5 ms reference on a propeller
 * run-up from idle through the smoke limiter: the same curve to 2e-3.
 */
static void
test_transient_step(void)
{
	struct mvem_sim a, b;
	struct mvem_in in;
	struct mvem_steady c;
	double x[MVEM_NX], d = 0;
	int i, k, m = (int)(MVEM_H_DEFAULT / 0.0005 + 0.5);

	memset(&in, 0, sizeof(in));
	in.mode = MVEM_FREE;
	in.n_set_rpm = 900;
	in.load = MVEM_LOAD_PROPELLER;
	in.load_val = 1;
	in.src = &cs;
	mvem_cold_state(&par, 900, 0.3, x);
	mvem_steady_default(&c);
	mvem_sim_init(&a, &par, &in, x, MVEM_H_DEFAULT, 0);
	mvem_run_steady(&a, &c);
	in.n_set_rpm = 1500;
	memcpy(x, a.x, sizeof(x));
	mvem_sim_init(&b, &par, &in, x, 0.0005, 0);
	mvem_sim_init(&a, &par, &in, x, MVEM_H_DEFAULT, 0);
	for (i = 0; i < 1600; i++) {	/* 8 s */
		mvem_step(&a);
		for (k = 0; k < m; k++)
			mvem_step(&b);
		for (k = 0; k < MVEM_XI; k++)
			d = fmax(d, fabs(a.x[k] - b.x[k]) / fabs(b.x[k]));
	}
	CHECK(a.x[MVEM_WE] * 30 / NUM_PI > 1490,
	    "transient step: the run-up reaches 1500 r/min");
	printf("# transient step: largest relative difference %g\n", d);
	CHECK(d < 2e-3, "transient step: default step within 2e-3 of 0.5 ms");
}

/* A state outside the domain is reported with the time and the state. */
static void
test_domain(void)
{
	struct mvem_sim s;
	const char *bad;
	char msg[400];

	free_start(&s, MVEM_LOAD_TORQUE, 2000);
	s.x[MVEM_PIM] = 0.05e5;
	s.t_s = 2.5;
	bad = mvem_step(&s);
	CHECK(bad != NULL && strstr(bad, "below 0.2 bar") != NULL,
	    "domain: a manifold pressure below 0.2 bar is caught");
	mvem_state_text(&s, "stall", msg, sizeof(msg));
	CHECK(strncmp(msg, "t = 2.505 s: stall (n = ", 24) == 0 &&
	    strstr(msg, "p_im = ") != NULL && strstr(msg, "x_I = ") != NULL,
	    "domain: the message names the time and the state");
	s.x[MVEM_WTC] = NUM_NAN;
	CHECK(mvem_step(&s) != NULL, "domain: a NaN state is caught");
}

/* The exhaust-temperature limiter holds T_em at its threshold. */
static void
test_tem_limiter(void)
{
	struct mvem_par lp = par;
	struct mvem_in in;
	struct mvem_out o;
	double x[MVEM_NX], dx[MVEM_NX];

	memset(&in, 0, sizeof(in));
	in.mode = MVEM_SPEED;
	in.n_set_rpm = 800;
	in.src = &cs;
	mvem_cold_state(&par, 800, 0.9, x);
	x[MVEM_PIM] = 1.2e5;
	mvem_deriv(&par, &in, x, dx, &o);
	CHECK(o.t_em > 873.15, "tem limiter: hot point without the limiter");
	lp.t_em_lim = 873.15;
	mvem_deriv(&lp, &in, x, dx, &o);
	CHECK_NEAR(o.t_em, 873.15, 1e-6, "tem limiter: T_em held at 600 C");
	CHECK(o.limiter & MVEM_LIM_TEM, "tem limiter: flagged");
}

/* (E2) The speed line: continuous with its slope at the peak and where
 * the ellipse turns straight; without a left branch the inverse of the
 * ellipse law the algebraic model takes the flow from. */
static void
test_speed_line(void)
{
	struct mvem_par q = par;
	double wc = 0.8 * par.c_wn, n = 0.8, mmax = mvem_comp_mmax(&par, n);
	double mu_s = par.c_peak0 + par.c_peak1 * (n - 1), ms = mu_s * mmax;
	double h = 1e-7 * mmax, sa, sb, a, b, xe, r, worst = 0;
	int i;

	CHECK(par.c_state && mu_s > 0.1, "speed line: the paper engine's "
	    "lines have a left branch");
	CHECK_NEAR(mvem_comp_pi_line(&par, ms, wc, NULL),
	    mvem_comp_pimax(&par, wc), 1e-12, "speed line: Pi_max at the peak");
	a = mvem_comp_pi_line(&par, ms - h, wc, &sa);
	b = mvem_comp_pi_line(&par, ms + h, wc, &sb);
	CHECK(fabs(a - b) < 1e-9 && sa > 0 && sb < 0 && fabs(sa) < 1e-4 &&
	    fabs(sb) < 1e-4, "speed line: smooth peak, rising left of it");
	xe = ms + 0.95 * (mmax - ms);
	a = mvem_comp_pi_line(&par, xe - h, wc, &sa);
	b = mvem_comp_pi_line(&par, xe + h, wc, &sb);
	CHECK(fabs(a - b) < 4 * h * fabs(sa) && fabs(sa - sb) < 1e-3 * fabs(sa),
	    "speed line: the ellipse turns straight at x = 0.95, C1");
	q.c_peak0 = q.c_peak1 = 0;
	mvem_par_derive(&q);
	CHECK(!q.c_state, "speed line: mu_s 0, no flow state");
	for (i = 32; i < 100; i++) {	/* x = sqrt(1 - r^2) <= 0.95 */
		r = i / 100.0;
		a = mvem_comp_pi_line(&q, mmax * sqrt(1 - r * r), wc, NULL);
		worst = fmax(worst, fabs(a / (r * mvem_comp_pimax(&q, wc)) - 1));
	}
	CHECK(worst < 1e-12, "speed line: mu_s 0 inverts the ellipse law");
}

/* The flow state at the 800 r/min full-load corner: steady on the left
 * branch, on its speed line, and back there after a push. */
static void
test_left_branch(void)
{
	struct mvem_sim s;
	double x[MVEM_NX], n, mu_s;
	int i;

	CHECK(steady_point(800, 259, MVEM_H_STEADY, &s), "left branch: "
	    "800 r/min full load steady");
	n = s.out.n_corr;
	mu_s = par.c_peak0 + par.c_peak1 * (n - 1);
	CHECK(s.out.mu < mu_s, "left branch: 800 r/min full load is left of "
	    "the peak");
	CHECK(fabs(s.out.pi_gap) < 1e-6, "left branch: on its speed line");
	memcpy(x, s.x, sizeof(x));
	s.x[MVEM_WCS] *= 1.05;
	for (i = 0; i < 4000; i++)	/* 40 s: the turbocharger settles */
		if (mvem_step(&s) != NULL)
			break;
	CHECK(i == 4000 && fabs(s.x[MVEM_WCS] / x[MVEM_WCS] - 1) < 1e-5 &&
	    fabs(s.x[MVEM_PIM] / x[MVEM_PIM] - 1) < 1e-5, "left branch: "
	    "a 5 % push on the flow dies out");
}

/* mvem_deriv_inputs after new inputs at the same crank speed gives what
 * mvem_deriv gives, bit for bit: with the crank free (a new load and set
 * point) and with the speed imposed (a new demanded power); so does
 * mvem_deriv_load after a new load alone. */
static void
test_deriv_inputs(void)
{
	struct mvem_sim s;
	struct mvem_in a, b;
	struct mvem_out oa, ob;
	double dxa[MVEM_NX], dxb[MVEM_NX];
	int k, same = 1;

	CHECK(steady_point(1200, 400, MVEM_H_STEADY, &s), "deriv_inputs: "
	    "1200 r/min, 400 kW steady");
	for (k = 0; k < 2; k++) {
		a = b = s.in;
		if (k == 0) {
			a.mode = b.mode = MVEM_FREE;
			a.load = b.load = MVEM_LOAD_GENERATOR;
			a.load_val = 400;
			b.load_val = 450;
			b.n_set_rpm = 1210;
		} else
			b.p_dem_kw = 430;
		CHECK(mvem_same_air(&a, &b), "deriv_inputs: the same air path");
		mvem_deriv(&par, &a, s.x, dxa, &oa);
		mvem_deriv_inputs(&par, &b, s.x, dxa, &oa);
		mvem_deriv(&par, &b, s.x, dxb, &ob);
		same &= memcmp(dxa, dxb, sizeof(dxa)) == 0 &&
		    oa.pe_w == ob.pe_w && oa.t_em == ob.t_em &&
		    oa.w_t == ob.w_t && oa.t_load_nm == ob.t_load_nm &&
		    oa.q_pu == ob.q_pu && oa.limiter == ob.limiter;
	}
	CHECK(same, "deriv_inputs: bit for bit mvem_deriv under the new "
	    "inputs");
	a.n_set_rpm = 1300;
	CHECK(!mvem_same_air(&a, &b), "deriv_inputs: another imposed speed "
	    "is another air path");
	/* a new load alone: only the crank's balance is redone */
	a = b = s.in;
	a.mode = b.mode = MVEM_FREE;
	a.load = b.load = MVEM_LOAD_GENERATOR;
	a.load_val = 400;
	b.load_val = 437.5;
	memset(&oa, 0, sizeof(oa));	/* the padding too, for memcmp */
	memset(&ob, 0, sizeof(ob));
	CHECK(mvem_same_but_load(&a, &b), "deriv_load: only the load moved");
	mvem_deriv(&par, &a, s.x, dxa, &oa);
	mvem_deriv_load(&par, &b, s.x, dxa, &oa);
	mvem_deriv(&par, &b, s.x, dxb, &ob);
	CHECK(memcmp(dxa, dxb, sizeof(dxa)) == 0 &&
	    memcmp(&oa, &ob, sizeof(oa)) == 0, "deriv_load: bit for bit "
	    "mvem_deriv under the new load");
	b.eta_hold += 0.01;
	CHECK(!mvem_same_but_load(&a, &b), "deriv_load: a new eta_i is more "
	    "than the load");
}

/* The wastegate's opening u_wg at boost p_im and imposed speed n. */
static double
wastegate_at(const struct mvem_par *q, const double *x0, double p_im,
    double n)
{
	struct mvem_in in;
	struct mvem_out o;
	double x[MVEM_NX], dx[MVEM_NX];

	memset(&in, 0, sizeof(in));
	in.mode = MVEM_SPEED;
	in.n_set_rpm = n;
	in.p_dem_kw = 600;
	in.src = &cs;
	memcpy(x, x0, sizeof(x));
	x[MVEM_PIM] = p_im;
	mvem_deriv(q, &in, x, dx, &o);
	return o.u_wg;
}

/* wg_fall_kpa (E11): the band does not move up to wg_fall_rpm, moves
 * down by the fall above it, and the opening stays C1 in the speed at
 * both ends of the parabola that brings the fall in. */
static void
test_wastegate_fall(void)
{
	struct mvem_sim s;
	struct mvem_par q = par;
	double p0, nf = 1000, d = 1e-3, u0, ua, ub, sa, sb;
	int same = 1, i;

	CHECK(steady_point(1200, 600, MVEM_H_STEADY, &s), "wastegate fall: "
	    "1200 r/min, 600 kW steady");
	p0 = par.wg_p_open + 0.3 * (par.wg_p_full - par.wg_p_open);
	u0 = wastegate_at(&par, s.x, p0, 1200);
	CHECK(u0 > 0.05 && u0 < 0.95, "wastegate fall: p0 inside the band");
	q.wg_n_fall = nf;
	q.wg_fall = 20;		/* Pa per r/min: 2 kPa per 100 r/min */
	for (i = 0; i <= 10; i++)
		same &= wastegate_at(&q, s.x, p0, 500 + 50 * i) ==
		    wastegate_at(&par, s.x, p0, 500 + 50 * i);
	CHECK(same, "wastegate fall: no change up to wg_fall_rpm");
	CHECK(wastegate_at(&par, s.x, p0, 1800) == u0, "wastegate fall: "
	    "without it, no change with speed");
	/* 250 r/min above: 20 Pa/(r/min) x (250 - 50) = 4 kPa lower, inside
	 * the band (the opening not clamped at 1) */
	ua = wastegate_at(&q, s.x, p0, nf + 250);
	CHECK(ua < 0.99 && ua > u0, "wastegate fall: inside the band");
	CHECK_NEAR(ua, wastegate_at(&par, s.x, p0 + 4e3, nf + 250), 1e-12,
	    "wastegate fall: the band 4 kPa lower 250 r/min above");
	ua = wastegate_at(&q, s.x, p0, nf + 100 - d);
	ub = wastegate_at(&q, s.x, p0, nf + 100 + d);
	sa = (ua - wastegate_at(&q, s.x, p0, nf + 100 - 3 * d)) / (2 * d);
	sb = (wastegate_at(&q, s.x, p0, nf + 100 + 3 * d) - ub) / (2 * d);
	CHECK(fabs(ub - ua) < 4 * d * fabs(sa) && sa > 0 &&
	    fabs(sa - sb) < 1e-2 * sa, "wastegate fall: C1 where the "
	    "parabola ends");
	sb = (wastegate_at(&q, s.x, p0, nf + 2 * d) -
	    wastegate_at(&q, s.x, p0, nf)) / (2 * d);
	CHECK(sb >= 0 && sb < 1e-2 * sa, "wastegate fall: no kink where it "
	    "begins");
}

int
main(void)
{
	eng = eng_load(unit_datafile("paper-engine/engine.conf"));
	mvem_par_init(&par, eng);
	test_balances();
	test_step_halving();
	test_zero_fuel();
	test_generator_step();
	test_transient_step();
	test_domain();
	test_tem_limiter();
	test_speed_line();
	test_left_branch();
	test_deriv_inputs();
	test_wastegate_fall();
	mvem_par_free(&par);
	eng_free(eng);
	return unit_done();
}
