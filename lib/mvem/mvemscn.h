/* mvemscn: transient scenarios: a time series from a table of set points. */
#ifndef MVEMSCN_H
#define MVEMSCN_H

#include <stdio.h>

#include "csv.h"
#include "mvemrun.h"

/*
 * Transient scenario from r (columns t_s, n_set_rpm, and load_kw or
 * load_nm unless the load is the propeller law; without a header the
 * first three columns, the load in kW), piecewise linear
 * between rows, rows with equal times making steps.  A row whose time
 * exceeds max_time_s is an error at its line (the bound keeps a typo
 * from running for hours).  Settles at the
 * first row's inputs, then writes the time series every interval_s.  A
 * stall (n < n_set / 2) or an overspeed trip writes the rows so far and
 * dies with the time and the state.
 */
void mvem_scenario(const struct mvem_run_opts *o, struct csv_reader *r,
    FILE *out);

#endif
