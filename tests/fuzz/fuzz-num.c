/* fuzz-num: num_parse, num_parse_long and num_format against strtod and themselves. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "num.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The shortest printing must read back to the same double (-0 as 0). */
static void
check_roundtrip(double x)
{
	char buf[NUM_BUFSZ];
	double y;
	int d;

	num_format(buf, x, 0);
	if (strlen(buf) >= NUM_BUFSZ)
		fz_fail("num_format overran NUM_BUFSZ");
	if (isnan(x)) {
		if (num_parse(buf, &y) != NUM_MISSING)
			fz_fail("NaN printed as '%s' is not read as missing", buf);
		return;
	}
	if (isinf(x))
		return;	/* "inf" is printed but never read (documented) */
	if (num_parse(buf, &y) != NUM_OK || y != x)
		fz_fail("%.17g printed as '%s' reads back as %.17g", x, buf, y);
	for (d = 1; d <= 17; d++)
		if (strlen(num_format(buf, x, d)) >= NUM_BUFSZ)
			fz_fail("num_format(%d digits) overran NUM_BUFSZ", d);
}

/* An accepted number must be what strtod reads from the same text. */
static void
check_parse(const char *s)
{
	double v, w;
	enum num_status st = num_parse(s, &v);
	char *end;

	if (st == NUM_MISSING && !isnan(v))
		fz_fail("missing value is not NaN");
	if (st != NUM_OK)
		return;
	if (!isfinite(v))
		fz_fail("'%s' accepted as a non-finite number", s);
	if (strpbrk(s, "xXiInN") != NULL)
		fz_fail("'%s' (hex, inf or nan spelling) accepted", s);
	errno = 0;
	w = strtod(s, &end);
	if (w != v)
		fz_fail("'%s': num_parse %.17g, strtod %.17g", s, v, w);
	check_roundtrip(v);
}

static void
check_long(const char *s)
{
	long v, w;
	char *end;

	if (num_parse_long(s, LONG_MIN, LONG_MAX, &v) != 0)
		return;
	errno = 0;
	w = strtol(s, &end, 10);
	if (w != v || *end != '\0' || errno != 0)
		fz_fail("'%s': num_parse_long %ld, strtol %ld", s, v, w);
	if (num_parse_long(s, v + (v < LONG_MAX), LONG_MAX, &w) == 0 &&
	    v != LONG_MAX)
		fz_fail("'%s' accepted below its minimum", s);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *s = fz_strndup(data, size);
	double x;

	check_parse(s);
	check_long(s);
	if (size >= sizeof x) {
		memcpy(&x, data, sizeof x);
		check_roundtrip(x);
	}
	fz_free_copy(s);
	return 0;
}
