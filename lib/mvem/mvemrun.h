/* mvemrun: options of a run; load characteristics and their error table. */
#ifndef MVEMRUN_H
#define MVEMRUN_H

#include <stddef.h>
#include <stdio.h>

#include "csv.h"
#include "mvem.h"
#include "mvemint.h"

/* Options shared by the runs. */
struct mvem_run_opts {
	const struct mvem_par *par;
	const struct mvem_src *src;	/* efficiency source */
	double h_s;			/* RK4 step */
	struct mvem_steady steady;	/* steady-state criterion */
	int digits;			/* output digits, 0 round-trip */
	int header;			/* 0 (-H): columns by position */
	int threads;			/* -j */
	/* load characteristics */
	const double *speeds;		/* speed lines kept [r/min] */
	size_t nspeeds;
	double speed_tol_rpm;		/* a point is on a line within */
	int march;			/* 1: march every point in time */
	/* scenarios */
	enum mvem_load load;		/* propeller, generator (not dyno) */
	int load_dyno;			/* dyno: the column decides */
	double interval_s;		/* output interval */
	double max_time_s;		/* longest scenario accepted */
	int progress;			/* simulated time on stderr: a
					   PROGRESS_ mode (progress.h) */
};

/* Default bound on a scenario's last time (--max-time): one day. */
#define MVEM_MAX_TIME_DEFAULT	86400.0

/*
 * Set o to the defaults: no parameters and no source yet, one thread, a
 * header, round-trip digits; the paper's speed lines 800, 1000, 1200,
 * 1400 and 1500 r/min within 10 r/min; the dyno load, output every
 * 0.1 s, scenarios up to MVEM_MAX_TIME_DEFAULT; the default steady-state
 * criterion (mvem_steady_default); progress when stderr is a terminal;
 * and no step yet (h_s 0, see mvem_run_finish).
 */
void mvem_run_defaults(struct mvem_run_opts *o);

/*
 * After the options: a step h_s of 0 becomes the run's default,
 * MVEM_H_DEFAULT for a scenario, MVEM_H_STEADY for the steady runs.
 * Returns NULL, or the message of options that do not fit together (a
 * scenario's output interval is not a whole number of steps): a usage
 * error for the caller.
 */
const char *mvem_run_finish(struct mvem_run_opts *o, int scenario);

/*
 * A column of the input: by name, or without a header (-H) by its
 * 1-based position pos.
 */
#define MVEM_COL(o, name, pos)	((o)->header ? (name) : (pos))

/*
 * Load characteristics (paper Fig. 10) with the speed imposed: read
 * measured points (columns n_rpm, pe_kw, bsfc_g_kwh and an optional
 * set) from r, keep those within speed_tol_rpm of a speed line, bring
 * each to steady state with the fuel controller holding its power
 * (ascending power along a line, each point starting from the previous
 * one): by Newton's method (mvem_steady_solve), or with o->march, or
 * where Newton fails, by marching in time to the window criterion; and
 * write one row per point, by line then power.  Lines run on up to
 * `threads` threads with the same output for any count.  Dies on a bad
 * row naming file and line.
 */
void mvem_load_char(const struct mvem_run_opts *o, struct csv_reader *r,
    FILE *out);

/*
 * Error table of load-characteristic rows (n_line_rpm, err_pct, set):
 * per set and line, and over all lines, the number of points, mean and
 * maximum |err_pct| and the signed error of largest magnitude; as CSV in
 * r's delimiter, or as a markdown table.  Rows with a missing error are
 * left out.
 */
void mvem_summary(struct csv_reader *r, FILE *out, int digits,
    int markdown, int header);

#endif
