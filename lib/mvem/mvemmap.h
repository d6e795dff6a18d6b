/* mvemmap: the Method 1 map (eta_i over 1/lambda, speed) from training rows. */
#ifndef MVEMMAP_H
#define MVEMMAP_H

#include <stddef.h>
#include <stdio.h>

#include "csv.h"
#include "mvemrun.h"

struct table;

/*
 * Build the Method 1 map (mvem(7), The Method 1 map) from the training rows in r
 * (n_rpm, pe_kw, bsfc_g_kwh; with a set column only its 'train' rows):
 * eta_i from Eq. 4, lambda from the rows' lambda column when there is
 * one (a test bed's map is made from its own measurements), else from
 * the air path run at the point's speed and fuel (said on stderr), then
 * eta_i over phi = 1/lambda (0.15 to 0.75 by 0.05) by
 * monotone cubic interpolation along each speed line, held at the ends.
 * Speed lines are clusters of rows within 20 r/min.  Writes the table.
 */
void mvem_build_map(const struct mvem_run_opts *o, struct csv_reader *r,
    FILE *out);

/* A training point of the Method 1 map: its speed, power, eta_i
 * (Eq. 4), fuel [p.u.] and phi = 1/lambda. */
struct mvem_map_point {
	double n_rpm, pe_kw, eta_i, q_pu, phi;
};

/*
 * The Method 1 table from n points (sorted in place): with o, phi from
 * the air path run at each point's speed and fuel (mvem_build_map's
 * step 3), with o NULL from the points' own phi.  NULL when the points
 * make fewer than 2 speed lines.
 */
struct table *mvem_map_from_points(struct mvem_map_point *pt, size_t n,
    const struct mvem_run_opts *o);

#endif
