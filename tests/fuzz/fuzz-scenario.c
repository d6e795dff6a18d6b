/* fuzz-scenario: the transient-scenario reader of mvem-sim (lib/mvem/mvemscn.c). */
#include <stdint.h>
#include <stdio.h>

#include "csv.h"
#include "harness.h"
#include "mvem.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
size_t fz_scenario_read(enum mvem_load load, struct csv_reader *r,
    double *t_last);

static enum mvem_load mode;

static void
run(void *arg)
{
	struct csv_reader *r = csv_open(arg, ',', 1);
	double t;

	(void)fz_scenario_read(mode, r, &t);
	csv_close(r);
}

/* The first byte picks the load mode (dyno torque or power, propeller,
 * generator), the rest is the scenario table. */
int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static const enum mvem_load modes[] = { MVEM_LOAD_TORQUE,
		MVEM_LOAD_POWER, MVEM_LOAD_PROPELLER, MVEM_LOAD_GENERATOR };

	if (size < 1)
		return 0;
	mode = modes[data[0] & 3];
	fz_file(NULL, NULL, 0);
	fz_file("scenario.csv", data + 1, size - 1);
	(void)fz_try(run, "scenario.csv");
	return 0;
}
