/* svg: a small SVG 1.1 writer: escaping, fixed number output, shapes. */
#ifndef SVG_H
#define SVG_H

#include <stddef.h>
#include <stdio.h>

/* The font every text element uses (a list; the viewer picks one). */
#define SVG_FONT "DejaVu Sans, Arial, Helvetica, sans-serif"

/*
 * Start a standalone SVG 1.1 document of width x height px on fp, with a
 * white background.  Output is deterministic: no dates, no ids that
 * depend on addresses.
 */
void svg_begin(FILE *fp, double width_px, double height_px);

/* Close the document. */
void svg_end(FILE *fp);

/*
 * Print a coordinate or length rounded to 0.01 (so output does not
 * depend on the last bits of a computation); "-0" is printed "0".  A
 * non-finite value prints "0" (callers never pass one on purpose).
 */
void svg_num(FILE *fp, double x);

/* Write s with &, <, >, " and ' escaped; control characters and bytes
 * that are not valid UTF-8 become '?', so the output stays well formed. */
void svg_esc(FILE *fp, const char *s);

/*
 * Text label at (x, y) px.  anchor: 's' start, 'm' middle, 'e' end;
 * size in px; rotate in degrees (0 none, about (x, y)); attrs (may be
 * NULL or "") is extra attribute text, e.g. "fill=\"#444\"".  With
 * markup nonzero, "_abc" in s (an underscore and the letters and digits
 * after it) is written as a subscript.
 */
void svg_text(FILE *fp, double x, double y, int anchor, double size,
    double rotate, const char *attrs, int markup, const char *s);

/* A rough width in px of s in the font at size px (for layout). */
double svg_text_width(const char *s, double size, int markup);

/* Line from (x0, y0) to (x1, y1); attrs as for svg_text. */
void svg_line(FILE *fp, double x0, double y0, double x1, double y1,
    const char *attrs);

/* Rectangle; attrs as for svg_text. */
void svg_rect(FILE *fp, double x, double y, double w, double h,
    const char *attrs);

/*
 * Polyline (closed: polygon) through the n points (x[i], y[i]) px;
 * points with a NaN coordinate are left out.
 */
void svg_poly(FILE *fp, const double *x, const double *y, size_t n,
    int closed, const char *attrs);

/*
 * Marker number shape (0 circle, 1 square, 2 triangle, 3 diamond,
 * 4 down triangle, 5 cross; taken modulo 6) of radius r px at (x, y).
 */
void svg_marker(FILE *fp, int shape, double x, double y, double r,
    const char *attrs);

/* Colour i of the series palette (distinct for colour-blind readers),
 * as "#rrggbb"; cycles after SVG_NPALETTE. */
#define SVG_NPALETTE 8
const char *svg_palette(size_t i);

/* Colour of t in [0, 1] on a perceptually ordered map (viridis-like)
 * written into buf (at least 8 bytes) as "#rrggbb"; t is clamped. */
char *svg_cmap(char *buf, double t);

/* As svg_cmap with the colour scaled by light in [0, 1] (shading). */
char *svg_cmap_shade(char *buf, double t, double light);

#endif
