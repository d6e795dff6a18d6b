/* test-csv: the reader (quoting, CRLF, BOM, comments) and the writer. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "num.h"
#include "unit.h"

static struct csv_reader *
from_text(const char *text, size_t len, char delim, int header)
{
	FILE *fp = tmpfile();

	fwrite(text, 1, len, fp);
	rewind(fp);
	return csv_open_stream(fp, "t.csv", delim, header);
}

#define FROM(s, d, h) from_text((s), sizeof(s) - 1, (d), (h))

static void
test_reader(void)
{
	struct csv_reader *r;

	r = FROM("\xEF\xBB\xBF# provenance\r\n#second\nn_rpm,\"pe, kw\"\r\n"
	    "1,\"a \"\"q\"\" b\"\r\n\n2,\"multi\nline\"\n3,", ',', 1);
	CHECK(csv_ncomments(r) == 2, "two comment lines kept");
	CHECK_STR(csv_comment(r, 0), "# provenance", "BOM and CR stripped");
	CHECK(csv_ncols(r) == 2, "header columns");
	CHECK_STR(csv_colname(r, 1), "pe, kw", "quoted header name");
	CHECK(csv_read(r) == 1, "first record");
	CHECK_STR(csv_field(r, 1), "a \"q\" b", "doubled quotes");
	CHECK(csv_line(r) == 4, "line of first record");
	CHECK(csv_read(r) == 1, "empty line skipped");
	CHECK_STR(csv_field(r, 1), "multi\nline", "newline inside quotes");
	CHECK(csv_line(r) == 6, "record line counts the empty line");
	CHECK(csv_read(r) == 1, "last record without newline");
	CHECK_STR(csv_field(r, 1), "", "empty last field");
	CHECK(csv_line(r) == 8, "line after a multi-line record");
	CHECK(csv_read(r) == 0, "end of input");
	CHECK(csv_find(r, "n_rpm") == 0, "find by name");
	CHECK(csv_find(r, "2") == 1, "find by number");
	CHECK(csv_find(r, "3") == -1 && csv_find(r, "0") == -1,
	    "number out of range");
	CHECK(csv_find(r, "N_RPM") == -1, "names are case-sensitive");
	csv_close(r);

	r = FROM("a\tb\n\"x\ty\n", '\t', 1);
	CHECK(csv_read(r) == 1 && strcmp(csv_field(r, 0), "\"x") == 0,
	    "TSV: quotes are data");
	csv_close(r);

	r = FROM("5,6,7\n8,9,10\n", ',', 0);
	CHECK(csv_ncols(r) == 3 && strcmp(csv_colname(r, 2), "3") == 0,
	    "headerless: numbered columns");
	CHECK(csv_read(r) == 1 && strcmp(csv_field(r, 0), "5") == 0,
	    "headerless: first record returned");
	CHECK(csv_read(r) == 1 && csv_num(r, 2) == 10, "headerless: second");
	CHECK(csv_read(r) == 0, "headerless: end");
	csv_close(r);
}

static void
test_long_line(void)
{
	size_t n = 1 << 20, i;
	char *s = malloc(n + 16);
	struct csv_reader *r;

	strcpy(s, "x\n");
	for (i = 2; i < n + 2; i++)
		s[i] = 'a';
	strcpy(s + n + 2, "\n");
	r = from_text(s, n + 3, ',', 1);
	CHECK(csv_read(r) == 1 && strlen(csv_field(r, 0)) == n,
	    "a 1 MiB field is read whole");
	csv_close(r);
	free(s);
}

static void
test_writer(void)
{
	FILE *fp = tmpfile();
	struct csv_writer w;
	struct csv_reader *r;
	static const char want[] = "plain,\"a,b\",\"say \"\"hi\"\"\",NaN\n";
	char buf[256];
	size_t len;
	double x[] = { 0.1, 1.0 / 3, 0.1 + 0.2, 1e-310, -2.5e100, 647 };
	int i, ok = 1;

	csv_writer_init(&w, fp, ',', 0);
	csv_put_str(&w, "plain");
	csv_put_str(&w, "a,b");
	csv_put_str(&w, "say \"hi\"");
	csv_put_num(&w, NUM_NAN);
	csv_end_row(&w);
	rewind(fp);
	len = fread(buf, 1, sizeof buf - 1, fp);
	buf[len] = '\0';
	CHECK(strncmp(buf, want, strlen(want)) == 0, "quotes only when needed");
	fclose(fp);
	fp = tmpfile();
	csv_writer_init(&w, fp, ',', 0);
	for (i = 0; i < 6; i++)
		csv_put_str(&w, "c");
	csv_end_row(&w);
	for (i = 0; i < 6; i++)
		csv_put_num(&w, x[i]);
	csv_end_row(&w);
	rewind(fp);
	r = csv_open_stream(fp, "w.csv", ',', 1);
	CHECK(csv_read(r) == 1, "written rows read back");
	for (i = 0; i < 6; i++)
		ok &= csv_num(r, (size_t)i) == x[i];
	CHECK(ok, "numbers round-trip exactly through write and read");
	CHECK(isnan(csv_num(r, 0) - csv_num(r, 0)) == 0, "no NaN read");
	csv_close(r);
	CHECK(csv_parse_delim("\\t") == '\t' && csv_parse_delim("tab") == '\t'
	    && csv_parse_delim(";") == ';' && csv_parse_delim("ab") == -1 &&
	    csv_parse_delim("\"") == -1, "delimiter arguments");
}

/* A one-column table with an empty value must not lose that row. */
static void
test_lone_empty_field(void)
{
	static const char *const col[] = { "name", "", "x" };
	FILE *fp = tmpfile();
	struct csv_writer w;
	struct csv_reader *r;
	char buf[64];
	size_t i, len;
	int n = 0, empty = 0;

	csv_writer_init(&w, fp, ',', 0);
	for (i = 0; i < 3; i++) {
		csv_put_str(&w, col[i]);
		csv_end_row(&w);
	}
	rewind(fp);
	len = fread(buf, 1, sizeof buf - 1, fp);
	buf[len] = '\0';
	CHECK_STR(buf, "name\n\"\"\nx\n", "a lone empty field is written as \"\"");
	rewind(fp);
	r = csv_open_stream(fp, "e.csv", ',', 1);
	while (csv_read(r)) {
		n++;
		empty += csv_field(r, 0)[0] == '\0';
	}
	csv_close(r);
	CHECK(n == 2 && empty == 1, "the empty row reads back as a record");
}

int
main(void)
{
	test_reader();
	test_long_line();
	test_writer();
	test_lone_empty_field();
	return unit_done();
}
