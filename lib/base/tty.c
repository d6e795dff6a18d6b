/* tty: is stderr a terminal; the one POSIX call the tools make. */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200112L
#include <unistd.h>
#define TTY_HAVE_ISATTY 1
#endif
#include <stdio.h>

#include "tty.h"

int
tty_stderr(void)
{
#ifdef TTY_HAVE_ISATTY
	return isatty(fileno(stderr)) == 1;
#else
	return 0;
#endif
}
