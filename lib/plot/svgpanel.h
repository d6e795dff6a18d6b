/* svgpanel: line and scatter charts: panels, axes, series, legend. */
#ifndef SVGPANEL_H
#define SVGPANEL_H

#include <stdio.h>

#include "csv.h"
#include "svgpage.h"

/*
 * A line or scatter chart of the whole table r as a standalone SVG
 * document on out: one panel, one per facet (o->fcol) or one per y
 * column (o->stack), with its legend.  Dies on data errors (svgx_load).
 */
void svgp_xy(const struct svgp_opts *o, struct csv_reader *r, FILE *out);

#endif
