/* num: locale-independent number parsing and round-trip printing. */
#ifndef NUM_H
#define NUM_H

#include <math.h>
#include <stddef.h>

#define NUM_PI 3.14159265358979323846

/*
 * NaN and infinity as doubles: <math.h>'s NAN and INFINITY may be floats
 * (glibc's are), whose conversion draws clang's -Wdouble-promotion.
 */
#define NUM_NAN ((double)NAN)
#define NUM_INF HUGE_VAL

/* Longest text num_format() writes, with the terminating NUL. */
#define NUM_BUFSZ 40

enum num_status {
	NUM_OK,		/* a finite number was read */
	NUM_MISSING,	/* empty, NA, N/A or NaN (any case): *out = NaN */
	NUM_BAD		/* not a number, or it overflows a double */
};

/*
 * Parse the whole of s as a decimal floating-point number in the C
 * locale's syntax whatever the environment: optional blanks around an
 * optional sign, digits, '.', exponent.  Hex floats and inf/infinity are
 * rejected; underflow to a subnormal or zero is accepted, overflow is
 * NUM_BAD.  The missing-value tokens give NUM_MISSING and *out = NaN.
 */
enum num_status num_parse(const char *s, double *out);

/*
 * Parse s as a whole decimal integer in [min, max]; return 0 and set *out,
 * or -1 when s is not such an integer.
 */
int num_parse_long(const char *s, long min, long max, long *out);

/*
 * Write x into buf (at least NUM_BUFSZ bytes) and return buf.  digits 0:
 * the shortest of %.15g, %.16g and %.17g that reads back to the same
 * double, converted exactly without printf (dec_format); digits 1..17:
 * %.<digits>g.  NaN is written "NaN", infinities "inf" and "-inf",
 * negative zero "0"; none of them goes through printf.
 */
char *num_format(char *buf, double x, int digits);

/* num_format, but return the end of the text (its NUL). */
char *num_put(char *buf, double x, int digits);

/* True when x is a missing value (NaN). */
int num_is_missing(double x);

/* The NaN used for missing values. */
double num_missing(void);

#endif
