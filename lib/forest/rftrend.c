/* rftrend: a smooth forest whose trees are grown on the residuals of a
 * global quadratic, kept when it beats the one grown on the targets. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "lsq.h"
#include "num.h"
#include "progress.h"
#include "rf.h"
#include "rfint.h"

/* Terms of the full quadratic in p inputs: 1, p linear, p (p + 1) / 2. */
#define TREND_MAXB (1 + RF_SMOOTH_KERNEL_MAXP + RF_SMOOTH_KERNEL_MAXP * \
	(RF_SMOOTH_KERNEL_MAXP + 1) / 2)

/* Row i's terms: 1, z, then z_f z_g for f <= g, z each input scaled to
 * [0, 1] by lo and range r (r 0: the input is constant, z 0). */
static void
terms(const struct rf_data *d, size_t i, const double *lo, const double *r,
    double *phi)
{
	double z[RF_SMOOTH_KERNEL_MAXP];
	size_t f, g, k = 1 + d->p;

	phi[0] = 1;
	for (f = 0; f < d->p; f++)
		phi[1 + f] = z[f] = r[f] > 0 ? (d->x[i * d->p + f] - lo[f]) /
		    r[f] : 0;
	for (f = 0; f < d->p; f++)
		for (g = f; g < d->p; g++)
			phi[k++] = z[f] * z[g];
}

/* res (d->n) gets d's targets less their least-squares quadratic in the
 * inputs; return -1 (res undefined) when its terms are dependent (too
 * few distinct points, a constant input). */
static int
trend_residuals(const struct rf_data *d, double *res)
{
	double lo[RF_SMOOTH_KERNEL_MAXP], r[RF_SMOOTH_KERNEL_MAXP];
	double b[TREND_MAXB], *a;
	size_t i, f, k, nb = 1 + d->p + d->p * (d->p + 1) / 2;
	int ok;

	for (f = 0; f < d->p; f++) {
		double hi = lo[f] = d->x[f];

		for (i = 1; i < d->n; i++) {
			double v = d->x[i * d->p + f];

			lo[f] = v < lo[f] ? v : lo[f];
			hi = v > hi ? v : hi;
		}
		r[f] = hi - lo[f];
	}
	a = ereallocarray(NULL, d->n, nb * sizeof(*a));
	for (i = 0; i < d->n; i++)
		terms(d, i, lo, r, a + i * nb);
	ok = d->n > nb && lsq_linear(a, d->y, d->n, nb, b) == 0;
	for (i = 0; ok && i < d->n; i++) {
		double s = 0;

		for (k = 0; k < nb; k++)
			s += a[i * nb + k] * b[k];
		res[i] = d->y[i] - s;
	}
	free(a);
	return ok ? 0 : -1;
}

/* The forest on the targets is kept instead of the residuals' only when
 * its OOB squared errors are smaller by this many standard errors of the
 * paired differences.  Measured in 5 x 5-fold CV on the four shipped maps
 * with three seeds of the forests (make bench BENCH=smooth), 300 trees:
 * keeping the one of lower OOB error picked the targets' forest on the
 * demo map often enough that its held-out error was 1.428 and 1.423 %
 * with two seeds (1.417 and 1.420 by this rule; the GP's 1.423), and TNO's
 * p95 3.06 % with one (2.71); by one standard error TNO's p95 rose to
 * 2.96 % with one seed of 500 trees; by two every map met its target
 * with each seed. */
#define TREND_SE 2.0

/* Whether rf_smooth_train tries the residuals' forest. */
static int
trend_tried(const struct rf_data *d, unsigned kinds, double penalty)
{
	unsigned local = 1u << RF_SMOOTH_LINEAR | 1u << RF_SMOOTH_QUADRATIC;

	return isnan(penalty) && (kinds & local) != 0 &&
	    d->n <= RF_SMOOTH_TREND_ROWS && d->p <= RF_SMOOTH_KERNEL_MAXP;
}

struct rf_model *
rf_smooth_trend(const struct rf_data *d, const struct rf_params *prm,
    unsigned kinds, struct rf_fit *f)
{
	struct rf_data dr = *d;
	struct rf_params pr = *prm;
	struct rf_model *m;
	double *res = ereallocarray(NULL, d->n, sizeof(*res));

	memset(f, 0, sizeof(*f));
	if (trend_residuals(d, res) < 0) {
		free(res);
		return NULL;
	}
	dr.y = res;
	pr.importance = 0;
	pr.oob_curve = 0;
	pr.progress = PROGRESS_OFF;
	m = rf_train(&dr, &pr, f);
	free(res);
	rf_model_targets(m, d->y);
	if (!rf_smooth_choose(m, kinds, NUM_NAN, NUM_NAN, prm->nthreads,
	    f->oob_pred)) {
		rf_free(m);
		rf_fit_free(f);
		return NULL;
	}
	f->oob_mse = rf_oob_mse(m);
	f->trend = 1;
	return m;
}

/* The training rows' predictions of the smooth forest m into fit. */
static struct rf_model *
predict_train(const struct rf_data *d, struct rf_model *m,
    struct rf_fit *fit)
{
	if (fit != NULL && rf_model_params(m)->smooth != RF_SMOOTH_NONE)
		rf_predict_rows_mt(m, d->x, d->n, fit->train_pred,
		    rf_model_params(m)->nthreads);
	return m;
}

struct rf_model *
rf_smooth_train(const struct rf_data *d, const struct rf_params *prm,
    unsigned kinds, double penalty, double penalty2, struct rf_fit *fit)
{
	struct rf_params pt = *prm;
	struct rf_fit own, *ft = fit != NULL ? fit : &own, fr;
	struct rf_model *m, *mr;
	int targets;

	if (fit == NULL)
		pt.importance = 0;
	m = rf_train(d, &pt, ft);
	rf_smooth_choose(m, kinds, penalty, penalty2, prm->nthreads,
	    ft->oob_pred);
	ft->oob_mse = rf_oob_mse(m);
	ft->trend = 0;
	if (!trend_tried(d, kinds, penalty) ||
	    (mr = rf_smooth_trend(d, prm, kinds, &fr)) == NULL) {
		if (fit == NULL)
			rf_fit_free(&own);
		return predict_train(d, m, fit);
	}
	/* the targets' forest only when it is clearly the better */
	targets = rf_clear_gain(ft->oob_pred, 1, fr.oob_pred, d->y, d->n,
	    TREND_SE);
	if (targets || fit == NULL) {
		rf_free(targets ? mr : m);
		rf_fit_free(&fr);
		if (fit == NULL)
			rf_fit_free(&own);
		return predict_train(d, targets ? m : mr, fit);
	}
	rf_free(m);
	/* the importance and the plain forest's OOB error stay the
	 * targets' forest's */
	fr.importance = fit->importance;
	fr.oob_mse_plain = fit->oob_mse_plain;
	fit->importance = NULL;
	rf_fit_free(fit);
	*fit = fr;
	return predict_train(d, mr, fit);
}
