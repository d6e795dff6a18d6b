/* lsq: bounded nonlinear least squares (Levenberg-Marquardt). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "lsq.h"
#include "thread.h"

#define LSQ_MAXP 32

/* The Jacobian columns one thread computes: j = first, first + step... */
struct jac_job {
	const struct lsq_problem *pr;
	const double *p, *r;
	double *jac;		/* nr x np, column-major */
	size_t first, step;
};

static int cholesky_solve(double *a, double *b, size_t n);
static int jac_worker(void *arg);
static void jacobian(const struct lsq_problem *pr, const double *p,
    const double *r, double *jac);
static double clampd(double x, double lo, double hi);

static double
clampd(double x, double lo, double hi)
{
	return x < lo ? lo : x > hi ? hi : x;
}

double
lsq_sumsq(const double *r, size_t n)
{
	double s = 0;
	size_t i;

	for (i = 0; i < n; i++)
		s += r[i] * r[i];
	return s;
}

/* Solve a x = b for symmetric positive definite a (n x n) in place; b
 * receives x.  Returns -1 when a is not positive definite. */
static int
cholesky_solve(double *a, double *b, size_t n)
{
	size_t i, j, k;
	double s;

	for (j = 0; j < n; j++) {
		s = a[j * n + j];
		for (k = 0; k < j; k++)
			s -= a[j * n + k] * a[j * n + k];
		if (!(s > 0))
			return -1;
		a[j * n + j] = sqrt(s);
		for (i = j + 1; i < n; i++) {
			s = a[i * n + j];
			for (k = 0; k < j; k++)
				s -= a[i * n + k] * a[j * n + k];
			a[i * n + j] = s / a[j * n + j];
		}
	}
	for (i = 0; i < n; i++) {
		for (k = 0; k < i; k++)
			b[i] -= a[i * n + k] * b[k];
		b[i] /= a[i * n + i];
	}
	for (i = n; i-- > 0;) {
		for (k = i + 1; k < n; k++)
			b[i] -= a[k * n + i] * b[k];
		b[i] /= a[i * n + i];
	}
	return 0;
}

static int
jac_worker(void *arg)
{
	struct jac_job *jb = arg;
	const struct lsq_problem *pr = jb->pr;
	double pt[LSQ_MAXP], h, *col;
	size_t j, i;

	for (j = jb->first; j < pr->np; j += jb->step) {
		col = jb->jac + j * pr->nr;
		if (pr->lo[j] == pr->hi[j]) {
			memset(col, 0, pr->nr * sizeof(double));
			continue;
		}
		memcpy(pt, jb->p, pr->np * sizeof(double));
		h = 1e-6 * (fabs(pt[j]) > pr->typ[j] ? fabs(pt[j]) :
		    pr->typ[j]);
		/* step inward at the upper bound */
		if (pt[j] + h > pr->hi[j])
			h = -h;
		pt[j] += h;
		if (pr->resid(pr->ctx, pt, col, j) != 0) {
			/* no steady state there: a column of zeros holds the
			 * parameter for this step */
			memset(col, 0, pr->nr * sizeof(double));
			continue;
		}
		for (i = 0; i < pr->nr; i++)
			col[i] = (col[i] - jb->r[i]) / h;
	}
	return 0;
}

/* The forward-difference Jacobian at p (residuals r there). */
static void
jacobian(const struct lsq_problem *pr, const double *p, const double *r,
    double *jac)
{
	struct jac_job job[LSQ_MAXP];
	size_t k, nt = pr->threads > 1 ? (size_t)pr->threads : 1;

	if (nt > pr->np)
		nt = pr->np;
	for (k = 0; k < nt; k++) {
		job[k].pr = pr;
		job[k].p = p;
		job[k].r = r;
		job[k].jac = jac;
		job[k].first = k;
		job[k].step = nt;
	}
	thr_run(jac_worker, job, sizeof(job[0]), nt);
}

int
lsq_fit(const struct lsq_problem *pr, double *p, struct lsq_result *res)
{
	size_t np = pr->np, nr = pr->nr, i, j, k;
	double *r = emalloc(3 * nr * sizeof(double) + nr * np *
	    sizeof(double));
	double *rt = r + nr, *jac = rt + nr;
	double a[LSQ_MAXP * LSQ_MAXP], g[LSQ_MAXP], d[LSQ_MAXP];
	double diag[LSQ_MAXP], pt[LSQ_MAXP], mu = 1e-3, nu = 2, cost, ct;
	double pred, rho, s;
	int max_iter = pr->max_iter > 0 ? pr->max_iter : 100, it, stall = 0;

	if (np > LSQ_MAXP)
		die("lsq_fit: at most %d parameters", LSQ_MAXP);
	memset(res, 0, sizeof(*res));
	for (j = 0; j < np; j++)
		p[j] = clampd(p[j], pr->lo[j], pr->hi[j]);
	res->evals = 1;
	if (pr->resid(pr->ctx, p, r, np) != 0) {
		free(r);
		return -1;
	}
	if (pr->accept != NULL)
		pr->accept(pr->ctx, np);
	cost = res->cost0 = lsq_sumsq(r, nr) / 2;
	for (it = 0; it < max_iter && stall < 8; it++) {
		jacobian(pr, p, r, jac);
		res->evals += (int)np;
		for (j = 0; j < np; j++) {
			for (s = 0, i = 0; i < nr; i++)
				s += jac[j * nr + i] * r[i];
			g[j] = s;
			for (k = 0; k <= j; k++) {
				for (s = 0, i = 0; i < nr; i++)
					s += jac[j * nr + i] * jac[k * nr + i];
				a[j * np + k] = a[k * np + j] = s;
			}
			diag[j] = a[j * np + j] > 0 ? a[j * np + j] : 1;
		}
		/* try steps with growing damping until one lowers the cost */
		for (;;) {
			double m[LSQ_MAXP * LSQ_MAXP];

			memcpy(m, a, np * np * sizeof(double));
			for (j = 0; j < np; j++) {
				m[j * np + j] += mu * diag[j];
				d[j] = -g[j];
			}
			if (cholesky_solve(m, d, np) != 0) {
				mu *= nu;
				nu *= 2;
				if (mu > 1e20)
					break;
				continue;
			}
			for (j = 0; j < np; j++)
				pt[j] = clampd(p[j] + d[j], pr->lo[j], pr->hi[j]);
			res->evals++;
			ct = pr->resid(pr->ctx, pt, rt, np) == 0 ?
			    lsq_sumsq(rt, nr) / 2 : HUGE_VAL;
			/* predicted reduction of the linear model */
			for (j = 0; j < np; j++)
				d[j] = pt[j] - p[j];
			for (pred = 0, j = 0; j < np; j++) {
				for (s = 0, k = 0; k < np; k++)
					s += a[j * np + k] * d[k];
				pred -= d[j] * (g[j] + 0.5 * s);
			}
			rho = pred > 0 ? (cost - ct) / pred : -1;
			if (isfinite(ct) && ct < cost) {
				if (pr->accept != NULL)
					pr->accept(pr->ctx, np);
				stall = (cost - ct) < 1e-12 * cost ? stall + 1 :
				    0;
				memcpy(p, pt, np * sizeof(double));
				memcpy(r, rt, nr * sizeof(double));
				cost = ct;
				res->iters++;
				s = 1 - pow(2 * rho - 1, 3);
				mu *= s > 1.0 / 3 ? s : 1.0 / 3;
				nu = 2;
				break;
			}
			mu *= nu;
			nu *= 2;
			if (mu > 1e20)
				break;
		}
		if (mu > 1e20) {
			res->converged = 1;
			break;
		}
	}
	if (stall >= 8)
		res->converged = 1;
	res->cost = cost;
	free(r);
	return 0;
}

int
lsq_linear(const double *a, const double *b, size_t m, size_t n, double *x)
{
	double ata[LSQ_MAXP * LSQ_MAXP], s;
	size_t i, j, k;

	if (n > LSQ_MAXP || m < n)
		return -1;
	for (j = 0; j < n; j++) {
		for (s = 0, i = 0; i < m; i++)
			s += a[i * n + j] * b[i];
		x[j] = s;
		for (k = 0; k <= j; k++) {
			for (s = 0, i = 0; i < m; i++)
				s += a[i * n + j] * a[i * n + k];
			ata[j * n + k] = ata[k * n + j] = s;
		}
	}
	for (j = 0; j < n; j++)
		ata[j * n + j] *= 1 + 1e-12;
	return cholesky_solve(ata, x, n);
}

int
lsq_solve_square(double *a, double *b, size_t n)
{
	size_t i, j, k, piv;
	double f, t;

	for (k = 0; k < n; k++) {
		piv = k;
		for (i = k + 1; i < n; i++)
			if (fabs(a[i * n + k]) > fabs(a[piv * n + k]))
				piv = i;
		if (!(fabs(a[piv * n + k]) > 1e-300))
			return -1;
		for (j = 0; j < n && piv != k; j++) {
			t = a[k * n + j];
			a[k * n + j] = a[piv * n + j];
			a[piv * n + j] = t;
		}
		t = b[k];
		b[k] = b[piv];
		b[piv] = t;
		for (i = k + 1; i < n; i++) {
			f = a[i * n + k] / a[k * n + k];
			for (j = k; j < n; j++)
				a[i * n + j] -= f * a[k * n + j];
			b[i] -= f * b[k];
		}
	}
	for (k = n; k-- > 0;) {
		for (j = k + 1; j < n; j++)
			b[k] -= a[k * n + j] * b[j];
		b[k] /= a[k * n + k];
	}
	return 0;
}
