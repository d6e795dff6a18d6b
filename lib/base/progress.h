/* progress: a count of work done on stderr, for a person watching. */
#ifndef PROGRESS_H
#define PROGRESS_H

#include <stddef.h>
#include <time.h>

/* One piece of long work being counted. */
struct progress {
	struct timespec start, last;	/* when it began; last line shown */
	int on;				/* show at all */
	int forced;			/* --progress: show the last count */
	int shown;			/* a line is on the terminal */
};

/* What --progress, --no-progress or neither asked for. */
enum { PROGRESS_AUTO = -1, PROGRESS_OFF = 0, PROGRESS_ON = 1 };

/*
 * 1 when progress is to be shown: mode PROGRESS_ON or PROGRESS_OFF
 * decides, PROGRESS_AUTO means "when stderr is a terminal" (tty_stderr).
 */
int progress_wanted(int mode);

/*
 * Begin counting; on is progress_wanted's answer for an automatic
 * mode, or forced (1 for --progress).  Nothing is written yet.
 */
void progress_start(struct progress *p, int mode);

/*
 * Work done of total in `what` units (e.g. "tree"): writes
 * "\rtool: what done/total" on stderr, at most five times a second and
 * only once the work has taken a second, so short runs stay quiet.
 * With --progress (PROGRESS_ON) the count at done == total is shown
 * even when the work was short.  Reaching total ends the line.
 */
void progress_show(struct progress *p, const char *what, size_t done,
    size_t total);

/* End a line left open by work that stopped short of its total. */
void progress_end(struct progress *p);

#endif
