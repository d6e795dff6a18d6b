/* tty: is stderr a terminal (ISO C cannot ask; POSIX isatty can). */
#ifndef TTY_H
#define TTY_H

/*
 * 1 when the standard error is a terminal, else 0.  The only POSIX call
 * of the tools (isatty); on a system without it the answer is 0, so
 * that nothing meant for a person lands in a log file.
 */
int tty_stderr(void);

#endif
