/* rfint: the forest's in-memory layout, shared by the rf*.c modules only. */
#ifndef RFINT_H
#define RFINT_H

#include <stddef.h>
#include <stdint.h>

#include "cpu.h"
#include "rf.h"
#include "rng.h"
#include "thread.h"	/* thr_run: the rf*.c modules that run threads */

/*
 * One node, 16 bytes.  Trees are stored depth-first in pre-order, so a
 * split's left child is the next node and only the right one needs an
 * index.  Split: feat >= 0, x[feat] <= v goes left, right = index of the
 * right child within the tree.  Leaf: feat = -k (k >= 1 training rows),
 * v = the leaf value in target units, right = index of the leaf's first
 * entry in the tree's part of the leaf pool.
 */
struct rf_node {
	double v;
	int32_t right;
	int32_t feat;
};

/* A training row in a leaf, with its bootstrap count. */
struct rf_leafrow {
	uint32_t row;
	uint32_t count;
};

/* One tree: its nodes (pre-order) and its leaves' training rows. */
struct rf_tree {
	struct rf_node *node;
	size_t nnodes;
	struct rf_leafrow *leaf;
	size_t nleaf;
	size_t maxleaf;		/* rows in its largest leaf */
	unsigned char *enc;	/* the tree as stored in the file (owned,
				   or in the model's file) */
	size_t nenc;
	unsigned char *venc;	/* its leaf values as a version 6 file
				   stores them (in rf_load's file, else
				   owned), or NULL: made from the leaves
				   when written */
	size_t nvenc;
};

/* The convex hull of the training rows on the inputs (i, j), in
 * normalised coordinates, counter-clockwise. */
struct rf_hull {
	uint32_t i, j;
	size_t n;
	double *pt;	/* 2 * n */
};

/* Monomials of degree <= 4 in RF_SMOOTH_MAXP inputs: C(12, 4). */
#define RF_MOM_MAXMONO 495
/* A leaf's sums at most: those and the 45 terms of the quadratic basis. */
#define RF_MOM_MAXREC (RF_MOM_MAXMONO + 45)

/*
 * A smooth forest's moments (rfmom.c).  In the fixed coordinates
 * u = z - 1/2 (z: Eq. 5's units), a leaf's sums are the weights
 * count / (the leaf's count) times the monomials of u of degree <= deg,
 * then times y those of degree <= deg / 2 (the basis of the local fit):
 * nrec doubles.  Degree 2 for a local linear fit, 4 for a quadratic.
 */
struct rf_mom {
	size_t p, deg;
	size_t nmono, nb, nrec;
	unsigned char *ex;	/* nmono * p exponents, by degree */
	unsigned char *deg_of;	/* nmono degrees */
	uint32_t *par;		/* monomial k = par[k] times u[pvar[k]] */
	unsigned char *pvar;
	size_t *pstart;		/* monomial e's binomial terms */
	uint32_t *pf, *pg;	/*   c * (-u0)^g * u^f, f in index order */
	double *pc;
	uint32_t *sum;		/* nb * nb: the product of two basis terms */
	double **leaf;		/* per tree its leaves' sums (NULL: not
				   kept, too large) */
	uint32_t **lid;		/* per tree: node index -> leaf number */
};

/* Make m->mom the moments of degree deg (2 or 4), and keep every leaf's
 * sums when they fit in memory; needs zs and the leaves' rows; a no-op
 * when they are there (rfmom.c, as the next five). */
void rf_mom_prepare(struct rf_model *m, int deg);
void rf_mom_free(struct rf_mom *a, size_t ntrees);

/* The sums of the k leaf rows e into s (m->mom->nrec). */
void rf_mom_sums(const struct rf_model *m, const struct rf_leafrow *e,
    size_t k, double *s);

/* The sums of tree t's leaf nd: kept, or made in tmp (nrec). */
const double *rf_mom_leaf(const struct rf_model *m, size_t t,
    const struct rf_node *nd, double *tmp);

/*
 * Sums s centred at z0 (Eq. 5's units) for a fit of degree deg / 2
 * (deg <= a->deg): M's upper triangle (row stride stride) and v of the
 * basis 1, z - z0, (z - z0)_i (z - z0)_j, the same numbers from the
 * same s; floor: per basis term the least diagonal or pivot that is not
 * rounding.
 */
void rf_mom_centre(const struct rf_mom *a, const double *s,
    const double *z0, size_t deg, double *M, size_t stride, double *v,
    double *floor);

/* Monomials of degree <= deg in p variables. */
size_t rf_mom_count(size_t p, size_t deg);

/* Compiled lookup table (rfcomp.c). */
struct rf_table {
	size_t dim;
	size_t rec;			/* doubles per cell: 1, or a smooth
					   forest's sums (nrec) */
	size_t nt[RF_COMPILE_MAXDIM];	/* thresholds per input */
	double *t[RF_COMPILE_MAXDIM];	/* sorted distinct thresholds */
	size_t stride[RF_COMPILE_MAXDIM];
	size_t cells;			/* prod (nt + 1) */
	double *val;			/* cells * rec values */
	size_t bytes;
};

struct rf_model {
	size_t p;
	char **names;
	char *target;
	double *xmin, *xmax;	/* per input */
	double ymin, ymax;
	struct rf_params prm;
	double oob_mse;		/* target units^2; NaN when unknown */
	size_t nrows;		/* training rows */
	double *y;		/* their targets, nrows */
	size_t *nvals;		/* p: distinct training values per input */
	double **vals;		/* p sorted lists of them */
	uint32_t *rank;		/* nrows * p: row r's input f is
				   vals[f][rank[r * p + f]] */
	size_t ntrees;
	struct rf_tree *tree;	/* ntrees */
	size_t maxleaf_sum;	/* sum over trees of the largest leaf */
	double *inv;		/* inv[t] = 1 / (t + 1), running means */
	size_t nhull;
	struct rf_hull *hull;
	struct rf_table *table;
	size_t table_bytes;	/* what the table of these trees needs
				   (SIZE_MAX: more than any budget), or
				   a lower bound that exceeded the
				   budget; 0 before rf_compile first
				   sized it */
	size_t table_cells;	/* the same in cells */
	size_t table_tries;	/* calls of rf_compile (tests count them) */
	double walk_steps;	/* rf_walk_steps, 0 before rf_compile_for */
	size_t table_sorts;	/* times it sorted the thresholds (all, or
				   the largest tree's for a bound) */
	double **cut;		/* p sorted distinct split thresholds, or NULL
				   before rf_build_cuts */
	size_t *ncut;
	unsigned char *file;	/* rf_load's file, which the trees' enc
				   point into, or NULL: each owns its own */
	double *zs;		/* smooth forests: nrows * p training inputs
				   in Eq. 5's units, else NULL */
	struct rf_mom *mom;	/* smooth forests: their moments, else NULL */
	long version;		/* the file's format version, 0 when trained */
	int rows_pending;	/* loaded from a version 6 file and the
				   leaves' rows not yet rebuilt (rf_leaf_rows):
				   leaf nodes have feat -1, right 0 */
	size_t nleafrows;	/* the file's count of leaf rows */
	char *source;		/* the file's name, for messages */
};

/* Whether any of x's m->p inputs is NaN (rf.c). */
int rf_any_nan(const struct rf_model *m, const double *x);

/* A smooth forest's prediction at x (rfsmooth.c); needs zs and mom. */
double rf_smooth_predict(const struct rf_model *m, const double *x);

/* A local linear or quadratic forest's prediction at x from the sums s
 * over the trees of their leaves' (rf_mom_leaf, in tree order): the
 * walk's and the compiled table's last step (rfsmooth.c). */
double rf_smooth_sums(const struct rf_model *m, const double *s,
    const double *x);

/* A local linear or quadratic forest's prediction at x whose leaf in
 * tree t is leaf[t]: as rf_smooth_predict (rfsmooth.c). */
double rf_smooth_leaves(const struct rf_model *m,
    const struct rf_node *const *leaf, const double *x);

/*
 * Whether predictions b beat predictions a of the targets y (n rows; b's
 * row i at b[i * stride], a's at a[i]) by more than k standard errors of
 * the paired differences of their squared errors (after the one-SE rule
 * of Breiman et al. 1984), rows where either is NaN left out; 0 with
 * fewer than 2 rows (rfsmooth.c).
 */
int rf_clear_gain(const double *b, size_t stride, const double *a,
    const double *y, size_t n, double k);

/* Fill m->zs from the training values and ranks. */
void rf_smooth_prepare(struct rf_model *m);

/* Most threads any rf function uses (thr_run's limit). */
#define RF_MAXTHREADS CPU_MAX_THREADS

/* Format identification (man/rf-model.5). */
#define RF_MAGIC "mvem-rf-model"
/* 2: a plain forest; 3: a smooth forest (smooth, penalty); 4: a
 * kernel-smoothed one (bandwidth); 5: forests of random or honest trees
 * (split_rule, honest, random thresholds as doubles); 6, in which every
 * forest is written: version 5's header, and each tree's leaf values
 * stored after it, so that loading need not rebuild the leaves' rows,
 * and a faster checksum.  Versions 2 to 5 still load, and a loaded model
 * is written back in its own version. */
#define RF_VERSION 3
#define RF_VERSION_PLAIN 2
#define RF_VERSION_KERNEL 4
#define RF_VERSION_SPLIT 5
#define RF_VERSION_VALUES 6


/* The tree's sample as counts over the n rows: draws with replacement
 * from r, or without (perm: n scratch entries); shared by training and
 * loading, which regenerates each tree's sample from the seed
 * (rfsample.c, as the next two). */
void rf_bootstrap(uint32_t *cnt, uint32_t *perm, size_t n, size_t draws,
    int replace, struct rng *r);

/*
 * Honest trees (Wager and Athey 2018): the tree's distinct drawn rows
 * (cnt > 0, perm: n scratch entries) in two halves drawn from r; the
 * estimation half's floor(k / 2) of the k rows get their counts moved
 * from cnt to est (n entries, the others 0), the structure half keeps
 * them in cnt.  With fewer than 2 rows both halves are the same: est is
 * a copy of cnt.
 */
void rf_honest_split(uint32_t *cnt, uint32_t *est, uint32_t *perm, size_t n,
    struct rng *r);

/* A tree's draws from its stream r, as training makes them: the sample
 * (rf_bootstrap), and with prm's honest its halves (rf_honest_split;
 * est untouched otherwise); perm: n scratch entries. */
void rf_tree_draw(const struct rf_params *prm, size_t n, uint32_t *cnt,
    uint32_t *est, uint32_t *perm, struct rng *r);

/*
 * Rebuild the training rows of m's leaves where its file did not store
 * them (version 6 stores the leaf values only, which is all a plain
 * forest's predictions and spread need; quantiles and smooth predictions
 * need the rows).  Checks each rebuilt leaf against the stored value, so
 * a file whose leaves do not come from its training rows ends the
 * program as rf_load does.  A no-op when the rows are there.  Not safe
 * beside predictions on other threads (rfio.c).
 */
void rf_leaf_rows(struct rf_model *m);

/* Make y (m->nrows) m's training targets, those its leaves average
 * (rftrain.c): a forest grown on other targets then predicts these. */
void rf_model_targets(struct rf_model *m, const double *y);

/* The number of draws per tree for n rows. */
size_t rf_draws(const struct rf_params *prm, size_t n);

/* The split threshold between adjacent distinct values a < b: their
 * midpoint, or a when the midpoint rounds to b (so a <= t < b). */
double rf_midpoint(double a, double b);

/* Leaf value: the count-weighted mean of y over the k rows, or y itself
 * when all are equal (so that pure leaves are exact). */
double rf_leaf_value(const struct rf_leafrow *e, size_t k, const double *y);

/* Walk one tree (its first node) to its leaf (rfwalk.c, as the next
 * three). */
const struct rf_node *rf_walk(const struct rf_node *tree, const double *x);

/* The leaf values (v, unless NULL) and leaf node indices (leaf, unless
 * NULL) of one tree for n rows (row i at x + i * stride). */
void rf_walk_block(const struct rf_node *tree, const double *x,
    size_t stride, size_t n, double *v, uint32_t *leaf);

/* The rows x[0..n) in Z-order of their inputs in m's ranges (n < 2^32;
 * allocated). */
uint32_t *rf_zorder(const struct rf_model *m, const double *x, size_t n);

/* The nodes a row passes on its walk through every tree: the sum over
 * the trees of the mean depth of their leaves. */
double rf_walk_steps(const struct rf_model *m);

/* A row and its Z-order key. */
struct rf_rowkey {
	uint64_t key;
	size_t row;
};

/* The rows x[0..n) sorted by Z-order key, ties in row order (n + 1
 * entries allocated). */
struct rf_rowkey *rf_zorder_keys(const struct rf_model *m, const double *x,
    size_t n);

/* Allocate the model's derived arrays (inv) once trees are in place,
 * and sum the trees' maxleaf into maxleaf_sum. */
void rf_finish(struct rf_model *m);

/* Build the envelope of m from the training inputs (rfenv.c); needs
 * m's ranges, values and ranks. */
void rf_env_build(struct rf_model *m, const double *x, size_t n);

/* Drop m's compiled table (rfcomp.c, as the next three). */
void rf_table_free(struct rf_table *t);
double rf_table_lookup(const struct rf_table *t, const double *x);
/* The cell of x: its rec values. */
double *rf_table_cell(const struct rf_table *t, const double *x);

/* Each input's sorted distinct split thresholds into the p arrays t
 * (sizes n), allocated here. */
void rf_collect_cuts(const struct rf_model *m, double **t, size_t *n);

/* The number of thresholds t[0..n) below x: x lies in the cell
 * (t[k-1], t[k]], the side x <= t of every threshold from k on. */
size_t rf_lower_bound(const double *t, size_t n, double x);

/* Parameter names shared by writer and reader. */
const char *rf_leafrule_name(int leaf_rows);

#endif
