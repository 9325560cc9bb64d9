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

void gf_progress_callback(void *user, long done, long total)
{
    gf_progress *p = user;
    if (p == NULL)
        return;
    p->total = total > 0 ? total : 1;
    gf_progress_update(p, done);
}
