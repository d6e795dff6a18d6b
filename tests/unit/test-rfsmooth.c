/* test-rfsmooth: the smooth forests' invariants (lib/forest/rfsmooth.c,
 * rftrend.c). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "rf.h"
#include "rfint.h"
#include "rng.h"
#include "num.h"
#include "unit.h"

#define ALL (1u << RF_SMOOTH_LINEAR | 1u << RF_SMOOTH_QUADRATIC | \
	1u << RF_SMOOTH_LEAF)

/* n rows of two inputs on a map-like box; y linear in them (shape 1),
 * curved with noise (0), or a steep quadratic with a ripple and noise
 * (2). */
struct map {
	size_t n;
	double *x, *y;
	char *names[2];
	struct rf_data d;
};

static void
make_map(struct map *s, size_t n, int shape, uint64_t seed)
{
	static char a[] = "n_rpm", b[] = "pe_kw";
	struct rng r;
	size_t i;

	rng_seed(&r, seed, 7);
	s->n = n;
	s->x = malloc(2 * n * sizeof(double));
	s->y = malloc(n * sizeof(double));
	for (i = 0; i < n; i++) {
		double u = 600 + 1400 * rng_uniform(&r);
		double v = 10 + 300 * rng_uniform(&r);

		s->x[2 * i] = u;
		s->x[2 * i + 1] = v;
		double zu = (u - 600) / 1400, zv = (v - 10) / 300;

		s->y[i] = shape == 1 ? 0.3 + 2e-5 * u - 1e-4 * v :
		    shape == 0 ? 0.45 + 0.05 * sin(u / 400) * cos(v / 150) +
		    0.002 * rng_normal(&r) :
		    0.2 + 0.3 * zv - 0.2 * zv * zv - 0.1 * (zu - 0.6) *
		    (zu - 0.6) + 0.004 * sin(9 * zu) + 0.002 * rng_normal(&r);
	}
	s->names[0] = a;
	s->names[1] = b;
	s->d.n = n;
	s->d.p = 2;
	s->d.x = s->x;
	s->d.y = s->y;
	s->d.names = s->names;
	s->d.target = "eta_i";
}

static void
free_map(struct map *s)
{
	free(s->x);
	free(s->y);
}

/* Largest relative difference of two models' predictions at n points. */
static double
worst(const struct rf_model *a, const struct rf_model *b, const double *x,
    size_t n)
{
	double w = 0;
	size_t i;

	for (i = 0; i < n; i++) {
		double u = rf_predict(a, x + 2 * i), v = rf_predict(b, x + 2 * i);
		double d = fabs(u - v) / fabs(v);

		w = d > w || isnan(d) ? d : w;
	}
	return w;
}

/* The largest relative error of m against an exactly linear target at
 * the training rows. */
static double
linear_error(const struct rf_model *m, const struct map *s)
{
	double w = 0;
	size_t i;

	for (i = 0; i < s->n; i++) {
		double d = fabs(rf_predict(m, s->x + 2 * i) - s->y[i]) / s->y[i];

		w = d > w || isnan(d) ? d : w;
	}
	return w;
}

/* A forest of one tree with linear leaves (every row once, leaves of at
 * least 10 rows), and a local linear forest, both unpenalised,
 * reproduce an exactly linear target. */
static void
test_linear_target(void)
{
	struct map s;
	struct rf_params prm;
	struct rf_model *m;

	make_map(&s, 200, 1, 1);
	rf_params_default(&prm);
	prm.ntrees = 1;
	prm.minleaf = 10;
	prm.leaf_rows = 1;
	prm.replace = 0;
	prm.mtry = 2;
	prm.importance = 0;
	m = rf_train(&s.d, &prm, NULL);
	CHECK(linear_error(m, &s) > 1e-3, "one constant-leaf tree misses a "
	    "linear target");
	rf_smooth_choose(m, 1u << RF_SMOOTH_LEAF, 0, 0, 1, NULL);
	CHECK(linear_error(m, &s) < 1e-12, "one tree with linear leaves "
	    "reproduces a linear target");
	rf_free(m);
	rf_params_default(&prm);
	prm.importance = 0;
	m = rf_train(&s.d, &prm, NULL);
	rf_smooth_choose(m, 1u << RF_SMOOTH_LINEAR, 0, 0, 1, NULL);
	CHECK(linear_error(m, &s) < 1e-12, "a local linear forest "
	    "reproduces a linear target");
	rf_free(m);
	free_map(&s);
}

/* An infinite penalty leaves the intercept alone: the plain forest, to
 * rounding, for every kind. */
static void
test_infinite_penalty(void)
{
	struct map s;
	struct rf_params prm;
	struct rf_model *plain, *m;
	int kind, bad = 0;

	make_map(&s, 150, 0, 2);
	rf_params_default(&prm);
	prm.importance = 0;
	plain = rf_train(&s.d, &prm, NULL);
	for (kind = RF_SMOOTH_LINEAR; kind <= RF_SMOOTH_LEAF; kind++) {
		m = rf_train(&s.d, &prm, NULL);
		rf_smooth_choose(m, 1u << kind, HUGE_VAL, HUGE_VAL, 1, NULL);
		bad += worst(m, plain, s.x, s.n) > 1e-13;
		bad += !(fabs(rf_oob_mse(m) - rf_oob_mse(plain)) <=
		    1e-12 * rf_oob_mse(plain));
		rf_free(m);
	}
	CHECK(bad == 0, "penalty infinity = the plain forest (predictions "
	    "and OOB error)");
	rf_free(plain);
	free_map(&s);
}

/* The OOB choice and its OOB predictions are the same for 1 and 3
 * threads; a finite penalty wins on a curved map. */
static void
test_choice_threads(void)
{
	struct map s;
	struct rf_params prm;
	struct rf_model *a, *b;
	double *oa, *ob;

	make_map(&s, 120, 0, 3);
	rf_params_default(&prm);
	prm.importance = 0;
	oa = malloc(s.n * sizeof(double));
	ob = malloc(s.n * sizeof(double));
	a = rf_train(&s.d, &prm, NULL);
	prm.nthreads = 3;
	b = rf_train(&s.d, &prm, NULL);
	rf_smooth_choose(a, ALL, NUM_NAN, NUM_NAN, 1, oa);
	rf_smooth_choose(b, ALL, NUM_NAN, NUM_NAN, 3, ob);
	CHECK(rf_model_params(a)->smooth == rf_model_params(b)->smooth &&
	    rf_model_params(a)->penalty == rf_model_params(b)->penalty &&
	    memcmp(rf_model_params(a)->bandwidth, rf_model_params(b)->
	    bandwidth, sizeof(rf_model_params(a)->bandwidth)) == 0 &&
	    rf_oob_mse(a) == rf_oob_mse(b) &&
	    memcmp(oa, ob, s.n * sizeof(double)) == 0,
	    "OOB choice identical for -j 1 and -j 3");
	CHECK(rf_model_params(a)->smooth != RF_SMOOTH_NONE &&
	    !isinf(rf_model_params(a)->penalty), "a curved map chooses a "
	    "finite penalty");
	rf_free(a);
	rf_free(b);
	free(oa);
	free(ob);
	free_map(&s);
}

/* A smooth forest survives its file (version 3), reports an empty cell
 * box, and predicts rows as it predicts one; a plain forest is still
 * written as version 2. */
static void
test_file(void)
{
	struct map s;
	struct rf_params prm;
	struct rf_model *m, *l;
	char path[] = "/tmp/test-rfsmooth.rf", line[32] = "";
	double lo[2], hi[2], *h;
	size_t i, bad = 0;
	FILE *fp;

	make_map(&s, 100, 0, 4);
	rf_params_default(&prm);
	prm.importance = 0;
	m = rf_train(&s.d, &prm, NULL);
	rf_save(m, path);
	fp = fopen(path, "r");
	CHECK(fp != NULL && fgets(line, sizeof(line), fp) != NULL &&
	    strcmp(line, "mvem-rf-model 6\n") == 0, "a plain forest is "
	    "written as version 6");
	if (fp != NULL)
		fclose(fp);
	rf_smooth_choose(m, 1u << RF_SMOOTH_QUADRATIC, NUM_NAN, NUM_NAN, 1, NULL);
	rf_save(m, path);
	l = rf_load(path);
	CHECK(worst(l, m, s.x, s.n) == 0 && rf_model_params(l)->smooth ==
	    RF_SMOOTH_QUADRATIC && rf_model_params(l)->penalty ==
	    rf_model_params(m)->penalty && rf_oob_mse(l) == rf_oob_mse(m),
	    "a smooth forest survives its file");
	rf_compile(l, 0);
	rf_build_cuts(l);
	CHECK(rf_predict_box(l, s.x, lo, hi) == rf_predict(l, s.x) &&
	    isnan(lo[0]) && isnan(hi[1]), "a smooth forest's box is empty");
	h = malloc(s.n * sizeof(double));
	rf_predict_rows_mt(l, s.x, s.n, h, 2);
	for (i = 0; i < s.n; i++)
		bad += h[i] != rf_predict(l, s.x + 2 * i);
	CHECK(bad == 0, "rows on 2 threads = rf_predict row by row");
	free(h);
	remove(path);
	rf_free(m);
	rf_free(l);
	free_map(&s);
}

/* On a step the leaves' means are right and every slope is wrong: the
 * choice keeps the plain forest, untouched. */
/* A compiled forest on three inputs (the table's third loop): 40 rows, 5 trees
 * of leaves of 3, a local quadratic forest; 0 when every prediction of
 * the table is the walk's. */
static size_t
table3(void)
{
	static char na[] = "a", nb[] = "b", nc[] = "c";
	char *names[3] = { na, nb, nc };
	double x[3 * 40], y[40], q[3 * 500], w[500];
	struct rf_data d = { 40, 3, x, y, names, "y" };
	struct rf_params prm;
	struct rf_model *m;
	struct rng r;
	size_t i, f, bad = 0;

	rng_seed(&r, 11, 1);
	for (i = 0; i < 40; i++) {
		for (f = 0; f < 3; f++)
			x[3 * i + f] = rng_uniform(&r);
		y[i] = sin(3 * x[3 * i]) + x[3 * i + 1] * x[3 * i + 1] -
		    x[3 * i + 2] * x[3 * i];
	}
	for (i = 0; i < 3 * 500; i++)
		q[i] = -0.1 + 1.2 * rng_uniform(&r);
	rf_params_default(&prm);
	prm.importance = 0;
	prm.ntrees = 5;
	prm.minleaf = 3;
	m = rf_train(&d, &prm, NULL);
	rf_smooth_set(m, RF_SMOOTH_QUADRATIC, 0.01, 1, NULL);
	for (i = 0; i < 500; i++)
		w[i] = rf_predict(m, q + 3 * i);
	bad += rf_compile(m, RF_COMPILE_BYTES) != 1;
	for (i = 0; i < 500; i++)
		bad += memcmp(w + i, &(double){ rf_predict(m, q + 3 * i) },
		    sizeof(*w)) != 0;
	rf_free(m);
	return bad;
}

/* Bit for bit equal predictions of m at points on and around its
 * thresholds and past its ranges, a grid of g x g: 0 when all are. */
static size_t
mismatch(const struct rf_model *m, const double *want, size_t g)
{
	size_t i, j, bad = 0;

	for (i = 0; i < g; i++)
		for (j = 0; j < g; j++) {
			double x[2] = { 500 + 1600.0 * (double)i / (double)(g - 1),
			    0 + 330.0 * (double)j / (double)(g - 1) };
			double v = rf_predict(m, x);

			bad += memcmp(&v, want + i * g + j, sizeof(v)) != 0;
		}
	return bad;
}

/* The walk's predictions on mismatch's grid into v. */
static void
walk_grid(struct rf_model *m, double *v, size_t g)
{
	size_t i, j;

	rf_compile(m, 0);
	for (i = 0; i < g; i++)
		for (j = 0; j < g; j++) {
			double x[2] = { 500 + 1600.0 * (double)i / (double)(g - 1),
			    0 + 330.0 * (double)j / (double)(g - 1) };

			v[i * g + j] = rf_predict(m, x);
		}
}

/* A local linear or quadratic forest compiles (its leaves' moment sums
 * are constant on a cell), and its table equals the walk bit for bit,
 * also at the thresholds themselves and on 1 and 2 threads; the table
 * survives its file; kernel-smoothed and leaf-linear forests are
 * refused with their reason; the mixed split's random thresholds make
 * a table too large for a small budget. */
static void
test_table(void)
{
	static const int kind[2] = { RF_SMOOTH_LINEAR, RF_SMOOTH_QUADRATIC };
	struct map s;
	struct rf_params prm;
	struct rf_model *m;
	double bw[2] = { 0, 0.02 }, *w = malloc(41 * 41 * sizeof(double));
	double *r1 = malloc(100 * sizeof(double)), *r2 = malloc(100 *
	    sizeof(double));
	size_t k, i, bad = 0, thr = 0, rows = 0;
	int ok = 1;

	make_map(&s, 120, 2, 9);
	rf_params_default(&prm);
	prm.importance = 0;
	prm.ntrees = 30;
	for (k = 0; k < 2; k++) {
		m = rf_train(&s.d, &prm, NULL);
		rf_smooth_set(m, kind[k], 0.01, 1, NULL);
		walk_grid(m, w, 41);
		ok = ok && rf_compile(m, RF_COMPILE_BYTES) == 1 &&
		    rf_compiled_bytes(m) > 0 && m->table->rec ==
		    m->mom->nrec;
		bad += mismatch(m, w, 41);
		/* every threshold of the first tree, and next to it */
		for (i = 0; i < m->tree[0].nnodes; i++) {
			const struct rf_node *nd = m->tree[0].node + i;
			double x[2] = { 1200, 150 }, a, b;

			if (nd->feat < 0)
				continue;
			x[nd->feat] = nd->v;
			a = rf_predict(m, x);
			x[nd->feat] = nextafter(nd->v, HUGE_VAL);
			b = rf_predict(m, x);
			rf_compile(m, 0);
			x[nd->feat] = nd->v;
			thr += memcmp(&a, &(double){ rf_predict(m, x) },
			    sizeof(a)) != 0;
			x[nd->feat] = nextafter(nd->v, HUGE_VAL);
			thr += memcmp(&b, &(double){ rf_predict(m, x) },
			    sizeof(b)) != 0;
			rf_compile(m, RF_COMPILE_BYTES);
		}
		rf_predict_rows_mt(m, s.x, 100, r1, 1);
		rf_predict_rows_mt(m, s.x, 100, r2, 2);
		rows += memcmp(r1, r2, 100 * sizeof(*r1)) != 0;
		rf_compile(m, 0);
		rf_predict_rows_mt(m, s.x, 100, r2, 2);
		rows += memcmp(r1, r2, 100 * sizeof(*r1)) != 0;
		rf_free(m);
	}
	CHECK(ok && bad == 0 && thr == 0 && rows == 0 && table3() == 0,
	    "a local linear and a local quadratic forest's table = the walk, "
	    "bit for bit (two and three inputs)");
	m = rf_train(&s.d, &prm, NULL);
	rf_smooth_set(m, RF_SMOOTH_LINEAR, 0, 0, bw);
	ok = rf_compile(m, RF_COMPILE_BYTES) == 0 &&
	    rf_compile_for(m, RF_COMPILE_BYTES, 1000000) == -1 &&
	    strstr(rf_compile_refusal(m), "kernel") != NULL;
	rf_free(m);
	m = rf_train(&s.d, &prm, NULL);
	rf_smooth_set(m, RF_SMOOTH_LEAF, 0, 0, NULL);
	ok = ok && rf_compile(m, RF_COMPILE_BYTES) == 0 &&
	    strstr(rf_compile_refusal(m), "leaf-linear") != NULL;
	rf_free(m);
	prm.split_rule = RF_SPLIT_MIXED;
	m = rf_train(&s.d, &prm, NULL);
	rf_smooth_set(m, RF_SMOOTH_LINEAR, 0, 0, NULL);
	ok = ok && rf_compile_refusal(m) == NULL &&
	    rf_compile(m, (size_t)1 << 16) == 0 && m->table_bytes >
	    (size_t)1 << 16 && rf_compile_for(m, (size_t)1 << 16, 1) == -1;
	rf_free(m);
	CHECK(ok, "kernel and leaf-linear forests are refused with their "
	    "reason, a table too large by its size");
	free(w);
	free(r1);
	free(r2);
	free_map(&s);
}

/* rf_predict_memo on a smooth forest keeps the leaves of the trees the
 * next point stays in, and gives rf_predict's value bit for bit. */
static void
test_smooth_memo(void)
{
	struct map s;
	struct rf_params prm;
	struct rf_model *m;
	struct rf_memo *memo = malloc(sizeof(*memo));
	double lo[2], hi[2];
	size_t i, bad = 0;

	make_map(&s, 120, 2, 10);
	rf_params_default(&prm);
	prm.importance = 0;
	prm.ntrees = 40;
	m = rf_train(&s.d, &prm, NULL);
	rf_smooth_set(m, RF_SMOOTH_QUADRATIC, 0.01, 1, NULL);
	rf_memo_clear(memo);
	for (i = 0; i < 2000; i++) {
		double x[2] = { 900 + 400 * sin(i * 0.01), 150 + 100 *
		    cos(i * 0.013) }, v = rf_predict_memo(m, x, lo, hi, memo);

		bad += memcmp(&v, &(double){ rf_predict(m, x) }, sizeof(v)) !=
		    0 || !isnan(lo[0]) || !isnan(hi[1]);
	}
	CHECK(bad == 0, "a smooth forest's memo = rf_predict, bit for bit");
	rf_free(m);
	free(memo);
	free_map(&s);
}

/* Past RF_COMPILE_MAXDIM inputs the memo's leaf boxes do not fit: the
 * memo must answer as rf_predict (it wrote past its rows before). */
static void
test_smooth_memo_wide(void)
{
	static char a[] = "a", b[] = "b", c[] = "c", e[] = "d";
	char *names[] = { a, b, c, e };
	struct rf_memo *memo = malloc(sizeof(*memo));
	struct rf_params prm;
	struct rf_data d;
	struct rf_model *m;
	struct rng r;
	double *x = malloc(4 * 300 * sizeof(double)), y[300], lo[4], hi[4];
	size_t i, f, bad = 0;

	rng_seed(&r, 12, 7);
	for (i = 0; i < 300; i++) {
		for (f = 0, y[i] = 0; f < 4; f++) {
			x[4 * i + f] = rng_uniform(&r);
			y[i] += (double)(f + 1) * x[4 * i + f] * x[4 * i + f];
		}
	}
	d.n = 300;
	d.p = 4;
	d.x = x;
	d.y = y;
	d.names = names;
	d.target = "y";
	rf_params_default(&prm);
	prm.importance = 0;
	prm.ntrees = 60;
	m = rf_train(&d, &prm, NULL);
	rf_smooth_set(m, RF_SMOOTH_LINEAR, 0.01, 0.01, NULL);
	rf_memo_clear(memo);
	for (i = 0; i < 500; i++) {
		double q[4], v;

		for (f = 0; f < 4; f++)
			q[f] = 0.5 + 0.4 * sin(0.01 * (double)(i * (f + 1)));
		v = rf_predict_memo(m, q, lo, hi, memo);
		bad += memcmp(&v, &(double){ rf_predict(m, q) }, sizeof(v)) != 0;
	}
	CHECK(bad == 0, "a smooth forest of 4 inputs: the memo = rf_predict");
	rf_free(m);
	free(memo);
	free(x);
}

static void
test_step(void)
{
	struct map s;
	struct rf_params prm;
	struct rf_model *m;
	double before, x[2] = { 1000, 100 };
	size_t i;
	int r;

	make_map(&s, 200, 1, 5);
	for (i = 0; i < s.n; i++)
		s.y[i] = s.x[2 * i] > 1300 ? 0.45 : 0.40;
	rf_params_default(&prm);
	prm.importance = 0;
	m = rf_train(&s.d, &prm, NULL);
	before = rf_predict(m, x);
	r = rf_smooth_choose(m, ALL, NUM_NAN, NUM_NAN, 1, NULL);
	CHECK(r == 0 && rf_model_params(m)->smooth == RF_SMOOTH_NONE &&
	    rf_predict(m, x) == before, "a step keeps the plain forest");
	rf_free(m);
	free_map(&s);
}

/* One tree of one split at t, convolved with a Gaussian kernel of sd h:
 * the weighted mean is Phi((t - x) / h) a + (1 - Phi) b (the closed form
 * of Liu et al.); a vanishing kernel gives the walk's weights bit for
 * bit. */
static void
test_kernel_stump(void)
{
	static char xn[] = "x";
	char *names[1] = { xn };
	double x[20], y[20], bw = 0.1, tiny = 1e-300, h = 0.1 * 19, w = 0;
	double walk[20];
	struct rf_params prm;
	struct rf_data d;
	struct rf_model *m;
	size_t i, bad = 0;

	for (i = 0; i < 20; i++) {
		x[i] = (double)i;
		y[i] = i < 10 ? 0.25 : 1.25;
	}
	d.n = 20;
	d.p = 1;
	d.x = x;
	d.y = y;
	d.names = names;
	d.target = "y";
	rf_params_default(&prm);
	prm.ntrees = 1;
	prm.replace = 0;
	prm.mtry = 1;
	prm.importance = 0;
	m = rf_train(&d, &prm, NULL);
	rf_smooth_set(m, RF_SMOOTH_LINEAR, HUGE_VAL, HUGE_VAL, NULL);
	for (i = 0; i < 20; i++)
		walk[i] = rf_predict(m, x + i);
	rf_smooth_set(m, RF_SMOOTH_LINEAR, HUGE_VAL, HUGE_VAL, &bw);
	for (i = 0; i < 20; i++) {
		double q = 0.5 * erfc(-(9.5 - x[i]) / h / sqrt(2.0));
		double e = fabs(rf_predict(m, x + i) - (0.25 * q + 1.25 *
		    (1 - q)));

		w = e > w || isnan(e) ? e : w;
	}
	CHECK(w < 1e-9, "a kernel-smoothed stump is its closed form");
	rf_smooth_set(m, RF_SMOOTH_LINEAR, HUGE_VAL, HUGE_VAL, &tiny);
	for (i = 0; i < 20; i++)
		bad += rf_predict(m, x + i) != walk[i];
	CHECK(bad == 0, "a vanishing kernel is the tree without one");
	rf_free(m);
}

/* A kernel-smoothed forest survives its file as version 4. */
static void
test_kernel_file(void)
{
	struct map s;
	struct rf_params prm;
	struct rf_model *m, *l;
	char path[] = "/tmp/test-rfsmooth-k.rf", line[32] = "";
	double bw[2] = { 0.04, 0.01 };
	FILE *fp;

	make_map(&s, 100, 0, 6);
	rf_params_default(&prm);
	prm.importance = 0;
	m = rf_train(&s.d, &prm, NULL);
	rf_smooth_set(m, RF_SMOOTH_QUADRATIC, 0.01, 1, bw);
	CHECK(rf_kernel(rf_model_params(m), 2), "a bandwidth makes a kernel");
	rf_save(m, path);
	fp = fopen(path, "r");
	CHECK(fp != NULL && fgets(line, sizeof(line), fp) != NULL &&
	    strcmp(line, "mvem-rf-model 6\n") == 0, "a kernel-smoothed "
	    "forest is written as version 6");
	if (fp != NULL)
		fclose(fp);
	l = rf_load(path);
	CHECK(worst(l, m, s.x, s.n) == 0 && rf_model_params(l)->bandwidth[0]
	    == 0.04 && rf_model_params(l)->bandwidth[1] == 0.01,
	    "a kernel-smoothed forest survives its file");
	remove(path);
	rf_free(m);
	rf_free(l);
	free_map(&s);
}

/* Past RF_SMOOTH_KERNEL_ROWS rows the choice tries no kernel. */
static void
test_kernel_limit(void)
{
	struct map s;
	struct rf_params prm;
	struct rf_model *m;

	make_map(&s, RF_SMOOTH_KERNEL_ROWS + 1, 0, 7);
	rf_params_default(&prm);
	prm.importance = 0;
	prm.ntrees = 20;
	m = rf_train(&s.d, &prm, NULL);
	rf_smooth_choose(m, ALL, NUM_NAN, NUM_NAN, 2, NULL);
	CHECK(!rf_kernel(rf_model_params(m), 2), "no kernel past "
	    "RF_SMOOTH_KERNEL_ROWS rows");
	rf_free(m);
	free_map(&s);
}

/* rf_smooth_train of every kind on s, at nthreads, into f (or NULL). */
static struct rf_model *
smooth_train(const struct map *s, int nthreads, double penalty,
    struct rf_fit *f)
{
	struct rf_params prm;

	rf_params_default(&prm);
	prm.importance = 0;
	prm.nthreads = nthreads;
	return rf_smooth_train(&s->d, &prm, ALL, penalty, penalty, f);
}

/* On this steep quadratic (rows of seed 1; on others the targets'
 * forest wins as often, for a local quadratic fit takes the curve
 * too) the trees of the residuals win, the same for 1 and 3 threads and
 * with no fit; their leaves hold the targets (the
 * training predictions are the model's, near the targets); the model
 * survives its file. */
static void
test_trend(void)
{
	struct map s;
	struct rf_model *a, *b, *c, *l;
	struct rf_fit fa, fb;
	char path[] = "/tmp/test-rftrend.rf";
	size_t i, bad = 0;
	double e = 0;

	make_map(&s, 150, 2, 1);
	a = smooth_train(&s, 1, NUM_NAN, &fa);
	b = smooth_train(&s, 3, NUM_NAN, &fb);
	c = smooth_train(&s, 2, NUM_NAN, NULL);
	CHECK(fa.trend == 1 && rf_model_params(a)->smooth != RF_SMOOTH_NONE,
	    "the forest of the residuals wins on a steep quadratic");
	CHECK(fb.trend == fa.trend && fb.oob_mse == fa.oob_mse &&
	    memcmp(fa.oob_pred, fb.oob_pred, s.n * sizeof(double)) == 0 &&
	    worst(a, b, s.x, s.n) == 0 && worst(a, c, s.x, s.n) == 0,
	    "the residuals' choice identical for -j 1, -j 3 and no fit");
	for (i = 0; i < s.n; i++) {
		double d = fabs(fa.train_pred[i] - s.y[i]) / s.y[i];

		bad += fa.train_pred[i] != rf_predict(a, s.x + 2 * i);
		e = d > e ? d : e;
	}
	CHECK(bad == 0 && e < 0.05 && fa.oob_mse == rf_oob_mse(a),
	    "the residuals' forest predicts the targets");
	rf_save(a, path);
	l = rf_load(path);
	CHECK(worst(l, a, s.x, s.n) == 0, "the residuals' forest survives "
	    "its file");
	remove(path);
	rf_free(a);
	rf_free(b);
	rf_free(c);
	rf_free(l);
	rf_fit_free(&fa);
	rf_fit_free(&fb);
	free_map(&s);
}

/* No residuals' forest with a penalty given or past
 * RF_SMOOTH_TREND_ROWS rows. */
static void
test_trend_limits(void)
{
	struct map s;
	struct rf_model *m;
	struct rf_fit f;

	make_map(&s, 150, 2, 5);
	m = smooth_train(&s, 2, 0.01, &f);
	CHECK(f.trend == 0, "no residuals' forest with a penalty given");
	rf_free(m);
	rf_fit_free(&f);
	free_map(&s);
	make_map(&s, RF_SMOOTH_TREND_ROWS + 1, 2, 5);
	m = smooth_train(&s, 2, NUM_NAN, &f);
	CHECK(f.trend == 0, "no residuals' forest past "
	    "RF_SMOOTH_TREND_ROWS rows");
	rf_free(m);
	rf_fit_free(&f);
	free_map(&s);
}

/* The two-standard-error rule on paired squared errors: b beats a when
 * its errors are smaller throughout (by more than their spread), not when
 * they are equal, larger or mixed; b's rows at a stride; NaN rows left
 * out; fewer than two rows never win. */
static void
test_clear_gain(void)
{
	static const double y[6] = { 1, 2, 3, 4, 5, 6 };
	double a[6], b[12], c[6], mixed[6];
	size_t i;

	for (i = 0; i < 6; i++) {
		a[i] = y[i] + 0.5;
		c[i] = b[2 * i] = y[i] + (i % 2 ? 0.1 : -0.1);
		b[2 * i + 1] = a[i];
		mixed[i] = y[i] + (i < 4 ? 0 : 0.6);
	}
	CHECK(rf_clear_gain(b, 2, a, y, 6, 2) == 1 &&
	    rf_clear_gain(a, 1, c, y, 6, 2) == 0,
	    "smaller errors throughout win, larger ones do not");
	CHECK(rf_clear_gain(b + 1, 2, a, y, 6, 0) == 0,
	    "equal errors never win");
	CHECK(rf_clear_gain(mixed, 1, a, y, 6, 2) == 0 &&
	    rf_clear_gain(mixed, 1, a, y, 6, 0) == 1,
	    "mixed errors win on the mean, not by two standard errors");
	a[0] = a[1] = a[2] = a[3] = NUM_NAN;
	CHECK(rf_clear_gain(b, 2, a, y, 6, 2) == 1 &&
	    rf_clear_gain(b, 2, a, y, 5, 2) == 0,
	    "NaN rows left out; one row left never wins");
}

static void
test_names(void)
{
	int k, bad = 0;

	for (k = RF_SMOOTH_NONE; k <= RF_SMOOTH_LEAF; k++)
		bad += rf_smooth_kind(rf_smooth_name(k)) != k;
	CHECK(bad == 0 && rf_smooth_kind("cubic") == -1, "kind names round "
	    "trip");
}

int
main(void)
{
	err_init("test-rfsmooth");
	test_linear_target();
	test_infinite_penalty();
	test_choice_threads();
	test_file();
	test_step();
	test_table();
	test_smooth_memo();
	test_smooth_memo_wide();
	test_kernel_stump();
	test_kernel_file();
	test_kernel_limit();
	test_trend();
	test_trend_limits();
	test_clear_gain();
	test_names();
	return unit_done();
}
