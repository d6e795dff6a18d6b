/* svgpanel: line and scatter charts: panels, axes, series, legend. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "num.h"
#include "svg.h"
#include "svgaxis.h"
#include "svgpage.h"
#include "svgpanel.h"
#include "svgstyle.h"
#include "svgxy.h"

static double xtick_gap(const struct svg_axis *a);
static double ylabel_width(const struct xy *p);
static void layout(struct xy *p, double right);
static void panel_box(const struct xy *p, size_t f, double *x0,
    double *y0, double *x1, double *y1);
static void map_panel(struct xy *p, size_t f);
static int inside(const struct svg_axis *a, double v);
static void draw_series(struct xy *p, const struct series *s, int what,
    FILE *out);
static void draw_guides(struct xy *p, double x0, double y0, double x1,
    double y1, FILE *out);
static void draw_panel(struct xy *p, size_t f, FILE *out);
static long legend_hits(const struct xy *p, size_t f, double lx, double ly,
    double lw, double lh);
static void place_legend(struct xy *p, FILE *out, int pass);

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

/* Width of the widest y tick label of any panel. */
static double
ylabel_width(const struct xy *p)
{
	double w = svg_axis_label_width(&p->ay);
	size_t i;

	for (i = 0; p->free_y && i < p->facets.n; i++)
		w = fmax(w, svg_axis_label_width(&p->fay[i]));
	return w;
}

/*
 * Panel grid and sizes for a right margin of right px.  Stacked panels
 * have no title strip and share the x tick labels of the bottom one;
 * free y axes label every panel, so columns leave room for them.
 */
static void
layout(struct xy *p, double right)
{
	size_t nf = p->facets.n > 0 ? p->facets.n : 1, i;

	p->ncol = svgx_grid_cols(p, nf);
	p->nrow = (nf + p->ncol - 1) / p->ncol;
	p->strip = nf > 1 && !p->o->stack ? 20 : 0;
	p->gapx = fmax(16, xtick_gap(&p->ax));
	for (i = 0; i < p->facets.n; i++)
		p->gapx = fmax(p->gapx, xtick_gap(&p->fax[i]));
	if (p->free_y)
		p->gapx = fmax(p->gapx, ylabel_width(p) + 24);
	p->gapy = p->o->stack ? 20 : 30;
	p->left = 12 + 18 + 12 + ylabel_width(p) + 8;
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
	char buf[256], t[300];
	int what;

	if (p->facets.n > 0)
		p->ax = p->fax[f];
	if (p->facets.n > 0 && p->free_y)
		p->ay = p->fay[f];
	map_panel(p, pos);
	panel_box(p, pos, &x0, &y0, &x1, &y1);
	svg_axis_draw(out, &p->ax, 'x', x0, y0, x1, y1, !p->o->stack ||
	    pos + 1 == p->facets.n, NULL);
	svg_axis_draw(out, &p->ay, 'y', x0, y0, x1, y1, pos % p->ncol == 0 ||
	    p->free_y, NULL);
	if (p->o->stack) {	/* each panel's own y title */
		svgp_axis_title(buf, sizeof buf, NULL, p->facets.v[f]);
		svg_text(out, 26, (y0 + y1) / 2, 'm', 13, -90,
		    "fill=\"#222222\"", 1, svg_axis_title(t, sizeof t, &p->ay,
		    buf));
	} else if (p->facets.n > 0) {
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

/* Points and line samples of panel f (mapped) inside a box. */
static long
legend_hits(const struct xy *p, size_t f, double lx, double ly, double lw,
    double lh)
{
	double x, y, x2, y2, t, d;
	long hits = 0;
	size_t i, j;

	for (i = 0; i < p->nser; i++) {
		const struct series *s = &p->ser[i];
		int line = p->keys[s->key].st.line != SVG_NOLINE;

		if (s->f != f)
			continue;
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
	double lw, lh, x0, y0, x1, y1, cx, cy;
	size_t n = svgx_legend_items(p, it), i, f, nf = p->facets.n;
	struct svg_axis ay = p->ay;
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
	/* a corner of the one panel, or of any stacked panel */
	for (f = 0; f < (p->o->stack ? nf : nf <= 1); f++) {
		p->ay = p->free_y ? p->fay[f] : ay;
		map_panel(p, f);
		panel_box(p, f, &x0, &y0, &x1, &y1);
		for (i = 0; i < 4; i++) {
			if (strcmp(where, "auto") != 0 &&
			    strcmp(where, corners[i]) != 0)
				continue;
			cx = corners[i][1] == 'e' ? x1 - lw - 8 : x0 + 8;
			cy = corners[i][0] == 'n' ? y0 + 8 : y1 - lh - 8;
			if (cx < x0 || cy < y0)
				continue;	/* larger than the panel */
			h = legend_hits(p, f, cx, cy, lw, lh);
			if (best < 0 || h < best ||
			    strcmp(where, corners[i]) == 0) {
				best = strcmp(where, corners[i]) == 0 ? 0 : h;
				lx = cx;
				ly = cy;
			}
		}
	}
	p->ay = ay;
	if (best == 0)
		return;
	layout(p, lw + 28);
	lx = p->w - lw - 12;
	ly = p->top + p->strip;
}

void
svgp_xy(const struct svgp_opts *o, struct csv_reader *r, FILE *out)
{
	struct xy *p = ecalloc(1, sizeof *p);
	char buf[300], t[340];
	double x0, y0, x1, y1, ybot;
	size_t i, nf;

	svgx_load(p, o, r);
	nf = p->facets.n > 0 ? p->facets.n : 1;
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
	if (!o->stack)	/* stacked panels carry their own */
		svg_text(out, 26, (p->top + p->strip + ybot) / 2, 'm', 14, -90,
		    "fill=\"#222222\"", 1, svg_axis_title(t, sizeof t, &p->ay,
		    buf));
	place_legend(p, out, 1);
	svg_end(out);
	svgx_free(p);
}
