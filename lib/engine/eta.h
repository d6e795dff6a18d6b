/* eta: the eta-calc filter: efficiencies of a universal characteristic. */
#ifndef ETA_H
#define ETA_H

#include <stdio.h>

#include "csv.h"
#include "engine.h"

/* What eta-calc was asked to do. */
struct eta_opts {
	const struct eng *eng;
	int inverse;		/* eta_i -> BSFC instead of BSFC -> eta_i */
	int drop_invalid;	/* drop physically impossible rows */
	int skip_missing;	/* drop rows with a missing needed value */
	const char *speed_col;	/* default n_rpm */
	const char *power_col;	/* default pe_kw */
	const char *torque_col;	/* default torque_nm (used without power) */
	const char *bsfc_col;	/* default bsfc_g_kwh */
	const char *eta_col;	/* default eta_i (inverse mode) */
	const char *suffix;	/* appended to every output column name */
	const char *normalize;	/* comma list of columns for Eq. 5, or NULL */
	const char *norm_out;	/* file for the normalisation constants */
	int digits;		/* output digits, 0 round-trip */
	int no_header;		/* input and output have no header row */
};

/* One row's results (all in the units of the column names). */
struct eta_row {
	double pe_kw, torque_nm, pf_kw, fmep_bar, bmep_bar;
	double eta_m, eta_e, eta_i, bsfc_g_kwh;
};

/*
 * Compute a row.  Forward: from n_rpm, pe_kw and bsfc (Eq. 3-4, 11-13);
 * inverse: from n_rpm, pe_kw and eta_i (Eq. 4 solved for BSFC).  Return
 * NULL when the row is physically possible, else a static message
 * saying why not (non-positive speed, power or BSFC, eta_i outside
 * (0, 1), friction making eta_m meaningless).  NaN inputs give NaN
 * results and NULL.
 */
const char *eta_compute(const struct eng *e, int inverse, double n_rpm,
    double pe_kw, double bsfc_or_eta, struct eta_row *row);

/*
 * Run the filter from r to out: pass every input column through and
 * append the results.  Dies on the first data error, naming file and
 * line.  Returns the number of rows dropped and sets *missing to the
 * number of rows written with a missing needed value (NaN results);
 * both are reported by the caller.
 */
long eta_run(const struct eta_opts *o, struct csv_reader *r, FILE *out,
    long *missing);

#endif
