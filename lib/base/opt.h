/* opt: short and long command-line options, without getopt. */
#ifndef OPT_H
#define OPT_H

#include <stddef.h>
#include <stdint.h>

#include "err.h"	/* ERR_PRINTF */

enum { OPT_NOARG, OPT_ARG };

/* The vals of --progress and --no-progress (no short letter). */
enum { OPT_PROGRESS = 0x100, OPT_NO_PROGRESS };

/* One long option: --name or --name=value / --name value. */
struct opt_long {
	const char *name;
	int has_arg;	/* OPT_NOARG or OPT_ARG */
	int val;	/* returned by opt_next, often the short letter */
};

/*
 * Parser state.  opt_start sets it to argv[1] (or initialise it with
 * { 1 }); after the last option, ind is the index of the first operand.
 */
struct opt_state {
	int ind;
	const char *arg;	/* the argument of the option just returned */
	const char *name;	/* the option as written, less any =value */
	int pos;		/* inside a group of short options */
	char namebuf[48];	/* name's storage: -c, or --name of --name=v */
};

/*
 * The options that mean the same in every tool that takes them, set by
 * opt_common; opt_start gives the defaults.
 */
struct opt_common {
	char delim;		/* -t (TAB), -d C; default ',' */
	int header;		/* 0 after -H, --no-header; default 1 */
	int digits;		/* -p N, 1 to 17; default 0, round-trip */
	int threads;		/* -j N, >= 1 (cpu_clamp_threads); default 1 */
	uint64_t seed;		/* -s N, 0 to 2^63 - 1; RNG_DEFAULT_SEED */
	int progress;		/* --progress, --no-progress: PROGRESS_ON,
				   PROGRESS_OFF; default PROGRESS_AUTO */
	const char *engine;	/* -e FILE, --engine FILE; default NULL */
	const char *model;	/* -m FILE, --model FILE; default NULL */
};

/*
 * Begin a tool's option parsing: err_init(prog), the usage synopsis (no
 * "usage: ") printed after option errors and by -h above the help text,
 * *st at argv[1] and *c at its defaults.
 */
void opt_start(struct opt_state *st, struct opt_common *c, const char *prog,
    const char *synopsis, const char *help);

/*
 * Return the next option's val, or -1 when the options end (at "--",
 * which is consumed, at "-" or the first operand).  shortopts is as for
 * getopt ("Ht d:"; a ':' after a letter takes an argument).  Short
 * options may be grouped (-Ht) and take attached or separate arguments
 * (-d';', -d ';').  -h, --help, -V and --version are every tool's; the
 * common options' long names (--tsv, --delimiter, --no-header,
 * --precision, --threads, --seed, --engine, --model) are known wherever
 * their letter is in shortopts, so longopts (may be NULL) holds only the
 * tool's own, and --progress, --no-progress with the vals OPT_PROGRESS,
 * OPT_NO_PROGRESS where the tool takes them.  Long
 * options must be spelled in full.  An unknown option or a missing
 * argument prints the message and the usage line and exits 2 (see
 * opt_usage).
 */
int opt_next(struct opt_state *st, int argc, char **argv,
    const char *shortopts, const struct opt_long *longopts);

/*
 * Handle val, a common option opt_next returned (h V t d H p j s e m
 * OPT_PROGRESS OPT_NO_PROGRESS), with its argument in st: check it
 * (opt_fail) and set it in c.  -h prints the usage line and the help text
 * on stdout and exits 0; -V prints the version and exits 0.  Any other
 * val is the tool's own and a mistake in the tool: it dies.
 */
void opt_common(struct opt_common *c, int val, const struct opt_state *st);

/*
 * After the options: the one operand, the input file (NULL when there is
 * none or it is "-": stdin); more than one is a usage error.
 */
const char *opt_input(const struct opt_state *st, int argc, char **argv);

/* Print "prog: message" then "usage: prog synopsis" on stderr; exit 2. */
_Noreturn void opt_fail(const char *fmt, ...) ERR_PRINTF(1, 2);

/* Print the usage line on stderr and exit 2. */
_Noreturn void opt_usage(void);

/*
 * From opt_die_is_usage(1) to opt_die_is_usage(0), a die() is a usage
 * error: its message is followed by the usage line and the exit status
 * is 2.  For checks of option strings that live in lib (eng_check_sets)
 * and die as the file's errors do.
 */
void opt_die_is_usage(int on);

/*
 * Parse the argument of option `name` completely as an integer or a
 * finite number in [min, max]; on failure opt_fail with a message naming
 * the option and the range.
 */
long opt_long_arg(const char *name, const char *arg, long min, long max);

/*
 * A thread count (-j): an integer >= 1, else opt_fail; a count above the
 * online processors is accepted and lowered to them (cpu_clamp_threads).
 */
int opt_threads_arg(const char *name, const char *arg);

/* As opt_long_arg, for a number (num_parse) in [min, max]. */
double opt_num_arg(const char *name, const char *arg, double min,
    double max);

/* A range of numbers, as "A:B" or "A:B:S". */
struct opt_range {
	double from, to, step;
};

/* What opt_range_parse accepts besides A:B with A <= B. */
enum {
	OPT_RANGE_STEP = 1,	/* A:B:S only, S > 0 */
	OPT_RANGE_STEP_OPT = 2,	/* A:B or A:B:S, S > 0 (1 when left out) */
	OPT_RANGE_WHOLE = 4,	/* A, B (and S) whole numbers */
	OPT_RANGE_STRICT = 8	/* A < B */
};

/*
 * Parse s completely as a range: two numbers A:B, or three A:B:S as flags
 * (OPT_RANGE_ above) allow or demand, each read whole (num_parse), with
 * min <= A <= B <= max and a step S > 0 (1 where there is none).  Return
 * 0, or -1 when s is no such range (*r is undefined then): the caller
 * says what it wanted (opt_fail).
 */
int opt_range_parse(const char *s, unsigned flags, double min, double max,
    struct opt_range *r);

/*
 * Parse the argument of option `name`, a comma list of numbers each in
 * [min, max] (opt_num_arg's check and message; an empty item is no
 * number), into a new array (free it) of *n >= 1 numbers.
 */
double *opt_list_arg(const char *name, const char *arg, double min,
    double max, size_t *n);

/*
 * Check the argument of option `name`, a comma list of names (columns,
 * keys): one name or more, none of them empty ("a,,b", ",a", "a," and ""
 * are not lists), else opt_fail.  Return the number of names.
 */
size_t opt_names_arg(const char *name, const char *arg);

/* The index of s in names[0..n), or -1: a word of a fixed set (a kind,
 * a rule) back to its number. */
int opt_name_index(const char *s, const char *const *names, int n);

/* opt_fail "NAME: WHAT must increase" unless v[0] < v[1] < ... v[n-1]. */
void opt_increasing(const char *name, const char *what, const double *v,
    size_t n);

/* Parse -d's argument (see csv_parse_delim) or opt_fail. */
char opt_delim_arg(const char *name, const char *arg);

/* Print "prog VERSION" on stdout and exit 0. */
_Noreturn void opt_version(void);

#endif
