/* unit: the few assertion macros the unit tests share. */
#ifndef UNIT_H
#define UNIT_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/*
 * Each CHECK prints "ok - name" or "not ok - name" (the runner counts
 * them); unit_done() returns the exit status for main.
 */
static int unit_failed;

#define CHECK(cond, name) do { \
	if (cond) \
		printf("ok - %s\n", (name)); \
	else { \
		printf("not ok - %s  (%s:%d: %s)\n", (name), __FILE__, \
		    __LINE__, #cond); \
		unit_failed = 1; \
	} \
} while (0)

#define CHECK_STR(got, want, name) do { \
	const char *g_ = (got), *w_ = (want); \
	if (strcmp(g_, w_) == 0) \
		printf("ok - %s\n", (name)); \
	else { \
		printf("not ok - %s  (got '%s', want '%s')\n", (name), g_, w_); \
		unit_failed = 1; \
	} \
} while (0)

/* |got - want| <= tol * max(1, |want|) */
#define CHECK_NEAR(got, want, tol, name) do { \
	double g_ = (got), w_ = (want); \
	double s_ = fabs(w_) > 1 ? fabs(w_) : 1; \
	if (fabs(g_ - w_) <= (tol) * s_) \
		printf("ok - %s\n", (name)); \
	else { \
		printf("not ok - %s  (got %.17g, want %.17g)\n", (name), g_, w_); \
		unit_failed = 1; \
	} \
} while (0)

/* The path of a file under the source tree's data/ ($TOP from the runner). */
static inline char *
unit_datafile(const char *rel)
{
	const char *top = getenv("TOP");
	static char buf[4096];

	snprintf(buf, sizeof buf, "%s/data/%s", top ? top : ".", rel);
	return buf;
}

static int
unit_done(void)
{
	fflush(stdout);
	return unit_failed;
}

#endif
