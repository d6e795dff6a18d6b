/* rfmom: a smooth forest's moments in fixed coordinates: each leaf's
 * weighted sums of the monomials of its rows' inputs, and their centring
 * at a query point, so that a walk and a compiled table sum the same
 * numbers and solve the same system. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "rf.h"
#include "rfint.h"

/* Leaf sums kept in memory at most (beyond, each walk sums the leaf's
 * rows again, into the same numbers). */
#define CACHE_BYTES ((size_t)64 << 20)
/* The centred sums' rounding error is below this fraction of their
 * bound (total weight times (1/2 + |u0|) to the degree): a diagonal or
 * pivot below it is rounding, not data (rf_mom_centre's floor). */
#define FLOOR_TOL 1e-11

static double power(double x, unsigned k);
static size_t count_mono(size_t p, size_t deg);
static size_t find_mono(const struct rf_mom *a, const unsigned char *e);
static void enum_mono(struct rf_mom *a);
static void pairs(struct rf_mom *a);
static void cache(struct rf_mom *a, const struct rf_model *m);

/* x to the k, by products (the same on every libm, unlike pow). */
static double
power(double x, unsigned k)
{
	double r = 1;

	while (k-- > 0)
		r *= x;
	return r;
}

/* Monomials of degree <= deg in p variables: C(p + deg, deg). */
static size_t
count_mono(size_t p, size_t deg)
{
	size_t k, n = 1;

	for (k = 1; k <= deg; k++)
		n = n * (p + k) / k;
	return n;
}

static size_t
find_mono(const struct rf_mom *a, const unsigned char *e)
{
	size_t k;

	for (k = 0; k < a->nmono; k++)
		if (memcmp(a->ex + k * a->p, e, a->p) == 0)
			return k;
	return SIZE_MAX;
}

/* The monomials by degree, within a degree their variables' indices
 * i1 <= i2 <= ... in lexicographic order (degree 2: u_i u_j for i <= j,
 * i then j), each as its parent times one variable. */
static void
enum_mono(struct rf_mom *a)
{
	unsigned char seq[4];
	size_t d, k = 1, i, p = a->p;

	memset(a->ex, 0, a->nmono * p);
	a->deg_of[0] = 0;
	for (d = 1; d <= a->deg; d++) {
		for (i = 0; i < d; i++)
			seq[i] = 0;
		for (;;) {
			unsigned char *e = a->ex + k * p;

			for (i = 0; i < d; i++)
				e[seq[i]]++;
			a->pvar[k] = seq[d - 1];
			e[seq[d - 1]]--;
			a->par[k] = (uint32_t)find_mono(a, e);
			e[seq[d - 1]]++;
			a->deg_of[k] = (unsigned char)d;
			k++;
			/* the next non-decreasing sequence */
			for (i = d; i-- > 0 && seq[i] == p - 1;)
				;
			if (i == (size_t)-1)
				break;
			seq[i]++;
			for (i++; i < d; i++)
				seq[i] = seq[i - 1];
		}
	}
}

/* For each monomial e the terms of the binomial expansion of
 * (u - u0)^e: c * (-u0)^g * u^f over f <= e, g = e - f, f in index
 * order; and the index of each product of two basis terms. */
static void
pairs(struct rf_mom *a)
{
	unsigned char g[RF_SMOOTH_MAXP], s[RF_SMOOTH_MAXP];
	size_t e, f, i, n = 0, cap = 0, p = a->p;

	a->pstart = ereallocarray(NULL, a->nmono + 1, sizeof(*a->pstart));
	for (e = 0; e < a->nmono; e++) {
		const unsigned char *ee = a->ex + e * p;

		a->pstart[e] = n;
		for (f = 0; f < a->nmono; f++) {
			const unsigned char *ef = a->ex + f * p;
			double c = 1;

			for (i = 0; i < p && ef[i] <= ee[i]; i++) {
				unsigned j;

				g[i] = (unsigned char)(ee[i] - ef[i]);
				for (j = 0; j < ef[i]; j++)	/* binom */
					c = c * (ee[i] - j) / (j + 1);
			}
			if (i < p)
				continue;
			if (n == cap) {
				cap = cap * 2 + 64;
				a->pf = ereallocarray(a->pf, cap, sizeof(*a->pf));
				a->pg = ereallocarray(a->pg, cap, sizeof(*a->pg));
				a->pc = ereallocarray(a->pc, cap, sizeof(*a->pc));
			}
			a->pf[n] = (uint32_t)f;
			a->pg[n] = (uint32_t)find_mono(a, g);
			a->pc[n++] = c;
		}
	}
	a->pstart[a->nmono] = n;
	a->sum = ereallocarray(NULL, a->nb * a->nb, sizeof(*a->sum));
	for (e = 0; e < a->nb; e++)
		for (f = 0; f < a->nb; f++) {
			for (i = 0; i < p; i++)
				s[i] = (unsigned char)(a->ex[e * p + i] +
				    a->ex[f * p + i]);
			a->sum[e * a->nb + f] = (uint32_t)find_mono(a, s);
		}
}

/* Every leaf's sums, when they fit CACHE_BYTES. */
static void
cache(struct rf_mom *a, const struct rf_model *m)
{
	size_t t, i, nl = 0;

	for (t = 0; t < m->ntrees; t++)
		for (i = 0; i < m->tree[t].nnodes; i++)
			nl += m->tree[t].node[i].feat < 0;
	if (nl > CACHE_BYTES / sizeof(double) / a->nrec)
		return;
	a->leaf = ecalloc(m->ntrees, sizeof(*a->leaf));
	a->lid = ecalloc(m->ntrees, sizeof(*a->lid));
	for (t = 0; t < m->ntrees; t++) {
		const struct rf_tree *tr = m->tree + t;
		size_t k = 0;

		a->lid[t] = ereallocarray(NULL, tr->nnodes, sizeof(**a->lid));
		for (i = 0; i < tr->nnodes; i++)
			if (tr->node[i].feat < 0)
				a->lid[t][i] = (uint32_t)k++;
		a->leaf[t] = ereallocarray(NULL, k + 1, a->nrec *
		    sizeof(**a->leaf));
		for (i = 0; i < tr->nnodes; i++)
			if (tr->node[i].feat < 0)
				rf_mom_sums(m, tr->leaf + tr->node[i].right,
				    (size_t)-tr->node[i].feat, a->leaf[t] +
				    a->lid[t][i] * a->nrec);
	}
}

void
rf_mom_prepare(struct rf_model *m, int deg)
{
	struct rf_mom *a;

	if (m->mom != NULL && m->mom->deg == (size_t)deg)
		return;
	rf_mom_free(m->mom, m->ntrees);
	m->mom = a = ecalloc(1, sizeof(*a));
	a->p = m->p;
	a->deg = (size_t)deg;
	a->nmono = count_mono(a->p, a->deg);
	a->nb = count_mono(a->p, a->deg / 2);
	a->nrec = a->nmono + a->nb;
	a->ex = emalloc(a->nmono * a->p);
	a->par = ereallocarray(NULL, a->nmono, sizeof(*a->par));
	a->pvar = emalloc(a->nmono);
	a->deg_of = emalloc(a->nmono);
	enum_mono(a);
	pairs(a);
	cache(a, m);
}

void
rf_mom_free(struct rf_mom *a, size_t ntrees)
{
	size_t t;

	if (a == NULL)
		return;
	for (t = 0; a->leaf != NULL && t < ntrees; t++) {
		free(a->leaf[t]);
		free(a->lid[t]);
	}
	free(a->leaf);
	free(a->lid);
	free(a->ex);
	free(a->par);
	free(a->pvar);
	free(a->deg_of);
	free(a->pstart);
	free(a->pf);
	free(a->pg);
	free(a->pc);
	free(a->sum);
	free(a);
}

void
rf_mom_sums(const struct rf_model *m, const struct rf_leafrow *e, size_t k,
    double *s)
{
	const struct rf_mom *a = m->mom;
	double val[RF_MOM_MAXMONO], u[RF_SMOOTH_MAXP], c = 0;
	size_t i, j, f;

	memset(s, 0, a->nrec * sizeof(*s));
	for (i = 0; i < k; i++)
		c += e[i].count;
	for (i = 0; i < k; i++) {
		const double *z = m->zs + (size_t)e[i].row * m->p;
		double w = e[i].count / c, wy = w * m->y[e[i].row];

		for (f = 0; f < m->p; f++)
			u[f] = z[f] - 0.5;
		val[0] = 1;
		for (j = 1; j < a->nmono; j++)
			val[j] = val[a->par[j]] * u[a->pvar[j]];
		for (j = 0; j < a->nmono; j++)
			s[j] += w * val[j];
		for (j = 0; j < a->nb; j++)
			s[a->nmono + j] += wy * val[j];
	}
}

const double *
rf_mom_leaf(const struct rf_model *m, size_t t, const struct rf_node *nd,
    double *tmp)
{
	const struct rf_mom *a = m->mom;

	if (a->leaf != NULL)
		return a->leaf[t] + a->lid[t][nd - m->tree[t].node] * a->nrec;
	rf_mom_sums(m, m->tree[t].leaf + nd->right, (size_t)-nd->feat, tmp);
	return tmp;
}

void
rf_mom_centre(const struct rf_mom *a, const double *s, const double *z0,
    size_t deg, double *M, size_t stride, double *v, double *floor)
{
	double pw[RF_MOM_MAXMONO], c[RF_MOM_MAXMONO], big = 0;
	size_t e, k, r, q, nm = rf_mom_count(a->p, deg), nb = rf_mom_count(a->p,
	    deg / 2);
	const double *y = s + a->nmono;

	for (k = 0; k < a->p; k++) {
		double u = fabs(z0[k] - 0.5);

		big = u > big ? u : big;
	}
	pw[0] = 1;
	for (k = 1; k < nm; k++)
		pw[k] = pw[a->par[k]] * -(z0[a->pvar[k]] - 0.5);
	for (e = 0; e < nm; e++) {
		double t = 0;

		for (k = a->pstart[e]; k < a->pstart[e + 1]; k++)
			t += a->pc[k] * pw[a->pg[k]] * s[a->pf[k]];
		c[e] = t;
	}
	for (r = 0; r < nb; r++) {
		double t = 0;

		for (k = a->pstart[r]; k < a->pstart[r + 1]; k++)
			t += a->pc[k] * pw[a->pg[k]] * y[a->pf[k]];
		v[r] = t;
		for (q = r; q < nb; q++)
			M[r * stride + q] = c[a->sum[r * a->nb + q]];
		floor[r] = FLOOR_TOL * s[0] * power(0.5 + big,
		    2 * a->deg_of[r]);
	}
}

size_t
rf_mom_count(size_t p, size_t deg)
{
	return count_mono(p, deg);
}
