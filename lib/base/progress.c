/* progress: a count of work done on stderr, for a person watching. */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "err.h"
#include "progress.h"
#include "tty.h"

static double seconds(const struct timespec *a, const struct timespec *b);

/* b - a in seconds. */
static double
seconds(const struct timespec *a, const struct timespec *b)
{
	return (double)(b->tv_sec - a->tv_sec) +
	    (double)(b->tv_nsec - a->tv_nsec) * 1e-9;
}

int
progress_wanted(int mode)
{
	return mode == PROGRESS_AUTO ? tty_stderr() : mode == PROGRESS_ON;
}

void
progress_start(struct progress *p, int mode)
{
	memset(p, 0, sizeof(*p));
	p->on = progress_wanted(mode);
	p->forced = mode == PROGRESS_ON;
	if (p->on)
		timespec_get(&p->start, TIME_UTC);
	p->last = p->start;
}

void
progress_show(struct progress *p, const char *what, size_t done,
    size_t total)
{
	struct timespec now;
	int last = done >= total;

	if (!p->on)
		return;
	timespec_get(&now, TIME_UTC);
	if (!(last && (p->shown || p->forced))) {
		if (seconds(&p->start, &now) < 1 || (p->shown &&
		    seconds(&p->last, &now) < 0.2))
			return;
	}
	fprintf(stderr, "\r%s: %s %zu/%zu", err_prog, what, done, total);
	p->shown = 1;
	p->last = now;
	if (last)
		progress_end(p);
	else
		fflush(stderr);
}

void
progress_end(struct progress *p)
{
	if (p->shown)
		fputc('\n', stderr);
	p->shown = 0;
}
