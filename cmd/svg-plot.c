/* svg-plot: draw a table as a line, scatter, contour or surface chart (SVG). */
#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "err.h"
#include "num.h"
#include "opt.h"
#include "svgplot.h"

static const char synopsis[] =
    "line|scatter|contour|surface [-Hht] [-d delim] [-x col] [-y cols]\n"
    "                [-z col] [-g col] [--group-step s] [--facet col]\n"
    "                [--facet-step s] [--free-x] [--free-y] [--stack]\n"
    "                [--band lo,hi] [--band-pct p] [--ref y=x]\n"
    "                [--style name=spec] [--vline x[=label]] [--levels list]\n"
    "                [--nlevels n] [--levels-step s] [--envelope file]\n"
    "                [--overlay file] [--label text] [--overlay-label text]\n"
    "                [--inside col] [--view az,el] [--xrange a:b]\n"
    "                [--yrange a:b] [--zrange a:b] [--title text]\n"
    "                [--caption text] [--xlabel text] [--ylabel text]\n"
    "                [--zlabel text] [--legend where] [--width px]\n"
    "                [--height px] [file]";

static int parse_kind(const char *s, struct svgp_opts *o);
static void parse_range(const char *name, const char *arg, double *lo,
    double *hi);
static void parse_vline(struct svgp_opts *o, const char *arg);
static void parse_view(struct svgp_opts *o, const char *arg);
static void option(struct svgp_opts *o, struct opt_common *com, int c,
    const struct opt_state *st);

static const char help[] =
"Read a table (CSV, or TSV with -t) and write one chart as standalone SVG 1.1\n"
"on stdout.  Axis titles come from the column names (n_rpm -> n [r/min]).\n\n"
"  line, scatter       -x COL -y COL[,COL...]: series by column and by -g group\n"
"  contour             iso-lines of -z over (-x, -y) on a grid or scattered\n"
"                      points; --overlay FILE adds a second data set, dashed\n"
"  surface             -z over (-x, -y) as a shaded 3-D mesh with a colour bar\n\n"
"  -x, -y, -z COL      columns (contour and surface: n_rpm, pe_kw, bsfc_g_kwh)\n"
"  -g COL              one series per value (colour); --group-step S rounds\n"
"  --facet COL         one panel per value; --facet-step S rounds;\n"
"                      --free-x, --free-y: each panel fits its own range\n"
"  --stack             one panel per -y column, stacked over a shared x axis\n"
"  --band LO,HI        shaded band between two columns; --band-pct P: +-P %\n"
"  --ref y=x           the line y = x, with equal x and y ranges\n"
"  --style NAME=SPEC   look of a series (NAME: y column, group, or col/group);\n"
"                      SPEC: line,dashed,dotted,markers,band,color=#rrggbb|N,\n"
"                      marker=circle|square|triangle|diamond|down|cross,\n"
"                      width=W,label=TEXT (last)\n"
"  --vline X[=LABEL]   a dashed vertical marker line (up to 8)\n"
"  --levels A,B,...    contour levels (default: steps of 1, 2, 3, 5, 7.5, 10,\n"
"                      15, 20, 30, 50 ... % above the minimum); --nlevels N:\n"
"                      about N round ones; --levels-step S: multiples of S\n"
"  --envelope FILE     full-load curve (x column, y or its _max form): a\n"
"                      smooth line, nothing drawn above it\n"
"  --label, --overlay-label TEXT  names of the two contour data sets\n"
"  --inside COL        rows where COL is 0 are outside (default 'inside')\n"
"  --view AZ,EL        surface view angles in degrees (default -130,30)\n"
"  --xrange, --yrange, --zrange A:B  fixed axis ranges\n"
"  --title, --caption, --xlabel, --ylabel, --zlabel TEXT\n"
"  --legend WHERE      auto, none, right, ne, nw, se or sw\n"
"  --width, --height PX  page size\n"
"  -d, --delimiter C; -t, --tsv; -H, --no-header; -h, --help; -V, --version\n";

static int
parse_kind(const char *s, struct svgp_opts *o)
{
	static const char *const kinds[] = { "line", "scatter", "contour",
		"surface" };
	size_t i;

	for (i = 0; i < 4; i++)
		if (strcmp(s, kinds[i]) == 0) {
			o->kind = (enum svgp_kind)i;
			return 1;
		}
	return 0;
}

static void
parse_range(const char *name, const char *arg, double *lo, double *hi)
{
	struct opt_range r;

	if (opt_range_parse(arg, OPT_RANGE_STRICT, -DBL_MAX, DBL_MAX, &r) != 0)
		opt_fail("%s: expected A:B with A < B", name);
	*lo = r.from;
	*hi = r.to;
}

static void
parse_vline(struct svgp_opts *o, const char *arg)
{
	char buf[128];
	const char *eq = strchr(arg, '=');
	size_t n = eq != NULL ? (size_t)(eq - arg) : strlen(arg);

	if (o->nvline == SVGP_MAXVLINE)
		opt_fail("--vline: at most %d", SVGP_MAXVLINE);
	if (n >= sizeof buf)
		opt_fail("--vline: expected X[=LABEL]");
	memcpy(buf, arg, n);
	buf[n] = '\0';
	if (num_parse(buf, &o->vline[o->nvline]) != NUM_OK)
		opt_fail("--vline: expected X[=LABEL]");
	o->vline_label[o->nvline++] = eq != NULL ? eq + 1 : NULL;
}

static void
parse_view(struct svgp_opts *o, const char *arg)
{
	char buf[64];
	const char *c = strchr(arg, ',');

	if (c == NULL || (size_t)(c - arg) >= sizeof buf)
		opt_fail("--view: expected AZ,EL in degrees");
	memcpy(buf, arg, (size_t)(c - arg));
	buf[c - arg] = '\0';
	o->azimuth_deg = opt_num_arg("--view", buf, -360, 360);
	o->elevation_deg = opt_num_arg("--view", c + 1, 5, 85);
}

/* One option but --overlay; the common ones go to com. */
static void
option(struct svgp_opts *o, struct opt_common *com, int c,
    const struct opt_state *st)
{
	const char *a = st->arg;

	switch (c) {
	case 'x': o->xcol = a; break;
	case 'y':
		if (opt_names_arg(st->name, a) > SVGP_MAXY)
			opt_fail("-y: at most %d columns", SVGP_MAXY);
		o->ycols = a;
		break;
	case 'z': o->zcol = a; break;
	case 'g': o->gcol = a; break;
	case 1: o->gstep = opt_num_arg(st->name, a, 1e-300, 1e300); break;
	case 2: o->fcol = a; break;
	case 3: o->fstep = opt_num_arg(st->name, a, 1e-300, 1e300); break;
	case 4:
		if (opt_names_arg(st->name, a) != 2)
			opt_fail("--band: expected LO,HI column names");
		o->band = a;
		break;
	case 5: o->band_pct = opt_num_arg(st->name, a, 0.001, 100); break;
	case 6:
		if (strcmp(a, "y=x") != 0)
			opt_fail("--ref: only 'y=x' is known");
		o->ref_yx = 1;
		break;
	case 7:
		if (o->nstyle == SVGP_MAXSTYLE)
			opt_fail("--style: at most %d", SVGP_MAXSTYLE);
		o->style[o->nstyle++] = a;
		break;
	case 8: parse_vline(o, a); break;
	case 9:
		free(o->levels);
		o->levels = opt_list_arg(st->name, a, -HUGE_VAL, HUGE_VAL,
		    &o->nlevels_given);
		opt_increasing(st->name, "levels", o->levels, o->nlevels_given);
		if (o->nlevels_given > SVGP_MAXLEVEL)
			opt_fail("--levels: at most %d levels", SVGP_MAXLEVEL);
		break;
	case 10: o->nlevels = (int)opt_long_arg(st->name, a, 2, 50); break;
	case 12: o->label = a; break;
	case 13: o->overlay_label = a; break;
	case 14: o->inside = a; break;
	case 15: parse_view(o, a); break;
	case 16: parse_range(st->name, a, &o->xlo, &o->xhi); break;
	case 17: parse_range(st->name, a, &o->ylo, &o->yhi); break;
	case 18: parse_range(st->name, a, &o->zlo, &o->zhi); break;
	case 19: o->title = a; break;
	case 20: o->caption = a; break;
	case 21: o->xlabel = a; break;
	case 22: o->ylabel = a; break;
	case 23: o->zlabel = a; break;
	case 24: o->legend = a; break;
	case 25: o->width_px = opt_num_arg(st->name, a, 200, 4000); break;
	case 26: o->height_px = opt_num_arg(st->name, a, 150, 4000); break;
	case 27: o->free_x = 1; break;
	case 30: o->levels_step = opt_num_arg(st->name, a, 1e-300, 1e300);
		break;
	case 31: o->envelope = a; break;
	case 28: o->free_y = 1; break;
	case 29: o->stack = 1; break;
	default: opt_common(com, c, st); break;
	}
}

int
main(int argc, char **argv)
{
	static const struct opt_long longopts[] = {
		{ "group-step", OPT_ARG, 1 }, { "facet", OPT_ARG, 2 },
		{ "facet-step", OPT_ARG, 3 }, { "band", OPT_ARG, 4 },
		{ "band-pct", OPT_ARG, 5 }, { "ref", OPT_ARG, 6 },
		{ "style", OPT_ARG, 7 }, { "vline", OPT_ARG, 8 },
		{ "levels", OPT_ARG, 9 }, { "nlevels", OPT_ARG, 10 },
		{ "overlay", OPT_ARG, 11 }, { "label", OPT_ARG, 12 },
		{ "overlay-label", OPT_ARG, 13 }, { "inside", OPT_ARG, 14 },
		{ "view", OPT_ARG, 15 }, { "xrange", OPT_ARG, 16 },
		{ "yrange", OPT_ARG, 17 }, { "zrange", OPT_ARG, 18 },
		{ "title", OPT_ARG, 19 }, { "caption", OPT_ARG, 20 },
		{ "xlabel", OPT_ARG, 21 }, { "ylabel", OPT_ARG, 22 },
		{ "zlabel", OPT_ARG, 23 }, { "legend", OPT_ARG, 24 },
		{ "width", OPT_ARG, 25 }, { "height", OPT_ARG, 26 },
		{ "free-x", OPT_NOARG, 27 }, { "free-y", OPT_NOARG, 28 },
		{ "stack", OPT_NOARG, 29 }, { "levels-step", OPT_ARG, 30 },
		{ "envelope", OPT_ARG, 31 },
		{ NULL, 0, 0 }
	};
	struct opt_state st;
	struct opt_common com;
	struct svgp_opts o;
	struct csv_reader *r, *ov = NULL;
	const char *input, *overlay = NULL, *msg;
	int c, have_kind = 0;

	opt_start(&st, &com, "svg-plot", synopsis, help);
	svgp_defaults(&o);
	if (argc > 1 && parse_kind(argv[1], &o)) {
		have_kind = 1;
		st.ind = 2;
	}
	while ((c = opt_next(&st, argc, argv, "Htd:x:y:z:g:", longopts)) != -1)
		if (c == 11)
			overlay = st.arg;
		else
			option(&o, &com, c, &st);
	if (!have_kind) {
		if (st.ind >= argc)
			opt_fail("a chart type is required (line, scatter, "
			    "contour or surface)");
		if (!parse_kind(argv[st.ind], &o))
			opt_fail("unknown chart type '%s'", argv[st.ind]);
		st.ind++;
	}
	input = opt_input(&st, argc, argv);
	if (overlay != NULL && o.kind != SVGP_CONTOUR)
		opt_fail("--overlay is for contour charts");
	if ((msg = svgp_check(&o)) != NULL)
		opt_fail("%s", msg);
	r = csv_open(input, com.delim, com.header);
	if (overlay != NULL)
		ov = csv_open(overlay, com.delim, com.header);
	svgp_run(&o, r, ov, stdout);
	free(o.levels);
	csv_close(r);
	csv_close(ov);
	efclose(stdout, "<stdout>");
	return 0;
}
