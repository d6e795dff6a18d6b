/* svgstyle: series styles (line, dashes, markers, bands) and legends. */
#include <stdio.h>
#include <string.h>

#include "num.h"
#include "svg.h"
#include "svgstyle.h"

#define ROW_PX	18.0
#define SWATCH	30.0

static const char *apply_word(struct svg_style *s, const char *w,
    size_t n, int *look, int *shape);
static int word_is(const char *w, size_t n, const char *name);

static int
word_is(const char *w, size_t n, const char *name)
{
	return strlen(name) == n && strncmp(w, name, n) == 0;
}

/* Apply one word of a style spec (n bytes at w). */
static const char *
apply_word(struct svg_style *s, const char *w, size_t n, int *look,
    int *shape)
{
	static const char *const shapes[] = { "circle", "square", "triangle",
		"diamond", "down", "cross" };
	char buf[32];
	double x;
	size_t i;
	long k;

	if (word_is(w, n, "line") || word_is(w, n, "dashed") ||
	    word_is(w, n, "dotted") || word_is(w, n, "markers")) {
		if (!*look) {
			*shape = s->marker < 0 ? 0 : s->marker;
			s->line = SVG_NOLINE;
			s->marker = -1;
			*look = 1;
		}
		if (w[0] == 'm')
			s->marker = *shape;
		else
			s->line = w[0] == 'l' ? SVG_SOLID :
			    w[1] == 'a' ? SVG_DASHED : SVG_DOTTED;
		return NULL;
	}
	if (word_is(w, n, "band")) {
		s->band = 1;
		return NULL;
	}
	if (n >= 32)
		return "style word too long";
	memcpy(buf, w, n);
	buf[n] = '\0';
	if (strncmp(buf, "color=#", 7) == 0 && n == 13 &&
	    strspn(buf + 7, "0123456789abcdefABCDEF") == 6) {
		memcpy(s->color, buf + 6, 8);
		return NULL;
	}
	if (strncmp(buf, "color=", 6) == 0 &&
	    num_parse_long(buf + 6, 1, 99, &k) == 0) {
		memcpy(s->color, svg_palette((size_t)k - 1), 8);
		return NULL;
	}
	if (strncmp(buf, "marker=", 7) == 0) {
		for (i = 0; i < sizeof shapes / sizeof shapes[0]; i++)
			if (strcmp(buf + 7, shapes[i]) == 0) {
				s->marker = *shape = (int)i;
				return NULL;
			}
		return "unknown marker shape";
	}
	if (strncmp(buf, "width=", 6) == 0 &&
	    num_parse(buf + 6, &x) == NUM_OK && x >= 0.1 && x <= 20) {
		s->width_px = x;
		return NULL;
	}
	return "unknown style word";
}

const char *
svg_style_apply(struct svg_style *s, const char *spec)
{
	const char *p = spec, *q, *msg;
	int look = 0, shape = s->marker < 0 ? 0 : s->marker;

	while (*p != '\0') {
		if (strncmp(p, "label=", 6) == 0) {
			s->label = p + 6;
			return NULL;
		}
		q = strchr(p, ',');
		if (q == NULL)
			q = p + strlen(p);
		if (q == p)
			return "empty style word";
		if ((msg = apply_word(s, p, (size_t)(q - p), &look,
		    &shape)) != NULL)
			return msg;
		p = *q == ',' ? q + 1 : q;
	}
	return NULL;
}

char *
svg_style_stroke(char *buf, size_t size, const struct svg_style *s)
{
	char w[NUM_BUFSZ];
	const char *dash = s->line == SVG_DASHED ? " stroke-dasharray=\"7,4\"" :
	    s->line == SVG_DOTTED ? " stroke-dasharray=\"1.5,3\"" : "";

	num_format(w, s->width_px, 3);
	snprintf(buf, size, "fill=\"none\" stroke=\"%s\" stroke-width=\"%s\""
	    " stroke-linejoin=\"round\"%s", s->color, w, dash);
	return buf;
}

void
svg_legend_size(const struct svg_legend_item *it, size_t n,
    double *w_px, double *h_px)
{
	double w = 0, tw;
	size_t i;

	for (i = 0; i < n; i++) {
		tw = svg_text_width(it[i].label, 12, 1);
		if (tw > w)
			w = tw;
	}
	*w_px = SWATCH + 24 + w;
	*h_px = (double)n * ROW_PX + 8;
}

void
svg_legend_draw(FILE *fp, const struct svg_legend_item *it, size_t n,
    double x, double y)
{
	char attrs[160];
	double w, h, cy;
	size_t i;

	svg_legend_size(it, n, &w, &h);
	svg_rect(fp, x, y, w, h, "fill=\"#ffffff\" fill-opacity=\"0.9\" "
	    "stroke=\"#bbbbbb\" stroke-width=\"0.8\"");
	for (i = 0; i < n; i++) {
		const struct svg_style *s = &it[i].style;

		cy = y + 4 + ROW_PX * ((double)i + 0.5);
		if (s->band) {
			snprintf(attrs, sizeof attrs, "fill=\"%s\" "
			    "fill-opacity=\"0.18\" stroke=\"none\"", s->color);
			svg_rect(fp, x + 6, cy - 6, SWATCH, 12, attrs);
		}
		if (s->line != SVG_NOLINE)
			svg_line(fp, x + 6, cy, x + 6 + SWATCH, cy,
			    svg_style_stroke(attrs, sizeof attrs, s));
		if (s->marker >= 0) {
			snprintf(attrs, sizeof attrs, "fill=\"%s\" "
			    "stroke=\"#ffffff\" stroke-width=\"0.6\"", s->color);
			if (s->marker == 5)
				snprintf(attrs, sizeof attrs, "stroke=\"%s\" "
				    "stroke-width=\"1.5\"", s->color);
			svg_marker(fp, s->marker, x + 6 + SWATCH / 2, cy, 3.5,
			    attrs);
		}
		svg_text(fp, x + SWATCH + 12, cy + 4, 's', 12, 0,
		    "fill=\"#222222\"", 1, it[i].label);
	}
}
