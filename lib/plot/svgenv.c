/* svgenv: a full-load curve as the smooth envelope line of a map. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "err.h"
#include "svgenv.h"

#define PER_INTERVAL	16

static size_t find_ycol(struct csv_reader *r, const char *ycol);
static int cmp_pt(const void *a, const void *b);
static size_t read_points(struct csv_reader *r, const char *xcol,
    const char *ycol, double **pt);
static void slopes(const double *pt, size_t n, double *m);

/* ycol, else its "_max" form, as a full-load file names it. */
static size_t
find_ycol(struct csv_reader *r, const char *ycol)
{
	const char *u = strrchr(ycol, '_');
	char buf[256];

	if (csv_find(r, ycol) >= 0 || u == NULL ||
	    strlen(ycol) + 5 > sizeof buf)
		return csv_col(r, ycol);
	snprintf(buf, sizeof buf, "%.*s_max%s", (int)(u - ycol), ycol, u);
	if (csv_find(r, buf) < 0)
		die_at(csv_name(r), 0, "--envelope: column '%s' or '%s' not "
		    "found in header", ycol, buf);
	return (size_t)csv_find(r, buf);
}

static int
cmp_pt(const void *a, const void *b)
{
	const double *u = a, *v = b;

	return (u[0] > v[0]) - (u[0] < v[0]);
}

/* The (x, y) pairs of r sorted by x, equal x averaged; the count. */
static size_t
read_points(struct csv_reader *r, const char *xcol, const char *ycol,
    double **pt)
{
	size_t xi = csv_col(r, xcol), yi = find_ycol(r, ycol), n = 0, cap = 0;
	size_t i, k, j;
	double *p = NULL, x, y;

	while (csv_read(r)) {
		x = csv_num(r, xi);
		y = csv_num(r, yi);
		if (isnan(x) || isnan(y))
			continue;
		if (n == cap) {
			cap = cap ? 2 * cap : 64;
			p = ereallocarray(p, cap, 2 * sizeof *p);
		}
		p[2 * n] = x;
		p[2 * n++ + 1] = y;
	}
	if (n > 0)
		qsort(p, n, 2 * sizeof *p, cmp_pt);
	for (i = k = 0; i < n; i = j, k++) {
		for (y = 0, j = i; j < n && p[2 * j] == p[2 * i]; j++)
			y += p[2 * j + 1];
		p[2 * k] = p[2 * i];
		p[2 * k + 1] = y / (double)(j - i);
	}
	if (k < 2)
		die("%s: --envelope: a full-load curve needs 2 points or more",
		    csv_name(r));
	*pt = p;
	return k;
}

/*
 * Tangents of a monotone cubic through the n points (Fritsch and
 * Carlson 1980): the mean of the neighbouring secants, zero at a local
 * extremum, scaled down where they would overshoot.
 */
static void
slopes(const double *pt, size_t n, double *m)
{
	double *d = ereallocarray(NULL, n - 1, sizeof *d), a, b, s;
	size_t i;

	for (i = 0; i + 1 < n; i++)
		d[i] = (pt[2 * i + 3] - pt[2 * i + 1]) / (pt[2 * i + 2] -
		    pt[2 * i]);
	m[0] = d[0];
	m[n - 1] = d[n - 2];
	for (i = 1; i + 1 < n; i++)
		m[i] = d[i - 1] * d[i] <= 0 ? 0 : (d[i - 1] + d[i]) / 2;
	for (i = 0; i + 1 < n; i++) {
		if (d[i] == 0) {
			m[i] = m[i + 1] = 0;
			continue;
		}
		a = m[i] / d[i];
		b = m[i + 1] / d[i];
		if (a * a + b * b > 9) {
			s = 3 / sqrt(a * a + b * b);
			m[i] = s * a * d[i];
			m[i + 1] = s * b * d[i];
		}
	}
	free(d);
}

void
svg_env_read(struct csv_reader *r, const char *xcol, const char *ycol,
    struct svg_env *e)
{
	double *pt, *m, h, t, t2, t3;
	size_t n = read_points(r, xcol, ycol, &pt), i, k;

	m = ereallocarray(NULL, n, sizeof *m);
	slopes(pt, n, m);
	e->n = (n - 1) * PER_INTERVAL + 1;
	e->x = ereallocarray(NULL, e->n, sizeof *e->x);
	e->y = ereallocarray(NULL, e->n, sizeof *e->y);
	for (i = 0; i + 1 < n; i++) {
		h = pt[2 * i + 2] - pt[2 * i];
		for (k = 0; k < PER_INTERVAL; k++) {
			t = (double)k / PER_INTERVAL;
			t2 = t * t;
			t3 = t2 * t;
			/* cubic Hermite basis */
			e->x[i * PER_INTERVAL + k] = pt[2 * i] + t * h;
			e->y[i * PER_INTERVAL + k] =
			    (2 * t3 - 3 * t2 + 1) * pt[2 * i + 1] +
			    (t3 - 2 * t2 + t) * h * m[i] +
			    (-2 * t3 + 3 * t2) * pt[2 * i + 3] +
			    (t3 - t2) * h * m[i + 1];
		}
	}
	e->x[e->n - 1] = pt[2 * n - 2];
	e->y[e->n - 1] = pt[2 * n - 1];
	free(m);
	free(pt);
}

void
svg_env_free(struct svg_env *e)
{
	free(e->x);
	free(e->y);
	e->x = e->y = NULL;
	e->n = 0;
}
