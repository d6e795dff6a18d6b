/* svgaxis: nice-number ticks, axis drawing, labels from column names. */
#ifndef SVGAXIS_H
#define SVGAXIS_H

#include <stddef.h>
#include <stdio.h>

/* One axis: the data range shown and where it lies on the page. */
struct svg_axis {
	double lo, hi;		/* data values at the two ends */
	double step;		/* tick spacing (a nice number) */
	double p0, p1;		/* page position (px) of lo and hi */
	int exp10;		/* tick labels are value / 10^exp10 */
};

/*
 * A "nice" number near x > 0: 1, 2 or 5 times a power of ten; rounded
 * to the nearest when round is set, else the smallest not below x
 * (Heckbert's rule, Graphics Gems 1990).
 */
double svg_nice(double x, int round);

/*
 * Set a->lo, hi, step for data in [min, max] with about nticks ticks.
 * The range is widened to whole steps; a range of zero width is widened
 * around the value; NaN bounds give [0, 1].  p0, p1 are not touched.
 */
void svg_axis_auto(struct svg_axis *a, double min, double max, int nticks);

/* As svg_axis_auto with the range fixed to [lo, hi] (no widening). */
void svg_axis_fixed(struct svg_axis *a, double lo, double hi, int nticks);

/* Page position of the data value v (linear map lo..hi -> p0..p1). */
double svg_axis_map(const struct svg_axis *a, double v);

/*
 * Tick values of a, in order, into t (at most max); return the count.
 */
size_t svg_axis_ticks(const struct svg_axis *a, double *t, size_t max);

/*
 * The label of tick value v on a into buf (NUM_BUFSZ bytes): rounded
 * to the step's decimals and divided by 10^exp10.
 */
char *svg_tick_label(char *buf, const struct svg_axis *a, double v);

/* Width (px) of the widest tick label of a, at the 12 px tick size. */
double svg_axis_label_width(const struct svg_axis *a);

/* title with " (×10^k)" appended when a's labels are scaled; buf. */
char *svg_axis_title(char *buf, size_t size, const struct svg_axis *a,
    const char *title);

/*
 * Draw axis a along the bottom (x axis, which 'x') or the left (y axis,
 * 'y') of the plot box [x0, x1] x [y0, y1] px: grid lines, ticks, tick
 * labels (when labels is set) and the axis title (label markup, see
 * svg_text; NULL for none; "x10^k" is appended when exp10 is set).
 */
void svg_axis_draw(FILE *fp, const struct svg_axis *a, int which,
    double x0, double y0, double x1, double y1, int labels,
    const char *title);

/*
 * A readable label for a column named like the data conventions
 * (name_unit): "n_rpm" -> "n [r/min]", "pe_kw" -> "P_e [kW]",
 * "bsfc_g_kwh" -> "BSFC [g/kWh]", "eta_i" -> "η_i", "oob_mse" ->
 * "OOB MSE"; a "pred", "meas" or "sim" part becomes "predicted" ...
 * in front.  Unknown names keep their words, underscores becoming
 * spaces.  Written into buf of size bytes (truncated); returns buf.
 * The result uses svg_text's subscript markup.
 */
char *svg_col_label(char *buf, size_t size, const char *col);

/* As svg_col_label without the "predicted" ... word: the quantity. */
char *svg_col_quantity(char *buf, size_t size, const char *col);

/* The unit of a column name ("r/min" for n_rpm), or NULL. */
const char *svg_col_unit(const char *col);

#endif
