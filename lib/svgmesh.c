/* svgmesh: a z(x, y) table as a mesh of cells: a grid or a triangulation. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "err.h"
#include "num.h"
#include "svgmesh.h"

/* A triangle being built, with its circumcircle. */
struct dtri {
	size_t v[3];
	double cx, cy, r2;
	int alive;
};

/* An end of a contour segment: on the mesh edge (a, b). */
struct endp {
	size_t a, b, seg;
	int end;
};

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
static size_t drop_hull_slivers(const double *u, const double *v,
    size_t (*tri)[3], size_t nt);
static void circum(struct dtri *t, const double *u, const double *v);
static void add_tri(struct dtri **t, size_t *nt, size_t *cap, size_t a,
    size_t b, size_t c, const double *u, const double *v);
static void insert_point(struct dtri **t, size_t *nt, size_t *cap,
    size_t p, const double *u, const double *v);
static int cmp_endp(const void *a, const void *b);
static void set_range(struct svg_mesh *m);
static int cmp_uv(const void *a, const void *b);
static struct endp *tri_edges(size_t (*tri)[3], size_t nt);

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

/* Circumcircle of t (a degenerate triangle gets an infinite one). */
static void
circum(struct dtri *t, const double *u, const double *v)
{
	double ax = u[t->v[0]], ay = v[t->v[0]], bx = u[t->v[1]] - ax;
	double by = v[t->v[1]] - ay, cx = u[t->v[2]] - ax, cy = v[t->v[2]] - ay;
	double d = 2 * (bx * cy - by * cx), b2 = bx * bx + by * by;
	double c2 = cx * cx + cy * cy, ox, oy;

	if (fabs(d) < 1e-300) {
		t->cx = ax;
		t->cy = ay;
		t->r2 = HUGE_VAL;
		return;
	}
	ox = (cy * b2 - by * c2) / d;
	oy = (bx * c2 - cx * b2) / d;
	t->cx = ax + ox;
	t->cy = ay + oy;
	t->r2 = ox * ox + oy * oy;
}

static void
add_tri(struct dtri **t, size_t *nt, size_t *cap, size_t a, size_t b,
    size_t c, const double *u, const double *v)
{
	if (*nt == *cap) {
		*cap = *cap ? 2 * *cap : 64;
		*t = ereallocarray(*t, *cap, sizeof **t);
	}
	(*t)[*nt].v[0] = a;
	(*t)[*nt].v[1] = b;
	(*t)[*nt].v[2] = c;
	(*t)[*nt].alive = 1;
	circum(&(*t)[*nt], u, v);
	(*nt)++;
}

/* Bowyer-Watson step: remove the triangles whose circumcircle holds p
 * and fan the hole's boundary to p. */
static void
insert_point(struct dtri **t, size_t *nt, size_t *cap, size_t p,
    const double *u, const double *v)
{
	size_t *bad = NULL, nbad = 0, i, j, e, f, a, b, c, d, n0 = *nt;
	int shared;

	for (i = 0; i < n0; i++) {
		struct dtri *q = &(*t)[i];
		double dx = u[p] - q->cx, dy = v[p] - q->cy;

		if (q->alive && dx * dx + dy * dy < q->r2) {
			bad = ereallocarray(bad, nbad + 1, sizeof *bad);
			bad[nbad++] = i;
		}
	}
	for (i = 0; i < nbad; i++)
		for (e = 0; e < 3; e++) {
			a = (*t)[bad[i]].v[e];
			b = (*t)[bad[i]].v[(e + 1) % 3];
			shared = 0;
			for (j = 0; j < nbad && !shared; j++)
				for (f = 0; f < 3 && j != i; f++) {
					c = (*t)[bad[j]].v[f];
					d = (*t)[bad[j]].v[(f + 1) % 3];
					if ((a == d && b == c) || (a == c && b == d))
						shared = 1;
				}
			if (!shared)
				add_tri(t, nt, cap, a, b, p, u, v);
		}
	for (i = 0; i < nbad; i++)
		(*t)[bad[i]].alive = 0;
	free(bad);
}

/* The points being triangulated, for the qsort comparison. */
static const double *sort_u, *sort_v;

/* Order point indices by (u, v), then by index. */
static int
cmp_uv(const void *a, const void *b)
{
	size_t i = *(const size_t *)a, j = *(const size_t *)b;
	const double *u = sort_u, *v = sort_v;

	if (u[i] != u[j])
		return (u[i] > u[j]) - (u[i] < u[j]);
	if (v[i] != v[j])
		return (v[i] > v[j]) - (v[i] < v[j]);
	return (i > j) - (i < j);
}

size_t
svg_delaunay(const double *u0, const double *v0, size_t n,
    size_t (**tri)[3])
{
	double *u = ereallocarray(NULL, n + 3, sizeof *u);
	double *v = ereallocarray(NULL, n + 3, sizeof *v);
	size_t *ord = ereallocarray(NULL, n + 1, sizeof *ord);
	struct dtri *t = NULL;
	size_t nt = 0, cap = 0, i, k = 0;
	char *dup = ecalloc(n + 1, 1);

	memcpy(u, u0, n * sizeof *u);
	memcpy(v, v0, n * sizeof *v);
	u[n] = -100, v[n] = -100;
	u[n + 1] = 100, v[n + 1] = -100;
	u[n + 2] = 0.5, v[n + 2] = 100;
	for (i = 0; i < n; i++)
		ord[i] = i;
	sort_u = u;
	sort_v = v;
	qsort(ord, n, sizeof *ord, cmp_uv);
	for (i = 1; i < n; i++)
		if (u[ord[i]] == u[ord[i - 1]] && v[ord[i]] == v[ord[i - 1]])
			dup[ord[i]] = 1;
	add_tri(&t, &nt, &cap, n, n + 1, n + 2, u, v);
	for (i = 0; i < n; i++)
		if (!dup[i])
			insert_point(&t, &nt, &cap, i, u, v);
	*tri = ereallocarray(NULL, nt + 1, sizeof **tri);
	for (i = 0; i < nt; i++)
		if (t[i].alive && t[i].v[0] < n && t[i].v[1] < n && t[i].v[2] < n)
			memcpy((*tri)[k++], t[i].v, sizeof (*tri)[0]);
	free(t);
	free(u);
	free(v);
	free(ord);
	free(dup);
	return k;
}

static int
cmp_endp(const void *a, const void *b)
{
	const struct endp *p = a, *q = b;

	if (p->a != q->a)
		return (p->a > q->a) - (p->a < q->a);
	if (p->b != q->b)
		return (p->b > q->b) - (p->b < q->b);
	if (p->seg != q->seg)
		return (p->seg > q->seg) - (p->seg < q->seg);
	return p->end - q->end;
}

/* Every edge of the nt triangles as an endp (seg = triangle), sorted. */
static struct endp *
tri_edges(size_t (*tri)[3], size_t nt)
{
	struct endp *e = ereallocarray(NULL, 3 * nt + 1, sizeof *e);
	size_t i, k, a, b;

	for (i = 0; i < nt; i++)
		for (k = 0; k < 3; k++) {
			a = tri[i][k];
			b = tri[i][(k + 1) % 3];
			e[3 * i + k].a = a < b ? a : b;
			e[3 * i + k].b = a < b ? b : a;
			e[3 * i + k].seg = i;
			e[3 * i + k].end = (int)k;
		}
	qsort(e, 3 * nt, sizeof *e, cmp_endp);
	return e;
}

/*
 * Remove, again and again, triangles on the boundary whose outer edge is
 * long (over 2.5 times the median edge) or which are flat against it: a
 * convex hull bridges gaps and concave parts of the data that are no
 * data.  Returns the number of triangles kept (compacted in place).
 */
static size_t
drop_hull_slivers(const double *u, const double *v, size_t (*tri)[3],
    size_t nt)
{
	struct endp *e;
	double *len, med, l, h, area;
	size_t i, k, ne, removed = 1, pass, a, b, c;

	for (pass = 0; pass < 50 && removed > 0 && nt > 1; pass++) {
		e = tri_edges(tri, nt);
		ne = 3 * nt;
		len = ereallocarray(NULL, ne, sizeof *len);
		for (i = 0; i < ne; i++)
			len[i] = hypot(u[e[i].a] - u[e[i].b], v[e[i].a] - v[e[i].b]);
		qsort(len, ne, sizeof *len, cmp_double);
		med = len[ne / 2];
		free(len);
		removed = 0;
		for (i = 0; i < ne; i++) {
			if ((i > 0 && e[i - 1].a == e[i].a && e[i - 1].b == e[i].b) ||
			    (i + 1 < ne && e[i + 1].a == e[i].a &&
			    e[i + 1].b == e[i].b))
				continue;	/* shared: not on the boundary */
			if (tri[e[i].seg][0] == SVGM_NOVERT)
				continue;	/* removed by its other edge */
			a = e[i].a;
			b = e[i].b;
			c = tri[e[i].seg][(e[i].end + 2) % 3];
			l = hypot(u[a] - u[b], v[a] - v[b]);
			area = fabs((u[b] - u[a]) * (v[c] - v[a]) -
			    (u[c] - u[a]) * (v[b] - v[a])) / 2;
			h = l > 0 ? 2 * area / l : 0;
			if (l > 2.5 * med || (l > med && h < 0.15 * l)) {
				tri[e[i].seg][0] = SVGM_NOVERT;
				removed++;
			}
		}
		free(e);
		for (i = k = 0; i < nt; i++)
			if (tri[i][0] != SVGM_NOVERT)
				memmove(tri[k++], tri[i], sizeof tri[0]);
		nt = k;
	}
	return nt;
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
	nt = drop_hull_slivers(u, v, tri, nt);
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
	struct endp *e;		/* 2 per segment */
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
	struct endp *e = ereallocarray(NULL, 2 * s->n + 1, sizeof *e);
	size_t *partner = ereallocarray(NULL, 2 * s->n + 1, sizeof *partner);
	double *px = ereallocarray(NULL, s->n + 2, sizeof *px);
	double *py = ereallocarray(NULL, s->n + 2, sizeof *py);
	char *done = ecalloc(s->n + 1, 1);
	size_t i, start, cur, np, pass;

	if (s->n > 0)
		memcpy(e, s->e, 2 * s->n * sizeof *e);
	qsort(e, 2 * s->n, sizeof *e, cmp_endp);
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
	struct endp *e = ereallocarray(NULL, 4 * m->ncell + 1, sizeof *e);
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
	qsort(e, n, sizeof *e, cmp_endp);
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
