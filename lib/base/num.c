/* num: locale-independent number parsing and round-trip printing. */
#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dec.h"
#include "num.h"

static int is_missing_token(const char *s, size_t n);
static double parse_decimal(const char *s, size_t n, int *ok);

/* Compare s[0..n) with the missing-value tokens, ignoring case. */
static int
is_missing_token(const char *s, size_t n)
{
	static const char *const tokens[] = { "", "na", "n/a", "nan" };
	size_t i, k;

	for (i = 0; i < sizeof tokens / sizeof tokens[0]; i++) {
		if (strlen(tokens[i]) != n)
			continue;
		for (k = 0; k < n; k++)
			if (tolower((unsigned char)s[k]) != tokens[i][k])
				break;
		if (k == n)
			return 1;
	}
	return 0;
}

/*
 * Check the syntax of s[0..n) ourselves (sign, digits, one '.', exponent),
 * so that no locale radix, hex or inf/nan spelling can get through, then
 * convert: a decimal of at most 15 significant digits and a power of ten
 * up to 22 either way is w * 10^k or w / 10^k in one correctly rounded
 * operation on exact operands (Clinger 1990, the fast path), anything
 * else goes to strtod.  The C library's strtod reads '.' as the radix
 * because no tool calls setlocale().
 */
static double
parse_decimal(const char *s, size_t n, int *ok)
{
	static const double p10[] = { 1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7,
		1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16, 1e17,
		1e18, 1e19, 1e20, 1e21, 1e22 };
	char small[64], *buf, *end;
	size_t i = 0, digits = 0, sig = 0;
	uint64_t w = 0;
	long e10 = 0, ex = 0;
	int neg = 0, exneg = 0;
	double v;

	*ok = 0;
	if (i < n && (s[i] == '+' || s[i] == '-'))
		neg = s[i++] == '-';
	for (; i < n && isdigit((unsigned char)s[i]); i++, digits++) {
		if (sig == 0 && s[i] == '0')
			continue;
		if (sig++ < 19)
			w = w * 10 + (uint64_t)(s[i] - '0');
		else
			e10++;
	}
	if (i < n && s[i] == '.')
		for (i++; i < n && isdigit((unsigned char)s[i]); i++, digits++) {
			if (sig == 0 && s[i] == '0') {
				e10--;
				continue;
			}
			if (sig++ < 19) {
				w = w * 10 + (uint64_t)(s[i] - '0');
				e10--;
			}
		}
	if (digits == 0)
		return 0;
	if (i < n && (s[i] == 'e' || s[i] == 'E')) {
		size_t expdigits = 0;

		i++;
		if (i < n && (s[i] == '+' || s[i] == '-'))
			exneg = s[i++] == '-';
		for (; i < n && isdigit((unsigned char)s[i]); i++, expdigits++)
			if (ex < 100000)
				ex = ex * 10 + (s[i] - '0');
		if (expdigits == 0)
			return 0;
	}
	if (i != n)
		return 0;
	e10 += exneg ? -ex : ex;
	if (FLT_EVAL_METHOD == 0 && sig <= 15 && e10 >= -22 && e10 <= 22) {
		v = e10 < 0 ? (double)w / p10[-e10] : (double)w * p10[e10];
		*ok = 1;
		return neg ? -v : v;
	}
	buf = n < sizeof small ? small : malloc(n + 1);
	if (buf == NULL)
		return 0;
	memcpy(buf, s, n);
	buf[n] = '\0';
	errno = 0;
	v = strtod(buf, &end);
	if (buf != small)
		free(buf);
	if (errno == ERANGE && fabs(v) > 1.0)
		return 0;	/* overflow; underflow is accepted */
	*ok = 1;
	return v;
}

enum num_status
num_parse(const char *s, double *out)
{
	size_t n;
	int ok;

	while (*s == ' ' || *s == '\t')
		s++;
	n = strlen(s);
	while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
		n--;
	if (is_missing_token(s, n)) {
		*out = num_missing();
		return NUM_MISSING;
	}
	*out = parse_decimal(s, n, &ok);
	return ok ? NUM_OK : NUM_BAD;
}

int
num_parse_long(const char *s, long min, long max, long *out)
{
	const char *p = s;
	char *end;
	long v;

	if (*p == '+' || *p == '-')
		p++;
	if (!isdigit((unsigned char)*p))
		return -1;
	errno = 0;
	v = strtol(s, &end, 10);
	if (errno != 0 || *end != '\0' || v < min || v > max)
		return -1;
	*out = v;
	return 0;
}

char *
num_format(char *buf, double x, int digits)
{
	num_put(buf, x, digits);
	return buf;
}

char *
num_put(char *buf, double x, int digits)
{
	const char *s;

	if (digits <= 0 && x == x && x != 0 && x - x == 0)	/* finite */
		return dec_put(buf, x);
	if (isnan(x))
		s = "NaN";
	else if (isinf(x))
		s = x > 0 ? "inf" : "-inf";
	else if (x == 0)
		s = "0";
	else
		return buf + snprintf(buf, NUM_BUFSZ, "%.*g",
		    digits > 17 ? 17 : digits, x);
	return buf + strlen(strcpy(buf, s));
}

int
num_is_missing(double x)
{
	return isnan(x);
}

double
num_missing(void)
{
	return NUM_NAN;
}
