/* test-opt: short and long option parsing. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cpu.h"
#include "opt.h"
#include "unit.h"

static const struct opt_long longs[] = {
	{ "tsv", OPT_NOARG, 't' }, { "delimiter", OPT_ARG, 'd' },
	{ "seed", OPT_ARG, 's' }, { "inverse", OPT_NOARG, 1 }, { NULL, 0, 0 }
};

/* Make a writable argv from string literals. */
static char **
argv_of(const char *const *words, int n)
{
	static char store[16][32];
	static char *v[17];
	int i;

	for (i = 0; i < n; i++)
		v[i] = strcpy(store[i], words[i]);
	v[n] = NULL;
	return v;
}

/* -j: any count >= 1 is accepted and lowered to the processors. */
static void
test_threads(void)
{
	int n = cpu_online();

	CHECK(n >= 1, "the online processors are found on this machine");
	CHECK(opt_threads_arg("-j", "1") == 1, "-j 1");
	CHECK(opt_threads_arg("-j", "100000") == (n < CPU_MAX_THREADS ? n :
	    CPU_MAX_THREADS), "-j 100000 is lowered to the processors");
	CHECK(cpu_clamp_threads(2) == (n < 2 ? n : 2), "-j 2");
}

/* Ranges: whole, with the step where allowed, nothing after them. */
static void
test_range(void)
{
	struct opt_range r;

	CHECK(opt_range_parse("800:1500:10", OPT_RANGE_STEP, 0, 1e9, &r) == 0 &&
	    r.from == 800 && r.to == 1500 && r.step == 10, "A:B:S");
	CHECK(opt_range_parse("800:1500", OPT_RANGE_STEP, 0, 1e9, &r) != 0,
	    "the step is required");
	CHECK(opt_range_parse("1:3", OPT_RANGE_STEP_OPT, 1, 1e6, &r) == 0 &&
	    r.step == 1, "an optional step is 1");
	CHECK(opt_range_parse("1:3junk", OPT_RANGE_STEP_OPT, 1, 1e6, &r) != 0,
	    "junk after the range");
	CHECK(opt_range_parse("1:3:", OPT_RANGE_STEP_OPT, 1, 1e6, &r) != 0,
	    "an empty step");
	CHECK(opt_range_parse("1:3:1:1", OPT_RANGE_STEP_OPT, 1, 1e6, &r) != 0,
	    "four parts");
	CHECK(opt_range_parse("0:1:0.1", 0, -1, 1, &r) != 0,
	    "no step where none is allowed");
	CHECK(opt_range_parse("1.5:3", OPT_RANGE_WHOLE, 1, 10, &r) != 0,
	    "whole numbers");
	CHECK(opt_range_parse("1:3:0", OPT_RANGE_STEP, 0, 10, &r) != 0,
	    "step 0");
	CHECK(opt_range_parse("3:1", 0, 0, 10, &r) != 0, "A > B");
	CHECK(opt_range_parse("2:2", 0, 0, 10, &r) == 0, "A = B");
	CHECK(opt_range_parse("2:2", OPT_RANGE_STRICT, 0, 10, &r) != 0,
	    "A = B, strict");
	CHECK(opt_range_parse("-1:2", 0, 0, 10, &r) != 0, "A below min");
	CHECK(opt_range_parse("1:20", 0, 0, 10, &r) != 0, "B above max");
	CHECK(opt_range_parse(":2", 0, 0, 10, &r) != 0, "no A");
}

/* Number lists and the common options' long names. */
static void
test_list_common(void)
{
	static const char *const w[] = { "x", "--threads=1", "--tsv",
		"--engine", "e.conf", "--help" };
	char **v = argv_of(w, 6);
	struct opt_state st;
	struct opt_common com;
	double *q;
	size_t n;

	q = opt_list_arg("--q", "0.1,0.5,0.9", 0, 1, &n);
	CHECK(n == 3 && q[0] == 0.1 && q[1] == 0.5 && q[2] == 0.9,
	    "a number list");
	free(q);
	q = opt_list_arg("--q", "1", 0, 1, &n);
	CHECK(n == 1 && q[0] == 1, "a list of one");
	free(q);
	CHECK(opt_names_arg("-x", "n_rpm,pe_kw,3") == 3, "a list of names");
	CHECK(opt_names_arg("-x", "a") == 1, "a list of one name");
	opt_start(&st, &com, "test-opt", "[options]", "");
	CHECK(com.delim == ',' && com.header == 1 && com.threads == 1 &&
	    com.digits == 0 && com.engine == NULL, "the common defaults");
	CHECK(opt_next(&st, 6, v, "tj:e:", NULL) == 'j' &&
	    strcmp(st.name, "--threads") == 0 && strcmp(st.arg, "1") == 0,
	    "--threads=1: a common long name, named without its value");
	opt_common(&com, 'j', &st);
	CHECK(opt_next(&st, 6, v, "tj:e:", NULL) == 't', "--tsv");
	opt_common(&com, 't', &st);
	CHECK(opt_next(&st, 6, v, "tj:e:", NULL) == 'e', "--engine");
	opt_common(&com, 'e', &st);
	CHECK(com.threads == 1 && com.delim == '\t' &&
	    strcmp(com.engine, "e.conf") == 0, "opt_common sets them");
	CHECK(opt_next(&st, 6, v, "", NULL) == 'h', "--help in any tool");
}

int
main(void)
{
	static const char *const w1[] = { "x", "-Ht", "-d;", "-s", "5",
		"--inverse", "--delimiter=,", "--seed", "7", "--", "-file" };
	static const char *const w2[] = { "x", "-", "-t" };
	char **v1 = argv_of(w1, 11), **v2;
	struct opt_state st = { 1, NULL, NULL, 0, "" };
	int c;

	c = opt_next(&st, 11, v1, "Htd:s:", longs);
	CHECK(c == 'H', "grouped short 1");
	c = opt_next(&st, 11, v1, "Htd:s:", longs);
	CHECK(c == 't', "grouped short 2");
	c = opt_next(&st, 11, v1, "Htd:s:", longs);
	CHECK(c == 'd' && strcmp(st.arg, ";") == 0, "attached argument");
	c = opt_next(&st, 11, v1, "Htd:s:", longs);
	CHECK(c == 's' && strcmp(st.arg, "5") == 0, "separate argument");
	c = opt_next(&st, 11, v1, "Htd:s:", longs);
	CHECK(c == 1 && st.arg == NULL, "long flag");
	c = opt_next(&st, 11, v1, "Htd:s:", longs);
	CHECK(c == 'd' && strcmp(st.arg, ",") == 0, "long --name=value");
	c = opt_next(&st, 11, v1, "Htd:s:", longs);
	CHECK(c == 's' && strcmp(st.arg, "7") == 0, "long --name value");
	c = opt_next(&st, 11, v1, "Htd:s:", longs);
	CHECK(c == -1 && st.ind == 10 && strcmp(v1[st.ind], "-file") == 0,
	    "-- ends options");
	v2 = argv_of(w2, 3);
	st.ind = 1;
	st.pos = 0;
	c = opt_next(&st, 3, v2, "t", longs);
	CHECK(c == -1 && st.ind == 1, "- is an operand");
	CHECK(opt_long_arg("-n", "12", 1, 100) == 12, "integer argument");
	CHECK(opt_num_arg("-f", "0.25", 0, 1) == 0.25, "number argument");
	test_threads();
	test_range();
	test_list_common();
	return unit_done();
}
