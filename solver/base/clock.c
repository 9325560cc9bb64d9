#include "solver/base/clock.h"

#include <time.h>

static double clock_seconds(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double gf_wall_time(void)
{
    return clock_seconds(CLOCK_MONOTONIC);
}

double gf_cpu_time(void)
{
    return clock_seconds(CLOCK_PROCESS_CPUTIME_ID);
}

double gf_thread_cpu_time(void)
{
    return clock_seconds(CLOCK_THREAD_CPUTIME_ID);
}
