#include "solver/setup/hull_frames.h"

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
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (r->t[mid] <= t)
            lo = mid;
        else
            hi = mid;
    }
    double s = (t - r->t[lo]) / (r->t[hi] - r->t[lo]);
    for (int j = 0; j < 6; j++)
        x[j] = (1.0 - s) * y[stride * lo + off + j] + s * y[stride * hi + off + j];
}

/* The radiated pressure's shapes P[6][np] and the factors that make its integral the applied
 * force (hull_frames.h, (R)): P_j(q) = -rho Re phi_j,q(w_N), G_ij = -sum_q P_j(q) n_i,q a_q
 * (= A_ij(w_N), the BEM's own integral), LU of G with full pivoting: perm_r, perm_c, the pivots
 * below 1e-12 of the largest taken as zero (rank, the modes of the others' span only). */
typedef struct radiation_shapes {
    double *P;          /* [6][np] pressure per unit shape factor (Pa) */
    double lu[36];      /* G's LU (row-major, unit lower) with the permutations below */
    int prow[6], pcol[6], rank;
} radiation_shapes;

static void radiation_shapes_build(radiation_shapes *rs, const gf_hydro *h, int np, const double *centroid,
                                   const double *normal, const double *area)
{
    double *G = rs->lu;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0.0;
            for (int q = 0; q < np; q++) {
                const double *c = centroid + 3 * q, *n = normal + 3 * q;
                double r[3] = {c[0] - h->ref[0], c[1] - h->ref[1], c[2] - h->ref[2]};
                double gn[6] = {n[0], n[1], n[2], r[1] * n[2] - r[2] * n[1], r[2] * n[0] - r[0] * n[2],
                                r[0] * n[1] - r[1] * n[0]};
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
                         const gf_td_results *r, double field_dt, int nframe, gf_hull_frames *hf, int *available,
                         gf_error *err)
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
    if (!hf->vertex || !hf->panel || !hf->centroid || !hf->normal || !hf->area || !hf->pose || !hf->pressure || !d ||
        !rs.P) {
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
        /* (R): -rho Re phi_j at the table's highest frequency */
        for (int j = 0; j < 6; j++)
            rs.P[(long)j * np + k] = -h->rho * creal(rad[((long)(h->nfreq - 1) * 6 + j) * mesh->npanel + q]);
        k++;
    }
    hp = gf_hull_pressure_alloc(h, w, ramp_s, np, hf->centroid, d, err);
    if (hp == NULL) {
        rc = err->code ? err->code : GF_ENOMEM;
        goto out;
    }
    radiation_shapes_build(&rs, h, np, hf->centroid, hf->normal, hf->area);
    for (long k = 0; k < nf; k++) {
        double t = k * field_dt, F[6], sf[6];
        double *pk = hf->pressure + k * np;
        series_at(r, r->x, 6, 0, t, hf->pose + 6 * k);
        gf_hull_pressure_eval(hp, t, hf->pose + 6 * k, pk);
        series_at(r, r->force, 30, 6, t, F); /* the radiation slot of gf_td_results.force */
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
                                 "the radiation force the time domain applied, distributed on the shapes -rho Re "
                                 "phi_j of the table's highest frequency (solver/setup/hull_frames.h)"};
    *available = 1;
out:
    gf_hull_pressure_free(&hp);
    free(rs.P);
    free(rad);
    free(d);
    free(dif);
    gf_mesh_free(&mesh);
    if (rc)
        gf_hull_frames_release(hf);
    return rc;
}
