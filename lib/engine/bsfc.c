/* bsfc: BSFC maps from an efficiency forest: grids, optimum line, propeller curve. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bsfc.h"
#include "csv.h"
#include "engine.h"
#include "err.h"
#include "num.h"
#include "rf.h"
#include "stats.h"

static double range_at(const struct bsfc_range *r, size_t i);
static int is_inside(const struct bsfc_opts *o, double n, double p);
static int model_outside(const struct bsfc_opts *o, double n, double p);
static long run_long(const struct bsfc_opts *o, struct csv_writer *w);
static long run_matrix(const struct bsfc_opts *o, struct csv_writer *w);
static long run_optimum(const struct bsfc_opts *o, struct csv_writer *w);
static long run_propeller(const struct bsfc_opts *o, struct csv_writer *w);
static void put_point_header(const struct bsfc_opts *o, struct csv_writer *w,
    int power_first);
static int emit_point(const struct bsfc_opts *o, struct csv_writer *w,
    double n, double p);

void
bsfc_bind_model(struct bsfc_opts *o, const char *speed_col,
    const char *power_col)
{
	const struct rf_model *m = o->model;
	const char *t = rf_target_name(m);
	size_t i, found = 0;

	if (strcmp(t, "eta_i") == 0)
		o->target = BSFC_TARGET_ETA_I;
	else if (strcmp(t, "bsfc_g_kwh") == 0)
		o->target = BSFC_TARGET_BSFC;
	else
		die("model target '%s' is neither eta_i nor bsfc_g_kwh", t);
	if (rf_ninputs(m) != 2)
		die("model has %zu inputs; bsfc-grid needs a forest of speed "
		    "and power", rf_ninputs(m));
	for (i = 0; i < 2; i++) {
		if (strcmp(rf_input_name(m, i), speed_col) == 0)
			o->in_speed = i, found |= 1;
		else if (strcmp(rf_input_name(m, i), power_col) == 0)
			o->in_power = i, found |= 2;
	}
	if (found != 3)
		die("model inputs are '%s' and '%s', not '%s' and '%s'",
		    rf_input_name(m, 0), rf_input_name(m, 1), speed_col,
		    power_col);
}

struct point {
	double n, p, b;
};

static int
by_speed(const void *a, const void *b)
{
	const struct point *x = a, *y = b;

	return x->n < y->n ? -1 : x->n > y->n ? 1 :
	    x->p < y->p ? -1 : x->p > y->p;
}

static int
by_power(const void *a, const void *b)
{
	const struct point *x = a, *y = b;

	return x->p < y->p ? -1 : x->p > y->p;
}

/* Read the points of a measured map (dies on a bad or impossible row,
 * and on a missing value unless skip_missing). */
static struct point *
read_points(const char *path, int skip_missing, size_t *n)
{
	struct csv_reader *r = csv_open(path, ',', 1);
	size_t col[3], j, cap = 0, skipped = 0;
	struct point *pt = NULL;
	double v[3];

	col[0] = csv_col(r, "n_rpm");
	col[1] = csv_col(r, "pe_kw");
	col[2] = csv_col(r, "bsfc_g_kwh");
	*n = 0;
	while (csv_read(r)) {
		struct point q;

		for (j = 0; j < 3; j++)
			if (isnan(v[j] = csv_num(r, col[j])) && !skip_missing) {
				free(pt);
				die_at(csv_name(r), csv_line(r), "missing value "
				    "in column '%s' (--skip-missing drops such "
				    "rows)", csv_colname(r, col[j]));
			}
		q.n = v[0];
		q.p = v[1];
		q.b = v[2];
		if (isnan(q.n) || isnan(q.p) || isnan(q.b)) {
			skipped++;
			continue;
		}
		if (q.n <= 0 || q.p <= 0 || q.b <= 0) {
			free(pt);
			die_at(csv_name(r), csv_line(r), "physically impossible "
			    "row: speed, power and BSFC must be positive");
		}
		if (*n == cap) {
			cap = cap ? 2 * cap : 256;
			pt = ereallocarray(pt, cap, sizeof *pt);
		}
		pt[(*n)++] = q;
	}
	if (skipped > 0)
		warnx("%s: %zu row%s with a missing value skipped", csv_name(r),
		    skipped, skipped == 1 ? "" : "s");
	if (*n == 0)
		die_at(csv_name(r), 0, "no data rows");
	csv_close(r);
	return pt;
}

struct bsfc_lines *
bsfc_read_lines(const char *path, double gap_rpm, int skip_missing)
{
	struct bsfc_lines *l = ecalloc(1, sizeof *l);
	size_t n, i, k, j0;
	struct point *pt = read_points(path, skip_missing, &n);
	double sum;

	qsort(pt, n, sizeof *pt, by_speed);
	l->gap = gap_rpm;
	l->speed = ecalloc(n, sizeof(double));
	l->start = ecalloc(n, sizeof(size_t));
	l->count = ecalloc(n, sizeof(size_t));
	l->p = ecalloc(n, sizeof(double));
	l->b = ecalloc(n, sizeof(double));
	for (j0 = 0; j0 < n; j0 = i) {
		sum = pt[j0].n;
		for (i = j0 + 1; i < n && pt[i].n - pt[i - 1].n <= gap_rpm; i++)
			sum += pt[i].n;
		if (i - j0 < 2) {
			double at = pt[j0].n;

			free(pt);
			bsfc_free_lines(l);
			die("%s: the speed line at %g r/min has one point", path,
			    at);
		}
		qsort(pt + j0, i - j0, sizeof *pt, by_power);
		k = l->nlines++;
		l->speed[k] = sum / (double)(i - j0);
		l->start[k] = j0;
		l->count[k] = i - j0;
	}
	for (i = 0; i < n; i++) {
		l->p[i] = pt[i].p;
		l->b[i] = pt[i].b;
	}
	free(pt);
	return l;
}

void
bsfc_free_lines(struct bsfc_lines *l)
{
	if (l == NULL)
		return;
	free(l->speed);
	free(l->start);
	free(l->count);
	free(l->p);
	free(l->b);
	free(l);
}

/* BSFC along line k at power p, NaN outside its measured powers. */
static double
line_at(const struct bsfc_lines *l, size_t k, double p)
{
	const double *x = l->p + l->start[k], *y = l->b + l->start[k];
	size_t n = l->count[k];

	if (p < x[0] || p > x[n - 1])
		return NUM_NAN;
	return stats_interp(x, y, n, p);
}

double
bsfc_lines_at(const struct bsfc_lines *l, double n_rpm, double pe_kw)
{
	size_t k;
	double t;

	if (l->nlines == 1)
		return n_rpm == l->speed[0] ? line_at(l, 0, pe_kw) : (double)NAN;
	/* a grid speed within the lines' scatter of the end lines is on them */
	if (n_rpm < l->speed[0] && n_rpm >= l->speed[0] - l->gap / 2)
		n_rpm = l->speed[0];
	if (n_rpm > l->speed[l->nlines - 1] &&
	    n_rpm <= l->speed[l->nlines - 1] + l->gap / 2)
		n_rpm = l->speed[l->nlines - 1];
	if (n_rpm < l->speed[0] || n_rpm > l->speed[l->nlines - 1])
		return NUM_NAN;
	k = stats_bracket(l->speed, l->nlines, n_rpm);
	t = (n_rpm - l->speed[k]) / (l->speed[k + 1] - l->speed[k]);
	return (1 - t) * line_at(l, k, pe_kw) + t * line_at(l, k + 1, pe_kw);
}

double
bsfc_point(const struct bsfc_opts *o, double n_rpm, double pe_kw,
    double *eta_i)
{
	double x[2], y, bsfc;

	if (o->lines != NULL) {
		bsfc = bsfc_lines_at(o->lines, n_rpm, pe_kw);
		*eta_i = eng_eta_i(o->eng, n_rpm, pe_kw, bsfc);
		return bsfc;
	}
	x[o->in_speed] = n_rpm;
	x[o->in_power] = pe_kw;
	y = rf_predict(o->model, x);	/* the paper's Eq. 10: f(n, P) */
	if (o->target == BSFC_TARGET_BSFC) {
		bsfc = y;
		*eta_i = eng_eta_i(o->eng, n_rpm, pe_kw, bsfc);
	} else {
		*eta_i = y;
		bsfc = eng_bsfc(o->eng, n_rpm, pe_kw, y);
	}
	if (!(*eta_i > 0 && *eta_i < 1) || !(bsfc > 0))
		return NUM_NAN;
	return bsfc;
}

void
bsfc_load_full_load(struct bsfc_opts *o, const char *path,
    const char *speed_col)
{
	struct csv_reader *r;
	size_t in;
	long ip, it;

	if (path == NULL) {
		if (o->eng->full_load.n == 0)
			die("%s: no full_load_curve; give --full-load FILE or "
			    "--no-envelope", o->eng->path);
		eng_full_load_copy(&o->full_load, &o->eng->full_load);
		return;
	}
	r = csv_open(path, ',', 1);
	in = csv_col(r, speed_col);
	ip = csv_find(r, "pe_max_kw");
	it = ip < 0 ? (long)csv_col(r, "torque_max_nm") : -1;
	while (csv_read(r)) {
		double n = csv_num(r, in), v = csv_num(r, ip >= 0 ?
		    (size_t)ip : (size_t)it);

		if (isnan(n) || isnan(v) || n <= 0 || v < 0)
			die_at(csv_name(r), csv_line(r), "full-load curve needs "
			    "a positive speed and power");
		if (o->full_load.n > 0 &&
		    n <= o->full_load.n_rpm[o->full_load.n - 1])
			die_at(csv_name(r), csv_line(r), "speed must increase");
		if (ip >= 0)
			eng_full_load_add_kw(&o->full_load, n, v);
		else
			eng_full_load_add(&o->full_load, n, v);
	}
	if (o->full_load.n == 0)
		die_at(csv_name(r), 0, "no data rows");
	csv_close(r);
}

void
bsfc_defaults(struct bsfc_opts *o)
{
	double pmax = 0;
	size_t i;

	if (o->full_load.n == 0 && (o->speed.step == 0 || o->power.step == 0))
		die("without a full-load curve the speed and power ranges "
		    "are needed");
	for (i = 0; i < o->full_load.n; i++)
		if (o->full_load.pe_kw[i] > pmax)
			pmax = o->full_load.pe_kw[i];
	if (o->speed.step == 0) {
		o->speed.from = o->full_load.n_rpm[0];
		o->speed.to = o->full_load.n_rpm[o->full_load.n - 1];
		o->speed.step = 10;
	}
	if (o->power.step == 0) {
		o->power.step = pmax / 50;
		o->power.from = o->power.step;
		o->power.to = pmax;
	}
	if (o->mode == BSFC_PROPELLER && isnan(o->prop_k))
		o->prop_k = eng_get(o->eng, ENG_K_rated_power_kw) /
		    pow(eng_get(o->eng, ENG_K_rated_speed_rpm), 3);
}

/* The points of a range, with a tolerance of 1e-9 steps at its end. */
static double
range_points(const struct bsfc_range *r)
{
	return floor((r->to - r->from) / r->step + 1e-9) + 1;
}

size_t
bsfc_range_count(const struct bsfc_range *r, size_t max_points)
{
	double k;

	if (!(r->step > 0) || !(r->to >= r->from))
		die("empty range %g:%g:%g", r->from, r->to, r->step);
	k = range_points(r);
	if (k > (double)max_points)
		die("range %g:%g:%g has more than %zu points", r->from, r->to,
		    r->step, max_points);
	return (size_t)k;
}

/* The most points a range may have in o->mode: a million; a matrix's
 * rows or columns 100000. */
static size_t
mode_max(const struct bsfc_opts *o)
{
	return o->mode == BSFC_MATRIX ? 100000 : 1000000;
}

/* The points of range r of o (bsfc_range_count in o->mode's limit). */
static size_t
mode_count(const struct bsfc_opts *o, const struct bsfc_range *r)
{
	return bsfc_range_count(r, mode_max(o));
}

void
bsfc_check_ranges(const struct bsfc_opts *o)
{
	const struct bsfc_range *r[2] = { &o->speed, &o->power };
	static const char *const name[2] = { "--speed", "--power" };
	char a[NUM_BUFSZ], b[NUM_BUFSZ], c[NUM_BUFSZ];
	int k, walked = o->mode == BSFC_PROPELLER ? 1 : 2;

	for (k = 0; k < walked; k++)
		if (r[k]->step > 0 && range_points(r[k]) > (double)mode_max(o))
			die("option '%s': %s:%s:%s has more than %zu points",
			    name[k], num_format(a, r[k]->from, 0),
			    num_format(b, r[k]->to, 0),
			    num_format(c, r[k]->step, 0), mode_max(o));
}

static double
range_at(const struct bsfc_range *r, size_t i)
{
	return r->from + (double)i * r->step;
}

/* 1 when the model is asked outside its training data at (n, p). */
static int
model_outside(const struct bsfc_opts *o, double n, double p)
{
	double x[2];

	if (o->model == NULL)
		return 0;
	x[o->in_speed] = n;
	x[o->in_power] = p;
	return rf_outside(o->model, x);
}

static int
is_inside(const struct bsfc_opts *o, double n, double p)
{
	return eng_full_load_inside(&o->full_load, n, p, o->min_load);
}

/*
 * Write the long-format row of grid point (n, p) unless it is above full
 * load and not --mark; return 1 when the model was asked outside its
 * training data there.
 */
static int
emit_point(const struct bsfc_opts *o, struct csv_writer *w, double n,
    double p)
{
	int in = is_inside(o, n, p);
	double eta, bsfc;

	if (!in && !o->mark)
		return 0;
	bsfc = bsfc_point(o, n, p, &eta);
	csv_put_num(w, n);
	csv_put_num(w, p);
	csv_put_num(w, eta);
	csv_put_num(w, bsfc);
	if (o->mark)
		csv_put_str(w, in ? "1" : "0");
	csv_end_row(w);
	return in && model_outside(o, n, p);
}

static void
put_point_header(const struct bsfc_opts *o, struct csv_writer *w,
    int power_first)
{
	csv_put_str(w, power_first ? "pe_kw" : "n_rpm");
	csv_put_str(w, power_first ? "n_rpm" : "pe_kw");
	csv_put_str(w, "eta_i");
	csv_put_str(w, "bsfc_g_kwh");
	if (o->mark)
		csv_put_str(w, "inside");
	csv_end_row(w);
}

static long
run_long(const struct bsfc_opts *o, struct csv_writer *w)
{
	size_t ns = mode_count(o, &o->speed);
	size_t np = mode_count(o, &o->power), i, j;
	long outside = 0;

	put_point_header(o, w, 0);
	for (i = 0; i < ns; i++)
		for (j = 0; j < np; j++)
			outside += emit_point(o, w, range_at(&o->speed, i),
			    range_at(&o->power, j));
	return outside;
}

static long
run_matrix(const struct bsfc_opts *o, struct csv_writer *w)
{
	size_t ns = mode_count(o, &o->speed);
	size_t np = mode_count(o, &o->power), i, j;
	double n, p, eta;
	char buf[NUM_BUFSZ];
	long outside = 0;

	csv_put_str(w, "n_rpm");
	for (j = 0; j < np; j++)
		csv_put_str(w, num_format(buf, range_at(&o->power, j), 0));
	csv_end_row(w);
	for (i = 0; i < ns; i++) {
		n = range_at(&o->speed, i);
		csv_put_num(w, n);
		for (j = 0; j < np; j++) {
			p = range_at(&o->power, j);
			if (!is_inside(o, n, p)) {
				csv_put_num(w, NUM_NAN);
				continue;
			}
			csv_put_num(w, bsfc_point(o, n, p, &eta));
			outside += model_outside(o, n, p);
		}
		csv_end_row(w);
	}
	return outside;
}

static long
run_optimum(const struct bsfc_opts *o, struct csv_writer *w)
{
	size_t ns = mode_count(o, &o->speed);
	size_t np = mode_count(o, &o->power), i, j;
	double n, p, eta, bsfc, best, best_n, best_eta;
	long outside = 0;

	put_point_header(o, w, 1);
	for (j = 0; j < np; j++) {
		p = range_at(&o->power, j);
		best = best_n = best_eta = NUM_NAN;
		for (i = 0; i < ns; i++) {
			n = range_at(&o->speed, i);
			if (!is_inside(o, n, p))
				continue;
			bsfc = bsfc_point(o, n, p, &eta);
			if (!isnan(bsfc) && (isnan(best) || bsfc < best))
				best = bsfc, best_n = n, best_eta = eta;
		}
		if (isnan(best))
			continue;
		outside += model_outside(o, best_n, p);
		csv_put_num(w, p);
		csv_put_num(w, best_n);
		csv_put_num(w, best_eta);
		csv_put_num(w, best);
		if (o->mark)
			csv_put_str(w, "1");
		csv_end_row(w);
	}
	return outside;
}

static long
run_propeller(const struct bsfc_opts *o, struct csv_writer *w)
{
	size_t ns = mode_count(o, &o->speed), i;
	double n;
	long outside = 0;

	put_point_header(o, w, 0);
	for (i = 0; i < ns; i++) {
		n = range_at(&o->speed, i);
		outside += emit_point(o, w, n, o->prop_k * n * n * n);
	}
	return outside;
}

long
bsfc_run(const struct bsfc_opts *o, FILE *out)
{
	struct csv_writer w;

	csv_writer_init(&w, out, o->delim, o->digits);
	switch (o->mode) {
	case BSFC_MATRIX:
		return run_matrix(o, &w);
	case BSFC_OPTIMUM:
		return run_optimum(o, &w);
	case BSFC_PROPELLER:
		return run_propeller(o, &w);
	case BSFC_LONG:
		break;
	}
	return run_long(o, &w);
}
