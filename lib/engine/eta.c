/* eta: the eta-calc filter: efficiencies of a universal characteristic. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "engine.h"
#include "err.h"
#include "eta.h"
#include "num.h"
#include "ofile.h"
#include "stats.h"

enum { OUT_PE, OUT_BSFC, OUT_PF, OUT_FMEP, OUT_BMEP, OUT_ETAM, OUT_ETAE,
	OUT_LAST, NOUT };

/* Where each value comes from and where the results go. */
struct eta_plan {
	size_t speed, power, torque, input;	/* input columns */
	int from_torque;
	char *outname[NOUT];
	int nout;				/* appended columns */
	size_t nnorm;
	char **normcol;				/* names to normalise */
	long *normsrc;		/* input column, or -(1 + output index) */
	double *normval;	/* nnorm values per row, when buffering */
	size_t nrows, cap;
};

static void plan(const struct eta_opts *o, struct csv_reader *r,
    struct eta_plan *p);
static void plan_normalize(const struct eta_opts *o, struct csv_reader *r,
    struct eta_plan *p);
static void put_header(struct csv_writer *w, struct csv_reader *r,
    const struct eta_plan *p);
static void row_values(const struct eta_row *row, int inverse, double *v);
static void write_norm(const struct eta_opts *o, struct csv_writer *w,
    FILE *tmp, struct eta_plan *p);
static void end_row(struct csv_writer *w, FILE *tmp);
static void keep_norm_values(struct eta_plan *p, struct csv_reader *r,
    const double *v);
static int compute_record(const struct eta_opts *o, const struct eta_plan *p,
    struct csv_reader *r, double *v, struct eta_counts *cnt);
static void free_plan(struct eta_plan *p);

const char *
eta_compute(const struct eng *e, int inverse, double n_rpm, double pe_kw,
    double x, struct eta_row *row)
{
	row->pe_kw = pe_kw;
	row->torque_nm = eng_torque_nm(pe_kw, n_rpm);
	if (isnan(n_rpm) || isnan(pe_kw) || isnan(x)) {
		row->pf_kw = row->fmep_bar = row->bmep_bar = NUM_NAN;
		row->eta_m = row->eta_e = row->eta_i = row->bsfc_g_kwh = NUM_NAN;
		return NULL;
	}
	if (n_rpm <= 0)
		return "speed must be positive";
	if (pe_kw <= 0)
		return "power must be positive";
	if (!inverse && x <= 0)
		return "BSFC must be positive";
	if (inverse && (x <= 0 || x >= 1))
		return "eta_i must lie in (0, 1)";
	row->pf_kw = eng_friction_kw(e, n_rpm);
	row->fmep_bar = eng_fmep_mpa(e, n_rpm) * 10;
	row->bmep_bar = eng_bmep_bar(e, pe_kw, n_rpm);
	row->eta_m = pe_kw / (pe_kw + row->pf_kw);
	if (!(row->eta_m > 0 && row->eta_m <= 1))
		return "friction power is negative: mechanical efficiency "
		    "outside (0, 1]";
	if (inverse) {
		row->eta_i = x;
		row->bsfc_g_kwh = eng_bsfc(e, n_rpm, pe_kw, x);
	} else {
		row->bsfc_g_kwh = x;
		row->eta_i = eng_eta_i(e, n_rpm, pe_kw, x);
		if (!(row->eta_i > 0 && row->eta_i < 1))
			return "eta_i outside (0, 1): BSFC too low for this "
			    "power and friction";
	}
	row->eta_e = eng_eta_e(e, row->bsfc_g_kwh);
	return NULL;
}

static void
plan_normalize(const struct eta_opts *o, struct csv_reader *r,
    struct eta_plan *p)
{
	char *list = estrdup(o->normalize), *tok;
	int k;

	for (tok = strtok(list, ","); tok != NULL; tok = strtok(NULL, ",")) {
		long src = -1;

		for (k = 0; k < NOUT; k++)
			if (p->outname[k] != NULL &&
			    strcmp(p->outname[k], tok) == 0)
				src = -(1 + k);
		if (src == -1) {
			src = csv_find(r, tok);
			if (src < 0)
				die_at(csv_name(r), 0, "--normalize: column '%s' "
				    "not found", tok);
		}
		p->normcol = ereallocarray(p->normcol, p->nnorm + 1,
		    sizeof p->normcol[0]);
		p->normsrc = ereallocarray(p->normsrc, p->nnorm + 1,
		    sizeof p->normsrc[0]);
		p->normcol[p->nnorm] = estrdup(tok);
		p->normsrc[p->nnorm++] = src;
	}
	free(list);
	if (p->nnorm == 0)
		die("--normalize: no column named");
}

/* Look up the input columns and name the output ones. */
static void
plan(const struct eta_opts *o, struct csv_reader *r, struct eta_plan *p)
{
	static const char *base[NOUT] = { "pe_kw", "bsfc_g_kwh", "pf_kw",
		"fmep_bar", "bmep_bar", "eta_m", "eta_e", NULL };
	long pw;
	int k;

	memset(p, 0, sizeof *p);
	p->speed = csv_col(r, o->speed_col);
	pw = csv_find(r, o->power_col);
	p->from_torque = pw < 0;
	if (p->from_torque) {
		if (csv_find(r, o->torque_col) < 0)
			die_at(csv_name(r), 0, "column '%s' or '%s' not found "
			    "in header", o->power_col, o->torque_col);
		p->torque = csv_col(r, o->torque_col);
	} else
		p->power = (size_t)pw;
	p->input = csv_col(r, o->inverse ? o->eta_col : o->fuel_col != NULL ?
	    o->fuel_col : o->bsfc_col);
	for (k = 0; k < NOUT; k++) {
		const char *b = k == OUT_LAST ?
		    (o->inverse ? "bsfc_g_kwh" : "eta_i") : base[k];
		char *name;

		if ((k == OUT_PE && !p->from_torque) ||
		    (k == OUT_BSFC && o->fuel_col == NULL))
			continue;
		name = emalloc(strlen(b) + strlen(o->suffix) + 1);
		strcat(strcpy(name, b), o->suffix);
		if (csv_find(r, name) >= 0 && strcmp(csv_colname(r,
		    (size_t)csv_find(r, name)), name) == 0)
			die_at(csv_name(r), 0, "output column '%s' is already "
			    "in the input (use --suffix)", name);
		p->outname[k] = name;
		p->nout++;
	}
	if (o->normalize != NULL)
		plan_normalize(o, r, p);
}

static void
put_header(struct csv_writer *w, struct csv_reader *r,
    const struct eta_plan *p)
{
	int k;

	csv_put_header(w, r);
	for (k = 0; k < NOUT; k++)
		if (p->outname[k] != NULL)
			csv_put_str(w, p->outname[k]);
}

static void
row_values(const struct eta_row *row, int inverse, double *v)
{
	v[OUT_PE] = row->pe_kw;
	v[OUT_BSFC] = row->bsfc_g_kwh;
	v[OUT_PF] = row->pf_kw;
	v[OUT_FMEP] = row->fmep_bar;
	v[OUT_BMEP] = row->bmep_bar;
	v[OUT_ETAM] = row->eta_m;
	v[OUT_ETAE] = row->eta_e;
	v[OUT_LAST] = inverse ? row->bsfc_g_kwh : row->eta_i;
}

/*
 * Second pass of --normalize: the rows were buffered in tmp, NUL
 * terminated; write the constants as comments, the header and each row
 * with the normalised columns (Eq. 5) appended.
 */
static void
write_norm(const struct eta_opts *o, struct csv_writer *w, FILE *tmp,
    struct eta_plan *p)
{
	double *mn = ecalloc(p->nnorm, sizeof *mn), *mx = ecalloc(p->nnorm,
	    sizeof *mx), *col = ecalloc(p->nrows, sizeof *col);
	char a[NUM_BUFSZ], b[NUM_BUFSZ];
	size_t j, i;
	int c;
	struct ofile nf;
	FILE *nfp = NULL;

	for (j = 0; j < p->nnorm; j++) {
		for (i = 0; i < p->nrows; i++)
			col[i] = p->normval[i * p->nnorm + j];
		stats_minmax(col, p->nrows, &mn[j], &mx[j]);
		if (!(mx[j] > mn[j]))
			die("--normalize: column '%s' is constant or empty",
			    p->normcol[j]);
		fprintf(w->fp, "# eta-calc: normalized %s_norm = (%s - %s) / "
		    "(%s - %s) (Eq. 5)\n", p->normcol[j], p->normcol[j],
		    num_format(a, mn[j], 0), num_format(b, mx[j], 0), a);
	}
	if (o->norm_out != NULL) {
		nfp = ofile_open(&nf, o->norm_out);
		fputs("column,min,max\n", nfp);
		for (j = 0; j < p->nnorm; j++)
			fprintf(nfp, "%s,%s,%s\n", p->normcol[j],
			    num_format(a, mn[j], 0), num_format(b, mx[j], 0));
	}
	rewind(tmp);
	for (i = o->no_header; i <= p->nrows; i++) {
		while ((c = getc(tmp)) != EOF && c != '\0')
			putc(c, w->fp);
		for (j = 0; j < p->nnorm; j++) {
			if (i == 0) {
				fprintf(w->fp, "%c%s_norm", w->delim,
				    p->normcol[j]);
				continue;
			}
			putc(w->delim, w->fp);
			fputs(num_format(a, (p->normval[(i - 1) * p->nnorm + j] -
			    mn[j]) / (mx[j] - mn[j]), o->digits), w->fp);
		}
		putc('\n', w->fp);
	}
	if (ferror(tmp))
		die("read error on temporary file:");
	if (nfp != NULL)
		ofile_commit(&nf);
	free(mn);
	free(mx);
	free(col);
}

/* End a row: a LF on the output, a NUL in the --normalize buffer. */
static void
end_row(struct csv_writer *w, FILE *tmp)
{
	if (tmp == NULL) {
		csv_end_row(w);
		return;
	}
	putc('\0', tmp);
	w->nfield = 0;
	w->first_empty = 0;
}

/* Keep the values of the columns to normalise for the second pass. */
static void
keep_norm_values(struct eta_plan *p, struct csv_reader *r, const double *v)
{
	size_t j;

	if (p->nrows == p->cap) {
		p->cap = p->cap ? 2 * p->cap : 1024;
		p->normval = ereallocarray(p->normval, p->cap * p->nnorm,
		    sizeof(double));
	}
	for (j = 0; j < p->nnorm; j++)
		p->normval[p->nrows * p->nnorm + j] = p->normsrc[j] >= 0 ?
		    csv_num(r, (size_t)p->normsrc[j]) : v[-(p->normsrc[j] + 1)];
	p->nrows++;
}

/*
 * Compute the current record into v; return 0 when the row is dropped
 * (missing or impossible, as asked, or a drag point of a fuel map),
 * else 1.  Dies on an impossible row.  Counts what it drops or lets
 * through as NaN in *cnt.
 */
static int
compute_record(const struct eta_opts *o, const struct eta_plan *p,
    struct csv_reader *r, double *v, struct eta_counts *cnt)
{
	struct eta_row row;
	double n = csv_num(r, p->speed), pe, x;
	const char *why;

	pe = p->from_torque ? eng_power_kw(csv_num(r, p->torque), n) :
	    csv_num(r, p->power);
	x = csv_num(r, p->input);
	if (o->fuel_col != NULL) {
		if (pe <= 0) {	/* a motoring point: no efficiency */
			cnt->drag++;
			return 0;
		}
		x /= pe;	/* g/h over kW: g/kWh */
	}
	if (isnan(n) || isnan(pe) || isnan(x)) {
		if (o->skip_missing) {
			cnt->dropped++;
			return 0;
		}
		cnt->missing++;
	}
	if ((why = eta_compute(o->eng, o->inverse, n, pe, x, &row)) != NULL) {
		if (o->drop_invalid) {
			cnt->dropped++;
			return 0;
		}
		die_at(csv_name(r), csv_line(r), "physically impossible row: %s",
		    why);
	}
	row_values(&row, o->inverse, v);
	return 1;
}

static void
free_plan(struct eta_plan *p)
{
	size_t j;
	int k;

	for (k = 0; k < NOUT; k++)
		free(p->outname[k]);
	for (j = 0; j < p->nnorm; j++)
		free(p->normcol[j]);
	free(p->normcol);
	free(p->normsrc);
	free(p->normval);
}

void
eta_run(const struct eta_opts *o, struct csv_reader *r, FILE *out,
    struct eta_counts *cnt)
{
	struct eta_plan p;
	struct csv_writer w;
	double v[NOUT];
	long rows = 0;
	FILE *tmp = NULL;
	int k;

	memset(cnt, 0, sizeof(*cnt));
	plan(o, r, &p);
	if (p.nnorm > 0 && (tmp = tmpfile()) == NULL)
		die("cannot create a temporary file:");
	csv_writer_init(&w, out, csv_delim(r), o->digits);
	csv_put_comments(&w, r);
	if (tmp != NULL)
		csv_writer_init(&w, tmp, csv_delim(r), o->digits);
	if (!o->no_header) {
		put_header(&w, r, &p);
		end_row(&w, tmp);
	}
	while (csv_read(r)) {
		if (!compute_record(o, &p, r, v, cnt))
			continue;
		csv_put_record(&w, r);
		for (k = 0; k < NOUT; k++)
			if (p.outname[k] != NULL)
				csv_put_num(&w, v[k]);
		end_row(&w, tmp);
		if (tmp != NULL)
			keep_norm_values(&p, r, v);
		rows++;
	}
	if (rows == 0)
		die_at(csv_name(r), 0, "no data rows%s",
		    cnt->dropped + cnt->drag ? " left after dropping" : "");
	if (tmp != NULL) {
		csv_writer_init(&w, out, csv_delim(r), o->digits);
		write_norm(o, &w, tmp, &p);
		fclose(tmp);
	}
	free_plan(&p);
}
