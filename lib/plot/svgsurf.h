/* svgsurf: 3-D surface charts: a projected, colour-mapped mesh in a box. */
#ifndef SVGSURF_H
#define SVGSURF_H

#include <stdio.h>

#include "csv.h"
#include "svgpage.h"

/*
 * A surface chart of z over (x, y) (default columns n_rpm, pe_kw,
 * bsfc_g_kwh) from the whole table r, seen from o->azimuth_deg and
 * o->elevation_deg, with a colour bar, as a standalone SVG document on
 * out.  Dies on data errors (svg_mesh_read).
 */
void svgp_surface(const struct svgp_opts *o, struct csv_reader *r,
    FILE *out);

#endif
