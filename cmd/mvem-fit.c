/* mvem-fit: calibrate the engine model to test-bed data or a fuel map. */
#include <stdio.h>
#include <string.h>

#include "err.h"
#include "mvemfit.h"
#include "opt.h"
#include "rng.h"

static const char synopsis[] =
    "[-ht] [-d delim] -e base [--holdout F] [--report file]\n"
    "                [--points file] [--fix key,...] [-s seed] [-j threads]\n"
    "                [--progress] [file]";

static void
help(void)
{
	printf("usage: mvem-fit %s\n\n", synopsis);
	fputs(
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
"  -h, --help; -V, --version\n", stdout);
}

int
main(int argc, char **argv)
{
	static const struct opt_long longopts[] = {
		{ "help", OPT_NOARG, 'h' }, { "version", OPT_NOARG, 'V' },
		{ "tsv", OPT_NOARG, 't' }, { "delimiter", OPT_ARG, 'd' },
		{ "no-header", OPT_NOARG, 'H' }, { "engine", OPT_ARG, 'e' },
		{ "seed", OPT_ARG, 's' }, { "threads", OPT_ARG, 'j' },
		{ "holdout", OPT_ARG, 1 }, { "report", OPT_ARG, 2 },
		{ "fix", OPT_ARG, 3 }, { "progress", OPT_NOARG, 4 },
		{ "points", OPT_ARG, 5 },
		{ NULL, 0, 0 }
	};
	static unsigned char fixed[FP_N];
	struct opt_state st = { 1, NULL, NULL, 0, "" };
	struct mvem_fit_opts o;
	int c;

	err_init("mvem-fit");
	opt_set_usage(synopsis);
	memset(&o, 0, sizeof(o));
	o.delim = ',';
	o.header = 1;
	o.seed = RNG_DEFAULT_SEED;
	o.threads = 1;
	o.fixed = fixed;
	while ((c = opt_next(&st, argc, argv, "Hhtd:e:s:j:", longopts)) != -1) {
		switch (c) {
		case 'h': help(); efclose(stdout, "<stdout>"); return 0;
		case 'V': opt_version();
		case 'H': opt_fail("-H: mvem-fit finds its columns by name");
		case 't': o.delim = '\t'; break;
		case 'd': o.delim = opt_delim_arg(st.name, st.arg); break;
		case 'e': o.base = st.arg; break;
		case 's': o.seed = (uint64_t)opt_long_arg(st.name, st.arg, 0,
		    0x7fffffffffffffffL); break;
		case 'j': o.threads = opt_threads_arg(st.name, st.arg); break;
		case 1: o.holdout = opt_num_arg(st.name, st.arg, 0, 0.9); break;
		case 2: o.report = st.arg; break;
		case 3: mvem_fit_parse_fix(st.arg, fixed); break;
		case 4: o.progress = 1; break;
		case 5: o.points = st.arg; break;
		}
	}
	if (argc - st.ind > 1)
		opt_fail("too many operands");
	if (o.base == NULL)
		opt_fail("a base engine definition is required (-e file)");
	if (st.ind < argc && strcmp(argv[st.ind], "-") != 0)
		o.input = argv[st.ind];
	mvem_fit_run(&o, stdout);
	efclose(stdout, "<stdout>");
	return 0;
}
