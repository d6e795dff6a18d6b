/* svgmesh: a z(x, y) table as a mesh of cells: a grid or a triangulation. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "err.h"
#include "num.h"
#include "svgmesh.h"
#include "svgtri.h"

/* Points read from the table. */
struct pts {
	double *x, *y, *z;
	size_t n, cap;
};

static void read_points(struct csv_reader *r, const char *xcol,
    const char *ycol, const char *zcol, const char *inside,
    struct pts *p);
static size_t distinct(const double *v, size_t n, double **out);
static int cmp_double(const void *a, const void *b);
static size_t find_value(const double *v, size_t n, double x, double tol);
static void build_grid(const struct pts *p, const double *xs, size_t nx,
    const double *ys, size_t ny, struct svg_mesh *m);
static void grid_cells(struct svg_mesh *m);
static void build_scattered(const struct pts *p, struct svg_mesh *m);
static void set_range(struct svg_mesh *m);

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

static void
read_points(struct csv_reader *r, const char *xcol, const char *ycol,
    const char *zcol, const char *inside, struct pts *p)
{
	size_t xi = csv_col(r, xcol), yi = csv_col(r, ycol);
	size_t zi = csv_col(r, zcol);
	long ii = inside != NULL ? csv_find(r, inside) : -1;
	double x, y, z;

	memset(p, 0, sizeof *p);
	while (csv_read(r)) {
		x = csv_num(r, xi);
		y = csv_num(r, yi);
		z = csv_num(r, zi);
		if (isnan(x) || isnan(y))
			continue;
		if (ii >= 0 && csv_num(r, (size_t)ii) == 0)
			z = num_missing();
		if (p->n == p->cap) {
			p->cap = p->cap ? 2 * p->cap : 256;
			p->x = ereallocarray(p->x, p->cap, sizeof *p->x);
			p->y = ereallocarray(p->y, p->cap, sizeof *p->y);
			p->z = ereallocarray(p->z, p->cap, sizeof *p->z);
		}
		p->x[p->n] = x;
		p->y[p->n] = y;
		p->z[p->n++] = z;
	}
}

/* Sorted distinct values of v (equal within 1e-9 of the range). */
static size_t
distinct(const double *v, size_t n, double **out)
{
	double *s = ereallocarray(NULL, n, sizeof *s), tol;
	size_t i, k = 0;

	memcpy(s, v, n * sizeof *s);
	qsort(s, n, sizeof *s, cmp_double);
	tol = (s[n - 1] - s[0]) * 1e-9;
	for (i = 0; i < n; i++)
		if (k == 0 || s[i] - s[k - 1] > tol)
			s[k++] = s[i];
	*out = s;
	return k;
}

/* Index of x in the sorted distinct values v (binary search). */
static size_t
find_value(const double *v, size_t n, double x, double tol)
{
	size_t lo = 0, hi = n - 1, mid;

	while (lo < hi) {
		mid = (lo + hi) / 2;
		if (v[mid] < x - tol)
			lo = mid + 1;
		else
			hi = mid;
	}
	return lo;
}

static void
build_grid(const struct pts *p, const double *xs, size_t nx,
    const double *ys, size_t ny, struct svg_mesh *m)
{
	double tx = (xs[nx - 1] - xs[0]) * 1e-9, ty = (ys[ny - 1] - ys[0]) * 1e-9;
	size_t i, j, k;

	m->nx = nx;
	m->ny = ny;
	m->nv = nx * ny;
	m->x = ereallocarray(NULL, m->nv, sizeof *m->x);
	m->y = ereallocarray(NULL, m->nv, sizeof *m->y);
	m->z = ereallocarray(NULL, m->nv, sizeof *m->z);
	for (j = 0; j < ny; j++)
		for (i = 0; i < nx; i++) {
			m->x[i + j * nx] = xs[i];
			m->y[i + j * nx] = ys[j];
			m->z[i + j * nx] = num_missing();
		}
	for (k = 0; k < p->n; k++) {
		i = find_value(xs, nx, p->x[k], tx);
		j = find_value(ys, ny, p->y[k], ty);
		m->z[i + j * nx] = p->z[k];
	}
	grid_cells(m);
}

/* Quads where four corners have values, triangles where three have. */
static void
grid_cells(struct svg_mesh *m)
{
	size_t i, j, k, c[4], q[4], n;

	m->cell = ereallocarray(NULL, (m->nx - 1) * (m->ny - 1) + 1,
	    sizeof *m->cell);
	m->ncell = 0;
	for (j = 0; j + 1 < m->ny; j++)
		for (i = 0; i + 1 < m->nx; i++) {
			c[0] = i + j * m->nx;
			c[1] = c[0] + 1;
			c[2] = c[1] + m->nx;
			c[3] = c[0] + m->nx;
			for (k = n = 0; k < 4; k++)
				if (!isnan(m->z[c[k]]))
					q[n++] = c[k];
			if (n < 3)
				continue;
			if (n == 3)
				q[3] = SVGM_NOVERT;
			memcpy(m->cell[m->ncell++], q, sizeof q);
		}
}


static void
build_scattered(const struct pts *p, struct svg_mesh *m)
{
	double *u, *v, xr, yr;
	size_t (*tri)[3], nt, i, k = 0;

	m->x = ereallocarray(NULL, p->n, sizeof *m->x);
	m->y = ereallocarray(NULL, p->n, sizeof *m->y);
	m->z = ereallocarray(NULL, p->n, sizeof *m->z);
	for (i = 0; i < p->n; i++)
		if (!isnan(p->z[i])) {
			m->x[k] = p->x[i];
			m->y[k] = p->y[i];
			m->z[k++] = p->z[i];
		}
	m->nv = k;
	set_range(m);
	xr = m->xmax > m->xmin ? m->xmax - m->xmin : 1;
	yr = m->ymax > m->ymin ? m->ymax - m->ymin : 1;
	u = ereallocarray(NULL, k + 1, sizeof *u);
	v = ereallocarray(NULL, k + 1, sizeof *v);
	for (i = 0; i < k; i++) {
		u[i] = (m->x[i] - m->xmin) / xr;
		v[i] = (m->y[i] - m->ymin) / yr;
	}
	nt = svg_delaunay(u, v, k, &tri);
	nt = svg_tri_trim(u, v, tri, nt);
	m->cell = ereallocarray(NULL, nt + 1, sizeof *m->cell);
	for (i = 0; i < nt; i++) {
		memcpy(m->cell[i], tri[i], sizeof tri[0]);
		m->cell[i][3] = SVGM_NOVERT;
	}
	m->ncell = nt;
	free(tri);
	free(u);
	free(v);
}

/* Extent of the vertices that have a value. */
static void
set_range(struct svg_mesh *m)
{
	size_t i;

	m->xmin = m->ymin = m->zmin = HUGE_VAL;
	m->xmax = m->ymax = m->zmax = -HUGE_VAL;
	for (i = 0; i < m->nv; i++) {
		if (isnan(m->z[i]))
			continue;
		m->xmin = fmin(m->xmin, m->x[i]);
		m->xmax = fmax(m->xmax, m->x[i]);
		m->ymin = fmin(m->ymin, m->y[i]);
		m->ymax = fmax(m->ymax, m->y[i]);
		m->zmin = fmin(m->zmin, m->z[i]);
		m->zmax = fmax(m->zmax, m->z[i]);
	}
}

void
svg_mesh_read(struct csv_reader *r, const char *xcol, const char *ycol,
    const char *zcol, const char *inside, struct svg_mesh *m)
{
	struct pts p;
	double *xs = NULL, *ys = NULL;
	size_t nx = 0, ny = 0, i, nz = 0;

	memset(m, 0, sizeof *m);
	read_points(r, xcol, ycol, zcol, inside, &p);
	for (i = 0; i < p.n; i++)
		nz += !isnan(p.z[i]);
	if (nz < 3)
		die("%s: fewer than 3 points with x, y and z values",
		    csv_name(r));
	nx = distinct(p.x, p.n, &xs);
	ny = distinct(p.y, p.n, &ys);
	if (nx >= 2 && ny >= 2 && (double)nx * (double)ny <= 4.0 * (double)p.n)
		build_grid(&p, xs, nx, ys, ny, m);
	else
		build_scattered(&p, m);
	set_range(m);
	if (m->ncell == 0)
		die("%s: the points span no area", csv_name(r));
	free(xs);
	free(ys);
	free(p.x);
	free(p.y);
	free(p.z);
}

void
svg_mesh_free(struct svg_mesh *m)
{
	free(m->x);
	free(m->y);
	free(m->z);
	free(m->cell);
	memset(m, 0, sizeof *m);
}

/* Contour pieces of one level, before they are joined. */
struct segs;
static void add_end(struct segs *s, size_t a, size_t b, size_t k);
static void add_seg(struct segs *s, const size_t *c, size_t nc, size_t i,
    size_t j);
static void cell_segs(struct segs *s, const size_t *c);
static void join_segs(struct segs *s, void (*fn)(const double *,
    const double *, size_t, int, void *), void *arg);


struct segs {
	const struct svg_mesh *m;
	double level;
	struct svg_edge *e;		/* 2 per segment */
	double *x, *y;		/* the point of each end */
	size_t n, cap;		/* segments */
};

/* The level's crossing on edge (a, b), interpolated from the lower index
 * so both cells that share the edge get the same point. */
static void
add_end(struct segs *s, size_t a, size_t b, size_t k)
{
	const struct svg_mesh *m = s->m;
	size_t lo = a < b ? a : b, hi = a < b ? b : a;
	double t = (s->level - m->z[lo]) / (m->z[hi] - m->z[lo]);

	s->e[k].a = lo;
	s->e[k].b = hi;
	s->e[k].seg = k / 2;
	s->e[k].end = (int)(k % 2);
	s->x[k] = m->x[lo] + t * (m->x[hi] - m->x[lo]);
	s->y[k] = m->y[lo] + t * (m->y[hi] - m->y[lo]);
}

/* A segment between the crossings on edges (c[i], c[i+1]) and
 * (c[j], c[j+1]) of a cell of nc corners. */
static void
add_seg(struct segs *s, const size_t *c, size_t nc, size_t i, size_t j)
{
	if (s->n == s->cap) {
		s->cap = s->cap ? 2 * s->cap : 256;
		s->e = ereallocarray(s->e, 2 * s->cap, sizeof *s->e);
		s->x = ereallocarray(s->x, 2 * s->cap, sizeof *s->x);
		s->y = ereallocarray(s->y, 2 * s->cap, sizeof *s->y);
	}
	add_end(s, c[i], c[(i + 1) % nc], 2 * s->n);
	add_end(s, c[j], c[(j + 1) % nc], 2 * s->n + 1);
	s->n++;
}

/* Marching squares on a quad, or the linear case of a triangle. */
static void
cell_segs(struct segs *s, const size_t *c)
{
	const double *z = s->m->z;
	size_t nc = c[3] == SVGM_NOVERT ? 3 : 4, k, n = 0, ce[4];
	int st[4], cs;

	for (k = 0; k < nc; k++)
		st[k] = z[c[k]] >= s->level;
	for (k = 0; k < nc; k++)
		if (st[k] != st[(k + 1) % nc])
			ce[n++] = k;
	if (n == 2) {
		add_seg(s, c, nc, ce[0], ce[1]);
		return;
	}
	if (n != 4)
		return;
	/* a saddle: the mean of the corners decides which pair joins */
	cs = (z[c[0]] + z[c[1]] + z[c[2]] + z[c[3]]) / 4 >= s->level;
	for (k = 0; k < 4; k++)
		if (st[k] != cs)
			add_seg(s, c, 4, (k + 3) % 4, k);
}

/* Join the segments end to end and hand each polyline to fn. */
static void
join_segs(struct segs *s, void (*fn)(const double *, const double *,
    size_t, int, void *), void *arg)
{
	struct svg_edge *e = ereallocarray(NULL, 2 * s->n + 1, sizeof *e);
	size_t *partner = ereallocarray(NULL, 2 * s->n + 1, sizeof *partner);
	double *px = ereallocarray(NULL, s->n + 2, sizeof *px);
	double *py = ereallocarray(NULL, s->n + 2, sizeof *py);
	char *done = ecalloc(s->n + 1, 1);
	size_t i, start, cur, np, pass;

	if (s->n > 0)
		memcpy(e, s->e, 2 * s->n * sizeof *e);
	svg_edges_sort(e, 2 * s->n);
	for (i = 0; i < 2 * s->n; i++)
		partner[i] = SVGM_NOVERT;
	for (i = 0; i + 1 < 2 * s->n; i++)
		if (e[i].a == e[i + 1].a && e[i].b == e[i + 1].b) {
			partner[2 * e[i].seg + (size_t)e[i].end] =
			    2 * e[i + 1].seg + (size_t)e[i + 1].end;
			partner[2 * e[i + 1].seg + (size_t)e[i + 1].end] =
			    2 * e[i].seg + (size_t)e[i].end;
		}
	/* open lines start at an end without a partner; then the loops */
	for (pass = 0; pass < 2; pass++)
		for (start = 0; start < 2 * s->n; start++) {
			if (done[start / 2] ||
			    (pass == 0 && partner[start] != SVGM_NOVERT))
				continue;
			np = 0;
			px[np] = s->x[start];
			py[np++] = s->y[start];
			for (cur = start; !done[cur / 2];) {
				done[cur / 2] = 1;
				cur ^= 1;	/* the other end */
				px[np] = s->x[cur];
				py[np++] = s->y[cur];
				if ((cur = partner[cur]) == SVGM_NOVERT)
					break;
			}
			fn(px, py, np, pass == 1, arg);
		}
	free(e);
	free(partner);
	free(px);
	free(py);
	free(done);
}

void
svg_mesh_contour(const struct svg_mesh *m, double level,
    void (*fn)(const double *x, const double *y, size_t n, int closed,
    void *arg), void *arg)
{
	struct segs s;
	size_t i;

	memset(&s, 0, sizeof s);
	s.m = m;
	s.level = level;
	for (i = 0; i < m->ncell; i++)
		cell_segs(&s, m->cell[i]);
	join_segs(&s, fn, arg);
	free(s.e);
	free(s.x);
	free(s.y);
}

void
svg_mesh_outline(const struct svg_mesh *m,
    void (*fn)(const double *x, const double *y, size_t n, int closed,
    void *arg), void *arg)
{
	struct svg_edge *e = ereallocarray(NULL, 4 * m->ncell + 1, sizeof *e);
	size_t i, k, nc, n = 0, a, b;
	double px[2], py[2];

	for (i = 0; i < m->ncell; i++) {
		nc = m->cell[i][3] == SVGM_NOVERT ? 3 : 4;
		for (k = 0; k < nc; k++) {
			a = m->cell[i][k];
			b = m->cell[i][(k + 1) % nc];
			e[n].a = a < b ? a : b;
			e[n].b = a < b ? b : a;
			e[n].seg = i;
			e[n++].end = (int)k;
		}
	}
	svg_edges_sort(e, n);
	for (i = 0; i < n; i++) {
		if ((i > 0 && e[i - 1].a == e[i].a && e[i - 1].b == e[i].b) ||
		    (i + 1 < n && e[i + 1].a == e[i].a && e[i + 1].b == e[i].b))
			continue;
		px[0] = m->x[e[i].a];
		py[0] = m->y[e[i].a];
		px[1] = m->x[e[i].b];
		py[1] = m->y[e[i].b];
		fn(px, py, 2, 0, arg);
	}
	free(e);
}
