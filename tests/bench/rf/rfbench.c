/* rfbench: time rf_train (with OOB) and prediction in-process, for tests/bench/rf.sh. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "csv.h"
#include "err.h"
#include "rf.h"
#include "stats.h"

/*
 * usage: rfbench train.csv test.csv query.csv trees threads reps mtry
 *            model.rf [compile]
 * Inputs: every column but the last; target: the last (the query file
 * needs only the inputs).  Prints one line of key=value: train_s,
 * train_cpu_s (medians over reps), predict_s, predict_cpu_s (query rows,
 * medians of at most 3), oob_mse, test_mse (means over the reps, whose
 * seeds are 1, 2, ...), test_se (the standard error of that mean),
 * nodes, model_bytes, and fit_peak_kb: the peak
 * resident memory (Linux's VmHWM) after the first fit and its test
 * prediction, i.e. that of one training run: later repetitions only add
 * the allocator's fragmentation.  With "compile" the forest is compiled
 * before predicting.
 */

struct tab {
	size_t n, p;
	double *x, *y;
	char **names;
};

static void load(const char *path, struct tab *t, size_t p);
static double now(void);
static long peak_kb(void);
static double cpu(void);
static int dbl_cmp(const void *a, const void *b);
static double median(double *v, int n);

static void
load(const char *path, struct tab *t, size_t p)
{
	struct csv_reader *r = csv_open(path, ',', 1);
	size_t cap = 0, j;

	memset(t, 0, sizeof(*t));
	t->p = p > 0 ? p : csv_ncols(r) - 1;
	t->names = ereallocarray(NULL, t->p, sizeof(*t->names));
	for (j = 0; j < t->p; j++)
		t->names[j] = estrdup(csv_colname(r, j));
	while (csv_read(r)) {
		if (t->n == cap) {
			cap = cap * 2 + 1024;
			t->x = ereallocarray(t->x, cap, t->p * sizeof(double));
			t->y = ereallocarray(t->y, cap, sizeof(double));
		}
		for (j = 0; j < t->p; j++)
			t->x[t->n * t->p + j] = csv_num(r, j);
		t->y[t->n++] = csv_ncols(r) > t->p ? csv_num(r, t->p) : 0;
	}
	csv_close(r);
}

static double
now(void)
{
	struct timespec ts;

	timespec_get(&ts, TIME_UTC);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* VmHWM of /proc/self/status in kB, -1 when it cannot be read. */
static long
peak_kb(void)
{
	FILE *fp = fopen("/proc/self/status", "r");
	char line[256];
	long kb = -1;

	if (fp == NULL)
		return -1;
	while (fgets(line, sizeof line, fp) != NULL)
		if (strncmp(line, "VmHWM:", 6) == 0)
			kb = atol(line + 6);
	fclose(fp);
	return kb;
}

static double
cpu(void)
{
	return (double)clock() / CLOCKS_PER_SEC;
}

static int
dbl_cmp(const void *a, const void *b)
{
	double u = *(const double *)a, v = *(const double *)b;

	return (u > v) - (u < v);
}

static double
median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof(*v), dbl_cmp);
	return v[n / 2];
}

int
main(int argc, char **argv)
{
	struct tab tr, ts, q;
	struct rf_data d;
	struct rf_params prm;
	struct rf_fit fit;
	struct rf_model *m = NULL;
	struct stats_metrics s;
	double *tw, *tc, pw[3], pc[3], *h;
	double oob = 0, test = 0, test2 = 0;
	int k, reps, preps;
	FILE *fp;
	long bytes, fit_peak = -1;

	err_init("rfbench");
	if (argc < 9)
		die("usage: rfbench train test query trees threads reps mtry "
		    "model [compile]");
	load(argv[1], &tr, 0);
	load(argv[2], &ts, tr.p);
	load(argv[3], &q, tr.p);
	rf_params_default(&prm);
	prm.ntrees = (size_t)atol(argv[4]);
	prm.nthreads = atoi(argv[5]);
	reps = atoi(argv[6]);
	reps = reps < 1 ? 1 : reps > 1000 ? 1000 : reps;
	tw = ereallocarray(NULL, (size_t)reps, sizeof(*tw));
	tc = ereallocarray(NULL, (size_t)reps, sizeof(*tc));
	preps = reps < 3 ? reps : 3;
	prm.mtry = (size_t)atol(argv[7]);
	prm.importance = 0;
	d.n = tr.n;
	d.p = tr.p;
	d.x = tr.x;
	d.y = tr.y;
	d.names = tr.names;
	d.target = "y";
	h = ereallocarray(NULL, ts.n + q.n + 1, sizeof(*h));
	for (k = 0; k < reps; k++) {
		double t0, c0;

		if (m != NULL) {
			rf_free(m);
			rf_fit_free(&fit);
		}
		prm.seed = (uint64_t)k + 1;
		t0 = now();
		c0 = cpu();
		m = rf_train(&d, &prm, &fit);
		tw[k] = now() - t0;
		tc[k] = cpu() - c0;
		/* Accuracy is averaged over the seeds of the repetitions. */
		rf_predict_rows(m, ts.x, ts.n, h);
		stats_metrics(h, ts.y, ts.n, &s);
		oob += fit.oob_mse / reps;
		test += s.mse / reps;
		test2 += s.mse * s.mse / reps;
		if (k == 0)
			fit_peak = peak_kb();
	}
	rf_save(m, argv[8]);
	fp = fopen(argv[8], "rb");
	fseek(fp, 0, SEEK_END);
	bytes = ftell(fp);
	fclose(fp);
	rf_compile(m, argc > 9 ? RF_COMPILE_BYTES : 0);
	for (k = 0; k < preps; k++) {
		double t0 = now(), c0 = cpu();

		rf_predict_rows_mt(m, q.x, q.n, h, prm.nthreads);
		pw[k] = now() - t0;
		pc[k] = cpu() - c0;
	}
	printf("train_s=%.4f train_cpu_s=%.4f predict_s=%.4f "
	    "predict_cpu_s=%.4f oob_mse=%.6g test_mse=%.6g test_se=%.3g nodes=%zu "
	    "model_bytes=%ld compiled=%zu fit_peak_kb=%ld\n", median(tw, reps),
	    median(tc, reps), median(pw, preps), median(pc, preps), oob, test,
	    sqrt(fmax(test2 - test * test, 0) / reps),
	    rf_nnodes(m), bytes, rf_compiled_bytes(m), fit_peak);
	return 0;
}
