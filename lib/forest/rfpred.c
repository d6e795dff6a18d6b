/* rfpred: rf-predict's work: stream rows through a model, or evaluate it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "err.h"
#include "num.h"
#include "rf.h"
#include "rfcli.h"
#include "rfint.h"
#include "stats.h"

/* Rows read, predicted and written at a time: many, so that a block's
 * rows in Z-order lie close and share their paths through each tree
 * (100,000 rows of the 40,000-row forest: 1.4 s of walks in blocks of
 * 4096, 0.8 s in blocks of 65536), but within BLOCK_BYTES of numbers. */
#define BLOCK 65536
#define BLOCK_BYTES ((size_t)4 << 20)
/* Rows after which an input is long enough to pay for a compiled table. */
#define LONG_INPUT 4096

/* One block of rows in flight. */
struct blk {
	const struct rf_model *m;
	const struct rf_pred_opts *o;
	size_t n;
	double *x, *y, *pred, *sd, *q;	/* q: n * nq */
	unsigned char *out;
	void **scratch;			/* per thread */
};

/* A thread's share of a block. */
struct part {
	struct blk *b;
	size_t lo, hi, id;
};

static void header(const struct rf_model *m, const struct rf_pred_opts *o,
    struct csv_writer *w, struct csv_reader *r);
static void compute(struct blk *b, size_t lo, size_t hi, size_t id);
static int compute_thread(void *arg);
static void run_block(struct blk *b, int nthreads);
static void eval_report(const struct rf_model *m,
    const struct rf_pred_opts *o, const double *h, const double *y,
    size_t n, size_t outside, FILE *out);

static void
header(const struct rf_model *m, const struct rf_pred_opts *o,
    struct csv_writer *w, struct csv_reader *r)
{
	const char *t = rf_target_name(m);
	char *name = emalloc(strlen(t) + NUM_BUFSZ + 16), num[NUM_BUFSZ];
	size_t k;

	csv_put_comments(w, r);
	if (!o->header) {
		free(name);
		return;
	}
	csv_put_header(w, r);
	sprintf(name, "%s_pred", t);
	csv_put_str(w, name);
	if (o->spread) {
		sprintf(name, "%s_sd", t);
		csv_put_str(w, name);
	}
	for (k = 0; k < o->nq; k++) {
		sprintf(name, "%s_q%s", t, num_format(num, o->q[k], 0));
		csv_put_str(w, name);
	}
	if (o->outside_col) {
		sprintf(name, "%s_outside", t);
		csv_put_str(w, name);
	}
	csv_end_row(w);
	free(name);
}

/* Predictions and extras for rows [lo, hi) of the block. */
static void
compute(struct blk *b, size_t lo, size_t hi, size_t id)
{
	size_t i, p = rf_ninputs(b->m);

	rf_predict_rows(b->m, b->x + lo * p, hi - lo, b->pred + lo);
	for (i = lo; i < hi; i++) {
		const double *x = b->x + i * p;

		b->out[i] = (unsigned char)rf_outside(b->m, x);
		if (b->o->spread)
			rf_spread(b->m, x, b->sd + i);
		if (b->o->nq > 0)
			rf_quantiles(b->m, x, b->o->q, b->o->nq,
			    b->q + i * b->o->nq, b->scratch[id]);
	}
}

static int
compute_thread(void *arg)
{
	struct part *pt = arg;

	compute(pt->b, pt->lo, pt->hi, pt->id);
	return 0;
}

/* Split the block in contiguous parts, one per thread: every row's
 * result is computed alone, so the split changes nothing. */
static void
run_block(struct blk *b, int nthreads)
{
	struct part pt[RF_MAXTHREADS];
	size_t k, nt = (size_t)nthreads;

	if (nt > RF_MAXTHREADS)
		nt = RF_MAXTHREADS;
	if (nt <= 1 || b->n < 64) {
		compute(b, 0, b->n, 0);
		return;
	}
	for (k = 0; k < nt; k++) {
		pt[k].b = b;
		pt[k].lo = b->n * k / nt;
		pt[k].hi = b->n * (k + 1) / nt;
		pt[k].id = k;
	}
	thr_run(compute_thread, pt, sizeof(*pt), nt);
}

static void
eval_report(const struct rf_model *m, const struct rf_pred_opts *o,
    const double *h, const double *y, size_t n, size_t outside, FILE *out)
{
	struct csv_writer w;
	double ymin, ymax;

	rf_target_range(m, &ymin, &ymax);
	csv_writer_init(&w, out, o->delim, o->digits);
	rf_put_kv(&w, "key", "value", 0);
	rf_put_kv(&w, "rows", NULL, (double)n);
	rf_put_kv(&w, "outside", NULL, (double)outside);
	rf_put_metrics(&w, NULL, h, y, n, ymin, ymax);
}

size_t
rf_predict_run(struct rf_model *m, const struct rf_pred_opts *o, FILE *out,
    size_t *missing)
{
	struct csv_reader *r = csv_open(o->input, o->delim, o->header);
	struct csv_writer w;
	struct rf_recs recs;
	struct blk b;
	size_t i, j, k, p = rf_ninputs(m), *col, ycol = 0, outside = 0;
	size_t nall = 0, cap = 0, nread = 0, rows;
	double *h = NULL, *yall = NULL;
	int more = 1, nth = o->nthreads > 1 ? o->nthreads : 1;
	int decided = !o->compile;

	/* --no-compile: drop the table rf_load built when it was cheap */
	if (!o->compile)
		rf_compile(m, 0);
	memset(&recs, 0, sizeof(recs));
	memset(&b, 0, sizeof(b));
	*missing = 0;
	col = ereallocarray(NULL, p, sizeof(*col));
	for (j = 0; j < p; j++)
		col[j] = csv_col(r, rf_input_name(m, j));
	if (o->eval)
		ycol = csv_col(r, o->ycol != NULL ? o->ycol : rf_target_name(m));
	b.m = m;
	b.o = o;
	rows = BLOCK_BYTES / ((p + o->nq + 4) * sizeof(double) + 1);
	rows = rows < BLOCK ? rows : BLOCK;
	rows = rows > LONG_INPUT ? rows : LONG_INPUT;
	b.x = ereallocarray(NULL, rows, p * sizeof(*b.x));
	b.pred = ereallocarray(NULL, rows, sizeof(*b.pred));
	b.sd = ereallocarray(NULL, rows, sizeof(*b.sd));
	b.y = ereallocarray(NULL, rows, sizeof(*b.y));
	b.q = ereallocarray(NULL, rows, (o->nq + 1) * sizeof(*b.q));
	b.out = emalloc(rows);
	b.scratch = ecalloc((size_t)nth, sizeof(*b.scratch));
	for (k = 0; o->nq > 0 && k < (size_t)nth; k++)
		b.scratch[k] = emalloc(rf_quantile_scratch(m));
	csv_writer_init(&w, out, o->delim, o->digits);
	if (!o->eval)
		header(m, o, &w, r);
	while (more) {
		for (b.n = 0; b.n < rows && (more = csv_read(r)); b.n++) {
			for (j = 0; j < p; j++)
				b.x[b.n * p + j] = csv_num(r, col[j]);
			if (o->eval)
				b.y[b.n] = csv_num(r, ycol);
			else
				rf_recs_add(&recs, r);
		}
		/* A long input pays for the compiled table (bit-identical):
		 * when this block, and as many rows again as read so far if
		 * the input goes on, would walk the trees longer than the
		 * table takes to build.  A table too large is refused once
		 * for the rest of the input. */
		nread += b.n;
		if (!decided && nread >= LONG_INPUT)
			decided = rf_compile_for(m, RF_COMPILE_BYTES, b.n +
			    (more ? nread : 0)) != 0;
		run_block(&b, nth);
		for (i = 0; i < b.n; i++) {
			outside += b.out[i];
			*missing += isnan(b.pred[i]) != 0;
		}
		if (o->eval) {
			if (nall + b.n > cap) {
				cap = (nall + b.n) * 2;
				h = ereallocarray(h, cap, sizeof(*h));
				yall = ereallocarray(yall, cap, sizeof(*yall));
			}
			memcpy(h + nall, b.pred, b.n * sizeof(*h));
			memcpy(yall + nall, b.y, b.n * sizeof(*h));
			nall += b.n;
			continue;
		}
		for (i = 0; i < b.n; i++) {
			for (j = 0; j < recs.ncols; j++)
				csv_put_str(&w, rf_recs_field(&recs, i, j));
			csv_put_num(&w, b.pred[i]);
			if (o->spread)
				csv_put_num(&w, b.sd[i]);
			for (k = 0; k < o->nq; k++)
				csv_put_num(&w, b.q[i * o->nq + k]);
			if (o->outside_col)
				csv_put_num(&w, b.out[i]);
			csv_end_row(&w);
		}
		rf_recs_clear(&recs);
	}
	if (o->eval)
		eval_report(m, o, h, yall, nall, outside, out);
	for (k = 0; k < (size_t)nth; k++)
		free(b.scratch[k]);
	free(b.scratch);
	free(b.x);
	free(b.pred);
	free(b.sd);
	free(b.y);
	free(b.q);
	free(b.out);
	free(h);
	free(yall);
	free(col);
	rf_recs_free(&recs);
	csv_close(r);
	return outside;
}
