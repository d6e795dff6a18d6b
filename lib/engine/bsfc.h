/* bsfc: BSFC maps from an efficiency forest: grids, optimum line, propeller curve. */
#ifndef BSFC_H
#define BSFC_H

#include <stdio.h>

#include "engine.h"

struct rf_model;

/* What the efficiency model predicts, decided from its target's name. */
enum bsfc_target {
	BSFC_TARGET_ETA_I,	/* eta_i: BSFC from Eq. 4 solved for BSFC */
	BSFC_TARGET_BSFC	/* bsfc_g_kwh: BSFC read from the forest */
};

/* An inclusive range with a step: from, from + step, ..., <= to. */
struct bsfc_range {
	double from, to, step;
};

enum bsfc_mode { BSFC_LONG, BSFC_MATRIX, BSFC_OPTIMUM, BSFC_PROPELLER };

/*
 * Measured points grouped into speed lines (a new line where the sorted
 * speeds jump by more than the gap), each sorted by power: the source of
 * a gridded measured map.
 */
struct bsfc_lines {
	size_t nlines;
	double gap;		/* the gap that separated the lines */
	double *speed;		/* mean speed of each line */
	size_t *start, *count;	/* its points in p[], b[] */
	double *p, *b;		/* power [kW] and BSFC [g/kWh] */
};

struct bsfc_opts {
	const struct eng *eng;
	const struct rf_model *model;	/* NULL when lines is used */
	const struct bsfc_lines *lines;	/* measured map instead of a model */
	enum bsfc_target target;
	size_t in_speed, in_power;	/* model input index of n_rpm, pe_kw */
	struct bsfc_range speed, power;
	struct eng_full_load full_load;	/* the envelope; n 0: none */
	double min_load;	/* points below min_load * full load are outside */
	int mark;		/* keep points outside the envelope, flagged */
	enum bsfc_mode mode;
	double prop_k;		/* propeller law P = k n^3 [kW/(r/min)^3] */
	char delim;
	int digits;
};

/*
 * Work out what the model predicts and which of its inputs are speed and
 * power (by the names speed_col and power_col); die with a message when
 * the model is not a function of those two or its target is neither
 * eta_i nor bsfc_g_kwh.
 */
void bsfc_bind_model(struct bsfc_opts *o, const char *speed_col,
    const char *power_col);

/*
 * Read measured points (columns n_rpm, pe_kw, bsfc_g_kwh) from path and
 * group them into speed lines: sorted by speed, a new line starts where
 * the speed jumps by more than gap_rpm.  Dies on a bad table, on a row
 * with a missing value (unless skip_missing: then such rows are left out
 * and counted on stderr) or when a line has fewer than two points.
 */
struct bsfc_lines *bsfc_read_lines(const char *path, double gap_rpm,
    int skip_missing);
void bsfc_free_lines(struct bsfc_lines *l);

/*
 * BSFC of the measured map at (n_rpm, pe_kw): linear in power along the
 * two speed lines around n_rpm, then linear in speed between them; NaN
 * outside the measured speeds or powers (never extrapolated); a speed
 * within half the line gap beyond the first or last line is taken on it.
 */
double bsfc_lines_at(const struct bsfc_lines *l, double n_rpm, double pe_kw);

/*
 * BSFC [g/kWh] at (n_rpm, pe_kw) from the model or the measured map;
 * *eta_i gets the indicated efficiency
 * (from the model, or back from the BSFC through Eq. 4).  NaN when the
 * prediction is not physical (eta_i outside (0, 1)).
 */
double bsfc_point(const struct bsfc_opts *o, double n_rpm, double pe_kw,
    double *eta_i);

/*
 * Set o's full-load curve (empty before) from a table (columns speed_col
 * and pe_max_kw, or torque_max_nm when there is no power column), or,
 * with path NULL, from the engine definition's full_load_curve.  Dies
 * when neither exists.  Free it with eng_full_load_free.
 */
void bsfc_load_full_load(struct bsfc_opts *o, const char *path,
    const char *speed_col);

/*
 * After the full-load curve is set (bsfc_load_full_load, or none for no
 * envelope): a range not given (step 0) becomes its default, the speeds
 * of the curve by 10 r/min, the powers by 1/50 of the highest full-load
 * power up to it; in BSFC_PROPELLER mode a prop_k of NaN becomes the
 * law P = k n^3 through the engine's rated point.  Dies when a range is
 * missing and there is no curve to take it from.
 */
void bsfc_defaults(struct bsfc_opts *o);

/*
 * Number of points of a range (from to `to` by step, with a tolerance of
 * 1e-9 steps at the end); dies when the range is empty or longer than
 * max_points.
 */
size_t bsfc_range_count(const struct bsfc_range *r, size_t max_points);

/*
 * Check the ranges given (step > 0) before anything is read: die, naming
 * the option (--speed, --power), when one that o->mode walks has more
 * points than bsfc_run takes (a million; a matrix's rows or columns
 * 100000; the propeller line walks the speeds only).
 */
void bsfc_check_ranges(const struct bsfc_opts *o);

/*
 * Write the table that o->mode asks for to out: long format
 * n_rpm,pe_kw,eta_i,bsfc_g_kwh[,inside]; a matrix with one row per speed
 * and one column per power; the optimum line (minimum BSFC over speed at
 * each power inside the envelope); or BSFC along P = k n^3.  Returns the
 * number of points at which the model was asked outside its training
 * envelope (the caller reports it).
 */
long bsfc_run(const struct bsfc_opts *o, FILE *out);

#endif
