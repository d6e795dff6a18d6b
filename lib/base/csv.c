/* csv: streaming CSV (RFC 4180) and TSV reader and writer. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "err.h"
#include "num.h"

#ifndef IBUFSZ
#define IBUFSZ 65536	/* the fuzz build makes it tiny to test refills */
#endif

struct csv_reader {
	FILE *fp;
	char *name;
	char delim;
	int quoting;		/* RFC 4180 quotes (not for TSV) */
	unsigned char *ibuf;
	size_t ipos, ilen;
	int eof;
	char *rec;		/* fields, each NUL-terminated */
	size_t reclen, reccap;
	size_t *fofs;		/* start of each field in rec */
	size_t nf, fcap;
	long line;		/* physical line of the next character */
	long recline;		/* line where the current record starts */
	char **names;
	size_t ncols;
	char **comments;
	size_t ncomments;
	int pending;		/* headerless: first record not yet returned */
};

static int fill(struct csv_reader *r);
static int getch(struct csv_reader *r);
static int peekch(struct csv_reader *r);
static void putch(struct csv_reader *r, int c);
static void begin_field(struct csv_reader *r);
static int read_record(struct csv_reader *r);
static void read_quoted(struct csv_reader *r);
static void skip_bom(struct csv_reader *r);
static void read_comments(struct csv_reader *r);
static void take_names(struct csv_reader *r, int header);
static const char *shorten(const char *s, char *buf, size_t n);

static int
fill(struct csv_reader *r)
{
	if (r->eof)
		return 0;
	r->ilen = fread(r->ibuf, 1, IBUFSZ, r->fp);
	r->ipos = 0;
	if (r->ilen == 0) {
		if (ferror(r->fp))
			die("read error on %s:", r->name);
		r->eof = 1;
		return 0;
	}
	return 1;
}

static int
getch(struct csv_reader *r)
{
	if (r->ipos == r->ilen && !fill(r))
		return EOF;
	return r->ibuf[r->ipos++];
}

static int
peekch(struct csv_reader *r)
{
	if (r->ipos == r->ilen && !fill(r))
		return EOF;
	return r->ibuf[r->ipos];
}

static void
putch(struct csv_reader *r, int c)
{
	if (r->reclen + 1 >= r->reccap) {
		r->reccap = r->reccap ? 2 * r->reccap : 256;
		r->rec = erealloc(r->rec, r->reccap);
	}
	r->rec[r->reclen++] = (char)c;
}

static void
begin_field(struct csv_reader *r)
{
	if (r->nf == r->fcap) {
		r->fcap = r->fcap ? 2 * r->fcap : 16;
		r->fofs = ereallocarray(r->fofs, r->fcap, sizeof r->fofs[0]);
	}
	r->fofs[r->nf++] = r->reclen;
}

/* Read a quoted field's content after its opening quote. */
static void
read_quoted(struct csv_reader *r)
{
	int c;

	for (;;) {
		c = getch(r);
		if (c == EOF)
			die_at(r->name, r->recline, "unterminated quoted field");
		if (c == '\0')
			die_at(r->name, r->line, "NUL byte in input");
		if (c == '"') {
			if (peekch(r) != '"')
				return;
			getch(r);
		}
		if (c == '\n')
			r->line++;
		putch(r, c);
	}
}

/*
 * Read one record into rec/fofs; return 0 at the end of input.  Empty
 * lines are skipped.
 */
static int
read_record(struct csv_reader *r)
{
	int c, at_start = 1;

	for (;;) {
		c = getch(r);
		if (c == EOF)
			return 0;
		if (c == '\r' && peekch(r) == '\n')
			c = getch(r);
		if (c != '\n')
			break;
		r->line++;
	}
	r->recline = r->line;
	r->reclen = 0;
	r->nf = 0;
	begin_field(r);
	for (;; c = getch(r)) {
		if (c == '\0')
			die_at(r->name, r->line, "NUL byte in input");
		if (at_start && r->quoting && c == '"') {
			read_quoted(r);
			c = getch(r);
			if (c != r->delim && c != '\n' && c != '\r' && c != EOF)
				die_at(r->name, r->line, "field %zu: "
				    "unexpected character after closing quote",
				    r->nf);
		}
		at_start = 0;
		if (c == '\r' && (peekch(r) == '\n' || peekch(r) == EOF))
			c = getch(r);
		if (c == '\n' || c == EOF) {
			if (c == '\n')
				r->line++;
			putch(r, '\0');
			return 1;
		}
		if (c == r->delim) {
			putch(r, '\0');
			begin_field(r);
			at_start = 1;
			continue;
		}
		putch(r, c);
	}
}

static void
skip_bom(struct csv_reader *r)
{
	if (peekch(r) != 0xEF)
		return;
	if (r->ilen - r->ipos >= 3 && r->ibuf[r->ipos + 1] == 0xBB &&
	    r->ibuf[r->ipos + 2] == 0xBF)
		r->ipos += 3;
}

/* Keep the '#' lines at the top of the input. */
static void
read_comments(struct csv_reader *r)
{
	int c;

	for (;;) {
		/* empty lines may separate comment blocks (a CR there is
		 * dropped, so no look-ahead across a refill is needed) */
		while ((c = peekch(r)) == '\n' || c == '\r')
			if (getch(r) == '\n')
				r->line++;
		if (c != '#')
			break;
		r->reclen = 0;
		while ((c = getch(r)) != EOF && c != '\n') {
			if (c == '\0')
				die_at(r->name, r->line, "NUL byte in input");
			putch(r, c);
		}
		if (r->reclen > 0 && r->rec[r->reclen - 1] == '\r')
			r->reclen--;
		putch(r, '\0');
		r->line++;
		r->comments = ereallocarray(r->comments, r->ncomments + 1,
		    sizeof r->comments[0]);
		r->comments[r->ncomments++] = estrdup(r->rec);
		if (c == EOF)
			break;
	}
}

static void
take_names(struct csv_reader *r, int header)
{
	size_t i;
	char num[32];

	r->ncols = r->nf;
	r->names = ecalloc(r->ncols, sizeof r->names[0]);
	for (i = 0; i < r->ncols; i++) {
		if (header)
			r->names[i] = estrdup(r->rec + r->fofs[i]);
		else {
			snprintf(num, sizeof num, "%zu", i + 1);
			r->names[i] = estrdup(num);
		}
	}
}

struct csv_reader *
csv_open_stream(FILE *fp, const char *name, char delim, int header)
{
	struct csv_reader *r = ecalloc(1, sizeof *r);

	r->fp = fp;
	r->name = estrdup(name);
	r->delim = delim;
	r->quoting = delim != '\t';
	r->ibuf = emalloc(IBUFSZ);
	r->line = 1;
	skip_bom(r);
	read_comments(r);
	if (!read_record(r)) {
		if (header)
			die_at(r->name, r->line, "empty input: no header");
		r->names = NULL;
		r->ncols = 0;
		return r;
	}
	take_names(r, header);
	r->pending = !header;
	return r;
}

struct csv_reader *
csv_open(const char *path, char delim, int header)
{
	return csv_open_stream(efopen_read(path), err_name(path), delim,
	    header);
}

int
csv_read(struct csv_reader *r)
{
	if (r->pending) {
		r->pending = 0;
		return 1;
	}
	if (!read_record(r))
		return 0;
	if (r->nf != r->ncols)
		die_at(r->name, r->recline, "expected %zu fields, found %zu",
		    r->ncols, r->nf);
	return 1;
}

size_t
csv_ncols(const struct csv_reader *r)
{
	return r->ncols;
}

const char *
csv_colname(const struct csv_reader *r, size_t i)
{
	return r->names[i];
}

const char *
csv_field(const struct csv_reader *r, size_t i)
{
	return r->rec + r->fofs[i];
}

/* Copy s for a message, cut to n-4 characters with "..." after. */
static const char *
shorten(const char *s, char *buf, size_t n)
{
	size_t len = strlen(s);

	if (len < n)
		return s;
	memcpy(buf, s, n - 4);
	strcpy(buf + n - 4, "...");
	return buf;
}

double
csv_num(const struct csv_reader *r, size_t i)
{
	double v;
	char buf[48];

	if (num_parse(csv_field(r, i), &v) == NUM_BAD)
		die_at(r->name, r->recline, "field %zu (%s): invalid number '%s'",
		    i + 1, r->names[i], shorten(csv_field(r, i), buf, sizeof buf));
	return v;
}

long
csv_line(const struct csv_reader *r)
{
	return r->recline;
}

const char *
csv_name(const struct csv_reader *r)
{
	return r->name;
}

char
csv_delim(const struct csv_reader *r)
{
	return r->delim;
}

long
csv_find(const struct csv_reader *r, const char *spec)
{
	size_t i;
	long found = -1, n;

	for (i = 0; i < r->ncols; i++)
		if (strcmp(r->names[i], spec) == 0) {
			if (found >= 0)
				die_at(r->name, 0, "column '%s' appears more "
				    "than once in header", spec);
			found = (long)i;
		}
	if (found >= 0)
		return found;
	if (num_parse_long(spec, 1, (long)r->ncols, &n) == 0 &&
	    spec[0] != '+' && spec[0] != '-')
		return n - 1;
	return -1;
}

size_t
csv_col(const struct csv_reader *r, const char *spec)
{
	long i = csv_find(r, spec);

	if (i < 0)
		die_at(r->name, 0, "column '%s' not found in header", spec);
	return (size_t)i;
}

size_t
csv_ncomments(const struct csv_reader *r)
{
	return r->ncomments;
}

const char *
csv_comment(const struct csv_reader *r, size_t i)
{
	return r->comments[i];
}

void
csv_close(struct csv_reader *r)
{
	size_t i;

	if (r == NULL)
		return;
	if (r->fp != stdin)
		fclose(r->fp);
	for (i = 0; i < r->ncols; i++)
		free(r->names[i]);
	for (i = 0; i < r->ncomments; i++)
		free(r->comments[i]);
	free(r->names);
	free(r->comments);
	free(r->rec);
	free(r->fofs);
	free(r->ibuf);
	free(r->name);
	free(r);
}

void
csv_writer_init(struct csv_writer *w, FILE *fp, char delim, int digits)
{
	w->fp = fp;
	w->delim = delim;
	w->digits = digits;
	w->nfield = 0;
	w->first_empty = 0;
}

void
csv_put_str(struct csv_writer *w, const char *s)
{
	const char *p;

	if (w->nfield++ > 0)
		putc(w->delim, w->fp);
	else
		w->first_empty = s[0] == '\0';
	if (w->delim == '\t') {
		if (strpbrk(s, "\t\r\n") != NULL)
			die("cannot write a TAB, CR or LF inside a TSV field");
		fputs(s, w->fp);
		return;
	}
	for (p = s; *p != '\0'; p++)
		if (*p == w->delim || *p == '"' || *p == '\r' || *p == '\n')
			break;
	/* a row starting with '#' would read back as a comment */
	if (*p == '\0' && !(w->nfield == 1 && s[0] == '#')) {
		fputs(s, w->fp);
		return;
	}
	putc('"', w->fp);
	for (p = s; *p != '\0'; p++) {
		if (*p == '"')
			putc('"', w->fp);
		putc(*p, w->fp);
	}
	putc('"', w->fp);
}

void
csv_put_num(struct csv_writer *w, double x)
{
	csv_put_nums(w, &x, 1);
}

/* Numbers csv_put_nums formats before each write. */
#define NUMS_CHUNK 32

void
csv_put_nums(struct csv_writer *w, const double *v, size_t n)
{
	/* a field is a delimiter and at most NUM_BUFSZ - 1 characters; the
	 * last one's NUL makes the one more */
	char buf[NUMS_CHUNK * NUM_BUFSZ + 1], *o;
	size_t i, k;

	for (i = 0; i < n; i += k) {
		o = buf;
		for (k = 0; k < NUMS_CHUNK && i + k < n; k++) {
			if (w->nfield++ > 0)
				*o++ = w->delim;
			o = num_put(o, v[i + k], w->digits);
		}
		fwrite(buf, 1, (size_t)(o - buf), w->fp);
	}
}

void
csv_end_row(struct csv_writer *w)
{
	/* a row of one empty field must not become an empty line */
	if (w->nfield == 1 && w->first_empty) {
		if (w->delim == '\t')
			die("cannot write a TSV row of one empty field");
		fputs("\"\"", w->fp);
	}
	putc('\n', w->fp);
	w->nfield = 0;
	w->first_empty = 0;
}

void
csv_put_comments(struct csv_writer *w, const struct csv_reader *r)
{
	size_t i;

	for (i = 0; i < r->ncomments; i++) {
		fputs(r->comments[i], w->fp);
		putc('\n', w->fp);
	}
}

void
csv_put_header(struct csv_writer *w, const struct csv_reader *r)
{
	size_t i;

	for (i = 0; i < r->ncols; i++)
		csv_put_str(w, r->names[i]);
}

void
csv_put_record(struct csv_writer *w, const struct csv_reader *r)
{
	size_t i;

	for (i = 0; i < r->ncols; i++)
		csv_put_str(w, csv_field(r, i));
}

int
csv_parse_delim(const char *arg)
{
	if (strcmp(arg, "\\t") == 0 || strcmp(arg, "tab") == 0)
		return '\t';
	if (strlen(arg) != 1 || arg[0] == '"' || arg[0] == '\r' ||
	    arg[0] == '\n')
		return -1;
	return (unsigned char)arg[0];
}
