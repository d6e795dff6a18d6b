/* rfcli: the work behind rf-train and rf-predict (tables in, reports out). */
#ifndef RFCLI_H
#define RFCLI_H

#include <stddef.h>
#include <stdio.h>

#include "csv.h"
#include "rf.h"

/* Rows kept as text, to pass every field through later. */
struct rf_recs {
	size_t ncols, n, cap, len, bufcap;
	size_t *off;		/* n * ncols field offsets into buf */
	char *buf;
};

/* Keep r's current record. */
void rf_recs_add(struct rf_recs *s, const struct csv_reader *r);
/* Field j of kept row i. */
const char *rf_recs_field(const struct rf_recs *s, size_t i, size_t j);
void rf_recs_clear(struct rf_recs *s);
void rf_recs_free(struct rf_recs *s);

/* A report row: key, then the string s, or the number x when s is NULL. */
void rf_put_kv(struct csv_writer *w, const char *key, const char *s,
    double x);

/*
 * The metrics of predictions h against targets y (n rows) as report rows:
 * n, mse, rmse, mae, r2, rel_mae (paper Eq. 6-8) in the target's units,
 * then mse_norm, rmse_norm, mae_norm, normalised with the range [ymin,
 * ymax] of the training target (Eq. 5).  Each key is "PREFIX_name", or
 * just the name when prefix is NULL.
 */
void rf_put_metrics(struct csv_writer *w, const char *prefix,
    const double *h, const double *y, size_t n, double ymin, double ymax);

/* What rf-train was asked to do. */
struct rf_train_opts {
	const char *input;	/* NULL or "-": stdin */
	char delim;
	int header, digits;
	const char *xcols;	/* comma list of input columns */
	const char *ycol;	/* target column */
	struct rf_params prm;
	double holdout;		/* fraction of rows kept out for testing */
	size_t cv;		/* k-fold cross-validation, 0: none */
	int oob_curve;		/* print trees,oob_mse instead of the report */
	const char *sweep;	/* --sweep's parameter, trees, minleaf or
				   mtry, or NULL */
	long sweep_from, sweep_to, sweep_step;	/* its values, checked */
	const char *model_out;	/* -o FILE, or NULL */
	const char *split_out;	/* --split-out FILE, or NULL */
	int skip_missing;	/* drop rows with a missing value */
	unsigned smooth;	/* kinds for rf_smooth_choose, 0: plain */
	double penalty;		/* smoothing penalty, NaN: chosen on OOB */
	double penalty2;	/* quadratic terms' (with penalty) */
	int smooth_trees;	/* 1: RF_SMOOTH_TREES trees instead of
				   prm's on training sets of at most
				   RF_SMOOTH_TREND_ROWS rows (--smooth
				   without -n) */
};

/* Stream numbers of lib/base/rng.h for the hold-out and fold draws; trees use
 * streams 0 .. trees-1. */
#define RF_STREAM_HOLDOUT 0x486f6c644f757431u
#define RF_STREAM_CV 0x43726f7373566131u

/* Run rf-train: read the table, train, write the report (or the OOB
 * curve, or the sweep) to out, the model and the split rows to files.
 * Dies on data errors. */
void rf_train_run(const struct rf_train_opts *o, FILE *out);

/* What rf-predict was asked to do. */
struct rf_pred_opts {
	const char *input;
	char delim;
	int header, digits;
	int eval;		/* print metrics instead of rows */
	const char *ycol;	/* observed column for eval (model target) */
	int spread;		/* append <target>_sd */
	const double *q;	/* quantile levels, nq of them */
	size_t nq;
	int outside_col;	/* append <target>_outside */
	int compile;		/* compile the forest once the input is long */
	int nthreads;
};

/* Run rf-predict on m; return the number of rows outside the training
 * envelope and set *missing to the number predicted NaN for a missing
 * input (the caller reports both).  With o->compile, m gets a compiled
 * table (rf_compile) when the input runs past its first block; that is
 * decided once, a refusal stands for the rest of the input.  Without
 * it, a table m has is dropped first: every row walks the trees. */
size_t rf_predict_run(struct rf_model *m, const struct rf_pred_opts *o,
    FILE *out, size_t *missing);

#endif
