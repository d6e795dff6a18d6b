/* mvem-fit: calibrate the engine model to test-bed data or a fuel map. */
#include <stdio.h>
#include <string.h>

#include "err.h"
#include "mvemfit.h"
#include "opt.h"
#include "progress.h"

static const char synopsis[] =
    "[-ht] [-d delim] -e base [--holdout F] [--report file]\n"
    "                [--points file] [--fix key,...] [-s seed] [-j threads]\n"
    "                [--progress] [file]";

static const char help[] =
"Calibrate the air path of the mean value engine model (mvem-fit(1)): from\n"
"measured points (n_rpm, pe_kw or torque_nm, bsfc_g_kwh, and any of p_im_bar,\n"
"t_im_c, air_kg_h, lambda, t_em_c, n_tc_rpm, p_em_bar) and a base engine file\n"
"without an air path, write a complete engine file that mvem-sim runs.\n"
"With air-path columns the model is fitted to them, sub-model by sub-model,\n"
"then as a whole; without them it is scaled from the fuel map (not validated).\n\n"
"  -e, --engine FILE     base engine definition (engine.conf(5))\n"
"      --holdout F       keep a seeded fraction F of the points out of the fit\n"
"      --report FILE     write the fit report (key,value CSV) to FILE\n"
"      --points FILE     write measured and simulated values per point to FILE\n"
"      --fix KEYS        hold these keys at the base file's values\n"
"  -s, --seed N          seed of the hold-out (20240101, as rf-train)\n"
"  -j, --threads N       threads for the fit (the result does not depend on N)\n"
"      --progress        a line per stage on standard error\n"
"  -d, --delimiter C     field delimiter (default ','); -t for TAB\n"
"  -H, --no-header       not allowed: the columns are found by name\n"
"  -h, --help; -V, --version\n";

int
main(int argc, char **argv)
{
	static const struct opt_long longopts[] = {
		{ "holdout", OPT_ARG, 1 }, { "report", OPT_ARG, 2 },
		{ "fix", OPT_ARG, 3 }, { "progress", OPT_NOARG, OPT_PROGRESS },
		{ "points", OPT_ARG, 5 },
		{ NULL, 0, 0 }
	};
	static unsigned char fixed[FP_N];
	struct opt_state st;
	struct opt_common com;
	struct mvem_fit_opts o;
	int c;

	opt_start(&st, &com, "mvem-fit", synopsis, help);
	memset(&o, 0, sizeof(o));
	o.fixed = fixed;
	while ((c = opt_next(&st, argc, argv, "Htd:e:s:j:", longopts)) != -1) {
		switch (c) {
		case 'H': opt_fail("-H: mvem-fit finds its columns by name");
		case 1: o.holdout = opt_num_arg(st.name, st.arg, 0, 0.9); break;
		case 2: o.report = st.arg; break;
		case 3: opt_names_arg(st.name, st.arg);
			mvem_fit_parse_fix(st.arg, fixed); break;
		case 5: o.points = st.arg; break;
		default: opt_common(&com, c, &st); break;
		}
	}
	o.input = opt_input(&st, argc, argv);
	if (com.engine == NULL)
		opt_fail("a base engine definition is required (-e file)");
	o.base = com.engine;
	o.delim = com.delim;
	o.header = com.header;
	o.seed = com.seed;
	o.threads = com.threads;
	o.progress = com.progress == PROGRESS_ON;
	mvem_fit_run(&o, stdout);
	efclose(stdout, "<stdout>");
	return 0;
}
