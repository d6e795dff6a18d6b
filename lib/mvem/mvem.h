/* mvem: the mean value engine model: parameters, inputs and derivative. */
#ifndef MVEM_H
#define MVEM_H

#include "engine.h"

struct mvem_src;
struct table;

/*
 * The states (mvem-spec 3.3), SI units: five core states and two
 * optional lags, which stay constant (derivative 0, value unused) when
 * their time constant is 0.
 */
enum {
	MVEM_WE,	/* crank speed omega_e [rad/s] */
	MVEM_PIM,	/* intake manifold pressure [Pa] */
	MVEM_PEM,	/* exhaust manifold pressure [Pa] */
	MVEM_WTC,	/* turbocharger speed [rad/s] */
	MVEM_XI,	/* governor or fuel-controller integrator [p.u. fuel] */
	MVEM_QACT,	/* optional: fuel actuator output [p.u.] */
	MVEM_TEMD,	/* optional: exhaust gas at the turbine [K] */
	MVEM_NX
};

/* How the crank speed and the fuel are set. */
enum mvem_mode {
	MVEM_FREE,	/* crank dynamics (E14), speed governor (E6) */
	MVEM_SPEED,	/* speed imposed; fuel controller holds p_dem_kw */
	MVEM_FUEL	/* speed imposed; fixed fuel q_fix_pu */
};

/* The load on the crank in MVEM_FREE mode (E14). */
enum mvem_load {
	MVEM_LOAD_TORQUE,	/* dyno: load = torque [N m] */
	MVEM_LOAD_POWER,	/* dyno: load = shaft power [kW] */
	MVEM_LOAD_PROPELLER,	/* T = prop_k n^2 times load_val */
	MVEM_LOAD_GENERATOR	/* load = electrical power [kW] */
};

/* Limiter flags (mvem_out.limiter). */
enum {
	MVEM_LIM_QMAX = 1,	/* full-load fuel curve */
	MVEM_LIM_SMOKE = 2,	/* smoke limiter (lambda_min) */
	MVEM_LIM_TEM = 4,	/* exhaust-temperature limiter */
	MVEM_LIM_OVERSPEED = 8	/* governor speed limit: fuel cut */
};

/* Parameters in SI units, derived once from an engine definition. */
struct mvem_par {
	const struct eng *eng;
	double z, vd_m3, hu_j_kg, n_r_rpm, p_r_w, q_r_kg;
	double p_amb, t_amb, t_cool, eps_af, eps_ic, p_es;
	double r_a, cp_a, g_a, r_e, cp_e, g_e, afs;
	double v_im, v_em, j_e, j_tc;
	double c_r, c_psi, c_a0, c_a1, c_a2, c_wn, c_tref, c_pref;
	double c_psi1, c_psi2;	/* Psi_max(N) slope and curvature at N = 1 */
	double c_etamax, c_muopt, c_nopt, c_qmu, c_qn;
	struct table *c_flow, *c_eta;	/* tabulated compressor, or NULL */
	double cool_eff, ve0, ve1, ve2, rc;
	double t_area, t_pilin, t_kexp, t_r, t_etamax, t_bsropt, t_cm, xi_w, xi_q;
	double wg_area, wg_p_open, wg_p_full;
	const struct eng_curve *qmax;
	double lambda_min, kp, ti_s, droop, fc_tau_s;
	double act_tau_s, tem_tau_s;	/* optional lags, 0: off */
	double n_gov_rpm, n_trip_rpm, t_em_lim;	/* t_em_lim 0: off */
	double prop_k, gen_eff;
	/* derived constants */
	double ka, ke, k_head, sqrt_tref_taf;	/* k_head 1/(2 cp_a T_ref) */
	int pimax_35;		/* gamma_air/(gamma_air - 1) is 3.5 */
	double k_pic, k_wc, inv_wn, inv_nr, inv_ga, inv_rc1, k_we, k_smoke;
	double hu_cpe;		/* products, reciprocals of the above */
};

/*
 * Fill p from e; dies (naming the file) when a key mvem-sim needs is
 * missing or a compressor map is damaged.  The curve and the engine stay
 * owned by e; free the maps with mvem_par_free.
 */
void mvem_par_init(struct mvem_par *p, const struct eng *e);

/*
 * (E1) The compressor's zero-flow pressure ratio at the corrected rotor
 * speed wc [rad/s]: (1 + Psi_max(N) U^2 / (2 cp_a T_ref))^(gamma/(gamma-1)),
 * U = comp_r_m wc, N = wc / comp_w_n, and the head coefficient
 * Psi_max(N) = comp_psi_max + comp_psi_n1 (N - 1) + comp_psi_n2 (N - 1)^2.
 */
double mvem_comp_pimax(const struct mvem_par *p, double wc);

/*
 * (E2) The speed line's flow semi-axis m_max(N) = a0 + a1 N + a2 N^2
 * [kg/s, corrected] at corrected speed N, at least 1e-6; above N = 1 (the
 * highest speed fitted) it is held at m_max(1) when it falls there.
 */
double mvem_comp_mmax(const struct mvem_par *p, double n);

void mvem_par_free(struct mvem_par *p);

/* Recompute the derived constants of p (ka .. hu_cpe) after a change of
 * its parameters (mvem-fit sets them one by one). */
void mvem_par_derive(struct mvem_par *p);

/* Inputs held constant over one integration step. */
struct mvem_in {
	enum mvem_mode mode;
	double n_set_rpm;	/* governor set point, or the imposed speed */
	enum mvem_load load;
	double load_val;	/* N m, kW or factor, by load */
	double p_dem_kw;	/* MVEM_SPEED: demanded brake power */
	double q_fix_pu;	/* MVEM_FUEL: fuel in p.u. of q_rated_mg */
	const struct mvem_src *src;	/* efficiency source */
	double eta_hold;	/* eta_i for power-based sources (held) */
	int fuel_cut;		/* 1: no fuel (overspeed trip, tests) */
};

/* The algebraic variables of one evaluation, SI units. */
struct mvem_out {
	double n_rpm, q_pu, mf_kg_s, lambda, eta_i;
	double pi_c, eta_c, mu, n_corr, w_c, t_c, p_c_w, t_im;
	double q_cmd_pu;	/* fuel command (q_pu without actuator lag) */
	double eta_v, w_e, t_em, pi_t, eta_t, bsr, w_t, w_wg, p_t_w;
	double t_t;		/* turbine inlet: t_em, or the lagged T_emd */
	double t_i_nm, t_f_nm, t_e_nm, t_load_nm, pe_w, bsfc_g_kwh;
	int limiter;
};

/*
 * The right-hand side f(x, u) of mvem-spec 3.4 (E1-E14): write the state
 * derivatives into dx and, when o is not NULL, the algebraic variables
 * into o.  Every division, root and power is guarded, so any finite x
 * gives finite results; the caller checks the domain.
 */
void mvem_deriv(const struct mvem_par *p, const struct mvem_in *in,
    const double *x, double *dx, struct mvem_out *o);

/* The turbine's flow function sqrt(1 - Pi^K) (E11) at the pressure ratio
 * pi = p_es / p_em <= turb_pi_lin, K = turb_flow_exp (2 by default). */
double mvem_turb_flow(const struct mvem_par *p, double pi);

/* A cold start state at speed n_rpm: ambient pressures, omega_tc 2000
 * rad/s, integrator and fuel actuator q0_pu, exhaust gas at ambient. */
void mvem_cold_state(const struct mvem_par *p, double n_rpm, double q0_pu,
    double *x);

/* Limiter flags as text: "none", or names joined by '+'
 * ("qmax+smoke"); returns a static string. */
const char *mvem_limiter_name(int limiter);

#endif
