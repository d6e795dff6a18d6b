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
/* "end " + 16 hex digits + "\n" */
#define ENDLEN 21

/* Buffered output that hashes what it writes; fp NULL only counts. */
struct wout {
	FILE *fp;
	uint64_t h;
	size_t total, n;
	unsigned char buf[1 << 16];
};

/* A cursor over the file in memory. */
struct rin {
	unsigned char *b;
	size_t pos, end;
	const char *name;
};

static void w_bytes(struct wout *w, const void *p, size_t n);
static void w_flush(struct wout *w);
static void w_text(struct wout *w, const char *s);
static void w_key(struct wout *w, const char *key, double x);
static void w_varint(struct wout *w, uint64_t v);
static void w_double(struct wout *w, double x);
static void w_header(struct wout *w, const struct rf_model *m,
    size_t nbin);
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
static void r_header(struct rin *r, struct rf_model *m, size_t *nodes,
    size_t *leaves, size_t *nbin);
static void r_params(struct rin *r, struct rf_model *m);
static void r_hulls(struct rin *r, struct rf_model *m);
static void r_tree(struct rin *r, struct rf_model *m, struct rf_tree *t,
    uint32_t *seen, uint32_t stamp, int32_t *pending);
static void r_leaf(struct rin *r, struct rf_model *m, struct rf_tree *t,
    struct rf_node *nd, uint32_t *seen, uint32_t stamp);

uint64_t
rf_checksum(const unsigned char *buf, size_t len)
{
	uint64_t h = FNV_OFFSET;
	size_t i;

	for (i = 0; i < len; i++)
		h = (h ^ buf[i]) * FNV_PRIME;
	return h;
}

static void
w_flush(struct wout *w)
{
	size_t i;

	for (i = 0; i < w->n; i++)
		w->h = (w->h ^ w->buf[i]) * FNV_PRIME;
	if (w->fp != NULL && w->n > 0)
		fwrite(w->buf, 1, w->n, w->fp);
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

static void
w_header(struct wout *w, const struct rf_model *m, size_t nbin)
{
	const struct rf_params *p = &m->prm;
	char buf[64];
	size_t i, k, leaves = 0;

	snprintf(buf, sizeof(buf), "%s %d\n", RF_MAGIC, RF_VERSION);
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
	w_key(w, "oob_mse", m->oob_mse);
	w_key(w, "rows", (double)m->nrows);
	w_key(w, "nodes", (double)rf_nnodes(m));
	for (i = 0; i < m->ntrees; i++)
		leaves += m->tree[i].nleaf;
	w_key(w, "leaf_rows", (double)leaves);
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

/* The binary part: training targets, then every tree in pre-order. */
static void
w_binary(struct wout *w, const struct rf_model *m)
{
	size_t i, t;

	for (i = 0; i < m->nrows; i++)
		w_double(w, m->y[i]);
	for (t = 0; t < m->ntrees; t++) {
		const struct rf_tree *tr = m->tree + t;

		w_varint(w, tr->nnodes);
		w_varint(w, tr->nleaf);
		for (i = 0; i < tr->nnodes; i++) {
			const struct rf_node *nd = tr->node + i;
			size_t k, len;

			if (nd->feat >= 0) {
				w_varint(w, (uint64_t)nd->feat + 1);
				w_double(w, nd->v);
				continue;
			}
			len = (size_t)-nd->feat;
			w_varint(w, 0);
			w_varint(w, len);
			for (k = 0; k < len; k++) {
				w_varint(w, tr->leaf[nd->right + k].row);
				w_varint(w, tr->leaf[nd->right + k].count);
			}
		}
	}
}

void
rf_write(const struct rf_model *m, FILE *fp)
{
	struct wout *w = ecalloc(1, sizeof(*w));
	char end[ENDLEN + 1];
	size_t nbin;

	w->h = FNV_OFFSET;
	w_binary(w, m);
	w_flush(w);
	nbin = w->total;
	w->fp = fp;
	w->total = 0;
	w->h = FNV_OFFSET;
	w_header(w, m, nbin);
	w_binary(w, m);
	w_flush(w);
	snprintf(end, sizeof(end), "end %016llx\n", (unsigned long long)w->h);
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
	if (s == NULL || *s == '\0' || !(*min <= *max))
		bad(r, "damaged model file (bad range or name)");
	return estrdup(s);
}

static void
r_params(struct rin *r, struct rf_model *m)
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
	if (m->ntrees < 1 || p->mtry < 1 || p->minleaf < 1 ||
	    !(p->sample_fraction > 0 && p->sample_fraction <= 1) ||
	    !(p->mse_stop >= 0))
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
r_header(struct rin *r, struct rf_model *m, size_t *nodes, size_t *leaves,
    size_t *nbin)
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
	r_params(r, m);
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

static void
r_leaf(struct rin *r, struct rf_model *m, struct rf_tree *t,
    struct rf_node *nd, uint32_t *seen, uint32_t stamp)
{
	size_t k, len = (size_t)r_varint(r, t->nleaf, "leaf size out of range");
	struct rf_leafrow *lr = t->leaf + nd->right;

	if (len < 1 || (size_t)nd->right + len > t->nleaf)
		bad(r, "damaged model file (leaf rows out of range)");
	for (k = 0; k < len; k++) {
		lr[k].row = (uint32_t)r_varint(r, m->nrows - 1,
		    "leaf row out of range");
		lr[k].count = (uint32_t)r_varint(r, 0xffffffffu,
		    "bad leaf count");
		if (lr[k].count < 1 || seen[lr[k].row] == stamp)
			bad(r, "damaged model file (bad leaf rows)");
		seen[lr[k].row] = stamp;
	}
	nd->feat = -(int32_t)len;
	nd->v = rf_leaf_value(lr, len, m->y);
}

/*
 * One tree in pre-order.  A split's left child is the next node; its
 * right child follows the leaf that ends the left subtree, so a stack
 * of splits waiting for their right child rebuilds every index, and the
 * tree must end exactly at its last node.
 */
static void
r_tree(struct rin *r, struct rf_model *m, struct rf_tree *t,
    uint32_t *seen, uint32_t stamp, int32_t *pending)
{
	size_t i, sp = 0, np = 0;

	t->nnodes = (size_t)r_varint(r, 0x7fffffff, "bad tree size");
	t->nleaf = (size_t)r_varint(r, m->nrows, "bad tree size");
	if (t->nnodes < 1 || t->nleaf < 1 || t->nnodes > 2 * t->nleaf - 1 ||
	    t->nnodes > r->end - r->pos)
		bad(r, "damaged model file (bad tree size)");
	t->node = ereallocarray(NULL, t->nnodes, sizeof(*t->node));
	t->leaf = ereallocarray(NULL, t->nleaf, sizeof(*t->leaf));
	for (i = 0; i < t->nnodes; i++) {
		struct rf_node *nd = t->node + i;
		uint64_t tag = r_varint(r, m->p,
		    "split feature out of range");

		if (tag > 0) {
			nd->feat = (int32_t)(tag - 1);
			nd->v = r_double(r);
			nd->right = -1;
			pending[sp++] = (int32_t)i;
			continue;
		}
		nd->right = (int32_t)np;
		r_leaf(r, m, t, nd, seen, stamp);
		np += (size_t)-nd->feat;
		if (sp > 0)
			t->node[pending[--sp]].right = (int32_t)(i + 1);
		else if (i + 1 != t->nnodes)
			bad(r, "damaged model file (a tree ends early)");
	}
	if (sp != 0 || np != t->nleaf)
		bad(r, "damaged model file (a tree is incomplete)");
	for (i = 0; i < t->nnodes; i++)
		if (t->node[i].feat >= 0 && (t->node[i].right <= (int32_t)i ||
		    (size_t)t->node[i].right >= t->nnodes))
			bad(r, "damaged model file (child index out of range)");
}

struct rf_model *
rf_parse(unsigned char *buf, size_t len, const char *name)
{
	struct rin r = { buf, 0, len, name };
	struct rf_model *m;
	size_t i, nodes, leaves, nbin, sn = 0, sl = 0, big = 0;
	unsigned long long sum;
	uint32_t *seen;
	int32_t *pending;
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
	if (num_parse_long(s, 0, 1000000, &ver) != 0 || ver != RF_VERSION)
		die_at(name, 0, "unsupported model version '%s'", s);
	m = ecalloc(1, sizeof(*m));
	r_header(&r, m, &nodes, &leaves, &nbin);
	/* refuse counts the data cannot hold before allocating for them: a
	 * row takes 8 bytes, a tree at least 6 (a one-leaf tree) */
	if (m->nrows > nbin / 8 || m->ntrees > nbin / 6)
		bad(&r, "damaged model file (counts larger than the data)");
	m->y = ereallocarray(NULL, m->nrows, sizeof(*m->y));
	for (i = 0; i < m->nrows; i++)
		if (!((m->y[i] = r_double(&r)) >= m->ymin && m->y[i] <= m->ymax))
			bad(&r, "damaged model file (a target outside its "
			    "range)");
	m->tree = ecalloc(m->ntrees, sizeof(*m->tree));
	seen = ecalloc(m->nrows, sizeof(*seen));
	pending = ereallocarray(NULL, 2 * m->nrows + 1, sizeof(*pending));
	for (i = 0; i < m->ntrees; i++) {
		r_tree(&r, m, m->tree + i, seen, (uint32_t)i + 1, pending);
		sn += m->tree[i].nnodes;
		sl += m->tree[i].nleaf;
		big = big > m->tree[i].nnodes ? big : m->tree[i].nnodes;
	}
	free(seen);
	free(pending);
	if (r.pos != r.end || sn != nodes || sl != leaves)
		bad(&r, "damaged model file (counts do not match the trees)");
	rf_finish(m);
	return m;
}

struct rf_model *
rf_load(const char *path)
{
	FILE *fp = efopen_read(path);
	unsigned char *buf = NULL;
	size_t len = 0, cap = 0, k;
	struct rf_model *m;

	do {
		if (cap - len < 65536) {
			cap = cap * 2 + 65536;
			buf = erealloc(buf, cap);
		}
		k = fread(buf + len, 1, cap - len, fp);
		len += k;
	} while (k > 0);
	if (ferror(fp))
		die("cannot read '%s':", path);
	if (fp != stdin)
		fclose(fp);
	m = rf_parse(buf, len, err_name(path));
	free(buf);
	rf_compile(m, RF_COMPILE_BYTES);
	return m;
}
