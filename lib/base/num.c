/* num: locale-independent number parsing and round-trip printing. */
#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
 * let strtod do the correctly rounded conversion.  The C library's
 * strtod reads '.' as the radix because no tool calls setlocale().
 */
static double
parse_decimal(const char *s, size_t n, int *ok)
{
	char small[64], *buf, *end;
	size_t i = 0, digits = 0;
	double v;

	*ok = 0;
	if (i < n && (s[i] == '+' || s[i] == '-'))
		i++;
	while (i < n && isdigit((unsigned char)s[i]))
		i++, digits++;
	if (i < n && s[i] == '.')
		for (i++; i < n && isdigit((unsigned char)s[i]); i++)
			digits++;
	if (digits == 0)
		return 0;
	if (i < n && (s[i] == 'e' || s[i] == 'E')) {
		size_t expdigits = 0;

		i++;
		if (i < n && (s[i] == '+' || s[i] == '-'))
			i++;
		for (; i < n && isdigit((unsigned char)s[i]); i++)
			expdigits++;
		if (expdigits == 0)
			return 0;
	}
	if (i != n)
		return 0;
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
	int prec;

	if (isnan(x))
		return strcpy(buf, "NaN");
	if (isinf(x))
		return strcpy(buf, x > 0 ? "inf" : "-inf");
	if (x == 0)
		return strcpy(buf, "0");
	if (digits > 0) {
		snprintf(buf, NUM_BUFSZ, "%.*g", digits > 17 ? 17 : digits, x);
		return buf;
	}
	for (prec = 15; prec < 17; prec++) {
		snprintf(buf, NUM_BUFSZ, "%.*g", prec, x);
		if (strtod(buf, NULL) == x)
			return buf;
	}
	snprintf(buf, NUM_BUFSZ, "%.17g", x);
	return buf;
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
