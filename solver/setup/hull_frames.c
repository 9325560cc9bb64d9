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

/* The displacement at time t from the records (linear between the two around t, the ends held). */
static void pose_at(const gf_td_results *r, double t, double x[6])
{
    int lo = 0, hi = r->nt - 1;
    if (t <= r->t[0] || r->nt == 1) {
        memcpy(x, r->x, 6 * sizeof *x);
        return;
    }
    if (t >= r->t[hi]) {
        memcpy(x, r->x + 6L * hi, 6 * sizeof *x);
        return;
    }
    lo = gf_table_interval(r->t, hi + 1, t);
    hi = lo + 1;
    double s = (t - r->t[lo]) / (r->t[hi] - r->t[lo]);
    for (int j = 0; j < 6; j++)
        x[j] = (1.0 - s) * r->x[6L * lo + j] + s * r->x[6L * hi + j];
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
    if (rc || mesh == NULL || dif == NULL) {
        gf_mesh_free(&mesh);
        free(rad);
        free(dif);
        return rc;
    }
    free(rad); /* the radiated pressure is not part of the frames (hull_pressure.h) */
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
    gf_hull_pressure *hp = NULL;
    if (!hf->vertex || !hf->panel || !hf->centroid || !hf->normal || !hf->area || !hf->pose || !hf->pressure || !d) {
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
        k++;
    }
    hp = gf_hull_pressure_alloc(h, w, ramp_s, np, hf->centroid, d, err);
    if (hp == NULL) {
        rc = err->code ? err->code : GF_ENOMEM;
        goto out;
    }
    for (long k = 0; k < nf; k++) {
        double t = k * field_dt;
        pose_at(r, t, hf->pose + 6 * k);
        gf_hull_pressure_eval(hp, t, hf->pose + 6 * k, hf->pressure + k * np);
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
                                 "the ramp) + hydrostatic change -rho g (x3 + x4 (y - y_ref) - x5 (x - x_ref)); the "
                                 "radiated pressure is not included (solver/td/hull_pressure.h)"};
    *available = 1;
out:
    gf_hull_pressure_free(&hp);
    free(d);
    free(dif);
    gf_mesh_free(&mesh);
    if (rc)
        gf_hull_frames_release(hf);
    return rc;
}
