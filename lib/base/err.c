/* err: program name, fatal errors, warnings, exiting allocators, output checks. */
#include <errno.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"

const char *err_prog = "mvem";

static void (*cleanups[8])(void);

static void vmessage(const char *file, long line, const char *fmt, va_list ap);
static _Noreturn void end_fatal(void);

void
err_init(const char *prog)
{
	err_prog = prog;
}

static void vmessage(const char *file, long line, const char *fmt,
    va_list ap) ERR_PRINTF(3, 0);

/* Print one message; errno is read before anything can change it. */
static void
vmessage(const char *file, long line, const char *fmt, va_list ap)
{
	int saved = errno;
	size_t len = strlen(fmt);

	fflush(stdout);
	fprintf(stderr, "%s: ", err_prog);
	if (file != NULL) {
		if (line > 0)
			fprintf(stderr, "%s:%ld: ", file, line);
		else
			fprintf(stderr, "%s: ", file);
	}
	vfprintf(stderr, fmt, ap);
	if (len > 0 && fmt[len - 1] == ':')
		fprintf(stderr, " %s", strerror(saved));
	fputc('\n', stderr);
}

/*
 * The end of a fatal error: the registered cleanups, then every output
 * stream flushed (a streaming tool's rows so far reach the reader), then
 * _Exit.  Not exit(): a die() may come from a worker thread while others
 * run, and what the program still holds is returned by the system (the
 * leak checkers would otherwise report every error path's live memory).
 */
static _Noreturn void
end_fatal(void)
{
	size_t i;

	for (i = 0; i < sizeof cleanups / sizeof cleanups[0]; i++)
		if (cleanups[i] != NULL) {
			void (*fn)(void) = cleanups[i];

			cleanups[i] = NULL;
			fn();
		}
	fflush(NULL);
	_Exit(1);
}

void
die(const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vmessage(NULL, 0, fmt, ap);
	va_end(ap);
	end_fatal();
}

void
die_at(const char *file, long line, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vmessage(file, line, fmt, ap);
	va_end(ap);
	end_fatal();
}

void
warnx(const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vmessage(NULL, 0, fmt, ap);
	va_end(ap);
}

void
warn_at(const char *file, long line, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vmessage(file, line, fmt, ap);
	va_end(ap);
}

void
err_atexit(void (*fn)(void))
{
	size_t i;

	for (i = 0; i < sizeof cleanups / sizeof cleanups[0]; i++)
		if (cleanups[i] == NULL) {
			cleanups[i] = fn;
			return;
		}
	die("internal error: too many cleanup handlers");
}

void
err_atexit_remove(void (*fn)(void))
{
	size_t i;

	for (i = 0; i < sizeof cleanups / sizeof cleanups[0]; i++)
		if (cleanups[i] == fn)
			cleanups[i] = NULL;
}

void *
emalloc(size_t size)
{
	void *p = malloc(size ? size : 1);

	if (p == NULL)
		die("out of memory");
	return p;
}

void *
ecalloc(size_t nmemb, size_t size)
{
	void *p = calloc(nmemb ? nmemb : 1, size ? size : 1);

	if (p == NULL)
		die("out of memory");
	return p;
}

void *
erealloc(void *p, size_t size)
{
	p = realloc(p, size ? size : 1);
	if (p == NULL)
		die("out of memory");
	return p;
}

void *
ereallocarray(void *p, size_t nmemb, size_t size)
{
	if (size != 0 && nmemb > SIZE_MAX / size)
		die("out of memory");
	return erealloc(p, nmemb * size);
}

char *
estrdup(const char *s)
{
	size_t n = strlen(s) + 1;

	return memcpy(emalloc(n), s, n);
}

void
efclose(FILE *fp, const char *name)
{
	int bad = fflush(fp) != 0 || ferror(fp);

	if (fclose(fp) != 0)
		bad = 1;
	if (bad) {
		if (errno == 0)
			errno = EIO;
		if (strcmp(name, "<stdout>") == 0)
			die("write error:");
		die("write error on '%s':", name);
	}
}

const char *
err_name(const char *path)
{
	return path == NULL || strcmp(path, "-") == 0 ? "<stdin>" : path;
}

FILE *
efopen_read(const char *path)
{
	FILE *fp;

	if (path == NULL || strcmp(path, "-") == 0)
		return stdin;
	if ((fp = fopen(path, "rb")) == NULL)
		die("cannot open '%s':", path);
	return fp;
}
