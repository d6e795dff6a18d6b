/* rng: seedable pseudo-random numbers, the same sequence on every libc. */
#ifndef RNG_H
#define RNG_H

#include <stddef.h>
#include <stdint.h>

/*
 * xoshiro256** (Blackman and Vigna, 2018), seeded through splitmix64.
 * A generator is a plain value: copy it to fork a stream.
 */
struct rng {
	uint64_t s[4];
};

/* The seed every stochastic tool uses when -s is not given. */
#define RNG_DEFAULT_SEED 20240101u

/*
 * Seed r for stream number `stream` of `seed`: the four state words are
 * four successive splitmix64 outputs started from
 * seed ^ (stream * 0x9E3779B97F4A7C15).  Different streams of one seed
 * (one per tree, one per operating point) are independent in practice,
 * and stream k gives the same numbers however the work is divided.
 */
void rng_seed(struct rng *r, uint64_t seed, uint64_t stream);

/* The next 64 random bits. */
uint64_t rng_next(struct rng *r);

/* A double uniform on [0, 1) with 53 random bits. */
double rng_uniform(struct rng *r);

/* An integer uniform on [0, n), n >= 1, without modulo bias (threshold rejection). */
uint64_t rng_below(struct rng *r, uint64_t n);

/* The same for many draws below one n, without a division per draw for
 * the threshold: rng_below_fixed(r, n, rng_threshold(n)) is rng_below(r, n),
 * number for number. */
uint64_t rng_threshold(uint64_t n);
uint64_t rng_below_fixed(struct rng *r, uint64_t n, uint64_t threshold);

/* A standard normal deviate (polar Box-Muller; one value per call). */
double rng_normal(struct rng *r);

/* Fisher-Yates shuffle of a[0 .. n-1] with stream `stream` of `seed`
 * (the seeded hold-out of rf-train and mvem-fit). */
void rng_shuffle(size_t *a, size_t n, uint64_t seed, uint64_t stream);

/* splitmix64 step: advance *x and return the mixed output. */
uint64_t rng_splitmix64(uint64_t *x);

#endif
