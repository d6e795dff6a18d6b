/* rftrain: growing the forest: bootstrap, CART splits (Eq. 2), OOB, threads. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>

#include "err.h"
#include "num.h"
#include "progress.h"
#include "rf.h"
#include "rfint.h"
#include "rng.h"
#include "stats.h"

/* The longest varint of a 32-bit value, in bytes. */
#define ENC_MAX 5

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
	uint64_t mask;		/* bit f: the buffer holding feature f's list */
	double W, S;		/* the node's sums of w and of w y */
};

/* Read-only training state shared by the workers. */
struct ctx {
	const struct rf_data *d;
	const struct rf_params *prm;
	size_t n, p, mtry, draws;
	struct xsort **sorted;	/* p lists of n, sorted by (x, row) */
	uint32_t *zorder;	/* the rows in Z-order, for the OOB walks */
	double mse_scale;	/* --mse-stop's unit in target units^2 */
	struct rf_model *m;
	struct rf_fit *fit;
	mtx_t mu;
	size_t next_tree, next_reduce;
	struct tout *out;	/* per tree, until reduced */
	double *oob_sum;	/* n running OOB means, NaN before the first */
	uint32_t *oob_k;	/* n counts of OOB trees */
	double *train_sum;	/* n running means of every tree */
	double *imp_sum;	/* p */
	size_t imp_trees;
	struct progress pg;	/* trees grown, on stderr */
};

/* What one tree's worker hands to the in-order reduction. */
struct tout {
	int ready;
	struct rf_tree tree;
	size_t noob;		/* OOB rows, then (honest trees) nextra
				   structure rows, in oob_row and oob_pred */
	size_t nextra;
	uint32_t *oob_row;
	double *oob_pred;
	double *imp;		/* p, or NULL */
	uint32_t *inbag;	/* n, or NULL */
};

/* Per-thread scratch, sized once for n rows. */
struct work {
	struct ctx *c;
	uint32_t *cnt;		/* the rows the tree grows on */
	uint32_t *est;		/* honest trees: the rows of its leaves */
	uint32_t *perm;		/* n, sampling without replacement */
	uint32_t *sub;		/* honest trees: est rows per node */
	struct ent **e[2];	/* p lists, twice: a split copies across */
	unsigned char *left;
	struct rf_node *node;
	struct rf_leafrow *leaf;
	struct item *stack;
	uint32_t *srow;		/* 2 per node: a split's row_a, row_b */
	size_t *feat;
	double *xo;		/* n * p: the OOB rows' inputs */
	double *col, *vo;	/* n: a saved column, permuted predictions */
	struct rng r;
	int rnd;		/* this tree cuts at random points */
};

/* The best split found in a node. */
struct split {
	double num, den, thr;	/* gain num / den, see scan() */
	double wl, sl;		/* left child's sum of w and of w (y - ybar) */
	uint32_t row_a, row_b;	/* rows of the values on either side */
	long feat;
	size_t nl;
};

static void presort(struct ctx *c);
static int xsort_cmp(const void *a, const void *b);
static void ranks(struct ctx *c, size_t f, const struct xsort *s);
static void work_init(struct work *w, struct ctx *c);
static void work_free(struct work *w);
static size_t fill(struct work *w, double *W, double *S);
static void grow(struct work *w, struct rf_tree *tree);
static size_t honest(struct work *w, size_t nn, size_t *np);
static size_t prune(struct work *w, size_t nn);
static size_t encode(const struct work *w, const struct rf_node *node,
    size_t nn, unsigned char *out);
static unsigned char *put_varint(unsigned char *b, uint32_t v);
static unsigned char *put_double(unsigned char *b, double x);
static int grow_node(struct work *w, const struct item *it,
    struct split *best);
static void scan(const struct ent *e, size_t f, size_t lo, size_t hi,
    double W, double ybar, const struct rf_params *prm, struct split *best);
static void scan_random(const struct ent *e, size_t f, size_t lo,
    size_t hi, double W, double ybar, const struct rf_params *prm,
    double u, struct split *best);
static double random_cut(struct rng *r, double a, double b);
static int consider(struct split *best, size_t f, size_t nl, double W,
    double wl, double sl);
static struct ent *list(const struct work *w, uint64_t mask, size_t f);
static uint64_t child_mask(const struct work *w, uint64_t mask, size_t bf);
static void partition(struct work *w, const struct split *s, uint64_t mask,
    size_t lo, size_t hi);
static void split_list(const struct ent *restrict src, size_t n,
    const unsigned char *restrict left, struct ent *restrict dst, size_t nl);
static double make_leaf(struct work *w, uint64_t mask, size_t lo, size_t hi,
    size_t npool);
static int part(const struct work *w, uint32_t r);
static void tree_oob(struct work *w, const struct rf_tree *tree,
    struct tout *o);
static void tree_importance(struct work *w, const struct rf_tree *tree,
    struct tout *o);
static int worker(void *arg);
static void one_tree(struct work *w, size_t t);
static void reduce(struct ctx *c, size_t t);
static void train_fold(struct ctx *c, size_t t, const struct tout *o);
static double oob_mse_now(const struct ctx *c);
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
		ranks(c, f, s);
	}
}

/* Input f's distinct values and each row's rank among them, which the
 * model file stores instead of thresholds and inputs. */
static void
ranks(struct ctx *c, size_t f, const struct xsort *s)
{
	struct rf_model *m = c->m;
	size_t i, k = 0;

	m->vals[f] = ereallocarray(NULL, c->n, sizeof(double));
	for (i = 0; i < c->n; i++) {
		if (i == 0 || s[i].x != s[i - 1].x)
			m->vals[f][k++] = s[i].x;
		m->rank[s[i].row * c->p + f] = (uint32_t)(k - 1);
	}
	m->nvals[f] = k;
	m->vals[f] = ereallocarray(m->vals[f], k, sizeof(double));
}

static void
work_init(struct work *w, struct ctx *c)
{
	size_t f, n = c->n;
	int b;

	memset(w, 0, sizeof(*w));
	w->c = c;
	w->cnt = ereallocarray(NULL, n, sizeof(*w->cnt));
	w->perm = c->prm->replace && !c->prm->honest ? NULL :
	    ereallocarray(NULL, n, sizeof(*w->perm));
	w->est = c->prm->honest ? ereallocarray(NULL, n, sizeof(*w->est)) :
	    NULL;
	w->sub = c->prm->honest ? ereallocarray(NULL, 2 * n + 1,
	    sizeof(*w->sub)) : NULL;
	for (b = 0; b < 2; b++) {
		w->e[b] = ereallocarray(NULL, c->p, sizeof(*w->e[b]));
		for (f = 0; f < c->p; f++)
			w->e[b][f] = ereallocarray(NULL, n, sizeof(**w->e[b]));
	}
	w->left = emalloc(n);
	w->stack = ereallocarray(NULL, 2 * n + 1, sizeof(*w->stack));
	w->srow = ereallocarray(NULL, 2 * n + 1, 2 * sizeof(*w->srow));
	w->feat = ereallocarray(NULL, c->p, sizeof(*w->feat));
	w->xo = ereallocarray(NULL, n, c->p * sizeof(*w->xo));
	w->col = ereallocarray(NULL, n, sizeof(*w->col));
	w->vo = ereallocarray(NULL, n, sizeof(*w->vo));
}

static void
work_free(struct work *w)
{
	size_t f;
	int b;

	for (b = 0; b < 2; b++) {
		for (f = 0; f < w->c->p; f++)
			free(w->e[b][f]);
		free(w->e[b]);
	}
	free(w->cnt);
	free(w->est);
	free(w->sub);
	free(w->perm);
	free(w->left);
	free(w->stack);
	free(w->srow);
	free(w->feat);
	free(w->xo);
	free(w->col);
	free(w->vo);
}

/* Build each feature's sorted list of the distinct in-bag rows; their
 * number, and the sums of w and w y over them (in input 0's order). */
static size_t
fill(struct work *w, double *W, double *S)
{
	const struct ctx *c = w->c;
	size_t f, i, m = 0;

	for (f = 0; f < c->p; f++) {
		const struct xsort *s = c->sorted[f];
		struct ent *e = w->e[0][f];

		/* Branch-free: a row is out of bag by chance, 37 % of the
		 * time; its entry is written and then overwritten. */
		m = 0;
		for (i = 0; i < c->n; i++) {
			uint32_t r = s[i].row;

			e[m].x = s[i].x;
			e[m].y = c->d->y[r];
			e[m].row = r;
			e[m].w = w->cnt[r];
			m += e[m].w != 0;
		}
	}
	*W = *S = 0;
	for (i = 0; i < m; i++) {
		*W += w->e[0][0][i].w;
		*S += w->e[0][0][i].w * w->e[0][0][i].y;
	}
	return m;
}

/*
 * Find the best split of [lo, hi) on feature f (entries sorted by x).
 * Eq. 2's summed squared error of the children is the node's minus the
 * gain sL^2 W / (wL wR), with sL the left sum of w (y - ybar); the best
 * position maximises the gain, compared as a fraction so that no
 * candidate costs a division.  Only positions between distinct values
 * whose two sides both satisfy the minimum leaf size qualify.
 */
static void
scan(const struct ent *e, size_t f, size_t lo, size_t hi, double W,
    double ybar, const struct rf_params *prm, struct split *best)
{
	double minleaf = (double)prm->minleaf, wl = 0, sl = 0;
	size_t i, first = lo, last = hi - 1;

	if (prm->leaf_rows) {
		first = lo + prm->minleaf - 1;
		last = hi - prm->minleaf;
		for (i = lo; i < first; i++) {
			wl += e[i].w;
			sl += e[i].w * (e[i].y - ybar);
		}
		minleaf = 0;
	}
	for (i = first; i < last; i++) {
		wl += e[i].w;
		sl += e[i].w * (e[i].y - ybar);
		if (e[i].x == e[i + 1].x || wl < minleaf)
			continue;
		if (W - wl < minleaf)
			break;
		consider(best, f, i + 1 - lo, W, wl, sl);
	}
}

/* Make the split of feature f with nl entries left (their sums of w
 * and of w (y - ybar) wl and sl, of W in the node) the best when its
 * gain is larger (scan()'s fraction); return 1 when it did. */
static int
consider(struct split *best, size_t f, size_t nl, double W, double wl,
    double sl)
{
	double num = sl * sl, den = wl * (W - wl);

	if (num * best->den > best->num * den) {
		best->num = num;
		best->den = den;
		best->wl = wl;
		best->sl = sl;
		best->feat = (long)f;
		best->nl = nl;
		return 1;
	}
	return 0;
}

/*
 * The extremely randomised trees' cut (Geurts, Ernst and Wehenkel 2006):
 * uniform between the node's smallest and largest value a < b of the
 * input, from the tree's stream; a cut that rounds to b becomes a, so
 * that both sides hold a value (a <= u < b).
 */
static double
random_cut(struct rng *r, double a, double b)
{
	double u = a + rng_uniform(r) * (b - a);

	return u < b ? u : a;
}

/*
 * scan() for one cut u of feature f: the rows with x <= u go left; a
 * candidate only when both sides satisfy the minimum leaf size.
 */
static void
scan_random(const struct ent *e, size_t f, size_t lo, size_t hi, double W,
    double ybar, const struct rf_params *prm, double u, struct split *best)
{
	double wl = 0, sl = 0;
	size_t i;

	for (i = lo; i < hi && e[i].x <= u; i++) {
		wl += e[i].w;
		sl += e[i].w * (e[i].y - ybar);
	}
	if (prm->leaf_rows ? i - lo < prm->minleaf || hi - i < prm->minleaf :
	    wl < (double)prm->minleaf || W - wl < (double)prm->minleaf)
		return;
	if (consider(best, f, i - lo, W, wl, sl))
		best->thr = u;
}

/*
 * Decide node it: 1 with *best filled when it splits, 0 for a leaf.
 * Features are drawn at random without replacement until mtry features
 * that are not constant in the node have been scanned (a constant one
 * does not count), or none is left; with random splits each is scanned
 * at one random cut only.  A node that is not pure always splits when
 * some candidate is valid, as in scikit-learn.
 */
static int
grow_node(struct work *w, const struct item *it, struct split *best)
{
	const struct ctx *c = w->c;
	const struct rf_params *prm = c->prm;
	const struct ent *e = list(w, it->mask, 0);
	size_t i, j, lo = it->lo, hi = it->hi, tried = 0;
	double W = it->W, S = it->S, ybar;

	/* pure: the targets rarely agree for long, so this is quick */
	for (i = lo + 1; i < hi && e[i].y == e[lo].y; i++)
		;
	if (i == hi || (prm->leaf_rows ? (double)(hi - lo) : W) <
	    2.0 * (double)prm->minleaf)
		return 0;
	if (prm->max_depth > 0 && it->depth >= prm->max_depth)
		return 0;
	ybar = S / W;
	if (prm->mse_stop > 0) {
		double sse = 0;

		for (i = lo; i < hi; i++)
			sse += e[i].w * (e[i].y - ybar) * (e[i].y - ybar);
		if (sse / W < prm->mse_stop * c->mse_scale)
			return 0;
	}
	best->num = -1;	/* below any candidate: the first valid one wins */
	best->den = 1;
	best->feat = -1;
	for (j = 0; j < c->p; j++)
		w->feat[j] = j;
	for (j = 0; j < c->p && tried < c->mtry; j++) {
		size_t k = j + (size_t)rng_below(&w->r, c->p - j);
		size_t f = w->feat[k];

		w->feat[k] = w->feat[j];
		w->feat[j] = f;
		e = list(w, it->mask, f);
		if (e[lo].x == e[hi - 1].x)
			continue;
		tried++;
		if (w->rnd)
			scan_random(e, f, lo, hi, W, ybar, prm,
			    random_cut(&w->r, e[lo].x, e[hi - 1].x), best);
		else
			scan(e, f, lo, hi, W, ybar, prm, best);
	}
	if (best->feat < 0)
		return 0;
	e = list(w, it->mask, (size_t)best->feat) + lo + best->nl;
	if (!w->rnd)
		best->thr = rf_midpoint(e[-1].x, e[0].x);
	best->row_a = e[-1].row;
	best->row_b = e[0].row;
	return 1;
}

/* Feature f's list for a node whose buffers are given by mask: with at
 * most 64 inputs each has its own bit, beyond that they move together. */
static struct ent *
list(const struct work *w, uint64_t mask, size_t f)
{
	return w->e[(mask >> (w->c->p <= 64 ? f : 0)) & 1][f];
}

/* The children's mask: every list moves to the other buffer except the
 * split feature's, already in order (with more than 64 inputs it is
 * copied too). */
static uint64_t
child_mask(const struct work *w, uint64_t mask, size_t bf)
{
	size_t p = w->c->p;

	if (p > 64)
		return mask ^ 1;
	return mask ^ ((p == 64 ? ~(uint64_t)0 : ((uint64_t)1 << p) - 1) &
	    ~((uint64_t)1 << bf));
}

/* Copy [lo, hi) of every feature's list to its other buffer, left rows
 * first, each side still sorted; the split feature's list stays. */
static void
partition(struct work *w, const struct split *s, uint64_t mask, size_t lo,
    size_t hi)
{
	size_t f, i, bf = (size_t)s->feat, mid = lo + s->nl, p = w->c->p;
	uint64_t cm = child_mask(w, mask, bf);
	const struct ent *e = list(w, mask, bf);
	unsigned char *left = w->left;

	for (i = lo; i < hi; i++)
		left[e[i].row] = i < mid;
	if (p > 64)
		memcpy(list(w, cm, bf) + lo, e + lo, (hi - lo) * sizeof(*e));
	for (f = 0; f < p; f++) {
		if (f == bf)
			continue;
		split_list(list(w, mask, f) + lo, hi - lo, left,
		    list(w, cm, f) + lo, s->nl);
	}
}

/* Copy the n entries of src to dst, those whose row is marked in left
 * first (nl of them), each side in its order.  Branch-free: which side
 * a row goes is a coin toss. */
static void
split_list(const struct ent *restrict src, size_t n,
    const unsigned char *restrict left, struct ent *restrict dst, size_t nl)
{
	struct ent *l = dst, *r = dst + nl;
	size_t i;

	for (i = 0; i < n; i++) {
		size_t go = left[src[i].row];
		struct ent *to = go ? l : r;

		*to = src[i];
		l += go;
		r += 1 - go;
	}
}

/*
 * Turn [lo, hi) into leaf rows at w->leaf[npool...] and return the leaf
 * value: the arithmetic of rf_leaf_value (the loader's) on the same
 * values in the same order, so a loaded model is bit-identical.
 */
static double
make_leaf(struct work *w, uint64_t mask, size_t lo, size_t hi, size_t npool)
{
	const struct ent *e = list(w, mask, 0);
	struct rf_leafrow *lr = w->leaf + npool;
	double sw = 0, swy = 0, y0 = e[lo].y;
	size_t i;
	int same = 1;

	for (i = lo; i < hi; i++) {
		lr[i - lo].row = e[i].row;
		lr[i - lo].count = e[i].w;
		same &= e[i].y == y0;
		sw += e[i].w;
		swy += e[i].w * e[i].y;
	}
	return same ? y0 : swy / sw;
}

/*
 * The tree as the model file stores it, in node order: per split its
 * input + 1 and the ranks of the values on either side of the
 * threshold (random and mixed rules: the threshold as 8 bytes), per leaf
 * 0.  Done after growing, in one pass, so that the rank lookups (misses
 * in a large table) overlap instead of stalling every split.
 */
static size_t
encode(const struct work *w, const struct rf_node *node, size_t nn,
    unsigned char *out)
{
	const uint32_t *rank = w->c->m->rank;
	size_t i, p = w->c->p;
	unsigned char *b = out;

	for (i = 0; i < nn; i++) {
		uint32_t ra, rb, f;

		if (node[i].feat < 0) {
			*b++ = 0;
			continue;
		}
		f = (uint32_t)node[i].feat;
		b = put_varint(b, f + 1);
		if (w->c->prm->split_rule != RF_SPLIT_BEST) {
			b = put_double(b, node[i].v);
			continue;
		}
		ra = rank[w->srow[2 * i] * p + f];
		rb = rank[w->srow[2 * i + 1] * p + f];
		b = put_varint(b, ra);
		b = put_varint(b, rb - ra);
	}
	return (size_t)(b - out);
}

/* Write v as an unsigned LEB128 varint at b (at most ENC_MAX bytes);
 * return the byte after it. */
static unsigned char *
put_varint(unsigned char *b, uint32_t v)
{
	while (v >= 0x80) {
		*b++ = (unsigned char)(v | 0x80);
		v >>= 7;
	}
	*b++ = (unsigned char)v;
	return b;
}

/* Write x as 8 bytes, least significant first; return the byte after. */
static unsigned char *
put_double(unsigned char *b, double x)
{
	uint64_t u;
	int i;

	memcpy(&u, &x, sizeof(u));
	for (i = 0; i < 8; i++)
		*b++ = (unsigned char)(u >> (8 * i));
	return b;
}

/*
 * Honest leaves: the structure grown on cnt's rows gets est's rows in
 * its leaves instead (listed in input 0's order, as the loader lists
 * them, and valued by rf_leaf_value as the loader values them), after
 * every split with a side that no est row reaches is replaced by its
 * other side (prune).  Return the new node count; *np the leaf rows.
 */
static size_t
honest(struct work *w, size_t nn, size_t *np)
{
	const struct ctx *c = w->c;
	const struct xsort *s = c->sorted[0];
	uint32_t *sub = w->sub;
	size_t i, k, p = c->p, off = 0;

	memset(sub, 0, nn * sizeof(*sub));
	for (i = 0; i < c->n; i++)
		if (w->est[s[i].row] > 0)
			sub[rf_walk(w->node, c->d->x + s[i].row * p) -
			    w->node]++;
	nn = prune(w, nn);
	for (i = 0; i < nn; i++)
		if (w->node[i].feat < 0) {
			w->node[i].right = (int32_t)off;
			w->node[i].feat = -(int32_t)sub[i];
			off += sub[i];
			sub[i] = 0;
		}
	w->leaf = ereallocarray(w->leaf, off + 1, sizeof(*w->leaf));
	for (i = 0; i < c->n; i++) {
		uint32_t r = s[i].row;
		size_t l;

		if (w->est[r] == 0)
			continue;
		l = (size_t)(rf_walk(w->node, c->d->x + r * p) - w->node);
		k = (size_t)w->node[l].right + sub[l]++;
		w->leaf[k].row = r;
		w->leaf[k].count = w->est[r];
	}
	for (i = 0; i < nn; i++)
		if (w->node[i].feat < 0)
			w->node[i].v = rf_leaf_value(w->leaf +
			    w->node[i].right, sub[i], c->d->y);
	*np = off;
	return nn;
}

/*
 * Prune the nn nodes of w->node whose leaves hold sub[leaf] est rows:
 * sub becomes the rows under each node, a split with an empty side
 * gives way to its other side, and the kept nodes are renumbered in
 * pre-order (with their srow and sub); return their number.
 */
static size_t
prune(struct work *w, size_t nn)
{
	struct rf_node *nd = w->node;
	struct item *st = w->stack;
	uint32_t *sub = w->sub, *srow = w->srow;
	size_t i, j = 0, sp = 0;

	for (i = nn; i-- > 0;)
		if (nd[i].feat >= 0)
			sub[i] = sub[i + 1] + sub[nd[i].right];
	/* lo: the old index; parent: the new split waiting for it as its
	 * right child (a new index never passes an old one: in place) */
	st[sp++] = (struct item){ 0, 0, 0, -1, 0, 0, 0 };
	while (sp > 0) {
		struct item it = st[--sp];
		size_t o = it.lo, l = o + 1, r;

		while (nd[o].feat >= 0 && (sub[l] == 0 ||
		    sub[nd[o].right] == 0)) {
			o = sub[l] == 0 ? (size_t)nd[o].right : l;
			l = o + 1;
		}
		r = nd[o].feat >= 0 ? (size_t)nd[o].right : 0;
		if (it.parent >= 0)
			nd[it.parent].right = (int32_t)j;
		nd[j] = nd[o];
		sub[j] = sub[o];
		srow[2 * j] = srow[2 * o];
		srow[2 * j + 1] = srow[2 * o + 1];
		if (nd[j].feat >= 0) {
			st[sp++] = (struct item){ (uint32_t)r, 0, 0,
			    (int32_t)j, 0, 0, 0 };
			st[sp++] = (struct item){ (uint32_t)(o + 1), 0, 0,
			    -1, 0, 0, 0 };
		}
		j++;
	}
	return j;
}

/* Grow one tree depth-first (pre-order, so a left child follows its
 * parent) into w's buffers, then copy it out trimmed. */
static void
grow(struct work *w, struct rf_tree *tree)
{
	double W, S;
	size_t m = fill(w, &W, &S), nn = 0, np = 0, sp = 0, i;

	/* The tree is grown in its own arrays, which the model keeps. */
	w->node = ereallocarray(NULL, 2 * m + 1, sizeof(*w->node));
	w->leaf = ereallocarray(NULL, m + 1, sizeof(*w->leaf));
	w->stack[sp++] = (struct item){ 0, (uint32_t)m, 0, -1, 0, W, S };
	while (sp > 0) {
		struct item it = w->stack[--sp];
		struct rf_node *nd = w->node + nn;
		struct split s;
		uint32_t mid;

		if (it.parent >= 0)
			w->node[it.parent].right = (int32_t)nn;
		nn++;
		if (grow_node(w, &it, &s)) {
			uint64_t cm = child_mask(w, it.mask, (size_t)s.feat);
			/* the children's sums, from the scan's left sums */
			double sl = s.sl + s.wl * (it.S / it.W);

			w->srow[2 * (nn - 1)] = s.row_a;
			w->srow[2 * (nn - 1) + 1] = s.row_b;
			partition(w, &s, it.mask, it.lo, it.hi);
			nd->v = s.thr;
			nd->feat = (int32_t)s.feat;
			nd->right = -1;
			mid = it.lo + (uint32_t)s.nl;
			w->stack[sp++] = (struct item){ mid, it.hi,
			    it.depth + 1, (int32_t)(nn - 1), cm,
			    it.W - s.wl, it.S - sl };
			w->stack[sp++] = (struct item){ it.lo, mid,
			    it.depth + 1, -1, cm, s.wl, sl };
		} else {
			nd->right = (int32_t)np;
			nd->feat = -(int32_t)(it.hi - it.lo);
			nd->v = make_leaf(w, it.mask, it.lo, it.hi, np);
			np += it.hi - it.lo;
		}
	}
	if (w->c->prm->honest)
		nn = honest(w, nn, &np);
	/* a split takes at most 3 varints of 5 bytes (a random one a varint
	 * and 8 bytes), a leaf 1 byte (its value is written with the model,
	 * rfio.c) */
	tree->enc = ereallocarray(NULL, nn, 3 * ENC_MAX);
	tree->nenc = encode(w, w->node, nn, tree->enc);
	/* Shrinking gives the unused tail back without a copy. */
	tree->nnodes = nn;
	tree->nleaf = np;
	for (i = 0; i < nn; i++)
		if (w->node[i].feat < 0 && (size_t)-w->node[i].feat >
		    tree->maxleaf)
			tree->maxleaf = (size_t)-w->node[i].feat;
	tree->node = ereallocarray(w->node, nn, sizeof(*tree->node));
	tree->leaf = ereallocarray(w->leaf, np, sizeof(*tree->leaf));
	w->node = NULL;
	w->leaf = NULL;
	tree->enc = erealloc(tree->enc, tree->nenc);
}

/* Row r's part in the worker's tree: 0 out of bag, 1 in its leaves, 2
 * (honest trees) in its structure half only. */
static int
part(const struct work *w, uint32_t r)
{
	if (w->est == NULL)
		return w->cnt[r] > 0;
	return w->est[r] > 0 ? 1 : w->cnt[r] > 0 ? 2 : 0;
}

/* The tree's predictions for its out-of-bag rows, then for the rows of
 * an honest tree's structure half (which its leaves do not list), their
 * inputs gathered in Z-order into w->xo for the interleaved walk. */
static void
tree_oob(struct work *w, const struct rf_tree *tree, struct tout *o)
{
	const struct ctx *c = w->c;
	size_t i, j, k = 0, p = c->p, np[3] = { 0, 0, 0 };
	int want;

	for (i = 0; i < c->n; i++)
		np[part(w, (uint32_t)i)]++;
	o->noob = np[0];
	o->nextra = np[2];
	k = np[0] + np[2];
	o->oob_row = ereallocarray(NULL, k + 1, sizeof(*o->oob_row));
	o->oob_pred = ereallocarray(NULL, k + 1, sizeof(*o->oob_pred));
	for (want = 0, k = 0; want <= 2; want += 2)
		for (i = 0; i < c->n; i++) {
			uint32_t r = c->zorder[i];

			if (part(w, r) != want)
				continue;
			o->oob_row[k] = r;
			for (j = 0; j < p; j++)
				w->xo[k * p + j] = c->d->x[r * p + j];
			k++;
		}
	rf_walk_block(tree->node, w->xo, p, k, o->oob_pred, NULL);
}

/* Breiman's permutation importance on this tree's OOB rows: the
 * increase of the tree's OOB MSE when input f is permuted among them. */
static void
tree_importance(struct work *w, const struct rf_tree *tree, struct tout *o)
{
	const struct ctx *c = w->c;
	size_t i, f, k = o->noob, p = c->p;
	double base = 0, *col = w->col, *v = w->vo;

	o->imp = ecalloc(p, sizeof(*o->imp));
	if (k < 2)
		return;
	for (i = 0; i < k; i++) {
		double d = o->oob_pred[i] - c->d->y[o->oob_row[i]];

		base += d * d;
	}
	for (f = 0; f < p; f++) {
		double sse = 0;

		for (i = 0; i < k; i++)
			col[i] = w->xo[i * p + f];
		for (i = k - 1; i > 0; i--) {
			size_t r = (size_t)rng_below(&w->r, i + 1);
			double t = w->xo[i * p + f];

			w->xo[i * p + f] = w->xo[r * p + f];
			w->xo[r * p + f] = t;
		}
		rf_walk_block(tree->node, w->xo, p, k, v, NULL);
		for (i = 0; i < k; i++) {
			double d = v[i] - c->d->y[o->oob_row[i]];

			sse += d * d;
			w->xo[i * p + f] = col[i];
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
	w->rnd = c->prm->split_rule == RF_SPLIT_RANDOM ||
	    (c->prm->split_rule == RF_SPLIT_MIXED && t % 2 == 1);
	rf_tree_draw(c->prm, c->n, w->cnt, w->est, w->perm, &w->r);
	grow(w, &o.tree);
	if (c->fit != NULL && c->prm->keep_inbag) {
		size_t i;

		o.inbag = ereallocarray(NULL, c->n, sizeof(*o.inbag));
		for (i = 0; i < c->n; i++)
			o.inbag[i] = w->cnt[i] + (w->est != NULL ? w->est[i] :
			    0);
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
	return stats_mse(c->oob_sum, c->d->y, c->n);
}

/* The forest's predictions for its own training rows, for free: an
 * in-bag row's leaf is the one that lists it, an OOB row's value (and
 * an honest tree's structure row's) was just computed.  Same arithmetic
 * and order as rf_predict. */
static void
train_fold(struct ctx *c, size_t t, const struct tout *o)
{
	const struct rf_tree *tr = &o->tree;
	double inv = 1.0 / (double)(t + 1), *s = c->train_sum;
	size_t i, k;

	for (i = 0; i < tr->nnodes; i++) {
		const struct rf_node *nd = tr->node + i;

		if (nd->feat >= 0)
			continue;
		for (k = 0; k < (size_t)-nd->feat; k++) {
			uint32_t r = tr->leaf[nd->right + k].row;

			s[r] += (nd->v - s[r]) * inv;
		}
	}
	for (i = 0; i < o->noob + o->nextra; i++) {
		uint32_t r = o->oob_row[i];

		s[r] += (o->oob_pred[i] - s[r]) * inv;
	}
}

/* Fold tree t into the model and the OOB sums: called in tree order
 * under the lock, so every sum has a fixed order. */
static void
reduce(struct ctx *c, size_t t)
{
	struct tout *o = c->out + t;
	size_t i;

	c->m->tree[t] = o->tree;
	if (c->train_sum != NULL)
		train_fold(c, t, o);
	for (i = 0; i < o->noob; i++) {
		uint32_t r = o->oob_row[i];

		if (c->oob_k[r]++ == 0)
			c->oob_sum[r] = 0;
		c->oob_sum[r] += (o->oob_pred[i] - c->oob_sum[r]) /
		    (double)c->oob_k[r];
	}
	if (c->fit != NULL && c->fit->oob_curve != NULL)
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
	progress_show(&c->pg, "tree", t + 1, c->prm->ntrees);
}

void
rf_model_targets(struct rf_model *m, const double *y)
{
	size_t i, t;

	if (m->y == NULL)
		m->y = ereallocarray(NULL, m->nrows, sizeof(*m->y));
	memcpy(m->y, y, m->nrows * sizeof(*m->y));
	/* the moments hold the old targets' sums: made again when needed */
	rf_mom_free(m->mom, m->ntrees);
	m->mom = NULL;
	m->ymin = m->ymax = y[0];
	for (i = 1; i < m->nrows; i++) {
		if (y[i] < m->ymin)
			m->ymin = y[i];
		if (y[i] > m->ymax)
			m->ymax = y[i];
	}
	/* the leaves then hold these targets' means, as a loaded copy's;
	 * a loaded model's stored values no longer hold */
	if (m->tree != NULL)
		rf_leaf_rows(m);
	for (t = 0; m->tree != NULL && t < m->ntrees; t++) {
		struct rf_tree *tr = m->tree + t;

		if (m->file == NULL)
			free(tr->venc);
		tr->venc = NULL;

		for (i = 0; i < tr->nnodes; i++)
			if (tr->node[i].feat < 0)
				tr->node[i].v = rf_leaf_value(tr->leaf +
				    tr->node[i].right,
				    (size_t)-tr->node[i].feat, m->y);
	}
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
	rf_model_targets(m, d->y);
	m->ntrees = prm->ntrees;
	m->tree = ecalloc(prm->ntrees, sizeof(*m->tree));
	m->nvals = ecalloc(d->p, sizeof(*m->nvals));
	m->vals = ecalloc(d->p, sizeof(*m->vals));
	m->rank = ereallocarray(NULL, d->n, d->p * sizeof(*m->rank));
	return m;
}

struct rf_model *
rf_train(const struct rf_data *d, const struct rf_params *prm,
    struct rf_fit *fit)
{
	struct ctx c;
	struct work *w;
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
	c.draws = rf_draws(prm, d->n);
	c.m = model_new(d, prm);
	c.fit = fit;
	range = c.m->ymax - c.m->ymin;
	c.mse_scale = prm->normalize && range > 0 ? range * range : 1;
	if (fit != NULL) {
		memset(fit, 0, sizeof(*fit));
		if (prm->oob_curve)
			fit->oob_curve = ereallocarray(NULL, prm->ntrees,
			    sizeof(*fit->oob_curve));
		if (prm->keep_inbag)
			fit->inbag = ereallocarray(NULL, prm->ntrees * d->n,
			    sizeof(*fit->inbag));
	}
	c.out = ecalloc(prm->ntrees, sizeof(*c.out));
	c.oob_sum = ereallocarray(NULL, d->n, sizeof(*c.oob_sum));
	for (i = 0; i < d->n; i++)
		c.oob_sum[i] = NUM_NAN;
	c.oob_k = ecalloc(d->n, sizeof(*c.oob_k));
	c.train_sum = fit != NULL ? ecalloc(d->n, sizeof(*c.train_sum)) : NULL;
	c.imp_sum = ecalloc(d->p, sizeof(*c.imp_sum));
	progress_start(&c.pg, prm->progress);
	presort(&c);
	rf_env_build(c.m, d->x, d->n);
	c.zorder = rf_zorder(c.m, d->x, d->n);
	if (mtx_init(&c.mu, mtx_plain) != thrd_success)
		die("cannot create a mutex");
	nth = (size_t)prm->nthreads < prm->ntrees ? (size_t)prm->nthreads :
	    prm->ntrees;
	if (nth > RF_MAXTHREADS)
		nth = RF_MAXTHREADS;
	w = ereallocarray(NULL, nth, sizeof(*w));
	for (i = 0; i < nth; i++)
		work_init(w + i, &c);
	thr_run(worker, w, sizeof(*w), nth);
	for (i = 0; i < nth; i++)
		work_free(w + i);
	free(w);
	mtx_destroy(&c.mu);
	c.m->oob_mse = oob_mse_now(&c);
	if (fit != NULL) {
		fit->oob_mse = fit->oob_mse_plain = c.m->oob_mse;
		fit->oob_pred = c.oob_sum;
		fit->train_pred = c.train_sum;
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
	free(c.zorder);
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
	free(fit->train_pred);
	free(fit->oob_curve);
	free(fit->importance);
	free(fit->inbag);
	memset(fit, 0, sizeof(*fit));
}
