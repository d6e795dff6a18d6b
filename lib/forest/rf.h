/* rf: random forest regression: train, predict, save and load models. */
#ifndef RF_H
#define RF_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

/*
 * A trained forest with its metadata: input and target names, the
 * training data's ranges and envelope, the training parameters, the OOB
 * error, the trees and, for every leaf, the training rows it holds (so
 * that quantiles can be computed).  Read-only once built: every query
 * function below may be called from several threads at once.
 */
struct rf_model;

/*
 * Load and validate a model file (man/rf-model.5): magic, version,
 * counts, names, finite numbers, feature and child indices, leaf rows
 * (in a version 6 file the leaf values: its rows are rebuilt when
 * quantiles need them, rf_quantile_scratch), the byte count and the
 * checksum.  Any damage, truncation or foreign
 * file ends the program with "PATH: message" (exit 1), and so does a
 * file larger than RF_MAX_MODEL_BYTES, refused before it is read whole.
 * The counts of the header must fit the data that follows (a row's
 * target takes 8 bytes, a tree at least 2), so the loader never
 * allocates for more than the file holds.  A compiled
 * lookup table is built when the forest has at most RF_COMPILE_MAXDIM
 * inputs, the table fits RF_COMPILE_BYTES and building it is cheap
 * (RF_COMPILE_WORK); call rf_compile to build a larger one when many
 * predictions will follow.
 */
struct rf_model *rf_load(const char *path);

#define RF_MAX_MODEL_BYTES ((size_t)4 << 30)

/* Free a model (NULL is a no-op). */
void rf_free(struct rf_model *m);

/* Number of inputs, the name of input i (i < rf_ninputs), the target. */
size_t rf_ninputs(const struct rf_model *m);
const char *rf_input_name(const struct rf_model *m, size_t i);
const char *rf_target_name(const struct rf_model *m);

/*
 * The forest's prediction at x[0..rf_ninputs) (the inputs in their own
 * units, in the model's input order), in the target's own units: the
 * mean of the trees' leaf values, taken as a running mean in tree order
 * (so a forest whose trees all say c says exactly c).  NaN when any
 * input is NaN.  Uses the compiled table when there is one (the result
 * is bit-identical).  Thread-safe; allocates nothing.
 */
double rf_predict(const struct rf_model *m, const double *x);

/*
 * 1 when x lies outside the training inputs' envelope: outside the box
 * of per-input minima and maxima, or, for every pair of inputs, outside
 * the convex hull of the training rows projected on that pair; also 1
 * when an input is NaN.  0 otherwise.  Thread-safe; allocates nothing.
 */
int rf_outside(const struct rf_model *m, const double *x);

/*
 * Predict n rows (row-major, n * rf_ninputs values) into out[0..n),
 * bit-identical to rf_predict row by row, but faster: rows are visited
 * in Z-order of their inputs, tree-major over blocks, with several walks
 * interleaved.  Allocates O(n) scratch (dies when out of memory).
 */
void rf_predict_rows(const struct rf_model *m, const double *x, size_t n,
    double *out);

/* rf_predict_rows on nthreads threads; the results are the same. */
void rf_predict_rows_mt(const struct rf_model *m, const double *x, size_t n,
    double *out, int nthreads);

/*
 * The trees' predictions at x: the standard deviation across the trees
 * (population form, divisor T) in *sd, and the mean in the return value
 * (equal to rf_predict).  NaN when an input is NaN.
 */
double rf_spread(const struct rf_model *m, const double *x, double *sd);

/*
 * Quantile regression forest (Meinshausen 2006): the weighted empirical
 * distribution of the training targets, where training row i gets, from
 * every tree, its bootstrap count in x's leaf divided by the leaf's total
 * count, averaged over the trees.  Its mean is rf_predict.  For each of
 * the nq levels q[k] in [0, 1], out[k] = the smallest training target y
 * whose cumulative weight reaches q[k].  scratch must hold
 * rf_quantile_scratch(m) bytes (one per thread); allocates nothing.
 * rf_quantile_scratch also rebuilds the leaves' training rows where the
 * model file did not store them (rf_leaf_rows in rfint.h: a version 6
 * file), which takes a walk of every training row through every tree and
 * memory for the rows, and ends the program, as rf_load does, when they
 * do not give the stored leaf values: call it first, from one thread,
 * before any prediction runs on another (the scratch buffers may then be
 * allocated from its result for every thread).
 */
size_t rf_quantile_scratch(struct rf_model *m);
void rf_quantiles(const struct rf_model *m, const double *x,
    const double *q, size_t nq, double *out, void *scratch);

/* Compiled lookup: forests on at most this many inputs qualify. */
#define RF_COMPILE_MAXDIM 3
/* Default memory bound of the compiled table, in bytes. */
#define RF_COMPILE_BYTES ((size_t)64 << 20)

/*
 * Collect, once, each input's sorted distinct split thresholds: the grid
 * on whose cells the forest is constant (rf_predict_box).  Not
 * thread-safe: call it before the model is shared.
 */
void rf_build_cuts(struct rf_model *m);

/*
 * rf_predict(m, x), and the cell of the threshold grid holding x:
 * lo[f] < x[f] <= hi[f] for every input f (-HUGE_VAL and HUGE_VAL past
 * the outer thresholds).  rf_predict gives the same value anywhere in
 * the box, so a caller whose next query stays inside can keep it.  Needs
 * rf_build_cuts, or a compile refused after sorting the thresholds (the
 * loader's: it keeps them), else, and for a NaN input, the bounds are
 * NaN: an empty box.  Allocates nothing; safe from several threads.
 */
double rf_predict_box(const struct rf_model *m, const double *x,
    double *lo, double *hi);

/*
 * A caller's memory of forest values by grid cell, for a model of at
 * most RF_COMPILE_MAXDIM inputs queried again and again at points that
 * come back to the same cells (a simulation hovering around an operating
 * point): direct-mapped, RF_MEMO_SIZE cells.  Owned by one thread.
 */
#define RF_MEMO_SIZE 8192
/* Trees whose last leaves a memo keeps (a larger forest walks them all). */
#define RF_MEMO_TREES 512
struct rf_memo {
	uint32_t key[RF_MEMO_SIZE][RF_COMPILE_MAXDIM];	/* cell indices */
	double val[RF_MEMO_SIZE];			/* NaN: empty */
	/* the leaf each tree gave at the last cell computed, and the box
	 * lo < x <= hi of that leaf: a new cell walks only the trees whose
	 * box it left (for model `of`; NULL: none kept) */
	uint32_t near[RF_COMPILE_MAXDIM];	/* cell indices of the last
						   query: where the next
						   search starts */
	const struct rf_model *of;
	double leaf_v[RF_MEMO_TREES];
	double leaf_mean[RF_MEMO_TREES];	/* the running mean after
						   each tree: a new cell adds
						   again from the first tree
						   whose leaf it changed */
	const void *leaf_n[RF_MEMO_TREES];	/* the leaf nodes */
	double leaf_lo[RF_MEMO_TREES][RF_COMPILE_MAXDIM];
	double leaf_hi[RF_MEMO_TREES][RF_COMPILE_MAXDIM];
};

/* Forget every cell (also what a new memo needs before its first use). */
void rf_memo_clear(struct rf_memo *c);

/*
 * As rf_predict_box, but a cell met before is answered from memo
 * without walking the trees (the same value: the forest is constant on
 * the cell), and a new cell walks only the trees whose leaf differs from
 * the last cell's (the same leaves, added in the same order: the same
 * value as rf_predict).  memo NULL, or a model of more inputs:
 * rf_predict_box.
 */
double rf_predict_memo(const struct rf_model *m, const double *x,
    double *lo, double *hi, struct rf_memo *memo);

/*
 * Replace m's compiled table by one within max_bytes, or drop it when
 * max_bytes is 0 or the table would not fit.  The forest is constant on
 * the cells of the grid of its split thresholds, and so are a local
 * linear or quadratic forest's sums of its leaves' moments (rfmom.c,
 * without a kernel), so the table gives bit-identical predictions with
 * one binary search per input (and for a smooth forest the walk's last
 * step, the centring and the solve).  Return 1
 * when m now has a table.  The table's size is remembered with m, so a
 * refusal by size or work costs nothing after the first (which sorts
 * every threshold; on a forest of many nodes, first only its largest
 * tree's, whose table alone may already be too large).  Not thread-safe
 * against concurrent queries.
 */
int rf_compile(struct rf_model *m, size_t max_bytes);

/* Why m can have no table at all (a static message), or NULL when it
 * can (within some budget). */
const char *rf_compile_refusal(const struct rf_model *m);

/* As rf_compile, but only when building the table costs at most
 * max_work cell updates (cells times trees; 2^24 take some 20 ms). */
int rf_compile_work(struct rf_model *m, size_t max_bytes, size_t max_work);

/*
 * rf_compile for a caller that will predict at least rows more rows:
 * build the table only when that costs less than walking them through
 * the trees would (cells times trees against rows times the nodes a walk
 * passes, one step counted as RF_STEP_CELLS cell updates).  Return 1
 * when m has a table, 0 when it does not pay yet (ask again with more
 * rows: no sort again), -1 when no table fits max_bytes (that refusal
 * stands).  Not thread-safe against concurrent queries.
 */
int rf_compile_for(struct rf_model *m, size_t max_bytes, size_t rows);

/* What one node of a walk costs in cell updates of a table's fill (about
 * 2.4 ns against 0.8, measured on the paper's forest; rounded down, to
 * err towards walking). */
#define RF_STEP_CELLS 2

/* What rf_load allows the automatic compilation. */
#define RF_COMPILE_WORK ((size_t)1 << 24)

/* Whether m has a compiled table, and its size in bytes. */
size_t rf_compiled_bytes(const struct rf_model *m);

/* Most inputs of a smooth forest (rf_smooth_choose). */
#define RF_SMOOTH_MAXP 8

/*
 * Where a split cuts each input it tries: BEST, at the point of least
 * squared error (Eq. 2); RANDOM, at one point drawn uniformly between the
 * node's extremes (extremely randomised trees, Geurts et al. 2006);
 * MIXED, BEST in the even-numbered trees and RANDOM in the odd ones.
 */
enum { RF_SPLIT_BEST, RF_SPLIT_RANDOM, RF_SPLIT_MIXED };

/* The name of a split rule ("best", "random", "mixed"), and the rule of a
 * name (-1: none such). */
const char *rf_split_name(int rule);
int rf_split_rule(const char *s);

/* Training parameters (see rf_params_default for the defaults). */
struct rf_params {
	size_t ntrees;		/* number of trees, >= 1 (100) */
	size_t mtry;		/* features tried per split; 0: max(1, p/3) */
	size_t minleaf;		/* minimum leaf size, >= 1 (1) */
	int leaf_rows;		/* minleaf counts: 0 bootstrap draws, 1 rows */
	int split_rule;		/* RF_SPLIT_BEST (the default) .. */
	int honest;		/* 1: each tree's splits from one half of
				   its distinct drawn rows, its leaves from
				   the other (0) */
	size_t max_depth;	/* 0: unlimited; else the root has depth 0 */
	double mse_stop;	/* a node whose MSE < mse_stop is a leaf (0) */
	double sample_fraction;	/* draws per tree / rows, in (0, 1] (1) */
	int replace;		/* 1: bootstrap; 0: without replacement */
	int normalize;		/* 1: mse_stop in Eq. 5's normalised units */
	uint64_t seed;		/* RNG_DEFAULT_SEED */
	int nthreads;		/* >= 1 */
	int importance;		/* compute OOB permutation importance */
	int keep_inbag;		/* keep the bootstrap counts (tests) */
	int oob_curve;		/* fill rf_fit's oob_curve (0: NULL) */
	int progress;		/* trees grown on stderr: a PROGRESS_
				   mode of progress.h (PROGRESS_OFF) */
	int smooth;		/* RF_SMOOTH_NONE (the paper's forest) .. */
	double penalty;		/* its slopes' ridge penalty, >= 0 or
				   HUGE_VAL */
	double penalty2;	/* local-quadratic's quadratic terms' */
	double bandwidth[RF_SMOOTH_MAXP];	/* the Gaussian kernel's sd
				   per input over the input's range (0) */
};

/*
 * What a smooth forest does with the trees' leaves (rf_smooth_choose):
 * NONE, the paper's mean of the leaf means; LINEAR and QUADRATIC, a
 * local linear (or quadratic) ridge regression weighted by the forest's
 * weights alpha_i(x) (Friedberg et al. 2020); LEAF, a linear ridge
 * regression in each leaf, the trees' mean.  Smooth forests take at most
 * RF_SMOOTH_MAXP inputs.
 */
enum { RF_SMOOTH_NONE, RF_SMOOTH_LINEAR, RF_SMOOTH_QUADRATIC,
	RF_SMOOTH_LEAF };

/* The name of a kind ("none", "local-linear", "local-quadratic",
 * "leaf-linear"), and the kind of a name (-1: none such). */
const char *rf_smooth_name(int kind);
int rf_smooth_kind(const char *s);

/*
 * Make m a smooth forest, chosen on OOB error: for every kind k with bit
 * (1 << k) set in kinds and every penalty of a fixed grid (0 to 3 and
 * infinity; for QUADRATIC the quadratic terms get 100 times the slopes'
 * penalty; only penalty and penalty2 when penalty is not NaN), each
 * training row's prediction from the trees that did not draw it; the
 * candidate of least OOB MSE wins (ties: the first, kinds in enum order,
 * penalties ascending).  When the penalties are chosen and m has at most
 * RF_SMOOTH_KERNEL_ROWS rows and RF_SMOOTH_KERNEL_MAXP inputs, LINEAR
 * and QUADRATIC also try the trees
 * convolved with a Gaussian kernel (rf_params' bandwidth): for each input
 * in turn, each sd of a fixed grid (0.01 to 0.08 of its range) with the
 * inputs before it at their best, every penalty with each; a kernel wins
 * only when its OOB squared errors are smaller than the best so far by
 * two standard errors of the paired differences.  Sets m's smooth, penalty, penalty2,
 * bandwidth and oob_mse;
 * oob (nrows, or NULL) gets the winner's OOB predictions (NaN for a row
 * no tree left out); return 1.  When the penalties were chosen and
 * infinite ones won (the plain forest, to rounding: so on large noisy
 * sets), m and oob are left alone and the return is 0.  The same for
 * any nthreads.  Dies when m has more than RF_SMOOTH_MAXP inputs.
 */
int rf_smooth_choose(struct rf_model *m, unsigned kinds, double penalty,
    double penalty2, int nthreads, double *oob);

/*
 * Make m the smooth forest kind (not NONE) with penalties l1, l2 (>= 0
 * or HUGE_VAL) and, for LINEAR and QUADRATIC, the kernel's sd per input
 * over the input's range bw[0..rf_ninputs) in [0, 1] (NULL: none): no
 * choice; m's OOB error becomes unknown (NaN).  Dies when m has more than
 * RF_SMOOTH_MAXP inputs.
 */
void rf_smooth_set(struct rf_model *m, int kind, double l1, double l2,
    const double *bw);

/* Whether a smooth forest of np inputs with parameters p convolves its
 * trees with a kernel (a bandwidth is not 0). */
int rf_kernel(const struct rf_params *p, size_t np);

/* Most training rows and inputs on which rf_smooth_choose tries kernels:
 * a kernel's walk visits more leaves the more rows there are, so the
 * choice costs about the square of the rows (some 3 s of CPU on 1000 rows
 * of 2 inputs, 36 s on 4000). */
#define RF_SMOOTH_KERNEL_ROWS 1000
#define RF_SMOOTH_KERNEL_MAXP 3

/* The defaults above. */
void rf_params_default(struct rf_params *p);

/* The mtry actually used for p inputs: mtry, or max(1, floor(p / 3)). */
size_t rf_mtry(const struct rf_params *prm, size_t p);

/* Training data: n rows of p inputs, row-major, and the target. */
struct rf_data {
	size_t n, p;
	const double *x;	/* n * p, finite */
	const double *y;	/* n, finite */
	char *const *names;	/* p input names */
	const char *target;	/* target name */
};

/*
 * What training measured besides the model; every array is allocated by
 * rf_train and freed by rf_fit_free.  OOB values cover the rows that were
 * out of bag of at least one tree (others NaN); MSEs are in the target's
 * units squared.
 */
struct rf_fit {
	double *oob_pred;	/* n: OOB prediction, running mean in tree order */
	double *train_pred;	/* n: the forest's prediction (= rf_predict) */
	double oob_mse;		/* over rows with an OOB prediction (PE*) */
	double oob_mse_plain;	/* the same of the plain forest (rf_train
				   sets both; smoothing changes oob_mse) */
	size_t oob_n;		/* rows with an OOB prediction */
	double *oob_curve;	/* ntrees: OOB MSE using trees 0..t, or NULL
				   (unless rf_params' oob_curve) */
	double *importance;	/* p: mean increase in a tree's OOB MSE when
				   the input is permuted, or NULL */
	uint32_t *inbag;	/* ntrees * n bootstrap counts, or NULL */
	size_t nodes;		/* total nodes */
	int trend;		/* 1: the trees split the residuals of a
				   global quadratic (rf_smooth_train) */
};

/*
 * Grow a forest on d with parameters prm (see the man page rf-train(1)
 * for the algorithm).  The result depends only on d, prm and the seed,
 * not on the number of threads.  fit may be NULL.  Dies on impossible
 * parameters (n < 1, p < 1, mtry > p, more than 2^31 rows).
 */
struct rf_model *rf_train(const struct rf_data *d,
    const struct rf_params *prm, struct rf_fit *fit);
void rf_fit_free(struct rf_fit *fit);

/*
 * Grow a forest on d with prm and make it smooth (rf_smooth_choose with
 * kinds, penalty, penalty2).  When the penalties are chosen (penalty
 * NaN), kinds has LINEAR or QUADRATIC and d has at most
 * RF_SMOOTH_TREND_ROWS rows and RF_SMOOTH_KERNEL_MAXP inputs, a second
 * forest, from the same seed, splits the residuals of the targets from
 * their least-squares quadratic in the inputs (each scaled to [0, 1];
 * the full-data regression that grf's local linear splits fall back to,
 * Friedberg et al. 2020), its leaves holding the targets themselves, and
 * is made smooth the same way; it is kept unless the forest on the
 * targets has OOB squared errors smaller by more than two standard errors
 * of their paired differences.
 * Sets fit (NULL or as rf_train's) to the model returned: OOB and
 * training predictions, oob_mse, nodes, trend; importance and
 * oob_mse_plain stay those of the forest on the targets.  The same for
 * any nthreads.
 */
struct rf_model *rf_smooth_train(const struct rf_data *d,
    const struct rf_params *prm, unsigned kinds, double penalty,
    double penalty2, struct rf_fit *fit);

/*
 * The residuals' forest of rf_smooth_train alone, made smooth: grown on d
 * with prm (its importance, OOB curve and progress off), f (not NULL)
 * its fit with the OOB predictions of the smooth forest and trend 1, for
 * the caller to free; NULL (f empty) when the quadratic's terms are
 * dependent or the plain forest won the choice.
 */
struct rf_model *rf_smooth_trend(const struct rf_data *d,
    const struct rf_params *prm, unsigned kinds, struct rf_fit *f);

/* Most training rows on which rf_smooth_train grows the residuals'
 * forest (as the kernels: the choice is then cheap beside the forest;
 * large sets keep the training time of one forest and its choice). */
#define RF_SMOOTH_TREND_ROWS 1000

/* The trees rf-train --smooth grows, unless told, on at most
 * RF_SMOOTH_TREND_ROWS training rows (where they are cheap; on larger
 * sets it grows rf_params_default's): a smooth forest's weights average
 * over the trees, and on maps of 80 to 200 points 100 trees leave their
 * noise in the held-out error (make bench BENCH=smooth). */
#define RF_SMOOTH_TREES 300

/* Metadata of a model (as trained or loaded). */
const struct rf_params *rf_model_params(const struct rf_model *m);
size_t rf_ntrees(const struct rf_model *m);
size_t rf_nnodes(const struct rf_model *m);
double rf_oob_mse(const struct rf_model *m);
/* The training range of input i (its min and max), and the target's. */
void rf_input_range(const struct rf_model *m, size_t i, double *min,
    double *max);
void rf_target_range(const struct rf_model *m, double *min, double *max);

/* Tree t's prediction at x (t < rf_ntrees), for tests and diagnostics. */
double rf_tree_predict(const struct rf_model *m, size_t t, const double *x);

/* The root split of tree t: its feature and threshold; -1 for a leaf. */
long rf_tree_root(const struct rf_model *m, size_t t, double *threshold);

/* Write m in the model format to fp: a trained model as version 6, a
 * loaded one in its file's version (its trees are encoded in it), byte
 * for byte as it was read; atomic saving is the caller's business
 * (rf_save). */
void rf_write(const struct rf_model *m, FILE *fp);

/* Write m to path atomically (lib/base/ofile.h). */
void rf_save(const struct rf_model *m, const char *path);

/* Parse a model from memory (buf[0..len), named name in messages); the
 * buffer is modified.  Validates as rf_load does, without compiling. */
struct rf_model *rf_parse(unsigned char *buf, size_t len, const char *name);

/* The checksum the end line of a model file buf[0..len) carries (len:
 * the bytes before the end line), as the version its magic line names
 * defines it: the 64-bit FNV-1a hash before version 6, a word-wise
 * multiply-and-fold hash from version 6 (man/rf-model.5). */
uint64_t rf_checksum(const unsigned char *buf, size_t len);

#endif
