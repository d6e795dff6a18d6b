/* svgcont: contour charts: labelled iso-lines of one or two data sets. */
#ifndef SVGCONT_H
#define SVGCONT_H

#include <stdio.h>

#include "csv.h"
#include "svgpage.h"

/*
 * A contour chart of z over (x, y) (default columns n_rpm, pe_kw,
 * bsfc_g_kwh) from the whole table r and, when ov is not NULL, of a
 * second data set drawn over it, with the full-load curve o->envelope
 * when given, as a standalone SVG document on out.  Dies on data errors
 * (svg_mesh_read, the envelope file).
 */
void svgp_contour(const struct svgp_opts *o, struct csv_reader *r,
    struct csv_reader *ov, FILE *out);

#endif
