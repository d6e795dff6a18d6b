/* smoothcv: 5 x 5-fold cross-validation of forest variants on one map
 * (bench helper, not part of the product).
 * usage: smoothcv data folds-out spec...
 * data: lines "x1 x2 y"; folds-out: gets "row rep fold" lines, the folds
 * every method shares; writes "spec,rep,row,pred" lines to stdout.
 * spec: plain | smooth (as rf-train --smooth: rf_smooth_train on the
 * mixed forest, RF_SMOOTH_TREES trees) |
 * local-linear | local-quadratic | leaf-linear,
 * then optional ":l=N" (min leaf), ":f=F" (sample fraction without
 * replacement), ":n=N" (trees), ":m=N" (mtry), ":L" (min leaf chosen on
 * OOB from 1, 3, 5, 10), ":b", ":r", ":x" (best, random or mixed split
 * points: rf-train --split), ":h" (honest trees), ":t" (no forest of
 * the trend's residuals: rf_train, then rf_smooth_choose), ":V" (the
 * mean of the two smooth forests rf_smooth_train chooses between,
 * bagging the choice; the targets' one alone when the other is plain),
 * ":P" (the one of the two of lower OOB MSE: --smooth's choice before
 * the two-standard-error rule), ":R=K" (the best and
 * the random forest, the random one kept when its OOB MSE is lower by K
 * standard errors).  SMOOTHCV_SEED (1000) is the first forest's seed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "rf.h"
#include "rng.h"

#define REPS 5
#define FOLDS 5

struct spec {
	unsigned kinds;
	int autoleaf;
	int targets;		/* ":t": no residuals' forest */
	int pair;		/* ":V": both forests, their mean */
	int lower;		/* ":P": both forests, the lower OOB MSE */
	double rule_se;		/* ":R=K": random cuts too, kept when
				   their OOB MSE is lower by K standard
				   errors; NaN: not tried */
	struct rf_params prm;
};

static void
parse_spec(const char *s, struct spec *sp)
{
	char buf[256], *tok, *save = buf;
	int k, split = -1, smooth;

	rf_params_default(&sp->prm);
	sp->prm.importance = 0;
	sp->kinds = 0;
	sp->autoleaf = 0;
	sp->targets = 0;
	sp->pair = 0;
	sp->lower = 0;
	sp->rule_se = NAN;
	snprintf(buf, sizeof(buf), "%s", s);
	tok = strtok(save, ":");
	smooth = strcmp(tok, "smooth") == 0;
	if (strcmp(tok, "plain") == 0)
		sp->kinds = 0;
	else if (smooth) {
		sp->kinds = 1u << RF_SMOOTH_LINEAR | 1u << RF_SMOOTH_QUADRATIC;
		sp->prm.ntrees = RF_SMOOTH_TREES;	/* the maps are small */
	}
	else if ((k = rf_smooth_kind(tok)) > 0)
		sp->kinds = 1u << k;
	else
		die("bad spec %s", s);
	while ((tok = strtok(NULL, ":")) != NULL) {
		if (strncmp(tok, "l=", 2) == 0)
			sp->prm.minleaf = (size_t)atol(tok + 2);
		else if (strncmp(tok, "f=", 2) == 0) {
			sp->prm.sample_fraction = atof(tok + 2);
			sp->prm.replace = 0;
		} else if (strncmp(tok, "n=", 2) == 0)
			sp->prm.ntrees = (size_t)atol(tok + 2);
		else if (strncmp(tok, "m=", 2) == 0)
			sp->prm.mtry = (size_t)atol(tok + 2);
		else if (strcmp(tok, "L") == 0)
			sp->autoleaf = 1;
		else if (strncmp(tok, "R=", 2) == 0)
			sp->rule_se = atof(tok + 2);
		else if (strcmp(tok, "x") == 0)
			split = RF_SPLIT_MIXED;
		else if (strcmp(tok, "r") == 0)
			split = RF_SPLIT_RANDOM;
		else if (strcmp(tok, "b") == 0)
			split = RF_SPLIT_BEST;
		else if (strcmp(tok, "t") == 0)
			sp->targets = 1;
		else if (strcmp(tok, "V") == 0)
			sp->pair = sp->targets = 1;
		else if (strcmp(tok, "P") == 0)
			sp->lower = sp->pair = sp->targets = 1;
		else if (strcmp(tok, "h") == 0)
			sp->prm.honest = 1;
		else
			die("bad spec %s", s);
	}
	/* rf-train --smooth grows the mixed forest unless told otherwise */
	sp->prm.split_rule = split >= 0 ? split : smooth ? RF_SPLIT_MIXED :
	    RF_SPLIT_BEST;
}

/* Whether OOB predictions b beat a by k standard errors of the paired
 * differences of squared errors (k = 0: a lower mean). */
static int
beats(const double *b, const double *a, const double *y, size_t n, double k)
{
	double s = 0, s2 = 0;
	size_t i, c = 0;

	for (i = 0; i < n; i++) {
		double d = (b[i] - y[i]) * (b[i] - y[i]) - (a[i] - y[i]) *
		    (a[i] - y[i]);

		if (!isnan(d)) {
			s += d;
			s2 += d * d;
			c++;
		}
	}
	if (c < 2)
		return 0;
	s /= (double)c;
	s2 = (s2 / (double)c - s * s) / (double)(c - 1);
	return s < 0 && s * s >= k * k * s2;
}

/* The residuals' forest of ":V" (NULL: none, or not asked for). */
static struct rf_model *
second(const struct rf_data *d, const struct spec *sp)
{
	struct rf_params prm = sp->prm;
	struct rf_model *m;
	struct rf_fit ft;

	if (!sp->pair)
		return NULL;
	m = rf_smooth_trend(d, &prm, sp->kinds, &ft);
	rf_fit_free(&ft);
	return m;
}

static struct rf_model *
fit(const struct rf_data *d, const struct spec *sp)
{
	static const size_t leaves[] = { 1, 3, 5, 10 };
	struct rf_model *best = NULL;
	size_t i, nl = sp->autoleaf ? 4 : 1, nr = isnan(sp->rule_se) ? 1 : 2;
	double *oob = malloc(d->n * sizeof(double));
	double *boob = malloc(d->n * sizeof(double));

	for (i = 0; i < nl * nr; i++) {
		struct rf_params prm = sp->prm;
		struct rf_model *m;
		struct rf_fit ft;
		int vs;

		if (sp->autoleaf)
			prm.minleaf = leaves[i % nl];
		if (i >= nl)
			prm.split_rule = RF_SPLIT_RANDOM;
		m = sp->kinds != 0 && !sp->targets ? rf_smooth_train(d, &prm,
		    sp->kinds, NAN, NAN, &ft) : rf_train(d, &prm, &ft);
		memcpy(oob, ft.oob_pred, d->n * sizeof(double));
		rf_fit_free(&ft);
		if (sp->kinds != 0 && sp->targets)
			rf_smooth_choose(m, sp->kinds, NAN, NAN, 1, oob);
		/* a random forest against a best-split one: by rule_se */
		vs = i >= nl && rf_model_params(best)->split_rule ==
		    RF_SPLIT_BEST;
		if (best == NULL || (vs ? beats(oob, boob, d->y, d->n,
		    sp->rule_se) : rf_oob_mse(m) < rf_oob_mse(best))) {
			rf_free(best);
			best = m;
			memcpy(boob, oob, d->n * sizeof(double));
		} else
			rf_free(m);
	}
	free(oob);
	free(boob);
	if (getenv("SMOOTHCV_VERBOSE") != NULL)
		fprintf(stderr, "%s l=%zu pen=%g bw=%g,%g oob=%g\n",
		    rf_smooth_name(rf_model_params(best)->smooth),
		    rf_model_params(best)->minleaf,
		    rf_model_params(best)->penalty,
		    rf_model_params(best)->bandwidth[0],
		    rf_model_params(best)->bandwidth[1], rf_oob_mse(best));
	return best;
}

int
main(int argc, char **argv)
{
	static char xn[] = "n_rpm", pn[] = "pe_kw";
	char *names[2] = { xn, pn };
	double *x = NULL, *y = NULL, a, b, c, *tx, *ty;
	size_t n = 0, i, r, f, s, *perm, *fold;
	FILE *fp, *fo;
	uint64_t seed0 = 1000;

	err_init("smoothcv");
	if (getenv("SMOOTHCV_SEED") != NULL)
		seed0 = strtoull(getenv("SMOOTHCV_SEED"), NULL, 10);
	if (argc < 4)
		die("usage: smoothcv data folds-out spec...");
	if ((fp = fopen(argv[1], "r")) == NULL)
		die("%s: cannot open", argv[1]);
	while (fscanf(fp, "%lf %lf %lf", &a, &b, &c) == 3) {
		x = ereallocarray(x, n + 1, 2 * sizeof(*x));
		y = ereallocarray(y, n + 1, sizeof(*y));
		x[2 * n] = a;
		x[2 * n + 1] = b;
		y[n++] = c;
	}
	fclose(fp);
	perm = ereallocarray(NULL, n, sizeof(*perm));
	fold = ereallocarray(NULL, REPS * n, sizeof(*fold));
	tx = ereallocarray(NULL, n, 2 * sizeof(*tx));
	ty = ereallocarray(NULL, n, sizeof(*ty));
	if ((fo = fopen(argv[2], "w")) == NULL)
		die("%s: cannot open", argv[2]);
	for (r = 0; r < REPS; r++) {
		struct rng g;

		rng_seed(&g, 12345 + r, 0x536d6f6f7468u);
		for (i = 0; i < n; i++)
			perm[i] = i;
		for (i = n; i > 1; i--) {
			size_t j = (size_t)rng_below(&g, i), t = perm[i - 1];

			perm[i - 1] = perm[j];
			perm[j] = t;
		}
		for (i = 0; i < n; i++)
			fold[r * n + perm[i]] = i % FOLDS;
		for (i = 0; i < n; i++)
			fprintf(fo, "%zu %zu %zu\n", i, r, fold[r * n + i]);
	}
	fclose(fo);
	for (s = 3; s < (size_t)argc; s++) {
		struct spec sp;

		parse_spec(argv[s], &sp);
		for (r = 0; r < REPS; r++)
			for (f = 0; f < FOLDS; f++) {
				struct rf_data d;
				struct rf_model *m, *m2;
				size_t k = 0;

				for (i = 0; i < n; i++)
					if (fold[r * n + i] != f) {
						tx[2 * k] = x[2 * i];
						tx[2 * k + 1] = x[2 * i + 1];
						ty[k++] = y[i];
					}
				d.n = k;
				d.p = 2;
				d.x = tx;
				d.y = ty;
				d.names = names;
				d.target = "eta_i";
				sp.prm.seed = seed0 + r * FOLDS + f;
				m = fit(&d, &sp);
				m2 = second(&d, &sp);
				if (sp.lower && m2 != NULL) {
					/* ties to the targets' forest */
					if (rf_oob_mse(m2) < rf_oob_mse(m)) {
						rf_free(m);
						m = m2;
					} else
						rf_free(m2);
					m2 = NULL;
				}
				for (i = 0; i < n; i++)
					if (fold[r * n + i] == f)
						printf("%s,%zu,%zu,%.17g\n",
						    argv[s], r, i, m2 == NULL ?
						    rf_predict(m, x + 2 * i) :
						    0.5 * (rf_predict(m, x +
						    2 * i) + rf_predict(m2, x +
						    2 * i)));
				rf_free(m);
				rf_free(m2);
			}
	}
	free(x);
	free(y);
	free(perm);
	free(fold);
	free(tx);
	free(ty);
	return 0;
}
