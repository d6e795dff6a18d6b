/* test-rng: the generator against published reference values. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "rng.h"
#include "unit.h"

/* Threshold rejection spelled out: values below 2^64 mod n are redrawn,
 * the rest taken mod n.  rng_below must give these numbers exactly. */
static uint64_t
below_reference(struct rng *r, uint64_t n)
{
	uint64_t x, th = (0 - n) % n;

	do
		x = rng_next(r);
	while (x < th);
	return x % n;
}

/* rng_below and rng_below_fixed against the reference for n of every
 * kind: 1, powers of two (no division), others, and near 2^64 (where
 * about half the draws are rejected). */
static void
test_below(void)
{
	static const uint64_t ns[] = { 1, 2, 3, 8, 10, 232, 4096, 65537,
	    (uint64_t)1 << 32, ((uint64_t)1 << 63) + 1, UINT64_MAX };
	size_t k;
	int i, ok = 1;

	for (k = 0; k < sizeof(ns) / sizeof(ns[0]); k++) {
		struct rng a, b, c;
		uint64_t th = rng_threshold(ns[k]);

		rng_seed(&a, 11, k);
		b = c = a;
		for (i = 0; i < 2000; i++) {
			uint64_t v = below_reference(&a, ns[k]);

			ok &= rng_below(&b, ns[k]) == v &&
			    rng_below_fixed(&c, ns[k], th) == v;
		}
	}
	CHECK(ok, "rng_below and rng_below_fixed = threshold rejection");
}

int
main(void)
{
	struct rng r = { { 1, 2, 3, 4 } }, a, b;
	uint64_t x = 0, counts[10] = { 0 };
	double sum = 0, sum2 = 0, u, z;
	int i, ok = 1;

	/* xoshiro256** reference outputs for the state {1, 2, 3, 4} */
	CHECK(rng_next(&r) == 11520u, "xoshiro256** output 1");
	CHECK(rng_next(&r) == 0u, "xoshiro256** output 2");
	CHECK(rng_next(&r) == 1509978240u, "xoshiro256** output 3");
	CHECK(rng_next(&r) == 1215971899390074240u, "xoshiro256** output 4");
	/* splitmix64 reference: the first output from 0 */
	CHECK(rng_splitmix64(&x) == 0xE220A8397B1DCDAFu, "splitmix64 output 1");
	rng_seed(&a, 7, 3);
	rng_seed(&b, 7, 3);
	for (i = 0; i < 100; i++)
		ok &= rng_next(&a) == rng_next(&b);
	CHECK(ok, "same seed and stream, same sequence");
	rng_seed(&a, 7, 3);
	rng_seed(&b, 7, 4);
	CHECK(rng_next(&a) != rng_next(&b), "streams differ");
	rng_seed(&a, 1, 0);
	for (i = 0; i < 100000; i++) {
		u = rng_uniform(&a);
		ok &= u >= 0 && u < 1;
		counts[rng_below(&a, 10)]++;
	}
	CHECK(ok, "uniform in [0, 1)");
	ok = 1;
	for (i = 0; i < 10; i++)	/* 10000 expected, sd ~95 */
		ok &= counts[i] > 9500 && counts[i] < 10500;
	CHECK(ok, "rng_below(10) is uniform");
	for (i = 0; i < 100000; i++) {
		z = rng_normal(&a);
		sum += z;
		sum2 += z * z;
	}
	CHECK(fabs(sum / 1e5) < 0.02 && fabs(sum2 / 1e5 - 1) < 0.02,
	    "normal mean 0, variance 1");
	CHECK(rng_below(&a, 1) == 0, "rng_below(1) is 0");
	test_below();
	return unit_done();
}
