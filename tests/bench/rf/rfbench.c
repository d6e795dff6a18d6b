/* rfbench: time rf_train and rf_predict_rows in-process (for tests/bench/rf.sh). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "csv.h"
#include "err.h"
#include "rf.h"
#include "stats.h"

/* usage: rfbench train.csv test.csv ntrees threads reps [mtry]
 * Inputs: every column but the last; target: the last.  Prints
 * train_s (min over reps, wall), cpu_s, predict_s (100k rows or the
 * test set), oob_mse, test_mse, nodes. */

struct tab {
	size_t n, p;
	double *x, *y;
	char **names;
};

static void
load(const char *path, struct tab *t)
{
	struct csv_reader *r = csv_open(path, ',', 1);
	size_t cap = 0, j;

	memset(t, 0, sizeof(*t));
	t->p = csv_ncols(r) - 1;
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
		t->y[t->n++] = csv_num(r, t->p);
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

int
main(int argc, char **argv)
{
	struct tab tr, ts;
	struct rf_data d;
	struct rf_params prm;
	struct rf_fit fit;
	struct rf_model *m = NULL;
	struct stats_metrics s;
	double best = 1e300, bestcpu = 1e300, pbest = 1e300, pcpu = 1e300, *h;
	int k, reps;

	err_init("rfbench");
	if (argc < 6)
		die("usage: rfbench train.csv test.csv trees threads reps [mtry] [noimp]");
	load(argv[1], &tr);
	load(argv[2], &ts);
	rf_params_default(&prm);
	prm.ntrees = (size_t)atol(argv[3]);
	prm.nthreads = atoi(argv[4]);
	reps = atoi(argv[5]);
	if (argc > 6)
		prm.mtry = (size_t)atol(argv[6]);
	prm.importance = argc > 7 ? 0 : 1;
	d.n = tr.n;
	d.p = tr.p;
	d.x = tr.x;
	d.y = tr.y;
	d.names = tr.names;
	d.target = "y";
	for (k = 0; k < reps; k++) {
		double t0 = now(), c0 = (double)clock(), t1, c1;

		if (m != NULL) {
			rf_free(m);
			rf_fit_free(&fit);
		}
		m = rf_train(&d, &prm, &fit);
		t1 = now();
		c1 = (double)clock();
		if (t1 - t0 < best)
			best = t1 - t0;
		if ((c1 - c0) / CLOCKS_PER_SEC < bestcpu)
			bestcpu = (c1 - c0) / CLOCKS_PER_SEC;
	}
	h = ereallocarray(NULL, ts.n, sizeof(*h));
	rf_compile(m, 0);
	for (k = 0; k < reps; k++) {
		double t0 = now(), c0 = (double)clock();

		rf_predict_rows(m, ts.x, ts.n, h);
		if (now() - t0 < pbest)
			pbest = now() - t0;
		if (((double)clock() - c0) / CLOCKS_PER_SEC < pcpu)
			pcpu = ((double)clock() - c0) / CLOCKS_PER_SEC;
	}
	stats_metrics(h, ts.y, ts.n, &s);
	printf("train_s %.4f cpu_s %.4f predict_s %.4f pcpu_s %.4f oob_mse %.6g "
	    "test_mse %.6g nodes %zu\n", best, bestcpu, pbest, pcpu,
	    fit.oob_mse, s.mse, rf_nnodes(m));
	return 0;
}
