/* opt: short and long command-line options, without getopt. */
#ifndef OPT_H
#define OPT_H

#include "err.h"	/* ERR_PRINTF */

enum { OPT_NOARG, OPT_ARG };

/* One long option: --name or --name=value / --name value. */
struct opt_long {
	const char *name;
	int has_arg;	/* OPT_NOARG or OPT_ARG */
	int val;	/* returned by opt_next, often the short letter */
};

/*
 * Parser state.  Initialise with { 1 } (start at argv[1]); after the last
 * option, ind is the index of the first operand.
 */
struct opt_state {
	int ind;
	const char *arg;	/* the argument of the option just returned */
	const char *name;	/* the option as written, for messages */
	int pos;		/* inside a group of short options */
	char shortname[3];
};

/*
 * Return the next option's val, or -1 when the options end (at "--",
 * which is consumed, at "-" or the first operand).  shortopts is as for
 * getopt ("Ht d:"; a ':' after a letter takes an argument).  Short
 * options may be grouped (-Ht) and take attached or separate arguments
 * (-d';', -d ';').  -V in any tool prints the version and exits 0
 * (opt_version), as the tools' --version does.  Long options must be
 * spelled in full.  An unknown option or a missing argument prints the
 * message and the usage line and exits 2 (see opt_usage).
 */
int opt_next(struct opt_state *st, int argc, char **argv,
    const char *shortopts, const struct opt_long *longopts);

/* Set the usage synopsis printed after option errors (no "usage: "). */
void opt_set_usage(const char *synopsis);

/* Print "prog: message" then "usage: prog synopsis" on stderr; exit 2. */
_Noreturn void opt_fail(const char *fmt, ...) ERR_PRINTF(1, 2);

/* Print the usage line on stderr and exit 2. */
_Noreturn void opt_usage(void);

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
double opt_num_arg(const char *name, const char *arg, double min,
    double max);

/* Parse -d's argument (see csv_parse_delim) or opt_fail. */
char opt_delim_arg(const char *name, const char *arg);

/* Print "prog VERSION" on stdout and exit 0. */
_Noreturn void opt_version(void);

#endif
