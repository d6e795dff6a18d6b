/* svg: a small SVG 1.1 writer: escaping, fixed number output, shapes. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "num.h"
#include "svg.h"

static size_t utf8_len(const unsigned char *s);
static void attrs_out(FILE *fp, const char *attrs);
static void esc_n(FILE *fp, const char *s, size_t len);
static int is_subchar(int c);
static void text_body(FILE *fp, const char *s, int markup);

void
svg_begin(FILE *fp, double width_px, double height_px)
{
	fputs("<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n"
	    "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"",
	    fp);
	svg_num(fp, width_px);
	fputs("\" height=\"", fp);
	svg_num(fp, height_px);
	fputs("\" viewBox=\"0 0 ", fp);
	svg_num(fp, width_px);
	fputc(' ', fp);
	svg_num(fp, height_px);
	fprintf(fp, "\" font-family=\"%s\">\n", SVG_FONT);
	svg_rect(fp, 0, 0, width_px, height_px, "fill=\"#ffffff\"");
}

void
svg_end(FILE *fp)
{
	fputs("</svg>\n", fp);
}

void
svg_num(FILE *fp, double x)
{
	char buf[NUM_BUFSZ];
	double v;

	if (!isfinite(x))
		x = 0;
	v = round(x * 100) / 100;
	if (v == 0)
		v = 0;
	fputs(num_format(buf, v, 0), fp);
}

/* Length of the valid UTF-8 sequence at s, or 0 when it is not one. */
static size_t
utf8_len(const unsigned char *s)
{
	size_t n, i;

	if (s[0] < 0x80)
		return 1;
	if (s[0] >= 0xc2 && s[0] <= 0xdf)
		n = 2;
	else if (s[0] >= 0xe0 && s[0] <= 0xef)
		n = 3;
	else if (s[0] >= 0xf0 && s[0] <= 0xf4)
		n = 4;
	else
		return 0;
	for (i = 1; i < n; i++)
		if ((s[i] & 0xc0) != 0x80)
			return 0;
	return n;
}

/* Escape the first len bytes of s (see svg_esc). */
static void
esc_n(FILE *fp, const char *s, size_t len)
{
	const unsigned char *p = (const unsigned char *)s, *end = p + len;
	size_t n;

	while (p < end && *p != '\0') {
		switch (*p) {
		case '&': fputs("&amp;", fp); p++; continue;
		case '<': fputs("&lt;", fp); p++; continue;
		case '>': fputs("&gt;", fp); p++; continue;
		case '"': fputs("&quot;", fp); p++; continue;
		case '\'': fputs("&apos;", fp); p++; continue;
		}
		n = utf8_len(p);
		if (n == 0 || p + n > end || (*p < 0x20 && *p != '\t')) {
			fputc('?', fp);
			p++;
		} else {
			fwrite(p, 1, n, fp);
			p += n;
		}
	}
}

void
svg_esc(FILE *fp, const char *s)
{
	esc_n(fp, s, strlen(s));
}

static void
attrs_out(FILE *fp, const char *attrs)
{
	if (attrs != NULL && attrs[0] != '\0') {
		fputc(' ', fp);
		fputs(attrs, fp);
	}
}

static int
is_subchar(int c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
	    (c >= '0' && c <= '9');
}

/* Write s, turning "_abc" into a subscript tspan when markup is set. */
static void
text_body(FILE *fp, const char *s, int markup)
{
	const char *p, *q;

	if (!markup) {
		svg_esc(fp, s);
		return;
	}
	for (p = s; (q = strchr(p, '_')) != NULL; p = q) {
		esc_n(fp, p, (size_t)(q - p));
		for (p = ++q; is_subchar((unsigned char)*q); q++)
			;
		fputs("<tspan baseline-shift=\"sub\" font-size=\"75%\">", fp);
		esc_n(fp, p, (size_t)(q - p));
		fputs("</tspan>", fp);
	}
	svg_esc(fp, p);
}

void
svg_text(FILE *fp, double x, double y, int anchor, double size,
    double rotate, const char *attrs, int markup, const char *s)
{
	fputs("<text x=\"", fp);
	svg_num(fp, x);
	fputs("\" y=\"", fp);
	svg_num(fp, y);
	fputs("\" font-size=\"", fp);
	svg_num(fp, size);
	fputc('"', fp);
	if (anchor == 'm')
		fputs(" text-anchor=\"middle\"", fp);
	else if (anchor == 'e')
		fputs(" text-anchor=\"end\"", fp);
	if (rotate != 0) {
		fputs(" transform=\"rotate(", fp);
		svg_num(fp, rotate);
		fputc(' ', fp);
		svg_num(fp, x);
		fputc(' ', fp);
		svg_num(fp, y);
		fputs(")\"", fp);
	}
	attrs_out(fp, attrs);
	fputc('>', fp);
	text_body(fp, s, markup);
	fputs("</text>\n", fp);
}

double
svg_text_width(const char *s, double size, int markup)
{
	const unsigned char *p;
	double w = 0, scale = 1;

	for (p = (const unsigned char *)s; *p != '\0'; p++) {
		if (markup && *p == '_') {
			scale = 0.75;
			continue;
		}
		if (markup && !is_subchar(*p))
			scale = 1;
		if ((*p & 0xc0) == 0x80)
			continue;	/* UTF-8 continuation byte */
		if (*p == ' ' || *p == '.' || *p == ',' || *p == 'i' ||
		    *p == 'l' || *p == 'j' || *p == '[' || *p == ']')
			w += 0.3 * scale;
		else if (*p >= 'A' && *p <= 'Z')
			w += 0.68 * scale;
		else
			w += 0.6 * scale;
	}
	return w * size;
}

void
svg_line(FILE *fp, double x0, double y0, double x1, double y1,
    const char *attrs)
{
	fputs("<line x1=\"", fp);
	svg_num(fp, x0);
	fputs("\" y1=\"", fp);
	svg_num(fp, y0);
	fputs("\" x2=\"", fp);
	svg_num(fp, x1);
	fputs("\" y2=\"", fp);
	svg_num(fp, y1);
	fputc('"', fp);
	attrs_out(fp, attrs);
	fputs("/>\n", fp);
}

void
svg_rect(FILE *fp, double x, double y, double w, double h,
    const char *attrs)
{
	fputs("<rect x=\"", fp);
	svg_num(fp, x);
	fputs("\" y=\"", fp);
	svg_num(fp, y);
	fputs("\" width=\"", fp);
	svg_num(fp, w);
	fputs("\" height=\"", fp);
	svg_num(fp, h);
	fputc('"', fp);
	attrs_out(fp, attrs);
	fputs("/>\n", fp);
}

void
svg_poly(FILE *fp, const double *x, const double *y, size_t n,
    int closed, const char *attrs)
{
	size_t i, k = 0;

	fputs(closed ? "<polygon points=\"" : "<polyline points=\"", fp);
	for (i = 0; i < n; i++) {
		if (isnan(x[i]) || isnan(y[i]))
			continue;
		if (k++ > 0)
			fputc(' ', fp);
		svg_num(fp, x[i]);
		fputc(',', fp);
		svg_num(fp, y[i]);
	}
	fputc('"', fp);
	attrs_out(fp, attrs);
	fputs("/>\n", fp);
}

void
svg_marker(FILE *fp, int shape, double x, double y, double r,
    const char *attrs)
{
	static const double tri[] = { 0, -1.15, 1, 0.58, -1, 0.58 };
	static const double dia[] = { 0, -1.25, 1.25, 0, 0, 1.25, -1.25, 0 };
	double px[4], py[4];
	const double *s;
	size_t i, n;

	switch (((shape % 6) + 6) % 6) {
	case 0:
		fputs("<circle cx=\"", fp);
		svg_num(fp, x);
		fputs("\" cy=\"", fp);
		svg_num(fp, y);
		fputs("\" r=\"", fp);
		svg_num(fp, r);
		fputc('"', fp);
		attrs_out(fp, attrs);
		fputs("/>\n", fp);
		return;
	case 1:
		svg_rect(fp, x - 0.9 * r, y - 0.9 * r, 1.8 * r, 1.8 * r, attrs);
		return;
	case 5:
		svg_line(fp, x - r, y - r, x + r, y + r, attrs);
		svg_line(fp, x - r, y + r, x + r, y - r, attrs);
		return;
	case 3: s = dia; n = 4; break;
	default: s = tri; n = 3; break;
	}
	for (i = 0; i < n; i++) {
		px[i] = x + r * 1.2 * s[2 * i];
		py[i] = y + r * 1.2 * s[2 * i + 1] * (shape % 6 == 4 ? -1 : 1);
	}
	svg_poly(fp, px, py, n, 1, attrs);
}

const char *
svg_palette(size_t i)
{
	static const char *const pal[SVG_NPALETTE] = {
		"#0072b2", "#d55e00", "#009e73", "#cc79a7",
		"#e69f00", "#56b4e9", "#882255", "#555555"
	};

	return pal[i % SVG_NPALETTE];
}

char *
svg_cmap(char *buf, double t)
{
	return svg_cmap_shade(buf, t, 1);
}

char *
svg_cmap_shade(char *buf, double t, double light)
{
	/* Nine samples of matplotlib's viridis, interpolated linearly. */
	static const unsigned char v[9][3] = {
		{ 68, 1, 84 }, { 71, 44, 122 }, { 59, 81, 139 },
		{ 44, 113, 142 }, { 33, 145, 140 }, { 39, 173, 129 },
		{ 92, 200, 99 }, { 170, 220, 50 }, { 253, 231, 37 }
	};
	double u, f;
	size_t k, c;
	int rgb[3];

	if (!(t > 0))
		t = 0;
	if (t > 1)
		t = 1;
	if (!(light > 0))
		light = 0;
	if (light > 1)
		light = 1;
	u = t * 8;
	k = (size_t)u;
	if (k > 7)
		k = 7;
	f = u - (double)k;
	for (c = 0; c < 3; c++)
		rgb[c] = (int)lround(light * (v[k][c] + f * (v[k + 1][c] -
		    v[k][c])));
	snprintf(buf, 8, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
	return buf;
}
