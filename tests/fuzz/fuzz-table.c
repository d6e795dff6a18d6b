/* fuzz-table: the gridded map reader (Method 1 eta_i maps), lookups and write-back. */
#define _GNU_SOURCE
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "table.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* the range mvem-sim gives for an eta_i map (lib/mvem/mvemsrc.c) */
#define ZMIN 0.01
#define ZMAX 0.99

struct job {
	const char *name;
	struct table *t;
};

static void
load(void *arg)
{
	struct job *j = arg;

	j->t = table_load(j->name, ZMIN, ZMAX);
}

/* Lookups inside, on and outside the axes stay within the values. */
static void
check_lookup(const struct table *t)
{
	double x[5], y[5], v;
	size_t i, k;

	x[0] = t->x[0] - 1; x[1] = t->x[0]; x[2] = (t->x[0] + t->x[1]) / 2;
	x[3] = t->x[t->nx - 1]; x[4] = t->x[t->nx - 1] * 2 + 1;
	y[0] = t->y[0] - 1; y[1] = t->y[0]; y[2] = (t->y[0] + t->y[1]) / 2;
	y[3] = t->y[t->ny - 1]; y[4] = t->y[t->ny - 1] * 2 + 1;
	for (i = 0; i < 5; i++)
		for (k = 0; k < 5; k++) {
			v = table_lookup(t, x[i], y[k]);
			if (!(v >= ZMIN - 1e-12 && v <= ZMAX + 1e-12))
				fz_fail("lookup %g outside [%g, %g]", v, ZMIN, ZMAX);
		}
}

/* Equal values (-0 is written as 0, and equals it). */
static int
same(const double *a, const double *b, size_t n)
{
	size_t i;

	for (i = 0; i < n; i++)
		if (a[i] != b[i])
			return 0;
	return 1;
}

/* A table written back reads as the same table. */
static void
check_roundtrip(const struct table *t)
{
	struct job j2 = { "again.csv", NULL };
	char *buf = NULL;
	size_t len = 0;
	FILE *fp = open_memstream(&buf, &len);

	if (fp == NULL)
		abort();
	table_write(t, fp, 0);
	fclose(fp);
	fz_file(NULL, NULL, 0);
	fz_file("again.csv", buf, len);
	if (fz_try(load, &j2))
		fz_fail("a written table does not load again");
	if (j2.t->nx != t->nx || j2.t->ny != t->ny ||
	    strcmp(j2.t->xname, t->xname) != 0 ||
	    !same(j2.t->x, t->x, t->nx) || !same(j2.t->y, t->y, t->ny) ||
	    !same(j2.t->z, t->z, t->nx * t->ny))
		fz_fail("write and load changed the table");
	table_free(j2.t);
	free(buf);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct job j = { "map.csv", NULL };

	fz_file(NULL, NULL, 0);
	fz_file("map.csv", data, size);
	if (fz_try(load, &j))
		return 0;
	check_lookup(j.t);
	check_roundtrip(j.t);
	table_free(j.t);
	return 0;
}
