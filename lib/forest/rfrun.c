/* rfrun: rf-train's work: read the table, split, train, evaluate, report. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "err.h"
#include "num.h"
#include "ofile.h"
#include "progress.h"
#include "rf.h"
#include "rfcli.h"
#include "rng.h"
#include "stats.h"

enum { ROLE_TRAIN, ROLE_TEST, ROLE_SKIP };

/* The whole input table, as rf-train needs it. */
struct tab {
	struct csv_reader *r;
	size_t n, p, cap;
	double *x, *y;		/* n * p, n */
	unsigned char *role;
	size_t *col, ycol;
	char **names;
	char *xlist;		/* parse_cols' copy of -x, cut at commas; held
				   here so that a die() in between leaves it
				   reachable */
	struct rf_recs recs;
	size_t ntrain, ntest;
	size_t *train, *test;	/* row numbers of each set */
};

/* One training set in the library's form. */
struct set {
	struct rf_data d;
	double *x, *y;
};

static void read_table(const struct rf_train_opts *o, struct tab *t);
static void parse_cols(const struct rf_train_opts *o, struct tab *t);
static void add_row(const struct rf_train_opts *o, struct tab *t);
static void assign(const struct rf_train_opts *o, struct tab *t);
static void make_set(const struct tab *t, const size_t *rows, size_t n,
    struct set *s);
static void free_set(struct set *s);
static void put_params(struct csv_writer *w, const struct tab *t,
    const struct rf_params *prm, int smooth);
static void report(const struct rf_train_opts *o, const struct tab *t,
    const struct set *tr, const struct rf_model *m,
    const struct rf_fit *fit, FILE *out);
static void curve(const struct rf_train_opts *o, const struct rf_model *m,
    const struct rf_fit *fit, FILE *out);
static void cross_validate(const struct rf_train_opts *o,
    const struct tab *t, double *pred);
static void sweep(const struct rf_train_opts *o, const struct set *tr,
    FILE *out);
static void split_out(const struct rf_train_opts *o, const struct tab *t,
    const double *oob, const double *test);
static double norm_mse(double mse, double ymin, double ymax);
static void put_penalty(struct csv_writer *w, const char *key, double x);
static struct rf_model *train(const struct rf_train_opts *o,
    const struct rf_data *d, const struct rf_params *prm,
    struct rf_fit *fit);

static void
parse_cols(const struct rf_train_opts *o, struct tab *t)
{
	char *list = t->xlist = estrdup(o->xcols), *s = list, *c;
	size_t i, j;

	t->ycol = csv_col(t->r, o->ycol);
	for (c = list; *c != '\0'; c++)
		t->p += *c == ',';
	t->p++;
	t->col = ereallocarray(NULL, t->p, sizeof(*t->col));
	t->names = ereallocarray(NULL, t->p, sizeof(*t->names));
	for (i = 0; i < t->p; i++) {
		c = strchr(s, ',');
		if (c != NULL)
			*c = '\0';
		t->col[i] = csv_col(t->r, s);
		t->names[i] = estrdup(csv_colname(t->r, t->col[i]));
		if (t->col[i] == t->ycol)
			die("column '%s' is both an input and the target", s);
		for (j = 0; j < i; j++)
			if (t->col[j] == t->col[i])
				die("input column '%s' is given twice", s);
		s = c + 1;
	}
	free(list);
	t->xlist = NULL;
}

static void
add_row(const struct rf_train_opts *o, struct tab *t)
{
	size_t j;
	int miss = 0;

	if (t->n == t->cap) {
		t->cap = t->cap * 2 + 1024;
		t->x = ereallocarray(t->x, t->cap, t->p * sizeof(*t->x));
		t->y = ereallocarray(t->y, t->cap, sizeof(*t->y));
		t->role = erealloc(t->role, t->cap);
	}
	for (j = 0; j <= t->p; j++) {
		size_t c = j < t->p ? t->col[j] : t->ycol;
		double v = csv_num(t->r, c);

		if (isnan(v) && !o->skip_missing)
			die_at(csv_name(t->r), csv_line(t->r), "missing value "
			    "in column '%s' (--skip-missing drops such rows)",
			    csv_colname(t->r, c));
		miss |= isnan(v);
		if (j < t->p)
			t->x[t->n * t->p + j] = v;
		else
			t->y[t->n] = v;
	}
	t->role[t->n++] = miss ? ROLE_SKIP : ROLE_TRAIN;
	if (o->split_out != NULL)
		rf_recs_add(&t->recs, t->r);
}

static void
read_table(const struct rf_train_opts *o, struct tab *t)
{
	memset(t, 0, sizeof(*t));
	t->r = csv_open(o->input, o->delim, o->header);
	parse_cols(o, t);
	while (csv_read(t->r))
		add_row(o, t);
	if (t->n == 0)
		die_at(csv_name(t->r), 0, "no data rows");
}

/* The seeded hold-out: round(F * rows) rows, drawn by a shuffle. */
static void
assign(const struct rf_train_opts *o, struct tab *t)
{
	size_t i, nuse = 0, ntest;

	t->train = ereallocarray(NULL, t->n, sizeof(*t->train));
	t->test = ereallocarray(NULL, t->n, sizeof(*t->test));
	for (i = 0; i < t->n; i++)
		if (t->role[i] != ROLE_SKIP)
			t->train[nuse++] = i;
	if (nuse == 0)
		die_at(csv_name(t->r), 0, "no complete data rows");
	ntest = (size_t)floor(o->holdout * (double)nuse + 0.5);
	if (o->holdout > 0 && ntest == 0)
		ntest = 1;
	if (ntest >= nuse)
		die("the hold-out leaves no training rows");
	rng_shuffle(t->train, nuse, o->prm.seed, RF_STREAM_HOLDOUT);
	for (i = 0; i < ntest; i++)
		t->role[t->train[i]] = ROLE_TEST;
	t->ntrain = t->ntest = 0;
	for (i = 0; i < t->n; i++) {
		if (t->role[i] == ROLE_TRAIN)
			t->train[t->ntrain++] = i;
		else if (t->role[i] == ROLE_TEST)
			t->test[t->ntest++] = i;
	}
}

static void
make_set(const struct tab *t, const size_t *rows, size_t n, struct set *s)
{
	size_t i;

	s->x = ereallocarray(NULL, n + 1, t->p * sizeof(*s->x));
	s->y = ereallocarray(NULL, n + 1, sizeof(*s->y));
	for (i = 0; i < n; i++) {
		memcpy(s->x + i * t->p, t->x + rows[i] * t->p,
		    t->p * sizeof(*s->x));
		s->y[i] = t->y[rows[i]];
	}
	s->d.n = n;
	s->d.p = t->p;
	s->d.x = s->x;
	s->d.y = s->y;
	s->d.names = t->names;
	s->d.target = csv_colname(t->r, t->ycol);
}

static void
free_set(struct set *s)
{
	free(s->x);
	free(s->y);
}

static void
put_params(struct csv_writer *w, const struct tab *t,
    const struct rf_params *prm, int smooth)
{
	char buf[32];
	size_t i;

	snprintf(buf, sizeof(buf), "%llu", (unsigned long long)prm->seed);
	rf_put_kv(w, "target", csv_colname(t->r, t->ycol), 0);
	rf_put_kv(w, "inputs", NULL, (double)t->p);
	rf_put_kv(w, "trees", NULL, (double)prm->ntrees);
	rf_put_kv(w, "mtry", NULL, (double)rf_mtry(prm, t->p));
	rf_put_kv(w, "min_leaf", NULL, (double)prm->minleaf);
	rf_put_kv(w, "leaf_rule", prm->leaf_rows ? "rows" : "draws", 0);
	rf_put_kv(w, "max_depth", NULL, (double)prm->max_depth);
	rf_put_kv(w, "mse_stop", NULL, prm->mse_stop);
	rf_put_kv(w, "sample_fraction", NULL, prm->sample_fraction);
	rf_put_kv(w, "replace", NULL, prm->replace);
	rf_put_kv(w, "normalize", NULL, prm->normalize);
	rf_put_kv(w, "seed", buf, 0);
	if (prm->split_rule != RF_SPLIT_BEST)
		rf_put_kv(w, "split_rule", rf_split_name(prm->split_rule), 0);
	if (prm->honest)
		rf_put_kv(w, "honest", NULL, 1);
	if (!smooth)
		return;
	rf_put_kv(w, "smooth", rf_smooth_name(prm->smooth), 0);
	if (prm->smooth == RF_SMOOTH_NONE)
		return;
	put_penalty(w, "penalty", prm->penalty);
	if (prm->smooth == RF_SMOOTH_QUADRATIC)
		put_penalty(w, "penalty2", prm->penalty2);
	for (i = 0; rf_kernel(prm, t->p) && i < t->p; i++) {
		char *key = emalloc(strlen(t->names[i]) + 11);

		strcpy(key, "bandwidth_");
		strcat(key, t->names[i]);
		rf_put_kv(w, key, NULL, prm->bandwidth[i]);
		free(key);
	}
}

static void
put_penalty(struct csv_writer *w, const char *key, double x)
{
	if (isinf(x))
		rf_put_kv(w, key, "inf", 0);
	else
		rf_put_kv(w, key, NULL, x);
}

/* Grow the forest, smooth when asked (rf_smooth_train, with
 * RF_SMOOTH_TREES trees on a small set when o says so): fit's OOB and
 * training predictions are then the smooth forest's (unless the plain
 * forest won). */
static struct rf_model *
train(const struct rf_train_opts *o, const struct rf_data *d,
    const struct rf_params *prm, struct rf_fit *fit)
{
	struct rf_params ps = *prm;

	if (o->smooth == 0)
		return rf_train(d, prm, fit);
	if (o->smooth_trees && d->n <= RF_SMOOTH_TREND_ROWS)
		ps.ntrees = RF_SMOOTH_TREES;
	return rf_smooth_train(d, &ps, o->smooth, o->penalty, o->penalty2,
	    fit);
}

static double
norm_mse(double mse, double ymin, double ymax)
{
	double r = ymax - ymin;

	return r > 0 ? mse / (r * r) : mse;
}

static void
report(const struct rf_train_opts *o, const struct tab *t,
    const struct set *tr, const struct rf_model *m,
    const struct rf_fit *fit, FILE *out)
{
	struct csv_writer w;
	double ymin, ymax, *h;
	size_t i;

	rf_target_range(m, &ymin, &ymax);
	csv_writer_init(&w, out, o->delim, o->digits);
	rf_put_kv(&w, "key", "value", 0);
	put_params(&w, t, rf_model_params(m), o->smooth != 0);
	if (o->smooth != 0)
		rf_put_kv(&w, "trend", fit->trend ? "quadratic" : "none", 0);
	rf_put_kv(&w, "rows", NULL, (double)t->n);
	rf_put_kv(&w, "train_rows", NULL, (double)t->ntrain);
	rf_put_kv(&w, "test_rows", NULL, (double)t->ntest);
	rf_put_kv(&w, "skipped_rows", NULL, (double)(t->n - t->ntrain -
	    t->ntest));
	rf_put_kv(&w, "nodes", NULL, (double)fit->nodes);
	h = ereallocarray(NULL, t->ntrain + t->ntest + 1, sizeof(*h));
	rf_put_metrics(&w, "train", fit->train_pred, tr->y, tr->d.n, ymin, ymax);
	rf_put_metrics(&w, "oob", fit->oob_pred, tr->y, tr->d.n, ymin, ymax);
	if (o->smooth != 0)
		rf_put_kv(&w, "oob_mse_plain", NULL, fit->oob_mse_plain);
	if (t->ntest > 0) {
		struct set ts;

		make_set(t, t->test, t->ntest, &ts);
		rf_predict_rows(m, ts.x, ts.d.n, h);
		rf_put_metrics(&w, "test", h, ts.y, ts.d.n, ymin, ymax);
		free_set(&ts);
	}
	if (o->cv > 0) {
		cross_validate(o, t, h);
		rf_put_metrics(&w, "cv", h, tr->y, tr->d.n, ymin, ymax);
	}
	for (i = 0; fit->importance != NULL && i < t->p; i++) {
		char *key = emalloc(strlen(t->names[i]) + 20);

		sprintf(key, "importance_%s", t->names[i]);
		rf_put_kv(&w, key, NULL, fit->importance[i]);
		strcat(key, "_norm");
		rf_put_kv(&w, key, NULL, norm_mse(fit->importance[i], ymin, ymax));
		free(key);
	}
	free(h);
}

static void
curve(const struct rf_train_opts *o, const struct rf_model *m,
    const struct rf_fit *fit, FILE *out)
{
	struct csv_writer w;
	double ymin, ymax;
	size_t t;

	rf_target_range(m, &ymin, &ymax);
	csv_writer_init(&w, out, o->delim, o->digits);
	csv_put_str(&w, "trees");
	csv_put_str(&w, "oob_mse");
	csv_put_str(&w, "oob_mse_norm");
	csv_end_row(&w);
	for (t = 0; t < rf_ntrees(m); t++) {
		csv_put_num(&w, (double)(t + 1));
		csv_put_num(&w, fit->oob_curve[t]);
		csv_put_num(&w, norm_mse(fit->oob_curve[t], ymin, ymax));
		csv_end_row(&w);
	}
}

/* k-fold cross-validation on the training rows: pred[i] is the
 * prediction for training row i by the forest grown without its fold. */
static void
cross_validate(const struct rf_train_opts *o, const struct tab *t,
    double *pred)
{
	size_t k, i, n = t->ntrain, *pos = ereallocarray(NULL, n,
	    sizeof(*pos)), *rows = ereallocarray(NULL, n, sizeof(*rows));
	struct rf_params prm = o->prm;

	if (o->cv > n)
		die("--cv %zu exceeds the %zu training rows", o->cv, n);
	prm.importance = 0;
	for (i = 0; i < n; i++)
		pos[i] = i;
	rng_shuffle(pos, n, o->prm.seed, RF_STREAM_CV);
	for (k = 0; k < o->cv; k++) {
		struct set s, q;
		struct rf_model *m;
		size_t nt = 0, nq = 0;
		double *h;

		for (i = 0; i < n; i++)
			if (i % o->cv != k)
				rows[nt++] = t->train[pos[i]];
		make_set(t, rows, nt, &s);
		for (i = 0; i < n; i++)
			if (i % o->cv == k)
				rows[nq++] = t->train[pos[i]];
		make_set(t, rows, nq, &q);
		m = train(o, &s.d, &prm, NULL);
		h = ereallocarray(NULL, nq + 1, sizeof(*h));
		rf_predict_rows(m, q.x, nq, h);
		for (i = 0, nq = 0; i < n; i++)
			if (i % o->cv == k)
				pred[pos[i]] = h[nq++];
		free(h);
		rf_free(m);
		free_set(&s);
		free_set(&q);
	}
	free(pos);
	free(rows);
}

/* --sweep P=A:B[:S]: OOB error over trees (one run, read off the
 * curve), minleaf or mtry (one run per value). */
static void
sweep(const struct rf_train_opts *o, const struct set *tr, FILE *out)
{
	struct rf_params prm = o->prm;
	struct csv_writer w;
	struct rf_fit fit;
	struct rf_model *m = NULL;
	struct progress pg;
	const char *name = o->sweep;
	long a = o->sweep_from, b = o->sweep_to, s = o->sweep_step, v;
	int trees = strcmp(name, "trees") == 0;

	prm.importance = 0;
	prm.oob_curve = trees;
	csv_writer_init(&w, out, o->delim, o->digits);
	csv_put_str(&w, name);
	csv_put_str(&w, "oob_mse");
	csv_put_str(&w, "oob_mse_norm");
	csv_end_row(&w);
	if (trees) {
		prm.ntrees = (size_t)(a + (b - a) / s * s);
		m = train(o, &tr->d, &prm, &fit);
	} else {
		progress_start(&pg, prm.progress);
		prm.progress = PROGRESS_OFF;	/* the sweep counts fits */
	}
	for (v = a; v <= b; v += s) {
		double mse, ymin, ymax;

		if (!trees) {
			if (name[0] == 'm' && name[1] == 'i')
				prm.minleaf = (size_t)v;
			else
				prm.mtry = (size_t)v;
			m = train(o, &tr->d, &prm, &fit);
		}
		mse = trees ? fit.oob_curve[v - 1] : fit.oob_mse;
		rf_target_range(m, &ymin, &ymax);
		csv_put_num(&w, (double)v);
		csv_put_num(&w, mse);
		csv_put_num(&w, norm_mse(mse, ymin, ymax));
		csv_end_row(&w);
		if (!trees) {
			rf_free(m);
			rf_fit_free(&fit);
			progress_show(&pg, name, (size_t)((v - a) / s + 1),
			    (size_t)((b - a) / s + 1));
		}
	}
	if (trees) {
		rf_free(m);
		rf_fit_free(&fit);
	}
}

static void
split_out(const struct rf_train_opts *o, const struct tab *t,
    const double *oob, const double *test)
{
	static const char *const role[] = { "train", "test", "skip" };
	struct ofile of;
	struct csv_writer w;
	const char *target = csv_colname(t->r, t->ycol);
	char *col = emalloc(strlen(target) + 6);
	size_t i, j, ktr = 0, kts = 0;

	sprintf(col, "%s_pred", target);
	csv_writer_init(&w, ofile_open(&of, o->split_out), o->delim,
	    o->digits);
	csv_put_comments(&w, t->r);
	if (o->header) {
		csv_put_header(&w, t->r);
		csv_put_str(&w, "set");
		csv_put_str(&w, col);
		csv_end_row(&w);
	}
	for (i = 0; i < t->n; i++) {
		for (j = 0; j < t->recs.ncols; j++)
			csv_put_str(&w, rf_recs_field(&t->recs, i, j));
		csv_put_str(&w, role[t->role[i]]);
		if (t->role[i] == ROLE_TRAIN)
			csv_put_num(&w, oob[ktr++]);
		else if (t->role[i] == ROLE_TEST)
			csv_put_num(&w, test[kts++]);
		else
			csv_put_num(&w, num_missing());
		csv_end_row(&w);
	}
	ofile_commit(&of);
	free(col);
}

void
rf_train_run(const struct rf_train_opts *o, FILE *out)
{
	struct tab t;
	struct set tr;
	struct rf_fit fit;
	struct rf_model *m;
	size_t i;

	read_table(o, &t);
	assign(o, &t);
	make_set(&t, t.train, t.ntrain, &tr);
	if (o->sweep != NULL)
		sweep(o, &tr, out);
	else {
		m = train(o, &tr.d, &o->prm, &fit);
		if (o->oob_curve)
			curve(o, m, &fit, out);
		else
			report(o, &t, &tr, m, &fit, out);
		if (o->model_out != NULL)
			rf_save(m, o->model_out);
		if (o->split_out != NULL) {
			struct set ts;
			double *h;

			make_set(&t, t.test, t.ntest, &ts);
			h = ereallocarray(NULL, t.ntest + 1, sizeof(*h));
			rf_predict_rows(m, ts.x, t.ntest, h);
			split_out(o, &t, fit.oob_pred, h);
			free(h);
			free_set(&ts);
		}
		rf_free(m);
		rf_fit_free(&fit);
	}
	free_set(&tr);
	for (i = 0; i < t.p; i++)
		free(t.names[i]);
	free(t.names);
	free(t.col);
	free(t.x);
	free(t.y);
	free(t.role);
	free(t.train);
	free(t.test);
	rf_recs_free(&t.recs);
	csv_close(t.r);
}
