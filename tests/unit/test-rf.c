/* test-rf: the forest's invariants; with arguments, a model-damaging helper. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "num.h"
#include "rf.h"
#include "rfcli.h"
#include "rfint.h"
#include "rng.h"
#include "rfoob.h"
#include "unit.h"

/* A small data set with distinct inputs. */
struct ds {
	size_t n, p;
	double *x, *y;
	char *names[3];
	struct rf_data d;
};

static void make_ds(struct ds *s, size_t n, size_t p, uint64_t seed,
    int constant);
static void free_ds(struct ds *s);
static void test_reproduce(void);
static void test_root_split(void);
static void test_constant(void);
static void test_oob(void);
static void test_threads(void);
static void test_roundtrip(void);
static void test_compiled(void);
static void test_box_memo(void);
static void test_compile_once(void);
static size_t predict_file(struct rf_model *m, const char *path);
static void test_quantiles(void);
static void test_envelope(void);
static void test_leaf_rules(void);
static unsigned char *slurp(const char *path, size_t *len);
static size_t skip_varint(const unsigned char *b, size_t pos,
    unsigned long *v);
static int damage(int argc, char **argv);

static void
make_ds(struct ds *s, size_t n, size_t p, uint64_t seed, int constant)
{
	static char na[] = "a", nb[] = "b", nc[] = "c";
	struct rng r;
	size_t i, j;

	rng_seed(&r, seed, 0);
	s->n = n;
	s->p = p;
	s->x = malloc(n * p * sizeof(double));
	s->y = malloc(n * sizeof(double));
	for (i = 0; i < n; i++) {
		double v = 0;

		for (j = 0; j < p; j++) {
			s->x[i * p + j] = rng_uniform(&r) * 10 + (double)j;
			v += sin(s->x[i * p + j] * (double)(j + 1));
		}
		s->y[i] = constant ? 0.1 : v + 0.1 * rng_normal(&r);
	}
	s->names[0] = na;
	s->names[1] = nb;
	s->names[2] = nc;
	s->d.n = n;
	s->d.p = p;
	s->d.x = s->x;
	s->d.y = s->y;
	s->d.names = s->names;
	s->d.target = "y";
}

static void
free_ds(struct ds *s)
{
	free(s->x);
	free(s->y);
}

/* One tree, every row once, all features, minleaf 1: the training
 * targets come back exactly. */
static void
test_reproduce(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *m;
	size_t i, bad = 0;
	int norm;

	for (norm = 0; norm <= 1; norm++) {
		make_ds(&s, 300, 3, 7, 0);
		rf_params_default(&prm);
		prm.ntrees = 1;
		prm.replace = 0;
		prm.mtry = 3;
		prm.normalize = norm;
		m = rf_train(&s.d, &prm, NULL);
		rf_compile(m, 0);
		for (i = 0, bad = 0; i < s.n; i++)
			bad += rf_predict(m, s.x + i * 3) != s.y[i];
		CHECK(bad == 0, norm ? "one tree reproduces the targets "
		    "(normalised)" : "one tree reproduces the targets");
		CHECK(rf_nnodes(m) == 2 * s.n - 1, "a full tree has 2n-1 nodes");
		rf_free(m);
		free_ds(&s);
	}
}

/* The root split is the minimum of Eq. 2 over every feature and every
 * position between distinct values (brute force, exact sums). */
static void
test_root_split(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *m;
	size_t f, i, j, n = 200, bestf = 0;
	double best = NUM_INF, bthr = 0, thr;
	long feat;

	make_ds(&s, n, 3, 11, 0);
	for (f = 0; f < 3; f++)
		for (i = 0; i < n; i++) {
			double t = s.x[i * 3 + f], sl = 0, sr = 0, ml, mr;
			double el = 0, er = 0;
			size_t nl = 0, nr = 0;

			for (j = 0; j < n; j++) {
				if (s.x[j * 3 + f] <= t)
					sl += s.y[j], nl++;
				else
					sr += s.y[j], nr++;
			}
			if (nl == 0 || nr == 0)
				continue;
			ml = sl / (double)nl;
			mr = sr / (double)nr;
			for (j = 0; j < n; j++) {
				double d = s.x[j * 3 + f] <= t ? s.y[j] - ml :
				    s.y[j] - mr;

				if (s.x[j * 3 + f] <= t)
					el += d * d;
				else
					er += d * d;
			}
			if (el + er < best) {
				best = el + er;
				bestf = f;
				bthr = t;
			}
		}
	rf_params_default(&prm);
	prm.ntrees = 1;
	prm.replace = 0;
	prm.mtry = 3;
	m = rf_train(&s.d, &prm, NULL);
	feat = rf_tree_root(m, 0, &thr);
	CHECK(feat == (long)bestf, "root split feature = brute force Eq. 2");
	/* The brute force splits at a data value t (x <= t), the forest at
	 * the midpoint to the next value: no row lies between them. */
	for (i = 0, j = 0; i < n; i++)
		j += (s.x[i * 3 + bestf] <= bthr) != (s.x[i * 3 + bestf] <= thr);
	CHECK(j == 0 && thr >= bthr, "root split threshold = brute force");
	rf_free(m);
	free_ds(&s);
}

static void
test_constant(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *m;
	double x[2] = { 3, 4 }, sd;
	size_t i, bad = 0;

	make_ds(&s, 150, 2, 3, 1);
	rf_params_default(&prm);
	prm.ntrees = 37;
	m = rf_train(&s.d, &prm, NULL);
	for (i = 0; i < s.n; i++)
		bad += rf_predict(m, s.x + i * 2) != 0.1;
	CHECK(bad == 0 && rf_predict(m, x) == 0.1,
	    "constant target predicts the constant");
	CHECK(rf_spread(m, x, &sd) == 0.1 && sd == 0, "constant spread 0");
	CHECK(rf_nnodes(m) == 37, "constant target grows no splits");
	rf_free(m);
	free_ds(&s);
}

/* OOB predictions use exactly the trees whose sample missed the row,
 * and each tree's leaves hold exactly its in-bag rows. */
static void
test_oob(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_fit fit;
	struct rf_model *m;
	size_t i, t, k, badpred = 0, badbag = 0, n = 250;

	make_ds(&s, n, 2, 5, 0);
	rf_params_default(&prm);
	prm.ntrees = 20;
	prm.keep_inbag = 1;
	prm.oob_curve = 1;
	m = rf_train(&s.d, &prm, &fit);
	for (i = 0; i < n; i++) {
		uint32_t c;
		double mean = oob_mean(m, fit.inbag, prm.ntrees, n, i,
		    s.x + i * 2, &c);

		badpred += c == 0 ? !isnan(fit.oob_pred[i]) :
		    mean != fit.oob_pred[i];
	}
	CHECK(badpred == 0, "OOB prediction = mean of the out-of-bag trees");
	for (t = 0; t < prm.ntrees; t++) {
		uint32_t *seen = calloc(n, sizeof(*seen));
		const struct rf_tree *tr = m->tree + t;

		for (k = 0; k < tr->nleaf; k++)
			seen[tr->leaf[k].row] = tr->leaf[k].count;
		for (i = 0; i < n; i++)
			badbag += seen[i] != fit.inbag[t * n + i];
		free(seen);
	}
	CHECK(badbag == 0, "OOB rows were out of each tree's sample");
	{
		double *h = malloc(n * sizeof(*h));

		rf_predict_rows(m, s.x, n, h);
		CHECK(memcmp(h, fit.train_pred, n * sizeof(*h)) == 0,
		    "training predictions from the leaves = rf_predict_rows");
		free(h);
	}
	CHECK(fit.oob_curve[prm.ntrees - 1] == fit.oob_mse,
	    "OOB curve ends on the OOB error");
	CHECK(fit.importance != NULL && fit.importance[0] > 0 &&
	    fit.importance[1] > 0, "permutation importance is positive");
	rf_fit_free(&fit);
	rf_free(m);
	free_ds(&s);
}

static void
test_threads(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_fit f1, f2;
	struct rf_model *a, *b;
	char p1[] = "/tmp/test-rf-j1.rf", p2[] = "/tmp/test-rf-j2.rf";
	unsigned char *b1, *b2;
	size_t l1, l2;

	make_ds(&s, 400, 3, 9, 0);
	rf_params_default(&prm);
	prm.ntrees = 16;
	prm.oob_curve = 1;
	a = rf_train(&s.d, &prm, &f1);
	prm.nthreads = 3;
	b = rf_train(&s.d, &prm, &f2);
	rf_save(a, p1);
	rf_save(b, p2);
	b1 = slurp(p1, &l1);
	b2 = slurp(p2, &l2);
	CHECK(l1 == l2 && memcmp(b1, b2, l1) == 0,
	    "model file identical with 1 and 3 threads");
	{
		size_t n = 9000, i;
		double *x = malloc(n * 3 * sizeof(*x)), *h1, *h2;
		struct rng r;

		rng_seed(&r, 3, 3);
		for (i = 0; i < 3 * n; i++)
			x[i] = rng_uniform(&r) * 12 - 1;
		h1 = malloc(n * sizeof(*h1));
		h2 = malloc(n * sizeof(*h2));
		rf_predict_rows(a, x, n, h1);
		rf_predict_rows_mt(a, x, n, h2, 3);
		for (i = 0; i < n && h1[i] == rf_predict(a, x + 3 * i); i++)
			;
		CHECK(i == n && memcmp(h1, h2, n * sizeof(*h1)) == 0,
		    "batch prediction = rf_predict, on 1 and 3 threads");
		free(x);
		free(h1);
		free(h2);
	}
	CHECK(memcmp(f1.oob_curve, f2.oob_curve, 16 * sizeof(double)) == 0 &&
	    memcmp(f1.importance, f2.importance, 3 * sizeof(double)) == 0,
	    "OOB curve and importance identical with 1 and 3 threads");
	free(b1);
	free(b2);
	remove(p1);
	remove(p2);
	rf_fit_free(&f1);
	rf_fit_free(&f2);
	rf_free(a);
	rf_free(b);
	free_ds(&s);
}

static unsigned char *
slurp(const char *path, size_t *len)
{
	FILE *fp = fopen(path, "rb");
	unsigned char *b = malloc(1 << 24);

	*len = fread(b, 1, 1 << 24, fp);
	fclose(fp);
	return b;
}

static void
test_roundtrip(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *m, *l;
	char path[] = "/tmp/test-rf-rt.rf";
	size_t i, bad = 0, badq = 0;
	double q[3] = { 0.1, 0.5, 0.9 }, o1[3], o2[3];
	void *s1, *s2;

	make_ds(&s, 300, 2, 13, 0);
	rf_params_default(&prm);
	prm.ntrees = 25;
	prm.minleaf = 3;
	m = rf_train(&s.d, &prm, NULL);
	rf_save(m, path);
	l = rf_load(path);
	rf_compile(l, 0);
	s1 = malloc(rf_quantile_scratch(m));
	s2 = malloc(rf_quantile_scratch(l));
	for (i = 0; i < s.n; i++) {
		double x[2] = { s.x[2 * i] + 0.01, s.x[2 * i + 1] - 0.02 };

		bad += rf_predict(m, x) != rf_predict(l, x);
		rf_quantiles(m, x, q, 3, o1, s1);
		rf_quantiles(l, x, q, 3, o2, s2);
		badq += memcmp(o1, o2, sizeof(o1)) != 0;
	}
	CHECK(bad == 0, "save, load, predict = predict in memory");
	CHECK(badq == 0, "save, load, quantiles = quantiles in memory");
	CHECK(rf_ntrees(l) == 25 && rf_nnodes(l) == rf_nnodes(m) &&
	    rf_oob_mse(l) == rf_oob_mse(m) && strcmp(rf_input_name(l, 1), "b")
	    == 0 && strcmp(rf_target_name(l), "y") == 0 &&
	    rf_model_params(l)->minleaf == 3, "metadata survives the file");
	free(s1);
	free(s2);
	remove(path);
	rf_free(m);
	rf_free(l);
	free_ds(&s);
}

/* The compiled table gives bit-identical predictions everywhere,
 * including exactly on thresholds and outside the data. */
static void
test_compiled(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *m;
	struct rng r;
	size_t i, t, k, bad = 0, p;

	for (p = 1; p <= 3; p++) {
		make_ds(&s, p < 3 ? 120 : 40, p, 17 + p, 0);
		rf_params_default(&prm);
		prm.ntrees = 10;
		m = rf_train(&s.d, &prm, NULL);
		rng_seed(&r, 1, p);
		rf_compile(m, RF_COMPILE_BYTES);
		for (i = 0; i < 3000; i++) {
			double x[3], a, b;

			/* Training rows, random points, and points exactly on
			 * the thresholds of tree 0. */
			for (k = 0; k < p; k++) {
				x[k] = i % 2 ? s.x[(i % s.n) * p + k] :
				    rng_uniform(&r) * 14 - 2 + (double)k;
				t = (size_t)rng_below(&r, m->tree[0].nnodes);
				if (i % 3 == 0 &&
				    m->tree[0].node[t].feat == (int32_t)k)
					x[k] = m->tree[0].node[t].v;
			}
			b = rf_predict(m, x);
			a = 0;
			for (t = 0; t < rf_ntrees(m); t++)
				a += (rf_tree_predict(m, t, x) - a) *
				    m->inv[t];
			bad += a != b;
		}
		CHECK(bad == 0 && rf_compiled_bytes(m) > 0, p == 1 ?
		    "compiled table = trees (1 input)" : p == 2 ?
		    "compiled table = trees (2 inputs)" :
		    "compiled table = trees (3 inputs)");
		if (p == 2) {	/* batches of blocks on threads */
			size_t n = 10000;
			double *x = malloc(n * p * sizeof(*x)),
			    *h = malloc(n * sizeof(*h));

			for (i = 0; i < n * p; i++)
				x[i] = rng_uniform(&r) * 14 - 2;
			rf_predict_rows_mt(m, x, n, h, 3);
			for (i = 0; i < n && h[i] == rf_predict(m, x + i * p);
			    i++)
				;
			CHECK(i == n,
			    "compiled batch on 3 threads = rf_predict");
			free(x);
			free(h);
		}
		rf_free(m);
		free_ds(&s);
	}
}

/*
 * The cell box holds the query, the forest gives the same value at its
 * inclusive upper corner and just above its lower one, and the memo
 * answers exactly as the trees do over a walk that comes back to cells
 * (and at the corners, where its kept leaf boxes are tested on their
 * bounds).
 */
static void
test_box_memo(void)
{
	static struct rf_memo memo;
	struct ds s;
	struct rf_params prm;
	struct rf_model *m;
	struct rng r;
	size_t i, inside = 0, same = 0, memo_ok = 0, corner_ok = 0, n = 4000;
	double x[2] = { 5, 5 };

	make_ds(&s, 150, 2, 29, 0);
	rf_params_default(&prm);
	prm.ntrees = 20;
	m = rf_train(&s.d, &prm, NULL);
	rf_build_cuts(m);
	rf_memo_clear(&memo);
	rng_seed(&r, 3, 0);
	for (i = 0; i < n; i++) {
		double lo[2], hi[2], ml[2], mh[2], v, c[2];
		/* a random walk: small steps revisit cells; now and then a
		 * jump (the memo's search starts at the last cell) */
		double jump = i % 500 == 499 ? 12 : 0.4;

		x[0] += (rng_uniform(&r) - 0.5) * jump;
		x[1] += (rng_uniform(&r) - 0.5) * jump;
		v = rf_predict_box(m, x, lo, hi);
		inside += lo[0] < x[0] && x[0] <= hi[0] && lo[1] < x[1] &&
		    x[1] <= hi[1];
		c[0] = isinf(hi[0]) ? x[0] + 1 : hi[0];
		c[1] = isinf(lo[1]) ? x[1] - 1 : nextafter(lo[1], HUGE_VAL);
		same += rf_predict(m, c) == v;
		memo_ok += rf_predict_memo(m, x, ml, mh, &memo) == v &&
		    ml[0] == lo[0] && ml[1] == lo[1] && mh[0] == hi[0] &&
		    mh[1] == hi[1];
		/* a corner, on a threshold: the kept leaf boxes must take it
		 * as the walk does */
		corner_ok += rf_predict_memo(m, c, lo, hi, &memo) ==
		    rf_predict(m, c);
	}
	CHECK(inside == n, "the cell box holds the query");
	CHECK(same == n, "the forest is constant on the cell box");
	CHECK(memo_ok == n, "the cell memo answers as the trees do, with the "
	    "same cell");
	CHECK(corner_ok == n, "the memo's kept leaves answer as the trees do "
	    "on a threshold");
	x[0] = NUM_NAN;
	{
		double lo[2], hi[2];

		CHECK(isnan(rf_predict_memo(m, x, lo, hi, &memo)) &&
		    isnan(lo[0]) && isnan(hi[1]), "a NaN input: NaN, no box");
	}
	rf_free(m);
	free_ds(&s);
}

/* rf-predict's path over path (header a,b,c); the compile attempts it
 * made and the sorts of thresholds they cost, as tries * 10 + sorts. */
static size_t
predict_file(struct rf_model *m, const char *path)
{
	struct rf_pred_opts o;
	size_t tries = m->table_tries, sorts = m->table_sorts;
	FILE *out = tmpfile();
	size_t missing;

	memset(&o, 0, sizeof(o));
	o.input = path;
	o.delim = ',';
	o.header = 1;
	o.compile = 1;
	o.nthreads = 1;
	rf_predict_run(m, &o, out, &missing);
	fclose(out);
	return (m->table_tries - tries) * 10 + m->table_sorts - sorts;
}

/* A long input decides about the compiled table once: a table that does
 * not fit is refused without sorting the thresholds again, per block or
 * per run; one that fits is built once. */
static void
test_compile_once(void)
{
	char path[] = "/tmp/test-rf-once.csv";
	struct ds s3, s2;
	struct rf_params prm;
	struct rf_model *big, *small;
	FILE *fp = fopen(path, "w");
	size_t i;

	fprintf(fp, "a,b,c\n");
	for (i = 0; i < 5 * 4096; i++)
		fprintf(fp, "%g,%g,%g\n", (double)(i % 97) / 9.7,
		    (double)(i % 89) / 8.9, (double)(i % 83) / 8.3);
	fclose(fp);
	make_ds(&s3, 2000, 3, 41, 0);
	make_ds(&s2, 200, 2, 43, 0);
	rf_params_default(&prm);
	prm.ntrees = 10;
	big = rf_train(&s3.d, &prm, NULL);
	small = rf_train(&s2.d, &prm, NULL);
	CHECK(predict_file(big, path) == 11 && rf_compiled_bytes(big) == 0,
	    "a table too large is tried and sized once over five blocks");
	CHECK(big->table_bytes > RF_COMPILE_BYTES &&
	    big->table_bytes != SIZE_MAX, "the refused table's size is kept");
	CHECK(predict_file(big, path) == 10 && rf_compiled_bytes(big) == 0,
	    "a second run's one try remembers the refusal (no sort)");
	CHECK(predict_file(small, path) == 11 && rf_compiled_bytes(small) > 0,
	    "a table that fits is built once");
	remove(path);
	rf_free(big);
	rf_free(small);
	free_ds(&s3);
	free_ds(&s2);
}

/* A forest of many nodes judges a refusal from its largest tree first:
 * one sort of that tree's thresholds, a lower bound of the size kept,
 * and the exact size (sorting them all) no smaller. */
static void
test_compile_bound(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *m;
	size_t sorts, bound, nodes;

	make_ds(&s, 2000, 2, 47, 0);
	rf_params_default(&prm);
	prm.ntrees = 120;
	prm.importance = 0;
	m = rf_train(&s.d, &prm, NULL);
	nodes = rf_nnodes(m);
	sorts = m->table_sorts;
	CHECK(nodes > (size_t)1 << 18 && !rf_compile(m, (size_t)1 << 20) &&
	    m->table_sorts == sorts + 1 && m->table_bytes > (size_t)1 << 20,
	    "a large forest's refusal is judged from one tree");
	bound = m->table_bytes;
	CHECK(!rf_compile(m, (size_t)1 << 20) && m->table_sorts == sorts + 1,
	    "the bound's refusal is remembered");
	rf_compile(m, bound);
	CHECK(m->table_sorts == sorts + 3 && m->table_bytes >= bound,
	    "a budget above the bound sorts every threshold: the exact size is "
	    "no smaller");
	rf_free(m);
	free_ds(&s);
}

/* The table is built when the rows to come would walk the trees longer
 * than the build takes, and a table too large is refused for good. */
static void
test_compile_for(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *m;

	make_ds(&s, 300, 2, 53, 0);
	rf_params_default(&prm);
	prm.ntrees = 20;
	m = rf_train(&s.d, &prm, NULL);
	CHECK(rf_compile_for(m, RF_COMPILE_BYTES, 1) == 0 &&
	    rf_compiled_bytes(m) == 0, "one row does not pay for a table");
	CHECK(rf_compile_for(m, 64, (size_t)1 << 30) == -1 &&
	    rf_compiled_bytes(m) == 0, "a table too large is refused for good");
	CHECK(rf_compile_for(m, RF_COMPILE_BYTES, (size_t)1 << 30) == 1 &&
	    rf_compiled_bytes(m) > 0, "a billion rows pay for it");
	rf_free(m);
	free_ds(&s);
}

static void
test_quantiles(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *m;
	double q[4] = { 0, 0.25, 0.75, 1 }, o[4], x[2] = { 4, 5 };
	void *scr;

	make_ds(&s, 300, 2, 23, 0);
	rf_params_default(&prm);
	prm.ntrees = 30;
	prm.minleaf = 5;
	m = rf_train(&s.d, &prm, NULL);
	scr = malloc(rf_quantile_scratch(m));
	rf_quantiles(m, x, q, 4, o, scr);
	CHECK(o[0] <= o[1] && o[1] <= o[2] && o[2] <= o[3] && o[0] < o[3],
	    "quantiles are ordered");
	CHECK(o[0] <= rf_predict(m, x) && rf_predict(m, x) <= o[3],
	    "prediction lies between the extreme quantiles");
	free(scr);
	rf_free(m);
	free_ds(&s);
}

static void
test_envelope(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *m;
	size_t i, bad = 0;
	double out1[2] = { -5, 3 }, out2[2] = { 0.2, 10.8 }, nan2[2] = { 1, NUM_NAN };

	make_ds(&s, 200, 2, 29, 0);
	rf_params_default(&prm);
	prm.ntrees = 3;
	m = rf_train(&s.d, &prm, NULL);
	for (i = 0; i < s.n; i++)
		bad += rf_outside(m, s.x + 2 * i);
	CHECK(bad == 0, "every training row lies inside the envelope");
	CHECK(rf_outside(m, out1) && rf_outside(m, out2) &&
	    rf_outside(m, nan2), "points off the data are outside");
	CHECK(isnan(rf_predict(m, nan2)), "a missing input predicts NaN");
	rf_free(m);
	free_ds(&s);
}

/* minleaf counts bootstrap draws or distinct rows; every leaf obeys. */
static void
test_leaf_rules(void)
{
	struct ds s;
	struct rf_params prm;
	struct rf_model *m;
	size_t t, i, k, bad = 0;
	int rows;

	make_ds(&s, 300, 2, 31, 0);
	for (rows = 0; rows <= 1; rows++) {
		rf_params_default(&prm);
		prm.ntrees = 10;
		prm.minleaf = 4;
		prm.leaf_rows = rows;
		m = rf_train(&s.d, &prm, NULL);
		for (t = 0; t < prm.ntrees; t++) {
			const struct rf_tree *tr = m->tree + t;

			for (i = 0; i < tr->nnodes; i++) {
				const struct rf_node *nd = tr->node + i;
				size_t len, w = 0;

				if (nd->feat >= 0)
					continue;
				len = (size_t)-nd->feat;
				for (k = 0; k < len; k++)
					w += tr->leaf[nd->right + k].count;
				bad += (rows ? len : w) < 4;
			}
		}
		CHECK(bad == 0, rows ? "every leaf holds minleaf rows" :
		    "every leaf holds minleaf draws");
		rf_free(m);
	}
	free_ds(&s);
}

/* Skip one varint at b[pos]; return the position after it and its value
 * in *v. */
static size_t
skip_varint(const unsigned char *b, size_t pos, unsigned long *v)
{
	int shift = 0;

	*v = 0;
	do
		*v |= (unsigned long)(b[pos] & 0x7f) << shift, shift += 7;
	while (b[pos++] & 0x80);
	return pos;
}

/*
 * test-rf damage KIND IN OUT: write IN with one kind of damage to the
 * first tree and a valid checksum, for the loader tests: more-nodes and
 * fewer-nodes (the node count no longer matches the structure: a tree
 * ending early, or a right child past the tree's end), feature (the root
 * splits on an input that does not exist), threshold (the root's
 * threshold names a value past the end), empty-leaf (the root's
 * threshold moves to the top, leaving leaves without rows),
 * random-threshold (a random split's threshold, version 5, becomes
 * 1e300: outside its input's range), resum (no damage, checksum
 * recomputed).  Node counts and ranks are assumed below
 * 128 (one-byte varints).
 */
static int
damage(int argc, char **argv)
{
	size_t len, pos, rows, hl, p, i;
	unsigned long v, nv = 0;
	unsigned char *b;
	const char *d;
	FILE *fp;
	char end[32];

	if (argc != 5)
		return 2;
	b = slurp(argv[3], &len);
	d = strstr((char *)b, "\ndata ");
	rows = (size_t)atol(strstr((char *)b, "\nrows ") + 6);
	p = (size_t)atol(strstr((char *)b, "inputs ") + 7);
	pos = (size_t)(strchr(d + 1, '\n') - (char *)b) + 1;
	hl = pos;
	for (i = 0; i < p; i++) {
		pos = skip_varint(b, pos, &v);
		if (i == 0)
			nv = v;
		pos += 8 * v;
	}
	for (i = 0; i < rows * p; i++)
		pos = skip_varint(b, pos, &v);
	pos += 8 * rows;	/* first tree: nnodes, nenc, nodes */
	(void)hl;
	if (strcmp(argv[2], "more-nodes") == 0)
		b[pos] += 2;
	else if (strcmp(argv[2], "fewer-nodes") == 0)
		b[pos]--;
	else if (strcmp(argv[2], "feature") == 0)
		b[pos + 2] = 9;
	else if (strcmp(argv[2], "threshold") == 0)
		b[pos + 3] = 0x7f;
	else if (strcmp(argv[2], "empty-leaf") == 0) {
		b[pos + 2] = 1;	/* root on input 0, at its top value */
		b[pos + 3] = (unsigned char)(nv - 2);
		b[pos + 4] = 1;
	} else if (strcmp(argv[2], "random-threshold") == 0) {
		double far = 1e300;
		uint64_t u;

		memcpy(&u, &far, sizeof(u));
		for (i = 0; i < 8; i++)
			b[pos + 3 + i] = (unsigned char)(u >> (8 * i));
	} else if (strcmp(argv[2], "leaf-value") == 0) {
		/* the first leaf of the first tree named by another row of
		 * another target, both among the first 127 (one byte) */
		const unsigned char *y = b + pos - 8 * rows;
		unsigned long nenc, k;

		pos = skip_varint(b, pos, &v);
		pos = skip_varint(b, pos, &nenc);
		pos = skip_varint(b, pos + nenc, &v);
		if (b[pos] == 0 || b[pos] >= 0x80)
			return 2;
		for (k = 1; k < 0x80 && k <= rows; k++)
			if (memcmp(y + 8 * (k - 1), y + 8 * (b[pos] - 1), 8) != 0)
				break;
		if (k == 0x80 || k > rows)
			return 2;
		b[pos] = (unsigned char)k;
	} else if (strcmp(argv[2], "resum") != 0)
		return 2;
	snprintf(end, sizeof(end), "end %016llx\n", (unsigned long long)
	    rf_checksum(b, len - 21));
	memcpy(b + len - 21, end, 21);
	fp = fopen(argv[4], "wb");
	fwrite(b, 1, len, fp);
	fclose(fp);
	free(b);
	return 0;
}

/* The end line's hash by version, against values computed apart (a
 * short Python transcription of man/rf-model.5's definitions). */
static void
test_checksum(void)
{
	static const struct {
		const char *s;
		uint64_t h;
	} c[] = {
		{ "mvem-rf-model 5\nabc", 0xcb142388b07f3e62u },
		{ "mvem-rf-model 6\nabc", 0x57518b559008df84u },
		{ "mvem-rf-model 6\n12345678", 0x4bde93ea4e5b51e9u },
	};
	size_t i, bad = 0;

	for (i = 0; i < sizeof(c) / sizeof(c[0]); i++)
		bad += rf_checksum((const unsigned char *)c[i].s,
		    strlen(c[i].s)) != c[i].h;
	CHECK(bad == 0, "the checksum is FNV-1a before version 6, the "
	    "word hash from 6");
}

/* The Z-order of rows (radix-sorted from 4096 rows up, qsort below):
 * on one input it is the order of x, ties in row order, and it holds
 * every row once. */
static void
test_zorder(void)
{
	static const size_t sizes[] = { 100, 4095, 4096, 20000 };
	struct rf_params prm;
	struct ds s;
	size_t k, i;
	char name[80];

	rf_params_default(&prm);
	prm.ntrees = 1;
	for (k = 0; k < sizeof(sizes) / sizeof(sizes[0]); k++) {
		size_t n = sizes[k], bad = 0;
		struct rf_model *m;
		unsigned char *seen = calloc(n, 1);
		uint32_t *z;

		make_ds(&s, n, 1, 40 + k, 0);
		for (i = 0; i < n / 10; i++)	/* equal keys: ties */
			s.x[n - 1 - i] = s.x[i];
		m = rf_train(&s.d, &prm, NULL);
		z = rf_zorder(m, s.x, n);
		for (i = 0; i < n; i++) {
			bad += z[i] >= n || seen[z[i]]++;
			if (i > 0 && z[i] < n && z[i - 1] < n)
				bad += s.x[z[i - 1]] > s.x[z[i]] ||
				    (s.x[z[i - 1]] == s.x[z[i]] &&
				    z[i - 1] > z[i]);
		}
		snprintf(name, sizeof(name), "Z-order of %zu rows on one "
		    "input: x order, ties by row", n);
		CHECK(bad == 0, name);
		free(z);
		free(seen);
		rf_free(m);
		free_ds(&s);
	}
}

/* test-rf rewrite IN OUT [rows]: load IN and write it to OUT, after
 * rebuilding the leaves' rows with "rows" (rf_quantile_scratch). */
static int
rewrite(int argc, char **argv)
{
	struct rf_model *m;

	if (argc != 4 && argc != 5)
		return 2;
	m = rf_load(argv[2]);
	if (argc == 5)
		(void)rf_quantile_scratch(m);
	rf_save(m, argv[3]);
	rf_free(m);
	return 0;
}

int
main(int argc, char **argv)
{
	err_init("test-rf");
	if (argc > 1 && strcmp(argv[1], "damage") == 0)
		return damage(argc, argv);
	if (argc > 1 && strcmp(argv[1], "rewrite") == 0)
		return rewrite(argc, argv);
	test_reproduce();
	test_root_split();
	test_constant();
	test_oob();
	test_threads();
	test_roundtrip();
	test_compiled();
	test_box_memo();
	test_compile_once();
	test_compile_bound();
	test_compile_for();
	test_quantiles();
	test_envelope();
	test_leaf_rules();
	test_zorder();
	test_checksum();
	return unit_done();
}
