/* mvemrun: load characteristics, speed imposed (Fig. 10), and their errors. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cpu.h"
#include "err.h"
#include "mvemrun.h"
#include "mvemsrc.h"
#include "mvemss.h"
#include "num.h"
#include "progress.h"
#include "thread.h"

/* One measured point and its simulated steady state. */
struct lc_point {
	double n_rpm, pe_kw, bsfc_g_kwh;
	char *set;
	size_t line;		/* index into the speed list */
	size_t order;		/* input order, for a stable sort */
	struct mvem_out out;
	double x[MVEM_NX], settle_s;
	int converged;
};

struct lc_job {
	const struct mvem_run_opts *o;
	struct lc_point *pt;
	size_t npt;
	size_t first_line;	/* lines first, first + nthr, ... */
	size_t nthr;
};

static const char *const lc_cols[] = {
	"n_rpm", "pe_kw", "bsfc_meas_g_kwh", "bsfc_sim_g_kwh", "err_pct",
	"lambda", "p_im_bar", "t_em_c", "n_tc_rpm", "comp_kg_s", "air_kg_s",
	"turb_kg_s", "fuel_kg_h", "limiter", "converged", "set",
	"n_line_rpm", "pe_sim_kw", "eta_i", "p_em_bar", "t_im_c", "pi_c",
	"mu", "eta_c", "eta_t", "wg_kg_s", "comp_kw", "turb_kw", "q_mg",
	"settle_s", NULL
};

static size_t find_line(const struct mvem_run_opts *o, double n_rpm);
static size_t read_points(const struct mvem_run_opts *o,
    struct csv_reader *r, struct lc_point **pts);
static int cmp_point(const void *a, const void *b);
static void run_line(const struct mvem_run_opts *o, struct lc_point *pt,
    size_t npt);
static int worker(void *arg);
static void run_all(const struct mvem_run_opts *o, struct lc_point *pt,
    size_t npt);
static void write_point(struct csv_writer *w, const struct mvem_run_opts *o,
    const struct lc_point *pt);

/* The speed line a measured speed belongs to, or nspeeds. */
static size_t
find_line(const struct mvem_run_opts *o, double n_rpm)
{
	size_t i;

	for (i = 0; i < o->nspeeds; i++)
		if (fabs(n_rpm - o->speeds[i]) <= o->speed_tol_rpm)
			return i;
	return o->nspeeds;
}

static size_t
read_points(const struct mvem_run_opts *o, struct csv_reader *r,
    struct lc_point **pts)
{
	size_t cn = csv_col(r, MVEM_COL(o, "n_rpm", "1"));
	size_t cp = csv_col(r, MVEM_COL(o, "pe_kw", "2"));
	size_t cb = csv_col(r, MVEM_COL(o, "bsfc_g_kwh", "3"));
	size_t n = 0, cap = 0, line;
	long cs = csv_find(r, MVEM_COL(o, "set", "4"));
	struct lc_point *p = NULL;
	double n_rpm, pe_kw;

	while (csv_read(r)) {
		n_rpm = csv_num(r, cn);
		pe_kw = csv_num(r, cp);
		if (!(n_rpm > 0) || !(pe_kw > 0))
			die_at(csv_name(r), csv_line(r), "n_rpm and pe_kw "
			    "must be positive numbers");
		if ((line = find_line(o, n_rpm)) == o->nspeeds)
			continue;
		if (n == cap) {
			cap = cap ? 2 * cap : 64;
			p = ereallocarray(p, cap, sizeof(*p));
			*pts = p;	/* reachable if a later row dies */
		}
		memset(&p[n], 0, sizeof(p[n]));
		p[n].n_rpm = n_rpm;
		p[n].pe_kw = pe_kw;
		p[n].bsfc_g_kwh = csv_num(r, cb);
		p[n].set = estrdup(cs >= 0 ? csv_field(r, (size_t)cs) : "");
		p[n].line = line;
		p[n].order = n;
		n++;
	}
	*pts = p;
	return n;
}

/* By line, then power, then input order. */
static int
cmp_point(const void *a, const void *b)
{
	const struct lc_point *p = a, *q = b;

	if (p->line != q->line)
		return p->line < q->line ? -1 : 1;
	if (p->pe_kw != q->pe_kw)
		return p->pe_kw < q->pe_kw ? -1 : 1;
	return p->order < q->order ? -1 : p->order > q->order;
}

/* The points of one line, in ascending power, each from the last. */
static void
run_line(const struct mvem_run_opts *o, struct lc_point *pt, size_t npt)
{
	struct mvem_in in;
	struct mvem_sim s;
	double x[MVEM_NX], xs[MVEM_NX];
	size_t i;

	memset(&in, 0, sizeof(in));
	in.mode = MVEM_SPEED;
	in.src = o->src;
	mvem_cold_state(o->par, pt[0].n_rpm, 0.1, x);
	for (i = 0; i < npt; i++) {
		in.n_set_rpm = pt[i].n_rpm;
		in.p_dem_kw = pt[i].pe_kw;
		if (i >= 2 && pt[i - 2].converged && pt[i - 1].converged)
			mvem_warm_start(pt[i - 2].pe_kw, pt[i - 2].x,
			    pt[i - 1].pe_kw, pt[i - 1].x, pt[i].pe_kw, x);
		x[MVEM_WE] = pt[i].n_rpm * NUM_PI / 30;
		pt[i].settle_s = 0;
		memcpy(xs, x, sizeof(x));
		if (!o->march && mvem_steady_solve(o->par, &in, xs,
		    &pt[i].out) >= 0) {
			/* Newton's steady state (mvemss.h) */
			pt[i].converged = 1;
			memcpy(x, xs, sizeof(x));
		} else {
			mvem_sim_init(&s, o->par, &in, x, o->h_s, pt[i].pe_kw);
			pt[i].converged = mvem_run_steady(&s, &o->steady);
			pt[i].out = s.out;
			pt[i].settle_s = s.t_s;
			memcpy(x, s.x, sizeof(x));
		}
		memcpy(pt[i].x, x, sizeof(x));
	}
}

static int
worker(void *arg)
{
	struct lc_job *j = arg;
	const struct mvem_run_opts *o = j->o;
	size_t line, a, b;

	for (line = j->first_line; line < o->nspeeds; line += j->nthr) {
		for (a = 0; a < j->npt && j->pt[a].line != line; a++)
			;
		for (b = a; b < j->npt && j->pt[b].line == line; b++)
			;
		if (b > a)
			run_line(o, j->pt + a, b - a);
	}
	return 0;
}

static void
write_point(struct csv_writer *w, const struct mvem_run_opts *o,
    const struct lc_point *pt)
{
	const struct mvem_out *s = &pt->out;
	double v[] = {
		pt->n_rpm, pt->pe_kw, pt->bsfc_g_kwh, s->bsfc_g_kwh,
		100 * (s->bsfc_g_kwh - pt->bsfc_g_kwh) / pt->bsfc_g_kwh,
		s->lambda, pt->x[MVEM_PIM] / 1e5, s->t_em - 273.15,
		pt->x[MVEM_WTC] * 30 / NUM_PI, s->w_c, s->w_e, s->w_t,
		s->mf_kg_s * 3600
	}, v2[] = {
		o->speeds[pt->line], s->pe_w / 1e3, s->eta_i,
		pt->x[MVEM_PEM] / 1e5, s->t_im - 273.15, s->pi_c, s->mu,
		s->eta_c, s->eta_t, s->w_wg, s->p_c_w / 1e3, s->p_t_w / 1e3,
		s->q_pu * o->par->q_r_kg * 1e6, pt->settle_s
	};
	size_t i;

	for (i = 0; i < sizeof(v) / sizeof(v[0]); i++)
		csv_put_num(w, v[i]);
	csv_put_str(w, mvem_limiter_name(s->limiter));
	csv_put_num(w, pt->converged);
	csv_put_str(w, pt->set);
	for (i = 0; i < sizeof(v2) / sizeof(v2[0]); i++)
		csv_put_num(w, v2[i]);
	csv_end_row(w);
}

/* Run the lines on nthr threads (worker k takes lines k, k + nthr, ...). */
static void
run_all(const struct mvem_run_opts *o, struct lc_point *pt, size_t npt)
{
	struct lc_job job[CPU_MAX_THREADS];
	size_t k, nthr = o->threads < 1 ? 1 : (size_t)o->threads;

	if (nthr > CPU_MAX_THREADS)
		nthr = CPU_MAX_THREADS;
	if (nthr > o->nspeeds)
		nthr = o->nspeeds > 0 ? o->nspeeds : 1;
	for (k = 0; k < nthr; k++) {
		job[k].o = o;
		job[k].pt = pt;
		job[k].npt = npt;
		job[k].first_line = k;
		job[k].nthr = nthr;
	}
	thr_run(worker, job, sizeof(job[0]), nthr);
}

void
mvem_load_char(const struct mvem_run_opts *o, struct csv_reader *r,
    FILE *out)
{
	struct lc_point *pt;
	struct csv_writer w;
	size_t i, bad = 0, npt = read_points(o, r, &pt);

	qsort(pt, npt, sizeof(*pt), cmp_point);
	run_all(o, pt, npt);
	csv_writer_init(&w, out, csv_delim(r), o->digits);
	for (i = 0; o->header && lc_cols[i] != NULL; i++)
		csv_put_str(&w, lc_cols[i]);
	if (o->header)
		csv_end_row(&w);
	for (i = 0; i < npt; i++) {
		write_point(&w, o, &pt[i]);
		bad += !pt[i].converged;
		free(pt[i].set);
	}
	free(pt);
	if (bad > 0)
		warnx("%zu point%s reached no steady state in %g s "
		    "(converged = 0)", bad, bad == 1 ? "" : "s",
		    o->steady.t_max_s);
}

void
mvem_run_defaults(struct mvem_run_opts *o)
{
	static const double paper_speeds[] = { 800, 1000, 1200, 1400, 1500 };

	memset(o, 0, sizeof(*o));
	o->header = 1;
	o->threads = 1;
	o->speeds = paper_speeds;
	o->nspeeds = sizeof paper_speeds / sizeof paper_speeds[0];
	o->speed_tol_rpm = 10;
	o->load_dyno = 1;
	o->interval_s = 0.1;
	o->max_time_s = MVEM_MAX_TIME_DEFAULT;
	o->progress = PROGRESS_AUTO;
	mvem_steady_default(&o->steady);
}

const char *
mvem_run_finish(struct mvem_run_opts *o, int scenario)
{
	double steps;

	if (o->h_s == 0)
		o->h_s = scenario ? MVEM_H_DEFAULT : MVEM_H_STEADY;
	steps = o->interval_s / o->h_s;
	if (scenario && fabs(steps - round(steps)) > 1e-6 * steps + 1e-9)
		return "--interval must be a whole number of steps (--step)";
	return NULL;
}

/* Accumulated errors of one (line, set) group. */
struct sm_group {
	double n_rpm;
	char *set;
	size_t n;
	double sum_abs, max_abs, worst;
};

static struct sm_group *sm_find(struct sm_group **g, size_t *ng,
    double n_rpm, const char *set);
static void sm_add(struct sm_group *g, double err);
static int cmp_group(const void *a, const void *b);
static void sm_row(struct csv_writer *w, int markdown,
    const char *const *cell, int n);

static struct sm_group *
sm_find(struct sm_group **g, size_t *ng, double n_rpm, const char *set)
{
	size_t i;

	for (i = 0; i < *ng; i++)
		if ((*g)[i].n_rpm == n_rpm && strcmp((*g)[i].set, set) == 0)
			return &(*g)[i];
	*g = ereallocarray(*g, *ng + 1, sizeof(**g));
	memset(&(*g)[*ng], 0, sizeof(**g));
	(*g)[*ng].n_rpm = n_rpm;
	(*g)[*ng].set = estrdup(set);
	return &(*g)[(*ng)++];
}

static void
sm_add(struct sm_group *g, double err)
{
	g->n++;
	g->sum_abs += fabs(err);
	if (fabs(err) > g->max_abs) {
		g->max_abs = fabs(err);
		g->worst = err;
	}
}

static int
cmp_group(const void *a, const void *b)
{
	const struct sm_group *p = a, *q = b;
	int c = strcmp(p->set, q->set);

	if (c != 0)
		return c;
	return (p->n_rpm > q->n_rpm) - (p->n_rpm < q->n_rpm);
}

/* One row of cells, as CSV through w or as a markdown table row. */
static void
sm_row(struct csv_writer *w, int markdown, const char *const *cell, int n)
{
	int i;

	for (i = 0; i < n; i++) {
		if (markdown)
			fprintf(w->fp, "| %s ", cell[i]);
		else
			csv_put_str(w, cell[i]);
	}
	if (markdown)
		fputs("|\n", w->fp);
	else
		csv_end_row(w);
}

void
mvem_summary(struct csv_reader *r, FILE *out, int digits, int markdown,
    int header)
{
	static const char *const head[6] = { "n_rpm", "set", "points",
		"mean_abs_err_pct", "max_abs_err_pct", "worst_err_pct" };
	static const char *const rule[6] = { "---:", "---", "---:", "---:",
		"---:", "---:" };
	size_t cl = csv_col(r, header ? "n_line_rpm" : "17");
	size_t ce = csv_col(r, header ? "err_pct" : "5"), i;
	long cs = csv_find(r, header ? "set" : "16");
	struct sm_group *g = NULL;
	size_t ng = 0;
	struct csv_writer w;
	char b[6][NUM_BUFSZ];
	const char *cell[6];
	double err, line;

	while (csv_read(r)) {
		line = csv_num(r, cl);
		err = csv_num(r, ce);
		if (isnan(line) || isnan(err))
			continue;
		cell[1] = cs >= 0 ? csv_field(r, (size_t)cs) : "";
		if (cell[1][0] == '\0')
			cell[1] = "all";
		sm_add(sm_find(&g, &ng, line, cell[1]), err);
		sm_add(sm_find(&g, &ng, NUM_INF, cell[1]), err);
	}
	qsort(g, ng, sizeof(*g), cmp_group);
	csv_writer_init(&w, out, csv_delim(r), digits);
	if (header || markdown)
		sm_row(&w, markdown, head, 6);
	if (markdown)
		sm_row(&w, markdown, rule, 6);
	for (i = 0; i < ng; i++) {
		cell[0] = isinf(g[i].n_rpm) ? "all" :
		    num_format(b[0], g[i].n_rpm, 0);
		cell[1] = g[i].set;
		cell[2] = num_format(b[2], (double)g[i].n, 0);
		cell[3] = num_format(b[3], g[i].sum_abs / (double)g[i].n,
		    digits);
		cell[4] = num_format(b[4], g[i].max_abs, digits);
		cell[5] = num_format(b[5], g[i].worst, digits);
		sm_row(&w, markdown, cell, 6);
		free(g[i].set);
	}
	free(g);
}
