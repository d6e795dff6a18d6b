/* test-table: gridded tables: reading, bilinear lookup, clamping. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "table.h"
#include "unit.h"

static const char *path = "/tmp/mvem-test-table.csv";

static void
write_file(const char *text)
{
	FILE *fp = fopen(path, "w");

	fputs(text, fp);
	fclose(fp);
}

int
main(void)
{
	struct table *t;

	write_file("# comment\nphi,800,1000,1500\n0.2,0.40,0.42,0.44\n"
	    "0.4,0.44,0.46,0.48\n0.6,0.42,0.45,0.47\n");
	t = table_load(path, 0, 1);
	CHECK(t->nx == 3 && t->ny == 3, "load: 3 x 3");
	CHECK_STR(t->xname, "phi", "load: row-axis name");
	CHECK(t->y[2] == 1500 && t->x[1] == 0.4, "load: axes");
	CHECK_NEAR(table_lookup(t, 0.4, 1000), 0.46, 1e-15, "lookup: node");
	CHECK_NEAR(table_lookup(t, 0.3, 900), (0.40 + 0.42 + 0.44 + 0.46) / 4,
	    1e-15, "lookup: cell centre is the mean of its corners");
	/* x 0.5 (half way), y 1250 (half way between 1000 and 1500) */
	CHECK_NEAR(table_lookup(t, 0.5, 1250),
	    (0.46 + 0.48 + 0.45 + 0.47) / 4, 1e-15, "lookup: second cell");
	CHECK_NEAR(table_lookup(t, 0.05, 500), 0.40, 1e-15,
	    "lookup: clamped below both axes");
	CHECK_NEAR(table_lookup(t, 2, 3000), 0.47, 1e-15,
	    "lookup: clamped above both axes");
	CHECK_NEAR(table_lookup(t, 0.4, 3000), 0.48, 1e-15,
	    "lookup: clamped in one axis");
	CHECK_NEAR(table_lookup(t, 0.2 + 1e-12, 800), 0.40, 1e-10,
	    "lookup: continuous at the edge");
	table_free(t);
	remove(path);
	return unit_done();
}
