/* rng: seedable pseudo-random numbers, the same sequence on every libc. */
#include <math.h>
#include <stdint.h>

#include "rng.h"

static uint64_t rotl(uint64_t x, int k);

static uint64_t
rotl(uint64_t x, int k)
{
	return (x << k) | (x >> (64 - k));
}

uint64_t
rng_splitmix64(uint64_t *x)
{
	uint64_t z = (*x += 0x9E3779B97F4A7C15u);

	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9u;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBu;
	return z ^ (z >> 31);
}

void
rng_seed(struct rng *r, uint64_t seed, uint64_t stream)
{
	uint64_t x = seed ^ (stream * 0x9E3779B97F4A7C15u);
	int i;

	for (i = 0; i < 4; i++)
		r->s[i] = rng_splitmix64(&x);
}

uint64_t
rng_next(struct rng *r)
{
	uint64_t *s = r->s;
	uint64_t result = rotl(s[1] * 5, 7) * 9;
	uint64_t t = s[1] << 17;

	s[2] ^= s[0];
	s[3] ^= s[1];
	s[1] ^= s[2];
	s[0] ^= s[3];
	s[2] ^= t;
	s[3] = rotl(s[3], 45);
	return result;
}

double
rng_uniform(struct rng *r)
{
	return (double)(rng_next(r) >> 11) * 0x1.0p-53;
}

uint64_t
rng_below(struct rng *r, uint64_t n)
{
	return rng_below_fixed(r, n, rng_threshold(n));
}

/* Lemire's multiply-and-reject would need 128-bit products; this is the
 * portable threshold rejection: values below 2^64 mod n are redrawn. */
uint64_t
rng_threshold(uint64_t n)
{
	return (n & (n - 1)) == 0 ? 0 : (0 - n) % n;
}

uint64_t
rng_below_fixed(struct rng *r, uint64_t n, uint64_t threshold)
{
	uint64_t x;

	do
		x = rng_next(r);
	while (x < threshold);
	/* a power of two needs no division (threshold is 0 for it) */
	return (n & (n - 1)) == 0 ? x & (n - 1) : x % n;
}

double
rng_normal(struct rng *r)
{
	double u, v, s;

	do {
		u = 2 * rng_uniform(r) - 1;
		v = 2 * rng_uniform(r) - 1;
		s = u * u + v * v;
	} while (s >= 1 || s == 0);
	return u * sqrt(-2 * log(s) / s);
}

void
rng_shuffle(size_t *a, size_t n, uint64_t seed, uint64_t stream)
{
	struct rng r;
	size_t i;

	rng_seed(&r, seed, stream);
	for (i = n; i > 1; i--) {
		size_t j = (size_t)rng_below(&r, i), tmp = a[i - 1];

		a[i - 1] = a[j];
		a[j] = tmp;
	}
}
