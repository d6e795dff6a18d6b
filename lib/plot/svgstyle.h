/* svgstyle: series styles (line, dashes, markers, bands) and legends. */
#ifndef SVGSTYLE_H
#define SVGSTYLE_H

#include <stddef.h>
#include <stdio.h>

enum { SVG_NOLINE, SVG_SOLID, SVG_DASHED, SVG_DOTTED };

/* How one series is drawn. */
struct svg_style {
	char color[8];		/* "#rrggbb" */
	int line;		/* SVG_NOLINE, SVG_SOLID, SVG_DASHED, SVG_DOTTED */
	int marker;		/* -1 none, else a shape of svg_marker */
	int band;		/* nonzero: draw the series' band (if it has one) */
	double width_px;	/* line width */
	const char *label;	/* legend text, NULL: the series' name */
};

/*
 * Apply a style spec, a comma list of words, to s: "line", "dashed",
 * "dotted", "markers" choose the look (those not listed are turned off
 * once one is given); "band" asks for the band; "color=#rrggbb" or
 * "color=N" (palette entry N, 1-based); "marker=circle|square|triangle|
 * diamond|down|cross"; "width=W" (px, 0.1..20); "label=TEXT" takes the
 * rest of the spec.  Return NULL, or a static message saying what is
 * wrong.
 */
const char *svg_style_apply(struct svg_style *s, const char *spec);

/* The stroke attributes of s's line (colour, width, dashes) in buf. */
char *svg_style_stroke(char *buf, size_t size, const struct svg_style *s);

/* One legend row. */
struct svg_legend_item {
	const char *label;	/* svg_text markup */
	struct svg_style style;
};

/* Size in px of the legend box of the n items. */
void svg_legend_size(const struct svg_legend_item *it, size_t n,
    double *w_px, double *h_px);

/* Draw the legend with its top-left corner at (x, y) px. */
void svg_legend_draw(FILE *fp, const struct svg_legend_item *it, size_t n,
    double x, double y);

#endif
