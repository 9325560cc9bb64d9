/* The line protocol of `gyroflume green` (see solver/green/green_line.h and solver/cli/cmd_green.c). */
#include "solver/green/green_line.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "solver/green/green.h"

static int is_end(char c) { return c == '\n' || c == '\0' || c == '\r'; }

int gf_green_line_eval(gf_green_lines *st, const char *line, int part, double out[8], gf_error *err)
{
    const char *p = line;
    while (*p == ' ' || *p == '\t' || *p == '\r') p++;
    if (*p == '\n' || *p == '\0' || *p == '#') return GF_GREEN_LINE_COPY;
    double v[8];
    int n = 0;
    const char *end = p;
    while (n < 8) {
        while (*end == ' ' || *end == '\t') end++;
        if (is_end(*end)) break;
        char *e;
        v[n] = strtod(end, &e);
        if (e == end || (*e != ' ' && *e != '\t' && !is_end(*e))) {
            n = -1;
            break;
        }
        n++;
        end = e;
    }
    while (n == 8 && (*end == ' ' || *end == '\t' || *end == '\r')) end++;
    if (n != 8 || (*end != '\n' && *end != '\0'))
        return GF_ERROR(err, GF_EINVAL, "expected 8 numbers `h K x y z xi eta zeta`");
    if (!(v[0] > 0.0) || !(v[1] >= 0.0))
        return GF_ERROR(err, GF_EINVAL, "need depth h > 0 (or inf) and K >= 0 (or inf), got h = %g, K = %g", v[0], v[1]);
    for (int i = 2; i < 8; i++)
        if (!isfinite(v[i])) return GF_ERROR(err, GF_EINVAL, "coordinates must be finite");
    if (!st->g || v[0] != st->h || v[1] != st->K) {
        gf_green_free(&st->g);
        st->g = st->tables ? gf_green_alloc(v[0], v[1], err) : gf_green_alloc_points(v[0], v[1], 1.0, err);
        if (!st->g) return err->code;
        st->h = v[0];
        st->K = v[1];
    }
    double x[3] = {v[2], v[3], v[4]}, xi[3] = {v[5], v[6], v[7]};
    double complex G, dG[3];
    if (gf_green_eval(st->g, x, xi, part, &G, dG)) {
        double h = st->h;
        if (x[2] > 0.0 || xi[2] > 0.0 || (isfinite(h) && (x[2] < -h || xi[2] < -h)))
            return GF_ERROR(err, GF_EINVAL, "points must lie in the fluid, -h <= z, zeta <= 0");
        return GF_ERROR(err, GF_EINVAL, "field point at the singularity of G");
    }
    const double o[8] = {creal(G), cimag(G), creal(dG[0]), cimag(dG[0]), creal(dG[1]), cimag(dG[1]), creal(dG[2]), cimag(dG[2])};
    for (int i = 0; i < 8; i++) {
        if (!isfinite(o[i]))
            return GF_ERROR(err, GF_ENUMERIC, "green: a non-finite value at h = %g, K = %g (a defect: please report the line)",
                            st->h, st->K);
        out[i] = o[i];
    }
    return GF_OK;
}

void gf_green_lines_free(gf_green_lines *st)
{
    gf_green_free(&st->g);
    st->h = st->K = 0.0; /* (tables, the caller's choice, is kept) */
}
