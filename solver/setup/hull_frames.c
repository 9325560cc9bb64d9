#include "solver/setup/hull_frames.h"
#include "solver/base/table_search.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh.h"
#include "solver/io/field_h5.h"
#include "solver/io/hydro_h5.h"
#include "solver/td/hull_pressure.h"

void gf_hull_frames_release(gf_hull_frames *hf)
{
    free(hf->vertex);
    free(hf->centroid);
    free(hf->normal);
    free(hf->area);
    free(hf->pose);
    free(hf->pressure);
    free(hf->panel);
    memset(hf, 0, sizeof *hf);
}

/* The recorded series y[nt][stride] (columns off .. off + 5) at time t: linear between the two
 * records around t, the ends held. */
static void series_at(const gf_td_results *r, const double *y, long stride, long off, double t, double x[6])
{
    int lo = 0, hi = r->nt - 1;
    if (t <= r->t[0] || r->nt == 1) {
        memcpy(x, y + off, 6 * sizeof *x);
        return;
    }
    if (t >= r->t[hi]) {
        memcpy(x, y + stride * hi + off, 6 * sizeof *x);
        return;
    }
    lo = gf_table_interval(r->t, hi + 1, t);
    hi = lo + 1;
    double s = (t - r->t[lo]) / (r->t[hi] - r->t[lo]);
    for (int j = 0; j < 6; j++)
        x[j] = (1.0 - s) * y[stride * lo + off + j] + s * y[stride * hi + off + j];
}

/* The radiated pressure's shapes P[6][np] and the factors that make its integral the applied
 * force (hull_frames.h, (R)): P_j(q) = m_inf,q,j, G_ij = -sum_q P_j(q) n_i,q a_q, LU of G with
 * full pivoting (prow, pcol), the pivots below 1e-12 of the largest taken as zero (rank). */
typedef struct radiation_shapes {
    double *P;          /* [6][np] pressure per unit shape factor (Pa) */
    double lu[36];      /* G's LU (row-major, unit lower) with the permutations below */
    int prow[6], pcol[6], rank;
} radiation_shapes;

/* The generalised normal (n, (c - ref) x n) of a panel with centroid c and normal n. */
static void generalised_normal(const double ref[3], const double *c, const double *n, double gn[6])
{
    double r[3] = {c[0] - ref[0], c[1] - ref[1], c[2] - ref[2]};
    gn[0] = n[0];
    gn[1] = n[1];
    gn[2] = n[2];
    gn[3] = r[1] * n[2] - r[2] * n[1];
    gn[4] = r[2] * n[0] - r[0] * n[2];
    gn[5] = r[0] * n[1] - r[1] * n[0];
}

static void radiation_shapes_build(radiation_shapes *rs, const gf_hydro *h, int np, const double *centroid,
                                   const double *normal, const double *area)
{
    double *G = rs->lu;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0.0;
            for (int q = 0; q < np; q++) {
                double gn[6];
                generalised_normal(h->ref, centroid + 3 * q, normal + 3 * q, gn);
                s += rs->P[(long)j * np + q] * gn[i] * area[q];
            }
            G[i * 6 + j] = -s;
        }
    for (int k = 0; k < 6; k++)
        rs->prow[k] = rs->pcol[k] = k;
    double big = 0.0;
    for (int k = 0; k < 36; k++)
        big = fmax(big, fabs(G[k]));
    rs->rank = 0;
    for (int k = 0; k < 6; k++) {
        int bi = k, bj = k;
        for (int i = k; i < 6; i++)
            for (int j = k; j < 6; j++)
                if (fabs(G[i * 6 + j]) > fabs(G[bi * 6 + bj]))
                    bi = i, bj = j;
        if (!(fabs(G[bi * 6 + bj]) > 1e-12 * big))
            break;
        for (int j = 0; j < 6; j++) {
            double t = G[k * 6 + j];
            G[k * 6 + j] = G[bi * 6 + j];
            G[bi * 6 + j] = t;
        }
        for (int i = 0; i < 6; i++) {
            double t = G[i * 6 + k];
            G[i * 6 + k] = G[i * 6 + bj];
            G[i * 6 + bj] = t;
        }
        int t = rs->prow[k];
        rs->prow[k] = rs->prow[bi];
        rs->prow[bi] = t;
        t = rs->pcol[k];
        rs->pcol[k] = rs->pcol[bj];
        rs->pcol[bj] = t;
        for (int i = k + 1; i < 6; i++) {
            double l = G[i * 6 + k] / G[k * 6 + k];
            G[i * 6 + k] = l;
            for (int j = k + 1; j < 6; j++)
                G[i * 6 + j] -= l * G[k * 6 + j];
        }
        rs->rank++;
    }
}

/* int_a^b f(w) cos(w tau) dw of f linear from fa at a to fb at b (exact, Filon-type). */
static double linear_cos(double a, double b, double fa, double fb, double tau)
{
    if (tau * (b - a) < 1e-4) /* the trapezoid is exact to O((tau (b - a))^2) of the cosines */
        return 0.5 * (b - a) * (fa * cos(a * tau) + fb * cos(b * tau));
    double sl = (fb - fa) / (b - a);
    return (fb * sin(b * tau) - fa * sin(a * tau)) / tau + sl * (cos(b * tau) - cos(a * tau)) / (tau * tau);
}

/* The panels' memory kernels kern[a][j][q] = k_q,m(j dtau) of the moving modes m = modes[a]
 * (hull_frames.h, (M)): f = rho w Im phi_q,m linear between 0 (f = 0) and the table's
 * frequencies, the tail f(w_N) (w_N / w)^2 on a geometric grid (ratio 1.05) to 20 w_N. */
/* f(u) = rho u Im phi of one panel and mode on (M)'s pieces: the nodes u[0 .. n - 1] (0, the
 * table's frequencies, the tail's geometric grid to 20 w_N) and f there; returns n. */
static int memory_pieces(const gf_hydro *h, const double complex *rad, long stride, long q, int m, double *u,
                         double *f)
{
    const int nf = h->nfreq;
    const double wN = h->omega[nf - 1];
    int n = 0;
    u[n] = 0.0;
    f[n++] = 0.0;
    for (int k = 0; k < nf; k++) {
        if (!(h->omega[k] > u[n - 1]))
            continue;
        u[n] = h->omega[k];
        f[n++] = h->rho * h->omega[k] * cimag(rad[((long)k * 6 + m) * stride + q]);
    }
    for (double wb = wN * 1.05, fN = f[n - 1]; u[n - 1] < 20.0 * wN; wb *= 1.05) {
        u[n] = wb;
        f[n++] = fN * (wN / wb) * (wN / wb);
    }
    return n;
}

/* The most pieces of memory_pieces. */
static int memory_pieces_max(const gf_hydro *h)
{
    return h->nfreq + 1 + (int)ceil(log(20.0) / log(1.05)) + 2;
}

/* (2/pi) PV int f(u) / (u^2 - w^2) du of the pieces (Kramers-Kronig, as radiation_memory.h's
 * A(w) - A_inf), w a node or outside every piece: per piece f = al + be u,
 * int = f(w) / (2 w) ln|u - w| + (be w - al) / (2 w) ln(u + w), the ln|u - w| terms at u = w of
 * the two pieces that meet there cancel (f continuous) and are left out. */
static double kramers_kronig(const double *u, const double *f, int n, double w)
{
    double sum = 0.0;
    for (int k = 0; k + 1 < n; k++) {
        double a = u[k], b = u[k + 1], be = (f[k + 1] - f[k]) / (b - a), al = f[k] - be * a;
        double fw = al + be * w, c = (be * w - al) / (2.0 * w);
        double gb = c * log(b + w) + (b != w ? fw / (2.0 * w) * log(fabs(b - w)) : 0.0);
        double ga = c * log(a + w) + (a != w ? fw / (2.0 * w) * log(fabs(a - w)) : 0.0);
        sum += gb - ga;
    }
    return 2.0 / M_PI * sum;
}

static int memory_kernels(const gf_hydro *h, const double complex *rad, long stride, const int *wet, int np,
                          int nm, const int *modes, int ntau, double dtau, double *kern)
{
    int fail = 0, nmax = memory_pieces_max(h);
#pragma omp parallel
    {
        double *u = malloc(sizeof *u * (size_t)nmax * 2), *f = u ? u + nmax : NULL;
        if (u == NULL) {
#pragma omp atomic write
            fail = 1;
        }
#pragma omp for schedule(dynamic, 4)
        for (int q = 0; q < np; q++)
            for (int a = 0; a < nm && u; a++) {
                int n = memory_pieces(h, rad, stride, wet[q], modes[a], u, f);
                for (int j = 0; j < ntau; j++) {
                    double sum = 0.0;
                    for (int k = 0; k + 1 < n; k++)
                        sum += linear_cos(u[k], u[k + 1], f[k], f[k + 1], j * dtau);
                    kern[((long)a * ntau + j) * np + q] = 2.0 / M_PI * sum;
                }
            }
        free(u);
    }
    return fail;
}

/* (R)'s shapes P[j][q] = m_inf,q,j of all six modes: the mean over the upper half of the table
 * (k = nf / 2 .. nf - 1) of m_q,j(w_k) - (2/pi) PV int f / (u^2 - w_k^2) du, m = -rho Re phi. */
static int infinite_frequency_shapes(const gf_hydro *h, const double complex *rad, long stride, const int *wet,
                                     int np, double *P)
{
    const int nf = h->nfreq, nmax = memory_pieces_max(h);
    double *u = malloc(sizeof *u * (size_t)nmax * 2), *f = u ? u + nmax : NULL;
    if (u == NULL)
        return 1;
    for (int q = 0; q < np; q++)
        for (int j = 0; j < 6; j++) {
            int n = memory_pieces(h, rad, stride, wet[q], j, u, f);
            double sum = 0.0;
            int cnt = 0;
            for (int k = nf / 2; k < nf; k++)
                if (h->omega[k] > 0.0) {
                    sum += -h->rho * creal(rad[((long)k * 6 + j) * stride + wet[q]]) -
                           kramers_kronig(u, f, n, h->omega[k]);
                    cnt++;
                }
            P[(long)j * np + q] = cnt ? sum / cnt : 0.0;
        }
    free(u);
    return 0;
}

/* The recorded velocity of mode m at time t: linear between records, zero before the first
 * record's time and held after the last. */
static double velocity_at(const gf_td_results *r, int m, double t)
{
    if (t < r->t[0])
        return 0.0;
    double x[6];
    series_at(r, r->v, 6, 0, t, x);
    return x[m];
}

/* The shape factors s of G s = F (the pivoted modes; the others zero). */
static void radiation_factors(const radiation_shapes *rs, const double F[6], double s[6])
{
    double b[6], y[6] = {0};
    for (int k = 0; k < 6; k++)
        b[k] = F[rs->prow[k]];
    for (int k = 0; k < rs->rank; k++) {
        double v = b[k];
        for (int j = 0; j < k; j++)
            v -= rs->lu[k * 6 + j] * y[j];
        y[k] = v;
    }
    for (int k = rs->rank - 1; k >= 0; k--) {
        double v = y[k];
        for (int j = k + 1; j < rs->rank; j++)
            v -= rs->lu[k * 6 + j] * y[j];
        y[k] = v / rs->lu[k * 6 + k];
    }
    for (int k = 0; k < 6; k++)
        s[rs->pcol[k]] = k < rs->rank ? y[k] : 0.0;
}

int gf_hull_frames_build(const char *hydro_path, const gf_hydro *h, const gf_waves *w, double ramp_s,
                         double memory_s, const gf_td_results *r, double field_dt, int nframe, gf_hull_frames *hf,
                         int *available, gf_error *err)
{
    memset(hf, 0, sizeof *hf);
    *available = 0;
    gf_mesh *mesh = NULL;
    double complex *rad = NULL, *dif = NULL;
    if (!gf_hydro_has_solution_h5(hydro_path))
        return GF_OK;
    int rc = gf_hydro_read_mesh_h5(hydro_path, &mesh, err);
    if (rc == GF_OK && mesh)
        rc = gf_field_read_solution_h5(hydro_path, mesh, h, &rad, &dif, err);
    if (rc || mesh == NULL || dif == NULL || rad == NULL) {
        gf_mesh_free(&mesh);
        free(rad);
        free(dif);
        return rc;
    }
    /* the wetted panels: every one but the lid's */
    int np = 0;
    for (int q = 0; q < mesh->npanel; q++)
        np += mesh->part[q] != GF_PART_LID;
    long nf = nframe;
    hf->vertex = gf_malloc((size_t)mesh->nvertex * 3, sizeof(double), err);
    hf->panel = gf_malloc((size_t)np * 4 + 1, sizeof(int), err);
    hf->centroid = gf_malloc((size_t)np * 3 + 1, sizeof(double), err);
    hf->normal = gf_malloc((size_t)np * 3 + 1, sizeof(double), err);
    hf->area = gf_malloc((size_t)np + 1, sizeof(double), err);
    hf->pose = gf_malloc((size_t)nf * 6 + 1, sizeof(double), err);
    hf->pressure = gf_malloc((size_t)nf * np + 1, sizeof(double), err);
    double complex *d = gf_malloc((size_t)h->nfreq * h->nheading * np + 1, sizeof *d, err);
    radiation_shapes rs = {.P = gf_malloc((size_t)6 * np, sizeof(double), err)};
    gf_hull_pressure *hp = NULL;
    /* (M): the moving modes, the kernels' step (the largest multiple of the record interval at
     * or below pi / (4 w_N)) and length (the run's memory) */
    int nm = 0, modes[6], ntau = 0;
    for (int m = 0; m < 6; m++) {
        double vmax = 0.0;
        for (long k = 0; k < r->nt; k++)
            vmax = fmax(vmax, fabs(r->v[6 * k + m]));
        if (vmax > 0.0)
            modes[nm++] = m;
    }
    const double wN = h->omega[h->nfreq - 1];
    double trec = r->nt > 1 ? (r->t[r->nt - 1] - r->t[0]) / (r->nt - 1) : field_dt;
    int sub = (int)floor(M_PI / (4.0 * wN) / trec + 1e-9);
    double dtau = (sub < 1 ? 1 : sub) * trec;
    if (nm && memory_s > 0.0)
        ntau = (int)ceil(memory_s / dtau) + 1;
    else
        nm = 0;
    int *wet = gf_malloc((size_t)np + 1, sizeof *wet, err);
    double *kern = gf_malloc((size_t)nm * ntau * np + 1, sizeof *kern, err);
    double *vv = gf_malloc((size_t)nm * ntau + 1, sizeof *vv, err);
    double *gnw = gf_malloc((size_t)np * 6 + 1, sizeof *gnw, err); /* n_i a per panel */
    if (!hf->vertex || !hf->panel || !hf->centroid || !hf->normal || !hf->area || !hf->pose || !hf->pressure || !d ||
        !rs.P || !wet || !kern || !vv || !gnw) {
        rc = GF_ENOMEM;
        goto out;
    }
    memcpy(hf->vertex, mesh->vertex, sizeof(double) * 3 * (size_t)mesh->nvertex);
    for (int q = 0, k = 0; q < mesh->npanel; q++) {
        if (mesh->part[q] == GF_PART_LID)
            continue;
        const int *pv = mesh->panel + 4 * q;
        for (int v = 0; v < 4; v++)
            hf->panel[4 * k + v] = pv[v] >= 0 ? pv[v] : pv[2];
        memcpy(hf->centroid + 3 * k, mesh->centroid + 3 * q, 3 * sizeof(double));
        memcpy(hf->normal + 3 * k, mesh->normal + 3 * q, 3 * sizeof(double));
        hf->area[k] = mesh->area[q];
        for (long fb = 0; fb < (long)h->nfreq * h->nheading; fb++)
            d[fb * np + k] = dif[fb * mesh->npanel + q];
        generalised_normal(h->ref, hf->centroid + 3 * k, hf->normal + 3 * k, gnw + 6 * k);
        for (int i = 0; i < 6; i++)
            gnw[6 * k + i] *= hf->area[k];
        wet[k] = q;
        k++;
    }
    hp = gf_hull_pressure_alloc(h, w, ramp_s, np, hf->centroid, d, err);
    if (hp == NULL) {
        rc = err->code ? err->code : GF_ENOMEM;
        goto out;
    }
    if (infinite_frequency_shapes(h, rad, mesh->npanel, wet, np, rs.P) ||
        (nm && memory_kernels(h, rad, mesh->npanel, wet, np, nm, modes, ntau, dtau, kern))) {
        rc = GF_ERROR(err, GF_ENOMEM, "hull frames: no memory for the radiated pressure's kernels");
        goto out;
    }
    radiation_shapes_build(&rs, h, np, hf->centroid, hf->normal, hf->area);
    for (long k = 0; k < nf; k++) {
        double t = k * field_dt, F[6], sf[6];
        double *pk = hf->pressure + k * np;
        series_at(r, r->x, 6, 0, t, hf->pose + 6 * k);
        gf_hull_pressure_eval(hp, t, hf->pose + 6 * k, pk);
        series_at(r, r->force, 30, 6, t, F); /* the radiation slot of gf_td_results.force */
        /* (M) by the trapezoid rule over tau in [0, T], v = 0 before the records; F - its integral */
        for (int a = 0; a < nm; a++)
            for (int j = 0; j < ntau; j++) {
                double wt = (j == 0 || j == ntau - 1) ? 0.5 * dtau : dtau;
                vv[(long)a * ntau + j] = wt * velocity_at(r, modes[a], t - j * dtau);
            }
        for (int q = 0; q < np; q++) {
            double pm = 0.0;
            for (int a = 0; a < nm; a++)
                for (int j = 0; j < ntau; j++)
                    pm += kern[((long)a * ntau + j) * np + q] * vv[(long)a * ntau + j];
            pk[q] += pm;
            for (int i = 0; i < 6; i++)
                F[i] += pm * gnw[6 * q + i];
        }
        radiation_factors(&rs, F, sf);
        for (int j = 0; j < 6; j++)
            if (sf[j] != 0.0)
                for (int q = 0; q < np; q++)
                    pk[q] += sf[j] * rs.P[(long)j * np + q];
    }
    hf->hull = (gf_run_hull){.nvertex = mesh->nvertex,
                             .npanel = np,
                             .vertex = hf->vertex,
                             .panel = hf->panel,
                             .centroid = hf->centroid,
                             .normal = hf->normal,
                             .area = hf->area,
                             .ref = {h->ref[0], h->ref[1], h->ref[2]},
                             .nframe = nframe,
                             .pose = hf->pose,
                             .pressure = hf->pressure,
                             .pressure_description =
                                 "panel pressure [Nf][Np] (Pa): incident + diffracted waves of the components (with "
                                 "the ramp) + hydrostatic change -rho g (x3 + x4 (y - y_ref) - x5 (x - x_ref)) + radiated: "
                                 "each panel's memory of the recorded velocity plus the rest of the radiation force "
                                 "the time domain applied on the panels' infinite-frequency shapes, its integral "
                                 "that force (solver/setup/hull_frames.h)"};
    *available = 1;
out:
    gf_hull_pressure_free(&hp);
    free(rs.P);
    free(wet);
    free(kern);
    free(vv);
    free(gnw);
    free(rad);
    free(d);
    free(dif);
    gf_mesh_free(&mesh);
    if (rc)
        gf_hull_frames_release(hf);
    return rc;
}
