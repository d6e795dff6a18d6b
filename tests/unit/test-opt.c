/* test-opt: short and long option parsing. */
#include <stdio.h>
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
	return unit_done();
}
