/* mvemfit: calibrate the engine model's air path to measured points. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "err.h"
#include "lsq.h"
#include "mvemfitint.h"
#include "mvemmap.h"
#include "mvemss.h"
#include "num.h"
#include "ofile.h"
#include "opt.h"
#include "rfcli.h"
#include "rng.h"
#include "stats.h"
#include "table.h"

#define MIN_POINTS 8		/* points a sub-model needs */
#define LAMBDA_FLOOR 1.3	/* fuel-map regime: the richest full load */
#define LAMBDA_CEIL 2.2		/* and the leanest above the rated speed */
#define FLOOR_WEIGHT 5		/* their residuals' weight in the fit */

/* A line on standard error per stage, with --progress. */
#define PROGRESS(f, ...) do { \
	if ((f)->o->progress) \
		warnx(__VA_ARGS__); \
} while (0)

/* Measured columns: name, accepted range in the column's unit, what a
 * value outside it suggests, and the factor and offset to SI. */
static const struct {
	const char *col;
	double lo, hi;
	const char *hint;
	double scale, offset;
} meas_col[FO_NMEAS] = {
	[FO_PIM] = { "p_im_bar", 0.5, 10, "absolute bar (not kPa, not "
	    "gauge)", 1e5, 0 },
	[FO_AIR] = { "air_kg_h", 1e-3, 1e7, "kg/h", 1 / 3600.0, 0 },
	[FO_LAMBDA] = { "lambda", 1, 20, "the excess-air ratio", 1, 0 },
	[FO_TEM] = { "t_em_c", 50, 1100, "degrees C (not kelvin)", 1, T0 },
	[FO_NTC] = { "n_tc_rpm", 1000, 5e5, "r/min", NUM_PI / 30, 0 },
	[FO_TIM] = { "t_im_c", -40, 150, "degrees C (not kelvin)", 1, T0 },
	[FO_PEM] = { "p_em_bar", 0.5, 10, "absolute bar (not kPa, not "
	    "gauge)", 1e5, 0 },
};

/* The whole-model fit's workspace: one per Jacobian column, one for
 * trial steps (lsq slots), and the accepted states. */
struct gf_slot {
	struct mvem_par par;
	double *x;		/* npt x MVEM_NX */
};

struct gf_ctx {
	struct fit *f;
	struct gf_slot *slot;
	double *xbase;		/* npt x MVEM_NX, the accepted states */
	int idx[FP_N];		/* free parameter j is fit parameter idx[j] */
	size_t nfree;
};

static void read_points(struct fit *f, struct csv_reader *r);
static void split(struct fit *f);
static void rules(struct fit *f);
static void load_engine(struct fit *f);
static int solve_point(const struct mvem_par *p, const struct fit_point *pt,
    double *x, struct mvem_out *o);
static int solve_chain(struct fit *f, const struct mvem_par *p, int all);
static void stage_ve(struct fit *f);
static void stage_cooler(struct fit *f);
static void stage_wall_loss(struct fit *f);
static void stage_compressor(struct fit *f);
static void start_turbine(struct fit *f);
static void pseudo_targets(struct fit *f);
static void size_compressor(struct fit *f);
static size_t boost_above(const struct fit *f, double n);
static void choose_free(struct fit *f);
static size_t turbine_fallback(struct fit *f);
static void whole_fit_fall(struct fit *f);
static void whole_fit(struct fit *f);
static void wastegate_start(struct gf_ctx *c, double *p, const double *lo,
    const double *hi, size_t nr);
static int gf_resid(void *ctx, const double *p, double *r, size_t slot);
static void gf_accept(void *ctx, size_t slot);
static size_t gf_nresid(const struct fit *f);
static int lambda_floored(const struct fit *f, size_t i);
static double lambda_outside(const struct fit *f, size_t i, double lambda);
static int in_fit(const struct fit *f, size_t i);
static void finish(struct fit *f);
static void second_states(struct fit *f);
static void errors(struct fit *f);
static void bsfc_loop(struct fit *f);

/* Set parameter k from a sub-model fit unless --fix holds it; the key's
 * note then says how it was obtained. */
static int
stage_set(struct fit *f, enum fit_par k, double v)
{
	if (f->o->fixed != NULL && f->o->fixed[k])
		return 0;
	f->v[k] = v;
	f->how[fit_par_info[k].key] = HOW_STAGE;
	return 1;
}

/* The points: speed, power (or torque), BSFC, any air-path columns. */
static void
read_points(struct fit *f, struct csv_reader *r)
{
	long cn = csv_find(r, "n_rpm"), cp = csv_find(r, "pe_kw");
	long ct = csv_find(r, "torque_nm"), cb = csv_find(r, "bsfc_g_kwh");
	long cm[FO_NMEAS];
	size_t cap = 0, k;
	struct fit_point *p;
	double v;

	if (cn < 0)
		die_at(csv_name(r), 1, "no speed column: mvem-fit needs n_rpm");
	if (cp < 0 && ct < 0)
		die_at(csv_name(r), 1, "no load column: mvem-fit needs pe_kw "
		    "or torque_nm");
	if (cb < 0)
		die_at(csv_name(r), 1, "no fuel column: mvem-fit needs "
		    "bsfc_g_kwh");
	for (k = 0; k < FO_NMEAS; k++)
		cm[k] = csv_find(r, meas_col[k].col);
	while (csv_read(r)) {
		if (f->npt == cap) {
			cap = cap ? 2 * cap : 256;
			f->pt = ereallocarray(f->pt, cap, sizeof(*f->pt));
		}
		p = memset(&f->pt[f->npt], 0, sizeof(*p));
		p->line = csv_line(r);
		p->n_rpm = csv_num(r, (size_t)cn);
		p->pe_kw = cp >= 0 ? csv_num(r, (size_t)cp) :
		    eng_power_kw(csv_num(r, (size_t)ct), p->n_rpm);
		p->bsfc_g_kwh = csv_num(r, (size_t)cb);
		if (!(p->n_rpm > 0 && p->n_rpm < 1e5))
			die_at(csv_name(r), p->line, "n_rpm %g is not a "
			    "positive speed in r/min", p->n_rpm);
		if (!(p->pe_kw > 0))
			die_at(csv_name(r), p->line, "brake power %g kW is not "
			    "positive (mvem-fit needs firing points)",
			    p->pe_kw);
		if (!(p->bsfc_g_kwh >= 100 && p->bsfc_g_kwh <= 1e4))
			die_at(csv_name(r), p->line, "bsfc_g_kwh %g outside "
			    "[100, 10000] g/kWh", p->bsfc_g_kwh);
		for (k = 0; k < FO_NMEAS; k++) {
			p->meas[k] = NUM_NAN;
			if (cm[k] < 0)
				continue;
			v = csv_num(r, (size_t)cm[k]);
			if (isnan(v))
				continue;
			if (!(v >= meas_col[k].lo && v <= meas_col[k].hi))
				die_at(csv_name(r), p->line, "%s %g outside "
				    "[%g, %g]: expected %s", meas_col[k].col,
				    v, meas_col[k].lo, meas_col[k].hi,
				    meas_col[k].hint);
			p->meas[k] = v * meas_col[k].scale +
			    meas_col[k].offset;
			f->have[k]++;
		}
		f->npt++;
	}
	if (f->npt < MIN_POINTS)
		die_at(csv_name(r), 0, "%zu points: mvem-fit needs at least %d",
		    f->npt, MIN_POINTS);
}

/* The seeded hold-out of rf-train: the same rows for the same seed. */
static void
split(struct fit *f)
{
	size_t *idx = emalloc(f->npt * sizeof(*idx)), i, ntest;

	for (i = 0; i < f->npt; i++) {
		idx[i] = i;
		f->pt[i].train = 1;
	}
	ntest = (size_t)floor(f->o->holdout * (double)f->npt + 0.5);
	if (f->o->holdout > 0 && ntest == 0)
		ntest = 1;
	if (f->npt - ntest < MIN_POINTS)
		die("the hold-out leaves %zu points to fit, fewer than %d",
		    f->npt - ntest, MIN_POINTS);
	rng_shuffle(idx, f->npt, f->o->seed, RF_STREAM_HOLDOUT);
	for (i = 0; i < ntest; i++)
		f->pt[idx[i]].train = 0;
	f->ntrain = f->npt - ntest;
	free(idx);
}

/* A "key=value" default for eng_load_set, and how it was obtained. */
static void
set_default(struct fit *f, enum eng_key k, double v, enum fit_how how,
    const char *note)
{
	char b[NUM_BUFSZ], *s;
	size_t n;

	if (f->defaults[k] != NULL)
		return;
	num_format(b, v, 6);
	n = strlen(eng_keys[k].key) + strlen(b) + 2;
	s = emalloc(n);
	snprintf(s, n, "%s=%s", eng_keys[k].key, b);
	f->defaults[k] = s;
	f->how[k] = how;
	free(f->note[k]);
	f->note[k] = estrdup(note);
}

/* The rated point's fuel [kg/cycle/cylinder] from the nearest point. */
static double
rated_fuel(const struct fit *f, const struct eng *e)
{
	double nr = e->num[ENG_K_rated_speed_rpm];
	double pr = e->num[ENG_K_rated_power_kw], best = HUGE_VAL, d, b = 0;
	size_t i;

	for (i = 0; i < f->npt; i++) {
		d = pow((f->pt[i].n_rpm - nr) / nr, 2) +
		    pow((f->pt[i].pe_kw - pr) / pr, 2);
		if (d < best) {
			best = d;
			b = f->pt[i].bsfc_g_kwh;
		}
	}
	return b * pr / 3.6e6 * 120 / (e->cylinders * nr);
}

/* The rated air flow [kg/s]: measured at the point nearest the rated
 * point, else lambda 1.6 at its fuel (the fuel-map regime's rule). */
static double
rated_air(const struct fit *f, const struct eng *e)
{
	double nr = e->num[ENG_K_rated_speed_rpm];
	double pr = e->num[ENG_K_rated_power_kw], best = HUGE_VAL, d;
	size_t i, b = 0;

	for (i = 0; i < f->npt; i++) {
		d = pow((f->pt[i].n_rpm - nr) / nr, 2) +
		    pow((f->pt[i].pe_kw - pr) / pr, 2);
		if (d < best) {
			best = d;
			b = i;
		}
	}
	return 1.6 * 14.5 * f->pt[b].bsfc_g_kwh * pr / 3.6e6;
}

/*
 * The q_max curve: 10 % above the most fuel measured near each speed of
 * the full-load curve (or of the map's speeds without one), in p.u. of
 * the rated injection.
 */
static char *
qmax_curve(const struct fit *f, const struct eng *e, double q_r)
{
	double sp[64], q, nmin = HUGE_VAL, nmax = 0, bw;
	size_t ns = 0, i, j, len = 0;
	char *s = emalloc(64 * 2 * NUM_BUFSZ + 16), b1[NUM_BUFSZ];
	char b2[NUM_BUFSZ];

	for (i = 0; i < f->npt; i++) {
		nmin = fmin(nmin, f->pt[i].n_rpm);
		nmax = fmax(nmax, f->pt[i].n_rpm);
	}
	for (i = 0; i < 8; i++)
		sp[ns++] = nmin + (nmax - nmin) * (double)i / 7;
	bw = (nmax - nmin) / 7 * 0.75;
	len = (size_t)sprintf(s, "q_max_curve=");
	for (j = 0; j < ns; j++) {
		q = 0;
		for (i = 0; i < f->npt; i++)
			if (fabs(f->pt[i].n_rpm - sp[j]) <= bw)
				q = fmax(q, f->pt[i].q_pu);
		if (e->full_load.n > 0) {
			double pfl = eng_full_load_kw(e, sp[j]), bs = 0;
			double best = HUGE_VAL, d;

			for (i = 0; i < f->npt && pfl > 0; i++) {
				d = fabs(f->pt[i].n_rpm - sp[j]) / nmax +
				    fabs(f->pt[i].pe_kw - pfl) / pfl;
				if (d < best) {
					best = d;
					bs = f->pt[i].bsfc_g_kwh;
				}
			}
			if (pfl > 0)
				q = fmax(q, bs * pfl / 3.6e6 * 120 /
				    (e->cylinders * sp[j]) / q_r);
		}
		len += (size_t)sprintf(s + len, "%s%s:%s", j ? " " : "",
		    num_format(b1, round(sp[j]), 6),
		    num_format(b2, 1.1 * q, 4));
	}
	return s;
}

/*
 * Every MVEM key the base file lacks gets a start: a documented default,
 * or a scaling rule from the displacement, the rated point and the map.
 */
static void
rules(struct fit *f)
{
	struct eng *e = eng_load(f->o->base);
	double vd = e->vd_m3, vd_l = vd * 1e3, q_r, nr, pr, wmax = 0, cr;
	size_t i;
	enum eng_key k;
	char *qs;

	if (!e->set[ENG_K_rated_speed_rpm] || !e->set[ENG_K_rated_power_kw])
		die_at(e->path, 0, "missing key '%s' (mvem-fit scales the air "
		    "path from the rated point)", e->set[ENG_K_rated_speed_rpm]
		    ? "rated_power_kw" : "rated_speed_rpm");
	if (e->set[ENG_K_comp_flow_map])
		die_at(e->path, e->line[ENG_K_comp_flow_map], "mvem-fit fits "
		    "the ellipse compressor, not a tabulated one: remove "
		    "comp_flow_map");
	nr = e->num[ENG_K_rated_speed_rpm];
	pr = e->num[ENG_K_rated_power_kw];
	q_r = e->set[ENG_K_q_rated_mg] ? e->num[ENG_K_q_rated_mg] * 1e-6 :
	    rated_fuel(f, e);
	for (i = 0; i < f->npt; i++) {
		struct fit_point *p = &f->pt[i];

		p->mf_kg_s = p->bsfc_g_kwh * p->pe_kw / 3.6e6;
		p->q_pu = p->mf_kg_s * 120 / (e->cylinders * p->n_rpm * q_r);
		p->eta_i = eng_eta_i(e, p->n_rpm, p->pe_kw, p->bsfc_g_kwh);
		/* the range --build-map accepts: friction from a motoring
		 * curve can push light-load points past what is physical */
		if (!(p->eta_i > 0.01 && p->eta_i < 0.99))
			die_at(f->o->input ? f->o->input : "<stdin>", p->line,
			    "indicated efficiency %g (Eq. 4 with the base "
			    "file's friction) outside (0.01, 0.99)", p->eta_i);
		p->src.kind = MVEM_SRC_CONST;
		p->src.c = p->eta_i;
		if (!isnan(p->meas[FO_NTC]))
			wmax = fmax(wmax, p->meas[FO_NTC]);
	}
	for (k = 0; k < ENG_NKEYS; k++)
		if (e->set[k])
			f->how[k] = HOW_BASE;
	f->base_fall = e->set[ENG_K_wg_fall_kpa] || e->set[ENG_K_wg_fall_rpm];
	/* ambient, gases: documented defaults (ISO 3046-1-like conditions) */
	set_default(f, ENG_K_p_amb_kpa, 100, HOW_DEFAULT, "default");
	set_default(f, ENG_K_t_amb_k, 298, HOW_DEFAULT, "default");
	set_default(f, ENG_K_t_cool_k, 298, HOW_DEFAULT, "default");
	set_default(f, ENG_K_eps_af, 0.01, HOW_DEFAULT, "default");
	set_default(f, ENG_K_eps_ic, 0.03, HOW_DEFAULT, "default");
	set_default(f, ENG_K_p_es_kpa, 105, HOW_DEFAULT, "default");
	set_default(f, ENG_K_r_air_j_kgk, 287, HOW_DEFAULT, "default");
	set_default(f, ENG_K_cp_air_j_kgk, 1005, HOW_DEFAULT, "default");
	set_default(f, ENG_K_gamma_air, 1.4, HOW_DEFAULT, "default");
	set_default(f, ENG_K_r_exh_j_kgk, 286, HOW_DEFAULT, "default");
	set_default(f, ENG_K_cp_exh_j_kgk, 1150, HOW_DEFAULT, "default");
	set_default(f, ENG_K_gamma_exh, 1.331, HOW_DEFAULT, "default");
	set_default(f, ENG_K_afr_stoich, 14.5, HOW_DEFAULT, "default "
	    "(diesel)");
	/* volumes and inertias: dynamic only */
	set_default(f, ENG_K_v_im_m3, 1.5 * vd, HOW_SCALED, "1.5 x "
	    "displacement (dynamics only)");
	set_default(f, ENG_K_v_em_m3, 0.9 * vd, HOW_SCALED, "0.9 x "
	    "displacement (dynamics only)");
	set_default(f, ENG_K_j_e_kgm2, 0.5 * vd_l, HOW_SCALED, "0.5 kg m2 "
	    "per litre of displacement (dynamics only)");
	/* compressor size: tip speed 500 m/s at the highest measured
	 * turbocharger speed, or scaled from the rated air flow */
	cr = wmax > 0 ? 500 / wmax : 0.072 * sqrt(rated_air(f, e) / 1.06);
	set_default(f, ENG_K_comp_r_m, cr, HOW_SCALED, wmax > 0 ? "tip speed "
	    "500 m/s at the highest measured turbocharger speed" : "0.072 m x "
	    "sqrt(rated air flow / 1.06 kg/s), the air of lambda 1.6 at the "
	    "rated fuel (turbomachinery similarity)");
	set_default(f, ENG_K_j_tc_kgm2, 5e-3 * pow(cr / 0.072, 5), HOW_SCALED,
	    "5e-3 kg m2 x (comp_r_m / 0.072 m)^5 (dynamics only)");
	set_default(f, ENG_K_comp_w_n_rad_s, wmax > 0 ? wmax * sqrt(298 /
	    298.0) : 470 / cr, HOW_SCALED, wmax > 0 ? "the highest measured "
	    "turbocharger speed (N = 1)" : "tip speed 470 m/s at N = 1");
	set_default(f, ENG_K_comp_t_ref_k, 298, HOW_DEFAULT, "default");
	set_default(f, ENG_K_comp_p_ref_kpa, 100, HOW_DEFAULT, "default");
	set_default(f, ENG_K_comp_eta_max, 0.78, HOW_DEFAULT, "default: "
	    "not separable from the turbine's without the temperature after "
	    "the compressor");
	set_default(f, ENG_K_comp_mu_opt, 0.62, HOW_DEFAULT, "default");
	set_default(f, ENG_K_comp_n_opt, 0.85, HOW_DEFAULT, "default");
	set_default(f, ENG_K_comp_q_mu, 1.0, HOW_DEFAULT, "default");
	set_default(f, ENG_K_comp_q_n, 0.4, HOW_DEFAULT, "default");
	set_default(f, ENG_K_comp_psi_max, 1.4, HOW_DEFAULT, "start");
	set_default(f, ENG_K_comp_psi_n1, 0, HOW_DEFAULT, "default: a head "
	    "coefficient that does not change with speed");
	set_default(f, ENG_K_comp_psi_n2, 0, HOW_DEFAULT, "default: a head "
	    "coefficient that does not change with speed");
	set_default(f, ENG_K_comp_peak_mu, 0, HOW_DEFAULT, "default: no "
	    "left branch");
	set_default(f, ENG_K_comp_peak_mu_n1, 0, HOW_DEFAULT, "default");
	set_default(f, ENG_K_comp_left_c, 1, HOW_DEFAULT, "default");
	set_default(f, ENG_K_comp_flow_tau_s, 0.02, HOW_DEFAULT, "default "
	    "(dynamics only)");
	set_default(f, ENG_K_comp_a0_kg_s, 0.17 * pow(cr / 0.072, 2),
	    HOW_SCALED, "start");
	set_default(f, ENG_K_comp_a1_kg_s, 1.65 * pow(cr / 0.072, 2),
	    HOW_SCALED, "start");
	set_default(f, ENG_K_comp_a2_kg_s, -0.11 * pow(cr / 0.072, 2),
	    HOW_SCALED, "start");
	set_default(f, ENG_K_cool_eff, 0.9, HOW_DEFAULT, "start");
	set_default(f, ENG_K_ve_e0, 0.9, HOW_DEFAULT, "start");
	set_default(f, ENG_K_ve_e1, 0.04, HOW_DEFAULT, "start");
	set_default(f, ENG_K_ve_e2, -0.02, HOW_DEFAULT, "start");
	set_default(f, ENG_K_turb_area_m2, 2e-3 * vd / 0.03359, HOW_SCALED,
	    "start");
	set_default(f, ENG_K_turb_pi_lin, 0.98, HOW_DEFAULT, "default");
	set_default(f, ENG_K_turb_flow_exp, 2, HOW_DEFAULT, "start (the "
	    "ellipse)");
	set_default(f, ENG_K_turb_r_m, 0.9 * cr, HOW_SCALED, "0.9 x "
	    "comp_r_m");
	set_default(f, ENG_K_turb_eta_max, 0.76, HOW_DEFAULT, "default: "
	    "not separable from the turbine area without p_em");
	set_default(f, ENG_K_turb_bsr_opt, 0.68, HOW_DEFAULT, "default");
	set_default(f, ENG_K_turb_c_m, 1.5, HOW_DEFAULT, "default");
	set_default(f, ENG_K_wg_area_m2, 1.5e-3 * vd / 0.03359, HOW_SCALED,
	    "start");
	set_default(f, ENG_K_wg_p_open_kpa, 235, HOW_DEFAULT, "start");
	set_default(f, ENG_K_wg_p_full_kpa, 300, HOW_DEFAULT, "start");
	set_default(f, ENG_K_wg_fall_rpm, nr, HOW_SCALED, "the rated speed");
	set_default(f, ENG_K_wg_fall_kpa, 0, HOW_DEFAULT, "start: the "
	    "pressures do not fall");
	set_default(f, ENG_K_wall_loss_frac, 0.18, HOW_DEFAULT, "start");
	set_default(f, ENG_K_wall_loss_load, 0, HOW_DEFAULT, "default: a "
	    "wall loss that does not change with load");
	/* fuel system, governor, loads */
	set_default(f, ENG_K_q_rated_mg, q_r * 1e6, HOW_SCALED, "the fuel of "
	    "the measured point nearest the rated point");
	qs = qmax_curve(f, e, q_r);
	if (f->defaults[ENG_K_q_max_curve] == NULL) {
		f->defaults[ENG_K_q_max_curve] = qs;
		f->how[ENG_K_q_max_curve] = HOW_SCALED;
		f->note[ENG_K_q_max_curve] = estrdup("10 % above the most "
		    "fuel measured or needed on the full-load curve");
	} else
		free(qs);
	set_default(f, ENG_K_lambda_min, 1.2, HOW_DEFAULT, "start");
	set_default(f, ENG_K_gov_kp, 10, HOW_DEFAULT, "default (tune from "
	    "transient data)");
	set_default(f, ENG_K_gov_ti_s, 0.5, HOW_DEFAULT, "default (tune from "
	    "transient data)");
	set_default(f, ENG_K_overspeed_gov, 1.15, HOW_DEFAULT, "default "
	    "(IACS UR M3)");
	set_default(f, ENG_K_overspeed_trip, 1.20, HOW_DEFAULT, "default "
	    "(IACS UR M3)");
	set_default(f, ENG_K_prop_k_nm_rpm2, eng_torque_nm(pr, nr) / (nr *
	    nr), HOW_SCALED, "rated torque at rated speed");
	set_default(f, ENG_K_gen_eff, 0.95, HOW_DEFAULT, "default");
	for (k = 0; k < ENG_NKEYS; k++)
		if (e->set[k]) {
			free(f->defaults[k]);
			f->defaults[k] = NULL;
			f->how[k] = HOW_BASE;
		}
	eng_free(e);
}

/* The base file with every MVEM key filled, and the model from it. */
static void
load_engine(struct fit *f)
{
	const char *set[ENG_NKEYS];
	size_t n = 0;
	int k;

	for (k = 0; k < ENG_NKEYS; k++)
		if (f->defaults[k] != NULL)
			set[n++] = f->defaults[k];
	f->e = eng_load_set(f->o->base, set, n);
	mvem_par_init(&f->par, f->e);
	for (k = 0; k < FP_N; k++)
		f->v0[k] = f->e->num[fit_par_info[k].key];
	/* a base file's left branch is held with --fix, else no more than
	 * stage 4b's to find: the fit starts without one */
	for (k = FP_MUS0; k <= FP_MUS1; k++)
		if (!(f->o->fixed != NULL && f->o->fixed[k]))
			f->v0[k] = 0;
	memcpy(f->v, f->v0, sizeof(f->v));
	fit_set_par(&f->par, f->v);
}

/* Steady state of one point at its measured fuel and eta_i. */
static int
solve_point(const struct mvem_par *p, const struct fit_point *pt,
    double *x, struct mvem_out *o)
{
	struct mvem_in in;

	memset(&in, 0, sizeof(in));
	in.mode = MVEM_FUEL;
	in.n_set_rpm = pt->n_rpm;
	in.q_fix_pu = pt->q_pu;
	in.src = &pt->src;
	return mvem_steady_solve(p, &in, x, o);
}

/* The order of the warm-started chain: by speed line (speeds within
 * LINE_GAP r/min of the previous one), then by power. */
#define LINE_GAP 20
static const struct fit_point *cmp_base;

static int
cmp_speed(const void *a, const void *b)
{
	double p = cmp_base[*(const size_t *)a].n_rpm;
	double q = cmp_base[*(const size_t *)b].n_rpm;

	return (p > q) - (p < q);
}

static int
cmp_power(const void *a, const void *b)
{
	double p = cmp_base[*(const size_t *)a].pe_kw;
	double q = cmp_base[*(const size_t *)b].pe_kw;

	return (p > q) - (p < q);
}

static size_t *
chain_order(const struct fit *f)
{
	size_t *ord = emalloc(f->npt * sizeof(*ord)), i, a, b;

	for (i = 0; i < f->npt; i++)
		ord[i] = i;
	cmp_base = f->pt;
	qsort(ord, f->npt, sizeof(*ord), cmp_speed);
	for (a = 0; a < f->npt; a = b) {
		for (b = a + 1; b < f->npt && f->pt[ord[b]].n_rpm -
		    f->pt[ord[b - 1]].n_rpm <= LINE_GAP; b++)
			;
		qsort(ord + a, b - a, sizeof(*ord), cmp_power);
	}
	return ord;
}

/*
 * Solve the points (all, or the fitted ones) with parameters p into
 * f->x and f->out, each started from the previous one in speed and
 * power order; returns the number that did not converge.
 */
static int
solve_chain(struct fit *f, const struct mvem_par *p, int all)
{
	size_t *ord = chain_order(f), i, j;
	double x[MVEM_NX];
	int bad = 0;

	mvem_cold_state(p, f->pt[ord[0]].n_rpm, 0.1, x);
	for (i = 0; i < f->npt; i++) {
		j = ord[i];
		if (!all && !in_fit(f, j))
			continue;
		f->conv[j] = solve_point(p, &f->pt[j], x, &f->out[j]) >= 0;
		if (!f->conv[j]) {
			/* again from a cold start at the point's speed */
			mvem_cold_state(p, f->pt[j].n_rpm, f->pt[j].q_pu, x);
			f->conv[j] = solve_point(p, &f->pt[j], x,
			    &f->out[j]) >= 0;
		}
		if (!f->conv[j]) {
			bad++;
			mvem_cold_state(p, f->pt[j].n_rpm, 0.1, x);
			continue;
		}
		memcpy(f->x + j * MVEM_NX, x, sizeof(x));
	}
	free(ord);
	return bad;
}

/* The measured value, or NaN: air from lambda and fuel when only lambda
 * was measured (lambda = air / (14.5 fuel), data/README). */
static double
meas_air(const struct fit_point *p)
{
	if (!isnan(p->meas[FO_AIR]))
		return p->meas[FO_AIR];
	if (!isnan(p->meas[FO_LAMBDA]))
		return p->meas[FO_LAMBDA] * 14.5 * p->mf_kg_s;
	return NUM_NAN;
}

/*
 * Stage 1, volumetric efficiency (E4): eta_v from air flow, boost and
 * intake temperature at each point, divided by the residual-gas factor
 * of the start model, then e0 + e1 v + e2 v^2 by linear least squares.
 */
static void
stage_ve(struct fit *f)
{
	double *a = emalloc(f->npt * 4 * sizeof(double)), *b = a + 3 * f->npt;
	double c[3], nu, w, tim, res, nmin = HUGE_VAL, nmax = 0;
	size_t i, m = 0, ncol;
	const struct mvem_par *p = &f->par;

	for (i = 0; i < f->npt; i++) {
		const struct fit_point *pt = &f->pt[i];
		const struct mvem_out *o = &f->out[i];
		const double *x = f->x + i * MVEM_NX;

		w = meas_air(pt);
		if (!pt->train || !f->conv[i] || isnan(w) ||
		    isnan(pt->meas[FO_PIM]))
			continue;
		tim = isnan(pt->meas[FO_TIM]) ? o->t_im : pt->meas[FO_TIM];
		res = (p->rc - pow(x[MVEM_PEM] / x[MVEM_PIM], p->inv_ga)) *
		    p->inv_rc1;
		nu = pt->n_rpm * p->inv_nr;
		/* rows scaled by 1/eta_v: relative errors */
		b[m] = w * tim / (pt->meas[FO_PIM] * p->k_we * pt->n_rpm) /
		    res;
		a[3 * m] = 1 / b[m];
		a[3 * m + 1] = nu / b[m];
		a[3 * m + 2] = nu * nu / b[m];
		b[m] = 1;
		nmin = fmin(nmin, nu);
		nmax = fmax(nmax, nu);
		m++;
	}
	if (m < MIN_POINTS) {
		free(a);
		return;
	}
	/* fewer distinct speeds than 3 determine fewer coefficients */
	ncol = nmax - nmin > 0.2 ? 3 : nmax - nmin > 0.05 ? 2 : 1;
	if (ncol < 3)
		for (i = 0; i < m; i++)
			memmove(a + ncol * i, a + 3 * i, ncol * sizeof(double));
	if (lsq_linear(a, b, m, ncol, c) == 0) {
		stage_set(f, FP_VE0, c[0]);
		stage_set(f, FP_VE1, ncol > 1 ? c[1] : 0);
		stage_set(f, FP_VE2, ncol > 2 ? c[2] : 0);
	}
	free(a);
	PROGRESS(f, "stage 1: volumetric efficiency from %g points (e0 %g)",
	    (double)m, f->v[FP_VE0]);
}

/*
 * Stage 2, charge-air cooler (E3): T_im = (1 - eps) T_c + eps T_cool is
 * linear in (1 - eps) and eps T_cool: the effectiveness and the coolant
 * temperature from the intake temperature by least squares on relative
 * errors, with the compressor outlet temperature T_c of the start model
 * at the measured boost (the unboosted points fix the coolant).
 */
static void
stage_cooler(struct fit *f)
{
	const struct mvem_par *p = &f->par;
	double *a = emalloc(3 * f->npt * sizeof(double)), *b = a + 2 * f->npt;
	double c[2], pic, tc, tmax = 0, tmin = HUGE_VAL;
	size_t i, m = 0;

	for (i = 0; i < f->npt; i++) {
		const struct fit_point *pt = &f->pt[i];

		if (!pt->train || !f->conv[i] || isnan(pt->meas[FO_TIM]) ||
		    isnan(pt->meas[FO_PIM]))
			continue;
		pic = fmax(pt->meas[FO_PIM] * p->k_pic, 1);
		tc = p->t_amb * (1 + (pow(pic, p->ka) - 1) / f->out[i].eta_c);
		a[2 * m] = tc / pt->meas[FO_TIM];
		a[2 * m + 1] = 1 / pt->meas[FO_TIM];
		b[m++] = 1;
		tmax = fmax(tmax, tc);
		tmin = fmin(tmin, tc);
	}
	/* without a spread of compressor temperatures only eps is fitted */
	if (m >= MIN_POINTS && tmax - tmin > 20 && lsq_linear(a, b, m, 2, c)
	    == 0 && c[0] < 1 && c[0] > 0) {
		stage_set(f, FP_COOL, fmin(fmax(1 - c[0], fit_par_info[FP_COOL].lo),
		    fit_par_info[FP_COOL].hi));
		stage_set(f, FP_TCOOL, fmin(fmax(c[1] / (1 - c[0]),
		    fit_par_info[FP_TCOOL].lo), fit_par_info[FP_TCOOL].hi));
		PROGRESS(f, "stage 2: charge-air cooler from %zu points (eps "
		    "%g, coolant %g K)", m, f->v[FP_COOL], f->v[FP_TCOOL]);
	}
	free(a);
}

/*
 * Stage 3, exhaust temperature (E10): the wall-loss fraction from the
 * energy balance, T_em = T_im + (1 - eta_i - xi_w - xi_q (q - 1)) Hu /
 * cp_e mf / (W + mf), linear in xi_w and xi_q: least squares on relative
 * errors.
 */
static void
stage_wall_loss(struct fit *f)
{
	const struct mvem_par *p = &f->par;
	double *a = emalloc(3 * f->npt * sizeof(double)), *b = a + 2 * f->npt;
	double c[2], w, tim, k, t, qmin = HUGE_VAL, qmax = 0;
	size_t i, m = 0;

	for (i = 0; i < f->npt; i++) {
		const struct fit_point *pt = &f->pt[i];

		if (!pt->train || !f->conv[i] || isnan(pt->meas[FO_TEM]))
			continue;
		w = meas_air(pt);
		if (isnan(w))
			w = f->out[i].w_e;
		tim = isnan(pt->meas[FO_TIM]) ? f->out[i].t_im :
		    pt->meas[FO_TIM];
		k = p->hu_cpe * pt->mf_kg_s / (w + pt->mf_kg_s);
		t = pt->meas[FO_TEM];
		a[2 * m] = k / t;
		a[2 * m + 1] = (pt->q_pu - 1) * k / t;
		b[m++] = (tim + (1 - pt->eta_i) * k - t) / t;
		qmin = fmin(qmin, pt->q_pu);
		qmax = fmax(qmax, pt->q_pu);
	}
	if (m >= MIN_POINTS && lsq_linear(a, b, m, qmax - qmin > 0.2 ? 2 : 1,
	    c) == 0) {
		if (!(qmax - qmin > 0.2))
			c[1] = 0;
		stage_set(f, FP_XIW, fmin(fmax(c[0], fit_par_info[FP_XIW].lo),
		    fit_par_info[FP_XIW].hi));
		stage_set(f, FP_XIQ, fmin(fmax(c[1], fit_par_info[FP_XIQ].lo),
		    fit_par_info[FP_XIQ].hi));
		PROGRESS(f, "stage 3: wall-loss fraction from %zu points (xi_w "
		    "%g, per p.u. fuel %g)", m, f->v[FP_XIW], f->v[FP_XIQ]);
	}
	free(a);
}

/* The compressor's points for stage 4: corrected flow ms, pressure
 * ratio, corrected speed. */
struct cp_point {
	double ms, pic, wc;
};

/*
 * Linear least squares of m_max(N) = a0 + a1 N + a2 N^2 (coef) for the
 * head of p (E1) and a peak at mu_s m_max, every point taken on the right
 * branch: m = m_max (mu_s + (1 - mu_s) sqrt(1 - (Pi / Pi_max)^2)).
 * Returns the cost, or HUGE_VAL when a point lies above the peak's
 * pressure ratio.
 */
static double
comp_axes(const struct mvem_par *p, const struct cp_point *c, size_t m,
    double mu_s, double *coef)
{
	double *a = emalloc(4 * m * sizeof(double)), *b = a + 3 * m;
	double r, mmax, n, cost = 0, fit;
	size_t i;

	for (i = 0; i < m; i++) {
		r = c[i].pic / mvem_comp_pimax(p, c[i].wc);
		if (!(r < 0.995)) {
			free(a);
			return HUGE_VAL;
		}
		mmax = c[i].ms / (mu_s + (1 - mu_s) * sqrt(1 - r * r));
		n = c[i].wc * p->inv_wn;
		a[3 * i] = 1 / mmax;
		a[3 * i + 1] = n / mmax;
		a[3 * i + 2] = n * n / mmax;
		b[i] = 1;
	}
	if (lsq_linear(a, b, m, 3, coef) != 0)
		cost = HUGE_VAL;
	for (i = 0; i < m && cost < HUGE_VAL; i++) {
		fit = a[3 * i] * coef[0] + a[3 * i + 1] * coef[1] +
		    a[3 * i + 2] * coef[2];
		cost += (fit - 1) * (fit - 1);
	}
	free(a);
	return cost;
}

/* Stage 4a's cost: the speed lines of a constant head Psi_max = psi
 * peaking at zero flow (comp_axes). */
static double
comp_cost(const struct mvem_par *p, const struct cp_point *c, size_t m,
    double psi, double *coef)
{
	struct mvem_par q = *p;

	q.c_psi = psi;
	q.c_psi1 = q.c_psi2 = 0;
	return comp_axes(&q, c, m, 0, coef);
}

/* The points of the compressor refinement, and the model. */
struct cp_fit {
	const struct mvem_par *p;
	const struct cp_point *c;
	size_t m;
};

/* Stage 4b's parameters: the head, the flow semi-axes, the left branch. */
static const enum fit_par cp_key[] = { FP_PSI, FP_PSI1, FP_PSI2, FP_A0,
    FP_A1, FP_A2, FP_MUS0, FP_MUS1, FP_CL };
#define CP_NP (sizeof(cp_key) / sizeof(cp_key[0]))
#define CP_NRIGHT 6		/* the first six: the right branch alone */
#define LEFT_F 10		/* F statistic a left branch must beat */
#define NPEAK 10		/* the peaks its fit starts from */

/* The refinement's residuals: the relative error of the speed line's
 * pressure ratio at each point's corrected flow and speed (E1, E2) at
 * the parameters v (cp_key's order). */
static int
comp_resid(void *ctx, const double *v, double *r, size_t slot)
{
	const struct cp_fit *cf = ctx;
	struct mvem_par q = *cf->p;
	size_t i;

	(void)slot;
	q.c_psi = v[0];
	q.c_psi1 = v[1];
	q.c_psi2 = v[2];
	q.c_a0 = v[3];
	q.c_a1 = v[4];
	q.c_a2 = v[5];
	q.c_peak0 = v[6];
	q.c_peak1 = v[7];
	q.c_left = v[8];
	for (i = 0; i < cf->m; i++)
		r[i] = mvem_comp_pi_line(&q, cf->c[i].ms, cf->c[i].wc, NULL) /
		    cf->c[i].pic - 1;
	return 0;
}

/*
 * Levenberg-Marquardt on comp_resid from w (updated): the right branch
 * alone (left 0: the peak at zero flow) or with the left branch (1); with
 * a head that does not change with speed, k1 and k2 held at w, the right
 * branch alone (-1) or with the left branch (2); keys --fix holds stay at
 * w.  Returns the sum of squares, HUGE_VAL when the fit fails.
 */
static double
comp_lm(struct fit *f, struct cp_fit *cf, double *w, int left)
{
	struct lsq_problem pr;
	struct lsq_result res;
	double lo[CP_NP], hi[CP_NP], typ[CP_NP];
	size_t j;

	for (j = 0; j < CP_NP; j++) {
		lo[j] = fit_par_info[cp_key[j]].lo;
		hi[j] = fit_par_info[cp_key[j]].hi;
		typ[j] = j < 3 || j >= CP_NRIGHT ? 0.1 : fmax(fabs(f->v[FP_A0]),
		    fabs(f->v[FP_A1]));
		if ((f->o->fixed != NULL && f->o->fixed[cp_key[j]]) ||
		    (left <= 0 && j >= CP_NRIGHT) || ((left < 0 || left == 2) &&
		    (j == 1 || j == 2)))
			lo[j] = hi[j] = w[j];
	}
	pr = (struct lsq_problem){ .np = CP_NP, .nr = cf->m,
	    .resid = comp_resid, .ctx = cf, .lo = lo, .hi = hi, .typ = typ,
	    .threads = 1 };
	if (lsq_fit(&pr, w, &res) != 0)
		return HUGE_VAL;
	return 2 * res.cost;
}

/*
 * A start of the left branch's fit at the peak w[6]: the head of w, or
 * (constant 1) the constant head whose speed lines fit best, a scan as
 * in stage 4a; then the flow semi-axes by comp_axes.  Keys --fix holds
 * keep their values.
 */
static void
left_start(struct fit *f, const struct cp_point *c, size_t m, double *w,
    int constant)
{
	struct mvem_par q = f->par;
	double ax[3], psi, cost, best = HUGE_VAL;
	const unsigned char *fx = f->o->fixed;

	q.c_psi = w[0];
	q.c_psi1 = w[1];
	q.c_psi2 = w[2];
	if (constant && !(fx != NULL && (fx[FP_PSI] || fx[FP_PSI1] ||
	    fx[FP_PSI2]))) {
		q.c_psi1 = q.c_psi2 = 0;
		for (psi = 0.3; psi <= 3.0001; psi *= 1.03) {
			q.c_psi = psi;
			if ((cost = comp_axes(&q, c, m, w[6], ax)) < best) {
				best = cost;
				w[0] = psi;
			}
		}
		w[1] = w[2] = 0;
		q.c_psi = w[0];
	}
	if (!(fx != NULL && (fx[FP_A0] || fx[FP_A1] || fx[FP_A2])) &&
	    comp_axes(&q, c, m, w[6], ax) < HUGE_VAL)
		memcpy(w + 3, ax, sizeof(ax));
}

/*
 * Stage 4b: the speed lines and a head coefficient that changes with
 * speed, Psi_max(N) (E1), by nonlinear least squares on the pressure
 * ratio, from stage 4a's constant Psi_max.  A real compressor's head
 * rises or falls with the tip Mach number; a constant one leaves a
 * speed-dependent error of several per cent in boost.  Then the same
 * with a left branch (the peak at mu_s m_max, E2): kept where it lowers
 * the squares by more than chance would (F above LEFT_F for its three
 * parameters), as on an engine run left of the peak at low speed.
 */
static void
refine_compressor(struct fit *f, const struct cp_point *c, size_t m)
{
	static const double peak[NPEAK] = { 0.2, 0.25, 0.3, 0.35, 0.4, 0.45,
	    0.5, 0.55, 0.6, 0.65 };
	struct cp_fit cf = { &f->par, c, m };
	double v[CP_NP], w[CP_NP], vl[CP_NP], best = HUGE_VAL, bl = HUGE_VAL;
	double cost, fstat = 0, bc = HUGE_VAL, vc[CP_NP];
	size_t j, start;
	int left = 0, held, constant = 0;

	/* two starts: stage 4a's speed lines, and a choke flow that does
	 * not change with speed (its value at N = 1); the better wins;
	 * starts 2 and 3 the same with the head held constant */
	for (start = 0; start < 4; start++) {
		for (j = 0; j < CP_NP; j++)
			w[j] = f->v[cp_key[j]];
		/* the right branch alone: the peak at zero flow, unless
		 * --fix holds it elsewhere */
		for (j = CP_NRIGHT; j < CP_NRIGHT + 2; j++)
			if (!(f->o->fixed != NULL && f->o->fixed[cp_key[j]]))
				w[j] = 0;
		if (start % 2 == 1 && !(f->o->fixed != NULL &&
		    (f->o->fixed[FP_A0] || f->o->fixed[FP_A1] ||
		    f->o->fixed[FP_A2]))) {
			w[3] = mvem_comp_mmax(&f->par, 1);
			w[4] = w[5] = 0;
		}
		/* the constant head: k1 = k2 = 0 unless --fix holds them */
		for (j = 1; start >= 2 && j <= 2; j++)
			if (!(f->o->fixed != NULL && f->o->fixed[cp_key[j]]))
				w[j] = 0;
		if (start < 2 && (cost = comp_lm(f, &cf, w, 0)) < best) {
			best = cost;
			memcpy(v, w, sizeof(v));
		} else if (start >= 2 && (cost = comp_lm(f, &cf, w, -1)) < bc) {
			bc = cost;
			memcpy(vc, w, sizeof(vc));
		}
	}
	/* the head's change with speed is kept where it lowers the squares
	 * by more than chance would (F above LEFT_F for k1, k2): fitted to
	 * scatter alone it bends the head at the ends of the speed range,
	 * and a demo 12 t engine made by the model found no steady state */
	if (bc < HUGE_VAL && !(f->o->fixed != NULL && (f->o->fixed[FP_PSI1] ||
	    f->o->fixed[FP_PSI2])) && !(m > 2 * CP_NP && best < HUGE_VAL &&
	    best > 0 && (bc - best) / 2 / (best / (double)(m - CP_NRIGHT)) >
	    LEFT_F)) {
		best = bc;
		memcpy(v, vc, sizeof(v));
		constant = 1;
	}
	if (best == HUGE_VAL)
		return;
	/* the left branch from a few peaks, each from the right branch's
	 * head and from the best constant head, the flow semi-axes for
	 * each by comp_axes */
	for (start = 0; m > 2 * CP_NP && start < 2 * NPEAK; start++) {
		memcpy(w, v, sizeof(w));
		if (!(f->o->fixed != NULL && f->o->fixed[FP_MUS0]))
			w[CP_NRIGHT] = peak[start / 2];
		left_start(f, c, m, w, start % 2);
		if ((cost = comp_lm(f, &cf, w, constant ? 2 : 1)) < bl) {
			bl = cost;
			memcpy(vl, w, sizeof(vl));
		}
	}
	if (bl < best && bl > 0)
		fstat = (best - bl) / (CP_NP - CP_NRIGHT) / (bl / (double)(m -
		    CP_NP));
	/* held by --fix at a peak above zero flow, the left branch stays */
	held = f->o->fixed != NULL && f->o->fixed[FP_MUS0] &&
	    v[CP_NRIGHT] > 0;
	if (bl < HUGE_VAL && (held || (fstat > LEFT_F && (vl[CP_NRIGHT] > 0 ||
	    vl[CP_NRIGHT + 1] > 0)))) {
		memcpy(v, vl, sizeof(v));
		left = 1;
	}
	/* without one, the peak at zero flow (v holds it there) */
	for (j = 0; j < (left ? CP_NP : CP_NRIGHT + 2); j++)
		stage_set(f, cp_key[j], v[j]);
	fit_set_par(&f->par, f->v);
	if (left && !f->e->set[ENG_K_comp_left_tau_s]) {
		f->how[ENG_K_comp_left_tau_s] = HOW_SCALED;
		free(f->note[ENG_K_comp_left_tau_s]);
		f->note[ENG_K_comp_left_tau_s] = estrdup("twice the intake "
		    "manifold's filling time at idle, 2 V_im / (0.9 V_d n_idle "
		    "/ 120) (dynamics only)");
	}
	PROGRESS(f, "stage 4b: %s (F %g; rms %g without it, %g with it)",
	    left ? "a left branch" : "no left branch", fstat,
	    sqrt(best / (double)m), bl < HUGE_VAL ? sqrt(bl / (double)m) : 0);
}

/*
 * Stage 4a, compressor flow (E2): each point's corrected flow, pressure
 * ratio and corrected speed lie on its speed line's ellipse; for a given
 * Psi_max the flow semi-axes m_max(N) follow by linear least squares, so
 * Psi_max is searched (a scan, then golden sections).  Stage 4b then
 * lets Psi_max change with speed.
 */
static void
stage_compressor(struct fit *f)
{
	struct mvem_par *p = &f->par;
	struct cp_point *c = emalloc(f->npt * sizeof(*c));
	double coef[3], best = HUGE_VAL, bpsi = 0, psi, cost, lo, hi, x1, x2;
	double c1, c2, g = (sqrt(5) - 1) / 2, w;
	size_t i, m = 0;
	int it;

	for (i = 0; i < f->npt; i++) {
		const struct fit_point *pt = &f->pt[i];

		w = meas_air(pt);
		if (!pt->train || isnan(w) || isnan(pt->meas[FO_PIM]) ||
		    isnan(pt->meas[FO_NTC]))
			continue;
		c[m].ms = w / p->k_wc;
		c[m].pic = fmax(pt->meas[FO_PIM] * p->k_pic, 1);
		c[m].wc = pt->meas[FO_NTC] * p->sqrt_tref_taf;
		m++;
	}
	if (m < MIN_POINTS) {
		free(c);
		return;
	}
	for (psi = 0.3; psi <= 3.0001; psi *= 1.03) {
		cost = comp_cost(p, c, m, psi, coef);
		if (cost < best) {
			best = cost;
			bpsi = psi;
		}
	}
	if (best == HUGE_VAL) {
		free(c);
		return;
	}
	lo = bpsi / 1.03;
	hi = bpsi * 1.03;
	x1 = hi - g * (hi - lo);
	x2 = lo + g * (hi - lo);
	c1 = comp_cost(p, c, m, x1, coef);
	c2 = comp_cost(p, c, m, x2, coef);
	for (it = 0; it < 40; it++) {
		if (c1 < c2) {
			hi = x2;
			x2 = x1;
			c2 = c1;
			x1 = hi - g * (hi - lo);
			c1 = comp_cost(p, c, m, x1, coef);
		} else {
			lo = x1;
			x1 = x2;
			c1 = c2;
			x2 = lo + g * (hi - lo);
			c2 = comp_cost(p, c, m, x2, coef);
		}
	}
	psi = (lo + hi) / 2;
	if (comp_cost(p, c, m, psi, coef) < HUGE_VAL) {
		stage_set(f, FP_PSI, psi);
		stage_set(f, FP_A0, coef[0]);
		stage_set(f, FP_A1, coef[1]);
		stage_set(f, FP_A2, coef[2]);
		fit_set_par(&f->par, f->v);
		refine_compressor(f, c, m);
	}
	free(c);
	PROGRESS(f, "stage 4: compressor speed lines from %g points "
	    "(Psi_max %g %+g (N - 1) %+g (N - 1)^2)", (double)m,
	    f->v[FP_PSI], f->v[FP_PSI1], f->v[FP_PSI2]);
}

/*
 * A full-load point: at 90 % or more of the full-load curve's power at
 * its speed, or without a curve there, the highest torque measured
 * within 1/30 of the map's speed range.
 */
static int
is_full_load(const struct fit *f, size_t i)
{
	double pfl = eng_full_load_kw(f->e, f->pt[i].n_rpm), nmin = HUGE_VAL;
	double nmax = 0, bw;
	size_t j;

	if (!isnan(pfl))
		return f->pt[i].pe_kw >= 0.9 * pfl;
	for (j = 0; j < f->npt; j++) {
		nmin = fmin(nmin, f->pt[j].n_rpm);
		nmax = fmax(nmax, f->pt[j].n_rpm);
	}
	bw = (nmax - nmin) / 30 + 1;
	for (j = 0; j < f->npt; j++)
		if (fabs(f->pt[j].n_rpm - f->pt[i].n_rpm) <= bw &&
		    f->pt[j].pe_kw > f->pt[i].pe_kw)
			return 0;
	return 1;
}

/* The boost target of a point: measured, or the fuel-map rule's. */
static double
target(const struct fit *f, size_t i, int k)
{
	return f->target[i * FO_NMEAS + k];
}

/*
 * Stage 5, turbine start (E11, E13): at the fitted point of highest
 * boost among those at the lowest speed with high load the wastegate is
 * taken as closed; the turbine power that drives the compressor there
 * gives the turbine pressure ratio, and the flow law the area.  The
 * wastegate opens just below the highest boost of the data.
 */
static void
start_turbine(struct fit *f)
{
	struct mvem_par *p = &f->par;
	double best = -1, nmin = HUGE_VAL, nmax = 0, pmax = 0, pim, w, tem;
	double pic, tc, pc, wt, x, pit, pem, fl, fpi, eta;
	size_t i, b = f->npt;

	for (i = 0; i < f->npt; i++)
		if (f->pt[i].train && !isnan(target(f, i, FO_PIM))) {
			nmin = fmin(nmin, f->pt[i].n_rpm);
			nmax = fmax(nmax, f->pt[i].n_rpm);
			pmax = fmax(pmax, target(f, i, FO_PIM));
		}
	for (i = 0; i < f->npt; i++) {
		if (!f->pt[i].train || isnan(pim = target(f, i, FO_PIM)))
			continue;
		/* regime 2: the lowest speed; 1: the lowest quarter */
		if (f->pt[i].n_rpm > nmin + (f->regime == 2 ? 1e-9 : 0.25 *
		    (nmax - nmin)))
			continue;
		if (pim > best) {
			best = pim;
			b = i;
		}
	}
	if (b == f->npt || !(best > 1.05 * p->p_amb))
		return;
	w = target(f, b, FO_AIR);
	if (isnan(w))
		w = f->out[b].w_e;
	tem = target(f, b, FO_TEM);
	if (isnan(tem))
		tem = f->out[b].t_em;
	pic = best * p->k_pic;
	eta = f->out[b].eta_c > 0.5 ? f->out[b].eta_c : 0.7;
	tc = p->t_amb * (1 + (pow(pic, p->ka) - 1) / eta);
	pc = w * p->cp_a * (tc - p->t_amb);
	wt = w + f->pt[b].mf_kg_s;
	x = pc / (wt * 0.95 * f->v[FP_ETAT] * p->cp_e * tem);
	if (!(x > 0 && x < 0.6))
		return;
	pit = pow(1 - x, 1 / p->ke);
	pem = p->p_es / pit;
	fl = mvem_turb_flow(p, p->t_pilin);
	fpi = pit <= p->t_pilin ? mvem_turb_flow(p, pit) :
	    fl * (1 - pit) / (1 - p->t_pilin);
	stage_set(f, FP_AT, wt / (pem * fpi / sqrt(p->r_e * tem)));
	/* regime 2: a wide-open wastegate holds the highest target */
	stage_set(f, FP_WGA, (f->regime == 2 ? 3 : 1) * f->v[FP_AT]);
	stage_set(f, FP_WGO, (f->regime == 2 ? 0.95 : 0.96) * pmax / 1e3);
	stage_set(f, FP_WGF, (f->regime == 2 ? 1.05 : 1.06) * pmax / 1e3);
	/* regime 2: the band falls above rated speed only where the
	 * lambda ceiling needs it (the whole-model fit) */
	if (f->regime == 2 && f->how[ENG_K_wg_fall_kpa] != HOW_BASE)
		stage_set(f, FP_WGFALL, 0);
	PROGRESS(f, "stage 5: turbine area %g m2 from the power balance at "
	    "%g r/min", f->v[FP_AT], f->pt[b].n_rpm);
}

/*
 * The whole-model fit, where the measured regime frees wg_fall_kpa, done
 * twice: with the fall held at its start and with it free; the fall is
 * kept where it lowers the squares by more than chance would (F above
 * LEFT_F for one parameter).  Free from the start alone, it went to its
 * bound on the TNO engine's model-made data with p_em (which have no
 * fall), with the turbine's efficiency at its bound too: held-out boost
 * 1.9 % off on average, 12.7 % at worst, against 0.4 % and 0.7 % held.
 */
static void
whole_fit_fall(struct fit *f)
{
	double v[FP_N], vh[FP_N], cost0, cost;
	enum fit_how how[ENG_NKEYS], hh[ENG_NKEYS];
	size_t nr = gf_nresid(f), np = 0;
	int k, iters;

	if (f->regime == 2 || !f->free_[FP_WGFALL]) {
		whole_fit(f);
		return;
	}
	for (k = 0; k < FP_N; k++)
		np += (size_t)f->free_[k];
	memcpy(v, f->v, sizeof(v));
	memcpy(how, f->how, sizeof(how));
	f->free_[FP_WGFALL] = 0;
	whole_fit(f);
	/* the held fit's result aside, the free one from the same start */
	memcpy(vh, f->v, sizeof(vh));
	memcpy(hh, f->how, sizeof(hh));
	cost0 = f->cost0;
	cost = f->cost;
	iters = f->iters;
	memcpy(f->v, v, sizeof(v));
	memcpy(f->how, how, sizeof(how));
	fit_set_par(&f->par, f->v);
	f->free_[FP_WGFALL] = 1;
	whole_fit(f);
	if (nr > np && f->cost > 0 && (cost - f->cost) / (f->cost /
	    (double)(nr - np)) > LEFT_F) {
		PROGRESS(f, "whole-model fit: wg_fall_kpa %g kept",
		    f->v[FP_WGFALL]);
		return;
	}
	memcpy(f->v, vh, sizeof(vh));
	memcpy(f->how, hh, sizeof(hh));
	f->cost0 = cost0;
	f->cost = cost;
	f->iters = iters;
	f->free_[FP_WGFALL] = 0;
	f->why_fixed[FP_WGFALL] = "the fall does not lower the squares by "
	    "more than chance would (F below 10)";
	fit_set_par(&f->par, f->v);
	PROGRESS(f, "whole-model fit: wg_fall_kpa held (F below %g)",
	    (double)LEFT_F);
}

/*
 * The sub-model fits' model, solved at every point it fits; where some
 * point finds no steady state, the turbine and wastegate areas of stage
 * 5 scaled by a few factors in turn, the first that solves every point
 * kept (stage 5 takes the wastegate as closed at one point, which a
 * wastegate already open there breaks: a model-made demo 12 t engine
 * came out with 3.3 times its turbine and one point unsolved).  Returns
 * the points still unsolved.
 */
static size_t
turbine_fallback(struct fit *f)
{
	static const double k[] = { 1, 0.7, 0.5, 0.35, 1.4, 2 };
	double at = f->v[FP_AT], wga = f->v[FP_WGA];
	const unsigned char *fx = f->o->fixed;
	size_t j, bad = 0;

	for (j = 0; j < sizeof(k) / sizeof(k[0]); j++) {
		if (j > 0 && fx != NULL && fx[FP_AT] && fx[FP_WGA])
			break;		/* nothing to scale */
		if (j > 0 && (fx == NULL || !fx[FP_AT]))
			f->v[FP_AT] = k[j] * at;
		if (j > 0 && (fx == NULL || !fx[FP_WGA]))
			f->v[FP_WGA] = k[j] * wga;
		fit_set_par(&f->par, f->v);
		if ((bad = (size_t)solve_chain(f, &f->par, 0)) == 0)
			break;
	}
	if (j > 0 && bad == 0)
		PROGRESS(f, "stage 5: turbine area %g m2 (%g x the power "
		    "balance's): every fitted point has a steady state",
		    f->v[FP_AT], k[j]);
	return bad;
}

/*
 * The fuel-map regime's targets at full load (calibration-notes.md):
 * the air of a target lambda, 1.45 up to the peak-torque speed rising to
 * 1.7 at rated speed, and the boost that puts that air through the
 * cylinders (E4) with the start's volumetric efficiency and cooler.  The
 * wall loss is set so that the hottest full-load point reaches 690 C
 * before the turbine (60 C under the 750 C a turbine takes: in use the
 * efficiency and lambda differ from these targets, and with 700 C the
 * smooth forest ran the demo 12 t engine at 751 C at 800 r/min).
 */
static void
pseudo_targets(struct fit *f)
{
	const struct mvem_par *p = &f->par;
	double npk = 0, tpk = 0, lam, w, tim, pim = 0, pic, tc, nu, ve, t;
	double xi = 0, k;
	size_t i;
	int it;

	for (i = 0; i < f->npt; i++) {
		t = eng_torque_nm(f->pt[i].pe_kw, f->pt[i].n_rpm);
		if (t > tpk) {
			tpk = t;
			npk = f->pt[i].n_rpm;
		}
	}
	for (i = 0; i < f->npt; i++) {
		/* above rated speed the governor takes the load off */
		if (!f->pt[i].train || !is_full_load(f, i) ||
		    f->pt[i].n_rpm > 1.02 * p->n_r_rpm)
			continue;
		lam = f->pt[i].n_rpm <= npk ? 1.45 : 1.45 + 0.25 *
		    fmin((f->pt[i].n_rpm - npk) / (p->n_r_rpm - npk + 1e-9),
		    1);
		w = lam * p->afs * f->pt[i].mf_kg_s;
		nu = f->pt[i].n_rpm * p->inv_nr;
		ve = p->ve0 + nu * (p->ve1 + nu * p->ve2);
		tim = p->t_cool + 20;
		for (it = 0; it < 20; it++) {
			pim = w * tim / (ve * p->k_we * f->pt[i].n_rpm);
			pic = fmax(pim * p->k_pic, 1);
			tc = p->t_amb * (1 + (pow(pic, p->ka) - 1) / 0.74);
			tim = tc - p->cool_eff * (tc - p->t_cool);
		}
		f->target[i * FO_NMEAS + FO_PIM] = pim;
		if (w > f->size_air) {
			f->size_air = w;
			f->size_pim = pim;
		}
		/* the wall loss that keeps this point at 690 C (E10) */
		k = p->hu_cpe * f->pt[i].mf_kg_s / (w + f->pt[i].mf_kg_s);
		xi = fmax(xi, 1 - f->pt[i].eta_i - (690 + T0 - tim) / k);
	}
	if (stage_set(f, FP_XIW, fmin(fmax(xi, 0.05), 0.35)))
		f->how[ENG_K_wall_loss_frac] = HOW_SCALED;
	free(f->note[ENG_K_wall_loss_frac]);
	f->note[ENG_K_wall_loss_frac] = estrdup("the hottest full-load point "
	    "at 690 C before the turbine with the lambda rule (bounded to "
	    "0.05-0.35)");
	fit_set_par(&f->par, f->v);
}

/* The bisection of the ellipse (E2): the corrected speed on which the
 * corrected flow ms meets pressure ratio pic, and mu there. */
static double
speed_line_mu(const struct mvem_par *p, double ms, double pic, double *mu)
{
	double lo = 0.05, hi = 3, n = 1, pimax, mmax, r, g;
	int it;

	for (it = 0; it < 60; it++) {
		n = (lo + hi) / 2;
		pimax = mvem_comp_pimax(p, n * p->c_wn);
		mmax = mvem_comp_mmax(p, n);
		r = pic / pimax;
		g = r < 1 ? (r * r + pow(ms / mmax, 2)) : 2;
		if (g > 1)
			lo = n;
		else
			hi = n;
	}
	*mu = ms / mvem_comp_mmax(p, n);
	return n;
}

/*
 * The fuel-map regime's compressor: the start's speed lines scaled in
 * size (flow with k^2, tip radius with k: turbomachinery similarity) so
 * that the point of most air sits at mu 0.65, on the high-flow side of
 * the efficiency island.
 */
static void
size_compressor(struct fit *f)
{
	struct mvem_par q;
	double lo = 0.2, hi = 5, k = 1, mu, wmax, pic, ms = 0;
	int it;

	wmax = f->size_air;
	pic = fmax(f->size_pim * f->par.k_pic, 1);
	if (!(wmax > 0) || (f->o->fixed != NULL && (f->o->fixed[FP_A0] ||
	    f->o->fixed[FP_A1] || f->o->fixed[FP_A2])))
		return;
	for (it = 0; it < 60; it++) {
		k = sqrt(lo * hi);
		q = f->par;
		q.c_a0 *= k * k;
		q.c_a1 *= k * k;
		q.c_a2 *= k * k;
		ms = wmax / q.k_wc;
		speed_line_mu(&q, ms, pic, &mu);
		if (mu > 0.65)
			lo = k;
		else
			hi = k;
	}
	f->v[FP_A0] *= k * k;
	f->v[FP_A1] *= k * k;
	f->v[FP_A2] *= k * k;
	fit_set_par(&f->par, f->v);
	PROGRESS(f, "fuel-map regime: compressor flow scaled by %g (mu 0.65 "
	    "at %g kg/s)", k * k, wmax);
}

/* The fitted points with a boost target above speed n [r/min]. */
static size_t
boost_above(const struct fit *f, double n)
{
	size_t i, k = 0;

	for (i = 0; i < f->npt; i++)
		k += f->pt[i].train && f->pt[i].n_rpm > n &&
		    !isnan(target(f, i, FO_PIM));
	return k;
}

/* Which parameters the whole-model fit moves: identifiability rules. */
static void
choose_free(struct fit *f)
{
	static const enum fit_par stage4[] = { FP_PSI1, FP_PSI2, FP_MUS0,
	    FP_MUS1, FP_CL };
	int k, air = f->have[FO_AIR] || f->have[FO_LAMBDA];

	for (k = 0; k < FP_N; k++)
		f->free_[k] = 1;
	/* the compressor's efficiency island is not separable from the
	 * turbine's efficiency without the temperature after the
	 * compressor: its shape stays the default's (its fall-off in flow
	 * is freed below where the turbine's curve is held) */
	for (k = FP_QMU; k <= FP_QN; k++) {
		f->free_[k] = 0;
		f->why_fixed[k] = "the efficiency island's shape needs the "
		    "temperature after the compressor";
	}
	/* the head's change with speed comes from the compressor's own
	 * measurements (stage 4b); moved by the whole-model fit as well,
	 * it trades compressor against turbine error and the fit loses
	 * its way on some subsets of the points */
	for (k = 0; k < (int)(sizeof(stage4) / sizeof(stage4[0])); k++) {
		f->free_[stage4[k]] = 0;
		f->why_fixed[stage4[k]] = "from stage 4 alone (in the "
		    "whole-model fit it trades against the turbine)";
	}
	if (f->regime == 2) {
		for (k = 0; k < FP_N; k++)
			f->free_[k] = k == FP_AT || k == FP_WGA ||
			    k == FP_WGO || k == FP_WGF || k == FP_WGFALL;
		for (k = 0; k < FP_N; k++)
			if (!f->free_[k])
				f->why_fixed[k] = "fuel-map regime: scaled";
	} else {
		/* the band's fall above the rated speed, where the
		 * measured boost shows it */
		if (boost_above(f, 1.02 * f->par.wg_n_fall) < 3) {
			f->free_[FP_WGFALL] = 0;
			f->why_fixed[FP_WGFALL] = "needs boost measured at 3 "
			    "points above 1.02 x wg_fall_rpm";
		}
		if (!f->have[FO_PEM]) {
			/* the whole efficiency curve, not only its peak:
			 * moved, its shape soaks up the compressor's
			 * structural error and the fit finds other minima */
			f->free_[FP_ETAT] = f->free_[FP_BSR] =
			    f->free_[FP_CM] = 0;
			f->why_fixed[FP_ETAT] = f->why_fixed[FP_BSR] =
			    f->why_fixed[FP_CM] = "without p_em the turbine's "
			    "efficiency and area are confounded: efficiency "
			    "fixed";
			/* with the turbine's curve held, how the
			 * compressor's efficiency falls off its best flow
			 * is what the turbocharger's power balance over
			 * the load shows (n_tc below): on the paper
			 * engine, held at 1, the 800 r/min line ran 4 %
			 * slow at part load and 5 % fast at full load */
			f->free_[FP_QMU] = 1;
			f->why_fixed[FP_QMU] = NULL;
		}
		if (!air || !f->have[FO_PIM]) {
			f->free_[FP_VE0] = f->free_[FP_VE1] =
			    f->free_[FP_VE2] = 0;
			f->why_fixed[FP_VE0] = f->why_fixed[FP_VE1] =
			    f->why_fixed[FP_VE2] = "needs air flow and boost";
		}
		if (!f->have[FO_TIM]) {
			f->free_[FP_COOL] = f->free_[FP_TCOOL] = 0;
			f->why_fixed[FP_COOL] = f->why_fixed[FP_TCOOL] =
			    "needs t_im";
		}
		if (!f->have[FO_TEM]) {
			f->free_[FP_XIW] = f->free_[FP_XIQ] = 0;
			f->why_fixed[FP_XIW] = f->why_fixed[FP_XIQ] =
			    "needs t_em";
		}
		if (!f->have[FO_NTC]) {
			for (k = FP_PSI; k <= FP_QN; k++) {
				f->free_[k] = 0;
				f->why_fixed[k] = "needs n_tc";
			}
			f->free_[FP_BSR] = f->free_[FP_CM] = f->free_[FP_TK] = 0;
			f->why_fixed[FP_BSR] = f->why_fixed[FP_CM] =
			    f->why_fixed[FP_TK] = "needs n_tc";
		}
	}
	for (k = 0; k < FP_N; k++)
		if (f->o->fixed != NULL && f->o->fixed[k]) {
			f->free_[k] = 0;
			f->why_fixed[k] = "--fix";
		}
}

/* The largest target of output k over the fitted points (SI). */
static double
max_target(const struct fit *f, int k)
{
	double m = 0;
	size_t i;

	for (i = 0; i < f->npt; i++)
		if (f->pt[i].train && target(f, i, k) > m)
			m = target(f, i, k);
	return m;
}

/* In the fuel-map regime no full-load point's lambda may fall below
 * LAMBDA_FLOOR, held out or not (a design rule, not a measurement): a
 * one-sided residual, 0 above it.  Without it the fit trades the lowest
 * speed's boost (where the exhaust has the least energy) for the
 * others', and the engine smokes there.  Above the rated speed, where
 * the governor takes the fuel off, lambda may not rise above LAMBDA_CEIL
 * either: without it the boost plateau holds while the fuel falls, and
 * the 40 t engine ran at lambda 2.9 at 2100 r/min (wg_fall_kpa lowers
 * the plateau there). */
static int
lambda_floored(const struct fit *f, size_t i)
{
	return f->regime == 2 && is_full_load(f, i);
}

/* How far lambda lies outside the band of point i, relative: below the
 * floor, or above the ceiling above the rated speed; 0 inside. */
static double
lambda_outside(const struct fit *f, size_t i, double lambda)
{
	if (f->pt[i].n_rpm > 1.02 * f->par.n_r_rpm && lambda > LAMBDA_CEIL)
		return (lambda - LAMBDA_CEIL) / LAMBDA_CEIL;
	return fmax(LAMBDA_FLOOR - lambda, 0) / LAMBDA_FLOOR;
}

/* The number of residuals: one per fitted point and target, and the
 * lambda floors (and ceilings). */
static size_t
gf_nresid(const struct fit *f)
{
	size_t i, n = 0;
	int k;

	for (i = 0; i < f->npt; i++) {
		for (k = 0; k < FO_NMEAS && f->pt[i].train; k++)
			n += !isnan(target(f, i, k));
		n += lambda_floored(f, i);
	}
	return n;
}

/* A point the whole-model fit solves: fitted, or under the floor. */
static int
in_fit(const struct fit *f, size_t i)
{
	return f->pt[i].train || lambda_floored(f, i);
}

static int
gf_resid(void *ctx, const double *pv, double *r, size_t slot)
{
	struct gf_ctx *c = ctx;
	struct fit *f = c->f;
	struct gf_slot *s = &c->slot[slot];
	double v[FP_N], *x;
	size_t i, n = 0, j;
	int k;

	memcpy(v, f->v, sizeof(v));
	for (j = 0; j < c->nfree; j++)
		v[c->idx[j]] = pv[j];
	/* the wastegate band is parameterised as open + width */
	if (f->free_[FP_WGF] || f->free_[FP_WGO])
		v[FP_WGF] = v[FP_WGO] + v[FP_WGF];
	s->par = f->par;
	fit_set_par(&s->par, v);
	for (i = 0; i < f->npt; i++) {
		struct mvem_out o;

		if (!in_fit(f, i))
			continue;
		x = s->x + i * MVEM_NX;
		memcpy(x, c->xbase + i * MVEM_NX, MVEM_NX * sizeof(double));
		if (solve_point(&s->par, &f->pt[i], x, &o) < 0)
			return -1;
		for (k = 0; k < FO_NMEAS && f->pt[i].train; k++) {
			double t = target(f, i, k);

			if (!isnan(t))
				r[n++] = (fit_model_value(&f->pt[i], &o, x, k) - t) /
				    t;
		}
		if (lambda_floored(f, i))
			r[n++] = FLOOR_WEIGHT * lambda_outside(f, i, o.lambda);
	}
	return 0;
}

static void
gf_accept(void *ctx, size_t slot)
{
	struct gf_ctx *c = ctx;

	memcpy(c->xbase, c->slot[slot].x, c->f->npt * MVEM_NX *
	    sizeof(double));
}

/*
 * The wastegate's opening pressure from the best of a few starts.
 * Stage 5 starts it just below the highest boost, which misses a
 * wastegate too small to hold the boost: its opening lies far below the
 * highest boost, and Levenberg-Marquardt does not cross the kink where
 * the plateau begins.  p holds the free parameters (c->idx).
 */
static void
wastegate_start(struct gf_ctx *c, double *p, const double *lo,
    const double *hi, size_t nr)
{
	static const double frac[] = { 0.85, 0.75, 0.65, 0.55 };
	double *r, best, bv, pmax, cost;
	size_t j, m;

	for (j = 0; j < c->nfree && c->idx[j] != FP_WGO; j++)
		;
	if (j == c->nfree)
		return;
	r = emalloc(nr * sizeof(double));
	pmax = max_target(c->f, FO_PIM) / 1e3;
	bv = p[j];
	best = gf_resid(c, p, r, 0) == 0 ? lsq_sumsq(r, nr) : HUGE_VAL;
	for (m = 0; m < sizeof(frac) / sizeof(frac[0]); m++) {
		p[j] = fmin(fmax(frac[m] * pmax, lo[j]), hi[j]);
		if (gf_resid(c, p, r, 0) != 0)
			continue;
		if ((cost = lsq_sumsq(r, nr)) < best) {
			best = cost;
			bv = p[j];
		}
	}
	p[j] = bv;
	free(r);
	PROGRESS(c->f, "whole-model fit: the wastegate starts to open at "
	    "%g kPa", bv);
}

/*
 * The whole model against every target at once (weighted least squares
 * on relative errors, Wahlstrom & Eriksson 2011), started from the
 * stages: sub-model errors travel around the turbocharger loop.
 */
static void
whole_fit(struct fit *f)
{
	struct gf_ctx c;
	struct lsq_problem pr;
	struct lsq_result res;
	double p[FP_N], lo[FP_N], hi[FP_N], typ[FP_N];
	size_t j, nslot;
	int k;

	memset(&c, 0, sizeof(c));
	c.f = f;
	for (k = 0; k < FP_N; k++)
		if (f->free_[k])
			c.idx[c.nfree++] = k;
	if (c.nfree == 0)
		return;
	nslot = c.nfree + 1;
	c.slot = ecalloc(nslot, sizeof(*c.slot));
	for (j = 0; j < nslot; j++)
		c.slot[j].x = emalloc(f->npt * MVEM_NX * sizeof(double));
	c.xbase = emalloc(f->npt * MVEM_NX * sizeof(double));
	memcpy(c.xbase, f->x, f->npt * MVEM_NX * sizeof(double));
	for (j = 0; j < c.nfree; j++) {
		k = c.idx[j];
		p[j] = f->v[k];
		lo[j] = fit_par_info[k].lo;
		hi[j] = fit_par_info[k].hi;
		if (k == FP_WGF) {
			/* the width of the wastegate's band [kPa] */
			/* at least 5 % of the opening pressure: a narrower
			 * band is a stiff loop the explicit integrator of
			 * mvem-sim would need tiny steps for */
			p[j] = f->v[FP_WGF] - f->v[FP_WGO];
			lo[j] = 0.05 * f->v[FP_WGO];
			hi[j] = 500;
		}
		/* a wastegate port up to three times the turbine's area:
		 * a larger one makes the boost loop as stiff as a switch */
		if (k == FP_WGA)
			hi[j] = 3 * f->v[FP_AT];
		/* it opens within the boost the data reach (above them it
		 * is a closed wastegate): the fit cannot lose it at a
		 * bound where no point feels it */
		if (k == FP_WGO) {
			lo[j] = fmax(lo[j], 0.5 * max_target(f, FO_PIM) / 1e3);
			hi[j] = fmin(hi[j], 1.2 * max_target(f, FO_PIM) / 1e3);
		}
		if (k == FP_WGO || k == FP_WGF)
			typ[j] = 10;
		else
			typ[j] = fmax(fabs(p[j]), 1e-3 * (hi[j] - lo[j]));
		if (k == FP_A0 || k == FP_A1 || k == FP_A2)
			typ[j] = fmax(fabs(f->v[FP_A0]), fabs(f->v[FP_A1]));
	}
	if (!f->free_[FP_WGF] && f->free_[FP_WGO])
		f->v[FP_WGF] -= f->v[FP_WGO];	/* hold the band's width */
	memset(&pr, 0, sizeof(pr));
	pr.np = c.nfree;
	pr.nr = gf_nresid(f);
	pr.resid = gf_resid;
	pr.accept = gf_accept;
	pr.ctx = &c;
	pr.lo = lo;
	pr.hi = hi;
	pr.typ = typ;
	pr.max_iter = 200;
	pr.threads = f->o->threads;
	PROGRESS(f, "whole-model fit: %g parameters, %g residuals",
	    (double)pr.np, (double)pr.nr);
	wastegate_start(&c, p, lo, hi, pr.nr);
	if (lsq_fit(&pr, p, &res) != 0)
		die("the whole-model fit found no steady state at its start "
		    "(the sub-model fits left the model outside its domain)");
	for (j = 0; j < c.nfree; j++) {
		k = c.idx[j];
		f->v[k] = p[j];
		if (f->how[fit_par_info[k].key] != HOW_BASE)
			f->how[fit_par_info[k].key] = f->how[fit_par_info[k].key] ==
			    HOW_STAGE ? HOW_STAGE : HOW_FITTED;
		else
			f->how[fit_par_info[k].key] = HOW_FITTED;
	}
	if (f->free_[FP_WGO] || f->free_[FP_WGF])
		f->v[FP_WGF] += f->v[FP_WGO];
	f->cost0 = res.cost0;
	f->cost = res.cost;
	f->iters = res.iters;
	PROGRESS(f, "whole-model fit: rms relative error %g after %g steps",
	    sqrt(2 * res.cost / (double)pr.nr), (double)res.iters);
	for (j = 0; j < nslot; j++)
		free(c.slot[j].x);
	free(c.slot);
	free(c.xbase);
	fit_set_par(&f->par, f->v);
}

/* Mean, max and bias of relative errors per set and output. */
static void
errors(struct fit *f)
{
	size_t i;
	int k, s;
	double m, t, e;

	memset(f->err_mean, 0, sizeof(f->err_mean));
	memset(f->err_max, 0, sizeof(f->err_max));
	memset(f->err_bias, 0, sizeof(f->err_bias));
	memset(f->err_n, 0, sizeof(f->err_n));
	for (i = 0; i < f->npt; i++) {
		s = f->pt[i].train ? 0 : 1;
		for (k = 0; k < FO_N; k++) {
			if (k == FO_BSFC) {
				t = f->pt[i].bsfc_g_kwh;
				m = f->bsfc_sim[i];
			} else {
				t = f->pt[i].meas[k];
				m = fit_model_value(&f->pt[i], &f->out[i],
				    f->x + i * MVEM_NX, k);
			}
			if (isnan(t) || isnan(m) || !f->conv[i])
				continue;
			e = (m - t) / t;
			f->err_n[s][k]++;
			f->err_mean[s][k] += fabs(e);
			f->err_bias[s][k] += e;
			f->err_max[s][k] = fmax(f->err_max[s][k], fabs(e));
		}
	}
	for (s = 0; s < 2; s++)
		for (k = 0; k < FO_N; k++)
			if (f->err_n[s][k] > 0) {
				f->err_mean[s][k] /= (double)f->err_n[s][k];
				f->err_bias[s][k] /= (double)f->err_n[s][k];
			}
}

/*
 * BSFC through the model's fuel loop: the Method 1 map built from the
 * fitted points (phi from measured lambda when there is one, else from
 * the model), then every point run with the speed imposed and the fuel
 * controller holding its measured power.
 */
static void
bsfc_loop(struct fit *f)
{
	struct mvem_map_point *mp = emalloc(f->npt * sizeof(*mp));
	struct mvem_src src;
	struct mvem_in in;
	struct mvem_out o;
	double x[MVEM_NX], w;
	size_t i, n = 0;

	f->map_measured = f->have[FO_AIR] || f->have[FO_LAMBDA];
	for (i = 0; i < f->npt; i++) {
		if (!f->pt[i].train || !f->conv[i])
			continue;
		w = f->map_measured ? meas_air(&f->pt[i]) : f->out[i].w_e;
		if (isnan(w))
			continue;
		mp[n].n_rpm = f->pt[i].n_rpm;
		mp[n].pe_kw = f->pt[i].pe_kw;
		mp[n].eta_i = f->pt[i].eta_i;
		mp[n].q_pu = f->pt[i].q_pu;
		mp[n].phi = f->par.afs * f->pt[i].mf_kg_s / w;
		n++;
	}
	f->map = mvem_map_from_points(mp, n, NULL);
	free(mp);
	for (i = 0; i < f->npt; i++)
		f->bsfc_sim[i] = NUM_NAN;
	if (f->map == NULL)
		return;
	memset(&src, 0, sizeof(src));
	src.kind = MVEM_SRC_MAP;
	src.map = f->map;
	src.map_phi = 1;
	memset(&in, 0, sizeof(in));
	in.mode = MVEM_SPEED;
	in.src = &src;
	for (i = 0; i < f->npt; i++) {
		if (!f->conv[i])
			continue;
		memcpy(x, f->x + i * MVEM_NX, sizeof(x));
		x[MVEM_XI] = f->pt[i].q_pu;
		in.n_set_rpm = f->pt[i].n_rpm;
		in.p_dem_kw = f->pt[i].pe_kw;
		if (mvem_steady_solve(&f->par, &in, x, &o) >= 0 &&
		    fabs(o.pe_w / 1e3 - f->pt[i].pe_kw) < 1e-6 *
		    f->pt[i].pe_kw)
			f->bsfc_sim[i] = o.bsfc_g_kwh;
	}
}

/*
 * The check that the steady states are the ones a test bed reaches: at
 * every full-load point the model is marched from the steady state of
 * the point below it on its speed line (the load raised in one step, as
 * a load characteristic is run, ascending), and must arrive where
 * Newton's method did; a second, stalled state (a turbocharger that
 * cannot spool up) is reported.
 */
static void
second_states(struct fit *f)
{
	struct mvem_in in;
	struct mvem_sim s;
	struct mvem_steady c;
	size_t *ord = chain_order(f), i, j, k;
	double x[MVEM_NX], pn;

	mvem_steady_default(&c);
	memset(&in, 0, sizeof(in));
	in.mode = MVEM_FUEL;
	for (k = 0; k < f->npt; k++) {
		i = ord[k];
		if (!f->conv[i] || !is_full_load(f, i))
			continue;
		j = k > 0 ? ord[k - 1] : i;
		if (j == i || !f->conv[j] || f->pt[i].n_rpm - f->pt[j].n_rpm >
		    LINE_GAP)
			mvem_cold_state(&f->par, f->pt[i].n_rpm, f->pt[i].q_pu,
			    x);
		else
			memcpy(x, f->x + j * MVEM_NX, sizeof(x));
		x[MVEM_WE] = f->pt[i].n_rpm * NUM_PI / 30;
		in.n_set_rpm = f->pt[i].n_rpm;
		in.q_fix_pu = f->pt[i].q_pu;
		in.src = &f->pt[i].src;
		mvem_sim_init(&s, &f->par, &in, x, MVEM_H_STEADY / 4,
		    f->pt[i].pe_kw);
		pn = f->x[i * MVEM_NX + MVEM_PIM];
		/* a march still moving after the time-out but within 1 %
		 * of Newton's state has found the same one */
		(void)mvem_run_steady_quiet(&s, &c);
		if (!(fabs(s.x[MVEM_PIM] - pn) <= 0.01 * pn)) {
			f->second++;
			warnx("%g r/min, %g kW: marched from the point below, "
			    "the model settles at p_im %.3g bar, not at "
			    "Newton's %.3g bar (a second steady state)",
			    f->pt[i].n_rpm, f->pt[i].pe_kw, s.x[MVEM_PIM] / 1e5,
			    pn / 1e5);
		}
	}
	free(ord);
}

/*
 * After the fit: every point solved, the smoke limit set below the
 * leanest full-load lambda, the errors, the fuel loop.
 */
static void
finish(struct fit *f)
{
	double lmin = HUGE_VAL, lam, t;
	size_t i, bad;

	fit_set_par(&f->par, f->v);
	bad = (size_t)solve_chain(f, &f->par, 1);
	if (bad > 0)
		die("%zu point%s reached no steady state with the fitted "
		    "parameters", bad, bad == 1 ? "" : "s");
	for (i = 0; i < f->npt; i++) {
		if (!is_full_load(f, i))
			continue;
		/* measured lambda, else from measured air, else the model's */
		lam = f->pt[i].meas[FO_LAMBDA];
		t = meas_air(&f->pt[i]);
		if (isnan(lam))
			lam = isnan(t) ? f->out[i].lambda : t / (14.5 *
			    f->pt[i].mf_kg_s);
		lmin = fmin(lmin, lam);
	}
	if (f->how[ENG_K_lambda_min] != HOW_BASE) {
		f->par.lambda_min = fmin(fmax(0.9 * lmin, 1.05), 1.6);
		f->par.k_smoke = 120 / (f->par.z * f->par.lambda_min *
		    f->par.afs * f->par.q_r_kg);
		free(f->defaults[ENG_K_lambda_min]);
		f->defaults[ENG_K_lambda_min] = NULL;
		f->how[ENG_K_lambda_min] = HOW_SCALED;
		free(f->note[ENG_K_lambda_min]);
		f->note[ENG_K_lambda_min] = estrdup("0.9 x the lowest "
		    "full-load lambda (bounded to 1.05-1.6)");
	}
	second_states(f);
	bsfc_loop(f);
	errors(f);
}

void
mvem_fit_run(const struct mvem_fit_opts *o, FILE *out)
{
	struct fit f;
	struct csv_reader *r;
	struct ofile rf, pf;
	size_t i, bad;
	int k;

	memset(&f, 0, sizeof(f));
	f.o = o;
	r = csv_open(o->input, o->delim, o->header);
	read_points(&f, r);
	csv_close(r);
	split(&f);
	f.regime = 2;
	for (k = 0; k < FO_NMEAS; k++)
		if (f.have[k] > 0)
			f.regime = 1;
	if (f.regime == 1 && !(f.have[FO_PIM] >= MIN_POINTS))
		die("%d points with p_im_bar: the air-path fit needs boost at "
		    "%d points or more", f.have[FO_PIM], MIN_POINTS);
	rules(&f);
	load_engine(&f);
	f.x = ecalloc(f.npt * MVEM_NX, sizeof(double));
	f.out = ecalloc(f.npt, sizeof(*f.out));
	f.conv = ecalloc(f.npt, sizeof(*f.conv));
	f.bsfc_sim = ecalloc(f.npt, sizeof(double));
	f.target = emalloc(f.npt * FO_NMEAS * sizeof(double));
	for (i = 0; i < f.npt * FO_NMEAS; i++)
		f.target[i] = NUM_NAN;
	for (i = 0; i < f.npt && f.regime == 1; i++) {
		for (k = 0; k < FO_NMEAS; k++)
			f.target[i * FO_NMEAS + k] = f.pt[i].meas[k];
		/* air flow once: lambda only where air is not measured */
		if (!isnan(f.pt[i].meas[FO_AIR]))
			f.target[i * FO_NMEAS + FO_LAMBDA] = NUM_NAN;
		else if (!isnan(f.pt[i].meas[FO_LAMBDA])) {
			f.target[i * FO_NMEAS + FO_AIR] = meas_air(&f.pt[i]);
			f.target[i * FO_NMEAS + FO_LAMBDA] = NUM_NAN;
		}
	}
	bad = (size_t)solve_chain(&f, &f.par, 0);
	PROGRESS(&f, "start: %g of %g fitted points without a steady state",
	    (double)bad, (double)f.ntrain);
	if (f.regime == 1) {
		stage_ve(&f);
		stage_cooler(&f);
		stage_wall_loss(&f);
		stage_compressor(&f);
		fit_set_par(&f.par, f.v);
		solve_chain(&f, &f.par, 0);
	} else {
		pseudo_targets(&f);
		size_compressor(&f);
		solve_chain(&f, &f.par, 0);
	}
	start_turbine(&f);
	bad = turbine_fallback(&f);
	if (bad > 0)
		die("%zu fitted point%s reached no steady state from the "
		    "sub-model fits", bad, bad == 1 ? "" : "s");
	choose_free(&f);
	whole_fit_fall(&f);
	finish(&f);
	/* the report to its temporary name first: a failure there leaves
	 * standard output empty */
	if (o->report != NULL)
		fit_write_report(&f, ofile_open(&rf, o->report));
	if (o->points != NULL)
		fit_write_points(&f, ofile_open(&pf, o->points));
	fit_write_engine(&f, out);
	if (o->report != NULL)
		ofile_commit(&rf);
	if (o->points != NULL)
		ofile_commit(&pf);
	/* the rest is freed with the process's memory */
	table_free(f.map);
	mvem_par_free(&f.par);
	eng_free(f.e);
	for (k = 0; k < ENG_NKEYS; k++) {
		free(f.defaults[k]);
		free(f.note[k]);
	}
	free(f.x);
	free(f.out);
	free(f.conv);
	free(f.bsfc_sim);
	free(f.target);
	free(f.pt);
}
