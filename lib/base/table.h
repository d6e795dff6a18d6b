/* table: gridded 2-D tables f(x, y) with bilinear lookup (eta_i maps). */
#ifndef TABLE_H
#define TABLE_H

#include <stddef.h>
#include <stdio.h>

/*
 * File format (CSV, '#' comment lines before the header allowed): the
 * header is the row-axis name followed by the column-axis values, e.g.
 * "phi,800,1000,1200"; each row is a row-axis value followed by one
 * value per column.  Both axes strictly increasing with at least 2
 * points; every value a finite number; at most TABLE_MAX_VALUES values
 * (rows times columns, 128 MiB of doubles).
 */
#define TABLE_MAX_VALUES	((size_t)1 << 24)

struct table {
	char *xname;	/* row-axis name ("phi", "lambda") */
	size_t nx, ny;	/* rows, columns */
	double *x;	/* row axis [nx] */
	double *y;	/* column axis [ny] */
	double *z;	/* z[i * ny + j] = f(x[i], y[j]) */
	double dx, dy;	/* the axis step when uniform, else 0 */
};

/*
 * Read a table from path; dies with "FILE:LINE: message" on any damage:
 * a header cell that is not a number, axes not strictly increasing,
 * fewer than 2 rows or columns, a missing or non-finite value, a
 * value outside [zmin, zmax], or more than TABLE_MAX_VALUES values
 * (refused at the row that would exceed it, before allocating for it).
 */
struct table *table_load(const char *path, double zmin, double zmax);

/* A table of nx by ny zeros with the given axis name (axes unset, so
 * not uniform). */
struct table *table_new(const char *xname, size_t nx, size_t ny);

void table_free(struct table *t);

/*
 * Bilinear interpolation at (x, y), both clamped to the axes' range;
 * continuous everywhere.  Allocates nothing.
 */
double table_lookup(const struct table *t, double x, double y);

/* Write t in the file format above, numbers with num_format(digits). */
void table_write(const struct table *t, FILE *fp, int digits);

#endif
