/* rfoob: a row's out-of-bag prediction recomputed from the trees, for
 * the forest tests (test-rf, test-rfsplit). */
#ifndef RFOOB_H
#define RFOOB_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#include "rf.h"

/*
 * The running mean, in tree order, of the ntrees trees of m whose
 * in-bag count inbag[t * n + i] of row i is 0, at that row's inputs x;
 * the number of those trees into *c (the mean is 0 when there is none).
 */
static double
oob_mean(const struct rf_model *m, const uint32_t *inbag, size_t ntrees,
    size_t n, size_t i, const double *x, uint32_t *c)
{
	double mean = 0;
	size_t t;

	*c = 0;
	for (t = 0; t < ntrees; t++)
		if (inbag[t * n + i] == 0) {
			++*c;
			mean += (rf_tree_predict(m, t, x) - mean) / (double)*c;
		}
	return mean;
}

#endif
