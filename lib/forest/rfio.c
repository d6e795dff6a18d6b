/* rfio: the model file (man/rf-model.5): writing, and loading with validation. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "num.h"
#include "ofile.h"
#include "rf.h"
#include "rfint.h"

#define FNV_OFFSET 0xcbf29ce484222325u
#define FNV_PRIME 0x100000001b3u
/* Version 6's checksum multiplies by this odd constant (2^64 / golden
 * ratio) per 8-byte word. */
#define MIX_K 0x9e3779b97f4a7c15u
/* "end " + 16 hex digits + "\n" */
#define ENDLEN 21

/* The checksum of the end line, fed in pieces: before version 6 the
 * 64-bit FNV-1a hash of the bytes; from version 6, for speed, each
 * 8-byte little-endian word (the last padded with zero bytes) xored in,
 * multiplied by MIX_K and folded (h ^= h >> 32), then the byte count
 * the same way.  Every piece but the last must be a multiple of 8. */
struct sum {
	int words;
	uint64_t h;
	size_t len;
};

/* Buffered output that hashes what it writes; fp NULL only counts. */
struct wout {
	FILE *fp;
	struct sum h;
	size_t total, n;
	unsigned char buf[1 << 16];
};

/* A cursor over the file in memory; share: the trees keep pointers into
 * it (rf_load, which keeps the file with the model) instead of copies. */
struct rin {
	unsigned char *b;
	size_t pos, end;
	const char *name;
	int share;
};

static void sum_start(struct sum *h, long version);
static uint64_t sum_word(uint64_t h, uint64_t w);
static void sum_add(struct sum *h, const unsigned char *b, size_t n);
static uint64_t sum_end(const struct sum *h);
static long file_version(const unsigned char *buf, size_t len);
static void w_bytes(struct wout *w, const void *p, size_t n);
static void w_flush(struct wout *w);
static void w_text(struct wout *w, const char *s);
static void w_key(struct wout *w, const char *key, double x);
static void w_varint(struct wout *w, uint64_t v);
static void w_penalty(struct wout *w, const char *key, double x);
static double r_penalty(struct rin *r, const char *key);
static void w_double(struct wout *w, double x);
static long w_version(const struct rf_model *m);
static void w_header(struct wout *w, const struct rf_model *m,
    size_t nbin);
static unsigned char *leaf_values(const struct rf_model *m,
    const struct rf_tree *t, size_t *len);
static void w_binary(struct wout *w, const struct rf_model *m);
static void w_name(struct wout *w, const char *key, double min,
    double max, const char *name);
static _Noreturn void bad(const struct rin *r, const char *msg);
static char *r_line(struct rin *r);
static char *r_field(struct rin *r, char **s);
static double r_num(struct rin *r, char **s, int nan_ok);
static size_t r_count(struct rin *r, char **s, size_t max);
static size_t r_key_count(struct rin *r, const char *key, size_t max);
static double r_key_num(struct rin *r, const char *key, int nan_ok);
static char *r_name_line(struct rin *r, const char *key, double *min,
    double *max);
static uint64_t r_varint(struct rin *r, uint64_t max, const char *what);
static double r_double(struct rin *r);
static unsigned char *r_keep(const struct rin *r, size_t start, size_t n);
static void r_header(struct rin *r, struct rf_model *m, long ver, size_t *nodes,
    size_t *leaves, size_t *nbin);
static void r_smooth(struct rin *r, struct rf_params *p, long ver);
static void r_splits(struct rin *r, struct rf_params *p);
static void r_bandwidth(struct rin *r, struct rf_params *p, size_t np);
static void r_params(struct rin *r, struct rf_model *m, long ver);
static void r_hulls(struct rin *r, struct rf_model *m);
struct regrow;
static void r_tree(struct rin *r, struct rf_model *m, struct rf_tree *t,
    int32_t *pending);
static void r_values(struct rin *r, struct rf_model *m, struct rf_tree *t);
static void r_leaves(struct rf_model *m, size_t t, struct regrow *g);
static void r_data(struct rin *r, struct rf_model *m);
static uint32_t *order0(const struct rf_model *m);
static void r_trees(struct rin *r, struct rf_model *m);
static void regrow(struct rf_model *m);
static struct rf_model *parse(unsigned char *buf, size_t len,
    const char *name, int share);
static _Noreturn void too_large(const char *path);

static void
sum_start(struct sum *h, long version)
{
	h->words = version >= RF_VERSION_VALUES;
	h->h = FNV_OFFSET;
	h->len = 0;
}

static uint64_t
sum_word(uint64_t h, uint64_t w)
{
	h = (h ^ w) * MIX_K;
	return h ^ (h >> 32);
}

static void
sum_add(struct sum *h, const unsigned char *b, size_t n)
{
	const uint16_t one = 1;
	const int little = *(const unsigned char *)&one == 1;
	uint64_t x;
	size_t i, k;

	h->len += n;
	if (!h->words) {
		for (i = 0; i < n; i++)
			h->h = (h->h ^ b[i]) * FNV_PRIME;
		return;
	}
	/* whole words as one load each where the machine is little-endian */
	for (i = 0, x = h->h; i + 8 <= n; i += 8) {
		uint64_t w = 0;

		if (little)
			memcpy(&w, b + i, 8);
		else
			for (k = 0; k < 8; k++)
				w |= (uint64_t)b[i + k] << (8 * k);
		x = sum_word(x, w);
	}
	if (i < n) {
		uint64_t w = 0;

		for (k = 0; i + k < n; k++)
			w |= (uint64_t)b[i + k] << (8 * k);
		x = sum_word(x, w);
	}
	h->h = x;
}

static uint64_t
sum_end(const struct sum *h)
{
	return h->words ? sum_word(h->h, (uint64_t)h->len) : h->h;
}

/* The version a model file's magic line names, or 0. */
static long
file_version(const unsigned char *buf, size_t len)
{
	size_t i, k = strlen(RF_MAGIC);
	long v = 0;

	if (len <= k || memcmp(buf, RF_MAGIC " ", k + 1) != 0)
		return 0;
	for (i = k + 1; i < len && i < k + 8 && buf[i] >= '0' &&
	    buf[i] <= '9'; i++)
		v = v * 10 + (buf[i] - '0');
	return v;
}

uint64_t
rf_checksum(const unsigned char *buf, size_t len)
{
	struct sum h;

	sum_start(&h, file_version(buf, len));
	sum_add(&h, buf, len);
	return sum_end(&h);
}

static void
w_flush(struct wout *w)
{
	/* the first pass only counts */
	if (w->fp != NULL && w->n > 0) {
		sum_add(&w->h, w->buf, w->n);
		fwrite(w->buf, 1, w->n, w->fp);
	}
	w->total += w->n;
	w->n = 0;
}

static void
w_bytes(struct wout *w, const void *p, size_t n)
{
	const unsigned char *s = p;

	while (n > 0) {
		size_t k = sizeof(w->buf) - w->n;

		if (k > n)
			k = n;
		memcpy(w->buf + w->n, s, k);
		w->n += k;
		s += k;
		n -= k;
		if (w->n == sizeof(w->buf))
			w_flush(w);
	}
}

static void
w_text(struct wout *w, const char *s)
{
	w_bytes(w, s, strlen(s));
}

static void
w_key(struct wout *w, const char *key, double x)
{
	char buf[NUM_BUFSZ];

	w_text(w, key);
	w_text(w, " ");
	w_text(w, num_format(buf, x, 0));
	w_text(w, "\n");
}

/* A penalty: a number, or inf. */
static void
w_penalty(struct wout *w, const char *key, double x)
{
	if (!isinf(x)) {
		w_key(w, key, x);
		return;
	}
	w_text(w, key);
	w_text(w, " inf\n");
}

static void
w_varint(struct wout *w, uint64_t v)
{
	unsigned char b[10];
	size_t n = 0;

	do {
		b[n] = (unsigned char)(v & 0x7f);
		v >>= 7;
		if (v != 0)
			b[n] |= 0x80;
		n++;
	} while (v != 0);
	w_bytes(w, b, n);
}

static void
w_double(struct wout *w, double x)
{
	unsigned char b[8];
	uint64_t u;
	int i;

	memcpy(&u, &x, sizeof(u));
	for (i = 0; i < 8; i++)
		b[i] = (unsigned char)(u >> (8 * i));
	w_bytes(w, b, 8);
}

static void
w_name(struct wout *w, const char *key, double min, double max,
    const char *name)
{
	char a[NUM_BUFSZ], b[NUM_BUFSZ];

	if (strchr(name, '\n') != NULL || strchr(name, '\r') != NULL ||
	    *name == '\0')
		die("column name '%s' cannot be stored in a model", name);
	w_text(w, key);
	w_text(w, " ");
	w_text(w, num_format(a, min, 0));
	w_text(w, " ");
	w_text(w, num_format(b, max, 0));
	w_text(w, " ");
	w_text(w, name);
	w_text(w, "\n");
}

/* A trained forest is written as version 6; a loaded one as its file
 * was (its trees' encodings are that version's). */
static long
w_version(const struct rf_model *m)
{
	return m->version != 0 ? m->version : RF_VERSION_VALUES;
}

static void
w_header(struct wout *w, const struct rf_model *m, size_t nbin)
{
	const struct rf_params *p = &m->prm;
	char buf[64];
	size_t i, k, leaves = 0;
	long ver = w_version(m);

	snprintf(buf, sizeof(buf), "%s %ld\n", RF_MAGIC, ver);
	w_text(w, buf);
	w_key(w, "inputs", (double)m->p);
	for (i = 0; i < m->p; i++)
		w_name(w, "input", m->xmin[i], m->xmax[i], m->names[i]);
	w_name(w, "target", m->ymin, m->ymax, m->target);
	w_key(w, "trees", (double)m->ntrees);
	w_key(w, "mtry", (double)p->mtry);
	w_key(w, "min_leaf", (double)p->minleaf);
	w_text(w, p->leaf_rows ? "leaf_rule rows\n" : "leaf_rule draws\n");
	w_key(w, "max_depth", (double)p->max_depth);
	w_key(w, "mse_stop", p->mse_stop);
	w_key(w, "sample_fraction", p->sample_fraction);
	w_key(w, "replace", p->replace);
	w_key(w, "normalize", p->normalize);
	snprintf(buf, sizeof(buf), "seed %llu\n", (unsigned long long)p->seed);
	w_text(w, buf);
	if (ver >= RF_VERSION_SPLIT) {
		w_text(w, "split_rule ");
		w_text(w, rf_split_name(p->split_rule));
		w_text(w, "\n");
		w_key(w, "honest", p->honest);
	}
	if (p->smooth != RF_SMOOTH_NONE || ver >= RF_VERSION_SPLIT) {
		w_text(w, "smooth ");
		w_text(w, rf_smooth_name(p->smooth));
		w_text(w, "\n");
		w_penalty(w, "penalty", p->penalty);
		w_penalty(w, "penalty2", p->penalty2);
		if (ver >= RF_VERSION_KERNEL) {
			w_text(w, "bandwidth");
			/* one per input; past RF_SMOOTH_MAXP (no smooth
			 * forest has so many) 0 */
			for (i = 0; i < m->p; i++) {
				char num[NUM_BUFSZ];

				w_text(w, " ");
				w_text(w, num_format(num, i < RF_SMOOTH_MAXP ?
				    p->bandwidth[i] : 0, 0));
			}
			w_text(w, "\n");
		}
	}
	w_key(w, "oob_mse", m->oob_mse);
	w_key(w, "rows", (double)m->nrows);
	w_key(w, "nodes", (double)rf_nnodes(m));
	for (i = 0; i < m->ntrees; i++)
		leaves += m->tree[i].nleaf;
	w_key(w, "leaf_rows", (double)(m->rows_pending ? m->nleafrows :
	    leaves));
	w_key(w, "hulls", (double)m->nhull);
	for (i = 0; i < m->nhull; i++) {
		const struct rf_hull *h = m->hull + i;
		char num[NUM_BUFSZ];

		snprintf(buf, sizeof(buf), "hull %u %u %zu", (unsigned)h->i,
		    (unsigned)h->j, h->n);
		w_text(w, buf);
		for (k = 0; k < 2 * h->n; k++) {
			w_text(w, " ");
			w_text(w, num_format(num, h->pt[k], 0));
		}
		w_text(w, "\n");
	}
	w_key(w, "data", (double)nbin);
}

/*
 * Version 6: tree t's leaf values in node order, each a varint k: k >= 1
 * for the target of training row k - 1, which a leaf whose rows share
 * one target holds exactly (rf_leaf_value), 0 for a mean, whose 8 bytes
 * follow.  Allocated, *len bytes.
 */
static unsigned char *
leaf_values(const struct rf_model *m, const struct rf_tree *t, size_t *len)
{
	unsigned char *b = ereallocarray(NULL, t->nnodes, 10), *e = b;
	size_t i;

	for (i = 0; i < t->nnodes; i++) {
		const struct rf_node *nd = t->node + i;
		uint64_t u, row;
		int k, mean;

		if (nd->feat >= 0)
			continue;
		row = t->leaf[nd->right].row;
		mean = memcmp(&nd->v, m->y + row, sizeof(nd->v)) != 0;
		u = mean ? 0 : row + 1;
		do {
			*e = (unsigned char)(u & 0x7f);
			u >>= 7;
			*e++ |= u != 0 ? 0x80 : 0;
		} while (u != 0);
		if (!mean)
			continue;
		memcpy(&u, &nd->v, sizeof(u));
		for (k = 0; k < 8; k++)
			*e++ = (unsigned char)(u >> (8 * k));
	}
	*len = (size_t)(e - b);
	return b;
}

/* The binary part: the inputs' distinct values and each row's ranks
 * among them, the training targets, then every tree's encoding (and
 * from version 6 its leaf values). */
static void
w_binary(struct wout *w, const struct rf_model *m)
{
	size_t i, f, t;

	for (f = 0; f < m->p; f++) {
		w_varint(w, m->nvals[f]);
		for (i = 0; i < m->nvals[f]; i++)
			w_double(w, m->vals[f][i]);
	}
	for (i = 0; i < m->nrows * m->p; i++)
		w_varint(w, m->rank[i]);
	for (i = 0; i < m->nrows; i++)
		w_double(w, m->y[i]);
	for (t = 0; t < m->ntrees; t++) {
		const struct rf_tree *tr = m->tree + t;
		unsigned char *vb;
		size_t nv;

		w_varint(w, tr->nnodes);
		w_varint(w, tr->nenc);
		w_bytes(w, tr->enc, tr->nenc);
		if (w_version(m) < RF_VERSION_VALUES)
			continue;
		if (tr->venc != NULL) {
			w_varint(w, tr->nvenc);
			w_bytes(w, tr->venc, tr->nvenc);
			continue;
		}
		vb = leaf_values(m, tr, &nv);
		w_varint(w, nv);
		w_bytes(w, vb, nv);
		free(vb);
	}
}

void
rf_write(const struct rf_model *m, FILE *fp)
{
	struct wout *w = ecalloc(1, sizeof(*w));
	char end[ENDLEN + 1];
	size_t nbin;

	w_binary(w, m);
	w_flush(w);
	nbin = w->total;
	w->fp = fp;
	w->total = 0;
	sum_start(&w->h, w_version(m));
	w_header(w, m, nbin);
	w_binary(w, m);
	w_flush(w);
	snprintf(end, sizeof(end), "end %016llx\n", (unsigned long long)
	    sum_end(&w->h));
	fwrite(end, 1, ENDLEN, fp);
	free(w);
}

void
rf_save(const struct rf_model *m, const char *path)
{
	struct ofile of;
	FILE *fp = ofile_open(&of, path);

	rf_write(m, fp);
	ofile_commit(&of);
}

static _Noreturn void
bad(const struct rin *r, const char *msg)
{
	die_at(r->name, 0, "%s", msg);
}

/* The next header line, NUL-terminated in place of its newline. */
static char *
r_line(struct rin *r)
{
	unsigned char *s = r->b + r->pos;
	const unsigned char *nl = memchr(s, '\n', r->end - r->pos);

	if (nl == NULL)
		bad(r, "truncated model file");
	r->pos = (size_t)(nl - r->b) + 1;
	s[nl - s] = '\0';
	return (char *)s;
}

static char *
r_field(struct rin *r, char **s)
{
	char *f = *s, *sp;

	if (f == NULL || *f == '\0')
		bad(r, "damaged model file (a header line is short)");
	sp = strchr(f, ' ');
	if (sp != NULL) {
		*sp = '\0';
		*s = sp + 1;
	} else
		*s = NULL;
	return f;
}

static double
r_num(struct rin *r, char **s, int nan_ok)
{
	double x;
	enum num_status st = num_parse(r_field(r, s), &x);

	if (st == NUM_OK || (nan_ok && st == NUM_MISSING))
		return x;
	bad(r, "damaged model file (a number is not valid)");
}

static size_t
r_count(struct rin *r, char **s, size_t max)
{
	long v;

	if (num_parse_long(r_field(r, s), 0, max > 0x7fffffffL ?
	    0x7fffffffL : (long)max, &v) != 0)
		bad(r, "damaged model file (a count is out of range)");
	return (size_t)v;
}

static size_t
r_key_count(struct rin *r, const char *key, size_t max)
{
	char *s = r_line(r);
	size_t v;

	if (strcmp(r_field(r, &s), key) != 0)
		die_at(r->name, 0, "damaged model file (expected '%s')", key);
	v = r_count(r, &s, max);
	if (s != NULL)
		bad(r, "damaged model file (trailing text in the header)");
	return v;
}

static double
r_key_num(struct rin *r, const char *key, int nan_ok)
{
	char *s = r_line(r);
	double v;

	if (strcmp(r_field(r, &s), key) != 0)
		die_at(r->name, 0, "damaged model file (expected '%s')", key);
	v = r_num(r, &s, nan_ok);
	if (s != NULL)
		bad(r, "damaged model file (trailing text in the header)");
	return v;
}

static char *
r_name_line(struct rin *r, const char *key, double *min, double *max)
{
	char *s = r_line(r);

	if (strcmp(r_field(r, &s), key) != 0)
		die_at(r->name, 0, "damaged model file (expected '%s')", key);
	*min = r_num(r, &s, 0);
	*max = r_num(r, &s, 0);
	/* a CR in a name is refused as the writer refuses it (w_name) */
	if (s == NULL || *s == '\0' || strchr(s, '\r') != NULL ||
	    !(*min <= *max))
		bad(r, "damaged model file (bad range or name)");
	return estrdup(s);
}

/* Version 3: the smoothing and its penalty (from version 5 also for
 * the paper's forest, "none"). */
static void
r_smooth(struct rin *r, struct rf_params *p, long ver)
{
	char *s = r_line(r);

	if (strncmp(s, "smooth ", 7) != 0 ||
	    (p->smooth = rf_smooth_kind(s + 7)) < (ver >= RF_VERSION_SPLIT ?
	    RF_SMOOTH_NONE : RF_SMOOTH_LINEAR))
		bad(r, "damaged model file (expected 'smooth')");
	p->penalty = r_penalty(r, "penalty");
	p->penalty2 = r_penalty(r, "penalty2");
}

/* Version 4: the kernel's sd per input over its range, in [0, 1]; 0
 * past RF_SMOOTH_MAXP inputs, which p->bandwidth does not hold. */
static void
r_bandwidth(struct rin *r, struct rf_params *p, size_t np)
{
	char *s = r_line(r);
	size_t f;

	if (strcmp(r_field(r, &s), "bandwidth") != 0)
		bad(r, "damaged model file (expected 'bandwidth')");
	for (f = 0; f < np; f++) {
		double h;

		if (s == NULL)
			bad(r, "damaged model file (too few bandwidths)");
		h = r_num(r, &s, 0);
		if (!(h >= 0 && h <= 1) || (f >= RF_SMOOTH_MAXP && h != 0))
			bad(r, "damaged model file (a bandwidth is not valid)");
		if (f < RF_SMOOTH_MAXP)
			p->bandwidth[f] = h;
	}
	if (s != NULL)
		bad(r, "damaged model file (trailing text in the header)");
}

/* Version 5: the split rule and honesty. */
static void
r_splits(struct rin *r, struct rf_params *p)
{
	char *s = r_line(r);

	if (strncmp(s, "split_rule ", 11) != 0 ||
	    (p->split_rule = rf_split_rule(s + 11)) < 0)
		bad(r, "damaged model file (expected 'split_rule')");
	p->honest = (int)r_key_count(r, "honest", 1);
}

static double
r_penalty(struct rin *r, const char *key)
{
	char *s = r_line(r), *v;
	double x;

	if (strcmp(r_field(r, &s), key) != 0 || s == NULL)
		bad(r, "damaged model file (expected a penalty)");
	v = r_field(r, &s);
	if (strcmp(v, "inf") == 0)
		x = HUGE_VAL;
	else if (num_parse(v, &x) != NUM_OK || !(x >= 0))
		bad(r, "damaged model file (a penalty is not valid)");
	if (s != NULL)
		bad(r, "damaged model file (trailing text in the header)");
	return x;
}

static void
r_params(struct rin *r, struct rf_model *m, long ver)
{
	struct rf_params *p = &m->prm;
	long seed;
	char *s;

	rf_params_default(p);
	m->ntrees = p->ntrees = r_key_count(r, "trees", 0x7fffffff);
	p->mtry = r_key_count(r, "mtry", m->p);
	p->minleaf = r_key_count(r, "min_leaf", 0x7fffffff);
	s = r_line(r);
	if (strcmp(s, "leaf_rule draws") == 0 || strcmp(s, "leaf_rule rows")
	    == 0)
		p->leaf_rows = s[10] == 'r';
	else
		bad(r, "damaged model file (expected 'leaf_rule')");
	p->max_depth = r_key_count(r, "max_depth", 0x7fffffff);
	p->mse_stop = r_key_num(r, "mse_stop", 0);
	p->sample_fraction = r_key_num(r, "sample_fraction", 0);
	p->replace = (int)r_key_count(r, "replace", 1);
	p->normalize = (int)r_key_count(r, "normalize", 1);
	s = r_line(r);
	if (strncmp(s, "seed ", 5) != 0 || num_parse_long(s + 5, 0,
	    0x7fffffffffffffffL, &seed) != 0)
		bad(r, "damaged model file (expected 'seed')");
	p->seed = (uint64_t)seed;
	if (ver >= RF_VERSION_SPLIT)
		r_splits(r, p);
	if (ver >= 3)
		r_smooth(r, p, ver);
	if (ver >= RF_VERSION_KERNEL)
		r_bandwidth(r, p, m->p);
	if (m->ntrees < 1 || p->mtry < 1 || p->minleaf < 1 ||
	    !(p->sample_fraction > 0 && p->sample_fraction <= 1) ||
	    !(p->mse_stop >= 0) || (p->smooth != RF_SMOOTH_NONE && m->p >
	    RF_SMOOTH_MAXP))
		bad(r, "damaged model file (impossible parameters)");
}

static void
r_hulls(struct rin *r, struct rf_model *m)
{
	size_t k, i;

	m->nhull = r_key_count(r, "hulls", m->p * m->p);
	m->hull = ecalloc(m->nhull + 1, sizeof(*m->hull));
	for (k = 0; k < m->nhull; k++) {
		struct rf_hull *h = m->hull + k;
		char *s = r_line(r);

		if (strcmp(r_field(r, &s), "hull") != 0)
			bad(r, "damaged model file (expected 'hull')");
		h->i = (uint32_t)r_count(r, &s, m->p - 1);
		h->j = (uint32_t)r_count(r, &s, m->p - 1);
		h->n = r_count(r, &s, r->end);
		h->pt = ereallocarray(NULL, 2 * h->n + 1, sizeof(*h->pt));
		for (i = 0; i < 2 * h->n; i++)
			h->pt[i] = r_num(r, &s, 0);
		if (s != NULL || h->i >= h->j)
			bad(r, "damaged model file (bad hull)");
	}
}

static void
r_header(struct rin *r, struct rf_model *m, long ver, size_t *nodes,
    size_t *leaves, size_t *nbin)
{
	size_t i;

	m->p = r_key_count(r, "inputs", 65535);
	if (m->p < 1)
		bad(r, "damaged model file (no inputs)");
	m->names = ecalloc(m->p, sizeof(*m->names));
	m->xmin = ereallocarray(NULL, m->p, sizeof(*m->xmin));
	m->xmax = ereallocarray(NULL, m->p, sizeof(*m->xmax));
	for (i = 0; i < m->p; i++)
		m->names[i] = r_name_line(r, "input", m->xmin + i, m->xmax + i);
	m->target = r_name_line(r, "target", &m->ymin, &m->ymax);
	r_params(r, m, ver);
	m->oob_mse = r_key_num(r, "oob_mse", 1);
	m->nrows = r_key_count(r, "rows", 0x7fffffff);
	*nodes = r_key_count(r, "nodes", 0x7fffffff);
	*leaves = r_key_count(r, "leaf_rows", 0x7fffffff);
	r_hulls(r, m);
	*nbin = r_key_count(r, "data", 0x7fffffff);
	if (m->nrows < 1 || *nbin != r->end - r->pos)
		bad(r, "damaged model file (wrong data size)");
}

static uint64_t
r_varint(struct rin *r, uint64_t max, const char *what)
{
	uint64_t v = 0;
	int shift = 0;

	for (;;) {
		unsigned b;

		if (r->pos >= r->end || shift > 56)
			bad(r, "damaged model file (bad tree data)");
		b = r->b[r->pos++];
		v |= (uint64_t)(b & 0x7f) << shift;
		shift += 7;
		if (!(b & 0x80))
			break;
	}
	if (v > max)
		die_at(r->name, 0, "damaged model file (%s)", what);
	return v;
}

static double
r_double(struct rin *r)
{
	uint64_t u = 0;
	double x;
	int i;

	if (r->end - r->pos < 8)
		bad(r, "damaged model file (bad tree data)");
	for (i = 0; i < 8; i++)
		u |= (uint64_t)r->b[r->pos + i] << (8 * i);
	r->pos += 8;
	memcpy(&x, &u, sizeof(x));
	if (!isfinite(x))
		bad(r, "damaged model file (a number is not finite)");
	return x;
}

/* The n bytes of the file at start, for the model to keep: shared with
 * rf_load's file, else a copy. */
static unsigned char *
r_keep(const struct rin *r, size_t start, size_t n)
{
	unsigned char *b;

	if (r->share)
		return r->b + start;
	b = emalloc(n + 1);
	memcpy(b, r->b + start, n);
	return b;
}

/*
 * One tree's encoding, in pre-order.  A split's left child is the next
 * node; its right child follows the leaf that ends the left subtree, so
 * a stack of splits waiting for their right child rebuilds every index,
 * and the tree must end exactly at its last node.
 */
static void
r_tree(struct rin *r, struct rf_model *m, struct rf_tree *t,
    int32_t *pending)
{
	size_t i, sp = 0, start;
	struct rin e;

	t->nnodes = (size_t)r_varint(r, 2 * m->nrows - 1, "bad tree size");
	t->nenc = (size_t)r_varint(r, r->end - r->pos, "bad tree size");
	if (t->nnodes < 1)
		bad(r, "damaged model file (bad tree size)");
	start = r->pos;
	e = *r;
	e.end = start + t->nenc;
	t->node = ereallocarray(NULL, t->nnodes, sizeof(*t->node));
	for (i = 0; i < t->nnodes; i++) {
		struct rf_node *nd = t->node + i;
		uint64_t tag = r_varint(&e, m->p, "split feature out of range");
		size_t f, ra, d;

		if (tag > 0 && m->prm.split_rule != RF_SPLIT_BEST) {
			f = (size_t)tag - 1;
			nd->v = r_double(&e);
			if (!(nd->v >= m->xmin[f] && nd->v < m->xmax[f]))
				bad(r, "damaged model file (threshold out of "
				    "range)");
		} else if (tag > 0) {
			f = (size_t)tag - 1;
			ra = (size_t)r_varint(&e, m->nvals[f] - 1,
			    "threshold out of range");
			d = (size_t)r_varint(&e, m->nvals[f] - 1 - ra,
			    "threshold out of range");
			if (d == 0)
				bad(r, "damaged model file (threshold out of "
				    "range)");
			nd->v = rf_midpoint(m->vals[f][ra], m->vals[f][ra + d]);
		}
		if (tag > 0) {
			nd->feat = (int32_t)(tag - 1);
			nd->right = -1;
			pending[sp++] = (int32_t)i;
			continue;
		}
		nd->feat = -1;
		nd->right = 0;
		if (sp > 0)
			t->node[pending[--sp]].right = (int32_t)(i + 1);
		else if (i + 1 != t->nnodes)
			bad(r, "damaged model file (a tree ends early)");
	}
	if (sp != 0)
		bad(r, "damaged model file (a tree is incomplete)");
	if (e.pos != e.end)
		bad(r, "damaged model file (bad tree data)");
	t->enc = r_keep(r, start, t->nenc);
	r->pos = e.end;
	if (m->version >= RF_VERSION_VALUES)
		r_values(r, m, t);
}

/* Version 6: the values of tree t's leaves (leaf_values), which stand in
 * for their rows until rf_leaf_rows rebuilds them. */
static void
r_values(struct rin *r, struct rf_model *m, struct rf_tree *t)
{
	/* a mean may round a few units past the values it averages */
	double slack = 0x1p-48 * fmax(fabs(m->ymin), fabs(m->ymax));
	size_t i, start;
	struct rin e;

	t->nvenc = (size_t)r_varint(r, r->end - r->pos, "bad tree size");
	start = r->pos;
	e = *r;
	e.end = start + t->nvenc;
	for (i = 0; i < t->nnodes; i++) {
		struct rf_node *nd = t->node + i;
		size_t k;

		if (nd->feat >= 0)
			continue;
		k = (size_t)r_varint(&e, m->nrows, "a leaf's row out of range");
		nd->v = k > 0 ? m->y[k - 1] : r_double(&e);
		if (!(nd->v >= m->ymin - slack && nd->v <= m->ymax + slack))
			bad(r, "damaged model file (a leaf value outside the "
			    "targets' range)");
	}
	if (e.pos != e.end)
		bad(r, "damaged model file (bad tree data)");
	t->venc = r_keep(r, start, t->nvenc);
	r->pos = e.end;
}

/* Scratch for regrowing the leaves of every tree. */
struct regrow {
	double *x;		/* nrows * p training inputs */
	uint32_t *order;	/* rows by (input 0, row) */
	uint32_t *zorder;	/* rows in Z-order */
	uint32_t *cnt, *est, *perm, *leafof, *k;
	double *xb;
	uint32_t *rows;
};

/*
 * The leaves' rows are not stored: tree t's sample is drawn again from
 * the seed (rf_tree_draw, as in training), each in-bag row (of an honest
 * tree: of its estimation half) is dropped down the tree, and the rows
 * are listed in each leaf in the order of input 0, as training lists
 * them, so that the leaf values come out bit-identical.
 */
static void
r_leaves(struct rf_model *m, size_t t, struct regrow *g)
{
	struct rf_tree *tr = m->tree + t;
	size_t i, j, n = m->nrows, nb = 0, np = 0, p = m->p;
	const uint32_t *cnt = m->prm.honest ? g->est : g->cnt;
	struct rng rg;

	rng_seed(&rg, m->prm.seed, t);
	rf_tree_draw(&m->prm, n, g->cnt, g->est, g->perm, &rg);
	for (i = 0; i < n; i++) {
		uint32_t row = g->zorder[i];

		if (cnt[row] == 0)
			continue;
		for (j = 0; j < p; j++)
			g->xb[nb * p + j] = g->x[row * p + j];
		g->rows[nb++] = row;
	}
	rf_walk_block(tr->node, g->xb, p, nb, NULL, g->k);
	for (i = 0; i < n; i++)
		g->leafof[i] = UINT32_MAX;
	for (i = 0; i < nb; i++)
		g->leafof[g->rows[i]] = g->k[i];
	memset(g->k, 0, tr->nnodes * sizeof(*g->k));
	for (i = 0; i < nb; i++)
		g->k[g->leafof[g->rows[i]]]++;
	for (i = 0; i < tr->nnodes; i++)
		if (tr->node[i].feat < 0) {
			if (g->k[i] == 0)
				die_at(m->source, 0, "damaged model file (a leaf "
				    "holds no training row)");
			tr->node[i].right = (int32_t)np;
			tr->node[i].feat = -(int32_t)g->k[i];
			if (g->k[i] > tr->maxleaf)
				tr->maxleaf = g->k[i];
			np += g->k[i];
			g->k[i] = 0;
		}
	tr->nleaf = np;
	tr->leaf = ereallocarray(NULL, np + 1, sizeof(*tr->leaf));
	for (i = 0; i < n; i++) {
		uint32_t row = g->order[i], l = g->leafof[row];
		struct rf_leafrow *lr;

		if (l == UINT32_MAX)
			continue;
		lr = tr->leaf + tr->node[l].right + g->k[l]++;
		lr->row = row;
		lr->count = cnt[row];
	}
	for (i = 0; i < tr->nnodes; i++) {
		struct rf_node *nd = tr->node + i;
		double v;

		if (nd->feat >= 0)
			continue;
		v = rf_leaf_value(tr->leaf + nd->right, (size_t)-nd->feat, m->y);
		if (tr->venc != NULL && memcmp(&v, &nd->v, sizeof(v)) != 0)
			die_at(m->source, 0, "damaged model file (a leaf value "
			    "does not match its training rows)");
		nd->v = v;
	}
}

/* Inputs, ranks and targets of the training rows. */
static void
r_data(struct rin *r, struct rf_model *m)
{
	size_t f, i, n = m->nrows;

	m->nvals = ecalloc(m->p, sizeof(*m->nvals));
	m->vals = ecalloc(m->p, sizeof(*m->vals));
	for (f = 0; f < m->p; f++) {
		m->nvals[f] = (size_t)r_varint(r, n, "bad value count");
		if (m->nvals[f] < 1)
			bad(r, "damaged model file (bad value count)");
		m->vals[f] = ereallocarray(NULL, m->nvals[f], sizeof(double));
		for (i = 0; i < m->nvals[f]; i++) {
			m->vals[f][i] = r_double(r);
			if (i > 0 && !(m->vals[f][i] > m->vals[f][i - 1]))
				bad(r, "damaged model file (values out of "
				    "order)");
		}
	}
	m->rank = ereallocarray(NULL, n, m->p * sizeof(*m->rank));
	for (i = 0; i < n * m->p; i++)
		m->rank[i] = (uint32_t)r_varint(r, m->nvals[i % m->p] - 1,
		    "input rank out of range");
	m->y = ereallocarray(NULL, n, sizeof(*m->y));
	for (i = 0; i < n; i++)
		if (!((m->y[i] = r_double(r)) >= m->ymin && m->y[i] <= m->ymax))
			bad(r, "damaged model file (a target outside its "
			    "range)");
}

/* Counting sort of the rows by their rank on input 0, then row. */
static uint32_t *
order0(const struct rf_model *m)
{
	size_t i, n = m->nrows, nv = m->nvals[0];
	size_t *start = ecalloc(nv + 1, sizeof(*start));
	uint32_t *o = ereallocarray(NULL, n + 1, sizeof(*o));

	for (i = 0; i < n; i++)
		start[m->rank[i * m->p] + 1]++;
	for (i = 0; i < nv; i++)
		start[i + 1] += start[i];
	for (i = 0; i < n; i++)
		o[start[m->rank[i * m->p]]++] = (uint32_t)i;
	free(start);
	return o;
}

/* Every tree's nodes, and (before version 6, or for a smooth forest,
 * whose predictions need them) its leaves' rows. */
static void
r_trees(struct rin *r, struct rf_model *m)
{
	size_t i;
	int32_t *pending = ereallocarray(NULL, 2 * m->nrows + 1,
	    sizeof(*pending));

	m->tree = ecalloc(m->ntrees, sizeof(*m->tree));
	for (i = 0; i < m->ntrees; i++)
		r_tree(r, m, m->tree + i, pending);
	free(pending);
	if (r->pos != r->end)
		bad(r, "damaged model file (wrong data size)");
	m->rows_pending = 1;
	if (m->version < RF_VERSION_VALUES || m->prm.smooth != RF_SMOOTH_NONE)
		rf_leaf_rows(m);
}

void
rf_leaf_rows(struct rf_model *m)
{
	size_t i, sl = 0;

	if (!m->rows_pending)
		return;
	regrow(m);
	for (i = 0; i < m->ntrees; i++)
		sl += m->tree[i].nleaf;
	if (sl != m->nleafrows)
		die_at(m->source, 0, "damaged model file (counts do not match "
		    "the trees)");
	m->rows_pending = 0;
	rf_finish(m);
}

/* Every tree's leaves' rows, drawn again (r_leaves). */
static void
regrow(struct rf_model *m)
{
	struct regrow g;
	size_t i, j, n = m->nrows, p = m->p, big = 0;

	for (i = 0; i < m->ntrees; i++)
		big = big > m->tree[i].nnodes ? big : m->tree[i].nnodes;
	g.x = ereallocarray(NULL, n, p * sizeof(*g.x));
	for (i = 0; i < n; i++)
		for (j = 0; j < p; j++)
			g.x[i * p + j] = m->vals[j][m->rank[i * p + j]];
	g.order = order0(m);
	g.zorder = rf_zorder(m, g.x, n);
	g.cnt = ereallocarray(NULL, n, sizeof(*g.cnt));
	g.est = ereallocarray(NULL, n, sizeof(*g.est));
	g.perm = ereallocarray(NULL, n, sizeof(*g.perm));
	g.leafof = ereallocarray(NULL, n, sizeof(*g.leafof));
	g.rows = ereallocarray(NULL, n, sizeof(*g.rows));
	g.k = ereallocarray(NULL, (big > n ? big : n) + 1, sizeof(*g.k));
	g.xb = ereallocarray(NULL, n, p * sizeof(*g.xb));
	for (i = 0; i < m->ntrees; i++)
		r_leaves(m, i, &g);
	free(g.x);
	free(g.order);
	free(g.zorder);
	free(g.cnt);
	free(g.est);
	free(g.perm);
	free(g.leafof);
	free(g.rows);
	free(g.k);
	free(g.xb);
}

struct rf_model *
rf_parse(unsigned char *buf, size_t len, const char *name)
{
	return parse(buf, len, name, 0);
}

static struct rf_model *
parse(unsigned char *buf, size_t len, const char *name, int share)
{
	struct rin r = { buf, 0, len, name, share };
	struct rf_model *m;
	size_t i, nodes, leaves, nbin, sn = 0;
	unsigned long long sum;
	char magic[sizeof(RF_MAGIC) + 8], hex[17], *s;
	long ver;

	snprintf(magic, sizeof(magic), "%s ", RF_MAGIC);
	if (len < strlen(magic) || memcmp(buf, magic, strlen(magic)) != 0)
		bad(&r, "not a model file (bad magic)");
	if (len < ENDLEN || memcmp(buf + len - ENDLEN, "end ", 4) != 0 ||
	    buf[len - 1] != '\n')
		bad(&r, "truncated model file (no end line)");
	/* the buffer is not a string: sscanf would read past its end */
	memcpy(hex, buf + len - ENDLEN + 4, 16);
	hex[16] = '\0';
	if (sscanf(hex, "%16llx", &sum) != 1
	    || sum != rf_checksum(buf, len - ENDLEN))
		bad(&r, "damaged model file (checksum mismatch)");
	r.end = len - ENDLEN;
	s = r_line(&r) + strlen(magic);
	/* in plain digits, as the checksum read it (file_version) */
	if (num_parse_long(s, 0, 1000000, &ver) != 0 ||
	    ver < RF_VERSION_PLAIN || ver > RF_VERSION_VALUES ||
	    file_version(buf, len) != ver)
		die_at(name, 0, "unsupported model version '%s'", s);
	m = ecalloc(1, sizeof(*m));
	m->version = ver;
	m->source = estrdup(name);
	r_header(&r, m, ver, &nodes, &leaves, &nbin);
	m->nleafrows = leaves;
	/* refuse counts the data cannot hold before allocating for them: a
	 * row's target takes 8 bytes, a tree at least 2 */
	if (m->nrows > nbin / 8 || m->ntrees > nbin / 2)
		bad(&r, "damaged model file (counts larger than the data)");
	r_data(&r, m);
	r_trees(&r, m);
	for (i = 0; i < m->ntrees; i++)
		sn += m->tree[i].nnodes;
	if (sn != nodes)
		bad(&r, "damaged model file (counts do not match the trees)");
	rf_finish(m);
	if (m->prm.smooth != RF_SMOOTH_NONE)
		rf_smooth_prepare(m);
	return m;
}

static _Noreturn void
too_large(const char *path)
{
	die("%s: model file larger than the limit of %zu MiB", err_name(path),
	    RF_MAX_MODEL_BYTES >> 20);
}

struct rf_model *
rf_load(const char *path)
{
	FILE *fp = efopen_read(path);
	unsigned char *buf = NULL;
	size_t len = 0, cap = 0, k;
	struct rf_model *m;

	/* a file that can seek tells its size before anything is read; a
	 * pipe is read up to one byte past the limit */
	if (fseek(fp, 0, SEEK_END) == 0) {
		if (ftell(fp) > (long)RF_MAX_MODEL_BYTES)
			too_large(path);
		rewind(fp);
	}
	do {
		if (cap - len < 65536 && cap <= RF_MAX_MODEL_BYTES) {
			cap = cap * 2 + 65536;
			if (cap > RF_MAX_MODEL_BYTES + 1)
				cap = RF_MAX_MODEL_BYTES + 1;
			buf = erealloc(buf, cap);
		}
		k = fread(buf + len, 1, cap - len, fp);
		len += k;
		if (len > RF_MAX_MODEL_BYTES)
			too_large(path);
	} while (k > 0);
	if (ferror(fp))
		die("cannot read '%s':", path);
	if (fp != stdin)
		fclose(fp);
	/* the model keeps the file: its trees' encodings point into it */
	m = parse(buf, len, err_name(path), 1);
	m->file = buf;
	rf_compile_work(m, RF_COMPILE_BYTES, RF_COMPILE_WORK);
	return m;
}
