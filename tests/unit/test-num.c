/* test-num: number parsing and round-trip printing. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "num.h"
#include "unit.h"

static void
roundtrip(double x, const char *name)
{
	char buf[NUM_BUFSZ];
	double back;

	num_format(buf, x, 0);
	CHECK(num_parse(buf, &back) == NUM_OK && back == x, name);
}

int
main(void)
{
	char buf[NUM_BUFSZ], name[64];
	double v;
	static const double table[] = { 0.1, 1.0 / 3, 0.1 + 0.2, 1e21, 1e-300,
		4.9406564584124654e-324, 2.2250738585072014e-308, DBL_MAX,
		-DBL_MAX, 123456789, 0.3684267255764416, 647, -1.5e-7, 1e22,
		9007199254740993.0, 5e-324 };
	static const char *const bad[] = { "abc", "1,5", "0x1p3", "inf",
		"-Infinity", "1e400", "-1e400", "1e", "e5", ".", "+", "1.2.3",
		"12a", "1 2", "--1", "nanx" };
	static const char *const missing[] = { "", "NA", "na", "N/A", "n/a",
		"NaN", "nan", "NAN", "  ", " NA " };
	size_t i;
	long l;

	for (i = 0; i < sizeof table / sizeof table[0]; i++) {
		snprintf(name, sizeof name, "round trip %.17g", table[i]);
		roundtrip(table[i], name);
	}
	CHECK_STR(num_format(buf, 0.1, 0), "0.1", "0.1 prints short");
	CHECK_STR(num_format(buf, 0.1 + 0.2, 0), "0.30000000000000004",
	    "0.1+0.2 needs 17 digits");
	CHECK_STR(num_format(buf, 1.0 / 3, 0), "0.3333333333333333",
	    "1/3 needs 16 digits");
	CHECK_STR(num_format(buf, 647, 0), "647", "integers without .0");
	CHECK_STR(num_format(buf, -0.0, 0), "0", "negative zero prints 0");
	CHECK_STR(num_format(buf, NUM_NAN, 0), "NaN", "NaN token");
	CHECK_STR(num_format(buf, -NUM_NAN, 0), "NaN", "negative NaN token");
	CHECK_STR(num_format(buf, NUM_INF, 0), "inf", "inf token");
	CHECK_STR(num_format(buf, -NUM_INF, 0), "-inf", "-inf token");
	CHECK_STR(num_format(buf, 123456789, 0), "123456789", "no exponent");
	CHECK_STR(num_format(buf, 3.14159265, 3), "3.14", "-p 3");
	CHECK_STR(num_format(buf, 1e21, 0), "1e+21", "large exponent");
	for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
		snprintf(name, sizeof name, "rejects '%s'", bad[i]);
		CHECK(num_parse(bad[i], &v) == NUM_BAD, name);
	}
	for (i = 0; i < sizeof missing / sizeof missing[0]; i++) {
		snprintf(name, sizeof name, "missing '%s'", missing[i]);
		CHECK(num_parse(missing[i], &v) == NUM_MISSING && isnan(v), name);
	}
	CHECK(num_parse(" 1.5 ", &v) == NUM_OK && v == 1.5, "blanks around");
	CHECK(num_parse("+2e3", &v) == NUM_OK && v == 2000, "sign, exponent");
	CHECK(num_parse("1e-400", &v) == NUM_OK && v == 0, "underflow ok");
	CHECK(num_parse(".5", &v) == NUM_OK && v == 0.5, "leading point");
	CHECK(num_parse("5.", &v) == NUM_OK && v == 5, "trailing point");
	CHECK(num_parse_long("42", 1, 100, &l) == 0 && l == 42, "long ok");
	CHECK(num_parse_long("101", 1, 100, &l) != 0, "long range");
	CHECK(num_parse_long("4x", 1, 100, &l) != 0, "long junk");
	CHECK(num_parse_long("", 1, 100, &l) != 0, "long empty");
	CHECK(num_parse_long("99999999999999999999", 1, 100, &l) != 0,
	    "long overflow");
	return unit_done();
}
