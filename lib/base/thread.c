/* thread: run one function on several threads, each with its own argument. */
#include <threads.h>

#include "cpu.h"
#include "err.h"
#include "thread.h"

void
thr_run(int (*fn)(void *), void *args, size_t size, size_t n)
{
	thrd_t th[CPU_MAX_THREADS];
	size_t k;

	if (n > CPU_MAX_THREADS)
		n = CPU_MAX_THREADS;
	for (k = 1; k < n; k++)
		if (thrd_create(th + k, fn, (char *)args + k * size) !=
		    thrd_success)
			die("cannot create a thread");
	if (n > 0)
		fn(args);
	for (k = 1; k < n; k++)
		thrd_join(th[k], NULL);
}
