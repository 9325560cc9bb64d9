#include "solver/cli/progress.h"

#include "solver/base/clock.h"

#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

void gf_progress_begin(gf_progress *p, const char *label, long total, int quiet)
{
    memset(p, 0, sizeof *p);
    p->enabled = !quiet && isatty(STDERR_FILENO);
    p->total = total > 0 ? total : 1;
    p->start_time = gf_wall_time();
    p->last_permille = -1;
    snprintf(p->label, sizeof p->label, "%s", label);
    gf_progress_update(p, 0);
}

void gf_progress_update(gf_progress *p, long done)
{
    p->done = done;
    if (!p->enabled)
        return;
    int permille = (int)(1000.0 * (double)done / (double)p->total);
    if (permille == p->last_permille)
        return;
    p->last_permille = permille;
    const int width = 30;
    int filled = permille * width / 1000;
    double elapsed = gf_wall_time() - p->start_time;
    double eta = done > 0 ? elapsed * (double)(p->total - done) / (double)done : 0.0;
    fprintf(stderr, "\r%-16s [", p->label);
    for (int i = 0; i < width; i++)
        fputc(i < filled ? '#' : '.', stderr);
    fprintf(stderr, "] %5.1f%%  %ld/%ld  %.0fs left ", permille / 10.0, done, p->total, eta);
    fflush(stderr);
}

void gf_progress_end(gf_progress *p)
{
    if (!p->enabled)
        return;
    gf_progress_update(p, p->total);
    fprintf(stderr, " %.1fs\n", gf_wall_time() - p->start_time);
}

static void bar_update(gf_progress *p, long done, long total)
{
    if (p == NULL)
        return;
    p->total = total > 0 ? total : 1;
    gf_progress_update(p, done);
}

void gf_progress_stages_init(gf_progress_stages *s, int quiet)
{
    memset(s, 0, sizeof *s);
    s->quiet = quiet;
}

gf_pipeline_monitor gf_progress_stages_monitor(gf_progress_stages *s)
{
    gf_pipeline_monitor m = {gf_progress_stage, gf_progress_stage_update, s};
    return m;
}

void gf_progress_stages_end(gf_progress_stages *s)
{
    if (s->active)
        gf_progress_end(&s->bar);
    s->active = 0;
}

void gf_progress_stage(void *user, gf_pipeline_stage stage, long total, const char *detail)
{
    (void)detail;
    gf_progress_stages *s = user;
    gf_progress_stages_end(s);
    if ((int)stage >= 0 && (int)stage < GF_PIPELINE_STAGE_COUNT && s->label[stage]) {
        gf_progress_begin(&s->bar, s->label[stage], total, s->quiet);
        s->active = 1;
    }
}

void gf_progress_stage_update(void *user, long done, long total)
{
    gf_progress_stages *s = user;
    if (s->active)
        bar_update(&s->bar, done, total);
}
