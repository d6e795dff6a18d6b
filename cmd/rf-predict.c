/* rf-predict: append a forest's predictions to a table, or evaluate it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "opt.h"
#include "rf.h"
#include "rfcli.h"

static const char synopsis[] =
    "[-Hht] [-d delim] -m model [-j threads] [-p digits] [-y col]\n"
    "                  [--eval] [--spread] [--quantiles q[,q...]]\n"
    "                  [--no-outside] [--no-compile] [file]";

static const char help[] =
"Append TARGET_pred (the mean of the trees), optional spread and quantiles,\n"
"and TARGET_outside (1 outside the training envelope) to every row.\n\n"
"  -m, --model FILE        forest model written by rf-train -o\n"
"      --eval              print metrics (key,value) against the target column\n"
"  -y, --target COL        observed column for --eval (the model's target)\n"
"      --spread            append TARGET_sd, the standard deviation of the trees\n"
"      --quantiles Q,...   append TARGET_qQ, quantile regression forest\n"
"      --no-outside        do not append TARGET_outside\n"
"      --no-compile        walk the trees even when a lookup table fits\n"
"  -j, --threads N         threads (1); the output does not depend on N\n"
"  -d, --delimiter C; -t, --tsv; -H, --no-header; -p, --precision N\n"
"  -h, --help; -V, --version\n";

int
main(int argc, char **argv)
{
	static const struct opt_long longopts[] = {
		{ "target", OPT_ARG, 'y' }, { "eval", OPT_NOARG, 1 },
		{ "spread", OPT_NOARG, 2 }, { "quantiles", OPT_ARG, 3 },
		{ "no-outside", OPT_NOARG, 4 }, { "no-compile", OPT_NOARG, 5 },
		{ NULL, 0, 0 }
	};
	struct opt_state st;
	struct opt_common com;
	struct rf_pred_opts o;
	struct rf_model *m;
	const char *model;
	double *q = NULL;
	size_t outside, missing;
	int c;

	opt_start(&st, &com, "rf-predict", synopsis, help);
	memset(&o, 0, sizeof(o));
	o.outside_col = 1;
	o.compile = 1;
	while ((c = opt_next(&st, argc, argv, "Htd:p:m:j:y:", longopts))
	    != -1) {
		switch (c) {
		case 'y': o.ycol = st.arg; break;
		case 1: o.eval = 1; break;
		case 2: o.spread = 1; break;
		case 3: free(q); q = opt_list_arg(st.name, st.arg, 0, 1, &o.nq);
			o.q = q; break;
		case 4: o.outside_col = 0; break;
		case 5: o.compile = 0; break;
		default: opt_common(&com, c, &st); break;
		}
	}
	o.input = opt_input(&st, argc, argv);
	if ((model = com.model) == NULL)
		opt_fail("a model is required (-m file)");
	o.delim = com.delim;
	o.header = com.header;
	o.digits = com.digits;
	o.nthreads = com.threads;
	m = rf_load(model);
	if (rf_model_params(m)->smooth != RF_SMOOTH_NONE &&
	    (o.spread || o.nq > 0))
		opt_fail("--spread and --quantiles describe a plain forest's "
		    "trees; %s is a smooth forest (%s)", model,
		    rf_smooth_name(rf_model_params(m)->smooth));
	outside = rf_predict_run(m, &o, stdout, &missing);
	if (outside > 0)
		warnx("%zu row%s outside the training data's envelope",
		    outside, outside == 1 ? "" : "s");
	if (missing > 0)
		warnx("%zu row%s with a missing input gave NaN", missing,
		    missing == 1 ? "" : "s");
	rf_free(m);
	free(q);
	efclose(stdout, "<stdout>");
	return 0;
}
