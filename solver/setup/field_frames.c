/* The diffracted and radiated waves of the free-surface frames (field_frames.h). */
#include "solver/setup/field_frames.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh.h"
#include "solver/base/dispersion.h"
#include "solver/base/table_search.h"
#include "solver/bem/field.h"
#include "solver/io/field_h5.h"
#include "solver/io/hydro_h5.h"

/* The radiated elevation's tail i Im R~(w_N) w_N / w is sampled up to this multiple of w_N. */
#define GF_FIELD_FRAMES_TAIL 4.0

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
    int lo = gf_table_interval(h->omega, nf, w), hi = lo + 1;
    double t = (w - h->omega[lo]) / (h->omega[hi] - h->omega[lo]);
    return gf_interp_magphase(gf_interp_magphase(AT(lo, i0), AT(lo, i1), tb),
                              gf_interp_magphase(AT(hi, i0), AT(hi, i1), tb), t);
#undef AT
}

/* In place x_j = sum_q x_q exp(+2 pi i q j / n), n a power of 2 (iterative radix 2). */
static void fft_inverse(double complex *x, int n)
{
    for (int i = 1, j = 0; i < n; i++) {
        int bit = n >> 1;
        for (; j & bit; bit >>= 1)
            j ^= bit;
        j ^= bit;
        if (i < j) {
            double complex t = x[i];
            x[i] = x[j];
            x[j] = t;
        }
    }
    for (int len = 2; len <= n; len <<= 1) {
        double complex wl = cexp(I * 2.0 * M_PI / len);
        for (int i = 0; i < n; i += len) {
            double complex wk = 1.0;
            for (int k = 0; k < len / 2; k++) {
                double complex u = x[i + k], v = x[i + k + len / 2] * wk;
                x[i + k] = u + v;
                x[i + k + len / 2] = u - v;
                wk *= wl;
            }
        }
    }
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
    lo = gf_table_interval(r->t, hi + 1, t);
    hi = lo + 1;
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
    double *kt = NULL, *rho = NULL, *kq = NULL;
    unsigned char *cls = NULL, *wcls = NULL;
    long *widx = NULL;
    rc = gf_hydro_read_mesh_h5(hydro_path, &mesh, err);
    if (rc == GF_OK && mesh)
        rc = gf_field_read_solution_h5(hydro_path, mesh, h, &rad, &dif, err);
    if (rc || mesh == NULL || dif == NULL || rad == NULL)
        goto done;
    gf_field_input in = {.mesh = mesh, .hydro = h, .radiation_potential = rad, .diffraction_potential = dif};
    /* the expansion only at the frequencies where it pays: a frame grid of a few points with a fine
     * table would otherwise pay its set-up at every table frequency */
    gf_field_options fopt;
    gf_field_options_init(&fopt);
    fopt.expansion = GF_FIELD_EXPANSION_AUTO;
    if ((rc = gf_field_alloc(&in, &fopt, &field, err)) != GF_OK)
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
    /* the fine grid's step: a phase change of at most 0.3 rad per step of exp(i w tau) over
     * [0, T] and of the travel phase k(w) rho up to the tail's end (group delay rho / C_g) */
    double wt = GF_FIELD_FRAMES_TAIL * wN;
    double delay = rho_max / gf_group_velocity(wt, gf_wavenumber(wt, h->depth, h->g), h->depth, h->g);
    double dw_max = 0.3 / fmax(T, delay);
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

    /* the travel phase exp(-i k rho) of each table frequency, taken out of D and R before they
     * are interpolated in w (field_frames.h) */
    kt = gf_malloc((size_t)nf, sizeof *kt, err);
    rho = gf_malloc((size_t)nw + 1, sizeof *rho, err);
    if (!kt || !rho) {
        rc = GF_ENOMEM;
        goto done;
    }
    for (int f = 0; f < nf; f++)
        kt[f] = gf_wavenumber(h->omega[f], h->depth, h->g);
    for (long p = 0; p < nw; p++)
        rho[p] = hypot(xyz[p][0] - h->ref[0], xyz[p][1] - h->ref[1]);

    /* (1): c[k][p] = a_k exp(i phi_k) D(x_p; w_k, beta) */
    cd = gf_malloc((size_t)w->n * nw + 1, sizeof *cd, err);
    double complex *dt_ = gf_malloc((size_t)nf * nh, sizeof *dt_, err);
    if (!cd || !dt_) {
        free(dt_);
        rc = GF_ENOMEM;
        goto done;
    }
    for (long p = 0; p < nw; p++) {
        for (int f = 0; f < nf; f++)
            for (int i = 0; i < nh; i++)
                dt_[(long)f * nh + i] = D[((long)f * nh + i) * nw + p] * cexp(I * kt[f] * rho[p]);
        for (int k = 0; k < w->n; k++)
            cd[(long)k * nw + p] = w->amplitude[k] * cexp(I * (w->phase[k] - w->wavenumber[k] * rho[p])) *
                                   interp_table(h, dt_, 1, i0, i1, tb, w->omega[k]);
    }
    free(dt_);

    /* (2): kernels kern[a][j][p] of the moving modes a by the discrete transform of (2) on the
     * fine grid w_q = q dw, q < N, tau_j = j dtau, dw dtau = 2 pi / N (an inverse FFT) */
    if (nm) {
        int N = 1;
        while (2.0 * M_PI / (N * dtau) > dw_max)
            N *= 2;
        const double dw = 2.0 * M_PI / (N * dtau);
        const int Q = (int)floor(GF_FIELD_FRAMES_TAIL * wN / dw);
        info->nfine = N;
        kern = gf_malloc((size_t)nm * ntau * nw + 1, sizeof *kern, err);
        kq = gf_malloc((size_t)Q + 1, sizeof *kq, err);
        ctab = gf_calloc((size_t)nw * 2 + 1, sizeof *ctab, err); /* per point: max |k(tau < 0)|, max |k(tau >= 0)| */
        if (!kern || !kq || !ctab) {
            rc = GF_ENOMEM;
            goto done;
        }
        for (int q = 0; q <= Q; q++)
            kq[q] = gf_wavenumber(q * dw, h->depth, h->g);
        int fail = 0;
#pragma omp parallel
        {
            double complex *buf = malloc(sizeof *buf * (size_t)N), *rt = malloc(sizeof *rt * (size_t)(nf + 1));
            if (!buf || !rt) {
#pragma omp atomic write
                fail = 1;
            }
#pragma omp for schedule(dynamic, 8)
            for (long p = 0; p < nw; p++) {
                if (!buf || !rt)
                    continue;
                double neg = 0.0, pos = 0.0;
                for (int a = 0; a < nm; a++) {
                    int m = modes[a];
                    rt[0] = 0.0; /* R = 0 at w = 0 */
                    for (int f = 0; f < nf; f++)
                        rt[f + 1] = R[((long)f * 6 + m) * nw + p] * cexp(I * kt[f] * rho[p]);
                    /* the tail Re R~(w_N) (w_N / w)^2 + i Im R~(w_N) w_N / w (continuous at w_N) */
                    double rn = cimag(rt[nf]) * wN, rr = creal(rt[nf]) * wN * wN;
                    int seg = 0;
                    for (int q = 0; q < N; q++) {
                        double wq = q * dw;
                        double complex v = 0.0, ph = cexp(-I * kq[q < Q ? q : Q] * rho[p]);
                        if (q > Q || q == 0) {
                            v = 0.0;
                        } else if (wq >= wN) {
                            v = rr / (wq * wq) + I * rn / wq;
                        } else {
                            while (seg < nf - 1 && h->omega[seg] <= wq)
                                seg++; /* wq in [w_seg-1, w_seg) of the nodes 0, w_1 .. w_N */
                            double wa = seg ? h->omega[seg - 1] : 0.0, wb = h->omega[seg];
                            double t = (wq - wa) / (wb - wa);
                            v = (1.0 - t) * rt[seg] + t * rt[seg + 1];
                        }
                        buf[q] = q > 0 && q <= Q ? v * ph * dw : 0.0;
                    }
                    fft_inverse(buf, N);
                    for (int j = 0; j < ntau; j++) {
                        double kp = creal(buf[j]) / M_PI;
                        kern[((long)a * ntau + j) * nw + p] = kp;
                        pos = fmax(pos, fabs(kp));
                        if (j > 0)
                            neg = fmax(neg, fabs(creal(buf[N - j]) / M_PI));
                    }
                }
                ctab[2 * p] = neg;
                ctab[2 * p + 1] = pos;
            }
            free(buf);
            free(rt);
        }
        if (fail) {
            rc = GF_ERROR(err, GF_ENOMEM, "field frames: no memory for the transforms of %d samples", N);
            goto done;
        }
        double causal = 0.0;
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
    free(kt);
    free(rho);
    free(kq);
    free(cls);
    free(wcls);
    free(widx);
    return rc;
}
