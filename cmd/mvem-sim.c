/* mvem-sim: the dynamic mean value engine model (paper Fig. 6, Fig. 10). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "engine.h"
#include "err.h"
#include "mvem.h"
#include "mvemint.h"
#include "mvemmap.h"
#include "mvemrun.h"
#include "mvemscn.h"
#include "mvemsrc.h"
#include "num.h"
#include "opt.h"

static const char synopsis[] =
    "[-Hht] [-d delim] -e engine [--set key=value] --eta src\n"
    "                 [-j threads] [-p digits] [--step s] [--interval s]\n"
    "                 [--load-mode mode] [--max-time s]\n"
    "                 [--progress | --no-progress] [file]\n"
    "       mvem-sim --load-char [-Hht] [-d delim] -e engine [--set key=value]\n"
    "                 --eta src [-j threads] [-p digits] [--speeds list]\n"
    "                 [--speed-tol r/min] [--march] [--step s] [--window s]\n"
    "                 [--tol-dx x] [--tol-rate x] [--timeout s] [file]\n"
    "       mvem-sim --build-map [-Hht] [-d delim] -e engine [--set key=value]\n"
    "                 [-p digits] [file]\n"
    "       mvem-sim --summary [-Hht] [-d delim] [-p digits] [--markdown] [file]";

enum { RUN_SCENARIO, RUN_LOADCHAR, RUN_MAP, RUN_SUMMARY };

static const char help[] =
"Simulate the mean value engine model (mvem-sim(1)): a transient scenario\n"
"(t_s, n_set_rpm, load_kw or load_nm) to a time series; with --load-char,\n"
"measured points (n_rpm, pe_kw, bsfc_g_kwh[, set]) to steady states with the\n"
"speed imposed; with --build-map, training rows to the Method 1 eta_i map;\n"
"with --summary, load-characteristic rows to an error table.\n\n"
"  -e, --engine FILE     engine definition (engine.conf(5))\n"
"      --set KEY=VALUE   override a key of the engine file (repeatable)\n"
"      --eta SRC         efficiency: rf:FILE, map:FILE or const:X\n"
"  -j, --threads N       operating points in parallel (default 1)\n"
"  -p, --precision N     print N significant digits (default round-trip)\n"
"  -d, --delimiter C     field delimiter (default ','); -t for TAB\n"
"  -H, --no-header       no header in and out: columns by position\n"
"      --step S          RK4 step in seconds (default 0.005; 0.01 for\n"
"                        --load-char and --build-map)\n"
"      --interval S      output interval of a scenario (default 0.1)\n"
"      --load-mode M     dyno (default), propeller or generator\n"
"      --max-time S      longest scenario accepted (default 86400 s)\n"
"      --progress        simulated time on stderr (default: when it is a\n"
"                        terminal); --no-progress never\n"
"      --speeds LIST     speed lines kept (default 800,1000,1200,1400,1500)\n"
"      --speed-tol R     a point is on a line within R r/min (default 10)\n"
"      --march           --load-char: march every point in time (default:\n"
"                        Newton's method, marching only where it fails)\n"
"      --markdown        --summary: a markdown table instead of CSV\n"
"      --window S; --tol-dx X; --tol-rate X; --timeout S\n"
"                        steady-state criterion (default 3, 2e-5, 1e-5, 200)\n"
"  -h, --help; -V, --version\n";

static enum mvem_load
parse_load_mode(const char *arg, int *dyno)
{
	*dyno = 0;
	if (strcmp(arg, "dyno") == 0) {
		*dyno = 1;
		return MVEM_LOAD_TORQUE;
	}
	if (strcmp(arg, "propeller") == 0)
		return MVEM_LOAD_PROPELLER;
	if (strcmp(arg, "generator") == 0)
		return MVEM_LOAD_GENERATOR;
	opt_fail("--load-mode: expected dyno, propeller or generator, not "
	    "'%s'", arg);
}

int
main(int argc, char **argv)
{
	static const struct opt_long longopts[] = {
		{ "eta", OPT_ARG, 'E' }, { "load-char", OPT_NOARG, 'L' },
		{ "build-map", OPT_NOARG, 'B' }, { "summary", OPT_NOARG, 'S' },
		{ "step", OPT_ARG, 1 }, { "interval", OPT_ARG, 2 },
		{ "load-mode", OPT_ARG, 3 }, { "speeds", OPT_ARG, 4 },
		{ "speed-tol", OPT_ARG, 5 }, { "window", OPT_ARG, 6 },
		{ "tol-dx", OPT_ARG, 7 }, { "tol-rate", OPT_ARG, 8 },
		{ "timeout", OPT_ARG, 9 }, { "markdown", OPT_NOARG, 10 },
		{ "max-time", OPT_ARG, 11 }, { "set", OPT_ARG, 12 },
		{ "march", OPT_NOARG, 13 },
		{ "progress", OPT_NOARG, OPT_PROGRESS },
		{ "no-progress", OPT_NOARG, OPT_NO_PROGRESS },
		{ NULL, 0, 0 }
	};
	double *speeds = NULL;
	static const char *sets[64];
	size_t nsets = 0;
	struct opt_state st;
	struct opt_common com;
	struct mvem_run_opts o;
	struct mvem_par par;
	struct mvem_src *src = NULL;
	const char *engine, *eta = NULL, *eta_arg, *input, *msg;
	double eta_c;
	struct csv_reader *r;
	struct eng *e = NULL;
	int c, run = RUN_SCENARIO, markdown = 0;

	opt_start(&st, &com, "mvem-sim", synopsis, help);
	mvem_run_defaults(&o);
	while ((c = opt_next(&st, argc, argv, "Htd:e:j:p:", longopts)) != -1) {
		switch (c) {
		case 'E': eta = st.arg;
			mvem_src_parse(eta, &eta_arg, &eta_c); break;
		case 'L': run = RUN_LOADCHAR; break;
		case 'B': run = RUN_MAP; break;
		case 'S': run = RUN_SUMMARY; break;
		case 1: o.h_s = opt_num_arg(st.name, st.arg, 1e-5, 0.05); break;
		case 2: o.interval_s = opt_num_arg(st.name, st.arg, 1e-5, 1e4);
			break;
		case 3: o.load = parse_load_mode(st.arg, &o.load_dyno); break;
		case 4: free(speeds);
			o.speeds = speeds = opt_list_arg(st.name, st.arg, 1, 1e5,
			    &o.nspeeds);
			opt_increasing(st.name, "speeds", speeds, o.nspeeds);
			break;
		case 5: o.speed_tol_rpm = opt_num_arg(st.name, st.arg, 0, 1e4);
			break;
		case 6: o.steady.window_s = opt_num_arg(st.name, st.arg, 0.01,
		    1e3); break;
		case 7: o.steady.tol_dx = opt_num_arg(st.name, st.arg, 0, 1);
			break;
		case 8: o.steady.tol_rate = opt_num_arg(st.name, st.arg, 0, 1);
			break;
		case 9: o.steady.t_max_s = opt_num_arg(st.name, st.arg, 0.01,
		    1e6); break;
		case 10: markdown = 1; break;
		case 11: o.max_time_s = opt_num_arg(st.name, st.arg, 0, 1e9);
			break;
		case 12: if (nsets == 64)
				opt_fail("--set: at most 64 overrides");
			sets[nsets++] = st.arg; break;
		case 13: o.march = 1; break;
		default: opt_common(&com, c, &st); break;
		}
	}
	input = opt_input(&st, argc, argv);
	engine = com.engine;
	o.header = com.header;
	o.digits = com.digits;
	o.threads = com.threads;
	o.progress = com.progress;
	if (nsets > 0 && engine == NULL)
		opt_fail("--set needs an engine definition (-e file)");
	opt_die_is_usage(1);
	eng_check_sets(sets, nsets);
	opt_die_is_usage(0);
	if (markdown && run != RUN_SUMMARY)
		opt_fail("--markdown needs --summary");
	if (run != RUN_SUMMARY && engine == NULL)
		opt_fail("an engine definition is required (-e file)");
	if ((run == RUN_SCENARIO || run == RUN_LOADCHAR) && eta == NULL)
		opt_fail("an efficiency source is required (--eta src)");
	if ((msg = mvem_run_finish(&o, run == RUN_SCENARIO)) != NULL)
		opt_fail("%s", msg);
	if (eta != NULL)
		src = mvem_src_open(eta);
	if (engine != NULL) {
		e = eng_load_set(engine, sets, nsets);
		mvem_par_init(&par, e);
		o.par = &par;
	}
	o.src = src;
	r = csv_open(input, com.delim, o.header);
	if (run == RUN_LOADCHAR)
		mvem_load_char(&o, r, stdout);
	else if (run == RUN_MAP)
		mvem_build_map(&o, r, stdout);
	else if (run == RUN_SUMMARY)
		mvem_summary(r, stdout, o.digits, markdown, o.header);
	else
		mvem_scenario(&o, r, stdout);
	csv_close(r);
	mvem_src_free(src);
	if (e != NULL)
		mvem_par_free(&par);
	eng_free(e);
	free(speeds);
	efclose(stdout, "<stdout>");
	return 0;
}
