/* conf: reader of "key = value" files (engine definitions). */
#ifndef CONF_H
#define CONF_H

#include <stddef.h>

/*
 * Syntax: one "key = value" per line; '#' starts a comment anywhere on a
 * line (values cannot contain '#'); blank lines are ignored; blanks
 * around key and value are dropped; keys are [a-z0-9_]+.  A repeated key
 * is an error.  Every syntax error dies naming file and line.
 */
struct conf_entry {
	char *key;
	char *value;
	long line;
};

struct conf {
	char *path;	/* as given, for messages */
	char *dir;	/* directory of path, "" for the current one */
	struct conf_entry *e;
	size_t n;
};

/* Read and check the syntax of path; dies on any error. */
struct conf *conf_read(const char *path);

/* The entry for key, or NULL. */
const struct conf_entry *conf_get(const struct conf *c, const char *key);

/* A path named in the file, resolved against the file's directory
 * (absolute paths are kept); the result is allocated. */
char *conf_path(const struct conf *c, const char *value);

void conf_free(struct conf *c);

/* s without leading and trailing blanks and tabs (in place). */
char *conf_trim(char *s);

#endif
