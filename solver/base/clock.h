/* Clocks for the timings every command reports (wall and CPU seconds). */
#ifndef GF_CLOCK_H
#define GF_CLOCK_H

double gf_wall_time(void);       /* monotonic seconds */
double gf_cpu_time(void);        /* CPU seconds of the whole process (all threads) */
double gf_thread_cpu_time(void); /* CPU seconds of the calling thread (on a loaded machine, what a kernel costs) */

#endif
