/* mvem: the mean value engine model: parameters, inputs and derivative. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "engine.h"
#include "err.h"
#include "mvem.h"
#include "mvemsrc.h"
#include "num.h"
#include "stats.h"
#include "table.h"

#define RPM(w)	((w) * (30 / NUM_PI))
#define LAMBDA_CAP 12.0		/* lambda without fuel (E7) */
#define P_GUARD 0.3e5		/* pressures in formulas [Pa] (spec 3.9) */

/* Parameters read straight from a key: field, key, factor to SI. */
static const struct {
	size_t off;
	enum eng_key key;
	double scale;
} fields[] = {
	{ offsetof(struct mvem_par, p_amb), ENG_K_p_amb_kpa, 1e3 },
	{ offsetof(struct mvem_par, t_amb), ENG_K_t_amb_k, 1 },
	{ offsetof(struct mvem_par, t_cool), ENG_K_t_cool_k, 1 },
	{ offsetof(struct mvem_par, eps_af), ENG_K_eps_af, 1 },
	{ offsetof(struct mvem_par, eps_ic), ENG_K_eps_ic, 1 },
	{ offsetof(struct mvem_par, p_es), ENG_K_p_es_kpa, 1e3 },
	{ offsetof(struct mvem_par, r_a), ENG_K_r_air_j_kgk, 1 },
	{ offsetof(struct mvem_par, cp_a), ENG_K_cp_air_j_kgk, 1 },
	{ offsetof(struct mvem_par, g_a), ENG_K_gamma_air, 1 },
	{ offsetof(struct mvem_par, r_e), ENG_K_r_exh_j_kgk, 1 },
	{ offsetof(struct mvem_par, cp_e), ENG_K_cp_exh_j_kgk, 1 },
	{ offsetof(struct mvem_par, g_e), ENG_K_gamma_exh, 1 },
	{ offsetof(struct mvem_par, afs), ENG_K_afr_stoich, 1 },
	{ offsetof(struct mvem_par, v_im), ENG_K_v_im_m3, 1 },
	{ offsetof(struct mvem_par, v_em), ENG_K_v_em_m3, 1 },
	{ offsetof(struct mvem_par, j_e), ENG_K_j_e_kgm2, 1 },
	{ offsetof(struct mvem_par, j_tc), ENG_K_j_tc_kgm2, 1 },
	{ offsetof(struct mvem_par, c_r), ENG_K_comp_r_m, 1 },
	{ offsetof(struct mvem_par, c_psi), ENG_K_comp_psi_max, 1 },
	{ offsetof(struct mvem_par, c_a0), ENG_K_comp_a0_kg_s, 1 },
	{ offsetof(struct mvem_par, c_a1), ENG_K_comp_a1_kg_s, 1 },
	{ offsetof(struct mvem_par, c_a2), ENG_K_comp_a2_kg_s, 1 },
	{ offsetof(struct mvem_par, c_wn), ENG_K_comp_w_n_rad_s, 1 },
	{ offsetof(struct mvem_par, c_tref), ENG_K_comp_t_ref_k, 1 },
	{ offsetof(struct mvem_par, c_pref), ENG_K_comp_p_ref_kpa, 1e3 },
	{ offsetof(struct mvem_par, c_etamax), ENG_K_comp_eta_max, 1 },
	{ offsetof(struct mvem_par, c_muopt), ENG_K_comp_mu_opt, 1 },
	{ offsetof(struct mvem_par, c_nopt), ENG_K_comp_n_opt, 1 },
	{ offsetof(struct mvem_par, c_qmu), ENG_K_comp_q_mu, 1 },
	{ offsetof(struct mvem_par, c_qn), ENG_K_comp_q_n, 1 },
	{ offsetof(struct mvem_par, cool_eff), ENG_K_cool_eff, 1 },
	{ offsetof(struct mvem_par, ve0), ENG_K_ve_e0, 1 },
	{ offsetof(struct mvem_par, ve1), ENG_K_ve_e1, 1 },
	{ offsetof(struct mvem_par, ve2), ENG_K_ve_e2, 1 },
	{ offsetof(struct mvem_par, t_area), ENG_K_turb_area_m2, 1 },
	{ offsetof(struct mvem_par, t_pilin), ENG_K_turb_pi_lin, 1 },
	{ offsetof(struct mvem_par, t_r), ENG_K_turb_r_m, 1 },
	{ offsetof(struct mvem_par, t_etamax), ENG_K_turb_eta_max, 1 },
	{ offsetof(struct mvem_par, t_bsropt), ENG_K_turb_bsr_opt, 1 },
	{ offsetof(struct mvem_par, t_cm), ENG_K_turb_c_m, 1 },
	{ offsetof(struct mvem_par, xi_w), ENG_K_wall_loss_frac, 1 },
};

/* Inline min, max and clamp: the hot path calls no libm for these. */
static inline double maxd(double a, double b);
static inline double mind(double a, double b);
static inline double clampd(double x, double lo, double hi);
static inline double clamp_in(double x, double lo, double hi);

static inline double
maxd(double a, double b)
{
	return a > b ? a : b;
}

static inline double
mind(double a, double b)
{
	return a < b ? a : b;
}

static inline double
clampd(double x, double lo, double hi)
{
	return x < lo ? lo : x > hi ? hi : x;
}

/*
 * clampd for a value nearly always inside its bounds: the same result,
 * but a branch passes the value on where min and max instructions would
 * make everything after them wait for the bounds (an evaluation is one
 * long chain of dependent operations).
 */
static inline double
clamp_in(double x, double lo, double hi)
{
	if (x >= lo && x <= hi)
		return x;
	return clampd(x, lo, hi);
}

static char *engine_path(const struct eng *e, const char *v);
static struct table *load_comp_table(const struct eng *e, enum eng_key k,
    double zmax);
static inline double zero_flow_pr(const struct mvem_par *p, double y);
static inline double pimax_at(const struct mvem_par *p, double wc);
static inline double mmax_at(const struct mvem_par *p, double n);
static inline double turb_flow(const struct mvem_par *p, double pi);
static inline double pi_line_at(const struct mvem_par *p, double m, double n,
    double pimax, double mmax, double *sl_num, double *sl_den);
static inline void compressor_out(const struct mvem_par *p, double l_pic,
    struct mvem_out *o);
static inline double log_pic(const struct mvem_par *p,
    const struct mvem_out *o, double l_im);
static inline void ellipse_out(const struct mvem_par *p, double l_pic,
    struct mvem_out *o);
static void tabulated_compressor(const struct mvem_par *p,
    double n_corr_rpm, double l_pic, struct mvem_out *o);
static void load_comp_maps(struct mvem_par *p, const struct eng *e);
static inline void compressor(const struct mvem_par *p, double p_im,
    double l_im, double w_tc, struct mvem_out *o);
static inline double compressor_state(const struct mvem_par *p,
    double p_im, double l_im, double w_tc, double w_cs, struct mvem_out *o);
static inline void cylinder_air(const struct mvem_par *p, double p_im,
    double l_back, struct mvem_out *o);
static inline double fuel(const struct mvem_par *p, const struct mvem_in *in,
    const double *x, struct mvem_out *o, double *dxi);
static inline void set_fuel(const struct mvem_par *p, const struct mvem_in *in,
    double q, struct mvem_out *o, int full);
static inline double t_em_of(const struct mvem_par *p, const struct mvem_out *o);
static inline void exhaust_temp(const struct mvem_par *p, const struct mvem_in *in,
    struct mvem_out *o, int full);
static inline double fuel_actuator(const struct mvem_par *p,
    const struct mvem_in *in, const double *x, struct mvem_out *o, int full);
static inline double wastegate_fall(const struct mvem_par *p, double n);
static inline void turbine_state(const struct mvem_par *p, double n_rpm,
    double p_im, double p_em, double l_em, struct mvem_out *o);
static inline void turbine(const struct mvem_par *p, double w_tc, double t_t,
    struct mvem_out *o);
static inline double load_torque(const struct mvem_par *p, const struct mvem_in *in,
    double w);
static inline double crank_speed(const struct mvem_in *in, const double *x);
static inline void air_path(const struct mvem_par *p, const struct mvem_in *in,
    const double *x, double *dx, struct mvem_out *o);
static inline void fuel_to_crank(const struct mvem_par *p, const struct mvem_in *in,
    const double *x, double *dx, struct mvem_out *o, int full);
static inline void brake_out(struct mvem_out *o);

/* A path named in the engine file, relative to the file's directory. */
static char *
engine_path(const struct eng *e, const char *v)
{
	const char *slash = strrchr(e->path, '/');
	size_t d = slash != NULL && v[0] != '/' ?
	    (size_t)(slash - e->path) + 1 : 0;
	char *s = emalloc(d + strlen(v) + 1);

	memcpy(s, e->path, d);
	strcpy(s + d, v);
	return s;
}

/* One tabulated compressor map: rows pi_c, columns corrected r/min. */
static struct table *
load_comp_table(const struct eng *e, enum eng_key k, double zmax)
{
	char *path = engine_path(e, e->str[k]);
	struct table *t = table_load(path, 0, zmax);

	if (strcmp(t->xname, "pi_c") != 0)
		die_at(path, 1, "row axis must be 'pi_c', found '%s'",
		    t->xname);
	free(path);
	return t;
}

/* The tabulated compressor (mvem(7), E2, the alternative), if given. */
static void
load_comp_maps(struct mvem_par *p, const struct eng *e)
{
	if (!e->set[ENG_K_comp_flow_map] && !e->set[ENG_K_comp_eta_map])
		return;
	if (!e->set[ENG_K_comp_flow_map] || !e->set[ENG_K_comp_eta_map])
		die_at(e->path, e->line[e->set[ENG_K_comp_flow_map] ?
		    ENG_K_comp_flow_map : ENG_K_comp_eta_map],
		    "comp_flow_map and comp_eta_map go together");
	p->c_flow = load_comp_table(e, ENG_K_comp_flow_map, 1e3);
	p->c_eta = load_comp_table(e, ENG_K_comp_eta_map, 1);
}

void
mvem_par_init(struct mvem_par *p, const struct eng *e)
{
	const double *v = e->num;
	size_t i;

	eng_require_group(e, ENG_MVEM, "mvem-sim");
	if (!e->set[ENG_K_rated_speed_rpm] || !e->set[ENG_K_rated_power_kw])
		die_at(e->path, 0, "missing key '%s' (needed by mvem-sim)",
		    e->set[ENG_K_rated_speed_rpm] ? "rated_power_kw" :
		    "rated_speed_rpm");
	memset(p, 0, sizeof(*p));
	p->eng = e;
	p->z = e->cylinders;
	p->vd_m3 = e->vd_m3;
	p->hu_j_kg = e->lhv_kj_kg * 1e3;
	p->n_r_rpm = v[ENG_K_rated_speed_rpm];
	p->p_r_w = v[ENG_K_rated_power_kw] * 1e3;
	p->q_r_kg = v[ENG_K_q_rated_mg] * 1e-6;
	for (i = 0; i < sizeof(fields) / sizeof(fields[0]); i++)
		*(double *)((char *)p + fields[i].off) =
		    v[fields[i].key] * fields[i].scale;
	p->rc = eng_get_or(e, ENG_K_compression_ratio, 14.5);
	p->xi_q = eng_get_or(e, ENG_K_wall_loss_load, 0);
	p->t_kexp = eng_get_or(e, ENG_K_turb_flow_exp, 2);
	p->c_psi1 = eng_get_or(e, ENG_K_comp_psi_n1, 0);
	p->c_psi2 = eng_get_or(e, ENG_K_comp_psi_n2, 0);
	p->c_peak0 = eng_get_or(e, ENG_K_comp_peak_mu, 0);
	p->c_peak1 = eng_get_or(e, ENG_K_comp_peak_mu_n1, 0);
	p->c_left = eng_get_or(e, ENG_K_comp_left_c, 1);
	p->c_tau_r = eng_get_or(e, ENG_K_comp_flow_tau_s, 0.02);
	/* left of the peak the flow must be slower than the intake
	 * manifold fills (rate 0.9 V_d n / (120 V_im) at idle), or the
	 * rising branch and the manifold feed each other: half that rate */
	p->c_tau_l = eng_get_or(e, ENG_K_comp_left_tau_s, 2 * p->v_im * 120 /
	    (0.9 * p->vd_m3 * (e->set[ENG_K_idle_speed_rpm] ?
	    v[ENG_K_idle_speed_rpm] : 0.5 * p->n_r_rpm)));
	p->wg_area = eng_get_or(e, ENG_K_wg_area_m2, 0);
	p->wg_p_open = eng_get_or(e, ENG_K_wg_p_open_kpa, 1000) * 1e3;
	p->wg_p_full = eng_get_or(e, ENG_K_wg_p_full_kpa,
	    p->wg_p_open / 1e3 + 20) * 1e3;
	if (p->wg_area > 0 && !(p->wg_p_full > p->wg_p_open))
		die_at(e->path, e->line[ENG_K_wg_p_full_kpa], "wg_p_full_kpa "
		    "must be above wg_p_open_kpa");
	p->wg_n_fall = eng_get_or(e, ENG_K_wg_fall_rpm, p->n_r_rpm);
	p->wg_fall = eng_get_or(e, ENG_K_wg_fall_kpa, 0) * 10;
	p->qmax = &e->curve[ENG_K_q_max_curve];
	p->lambda_min = v[ENG_K_lambda_min];
	p->kp = v[ENG_K_gov_kp];
	p->ti_s = v[ENG_K_gov_ti_s];
	p->droop = eng_get_or(e, ENG_K_gov_droop, 0);
	p->fc_tau_s = eng_get_or(e, ENG_K_fuelctl_tau_s, 0.3);
	p->act_tau_s = eng_get_or(e, ENG_K_fuel_act_tau_s, 0);
	p->tem_tau_s = eng_get_or(e, ENG_K_t_em_tau_s, 0);
	p->n_gov_rpm = v[ENG_K_overspeed_gov] * p->n_r_rpm;
	p->n_trip_rpm = v[ENG_K_overspeed_trip] * p->n_r_rpm;
	p->t_em_lim = e->set[ENG_K_t_em_limit_c] ?
	    v[ENG_K_t_em_limit_c] + 273.15 : 0;
	p->prop_k = v[ENG_K_prop_k_nm_rpm2];
	p->gen_eff = v[ENG_K_gen_eff];
	mvem_par_derive(p);
	load_comp_maps(p, e);
	if (p->c_flow != NULL && p->c_state)
		die_at(e->path, e->line[e->set[ENG_K_comp_peak_mu] ?
		    ENG_K_comp_peak_mu : ENG_K_comp_peak_mu_n1], "a left "
		    "branch (comp_peak_mu) needs the ellipse speed lines: "
		    "the supplier map comp_flow_map has one flow per "
		    "pressure ratio");
}

void
mvem_par_derive(struct mvem_par *p)
{
	p->ka = (p->g_a - 1) / p->g_a;
	p->ke = (p->g_e - 1) / p->g_e;
	p->k_head = 1 / (2 * p->cp_a * p->c_tref);
	p->pimax_35 = fabs(1 / p->ka - 3.5) < 1e-12;
	p->sqrt_tref_taf = sqrt(p->c_tref / p->t_amb);
	p->k_pic = 1 / ((1 - p->eps_ic) * p->p_amb * (1 - p->eps_af));
	/* corrected flow m* = W sqrt(T_af / T_ref) / (p_af / p_ref), so
	 * W = m* (p_af / p_ref) sqrt(T_ref / T_af) (E2) */
	p->k_wc = p->p_amb * (1 - p->eps_af) / p->c_pref * p->sqrt_tref_taf;
	p->inv_wn = 1 / p->c_wn;
	p->c_state = p->c_flow == NULL && (p->c_peak0 > 0 || p->c_peak1 > 0);
	p->inv_nr = 1 / p->n_r_rpm;
	p->inv_ga = 1 / p->g_a;
	p->inv_rc1 = 1 / (p->rc - 1);
	p->k_we = p->vd_m3 / (120 * p->r_a);
	p->k_smoke = 120 / (p->z * p->lambda_min * p->afs * p->q_r_kg);
	p->hu_cpe = p->hu_j_kg / p->cp_e;
	p->t_flin = mvem_turb_flow(p, p->t_pilin);
	p->kp_ti = p->kp / p->ti_s;
	p->inv_band = 1 / (p->wg_p_full - p->wg_p_open);
	p->l_kpic = log(p->k_pic);
	p->l_pes = log(p->p_es);
	p->inv_kwc = 1 / p->k_wc;
	p->inv_vim = 1 / p->v_im;
	p->inv_vem = 1 / p->v_em;
	p->inv_je = 1 / p->j_e;
	p->q_cyc = p->q_r_kg * p->z / 120;
}

void
mvem_par_free(struct mvem_par *p)
{
	table_free(p->c_flow);
	table_free(p->c_eta);
	p->c_flow = p->c_eta = NULL;
}

void
mvem_cold_state(const struct mvem_par *p, double n_rpm, double q0_pu,
    double *x)
{
	x[MVEM_WE] = n_rpm * NUM_PI / 30;
	x[MVEM_PIM] = p->p_amb * (1 - p->eps_af) * (1 - p->eps_ic);
	x[MVEM_PEM] = p->p_es;
	x[MVEM_WTC] = 2000;
	x[MVEM_XI] = q0_pu;
	x[MVEM_QACT] = q0_pu;
	x[MVEM_TEMD] = p->t_amb;
	/* the compressor flow: what the cylinders draw at the start (E4
	 * without the residual gas) */
	x[MVEM_WCS] = (p->ve0 + (p->ve1 + p->ve2 * n_rpm * p->inv_nr) * n_rpm *
	    p->inv_nr) * x[MVEM_PIM] * p->k_we * n_rpm / p->t_amb;
}

/* y^(gamma/(gamma - 1)): y^3 sqrt(y) for air's 1.4, else pow. */
static inline double
zero_flow_pr(const struct mvem_par *p, double y)
{
	if (p->pimax_35)
		return y * y * y * sqrt(y);
	return pow(y, 1 / p->ka);
}

/* mvem_comp_pimax, mvem_comp_mmax and mvem_turb_flow for the hot path,
 * where they are inlined. */
static inline double
pimax_at(const struct mvem_par *p, double wc)
{
	double u = p->c_r * wc, dn = wc * p->inv_wn - 1;
	double psi = p->c_psi + dn * (p->c_psi1 + dn * p->c_psi2);

	psi = maxd(psi, 0.1 * p->c_psi);
	return zero_flow_pr(p, 1 + psi * p->k_head * u * u);
}

static inline double
mmax_at(const struct mvem_par *p, double n)
{
	/* above the highest speed fitted (N = 1) a falling parabola is
	 * held: its extrapolation would choke the compressor */
	if (n > 1 && p->c_a1 + 2 * p->c_a2 < 0)
		n = 1;
	return maxd(p->c_a0 + n * (p->c_a1 + n * p->c_a2), 1e-6);
}

double
mvem_comp_pimax(const struct mvem_par *p, double wc)
{
	return pimax_at(p, wc);
}

double
mvem_comp_mmax(const struct mvem_par *p, double n)
{
	return mmax_at(p, n);
}

/* The end of the ellipse: straight on from here to keep the slope finite. */
#define LINE_X_END 0.95

double
mvem_comp_pi_line(const struct mvem_par *p, double m, double wc,
    double *slope)
{
	double n = wc * p->inv_wn, pimax = mvem_comp_pimax(p, wc), sn, sd;
	double pi = pi_line_at(p, m, n, pimax, mvem_comp_mmax(p, n), &sn, &sd);

	if (slope != NULL)
		*slope = sn / sd;
	return pi;
}

/* mvem_comp_pi_line at corrected speed n with its Pi_max and m_max known
 * (the model needs them again: computed once per evaluation); the slope
 * as *sl_num / *sl_den, the denominator positive (1 but on the ellipse),
 * so that the caller can fold its own division into it. */
static inline double
pi_line_at(const struct mvem_par *p, double m, double n, double pimax,
    double mmax, double *sl_num, double *sl_den)
{
	double mu_s, ms, x, r, d, pi, sl, inv, den = 1;

	/* the reciprocals depend on the speed alone: taken early, they
	 * keep divisions off the path from the flow to the slope */
	mu_s = clampd(p->c_peak0 + p->c_peak1 * (n - 1), 0, 0.9);
	ms = mu_s * mmax;
	if (m < ms) {	/* ms > 0 */
		inv = 1 / ms;
		d = 1 - m * inv;
		pi = 1 + (pimax - 1) * (1 - p->c_left * d * d);
		sl = (pimax - 1) * 2 * p->c_left * d * inv;
	} else {
		inv = 1 / (mmax - ms);
		x = (m - ms) * inv;
		if (x <= LINE_X_END) {
			r = sqrt(1 - x * x);
			pi = pimax * r;
			sl = -pimax * x * inv;
			den = r;
		} else {
			r = sqrt(1 - LINE_X_END * LINE_X_END);
			sl = -pimax * LINE_X_END * inv / r;
			pi = pimax * r + sl * (m - ms - LINE_X_END *
			    (mmax - ms));
		}
	}
	*sl_num = sl;
	*sl_den = den;
	return pi;
}

/*
 * (E2) with a left branch: the flow W_c is a state that the speed line
 * pulls towards Pi_line(m*) = p_c / p_af, at the rate of a Newton step
 * over c_tau_r right of the peak and c_tau_l left of it (where a faster
 * flow and the manifold would feed each other); returns dW_c/dt.
 */
static inline double
compressor_state(const struct mvem_par *p, double p_im, double l_im,
    double w_tc, double w_cs, struct mvem_out *o)
{
	double wc = maxd(w_tc, 0) * p->sqrt_tref_taf, m = w_cs * p->inv_kwc;
	double mmax, pimax, sn, sd, eps, inv_mmax;

	o->pi_c = maxd(p_im * p->k_pic, 1);
	o->n_corr = wc * p->inv_wn;
	mmax = mmax_at(p, o->n_corr);
	pimax = pimax_at(p, wc);
	o->pi_gap = pi_line_at(p, m, o->n_corr, pimax, mmax, &sn, &sd) -
	    o->pi_c;
	inv_mmax = 1 / mmax;
	o->mu = clampd(m * inv_mmax, 0, 1);
	o->w_c = w_cs;
	ellipse_out(p, log_pic(p, o, l_im), o);
	/* a Newton step over tau on either side, continuous at the peak,
	 * where the slope is held above eps, 5 % of Pi_max over m_max:
	 * flatter, the manifold's pressure would be pinned too stiffly for
	 * the explicit integrator; the slope is sn / sd, sd > 0, its
	 * division folded into the step's */
	eps = 0.05 * pimax * inv_mmax;
	if (sn <= 0)
		return o->pi_gap * p->k_wc * sd / (p->c_tau_r * (eps * sd - sn));
	/* no flow backwards: deep surge is not modelled */
	if (w_cs <= 0 && o->pi_gap < 0)
		return 0;
	return o->pi_gap * p->k_wc * sd / (p->c_tau_l * sn + p->c_tau_r * eps *
	    sd);
}

/* (E1)-(E3): filter, compressor (ellipse speed lines), cooler. */
static inline void
compressor(const struct mvem_par *p, double p_im, double l_im, double w_tc,
    struct mvem_out *o)
{
	double wc = maxd(w_tc, 0) * p->sqrt_tref_taf;
	double pimax, mmax, ms, r;

	o->pi_c = maxd(p_im * p->k_pic, 1);
	o->n_corr = wc * p->inv_wn;
	if (p->c_flow != NULL) {
		tabulated_compressor(p, wc * 30 / NUM_PI, log_pic(p, o, l_im),
		    o);
		return;
	}
	pimax = pimax_at(p, wc);
	mmax = mmax_at(p, o->n_corr);
	r = o->pi_c / pimax;
	ms = r < 1 ? mmax * sqrt(1 - r * r) : 0;
	o->mu = ms / mmax;
	o->w_c = ms * p->k_wc;
	ellipse_out(p, log_pic(p, o, l_im), o);
}

/* log Pi_c from log p_im (o->pi_c set): 0 where Pi_c is held at 1. */
static inline double
log_pic(const struct mvem_par *p, const struct mvem_out *o, double l_im)
{
	return o->pi_c > 1 ? maxd(l_im + p->l_kpic, 0) : 0;
}

/* The efficiency island (E2) at mu and N, then compressor_out. */
static inline void
ellipse_out(const struct mvem_par *p, double l_pic, struct mvem_out *o)
{
	double dev = o->n_corr - p->c_nopt;

	o->eta_c = clampd(p->c_etamax - p->c_qmu * (o->mu - p->c_muopt) *
	    (o->mu - p->c_muopt) - p->c_qn * dev * dev, 0.40, 0.90);
	compressor_out(p, l_pic, o);
}

/* Outlet temperature, power and the cooler (E2, E3) from W_c, eta_c;
 * l_pic is log Pi_c: Pi_c^ka as exp(ka l_pic). */
static inline void
compressor_out(const struct mvem_par *p, double l_pic, struct mvem_out *o)
{
	double tc = p->t_amb * (1 + (exp(p->ka * l_pic) - 1) / o->eta_c);

	o->t_c = tc;
	o->p_c_w = o->w_c * p->cp_a * (tc - p->t_amb);
	o->t_im = tc - p->cool_eff * (tc - p->t_cool);
}

/*
 * The supplier-map alternative: corrected flow and efficiency by
 * bilinear interpolation over (pi_c, corrected speed), clamped; mu is the
 * flow over the speed line's flow at the lowest pressure ratio.
 */
static void
tabulated_compressor(const struct mvem_par *p, double n_corr_rpm,
    double l_pic, struct mvem_out *o)
{
	double ms = table_lookup(p->c_flow, o->pi_c, n_corr_rpm);
	double mmax = table_lookup(p->c_flow, p->c_flow->x[0], n_corr_rpm);

	o->mu = mmax > 0 ? ms / mmax : 0;
	o->w_c = ms * p->k_wc;
	o->eta_c = clampd(table_lookup(p->c_eta, o->pi_c, n_corr_rpm), 0.40,
	    0.90);
	compressor_out(p, l_pic, o);
}

/* (E4): speed-density cylinder air flow with residual-gas factor;
 * l_back is log(p_em / p_im). */
static inline void
cylinder_air(const struct mvem_par *p, double p_im, double l_back,
    struct mvem_out *o)
{
	double nu = o->n_rpm * p->inv_nr;
	double res = (p->rc - exp(p->inv_ga * l_back)) * p->inv_rc1;

	o->eta_v = (p->ve0 + nu * (p->ve1 + nu * p->ve2)) * maxd(res, 0);
	o->w_e = o->eta_v * p_im * p->k_we * o->n_rpm / o->t_im;
}

/*
 * (E6)-(E8): governor or fuel controller, limiters, fuel flow, lambda and
 * eta_i; returns q [p.u.] and sets the integrator derivative.
 */
static inline double
fuel(const struct mvem_par *p, const struct mvem_in *in, const double *x,
    struct mvem_out *o, double *dxi)
{
	double qmax = stats_interp(p->qmax->x, p->qmax->y, p->qmax->n,
	    o->n_rpm);
	double qsmoke = o->w_e * p->k_smoke / maxd(o->n_rpm, 1);
	double qlim = mind(qmax, qsmoke), e, u = 0, q;

	*dxi = 0;
	if (in->mode == MVEM_FREE) {
		e = (in->n_set_rpm - p->droop * p->n_r_rpm * x[MVEM_XI] -
		    o->n_rpm) * p->inv_nr;
		u = p->kp * e + x[MVEM_XI];
		if (!((u > qlim && e > 0) || (u < 0 && e < 0)))
			*dxi = p->kp_ti * e;
	} else if (in->mode == MVEM_SPEED)
		u = x[MVEM_XI];
	else {
		/* fixed fuel: the limiters do not apply (map building) */
		o->limiter = 0;
		return in->fuel_cut ? 0 : maxd(in->q_fix_pu, 0);
	}
	/* clamp_in: a predicted branch keeps the smoke limit's division
	 * off the path from the air to the fuel */
	q = clamp_in(u, 0, maxd(qlim, 0));
	o->limiter = 0;
	if (u > qlim)
		o->limiter = qmax <= qsmoke ? MVEM_LIM_QMAX : MVEM_LIM_SMOKE;
	if (in->mode == MVEM_FREE && o->n_rpm > p->n_gov_rpm) {
		q = 0;
		o->limiter |= MVEM_LIM_OVERSPEED;
	}
	if (in->fuel_cut)
		q = 0;
	return q;
}

/* Fuel flow (E6), excess-air ratio (E7) and indicated efficiency (E8);
 * lambda only where it is read: when full (o goes to the caller), or
 * when the source is a map of it. */
static inline void
set_fuel(const struct mvem_par *p, const struct mvem_in *in, double q,
    struct mvem_out *o, int full)
{
	o->q_pu = q;
	o->mf_kg_s = q * p->q_cyc * o->n_rpm;
	if (full || in->src->kind == MVEM_SRC_MAP)
		o->lambda = o->mf_kg_s > 0 ? mind(o->w_e / (p->afs *
		    o->mf_kg_s), LAMBDA_CAP) : LAMBDA_CAP;
	else
		o->lambda = NUM_NAN;
	o->eta_i = mvem_src_uses_power(in->src) ? in->eta_hold :
	    mvem_src_eta(in->src, o->lambda, o->n_rpm, NUM_NAN);
}

/* The fuel energy fraction that heats the exhaust (E10): 1 - eta_i -
 * xi_w, the wall loss falling (xi_q < 0) or rising with the fuel q. */
static inline double
exhaust_share(const struct mvem_par *p, const struct mvem_out *o)
{
	return 1 - o->eta_i - p->xi_w - p->xi_q * (o->q_pu - 1);
}

/* (E10): exhaust temperature by energy balance at the current fuel. */
static inline double
t_em_of(const struct mvem_par *p, const struct mvem_out *o)
{
	double a = exhaust_share(p, o) * p->hu_cpe;

	return o->t_im + a * o->mf_kg_s / (o->w_e + o->mf_kg_s + 1e-9);
}

/* (E10) and the optional exhaust-temperature limiter: the fuel that
 * gives T_em at its limit at this air flow, by bisection (the wall loss
 * depends on the fuel, so T_em is not linear in it). */
static inline void
exhaust_temp(const struct mvem_par *p, const struct mvem_in *in,
    struct mvem_out *o, int full)
{
	double q = o->q_pu, lo = 0, hi = o->q_pu;
	int it;

	o->t_em = t_em_of(p, o);
	if (!(p->t_em_lim > 0 && o->t_em > p->t_em_lim))
		return;
	for (it = 0; it < 60; it++) {
		set_fuel(p, in, (lo + hi) / 2, o, 0);
		if (t_em_of(p, o) > p->t_em_lim)
			hi = (lo + hi) / 2;
		else
			lo = (lo + hi) / 2;
	}
	set_fuel(p, in, lo, o, full);
	o->t_em = t_em_of(p, o);
	if (lo < q)
		o->limiter |= MVEM_LIM_TEM;
}

/*
 * The optional fuel actuator lag (mvem(7), E6): the governor and its
 * limiters set the command, the cylinders burn the actuator's output.
 * Returns the actuator's derivative (0 without the lag).
 */
static inline double
fuel_actuator(const struct mvem_par *p, const struct mvem_in *in,
    const double *x, struct mvem_out *o, int full)
{
	double q_act = maxd(x[MVEM_QACT], 0);

	o->q_cmd_pu = o->q_pu;
	if (p->act_tau_s <= 0)
		return 0;
	set_fuel(p, in, in->fuel_cut ? 0 : q_act, o, full);
	o->t_em = t_em_of(p, o);
	return (o->q_cmd_pu - x[MVEM_QACT]) / p->act_tau_s;
}

static inline double
turb_flow(const struct mvem_par *p, double pi)
{
	if (p->t_kexp == 2)
		return sqrt(1 - pi * pi);
	return sqrt(1 - pow(pi, p->t_kexp));
}

double
mvem_turb_flow(const struct mvem_par *p, double pi)
{
	return turb_flow(p, pi);
}

/* (E11) How far the wastegate's pressures have moved down at crank
 * speed n [Pa]: 0 up to wg_n_fall, then wg_fall per r/min, entered over
 * WG_FALL_BLEND r/min by a parabola so that the opening stays smooth in
 * the speed. */
#define WG_FALL_BLEND 100.0
static inline double
wastegate_fall(const struct mvem_par *p, double n)
{
	double x = n - p->wg_n_fall;

	if (p->wg_fall == 0 || x <= 0)
		return 0;
	return p->wg_fall * (x < WG_FALL_BLEND ? x * x /
	    (2 * WG_FALL_BLEND) : x - WG_FALL_BLEND / 2);
}

/* (E11), what the state alone sets: the turbine's pressure ratio and
 * flow law (ellipse, linear near Pi = 1), its isentropic drop and the
 * wastegate's opening. */
static inline void
turbine_state(const struct mvem_par *p, double n_rpm, double p_im,
    double p_em, double l_em, struct mvem_out *o)
{
	/* log Pi_t: one log serves both powers of Pi_t */
	double pi = p->p_es / p_em, l_pi = p->l_pes - l_em, f, uwg;

	if (pi <= p->t_pilin)
		f = p->t_kexp == 2 ? sqrt(1 - pi * pi) :
		    sqrt(1 - exp(p->t_kexp * l_pi));
	else
		f = pi < 1 ? p->t_flin * (1 - pi) / (1 - p->t_pilin) : 0;
	o->pi_t = pi;
	o->pf_t = p_em * f;
	/* the wastegate opens smoothly over its band (a cubic, continuous
	 * in slope at both ends: a kink would cost RK4 its order), and the
	 * band moves down above wg_n_fall */
	uwg = clampd((p_im - p->wg_p_open + wastegate_fall(p, n_rpm)) *
	    p->inv_band, 0, 1);
	o->u_wg = uwg * uwg * (3 - 2 * uwg);
	o->dh_t = pi < 1 ? 1 - exp(p->ke * l_pi) : 0;
}

/* (E11): turbine and wastegate flows, efficiency and power at the inlet
 * temperature t_t, after turbine_state. */
static inline void
turbine(const struct mvem_par *p, double w_tc, double t_t,
    struct mvem_out *o)
{
	double dh, a;

	o->t_t = t_t;
	a = o->pf_t / sqrt(p->r_e * t_t);
	o->w_t = p->t_area * a;
	o->w_wg = p->wg_area > 0 ? o->u_wg * p->wg_area * a : 0;
	dh = o->pi_t < 1 ? p->cp_e * t_t * o->dh_t : 0;
	o->bsr = p->t_r * maxd(w_tc, 0) / sqrt(2 * dh + 1e-6);
	o->eta_t = clampd(p->t_etamax - p->t_cm * (o->bsr - p->t_bsropt) *
	    (o->bsr - p->t_bsropt), 0.30, 0.90);
	o->p_t_w = o->w_t * o->eta_t * dh;
}

/* (E14): load torque on the crank [N m]. */
static inline double
load_torque(const struct mvem_par *p, const struct mvem_in *in, double w)
{
	double n = RPM(w);

	switch (in->load) {
	case MVEM_LOAD_POWER:
		return in->load_val * 1e3 / maxd(w, 1);
	case MVEM_LOAD_PROPELLER:
		return in->load_val * p->prop_k * n * n;
	case MVEM_LOAD_GENERATOR:
		return in->load_val * 1e3 / (p->gen_eff * maxd(w, 1));
	default:
		return in->load_val;
	}
}

/* The crank speed [rad/s] the inputs give at x: the state with the crank
 * free, else the imposed speed. */
static inline double
crank_speed(const struct mvem_in *in, const double *x)
{
	return in->mode == MVEM_FREE ? maxd(x[MVEM_WE], 0) :
	    in->n_set_rpm * NUM_PI / 30;
}

/* (E1)-(E5) and part of (E11): the air path at x, which no input but
 * the crank speed enters: compressor, cooler, cylinder air, the
 * turbine's flow law and the wastegate, and the derivatives of p_im and
 * W_c. */
static inline void
air_path(const struct mvem_par *p, const struct mvem_in *in,
    const double *x, double *dx, struct mvem_out *o)
{
	double p_im = maxd(x[MVEM_PIM], P_GUARD);
	double p_em = maxd(x[MVEM_PEM], P_GUARD), dwcs = 0;
	/* the powers of the pressure ratios (E2, E4, E11) as exponentials
	 * of these two logs */
	double l_im = log(p_im), l_em = log(p_em);

	o->n_rpm = RPM(crank_speed(in, x));
	o->pi_gap = 0;
	if (p->c_state)
		dwcs = compressor_state(p, p_im, l_im, x[MVEM_WTC],
		    x[MVEM_WCS], o);
	else
		compressor(p, p_im, l_im, x[MVEM_WTC], o);
	cylinder_air(p, p_im, l_em - l_im, o);
	turbine_state(p, o->n_rpm, p_im, p_em, l_em, o);
	dx[MVEM_PIM] = p->r_a * o->t_im * (o->w_c - o->w_e) * p->inv_vim; /* E5 */
	dx[MVEM_WCS] = dwcs;
}

/* (E6)-(E14) after air_path: fuel, exhaust, turbine, torques and the
 * other derivatives; full: every field of o, else those dx needs. */
static inline void
fuel_to_crank(const struct mvem_par *p, const struct mvem_in *in,
    const double *x, double *dx, struct mvem_out *o, int full)
{
	double w = crank_speed(in, x), q, dxi, dqact, pref;
	/* reciprocals of what the state alone sets, taken early: the
	 * divisions do not wait at the end of the chain */
	double inv_w = 1 / maxd(w, 1);
	double inv_jw = 1 / (p->j_tc * maxd(x[MVEM_WTC], 10));

	q = fuel(p, in, x, o, &dxi);
	set_fuel(p, in, q, o, full);
	exhaust_temp(p, in, o, full);
	dqact = fuel_actuator(p, in, x, o, full);
	/* the optional thermal lag: the turbine sees the manifold's T_emd */
	turbine(p, x[MVEM_WTC], p->tem_tau_s > 0 ?
	    maxd(x[MVEM_TEMD], 200) : o->t_em, o);
	/* (E9), paper Eq. 9 and Eq. 11-13 */
	o->t_i_nm = o->eta_i * p->hu_j_kg * o->mf_kg_s * inv_w;
	o->t_f_nm = eng_friction_torque_nm(p->eng, o->n_rpm);
	o->t_e_nm = o->t_i_nm - o->t_f_nm;
	o->pe_w = o->t_e_nm * w;
	o->t_load_nm = in->mode == MVEM_FREE ? load_torque(p, in, w) :
	    o->t_e_nm;
	if (in->mode == MVEM_SPEED) {
		pref = p->p_r_w * maxd(o->n_rpm, 1) / p->n_r_rpm;
		dxi = (in->p_dem_kw * 1e3 - o->pe_w) / pref / p->fc_tau_s;
		if ((x[MVEM_XI] > o->q_cmd_pu && dxi > 0) ||
		    (x[MVEM_XI] < 0 && dxi < 0))
			dxi = 0;
	}
	dx[MVEM_WE] = in->mode == MVEM_FREE ?
	    (o->t_e_nm - o->t_load_nm) * p->inv_je : 0;
	dx[MVEM_PEM] = p->r_e * o->t_t *
	    (o->w_e + o->mf_kg_s - o->w_t - o->w_wg) * p->inv_vem; /* E12 */
	dx[MVEM_WTC] = (o->p_t_w - o->p_c_w) * inv_jw;	/* E13 */
	dx[MVEM_XI] = dxi;
	dx[MVEM_QACT] = dqact;
	dx[MVEM_TEMD] = p->tem_tau_s > 0 ? (o->t_em - x[MVEM_TEMD]) /
	    p->tem_tau_s : 0;
}

void
mvem_deriv(const struct mvem_par *p, const struct mvem_in *in,
    const double *x, double *dx, struct mvem_out *o)
{
	struct mvem_out tmp, *v = o != NULL ? o : &tmp;

	air_path(p, in, x, dx, v);
	fuel_to_crank(p, in, x, dx, v, o != NULL);
	if (o != NULL)	/* the RK stages read dx alone */
		brake_out(o);
}

/* What only the caller reads, no derivative: the BSFC (E9). */
static inline void
brake_out(struct mvem_out *o)
{
	o->bsfc_g_kwh = o->pe_w > 0 ? 3.6e9 * o->mf_kg_s / o->pe_w :
	    (double)NAN;
}

int
mvem_same_air(const struct mvem_in *a, const struct mvem_in *b)
{
	return (a->mode == MVEM_FREE) == (b->mode == MVEM_FREE) &&
	    (a->mode == MVEM_FREE || a->n_set_rpm == b->n_set_rpm);
}

void
mvem_deriv_inputs(const struct mvem_par *p, const struct mvem_in *in,
    const double *x, double *dx, struct mvem_out *o)
{
	fuel_to_crank(p, in, x, dx, o, 1);
	brake_out(o);
}

int
mvem_same_in(const struct mvem_in *a, const struct mvem_in *b)
{
	return a->mode == b->mode && a->n_set_rpm == b->n_set_rpm &&
	    a->load == b->load && a->load_val == b->load_val &&
	    a->p_dem_kw == b->p_dem_kw && a->q_fix_pu == b->q_fix_pu &&
	    a->src == b->src && a->eta_hold == b->eta_hold &&
	    a->fuel_cut == b->fuel_cut;
}

int
mvem_same_but_load(const struct mvem_in *a, const struct mvem_in *b)
{
	struct mvem_in c = *b;

	c.load_val = a->load_val;
	return a->mode == MVEM_FREE && mvem_same_in(a, &c);
}

void
mvem_deriv_load(const struct mvem_par *p, const struct mvem_in *in,
    const double *x, double *dx, struct mvem_out *o)
{
	/* (E14) and the crank's balance, as fuel_to_crank has them */
	o->t_load_nm = load_torque(p, in, crank_speed(in, x));
	dx[MVEM_WE] = (o->t_e_nm - o->t_load_nm) * p->inv_je;
}

const char *
mvem_limiter_name(int limiter)
{
	static const char *const names[16] = {
		"none", "qmax", "smoke", "qmax+smoke", "tem", "qmax+tem",
		"smoke+tem", "qmax+smoke+tem", "overspeed", "qmax+overspeed",
		"smoke+overspeed", "qmax+smoke+overspeed", "tem+overspeed",
		"qmax+tem+overspeed", "smoke+tem+overspeed",
		"qmax+smoke+tem+overspeed"
	};

	return names[limiter & 15];
}
