/* mvem-sim: the dynamic mean value engine model (paper Fig. 6, Fig. 10). */
#include <math.h>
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
#include "progress.h"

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

static void
help(void)
{
	printf("usage: mvem-sim %s\n\n", synopsis);
	fputs(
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
"      --step S          RK4 step in seconds (default 0.005; 0.02 for\n"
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
"  -h, --help; -V, --version\n", stdout);
}

/* Parse a comma list of positive speeds into sp (at most max). */
static size_t
parse_speeds(const char *arg, double *sp, size_t max)
{
	char *s = estrdup(arg), *tok;
	size_t n = 0;

	for (tok = strtok(s, ","); tok != NULL; tok = strtok(NULL, ",")) {
		if (n == max)
			opt_fail("--speeds: at most %zu speeds", max);
		sp[n] = opt_num_arg("--speeds", tok, 1, 1e5);
		if (n > 0 && sp[n] <= sp[n - 1])
			opt_fail("--speeds: speeds must increase");
		n++;
	}
	free(s);
	if (n == 0)
		opt_fail("--speeds: empty list");
	return n;
}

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
		{ "help", OPT_NOARG, 'h' }, { "version", OPT_NOARG, 'V' },
		{ "tsv", OPT_NOARG, 't' }, { "delimiter", OPT_ARG, 'd' },
		{ "no-header", OPT_NOARG, 'H' },
		{ "precision", OPT_ARG, 'p' }, { "engine", OPT_ARG, 'e' },
		{ "threads", OPT_ARG, 'j' }, { "eta", OPT_ARG, 'E' },
		{ "load-char", OPT_NOARG, 'L' },
		{ "build-map", OPT_NOARG, 'B' },
		{ "summary", OPT_NOARG, 'S' }, { "step", OPT_ARG, 1 },
		{ "interval", OPT_ARG, 2 }, { "load-mode", OPT_ARG, 3 },
		{ "speeds", OPT_ARG, 4 }, { "speed-tol", OPT_ARG, 5 },
		{ "window", OPT_ARG, 6 }, { "tol-dx", OPT_ARG, 7 },
		{ "tol-rate", OPT_ARG, 8 }, { "timeout", OPT_ARG, 9 },
		{ "markdown", OPT_NOARG, 10 }, { "max-time", OPT_ARG, 11 },
		{ "set", OPT_ARG, 12 }, { "march", OPT_NOARG, 13 },
		{ "progress", OPT_NOARG, 14 }, { "no-progress", OPT_NOARG, 15 },
		{ NULL, 0, 0 }
	};
	static double speeds[64] = { 800, 1000, 1200, 1400, 1500 };
	static const char *sets[64];
	size_t nsets = 0;
	struct opt_state st = { 1, NULL, NULL, 0, "" };
	struct mvem_run_opts o;
	struct mvem_par par;
	struct mvem_src *src = NULL;
	const char *engine = NULL, *eta = NULL, *input = NULL;
	struct csv_reader *r;
	struct eng *e = NULL;
	char delim = ',';
	int c, run = RUN_SCENARIO, markdown = 0;

	err_init("mvem-sim");
	opt_set_usage(synopsis);
	memset(&o, 0, sizeof(o));
	o.h_s = 0;
	o.threads = 1;
	o.header = 1;
	o.speeds = speeds;
	o.nspeeds = 5;
	o.speed_tol_rpm = 10;
	o.interval_s = 0.1;
	o.max_time_s = MVEM_MAX_TIME_DEFAULT;
	o.load_dyno = 1;
	o.progress = PROGRESS_AUTO;
	mvem_steady_default(&o.steady);
	while ((c = opt_next(&st, argc, argv, "Hhtd:e:j:p:", longopts)) != -1) {
		switch (c) {
		case 'H': o.header = 0; break;
		case 'h': help(); efclose(stdout, "<stdout>"); return 0;
		case 'V': opt_version();
		case 't': delim = '\t'; break;
		case 'd': delim = opt_delim_arg(st.name, st.arg); break;
		case 'p': o.digits = (int)opt_long_arg(st.name, st.arg, 1, 17);
			break;
		case 'e': engine = st.arg; break;
		case 'j': o.threads = opt_threads_arg(st.name, st.arg);
			break;
		case 'E': eta = st.arg; break;
		case 'L': run = RUN_LOADCHAR; break;
		case 'B': run = RUN_MAP; break;
		case 'S': run = RUN_SUMMARY; break;
		case 1: o.h_s = opt_num_arg(st.name, st.arg, 1e-5, 0.05); break;
		case 2: o.interval_s = opt_num_arg(st.name, st.arg, 1e-5, 1e4);
			break;
		case 3: o.load = parse_load_mode(st.arg, &o.load_dyno); break;
		case 4: o.nspeeds = parse_speeds(st.arg, speeds, 64); break;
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
		case 14: o.progress = PROGRESS_ON; break;
		case 15: o.progress = PROGRESS_OFF; break;
		}
	}
	if (argc - st.ind > 1)
		opt_fail("too many operands");
	if (nsets > 0 && engine == NULL)
		opt_fail("--set needs an engine definition (-e file)");
	if (markdown && run != RUN_SUMMARY)
		opt_fail("--markdown needs --summary");
	if (st.ind < argc)
		input = argv[st.ind];
	if (o.h_s == 0)
		o.h_s = run == RUN_SCENARIO ? MVEM_H_DEFAULT : MVEM_H_STEADY;
	if (run != RUN_SUMMARY && engine == NULL)
		opt_fail("an engine definition is required (-e file)");
	if ((run == RUN_SCENARIO || run == RUN_LOADCHAR) && eta == NULL)
		opt_fail("an efficiency source is required (--eta src)");
	if (run == RUN_SCENARIO && fabs(o.interval_s / o.h_s -
	    round(o.interval_s / o.h_s)) > 1e-6 * o.interval_s / o.h_s + 1e-9)
		opt_fail("--interval must be a whole number of steps (--step)");
	if (eta != NULL)
		src = mvem_src_open(eta);
	if (engine != NULL) {
		e = eng_load_set(engine, sets, nsets);
		mvem_par_init(&par, e);
		o.par = &par;
	}
	o.src = src;
	r = csv_open(input, delim, o.header);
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
	efclose(stdout, "<stdout>");
	return 0;
}
