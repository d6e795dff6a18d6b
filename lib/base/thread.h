/* thread: run one function on several threads, each with its own argument
 * (named so that it does not hide <threads.h>). */
#ifndef THREAD_H
#define THREAD_H

#include <stddef.h>

/*
 * Call fn(args + k * size) for k = 0 .. n-1, k >= 1 on new threads and
 * k = 0 on the caller's, and wait for all; n at most CPU_MAX_THREADS.
 * Dies when a thread cannot be created.  fn's return value is ignored.
 */
void thr_run(int (*fn)(void *), void *args, size_t size, size_t n);

#endif
