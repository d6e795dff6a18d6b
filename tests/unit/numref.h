/* numref: the printer num_format had before dec.c, and the samples it is
 * compared on (test-num and the number bench share them). */
#ifndef NUMREF_H
#define NUMREF_H

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rng.h"

/* The reference: the first of %.15g, %.16g, %.17g that strtod reads
 * back to x (x finite and nonzero). */
static char *
numref_format(char *buf, double x)
{
	int prec;

	for (prec = 15; prec < 17; prec++) {
		snprintf(buf, 40, "%.*g", prec, x);
		if (strtod(buf, NULL) == x)
			return buf;
	}
	snprintf(buf, 40, "%.17g", x);
	return buf;
}

/*
 * Sample number i of a run: in turn uniform bit patterns (every
 * exponent alike), patterns with a binary exponent within 2^+-40 (the
 * numbers of tables), subnormals, and short decimals k / 10^j; never
 * zero, infinite or NaN.
 */
static double
numref_sample(struct rng *r, uint64_t i)
{
	static const double p10[] = { 1, 10, 100, 1e3, 1e4, 1e5, 1e6 };
	uint64_t u;
	double x;

	do {
		u = rng_next(r);
		switch (i % 4) {
		case 1:
			u = (u & 0x800fffffffffffffu) |
			    (uint64_t)(1023 - 40 + rng_below(r, 81)) << 52;
			break;
		case 2:
			u &= 0x800fffffffffffffu;
			break;
		case 3:
			x = (double)(1 + rng_below(r, 10000000)) /
			    p10[rng_below(r, 7)];
			memcpy(&u, &x, sizeof(u));
			break;
		}
		memcpy(&x, &u, sizeof(x));
	} while (x == 0 || isnan(x) || isinf(x));
	return x;
}

#endif
