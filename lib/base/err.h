/* err: program name, fatal errors, warnings, exiting allocators, output checks. */
#ifndef ERR_H
#define ERR_H

#include <stddef.h>
#include <stdio.h>

/* printf-style checking of a format and its arguments (GCC, clang). */
#ifdef __GNUC__
#define ERR_PRINTF(fmt, first) __attribute__((format(printf, fmt, first)))
#else
#define ERR_PRINTF(fmt, first)
#endif

/* The fixed program name used as the prefix of every message ("eta-calc"). */
extern const char *err_prog;

/* Set the program name; call first in main(). */
void err_init(const char *prog);

/*
 * Print "prog: message" on stderr and exit 1.  A format ending in ':'
 * gets ": strerror(errno)" appended (the errno current at the call).
 * Registered cleanups (err_atexit) run, output streams are flushed, and
 * the process ends with _Exit(1) (no atexit handlers: safe from a worker
 * thread).
 */
_Noreturn void die(const char *fmt, ...) ERR_PRINTF(1, 2);

/* As die(), with "FILE:LINE: " before the message (line 0 omits it). */
_Noreturn void die_at(const char *file, long line, const char *fmt, ...)
    ERR_PRINTF(3, 4);

/* Print "prog: message" on stderr and return (warnings, counts). */
void warnx(const char *fmt, ...) ERR_PRINTF(1, 2);

/* As warnx(), with "FILE:LINE: " before the message. */
void warn_at(const char *file, long line, const char *fmt, ...)
    ERR_PRINTF(3, 4);

/*
 * Register fn to run when die() exits (at most 8), for instance to remove
 * a half-written temporary file.  Unregister with err_atexit_remove().
 */
void err_atexit(void (*fn)(void));
void err_atexit_remove(void (*fn)(void));

/* Allocators that die with "out of memory" instead of returning NULL. */
void *emalloc(size_t size);
void *ecalloc(size_t nmemb, size_t size);
void *erealloc(void *p, size_t size);
/* erealloc for nmemb * size, dying on overflow of the product. */
void *ereallocarray(void *p, size_t nmemb, size_t size);
char *estrdup(const char *s);

/*
 * Flush and close fp (named name in messages); on a write error print
 * "prog: write error: <strerror>" and exit 1.  Use at the end of main on
 * stdout.
 */
void efclose(FILE *fp, const char *name);

/* Open path for reading ("-" or NULL: stdin); die "cannot open 'x': ..." */
FILE *efopen_read(const char *path);

/* The name of an input operand in messages: "<stdin>" for NULL or "-". */
const char *err_name(const char *path);

#endif
