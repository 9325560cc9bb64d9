/* The diffracted and radiated waves of the free-surface frames (field_frames.h). */
#include "solver/setup/field_frames.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh.h"
#include "solver/base/dispersion.h"
#include "solver/bem/field.h"
#include "solver/io/field_h5.h"
#include "solver/io/hydro_h5.h"

/* The excitation's interpolation in w and heading (waves.h), of one point's values
 * v(f, i) = base[(f * nh + i) * stride]: heading first between i0 and i1 (weight tb of i1),
 * then frequency, on magnitude and phase, held at the table's ends. */
static double complex interp_table(const gf_hydro *h, const double complex *base, long stride, int i0, int i1,
                                   double tb, double w)
{
    const int nf = h->nfreq, nh = h->nheading;
#define AT(f, i) base[((long)(f) * nh + (i)) * stride]
    if (nf == 1 || w <= h->omega[0])
        return gf_interp_magphase(AT(0, i0), AT(0, i1), tb);
    if (w >= h->omega[nf - 1])
        return gf_interp_magphase(AT(nf - 1, i0), AT(nf - 1, i1), tb);
    int lo = 0, hi = nf - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (h->omega[mid] <= w)
            lo = mid;
        else
            hi = mid;
    }
    double t = (w - h->omega[lo]) / (h->omega[hi] - h->omega[lo]);
    return gf_interp_magphase(gf_interp_magphase(AT(lo, i0), AT(lo, i1), tb),
                              gf_interp_magphase(AT(hi, i0), AT(hi, i1), tb), t);
#undef AT
}

/* int_a^b (fa + (fb - fa)(w - a)/(b - a)) exp(i w tau) dw, exact for the linear piece:
 * (fb E_b - fa E_a) / (i tau) + s (E_b - E_a) / tau^2, s the slope, E = exp(i w tau); a short
 * interval in phase by 2-point Gauss (error O((tau (b - a))^4)). */
static double complex lin_exp(double a, double b, double complex fa, double complex fb, double tau,
                              double complex Ea, double complex Eb)
{
    if (fabs(tau) * (b - a) < 1e-4) {
        double hw = 0.5 * (b - a), m = 0.5 * (a + b), d = hw / sqrt(3.0);
        double w1 = m - d, w2 = m + d;
        double complex f1 = fa + (fb - fa) * (w1 - a) / (b - a), f2 = fa + (fb - fa) * (w2 - a) / (b - a);
        return hw * (f1 * cexp(I * w1 * tau) + f2 * cexp(I * w2 * tau));
    }
    double complex s = (fb - fa) / (b - a);
    return (fb * Eb - fa * Ea) / (I * tau) + s * (Eb - Ea) / (tau * tau);
}

/* The recorded velocity of mode m at time t: linear between records, zero before the first
 * record's time and held after the last. */
static double velocity_at(const gf_td_results *r, int m, double t)
{
    if (t < r->t[0])
        return 0.0;
    int lo = 0, hi = r->nt - 1;
    if (r->nt == 1 || t >= r->t[hi])
        return r->v[6L * hi + m];
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (r->t[mid] <= t)
            lo = mid;
        else
            hi = mid;
    }
    double s = (t - r->t[lo]) / (r->t[hi] - r->t[lo]);
    return (1.0 - s) * r->v[6L * lo + m] + s * r->v[6L * hi + m];
}

static void progress(const gf_field_frames_options *o, long done, long total)
{
    if (o->progress)
        o->progress(o->user, done, total);
}

int gf_field_frames_build(const char *hydro_path, const gf_hydro *h, const gf_waves *w, double ramp_s,
                          const gf_td_results *r, double field_dt, int nframe, const double grid[6],
                          const gf_field_frames_options *opt, double **scattered, int *available,
                          gf_field_frames_info *info, gf_error *err)
{
    *scattered = NULL;
    *available = 0;
    gf_field_frames_info local_info;
    if (info == NULL)
        info = &local_info;
    memset(info, 0, sizeof *info);
    if (!gf_hydro_has_solution_h5(hydro_path))
        return GF_OK;
    const int nx = (int)grid[2], ny = (int)grid[5], nf = h->nfreq, nh = h->nheading;
    const long n = (long)nx * ny;
    if (nx < 1 || ny < 1 || nframe < 1 || w == NULL || r == NULL || r->nt < 1 || nf < 1)
        return GF_ERROR(err, GF_EINVAL, "field frames need a grid, frames, waves and recorded results");
    int i0, i1;
    double tb;
    int rc = gf_hydro_heading_weights(h, w->heading, &i0, &i1, &tb, err);
    if (rc)
        return rc;
    gf_mesh *mesh = NULL;
    gf_field *field = NULL;
    double complex *rad = NULL, *dif = NULL, *D = NULL, *R = NULL, *cd = NULL;
    double(*xyz)[3] = NULL, *kern = NULL, *out = NULL, *ctab = NULL;
    double complex *E = NULL;
    unsigned char *cls = NULL, *wcls = NULL;
    long *widx = NULL;
    rc = gf_hydro_read_mesh_h5(hydro_path, &mesh, err);
    if (rc == GF_OK && mesh)
        rc = gf_field_read_solution_h5(hydro_path, mesh, h, &rad, &dif, err);
    if (rc || mesh == NULL || dif == NULL || rad == NULL)
        goto done;
    gf_field_input in = {.mesh = mesh, .hydro = h, .radiation_potential = rad, .diffraction_potential = dif};
    if ((rc = gf_field_alloc(&in, NULL, &field, err)) != GF_OK)
        goto done;

    /* the grid points at z = 0 and those in the water */
    xyz = gf_malloc((size_t)n, sizeof *xyz, err);
    cls = gf_malloc((size_t)n, 1, err);
    widx = gf_malloc((size_t)n, sizeof *widx, err);
    if (!xyz || !cls || !widx) {
        rc = GF_ENOMEM;
        goto done;
    }
    for (int iy = 0; iy < ny; iy++)
        for (int ix = 0; ix < nx; ix++) {
            double *p = xyz[(long)iy * nx + ix];
            p[0] = grid[0] + (nx > 1 ? (grid[1] - grid[0]) * ix / (nx - 1) : 0.0);
            p[1] = grid[3] + (ny > 1 ? (grid[4] - grid[3]) * iy / (ny - 1) : 0.0);
            p[2] = 0.0;
        }
    if ((rc = gf_field_classify(field, n, (const double(*)[3])xyz, cls, err)) != GF_OK)
        goto done;
    long nw = 0;
    double rho_max = 0.0;
    for (long q = 0; q < n; q++)
        if (cls[q] == GF_FIELD_WATER) {
            widx[nw] = q;
            memcpy(xyz[nw], xyz[q], sizeof xyz[q]); /* compacted: nw <= q */
            rho_max = fmax(rho_max, hypot(xyz[nw][0] - h->ref[0], xyz[nw][1] - h->ref[1]));
            nw++;
        }
    info->npoint = n;
    info->nwater = nw;

    /* the modes that move, the kernel's grid (field_frames.h) */
    int mask = 0, nm = 0, modes[6];
    if (opt->radiated)
        for (int m = 0; m < 6; m++) {
            double vmax = 0.0;
            for (long k = 0; k < r->nt; k++)
                vmax = fmax(vmax, fabs(r->v[6 * k + m]));
            if (vmax > 0.0) {
                mask |= 1 << m;
                modes[nm++] = m;
            }
        }
    const double wN = h->omega[nf - 1];
    double trec = r->nt > 1 ? (r->t[r->nt - 1] - r->t[0]) / (r->nt - 1) : field_dt;
    int sub = (int)floor(M_PI / (4.0 * wN) / trec + 1e-9);
    double dtau = (sub < 1 ? 1 : sub) * trec, cg_min = INFINITY;
    for (int f = 0; f < nf; f++)
        cg_min = fmin(cg_min, gf_group_velocity(h->omega[f], gf_wavenumber(h->omega[f], h->depth, h->g), h->depth, h->g));
    double T = rho_max / cg_min + opt->memory_s;
    int ntau = nm ? (int)ceil(T / dtau) + 1 : 0;
    info->radiated_modes = mask;
    info->memory_s = nm ? (ntau - 1) * dtau : 0.0;
    info->dtau = nm ? dtau : 0.0;
    info->ntau = ntau;

    /* memory: the transfer functions, the components' coefficients, the kernels, the frames */
    size_t limit = opt->memory_limit ? opt->memory_limit : ((size_t)2 << 30);
    double bytes = 16.0 * nw * nf * (nh + 6) + 16.0 * nw * w->n + 8.0 * nw * nm * ntau + 8.0 * n * nframe +
                   (double)gf_field_work_bytes(field, nw);
    info->bytes = (size_t)bytes;
    if (bytes > (double)limit) {
        rc = GF_ERROR(err, GF_ENOMEM,
                      "field frames: %ld water points x %d frequencies x (%d headings + 6 modes), %d components, "
                      "%d modes x %d kernel samples and %d frames of %ld points need %.3g GB (limit %.3g GB): use a "
                      "coarser sim.field_grid, fewer frames (sim.field_every) or a smaller table",
                      nw, nf, nh, w->n, nm, ntau, nframe, n, bytes / 1e9, (double)limit / 1e9);
        goto done;
    }
    D = gf_malloc((size_t)nf * nh * nw + 1, sizeof *D, err);
    R = gf_malloc((size_t)nf * 6 * nw + 1, sizeof *R, err);
    wcls = gf_calloc((size_t)nw + 1, 1, err); /* all GF_FIELD_WATER */
    out = gf_malloc((size_t)n * nframe, sizeof *out, err);
    if (!D || !R || !wcls || !out) {
        rc = GF_ENOMEM;
        goto done;
    }
    progress(opt, 0, nf);
    for (int f = 0; f < nf && nw > 0; f++) {
        gf_field_values v = {.diffraction_elevation = D + (long)f * nh * nw,
                             .radiation_elevation = nm ? R + (long)f * 6 * nw : NULL};
        if ((rc = gf_field_frequency(field, f, nw, (const double(*)[3])xyz, wcls, &v, err)) != GF_OK)
            goto done;
        progress(opt, f + 1, nf);
    }

    /* (1): c[k][p] = a_k exp(i phi_k) D(x_p; w_k, beta) */
    cd = gf_malloc((size_t)w->n * nw + 1, sizeof *cd, err);
    if (!cd) {
        rc = GF_ENOMEM;
        goto done;
    }
    for (int k = 0; k < w->n; k++) {
        double complex amp = w->amplitude[k] * cexp(I * w->phase[k]);
        for (long p = 0; p < nw; p++)
            cd[(long)k * nw + p] = amp * interp_table(h, D + p, nw, i0, i1, tb, w->omega[k]);
    }

    /* (2): kernels kern[a][j][p] of the moving modes a, from R linear between 0 (R = 0) and the
     * table's frequencies */
    if (nm) {
        kern = gf_malloc((size_t)nm * ntau * nw + 1, sizeof *kern, err);
        E = gf_malloc((size_t)(nf + 1) * 2 * ntau, sizeof *E, err);
        ctab = gf_calloc((size_t)nw * 2 + 1, sizeof *ctab, err); /* per point: max |k(tau < 0)|, max |k(tau >= 0)| */
        if (!kern || !E || !ctab) {
            rc = GF_ENOMEM;
            goto done;
        }
        /* E[j][q][0/1] = exp(+/- i w_q tau_j), w_0 = 0 */
        for (int j = 0; j < ntau; j++)
            for (int q = 0; q <= nf; q++) {
                double wq = q ? h->omega[q - 1] : 0.0, tj = j * dtau;
                E[((long)j * (nf + 1) + q) * 2] = cexp(I * wq * tj);
                E[((long)j * (nf + 1) + q) * 2 + 1] = cexp(-I * wq * tj);
            }
        double causal = 0.0;
        for (int a = 0; a < nm; a++) {
            int m = modes[a];
#pragma omp parallel for schedule(static)
            for (long p = 0; p < nw; p++) {
                double neg = 0.0, pos = 0.0;
                for (int j = 0; j < ntau; j++) {
                    double tj = j * dtau;
                    double complex sp = 0.0, sn = 0.0, fa = 0.0;
                    double wa = 0.0;
                    for (int q = 1; q <= nf; q++) {
                        double wb = h->omega[q - 1];
                        double complex fb = R[((long)(q - 1) * 6 + m) * nw + p];
                        const double complex *Ea = E + ((long)j * (nf + 1) + q - 1) * 2, *Eb = Ea + 2;
                        sp += lin_exp(wa, wb, fa, fb, tj, Ea[0], Eb[0]);
                        sn += lin_exp(wa, wb, fa, fb, -tj, Ea[1], Eb[1]);
                        wa = wb;
                        fa = fb;
                    }
                    double kp = creal(sp) / M_PI, kn = creal(sn) / M_PI;
                    kern[((long)a * ntau + j) * nw + p] = kp;
                    pos = fmax(pos, fabs(kp));
                    if (j > 0)
                        neg = fmax(neg, fabs(kn));
                }
                ctab[2 * p] = fmax(ctab[2 * p], neg);
                ctab[2 * p + 1] = fmax(ctab[2 * p + 1], pos);
            }
        }
        for (long p = 0; p < nw; p++)
            if (ctab[2 * p + 1] > 0.0)
                causal = fmax(causal, ctab[2 * p] / ctab[2 * p + 1]);
        info->causality = causal;
    }

    /* the frames */
    double *ws = gf_malloc((size_t)(nw > 0 ? nw : 1), sizeof *ws, err);
    double *vv = gf_malloc((size_t)nm * ntau + 1, sizeof *vv, err);
    if (!ws || !vv) {
        free(ws);
        free(vv);
        rc = GF_ENOMEM;
        goto done;
    }
    for (int fr = 0; fr < nframe; fr++) {
        double t = fr * field_dt;
        double rmp = (ramp_s > 0.0 && t < ramp_s) ? 0.5 * (1.0 - cos(M_PI * t / ramp_s)) : 1.0;
        for (long p = 0; p < nw; p++)
            ws[p] = 0.0;
        for (int k = 0; k < w->n; k++) {
            double complex e = rmp * cexp(I * w->omega[k] * t);
            double er = creal(e), ei = cimag(e);
            const double complex *ck = cd + (long)k * nw;
            for (long p = 0; p < nw; p++)
                ws[p] += creal(ck[p]) * er - cimag(ck[p]) * ei;
        }
        /* (3) by the trapezoid rule over tau in [0, T], v = 0 before the records */
        for (int a = 0; a < nm; a++)
            for (int j = 0; j < ntau; j++) {
                double wt = (j == 0 || j == ntau - 1) ? 0.5 * dtau : dtau;
                vv[(long)a * ntau + j] = wt * velocity_at(r, modes[a], t - j * dtau);
            }
        /* blocks of points (the kernels' rows contiguous in the points) */
#pragma omp parallel for schedule(static)
        for (long b = 0; b < nw; b += 256) {
            long e = b + 256 < nw ? b + 256 : nw;
            for (int a = 0; a < nm; a++)
                for (int j = 0; j < ntau; j++) {
                    double c = vv[(long)a * ntau + j];
                    if (c == 0.0)
                        continue;
                    const double *kr = kern + ((long)a * ntau + j) * nw;
                    for (long p = b; p < e; p++)
                        ws[p] += kr[p] * c;
                }
        }
        double *o = out + (long)fr * n;
        for (long q = 0; q < n; q++)
            o[q] = NAN;
        for (long p = 0; p < nw; p++)
            o[widx[p]] = ws[p];
    }
    free(ws);
    free(vv);
    *scattered = out;
    out = NULL;
    *available = 1;
done:
    gf_field_free(&field);
    gf_mesh_free(&mesh);
    free(rad);
    free(dif);
    free(D);
    free(R);
    free(cd);
    free(xyz);
    free(kern);
    free(out);
    free(ctab);
    free(E);
    free(cls);
    free(wcls);
    free(widx);
    return rc;
}
