/* mvemfitout: the engine file and the report mvem-fit writes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "conf.h"
#include "csv.h"
#include "err.h"
#include "mvemfitint.h"
#include "num.h"


/* What determines each fit parameter: its sub-model and measurements. */
static const char *const fp_data[FP_N] = {
	[FP_VE0] = "stage 1 (air flow, boost, t_im)",
	[FP_VE1] = "stage 1 (air flow, boost, t_im)",
	[FP_VE2] = "stage 1 (air flow, boost, t_im)",
	[FP_COOL] = "stage 2 (t_im, boost)",
	[FP_TCOOL] = "stage 2 (t_im, boost)",
	[FP_XIW] = "stage 3 (t_em energy balance)",
	[FP_XIQ] = "stage 3 (t_em energy balance)",
	[FP_PSI] = "stage 4 (air flow, boost, n_tc)",
	[FP_PSI1] = "stage 4 (air flow, boost, n_tc)",
	[FP_PSI2] = "stage 4 (air flow, boost, n_tc)",
	[FP_A0] = "stage 4 (air flow, boost, n_tc)",
	[FP_A1] = "stage 4 (air flow, boost, n_tc)",
	[FP_A2] = "stage 4 (air flow, boost, n_tc)",
	[FP_MUS0] = "stage 4 (air flow, boost, n_tc)",
	[FP_MUS1] = "stage 4 (air flow, boost, n_tc)",
	[FP_CL] = "stage 4 (air flow, boost, n_tc)",
	[FP_MUOPT] = "turbocharger power balance",
	[FP_NOPT] = "turbocharger power balance",
	[FP_QMU] = "turbocharger power balance",
	[FP_QN] = "turbocharger power balance",
	[FP_AT] = "stage 5 (turbocharger power balance)",
	[FP_TK] = "turbocharger power balance",
	[FP_ETAT] = "turbocharger power balance",
	[FP_BSR] = "turbocharger power balance",
	[FP_CM] = "turbocharger power balance",
	[FP_WGA] = "stage 5 (the boost plateau)",
	[FP_WGO] = "stage 5 (the boost plateau)",
	[FP_WGF] = "stage 5 (the boost plateau)",
	[FP_WGFALL] = ("the boost above wg_fall_rpm; fuel-map regime: the "
	    "lambda ceiling of 2.2 at full load above the rated speed"),
};

static int left_key(enum eng_key k);
static int written(const struct fit *f, enum eng_key k);
static int par_of(enum eng_key k);
static double key_value(const struct fit *f, enum eng_key k);
static void put_curve(FILE *out, const struct eng_curve *c);
static void put_comment(const struct fit *f, FILE *out, enum eng_key k);
static void put_residuals(const struct fit *f, FILE *out);
static void copy_base(const struct fit *f, FILE *out);

/* The keys of the speed lines' left branch (E2). */
static int
left_key(enum eng_key k)
{
	return k == ENG_K_comp_peak_mu || k == ENG_K_comp_peak_mu_n1 ||
	    k == ENG_K_comp_left_c || k == ENG_K_comp_flow_tau_s ||
	    k == ENG_K_comp_left_tau_s;
}

/* The keys mvem-fit writes: the MVEM group, the wastegate, and the left
 * branch of the speed lines where the fit found one. */
static int
written(const struct fit *f, enum eng_key k)
{
	if (left_key(k))
		return f->par.c_state;
	if (k == ENG_K_wg_fall_rpm || k == ENG_K_wg_fall_kpa)
		return f->v[FP_WGFALL] > 0 || f->base_fall;
	return eng_keys[k].group == ENG_MVEM || k == ENG_K_wg_area_m2 ||
	    k == ENG_K_wg_p_open_kpa || k == ENG_K_wg_p_full_kpa ||
	    k == ENG_K_wall_loss_load || k == ENG_K_turb_flow_exp ||
	    k == ENG_K_comp_psi_n1 || k == ENG_K_comp_psi_n2;
}

/* The fit parameter of key k, or -1. */
static int
par_of(enum eng_key k)
{
	int j;

	for (j = 0; j < FP_N; j++)
		if (fit_par_key((enum fit_par)j) == k)
			return j;
	return -1;
}

static double
key_value(const struct fit *f, enum eng_key k)
{
	int j = par_of(k);

	if (j >= 0)
		return f->v[j];
	if (k == ENG_K_lambda_min)
		return f->par.lambda_min;
	if (k == ENG_K_comp_flow_tau_s)
		return f->par.c_tau_r;
	if (k == ENG_K_comp_left_tau_s)
		return f->par.c_tau_l;
	return f->e->num[k];
}

static void
put_curve(FILE *out, const struct eng_curve *c)
{
	char bx[NUM_BUFSZ], by[NUM_BUFSZ];
	size_t i;

	for (i = 0; i < c->n; i++)
		fprintf(out, "%s%s:%s", i ? " " : "", num_format(bx, c->x[i], 0),
		    num_format(by, c->y[i], 0));
}

static void
put_comment(const struct fit *f, FILE *out, enum eng_key k)
{
	int j = par_of(k);
	const char *note = f->note[k] != NULL ? f->note[k] : "";

	switch (f->how[k]) {
	case HOW_BASE:
		fputs("  # from the base file", out);
		break;
	case HOW_STAGE:
		/* the keys of HOW_STAGE are fit parameters (j >= 0) */
		fprintf(out, "  # fitted: %s%s", j >= 0 ? fp_data[j] : "",
		    j >= 0 && f->free_[j] ? ", then the whole model" : "");
		break;
	case HOW_FITTED:
		fprintf(out, "  # fitted: the whole model to all measurements"
		    " (%s)", j >= 0 ? fp_data[j] : "");
		break;
	case HOW_SCALED:
		fprintf(out, "  # scaled: %s", note);
		break;
	default:
		fprintf(out, "  # %s", note);
		break;
	}
	if (j >= 0 && !f->free_[j] && f->why_fixed[j] != NULL &&
	    f->how[k] != HOW_BASE)
		fprintf(out, "; held: %s", f->why_fixed[j]);
	fputc('\n', out);
}

static void
put_residuals(const struct fit *f, FILE *out)
{
	static const char *const set[2] = { "fitted", "held out" };
	int s, k;

	fprintf(out, "# residuals, relative error in %% (mean / max / bias) on "
	    "%zu fitted and %zu held-out points:\n", f->ntrain,
	    f->npt - f->ntrain);
	for (k = 0; k < FO_N; k++) {
		if (f->err_n[0][k] + f->err_n[1][k] == 0)
			continue;
		fprintf(out, "#   %-7s", fit_out_name[k]);
		for (s = 0; s < 2; s++)
			if (f->err_n[s][k] > 0)
				fprintf(out, "  %s %.2f / %.2f / %+.2f", set[s],
				    100 * f->err_mean[s][k],
				    100 * f->err_max[s][k],
				    100 * f->err_bias[s][k]);
		fputc('\n', out);
	}
	if (f->err_n[0][FO_BSFC] > 0)
		fprintf(out, "#   (bsfc: speed imposed, the fuel controller "
		    "holding the measured power, eta_i from the Method 1 map "
		    "of the fitted points, lambda %s)\n", f->map_measured ?
		    "measured" : "from the model");
}

/* The base file's lines, less the keys written below. */
static void
copy_base(const struct fit *f, FILE *out)
{
	FILE *fp = fopen(f->o->base, "r");
	char line[4096], key[128];
	size_t n;
	int k;

	if (fp == NULL)
		die("%s: cannot open", f->o->base);
	while (fgets(line, sizeof(line), fp) != NULL) {
		n = strspn(line, " \t");
		if (sscanf(line + n, "%127[a-z0-9_]", key) == 1) {
			for (k = 0; k < ENG_NKEYS; k++)
				if (strcmp(eng_keys[k].key, key) == 0)
					break;
			if (k < ENG_NKEYS && (written(f, (enum eng_key)k) ||
			    left_key((enum eng_key)k)))
				continue;
		}
		fputs(line, out);
		if (strchr(line, '\n') == NULL)
			fputc('\n', out);
	}
	fclose(fp);
}

void
fit_write_engine(const struct fit *f, FILE *out)
{
	char b[NUM_BUFSZ];
	int k, j;

	fprintf(out, "# Engine definition written by mvem-fit " VERSION " from "
	    "%s and %s\n", err_name(f->o->base), f->o->input != NULL ?
	    f->o->input : "<stdin>");
	if (f->regime == 1) {
		fputs("# air path fitted to the test bed's measurements:", out);
		for (k = 0; k < FO_NMEAS; k++)
			if (f->have[k] > 0)
				fprintf(out, " %s", fit_out_name[k]);
		fputc('\n', out);
	} else
		fputs("# air path SCALED from the fuel map and the rated point, "
		    "NOT VALIDATED against air-path measurements\n", out);
	put_residuals(f, out);
	fputs("\n", out);
	copy_base(f, out);
	fprintf(out, "\n# Mean value engine model (mvem-sim), %s by mvem-fit "
	    "(mvem-fit(1) says how each value is obtained)\n", f->regime == 1 ?
	    "calibrated" : "scaled, not validated,");
	for (k = 0; k < ENG_NKEYS; k++) {
		if (!written(f, (enum eng_key)k))
			continue;
		fprintf(out, "%s = ", eng_keys[k].key);
		if (eng_keys[k].type == ENG_CURVE)
			put_curve(out, &f->e->curve[k]);
		else {
			j = par_of((enum eng_key)k);
			fputs(num_format(b, key_value(f, (enum eng_key)k),
			    j >= 0 && f->how[k] >= HOW_STAGE ? 0 : 6), out);
		}
		put_comment(f, out, (enum eng_key)k);
	}
}

void
fit_write_report(const struct fit *f, FILE *out)
{
	static const char *const set[2] = { "fit", "holdout" };
	static const char *const how[] = { "base", "default", "scaled",
		"stage+fit", "fit", "fixed" };
	struct csv_writer w;
	char name[128];
	int s, k, j;

	csv_writer_init(&w, out, ',', 0);
	csv_put_str(&w, "key");
	csv_put_str(&w, "value");
	csv_end_row(&w);
#define KV_NUM(key, v) do { csv_put_str(&w, (key)); csv_put_num(&w, (v)); \
	csv_end_row(&w); } while (0)
#define KV_STR(key, v) do { csv_put_str(&w, (key)); csv_put_str(&w, (v)); \
	csv_end_row(&w); } while (0)
	KV_STR("regime", f->regime == 1 ? "air-path measurements" :
	    "fuel map only (scaled, not validated)");
	KV_NUM("points", (double)f->npt);
	KV_NUM("points_fit", (double)f->ntrain);
	KV_NUM("points_holdout", (double)(f->npt - f->ntrain));
	KV_NUM("holdout", f->o->holdout);
	KV_NUM("seed", (double)f->o->seed);
	KV_NUM("fit_cost_start", f->cost0);
	KV_NUM("fit_cost", f->cost);
	KV_NUM("fit_steps", f->iters);
	KV_NUM("second_steady_states", (double)f->second);
	for (k = 0; k < FO_N; k++)
		for (s = 0; s < 2; s++) {
			if (f->err_n[0][k] + f->err_n[1][k] == 0)
				continue;
			snprintf(name, sizeof(name), "%s_%s_n", fit_out_name[k],
			    set[s]);
			KV_NUM(name, (double)f->err_n[s][k]);
			if (f->err_n[s][k] == 0)
				continue;
			snprintf(name, sizeof(name), "%s_%s_mean_pct",
			    fit_out_name[k], set[s]);
			KV_NUM(name, 100 * f->err_mean[s][k]);
			snprintf(name, sizeof(name), "%s_%s_max_pct",
			    fit_out_name[k], set[s]);
			KV_NUM(name, 100 * f->err_max[s][k]);
			snprintf(name, sizeof(name), "%s_%s_bias_pct",
			    fit_out_name[k], set[s]);
			KV_NUM(name, 100 * f->err_bias[s][k]);
		}
	for (j = 0; j < FP_N; j++) {
		const char *key = eng_keys[fit_par_key((enum fit_par)j)].key;

		snprintf(name, sizeof(name), "%s_start", key);
		KV_NUM(name, f->v0[j]);
		snprintf(name, sizeof(name), "%s_final", key);
		KV_NUM(name, f->v[j]);
		snprintf(name, sizeof(name), "%s_how", key);
		KV_STR(name, !f->free_[j] && f->why_fixed[j] != NULL ?
		    f->why_fixed[j] : how[f->how[fit_par_key((enum fit_par)j)]]);
	}
#undef KV_NUM
#undef KV_STR
}

void
fit_write_points(const struct fit *f, FILE *out)
{
	static const char *const col[FO_N] = { "p_im_bar", "air_kg_h",
		"lambda", "t_em_c", "n_tc_rpm", "t_im_c", "p_em_bar",
		"bsfc_g_kwh" };
	static const double scale[FO_N] = { 1e-5, 3600, 1, 1, 30 / NUM_PI, 1,
		1e-5, 1 };
	static const double offset[FO_N] = { 0, 0, 0, -T0, 0, -T0, 0, 0 };
	struct csv_writer w;
	char name[64];
	size_t i;
	int k;
	double m, t;

	csv_writer_init(&w, out, ',', 0);
	csv_put_str(&w, "n_rpm");
	csv_put_str(&w, "pe_kw");
	csv_put_str(&w, "set");
	for (k = 0; k < FO_N; k++) {
		csv_put_str(&w, col[k]);
		snprintf(name, sizeof(name), "%s_sim", col[k]);
		csv_put_str(&w, name);
	}
	csv_end_row(&w);
	for (i = 0; i < f->npt; i++) {
		csv_put_num(&w, f->pt[i].n_rpm);
		csv_put_num(&w, f->pt[i].pe_kw);
		csv_put_str(&w, f->pt[i].train ? "train" : "test");
		for (k = 0; k < FO_N; k++) {
			t = k == FO_BSFC ? f->pt[i].bsfc_g_kwh :
			    f->pt[i].meas[k];
			m = k == FO_BSFC ? f->bsfc_sim[i] :
			    fit_model_value(&f->pt[i], &f->out[i],
			    f->x + i * MVEM_NX, k);
			csv_put_num(&w, t * scale[k] + offset[k]);
			csv_put_num(&w, m * scale[k] + offset[k]);
		}
		csv_end_row(&w);
	}
}
