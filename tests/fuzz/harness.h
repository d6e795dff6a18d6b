/* harness: shared support of the libFuzzer targets (tests/fuzz/fuzz.mk). */
#ifndef HARNESS_H
#define HARNESS_H

#include <stddef.h>
#include <stdint.h>

#include "err.h"	/* ERR_PRINTF */

/*
 * The library ends the program through die() on every data error.  A fuzz
 * target must survive that, so fz_try runs fn(arg) with a cleanup that
 * jumps back here instead of exiting.  The lib objects are built with
 * malloc, calloc, realloc, free, fopen and fclose renamed to the fz_
 * versions below (objcopy --redefine-sym), which track what is live: on
 * the die path everything the library still held is released, so that
 * LeakSanitizer reports only leaks of a run that returned normally.
 * Returns 0 when fn returned, 1 when it died.
 */
int fz_try(void (*fn)(void *), void *arg);

/*
 * Serve fopen(name, "r...") from memory: the library's fopen of a path
 * whose last component equals name reads data[0..n) (no copy is made,
 * so data must live until the file is closed).  The name "*" matches
 * any path not matched before it.  At most 4 names; a NULL name clears
 * them all.  Other paths fail with ENOENT.
 */
void fz_file(const char *name, const void *data, size_t n);

/* NUL-terminated copy of data (free with fz_free_copy). */
char *fz_strndup(const uint8_t *data, size_t n);
void fz_free_copy(char *s);

/* Abort with a message: a broken invariant is a finding. */
_Noreturn void fz_fail(const char *fmt, ...) ERR_PRINTF(1, 2);

#endif
