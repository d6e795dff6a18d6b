/* lsq: bounded nonlinear least squares (Levenberg-Marquardt). */
#ifndef LSQ_H
#define LSQ_H

#include <stddef.h>

/*
 * The residuals r[0 .. nr-1] at the parameters p[0 .. np-1].  slot
 * (0 .. np) names the caller's workspace: the Jacobian's column j is
 * evaluated in slot j, trial steps in slot np; calls with distinct slots
 * may run at once on threads.  Returns 0, or -1 when the model cannot be
 * evaluated at p (a trial step there is refused; at the start, the fit
 * fails).
 */
typedef int lsq_resid_fn(void *ctx, const double *p, double *r, size_t slot);

/* Called after the evaluation in `slot` was accepted as the new point
 * (a warm start for the next evaluations); may be NULL. */
typedef void lsq_accept_fn(void *ctx, size_t slot);

struct lsq_problem {
	size_t np, nr;
	lsq_resid_fn *resid;
	lsq_accept_fn *accept;
	void *ctx;
	const double *lo, *hi;	/* bounds; lo[j] == hi[j] holds p[j] */
	const double *typ;	/* typical sizes, for difference steps */
	int max_iter;		/* 0: 100 */
	int threads;		/* Jacobian columns in parallel (>= 1) */
};

struct lsq_result {
	double cost0, cost;	/* half the sum of squares, start and end */
	int iters;		/* accepted steps */
	int converged;		/* 1: the cost or the step stopped moving */
	int evals;		/* residual evaluations */
};

/*
 * Minimise 0.5 |r(p)|^2 over the box [lo, hi] from p (clamped into the
 * box first) by Levenberg-Marquardt with Marquardt's scaling, a
 * forward-difference Jacobian and projection onto the box.  p receives
 * the best point.  The result is the same for any thread count.
 * Returns 0, or -1 when r cannot be evaluated at the start.
 */
int lsq_fit(const struct lsq_problem *pr, double *p, struct lsq_result *res);

/*
 * Linear least squares: minimise |A x - b|^2 for A (m x n, row-major,
 * m >= n, n <= 32) by the normal equations with a tiny ridge (1e-12 of
 * the diagonal).  Returns 0, or -1 when A's columns are dependent.
 */
int lsq_linear(const double *a, const double *b, size_t m, size_t n,
    double *x);

/* The sum of squares of r[0 .. n-1]. */
double lsq_sumsq(const double *r, size_t n);

/* Solve a x = b (n x n, row-major) in place by Gaussian elimination with
 * partial pivoting; b receives x.  Returns -1 when a is singular. */
int lsq_solve_square(double *a, double *b, size_t n);

#endif
