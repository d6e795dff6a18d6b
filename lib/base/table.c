/* table: gridded 2-D tables f(x, y) with bilinear lookup (eta_i maps). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "err.h"
#include "num.h"
#include "stats.h"
#include "table.h"

static void read_header(struct table *t, struct csv_reader *r);
static double uniform_step(const double *a, size_t n);
static size_t cell(const double *a, size_t n, double step, double v);
static void read_rows(struct table *t, struct csv_reader *r, double zmin,
    double zmax);

struct table *
table_new(const char *xname, size_t nx, size_t ny)
{
	struct table *t = ecalloc(1, sizeof(*t));

	t->xname = estrdup(xname);
	t->nx = nx;
	t->ny = ny;
	t->x = ecalloc(nx > 0 ? nx : 1, sizeof(double));
	t->y = ecalloc(ny > 0 ? ny : 1, sizeof(double));
	t->z = ecalloc(nx * ny > 0 ? nx * ny : 1, sizeof(double));
	return t;
}

void
table_free(struct table *t)
{
	if (t == NULL)
		return;
	free(t->xname);
	free(t->x);
	free(t->y);
	free(t->z);
	free(t);
}

/* The header: row-axis name, then the column axis as numbers. */
static void
read_header(struct table *t, struct csv_reader *r)
{
	size_t j, n = csv_ncols(r);
	double v;

	if (n < 3)
		die_at(csv_name(r), 1, "a table needs at least 2 columns "
		    "after the row axis, found %zu", n - 1);
	t->xname = estrdup(csv_colname(r, 0));
	t->ny = n - 1;
	if (2 * t->ny > TABLE_MAX_VALUES)
		die_at(csv_name(r), 1, "the table holds more than %zu values "
		    "(the limit)", TABLE_MAX_VALUES);
	t->y = emalloc(t->ny * sizeof(double));
	for (j = 0; j < t->ny; j++) {
		if (num_parse(csv_colname(r, j + 1), &v) != NUM_OK)
			die_at(csv_name(r), 1, "header field %zu: invalid "
			    "axis value '%s'", j + 2, csv_colname(r, j + 1));
		if (j > 0 && v <= t->y[j - 1])
			die_at(csv_name(r), 1, "header field %zu: column "
			    "axis not strictly increasing", j + 2);
		t->y[j] = v;
	}
}

static void
read_rows(struct table *t, struct csv_reader *r, double zmin, double zmax)
{
	size_t j, cap = 0;
	double v;

	while (csv_read(r)) {
		if ((t->nx + 1) * t->ny > TABLE_MAX_VALUES)
			die_at(csv_name(r), csv_line(r), "the table holds more "
			    "than %zu values (the limit)", TABLE_MAX_VALUES);
		if (t->nx == cap) {
			cap = cap ? 2 * cap : 16;
			if (cap * t->ny > TABLE_MAX_VALUES)
				cap = TABLE_MAX_VALUES / t->ny;
			t->x = ereallocarray(t->x, cap, sizeof(double));
			t->z = ereallocarray(t->z, cap * t->ny, sizeof(double));
		}
		v = csv_num(r, 0);
		if (isnan(v) || (t->nx > 0 && v <= t->x[t->nx - 1]))
			die_at(csv_name(r), csv_line(r), "field 1 (%s): row "
			    "axis missing or not strictly increasing",
			    t->xname);
		t->x[t->nx] = v;
		for (j = 0; j < t->ny; j++) {
			v = csv_num(r, j + 1);
			if (isnan(v) || v < zmin || v > zmax)
				die_at(csv_name(r), csv_line(r), "field %zu "
				    "(%s): value missing or outside [%g, %g]",
				    j + 2, csv_colname(r, j + 1), zmin, zmax);
			t->z[t->nx * t->ny + j] = v;
		}
		t->nx++;
	}
	if (t->nx < 2)
		die_at(csv_name(r), 0, "a table needs at least 2 rows");
}

/* The step of an axis whose points are equally spaced (to 1e-9 of the
 * step), else 0. */
static double
uniform_step(const double *a, size_t n)
{
	double step = (a[n - 1] - a[0]) / (double)(n - 1);
	size_t i;

	for (i = 1; i < n; i++)
		if (fabs(a[i] - (a[0] + step * (double)i)) > 1e-9 * step)
			return 0;
	return step;
}

/* The cell i of a clamped v: a[i] <= v <= a[i + 1]; index arithmetic on a
 * uniform axis, else binary search. */
static size_t
cell(const double *a, size_t n, double step, double v)
{
	size_t i;

	if (step == 0)
		return stats_bracket(a, n, v);
	i = (size_t)((v - a[0]) / step);
	if (i > n - 2)
		i = n - 2;
	if (i > 0 && v < a[i])
		i--;
	else if (v > a[i + 1])
		i++;
	return i;
}

struct table *
table_load(const char *path, double zmin, double zmax)
{
	struct csv_reader *r = csv_open(path, ',', 1);
	struct table *t = ecalloc(1, sizeof(*t));

	read_header(t, r);
	read_rows(t, r, zmin, zmax);
	csv_close(r);
	t->dx = uniform_step(t->x, t->nx);
	t->dy = uniform_step(t->y, t->ny);
	return t;
}

double
table_lookup(const struct table *t, double x, double y)
{
	size_t i, j;
	double tx, ty;
	const double *z0, *z1;

	x = stats_clamp(x, t->x[0], t->x[t->nx - 1]);
	y = stats_clamp(y, t->y[0], t->y[t->ny - 1]);
	i = cell(t->x, t->nx, t->dx, x);
	j = cell(t->y, t->ny, t->dy, y);
	tx = (x - t->x[i]) / (t->x[i + 1] - t->x[i]);
	ty = (y - t->y[j]) / (t->y[j + 1] - t->y[j]);
	z0 = t->z + i * t->ny + j;
	z1 = z0 + t->ny;
	/* bilinear */
	return (1 - tx) * (1 - ty) * z0[0] + tx * (1 - ty) * z1[0] +
	    (1 - tx) * ty * z0[1] + tx * ty * z1[1];
}

void
table_write(const struct table *t, FILE *fp, int digits)
{
	struct csv_writer w;
	size_t i, j;

	csv_writer_init(&w, fp, ',', digits);
	csv_put_str(&w, t->xname);
	for (j = 0; j < t->ny; j++)
		csv_put_num(&w, t->y[j]);
	csv_end_row(&w);
	for (i = 0; i < t->nx; i++) {
		csv_put_num(&w, t->x[i]);
		for (j = 0; j < t->ny; j++)
			csv_put_num(&w, t->z[i * t->ny + j]);
		csv_end_row(&w);
	}
}
