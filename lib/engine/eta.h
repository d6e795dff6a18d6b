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
	const char *fuel_col;	/* fuel flow [g/h] in place of BSFC, or
				   NULL; BSFC is then appended */
};

/* What eta_run left out or let through, for the caller to report. */
struct eta_counts {
	long dropped;		/* --skip-missing, --drop-invalid */
	long missing;		/* written with NaN results */
	long drag;		/* --fuel: zero or negative torque or power */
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
 * append the results.  With a fuel column, BSFC = fuel / P_e, and rows
 * of zero or negative torque or power (the drag points of a VECTO map)
 * are dropped.  Dies on the first data error, naming file and line.
 * Fills *n with the rows dropped, left as NaN and dropped as drag
 * points, for the caller to report.
 */
void eta_run(const struct eta_opts *o, struct csv_reader *r, FILE *out,
    struct eta_counts *n);

#endif
