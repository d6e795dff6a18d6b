/* svgxy: the data of a line or scatter chart: series, keys, axes, layout. */
#ifndef SVGXY_H
#define SVGXY_H

#include <stddef.h>

#include "csv.h"
#include "svgaxis.h"
#include "svgpage.h"
#include "svgstyle.h"

#define MAXGROUP	64
#define MAXFACET	24
#define MAXKEY		(SVGP_MAXY * MAXGROUP)

/* A legend entry: one y column in one group, with its style. */
struct key {
	size_t yk, g;
	struct svg_style st;
	char label[512];
	int used;
};

/* The points of one key in one facet. */
struct series {
	size_t key, f;
	double *x, *y, *lo, *hi;
	size_t n, cap;
};

/* Distinct values of a group or facet column, in display order. */
struct names {
	char *v[MAXFACET > MAXGROUP ? MAXFACET : MAXGROUP];
	size_t n, max;
	size_t rank[MAXGROUP];	/* display position of v[i] */
};

struct xy {
	const struct svgp_opts *o;
	char ycol[SVGP_MAXY][128];
	size_t ny, yi[SVGP_MAXY];
	long xi, gi, fi, loi, hii;
	struct names groups, facets;
	struct key keys[MAXKEY];
	struct series *ser;
	size_t nser, last;
	struct svg_axis ax, ay;
	struct svg_axis fax[MAXFACET];	/* x axis of each facet */
	struct svg_axis fay[MAXFACET];	/* y axis of each facet */
	int free_y;			/* fay differ (--free-y, --stack) */
	int any_band_style;
	/* layout */
	double w, h, top, bottom, left, right;
	size_t ncol, nrow;
	double pw, ph, strip, gapx, gapy;
};

/*
 * Read the table r for the chart o into p (zeroed by the caller): the
 * series of every y column, group and facet, their keys and styles, the
 * page size and the axes.  Dies on data errors.
 */
void svgx_load(struct xy *p, const struct svgp_opts *o,
    struct csv_reader *r);

/* The legend rows of p into it (room for MAXGROUP + SVGP_MAXY); count. */
size_t svgx_legend_items(const struct xy *p, struct svg_legend_item *it);

/*
 * Columns of the panel grid for nf panels: one for --stack, else up to
 * 3 in a row, then about the square root.
 */
size_t svgx_grid_cols(const struct xy *p, size_t nf);

/* Free p and what it holds. */
void svgx_free(struct xy *p);

#endif
