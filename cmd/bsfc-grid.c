/* bsfc-grid: BSFC over a speed x power grid from an efficiency forest. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bsfc.h"
#include "engine.h"
#include "err.h"
#include "num.h"
#include "opt.h"
#include "rf.h"

static const char synopsis[] =
    "[-ht] [-d delim] -e engine -m model | --measured file [-p digits]\n"
    "                 [--line-gap rpm] [--skip-missing] [--speed from:to:step]\n"
    "                 [--power from:to:step] [--full-load file] [--no-envelope]\n"
    "                 [--min-load frac] [--mark] [--matrix | --optimum | --propeller]\n"
    "                 [--propeller-k k] [--speed-input col] [--power-input col]";

static const char help[] =
"Compute BSFC over a speed x power grid from a forest of eta_i(n, P) (Eq. 4\n"
"solved for BSFC with the engine's friction model) or of BSFC itself, inside\n"
"the full-load envelope.\n\n"
"  -e, --engine FILE       engine definition (friction, Hu, full-load curve)\n"
"  -m, --model FILE        forest from rf-train (inputs n_rpm, pe_kw)\n"
"      --measured FILE     grid measured points (n_rpm, pe_kw, bsfc_g_kwh)\n"
"                          instead: linear along and between speed lines\n"
"      --line-gap R        speeds further apart than R r/min are separate\n"
"                          lines (default 20)\n"
"      --skip-missing      --measured: drop rows with a missing value\n"
"      --speed A:B:S       speeds from A to B by S r/min (default: the\n"
"                          full-load curve's range, step 10)\n"
"      --power A:B:S       powers in kW (default: step 1/50 of the maximum\n"
"                          full-load power, up to it)\n"
"      --full-load FILE    full-load curve (n_rpm, pe_max_kw or torque_max_nm);\n"
"                          default: full_load_curve of the engine definition\n"
"      --no-envelope       no full-load limit (every grid point)\n"
"      --min-load F        points below F x full-load power are outside too\n"
"      --mark              keep points outside the envelope, with inside = 0\n"
"      --matrix            one row per speed, one column per power\n"
"      --optimum           minimum BSFC over speed at each power\n"
"      --propeller         BSFC along P = k n^3 (k through the rated point)\n"
"      --propeller-k K     the propeller constant k in kW/(r/min)^3\n"
"  -t, -d C, -p N          TSV, delimiter, significant digits\n"
"  -h, --help; -V, --version\n";

/* --speed and --power: from:to:step. */
static struct bsfc_range
range_arg(const char *name, const char *arg)
{
	struct opt_range r;
	struct bsfc_range b;

	if (opt_range_parse(arg, OPT_RANGE_STEP, 0, DBL_MAX, &r) != 0)
		opt_fail("option '%s': '%s' is not from:to:step with "
		    "0 <= from <= to and step > 0", name, arg);
	b.from = r.from;
	b.to = r.to;
	b.step = r.step;
	return b;
}

int
main(int argc, char **argv)
{
	static const struct opt_long longopts[] = {
		{ "speed", OPT_ARG, 1 }, { "power", OPT_ARG, 2 },
		{ "full-load", OPT_ARG, 3 }, { "no-envelope", OPT_NOARG, 4 },
		{ "mark", OPT_NOARG, 5 }, { "matrix", OPT_NOARG, 6 },
		{ "optimum", OPT_NOARG, 7 }, { "propeller", OPT_NOARG, 8 },
		{ "propeller-k", OPT_ARG, 9 }, { "speed-input", OPT_ARG, 10 },
		{ "power-input", OPT_ARG, 11 }, { "measured", OPT_ARG, 12 },
		{ "line-gap", OPT_ARG, 13 }, { "min-load", OPT_ARG, 14 },
		{ "skip-missing", OPT_NOARG, 15 },
		{ NULL, 0, 0 }
	};
	struct opt_state st;
	struct opt_common com;
	struct bsfc_opts o;
	const char *full_load = NULL, *measured = NULL;
	double gap = 20;
	struct bsfc_lines *lines = NULL;
	const char *speed_col = "n_rpm", *power_col = "pe_kw";
	int c, no_envelope = 0, modes = 0;
	int skip_missing = 0;
	long outside;
	struct eng *e;
	struct rf_model *m = NULL;

	opt_start(&st, &com, "bsfc-grid", synopsis, help);
	memset(&o, 0, sizeof o);
	o.prop_k = NUM_NAN;
	while ((c = opt_next(&st, argc, argv, "td:p:e:m:", longopts)) != -1) {
		switch (c) {
		case 1: o.speed = range_arg(st.name, st.arg); break;
		case 2: o.power = range_arg(st.name, st.arg); break;
		case 3: full_load = st.arg; break;
		case 4: no_envelope = 1; break;
		case 5: o.mark = 1; break;
		case 6: o.mode = BSFC_MATRIX; modes++; break;
		case 7: o.mode = BSFC_OPTIMUM; modes++; break;
		case 8: o.mode = BSFC_PROPELLER; modes++; break;
		case 9: o.prop_k = opt_num_arg(st.name, st.arg, 1e-30, 1e6);
			break;
		case 10: speed_col = st.arg; break;
		case 11: power_col = st.arg; break;
		case 12: measured = st.arg; break;
		case 13: gap = opt_num_arg(st.name, st.arg, 0, 1e5); break;
		case 14: o.min_load = opt_num_arg(st.name, st.arg, 0, 1); break;
		case 15: skip_missing = 1; break;
		default: opt_common(&com, c, &st); break;
		}
	}
	if (st.ind < argc)
		opt_fail("no operands expected");
	if (com.engine == NULL || (com.model == NULL) == (measured == NULL))
		opt_fail("an engine definition (-e) and either a model (-m) or "
		    "--measured are required");
	if (skip_missing && measured == NULL)
		opt_fail("--skip-missing needs --measured");
	if (modes > 1)
		opt_fail("--matrix, --optimum and --propeller exclude each other");
	if (!isnan(o.prop_k) && o.mode != BSFC_PROPELLER)
		opt_fail("--propeller-k needs --propeller");
	if (no_envelope && (full_load != NULL || o.mark || o.min_load > 0))
		opt_fail("--no-envelope excludes --full-load, --min-load and "
		    "--mark");
	if (no_envelope && (o.speed.step == 0 || o.power.step == 0))
		opt_fail("--no-envelope needs --speed and --power");
	opt_die_is_usage(1);
	bsfc_check_ranges(&o);
	opt_die_is_usage(0);
	o.delim = com.delim;
	o.digits = com.digits;
	e = eng_load(com.engine);
	o.eng = e;
	if (com.model != NULL) {
		o.model = m = rf_load(com.model);
		bsfc_bind_model(&o, speed_col, power_col);
	} else
		o.lines = lines = bsfc_read_lines(measured, gap,
		    skip_missing);
	if (o.model != NULL && o.target == BSFC_TARGET_BSFC)
		warnx("model target is bsfc_g_kwh: BSFC taken from the forest "
		    "directly, eta_i from Eq. 4");
	if (!no_envelope)
		bsfc_load_full_load(&o, full_load, "n_rpm");
	bsfc_defaults(&o);
	outside = bsfc_run(&o, stdout);
	if (outside > 0)
		warnx("%ld point%s outside the forest's training data: the "
		    "forest holds its edge values there", outside,
		    outside == 1 ? " lies" : "s lie");
	eng_full_load_free(&o.full_load);
	if (m != NULL)
		rf_free(m);
	bsfc_free_lines(lines);
	eng_free(e);
	efclose(stdout, "<stdout>");
	return 0;
}
