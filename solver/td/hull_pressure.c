/* Hull panel pressure of the wave components and the hydrostatic change (hull_pressure.h). */
#include "solver/td/hull_pressure.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solver/base/dispersion.h"
#include "solver/base/table_search.h"

struct gf_hull_pressure {
    int np, nc;
    double rho, g, ref[3], ramp_s;
    double *xy;           /* [np][2] centroid x, y (m) */
    double *omega;        /* [nc] component frequencies (rad/s) */
    double complex *c;    /* [nc][np] a_k exp(i phi_k) P_q(w_k, beta) (Pa) */
};

/* Z(z) = cosh k(z + h) / cosh kh (exp(k z) in deep water), overflow-free. */
static double depth_factor(double k, double depth, double z)
{
    if (isinf(depth) || k * depth > 350.0)
        return exp(k * z);
    return exp(k * z) * (1.0 + exp(-2.0 * k * (z + depth))) / (1.0 + exp(-2.0 * k * depth));
}

/* Linear weight of the table's frequency index f0 (f1 = f0 + 1, weight 1 - t of f0) at w, held
 * at the end values outside the table. */
static void frequency_weights(const gf_hydro *h, double w, int *f0, int *f1, double *t)
{
    int nf = h->nfreq;
    if (nf == 1 || w <= h->omega[0]) {
        *f0 = *f1 = 0;
        *t = 0.0;
        return;
    }
    if (w >= h->omega[nf - 1]) {
        *f0 = *f1 = nf - 1;
        *t = 0.0;
        return;
    }
    int lo = gf_table_interval(h->omega, nf, w), hi = lo + 1;
    *f0 = lo;
    *f1 = hi;
    *t = (w - h->omega[lo]) / (h->omega[hi] - h->omega[lo]);
}

gf_hull_pressure *gf_hull_pressure_alloc(const gf_hydro *h, const gf_waves *w, double ramp_s, int npanel,
                                         const double *centroid, const double complex *diffraction, gf_error *err)
{
    if (h == NULL || w == NULL || npanel < 1 || centroid == NULL || diffraction == NULL || h->nfreq < 1) {
        GF_ERROR(err, GF_EINVAL, "hull pressure needs a hydro table, waves, panels and their diffraction potentials");
        return NULL;
    }
    int i0, i1;
    double tb;
    if (gf_hydro_heading_weights(h, w->heading, &i0, &i1, &tb, err))
        return NULL;
    gf_hull_pressure *hp = gf_calloc(1, sizeof *hp, err);
    if (hp == NULL)
        return NULL;
    hp->np = npanel;
    hp->nc = w->n;
    hp->rho = h->rho;
    hp->g = h->g;
    memcpy(hp->ref, h->ref, sizeof hp->ref);
    hp->ramp_s = ramp_s;
    hp->xy = gf_malloc((size_t)npanel * 2, sizeof *hp->xy, err);
    hp->omega = gf_malloc((size_t)w->n + 1, sizeof *hp->omega, err);
    hp->c = gf_malloc((size_t)w->n * npanel + 1, sizeof *hp->c, err);
    if (!hp->xy || !hp->omega || !hp->c) {
        gf_hull_pressure_free(&hp);
        return NULL;
    }
    for (int q = 0; q < npanel; q++) {
        hp->xy[2 * q] = centroid[3 * q];
        hp->xy[2 * q + 1] = centroid[3 * q + 1];
    }
    const double beta = w->heading * M_PI / 180.0, cb = cos(beta), sb = sin(beta);
    const long nh = h->nheading, np = npanel;
    for (int k = 0; k < w->n; k++) {
        double wk = w->omega[k], kk = w->wavenumber[k];
        hp->omega[k] = wk;
        int f0, f1;
        double tf;
        frequency_weights(h, wk, &f0, &f1, &tf);
        const double complex *d00 = diffraction + ((long)f0 * nh + i0) * np, *d01 = diffraction + ((long)f0 * nh + i1) * np;
        const double complex *d10 = diffraction + ((long)f1 * nh + i0) * np, *d11 = diffraction + ((long)f1 * nh + i1) * np;
        double complex amp = w->amplitude[k] * cexp(I * w->phase[k]), iwr = I * wk * h->rho;
        double complex *ck = hp->c + (long)k * np;
        for (int q = 0; q < npanel; q++) {
            const double *x = centroid + 3 * q;
            double complex pd = (1.0 - tf) * ((1.0 - tb) * d00[q] + tb * d01[q]) + tf * ((1.0 - tb) * d10[q] + tb * d11[q]);
            double complex pin = h->rho * h->g * depth_factor(kk, h->depth, x[2]) * cexp(-I * kk * (x[0] * cb + x[1] * sb));
            ck[q] = amp * (pin - iwr * pd);
        }
    }
    return hp;
}

int gf_hull_pressure_npanel(const gf_hull_pressure *hp)
{
    return hp->np;
}

void gf_hull_pressure_wave(const gf_hull_pressure *hp, double t, double *p)
{
    /* the excitation's ramp (td.h: gf_td_params.ramp_s) */
    double r = (hp->ramp_s > 0.0 && t < hp->ramp_s) ? 0.5 * (1.0 - cos(M_PI * t / hp->ramp_s)) : 1.0;
    for (int q = 0; q < hp->np; q++)
        p[q] = 0.0;
    for (int k = 0; k < hp->nc; k++) {
        double complex e = r * cexp(I * hp->omega[k] * t);
        double er = creal(e), ei = cimag(e);
        const double complex *ck = hp->c + (long)k * hp->np;
        for (int q = 0; q < hp->np; q++)
            p[q] += creal(ck[q]) * er - cimag(ck[q]) * ei;
    }
}

void gf_hull_pressure_eval(const gf_hull_pressure *hp, double t, const double x[6], double *p)
{
    gf_hull_pressure_wave(hp, t, p);
    const double rg = hp->rho * hp->g;
    for (int q = 0; q < hp->np; q++)
        p[q] -= rg * (x[2] + x[3] * (hp->xy[2 * q + 1] - hp->ref[1]) - x[4] * (hp->xy[2 * q] - hp->ref[0]));
}

void gf_hull_pressure_free(gf_hull_pressure **php)
{
    if (php == NULL || *php == NULL)
        return;
    free((*php)->xy);
    free((*php)->omega);
    free((*php)->c);
    free(*php);
    *php = NULL;
}
