/* cpu: how many processors the machine has online, for -j. */
#ifndef CPU_H
#define CPU_H

/*
 * The number of online processors, read from Linux's
 * /sys/devices/system/cpu/online (a list of ranges such as "0-3,6"),
 * else the "processor" lines of /proc/cpuinfo; 0 when neither can be
 * read (ISO C has no portable way to ask).  Read once, then cached; not
 * thread-safe on the first call (call it while parsing options).
 */
int cpu_online(void);

/*
 * The thread count to use for a request of n (n >= 1): n lowered to
 * cpu_online() and to CPU_MAX_THREADS (the most any tool starts).
 */
int cpu_clamp_threads(long n);

#define CPU_MAX_THREADS	64

#endif
