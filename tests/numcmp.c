/* numcmp: compare two tables field by field, numbers within a tolerance. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "err.h"
#include "num.h"

/*
 * usage: numcmp [rel=R] [abs=A] expected actual
 * Both files are read as headerless CSV (or TSV when a line holds a TAB
 * and no comma).  Fields that are numbers in both must satisfy
 * |a - e| <= abs + rel * |e|; other fields must be equal.  Prints the
 * first difference and exits 1.
 */
int
main(int argc, char **argv)
{
	double rel = 0, tol_abs = 0, a, b;
	struct csv_reader *re, *ra;
	int i, ok;
	size_t f;

	err_init("numcmp");
	for (i = 1; i < argc - 2; i++) {
		if (strncmp(argv[i], "rel=", 4) == 0)
			rel = atof(argv[i] + 4);
		else if (strncmp(argv[i], "abs=", 4) == 0)
			tol_abs = atof(argv[i] + 4);
		else
			die("usage: numcmp [rel=R] [abs=A] expected actual");
	}
	if (argc < 3)
		die("usage: numcmp [rel=R] [abs=A] expected actual");
	re = csv_open(argv[argc - 2], ',', 0);
	ra = csv_open(argv[argc - 1], ',', 0);
	for (;;) {
		int ge = csv_read(re), ga = csv_read(ra);

		if (!ge && !ga)
			break;
		if (ge != ga)
			die("%s has %s rows", argv[argc - 1], ge ? "fewer" : "more");
		for (f = 0; f < csv_ncols(re); f++) {
			const char *x = csv_field(re, f), *y = csv_field(ra, f);

			if (strcmp(x, y) == 0)
				continue;
			ok = num_parse(x, &a) == NUM_OK &&
			    num_parse(y, &b) == NUM_OK &&
			    fabs(a - b) <= tol_abs + rel * fabs(a);
			if (!ok)
				die("line %ld field %zu: expected '%s', got '%s'",
				    csv_line(ra), f + 1, x, y);
		}
	}
	csv_close(re);
	csv_close(ra);
	return 0;
}
