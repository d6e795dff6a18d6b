/* rftrain: growing the forest: bootstrap, CART splits (Eq. 2), OOB, threads. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>
#include <time.h>

#include "err.h"
#include "rf.h"
#include "rfint.h"
#include "rng.h"
#include "stats.h"

/*
 * A distinct in-bag row as seen by one feature's sorted list: the
 * feature's value, the split target, the row and its bootstrap count.
 * Each node is a range [lo, hi) of every feature's list, sorted by that
 * feature; a split partitions every list stably (the SLIQ layout), so
 * nothing is sorted after the presort.
 */
struct ent {
	double x, y;
	uint32_t row, w;
};

struct xsort {
	double x;
	uint32_t row;
};

/* A node waiting to be grown. */
struct item {
	uint32_t lo, hi, depth;
	int32_t parent;		/* node whose right child this is, or -1 */
};

/* Read-only training state shared by the workers. */
struct ctx {
	const struct rf_data *d;
	const struct rf_params *prm;
	size_t n, p, mtry, draws;
	struct xsort **sorted;	/* p lists of n, sorted by (x, row) */
	double *ys;		/* split target (normalised or not) */
	struct rf_model *m;
	struct rf_fit *fit;
	mtx_t mu;
	size_t next_tree, next_reduce;
	struct tout *out;	/* per tree, until reduced */
	double *oob_sum;	/* n running OOB means, NaN before the first */
	uint32_t *oob_k;	/* n counts of OOB trees */
	double *imp_sum;	/* p */
	size_t imp_trees;
	struct timespec start;
	int shown;
};

/* What one tree's worker hands to the in-order reduction. */
struct tout {
	int ready;
	struct rf_tree tree;
	size_t noob;
	uint32_t *oob_row;
	double *oob_pred;
	double *imp;		/* p, or NULL */
	uint32_t *inbag;	/* n, or NULL */
};

/* Per-thread scratch, sized once for n rows. */
struct work {
	struct ctx *c;
	uint32_t *cnt;
	uint32_t *perm;		/* n, sampling without replacement */
	struct ent **e;		/* p lists */
	struct ent *tmp;
	unsigned char *left;
	struct rf_node *node;
	struct rf_leafrow *leaf;
	struct item *stack;
	size_t *feat;
	double *xrow;
	struct rng r;
};

/* The best split found in a node. */
struct split {
	double score, thr;
	long feat;
	size_t nl;
};

static void presort(struct ctx *c);
static int xsort_cmp(const void *a, const void *b);
static void work_init(struct work *w, struct ctx *c);
static void work_free(struct work *w);
static void bootstrap(struct work *w);
static size_t fill(struct work *w);
static void grow(struct work *w, struct rf_tree *tree);
static int grow_node(struct work *w, const struct item *it,
    struct split *best);
static void scan(const struct work *w, size_t f, size_t lo, size_t hi,
    double W, double ybar, double sc, struct split *best);
static void partition(struct work *w, const struct split *s, size_t lo,
    size_t hi);
static size_t make_leaf(struct work *w, size_t lo, size_t hi, size_t npool);
static double midpoint(double a, double b);
static void tree_oob(struct work *w, const struct rf_tree *tree,
    struct tout *o);
static void tree_importance(struct work *w, const struct rf_tree *tree,
    struct tout *o);
static int worker(void *arg);
static void one_tree(struct work *w, size_t t);
static void reduce(struct ctx *c, size_t t);
static double oob_mse_now(const struct ctx *c);
static void progress(struct ctx *c, size_t done);
static struct rf_model *model_new(const struct rf_data *d,
    const struct rf_params *prm);

static int
xsort_cmp(const void *a, const void *b)
{
	const struct xsort *u = a, *v = b;

	if (u->x != v->x)
		return u->x < v->x ? -1 : 1;
	return (u->row > v->row) - (u->row < v->row);
}

/* Sort each feature once: the only sort of the whole training. */
static void
presort(struct ctx *c)
{
	size_t f, i;

	c->sorted = ereallocarray(NULL, c->p, sizeof(*c->sorted));
	for (f = 0; f < c->p; f++) {
		struct xsort *s = ereallocarray(NULL, c->n, sizeof(*s));

		for (i = 0; i < c->n; i++) {
			s[i].x = c->d->x[i * c->p + f];
			s[i].row = (uint32_t)i;
		}
		qsort(s, c->n, sizeof(*s), xsort_cmp);
		c->sorted[f] = s;
	}
}

static void
work_init(struct work *w, struct ctx *c)
{
	size_t f, n = c->n;

	memset(w, 0, sizeof(*w));
	w->c = c;
	w->cnt = ereallocarray(NULL, n, sizeof(*w->cnt));
	w->perm = c->prm->replace ? NULL :
	    ereallocarray(NULL, n, sizeof(*w->perm));
	w->e = ereallocarray(NULL, c->p, sizeof(*w->e));
	for (f = 0; f < c->p; f++)
		w->e[f] = ereallocarray(NULL, n, sizeof(**w->e));
	w->tmp = ereallocarray(NULL, n, sizeof(*w->tmp));
	w->left = emalloc(n);
	w->node = ereallocarray(NULL, 2 * n, sizeof(*w->node));
	w->leaf = ereallocarray(NULL, n, sizeof(*w->leaf));
	w->stack = ereallocarray(NULL, 2 * n + 1, sizeof(*w->stack));
	w->feat = ereallocarray(NULL, c->p, sizeof(*w->feat));
	w->xrow = ereallocarray(NULL, c->p, sizeof(*w->xrow));
}

static void
work_free(struct work *w)
{
	size_t f;

	for (f = 0; f < w->c->p; f++)
		free(w->e[f]);
	free(w->e);
	free(w->cnt);
	free(w->perm);
	free(w->tmp);
	free(w->left);
	free(w->node);
	free(w->leaf);
	free(w->stack);
	free(w->feat);
	free(w->xrow);
}

/* The tree's sample as counts over the rows: draws with replacement,
 * or without (a partial Fisher-Yates shuffle). */
static void
bootstrap(struct work *w)
{
	size_t i, n = w->c->n, k = w->c->draws;

	memset(w->cnt, 0, n * sizeof(*w->cnt));
	if (w->perm == NULL) {
		for (i = 0; i < k; i++)
			w->cnt[rng_below(&w->r, n)]++;
		return;
	}
	for (i = 0; i < n; i++)
		w->perm[i] = (uint32_t)i;
	for (i = 0; i < k; i++) {
		size_t j = i + (size_t)rng_below(&w->r, n - i);
		uint32_t tmp = w->perm[i];

		w->perm[i] = w->perm[j];
		w->perm[j] = tmp;
		w->cnt[w->perm[i]] = 1;
	}
}

/* Build each feature's sorted list of the distinct in-bag rows. */
static size_t
fill(struct work *w)
{
	const struct ctx *c = w->c;
	size_t f, i, m = 0;

	for (f = 0; f < c->p; f++) {
		const struct xsort *s = c->sorted[f];
		struct ent *e = w->e[f];

		m = 0;
		for (i = 0; i < c->n; i++) {
			uint32_t r = s[i].row;

			if (w->cnt[r] == 0)
				continue;
			e[m].x = s[i].x;
			e[m].y = c->ys[r];
			e[m].row = r;
			e[m].w = w->cnt[r];
			m++;
		}
	}
	return m;
}

/* The threshold between two adjacent distinct values a < b: their
 * midpoint, or a when the midpoint rounds to b (so a <= t < b). */
static double
midpoint(double a, double b)
{
	double t = a / 2 + b / 2;

	if (!(t >= a && t < b))
		t = a;
	return t;
}

/*
 * Find the best split of [lo, hi) on feature f (entries sorted by x):
 * the position maximising sL^2/wL + sR^2/wR, which is minimising the
 * children's summed squared error of Eq. 2, with sums of y - ybar for
 * accuracy.  Only positions between distinct values whose two sides
 * both satisfy the minimum leaf size qualify.
 */
static void
scan(const struct work *w, size_t f, size_t lo, size_t hi, double W,
    double ybar, double sc, struct split *best)
{
	const struct ent *e = w->e[f];
	double minleaf = (double)w->c->prm->minleaf;
	int rows = w->c->prm->leaf_rows;
	double wl = 0, sl = 0;
	size_t i;

	for (i = lo; i + 1 < hi; i++) {
		double wr, sr, score;

		wl += e[i].w;
		sl += e[i].w * (e[i].y - ybar);
		if (e[i].x == e[i + 1].x)
			continue;
		wr = W - wl;
		if (rows ? (double)(i + 1 - lo) < minleaf : wl < minleaf)
			continue;
		if (rows ? (double)(hi - i - 1) < minleaf : wr < minleaf)
			break;
		sr = sc - sl;
		score = sl * sl / wl + sr * sr / wr;
		if (score > best->score) {
			best->score = score;
			best->feat = (long)f;
			best->nl = i + 1 - lo;
			best->thr = midpoint(e[i].x, e[i + 1].x);
		}
	}
}

/*
 * Decide node it: 1 with *best filled when it splits, 0 for a leaf.
 * Features are drawn at random without replacement until mtry features
 * that are not constant in the node have been scanned (a constant one
 * does not count), or none is left.
 */
static int
grow_node(struct work *w, const struct item *it, struct split *best)
{
	const struct ctx *c = w->c;
	const struct rf_params *prm = c->prm;
	const struct ent *e = w->e[0];
	size_t i, j, lo = it->lo, hi = it->hi, tried = 0;
	double W = 0, S = 0, ybar, sc = 0, sse = 0;
	int pure = 1;

	for (i = lo; i < hi; i++) {
		W += e[i].w;
		S += e[i].w * e[i].y;
		pure &= e[i].y == e[lo].y;
	}
	if (pure || (prm->leaf_rows ? (double)(hi - lo) : W) <
	    2.0 * (double)prm->minleaf)
		return 0;
	if (prm->max_depth > 0 && it->depth >= prm->max_depth)
		return 0;
	ybar = S / W;
	for (i = lo; i < hi; i++) {
		double d = e[i].y - ybar;

		sc += e[i].w * d;
		sse += e[i].w * d * d;
	}
	if (prm->mse_stop > 0 && sse / W < prm->mse_stop)
		return 0;
	best->score = sc * sc / W;
	best->feat = -1;
	for (j = 0; j < c->p; j++)
		w->feat[j] = j;
	for (j = 0; j < c->p && tried < c->mtry; j++) {
		size_t k = j + (size_t)rng_below(&w->r, c->p - j);
		size_t f = w->feat[k];

		w->feat[k] = w->feat[j];
		w->feat[j] = f;
		if (w->e[f][lo].x == w->e[f][hi - 1].x)
			continue;
		tried++;
		scan(w, f, lo, hi, W, ybar, sc, best);
	}
	/* A gain lost in rounding is no gain: such a node stays a leaf. */
	return best->feat >= 0 && best->score - sc * sc / W > 1e-12 * sse;
}

/* Move the left rows of [lo, hi) to the front of every feature's list,
 * keeping each side sorted. */
static void
partition(struct work *w, const struct split *s, size_t lo, size_t hi)
{
	size_t f, i, bf = (size_t)s->feat, mid = lo + s->nl;

	for (i = lo; i < hi; i++)
		w->left[w->e[bf][i].row] = i < mid;
	for (f = 0; f < w->c->p; f++) {
		struct ent *e = w->e[f];
		size_t nl = lo, nr = 0;

		if (f == bf)
			continue;
		for (i = lo; i < hi; i++) {
			if (w->left[e[i].row])
				e[nl++] = e[i];
			else
				w->tmp[nr++] = e[i];
		}
		memcpy(e + nl, w->tmp, nr * sizeof(*e));
	}
}

/* Turn [lo, hi) into the leaf node w->node[...] (caller sets the index);
 * return the new pool size. */
static size_t
make_leaf(struct work *w, size_t lo, size_t hi, size_t npool)
{
	const struct ent *e = w->e[0];
	struct rf_leafrow *lr = w->leaf + npool;
	size_t i;

	for (i = lo; i < hi; i++) {
		lr[i - lo].row = e[i].row;
		lr[i - lo].count = e[i].w;
	}
	return npool + (hi - lo);
}

/* Grow one tree depth-first (pre-order, so a left child follows its
 * parent) into w's buffers, then copy it out trimmed. */
static void
grow(struct work *w, struct rf_tree *tree)
{
	size_t m = fill(w), nn = 0, np = 0, sp = 0;

	w->stack[sp++] = (struct item){ 0, (uint32_t)m, 0, -1 };
	while (sp > 0) {
		struct item it = w->stack[--sp];
		struct rf_node *nd = w->node + nn;
		struct split s;

		if (it.parent >= 0)
			w->node[it.parent].right = (int32_t)nn;
		nn++;
		if (grow_node(w, &it, &s)) {
			partition(w, &s, it.lo, it.hi);
			nd->v = s.thr;
			nd->feat = (int32_t)s.feat;
			nd->right = -1;
			w->stack[sp++] = (struct item){ it.lo + (uint32_t)s.nl,
			    it.hi, it.depth + 1, (int32_t)(nn - 1) };
			w->stack[sp++] = (struct item){ it.lo,
			    it.lo + (uint32_t)s.nl, it.depth + 1, -1 };
		} else {
			nd->right = (int32_t)np;
			nd->feat = -(int32_t)(it.hi - it.lo);
			np = make_leaf(w, it.lo, it.hi, np);
			nd->v = rf_leaf_value(w->leaf + nd->right,
			    it.hi - it.lo, w->c->d->y);
		}
	}
	tree->nnodes = nn;
	tree->nleaf = np;
	tree->node = ereallocarray(NULL, nn, sizeof(*tree->node));
	memcpy(tree->node, w->node, nn * sizeof(*tree->node));
	tree->leaf = ereallocarray(NULL, np, sizeof(*tree->leaf));
	memcpy(tree->leaf, w->leaf, np * sizeof(*tree->leaf));
}

/* The tree's predictions for its out-of-bag rows. */
static void
tree_oob(struct work *w, const struct rf_tree *tree, struct tout *o)
{
	const struct ctx *c = w->c;
	size_t i, k = 0;

	for (i = 0; i < c->n; i++)
		k += w->cnt[i] == 0;
	o->noob = k;
	o->oob_row = ereallocarray(NULL, k + 1, sizeof(*o->oob_row));
	o->oob_pred = ereallocarray(NULL, k + 1, sizeof(*o->oob_pred));
	for (i = 0, k = 0; i < c->n; i++)
		if (w->cnt[i] == 0) {
			o->oob_row[k] = (uint32_t)i;
			o->oob_pred[k++] = rf_walk(tree->node,
			    c->d->x + i * c->p)->v;
		}
}

/* Breiman's permutation importance on this tree's OOB rows: the
 * increase of the tree's OOB MSE when input j is permuted among them. */
static void
tree_importance(struct work *w, const struct rf_tree *tree, struct tout *o)
{
	const struct ctx *c = w->c;
	size_t i, j, f, k = o->noob;
	double base = 0;

	o->imp = ecalloc(c->p, sizeof(*o->imp));
	if (k < 2)
		return;
	for (i = 0; i < k; i++) {
		double d = o->oob_pred[i] - c->d->y[o->oob_row[i]];

		base += d * d;
	}
	for (f = 0; f < c->p; f++) {
		double sse = 0;

		for (i = 0; i < k; i++)
			w->cnt[i] = o->oob_row[i];
		for (i = k - 1; i > 0; i--) {
			size_t r = (size_t)rng_below(&w->r, i + 1);
			uint32_t t = w->cnt[i];

			w->cnt[i] = w->cnt[r];
			w->cnt[r] = t;
		}
		for (i = 0; i < k; i++) {
			const double *xr = c->d->x + o->oob_row[i] * c->p;
			double d;

			for (j = 0; j < c->p; j++)
				w->xrow[j] = xr[j];
			w->xrow[f] = c->d->x[w->cnt[i] * c->p + f];
			d = rf_walk(tree->node, w->xrow)->v -
			    c->d->y[o->oob_row[i]];
			sse += d * d;
		}
		o->imp[f] = (sse - base) / (double)k;
	}
}

static void
one_tree(struct work *w, size_t t)
{
	struct ctx *c = w->c;
	struct tout o;

	memset(&o, 0, sizeof(o));
	rng_seed(&w->r, c->prm->seed, t);
	bootstrap(w);
	grow(w, &o.tree);
	if (c->fit != NULL && c->prm->keep_inbag) {
		o.inbag = ereallocarray(NULL, c->n, sizeof(*o.inbag));
		memcpy(o.inbag, w->cnt, c->n * sizeof(*o.inbag));
	}
	tree_oob(w, &o.tree, &o);
	/* After the OOB pass: the importance reuses cnt as scratch. */
	if (c->prm->importance)
		tree_importance(w, &o.tree, &o);
	o.ready = 1;
	mtx_lock(&c->mu);
	c->out[t] = o;
	while (c->next_reduce < c->prm->ntrees && c->out[c->next_reduce].ready)
		reduce(c, c->next_reduce++);
	mtx_unlock(&c->mu);
}

static int
worker(void *arg)
{
	struct work *w = arg;
	struct ctx *c = w->c;

	for (;;) {
		size_t t;

		mtx_lock(&c->mu);
		t = c->next_tree++;
		mtx_unlock(&c->mu);
		if (t >= c->prm->ntrees)
			break;
		one_tree(w, t);
	}
	return 0;
}

/* OOB MSE over the rows with at least one OOB tree so far, computed as
 * the report computes it (stats_metrics), so the curve ends on it. */
static double
oob_mse_now(const struct ctx *c)
{
	struct stats_metrics s;

	stats_metrics(c->oob_sum, c->d->y, c->n, &s);
	return s.mse;
}

/* Fold tree t into the model and the OOB sums: called in tree order
 * under the lock, so every sum has a fixed order. */
static void
reduce(struct ctx *c, size_t t)
{
	struct tout *o = c->out + t;
	size_t i;

	c->m->tree[t] = o->tree;
	for (i = 0; i < o->noob; i++) {
		uint32_t r = o->oob_row[i];

		if (c->oob_k[r]++ == 0)
			c->oob_sum[r] = 0;
		c->oob_sum[r] += (o->oob_pred[i] - c->oob_sum[r]) /
		    (double)c->oob_k[r];
	}
	if (c->fit != NULL)
		c->fit->oob_curve[t] = oob_mse_now(c);
	if (o->imp != NULL && o->noob >= 2) {
		for (i = 0; i < c->p; i++)
			c->imp_sum[i] += o->imp[i];
		c->imp_trees++;
	}
	if (o->inbag != NULL)
		memcpy(c->fit->inbag + t * c->n, o->inbag,
		    c->n * sizeof(*o->inbag));
	free(o->oob_row);
	free(o->oob_pred);
	free(o->imp);
	free(o->inbag);
	o->oob_row = o->inbag = NULL;
	o->oob_pred = o->imp = NULL;
	progress(c, t + 1);
}

static void
progress(struct ctx *c, size_t done)
{
	struct timespec now;
	double s;

	if (!c->prm->progress)
		return;
	timespec_get(&now, TIME_UTC);
	s = (double)(now.tv_sec - c->start.tv_sec) +
	    (double)(now.tv_nsec - c->start.tv_nsec) * 1e-9;
	if (s < 1 && done < c->prm->ntrees)
		return;
	if (s >= 1 || c->shown) {
		fprintf(stderr, "\r%s: tree %zu/%zu", err_prog, done,
		    c->prm->ntrees);
		c->shown = 1;
	}
	if (done == c->prm->ntrees && c->shown)
		fputc('\n', stderr);
}

static struct rf_model *
model_new(const struct rf_data *d, const struct rf_params *prm)
{
	struct rf_model *m = ecalloc(1, sizeof(*m));
	size_t i;

	m->p = d->p;
	m->names = ereallocarray(NULL, d->p, sizeof(*m->names));
	for (i = 0; i < d->p; i++)
		m->names[i] = estrdup(d->names[i]);
	m->target = estrdup(d->target);
	m->prm = *prm;
	m->prm.mtry = rf_mtry(prm, d->p);
	m->nrows = d->n;
	m->y = ereallocarray(NULL, d->n, sizeof(*m->y));
	memcpy(m->y, d->y, d->n * sizeof(*m->y));
	m->ymin = m->ymax = d->y[0];
	for (i = 1; i < d->n; i++) {
		if (d->y[i] < m->ymin)
			m->ymin = d->y[i];
		if (d->y[i] > m->ymax)
			m->ymax = d->y[i];
	}
	m->ntrees = prm->ntrees;
	m->tree = ecalloc(prm->ntrees, sizeof(*m->tree));
	rf_env_build(m, d->x, d->n);
	return m;
}

struct rf_model *
rf_train(const struct rf_data *d, const struct rf_params *prm,
    struct rf_fit *fit)
{
	struct ctx c;
	struct work *w;
	thrd_t *th;
	size_t i, nth;
	double range;

	if (d->n < 1 || d->p < 1 || d->n > 0x7fffffff / 2)
		die("cannot train on %zu rows of %zu inputs", d->n, d->p);
	if (rf_mtry(prm, d->p) > d->p)
		die("mtry %zu exceeds the %zu inputs", prm->mtry, d->p);
	if (prm->ntrees < 1 || prm->minleaf < 1 || prm->nthreads < 1 ||
	    !(prm->sample_fraction > 0 && prm->sample_fraction <= 1))
		die("invalid forest parameters");
	memset(&c, 0, sizeof(c));
	c.d = d;
	c.prm = prm;
	c.n = d->n;
	c.p = d->p;
	c.mtry = rf_mtry(prm, d->p);
	c.draws = (size_t)floor(prm->sample_fraction * (double)d->n + 0.5);
	if (c.draws < 1)
		c.draws = 1;
	c.m = model_new(d, prm);
	c.fit = fit;
	range = c.m->ymax - c.m->ymin;
	c.ys = ereallocarray(NULL, d->n, sizeof(*c.ys));
	for (i = 0; i < d->n; i++)
		c.ys[i] = !prm->normalize ? d->y[i] : range > 0 ?
		    (d->y[i] - c.m->ymin) / range : d->y[i] - c.m->ymin;
	if (fit != NULL) {
		memset(fit, 0, sizeof(*fit));
		fit->oob_curve = ereallocarray(NULL, prm->ntrees,
		    sizeof(*fit->oob_curve));
		if (prm->keep_inbag)
			fit->inbag = ereallocarray(NULL, prm->ntrees * d->n,
			    sizeof(*fit->inbag));
	}
	c.out = ecalloc(prm->ntrees, sizeof(*c.out));
	c.oob_sum = ereallocarray(NULL, d->n, sizeof(*c.oob_sum));
	for (i = 0; i < d->n; i++)
		c.oob_sum[i] = NAN;
	c.oob_k = ecalloc(d->n, sizeof(*c.oob_k));
	c.imp_sum = ecalloc(d->p, sizeof(*c.imp_sum));
	timespec_get(&c.start, TIME_UTC);
	presort(&c);
	if (mtx_init(&c.mu, mtx_plain) != thrd_success)
		die("cannot create a mutex");
	nth = (size_t)prm->nthreads < prm->ntrees ? (size_t)prm->nthreads :
	    prm->ntrees;
	w = ereallocarray(NULL, nth, sizeof(*w));
	th = ereallocarray(NULL, nth, sizeof(*th));
	for (i = 0; i < nth; i++)
		work_init(w + i, &c);
	for (i = 1; i < nth; i++)
		if (thrd_create(th + i, worker, w + i) != thrd_success)
			die("cannot create a thread");
	worker(w);
	for (i = 1; i < nth; i++)
		thrd_join(th[i], NULL);
	for (i = 0; i < nth; i++)
		work_free(w + i);
	free(w);
	free(th);
	mtx_destroy(&c.mu);
	c.m->oob_mse = oob_mse_now(&c);
	if (fit != NULL) {
		fit->oob_mse = c.m->oob_mse;
		fit->oob_pred = c.oob_sum;
		for (i = 0; i < d->n; i++)
			fit->oob_n += c.oob_k[i] > 0;
		if (prm->importance) {
			fit->importance = c.imp_sum;
			for (i = 0; i < d->p; i++)
				c.imp_sum[i] = c.imp_trees > 0 ?
				    c.imp_sum[i] / (double)c.imp_trees : (double)NAN;
			c.imp_sum = NULL;
		}
		c.oob_sum = NULL;
	}
	for (i = 0; i < d->p; i++)
		free(c.sorted[i]);
	free(c.sorted);
	free(c.ys);
	free(c.out);
	free(c.oob_sum);
	free(c.oob_k);
	free(c.imp_sum);
	rf_finish(c.m);
	if (fit != NULL)
		fit->nodes = rf_nnodes(c.m);
	return c.m;
}

void
rf_fit_free(struct rf_fit *fit)
{
	if (fit == NULL)
		return;
	free(fit->oob_pred);
	free(fit->oob_curve);
	free(fit->importance);
	free(fit->inbag);
	memset(fit, 0, sizeof(*fit));
}
