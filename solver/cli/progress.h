/* A progress bar on stderr, drawn only when stderr is a terminal and not --quiet.
 * It lives at the edge: numerical kernels take an optional callback, and the
 * command-line program passes gf_progress_callback with a gf_progress. */
#ifndef GF_PROGRESS_H
#define GF_PROGRESS_H

#include "solver/base/clock.h"

typedef struct gf_progress {
    int enabled;       /* 1 when stderr is a terminal and the user did not ask for --quiet */
    long total;        /* number of steps of the whole job */
    long done;         /* steps finished */
    double start_time; /* wall time at gf_progress_begin (s) */
    char label[64];    /* what is being done, shown before the bar */
    int last_permille; /* last drawn state, to avoid redrawing for nothing */
} gf_progress;

void gf_progress_begin(gf_progress *p, const char *label, long total, int quiet);
void gf_progress_update(gf_progress *p, long done);
void gf_progress_end(gf_progress *p);
/* Callback shape the kernels accept: user is a gf_progress. Thread-safe to call
 * from one thread at a time (kernels call it from their master thread). */
void gf_progress_callback(void *user, long done, long total);

#endif
