/* mvemfitpar: the fit's parameters and outputs: keys, bounds, names,
 * and how they are set into and read from the model. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "mvemfitpar.h"
#include "opt.h"

const char *const fit_out_name[FO_N] = {
	"boost", "air", "lambda", "t_em", "n_tc", "t_im", "p_em", "bsfc"
};

/*
 * The fit parameters: key, bounds in the key's unit.  The efficiency
 * shapes are bounded to what turbochargers have (a turbine's efficiency
 * over blade-speed ratio falls off about as eta_max / BSR_opt^2, c_m
 * near 1.5): a narrower peak gives the model a second, stalled steady
 * state with the turbocharger slow and the smoke limiter on.
 */
const struct fit_par_info fit_par_info[FP_N] = {
	[FP_VE0] = { ENG_K_ve_e0, 0.3, 1.3 },
	[FP_VE1] = { ENG_K_ve_e1, -1, 1 },
	[FP_VE2] = { ENG_K_ve_e2, -1, 1 },
	[FP_COOL] = { ENG_K_cool_eff, 0.3, 0.99 },
	[FP_TCOOL] = { ENG_K_t_cool_k, 250, 360 },
	[FP_XIW] = { ENG_K_wall_loss_frac, 0, 0.6 },
	[FP_XIQ] = { ENG_K_wall_loss_load, -0.5, 0.5 },
	[FP_PSI] = { ENG_K_comp_psi_max, 0.3, 3 },
	[FP_PSI1] = { ENG_K_comp_psi_n1, -3, 3 },
	[FP_PSI2] = { ENG_K_comp_psi_n2, -3, 3 },
	[FP_A0] = { ENG_K_comp_a0_kg_s, -10, 10 },
	[FP_A1] = { ENG_K_comp_a1_kg_s, -10, 10 },
	[FP_A2] = { ENG_K_comp_a2_kg_s, -10, 10 },
	[FP_MUS0] = { ENG_K_comp_peak_mu, 0, 0.9 },
	[FP_MUS1] = { ENG_K_comp_peak_mu_n1, -2, 2 },
	[FP_CL] = { ENG_K_comp_left_c, 0, 1 },
	[FP_MUOPT] = { ENG_K_comp_mu_opt, 0.4, 0.8 },
	[FP_NOPT] = { ENG_K_comp_n_opt, 0.6, 1.1 },
	[FP_QMU] = { ENG_K_comp_q_mu, 0.2, 3 },
	[FP_QN] = { ENG_K_comp_q_n, 0, 3 },
	[FP_AT] = { ENG_K_turb_area_m2, 1e-5, 1 },
	[FP_TK] = { ENG_K_turb_flow_exp, 1, 10 },
	[FP_ETAT] = { ENG_K_turb_eta_max, 0.4, 0.9 },
	[FP_BSR] = { ENG_K_turb_bsr_opt, 0.5, 0.9 },
	[FP_CM] = { ENG_K_turb_c_m, 0.5, 3 },
	[FP_WGA] = { ENG_K_wg_area_m2, 0, 1 },
	[FP_WGO] = { ENG_K_wg_p_open_kpa, 50, 2000 },
	[FP_WGF] = { ENG_K_wg_p_full_kpa, 50, 2000 },
	[FP_WGFALL] = { ENG_K_wg_fall_kpa, 0, 100 },
};

enum eng_key
fit_par_key(enum fit_par k)
{
	return fit_par_info[k].key;
}

void
fit_set_par(struct mvem_par *p, const double *v)
{
	p->ve0 = v[FP_VE0];
	p->ve1 = v[FP_VE1];
	p->ve2 = v[FP_VE2];
	p->cool_eff = v[FP_COOL];
	p->t_cool = v[FP_TCOOL];
	p->xi_w = v[FP_XIW];
	p->xi_q = v[FP_XIQ];
	p->c_psi = v[FP_PSI];
	p->c_psi1 = v[FP_PSI1];
	p->c_psi2 = v[FP_PSI2];
	p->c_a0 = v[FP_A0];
	p->c_a1 = v[FP_A1];
	p->c_a2 = v[FP_A2];
	p->c_peak0 = v[FP_MUS0];
	p->c_peak1 = v[FP_MUS1];
	p->c_left = v[FP_CL];
	p->c_muopt = v[FP_MUOPT];
	p->c_nopt = v[FP_NOPT];
	p->c_qmu = v[FP_QMU];
	p->c_qn = v[FP_QN];
	p->t_area = v[FP_AT];
	p->t_kexp = v[FP_TK];
	p->t_etamax = v[FP_ETAT];
	p->t_bsropt = v[FP_BSR];
	p->t_cm = v[FP_CM];
	p->wg_area = v[FP_WGA];
	p->wg_p_open = v[FP_WGO] * 1e3;
	p->wg_p_full = v[FP_WGF] * 1e3;
	p->wg_fall = v[FP_WGFALL] * 10;
	mvem_par_derive(p);
}

void
mvem_fit_parse_fix(const char *list, unsigned char *fixed)
{
	char *s = estrdup(list), *tok;
	int k;

	for (tok = strtok(s, ","); tok != NULL; tok = strtok(NULL, ",")) {
		for (k = 0; k < FP_N; k++)
			if (strcmp(eng_keys[fit_par_info[k].key].key, tok) == 0)
				break;
		if (k == FP_N)
			opt_fail("--fix: '%s' is not a fitted key (see "
			    "mvem-fit(1))", tok);
		fixed[k] = 1;
	}
	free(s);
}

/* The model's value of output k at a solved point (SI). */
double
fit_model_value(const struct fit_point *pt, const struct mvem_out *o,
    const double *x, int k)
{
	switch (k) {
	case FO_PIM: return x[MVEM_PIM];
	case FO_AIR: return o->w_e;
	case FO_LAMBDA: return o->w_e / (o->mf_kg_s * 14.5);
	case FO_TEM: return o->t_em;
	case FO_NTC: return x[MVEM_WTC];
	case FO_TIM: return o->t_im;
	case FO_PEM: return x[MVEM_PEM];
	default: return pt->bsfc_g_kwh;
	}
}
