/* svgenv: a full-load curve as the smooth envelope line of a map. */
#ifndef SVGENV_H
#define SVGENV_H

#include <stddef.h>

#include "csv.h"

/* The curve sampled densely enough to draw as a polyline, x increasing. */
struct svg_env {
	double *x, *y;		/* data units */
	size_t n;
};

/*
 * Read a full-load curve from r (header required): the column xcol
 * and the column ycol, or, when r has none, ycol's full-load form with
 * "_max" before the unit (pe_kw -> pe_max_kw, torque_nm ->
 * torque_max_nm).  Rows with a missing value are skipped; points are
 * sorted by x and points at the same x are averaged.  The result is a
 * monotone piecewise cubic through the points (Fritsch-Carlson: no
 * overshoot between them), sampled 16 times per interval.  Dies when
 * fewer than 2 points remain.
 */
void svg_env_read(struct csv_reader *r, const char *xcol, const char *ycol,
    struct svg_env *e);

/* Free what svg_env_read allocated. */
void svg_env_free(struct svg_env *e);

#endif
