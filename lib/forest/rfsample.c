/* rfsample: what training and the model loader share to draw a tree's
 * sample and place its thresholds, so that a loaded forest regrows
 * exactly the trained one's leaves. */
#include <math.h>
#include <string.h>

#include "rf.h"
#include "rfint.h"
#include "rng.h"

void
rf_bootstrap(uint32_t *cnt, uint32_t *perm, size_t n, size_t draws,
    int replace, struct rng *r)
{
	size_t i;

	memset(cnt, 0, n * sizeof(*cnt));
	if (replace) {
		/* the paper's Eq. 1: n draws of n (the default) miss a row
		 * with probability (1 - 1/n)^n, about 1/e: its OOB rows */
		uint64_t th = rng_threshold(n);

		for (i = 0; i < draws; i++)
			cnt[rng_below_fixed(r, n, th)]++;
		return;
	}
	for (i = 0; i < n; i++)
		perm[i] = (uint32_t)i;
	for (i = 0; i < draws; i++) {
		size_t j = i + (size_t)rng_below(r, n - i);
		uint32_t tmp = perm[i];

		perm[i] = perm[j];
		perm[j] = tmp;
		cnt[perm[i]] = 1;
	}
}

void
rf_honest_split(uint32_t *cnt, uint32_t *est, uint32_t *perm, size_t n,
    struct rng *r)
{
	size_t i, k = 0, h;

	memset(est, 0, n * sizeof(*est));
	for (i = 0; i < n; i++)
		if (cnt[i] > 0)
			perm[k++] = (uint32_t)i;
	if (k < 2) {
		memcpy(est, cnt, n * sizeof(*est));
		return;
	}
	/* the first h of a partial Fisher-Yates shuffle estimate */
	for (i = 0, h = k / 2; i < h; i++) {
		size_t j = i + (size_t)rng_below(r, k - i);
		uint32_t tmp = perm[i];

		perm[i] = perm[j];
		perm[j] = tmp;
		est[perm[i]] = cnt[perm[i]];
		cnt[perm[i]] = 0;
	}
}

void
rf_tree_draw(const struct rf_params *prm, size_t n, uint32_t *cnt,
    uint32_t *est, uint32_t *perm, struct rng *r)
{
	rf_bootstrap(cnt, perm, n, rf_draws(prm, n), prm->replace, r);
	if (prm->honest)
		rf_honest_split(cnt, est, perm, n, r);
}

size_t
rf_draws(const struct rf_params *prm, size_t n)
{
	size_t k = (size_t)floor(prm->sample_fraction * (double)n + 0.5);

	return k < 1 ? 1 : k;
}

double
rf_midpoint(double a, double b)
{
	double t = a / 2 + b / 2;

	if (!(t >= a && t < b))
		t = a;
	return t;
}
