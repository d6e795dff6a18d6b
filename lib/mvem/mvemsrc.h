/* mvemsrc: efficiency sources of the engine model: map, forest, constant. */
#ifndef MVEMSRC_H
#define MVEMSRC_H

#include "rf.h"

struct table;
struct rf_model;

enum mvem_src_kind {
	MVEM_SRC_CONST,	/* const:X */
	MVEM_SRC_MAP,	/* map:FILE, eta_i(lambda or phi = 1/lambda, n) */
	MVEM_SRC_RF	/* rf:FILE, eta_i(n_rpm, pe_kw) */
};

struct mvem_src {
	enum mvem_src_kind kind;
	double c;		/* MVEM_SRC_CONST */
	struct table *map;	/* MVEM_SRC_MAP */
	int map_phi;		/* rows are phi = 1/lambda, not lambda */
	struct rf_model *rf;	/* MVEM_SRC_RF */
};

/*
 * Check a source's command-line spelling "rf:FILE", "map:FILE" or
 * "const:X" (0 < X < 1), reading no file: return its kind, set *arg to
 * what follows the colon and, for const:X, *c to X.  A bad spelling is a
 * usage error (opt_fail), so that the tool calls this on the option,
 * before it reads any input.
 */
enum mvem_src_kind mvem_src_parse(const char *spec, const char **arg,
    double *c);

/*
 * Open a source from its command-line spelling (mvem_src_parse).  A
 * damaged file dies naming it.
 */
struct mvem_src *mvem_src_open(const char *spec);

void mvem_src_free(struct mvem_src *s);

/* 1 when the source reads brake power (the forest), so that the caller
 * must hold its value over a step (mvem(7), E8); 0 otherwise. */
static inline int
mvem_src_uses_power(const struct mvem_src *s)
{
	return s->kind == MVEM_SRC_RF;
}

/*
 * Indicated efficiency (E8) at excess-air ratio lambda, speed n_rpm and
 * brake power pe_kw: the map reads (lambda, n_rpm) with clamping, the
 * forest (n_rpm, pe_kw), a constant neither.  Allocates nothing; safe
 * to call from several threads at once.
 */
double mvem_src_eta(const struct mvem_src *s, double lambda, double n_rpm,
    double pe_kw);

/*
 * The forest's eta_i at (n_rpm, pe_kw) and the box around that point on
 * which it is the same (rf_predict_box): lo[0] < n_rpm <= hi[0] and
 * lo[1] < pe_kw <= hi[1]; cells met before come from memo (the caller's,
 * see rf_predict_memo; may be NULL).  An empty (NaN) box for other
 * sources.
 */
double mvem_src_eta_box(const struct mvem_src *s, double n_rpm,
    double pe_kw, double *lo, double *hi, struct rf_memo *memo);

#endif
