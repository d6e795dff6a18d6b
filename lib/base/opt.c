/* opt: short and long command-line options, without getopt. */
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cpu.h"
#include "csv.h"
#include "err.h"
#include "num.h"
#include "opt.h"

#ifndef VERSION
#define VERSION "0.0.0"
#endif

static const char *usage_synopsis = "[options]";

static int long_option(struct opt_state *st, int argc, char **argv,
    const struct opt_long *longopts);
static int short_option(struct opt_state *st, int argc, char **argv,
    const char *shortopts);

void
opt_set_usage(const char *synopsis)
{
	usage_synopsis = synopsis;
}

void
opt_usage(void)
{
	fprintf(stderr, "usage: %s %s\n", err_prog, usage_synopsis);
	exit(2);
}

void
opt_fail(const char *fmt, ...)
{
	va_list ap;

	fprintf(stderr, "%s: ", err_prog);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	opt_usage();
}

void
opt_version(void)
{
	printf("%s %s\n", err_prog, VERSION);
	efclose(stdout, "<stdout>");
	exit(0);
}

static int
long_option(struct opt_state *st, int argc, char **argv,
    const struct opt_long *longopts)
{
	const char *word = argv[st->ind] + 2;
	const char *eq = strchr(word, '=');
	size_t len = eq ? (size_t)(eq - word) : strlen(word);
	const struct opt_long *o;

	st->name = argv[st->ind];
	st->ind++;
	for (o = longopts; o != NULL && o->name != NULL; o++)
		if (strlen(o->name) == len && strncmp(o->name, word, len) == 0)
			break;
	if (o == NULL || o->name == NULL) {
		if (eq != NULL)
			opt_fail("unknown option '--%.*s'", (int)len, word);
		opt_fail("unknown option '%s'", st->name);
	}
	st->arg = NULL;
	if (o->has_arg == OPT_NOARG) {
		if (eq != NULL)
			opt_fail("option '--%s' takes no argument", o->name);
	} else if (eq != NULL) {
		st->arg = eq + 1;
	} else if (st->ind < argc) {
		st->arg = argv[st->ind++];
	} else {
		opt_fail("option '--%s' needs an argument", o->name);
	}
	return o->val;
}

static int
short_option(struct opt_state *st, int argc, char **argv,
    const char *shortopts)
{
	const char *word = argv[st->ind];
	char c = word[st->pos];
	const char *spec = c == ':' ? NULL : strchr(shortopts, c);

	st->shortname[0] = '-';
	st->shortname[1] = c;
	st->shortname[2] = '\0';
	st->name = st->shortname;
	st->arg = NULL;
	if (c == 'V')		/* every tool's -V, beside its --version */
		opt_version();
	if (spec == NULL || c == ' ')
		opt_fail("unknown option '-%c'", c);
	st->pos++;
	if (spec[1] == ':') {
		if (word[st->pos] != '\0')
			st->arg = word + st->pos;
		else if (st->ind + 1 < argc)
			st->arg = argv[++st->ind];
		else
			opt_fail("option '-%c' needs an argument", c);
		st->ind++;
		st->pos = 0;
	} else if (word[st->pos] == '\0') {
		st->ind++;
		st->pos = 0;
	}
	return (unsigned char)c;
}

int
opt_next(struct opt_state *st, int argc, char **argv, const char *shortopts,
    const struct opt_long *longopts)
{
	const char *word;

	if (st->pos > 0)
		return short_option(st, argc, argv, shortopts);
	if (st->ind >= argc)
		return -1;
	word = argv[st->ind];
	if (word[0] != '-' || word[1] == '\0')
		return -1;
	if (word[1] == '-') {
		if (word[2] == '\0') {
			st->ind++;
			return -1;
		}
		return long_option(st, argc, argv, longopts);
	}
	st->pos = 1;
	return short_option(st, argc, argv, shortopts);
}

long
opt_long_arg(const char *name, const char *arg, long min, long max)
{
	long v;

	if (num_parse_long(arg, min, max, &v) != 0)
		opt_fail("option '%s': '%s' is not an integer from %ld to %ld",
		    name, arg, min, max);
	return v;
}

int
opt_threads_arg(const char *name, const char *arg)
{
	return cpu_clamp_threads(opt_long_arg(name, arg, 1, LONG_MAX));
}

double
opt_num_arg(const char *name, const char *arg, double min, double max)
{
	double v;
	char lo[NUM_BUFSZ], hi[NUM_BUFSZ];

	if (num_parse(arg, &v) != NUM_OK || v < min || v > max)
		opt_fail("option '%s': '%s' is not a number from %s to %s",
		    name, arg, num_format(lo, min, 0), num_format(hi, max, 0));
	return v;
}

char
opt_delim_arg(const char *name, const char *arg)
{
	int c = csv_parse_delim(arg);

	if (c < 0)
		opt_fail("option '%s': '%s' is not a single-character "
		    "delimiter", name, arg);
	return (char)c;
}
