/* svgxy: the data of a line or scatter chart: series, keys, axes. */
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
#include "svgpage.h"
#include "svgstyle.h"
#include "svgxy.h"

static void split_cols(struct xy *p, const char *list);
static void find_cols(struct xy *p, struct csv_reader *r);
static size_t intern(struct names *nm, const char *s, const char *what,
    const char *col, const char *opt);
static const char *group_key(char *buf, const struct csv_reader *r,
    long col, double step);
static void add_point(struct series *s, double x, double y, double lo,
    double hi);
static struct series *series_of(struct xy *p, size_t key, size_t f);
static void read_rows(struct xy *p, struct csv_reader *r);
static int cmp_num_str(const void *a, const void *b);
static void order_names(struct names *nm);
static void group_label(const struct xy *p, size_t g, char *buf,
    size_t size);
static void style_defaults(struct xy *p, struct key *k);
static void apply_styles(struct xy *p, struct key *k);
static void make_keys(struct xy *p);
static int cmp_x(const void *a, const void *b);
static void sort_series(struct series *s);
static void data_extent(const struct xy *p, long f, double *e);
static void set_ranges(struct xy *p);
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
			if (o->stack)	/* panel k; the key is the group */
				add_point(series_of(p, g * SVGP_MAXY, k), x, y,
				    lo, hi);
			else
				add_point(series_of(p, g * SVGP_MAXY + k, fc),
				    x, y, lo, hi);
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
	if (p->gi >= 0 && p->ny > 1 && !p->o->stack) {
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
		else if (p->ny == 1 || p->o->stack)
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

size_t
svgx_grid_cols(const struct xy *p, size_t nf)
{
	if (p->o->stack)
		return 1;
	return nf <= 3 ? nf : (size_t)ceil(sqrt((double)nf));
}

/*
 * Nice axes over every series, band and marker line, with about one
 * tick per 80 px across and 50 px up a panel; with --free-x and
 * --free-y (or --stack), an x or y axis for each facet too.
 */
static void
set_ranges(struct xy *p)
{
	const struct svgp_opts *o = p->o;
	size_t nf = p->facets.n > 0 ? p->facets.n : 1, i;
	size_t ncol = svgx_grid_cols(p, nf);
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
	if (o->ref_yx)
		nx = ny = nx > ny ? nx : ny;
	if (!isnan(o->xlo))
		svg_axis_fixed(&p->ax, o->xlo, o->xhi, nx);
	else
		svg_axis_auto(&p->ax, e[0], e[1], nx);
	if (!isnan(o->ylo))
		svg_axis_fixed(&p->ay, o->ylo, o->yhi, ny);
	else if (o->ref_yx)
		p->ay = p->ax;	/* y = x needs equal scales */
	else
		svg_axis_auto(&p->ay, e[2], e[3], ny);
	p->free_y = (o->free_y || o->stack) && isnan(o->ylo);
	for (i = 0; i < p->facets.n; i++) {
		p->fax[i] = p->ax;
		p->fay[i] = p->ay;
		data_extent(p, (long)i, e);
		if (e[0] > e[1])	/* a panel without points */
			continue;
		if (o->free_x && isnan(o->xlo))
			svg_axis_auto(&p->fax[i], e[0], e[1], nx);
		if (p->free_y)
			svg_axis_auto(&p->fay[i], e[2], e[3], ny);
	}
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
size_t
svgx_legend_items(const struct xy *p, struct svg_legend_item *it)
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
				if (p->gi >= 0 && p->ny > 1 && !p->o->stack) {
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
	if (p->gi < 0 || p->ny < 2 || p->o->stack)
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

void
svgx_free(struct xy *p)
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
svgx_load(struct xy *p, const struct svgp_opts *o, struct csv_reader *r)
{
	size_t i, nf;

	p->o = o;
	split_cols(p, o->ycols);
	find_cols(p, r);
	read_rows(p, r);
	order_names(&p->groups);
	for (i = 0; o->stack && i < p->ny; i++) {
		p->facets.v[i] = estrdup(p->ycol[i]);
		p->facets.n++;
	}
	order_names(&p->facets);
	make_keys(p);
	if (o->kind == SVGP_LINE)
		for (i = 0; i < p->nser; i++)
			sort_series(&p->ser[i]);
	nf = p->facets.n > 0 ? p->facets.n : 1;
	p->w = o->width_px > 0 ? o->width_px : nf > 1 ? 900 : o->ref_yx ?
	    600 : 720;
	p->h = o->height_px > 0 ? o->height_px : o->stack ?
	    160 + 150 * (double)nf : nf > 3 ? 640 : o->ref_yx ? 600 : 480;
	set_ranges(p);
}
