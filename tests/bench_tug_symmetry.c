/* Port-starboard symmetry of the WHOLE tug mesh (mesh.symmetry = "none") and where the
 * pitch-yaw damping pair B56 / B65 comes from (target: A and B symmetric to 1e-3 max|A|;
 * for a port-starboard symmetric body B56 = B65 = 0, which the half mesh gives exactly, so on
 * the whole mesh of the tug without blades both are discretisation error).
 *   Mesh (no BEM): per part the panels, area and integrals that vanish on a y-symmetric
 *   surface (sum n_y A, sum y A, sum n6 A with n6 = (x - xg) n_y - (y - yg) n_x about the CoG),
 *   and how many panels have a mirror image (a panel of the same part whose centroid is the
 *   centroid mirrored in y = 0 to 1e-6 of its size, area to 1e-4).
 *   --solve: the BEM at one frequency (radiation only, keep_solution), the B matrix, and the
 *   per-panel terms of B65 = w rho Im sum phi_5 n6 A and B56 = w rho Im sum phi_6 n5 A
 *   (solver/bem/bem.c) summed by part and side (y > 0 port, y < 0 starboard: the two sides cancel
 *   on a symmetric body), by x bin, and for the nozzle by face (bore: normal towards the shaft
 *   axis; outer; strut); panel shapes per part; the lid panels used (count, y centroid, mirror
 *   images, |mu|).
 * Usage: bench_tug_symmetry [--solve] [--omega w] [--lid default|auto|none] [--set key=value]... [size]
 *   (cases/tug.cfg, size 0.5 m, w 1.0 rad/s by default; the whole tug without blades:
 *   --set tug.propeller_blades=0 --set mesh.symmetry='"none"'; bem.solver as the case says, e.g.
 *   --set bem.solver='"lu"'). Prints "RESULT size .. B56 .. B65 .. asym |B56 - B65| / max|B| ..". */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cases/case.h"
#include "mesh/hydrostatics.h"
#include "solver/setup/mesh_case.h"
#include "solver/bem/bem.h"
#include "solver/bem/linear_solver.h"
#include "solver/cli/progress.h"
#include "tests/support/tug_bench.h"

typedef struct cent {
    double c[3], a;
    int part, id;
} cent;

static int cmp_cent(const void *p, const void *q)
{
    const cent *a = p, *b = q;
    return a->c[0] < b->c[0] ? -1 : a->c[0] > b->c[0];
}

/* Panels of mesh [p0, p1) with a mirror image in y = 0 among the same range (same part,
 * centroid within tol_rel * sqrt(area), area within 1e-4): counts per part. */
static void mirror_match(const gf_mesh *m, int p0, int p1, double tol_rel, int *nmatch, int *ntot, double *amiss)
{
    int n = p1 - p0;
    cent *c = malloc(sizeof *c * (size_t)(n > 0 ? n : 1));
    if (!c) {
        fprintf(stderr, "bench_tug_symmetry: out of memory\n");
        return;
    }
    for (int i = 0; i < n; i++) {
        memcpy(c[i].c, m->centroid + 3 * (p0 + i), sizeof c[i].c);
        c[i].a = m->area[p0 + i];
        c[i].part = m->part[p0 + i];
        c[i].id = p0 + i;
    }
    qsort(c, (size_t)n, sizeof *c, cmp_cent);
    for (int i = 0; i < n; i++) {
        double h = sqrt(c[i].a), tol = tol_rel * h;
        double x = c[i].c[0], y = -c[i].c[1], z = c[i].c[2];
        /* binary search for x - tol */
        int lo = 0, hi = n;
        while (lo < hi) {
            int mid = (lo + hi) / 2;
            if (c[mid].c[0] < x - tol)
                lo = mid + 1;
            else
                hi = mid;
        }
        int found = 0;
        for (int j = lo; j < n && c[j].c[0] <= x + tol && !found; j++)
            found = c[j].part == c[i].part && fabs(c[j].c[1] - y) <= tol && fabs(c[j].c[2] - z) <= tol &&
                    fabs(c[j].a - c[i].a) <= 1e-4 * c[i].a;
        ntot[c[i].part]++;
        if (found)
            nmatch[c[i].part]++;
        else
            amiss[c[i].part] += c[i].a;
    }
    free(c);
}

int main(int argc, char **argv)
{
    double size = 0.5, omega = 1.0;
    int solve = 0;
    const char *lid = "default";
    const char *sets[16];
    int nset = 0;
    for (int a = 1; a < argc; a++) {
        if (!strcmp(argv[a], "--omega") && a + 1 < argc)
            omega = atof(argv[++a]);
        else if (!strcmp(argv[a], "--lid") && a + 1 < argc)
            lid = argv[++a];
        else if (!strcmp(argv[a], "--set") && a + 1 < argc && nset < 16)
            sets[nset++] = argv[++a];
        else if (!strcmp(argv[a], "--solve"))
            solve = 1;
        else
            size = atof(argv[a]);
    }
    gf_error err = {0};
    gf_tug_bench tb;
    double t0 = gf_cpu_time();
    if (gf_tug_bench_setup("bench_tug_symmetry", size, sets, nset, &tb))
        return 1;
    const gf_case *c = tb.c;
    const gf_mesh *m = tb.m;
    const gf_hydrostatics *hs = &tb.hs;
    const gf_stability *st = &tb.st;
    const double rho = tb.rho;
    printf("size %g m: %d panels (symmetry %s), mesh %.1f s CPU; volume %.6f m^3, CoB (%.6f, %.3e, %.6f), "
           "waterplane centroid (%.6f, %.3e), CoG (%.4f, %.3e, %.4f)\n",
           size, m->npanel, gf_symmetry_name(m->symmetry), gf_cpu_time() - t0, hs->volume, hs->cob[0], hs->cob[1],
           hs->cob[2], hs->waterplane_centroid[0], hs->waterplane_centroid[1], st->cog[0], st->cog[1], st->cog[2]);
    const double *xg = st->cog;
    {
        double np[GF_PART_COUNT] = {0}, ar[GF_PART_COUNT] = {0}, ny[GF_PART_COUNT] = {0}, yA[GF_PART_COUNT] = {0},
               n6[GF_PART_COUNT] = {0}, an6[GF_PART_COUNT] = {0};
        for (int p = 0; p < m->npanel; p++) {
            const double *x = m->centroid + 3 * p, *n = m->normal + 3 * p;
            double A = m->area[p], r6 = (x[0] - xg[0]) * n[1] - (x[1] - xg[1]) * n[0];
            int q = m->part[p];
            np[q]++, ar[q] += A, ny[q] += n[1] * A, yA[q] += x[1] * A, n6[q] += r6 * A, an6[q] += fabs(r6) * A;
        }
        int nmatch[GF_PART_COUNT] = {0}, ntot[GF_PART_COUNT] = {0};
        double amiss[GF_PART_COUNT] = {0};
        mirror_match(m, 0, m->npanel, 1e-6, nmatch, ntot, amiss);
        printf("  part        panels   area m^2  sum n_y A/area  sum y A/area(m)  sum n6 A/sum|n6|A  mirrored  "
               "area unmirrored\n");
        for (int q = 0; q < GF_PART_COUNT; q++)
            if (np[q] > 0)
                printf("  %-10s %7.0f %10.4f %14.3e %16.3e %18.3e %5d/%-5d %10.4f\n", gf_part_name(q), np[q], ar[q],
                       ny[q] / ar[q], yA[q] / ar[q], an6[q] > 0 ? n6[q] / an6[q] : 0.0, nmatch[q], ntot[q],
                       amiss[q]);
    }
    if (!solve) {
        gf_tug_bench_free(&tb);
        return 0;
    }
    gf_bem_options o;
    gf_tug_bench_options(&tb, lid, &o);
    o.nfreq = 1;
    o.omega = &omega;
    o.nheading = 0;
    gf_bem_result *r = NULL;
    t0 = gf_cpu_time();
    if (gf_bem_solve(m, &o, &r, &err)) {
        fprintf(stderr, "bench_tug_symmetry: %s\n", err.message);
        return 1;
    }
    double t_bem = gf_cpu_time() - t0;
    const gf_mesh *M = r->mesh;
    int nw = r->npanel_wetted;
    const double *B = r->hydro->damping;
    double bmax = 0;
    for (int q = 0; q < 36; q++)
        bmax = fmax(bmax, fabs(B[q]));
    printf("BEM w %.3f: %d wetted + %d lid (%d dropped, gap %.3f m), %d unknowns x %d, solver %s, %.1f s CPU, "
           "peak RSS %.2f GiB\n",
           omega, nw, r->nlid, r->nlid_dropped, r->lid_gap, r->nunknown, r->nblock, r->solver, t_bem,
           gf_memory_peak() / 1073741824.0);
    printf("RESULT size %g lid %s w %.3f unknowns %d B56 %.6g B65 %.6g max|B| %.6g asym %.3e B46 %.6g B64 %.6g "
           "B26 %.6g B62 %.6g cpu %.1f\n",
           size, lid, omega, r->nunknown, B[4 * 6 + 5], B[5 * 6 + 4], bmax, fabs(B[4 * 6 + 5] - B[5 * 6 + 4]) / bmax,
           B[3 * 6 + 5], B[5 * 6 + 3], B[1 * 6 + 5], B[5 * 6 + 1], t_bem);
    printf("  B (kg/s ...):\n");
    for (int i = 0; i < 6; i++) {
        printf("   ");
        for (int j = 0; j < 6; j++)
            printf(" %12.5g", B[i * 6 + j]);
        printf("\n");
    }
    /* contributions per part and side: c65 = w rho Im(phi_5) n6 A, c56 = w rho Im(phi_6) n5 A */
    const double complex *phi = r->radiation_potential;
    double c65[GF_PART_COUNT][3] = {{0}}, c56[GF_PART_COUNT][3] = {{0}}, c65abs[GF_PART_COUNT] = {0},
           c56abs[GF_PART_COUNT] = {0};
    enum { NX = 16 };
    double xlo = 1e30, xhi = -1e30;
    for (int q = 0; q < nw; q++)
        xlo = fmin(xlo, M->centroid[3 * q]), xhi = fmax(xhi, M->centroid[3 * q]);
    double bx65[NX][2] = {{0}}, bx56[NX][2] = {{0}};
    for (int q = 0; q < nw; q++) {
        const double *x = M->centroid + 3 * q, *n = M->normal + 3 * q;
        double A = M->area[q];
        double r5 = (x[2] - xg[2]) * n[0] - (x[0] - xg[0]) * n[2];
        double r6 = (x[0] - xg[0]) * n[1] - (x[1] - xg[1]) * n[0];
        double a65 = omega * rho * cimag(phi[4 * (size_t)M->npanel + q]) * r6 * A;
        double a56 = omega * rho * cimag(phi[5 * (size_t)M->npanel + q]) * r5 * A;
        int side = x[1] > 1e-9 ? 0 : x[1] < -1e-9 ? 1 : 2, part = M->part[q];
        c65[part][side] += a65, c56[part][side] += a56;
        c65abs[part] += fabs(a65), c56abs[part] += fabs(a56);
        int ib = (int)((x[0] - xlo) / (xhi - xlo + 1e-9) * NX);
        if (side < 2)
            bx65[ib][side] += a65, bx56[ib][side] += a56;
    }
    printf("  contributions by part: B65 port / starboard / sum (sum |.|), B56 port / starboard / sum (sum |.|)\n");
    for (int q = 0; q < GF_PART_COUNT; q++)
        if (c65abs[q] > 0)
            printf("  %-10s B65 %12.5g %12.5g %12.5g (%10.4g)  B56 %12.5g %12.5g %12.5g (%10.4g)\n", gf_part_name(q),
                   c65[q][0], c65[q][1], c65[q][0] + c65[q][1] + c65[q][2], c65abs[q], c56[q][0], c56[q][1],
                   c56[q][0] + c56[q][1] + c56[q][2], c56abs[q]);
    {
        /* the nozzle by face: bore (normal towards the shaft axis y = 0, z = za), outer face,
         * strut (centroid more than 0.25 m outside the bore radius); za, Ri from mesh/tug.c */
        double za = -gf_case_double(c, "ship.draft") + gf_case_double(c, "tug.shaft_height");
        double Ri = 0.5 * gf_case_double(c, "tug.propeller_diameter") + gf_case_double(c, "tug.tip_clearance");
        double nz65[3][2] = {{0}}, nz56[3][2] = {{0}}, nzA[3][2] = {{0}};
        int nzn[3][2] = {{0}};
        for (int q = 0; q < nw; q++) {
            if (M->part[q] != GF_PART_NOZZLE)
                continue;
            const double *x = M->centroid + 3 * q, *n = M->normal + 3 * q;
            double rr = hypot(x[1], x[2] - za), er = (x[1] * n[1] + (x[2] - za) * n[2]) / rr;
            int face = rr > Ri + 0.25 ? 2 : er < 0 ? 0 : 1, side = x[1] >= 0 ? 0 : 1;
            double A = M->area[q];
            double r5 = (x[2] - xg[2]) * n[0] - (x[0] - xg[0]) * n[2];
            double r6 = (x[0] - xg[0]) * n[1] - (x[1] - xg[1]) * n[0];
            nz65[face][side] += omega * rho * cimag(phi[4 * (size_t)M->npanel + q]) * r6 * A;
            nz56[face][side] += omega * rho * cimag(phi[5 * (size_t)M->npanel + q]) * r5 * A;
            nzA[face][side] += A;
            nzn[face][side]++;
        }
        const char *fn[3] = {"bore", "outer", "strut"};
        for (int f = 0; f < 3; f++)
            printf("  nozzle %-5s panels %d/%d area %.4f/%.4f  B65 port %12.5g stbd %12.5g sum %12.5g   B56 port %12.5g "
                   "stbd %12.5g sum %12.5g\n",
                   fn[f], nzn[f][0], nzn[f][1], nzA[f][0], nzA[f][1], nz65[f][0], nz65[f][1], nz65[f][0] + nz65[f][1],
                   nz56[f][0], nz56[f][1], nz56[f][0] + nz56[f][1]);
    }
    {
        /* panel shape per part: size sqrt(A) min / max, worst aspect (longest edge^2 / A), triangles */
        double hmin[GF_PART_COUNT], hmax[GF_PART_COUNT] = {0}, asp[GF_PART_COUNT] = {0};
        int ntri[GF_PART_COUNT] = {0}, nall[GF_PART_COUNT] = {0};
        for (int q = 0; q < GF_PART_COUNT; q++)
            hmin[q] = 1e30;
        for (int q = 0; q < M->npanel; q++) {
            int nv = gf_mesh_panel_nvertex(M, q), part = M->part[q];
            double lmax = 0;
            for (int k = 0; k < nv; k++) {
                const double *a = M->vertex + 3 * M->panel[4 * q + k], *b = M->vertex + 3 * M->panel[4 * q + (k + 1) % nv];
                lmax = fmax(lmax, (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
            }
            double h = sqrt(M->area[q]);
            hmin[part] = fmin(hmin[part], h), hmax[part] = fmax(hmax[part], h);
            asp[part] = fmax(asp[part], lmax / M->area[q]);
            ntri[part] += nv == 3, nall[part]++;
        }
        for (int q = 0; q < GF_PART_COUNT; q++)
            if (nall[q])
                printf("  shape %-10s %6d panels (%d triangles), sqrt(A) %.4f..%.4f m, worst edge^2/A %.1f\n",
                       gf_part_name(q), nall[q], ntri[q], hmin[q], hmax[q], asp[q]);
    }
    printf("  by x bin (wetted, x from %.2f to %.2f): B65 port+starboard, B56 port+starboard\n", xlo, xhi);
    for (int b = 0; b < NX; b++)
        printf("   x %6.2f..%6.2f  B65 %12.5g (port %12.5g)  B56 %12.5g (port %12.5g)\n",
               xlo + (xhi - xlo) * b / NX, xlo + (xhi - xlo) * (b + 1) / NX, bx65[b][0] + bx65[b][1], bx65[b][0],
               bx56[b][0] + bx56[b][1], bx56[b][0]);
    if (r->nlid > 0) {
        int nmatch[GF_PART_COUNT] = {0}, ntot[GF_PART_COUNT] = {0};
        double amiss[GF_PART_COUNT] = {0}, alid = 0, ylid = 0, mu = 0, mumax = 0;
        mirror_match(M, nw, M->npanel, 1e-6, nmatch, ntot, amiss);
        for (int q = nw; q < M->npanel; q++) {
            alid += M->area[q], ylid += M->centroid[3 * q + 1] * M->area[q];
            for (int j = 0; j < 6; j++) {
                double v = cabs(phi[(size_t)j * M->npanel + q]);
                mu += v * M->area[q];
                mumax = fmax(mumax, v);
            }
        }
        printf("  lid used: %d panels, area %.4f m^2, y centroid %.3e m, mirrored %d/%d (area unmirrored %.4f); "
               "mean |mu| %.3e, max %.3e\n",
               M->npanel - nw, alid, ylid / alid, nmatch[GF_PART_LID], ntot[GF_PART_LID], amiss[GF_PART_LID],
               mu / alid / 6, mumax);
    }
    gf_bem_result_free(&r);
    gf_tug_bench_free(&tb);
    return 0;
}
