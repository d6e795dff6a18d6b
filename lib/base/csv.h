/* csv: streaming CSV (RFC 4180) and TSV reader and writer. */
#ifndef CSV_H
#define CSV_H

#include <stddef.h>
#include <stdio.h>

/*
 * The reader holds one record at a time, of any length.  It accepts LF
 * or CRLF line ends, a missing final newline and a UTF-8 byte-order
 * mark, skips empty lines, and skips lines starting with '#' before the
 * header (they are kept, see csv_comment).  With ',' or another
 * delimiter it follows RFC 4180 quoting ("a,b" and "" for a quote); with
 * TAB it reads IANA text/tab-separated-values, where quotes are data.
 * Every record must have the header's number of fields.  Any malformed
 * input ends the program through die_at() naming file and line; a record
 * spanning lines is reported at the line where it starts.
 */
struct csv_reader;

/*
 * Open path ("-" or NULL: stdin) and, when header is nonzero, read the
 * comment lines and the header.  Without a header, columns are named
 * "1", "2", ... after the first record.  Dies when the file cannot be
 * opened, or on an empty input when a header is required.
 */
struct csv_reader *csv_open(const char *path, char delim, int header);

/* As csv_open on an open stream; name is used in messages. */
struct csv_reader *csv_open_stream(FILE *fp, const char *name, char delim,
    int header);

/* Read the next record: 1 when one was read, 0 at the end of input. */
int csv_read(struct csv_reader *r);

/* Number of columns (from the header, or the first record). */
size_t csv_ncols(const struct csv_reader *r);

/* Name of column i (0-based). */
const char *csv_colname(const struct csv_reader *r, size_t i);

/* Field i (0-based) of the current record, NUL-terminated. */
const char *csv_field(const struct csv_reader *r, size_t i);

/* Field i parsed as a number: NaN when missing; dies on a bad number
 * with "FILE:LINE: field N (name): invalid number 'text'". */
double csv_num(const struct csv_reader *r, size_t i);

/* Physical line where the current record starts (1-based, counting the
 * header and comments). */
long csv_line(const struct csv_reader *r);

/* The input's name in messages ("<stdin>" or the path). */
const char *csv_name(const struct csv_reader *r);

/* The delimiter of this input. */
char csv_delim(const struct csv_reader *r);

/*
 * Find a column by exact, case-sensitive name, or else by 1-based
 * number; return its 0-based index or -1 when there is none.  A name
 * that appears more than once in the header is an error (die).
 */
long csv_find(const struct csv_reader *r, const char *spec);

/* As csv_find, dying with "FILE: column 'x' not found in header". */
size_t csv_col(const struct csv_reader *r, const char *spec);

/* The comment lines read before the header, each without its newline. */
size_t csv_ncomments(const struct csv_reader *r);
const char *csv_comment(const struct csv_reader *r, size_t i);

/* Close the input (not stdin) and free the reader; NULL is a no-op. */
void csv_close(struct csv_reader *r);

/*
 * Writer: fields are written as they come and a row ends with LF.  CSV
 * fields are quoted only when they hold the delimiter, a quote, CR or
 * LF, or start a row with '#' (which would read as a comment), or are
 * the lone empty field of a row (an empty line would be skipped on
 * reading, so it is written as "").  A TSV field holding TAB, CR or LF,
 * or a TSV row of one empty field, is an error (die), since TSV has no
 * quoting.  Numbers go through num_format with `digits`.
 */
struct csv_writer {
	FILE *fp;
	char delim;
	int digits;	/* 0: round-trip; else significant digits */
	size_t nfield;	/* fields written in the current row */
	int first_empty;	/* the row's first field was an empty string */
};

void csv_writer_init(struct csv_writer *w, FILE *fp, char delim, int digits);
void csv_put_str(struct csv_writer *w, const char *s);
void csv_put_num(struct csv_writer *w, double x);

/* The n numbers v[0..n) as n fields (csv_put_num each), in one write. */
void csv_put_nums(struct csv_writer *w, const double *v, size_t n);
void csv_end_row(struct csv_writer *w);

/* Write every column name of r, then the comment lines of r (before). */
void csv_put_comments(struct csv_writer *w, const struct csv_reader *r);
void csv_put_header(struct csv_writer *w, const struct csv_reader *r);

/* Write every field of r's current record (pass-through). */
void csv_put_record(struct csv_writer *w, const struct csv_reader *r);

/*
 * Parse a delimiter option argument: one character, or "\t" or "tab".
 * Return the character, or -1 when arg is not a valid delimiter (a quote,
 * CR, LF or NUL are not).
 */
int csv_parse_delim(const char *arg);

#endif
