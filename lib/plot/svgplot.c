/* svgplot: the svg-plot filter: option defaults and checks, dispatch to a chart. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "num.h"
#include "svgcont.h"
#include "svgpanel.h"
#include "svgplot.h"
#include "svgstyle.h"
#include "svgsurf.h"


void
svgp_defaults(struct svgp_opts *o)
{
	memset(o, 0, sizeof *o);
	o->kind = SVGP_LINE;
	o->gstep = o->fstep = 0;
	o->xlo = o->xhi = o->ylo = o->yhi = o->zlo = o->zhi = num_missing();
	o->nlevels = 0;
	o->azimuth_deg = -130;
	o->elevation_deg = 30;
	o->inside = "inside";
	o->legend = "auto";
}

const char *
svgp_check(const struct svgp_opts *o)
{
	static char buf[300];
	struct svg_style s;
	const char *eq, *msg;
	size_t i;

	if (o->kind <= SVGP_SCATTER && (o->xcol == NULL || o->ycols == NULL))
		return "line and scatter charts need -x and -y";
	if (o->kind >= SVGP_CONTOUR && o->fcol != NULL)
		return "--facet is for line and scatter charts";
	if (o->free_x && o->fcol == NULL)
		return "--free-x needs --facet";
	if (o->free_y && o->fcol == NULL)
		return "--free-y needs --facet (--stack has free y axes)";
	if (o->stack && (o->kind > SVGP_SCATTER || o->fcol != NULL ||
	    o->ref_yx))
		return "--stack is for line and scatter charts without "
		    "--facet or --ref";
	if (o->stack && o->ycols != NULL && strchr(o->ycols, ',') == NULL)
		return "--stack needs several -y columns";
	if ((o->levels != NULL) + (o->nlevels > 0) + (o->levels_step > 0) > 1)
		return "--levels, --nlevels and --levels-step go alone";
	if (o->kind != SVGP_CONTOUR && (o->envelope != NULL ||
	    o->levels_step > 0))
		return "--envelope and --levels-step are for contour charts";
	for (i = 0; i < o->nstyle; i++) {
		memset(&s, 0, sizeof s);
		if ((eq = strchr(o->style[i], '=')) == NULL || eq == o->style[i])
			return "--style: expected NAME=SPEC";
		if ((msg = svg_style_apply(&s, eq + 1)) != NULL) {
			snprintf(buf, sizeof buf, "--style '%.200s': %s",
			    o->style[i], msg);
			return buf;
		}
	}
	if (strcmp(o->legend, "auto") != 0 && strcmp(o->legend, "none") != 0 &&
	    strcmp(o->legend, "right") != 0 && strcmp(o->legend, "ne") != 0 &&
	    strcmp(o->legend, "nw") != 0 && strcmp(o->legend, "se") != 0 &&
	    strcmp(o->legend, "sw") != 0)
		return "--legend: expected auto, none, right, ne, nw, se or sw";
	return NULL;
}

void
svgp_run(const struct svgp_opts *o, struct csv_reader *r,
    struct csv_reader *ov, FILE *out)
{
	switch (o->kind) {
	case SVGP_LINE:
	case SVGP_SCATTER:
		svgp_xy(o, r, out);
		break;
	case SVGP_CONTOUR:
		svgp_contour(o, r, ov, out);
		break;
	case SVGP_SURFACE:
		svgp_surface(o, r, out);
		break;
	}
}
