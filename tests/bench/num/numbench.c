/* numbench: num_format against the printer it replaced, for tests/bench/num.sh. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "median.h"
#include "num.h"
#include "numref.h"
#include "rng.h"

/*
 * usage: numbench N
 * Checks N random doubles (numref_sample, seed 1) against the old
 * printer and strtod read-back, then times both printers on the first
 * million of them and on as many short decimals alone, old and new in
 * turn, 5 rounds each.  Prints one line per set: the CPU nanoseconds per
 * number of each printer (medians of the rounds) and their ratio.  Exit
 * 1 when any number differs or does not read back.
 */

#define ROUNDS 5
#define TIMED 1000000

static volatile unsigned sink;	/* keeps the printing loops alive */

static double time_one(const double *x, size_t n, int old);
static void report(const char *name, const double *x, size_t n);

/* CPU seconds to print x[0..n) with the old printer or num_format. */
static double
time_one(const double *x, size_t n, int old)
{
	char buf[NUM_BUFSZ];
	unsigned h = 0;
	clock_t t = clock();
	size_t i;

	for (i = 0; i < n; i++)
		h += (unsigned char)(old ? numref_format(buf, x[i]) :
		    num_format(buf, x[i], 0))[1];
	sink = h;
	return (double)(clock() - t) / CLOCKS_PER_SEC;
}

static void
report(const char *name, const double *x, size_t n)
{
	double to[ROUNDS], tn[ROUNDS], mo, mn;
	int k;

	for (k = 0; k < ROUNDS; k++) {
		to[k] = time_one(x, n, 1);
		tn[k] = time_one(x, n, 0);
	}
	mo = bench_median(to, ROUNDS) / (double)n * 1e9;
	mn = bench_median(tn, ROUNDS) / (double)n * 1e9;
	printf("%-30s %10.1f %10.1f %8.2f\n", name, mo, mn, mo / mn);
}

int
main(int argc, char **argv)
{
	char a[NUM_BUFSZ], b[NUM_BUFSZ];
	size_t n = argc > 1 ? strtoul(argv[1], NULL, 10) : 10000000, i, m;
	size_t bad = 0, badback = 0;
	double *x, *dec;
	struct rng r;

	x = malloc(n * sizeof(*x));
	dec = malloc(TIMED * sizeof(*dec));
	if (x == NULL || dec == NULL || n < TIMED)
		return 2;
	rng_seed(&r, 1, 0);
	for (i = 0; i < n; i++)
		x[i] = numref_sample(&r, i);
	for (i = 0; i < n; i++) {
		numref_format(a, x[i]);
		num_format(b, x[i], 0);
		bad += strcmp(a, b) != 0;
		badback += strtod(b, NULL) != x[i];
	}
	printf("%zu random doubles: %zu differ from the old printer, %zu do "
	    "not read back\n", n, bad, badback);
	for (i = m = 0; m < TIMED; i++)
		dec[m++] = numref_sample(&r, 4 * i + 3);
	printf("%-30s %10s %10s %8s\n", "set (cpu ns per number)", "old",
	    "new", "ratio");
	report("mixed (the samples' 4 kinds)", x, TIMED);
	report("short decimals k / 10^j", dec, TIMED);
	free(x);
	free(dec);
	return bad != 0 || badback != 0;
}
