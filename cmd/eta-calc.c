/* eta-calc: friction, mean effective pressures and efficiencies of a map. */
#include <stdio.h>
#include <stdlib.h>

#include "csv.h"
#include "engine.h"
#include "err.h"
#include "eta.h"
#include "opt.h"
#include "vecto.h"

static const char synopsis[] =
    "[-Hht] [-d delim] -e engine [-p digits] [--inverse] [--drop-invalid]\n"
    "                [--skip-missing] [--normalize cols] [--norm-out file]\n"
    "                [--speed col] [--power col] [--torque col] [--bsfc col]\n"
    "                [--fuel col] [--vecto] [--eta col] [--suffix text] [file]";

static const char help[] =
"Append friction power and FMEP (paper Eq. 11, 13), BMEP and the mechanical,\n"
"effective and indicated efficiency (Eq. 3-4) to each row of a universal\n"
"characteristic (n_rpm, pe_kw or torque_nm, bsfc_g_kwh).\n\n"
"  -e, --engine FILE     engine definition (required)\n"
"  -d, --delimiter C     field delimiter (default ','); -t for TAB\n"
"  -H, --no-header       input has no header; name columns by number\n"
"  -p, --precision N     print N significant digits (default round-trip)\n"
"      --inverse         eta_i -> bsfc_g_kwh (Eq. 4 solved for BSFC)\n"
"      --drop-invalid    drop physically impossible rows (count on stderr)\n"
"      --skip-missing    drop rows with a missing needed value\n"
"      --normalize COLS  append COL_norm = (x - min)/(max - min) (Eq. 5)\n"
"      --norm-out FILE   write the normalisation constants (column,min,max)\n"
"      --speed/--power/--torque/--bsfc/--eta COL  input column names\n"
"      --fuel COL        fuel flow in g/h instead of BSFC (appends BSFC;\n"
"                        rows of torque <= 0, drag points, are dropped)\n"
"      --vecto           the input is a VECTO .vmap as shipped (speed,\n"
"                        torque, fuel g/h): --fuel fuel_g_h\n"
"      --suffix TEXT     append TEXT to every output column name\n"
"  -h, --help; -V, --version\n";

int
main(int argc, char **argv)
{
	static const struct opt_long longopts[] = {
		{ "inverse", OPT_NOARG, 'I' },
		{ "drop-invalid", OPT_NOARG, 'D' },
		{ "skip-missing", OPT_NOARG, 'M' },
		{ "normalize", OPT_ARG, 'N' }, { "norm-out", OPT_ARG, 'O' },
		{ "speed", OPT_ARG, 1 }, { "power", OPT_ARG, 2 },
		{ "torque", OPT_ARG, 3 }, { "bsfc", OPT_ARG, 4 },
		{ "eta", OPT_ARG, 5 }, { "suffix", OPT_ARG, 6 },
		{ "fuel", OPT_ARG, 7 }, { "vecto", OPT_NOARG, 8 },
		{ NULL, 0, 0 }
	};
	struct opt_state st;
	struct opt_common com;
	struct eta_opts o = { NULL, 0, 0, 0, "n_rpm", "pe_kw", "torque_nm",
		"bsfc_g_kwh", "eta_i", "", NULL, NULL, 0, 0, NULL };
	const char *input;
	struct csv_reader *r;
	struct eta_counts n;
	struct eng *e;
	int c, vecto = 0;

	opt_start(&st, &com, "eta-calc", synopsis, help);
	while ((c = opt_next(&st, argc, argv, "Htd:e:p:", longopts)) != -1) {
		switch (c) {
		case 'I': o.inverse = 1; break;
		case 'D': o.drop_invalid = 1; break;
		case 'M': o.skip_missing = 1; break;
		case 'N': opt_names_arg(st.name, st.arg); o.normalize = st.arg;
			break;
		case 'O': o.norm_out = st.arg; break;
		case 1: o.speed_col = st.arg; break;
		case 2: o.power_col = st.arg; break;
		case 3: o.torque_col = st.arg; break;
		case 4: o.bsfc_col = st.arg; break;
		case 5: o.eta_col = st.arg; break;
		case 6: o.suffix = st.arg; break;
		case 7: o.fuel_col = st.arg; break;
		case 8: vecto = 1; break;
		default: opt_common(&com, c, &st); break;
		}
	}
	input = opt_input(&st, argc, argv);
	if (com.engine == NULL)
		opt_fail("an engine definition is required (-e file)");
	if (o.norm_out != NULL && o.normalize == NULL)
		opt_fail("--norm-out needs --normalize");
	if (vecto && (!com.header || com.delim != ','))
		opt_fail("--vecto reads the file's own format (no -H, -t, -d)");
	if (vecto && o.fuel_col == NULL)
		o.fuel_col = "fuel_g_h";
	if (o.fuel_col != NULL && o.inverse)
		opt_fail("--fuel and --vecto do not go with --inverse");
	e = eng_load(com.engine);
	o.eng = e;
	o.digits = com.digits;
	o.no_header = !com.header;
	r = vecto ? vecto_open(input, VECTO_MAP) : csv_open(input, com.delim,
	    com.header);
	eta_run(&o, r, stdout, &n);
	if (n.drag > 0)
		warnx("dropped %ld drag point%s (torque or power <= 0)", n.drag,
		    n.drag == 1 ? "" : "s");
	if (n.dropped > 0)
		warnx("dropped %ld row%s", n.dropped, n.dropped == 1 ? "" : "s");
	if (n.missing > 0)
		warnx("%ld row%s with a missing value gave NaN (--skip-missing "
		    "drops them)", n.missing, n.missing == 1 ? "" : "s");
	csv_close(r);
	eng_free(e);
	efclose(stdout, "<stdout>");
	return 0;
}
