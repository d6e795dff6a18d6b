/* svgpage: what every chart shares: its options, the page, axis titles. */
#ifndef SVGPAGE_H
#define SVGPAGE_H

#include <stddef.h>
#include <stdio.h>

#define SVGP_MAXSTYLE	32
#define SVGP_MAXLEVEL	100	/* --levels */
#define SVGP_MAXVLINE	8
#define SVGP_MAXY	8

enum svgp_kind { SVGP_LINE, SVGP_SCATTER, SVGP_CONTOUR, SVGP_SURFACE };

/* What svg-plot was asked to draw.  NULL strings and NaN numbers mean
 * "the default" throughout; svgp_defaults() (svgplot.h) sets every
 * field. */
struct svgp_opts {
	enum svgp_kind kind;
	const char *xcol, *ycols, *zcol;	/* ycols: a comma list */
	const char *gcol, *fcol;	/* group and facet columns */
	double gstep, fstep;		/* round numeric groups to this step */
	const char *band;		/* "LO,HI" column names */
	double band_pct;		/* +- percent band (0: none) */
	int ref_yx;			/* draw y = x, equal x and y ranges */
	int free_x;			/* each facet fits its own x range */
	int free_y;			/* each facet fits its own y range */
	int stack;			/* one panel per y column, stacked
					 * over one shared x axis */
	const char *title, *caption;
	const char *xlabel, *ylabel, *zlabel;
	double width_px, height_px;
	const char *style[SVGP_MAXSTYLE];	/* "NAME=SPEC" */
	size_t nstyle;
	double vline[SVGP_MAXVLINE];	/* vertical marker lines at x */
	const char *vline_label[SVGP_MAXVLINE];
	size_t nvline;
	double xlo, xhi, ylo, yhi, zlo, zhi;	/* fixed ranges */
	double *levels;			/* contour levels, increasing (the
					 * caller's), or NULL */
	size_t nlevels_given;		/* how many, at most SVGP_MAXLEVEL */
	int nlevels;			/* about this many round levels (0:
					 * relative steps above the minimum) */
	double levels_step;		/* levels at its multiples (0: none) */
	const char *envelope;		/* full-load curve file, or NULL */
	const char *label, *overlay_label;	/* contour data set names */
	const char *inside;		/* mask column (0: outside) */
	double azimuth_deg, elevation_deg;	/* surface view */
	const char *legend;		/* auto, none, or a corner: ne nw se sw
					 * right */
};

/*
 * Page layout shared by every chart: start the document, write the title
 * (top) and the caption (bottom, wrapped), and return in *top and
 * *bottom the page rows (px) left for the chart between them.
 */
void svgp_page(const struct svgp_opts *o, double w_px, double h_px,
    FILE *out, double *top, double *bottom);

/* The axis title for column col: the label option when given, else
 * svg_col_label(col). */
const char *svgp_axis_title(char *buf, size_t size, const char *opt,
    const char *col);

#endif
