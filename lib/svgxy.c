/* svgxy: line and scatter charts: series by column and group, facets. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "err.h"
#include "num.h"
#include "svg.h"
#include "svgaxis.h"
#include "svgplot.h"
#include "svgstyle.h"

#define MAXGROUP	64
#define MAXFACET	24
#define MAXKEY		(SVGP_MAXY * MAXGROUP)

/* A legend entry: one y column in one group, with its style. */
struct key {
	size_t yk, g;
	struct svg_style st;
	char label[512];
	int used;
};

/* The points of one key in one facet. */
struct series {
	size_t key, f;
	double *x, *y, *lo, *hi;
	size_t n, cap;
};

/* Distinct values of a group or facet column, in display order. */
struct names {
	char *v[MAXFACET > MAXGROUP ? MAXFACET : MAXGROUP];
	size_t n, max;
	size_t rank[MAXGROUP];	/* display position of v[i] */
};

struct xy {
	const struct svgp_opts *o;
	char ycol[SVGP_MAXY][128];
	size_t ny, yi[SVGP_MAXY];
	long xi, gi, fi, loi, hii;
	struct names groups, facets;
	struct key keys[MAXKEY];
	struct series *ser;
	size_t nser, last;
	struct svg_axis ax, ay;
	struct svg_axis fax[MAXFACET];	/* x axis of each facet */
	int any_band_style;
	/* layout */
	double w, h, top, bottom, left, right;
	size_t ncol, nrow;
	double pw, ph, strip, gapx, gapy;
};

static void split_cols(struct xy *p, const char *list);
static void find_cols(struct xy *p, struct csv_reader *r);
static size_t intern(struct names *nm, const char *s, const char *what,
    const char *col, const char *opt);
static const char *group_key(char *buf, const struct csv_reader *r,
    long col, double step);
static void read_rows(struct xy *p, struct csv_reader *r);
static struct series *series_of(struct xy *p, size_t key, size_t f);
static void add_point(struct series *s, double x, double y, double lo,
    double hi);
static void order_names(struct names *nm);
static void make_keys(struct xy *p);
static void style_defaults(struct xy *p, struct key *k);
static void apply_styles(struct xy *p, struct key *k);
static void set_ranges(struct xy *p);
static void data_extent(const struct xy *p, long f, double *e);
static void sort_series(struct series *s);
static void layout(struct xy *p, double right);
static void panel_box(const struct xy *p, size_t f, double *x0,
    double *y0, double *x1, double *y1);
static void draw_panel(struct xy *p, size_t f, FILE *out);
static void draw_series(struct xy *p, const struct series *s, int what,
    FILE *out);
static size_t legend_items(const struct xy *p,
    struct svg_legend_item *it);
static void place_legend(struct xy *p, FILE *out, int pass);
static long legend_hits(const struct xy *p, double lx, double ly,
    double lw, double lh);
static void free_xy(struct xy *p);
static int cmp_num_str(const void *a, const void *b);
static void group_label(const struct xy *p, size_t g, char *buf,
    size_t size);
static int cmp_x(const void *a, const void *b);
static double xtick_gap(const struct svg_axis *a);
static void map_panel(struct xy *p, size_t f);
static int inside(const struct svg_axis *a, double v);
static void draw_guides(struct xy *p, double x0, double y0, double x1,
    double y1, FILE *out);
static const char *style_label(const struct svgp_opts *o,
    const char *name);

/* Copy the comma list of y columns. */
static void
split_cols(struct xy *p, const char *list)
{
	const char *q;
	size_t n;

	for (p->ny = 0; ; list = q + 1) {
		q = strchr(list, ',');
		n = q == NULL ? strlen(list) : (size_t)(q - list);
		if (p->ny == SVGP_MAXY)
			die("-y: at most %d columns", SVGP_MAXY);
		if (n == 0 || n >= sizeof p->ycol[0])
			die("-y: bad column list '%s'", p->o->ycols);
		memcpy(p->ycol[p->ny], list, n);
		p->ycol[p->ny++][n] = '\0';
		if (q == NULL)
			break;
	}
}

static void
find_cols(struct xy *p, struct csv_reader *r)
{
	const struct svgp_opts *o = p->o;
	char lo[128], hi[128];
	const char *c;
	size_t i;

	p->xi = (long)csv_col(r, o->xcol);
	for (i = 0; i < p->ny; i++)
		p->yi[i] = csv_col(r, p->ycol[i]);
	p->gi = o->gcol != NULL ? (long)csv_col(r, o->gcol) : -1;
	p->fi = o->fcol != NULL ? (long)csv_col(r, o->fcol) : -1;
	p->loi = p->hii = -1;
	if (o->band == NULL)
		return;
	c = strchr(o->band, ',');
	if (c == NULL || c == o->band || c[1] == '\0' ||
	    (size_t)(c - o->band) >= sizeof lo || strlen(c + 1) >= sizeof hi)
		die("--band: expected LO,HI column names");
	snprintf(lo, sizeof lo, "%.*s", (int)(c - o->band), o->band);
	snprintf(hi, sizeof hi, "%s", c + 1);
	p->loi = (long)csv_col(r, lo);
	p->hii = (long)csv_col(r, hi);
}

/* Index of s among the names, adding it when new. */
static size_t
intern(struct names *nm, const char *s, const char *what, const char *col,
    const char *opt)
{
	size_t i;

	for (i = 0; i < nm->n; i++)
		if (strcmp(nm->v[i], s) == 0)
			return i;
	if (nm->n == nm->max)
		die("more than %zu %s in column '%s' (round them with %s)",
		    nm->max, what, col, opt);
	nm->v[nm->n] = estrdup(s);
	return nm->n++;
}

/* The group of the current row: the field, or a number rounded to step. */
static const char *
group_key(char *buf, const struct csv_reader *r, long col, double step)
{
	double v;

	if (step <= 0)
		return csv_field(r, (size_t)col);
	v = csv_num(r, (size_t)col);
	if (isnan(v))
		return "NaN";
	return num_format(buf, round(v / step) * step + 0.0, 12);
}

static void
add_point(struct series *s, double x, double y, double lo, double hi)
{
	if (s->n == s->cap) {
		s->cap = s->cap ? 2 * s->cap : 64;
		s->x = ereallocarray(s->x, s->cap, sizeof *s->x);
		s->y = ereallocarray(s->y, s->cap, sizeof *s->y);
		s->lo = ereallocarray(s->lo, s->cap, sizeof *s->lo);
		s->hi = ereallocarray(s->hi, s->cap, sizeof *s->hi);
	}
	s->x[s->n] = x;
	s->y[s->n] = y;
	s->lo[s->n] = lo;
	s->hi[s->n++] = hi;
}

static struct series *
series_of(struct xy *p, size_t key, size_t f)
{
	size_t i;

	if (p->last < p->nser && p->ser[p->last].key == key &&
	    p->ser[p->last].f == f)
		return &p->ser[p->last];
	for (i = 0; i < p->nser; i++)
		if (p->ser[i].key == key && p->ser[i].f == f)
			break;
	if (i == p->nser) {
		p->ser = ereallocarray(p->ser, p->nser + 1, sizeof *p->ser);
		memset(&p->ser[i], 0, sizeof *p->ser);
		p->ser[i].key = key;
		p->ser[i].f = f;
		p->nser++;
	}
	p->last = i;
	return &p->ser[i];
}

static void
read_rows(struct xy *p, struct csv_reader *r)
{
	const struct svgp_opts *o = p->o;
	char buf[NUM_BUFSZ];
	double x, y, lo, hi, f = o->band_pct / 100;
	size_t g, fc, k;

	p->groups.max = MAXGROUP;
	p->facets.max = MAXFACET;
	while (csv_read(r)) {
		x = csv_num(r, (size_t)p->xi);
		g = p->gi < 0 ? 0 : intern(&p->groups,
		    group_key(buf, r, p->gi, o->gstep), "groups", o->gcol,
		    "--group-step");
		fc = p->fi < 0 ? 0 : intern(&p->facets,
		    group_key(buf, r, p->fi, o->fstep), "facets", o->fcol,
		    "--facet-step");
		lo = p->loi < 0 ? num_missing() : csv_num(r, (size_t)p->loi);
		hi = p->hii < 0 ? num_missing() : csv_num(r, (size_t)p->hii);
		for (k = 0; k < p->ny; k++) {
			y = csv_num(r, p->yi[k]);
			if (isnan(x) || isnan(y))
				continue;
			if (o->band_pct > 0) {
				lo = y * (1 - f);
				hi = y * (1 + f);
			}
			add_point(series_of(p, g * SVGP_MAXY + k, fc), x, y, lo,
			    hi);
		}
	}
	if (p->nser == 0)
		die("%s: no rows with numbers in the x and y columns",
		    csv_name(r));
}

static int
cmp_num_str(const void *a, const void *b)
{
	double x, y;

	num_parse(*(char *const *)a, &x);
	num_parse(*(char *const *)b, &y);
	return (x > y) - (x < y);
}

/* Numeric names are shown in increasing order, others as they came. */
static void
order_names(struct names *nm)
{
	char *sorted[MAXGROUP];
	double v;
	size_t i, j;

	for (i = 0; i < nm->n; i++)
		nm->rank[i] = i;
	for (i = 0; i < nm->n; i++)
		if (num_parse(nm->v[i], &v) != NUM_OK)
			return;
	memcpy(sorted, nm->v, nm->n * sizeof *sorted);
	qsort(sorted, nm->n, sizeof *sorted, cmp_num_str);
	for (i = 0; i < nm->n; i++)
		for (j = 0; j < nm->n; j++)
			if (sorted[j] == nm->v[i])
				nm->rank[i] = j;
}

/* The legend text of group g (its value, with the column's unit). */
static void
group_label(const struct xy *p, size_t g, char *buf, size_t size)
{
	const char *unit = svg_col_unit(p->o->gcol);

	if (unit != NULL)
		snprintf(buf, size, "%s %s", p->groups.v[g], unit);
	else
		snprintf(buf, size, "%s", p->groups.v[g]);
}

/* Colour, marker and look of a key before any --style. */
static void
style_defaults(struct xy *p, struct key *k)
{
	static const int looks[] = { SVG_SOLID, SVG_DASHED, SVG_DOTTED };
	size_t idx = p->gi >= 0 ? p->groups.rank[k->g] : k->yk, i, n = 0;
	struct svg_style *s = &k->st;

	memset(s, 0, sizeof *s);
	memcpy(s->color, svg_palette(idx), 8);
	s->marker = (int)(idx % 5);
	s->width_px = 1.8;
	s->line = SVG_NOLINE;
	if (p->o->kind == SVGP_SCATTER)
		return;
	if (p->gi >= 0 && p->ny > 1) {
		/* measured-vs-model: the first column as markers */
		if (k->yk == 0)
			return;
		s->line = looks[(k->yk - 1) % 3];
		s->marker = -1;
		return;
	}
	/* a lone short series gets markers, several lines do not */
	s->line = SVG_SOLID;
	for (i = 0; i < p->nser; i++) {
		if (p->ser[i].key == k->yk + k->g * SVGP_MAXY)
			n += p->ser[i].n;
		if (p->ser[i].key != p->ser[0].key)
			n = SIZE_MAX / 2;
	}
	if (n > 25 * (p->facets.n ? p->facets.n : 1))
		s->marker = -1;
}

/* Apply the --style options that name this key's column (pass 0), its
 * group (pass 1) or both as "col/group" (pass 2), in that order. */
static void
apply_styles(struct xy *p, struct key *k)
{
	const struct svgp_opts *o = p->o;
	const char *gname = p->gi >= 0 ? p->groups.v[k->g] : "";
	char both[400];
	size_t pass, i, n;
	int match;

	snprintf(both, sizeof both, "%s/%s", p->ycol[k->yk], gname);
	for (pass = 0; pass < 3; pass++)
		for (i = 0; i < o->nstyle; i++) {
			n = (size_t)(strchr(o->style[i], '=') - o->style[i]);
			if (pass == 0)
				match = strlen(p->ycol[k->yk]) == n &&
				    strncmp(o->style[i], p->ycol[k->yk], n) == 0;
			else if (pass == 1)
				match = p->gi >= 0 && strlen(gname) == n &&
				    strncmp(o->style[i], gname, n) == 0;
			else
				match = strlen(both) == n &&
				    strncmp(o->style[i], both, n) == 0;
			if (match)
				svg_style_apply(&k->st, o->style[i] + n + 1);
		}
}

static void
make_keys(struct xy *p)
{
	char gl[200], yl[200];
	struct key *k;
	size_t i;

	for (i = 0; i < p->o->nstyle; i++)
		if (strstr(p->o->style[i], "band") != NULL)
			p->any_band_style = 1;
	for (i = 0; i < p->nser; i++) {
		k = &p->keys[p->ser[i].key];
		if (k->used)
			continue;
		k->used = 1;
		k->yk = p->ser[i].key % SVGP_MAXY;
		k->g = p->ser[i].key / SVGP_MAXY;
		style_defaults(p, k);
		/* by default the band goes with the first (reference) column */
		if ((p->o->band != NULL || p->o->band_pct > 0) &&
		    !p->any_band_style && k->yk == 0)
			k->st.band = 1;
		apply_styles(p, k);
		svgp_axis_title(yl, sizeof yl, NULL, p->ycol[k->yk]);
		if (p->gi >= 0)
			group_label(p, k->g, gl, sizeof gl);
		if (p->gi < 0)
			snprintf(k->label, sizeof k->label, "%s", yl);
		else if (p->ny == 1)
			snprintf(k->label, sizeof k->label, "%s", gl);
		else
			snprintf(k->label, sizeof k->label, "%s, %s", gl, yl);
		if (k->st.label != NULL)
			snprintf(k->label, sizeof k->label, "%s", k->st.label);
	}
}

static int
cmp_x(const void *a, const void *b)
{
	const double *u = a, *v = b;

	if (u[0] != v[0])
		return (u[0] > v[0]) - (u[0] < v[0]);
	return (u[4] > v[4]) - (u[4] < v[4]);	/* stable: input order */
}

/* Sort a series' points by x (lines and bands join them in that order). */
static void
sort_series(struct series *s)
{
	double *t = ereallocarray(NULL, s->n, 5 * sizeof *t);
	size_t i;

	for (i = 0; i < s->n; i++) {
		t[5 * i] = s->x[i];
		t[5 * i + 1] = s->y[i];
		t[5 * i + 2] = s->lo[i];
		t[5 * i + 3] = s->hi[i];
		t[5 * i + 4] = (double)i;
	}
	qsort(t, s->n, 5 * sizeof *t, cmp_x);
	for (i = 0; i < s->n; i++) {
		s->x[i] = t[5 * i];
		s->y[i] = t[5 * i + 1];
		s->lo[i] = t[5 * i + 2];
		s->hi[i] = t[5 * i + 3];
	}
	free(t);
}

/* Extent of the points (and bands) of facet f, or of all when f < 0. */
static void
data_extent(const struct xy *p, long f, double *e)
{
	size_t i, j;

	e[0] = e[2] = HUGE_VAL;
	e[1] = e[3] = -HUGE_VAL;
	for (i = 0; i < p->nser; i++) {
		const struct series *s = &p->ser[i];
		int band = p->keys[s->key].st.band;

		if (f >= 0 && s->f != (size_t)f)
			continue;
		for (j = 0; j < s->n; j++) {
			e[0] = fmin(e[0], s->x[j]);
			e[1] = fmax(e[1], s->x[j]);
			e[2] = fmin(e[2], s->y[j]);
			e[3] = fmax(e[3], s->y[j]);
			if (band && !isnan(s->lo[j]) && !isnan(s->hi[j])) {
				e[2] = fmin(e[2], s->lo[j]);
				e[3] = fmax(e[3], s->hi[j]);
			}
		}
	}
}

/*
 * Nice axes over every series, band and marker line, with about one
 * tick per 80 px across and 50 px up a panel; with --free-x, an x axis
 * for each facet too.
 */
static void
set_ranges(struct xy *p)
{
	const struct svgp_opts *o = p->o;
	size_t nf = p->facets.n > 0 ? p->facets.n : 1, i;
	size_t ncol = nf <= 3 ? nf : (size_t)ceil(sqrt((double)nf));
	size_t nrow = (nf + ncol - 1) / ncol;
	int nx = (int)((p->w - 140) / (double)ncol / 80);
	int ny = (int)((p->h - 150) / (double)nrow / 50);
	double e[4];

	nx = nx < 3 ? 3 : nx > 8 ? 8 : nx;
	ny = ny < 3 ? 3 : ny > 8 ? 8 : ny;
	data_extent(p, -1, e);
	for (i = 0; i < o->nvline; i++) {
		e[0] = fmin(e[0], o->vline[i]);
		e[1] = fmax(e[1], o->vline[i]);
	}
	if (o->ref_yx) {
		e[0] = e[2] = fmin(e[0], e[2]);
		e[1] = e[3] = fmax(e[1], e[3]);
	}
	if (!isnan(o->xlo))
		svg_axis_fixed(&p->ax, o->xlo, o->xhi, nx);
	else
		svg_axis_auto(&p->ax, e[0], e[1], nx);
	if (!isnan(o->ylo))
		svg_axis_fixed(&p->ay, o->ylo, o->yhi, ny);
	else
		svg_axis_auto(&p->ay, e[2], e[3], ny);
	for (i = 0; i < p->facets.n; i++) {
		p->fax[i] = p->ax;
		if (!o->free_x || !isnan(o->xlo))
			continue;
		data_extent(p, (long)i, e);
		svg_axis_auto(&p->fax[i], e[0], e[1], nx);
	}
}

/* Room between panels for the last and first x tick labels. */
static double
xtick_gap(const struct svg_axis *a)
{
	char buf[NUM_BUFSZ];
	double t[64], w0, w1;
	size_t n = svg_axis_ticks(a, t, 64);

	if (n == 0)
		return 0;
	w0 = svg_text_width(svg_tick_label(buf, a, t[0]), 12, 0);
	w1 = svg_text_width(svg_tick_label(buf, a, t[n - 1]), 12, 0);
	return (w0 + w1) / 2 + 18;
}

/* Panel grid and sizes for a right margin of right px. */
static void
layout(struct xy *p, double right)
{
	size_t nf = p->facets.n > 0 ? p->facets.n : 1, i;

	p->ncol = nf <= 3 ? nf : (size_t)ceil(sqrt((double)nf));
	p->nrow = (nf + p->ncol - 1) / p->ncol;
	p->strip = nf > 1 ? 20 : 0;
	p->gapx = fmax(16, xtick_gap(&p->ax));
	for (i = 0; i < p->facets.n; i++)
		p->gapx = fmax(p->gapx, xtick_gap(&p->fax[i]));
	p->gapy = 30;
	p->left = 12 + 18 + 12 + svg_axis_label_width(&p->ay) + 8;
	p->right = right;
	p->pw = (p->w - p->left - p->right - p->gapx * (double)(p->ncol - 1)) /
	    (double)p->ncol;
	p->ph = (p->bottom - p->top - 50 - p->strip * (double)p->nrow -
	    p->gapy * (double)(p->nrow - 1)) / (double)p->nrow;
	if (p->pw < 40 || p->ph < 40)
		die("the chart does not fit in %gx%g px", p->w, p->h);
}

/* Box of panel number f (display order), px. */
static void
panel_box(const struct xy *p, size_t f, double *x0, double *y0, double *x1,
    double *y1)
{
	size_t c = f % p->ncol, row = f / p->ncol;

	*x0 = p->left + (double)c * (p->pw + p->gapx);
	*y0 = p->top + p->strip + (double)row * (p->strip + p->ph + p->gapy);
	*x1 = *x0 + p->pw;
	*y1 = *y0 + p->ph;
}

/* Map the axes onto panel f. */
static void
map_panel(struct xy *p, size_t f)
{
	double x0, y0, x1, y1;

	panel_box(p, f, &x0, &y0, &x1, &y1);
	p->ax.p0 = x0;
	p->ax.p1 = x1;
	p->ay.p0 = y1;
	p->ay.p1 = y0;
}

/* Whether v lies in the axis range (markers outside are not drawn). */
static int
inside(const struct svg_axis *a, double v)
{
	double eps = (a->hi - a->lo) * 1e-9;

	return v >= a->lo - eps && v <= a->hi + eps;
}

/* what 0: the band, 1: the line, 2: the markers. */
static void
draw_series(struct xy *p, const struct series *s, int what, FILE *out)
{
	const struct svg_style *st = &p->keys[s->key].st;
	double *px, *py;
	char attrs[200];
	size_t i, m = 0;

	if ((what == 0 && !st->band) || (what == 1 && st->line == SVG_NOLINE) ||
	    (what == 2 && st->marker < 0))
		return;
	px = ereallocarray(NULL, 2 * s->n, sizeof *px);
	py = ereallocarray(NULL, 2 * s->n, sizeof *py);
	if (what == 0) {
		for (i = 0; i < s->n; i++)
			if (!isnan(s->lo[i]) && !isnan(s->hi[i])) {
				px[m] = svg_axis_map(&p->ax, s->x[i]);
				py[m++] = svg_axis_map(&p->ay, s->hi[i]);
			}
		for (i = s->n; i-- > 0;)
			if (!isnan(s->lo[i]) && !isnan(s->hi[i])) {
				px[m] = svg_axis_map(&p->ax, s->x[i]);
				py[m++] = svg_axis_map(&p->ay, s->lo[i]);
			}
		snprintf(attrs, sizeof attrs, "fill=\"%s\" fill-opacity=\"0.18\""
		    " stroke=\"none\"", st->color);
		if (m > 2)
			svg_poly(out, px, py, m, 1, attrs);
	} else if (what == 1) {
		for (i = 0; i < s->n; i++) {
			px[i] = svg_axis_map(&p->ax, s->x[i]);
			py[i] = svg_axis_map(&p->ay, s->y[i]);
		}
		svg_poly(out, px, py, s->n, 0,
		    svg_style_stroke(attrs, sizeof attrs, st));
	} else {
		if (st->marker == 5)
			snprintf(attrs, sizeof attrs, "fill=\"none\" stroke=\"%s\""
			    " stroke-width=\"1.4\"", st->color);
		else
			snprintf(attrs, sizeof attrs, "fill=\"%s\" "
			    "stroke=\"#ffffff\" stroke-width=\"0.6\"", st->color);
		fputs("<g>\n", out);
		for (i = 0; i < s->n; i++)
			if (inside(&p->ax, s->x[i]) && inside(&p->ay, s->y[i]))
				svg_marker(out, st->marker,
				    svg_axis_map(&p->ax, s->x[i]),
				    svg_axis_map(&p->ay, s->y[i]), 3.4, attrs);
		fputs("</g>\n", out);
	}
	free(px);
	free(py);
}

/* Marker lines (--vline) and the y = x reference of a panel. */
static void
draw_guides(struct xy *p, double x0, double y0, double x1, double y1,
    FILE *out)
{
	const struct svgp_opts *o = p->o;
	double lo, hi, px;
	size_t i;

	if (o->ref_yx) {
		lo = fmax(p->ax.lo, p->ay.lo);
		hi = fmin(p->ax.hi, p->ay.hi);
		svg_line(out, svg_axis_map(&p->ax, lo), svg_axis_map(&p->ay, lo),
		    svg_axis_map(&p->ax, hi), svg_axis_map(&p->ay, hi),
		    "stroke=\"#666666\" stroke-width=\"1.2\" "
		    "stroke-dasharray=\"5,4\"");
	}
	for (i = 0; i < o->nvline; i++) {
		px = svg_axis_map(&p->ax, o->vline[i]);
		if (px < x0 - 0.5 || px > x1 + 0.5)
			continue;
		svg_line(out, px, y0, px, y1, "stroke=\"#444444\" "
		    "stroke-width=\"1.2\" stroke-dasharray=\"4,3\"");
		if (o->vline_label[i] != NULL)
			svg_text(out, px + (px > x1 - 120 ? -5 : 5), y0 + 16,
			    px > x1 - 120 ? 'e' : 's', 12, 0, "fill=\"#333333\"",
			    1, o->vline_label[i]);
	}
}

static void
draw_panel(struct xy *p, size_t f, FILE *out)
{
	size_t pos = p->facets.n > 0 ? p->facets.rank[f] : 0, i;
	double x0, y0, x1, y1;
	char buf[256];
	int what;

	if (p->facets.n > 0)
		p->ax = p->fax[f];
	map_panel(p, pos);
	panel_box(p, pos, &x0, &y0, &x1, &y1);
	svg_axis_draw(out, &p->ax, 'x', x0, y0, x1, y1, 1, NULL);
	svg_axis_draw(out, &p->ay, 'y', x0, y0, x1, y1, pos % p->ncol == 0,
	    NULL);
	if (p->facets.n > 0) {
		const char *unit = svg_col_unit(p->o->fcol);

		snprintf(buf, sizeof buf, "%s%s%s", p->facets.v[f],
		    unit ? " " : "", unit ? unit : "");
		svg_text(out, (x0 + x1) / 2, y0 - 6, 'm', 13, 0,
		    "font-weight=\"bold\" fill=\"#222222\"", 0, buf);
	}
	fprintf(out, "<clipPath id=\"clip%zu\">", pos);
	svg_rect(out, x0, y0, x1 - x0, y1 - y0, NULL);
	fprintf(out, "</clipPath>\n<g clip-path=\"url(#clip%zu)\">\n", pos);
	draw_guides(p, x0, y0, x1, y1, out);
	for (what = 0; what < 3; what++) {
		if (what == 2)	/* markers on the frame stay whole */
			fputs("</g>\n", out);
		for (i = 0; i < p->nser; i++)
			if (p->ser[i].f == f)
				draw_series(p, &p->ser[i], what, out);
	}
	svg_rect(out, x0, y0, x1 - x0, y1 - y0,
	    "fill=\"none\" stroke=\"#222222\" stroke-width=\"1\"");
}

/* The label= of the last --style naming exactly name, or NULL. */
static const char *
style_label(const struct svgp_opts *o, const char *name)
{
	const char *lab = NULL, *l;
	size_t i, n = strlen(name);

	for (i = 0; i < o->nstyle; i++)
		if (strncmp(o->style[i], name, n) == 0 && o->style[i][n] == '=' &&
		    (l = strstr(o->style[i] + n, "label=")) != NULL)
			lab = l + 6;
	return lab;
}

/*
 * Legend rows: one per key; with groups and several y columns, one per
 * group (its colour) and then one per column (its look, in grey).
 */
static size_t
legend_items(const struct xy *p, struct svg_legend_item *it)
{
	static char lab[MAXGROUP + SVGP_MAXY][200];
	size_t n = 0, r, g, k, key;
	const char *l;

	for (r = 0; r < (p->gi >= 0 ? p->groups.n : 1); r++)
		for (g = 0; g < (p->gi >= 0 ? p->groups.n : 1); g++) {
			if (p->gi >= 0 && p->groups.rank[g] != r)
				continue;
			for (k = 0; k < p->ny; k++) {
				key = g * SVGP_MAXY + k;
				if (!p->keys[key].used)
					continue;
				it[n].style = p->keys[key].st;
				it[n].label = p->keys[key].label;
				if (p->gi >= 0 && p->ny > 1) {
					group_label(p, g, lab[n], sizeof lab[n]);
					if ((l = style_label(p->o,
					    p->groups.v[g])) != NULL)
						snprintf(lab[n], sizeof lab[n],
						    "%s", l);
					it[n].label = lab[n];
					it[n].style.line = SVG_SOLID;
					it[n].style.band = 0;
					n++;
					break;
				}
				n++;
			}
		}
	if (p->gi < 0 || p->ny < 2)
		return n;
	for (k = 0; k < p->ny; k++)
		for (g = 0; g < p->groups.n; g++) {
			key = g * SVGP_MAXY + k;
			if (!p->keys[key].used)
				continue;
			it[n].style = p->keys[key].st;
			memcpy(it[n].style.color, "#333333", 8);
			l = style_label(p->o, p->ycol[k]);
			if (l == NULL)
				l = svg_col_label(lab[MAXGROUP + k],
				    sizeof lab[0], p->ycol[k]);
			it[n++].label = l;
			break;
		}
	return n;
}

/* Points and line samples of the (one-panel) chart inside a box. */
static long
legend_hits(const struct xy *p, double lx, double ly, double lw,
    double lh)
{
	double x, y, x2, y2, t, d;
	long hits = 0;
	size_t i, j;

	for (i = 0; i < p->nser; i++) {
		const struct series *s = &p->ser[i];
		int line = p->keys[s->key].st.line != SVG_NOLINE;

		for (j = 0; j < s->n; j++) {
			x = svg_axis_map(&p->ax, s->x[j]);
			y = svg_axis_map(&p->ay, s->y[j]);
			if (x > lx - 5 && x < lx + lw + 5 && y > ly - 5 &&
			    y < ly + lh + 5)
				hits++;
			if (!line || j + 1 == s->n)
				continue;
			x2 = svg_axis_map(&p->ax, s->x[j + 1]);
			y2 = svg_axis_map(&p->ay, s->y[j + 1]);
			d = hypot(x2 - x, y2 - y);
			for (t = 4; t < d; t += 4)
				if (x + (x2 - x) * t / d > lx - 3 &&
				    x + (x2 - x) * t / d < lx + lw + 3 &&
				    y + (y2 - y) * t / d > ly - 3 &&
				    y + (y2 - y) * t / d < ly + lh + 3)
					hits++;
		}
	}
	return hits;
}

/*
 * Choose where the legend goes (pass 0, which may widen the right
 * margin) and draw it there (pass 1).
 */
static void
place_legend(struct xy *p, FILE *out, int pass)
{
	static struct svg_legend_item it[MAXGROUP + SVGP_MAXY];
	static double lx, ly;
	static int show;
	const char *where = p->o->legend, *corners[] = { "ne", "nw", "se",
		"sw" };
	double lw, lh, x0, y0, x1, y1;
	size_t n = legend_items(p, it), i, nf = p->facets.n;
	long best = -1, h;

	if (pass == 1) {
		if (show)
			svg_legend_draw(out, it, n, lx, ly);
		return;
	}
	show = strcmp(where, "none") != 0 &&
	    (n > 1 || strcmp(where, "auto") != 0);
	if (!show)
		return;
	svg_legend_size(it, n, &lw, &lh);
	if (nf > 1 && p->ncol * p->nrow > nf && strcmp(where, "right") != 0) {
		panel_box(p, nf, &x0, &y0, &x1, &y1);
		lx = (x0 + x1 - lw) / 2;
		ly = (y0 + y1 - lh) / 2;
		return;
	}
	map_panel(p, 0);
	panel_box(p, 0, &x0, &y0, &x1, &y1);
	for (i = 0; i < 4 && nf <= 1; i++) {
		if (strcmp(where, "auto") != 0 && strcmp(where, corners[i]) != 0)
			continue;
		h = legend_hits(p, corners[i][1] == 'e' ? x1 - lw - 8 : x0 + 8,
		    corners[i][0] == 'n' ? y0 + 8 : y1 - lh - 8, lw, lh);
		if (best < 0 || h < best ||
		    strcmp(where, corners[i]) == 0) {
			best = strcmp(where, corners[i]) == 0 ? 0 : h;
			lx = corners[i][1] == 'e' ? x1 - lw - 8 : x0 + 8;
			ly = corners[i][0] == 'n' ? y0 + 8 : y1 - lh - 8;
		}
	}
	if (best == 0)
		return;
	layout(p, lw + 28);
	lx = p->w - lw - 12;
	ly = p->top + p->strip;
}

static void
free_xy(struct xy *p)
{
	size_t i;

	for (i = 0; i < p->nser; i++) {
		free(p->ser[i].x);
		free(p->ser[i].y);
		free(p->ser[i].lo);
		free(p->ser[i].hi);
	}
	free(p->ser);
	for (i = 0; i < p->groups.n; i++)
		free(p->groups.v[i]);
	for (i = 0; i < p->facets.n; i++)
		free(p->facets.v[i]);
	free(p);
}

void
svgp_xy(const struct svgp_opts *o, struct csv_reader *r, FILE *out)
{
	struct xy *p = ecalloc(1, sizeof *p);
	char buf[300], t[340];
	double x0, y0, x1, y1, ybot;
	size_t i, nf;

	p->o = o;
	split_cols(p, o->ycols);
	find_cols(p, r);
	read_rows(p, r);
	order_names(&p->groups);
	order_names(&p->facets);
	make_keys(p);
	if (o->kind == SVGP_LINE)
		for (i = 0; i < p->nser; i++)
			sort_series(&p->ser[i]);
	nf = p->facets.n > 0 ? p->facets.n : 1;
	p->w = o->width_px > 0 ? o->width_px : nf > 1 ? 900 : o->ref_yx ?
	    600 : 720;
	p->h = o->height_px > 0 ? o->height_px : nf > 3 ? 640 : o->ref_yx ?
	    600 : 480;
	set_ranges(p);
	svgp_page(o, p->w, p->h, out, &p->top, &p->bottom);
	layout(p, 24);
	place_legend(p, out, 0);
	for (i = 0; i < nf; i++)
		draw_panel(p, i, out);
	panel_box(p, (p->nrow - 1) * p->ncol, &x0, &y0, &x1, &y1);
	ybot = y1;
	panel_box(p, p->ncol - 1, &x0, &y0, &x1, &y1);
	svg_text(out, (p->left + x1) / 2, ybot + 44, 'm', 14, 0,
	    "fill=\"#222222\"", 1, svg_axis_title(t, sizeof t, &p->ax,
	    svgp_axis_title(buf, sizeof buf, o->xlabel, o->xcol)));
	if (o->ylabel != NULL)
		snprintf(buf, sizeof buf, "%s", o->ylabel);
	else if (p->ny == 1)
		svg_col_label(buf, sizeof buf, p->ycol[0]);
	else
		svg_col_quantity(buf, sizeof buf, p->ycol[0]);
	svg_text(out, 26, (p->top + p->strip + ybot) / 2, 'm', 14, -90,
	    "fill=\"#222222\"", 1, svg_axis_title(t, sizeof t, &p->ay, buf));
	place_legend(p, out, 1);
	svg_end(out);
	free_xy(p);
}
