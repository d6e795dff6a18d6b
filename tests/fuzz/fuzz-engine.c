/* fuzz-engine: the engine-definition reader (conf + engine + curve files). */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "engine.h"
#include "harness.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/*
 * The input is the engine file, optionally followed by a line "%%" and
 * the CSV served for every curve file it names (drag, full load).
 */
static void
load(void *arg)
{
	struct eng *e = eng_load(arg);
	double n;
	int k;

	for (k = 0; k < ENG_NKEYS; k++)
		if (e->set[k] && (eng_keys[k].type == ENG_NUM ||
		    eng_keys[k].type == ENG_INT) &&
		    !(e->num[k] >= eng_keys[k].min &&
		    e->num[k] <= eng_keys[k].max))
			fz_fail("%s accepted out of range", eng_keys[k].key);
	if (!(e->vd_m3 > 0) || !isfinite(e->vd_m3))
		fz_fail("swept volume %g accepted", e->vd_m3);
	for (n = 0; n <= 3000; n += 500) {
		(void)eng_fmep_mpa(e, n);
		(void)eng_friction_kw(e, n);
		(void)eng_full_load_kw(e, n);
	}
	eng_free(e);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	const uint8_t *sep = NULL;
	size_t i, nconf = size;

	for (i = 0; i + 4 <= size; i++)
		if (memcmp(data + i, "\n%%\n", 4) == 0) {
			sep = data + i;
			nconf = i + 1;
			break;
		}
	fz_file(NULL, NULL, 0);
	fz_file("engine.conf", data, nconf);
	if (sep != NULL)
		fz_file("*", sep + 4, size - nconf - 3);
	(void)fz_try(load, "fuzz/engine.conf");
	return 0;
}
