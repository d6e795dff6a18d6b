/* svgpage: the page every chart draws on: title, wrapped caption, axis titles. */
#include <stdio.h>
#include <string.h>

#include "svg.h"
#include "svgaxis.h"
#include "svgpage.h"

#define CAPTION_PX	11.0
#define TITLE_PX	16.0

static int wrap_line(const char *s, double width_px, size_t *len);

/* Bytes of s that fit in width_px at the caption size, broken at a
 * space when s is longer; *len gets the count to print. */
static int
wrap_line(const char *s, double width_px, size_t *len)
{
	char buf[1024];
	size_t n = strlen(s), cut = 0, i;

	if (n >= sizeof buf)
		n = sizeof buf - 1;
	for (i = 1; i <= n; i++) {
		memcpy(buf, s, i);
		buf[i] = '\0';
		if (svg_text_width(buf, CAPTION_PX, 0) > width_px)
			break;
		if (i == n || s[i] == ' ')
			cut = i;
	}
	if (i > n) {
		*len = n;
		return 0;
	}
	*len = cut > 0 ? cut : i - 1;
	return 1;
}

void
svgp_page(const struct svgp_opts *o, double w_px, double h_px,
    FILE *out, double *top, double *bottom)
{
	const char *p;
	char buf[1024];
	size_t len, nline = 0, i;
	size_t start[4], count[4];

	svg_begin(out, w_px, h_px);
	*top = 18;
	if (o->title != NULL) {
		svg_text(out, w_px / 2, 28, 'm', TITLE_PX, 0,
		    "font-weight=\"bold\" fill=\"#111111\"", 1, o->title);
		*top = 40;
	}
	*bottom = h_px - 8;
	if (o->caption == NULL)
		return;
	for (p = o->caption; *p != '\0' && nline < 4; nline++) {
		wrap_line(p, w_px - 24, &len);
		start[nline] = (size_t)(p - o->caption);
		count[nline] = len;
		p += len;
		while (*p == ' ')
			p++;
	}
	*bottom = h_px - 8 - (double)nline * 14;
	for (i = 0; i < nline; i++) {
		memcpy(buf, o->caption + start[i], count[i]);
		buf[count[i]] = '\0';
		svg_text(out, 12, *bottom + 14 * ((double)i + 1), 's',
		    CAPTION_PX, 0, "font-style=\"italic\" fill=\"#555555\"", 0,
		    buf);
	}
}

const char *
svgp_axis_title(char *buf, size_t size, const char *opt, const char *col)
{
	if (opt != NULL) {
		snprintf(buf, size, "%s", opt);
		return buf;
	}
	return svg_col_label(buf, size, col);
}
