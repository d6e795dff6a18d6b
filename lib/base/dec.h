/* dec: a double's round-trip decimal text, exactly and without printf. */
#ifndef DEC_H
#define DEC_H

/* Longest text dec_format() writes, with the terminating NUL. */
#define DEC_BUFSZ 32

/*
 * Write the finite, nonzero x into buf (at least DEC_BUFSZ bytes) as
 * the first of %.15g, %.16g and %.17g that reads back to x under
 * round-to-nearest-even, byte for byte what glibc's printf writes for
 * that precision (digits rounded half to even from x's exact value,
 * trailing zeros dropped, the exponent form when the exponent is below
 * -4 or not below the precision, at least two exponent digits); return
 * buf.  No printf, no strtod, no allocation; thread-safe.  Each step is
 * decided in 128-bit fixed point, and a step within the error bound of
 * a boundary is decided again in exact integer arithmetic.
 */
char *dec_format(char *buf, double x);

/* dec_format, but return the end of the text (its NUL). */
char *dec_put(char *buf, double x);

/* As dec_format, but every step in exact integer arithmetic (slow; the
 * tests compare the two). */
char *dec_format_exact(char *buf, double x);

#endif
