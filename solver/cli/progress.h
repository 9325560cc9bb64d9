/* A progress bar on stderr, drawn only when stderr is a terminal and not --quiet.
 * It lives at the edge: numerical kernels and the pipeline take an optional callback, and
 * the command-line program passes gf_progress_stage_update with a gf_progress_stages. */
#ifndef GF_PROGRESS_H
#define GF_PROGRESS_H

#include "solver/base/clock.h"
#include "solver/setup/pipeline.h"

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

/* One bar per pipeline stage (solver/setup/pipeline.h): the stage's label, or no bar for a
 * stage without one. gf_progress_stages_monitor gives the gf_pipeline_monitor to pass; a
 * command that prints notes at some stages calls gf_progress_stage from its own stage callback
 * (with user the gf_progress_stages). */
typedef struct gf_progress_stages {
    gf_progress bar;                            /* the bar of the current stage */
    int quiet;                                  /* 1: no bars */
    int active;                                 /* 1 while a stage's bar is begun */
    const char *label[GF_PIPELINE_STAGE_COUNT]; /* bar label per stage, NULL for no bar */
} gf_progress_stages;

void gf_progress_stages_init(gf_progress_stages *s, int quiet);
gf_pipeline_monitor gf_progress_stages_monitor(gf_progress_stages *s);
/* Ends the current stage's bar. */
void gf_progress_stages_end(gf_progress_stages *s);
/* The monitor's callbacks: a stage ends the previous bar and begins its own; updates (the
 * kernels' callback form, called from one thread at a time) go to it. */
void gf_progress_stage(void *user, gf_pipeline_stage stage, long total, const char *detail);
void gf_progress_stage_update(void *user, long done, long total);

#endif
