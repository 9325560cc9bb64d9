/* One input line of `gyroflume green`: `h K x y z xi eta zeta` read and evaluated (the parser and
 * evaluator of the command, callable without it: the fuzz harness tests/fuzz/fuzz_green.c uses it). */
#ifndef GF_GREEN_LINE_H
#define GF_GREEN_LINE_H

#include "solver/base/status.h"

/* The set-up kept while h and K do not change from line to line. tables = 0 (a zeroed struct): each
 * (h, K) gets the direct set-up (gf_green_alloc_points for a few points: microseconds, each line
 * 10 to 50 us, exact to rounding); tables = 1: gf_green_alloc's per-frequency tables, as the BEM
 * uses them (0.01 to 0.2 s a pair, then about 0.1 us a line, within green.h's accuracy target). */
typedef struct gf_green_lines {
    struct gf_green *g;
    double h, K;
    int tables;
} gf_green_lines;

#define GF_GREEN_LINE_COPY (-1) /* a blank line or a # comment: copied through, nothing evaluated */

/* Reads the NUL-terminated line (its newline optional) and, for part (GF_GREEN_FULL or
 * GF_GREEN_WAVE), writes Re, Im of G, dG/dx, dG/dy, dG/dz into out[8]. Returns GF_OK,
 * GF_GREEN_LINE_COPY, or an error code with err's message (GF_EINVAL: not 8 numbers, a depth or K
 * out of range, a point outside the fluid or at the singularity; GF_ENOMEM). */
int gf_green_line_eval(gf_green_lines *st, const char *line, int part, double out[8], gf_error *err);
void gf_green_lines_free(gf_green_lines *st);

#endif
