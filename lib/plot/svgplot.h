/* svgplot: the svg-plot filter: a table in, one chart as SVG out. */
#ifndef SVGPLOT_H
#define SVGPLOT_H

#include <stdio.h>

#include "csv.h"
#include "svgpage.h"

/* Fill o with the defaults (kind line, columns n_rpm/pe_kw, 0 sizes). */
void svgp_defaults(struct svgp_opts *o);

/*
 * Check the options that do not need the data (sizes, levels, styles,
 * what the kind needs); return NULL or a static message for a usage
 * error.
 */
const char *svgp_check(const struct svgp_opts *o);

/*
 * Read the whole table r (and, for a contour, the second data set ov,
 * may be NULL) and write the chart as a standalone SVG document on out.
 * Dies on data errors (unknown column, bad number, a table with no
 * usable rows, too many groups).
 */
void svgp_run(const struct svgp_opts *o, struct csv_reader *r,
    struct csv_reader *ov, FILE *out);

#endif
