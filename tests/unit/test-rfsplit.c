/* test-rfsplit: random split points and honest trees (lib/forest/rftrain.c). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "rf.h"
#include "rfint.h"
#include "rng.h"
#include "rfoob.h"
#include "unit.h"

/* A small data set of two inputs: y = sin(a) + b^2 / 50 + noise. */
struct ds {
	size_t n;
	double *x, *y;
	char *names[2];
	struct rf_data d;
};

static void make_ds(struct ds *s, size_t n, uint64_t seed);
static void free_ds(struct ds *s);
static unsigned char *slurp(const char *path, size_t *len);
static int same_file(const struct rf_model *a, const struct rf_model *b);
static size_t mismatches(const struct rf_model *a, const struct rf_model *b,
    const struct ds *s);
static int midpoint(const struct rf_model *m, size_t f, double v);
static void test_random_reproduce(void);
static void test_random_cuts(void);
static void test_threads(void);
static void test_mixed(void);
static void test_roundtrip(void);
static void test_honest_halves(void);
static void test_honest_oob(void);

static void
make_ds(struct ds *s, size_t n, uint64_t seed)
{
	static char na[] = "a", nb[] = "b";
	struct rng r;
	size_t i;

	rng_seed(&r, seed, 0);
	s->n = n;
	s->x = malloc(2 * n * sizeof(double));
	s->y = malloc(n * sizeof(double));
	for (i = 0; i < n; i++) {
		s->x[2 * i] = rng_uniform(&r) * 10;
		s->x[2 * i + 1] = rng_uniform(&r) * 10;
		s->y[i] = sin(s->x[2 * i]) + s->x[2 * i + 1] *
		    s->x[2 * i + 1] / 50 + 0.05 * rng_normal(&r);
	}
	s->names[0] = na;
	s->names[1] = nb;
	s->d = (struct rf_data){ n, 2, s->x, s->y, s->names, "y" };
}

static void
free_ds(struct ds *s)
{
	free(s->x);
	free(s->y);
}

static unsigned char *
slurp(const char *path, size_t *len)
{
	FILE *fp = fopen(path, "rb");
	unsigned char *b = malloc(1 << 24);

	*len = fp != NULL ? fread(b, 1, 1 << 24, fp) : 0;
	if (fp != NULL)
		fclose(fp);
	return b;
}

/* Whether the two models' files are byte for byte the same. */
static int
same_file(const struct rf_model *a, const struct rf_model *b)
{
	char p1[] = "/tmp/test-rfsplit-a.rf", p2[] = "/tmp/test-rfsplit-b.rf";
	unsigned char *b1, *b2;
	size_t l1, l2;
	int same;

	rf_save(a, p1);
	rf_save(b, p2);
	b1 = slurp(p1, &l1);
	b2 = slurp(p2, &l2);
	same = l1 > 0 && l1 == l2 && memcmp(b1, b2, l1) == 0;
	free(b1);
	free(b2);
	remove(p1);
	remove(p2);
	return same;
}

/* Rows (the training rows, shifted off them) where a and b differ. */
static size_t
mismatches(const struct rf_model *a, const struct rf_model *b,
    const struct ds *s)
{
	size_t i, bad = 0;

	for (i = 0; i < s->n; i++) {
		double x[2] = { s->x[2 * i] + 0.013, s->x[2 * i + 1] - 0.021 };

		bad += rf_predict(a, s->x + 2 * i) != rf_predict(b,
		    s->x + 2 * i);
		bad += rf_predict(a, x) != rf_predict(b, x);
	}
	return bad;
}

/* Whether v is the threshold of the best rule between two training
 * values of input f (rf_midpoint of any pair). */
static int
midpoint(const struct rf_model *m, size_t f, double v)
{
	size_t a, b;

	for (a = 0; a < m->nvals[f]; a++)
		for (b = a + 1; b < m->nvals[f]; b++)
			if (v == rf_midpoint(m->vals[f][a], m->vals[f][b]))
				return 1;
	return 0;
}

/* One tree of random cuts, every row once, minleaf 1: the training
 * targets come back exactly, and the tree is full. */
static void
test_random_reproduce(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *m;
	size_t i, bad = 0;

	make_ds(&s, 300, 7);
	rf_params_default(&prm);
	prm.ntrees = 1;
	prm.replace = 0;
	prm.split_rule = RF_SPLIT_RANDOM;
	m = rf_train(&s.d, &prm, NULL);
	for (i = 0; i < s.n; i++)
		bad += rf_predict(m, s.x + 2 * i) != s.y[i];
	CHECK(bad == 0, "one tree of random cuts reproduces the targets");
	CHECK(rf_nnodes(m) == 2 * s.n - 1, "a full random tree has 2n-1 nodes");
	rf_free(m);
	free_ds(&s);
}

/* Random cuts fall anywhere between the node's values, so not where the
 * best rule cuts: no threshold is the midpoint of two training values
 * (almost surely), every one inside the input's range. */
static void
test_random_cuts(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *m;
	size_t t, i, mid = 0, out = 0, splits = 0;

	make_ds(&s, 120, 3);
	rf_params_default(&prm);
	prm.ntrees = 10;
	prm.split_rule = RF_SPLIT_RANDOM;
	m = rf_train(&s.d, &prm, NULL);
	for (t = 0; t < rf_ntrees(m); t++)
		for (i = 0; i < m->tree[t].nnodes; i++) {
			const struct rf_node *nd = m->tree[t].node + i;
			size_t f;

			if (nd->feat < 0)
				continue;
			f = (size_t)nd->feat;
			splits++;
			out += !(nd->v >= m->xmin[f] && nd->v < m->xmax[f]);
			mid += midpoint(m, f, nd->v);
		}
	CHECK(splits > 0 && out == 0 && mid == 0,
	    "random cuts lie inside the range, not on midpoints");
	rf_free(m);
	free_ds(&s);
}

/* The forests of the new rules: split rule, honesty, name. */
static const struct rule {
	int split, honest;
	const char *name;
} rules[] = {
	{ RF_SPLIT_RANDOM, 0, "random cuts" },
	{ RF_SPLIT_MIXED, 0, "mixed cuts" },
	{ RF_SPLIT_BEST, 1, "honest trees" },
	{ RF_SPLIT_RANDOM, 1, "honest random trees" },
};
#define NRULES (sizeof(rules) / sizeof(rules[0]))

/* CHECK with the rule's name before the message. */
static void
check_rule(int cond, const struct rule *r, const char *what)
{
	char name[128];

	snprintf(name, sizeof(name), "%s: %s", r->name, what);
	CHECK(cond, name);
}

/* The same model file with 1 and 2 threads, for each new rule. */
static void
test_threads(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *a, *b;
	size_t k;

	make_ds(&s, 200, 9);
	for (k = 0; k < NRULES; k++) {
		rf_params_default(&prm);
		prm.ntrees = 12;
		prm.split_rule = rules[k].split;
		prm.honest = rules[k].honest;
		a = rf_train(&s.d, &prm, NULL);
		prm.nthreads = 2;
		b = rf_train(&s.d, &prm, NULL);
		check_rule(same_file(a, b), rules + k, "the same model with 1 "
		    "and 2 threads");
		rf_free(a);
		rf_free(b);
	}
	free_ds(&s);
}

/* A mixed forest: the even trees cut at midpoints (as the best rule
 * does), the odd ones never. */
static void
test_mixed(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *m;
	size_t t, i, bad = 0;

	make_ds(&s, 100, 4);
	rf_params_default(&prm);
	prm.ntrees = 6;
	prm.split_rule = RF_SPLIT_MIXED;
	m = rf_train(&s.d, &prm, NULL);
	for (t = 0; t < rf_ntrees(m); t++)
		for (i = 0; i < m->tree[t].nnodes; i++) {
			const struct rf_node *nd = m->tree[t].node + i;
			size_t f;
			int mid = 0;

			if (nd->feat < 0)
				continue;
			f = (size_t)nd->feat;
			mid = midpoint(m, f, nd->v);
			bad += mid != (t % 2 == 0);
		}
	CHECK(bad == 0, "mixed cuts: midpoints in even trees only");
	rf_free(m);
	free_ds(&s);
}

/* Saved and loaded (version 6), the forests predict bit for bit as in
 * memory, the compiled table too, and say what they are. */
static void
test_roundtrip(void)
{
	char path[] = "/tmp/test-rfsplit-rt.rf", line[32] = "";
	struct ds s;
	struct rf_params prm;
	struct rf_model *m, *l;
	FILE *fp;
	size_t k;

	make_ds(&s, 150, 13);
	for (k = 0; k < NRULES; k++) {
		rf_params_default(&prm);
		prm.ntrees = 15;
		prm.minleaf = 2;
		prm.split_rule = rules[k].split;
		prm.honest = rules[k].honest;
		m = rf_train(&s.d, &prm, NULL);
		rf_save(m, path);
		l = rf_load(path);
		fp = fopen(path, "rb");
		if (fp == NULL || fgets(line, sizeof(line), fp) == NULL)
			line[0] = '\0';
		if (fp != NULL)
			fclose(fp);
		check_rule(strcmp(line, "mvem-rf-model 6\n") == 0 &&
		    rf_model_params(l)->split_rule == prm.split_rule &&
		    rf_model_params(l)->honest == prm.honest &&
		    rf_nnodes(l) == rf_nnodes(m), rules + k, "version 6, the "
		    "rule survives the file");
		check_rule(mismatches(m, l, &s) == 0, rules + k, "load, "
		    "predict = predict in memory");
		rf_compile(l, RF_COMPILE_BYTES);
		check_rule(rf_compiled_bytes(l) > 0 && mismatches(m, l, &s) ==
		    0, rules + k, "the compiled table = the walk");
		rf_free(m);
		rf_free(l);
		remove(path);
	}
	free_ds(&s);
}

/* rf_honest_split: the drawn rows in two disjoint halves, the estimation
 * half floor(k / 2) of the k distinct rows, counts kept. */
static void
test_honest_halves(void)
{
	uint32_t cnt[50], orig[50], est[50], perm[50];
	size_t i, k = 0, h = 0, bad = 0;
	struct rng r;

	rng_seed(&r, 5, 1);
	rf_bootstrap(cnt, perm, 50, 50, 1, &r);
	memcpy(orig, cnt, sizeof(cnt));
	rf_honest_split(cnt, est, perm, 50, &r);
	for (i = 0; i < 50; i++) {
		k += orig[i] > 0;
		h += est[i] > 0;
		bad += (cnt[i] > 0 && est[i] > 0) || cnt[i] + est[i] != orig[i];
	}
	CHECK(bad == 0 && h == k / 2, "honest halves: disjoint, floor(k/2) "
	    "estimate, counts kept");
	memset(cnt, 0, sizeof(cnt));
	cnt[7] = 3;
	rf_honest_split(cnt, est, perm, 50, &r);
	CHECK(cnt[7] == 3 && est[7] == 3, "honest halves of one row: the "
	    "same row");
}

/*
 * Honest trees: each leaf lists only estimation rows (never a row the
 * splits saw, unless the tree drew one row), OOB predictions are the
 * mean of the trees that drew the row in neither half, and the
 * training predictions equal the forest's.
 */
static void
test_honest_oob(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_fit fit;
	struct rf_model *m;
	size_t i, t, k, n = 160, badpred = 0, badleaf = 0, oob = 0;
	uint32_t *cnt = malloc(n * sizeof(*cnt)), *est = malloc(n *
	    sizeof(*est)), *perm = malloc(n * sizeof(*perm));
	double *h = malloc(n * sizeof(*h));

	make_ds(&s, n, 21);
	rf_params_default(&prm);
	prm.ntrees = 20;
	prm.honest = 1;
	prm.keep_inbag = 1;
	m = rf_train(&s.d, &prm, &fit);
	for (t = 0; t < prm.ntrees; t++) {
		struct rng r;

		rng_seed(&r, prm.seed, t);
		rf_tree_draw(&prm, n, cnt, est, perm, &r);
		for (k = 0; k < m->tree[t].nleaf; k++) {
			const struct rf_leafrow *lr = m->tree[t].leaf + k;

			badleaf += est[lr->row] == 0 || cnt[lr->row] != 0 ||
			    lr->count != est[lr->row];
		}
		for (i = 0; i < n; i++)
			badleaf += (cnt[i] + est[i]) != fit.inbag[t * n + i];
	}
	CHECK(badleaf == 0, "honest leaves list the estimation half only");
	for (i = 0; i < n; i++) {
		uint32_t c;
		double mean = oob_mean(m, fit.inbag, prm.ntrees, n, i,
		    s.x + i * 2, &c);

		oob += c > 0;
		badpred += c == 0 ? !isnan(fit.oob_pred[i]) :
		    mean != fit.oob_pred[i];
	}
	CHECK(badpred == 0 && oob == fit.oob_n && oob > n / 2 &&
	    !isnan(fit.oob_mse), "honest OOB = mean of the trees that drew "
	    "the row in neither half");
	rf_predict_rows(m, s.x, n, h);
	CHECK(memcmp(h, fit.train_pred, n * sizeof(*h)) == 0,
	    "honest training predictions = rf_predict_rows");
	rf_fit_free(&fit);
	rf_free(m);
	free_ds(&s);
	free(cnt);
	free(est);
	free(perm);
	free(h);
}

int
main(void)
{
	err_init("test-rfsplit");
	test_random_reproduce();
	test_random_cuts();
	test_threads();
	test_mixed();
	test_roundtrip();
	test_honest_halves();
	test_honest_oob();
	return unit_done();
}
