/* fuzz-model: the forest model loader (rf_parse), predictions and write-back. */
#define _GNU_SOURCE
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "rf.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define ENDLEN 21	/* "end " + 16 hex digits + "\n" */

struct job {
	unsigned char *buf;
	size_t len;
	struct rf_model *m;
};

static void
parse(void *arg)
{
	struct job *j = arg;

	j->m = rf_parse(j->buf, j->len, "fuzz.rf");
}

/* The leaves' rows, rebuilt where a version 6 file did not store them
 * (rf_quantile_scratch), which checks them against the leaf values. */
static void
leaf_rows(void *arg)
{
	struct job *j = arg;

	(void)rf_quantile_scratch(j->m);
}

/* Write m into a fresh buffer (the caller frees *out). */
static void
write_model(const struct rf_model *m, char **out, size_t *len)
{
	FILE *fp = open_memstream(out, len);

	if (fp == NULL)
		abort();
	rf_write(m, fp);
	fclose(fp);
}

/* Predictions at the corners and the middle of the training box. */
static void
predict(const struct rf_model *m, double *y, size_t ny)
{
	size_t p = rf_ninputs(m), i, k;
	double x[8], lo, hi;

	for (k = 0; k < ny; k++) {
		for (i = 0; i < p && i < 8; i++) {
			rf_input_range(m, i, &lo, &hi);
			x[i] = k == 0 ? lo : k == 1 ? hi : (lo + hi) / 2;
		}
		y[k] = p <= 8 ? rf_predict(m, x) : 0;
		if (p <= 8)
			(void)rf_outside(m, x);
	}
}

/*
 * A loaded model must predict finite values inside its target range,
 * and write back to a file that loads to the same predictions and
 * writes back byte for byte the same; *first (allocated, *nfirst bytes)
 * gets the first write.
 */
static void
check(const struct rf_model *m, char **first, size_t *nfirst)
{
	struct job j2 = { NULL, 0, NULL };
	char *w1, *w2;
	size_t n1, n2, k;
	double y1[3], y2[3], lo, hi;

	predict(m, y1, 3);
	rf_target_range(m, &lo, &hi);
	/* a mean of leaf values stays in the targets' range (to rounding);
	 * a smooth forest's local fits may leave it, finite */
	if (rf_model_params(m)->smooth != RF_SMOOTH_NONE)
		lo = -HUGE_VAL, hi = HUGE_VAL;
	else {
		lo -= 0x1p-48 * fmax(fabs(lo), fabs(hi));
		hi += 0x1p-48 * fmax(fabs(lo), fabs(hi));
	}
	for (k = 0; k < 3; k++)
		if (rf_ninputs(m) <= 8 && !(y1[k] >= lo && y1[k] <= hi &&
		    isfinite(y1[k])))
			fz_fail("prediction %g outside the target range [%g, %g]",
			    y1[k], lo, hi);
	write_model(m, &w1, &n1);
	j2.buf = malloc(n1);
	memcpy(j2.buf, w1, n1);
	j2.len = n1;
	if (fz_try(parse, &j2))
		fz_fail("a written model does not load again");
	predict(j2.m, y2, 3);
	if (memcmp(y1, y2, sizeof y1) != 0)
		fz_fail("predictions change after write and load");
	write_model(j2.m, &w2, &n2);
	if (n1 != n2 || memcmp(w1, w2, n1) != 0)
		fz_fail("write, load, write is not byte-identical");
	rf_free(j2.m);
	free(j2.buf);
	free(w2);
	*first = w1;
	*nfirst = n1;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct job j;
	char hex[17];

	j.buf = malloc(size ? size : 1);	/* exactly: no slack past the end */
	memcpy(j.buf, data, size);
	j.len = size;
	j.m = NULL;
	/* mostly repair the checksum, so that the parser is reached */
	if (size >= ENDLEN && size % 4 != 0 &&
	    memcmp(j.buf + size - ENDLEN, "end ", 4) == 0) {
		snprintf(hex, sizeof hex, "%016llx", (unsigned long long)
		    rf_checksum(j.buf, size - ENDLEN));
		memcpy(j.buf + size - ENDLEN + 4, hex, 16);
	}
	/* a die() inside fz_try releases all the library held, the model
	 * with it */
	if (!fz_try(parse, &j)) {
		char *w1, *w2;
		size_t n1, n2;

		check(j.m, &w1, &n1);
		if (!fz_try(leaf_rows, &j)) {
			check(j.m, &w2, &n2);
			if (n1 != n2 || memcmp(w1, w2, n1) != 0)
				fz_fail("the written model changes when the "
				    "leaves' rows are rebuilt");
			free(w2);
			rf_free(j.m);
		}
		free(w1);
	}
	free(j.buf);
	return 0;
}
