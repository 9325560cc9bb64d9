/* The tug with all its appendages (cases/tug.cfg, 16 m depth): the consistency checks of
 * solver/bem/bem_checks.h and the mesh convergence of roll.
 *   - A and B symmetric (|A_ij - A_ji| <= 1e-3 max|A|), B positive semi-definite;
 *   - excitation by diffraction = by the Haskind relation (target 1 %);
 *   - damping = energy flux from the diffraction excitation over 36 headings, and from the
 *     Haskind (far-field) excitation of the radiation potentials over 72 headings (target 1 %);
 *   - with three sizes or more: A44, B44 and |X4| in beam seas (heading 90) per frequency,
 *     the observed order (Richardson, postproc/convergence.h) on the NOMINAL panel size
 *     mesh.size, the extrapolated value and the change between the finest two.
 * The default tug keeps tug.panels_across panels across its thin appendages at sizes from
 * tug.panels_across_size (0.5 m) up (their panels do not refine there, and the hull around
 * them is graded from their size), so a size sequence above 0.5 m refines the hull only;
 * below it the appendages refine with the hull (--set tug.panels_across_size=1: below 1 m). --set tug.propeller_blades=0 --set mesh.symmetry=y: the tug
 * without blades as a port half (two symmetry blocks; A_ij = 0 exactly between modes of
 * opposite symmetry). --set tug.bilge_keels=false etc. leaves an appendage out;
 * --set tug.tip_panel_ratio=R sets the panels across the blades' tip clearance (R times
 * tug.tip_clearance; 0: the blade and nozzle sizes alone).
 * Reference point: the centre of gravity with KG from the case's GM_T (gf_mesh_case_stability).
 * The w = 0 / w = inf limits are not solved. CPU time is process CPU time (run with
 * OMP_NUM_THREADS=1 on a loaded machine).
 * The linear solver is the case's bem.solver (auto|lu|gmres, as for `gyroflume bem`) and
 * bem.gmres_tol: e.g. --set bem.solver='"lu"' forces the dense LU at any size. The run prints
 * the solver used, the GMRES iterations, the memory planned and the peak RSS.
 * Usage: bench_bem_checks [--omega w1,w2,...] [--panels-across N] [--lid default|auto|none] [--set key=value]... [size ...]   (default: size 2 m,
 *        w = 1.0, 1.65, 2.2 rad/s, i.e. T = 6.3, 3.8 (roll resonance), 2.9 s) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cases/case.h"
#include "mesh/hydrostatics.h"
#include "solver/setup/mesh_case.h"
#include "postproc/convergence.h"
#include "solver/bem/bem.h"
#include "solver/bem/bem_checks.h"
#include "solver/cli/progress.h"
#include "tests/support/tug_bench.h"

#define NHEAD 36
#define NFAR 72
#define MAXF 16
#define MAXS 8

static const char *mode_name[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

/* A 6 x 6 row-major matrix, one row a line */
static void print_matrix(const double *M)
{
    for (int i = 0; i < 6; i++) {
        printf("     ");
        for (int j = 0; j < 6; j++)
            printf(" %12.5g", M[i * 6 + j]);
        printf("\n");
    }
}

/* |M_ij - M_ji| / max|M| of every pair, then M itself (name "A" or "B", units of its blocks) */
static void print_asymmetry(const char *name, const double *M, const char *units)
{
    double mmax = 0;
    for (int q = 0; q < 36; q++)
        mmax = fmax(mmax, fabs(M[q]));
    printf("    |%s_ij - %s_ji| / max|%s| (max|%s| %.4g):", name, name, name, name, mmax);
    for (int i = 0; i < 6; i++)
        for (int j = i + 1; j < 6; j++)
            printf(" %d%d %.1e", i + 1, j + 1, fabs(M[i * 6 + j] - M[j * 6 + i]) / mmax);
    printf("\n    %s (%s):\n", name, units);
    print_matrix(M);
}

int main(int argc, char **argv)
{
    double sizes[MAXS], omega[MAXF] = {1.0, 1.65, 2.2};
    int ns = 0, nf = 3, across = 0;
    const char *lid = "default";
    const char *sets[16];
    int nset = 0;
    for (int a = 1; a < argc; a++) {
        if (!strcmp(argv[a], "--omega") && a + 1 < argc) {
            nf = 0;
            for (char *s = strtok(argv[++a], ","); s && nf < MAXF; s = strtok(NULL, ","))
                omega[nf++] = atof(s);
        } else if (!strcmp(argv[a], "--panels-across") && a + 1 < argc)
            across = atoi(argv[++a]);
        else if (!strcmp(argv[a], "--lid") && a + 1 < argc)
            lid = argv[++a];
        else if (!strcmp(argv[a], "--set") && a + 1 < argc && nset < 16)
            sets[nset++] = argv[++a];
        else if (ns < MAXS)
            sizes[ns++] = atof(argv[a]);
    }
    if (ns == 0)
        sizes[ns++] = 2.0;
    double hd[NHEAD];
    for (int b = 0; b < NHEAD; b++)
        hd[b] = b * 360.0 / NHEAD;
    int b90 = 9; /* heading 90 deg: beam seas from starboard */
    double heff[MAXS], A44[MAXS][MAXF], B44[MAXS][MAXF], X4[MAXS][MAXF];
    printf("bench_bem_checks: tug, %d headings (every %g deg) for the energy relation, %d for the far field\n", NHEAD,
           360.0 / NHEAD, NFAR);
    fflush(stdout);
    for (int s = 0; s < ns; s++) {
        gf_error err = {0};
        const char *all[17];
        char across_set[64];
        int nall = 0;
        if (across > 0) {
            snprintf(across_set, sizeof across_set, "tug.panels_across=%d", across);
            all[nall++] = across_set;
        }
        for (int k = 0; k < nset; k++)
            all[nall++] = sets[k];
        gf_tug_bench tb;
        double t0 = gf_cpu_time();
        if (gf_tug_bench_setup("bench_bem_checks", sizes[s], all, nall, &tb))
            return 1;
        const gf_case *c = tb.c;
        const gf_mesh *m = tb.m;
        double t_mesh = gf_cpu_time() - t0;
        gf_bem_options o;
        gf_tug_bench_options(&tb, lid, &o);
        o.nfreq = nf;
        o.omega = omega;
        o.nheading = NHEAD;
        o.heading = hd;
        gf_bem_result *r = NULL;
        t0 = gf_cpu_time();
        if (gf_bem_solve(m, &o, &r, &err)) {
            fprintf(stderr, "bench_bem_checks: size %g: %s\n", sizes[s], err.message);
            return 1;
        }
        double t_bem = gf_cpu_time() - t0, area = 0;
        for (int q = 0; q < r->npanel_wetted; q++)
            area += r->mesh->area[q];
        heff[s] = sqrt(area / r->npanel_wetted);
        printf("\nsize %g m: %d wetted panels (effective size %.3f m), %d lid (%d dropped; irregular frequencies "
               "estimated above %.2f rad/s), %d unknowns x %d block(s), depth %g m, ref (%.3f, %.3f, %.3f)\n",
               sizes[s], r->npanel_wetted, heff[s], r->nlid, r->nlid_dropped, r->omega_irregular, r->nunknown,
               r->nblock, o.depth, o.ref[0], o.ref[1], o.ref[2]);
        {
            int count[GF_PART_COUNT] = {0};
            for (int q = 0; q < m->npanel; q++)
                if (m->part[q] >= 0 && m->part[q] < GF_PART_COUNT)
                    count[m->part[q]]++;
            printf("  panels per part:");
            for (int p = 0; p < GF_PART_COUNT; p++)
                if (count[p])
                    printf(" %s %d", gf_part_name(p), count[p]);
            printf("\n");
        }
        printf("  CPU time: mesh %.1f s, BEM %.1f s (%.1f s per frequency; assembly %.1f s, solve %.1f s wall)\n",
               t_mesh, t_bem, t_bem / nf, r->time_assembly, r->time_solve);
        printf("  solver %s (bem.solver %s; %d GMRES iterations at most), factorisation %.3g flops per frequency; "
               "Rankine integrals %.1f s CPU once (%.2f GiB kept); memory planned %.2f GiB, peak RSS %.2f GiB; wall %.1f s\n",
               r->solver, gf_case_string(c, "bem.solver"), r->gmres_iterations, r->factor_flops, r->cpu_rankine, r->memory_rankine / 1073741824.0,
               r->memory_planned / 1073741824.0, gf_memory_peak() / 1073741824.0, r->time_total);
        for (int f = 0; f < nf; f++) {
            gf_bem_consistency k;
            double t1 = gf_cpu_time();
            if (gf_bem_consistency_at(r, f, NFAR, &k, &err)) {
                fprintf(stderr, "bench_bem_checks: %s\n", err.message);
                return 1;
            }
            double t_chk = gf_cpu_time() - t1;
            double wh, we, wf;
            gf_bem_consistency_worst(&k, 0.01, &wh, &we, &wf);
            printf("  w %.3f rad/s (T %.2f s, k %.4f, kh %.2f): |A_ij-A_ji|/max|A| %.2e %s (%d%d), |B_ij-B_ji|/max|B| "
                   "%.2e %s (%d%d), eig_min(B)/eig_max %+.1e %s (checks %.2f s CPU)\n",
                   omega[f], 2 * M_PI / omega[f], k.wavenumber, k.wavenumber * o.depth, k.symmetry_added_mass,
                   k.symmetry_added_mass <= 1e-3 ? "ok" : "MISSED", k.symmetry_pair[0][0] + 1,
                   k.symmetry_pair[0][1] + 1, k.symmetry_damping, k.symmetry_damping <= 1e-3 ? "ok" : "MISSED",
                   k.symmetry_pair[1][0] + 1, k.symmetry_pair[1][1] + 1, k.damping_eig_min,
                   k.damping_eig_min >= -1e-6 ? "ok" : "MISSED", t_chk);
            const double *Am = r->hydro->added_mass + gf_hydro_ij(f, 0, 0);
            int pi = k.symmetry_pair[0][0], pj = k.symmetry_pair[0][1];
            printf("    A%d%d %.6g  A%d%d %.6g\n", pi + 1, pj + 1, Am[pi * 6 + pj], pj + 1, pi + 1, Am[pj * 6 + pi]);
            print_asymmetry("A", Am, "kg, kg m, kg m^2");
            print_asymmetry("B", r->hydro->damping + gf_hydro_ij(f, 0, 0), "kg/s, kg m/s, kg m^2/s");
            for (int i = 0; i < 6; i++)
                printf("    %-5s max|X| %10.4g  Haskind %7.3f%%   B_jj %11.4g  energy %+8.3f%%  far field %+8.3f%%\n",
                       mode_name[i], k.excitation_scale[i], 100 * k.haskind_error[i], k.damping_diag[i],
                       100 * k.energy_error[i], 100 * k.farfield_error[i]);
            printf("    worst over modes >= 1%% of their kind: Haskind %.3f%% %s, energy %.3f%% %s, far field %.3f%% "
                   "%s; whole matrix vs energy %.2e, vs far field %.2e of max B_jj\n",
                   100 * wh, wh <= 0.01 ? "ok" : "MISSED", 100 * we, we <= 0.01 ? "ok" : "MISSED", 100 * wf,
                   wf <= 0.01 ? "ok" : "MISSED", k.energy_matrix_error, k.farfield_matrix_error);
            const gf_hydro *h = r->hydro;
            A44[s][f] = h->added_mass[gf_hydro_ij(f, 3, 3)];
            B44[s][f] = h->damping[gf_hydro_ij(f, 3, 3)];
            X4[s][f] = cabs(h->excitation[gf_hydro_fhm(h, f, b90, 3)]);
            printf("RESULT size %g panels %d heff %.4f w %.4f A44 %.6e B44 %.6e |X4(90)| %.6e\n", sizes[s],
                   r->npanel_wetted, heff[s], omega[f], A44[s][f], B44[s][f], X4[s][f]);
        }
        fflush(stdout);
        gf_bem_result_free(&r);
        gf_tug_bench_free(&tb);
    }
    if (ns >= 3) {
        printf("\nconvergence on the nominal size (three finest %g, %g, %g m; effective %.3f, %.3f, %.3f m)\n", sizes[ns - 3],
               sizes[ns - 2], sizes[ns - 1], heff[ns - 3], heff[ns - 2], heff[ns - 1]);
        const char *qn[3] = {"A44 (kg m^2)", "B44 (N m s)", "|X4| beam (N m/m)"};
        for (int f = 0; f < nf; f++)
            for (int q = 0; q < 3; q++) {
                double hh[3], v[3];
                for (int k = 0; k < 3; k++) {
                    hh[k] = sizes[ns - 3 + k];
                    v[k] = q == 0 ? A44[ns - 3 + k][f] : q == 1 ? B44[ns - 3 + k][f] : X4[ns - 3 + k][f];
                }
                gf_richardson rr;
                gf_richardson_estimate(hh, v, &rr);
                printf("  w %.3f %-18s %12.5g %12.5g %12.5g  %-11s order %5.2f  extrapolated %12.5g  change "
                       "%.2f%%\n",
                       omega[f], qn[q], v[0], v[1], v[2], gf_richardson_status_name(rr.status), rr.order,
                       rr.extrapolated, 100 * rr.rel_change);
            }
    }
    return 0;
}
