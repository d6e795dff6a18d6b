/* test-svgmesh: unit tests of gridding, triangulation and contouring. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "svgmesh.h"
#include "unit.h"

/* What the contour callbacks saw. */
struct seen {
	size_t lines, closed, points;
	double maxerr;		/* of the invariant checked */
	double (*f)(double, double);
	double level;
};

static double plane(double x, double y) { return x + y; }

static void
collect(const double *x, const double *y, size_t n, int closed, void *arg)
{
	struct seen *s = arg;
	size_t i;

	s->lines++;
	s->closed += closed != 0;
	s->points += n;
	for (i = 0; s->f != NULL && i < n; i++)
		s->maxerr = fmax(s->maxerr, fabs(s->f(x[i], y[i]) - s->level));
}

/* A mesh from CSV text. */
static void
mesh_of(const char *text, struct svg_mesh *m)
{
	FILE *fp = tmpfile();
	struct csv_reader *r;

	fputs(text, fp);
	rewind(fp);
	r = csv_open_stream(fp, "test", ',', 1);
	svg_mesh_read(r, "x", "y", "z", "inside", m);
	csv_close(r);	/* closes fp too */
}

/* An n x n grid of f(x, y) as long-format CSV. */
static char *
grid_text(size_t n, double (*f)(double, double))
{
	char *buf = malloc(64 * n * n + 16), *p = buf;
	size_t i, j;

	p += sprintf(p, "x,y,z\n");
	for (j = 0; j < n; j++)
		for (i = 0; i < n; i++)
			p += sprintf(p, "%zu,%zu,%.17g\n", i, j,
			    f((double)i, (double)j));
	return buf;
}

static double bowl(double x, double y) { return (x - 2) * (x - 2) +
    (y - 2) * (y - 2); }

static void
test_grid(void)
{
	struct svg_mesh m;
	struct seen s;
	char *t = grid_text(5, plane);

	mesh_of(t, &m);
	free(t);
	CHECK(m.nx == 5 && m.ny == 5 && m.ncell == 16, "5x5 grid, 16 quads");
	memset(&s, 0, sizeof s);
	s.f = plane;
	s.level = 3.5;
	svg_mesh_contour(&m, 3.5, collect, &s);
	CHECK(s.lines == 1 && s.closed == 0, "x + y = 3.5: one open line");
	CHECK(s.points == 8, "crossing 8 grid edges, joined into one line");
	CHECK(s.maxerr < 1e-12, "every point is on x + y = 3.5");
	memset(&s, 0, sizeof s);
	svg_mesh_outline(&m, collect, &s);
	CHECK(s.lines == 16, "outline of a 5x5 grid has 16 edges");
	svg_mesh_free(&m);
	t = grid_text(5, bowl);
	mesh_of(t, &m);
	free(t);
	memset(&s, 0, sizeof s);
	svg_mesh_contour(&m, 1.5, collect, &s);
	CHECK(s.lines == 1 && s.closed == 1, "a bowl gives one closed loop");
	svg_mesh_free(&m);
}

static void
test_envelope(void)
{
	struct svg_mesh m;
	struct seen s;

	/* 3x3 grid; the corner (2,2) is outside, (2,1) is absent */
	mesh_of("x,y,z,inside\n0,0,0,1\n1,0,1,1\n2,0,2,1\n0,1,1,1\n"
	    "1,1,2,1\n0,2,2,1\n1,2,3,1\n2,2,4,0\n", &m);
	CHECK(m.ncell == 3, "two quads and one triangle");
	CHECK(m.cell[1][3] == SVGM_NOVERT, "the cell with one corner out "
	    "is a triangle");
	CHECK(isnan(m.z[8]) && isnan(m.z[5]), "outside and absent are NaN");
	memset(&s, 0, sizeof s);
	svg_mesh_outline(&m, collect, &s);
	CHECK(s.lines == 7, "outline: 5 quad edges and 2 triangle edges");
	svg_mesh_free(&m);
}

static void
test_saddle(void)
{
	struct svg_mesh m;
	struct seen s;

	mesh_of("x,y,z\n0,0,1\n1,0,0\n0,1,0\n1,1,1\n", &m);
	memset(&s, 0, sizeof s);
	svg_mesh_contour(&m, 0.4, collect, &s);
	CHECK(s.lines == 2 && s.points == 4, "saddle: two separate lines");
	memset(&s, 0, sizeof s);
	svg_mesh_contour(&m, 2, collect, &s);
	CHECK(s.lines == 0, "a level above every value gives nothing");
	svg_mesh_free(&m);
}

/* Area of the triangles. */
static double
tri_area(const double *u, const double *v, size_t (*t)[3], size_t n)
{
	double a = 0;
	size_t i;

	for (i = 0; i < n; i++)
		a += fabs((u[t[i][1]] - u[t[i][0]]) * (v[t[i][2]] - v[t[i][0]]) -
		    (u[t[i][2]] - u[t[i][0]]) * (v[t[i][1]] - v[t[i][0]])) / 2;
	return a;
}

static void
test_delaunay(void)
{
	double u[60], v[60], cx, cy, r2, d, bad = 0;
	size_t (*t)[3], n, i, k, j;
	unsigned long seed = 12345;

	u[0] = 0, v[0] = 0, u[1] = 1, v[1] = 0, u[2] = 1, v[2] = 1;
	u[3] = 0, v[3] = 1;
	for (i = 4; i < 60; i++) {	/* a small LCG: fixed points */
		seed = seed * 1103515245 + 12345;
		u[i] = (double)(seed >> 8 & 0xffff) / 65536;
		seed = seed * 1103515245 + 12345;
		v[i] = (double)(seed >> 8 & 0xffff) / 65536;
	}
	n = svg_delaunay(u, v, 60, &t);
	CHECK(n == 2 * 60 - 2 - 4, "Euler: 2n - 2 - hull triangles");
	CHECK_NEAR(tri_area(u, v, t, n), 1, 1e-12, "they tile the square");
	for (i = 0; i < n; i++) {
		double ax = u[t[i][0]], ay = v[t[i][0]];
		double bx = u[t[i][1]] - ax, by = v[t[i][1]] - ay;
		double qx = u[t[i][2]] - ax, qy = v[t[i][2]] - ay;
		double den = 2 * (bx * qy - by * qx);

		cx = (qy * (bx * bx + by * by) - by * (qx * qx + qy * qy)) / den;
		cy = (bx * (qx * qx + qy * qy) - qx * (bx * bx + by * by)) / den;
		r2 = cx * cx + cy * cy;
		for (k = 0; k < 60; k++) {
			for (j = 0; j < 3 && t[i][j] != k; j++)
				;
			d = (u[k] - ax - cx) * (u[k] - ax - cx) +
			    (v[k] - ay - cy) * (v[k] - ay - cy);
			if (j == 3 && d < r2 * (1 - 1e-9))
				bad++;
		}
	}
	CHECK(bad == 0, "no point inside any circumcircle");
	free(t);
	u[4] = 0.5, v[4] = 0.5, u[5] = 0.5, v[5] = 0.5;
	n = svg_delaunay(u, v, 6, &t);
	CHECK(n == 4, "square and centre (given twice): 4 triangles");
	free(t);
}

static void
test_scattered(void)
{
	struct svg_mesh m;
	struct seen s;

	/* points of x + y, off any grid, plus one far outlier */
	mesh_of("x,y,z\n0,0,0\n1.1,0.1,1.2\n2.05,0,2.05\n0.1,1,1.1\n"
	    "1,1.2,2.2\n2,0.9,2.9\n0,2.1,2.1\n0.9,2,2.9\n2.1,2.05,4.15\n"
	    "9,1,10\n", &m);
	CHECK(m.nx == 0 && m.ncell >= 8, "scattered points are triangulated");
	memset(&s, 0, sizeof s);
	s.f = plane;
	s.level = 2.5;
	svg_mesh_contour(&m, 2.5, collect, &s);
	CHECK(s.lines >= 1 && s.maxerr < 1e-9,
	    "linear data: contour points are exact");
	CHECK(m.xmax == 9, "extent counts every point");
	svg_mesh_free(&m);
}

int
main(void)
{
	test_grid();
	test_envelope();
	test_saddle();
	test_delaunay();
	test_scattered();
	return unit_done();
}
