/* rfenv: the training data's envelope: input ranges and pairwise convex hulls. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "num.h"
#include "rf.h"
#include "rfint.h"

/* Hulls are kept for forests of at most this many inputs (66 pairs). */
#define MAXHULLDIM 12
/* Tolerance of the inside test, in normalised units. */
#define EPS 1e-9

struct pt {
	double u, v;
};

static double cross(const struct pt *o, const struct pt *a,
    const struct pt *b);
static size_t chain(struct pt *s, size_t n, struct pt *h);
static void build_hull(struct rf_model *m, struct rf_hull *h,
    const double *x, size_t n, struct pt *s, struct pt *tmp);
static double unit(const struct rf_model *m, size_t i, double x);

static double
cross(const struct pt *o, const struct pt *a, const struct pt *b)
{
	return (a->u - o->u) * (b->v - o->v) - (a->v - o->v) * (b->u - o->u);
}

/* Andrew's monotone chain over the sorted points s[0..n): the hull,
 * counter-clockwise without collinear points, into h; its size. */
static size_t
chain(struct pt *s, size_t n, struct pt *h)
{
	size_t i, k = 0, lower;

	for (i = 0; i < n; i++) {
		while (k >= 2 && cross(h + k - 2, h + k - 1, s + i) <= 0)
			k--;
		h[k++] = s[i];
	}
	lower = k + 1;
	for (i = n - 1; i-- > 0;) {
		while (k >= lower && cross(h + k - 2, h + k - 1, s + i) <= 0)
			k--;
		h[k++] = s[i];
	}
	return n > 1 ? k - 1 : k;
}

static double
unit(const struct rf_model *m, size_t i, double x)
{
	double r = m->xmax[i] - m->xmin[i];

	return r > 0 ? (x - m->xmin[i]) / r : 0;
}

/*
 * Only the lowest and highest point of each distinct value of input i
 * can be on the hull, and walking input i's values in order gives them
 * sorted by (u, v) without a sort: O(rows) per pair.
 */
static void
build_hull(struct rf_model *m, struct rf_hull *h, const double *x,
    size_t n, struct pt *s, struct pt *tmp)
{
	size_t r, k, nv = m->nvals[h->i];
	double *lo = ereallocarray(NULL, nv, sizeof(*lo));
	double *hi = ereallocarray(NULL, nv, sizeof(*hi));

	for (k = 0; k < nv; k++) {
		lo[k] = NUM_INF;
		hi[k] = -NUM_INF;
	}
	for (r = 0; r < n; r++) {
		double v = x[r * m->p + h->j];

		k = m->rank[r * m->p + h->i];
		lo[k] = v < lo[k] ? v : lo[k];
		hi[k] = v > hi[k] ? v : hi[k];
	}
	for (k = 0, r = 0; k < nv; k++) {
		double u = unit(m, h->i, m->vals[h->i][k]);

		s[r].u = u;
		s[r++].v = unit(m, h->j, lo[k]);
		if (hi[k] > lo[k]) {
			s[r].u = u;
			s[r++].v = unit(m, h->j, hi[k]);
		}
	}
	free(lo);
	free(hi);
	k = chain(s, r, tmp);
	h->n = k;
	h->pt = ereallocarray(NULL, 2 * k + 1, sizeof(*h->pt));
	for (r = 0; r < k; r++) {
		h->pt[2 * r] = tmp[r].u;
		h->pt[2 * r + 1] = tmp[r].v;
	}
}

void
rf_env_build(struct rf_model *m, const double *x, size_t n)
{
	struct pt *s, *tmp;
	size_t i, j, r, k = 0;

	m->xmin = ereallocarray(NULL, m->p, sizeof(*m->xmin));
	m->xmax = ereallocarray(NULL, m->p, sizeof(*m->xmax));
	for (i = 0; i < m->p; i++) {
		m->xmin[i] = m->xmax[i] = x[i];
		for (r = 1; r < n; r++) {
			double v = x[r * m->p + i];

			if (v < m->xmin[i])
				m->xmin[i] = v;
			if (v > m->xmax[i])
				m->xmax[i] = v;
		}
	}
	m->nhull = m->p >= 2 && m->p <= MAXHULLDIM ? m->p * (m->p - 1) / 2 : 0;
	m->hull = ecalloc(m->nhull + 1, sizeof(*m->hull));
	if (m->nhull == 0)
		return;
	s = ereallocarray(NULL, n, sizeof(*s));
	tmp = ereallocarray(NULL, 2 * n + 1, sizeof(*tmp));
	for (i = 0; i < m->p; i++)
		for (j = i + 1; j < m->p; j++, k++) {
			m->hull[k].i = (uint32_t)i;
			m->hull[k].j = (uint32_t)j;
			build_hull(m, m->hull + k, x, n, s, tmp);
		}
	free(s);
	free(tmp);
}

int
rf_outside(const struct rf_model *m, const double *x)
{
	size_t i, k, e;

	for (i = 0; i < m->p; i++)
		if (isnan(x[i]) || x[i] < m->xmin[i] || x[i] > m->xmax[i])
			return 1;
	for (k = 0; k < m->nhull; k++) {
		const struct rf_hull *h = m->hull + k;
		struct pt q, a, b;

		/* A hull of fewer than 3 corners is a segment or a point:
		 * the box test above is all there is. */
		if (h->n < 3)
			continue;
		q.u = unit(m, h->i, x[h->i]);
		q.v = unit(m, h->j, x[h->j]);
		for (e = 0; e < h->n; e++) {
			size_t f = e + 1 < h->n ? e + 1 : 0;

			a.u = h->pt[2 * e];
			a.v = h->pt[2 * e + 1];
			b.u = h->pt[2 * f];
			b.v = h->pt[2 * f + 1];
			if (cross(&a, &b, &q) < -EPS *
			    hypot(b.u - a.u, b.v - a.v))
				return 1;
		}
	}
	return 0;
}
