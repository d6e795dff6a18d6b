/* svgcont: contour charts: labelled iso-lines of one or two data sets. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "num.h"
#include "svg.h"
#include "svgaxis.h"
#include "svgcont.h"
#include "svgenv.h"
#include "svgmesh.h"
#include "svgpage.h"
#include "svgstyle.h"

#define MAXLEVEL	SVGP_MAXLEVEL
#define MAXLABEL	400
#define LABEL_PX	10.0

/* A level label waiting to be drawn over every line. */
struct label {
	double x, y, w, angle;
	char text[NUM_BUFSZ];
	int set;
};

struct cont {
	const struct svgp_opts *o;
	struct svg_mesh m[2];
	size_t nm;
	struct svg_axis ax, ay, az;	/* az: for the level labels */
	double lev[MAXLEVEL];
	size_t nlev;
	double x0, y0, x1, y1;		/* plot box, px */
	struct label lab[MAXLABEL];
	size_t nlab;
	int set;			/* data set being drawn */
	char text[NUM_BUFSZ];		/* label of the level being drawn */
	struct svg_env env;		/* full-load curve; n 0: none */
	double *epx, *epy;		/* env in px, then the clip corners */
	FILE *out;
};

static const char *const set_color[2] = { "#0b5fa5", "#c0392b" };

static void parse_levels(struct cont *c);
static void z_extent(const struct cont *c, double *lo, double *hi);
static void auto_levels(struct cont *c);
static void relative_levels(struct cont *c, double lo, double hi);
static void read_envelope(struct cont *c, struct csv_reader *r,
    const char *xcol, const char *ycol);
static int in_envelope(const struct cont *c, double x, double y);
static int near_envelope(const struct cont *c, double x, double y,
    double r);
static void map_envelope(struct cont *c);
static void draw_envelope(const struct cont *c);
static void set_axes(struct cont *c);
static void draw_line(const double *x, const double *y, size_t n,
    int closed, void *arg);
static void draw_edge(const double *x, const double *y, size_t n,
    int closed, void *arg);
static void try_label(struct cont *c, const double *px, const double *py,
    size_t n);
static int label_fits(const struct cont *c, double x, double y, double w);
static void draw_labels(const struct cont *c);
static void draw_sets(struct cont *c);
static void draw_legend(struct cont *c);
static long legend_hits(const struct cont *c, double lx, double ly,
    double lw, double lh);

static void
parse_levels(struct cont *c)
{
	double step = HUGE_VAL;
	size_t i;

	c->nlev = c->o->nlevels_given;
	memcpy(c->lev, c->o->levels, c->nlev * sizeof(c->lev[0]));
	for (i = 1; i < c->nlev; i++)
		step = fmin(step, c->lev[i] - c->lev[i - 1]);
	c->az.step = c->nlev > 1 ? svg_nice(step, 1) : 1;
	if (c->nlev > 1 && c->az.step > step)
		c->az.step /= 10;
	c->az.exp10 = 0;
}

/* The range of z over every data set, or --zrange. */
static void
z_extent(const struct cont *c, double *lo, double *hi)
{
	size_t i;

	*lo = HUGE_VAL;
	*hi = -HUGE_VAL;
	for (i = 0; i < c->nm; i++) {
		*lo = fmin(*lo, c->m[i].zmin);
		*hi = fmax(*hi, c->m[i].zmax);
	}
	if (!isnan(c->o->zlo)) {
		*lo = c->o->zlo;
		*hi = c->o->zhi;
	}
}

/*
 * The default levels, as the BSFC maps of engine data sheets are drawn:
 * at fixed relative steps above the minimum (1, 2, 3, 5, 7.5, 10, 15,
 * 20, 30, 50, 75, 100, 150 ... %), dense where the map is flat and the
 * optimum lies, sparse at part load.  Each is rounded to a nice step of
 * about half its distance to the one before, so labels stay short
 * (192, 194, 196, 200, 204, 210, 220, 230, 250 ... for a minimum of 190).
 */
static void
relative_levels(struct cont *c, double lo, double hi)
{
	static const double pct[] = { 1, 2, 3, 5, 7.5, 10, 15, 20, 30, 50,
		75 };
	double base = fabs(lo) > 0 ? fabs(lo) : fmax(fabs(hi), 1);
	double r, prev = 0, q, v, qmin = HUGE_VAL;
	size_t k;

	c->nlev = 0;
	for (k = 0; c->nlev < MAXLEVEL && k < 200; k++) {
		/* past the table: 100, 150, 200, 300, 500, 750, 1000 % ... */
		r = k < 11 ? pct[k] : pct[(k - 11) % 6 + 5] *
		    pow(10, (double)((k - 11) / 6 + 1));
		q = svg_nice(base * (r - prev) / 100 / 2, 1);
		prev = r;
		v = round((lo + base * r / 100) / q) * q;
		if (v >= hi)
			break;
		if (v <= lo || (c->nlev > 0 && v <= c->lev[c->nlev - 1]))
			continue;
		c->lev[c->nlev++] = v;
		qmin = fmin(qmin, q);
	}
	c->az.exp10 = 0;
	c->az.step = c->nlev > 0 ? qmin : 1;
}

/*
 * Automatic levels: relative steps above the minimum by default; with
 * --levels-step the multiples of the step, with --nlevels round levels
 * about (zmax - zmin) / nlevels apart; strictly inside the range.
 */
static void
auto_levels(struct cont *c)
{
	double lo, hi, v, step;
	int d = 0;

	z_extent(c, &lo, &hi);
	if (c->o->levels_step <= 0 && c->o->nlevels <= 0) {
		relative_levels(c, lo, hi);
		return;
	}
	c->az.exp10 = 0;
	if (c->o->levels_step > 0) {
		step = c->o->levels_step;
		if (hi > lo && (hi - lo) / step > MAXLEVEL)
			die("--levels-step %g: more than %d levels from %g to %g",
			    step, MAXLEVEL, lo, hi);
		/* labels with the step's decimals (2.5: one) */
		while (d < 9 && fabs(step * pow(10, d) - round(step *
		    pow(10, d))) > 1e-6 * step * pow(10, d))
			d++;
		c->az.step = pow(10, -d);
	} else
		c->az.step = step = hi > lo ? svg_nice((hi - lo) /
		    c->o->nlevels, 1) : 1;
	c->nlev = 0;
	for (v = ceil(lo / step) * step; v <= hi && c->nlev < MAXLEVEL;
	    v += step)
		if (v > lo || v == lo)
			c->lev[c->nlev++] = round(v / step) * step;
}

/* Read the full-load curve (--envelope) named in the options. */
static void
read_envelope(struct cont *c, struct csv_reader *r, const char *xcol,
    const char *ycol)
{
	struct csv_reader *er = csv_open(c->o->envelope, csv_delim(r), 1);

	svg_env_read(er, xcol, ycol, &c->env);
	csv_close(er);
}

/*
 * Whether the point (px) lies under the curve, inside the clip polygon
 * of draw_sets (the curve, then down to the plot's floor); crossing
 * number test.
 */
static int
in_envelope(const struct cont *c, double x, double y)
{
	size_t n = c->env.n + 2, i, j;
	int in = 0;

	for (i = 0, j = n - 1; i < n; j = i++)
		if ((c->epy[i] > y) != (c->epy[j] > y) && x < c->epx[j] +
		    (c->epx[i] - c->epx[j]) * (y - c->epy[j]) /
		    (c->epy[i] - c->epy[j]))
			in = !in;
	return in;
}

/*
 * Whether the drawn envelope (the curve and its two ends, not the floor
 * under it) passes within r px of (x, y).
 */
static int
near_envelope(const struct cont *c, double x, double y, double r)
{
	double dx, dy, t, l2;
	size_t n = c->env.n + 2, i, j;

	for (i = 0; i < n; i++) {
		j = (i + 1) % n;
		if (i == n - 2)	/* the floor */
			continue;
		dx = c->epx[j] - c->epx[i];
		dy = c->epy[j] - c->epy[i];
		l2 = dx * dx + dy * dy;
		t = l2 > 0 ? ((x - c->epx[i]) * dx + (y - c->epy[i]) * dy) / l2
		    : 0;
		t = t < 0 ? 0 : t > 1 ? 1 : t;
		if (hypot(x - c->epx[i] - t * dx, y - c->epy[i] - t * dy) < r)
			return 1;
	}
	return 0;
}

/*
 * The curve in px, then the two corners on the plot's floor under its
 * ends: the polygon of the region a map may fill.
 */
static void
map_envelope(struct cont *c)
{
	size_t n = c->env.n, i;

	if (n == 0)
		return;
	c->epx = ereallocarray(NULL, n + 2, sizeof *c->epx);
	c->epy = ereallocarray(NULL, n + 2, sizeof *c->epy);
	for (i = 0; i < n; i++) {
		c->epx[i] = svg_axis_map(&c->ax, c->env.x[i]);
		c->epy[i] = svg_axis_map(&c->ay, c->env.y[i]);
	}
	c->epx[n] = c->epx[n - 1];
	c->epx[n + 1] = c->epx[0];
	c->epy[n] = c->epy[n + 1] = c->y1 + 1;
}

/* The full-load curve and its ends down to the floor (in the plot clip). */
static void
draw_envelope(const struct cont *c)
{
	size_t n = c->env.n;

	svg_poly(c->out, c->epx, c->epy, n, 0, "fill=\"none\" "
	    "stroke=\"#222222\" stroke-width=\"1.8\" "
	    "stroke-linejoin=\"round\"");
	svg_line(c->out, c->epx[0], c->epy[0], c->epx[n + 1], c->epy[n + 1],
	    "stroke=\"#222222\" stroke-width=\"1\"");
	svg_line(c->out, c->epx[n - 1], c->epy[n - 1], c->epx[n], c->epy[n],
	    "stroke=\"#222222\" stroke-width=\"1\"");
}

static void
set_axes(struct cont *c)
{
	const struct svgp_opts *o = c->o;
	double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
	size_t i;

	for (i = 0; i < c->nm; i++) {
		x0 = fmin(x0, c->m[i].xmin);
		x1 = fmax(x1, c->m[i].xmax);
		y0 = fmin(y0, c->m[i].ymin);
		y1 = fmax(y1, c->m[i].ymax);
	}
	/* the full-load curve over the data's speeds stays in the plot */
	for (i = 0; i < c->env.n; i++)
		if (c->env.x[i] >= x0 && c->env.x[i] <= x1)
			y1 = fmax(y1, c->env.y[i]);
	/* a map is drawn over the extent of its data */
	svg_axis_fixed(&c->ax, isnan(o->xlo) ? x0 : o->xlo,
	    isnan(o->xlo) ? x1 : o->xhi, 8);
	svg_axis_fixed(&c->ay, isnan(o->ylo) ? y0 : o->ylo,
	    isnan(o->ylo) ? y1 : o->yhi, 8);
}

/* Is there room for a label of width w centred at (x, y)? */
static int
label_fits(const struct cont *c, double x, double y, double w)
{
	size_t i;

	if (x - w / 2 < c->x0 + 2 || x + w / 2 > c->x1 - 2 ||
	    y - 8 < c->y0 || y + 8 > c->y1)
		return 0;
	/* clear of the full-load line by the label's half diagonal */
	if (c->env.n > 0 && (!in_envelope(c, x, y) ||
	    near_envelope(c, x, y, hypot(w / 2, 7) + 2)))
		return 0;
	for (i = 0; i < c->nlab; i++)
		if (hypot(x - c->lab[i].x, y - c->lab[i].y) <
		    (w + c->lab[i].w) / 2 + 6)
			return 0;
	return 1;
}

/* Put the level's label on the polyline (px) where it fits best. */
static void
try_label(struct cont *c, const double *px, const double *py, size_t n)
{
	static const double frac[] = { 0.5, 0.35, 0.65, 0.2, 0.8 };
	double *s, total, w, at, t, x, y, dx, dy, ang;
	size_t i, k, j;

	if (n < 2 || c->nlab == MAXLABEL)
		return;
	s = ereallocarray(NULL, n, sizeof *s);
	for (s[0] = 0, i = 1; i < n; i++)
		s[i] = s[i - 1] + hypot(px[i] - px[i - 1], py[i] - py[i - 1]);
	total = s[n - 1];
	w = svg_text_width(c->text, LABEL_PX, 0) + 6;
	for (k = 0; k < 5 && total > 2.5 * w; k++) {
		at = frac[k] * total;
		for (j = 1; j + 1 < n && s[j] < at; j++)
			;
		t = s[j] > s[j - 1] ? (at - s[j - 1]) / (s[j] - s[j - 1]) : 0;
		x = px[j - 1] + t * (px[j] - px[j - 1]);
		y = py[j - 1] + t * (py[j] - py[j - 1]);
		if (!label_fits(c, x, y, w))
			continue;
		dx = px[j] - px[j - 1];
		dy = py[j] - py[j - 1];
		ang = atan2(dy, dx) * 180 / NUM_PI;
		if (ang > 90)
			ang -= 180;
		else if (ang < -90)
			ang += 180;
		c->lab[c->nlab].x = x;
		c->lab[c->nlab].y = y;
		c->lab[c->nlab].w = w;
		c->lab[c->nlab].angle = ang;
		c->lab[c->nlab].set = c->set;
		memcpy(c->lab[c->nlab++].text, c->text, sizeof c->text);
		break;
	}
	free(s);
}

/* Draw one contour polyline (data coordinates) and look for a label. */
static void
draw_line(const double *x, const double *y, size_t n, int closed,
    void *arg)
{
	struct cont *c = arg;
	double *px = ereallocarray(NULL, n, sizeof *px);
	double *py = ereallocarray(NULL, n, sizeof *py);
	char attrs[200];
	size_t i;

	(void)closed;
	for (i = 0; i < n; i++) {
		px[i] = svg_axis_map(&c->ax, x[i]);
		py[i] = svg_axis_map(&c->ay, y[i]);
	}
	snprintf(attrs, sizeof attrs, "fill=\"none\" stroke=\"%s\" "
	    "stroke-width=\"1.5\" stroke-linejoin=\"round\"%s",
	    set_color[c->set], c->set ? " stroke-dasharray=\"6,3\"" : "");
	svg_poly(c->out, px, py, n, 0, attrs);
	try_label(c, px, py, n);
	free(px);
	free(py);
}

/* One edge of the envelope outline. */
static void
draw_edge(const double *x, const double *y, size_t n, int closed,
    void *arg)
{
	struct cont *c = arg;

	(void)n;
	(void)closed;
	svg_line(c->out, svg_axis_map(&c->ax, x[0]), svg_axis_map(&c->ay, y[0]),
	    svg_axis_map(&c->ax, x[1]), svg_axis_map(&c->ay, y[1]),
	    c->set ? "stroke=\"#999999\" stroke-width=\"1\" "
	    "stroke-dasharray=\"2,2\"" : "stroke=\"#888888\" "
	    "stroke-width=\"1\"");
}

static void
draw_labels(const struct cont *c)
{
	char attrs[200];
	size_t i;

	for (i = 0; i < c->nlab; i++) {
		const struct label *l = &c->lab[i];

		svg_text(c->out, l->x, l->y + 3.5, 'm', LABEL_PX, l->angle,
		    "fill=\"#ffffff\" stroke=\"#ffffff\" stroke-width=\"3\" "
		    "stroke-linejoin=\"round\"", 0, l->text);
		snprintf(attrs, sizeof attrs, "fill=\"%s\"", set_color[l->set]);
		svg_text(c->out, l->x, l->y + 3.5, 'm', LABEL_PX, l->angle,
		    attrs, 0, l->text);
	}
}

/* Data points of both sets inside a box (px), to keep the legend off. */
static long
legend_hits(const struct cont *c, double lx, double ly, double lw,
    double lh)
{
	double x, y;
	long hits = 0;
	size_t i, k;

	for (k = 0; k < c->nm; k++)
		for (i = 0; i < c->m[k].nv; i++) {
			if (isnan(c->m[k].z[i]))
				continue;
			x = svg_axis_map(&c->ax, c->m[k].x[i]);
			y = svg_axis_map(&c->ay, c->m[k].y[i]);
			if (x > lx - 4 && x < lx + lw + 4 && y > ly - 4 &&
			    y < ly + lh + 4)
				hits++;
		}
	return hits;
}

static void
draw_legend(struct cont *c)
{
	static const char *const corners[] = { "nw", "ne", "se", "sw" };
	struct svg_legend_item it[3];
	const char *where = c->o->legend;
	double lw, lh, lx = 0, ly = 0, x, y;
	long best = -1, h;
	size_t i, n = c->nm + (c->env.n > 0);

	if (strcmp(where, "none") == 0 || (n < 2 &&
	    strcmp(where, "auto") == 0))
		return;
	for (i = 0; i < c->nm; i++) {
		memset(&it[i].style, 0, sizeof it[i].style);
		memcpy(it[i].style.color, set_color[i], 8);
		it[i].style.line = i ? SVG_DASHED : SVG_SOLID;
		it[i].style.marker = -1;
		it[i].style.width_px = 1.5;
		it[i].label = i == 0 ? (c->o->label ? c->o->label : "data") :
		    c->o->overlay_label ? c->o->overlay_label : "overlay";
	}
	if (c->env.n > 0) {
		memset(&it[c->nm].style, 0, sizeof it[c->nm].style);
		memcpy(it[c->nm].style.color, "#222222", 8);
		it[c->nm].style.line = SVG_SOLID;
		it[c->nm].style.marker = -1;
		it[c->nm].style.width_px = 1.8;
		it[c->nm].label = "full-load curve";
	}
	svg_legend_size(it, n, &lw, &lh);
	for (i = 0; i < 4; i++) {
		if (strcmp(where, "auto") != 0 && strcmp(where, "right") != 0 &&
		    strcmp(where, corners[i]) != 0)
			continue;
		x = corners[i][1] == 'e' ? c->x1 - lw - 8 : c->x0 + 8;
		y = corners[i][0] == 'n' ? c->y0 + 8 : c->y1 - lh - 8;
		h = legend_hits(c, x, y, lw, lh);
		if (best < 0 || h < best) {
			best = h;
			lx = x;
			ly = y;
		}
	}
	svg_legend_draw(c->out, it, n, lx, ly);
}

/* Outlines and iso-lines of every data set (clipped), then the labels. */
static void
draw_sets(struct cont *c)
{
	size_t i, k;

	fputs("<clipPath id=\"plot\">", c->out);
	svg_rect(c->out, c->x0, c->y0, c->x1 - c->x0, c->y1 - c->y0, NULL);
	fputs("</clipPath>\n<g clip-path=\"url(#plot)\">\n", c->out);
	if (c->env.n > 0) {	/* nothing above the full-load curve */
		fputs("<clipPath id=\"envelope\">", c->out);
		svg_poly(c->out, c->epx, c->epy, c->env.n + 2, 1, NULL);
		fputs("</clipPath>\n<g clip-path=\"url(#envelope)\">\n",
		    c->out);
	}
	for (k = 0; k < c->nm && c->env.n == 0; k++) {
		c->set = (int)k;
		svg_mesh_outline(&c->m[k], draw_edge, c);
	}
	for (k = 0; k < c->nm; k++)
		for (i = 0; i < c->nlev; i++) {
			c->set = (int)k;
			svg_tick_label(c->text, &c->az, c->lev[i]);
			svg_mesh_contour(&c->m[k], c->lev[i], draw_line, c);
		}
	if (c->env.n > 0) {
		fputs("</g>\n", c->out);
		draw_envelope(c);
	}
	fputs("</g>\n", c->out);
	draw_labels(c);
}

void
svgp_contour(const struct svgp_opts *o, struct csv_reader *r,
    struct csv_reader *ov, FILE *out)
{
	struct cont *c = ecalloc(1, sizeof *c);
	const char *xcol = o->xcol ? o->xcol : "n_rpm";
	const char *ycol = o->ycols ? o->ycols : "pe_kw";
	const char *zcol = o->zcol ? o->zcol : "bsfc_g_kwh";
	double w = o->width_px > 0 ? o->width_px : 720, top, bottom;
	double h = o->height_px > 0 ? o->height_px : 540;
	char buf[300], lab[320];
	size_t k;

	c->o = o;
	c->out = out;
	svg_mesh_read(r, xcol, ycol, zcol, o->inside, &c->m[0]);
	c->nm = 1;
	if (ov != NULL)
		svg_mesh_read(ov, xcol, ycol, zcol, o->inside, &c->m[c->nm++]);
	if (o->levels != NULL)
		parse_levels(c);
	else
		auto_levels(c);
	if (o->envelope != NULL)
		read_envelope(c, r, xcol, ycol);
	set_axes(c);
	svgp_page(o, w, h, out, &top, &bottom);
	c->x0 = 12 + 18 + 12 + svg_axis_label_width(&c->ay) + 8;
	c->x1 = w - 24;
	c->y0 = top;
	c->y1 = bottom - 50;
	c->ax.p0 = c->x0;
	c->ax.p1 = c->x1;
	c->ay.p0 = c->y1;
	c->ay.p1 = c->y0;
	map_envelope(c);
	svg_axis_draw(out, &c->ax, 'x', c->x0, c->y0, c->x1, c->y1, 1,
	    svgp_axis_title(buf, sizeof buf, o->xlabel, xcol));
	svg_axis_draw(out, &c->ay, 'y', c->x0, c->y0, c->x1, c->y1, 1,
	    svgp_axis_title(buf, sizeof buf, o->ylabel, ycol));
	draw_sets(c);
	svg_rect(out, c->x0, c->y0, c->x1 - c->x0, c->y1 - c->y0,
	    "fill=\"none\" stroke=\"#222222\" stroke-width=\"1\"");
	/* what the lines are of, under the plot at the right (no title there) */
	snprintf(lab, sizeof lab, "iso-lines: %s",
	    svgp_axis_title(buf, sizeof buf, o->zlabel, zcol));
	svg_text(out, c->x1, c->y1 + 42, 'e', 12, 0, "fill=\"#444444\"", 1,
	    lab);
	draw_legend(c);
	svg_end(out);
	for (k = 0; k < c->nm; k++)
		svg_mesh_free(&c->m[k]);
	svg_env_free(&c->env);
	free(c->epx);
	free(c->epy);
	free(c);
}
