/* ttycheck: what the automatic progress mode decides for this stderr. */
#include <stdio.h>

#include "progress.h"

/*
 * usage: ttycheck
 * Prints "auto N" (N = 1 when stderr is a terminal), then the forced
 * modes' answers, "on 1 off 0", for the progress tests run with and
 * without a pseudo-terminal from script(1).
 */
int
main(void)
{
	printf("auto %d on %d off %d\n", progress_wanted(PROGRESS_AUTO),
	    progress_wanted(PROGRESS_ON), progress_wanted(PROGRESS_OFF));
	return fflush(stdout) != 0;
}
