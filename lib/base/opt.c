/* opt: short and long command-line options, without getopt. */
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cpu.h"
#include "csv.h"
#include "err.h"
#include "num.h"
#include "opt.h"
#include "progress.h"
#include "rng.h"

#ifndef VERSION
#define VERSION "0.0.0"
#endif

/* The common options' long names; all but help and version are a tool's
 * only where their letter is in its shortopts. */
static const struct opt_long common_long[] = {
	{ "help", OPT_NOARG, 'h' }, { "version", OPT_NOARG, 'V' },
	{ "tsv", OPT_NOARG, 't' }, { "delimiter", OPT_ARG, 'd' },
	{ "no-header", OPT_NOARG, 'H' }, { "precision", OPT_ARG, 'p' },
	{ "threads", OPT_ARG, 'j' }, { "seed", OPT_ARG, 's' },
	{ "engine", OPT_ARG, 'e' }, { "model", OPT_ARG, 'm' },
	{ NULL, 0, 0 }
};

static const char *usage_synopsis = "[options]";
static const char *help_text = "";

static const struct opt_long *find_long(const char *word, size_t len,
    const struct opt_long *longopts, const char *shortopts);
static int long_option(struct opt_state *st, int argc, char **argv,
    const char *shortopts, const struct opt_long *longopts);
static int short_option(struct opt_state *st, int argc, char **argv,
    const char *shortopts);

void
opt_start(struct opt_state *st, struct opt_common *c, const char *prog,
    const char *synopsis, const char *help)
{
	static const struct opt_state start = { 1, NULL, NULL, 0, "" };

	err_init(prog);
	usage_synopsis = synopsis;
	help_text = help;
	*st = start;
	c->delim = ',';
	c->header = 1;
	c->digits = 0;
	c->threads = 1;
	c->seed = RNG_DEFAULT_SEED;
	c->progress = PROGRESS_AUTO;
	c->engine = NULL;
	c->model = NULL;
}

static void
put_usage(void)
{
	fprintf(stderr, "usage: %s %s\n", err_prog, usage_synopsis);
}

void
opt_usage(void)
{
	put_usage();
	exit(2);
}

/* die()'s cleanup while a die is a usage error; it ends as die does,
 * with _Exit, so it runs at option time, before any cleanup of a file. */
static void
usage_after_die(void)
{
	put_usage();
	fflush(NULL);
	_Exit(2);
}

void
opt_die_is_usage(int on)
{
	if (on)
		err_atexit(usage_after_die);
	else
		err_atexit_remove(usage_after_die);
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

/* The long option word[0 .. len) of the tool's, or of the common ones
 * it takes; NULL if neither. */
static const struct opt_long *
find_long(const char *word, size_t len, const struct opt_long *longopts,
    const char *shortopts)
{
	const struct opt_long *o;

	for (o = longopts; o != NULL && o->name != NULL; o++)
		if (strlen(o->name) == len && strncmp(o->name, word, len) == 0)
			return o;
	for (o = common_long; o->name != NULL; o++)
		if (strlen(o->name) == len && strncmp(o->name, word, len) == 0)
			return o->val == 'h' || o->val == 'V' ||
			    strchr(shortopts, o->val) != NULL ? o : NULL;
	return NULL;
}

static int
long_option(struct opt_state *st, int argc, char **argv,
    const char *shortopts, const struct opt_long *longopts)
{
	const char *word = argv[st->ind] + 2;
	const char *eq = strchr(word, '=');
	size_t len = eq ? (size_t)(eq - word) : strlen(word);
	const struct opt_long *o = find_long(word, len, longopts, shortopts);

	st->name = argv[st->ind];
	st->ind++;
	if (eq != NULL && len + 3 <= sizeof st->namebuf) {
		snprintf(st->namebuf, sizeof st->namebuf, "--%.*s", (int)len,
		    word);
		st->name = st->namebuf;
	}
	if (o == NULL) {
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
	const char *spec = c == ':' ? NULL : c == 'h' ? "h" :	/* every tool's */
	    strchr(shortopts, c);

	st->namebuf[0] = '-';
	st->namebuf[1] = c;
	st->namebuf[2] = '\0';
	st->name = st->namebuf;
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
		return long_option(st, argc, argv, shortopts, longopts);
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

	if (num_parse(arg, &v) != NUM_OK || v < min || v > max) {
		if (isinf(min) && isinf(max))
			opt_fail("option '%s': '%s' is not a finite number",
			    name, arg);
		opt_fail("option '%s': '%s' is not a number from %s to %s",
		    name, arg, num_format(lo, min, 0), num_format(hi, max, 0));
	}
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

void
opt_common(struct opt_common *c, int val, const struct opt_state *st)
{
	switch (val) {
	case 'h':
		printf("usage: %s %s\n\n", err_prog, usage_synopsis);
		fputs(help_text, stdout);
		efclose(stdout, "<stdout>");
		exit(0);
	case 'V': opt_version();
	case 't': c->delim = '\t'; break;
	case 'd': c->delim = opt_delim_arg(st->name, st->arg); break;
	case 'H': c->header = 0; break;
	case 'p': c->digits = (int)opt_long_arg(st->name, st->arg, 1, 17);
		break;
	case 'j': c->threads = opt_threads_arg(st->name, st->arg); break;
	case 's': c->seed = (uint64_t)opt_long_arg(st->name, st->arg, 0,
	    0x7fffffffffffffffL); break;
	case 'e': c->engine = st->arg; break;
	case 'm': c->model = st->arg; break;
	case OPT_PROGRESS: c->progress = PROGRESS_ON; break;
	case OPT_NO_PROGRESS: c->progress = PROGRESS_OFF; break;
	default: die("opt_common: option value %d is the tool's own", val);
	}
}

const char *
opt_input(const struct opt_state *st, int argc, char **argv)
{
	if (argc - st->ind > 1)
		opt_fail("too many operands");
	if (st->ind == argc || strcmp(argv[st->ind], "-") == 0)
		return NULL;
	return argv[st->ind];
}

int
opt_range_parse(const char *s, unsigned flags, double min, double max,
    struct opt_range *r)
{
	double v[3] = { 0, 0, 1 };
	char buf[NUM_BUFSZ * 2];
	const char *p = s, *c;
	int k, n = 0, most = flags & (OPT_RANGE_STEP | OPT_RANGE_STEP_OPT)
	    ? 3 : 2;

	for (k = 0; k < most; k++) {
		c = strchr(p, ':');
		if (c == NULL)
			c = p + strlen(p);
		if ((size_t)(c - p) >= sizeof buf)
			return -1;
		memcpy(buf, p, (size_t)(c - p));
		buf[c - p] = '\0';
		if (num_parse(buf, &v[k]) != NUM_OK || ((flags &
		    OPT_RANGE_WHOLE) && v[k] != floor(v[k])))
			return -1;
		n++;
		if (*c == '\0')
			break;
		p = c + 1;
	}
	if (*c != '\0' || n < 2 || (n < 3 && (flags & OPT_RANGE_STEP)) ||
	    !(v[0] >= min && v[1] <= max && v[2] > 0) || v[1] < v[0] ||
	    ((flags & OPT_RANGE_STRICT) && v[1] == v[0]))
		return -1;
	r->from = v[0];
	r->to = v[1];
	r->step = v[2];
	return 0;
}

double *
opt_list_arg(const char *name, const char *arg, double min, double max,
    size_t *n)
{
	char *s = estrdup(arg), *p = s, *c;
	double *v = NULL;

	*n = 0;
	do {
		if ((c = strchr(p, ',')) != NULL)
			*c = '\0';
		v = ereallocarray(v, *n + 1, sizeof(*v));
		v[(*n)++] = opt_num_arg(name, p, min, max);
		p = c + 1;
	} while (c != NULL);
	free(s);
	return v;
}

size_t
opt_names_arg(const char *name, const char *arg)
{
	const char *p = arg, *c;
	size_t n;

	for (n = 1; ; n++, p = c + 1) {
		c = strchr(p, ',');
		if ((c != NULL ? c : p + strlen(p)) == p)
			opt_fail("option '%s': '%s' is not a comma list of names",
			    name, arg);
		if (c == NULL)
			return n;
	}
}

void
opt_increasing(const char *name, const char *what, const double *v,
    size_t n)
{
	size_t i;

	for (i = 1; i < n; i++)
		if (!(v[i] > v[i - 1]))
			opt_fail("%s: %s must increase", name, what);
}

int
opt_name_index(const char *s, const char *const *names, int n)
{
	int k;

	for (k = 0; k < n; k++)
		if (strcmp(s, names[k]) == 0)
			return k;
	return -1;
}
