/* harness: die() catching, allocation tracking and in-memory files. */
#define _GNU_SOURCE
#include <errno.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "err.h"
#include "harness.h"

#define NBUCKET 512
#define MAXFILES 4

struct node {
	void *p;
	struct node *next;
};

struct memfile {
	const char *name;
	const void *data;
	size_t n;
};

void *fz_malloc(size_t n);
void *fz_calloc(size_t m, size_t n);
void *fz_realloc(void *p, size_t n);
void fz_free(void *p);
FILE *fz_fopen(const char *path, const char *mode);
int fz_fclose(FILE *fp);

static struct node *live[NBUCKET];	/* heap blocks held by the library */
static struct node *files;		/* open FILEs of the library */
static struct memfile memfiles[MAXFILES];
static jmp_buf back;
static int inside;

static size_t
hash(const void *p)
{
	return ((size_t)p >> 4) % NBUCKET;
}

static void
track(struct node **head, void *p)
{
	struct node *n = malloc(sizeof *n);

	if (n == NULL)
		abort();
	n->p = p;
	n->next = *head;
	*head = n;
}

/* Unlink p from the list; 0 when it was not there. */
static int
untrack(struct node **head, void *p)
{
	struct node **pp, *n;

	for (pp = head; (n = *pp) != NULL; pp = &n->next)
		if (n->p == p) {
			*pp = n->next;
			free(n);
			return 1;
		}
	return 0;
}

void *
fz_malloc(size_t n)
{
	void *p = malloc(n);

	if (p != NULL)
		track(&live[hash(p)], p);
	return p;
}

void *
fz_calloc(size_t m, size_t n)
{
	void *p = calloc(m, n);

	if (p != NULL)
		track(&live[hash(p)], p);
	return p;
}

void *
fz_realloc(void *p, size_t n)
{
	void *q;

	if (p == NULL)
		return fz_malloc(n);
	q = realloc(p, n);
	if (q != NULL) {
		untrack(&live[hash(p)], p);
		track(&live[hash(q)], q);
	}
	return q;
}

void
fz_free(void *p)
{
	if (p == NULL)
		return;
	if (!untrack(&live[hash(p)], p))
		fz_fail("free of a block the library did not allocate: %p", p);
	free(p);
}

FILE *
fz_fopen(const char *path, const char *mode)
{
	const char *base = strrchr(path, '/');
	FILE *fp;
	int i;

	base = base != NULL ? base + 1 : path;
	for (i = 0; i < MAXFILES; i++)
		if (memfiles[i].name != NULL && mode[0] == 'r' &&
		    (strcmp(memfiles[i].name, base) == 0 ||
		    strcmp(memfiles[i].name, "*") == 0))
			break;
	if (i == MAXFILES) {
		errno = ENOENT;
		return NULL;
	}
	/* fmemopen of zero bytes fails on old glibc: give it one, unread */
	fp = fmemopen((void *)(memfiles[i].n ? memfiles[i].data : ""),
	    memfiles[i].n ? memfiles[i].n : 1, "r");
	if (fp == NULL)
		return NULL;
	if (memfiles[i].n == 0)
		fgetc(fp);
	track(&files, fp);
	return fp;
}

int
fz_fclose(FILE *fp)
{
	if (!untrack(&files, fp))
		fz_fail("fclose of a stream the library did not open");
	return fclose(fp);
}

void
fz_file(const char *name, const void *data, size_t n)
{
	int i;

	if (name == NULL) {
		memset(memfiles, 0, sizeof memfiles);
		return;
	}
	for (i = 0; i < MAXFILES && memfiles[i].name != NULL; i++)
		;
	if (i == MAXFILES)
		fz_fail("too many in-memory files");
	memfiles[i].name = name;
	memfiles[i].data = data;
	memfiles[i].n = n;
}

/* Registered with err_atexit: die() comes back here instead of exiting. */
static void
jump(void)
{
	if (inside)
		longjmp(back, 1);
}

/* After a die(): release what the library held when it stopped. */
static void
release_all(void)
{
	struct node *n;
	size_t i;

	for (i = 0; i < NBUCKET; i++)
		while ((n = live[i]) != NULL) {
			live[i] = n->next;
			free(n->p);
			free(n);
		}
	while ((n = files) != NULL) {
		files = n->next;
		fclose(n->p);
		free(n);
	}
}

int
fz_try(void (*fn)(void *), void *arg)
{
	static FILE *devnull;

	/* messages are formatted (that code is fuzzed too) but not shown;
	 * sanitizer reports go to fd 2 directly and stay visible */
	if (devnull == NULL && (devnull = fopen("/dev/null", "w")) == NULL)
		abort();
	stderr = devnull;
	if (setjmp(back)) {
		inside = 0;
		release_all();
		return 1;
	}
	inside = 1;
	err_atexit(jump);
	fn(arg);
	err_atexit_remove(jump);
	inside = 0;
	return 0;
}

char *
fz_strndup(const uint8_t *data, size_t n)
{
	char *s = malloc(n + 1);

	if (s == NULL)
		abort();
	memcpy(s, data, n);
	s[n] = '\0';
	return s;
}

void
fz_free_copy(char *s)
{
	free(s);
}

void
fz_fail(const char *fmt, ...)
{
	va_list ap;
	char buf[512];

	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	if (write(2, "fuzz invariant: ", 16) < 0 ||
	    write(2, buf, strlen(buf)) < 0 || write(2, "\n", 1) < 0)
		abort();
	abort();
}
