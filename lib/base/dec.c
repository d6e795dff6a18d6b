/* dec: a double's round-trip decimal text, exactly and without printf. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <threads.h>

#include "dec.h"

/*
 * x = m 2^e2 is scaled to y = x 10^-s in [10^16, 10^17), so that the
 * p-digit rounding of x is the rounding of y to a multiple of 10^(17-p),
 * and it reads back when it lies within mu, half the gap to x's
 * neighbour (scaled alike), of y.  y and mu are held in fixed point with
 * 64 fraction bits, from a table of 10^-s as 128-bit mantissas: one wide
 * multiplication per number, the scaling of Ryu (Adams 2018, section 3)
 * and Schubfach (Giulietti 2020).  Their shortest digits are not what
 * num_format has always written (%.15g can be longer: 4.94065645841247e-324
 * for 5e-324), so the three precisions are rounded and tested in turn.
 * The table entry is within one unit of its 128-bit mantissa, so y and
 * mu are within 2 units of 2^-64; as in Grisu3 (Loitsch 2010), a
 * decision closer than MARGIN units to its boundary is not trusted to the
 * fixed point but taken again, here by exact_cmp on integers of up to
 * 1100 bits (a tie, a midpoint between doubles).
 */
#define S_MIN (-342)	/* 10^-s for s in [S_MIN, S_MAX] */
#define S_MAX 294
#define MARGIN 8
#define E16 10000000000000000u
#define BIG_LIMBS 40	/* 1280 bits: the largest operand is 1030 */

/* A table entry: 10^-s ~ (hi 2^64 + lo) 2^e, hi's top bit set. */
struct pow10 {
	uint64_t hi, lo;
	int e;
};

/* What one conversion knows. */
struct conv {
	uint64_t m;		/* x = m 2^e2, m > 0 */
	int e2, s;		/* y = x 10^-s */
	uint64_t yi, yf;	/* y 2^64 = yi 2^64 + yf, within 2 units */
	uint64_t uh, ul;	/* mu 2^64, likewise */
	int even;		/* m even: a midpoint reads back to x */
	int lowhalf;		/* the gap below x is half the one above */
	int exact;		/* decide everything by exact_cmp */
};

/* An unsigned integer of 32-bit limbs, least significant first. */
struct big {
	size_t n;
	uint32_t d[BIG_LIMBS];
};

static void pow_init(void);
static void pow_store(const uint32_t *w, int e, int s);
static void mul64(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo);
static void big_set(struct big *a, uint64_t v);
static void big_mul(struct big *a, uint32_t k);
static void big_pow5(struct big *a, int e);
static void big_shl(struct big *a, int sh);
static int big_cmp(const struct big *a, const struct big *b);
static int exact_cmp(uint64_t b, int f, uint64_t a, int s);
static void scale(struct conv *v);
static int near_cmp(uint64_t ah, uint64_t al, uint64_t bh, uint64_t bl);
static inline uint64_t round_at(const struct conv *v, uint64_t d);
static int reads_back(const struct conv *v, uint64_t c);
static void put8(char *d, uint32_t v);
static char *put_g(char *o, uint64_t cq, int x10, int prec);
static char *format(char *buf, double x, int exact);

static struct pow10 pow_tab[S_MAX - S_MIN + 1];
static once_flag pow_once = ONCE_FLAG_INIT;

/* Store the top 128 of the 224 bits w[6..0] (w[6]'s top bit set),
 * rounded to nearest, as 10^-s = w 2^e. */
static void
pow_store(const uint32_t *w, int e, int s)
{
	struct pow10 *p = pow_tab + (s - S_MIN);

	p->hi = (uint64_t)w[6] << 32 | w[5];
	p->lo = (uint64_t)w[4] << 32 | w[3];
	p->e = e + 96;
	if (w[2] >> 31 && ++p->lo == 0 && ++p->hi == 0) {
		p->hi = (uint64_t)1 << 63;
		p->e++;
	}
}

/*
 * Powers of ten in 224-bit working precision, from 1 by exact
 * multiplication or division by 10 and truncation to 224 bits: each
 * step errs by less than 2^-219 relative, 342 of them by less than
 * 2^-210, far below the half unit of the stored 128 bits.
 */
static void
pow_init(void)
{
	uint32_t w[7];
	uint64_t t;
	int s, e, k, sh;

	memset(w, 0, sizeof(w));
	w[6] = (uint32_t)1 << 31;
	e = -223;
	pow_store(w, e, 0);
	for (s = -1; s >= S_MIN; s--) {		/* w *= 10 */
		uint64_t carry = 0;

		for (k = 0; k < 7; k++) {
			t = (uint64_t)w[k] * 10 + carry;
			w[k] = (uint32_t)t;
			carry = t >> 32;
		}
		for (sh = 0; carry >> sh != 0; sh++)
			;
		for (k = 0; k < 7; k++)
			w[k] = (uint32_t)((w[k] >> sh) |
			    (k < 6 ? (uint64_t)w[k + 1] << (32 - sh) :
			    carry << (32 - sh)));
		e += sh;
		pow_store(w, e, s);
	}
	memset(w, 0, sizeof(w));
	w[6] = (uint32_t)1 << 31;
	e = -223;
	for (s = 1; s <= S_MAX; s++) {		/* w /= 10 */
		uint64_t rem = 0;

		for (k = 7; k-- > 0;) {
			t = rem << 32 | w[k];
			w[k] = (uint32_t)(t / 10);
			rem = t % 10;
		}
		for (sh = 0; !(w[6] << sh >> 31); sh++)
			;
		for (k = 7; k-- > 0;)
			w[k] = (uint32_t)((uint64_t)w[k] << sh |
			    (k > 0 ? (uint64_t)w[k - 1] >> (32 - sh) : 0));
		e -= sh;
		pow_store(w, e, s);
	}
}

/* The 128-bit product a b. */
static void
mul64(uint64_t a, uint64_t b, uint64_t *hi, uint64_t *lo)
{
	uint64_t a0 = (uint32_t)a, a1 = a >> 32, b0 = (uint32_t)b, b1 = b >> 32;
	uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
	uint64_t mid = (p00 >> 32) + (uint32_t)p01 + (uint32_t)p10;

	*lo = mid << 32 | (uint32_t)p00;
	*hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
}

static void
big_set(struct big *a, uint64_t v)
{
	a->d[0] = (uint32_t)v;
	a->d[1] = (uint32_t)(v >> 32);
	a->n = a->d[1] != 0 ? 2 : 1;
}

static void
big_mul(struct big *a, uint32_t k)
{
	uint64_t carry = 0, t;
	size_t i;

	for (i = 0; i < a->n; i++) {
		t = (uint64_t)a->d[i] * k + carry;
		a->d[i] = (uint32_t)t;
		carry = t >> 32;
	}
	if (carry != 0) {
		if (a->n == BIG_LIMBS)
			abort();
		a->d[a->n++] = (uint32_t)carry;
	}
}

static void
big_pow5(struct big *a, int e)
{
	static const uint32_t p5[14] = { 1, 5, 25, 125, 625, 3125, 15625,
		78125, 390625, 1953125, 9765625, 48828125, 244140625,
		1220703125 };

	for (; e >= 13; e -= 13)
		big_mul(a, p5[13]);
	big_mul(a, p5[e]);
}

static void
big_shl(struct big *a, int sh)
{
	size_t w = (size_t)sh / 32, i;
	int b = sh % 32;

	if (a->n + w + 1 > BIG_LIMBS)
		abort();
	a->d[a->n + w] = 0;
	for (i = a->n; i-- > 0;) {
		a->d[i + w + 1] |= b != 0 ? a->d[i] >> (32 - b) : 0;
		a->d[i + w] = a->d[i] << b;
	}
	for (i = 0; i < w; i++)
		a->d[i] = 0;
	a->n += w + 1;
	while (a->n > 1 && a->d[a->n - 1] == 0)
		a->n--;
}

static int
big_cmp(const struct big *a, const struct big *b)
{
	size_t i;

	if (a->n != b->n)
		return a->n > b->n ? 1 : -1;
	for (i = a->n; i-- > 0;)
		if (a->d[i] != b->d[i])
			return a->d[i] > b->d[i] ? 1 : -1;
	return 0;
}

/* The sign of b 2^f - a 10^s, exactly. */
static int
exact_cmp(uint64_t b, int f, uint64_t a, int s)
{
	struct big l, r;
	int g = f - s;

	big_set(&l, b);
	big_set(&r, a);
	if (s >= 0)
		big_pow5(&r, s);
	else
		big_pow5(&l, -s);
	if (g >= 0)
		big_shl(&l, g);
	else
		big_shl(&r, -g);
	return big_cmp(&l, &r);
}

/* y and mu in fixed point for v's m, e2 and s. */
static void
scale(struct conv *v)
{
	const struct pow10 *p = pow_tab + (v->s - S_MIN);
	uint64_t h0, l0, h1, l1, p2, p1, p0;
	int sh = -(v->e2 + p->e + 64), k;

	mul64(v->m, p->lo, &h0, &l0);
	mul64(v->m, p->hi, &h1, &l1);
	p0 = l0;
	p1 = h0 + l1;
	p2 = h1 + (p1 < l1);
	/* y 2^64 = (p2 p1 p0) >> sh, below 2^124; sh in [9, 127] */
	if (sh >= 64) {
		k = sh - 64;
		v->yi = p2 >> k;
		v->yf = k == 0 ? p1 : p1 >> k | p2 << (64 - k);
	} else {
		v->yi = p2 << (64 - sh) | p1 >> sh;
		v->yf = p1 << (64 - sh) | p0 >> sh;
	}
	/* mu 2^64 = (hi lo) >> (sh + 1): mu = y / 2m, so k <= 65 */
	k = sh + 1;
	if (k >= 64) {
		v->uh = 0;
		v->ul = k == 64 ? p->hi : p->hi >> (k - 64);
	} else {
		v->uh = p->hi >> k;
		v->ul = p->lo >> k | p->hi << (64 - k);
	}
}

/* The sign of a - b (128-bit), 0 when they are within MARGIN units. */
static int
near_cmp(uint64_t ah, uint64_t al, uint64_t bh, uint64_t bl)
{
	uint64_t dh, dl;
	int sign = ah > bh || (ah == bh && al >= bl) ? 1 : -1;

	if (sign > 0) {
		dh = ah - bh - (al < bl);
		dl = al - bl;
	} else {
		dh = bh - ah - (bl < al);
		dl = bl - al;
	}
	return dh == 0 && dl <= MARGIN ? 0 : sign;
}

/* y / d rounded to an integer, half to even (d = 1, 10 or 100). */
static inline uint64_t
round_at(const struct conv *v, uint64_t d)
{
	uint64_t q = v->yi / d, r = v->yi % d, h = d / 2;
	int c;

	/* c: the sign of y - (q d + d / 2) */
	if (d == 1)
		c = near_cmp(0, v->yf, 0, (uint64_t)1 << 63);
	else
		c = r > h || (r == h && v->yf > MARGIN) ? 1 :
		    r + 1 < h || (r + 1 == h && v->yf < -(uint64_t)MARGIN) ?
		    -1 : 0;
	if (c == 0 || v->exact)
		c = exact_cmp(v->m, v->e2 + 1, 2 * q * d + d, v->s);
	return q + (c > 0 || (c == 0 && (q & 1)));
}

/* Whether c (scaled like y) reads back to x: c - mu <= y <= c + mu_low,
 * with the ends only when m is even. */
static int
reads_back(const struct conv *v, uint64_t c)
{
	uint64_t dh, dl, uh = v->uh, ul = v->ul;
	int k, up = c > v->yi || (c == v->yi && v->yf == 0);

	if (up) {		/* c >= y: c - y against mu */
		dh = c - v->yi - (v->yf != 0);
		dl = -v->yf;
	} else {		/* c < y: y - c against mu_low */
		dh = v->yi - c;
		dl = v->yf;
		if (v->lowhalf) {
			ul = ul >> 1 | uh << 63;
			uh >>= 1;
		}
	}
	k = near_cmp(uh, ul, dh, dl);
	if (k != 0 && !v->exact)
		return k > 0;
	if (up)
		k = exact_cmp(2 * v->m + 1, v->e2 - 1, c, v->s);
	else if (v->lowhalf)
		k = -exact_cmp(4 * v->m - 1, v->e2 - 2, c, v->s);
	else
		k = -exact_cmp(2 * v->m - 1, v->e2 - 1, c, v->s);
	return k > 0 || (k == 0 && v->even);
}

static const char pairs[] =
    "0001020304050607080910111213141516171819"
    "2021222324252627282930313233343536373839"
    "4041424344454647484950515253545556575859"
    "6061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

/* The 8 digits of v < 10^8, leading zeros too, into d[0..8): four
 * pairs from 32-bit halves that do not wait for each other. */
static void
put8(char *d, uint32_t v)
{
	uint32_t a = v / 10000, b = v % 10000;

	memcpy(d, pairs + 2 * (a / 100), 2);
	memcpy(d + 2, pairs + 2 * (a % 100), 2);
	memcpy(d + 4, pairs + 2 * (b / 100), 2);
	memcpy(d + 6, pairs + 2 * (b % 100), 2);
}

/* Write cq 10^x10 (cq > 0) as %.<prec>g does; return the end (its
 * NUL). */
static char *
put_g(char *o, uint64_t cq, int x10, int prec)
{
	char dig[24], *d = dig + sizeof(dig);
	uint32_t c;
	int n, x, i;

	/* the trailing zeros in steps of 8, 4, 2, 1 */
	for (; cq % 100000000 == 0; x10 += 8)
		cq /= 100000000;
	if (cq % 10000 == 0) {
		cq /= 10000;
		x10 += 4;
	}
	if (cq % 100 == 0) {
		cq /= 100;
		x10 += 2;
	}
	if (cq % 10 == 0) {
		cq /= 10;
		x10++;
	}
	/* cq < 10^17: the last 8 digits apart, the rest in 32 bits */
	if (cq >= 100000000) {
		d -= 8;
		put8(d, (uint32_t)(cq % 100000000));
		cq /= 100000000;
	}
	for (c = (uint32_t)cq; c >= 100; c /= 100) {
		d -= 2;
		memcpy(d, pairs + 2 * (c % 100), 2);
	}
	if (c >= 10) {
		d -= 2;
		memcpy(d, pairs + 2 * c, 2);
	} else
		*--d = (char)('0' + c);
	n = (int)(dig + sizeof(dig) - d);
	x = n - 1 + x10;
	if (x < -4 || x >= prec) {
		*o++ = d[0];
		if (n > 1) {
			*o++ = '.';
			memcpy(o, d + 1, (size_t)n - 1);
			o += n - 1;
		}
		*o++ = 'e';
		*o++ = x < 0 ? '-' : '+';
		x = abs(x);
		if (x >= 100)
			*o++ = (char)('0' + x / 100);
		*o++ = (char)('0' + x / 10 % 10);
		*o++ = (char)('0' + x % 10);
	} else if (n <= x + 1) {	/* an integer: zeros after the digits */
		memcpy(o, d, (size_t)n);
		memset(o + n, '0', (size_t)(x + 1 - n));
		o += x + 1;
	} else if (x >= 0) {
		memcpy(o, d, (size_t)x + 1);
		o += x + 1;
		*o++ = '.';
		memcpy(o, d + x + 1, (size_t)(n - x - 1));
		o += n - x - 1;
	} else {
		*o++ = '0';
		*o++ = '.';
		for (i = -1; i > x; i--)
			*o++ = '0';
		memcpy(o, d, (size_t)n);
		o += n;
	}
	*o = '\0';
	return o;
}

static char *
format(char *buf, double x, int exact)
{
	struct conv v;
	uint64_t u, f, c = 0;
	int be, lb, p;
	char *o = buf;

	call_once(&pow_once, pow_init);
	memcpy(&u, &x, sizeof(u));
	if (u >> 63)
		*o++ = '-';
	be = (int)(u >> 52 & 0x7ff);
	f = u & (((uint64_t)1 << 52) - 1);
	v.m = be == 0 ? f : f | (uint64_t)1 << 52;
	v.e2 = (be == 0 ? 1 : be) - 1075;
	v.even = (v.m & 1) == 0;
	v.lowhalf = f == 0 && be > 1;
	v.exact = exact;
	for (lb = v.e2 + 52; !(v.m >> (lb - v.e2)); lb--)
		;
	/* s from floor(lb log10 2) (1233 / 4096 is near enough: one step
	 * either way is mended below) */
	v.s = (lb >= 0 ? lb * 1233 / 4096 : -((-lb * 1233 + 4095) / 4096)) - 16;
	scale(&v);
	if (v.yi >= 10 * E16 || v.yi < E16) {
		/* once: y within 2^-62 of 10^17 rounds alike on both sides */
		v.s += v.yi >= 10 * E16 ? 1 : -1;
		scale(&v);
	}
	/* the divisors are constants in round_at once it is inlined */
	if (reads_back(&v, (c = round_at(&v, 100)) * 100))
		p = 15;
	else if (reads_back(&v, (c = round_at(&v, 10)) * 10))
		p = 16;
	else {
		c = round_at(&v, 1);
		p = 17;
	}
	return put_g(o, c, v.s + 17 - p, p);
}

char *
dec_format(char *buf, double x)
{
	format(buf, x, 0);
	return buf;
}

char *
dec_put(char *buf, double x)
{
	return format(buf, x, 0);
}

char *
dec_format_exact(char *buf, double x)
{
	format(buf, x, 1);
	return buf;
}
