/* rf-train: grow a random forest on a table; write the model and a report. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "num.h"
#include "opt.h"
#include "rf.h"
#include "rfcli.h"

static const char synopsis[] =
    "[-Hht] [-d delim] -x cols -y col [-j threads] [-l minleaf]\n"
    "                [-n trees] [-o model] [-p digits] [-s seed] [--mtry n]\n"
    "                [--holdout frac] [--cv k] [--oob-curve]\n"
    "                [--sweep param=a:b[:step]] [--split-out file]\n"
    "                [--max-depth n] [--mse-stop x] [--sample-fraction f]\n"
    "                [--no-replace] [--leaf-rule draws|rows] [--no-normalize]\n"
    "                [--no-importance] [--skip-missing]\n"
    "                [--split best|random|mixed] [--honest]\n"
    "                [--progress | --no-progress] [--smooth]\n"
    "                [--local linear|quadratic]"
    " [--leaf constant|linear]\n"
    "                [--penalty x[,y]] [file]";

/* The value of an option that takes one of two words. */
static int
choose(const char *name, const char *arg, const char *a, int va,
    const char *b, int vb)
{
	if (strcmp(arg, a) == 0)
		return va;
	if (strcmp(arg, b) != 0)
		opt_fail("%s: expected '%s' or '%s', not '%s'", name, a, b,
		    arg);
	return vb;
}

/* --penalty X[,Y]: numbers >= 0 or inf; Y defaults to X. */
static void
penalties(const char *name, const char *arg, double *x, double *y)
{
	char *s = estrdup(arg), *c = strchr(s, ',');
	const char *v[2];
	double *out[2];
	int k;

	v[0] = s;
	v[1] = c != NULL ? c + 1 : s;
	out[0] = x;
	out[1] = y;
	if (c != NULL)
		*c = '\0';
	for (k = 0; k < 2; k++)
		*out[k] = strcmp(v[k], "inf") == 0 ? HUGE_VAL :
		    opt_num_arg(name, v[k], 0, 1e300);
	free(s);
}

/*
 * --sweep P=A:B[:S] into o: P is trees, minleaf (min-leaf, min_leaf) or
 * mtry, A <= B whole numbers from 1 to 1000000, the step S whole too.
 */
static void
sweep_arg(const char *arg, struct rf_train_opts *o)
{
	static const char *const names[][2] = { { "trees", "trees" },
		{ "minleaf", "minleaf" }, { "min-leaf", "minleaf" },
		{ "min_leaf", "minleaf" }, { "mtry", "mtry" } };
	const char *eq = strchr(arg, '=');
	struct opt_range r;
	size_t i, n;

	if (eq == NULL)
		opt_fail("--sweep wants P=A:B[:S], not '%s'", arg);
	n = (size_t)(eq - arg);
	for (i = 0; i < sizeof names / sizeof names[0]; i++)
		if (strlen(names[i][0]) == n && strncmp(arg, names[i][0], n) == 0)
			break;
	if (i == sizeof names / sizeof names[0])
		opt_fail("--sweep: unknown parameter '%.*s' (trees, minleaf, "
		    "mtry)", (int)n, arg);
	if (opt_range_parse(eq + 1, OPT_RANGE_STEP_OPT | OPT_RANGE_WHOLE, 1,
	    1000000, &r) != 0)
		opt_fail("--sweep: bad range '%s'", eq + 1);
	o->sweep = names[i][1];
	o->sweep_from = (long)r.from;
	o->sweep_to = (long)r.to;
	o->sweep_step = (long)r.step;
}

/* The checks of --sweep that need the other options. */
static void
sweep_check(const struct rf_train_opts *o, const char *arg)
{
	size_t p = 1;
	const char *c;

	if (o->oob_curve || o->model_out != NULL || o->split_out != NULL ||
	    o->cv > 0)
		opt_fail("--sweep goes alone (no --oob-curve, -o, --split-out, "
		    "--cv)");
	for (c = o->xcols; *c != '\0'; c++)
		p += *c == ',';
	if (strcmp(o->sweep, "mtry") == 0 && (size_t)o->sweep_to > p)
		opt_fail("--sweep: bad range '%s'", strchr(arg, '=') + 1);
	if (strcmp(o->sweep, "trees") == 0 && o->smooth != 0)
		opt_fail("--sweep trees reads the plain forest's OOB curve; "
		    "it does not go with a smooth forest");
}

static const char help[] =
"Grow a random forest of CART regression trees (paper Eq. 2) on bootstrap\n"
"samples and report OOB, training and test errors (Eq. 6-8) as key,value CSV.\n\n"
"  -x, --inputs COLS       input columns (comma list, names or numbers)\n"
"  -y, --target COL        target column\n"
"  -n, --trees N           number of trees (100; --smooth: 300 on up to\n"
"                          1000 rows)\n"
"  -l, --min-leaf N        minimum leaf size (1), see --leaf-rule\n"
"      --mtry N            features tried per split (max(1, floor(p/3)))\n"
"  -s, --seed N            random seed (20240101)\n"
"  -j, --threads N         threads (1); the model does not depend on N\n"
"  -o, --output FILE       write the model to FILE (atomically)\n"
"      --holdout F         keep a seeded fraction F of rows out for testing\n"
"      --cv K              K-fold cross-validation on the training rows\n"
"      --oob-curve         print trees,oob_mse,oob_mse_norm instead\n"
"      --sweep P=A:B[:S]   OOB error for P = trees, minleaf or mtry\n"
"      --split-out FILE    every row + set (train/test) + TARGET_pred\n"
"      --max-depth N       stop at depth N (0: unlimited)\n"
"      --mse-stop X        a node with MSE below X is a leaf (0: off)\n"
"      --sample-fraction F draws per tree as a fraction of the rows (1)\n"
"      --no-replace        sample without replacement\n"
"      --leaf-rule R       minleaf counts bootstrap 'draws' (default) or 'rows'\n"
"      --no-normalize      --mse-stop in target units, not Eq. 5's\n"
"      --no-importance     skip the OOB permutation importance\n"
"      --skip-missing      drop rows with a missing value\n"
"      --split R           cut at the 'best' point (default), at one\n"
"                          uniform 'random' point per input tried, or\n"
"                          'mixed': random in every other tree\n"
"      --honest            splits from half of each tree's rows, leaves\n"
"                          from the other half\n"
"      --progress          show progress on stderr (default: when it is\n"
"                          a terminal); --no-progress never\n"
"      --smooth            smooth forest: local linear or quadratic, on OOB,\n"
"                          of --split mixed trees unless --split is given\n"
"                          (or of a quadratic trend's residuals, on OOB)\n"
"      --local K           local regression on the forest weights: linear,\n"
"                          quadratic (the penalty chosen on OOB)\n"
"      --leaf K            leaf model: constant (default) or linear\n"
"      --penalty X[,Y]     the smoothing's ridge penalty on slopes (and\n"
"                          quadratic terms, default X): >= 0 or inf\n"
"  -d, --delimiter C; -t, --tsv; -H, --no-header; -p, --precision N\n"
"  -h, --help; -V, --version\n";

int
main(int argc, char **argv)
{
	static const struct opt_long longopts[] = {
		{ "inputs", OPT_ARG, 'x' }, { "target", OPT_ARG, 'y' },
		{ "trees", OPT_ARG, 'n' }, { "min-leaf", OPT_ARG, 'l' },
		{ "output", OPT_ARG, 'o' }, { "mtry", OPT_ARG, 1 },
		{ "holdout", OPT_ARG, 2 }, { "cv", OPT_ARG, 3 },
		{ "oob-curve", OPT_NOARG, 4 }, { "sweep", OPT_ARG, 5 },
		{ "split-out", OPT_ARG, 6 }, { "max-depth", OPT_ARG, 7 },
		{ "mse-stop", OPT_ARG, 8 }, { "sample-fraction", OPT_ARG, 9 },
		{ "no-replace", OPT_NOARG, 10 }, { "leaf-rule", OPT_ARG, 11 },
		{ "no-normalize", OPT_NOARG, 12 },
		{ "no-importance", OPT_NOARG, 13 },
		{ "skip-missing", OPT_NOARG, 14 },
		{ "progress", OPT_NOARG, OPT_PROGRESS },
		{ "no-progress", OPT_NOARG, OPT_NO_PROGRESS },
		{ "smooth", OPT_NOARG, 16 }, { "local", OPT_ARG, 17 },
		{ "leaf", OPT_ARG, 18 }, { "penalty", OPT_ARG, 19 },
		{ "split", OPT_ARG, 20 }, { "honest", OPT_NOARG, 21 },
		{ NULL, 0, 0 }
	};
	struct opt_state st;
	struct opt_common com;
	struct rf_train_opts o;
	const char *sweep = NULL;
	unsigned local = 0, leaf = 0;
	int c, smooth = 0, split = 0, trees = 0;

	opt_start(&st, &com, "rf-train", synopsis, help);
	memset(&o, 0, sizeof(o));
	rf_params_default(&o.prm);
	o.penalty = NUM_NAN;
	while ((c = opt_next(&st, argc, argv, "Htd:p:x:y:n:l:s:j:o:",
	    longopts)) != -1) {
		switch (c) {
		case 'x': opt_names_arg(st.name, st.arg); o.xcols = st.arg;
			break;
		case 'y': o.ycol = st.arg; break;
		case 'n': o.prm.ntrees = (size_t)opt_long_arg(st.name, st.arg,
			    1, 1000000); trees = 1; break;
		case 'l': o.prm.minleaf = (size_t)opt_long_arg(st.name, st.arg,
			    1, 0x7fffffff); break;
		case 'o': o.model_out = st.arg; break;
		case 1: o.prm.mtry = (size_t)opt_long_arg(st.name, st.arg, 1,
			    65535); break;
		case 2: o.holdout = opt_num_arg(st.name, st.arg, 0, 0.99);
			break;
		case 3: o.cv = (size_t)opt_long_arg(st.name, st.arg, 2, 1000);
			break;
		case 4: o.oob_curve = o.prm.oob_curve = 1; break;
		case 5: sweep_arg(st.arg, &o); sweep = st.arg; break;
		case 6: o.split_out = st.arg; break;
		case 7: o.prm.max_depth = (size_t)opt_long_arg(st.name, st.arg,
			    0, 100000); break;
		case 8: o.prm.mse_stop = opt_num_arg(st.name, st.arg, 0, 1e300);
			break;
		case 9: o.prm.sample_fraction = opt_num_arg(st.name, st.arg,
			    1e-9, 1); break;
		case 10: o.prm.replace = 0; break;
		case 11: o.prm.leaf_rows = choose(st.name, st.arg, "draws", 0,
			    "rows", 1); break;
		case 12: o.prm.normalize = 0; break;
		case 13: o.prm.importance = 0; break;
		case 14: o.skip_missing = 1; break;
		case 16: smooth = 1; break;
		case 17: local = 1u << choose(st.name, st.arg, "linear",
			    RF_SMOOTH_LINEAR, "quadratic", RF_SMOOTH_QUADRATIC);
			break;
		case 18: leaf = choose(st.name, st.arg, "constant", 0,
			    "linear", 1) ? 1u << RF_SMOOTH_LEAF : 0; break;
		case 19: penalties(st.name, st.arg, &o.penalty, &o.penalty2);
			break;
		case 20: split = 1;
			if ((o.prm.split_rule = rf_split_rule(st.arg)) < 0)
				opt_fail("%s: expected 'best', 'random' or "
				    "'mixed', not '%s'", st.name, st.arg);
			break;
		case 21: o.prm.honest = 1; break;
		default: opt_common(&com, c, &st); break;
		}
	}
	o.input = opt_input(&st, argc, argv);
	o.delim = com.delim;
	o.header = com.header;
	o.digits = com.digits;
	o.prm.seed = com.seed;
	o.prm.nthreads = com.threads;
	o.prm.progress = com.progress;
	if (o.xcols == NULL || o.ycol == NULL)
		opt_fail("inputs and target are required (-x cols -y col)");
	if (local != 0 && leaf != 0)
		opt_fail("--local and --leaf linear do not go together");
	o.smooth = local | leaf;
	if (o.smooth == 0 && smooth) {
		o.smooth = 1u << RF_SMOOTH_LINEAR | 1u << RF_SMOOTH_QUADRATIC;
		if (!split)
			o.prm.split_rule = RF_SPLIT_MIXED;
		o.smooth_trees = !trees;
	}
	if (o.smooth == 0 && !isnan(o.penalty))
		opt_fail("--penalty needs a smooth forest (--smooth, --local, "
		    "--leaf linear)");
	if (o.smooth != 0 && o.oob_curve)
		opt_fail("--oob-curve is the plain forest's; it does not go "
		    "with a smooth forest");
	if (o.oob_curve && o.cv > 0)
		opt_fail("--oob-curve and --cv do not go together");
	if (sweep != NULL)
		sweep_check(&o, sweep);
	rf_train_run(&o, stdout);
	efclose(stdout, "<stdout>");
	return 0;
}
