/* vecto: the EU VECTO simulator's engine files read as house tables. */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "err.h"
#include "num.h"
#include "vecto.h"

#define VECTO_NCOL	3

static const char *const vecto_cols[2] = {
	"n_rpm,torque_nm,fuel_g_h",
	"n_rpm,torque_max_nm,torque_drag_nm"
};

static int read_line(FILE *fp, char **buf, size_t *cap);
static size_t split(char *s, char **f, size_t max);
static void convert(FILE *in, const char *name, enum vecto_kind kind,
    FILE *out);

int
vecto_kind_of(const char *path, enum vecto_kind *kind)
{
	const char *dot = path != NULL ? strrchr(path, '.') : NULL;
	char ext[6];
	size_t i;

	if (dot == NULL || strlen(dot) != 5)
		return 0;
	for (i = 0; i < 5; i++)
		ext[i] = (char)tolower((unsigned char)dot[i]);
	ext[5] = '\0';
	if (strcmp(ext, ".vmap") == 0)
		*kind = VECTO_MAP;
	else if (strcmp(ext, ".vfld") == 0)
		*kind = VECTO_FLD;
	else
		return 0;
	return 1;
}

/* One line without its LF or CR into *buf; 0 at the end of input. */
static int
read_line(FILE *fp, char **buf, size_t *cap)
{
	size_t n = 0;
	int c;

	while ((c = getc(fp)) != EOF && c != '\n') {
		if (c == '\0')
			return -1;
		if (n + 2 > *cap) {
			*cap = *cap ? 2 * *cap : 256;
			*buf = erealloc(*buf, *cap);
		}
		(*buf)[n++] = (char)c;
	}
	if (n + 1 > *cap) {
		*cap = *cap ? 2 * *cap : 256;
		*buf = erealloc(*buf, *cap);
	}
	if (n > 0 && (*buf)[n - 1] == '\r')
		n--;
	(*buf)[n] = '\0';
	return c != EOF || n > 0;
}

/*
 * Split s at commas in place, keeping the first max fields in f; the
 * number of fields before the empty trailing ones.
 */
static size_t
split(char *s, char **f, size_t max)
{
	size_t n = 0, full = 0;
	char *p;

	for (;;) {
		if (n < max)
			f[n] = s;
		p = strchr(s, ',');
		if (p != NULL)
			*p = '\0';
		n++;
		if (s[0] != '\0')
			full = n;
		if (p == NULL)
			break;
		s = p + 1;
	}
	return full;
}

/* The VECTO text of in as a house CSV on out. */
static void
convert(FILE *in, const char *name, enum vecto_kind kind, FILE *out)
{
	char *buf = NULL, *f[VECTO_NCOL], *s;
	size_t cap = 0, n, i;
	long line = 0;
	int st, data = 0;
	double v;

	while ((st = read_line(in, &buf, &cap)) != 0) {
		line++;
		if (st < 0)
			die_at(name, line, "NUL byte in input");
		s = buf;
		if (line == 1 && (unsigned char)s[0] == 0xEF &&
		    (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF)
			s += 3;
		if (s[0] == 'c' || s[0] == 'C') {
			fprintf(out, "# %s\n", s[1] == ' ' ? s + 2 : s + 1);
			continue;
		}
		if (strspn(s, " \t,") == strlen(s)) {
			putc('\n', out);	/* keeps the line numbers */
			continue;
		}
		n = split(s, f, VECTO_NCOL);
		if (!data && num_parse(f[0], &v) != NUM_OK) {
			data = 1;	/* a header line: the house names instead */
			fprintf(out, "%s\n", vecto_cols[kind]);
			continue;
		}
		if (!data)
			fprintf(out, "%s\n", vecto_cols[kind]);
		data = 1;
		if (n < VECTO_NCOL)
			die_at(name, line, "expected %d fields, found %zu",
			    VECTO_NCOL, n);
		for (i = 0; i < VECTO_NCOL; i++) {
			if (num_parse(f[i], &v) != NUM_OK)
				die_at(name, line, "field %zu: invalid number "
				    "'%s'", i + 1, f[i]);
			fprintf(out, "%s%s", i ? "," : "", f[i]);
		}
		putc('\n', out);
	}
	if (ferror(in))
		die("%s: read error:", name);
	if (!data)
		die_at(name, 0, "no data rows");
	free(buf);
}

struct csv_reader *
vecto_open(const char *path, enum vecto_kind kind)
{
	int std = path == NULL || strcmp(path, "-") == 0;
	const char *name = std ? "<stdin>" : path;
	FILE *in = std ? stdin : fopen(path, "rb"), *tmp;

	if (in == NULL)
		die("cannot open %s:", path);
	if ((tmp = tmpfile()) == NULL)
		die("cannot create a temporary file:");
	convert(in, name, kind, tmp);
	if (!std)
		fclose(in);
	if (fflush(tmp) != 0 || fseek(tmp, 0, SEEK_SET) != 0)
		die("write error on a temporary file:");
	return csv_open_stream(tmp, name, ',', 1);
}
