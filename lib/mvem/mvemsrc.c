/* mvemsrc: efficiency sources of the engine model: map, forest, constant. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "mvemsrc.h"
#include "num.h"
#include "opt.h"
#include "rf.h"
#include "table.h"

static void open_map(struct mvem_src *s, const char *path);
static void open_rf(struct mvem_src *s, const char *path);

/* The map's row axis is phi = 1/lambda (mvem(7), The Method 1 map) or lambda. */
static void
open_map(struct mvem_src *s, const char *path)
{
	s->map = table_load(path, 0.01, 0.99);
	if (strcmp(s->map->xname, "phi") == 0)
		s->map_phi = 1;
	else if (strcmp(s->map->xname, "lambda") != 0)
		die_at(path, 1, "row axis must be 'phi' or 'lambda', found "
		    "'%s'", s->map->xname);
}

/* The forest must map (n_rpm, pe_kw) to eta_i (mvem(7), E8). */
static void
open_rf(struct mvem_src *s, const char *path)
{
	struct rf_model *m = rf_load(path);

	if (rf_ninputs(m) != 2 || strcmp(rf_input_name(m, 0), "n_rpm") != 0 ||
	    strcmp(rf_input_name(m, 1), "pe_kw") != 0)
		die("%s: the forest's inputs must be n_rpm,pe_kw", path);
	if (strcmp(rf_target_name(m), "eta_i") != 0)
		die("%s: the forest's target must be eta_i, not '%s'", path,
		    rf_target_name(m));
	rf_build_cuts(m);	/* for mvem_src_eta_box */
	s->rf = m;
}

enum mvem_src_kind
mvem_src_parse(const char *spec, const char **arg, double *c)
{
	if (strncmp(spec, "const:", 6) == 0) {
		*arg = spec + 6;
		if (num_parse(*arg, c) != NUM_OK || !(*c > 0 && *c < 1))
			opt_fail("--eta const:X needs 0 < X < 1, not '%s'",
			    *arg);
		return MVEM_SRC_CONST;
	}
	if (strncmp(spec, "map:", 4) == 0 && spec[4] != '\0') {
		*arg = spec + 4;
		return MVEM_SRC_MAP;
	}
	if (strncmp(spec, "rf:", 3) == 0 && spec[3] != '\0') {
		*arg = spec + 3;
		return MVEM_SRC_RF;
	}
	opt_fail("--eta: expected rf:FILE, map:FILE or const:X, not '%s'",
	    spec);
}

struct mvem_src *
mvem_src_open(const char *spec)
{
	struct mvem_src *s = ecalloc(1, sizeof(*s));
	const char *path;

	s->kind = mvem_src_parse(spec, &path, &s->c);
	if (s->kind == MVEM_SRC_MAP)
		open_map(s, path);
	else if (s->kind == MVEM_SRC_RF)
		open_rf(s, path);
	return s;
}

void
mvem_src_free(struct mvem_src *s)
{
	if (s == NULL)
		return;
	table_free(s->map);
	rf_free(s->rf);
	free(s);
}

double
mvem_src_eta(const struct mvem_src *s, double lambda, double n_rpm,
    double pe_kw)
{
	double x[2];

	switch (s->kind) {
	case MVEM_SRC_MAP:
		/* Eq. E8, Method 1; lambda >= 1e-3 keeps 1/lambda finite */
		if (s->map_phi)
			return table_lookup(s->map, 1 / fmax(lambda, 1e-3),
			    n_rpm);
		return table_lookup(s->map, lambda, n_rpm);
	case MVEM_SRC_RF:
		/* Method 2, the paper's Eq. 10: eta_i = f(n, P) */
		x[0] = n_rpm;
		x[1] = pe_kw;
		return rf_predict(s->rf, x);
	default:
		return s->c;
	}
}

double
mvem_src_eta_box(const struct mvem_src *s, double n_rpm, double pe_kw,
    double *lo, double *hi, struct rf_memo *memo)
{
	double x[2];

	if (s->kind != MVEM_SRC_RF) {
		lo[0] = lo[1] = hi[0] = hi[1] = NUM_NAN;
		return mvem_src_eta(s, NUM_NAN, n_rpm, pe_kw);
	}
	x[0] = n_rpm;
	x[1] = pe_kw;
	/* Eq. 10 of the paper, eta_i = f(n, P), by the forest's cells */
	return rf_predict_memo(s->rf, x, lo, hi, memo);
}
