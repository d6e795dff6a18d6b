/* fuzz-csv: the CSV/TSV reader, its messages, and writer-reader round trips. */
#define _GNU_SOURCE
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "harness.h"
#include "num.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Every record read, each as its fields joined by NUL, in one buffer. */
struct table {
	char *text;
	size_t len, cap, nrec, ncols;
	int died;
};

struct job {
	const char *name;
	char delim;
	int header;
	struct table *t;
	FILE *out;		/* the writer's output (a memory stream) */
};

static const char delims[] = { ',', ';', '\t', '|' };

static void
append(struct table *t, const char *s)
{
	size_t n = strlen(s) + 1;

	while (t->len + n > t->cap) {
		t->cap = t->cap ? 2 * t->cap : 4096;
		if ((t->text = realloc(t->text, t->cap)) == NULL)
			abort();
	}
	memcpy(t->text + t->len, s, n);
	t->len += n;
}

/* Read the whole input, touching every accessor the tools use. */
static void
read_all(void *arg)
{
	struct job *j = arg;
	struct csv_reader *r = csv_open(j->name, j->delim, j->header);
	size_t i;
	double v;

	j->t->ncols = csv_ncols(r);
	for (i = 0; i < csv_ncols(r); i++)
		append(j->t, csv_colname(r, i));
	for (i = 0; i < csv_ncomments(r); i++)
		(void)strlen(csv_comment(r, i));
	while (csv_read(r)) {
		j->t->nrec++;
		for (i = 0; i < csv_ncols(r); i++) {
			append(j->t, csv_field(r, i));
			if (num_parse(csv_field(r, i), &v) != NUM_BAD)
				(void)csv_num(r, i);
		}
		if (csv_line(r) < 1)
			fz_fail("line number %ld", csv_line(r));
	}
	if (csv_ncols(r) > 0) {
		(void)csv_find(r, csv_colname(r, 0));
		(void)csv_find(r, "1");
	}
	csv_close(r);
}

/* Write t back out as the writer does for a tool's output. */
static void
write_all(void *arg)
{
	struct job *j = arg;
	struct table *t = j->t;
	struct csv_writer w;
	const char *p = t->text;
	size_t i, k;

	csv_writer_init(&w, j->out, j->delim, 0);
	if (!j->header)		/* the names "1", "2" ... are not written */
		for (i = 0; i < t->ncols; i++)
			p += strlen(p) + 1;
	for (k = j->header ? 0 : 1; k <= t->nrec; k++) {
		for (i = 0; i < t->ncols; i++, p += strlen(p) + 1)
			csv_put_str(&w, p);
		csv_end_row(&w);
	}
}

/*
 * A table the writer cannot give back unchanged by design: a first
 * written field starting with a BOM, or in TSV (no quoting) with '#'
 * (read back as a BOM, a comment).  (A lone empty TSV field is refused
 * by the writer.)
 */
static int
lossy(const struct table *t, int header, int tsv)
{
	const char *p = t->text, *end = t->text + t->len;
	size_t i;

	if (!header)
		for (i = 0; i < t->ncols; i++)
			p += strlen(p) + 1;
	return p < end && ((*p == '#' && tsv) ||
	    (unsigned char)*p == 0xEF);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct table t = { 0 }, u = { 0 };
	struct job j;
	char *out = NULL;
	size_t outlen = 0;
	int bad;

	if (size < 1)
		return 0;
	j.delim = delims[data[0] & 3];
	j.header = !(data[0] & 4);
	j.name = "fuzz.csv";
	j.t = &t;
	fz_file(NULL, NULL, 0);
	fz_file("fuzz.csv", data + 1, size - 1);
	if (fz_try(read_all, &j) || t.nrec + j.header == 0 ||
	    lossy(&t, j.header, j.delim == '\t'))
		goto done;
	if ((j.out = open_memstream(&out, &outlen)) == NULL)
		abort();
	bad = fz_try(write_all, &j);	/* TSV: a TAB, newline, lone empty field */
	fclose(j.out);
	if (bad)
		goto done;
	fz_file(NULL, NULL, 0);
	fz_file("again.csv", out, outlen);
	j.name = "again.csv";
	j.t = &u;
	if (fz_try(read_all, &j))
		fz_fail("the reader refuses what the writer wrote");
	if (u.ncols != t.ncols || u.nrec != t.nrec || u.len != t.len ||
	    memcmp(u.text, t.text, t.len) != 0)
		fz_fail("round trip changed the table (%zu x %zu -> %zu x %zu)",
		    t.nrec, t.ncols, u.nrec, u.ncols);
done:
	free(out);
	free(t.text);
	free(u.text);
	return 0;
}
