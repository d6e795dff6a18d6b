/* xmlcheck: tell whether XML files are well formed (a small subset checker). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"

/*
 * usage: xmlcheck file...
 * Checks what SVG output needs: UTF-8, one root element, properly nested
 * and matching tags, attributes quoted and not repeated in an element,
 * entity references (the five predefined ones and &#N; &#xH;), comments,
 * processing instructions, no markup characters loose in text.  DTDs and
 * CDATA sections are refused (our writer never makes them).  Exit 0 when
 * every file is well formed, else 1 with "xmlcheck: FILE:LINE: why".
 */

#define MAXDEPTH 256

struct doc {
	const char *name, *s;
	size_t i, n;
	long line;
	char *stack[MAXDEPTH];
	size_t depth;
	int seen_root;
};

static int fail(struct doc *d, const char *why);
static int is_name_start(int c);
static int is_name_char(int c);
static size_t name_len(const struct doc *d);
static int skip_ws(struct doc *d);
static int advance(struct doc *d, size_t k);
static int check_ref(struct doc *d);
static int check_utf8(struct doc *d);
static int check_attrs(struct doc *d, int *empty);
static int open_tag(struct doc *d);
static int close_tag(struct doc *d);
static int skip_until(struct doc *d, const char *end, const char *what);
static int check_text(struct doc *d);
static int check_doc(struct doc *d);
static char *slurp(const char *path, size_t *n);

static int
fail(struct doc *d, const char *why)
{
	fprintf(stderr, "xmlcheck: %s:%ld: %s\n", d->name, d->line, why);
	return -1;
}

static int
is_name_start(int c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' ||
	    c == ':' || c >= 0x80;
}

static int
is_name_char(int c)
{
	return is_name_start(c) || (c >= '0' && c <= '9') || c == '-' ||
	    c == '.';
}

static size_t
name_len(const struct doc *d)
{
	size_t k = 0;

	if (d->i >= d->n || !is_name_start((unsigned char)d->s[d->i]))
		return 0;
	while (d->i + k < d->n && is_name_char((unsigned char)d->s[d->i + k]))
		k++;
	return k;
}

/* Move on k bytes, counting lines. */
static int
advance(struct doc *d, size_t k)
{
	for (; k > 0 && d->i < d->n; k--, d->i++)
		if (d->s[d->i] == '\n')
			d->line++;
	return 0;
}

/* Skip white space; return how many bytes were skipped. */
static int
skip_ws(struct doc *d)
{
	int k = 0;

	while (d->i < d->n && strchr(" \t\r\n", d->s[d->i]) != NULL &&
	    d->s[d->i] != '\0') {
		advance(d, 1);
		k++;
	}
	return k;
}

/* An entity or character reference at '&'. */
static int
check_ref(struct doc *d)
{
	static const char *const ents[] = { "&amp;", "&lt;", "&gt;",
		"&quot;", "&apos;" };
	size_t k, j;
	const char *p = d->s + d->i;

	for (k = 0; k < 5; k++)
		if (strncmp(p, ents[k], strlen(ents[k])) == 0)
			return advance(d, strlen(ents[k]));
	if (p[1] == '#') {
		int hex = p[2] == 'x';

		for (j = hex ? 3 : 2; d->i + j < d->n &&
		    strchr(hex ? "0123456789abcdefABCDEF" : "0123456789",
		    p[j]) != NULL && p[j] != '\0'; j++)
			;
		if (j > (size_t)(hex ? 3 : 2) && p[j] == ';')
			return advance(d, j + 1);
	}
	return fail(d, "bad entity or character reference");
}

/* One UTF-8 sequence at d->i (not markup). */
static int
check_utf8(struct doc *d)
{
	const unsigned char *p = (const unsigned char *)d->s + d->i;
	size_t n, k;

	if (p[0] < 0x80) {
		if (p[0] < 0x20 && p[0] != '\t' && p[0] != '\n' && p[0] != '\r')
			return fail(d, "control character");
		return advance(d, 1);
	}
	n = p[0] >= 0xc2 && p[0] <= 0xdf ? 2 : p[0] >= 0xe0 && p[0] <= 0xef ?
	    3 : p[0] >= 0xf0 && p[0] <= 0xf4 ? 4 : 0;
	if (n == 0 || d->i + n > d->n)
		return fail(d, "invalid UTF-8");
	for (k = 1; k < n; k++)
		if ((p[k] & 0xc0) != 0x80)
			return fail(d, "invalid UTF-8");
	return advance(d, n);
}

/* Attributes up to '>' or '/>'; *empty is set for '/>'. */
static int
check_attrs(struct doc *d, int *empty)
{
	const char *names[64];
	size_t lens[64], na = 0, k, j;
	char q;

	for (;;) {
		int ws = skip_ws(d);

		if (d->i >= d->n)
			return fail(d, "end of file in a tag");
		if (d->s[d->i] == '>' || strncmp(d->s + d->i, "/>", 2) == 0) {
			*empty = d->s[d->i] == '/';
			return advance(d, *empty ? 2 : 1);
		}
		if (!ws || (k = name_len(d)) == 0)
			return fail(d, "expected an attribute name");
		for (j = 0; j < na; j++)
			if (lens[j] == k && memcmp(names[j], d->s + d->i, k) == 0)
				return fail(d, "repeated attribute");
		if (na < 64) {
			names[na] = d->s + d->i;
			lens[na++] = k;
		}
		advance(d, k);
		skip_ws(d);
		if (d->i >= d->n || d->s[d->i] != '=')
			return fail(d, "expected '=' after an attribute name");
		advance(d, 1);
		skip_ws(d);
		if (d->i >= d->n || (d->s[d->i] != '"' && d->s[d->i] != '\''))
			return fail(d, "attribute value not quoted");
		q = d->s[d->i];
		advance(d, 1);
		while (d->i < d->n && d->s[d->i] != q) {
			if (d->s[d->i] == '<')
				return fail(d, "'<' in an attribute value");
			if ((d->s[d->i] == '&' ? check_ref(d) : check_utf8(d)) < 0)
				return -1;
		}
		if (d->i >= d->n)
			return fail(d, "end of file in an attribute value");
		advance(d, 1);
	}
}

static int
open_tag(struct doc *d)
{
	size_t k;
	int empty;
	char *name;

	advance(d, 1);
	if ((k = name_len(d)) == 0)
		return fail(d, "expected an element name after '<'");
	if (d->depth == 0 && d->seen_root)
		return fail(d, "more than one root element");
	d->seen_root = 1;
	name = emalloc(k + 1);
	memcpy(name, d->s + d->i, k);
	name[k] = '\0';
	advance(d, k);
	if (check_attrs(d, &empty) < 0) {
		free(name);
		return -1;
	}
	if (empty) {
		free(name);
		return 0;
	}
	if (d->depth == MAXDEPTH) {
		free(name);
		return fail(d, "elements nested too deeply");
	}
	d->stack[d->depth++] = name;
	return 0;
}

static int
close_tag(struct doc *d)
{
	size_t k;

	advance(d, 2);
	k = name_len(d);
	if (d->depth == 0)
		return fail(d, "end tag without a start tag");
	if (k != strlen(d->stack[d->depth - 1]) ||
	    memcmp(d->s + d->i, d->stack[d->depth - 1], k) != 0)
		return fail(d, "end tag does not match the start tag");
	advance(d, k);
	skip_ws(d);
	if (d->i >= d->n || d->s[d->i] != '>')
		return fail(d, "expected '>' in an end tag");
	advance(d, 1);
	free(d->stack[--d->depth]);
	return 0;
}

static int
skip_until(struct doc *d, const char *end, const char *what)
{
	const char *p = strstr(d->s + d->i, end);

	if (p == NULL)
		return fail(d, what);
	if (strcmp(end, "-->") == 0) {
		const char *dd = strstr(d->s + d->i + 4, "--");

		if (dd != NULL && dd < p)
			return fail(d, "'--' inside a comment");
	}
	return advance(d, (size_t)(p - (d->s + d->i)) + strlen(end));
}

/* Character data between tags. */
static int
check_text(struct doc *d)
{
	char c = d->s[d->i];

	if (d->depth == 0 && strchr(" \t\r\n", c) == NULL)
		return fail(d, "text outside the root element");
	if (c == '>' && d->i >= 2 && strncmp(d->s + d->i - 2, "]]", 2) == 0)
		return fail(d, "']]>' in text");
	return c == '&' ? check_ref(d) : check_utf8(d);
}

static int
check_doc(struct doc *d)
{
	const char *p;

	if (strncmp(d->s, "<?xml", 5) == 0 && skip_until(d, "?>",
	    "unterminated XML declaration") < 0)
		return -1;
	while (d->i < d->n) {
		p = d->s + d->i;
		if (*p == '\0')
			return fail(d, "NUL byte");
		if (strncmp(p, "<!--", 4) == 0) {
			if (skip_until(d, "-->", "unterminated comment") < 0)
				return -1;
		} else if (strncmp(p, "<?", 2) == 0) {
			if (strncmp(p, "<?xml", 5) == 0)
				return fail(d, "XML declaration not at the start");
			if (skip_until(d, "?>", "unterminated processing "
			    "instruction") < 0)
				return -1;
		} else if (strncmp(p, "<!", 2) == 0) {
			return fail(d, "DTD or CDATA not supported");
		} else if (strncmp(p, "</", 2) == 0) {
			if (close_tag(d) < 0)
				return -1;
		} else if (*p == '<') {
			if (open_tag(d) < 0)
				return -1;
		} else if (check_text(d) < 0)
			return -1;
	}
	if (!d->seen_root)
		return fail(d, "no root element");
	if (d->depth > 0)
		return fail(d, "end of file inside an element");
	return 0;
}

static char *
slurp(const char *path, size_t *n)
{
	FILE *fp = efopen_read(path);
	size_t cap = 65536, k;
	char *buf = emalloc(cap + 1);

	*n = 0;
	while ((k = fread(buf + *n, 1, cap - *n, fp)) > 0) {
		*n += k;
		if (*n == cap)
			buf = erealloc(buf, (cap *= 2) + 1);
	}
	if (ferror(fp))
		die("cannot read '%s':", path);
	if (fp != stdin)
		fclose(fp);
	buf[*n] = '\0';
	return buf;
}

int
main(int argc, char **argv)
{
	struct doc d;
	int i, bad = 0;
	char *buf;

	err_init("xmlcheck");
	if (argc < 2) {
		fputs("usage: xmlcheck file...\n", stderr);
		return 2;
	}
	for (i = 1; i < argc; i++) {
		memset(&d, 0, sizeof d);
		d.name = argv[i];
		d.line = 1;
		d.s = buf = slurp(argv[i], &d.n);
		if (check_doc(&d) < 0)
			bad = 1;
		while (d.depth > 0)
			free(d.stack[--d.depth]);
		free(buf);
	}
	return bad;
}
