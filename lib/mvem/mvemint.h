/* mvemint: fixed-step RK4 for the engine model, domain checks, steady state. */
#ifndef MVEMINT_H
#define MVEMINT_H

#include "mvem.h"
#include "rf.h"

/*
 * Default steps [s], chosen by accuracy (mvem-sim(1), CAVEATS): for
 * transients, and for steady-state sweeps, whose results are the model's
 * fixed point and within 2e-7 of a 0.5 ms run at this step.
 */
#define MVEM_H_DEFAULT 0.005
#define MVEM_H_STEADY 0.01

/* An integration in progress. */
struct mvem_sim {
	const struct mvem_par *p;
	struct mvem_in in;
	double x[MVEM_NX];
	double t_s, h_s;
	double pe_prev_kw;	/* brake power after the last step (ZOH) */
	double eta_lo[2], eta_hi[2];	/* eta_hold holds in this box of
					   (n_rpm, pe_kw) */
	struct rf_memo memo;		/* forest values of cells met */
	struct mvem_out out;	/* algebraic variables at (t_s, x) */
	double dx[MVEM_NX];	/* derivative at (t_s, x), inputs in_dx */
	struct mvem_in in_dx;
	const char *bad;	/* why the state left the domain, or NULL */
};

/* Start at state x0, time 0, step h_s; evaluates out at x0.  For a
 * power-based source the first held power is in->p_dem_kw in the speed
 * modes, else the brake power at x0 with eta from pe_hint_kw. */
void mvem_sim_init(struct mvem_sim *s, const struct mvem_par *p,
    const struct mvem_in *in, const double *x0, double h_s,
    double pe_hint_kw);

/*
 * One classical RK4 step.  A power-based source (the forest) is
 * evaluated once at the start of the step, with the speed and the brake
 * power of the previous step, and held for all four stages (mvem(7),
 * E8); in MVEM_SPEED mode it reads the demanded power instead.  After the step, omega_e is clamped at 0 and out
 * is evaluated at the new state.  Returns NULL while the state is in the
 * physical domain, else a static message saying what left it.  The step
 * starts from out and dx of the last one (all of them when the inputs
 * are the same, the air path when the crank speed is, mvem_same_air, all
 * but the crank's balance when only the load moved, mvem_same_but_load):
 * change s->x between steps only through mvem_sim_init.
 */
const char *mvem_step(struct mvem_sim *s);

/* Format "t = T s: MSG (n = .. r/min, p_im = .. bar, p_em = .. bar,
 * n_tc = .. r/min, x_I = ..)" into buf of size n. */
void mvem_state_text(const struct mvem_sim *s, const char *msg, char *buf,
    size_t n);

/* The windowed steady-state criterion of mvem(7), Steady states. */
struct mvem_steady {
	double window_s;	/* W: compare the state with W seconds ago */
	double tol_dx;		/* max |x(t) - x(t - W)| / scale */
	double tol_rate;	/* max |dx/dt| / scale [1/s] */
	double t_max_s;		/* time-out */
};

/* Its defaults (mvem(7)): W 3 s, 2e-5, 1e-5 1/s, 200 s. */
void mvem_steady_default(struct mvem_steady *c);

/*
 * Integrate s until the criterion holds at a window boundary (at least
 * one window after the start) or t_max_s passes.  Returns 1 when
 * steady, 0 on a time-out; dies with the time and the state when the
 * solution leaves the domain.
 */
int mvem_run_steady(struct mvem_sim *s, const struct mvem_steady *c);

/* As mvem_run_steady, but 0 (not death) when the solution leaves the
 * domain too. */
int mvem_run_steady_quiet(struct mvem_sim *s, const struct mvem_steady *c);

/*
 * Warm start for a sweep: x = the state on the line through the steady
 * states xa at load a and xb at load b (a < b), at load c (at most 2
 * intervals beyond b), pressures and speeds kept physical; x[MVEM_WE] is
 * left alone.  Only the settling time depends on the start.
 */
void mvem_warm_start(double a, const double *xa, double b,
    const double *xb, double c, double *x);

#endif
