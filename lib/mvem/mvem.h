/* mvem: the mean value engine model: parameters, inputs and derivative. */
#ifndef MVEM_H
#define MVEM_H

#include "engine.h"

struct mvem_src;
struct table;

/*
 * The states (mvem(7), States), SI units: five core states, two optional
 * lags, which stay constant (derivative 0, value unused) when their time
 * constant is 0, and the compressor flow, a state only where the speed
 * lines have a left branch (comp_peak_mu), else unused in the same way.
 */
enum {
	MVEM_WE,	/* crank speed omega_e [rad/s] */
	MVEM_PIM,	/* intake manifold pressure [Pa] */
	MVEM_PEM,	/* exhaust manifold pressure [Pa] */
	MVEM_WTC,	/* turbocharger speed [rad/s] */
	MVEM_XI,	/* governor or fuel-controller integrator [p.u. fuel] */
	MVEM_QACT,	/* optional: fuel actuator output [p.u.] */
	MVEM_TEMD,	/* optional: exhaust gas at the turbine [K] */
	MVEM_WCS,	/* optional: compressor mass flow [kg/s], a state
			   where the speed lines have a left branch */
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

/*
 * Parameters in SI units, derived once from an engine definition.  Each
 * field: its unit, its symbol in mvem(7) with the engine.conf(5) key it
 * comes from, and the equations (E1-E14 of mvem(7)) it enters.  [-] is
 * dimensionless, [p.u.] per unit of the rated injection q_r.
 */
struct mvem_par {
	const struct eng *eng;	/* the definition: friction T_f (E9) */
	/* the engine */
	double z;		/* [-] cylinders z: q_smoke and m_f (E6) */
	double vd_m3;		/* [m^3] swept volume V_d, all cylinders (E4) */
	double hu_j_kg;		/* [J/kg] lower heating value Hu, lhv_kj_kg
				   (E9, E10) */
	double n_r_rpm;		/* [r/min] rated speed n_r, rated_speed_rpm
				   (E4, E6) */
	double p_r_w;		/* [W] rated brake power P_r, rated_power_kw:
				   the fuel controller's scale (E6) */
	double q_r_kg;		/* [kg] rated injection q_r per cylinder and
				   cycle, q_rated_mg: 1 p.u. of fuel (E6) */
	/* ambient and gases */
	double p_amb;		/* [Pa] ambient pressure p_amb (E1) */
	double t_amb;		/* [K] ambient temperature T_amb = T_af at the
				   compressor inlet (E1, E2) */
	double t_cool;		/* [K] coolant temperature T_cool (E3) */
	double eps_af;		/* [-] air filter's relative pressure loss
				   eps_af (E1) */
	double eps_ic;		/* [-] charge-air cooler's relative pressure
				   loss eps_ic (E2) */
	double p_es;		/* [Pa] turbine outlet pressure p_es (E11) */
	double r_a;		/* [J/(kg K)] gas constant of air R_a (E4,
				   E5) */
	double cp_a;		/* [J/(kg K)] heat capacity of air cp_a (E2) */
	double g_a;		/* [-] heat capacity ratio of air gamma_a (E2,
				   E4) */
	double r_e;		/* [J/(kg K)] gas constant of the exhaust R_e
				   (E11, E12) */
	double cp_e;		/* [J/(kg K)] heat capacity of the exhaust
				   cp_e (E10, E11) */
	double g_e;		/* [-] heat capacity ratio of the exhaust
				   gamma_e (E11) */
	double afs;		/* [-] stoichiometric air-fuel ratio AFs,
				   afr_stoich (E6, E7) */
	/* volumes and inertias */
	double v_im;		/* [m^3] intake manifold V_im (E5) */
	double v_em;		/* [m^3] exhaust manifold V_em (E12) */
	double j_e;		/* [kg m^2] crank train and load J_e (E14) */
	double j_tc;		/* [kg m^2] turbocharger J_tc (E13) */
	/* compressor (E2), keys comp_... */
	double c_r;		/* [m] wheel radius R_c: tip speed U */
	double c_psi;		/* [-] head coefficient Psi_max at N = 1: Pi_max
				   (E2) */
	double c_psi1, c_psi2;	/* [-] its slope and curvature over N - 1,
				   comp_psi_n1, comp_psi_n2 (E2) */
	double c_a0, c_a1, c_a2;	/* [kg/s] corrected flow at zero
					   pressure rise over the speed line,
					   m_max = a0 + a1 N + a2 N^2 */
	double c_peak0, c_peak1;	/* [-] the speed line's peak flow over
					   m_max, mu_s = c_peak0 + c_peak1
					   (N - 1), comp_peak_mu, .._n1 */
	double c_left;		/* [-] the left branch's fall to zero flow
				   c_l, comp_left_c */
	double c_tau_r, c_tau_l;	/* [s] time constants of the flow
					   state right and left of the peak,
					   comp_flow_tau_s, comp_left_tau_s */
	int c_state;		/* 1: a left branch, the flow a state (E2) */
	double c_wn;		/* [rad/s] corrected speed of N = 1, w_N */
	double c_tref;		/* [K] reference temperature T_ref */
	double c_pref;		/* [Pa] reference pressure p_ref */
	double c_etamax;	/* [-] peak efficiency eta_c,max */
	double c_muopt;		/* [-] mu (position on the speed line) of
				   peak efficiency, mu_opt */
	double c_nopt;		/* [-] N of peak efficiency, N_opt */
	double c_qmu;		/* [-] efficiency fall-off in mu, q_mu */
	double c_qn;		/* [-] efficiency fall-off in N, q_N */
	struct table *c_flow;	/* supplier map instead of the ellipses:
				   corrected flow [kg/s] over (Pi_c,
				   corrected r/min), comp_flow_map, or NULL */
	struct table *c_eta;	/* and its efficiency [-], comp_eta_map */
	/* cooler and cylinders */
	double cool_eff;	/* [-] cooler effectiveness eps_cool (E3) */
	double ve0, ve1, ve2;	/* [-] volumetric efficiency e0 + e1 nu +
				   e2 nu^2 over nu = n / n_r, ve_e0.. (E4) */
	double rc;		/* [-] compression ratio r_c: residual gas
				   (E4) */
	/* turbine and wastegate (E11), keys turb_..., wg_... */
	double t_area;		/* [m^2] effective area A_t */
	double t_pilin;		/* [-] pressure ratio Pi_lin where the flow
				   law turns linear */
	double t_kexp;		/* [-] exponent K of the flow law sqrt(1 -
				   Pi_t^K), turb_flow_exp (2: the ellipse) */
	double t_r;		/* [m] wheel radius R_t: blade speed ratio */
	double t_etamax;	/* [-] peak efficiency eta_t,max */
	double t_bsropt;	/* [-] blade speed ratio of peak efficiency
				   BSR_opt */
	double t_cm;		/* [-] efficiency fall-off in BSR, c_m */
	double xi_w;		/* [-] fuel energy lost to the walls at rated
				   fuel, xi_w, wall_loss_frac (E10) */
	double xi_q;		/* [1/p.u.] its change with the fuel, the
				   loss xi_w + xi_q (q - 1), wall_loss_load
				   (E10) */
	double wg_area;		/* [m^2] wastegate area A_wg, 0: none */
	double wg_p_open;	/* [Pa] intake pressure where it starts to
				   open, p_open */
	double wg_p_full;	/* [Pa] and where it is fully open, p_full */
	double wg_n_fall;	/* [r/min] speed above which both fall,
				   wg_fall_rpm (E11) */
	double wg_fall;		/* [Pa/(r/min)] how fast they fall,
				   10 x wg_fall_kpa (0: not at all) */
	/* fuel: governor, fuel controller, limiters (E6) */
	const struct eng_curve *qmax;	/* [p.u.] over [r/min]: full-load
					   fuel q_max(n), q_max_curve; owned
					   by eng */
	double lambda_min;	/* [-] smoke limit lambda_min */
	double kp;		/* [p.u. fuel / p.u. speed] governor gain Kp,
				   gov_kp */
	double ti_s;		/* [s] governor integral time Ti, gov_ti_s */
	double droop;		/* [-] governor droop delta, gov_droop */
	double fc_tau_s;	/* [s] fuel controller time constant tau_fc,
				   fuelctl_tau_s (speed imposed) */
	double act_tau_s;	/* [s] fuel actuator lag tau_act,
				   fuel_act_tau_s; 0: off */
	double tem_tau_s;	/* [s] exhaust thermal lag tau_T, t_em_tau_s;
				   0: off (E10, E11) */
	double n_gov_rpm;	/* [r/min] fuel cut with the crank free,
				   overspeed_gov times n_r */
	double n_trip_rpm;	/* [r/min] a scenario stops here,
				   overspeed_trip times n_r */
	double t_em_lim;	/* [K] exhaust temperature limit T_lim,
				   t_em_limit_c; 0: off (E10) */
	/* the load (E14) */
	double prop_k;		/* [N m/(r/min)^2] propeller law k_p,
				   prop_k_nm_rpm2 */
	double gen_eff;		/* [-] alternator efficiency eta_gen */
	/* derived constants (mvem_par_derive), for the hot path */
	double ka;		/* [-] (gamma_a - 1) / gamma_a (E2) */
	double ke;		/* [-] (gamma_e - 1) / gamma_e (E11) */
	double k_head;		/* [s^2/m^2] 1 / (2 cp_a T_ref): Pi_max =
				   (1 + Psi(N) k_head U^2)^(1 / ka) (E2) */
	int pimax_35;		/* 1 / ka is 3.5 (air's 1.4): Pi_max without
				   pow (E2) */
	double sqrt_tref_taf;	/* [-] sqrt(T_ref / T_af): corrected speed
				   and flow (E2) */
	double k_pic;		/* [1/Pa] 1 / ((1 - eps_ic) p_af): Pi_c =
				   p_im k_pic (E1, E2) */
	double k_wc;		/* [-] (p_af / p_ref) sqrt(T_ref / T_af):
				   W_c = m* k_wc (E2) */
	double inv_wn;		/* [s/rad] 1 / w_N (E2) */
	double inv_nr;		/* [min] 1 / n_r (E4) */
	double inv_ga;		/* [-] 1 / gamma_a (E4) */
	double inv_rc1;		/* [-] 1 / (r_c - 1) (E4) */
	double k_we;		/* [kg K min/(Pa s)] V_d / (120 R_a): W_e =
				   eta_v p_im k_we n / T_im (E4) */
	double k_smoke;		/* [s/(kg min)] 120 / (z lambda_min AFs
				   q_r): q_smoke = W_e k_smoke / n (E6) */
	double hu_cpe;		/* [K] Hu / cp_e (E10) */
	double t_flin;		/* [-] the flow function at Pi_lin,
				   sqrt(1 - Pi_lin^K) (E11) */
	double kp_ti;		/* [1/s] Kp / Ti: the integrator's rate (E6) */
	double inv_band;	/* [1/Pa] 1 / (p_full - p_open) (E11) */
	double l_kpic;		/* [-] log k_pic: log Pi_c = log p_im + l_kpic
				   (E2) */
	double l_pes;		/* [-] log p_es [Pa]: log Pi_t (E11) */
	double inv_kwc;		/* [-] 1 / k_wc (E2) */
	double inv_vim, inv_vem;	/* [1/m^3] 1 / V_im, 1 / V_em (E5,
					   E12) */
	double inv_je;		/* [1/(kg m^2)] 1 / J_e (E14) */
	double q_cyc;		/* [kg min] q_r z / 120: m_f = q q_cyc n
				   (E6) */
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

/*
 * (E2) The speed line's pressure ratio at corrected flow m [kg/s] and
 * corrected rotor speed wc [rad/s], and its slope dPi/dm into *slope
 * when slope is not NULL: the ellipse Pi_max sqrt(1 - x^2), x = (m -
 * m_s) / (m_max - m_s), right of the peak m_s = mu_s m_max (straight on
 * from x = 0.95), and 1 + (Pi_max - 1) (1 - c_l (1 - m / m_s)^2) left
 * of it.  Without a left branch (mu_s 0) it is the inverse of the
 * ellipse law that gives the flow.
 */
double mvem_comp_pi_line(const struct mvem_par *p, double m, double wc,
    double *slope);

void mvem_par_free(struct mvem_par *p);

/* Recompute the derived constants of p (ka .. q_cyc) after a change of
 * its parameters (mvem-fit sets them one by one). */
void mvem_par_derive(struct mvem_par *p);

/* Inputs held constant over one integration step (a new field enters
 * mvem_same_in too). */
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
	double pf_t;		/* [Pa] p_em times the turbine's flow
				   function (E11) */
	double dh_t;		/* [-] 1 - Pi_t^((gamma_e - 1) / gamma_e): the
				   isentropic drop over cp_e T_t (E11) */
	double u_wg;		/* [-] wastegate opening, 0 to 1 (E11) */
	double t_t;		/* turbine inlet: t_em, or the lagged T_emd */
	double pi_gap;		/* with a left branch: the speed line's Pi at
				   the flow state minus p_c / p_af, 0 in
				   steady state; else 0 */
	double t_i_nm, t_f_nm, t_e_nm, t_load_nm, pe_w, bsfc_g_kwh;
	int limiter;
};

/*
 * The right-hand side f(x, u) of mvem(7), E1-E14: write the state
 * derivatives into dx and, when o is not NULL, the algebraic variables
 * into o.  Every division, root and power is guarded, so any finite x
 * gives finite results; the caller checks the domain.
 */
void mvem_deriv(const struct mvem_par *p, const struct mvem_in *in,
    const double *x, double *dx, struct mvem_out *o);

/* 1 when inputs a and b give the same crank speed at any state (both
 * with the crank free, or the same imposed speed): the air path (E1-E5)
 * of a state is then the same under both. */
int mvem_same_air(const struct mvem_in *a, const struct mvem_in *b);

/*
 * mvem_deriv at the same x under new inputs in, where dx and o hold
 * mvem_deriv's results at x under inputs that mvem_same_air calls equal
 * to in: the air path (E1-E5: o's compressor, cooler and cylinder air,
 * dx of p_im and W_c; of E11 the turbine's flow law and the wastegate
 * opening) is kept, the rest recomputed; the results are
 * those of mvem_deriv(p, in, x, dx, o).
 */
void mvem_deriv_inputs(const struct mvem_par *p, const struct mvem_in *in,
    const double *x, double *dx, struct mvem_out *o);

/* 1 when inputs a and b are equal in every field (the derivative at a
 * state is then the same under both). */
int mvem_same_in(const struct mvem_in *a, const struct mvem_in *b);

/* 1 when a and b both leave the crank free and differ at most in the
 * load's value (a ramp of the load between two steps): only the load
 * torque (E14) and the crank's derivative differ between them. */
int mvem_same_but_load(const struct mvem_in *a, const struct mvem_in *b);

/*
 * mvem_deriv at the same x under inputs in, where dx and o hold
 * mvem_deriv's results at x under inputs that mvem_same_but_load calls
 * equal to in: only o's load torque and dx of omega_e are recomputed;
 * the results are those of mvem_deriv(p, in, x, dx, o), bit for bit.
 */
void mvem_deriv_load(const struct mvem_par *p, const struct mvem_in *in,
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
