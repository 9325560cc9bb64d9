/* Tug mesh convergence and timing: sizes 2, 1, 0.5, 0.25 m .
 * Prints panels per part, mesh generation time, displaced volume, principal dimensions
 * and the volume change per halving against the target (< 0.5 % between 0.5 and 0.25),
 * hydrostatics (KG for the paper's GM_T = 1.052 m) and a VTU per size in /tmp.
 * Usage: bench_mesh_tug [size ...] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "mesh/cad.h"
#include "mesh/hydrostatics.h"
#include "mesh/mesh_io.h"
#include "mesh/tug.h"
#include "solver/setup/tug_case.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static double volume(const gf_mesh *m)
{
    double v = 0;
    for (int i = 0; i < m->npanel; i++) {
        int nv = gf_mesh_panel_nvertex(m, i);
        const double *a = m->vertex + 3 * m->panel[4 * i];
        for (int k = 1; k + 1 < nv; k++) {
            const double *b = m->vertex + 3 * m->panel[4 * i + k], *c = m->vertex + 3 * m->panel[4 * i + k + 1];
            v += a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2]) +
                 a[2] * (b[0] * c[1] - b[1] * c[0]);
        }
    }
    return v / 6.0;
}

int main(int argc, char **argv)
{
    double sizes[8] = {2.0, 1.0, 0.5, 0.25};
    int ns = 4;
    if (argc > 1) {
        ns = 0;
        for (int i = 1; i < argc && ns < 8; i++)
            sizes[ns++] = atof(argv[i]);
    }
    gf_tug_geometry g;
    gf_error err_default = {0};
    if (gf_tug_geometry_default(&g, &err_default)) {
        fprintf(stderr, "bench_mesh_tug: %s\n", err_default.message);
        return 1;
    }
    double vprev = 0;
    int nprev = 0;
    printf("%6s %7s %7s %9s %8s %8s %8s %8s %9s %9s  panels per part (hull skeg rudder nozzle propeller "
           "bilge_keel lid)\n",
           "size", "panels", "quads", "time_s", "L", "B_wl", "T", "V_m3", "dV_%", "N_ratio");
    for (int s = 0; s < ns; s++) {
        gf_error err = {0};
        gf_mesh *m = NULL;
        double t0 = now();
        if (gf_tug_mesh(&g, sizes[s], &m, &err)) {
            printf("size %g: %s\n", sizes[s], err.message);
            return 1;
        }
        double t = now() - t0;
        int count[GF_PART_COUNT] = {0}, nq = 0;
        double bb[6] = {1e30, 1e30, 1e30, -1e30, -1e30, -1e30}, bwl = 0;
        for (int i = 0; i < m->npanel; i++) {
            count[m->part[i]]++;
            nq += gf_mesh_panel_nvertex(m, i) == 4;
        }
        for (int i = 0; i < m->nvertex; i++) {
            for (int c = 0; c < 3; c++)
                bb[c] = fmin(bb[c], m->vertex[3 * i + c]), bb[c + 3] = fmax(bb[c + 3], m->vertex[3 * i + c]);
            if (fabs(m->vertex[3 * i + 2]) < 1e-9)
                bwl = fmax(bwl, 2 * fabs(m->vertex[3 * i + 1]));
        }
        double v = volume(m);
        printf("%6.3f %7d %7d %9.2f %8.4f %8.4f %8.4f %8.3f %9.3f %9.2f ", sizes[s], m->npanel, nq, t, bb[3] - bb[0],
               bwl, -bb[2], v, s ? 100 * (v - vprev) / vprev : 0.0, s ? (double)m->npanel / nprev : 0.0);
        for (int p = 0; p < GF_PART_LID + 1; p++)
            printf(" %d", count[p]);
        printf("\n");
        fflush(stdout);
        gf_hydrostatics hs;
        if (gf_hydrostatics_compute(m, &hs, &err) == GF_OK)
            printf("        hydrostatics: V %.3f m^3, KB %.4f m, BM_T %.4f m, BM_L %.3f m, Awp %.3f m^2; "
                   "KG for GM_T = 1.052 m: %.4f m above the keel\n",
                   hs.volume, hs.cob[2] + g.draft, hs.bm_t, hs.bm_l, hs.waterplane_area,
                   hs.cob[2] + hs.bm_t - 1.052 + g.draft);
        char vtu[64];
        snprintf(vtu, sizeof vtu, "/tmp/gyroflume_tug_%.3g.vtu", sizes[s]);
        if (gf_mesh_write_vtu(m, vtu, 1, &err) == GF_OK)
            printf("        wrote %s\n", vtu);
        fflush(stdout);
        vprev = v;
        nprev = m->npanel;
        gf_mesh_free(&m);
    }
    printf("target: |dV| < 0.5 %% between the two finest sizes; displaced mass at rho 1025: %.1f t\n",
           1.025 * vprev);
    return 0;
}
