/* cpu: the online processor count (Linux files, read with ISO C). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cpu.h"

static int count_ranges(FILE *fp);
static int count_processors(FILE *fp);

/* "0-3,6\n" -> 5; 0 on anything unexpected. */
static int
count_ranges(FILE *fp)
{
	char buf[4096], *p, *end;
	long lo, hi, n = 0;

	if (fgets(buf, sizeof buf, fp) == NULL)
		return 0;
	for (p = buf; *p != '\0' && *p != '\n'; p = end) {
		lo = strtol(p, &end, 10);
		if (end == p || lo < 0)
			return 0;
		hi = lo;
		if (*end == '-') {
			p = end + 1;
			hi = strtol(p, &end, 10);
			if (end == p || hi < lo)
				return 0;
		}
		n += hi - lo + 1;
		if (n > 1 << 20)
			return 0;
		if (*end == ',')
			end++;
		else if (*end != '\0' && *end != '\n')
			return 0;
	}
	return (int)n;
}

static int
count_processors(FILE *fp)
{
	char buf[512];
	int n = 0;

	while (fgets(buf, sizeof buf, fp) != NULL)
		if (strncmp(buf, "processor", 9) == 0 &&
		    strchr(" \t:", buf[9]) != NULL)
			n++;
	return n;
}

int
cpu_online(void)
{
	static int cached = -1;
	FILE *fp;
	int n = 0;

	if (cached >= 0)
		return cached;
	if ((fp = fopen("/sys/devices/system/cpu/online", "r")) != NULL) {
		n = count_ranges(fp);
		fclose(fp);
	}
	if (n == 0 && (fp = fopen("/proc/cpuinfo", "r")) != NULL) {
		n = count_processors(fp);
		fclose(fp);
	}
	return cached = n;
}

int
cpu_clamp_threads(long n)
{
	long max = cpu_online() > 0 && cpu_online() < CPU_MAX_THREADS ?
	    cpu_online() : CPU_MAX_THREADS;

	return (int)(n < 1 ? 1 : n > max ? max : n);
}
