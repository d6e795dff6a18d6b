/* test-num: number parsing and round-trip printing. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dec.h"
#include "num.h"
#include "numref.h"
#include "rng.h"
#include "unit.h"

/* Random samples against the reference printer and strtod. */
#define NSAMPLE 100000
#define NEXACT 20000	/* of them also through dec_format_exact */

static void same(double x, long *bad, long *badback);
static void test_samples(void);
static void test_edges(void);
static void test_parse(void);

static void
roundtrip(double x, const char *name)
{
	char buf[NUM_BUFSZ];
	double back;

	num_format(buf, x, 0);
	CHECK(num_parse(buf, &back) == NUM_OK && back == x, name);
}

/* Count x (finite, nonzero; others are skipped) in bad when num_format
 * differs from the reference (either sign) or dec_format_exact from num_format, in badback when the text
 * does not read back. */
static void
same(double x, long *bad, long *badback)
{
	char a[NUM_BUFSZ], b[NUM_BUFSZ], c[NUM_BUFSZ];
	int k;

	if (x == 0 || isinf(x))
		return;
	for (k = 0; k < 2; k++, x = -x) {
		numref_format(a, x);
		num_format(b, x, 0);
		dec_format_exact(c, x);
		*bad += strcmp(a, b) != 0 || strcmp(b, c) != 0;
		*badback += strtod(b, NULL) != x;
	}
}

static void
test_samples(void)
{
	char a[NUM_BUFSZ], b[NUM_BUFSZ], c[NUM_BUFSZ];
	struct rng r;
	long i, bad = 0, badback = 0, badexact = 0;
	double x, back;

	rng_seed(&r, 13, 0);
	for (i = 0; i < NSAMPLE; i++) {
		x = numref_sample(&r, (uint64_t)i);
		numref_format(a, x);
		num_format(b, x, 0);
		bad += strcmp(a, b) != 0;
		badback += num_parse(b, &back) != NUM_OK || back != x ||
		    strtod(b, NULL) != x;
		if (i < NEXACT)
			badexact += strcmp(dec_format_exact(c, x), b) != 0;
	}
	CHECK(bad == 0, "100,000 random doubles print as %.15g..%.17g did");
	CHECK(badback == 0, "100,000 random doubles read back exactly");
	CHECK(badexact == 0, "20,000 of them alike in exact arithmetic");
}

/* Powers of two and of ten with their neighbours, subnormals, the
 * ends of the range, integers near 2^53, halfway cases. */
static void
test_edges(void)
{
	char buf[NUM_BUFSZ], s[48];
	long bad = 0, badback = 0, k;
	int e;
	double x;

	for (e = -1074; e <= 1023; e++) {
		x = ldexp(1, e);
		same(x, &bad, &badback);
		same(nextafter(x, HUGE_VAL), &bad, &badback);
		same(3 * x, &bad, &badback);
		if (e > -1074)
			same(nextafter(x, 0), &bad, &badback);
	}
	CHECK(bad == 0 && badback == 0, "powers of two and neighbours");
	for (e = -323; e <= 308; e++)
		for (k = 1; k <= 9; k++) {
			snprintf(s, sizeof s, "%lde%d", k, e);
			x = strtod(s, NULL);
			same(x, &bad, &badback);
			same(nextafter(x, 0), &bad, &badback);
			if (x < DBL_MAX)
				same(nextafter(x, HUGE_VAL), &bad, &badback);
		}
	CHECK(bad == 0 && badback == 0, "k * 10^e and neighbours");
	for (k = 1; k <= 20000; k++) {
		same(ldexp((double)k, -1074), &bad, &badback);
		same(DBL_MIN - ldexp((double)k, -1074), &bad, &badback);
		same(9007199254740992.0 + (double)(2 * k - 20000), &bad,
		    &badback);
		/* y's last digit 5 and nothing after: ties to even */
		same(8388608.0 + (double)k / 1024, &bad, &badback);
		same(134217728.0 + (double)k / 1024, &bad, &badback);
		same((double)k / 1000, &bad, &badback);
	}
	CHECK(bad == 0 && badback == 0,
	    "subnormals, integers near 2^53, halfway cases, k / 1000");
	CHECK_STR(num_format(buf, DBL_MAX, 0), "1.7976931348623157e+308",
	    "DBL_MAX");
	CHECK_STR(num_format(buf, -DBL_MAX, 0), "-1.7976931348623157e+308",
	    "-DBL_MAX");
	CHECK_STR(num_format(buf, DBL_MIN, 0), "2.2250738585072014e-308",
	    "DBL_MIN");
	CHECK_STR(num_format(buf, DBL_TRUE_MIN, 0), "4.94065645841247e-324",
	    "DBL_TRUE_MIN: 15 digits read back");
	CHECK_STR(num_format(buf, nextafter(DBL_MIN, 0), 0),
	    "2.225073858507201e-308", "the largest subnormal");
	CHECK_STR(num_format(buf, 9007199254740993.0, 0), "9007199254740992",
	    "2^53 + 1 is 2^53");
	CHECK_STR(num_format(buf, 9007199254740991.0, 0), "9007199254740991",
	    "2^53 - 1");
	CHECK_STR(num_format(buf, 9007199254740994.0, 0), "9007199254740994",
	    "2^53 + 2");
	CHECK_STR(num_format(buf, 1e15, 0), "1e+15", "1e15 at 15 digits");
	CHECK_STR(num_format(buf, 1e16, 0), "1e+16", "1e16");
	CHECK_STR(num_format(buf, 1e-5, 0), "1e-05", "1e-5, two exponent digits");
	CHECK_STR(num_format(buf, 1.0 / 3 * 1e-300, 0),
	    "3.3333333333333334e-301", "three exponent digits");
	CHECK_STR(num_format(buf, 0.0001, 0), "0.0001", "1e-4 is fixed");
	CHECK_STR(num_format(buf, 123456789012345.6, 0), "123456789012345.6",
	    "16 digits, fixed");
	CHECK_STR(num_format(buf, 8388609.0009765625, 0), "8388609.000976562",
	    "a tie rounds to even");
	CHECK_STR(num_format(buf, 1e23, 0), "1e+23", "1e23");
	CHECK_STR(num_format(buf, 5e-324, 0), "4.94065645841247e-324",
	    "5e-324");
}

/* Random short decimals (num_parse's fast path and its edges) read
 * bit for bit as strtod reads them. */
static void
test_parse(void)
{
	static const char *const fixed[] = { "-0", "0.000", "-0e5", "1e22",
		"1e23", "9007199254740993", "900719925474099.3e-22",
		"123456789012345", "1234567890123456", "0.1e-22", "1e-23",
		"00000000000000000000001.5", "1.000000000000000000001",
		"4.9e-324", "1.7976931348623157e308", "1e+0022", "5e-0" };
	struct rng r;
	char s[64];
	double a, b;
	long i, bad = 0;
	size_t k, n, len, point;

	for (k = 0; k < sizeof fixed / sizeof fixed[0]; k++) {
		b = strtod(fixed[k], NULL);
		bad += num_parse(fixed[k], &a) != NUM_OK ||
		    memcmp(&a, &b, sizeof(a)) != 0;
	}
	rng_seed(&r, 14, 0);
	for (i = 0; i < NSAMPLE; i++) {
		n = 0;
		if (rng_below(&r, 2))
			s[n++] = rng_below(&r, 2) ? '-' : '+';
		len = 1 + (size_t)rng_below(&r, 18);
		point = (size_t)rng_below(&r, len + 1);
		for (k = 0; k < len; k++) {
			if (k == point)
				s[n++] = '.';
			s[n++] = (char)('0' + rng_below(&r, k < 2 ? 3 : 10));
		}
		if (rng_below(&r, 2))
			n += (size_t)sprintf(s + n, "e%d",
			    (int)rng_below(&r, 61) - 30);
		s[n] = '\0';
		b = strtod(s, NULL);
		bad += num_parse(s, &a) != NUM_OK ||
		    memcmp(&a, &b, sizeof(a)) != 0;
	}
	CHECK(bad == 0, "100,000 short decimals read as strtod reads them");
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
	test_samples();
	test_edges();
	test_parse();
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
