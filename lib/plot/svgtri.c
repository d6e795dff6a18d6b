/* svgtri: Delaunay triangulation of scattered points, and its trimming. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "svgtri.h"

/* A triangle being built, with its circumcircle. */
struct dtri {
	size_t v[3];
	double cx, cy, r2;
	int alive;
};

static void circum(struct dtri *t, const double *u, const double *v);
static void add_tri(struct dtri **t, size_t *nt, size_t *cap, size_t a,
    size_t b, size_t c, const double *u, const double *v);
static void insert_point(struct dtri **t, size_t *nt, size_t *cap,
    size_t p, const double *u, const double *v);
static int cmp_uv(const void *a, const void *b);
static int cmp_edge(const void *a, const void *b);
static int cmp_len(const void *a, const void *b);
static struct svg_edge *tri_edges(size_t (*tri)[3], size_t nt);

/* The points being triangulated, for the qsort comparison. */
static const double *sort_u, *sort_v;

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
cmp_edge(const void *a, const void *b)
{
	const struct svg_edge *p = a, *q = b;

	if (p->a != q->a)
		return (p->a > q->a) - (p->a < q->a);
	if (p->b != q->b)
		return (p->b > q->b) - (p->b < q->b);
	if (p->seg != q->seg)
		return (p->seg > q->seg) - (p->seg < q->seg);
	return p->end - q->end;
}

void
svg_edges_sort(struct svg_edge *e, size_t n)
{
	qsort(e, n, sizeof *e, cmp_edge);
}

static int
cmp_len(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* Every edge of the nt triangles as an endp (seg = triangle), sorted. */
static struct svg_edge *
tri_edges(size_t (*tri)[3], size_t nt)
{
	struct svg_edge *e = ereallocarray(NULL, 3 * nt + 1, sizeof *e);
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
	svg_edges_sort(e, 3 * nt);
	return e;
}

/*
 * Remove, again and again, triangles on the boundary whose outer edge is
 * long (over 2.5 times the median edge) or which are flat against it: a
 * convex hull bridges gaps and concave parts of the data that are no
 * data.  Returns the number of triangles kept (compacted in place).
 */
size_t
svg_tri_trim(const double *u, const double *v, size_t (*tri)[3],
    size_t nt)
{
	struct svg_edge *e;
	double *len, med, l, h, area;
	size_t i, k, ne, removed = 1, pass, a, b, c;

	for (pass = 0; pass < 50 && removed > 0 && nt > 1; pass++) {
		e = tri_edges(tri, nt);
		ne = 3 * nt;
		len = ereallocarray(NULL, ne, sizeof *len);
		for (i = 0; i < ne; i++)
			len[i] = hypot(u[e[i].a] - u[e[i].b], v[e[i].a] - v[e[i].b]);
		qsort(len, ne, sizeof *len, cmp_len);
		med = len[ne / 2];
		free(len);
		removed = 0;
		for (i = 0; i < ne; i++) {
			if ((i > 0 && e[i - 1].a == e[i].a && e[i - 1].b == e[i].b) ||
			    (i + 1 < ne && e[i + 1].a == e[i].a &&
			    e[i + 1].b == e[i].b))
				continue;	/* shared: not on the boundary */
			if (tri[e[i].seg][0] == SVG_NOVERT)
				continue;	/* removed by its other edge */
			a = e[i].a;
			b = e[i].b;
			c = tri[e[i].seg][(e[i].end + 2) % 3];
			l = hypot(u[a] - u[b], v[a] - v[b]);
			area = fabs((u[b] - u[a]) * (v[c] - v[a]) -
			    (u[c] - u[a]) * (v[b] - v[a])) / 2;
			h = l > 0 ? 2 * area / l : 0;
			if (l > 2.5 * med || (l > med && h < 0.15 * l)) {
				tri[e[i].seg][0] = SVG_NOVERT;
				removed++;
			}
		}
		free(e);
		for (i = k = 0; i < nt; i++)
			if (tri[i][0] != SVG_NOVERT)
				memmove(tri[k++], tri[i], sizeof tri[0]);
		nt = k;
	}
	return nt;
}
