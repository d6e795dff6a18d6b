/* svgplot: the svg-plot filter: a table in, one chart as SVG out. */
#ifndef SVGPLOT_H
#define SVGPLOT_H

#include <stdio.h>

#include "csv.h"

#define SVGP_MAXSTYLE	32
#define SVGP_MAXVLINE	8
#define SVGP_MAXY	8

enum svgp_kind { SVGP_LINE, SVGP_SCATTER, SVGP_CONTOUR, SVGP_SURFACE };

/* What svg-plot was asked to draw.  NULL strings and NaN numbers mean
 * "the default" throughout; svgp_defaults() sets every field. */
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
	const char *levels;		/* contour levels, a comma list */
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

/* Line and scatter charts (svgxy.c). */
void svgp_xy(const struct svgp_opts *o, struct csv_reader *r, FILE *out);

/* Contour chart (svgcont.c) and surface chart (svgsurf.c). */
void svgp_contour(const struct svgp_opts *o, struct csv_reader *r,
    struct csv_reader *ov, FILE *out);
void svgp_surface(const struct svgp_opts *o, struct csv_reader *r,
    FILE *out);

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
