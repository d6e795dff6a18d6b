/* svgsurf: 3-D surface charts: a projected, colour-mapped mesh in a box. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "num.h"
#include "svg.h"
#include "svgaxis.h"
#include "svgmesh.h"
#include "svgpage.h"
#include "svgsurf.h"

#define BOX_HEIGHT	0.75	/* z extent of the box against x and y (1) */

/* A cell to paint, with its depth (larger: nearer the viewer). */
struct face {
	double depth;
	size_t cell;
};

struct surf {
	const struct svgp_opts *o;
	struct svg_mesh m;
	struct svg_axis ax, ay, az;
	double ca, sa, ce, se;		/* view angles */
	double scale, cx, cy;		/* page = centre + scale * (u, -v) */
	int bx, by;			/* box x and y of the back walls */
	double box[128][4];		/* x and y tick labels drawn (px) */
	size_t nbox;
	FILE *out;
};

static void project(const struct surf *s, double X, double Y, double Z,
    double *px, double *py, double *depth);
static void data_point(const struct surf *s, size_t v, double *px,
    double *py, double *depth);
static void fit_page(struct surf *s, double x0, double y0, double x1,
    double y1);
static void draw_walls(struct surf *s);
static void wall_grid(struct surf *s, int fixed, double val);
static void draw_faces(struct surf *s);
static int in_range(const struct surf *s, size_t i);
static void z_range(struct surf *s);
static double shade(const struct surf *s, const size_t *c);
static int cmp_face(const void *a, const void *b);
static void draw_axis(struct surf *s, int which);
static void label_box(double x, double y, int anchor, double w,
    double *b);
static void keep_box(struct surf *s, double x, double y, int anchor,
    double w);
static int box_free(const struct surf *s, double x, double y, int anchor,
    double w);
static void colour_bar(struct surf *s, double x, double y0, double y1);
static double norm(const struct svg_axis *a, double v);
static void seg3(const struct surf *s, const double *a, const double *b,
    const char *attrs);
static void axis_ticks(struct surf *s, int which, const double *e0,
    const double *out, const char *title);

static double
norm(const struct svg_axis *a, double v)
{
	return (v - a->lo) / (a->hi - a->lo);
}

/* Box coordinates (0..1 each) to the page; depth grows towards us. */
static void
project(const struct surf *s, double X, double Y, double Z, double *px,
    double *py, double *depth)
{
	double xc = X - 0.5, yc = Y - 0.5, zc = (Z - 0.5) * BOX_HEIGHT;
	double x1 = xc * s->ca - yc * s->sa, y1 = xc * s->sa + yc * s->ca;
	double u = x1, v = zc * s->ce + y1 * s->se;

	*px = s->cx + s->scale * u;
	*py = s->cy - s->scale * v;
	if (depth != NULL)
		*depth = -y1 * s->ce + zc * s->se;
}

static void
data_point(const struct surf *s, size_t v, double *px, double *py,
    double *depth)
{
	double z = norm(&s->az, s->m.z[v]);

	project(s, norm(&s->ax, s->m.x[v]), norm(&s->ay, s->m.y[v]),
	    z < 0 ? 0 : z > 1 ? 1 : z, px, py, depth);
}

/* Scale and centre the box's projection into [x0, x1] x [y0, y1]. */
static void
fit_page(struct surf *s, double x0, double y0, double x1, double y1)
{
	double u0 = HUGE_VAL, u1 = -HUGE_VAL, v0 = HUGE_VAL, v1 = -HUGE_VAL;
	double px, py;
	int k;

	s->scale = 1;
	s->cx = s->cy = 0;
	for (k = 0; k < 8; k++) {
		project(s, k & 1, (k >> 1) & 1, (k >> 2) & 1, &px, &py, NULL);
		u0 = fmin(u0, px);
		u1 = fmax(u1, px);
		v0 = fmin(v0, py);
		v1 = fmax(v1, py);
	}
	s->scale = fmin((x1 - x0) / (u1 - u0), (y1 - y0) / (v1 - v0));
	s->cx = (x0 + x1) / 2 - s->scale * (u0 + u1) / 2;
	s->cy = (y0 + y1) / 2 - s->scale * (v0 + v1) / 2;
}

/* A line between two box points. */
static void
seg3(const struct surf *s, const double *a, const double *b,
    const char *attrs)
{
	double x0, y0, x1, y1;

	project(s, a[0], a[1], a[2], &x0, &y0, NULL);
	project(s, b[0], b[1], b[2], &x1, &y1, NULL);
	svg_line(s->out, x0, y0, x1, y1, attrs);
}

/* The wall where box coordinate `fixed` (0 x, 1 y, 2 z) is val: a pane
 * and grid lines at the ticks of the two other axes. */
static void
wall_grid(struct surf *s, int fixed, double val)
{
	const struct svg_axis *axes[3] = { &s->ax, &s->ay, &s->az };
	double px[4], py[4], a[3], b[3], t[64];
	int k, other, o2;
	size_t i, n;

	for (k = 0; k < 4; k++) {
		a[fixed] = val;
		a[(fixed + 1) % 3] = (k == 1 || k == 2);
		a[(fixed + 2) % 3] = (k >= 2);
		project(s, a[0], a[1], a[2], &px[k], &py[k], NULL);
	}
	svg_poly(s->out, px, py, 4, 1, "fill=\"#f2f2f2\" stroke=\"#aaaaaa\" "
	    "stroke-width=\"0.8\"");
	for (k = 1; k <= 2; k++) {
		other = (fixed + k) % 3;
		o2 = (fixed + 3 - k) % 3;
		n = svg_axis_ticks(axes[other], t, 64);
		for (i = 0; i < n; i++) {
			a[fixed] = b[fixed] = val;
			a[other] = b[other] = norm(axes[other], t[i]);
			a[o2] = 0;
			b[o2] = 1;
			seg3(s, a, b, "stroke=\"#dddddd\" stroke-width=\"0.8\"");
		}
	}
}

/* The floor and the two walls away from the viewer. */
static void
draw_walls(struct surf *s)
{
	double d0, d1, px, py;

	project(s, 0, 0.5, 0.5, &px, &py, &d0);
	project(s, 1, 0.5, 0.5, &px, &py, &d1);
	s->bx = d0 < d1 ? 0 : 1;
	wall_grid(s, 0, s->bx);
	project(s, 0.5, 0, 0.5, &px, &py, &d0);
	project(s, 0.5, 1, 0.5, &px, &py, &d1);
	s->by = d0 < d1 ? 0 : 1;
	wall_grid(s, 1, s->by);
	wall_grid(s, 2, 0);
}

static int
cmp_face(const void *a, const void *b)
{
	const struct face *p = a, *q = b;

	if (p->depth != q->depth)
		return (p->depth > q->depth) - (p->depth < q->depth);
	return (p->cell > q->cell) - (p->cell < q->cell);
}

/* A nice z axis over the points inside the x and y ranges. */
static void
z_range(struct surf *s)
{
	double lo = HUGE_VAL, hi = -HUGE_VAL, x, y;
	size_t i;

	for (i = 0; i < s->m.nv; i++) {
		x = norm(&s->ax, s->m.x[i]);
		y = norm(&s->ay, s->m.y[i]);
		if (isnan(s->m.z[i]) || x < -1e-9 || x > 1 + 1e-9 ||
		    y < -1e-9 || y > 1 + 1e-9)
			continue;
		lo = fmin(lo, s->m.z[i]);
		hi = fmax(hi, s->m.z[i]);
	}
	if (lo > hi)
		die("no data inside the --xrange and --yrange");
	svg_axis_auto(&s->az, lo, hi, 6);
}

/* Whether every corner of cell i lies inside the x and y ranges. */
static int
in_range(const struct surf *s, size_t i)
{
	size_t k, v;
	double x, y;

	for (k = 0; k < 4 && (v = s->m.cell[i][k]) != SVGM_NOVERT; k++) {
		x = norm(&s->ax, s->m.x[v]);
		y = norm(&s->ay, s->m.y[v]);
		if (x < -1e-9 || x > 1 + 1e-9 || y < -1e-9 || y > 1 + 1e-9)
			return 0;
	}
	return 1;
}

/*
 * Light on a cell (0.7 .. 1) from its normal in box coordinates, lit
 * from above and the side: shading shows the shape where the colour
 * changes slowly.
 */
static double
shade(const struct surf *s, const size_t *c)
{
	static const double l[3] = { 0.36, -0.48, 0.8 };
	double p[3][3], a[3], b[3], n[3], len;
	size_t k;

	for (k = 0; k < 3; k++) {
		p[k][0] = norm(&s->ax, s->m.x[c[k]]);
		p[k][1] = norm(&s->ay, s->m.y[c[k]]);
		p[k][2] = norm(&s->az, s->m.z[c[k]]) * BOX_HEIGHT;
	}
	for (k = 0; k < 3; k++) {
		a[k] = p[1][k] - p[0][k];
		b[k] = p[2][k] - p[0][k];
	}
	n[0] = a[1] * b[2] - a[2] * b[1];
	n[1] = a[2] * b[0] - a[0] * b[2];
	n[2] = a[0] * b[1] - a[1] * b[0];
	len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
	if (!(len > 0))
		return 1;
	return 0.7 + 0.3 * fabs(n[0] * l[0] + n[1] * l[1] + n[2] * l[2]) / len;
}

/* Every cell, far ones first (painter's algorithm), by mean height. */
static void
draw_faces(struct surf *s)
{
	struct face *f = ereallocarray(NULL, s->m.ncell + 1, sizeof *f);
	double px[4], py[4], d, zsum, area = 0, a;
	char col[8], attrs[160];
	size_t i, k, nc, v;
	int fine;

	for (i = 0; i < s->m.ncell; i++) {
		nc = s->m.cell[i][3] == SVGM_NOVERT ? 3 : 4;
		f[i].depth = 0;
		f[i].cell = in_range(s, i) ? i : SVGM_NOVERT;
		for (k = 0; k < nc; k++) {
			data_point(s, s->m.cell[i][k], &px[k], &py[k], &d);
			f[i].depth += d / (double)nc;
		}
		for (a = 0, k = 0; k < nc; k++)
			a += px[k] * py[(k + 1) % nc] - px[(k + 1) % nc] * py[k];
		area += fabs(a) / 2;
	}
	/* cells under ~6 px get no mesh lines, which would hide the colour */
	fine = area / (double)(s->m.ncell ? s->m.ncell : 1) < 36;
	qsort(f, s->m.ncell, sizeof *f, cmp_face);
	for (i = 0; i < s->m.ncell; i++) {
		if (f[i].cell == SVGM_NOVERT)
			continue;
		nc = s->m.cell[f[i].cell][3] == SVGM_NOVERT ? 3 : 4;
		zsum = 0;
		for (k = 0; k < nc; k++) {
			v = s->m.cell[f[i].cell][k];
			data_point(s, v, &px[k], &py[k], NULL);
			zsum += s->m.z[v];
		}
		svg_cmap_shade(col, norm(&s->az, zsum / (double)nc),
		    shade(s, s->m.cell[f[i].cell]));
		if (fine)
			snprintf(attrs, sizeof attrs, "fill=\"%s\" stroke=\"%s\" "
			    "stroke-width=\"0.5\" stroke-linejoin=\"round\"",
			    col, col);
		else
			snprintf(attrs, sizeof attrs, "fill=\"%s\" stroke=\"#1a1a1a\""
			    " stroke-opacity=\"0.45\" stroke-width=\"0.5\" "
			    "stroke-linejoin=\"round\"", col);
		svg_poly(s->out, px, py, nc, 1, attrs);
	}
	free(f);
}

/*
 * Ticks, labels and title of box axis `which` (0 x, 1 y) along the floor
 * edge through e0 parallel to the axis; labels go the way of the box
 * direction out (page direction of a small step there).
 */
static void
axis_ticks(struct surf *s, int which, const double *e0, const double *out,
    const char *title)
{
	const struct svg_axis *a = which == 0 ? &s->ax : &s->ay;
	double t[64], p[3], q[3], px, py, qx, qy, dx, dy, l, ang, x1, y1;
	char buf[NUM_BUFSZ];
	size_t i, n = svg_axis_ticks(a, t, 64);
	int anchor;

	for (i = 0; i < n; i++) {
		memcpy(p, e0, sizeof p);
		p[which] = norm(a, t[i]);
		q[0] = p[0] + out[0];
		q[1] = p[1] + out[1];
		q[2] = p[2];
		project(s, p[0], p[1], p[2], &px, &py, NULL);
		project(s, q[0], q[1], q[2], &qx, &qy, NULL);
		l = hypot(qx - px, qy - py);
		dx = l > 0 ? (qx - px) / l : 0;
		dy = l > 0 ? (qy - py) / l : 1;
		svg_line(s->out, px, py, px + 5 * dx, py + 5 * dy,
		    "stroke=\"#222222\" stroke-width=\"1\"");
		anchor = dx > 0.35 ? 's' : dx < -0.35 ? 'e' : 'm';
		svg_tick_label(buf, a, t[i]);
		svg_text(s->out, px + 12 * dx, py + 12 * dy + 4, anchor, 12, 0,
		    "fill=\"#222222\"", 0, buf);
		keep_box(s, px + 12 * dx, py + 12 * dy + 4, anchor,
		    svg_text_width(buf, 12, 0));
	}
	memcpy(p, e0, sizeof p);
	p[which] = 0;
	project(s, p[0], p[1], p[2], &px, &py, NULL);
	p[which] = 1;
	project(s, p[0], p[1], p[2], &x1, &y1, NULL);
	ang = atan2(y1 - py, x1 - px) * 180 / NUM_PI;
	if (ang > 90)
		ang -= 180;
	else if (ang < -90)
		ang += 180;
	p[which] = 0.5;
	project(s, p[0], p[1], p[2], &px, &py, NULL);
	project(s, p[0] + out[0], p[1] + out[1], p[2], &qx, &qy, NULL);
	l = hypot(qx - px, qy - py);
	dx = l > 0 ? (qx - px) / l : 0;
	dy = l > 0 ? (qy - py) / l : 1;
	svg_text(s->out, px + 44 * dx, py + 44 * dy + 5, 'm', 14, ang,
	    "fill=\"#222222\"", 1, title);
}

/* The page box of a 12 px label with baseline (x, y), anchor, width. */
static void
label_box(double x, double y, int anchor, double w, double *b)
{
	b[0] = anchor == 's' ? x : anchor == 'e' ? x - w : x - w / 2;
	b[1] = y - 11;
	b[2] = b[0] + w;
	b[3] = y + 2;
}

static void
keep_box(struct surf *s, double x, double y, int anchor, double w)
{
	if (s->nbox < sizeof s->box / sizeof s->box[0])
		label_box(x, y, anchor, w, s->box[s->nbox++]);
}

/* Whether a label there would miss every kept one. */
static int
box_free(const struct surf *s, double x, double y, int anchor, double w)
{
	double b[4];
	size_t i;

	label_box(x, y, anchor, w, b);
	for (i = 0; i < s->nbox; i++)
		if (b[0] < s->box[i][2] + 3 && s->box[i][0] < b[2] + 3 &&
		    b[1] < s->box[i][3] && s->box[i][1] < b[3])
			return 0;
	return 1;
}

/* The x and y axes on the front floor edges, z on the leftmost edge. */
static void
draw_axis(struct surf *s, int which)
{
	const struct svgp_opts *o = s->o;
	double e0[3] = { 0, 0, 0 }, out[3] = { 0, 0, 0 }, t[64];
	double px, py, best = HUGE_VAL, ex = 0, ey = 0, w = 0;
	char buf[300], lab[NUM_BUFSZ];
	size_t i, n;
	int k;

	if (which == 0) {
		e0[1] = 1 - s->by;
		out[1] = s->by ? -0.08 : 0.08;
		axis_ticks(s, 0, e0, out, svgp_axis_title(buf, sizeof buf,
		    o->xlabel, o->xcol ? o->xcol : "n_rpm"));
		return;
	}
	if (which == 1) {
		e0[0] = 1 - s->bx;
		out[0] = s->bx ? -0.08 : 0.08;
		axis_ticks(s, 1, e0, out, svgp_axis_title(buf, sizeof buf,
		    o->ylabel, o->ycols ? o->ycols : "pe_kw"));
		return;
	}
	for (k = 0; k < 4; k++) {
		project(s, k & 1, k >> 1, 0, &px, &py, NULL);
		if (px < best) {
			best = px;
			ex = k & 1;
			ey = k >> 1;
		}
	}
	n = svg_axis_ticks(&s->az, t, 64);
	for (i = 0; i < n; i++) {
		project(s, ex, ey, norm(&s->az, t[i]), &px, &py, NULL);
		svg_line(s->out, px - 5, py, px, py,
		    "stroke=\"#222222\" stroke-width=\"1\"");
		svg_tick_label(lab, &s->az, t[i]);
		w = fmax(w, svg_text_width(lab, 12, 0));
		if (!box_free(s, px - 8, py + 4, 'e', svg_text_width(lab, 12, 0)))
			continue;	/* a floor label is there already */
		svg_text(s->out, px - 8, py + 4, 'e', 12, 0,
		    "fill=\"#222222\"", 0, lab);
	}
	project(s, ex, ey, 0.5, &px, &py, NULL);
	svg_text(s->out, px - 8 - w - 12, py, 'm', 14, -90,
	    "fill=\"#222222\"", 1, svgp_axis_title(buf, sizeof buf,
	    o->zlabel, o->zcol ? o->zcol : "bsfc_g_kwh"));
}

/* A vertical colour bar at x from y1 (low) to y0 (high), with ticks. */
static void
colour_bar(struct surf *s, double x, double y0, double y1)
{
	double t[64], py;
	char col[8], lab[NUM_BUFSZ];
	size_t i, n;

	fputs("<defs><linearGradient id=\"cbar\" x1=\"0\" y1=\"1\" "
	    "x2=\"0\" y2=\"0\">\n", s->out);
	for (i = 0; i <= 8; i++)
		fprintf(s->out, "<stop offset=\"%zu%%\" stop-color=\"%s\"/>\n",
		    i * 100 / 8, svg_cmap(col, (double)i / 8));
	fputs("</linearGradient></defs>\n", s->out);
	svg_rect(s->out, x, y0, 14, y1 - y0,
	    "fill=\"url(#cbar)\" stroke=\"#444444\" stroke-width=\"0.8\"");
	n = svg_axis_ticks(&s->az, t, 64);
	for (i = 0; i < n; i++) {
		py = y1 - norm(&s->az, t[i]) * (y1 - y0);
		svg_line(s->out, x + 14, py, x + 18, py,
		    "stroke=\"#222222\" stroke-width=\"1\"");
		svg_text(s->out, x + 21, py + 4, 's', 12, 0, "fill=\"#222222\"",
		    0, svg_tick_label(lab, &s->az, t[i]));
	}
}

void
svgp_surface(const struct svgp_opts *o, struct csv_reader *r, FILE *out)
{
	struct surf *s = ecalloc(1, sizeof *s);
	double w = o->width_px > 0 ? o->width_px : 760, top, bottom;
	double h = o->height_px > 0 ? o->height_px : 600;
	double a = o->azimuth_deg * NUM_PI / 180;
	double e = o->elevation_deg * NUM_PI / 180;

	s->o = o;
	s->out = out;
	svg_mesh_read(r, o->xcol ? o->xcol : "n_rpm",
	    o->ycols ? o->ycols : "pe_kw", o->zcol ? o->zcol : "bsfc_g_kwh",
	    o->inside, &s->m);
	svg_axis_fixed(&s->ax, isnan(o->xlo) ? s->m.xmin : o->xlo,
	    isnan(o->xlo) ? s->m.xmax : o->xhi, 6);
	svg_axis_fixed(&s->ay, isnan(o->ylo) ? s->m.ymin : o->ylo,
	    isnan(o->ylo) ? s->m.ymax : o->yhi, 6);
	if (!isnan(o->zlo))
		svg_axis_fixed(&s->az, o->zlo, o->zhi, 6);
	else
		z_range(s);
	s->ca = cos(a);
	s->sa = sin(a);
	s->ce = cos(e);
	s->se = sin(e);
	svgp_page(o, w, h, out, &top, &bottom);
	fit_page(s, 110, top + 20, w - 130, bottom - 70);
	draw_walls(s);
	draw_faces(s);
	draw_axis(s, 0);
	draw_axis(s, 1);
	draw_axis(s, 2);
	colour_bar(s, w - 80, top + 40, bottom - 80);
	svg_end(out);
	svg_mesh_free(&s->m);
	free(s);
}
