/* Frequency-domain BEM: direct (Green's identity) formulation, extended BIE with an interior
 * lid, symmetry blocks, LU or GMRES. Equations and conventions are in solver/bem/bem.h. */
#include "solver/bem/bem.h"
#include "solver/bem/bem_hmatrix.h"

#include <cblas.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include <string.h>
#include <time.h>

#include "mesh/mesh_ops.h"
#include "solver/base/clock.h"
#include "solver/base/dispersion.h"
#include "solver/base/lapack.h"
#include "solver/bem/field.h"
#include "solver/green/green.h"
#include "solver/mpi/dist_lu.h"

#define FOUR_PI (4.0 * M_PI)
/* right-hand sides per row kept on the stack in the row loop (more are allocated) */
#define GF_BEM_MAX_RHS_ROW 64

void gf_bem_options_init(gf_bem_options *opt)
{
    memset(opt, 0, sizeof *opt);
    opt->rho = 1025.0;
    opt->g = 9.81;
    opt->depth = INFINITY;
    opt->limits = 1;
    opt->lid = GF_BEM_LID_DEFAULT;
    opt->compressed.tol = 1e-5;
    opt->compressed.eta = 1.0;
    opt->compressed.leaf = 64;
    opt->compressed.max_rank = 128;
    opt->compressed.plan_rank = 16;
}

static int is_compressed(const gf_bem_options *opt) { return opt->linear.method == GF_LINEAR_COMPRESSED; }

void gf_bem_result_free(gf_bem_result **r)
{
    if (!r || !*r)
        return;
    gf_hydro_free(&(*r)->hydro);
    gf_mesh_free(&(*r)->mesh);
    free((*r)->haskind);
    free((*r)->radiation_potential);
    free((*r)->diffraction_potential);
    free((*r)->rank_memory_peak);
    free(*r);
    *r = NULL;
}

/* ---------------------------------------------------------------- geometry */

/* The whole body from its stored sector (wetted panels first, then lid panels), by
 * gf_mesh_expand_symmetry with no vertex shared (tolerance < 0): copy g holds every vertex and
 * panel of m, panel for panel the image g of chi() below (image panels in the vertex order of
 * gf_mesh_mirror_order, so the image's centroid, mean plane and quadrature points mirror the
 * panel's). Its panels are then put in the order of full_index(): the wetted panels of every
 * image, then the lid panels of every image, each in the stored order. */
static gf_mesh *whole_body(const gf_mesh *m, gf_error *err)
{
    gf_mesh *w = NULL;
    if (gf_mesh_expand_symmetry(m, -1.0, &w, err))
        return NULL;
    int *panel = gf_malloc(4 * (size_t)w->npanel, sizeof *panel, err);
    int *part = panel ? gf_malloc((size_t)w->npanel, sizeof *part, err) : NULL;
    if (!part) {
        free(panel);
        gf_mesh_free(&w);
        return NULL;
    }
    int q = 0;
    for (int lid = 0; lid < 2; lid++)
        for (int p = 0; p < w->npanel; p++)
            if ((w->part[p] == GF_PART_LID) == lid) {
                memcpy(panel + 4 * (size_t)q, w->panel + 4 * (size_t)p, sizeof(int) * 4);
                part[q++] = w->part[p];
            }
    memcpy(w->panel, panel, sizeof(int) * 4 * (size_t)w->npanel);
    memcpy(w->part, part, sizeof(int) * (size_t)w->npanel);
    free(panel);
    free(part);
    if (gf_mesh_update_geometry(w, err))
        gf_mesh_free(&w);
    return w;
}

static int nimages(int symmetry) { return symmetry == GF_SYM_XY ? 4 : (symmetry == GF_SYM_X || symmetry == GF_SYM_Y) ? 2 : 1; }

/* Mirror signs (sx, sy) of image g for a symmetry. */
static void image_signs(int symmetry, int g, int *sx, int *sy)
{
    *sx = 1;
    *sy = 1;
    if (symmetry == GF_SYM_Y)
        *sy = g ? -1 : 1;
    else if (symmetry == GF_SYM_X)
        *sx = g ? -1 : 1;
    else if (symmetry == GF_SYM_XY) {
        *sy = (g & 1) ? -1 : 1;
        *sx = (g & 2) ? -1 : 1;
    }
}

/* Character of parity p at image g: parity p has sign (p & 1 ? -1 : 1) under the y flip
 * and (p & 2 ? -1 : 1) under the x flip (for GF_SYM_X the single flip is x, bit 0). */
static double chi(int symmetry, int p, int g)
{
    int sx, sy;
    image_signs(symmetry, g, &sx, &sy);
    double c = 1;
    if (symmetry == GF_SYM_X) {
        if ((p & 1) && sx < 0)
            c = -c;
    } else {
        if ((p & 1) && sy < 0)
            c = -c;
        if ((p & 2) && sx < 0)
            c = -c;
    }
    return c;
}

/* ---------------------------------------------------------------- checks */

static int count_lid(const gf_mesh *m)
{
    int n = 0;
    for (int p = 0; p < m->npanel; p++)
        n += m->part[p] == GF_PART_LID;
    return n;
}

int gf_bem_check(const gf_mesh *mesh, const gf_bem_options *opt, gf_error *err)
{
    if (!mesh || !opt)
        return GF_ERROR(err, GF_EINVAL, "bem: need a mesh and options");
    if (!(opt->rho > 0) || !(opt->g > 0))
        return GF_ERROR(err, GF_EINVAL, "bem: rho and g must be positive (got %g, %g)", opt->rho, opt->g);
    if (!(opt->depth > 0))
        return GF_ERROR(err, GF_EINVAL, "bem: water depth must be positive or inf (got %g)", opt->depth);
    if (isfinite(opt->depth) && !(opt->depth <= GF_GREEN_DEPTH_MAX))
        return GF_ERROR(err, GF_EINVAL, "bem: water depth %g m beyond %g m (give inf for deep water)", opt->depth,
                        GF_GREEN_DEPTH_MAX);
    for (int k = 0; k < 3; k++)
        if (!isfinite(opt->ref[k]))
            return GF_ERROR(err, GF_EINVAL, "bem: reference point (the centre of gravity unless set apart) is not finite");
    if (opt->nfreq < 0 || (opt->nfreq > 0 && !opt->omega) || opt->nheading < 0 || (opt->nheading > 0 && !opt->heading))
        return GF_ERROR(err, GF_EINVAL, "bem: frequency or heading list missing");
    if (opt->nfreq == 0 && !opt->limits)
        return GF_ERROR(err, GF_EINVAL, "bem: nothing to solve (no frequencies and no limits)");
    for (int f = 0; f < opt->nfreq; f++) {
        if (!(opt->omega[f] > 0) || !isfinite(opt->omega[f]))
            return GF_ERROR(err, GF_EINVAL,
                            "bem: frequency %d is %g rad/s; frequencies must be finite and > 0 (the limits w = 0 and "
                            "w = inf are solved separately)",
                            f + 1, opt->omega[f]);
        if (f > 0 && !(opt->omega[f] > opt->omega[f - 1]))
            return GF_ERROR(err, GF_EINVAL, "bem: frequencies must increase (w[%d] = %g after %g)", f + 1, opt->omega[f],
                            opt->omega[f - 1]);
    }
    for (int b = 0; b < opt->nheading; b++)
        if (!isfinite(opt->heading[b]))
            return GF_ERROR(err, GF_EINVAL, "bem: heading %d is not finite", b + 1);
    if (opt->lid < GF_BEM_LID_DEFAULT || opt->lid > GF_BEM_LID_NONE)
        return GF_ERROR(err, GF_EINVAL, "bem: unknown lid mode %d", opt->lid);
    if (mesh->npanel <= 0 || !mesh->normal || !mesh->area)
        return GF_ERROR(err, GF_EINVAL, "bem: mesh '%s' has no panels", mesh->name);
    double scale = 0, zmin = INFINITY;
    for (int v = 0; v < mesh->nvertex; v++)
        for (int k = 0; k < 3; k++)
            scale = fmax(scale, fabs(mesh->vertex[3 * v + k]));
    double tol = 1e-6 * fmax(scale, 1e-3);
    int nwet = 0, bad_lid = -1;
    for (int p = 0; p < mesh->npanel; p++) {
        int nv = gf_mesh_panel_nvertex(mesh, p), lid = mesh->part[p] == GF_PART_LID;
        if (!(mesh->area[p] > 0))
            return GF_ERROR(err, GF_EINVAL, "bem: mesh '%s' panel %d has zero area (degenerate)", mesh->name, p + 1);
        for (int a = 0; a < nv; a++) {
            double z = mesh->vertex[3 * mesh->panel[4 * p + a] + 2];
            zmin = fmin(zmin, z);
            if (z > tol)
                return GF_ERROR(err, GF_EINVAL,
                                "bem: mesh '%s' panel %d has a vertex above the free surface (z = %g m); the BEM needs "
                                "the wetted surface only (z <= 0)",
                                mesh->name, p + 1, z);
            if (lid && fabs(z) > tol)
                return GF_ERROR(err, GF_EINVAL, "bem: mesh '%s' lid panel %d is not on z = 0 (vertex z = %g m)",
                                mesh->name, p + 1, z);
        }
        if (lid && mesh->normal[3 * p + 2] < 0.99 && bad_lid < 0)
            bad_lid = p;
        nwet += !lid;
    }
    if (nwet == 0)
        return GF_ERROR(err, GF_EINVAL, "bem: mesh '%s' has no wetted panels", mesh->name);
    if (isfinite(opt->depth) && -zmin > opt->depth - tol)
        return GF_ERROR(err, GF_EINVAL,
                        "bem: water depth %g m is shallower than the draft %g m of mesh '%s' (the body must not touch "
                        "the sea bed)",
                        opt->depth, -zmin, mesh->name);
    /* the reference point within GF_BEM_REF_REACH body sizes of the origin: farther, r x n of the
     * rotational modes dwarfs the translations and the moments lose every digit */
    for (int k = 0; k < 3; k++)
        if (fabs(opt->ref[k]) > GF_BEM_REF_REACH * scale)
            return GF_ERROR(err, GF_EINVAL,
                            "bem: reference point (%g, %g, %g) m (the centre of gravity unless set apart) lies beyond %g "
                            "times the extent %g m of mesh '%s'",
                            opt->ref[0], opt->ref[1], opt->ref[2], GF_BEM_REF_REACH, scale, mesh->name);
    /* Resolution: where the largest panel spans more than GF_BEM_MAX_PANEL_WAVES wavelengths the
     * wave part oscillates many times across a panel, its quadrature's work grows like (k a)^2 per
     * pair, and the result is meaningless anyway (6 panels per wavelength are needed): refused. */
    {
        double dmax = 0;
        int pmax = 0;
        for (int p = 0; p < mesh->npanel; p++) {
            int nv = gf_mesh_panel_nvertex(mesh, p);
            for (int a = 0; a < nv; a++)
                for (int b2 = a + 1; b2 < nv; b2++) {
                    const double *va = mesh->vertex + 3 * mesh->panel[4 * p + a], *vb = mesh->vertex + 3 * mesh->panel[4 * p + b2];
                    double d = sqrt((va[0] - vb[0]) * (va[0] - vb[0]) + (va[1] - vb[1]) * (va[1] - vb[1]) +
                                    (va[2] - vb[2]) * (va[2] - vb[2]));
                    if (d > dmax)
                        dmax = d, pmax = p;
                }
        }
        for (int f = 0; f < opt->nfreq && dmax > 0; f++) {
            double k = gf_wavenumber(opt->omega[f], opt->depth, opt->g);
            if (!(k * dmax <= 2 * M_PI * GF_BEM_MAX_PANEL_WAVES)) {
                /* the largest frequency allowed: k dmax = 2 pi GF_BEM_MAX_PANEL_WAVES */
                double kmax = 2 * M_PI * GF_BEM_MAX_PANEL_WAVES / dmax;
                double wmax = sqrt(opt->g * kmax * (isfinite(opt->depth) ? tanh(kmax * opt->depth) : 1.0));
                return GF_ERROR(err, GF_EINVAL,
                                "bem: frequency %d, w = %g rad/s: its wavelength %.3g m is shorter than 1/%g of the "
                                "largest panel of mesh '%s' (panel %d, %.3g m across), beyond which the wave part "
                                "cannot be integrated with bounded work; the highest frequency this mesh allows is "
                                "%.4g rad/s (a finer mesh for higher ones: 6 panels per wavelength resolve them)",
                                f + 1, opt->omega[f], 2 * M_PI / k, GF_BEM_MAX_PANEL_WAVES, mesh->name, pmax + 1, dmax,
                                wmax);
            }
        }
    }
    /* Closure and orientation: int x n_x = int y n_y = int z n_z = V > 0 over the wetted
     * surface of the whole body closed by the waterplane (exact for flat panels). The
     * half or quarter stored are mirrored by weighting: the x/y flux terms of a symmetric
     * body double exactly like the volume. */
    double vol[3] = {0, 0, 0}, wet = 0;
    for (int p = 0; p < mesh->npanel; p++) {
        if (mesh->part[p] == GF_PART_LID)
            continue;
        for (int k = 0; k < 3; k++)
            vol[k] += mesh->centroid[3 * p + k] * mesh->normal[3 * p + k] * mesh->area[p];
        wet += mesh->area[p];
    }
    /* For a stored half (y >= 0), the symmetry plane is open: int y n_y misses nothing
     * there (y = 0), and likewise x n_x on x = 0, so the three fluxes still agree. */
    double vref = fmax(fabs(vol[2]), 1e-300);
    if (vol[2] <= 0 || vol[0] <= 0 || vol[1] <= 0)
        return GF_ERROR(err, GF_EINVAL,
                        "bem: mesh '%s' encloses a negative or zero volume (int x n_x, y n_y, z n_z = %g, %g, %g m^3): "
                        "the normals point into the body (inside-out) or the surface is open",
                        mesh->name, vol[0], vol[1], vol[2]);
    double spread = fmax(fabs(vol[0] - vol[2]), fabs(vol[1] - vol[2])) / vref;
    (void)wet;
    if (spread > 1e-2) /* allowance for non-planar quads */
        return GF_ERROR(err, GF_EINVAL,
                        "bem: mesh '%s' is not closed at the waterline: the divergence-theorem volumes int x n_x, "
                        "y n_y, z n_z = %g, %g, %g m^3 differ by %.2g%% (expected equal for a closed surface; holes, "
                        "missing panels or flipped normals)",
                        mesh->name, vol[0], vol[1], vol[2], 100 * spread);
    if (bad_lid >= 0 && opt->lid != GF_BEM_LID_NONE && opt->lid != GF_BEM_LID_AUTO)
        return GF_ERROR(err, GF_EINVAL, "bem: mesh '%s' lid panel %d normal must point up (+z), got n_z = %g",
                        mesh->name, bad_lid + 1, mesh->normal[3 * bad_lid + 2]);
    return GF_OK;
}

/* Horizontal distance of c to the nearest of the nseg waterline segments (x0, y0, x1, y1). */
static double waterline_distance(const double *seg, int nseg, const double c[2])
{
    double d = INFINITY;
    for (int s = 0; s < nseg; s++) {
        const double *e = seg + 4 * s;
        double ex = e[2] - e[0], ey = e[3] - e[1], l2 = ex * ex + ey * ey;
        double t = l2 > 0 ? ((c[0] - e[0]) * ex + (c[1] - e[1]) * ey) / l2 : 0;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        d = fmin(d, hypot(c[0] - e[0] - t * ex, c[1] - e[1] - t * ey));
    }
    return d;
}

/* ---------------------------------------------------------------- the solve */

typedef struct job {
    double omega; /* rad/s; 0 and INFINITY for the limits */
    double K;     /* w^2 / g */
    int slot;     /* frequency index, or -1 (w = 0), -2 (w = inf) */
} job;

typedef struct problem {
    const gf_bem_options *opt;
    const gf_bem_kernel *kernel;
    int symmetry, nimg, nw, nl;   /* stored wetted and lid panels */
    gf_mesh *full;                /* the whole body: wetted panels of all images, then lids (full_index) */
    int nfull_w;                  /* wetted panels of the whole body */
    double (*gnormal)[6];         /* [full wetted][6] generalised normals */
    gf_panel *pan[4];             /* [nimg][nw + nl] prepared panels of each image */
    gf_panel_brief *brief[4];     /* [nimg][nw + nl] their packed one-point-rule data */
    double (*fc)[3], (*fn)[3], *fa; /* [full wetted] centroid, normal, area of the prepared panels */
    int threads_outer, threads_inner;
    int ncache;                   /* Rankine groups cached (0: none) */
    double *cache_S[GF_BEM_MAX_RANKINE]; /* [npar][na][na] group t of S, parity-combined (na = nw + nl) */
    double *cache_D[GF_BEM_MAX_RANKINE]; /* [npar][na][nw] group t of D (body columns only) */
    int cpu_clock;                /* clock of the CPU timings (process, or thread in frequency-parallel mode) */
    size_t memory_avail;          /* bytes allowed (options, or MemAvailable at the start; 0: unknown) */
    gf_bem_result *res;
    double *amat;                 /* [nslot][36] complex force coefficients re part bookkeeping */
    long prog_base;               /* progress steps done before the current step (PROGRESS_STEPS per frequency) */
    long prog_total;              /* steps of the run (0: progress per frequency only, frequency-parallel mode) */
    /* The distributed run (nrank > 1): this rank holds the rows of block-cyclic blocks of nb rows
     * (solver/mpi/dist_lu.h) of every system matrix and of the Rankine cache */
    const gf_comm *comm;
    int nrank, nb;
    int *row_local;               /* [nw + nl] index of row i among this rank's rows, -1 if another rank's;
                                     NULL: this process holds every row */
    int nrow_cache;               /* rows of the Rankine cache held (nw + nl serial) */
} problem;

/* Index of row i among the rows this process holds (-1: another rank's). */
static int local_row(const problem *P, int i) { return P->row_local ? P->row_local[i] : i; }
/* Rows of an n-row system this process holds. */
static int held_rows(const problem *P, int n)
{
    return P->nrank > 1 ? gf_dist_rows(n, P->nb, gf_comm_rank(P->comm), P->nrank) : n;
}

/* Progress steps per frequency (and for the Rankine cache): the assembly, which is most of a large
 * problem's time, reports its rows in PROGRESS_STEPS - 1 of them, the solve the last. */
#define PROGRESS_STEPS 64

/* Within a step of PROGRESS_STEPS: part done of n (from thread 0 only: the callback is called from
 * one thread at a time). */
static void progress_within(const problem *P, long part, long n)
{
    const gf_bem_options *o = P->opt;
    if (!o->progress || !P->prog_total || n <= 0 || omp_get_thread_num() != 0)
        return;
    o->progress(o->progress_user, P->prog_base + (PROGRESS_STEPS - 1) * part / n, P->prog_total);
}

/* Index in the full mesh of stored panel j (wetted j < nw, else lid) in image g. */
static int full_index(const problem *P, int g, int j)
{
    return j < P->nw ? g * P->nw + j : P->nimg * P->nw + g * P->nl + (j - P->nw);
}

static double cpu_time(int clock)
{
    struct timespec ts;
    clock_gettime(clock, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* gf_malloc for the big arrays (system matrix, Rankine cache: hundreds of MB at 6000 unknowns),
 * asking the kernel for transparent huge pages: with 4 kB pages the first touch faults once per
 * page (140 000 times for a 5978^2 complex matrix), a sizeable part of the assembly, and the TLB
 * misses of the row-by-row writes and of the factorisation fall with 2 MB pages.
 * Advice only (it may be refused: THP off, or no madvise); the memory and the numbers are the same. */
static void *alloc_big(size_t n, size_t size, gf_error *err)
{
    void *p = gf_alloc_huge_pages(n, size);
    return p ? p : gf_malloc(n, size, err);
}

/* Record the first error of a parallel loop. */
static void first_error(int *fail, gf_error *kerr, const gf_error *e, int i, int j, double omega)
{
#pragma omp critical(gf_bem_err)
    {
        if (!*fail) {
            *kerr = *e;
            if (kerr->code && j >= 0)
                gf_error_prefix(kerr, "bem: panel %d at the centroid of panel %d, w = %g rad/s", j + 1, i + 1, omega);
            else if (kerr->code)
                gf_error_prefix(kerr, "bem: the row of panel %d, w = %g rad/s", i + 1, omega);
            if (!kerr->code)
                GF_ERROR(kerr, GF_ENUMERIC,
                         "bem: panel influence of panel %d at the centroid of panel %d is not finite (w = %g rad/s)",
                         j + 1, i + 1, omega);
        }
        *fail = 1;
    }
}

/* The frequency-independent Rankine groups of the kernel for every (row, column, parity), once
 * per mesh: cache_S[t][p][i][j] = sum_g chi_p(g) S_t(x_i, panel g(j)), likewise D for the body
 * columns. Rows and columns run over all stored panels (wetted then lid); the limits, which have
 * no lid, use the leading nw x nw part. */
static int rankine_cache_build(problem *P, int threads, gf_error *err)
{
    int nw = P->nw, na = nw + P->nl, nimg = P->nimg, nt = P->ncache;
    size_t NA = (size_t)na, NW = (size_t)nw, MR = (size_t)P->nrow_cache;
    double depth = P->opt->depth;
    double(*xc)[3] = gf_malloc(NA, sizeof *xc, err);
    if (!xc)
        return err->code;
    for (int i = 0; i < na; i++)
        memcpy(xc[i], P->pan[0][i].centroid, sizeof xc[i]);
    int fail = 0;
    gf_error kerr = {0};
    /* By chunks of CHUNK rows, each column's image panels prepared once per chunk (the kernel's
     * batch call): the cache is written row by row in cache-sized pieces (writing whole columns
     * at once would touch one cache line per entry, costing several times the integrals) */
    enum { CHUNK = 32 }; /* divides GF_DIST_LU_NB */
    const int nchunk = (na + CHUNK - 1) / CHUNK;
    long ndone = 0;
#pragma omp parallel num_threads(threads)
    {
        double Sv[CHUNK], Dv[CHUNK];
#pragma omp for schedule(dynamic, 1)
        for (int ic = 0; ic < nchunk; ic++) {
            if (fail)
                continue;
            long nd;
#pragma omp atomic capture
            nd = ++ndone;
            progress_within(P, nd - 1, nchunk);
            int i0 = ic * CHUNK, i1 = i0 + CHUNK < na ? i0 + CHUNK : na, nb = i1 - i0;
            if (local_row(P, i0) < 0) /* another rank's rows (a chunk lies within one block) */
                continue;
            for (int t = 0; t < nt; t++)
                for (int j = 0; j < na; j++)
                    for (int g = 0; g < nimg; g++) {
                        P->kernel->rankine(P->kernel->user, depth, t, &P->pan[g][j], nb,
                                           (const double(*)[3])(xc + i0), Sv, Dv);
                        for (int b = 0; b < nb && !fail; b++)
                            if (!isfinite(Sv[b]) || !isfinite(Dv[b])) {
                                gf_error e = {0};
                                first_error(&fail, &kerr, &e, i0 + b, j, NAN);
                            }
                        for (int p = 0; p < nimg; p++) {
                            double c = chi(P->symmetry, p, g);
                            for (int b = 0; b < nb; b++) {
                                size_t i = (size_t)local_row(P, i0 + b);
                                double *cs = P->cache_S[t] + ((size_t)p * MR + i) * NA + (size_t)j;
                                *cs = (g ? *cs : 0.0) + c * Sv[b];
                                if (j < nw) {
                                    double *cd = P->cache_D[t] + ((size_t)p * MR + i) * NW + (size_t)j;
                                    *cd = (g ? *cd : 0.0) + c * Dv[b];
                                }
                            }
                        }
                    }
        }
    }
    free(xc);
    if (fail)
        return GF_ERROR(err, kerr.code ? kerr.code : GF_ENUMERIC, "%s", kerr.message);
    return GF_OK;
}

/* acc[r] -= (s0 + i s1) v[r], r < n, complex numbers as (re, im) two-lane vectors (GCC/Clang
 * vector extension, plain SSE2 lanes): the right-hand-side update of the assembly row,
 * re lane s0 v_re + (-s1) v_im, im lane s0 v_im + s1 v_re, i.e. the scalar operations
 * (s0 v_re - s1 v_im, s0 v_im + s1 v_re) in the same order: the same numbers. */
typedef double bem_v2d __attribute__((vector_size(16), may_alias));
static inline void rhs_sub(bem_v2d *acc, const bem_v2d *v, double s0, double s1, int n)
{
    const bem_v2d S0 = {s0, s0}, S1 = {-s1, s1};
    for (int r = 0; r < n; r++) {
        const bem_v2d x = v[r], xs = {x[1], x[0]};
        acc[r] -= S0 * x + S1 * xs;
    }
}

/* The linear solver's options for a system with nrhs right-hand sides: the caller's, with what
 * the automatic choice weighs (gf_linear_choose): the right-hand sides and, unless the caller
 * set one, the whole memory budget as the limit of the matrix and the solver's work (the rest
 * of the plan, e.g. the Rankine cache, is checked against the budget by gf_bem_solve). */
static gf_linear_options linear_options(const gf_bem_options *opt, int nrhs, size_t avail)
{
    gf_linear_options lo = opt->linear;
    lo.nrhs = nrhs;
    if (!lo.memory_limit)
        lo.memory_limit = avail;
    return lo;
}

/* Work space of one thread of jobs: the system matrix. */
typedef struct workspace {
    double complex *A;
    size_t capA; /* elements allocated */
} workspace;

/* What the steps of one job share. */
typedef struct job_state {
    problem *P;
    const job *J;
    int limit;                      /* w = 0 or w = inf: no lid, radiation only */
    int nw, na;                     /* body unknowns (phi on S_B) and all unknowns (and mu on S_L) per block */
    int nimg, npar;                 /* images and parities (equal) */
    int nh, nrhs;                   /* headings, right-hand sides (6 modes + headings) */
    int nfw;                        /* wetted panels of the whole body */
    size_t NA, NW;
    size_t NAC;                     /* row stride of the Rankine cache: stored panels per image */
    size_t MR;                      /* rows of each system matrix held (NA unless distributed) */
    double k;                       /* wavenumber */
    void *state;                    /* the kernel's state at this frequency */
    double c_prepare;               /* CPU time of the kernel's wave_row_prepare (its per-frequency set-up
                                       over the panels' reach: the Green function's tables) (s) */
    double complex *A;              /* [p][na][na] the system matrices (the work space's) */
    double complex *vn;             /* [p][rhs][nw] parity-projected normal velocities */
    double complex *vt;             /* [p][nw][nrhs] those of the active right-hand sides, first nact[p] used */
    int *act, nact[4];              /* [p][nrhs]: the right-hand sides each parity has */
    double complex *x;              /* [p][rhs][na] right-hand sides, then solutions */
    double complex *vfull;          /* [rhs][full wetted] v_n */
    double complex *phif;           /* [rhs][full wetted] phi */
    double complex *phiI;           /* [heading][full wetted] incident potential */
    int nt;                         /* Rankine groups cached */
    double coef[GF_BEM_MAX_RANKINE]; /* their coefficients at this frequency */
    double chit[4][4];              /* chi_p(g) */
    int by_row;                     /* the wave part a whole row at a time (kernel's wave_row) */
    int nrk;                        /* Rankine groups integrated in the assembly (by_row without the cache) */
    double rcoef[GF_BEM_MAX_RANKINE]; /* their coefficients */
} job_state;

/* The arrays of a job. The system matrix is kept from one job to the next (no page faults per
 * frequency), and made at once for the largest job of the run (the frequencies with their lid
 * rows): the limits go first with fewer unknowns, and growing it afterwards would touch fresh
 * pages a second time. */
static int job_alloc(job_state *S, workspace *ws, gf_error *err)
{
    const problem *P = S->P;
    size_t needA = is_compressed(P->opt) ? 0 : (size_t)S->npar * S->MR * S->NA; /* (compressed: no dense matrix) */
    if (needA && ws->capA < needA) {
        size_t na_most = (size_t)P->nw + (P->opt->nfreq > 0 ? (size_t)P->nl : 0); /* unknowns per block of the largest job */
        size_t most = (size_t)S->npar * (size_t)held_rows(P, (int)na_most) * na_most;
        most = most > needA ? most : needA;
        free(ws->A);
        ws->A = alloc_big(most, sizeof *ws->A, err);
        ws->capA = ws->A ? most : 0;
    }
    S->A = ws->A;
    size_t nfw = (size_t)S->nfw, nrhs = (size_t)S->nrhs;
    S->vn = gf_calloc((size_t)S->npar * S->NW * nrhs, sizeof *S->vn, err);
    S->x = gf_calloc((size_t)S->npar * S->NA * nrhs, sizeof *S->x, err);
    S->vfull = gf_malloc(nfw * nrhs, sizeof *S->vfull, err);
    S->phif = gf_malloc(nfw * nrhs, sizeof *S->phif, err);
    S->phiI = S->nh ? gf_malloc(nfw * (size_t)S->nh, sizeof *S->phiI, err) : NULL;
    if ((needA && !S->A) || !S->vn || !S->x || !S->vfull || !S->phif || (S->nh && !S->phiI))
        return err->code;
    return GF_OK;
}

static void job_free(job_state *S)
{
    S->P->kernel->release(S->P->kernel->user, S->state);
    free(S->vn);
    free(S->vt);
    free(S->act);
    free(S->x);
    free(S->vfull);
    free(S->phif);
    free(S->phiI);
}

/* Normal velocities on the whole wetted body: radiation n_j, diffraction -dphi_I/dn (and the
 * incident potential phi_I), then projected on the parities: v_p(j) = 1/nimg sum_g chi_p(g) v(g(j)). */
static void normal_velocities(job_state *S)
{
    const problem *P = S->P;
    const gf_bem_options *o = P->opt;
    int nfw = S->nfw, nh = S->nh, nrhs = S->nrhs, nimg = S->nimg, nw = S->nw;
    for (int q = 0; q < nfw; q++) {
        const double *n = P->fn[q];
        for (int m = 0; m < 6; m++)
            S->vfull[(size_t)m * nfw + q] = P->gnormal[q][m];
        for (int b = 0; b < nh; b++) {
            double complex ph, dph[3];
            gf_incident_wave(S->J->omega, S->k, o->depth, o->g, o->heading[b], P->fc[q], &ph, dph);
            S->vfull[(size_t)(6 + b) * nfw + q] = -(n[0] * dph[0] + n[1] * dph[1] + n[2] * dph[2]);
            S->phiI[(size_t)b * nfw + q] = ph;
        }
    }
    for (int p = 0; p < S->npar; p++)
        for (int r = 0; r < nrhs; r++)
            for (int j = 0; j < nw; j++) {
                double complex acc = 0;
                for (int g = 0; g < nimg; g++)
                    acc += chi(P->symmetry, p, g) * S->vfull[(size_t)r * nfw + (size_t)full_index(P, g, j)];
                S->vn[((size_t)p * nrhs + r) * S->NW + j] = acc / nimg;
            }
}

/* The right-hand sides a parity has: with a symmetry plane, half the radiation modes vanish
 * identically in each parity (e.g. sway, roll and yaw in the y-symmetric one: their normal
 * velocities are odd, so the projection is exactly zero), and the row assembly skips them
 * (their solutions stay zero). act[p][0 .. nact[p] - 1]: the modes and headings kept; vt: their
 * normal velocities contiguous per column, [p][nw][nrhs] with the first nact[p] used (the order
 * of the row assembly). */
static int active_rhs(job_state *S, gf_error *err)
{
    int npar = S->npar, nrhs = S->nrhs, nw = S->nw;
    size_t NW = S->NW;
    S->act = gf_malloc((size_t)npar * (size_t)nrhs, sizeof *S->act, err);
    S->vt = S->act ? gf_malloc((size_t)npar * NW * (size_t)nrhs, sizeof *S->vt, err) : NULL;
    if (!S->vt)
        return err->code;
    for (int p = 0; p < npar; p++)
        for (int r = 0; r < nrhs; r++) {
            const double complex *v = S->vn + ((size_t)p * nrhs + r) * NW;
            int nonzero = 0;
            for (int j = 0; j < nw && !nonzero; j++)
                nonzero = v[j] != 0;
            if (nonzero)
                S->act[(size_t)p * nrhs + S->nact[p]++] = r;
        }
    for (int p = 0; p < npar; p++)
        for (int q = 0; q < S->nact[p]; q++)
            for (int j = 0; j < nw; j++)
                S->vt[((size_t)p * NW + j) * nrhs + q] = S->vn[((size_t)p * nrhs + S->act[(size_t)p * nrhs + q]) * NW + j];
    return GF_OK;
}

/* What the rows share at this frequency: the coefficients of the cached Rankine groups (the
 * wave part is added per entry), the characters chi_p(g), the row path, and for the row path
 * without the cache the coefficients of the Rankine groups integrated per chunk of rows and the
 * kernel's shared row data (the row tables' mapped depths of the panels). */
static int assembly_coefficients(job_state *S, gf_error *err)
{
    const problem *P = S->P;
    const gf_bem_kernel *K = P->kernel;
    int rc = GF_OK;
    S->nt = P->ncache;
    for (int t = 0; t < S->nt && !rc; t++)
        rc = K->rankine_coef(S->state, t, &S->coef[t], err);
    if (rc)
        return rc;
    for (int p = 0; p < S->npar; p++)
        for (int g = 0; g < S->nimg; g++)
            S->chit[p][g] = chi(P->symmetry, p, g);
    /* the wave part a whole row at a time where the kernel can (fast path of the one-point rule);
     * without the Rankine cache, the Rankine groups per entry through the kernel's rankine() */
    S->by_row = K->wave_row && K->wave && K->rankine && K->rankine_coef && K->rankine_count;
    if (S->by_row && S->nt == 0) {
        int nrk = K->rankine_count(K->user, P->opt->depth);
        S->nrk = nrk < 0 ? 0 : nrk > GF_BEM_MAX_RANKINE ? GF_BEM_MAX_RANKINE : nrk;
        for (int t = 0; t < S->nrk && !rc; t++)
            rc = K->rankine_coef(S->state, t, &S->rcoef[t], err);
        if (rc)
            return rc;
    }
    if (S->by_row && K->wave_row_prepare) {
        double c0 = cpu_time(P->cpu_clock);
        rc = K->wave_row_prepare(S->state, P->pan[0], P->brief[0], S->nimg * (int)S->NAC, err);
        S->c_prepare += cpu_time(P->cpu_clock) - c0;
    }
    return rc;
}

/* Without the cache the Rankine groups are integrated in the assembly, for a chunk of RCHUNK rows
 * at a time column by column (each image panel reflected once per chunk, not once per entry). */
enum { RCHUNK = 32 };

/* Work space of one assembly thread. */
typedef struct row_work {
    int chunk;            /* rows per chunk */
    double complex *Sw;   /* [g][j] S of the row's wave part (row path) */
    double complex *Dw;   /* [g][j] D */
    double *Rb, *RbD;     /* [t][g][row in chunk][j] S then D of the Rankine groups of the chunk */
    double *rs, *rd;      /* [row in chunk] one column's Rankine S, D */
} row_work;

/* The Rankine groups of rows i0 .. i1 - 1 for every image column, into w->Rb and w->RbD. */
static void rankine_chunk(const job_state *S, int i0, int i1, row_work *w)
{
    const problem *P = S->P;
    int nimg = S->nimg, na = S->na, chunk = w->chunk;
    size_t NA = S->NA;
    double xs[RCHUNK][3];
    for (int i = i0; i < i1; i++)
        memcpy(xs[i - i0], P->pan[0][i].centroid, sizeof xs[0]);
    for (int t = 0; t < S->nrk; t++)
        for (int g = 0; g < nimg; g++)
            for (int j = 0; j < na; j++) {
                P->kernel->rankine(P->kernel->user, P->opt->depth, t, &P->pan[g][j], i1 - i0, (const double(*)[3])xs,
                                   w->rs, w->rd);
                for (int b = 0; b < i1 - i0; b++) {
                    size_t q = (((size_t)t * nimg + g) * chunk + b) * NA + j;
                    w->Rb[q] = w->rs[b];
                    w->RbD[q] = w->rd[b];
                }
            }
}

/* Row i (row b of its chunk) by the kernel's row pass: every image's panels in one call (stride
 * NAC, all stored panels; the limits, which have no lid, ignore the lid columns), so that the
 * row's decisions and its wave-part table are those of the whole body and a symmetric mesh gives
 * the numbers of the full one (the table serves all images). Then per parity over contiguous
 * columns in real arithmetic (re, im apart): S and D of the row combined from the images and the
 * Rankine groups (cached or just integrated), written to A, and the right-hand sides
 * -sum_j S(i, j) v_n(j) summed in column order. */
static void assemble_row_table(const job_state *S, int i, int b, row_work *w, int *fail, gf_error *kerr)
{
    const problem *P = S->P;
    const double *xi = P->pan[0][i].centroid; /* in the panel's (mean) plane */
    int body_row = i < S->nw;
    int nw = S->nw, na = S->na, nimg = S->nimg, npar = S->npar, nrhs = S->nrhs, nt = S->nt, nrk = S->nrk;
    int chunk = w->chunk;
    size_t NA = S->NA, NW = S->NW, NAC = S->NAC, NP = S->NAC;
    {
        gf_error e = {0};
        if (P->kernel->wave_row(S->state, P->pan[0], P->brief[0], nimg * (int)NP, xi, w->Sw, w->Dw, &e)) {
            first_error(fail, kerr, &e, i, -1, S->J->omega);
            return;
        }
    }
    const double *sw = (const double *)w->Sw, *dw = (const double *)w->Dw;
    const double *Rb = w->Rb, *RbD = w->RbD;
    for (int p = 0; p < npar; p++) {
        bem_v2d accs[4 * GF_BEM_MAX_RHS_ROW]; /* (re, im) of each right-hand side */
        bem_v2d *acc = nrhs <= 4 * GF_BEM_MAX_RHS_ROW ? accs : malloc(sizeof(bem_v2d) * (size_t)nrhs);
        if (!acc) {
            gf_error e = {0};
            GF_ERROR(&e, GF_ENOMEM, "bem: out of memory for the right-hand sides of row %d", i + 1);
            first_error(fail, kerr, &e, i, 0, S->J->omega);
            return;
        }
        int nact = S->nact[p];
        for (int q = 0; q < nact; q++)
            acc[q] = (bem_v2d){0.0, 0.0};
        size_t il = (size_t)local_row(P, i), MRC = (size_t)P->nrow_cache;
        double complex *Arow = S->A + ((size_t)p * S->MR + il) * NA;
        double *arow = (double *)Arow;
        const double *cs[GF_BEM_MAX_RANKINE], *cd[GF_BEM_MAX_RANKINE];
        for (int t = 0; t < nt; t++) {
            cs[t] = P->cache_S[t] + ((size_t)p * MRC + il) * NAC;
            cd[t] = P->cache_D[t] + ((size_t)p * MRC + il) * (size_t)P->nw;
        }
        const double *vr = (const double *)(S->vt + (size_t)p * nrhs * NW);
        double check = 0.0;
        for (int j = 0; j < na; j++) {
            double sr = 0, si = 0, dr = 0, di = 0;
            for (int g = 0; g < nimg; g++) {
                double c = S->chit[p][g];
                size_t q = 2 * ((size_t)g * NP + (size_t)j);
                double rsr = sw[q], rsi = sw[q + 1], rdr = dw[q], rdi = dw[q + 1];
                for (int t = 0; t < nrk; t++) {
                    size_t qr = (((size_t)t * nimg + g) * chunk + (size_t)b) * NA + (size_t)j;
                    rsr += S->rcoef[t] * Rb[qr];
                    rdr += S->rcoef[t] * RbD[qr];
                }
                sr += c * rsr;
                si += c * rsi;
                dr += c * rdr;
                di += c * rdi;
            }
            for (int t = 0; t < nt; t++) {
                sr += S->coef[t] * cs[t][j];
                if (j < nw)
                    dr += S->coef[t] * cd[t][j];
            }
            check += sr + si + dr + di;
            if (j < nw) {
                arow[2 * j] = (body_row && i == j ? 2 * M_PI : 0.0) - dr;
                arow[2 * j + 1] = -di;
                /* rhs_r -= s v_r(j) */
                const bem_v2d *vj = (const bem_v2d *)(vr + 2 * (size_t)j * nrhs);
                rhs_sub(acc, vj, sr, si, nact);
            } else {
                arow[2 * j] = sr; /* lid column: auxiliary source mu */
                arow[2 * j + 1] = si;
            }
        }
        for (int q = 0; q < nact; q++)
            S->x[((size_t)p * nrhs + S->act[(size_t)p * nrhs + q]) * NA + (size_t)i] = acc[q][0] + I * acc[q][1];
        if (acc != accs)
            free(acc);
        if (!isfinite(check)) {
            /* find the entry for the message */
            int jb = 0;
            for (int j = 0; j < na; j++) {
                double complex v = Arow[j];
                if (!isfinite(creal(v)) || !isfinite(cimag(v))) {
                    jb = j;
                    break;
                }
            }
            gf_error e = {0};
            first_error(fail, kerr, &e, i, jb, S->J->omega);
            return;
        }
    }
}

/* Row i entry by entry, for kernels without a row pass: the wave part (with the cache) or the
 * whole influence through one kernel call per image panel. The right-hand sides of this row,
 * -sum_j S(i, j) v_n(j) over the body columns, are summed here (in column order, so independent
 * of the threads) instead of storing the body columns of S for a product afterwards: half the
 * memory of the assembly. */
static void assemble_row_entries(const job_state *S, int i, int *fail, gf_error *kerr)
{
    const problem *P = S->P;
    const double *xi = P->pan[0][i].centroid; /* in the panel's (mean) plane */
    int body_row = i < S->nw;
    int nw = S->nw, na = S->na, nimg = S->nimg, npar = S->npar, nrhs = S->nrhs, nt = S->nt;
    size_t NA = S->NA, NW = S->NW, NAC = S->NAC, il = (size_t)local_row(P, i), MRC = (size_t)P->nrow_cache;
    double complex *A = S->A;
    double complex rhs[4 * nrhs];
    for (int k = 0; k < npar * nrhs; k++)
        rhs[k] = 0;
    for (int j = 0; j < na; j++) {
        double complex d[4] = {0, 0, 0, 0}, s[4] = {0, 0, 0, 0};
        for (int g = 0; g < nimg; g++) {
            double complex Sv = 0, Dv = 0;
            gf_error e = {0};
            int r = nt ? P->kernel->wave(S->state, &P->pan[g][j], xi, &Sv, &Dv, &e)
                       : P->kernel->influence(S->state, &P->pan[g][j], xi, g == 0 && i == j, &Sv, &Dv, &e);
            if (r != GF_OK || !isfinite(creal(Sv)) || !isfinite(cimag(Sv)) || !isfinite(creal(Dv)) ||
                !isfinite(cimag(Dv))) {
                first_error(fail, kerr, &e, i, j, S->J->omega);
                break;
            }
            for (int p = 0; p < npar; p++) {
                double c = S->chit[p][g];
                d[p] += c * Dv;
                s[p] += c * Sv;
            }
        }
        for (int p = 0; p < npar; p++) {
            size_t qs = ((size_t)p * MRC + il) * NAC + (size_t)j;
            size_t qd = ((size_t)p * MRC + il) * (size_t)P->nw + (size_t)j;
            for (int t = 0; t < nt; t++) {
                s[p] += S->coef[t] * P->cache_S[t][qs];
                if (j < nw)
                    d[p] += S->coef[t] * P->cache_D[t][qd];
            }
            size_t q = ((size_t)p * S->MR + il) * NA + (size_t)j;
            if (j < nw) {
                A[q] = (body_row && i == j ? 2 * M_PI : 0.0) - d[p];
                const double complex *v = S->vn + (size_t)p * nrhs * NW + (size_t)j;
                for (int r = 0; r < nrhs; r++)
                    rhs[p * nrhs + r] -= s[p] * v[(size_t)r * NW];
            } else {
                A[q] = s[p]; /* lid column: auxiliary source mu */
            }
        }
    }
    for (int p = 0; p < npar; p++)
        for (int r = 0; r < nrhs; r++)
            S->x[((size_t)p * nrhs + r) * NA + (size_t)i] = rhs[p * nrhs + r];
}

/* Assembly of the system matrices and right-hand sides, parallel over chunks of rows
 * (collocation points of the stored panels), dynamic: rows near the free surface cost more (the
 * log singularity of the wave part). */
static int assemble(job_state *S, int inner_threads, gf_error *err)
{
    int na = S->na, nimg = S->nimg, nrk = S->nrk, by_row = S->by_row;
    size_t NA = S->NA, NP = S->NAC;
    int fail = 0;
    gf_error kerr = {0};
    const int chunk = nrk ? RCHUNK : 4; /* both divide GF_DIST_LU_NB */
    const int nchunk = (na + chunk - 1) / chunk;
    const int nheld = (held_rows(S->P, na) + chunk - 1) / chunk; /* chunks of this process's rows */
    long ndone = 0;
#pragma omp parallel num_threads(inner_threads)
    {
        row_work w = {.chunk = chunk};
        w.Sw = by_row ? malloc(sizeof(double complex) * 2 * (size_t)nimg * NP) : NULL;
        w.Dw = w.Sw ? w.Sw + (size_t)nimg * NP : NULL;
        size_t nrb = (size_t)nrk * (size_t)nimg * (size_t)chunk * NA;
        w.Rb = nrk ? malloc(sizeof(double) * 2 * nrb) : NULL;
        w.RbD = w.Rb ? w.Rb + nrb : NULL;
        w.rs = nrk ? malloc(sizeof(double) * 2 * (size_t)chunk) : NULL;
        w.rd = w.rs ? w.rs + chunk : NULL;
        if ((by_row && !w.Sw) || (nrk && (!w.Rb || !w.rs))) {
            gf_error e = {0};
            GF_ERROR(&e, GF_ENOMEM, "bem: out of memory for the assembly work space");
            first_error(&fail, &kerr, &e, 0, 0, S->J->omega);
        }
#pragma omp for schedule(dynamic, 1)
        for (int ic = 0; ic < nchunk; ic++) {
            int i0 = ic * chunk, i1 = i0 + chunk < na ? i0 + chunk : na;
            if (fail || local_row(S->P, i0) < 0) /* another rank's rows */
                continue;
            long nd;
#pragma omp atomic capture
            nd = ++ndone;
            progress_within(S->P, nd - 1, nheld);
            if (nrk)
                rankine_chunk(S, i0, i1, &w);
            for (int i = i0; i < i1; i++) {
                if (fail)
                    continue;
                if (by_row)
                    assemble_row_table(S, i, i - i0, &w, &fail, &kerr);
                else
                    assemble_row_entries(S, i, &fail, &kerr);
            }
        }
        free(w.Sw);
        free(w.Rb);
        free(w.rs);
    }
    if (fail)
        return GF_ERROR(err, kerr.code ? kerr.code : GF_ENUMERIC, "%s", kerr.message);
    return GF_OK;
}

/* Distributed: factor and solve the system of every parity with ScaLAPACK, each rank holding
 * its rows (x: right-hand sides in on every rank, solutions out on every rank). */
static int solve_parities_distributed(job_state *S, int inner_threads, double *flops, const char **solver_name,
                                      gf_error *err)
{
    const problem *P = S->P;
    int rc = GF_OK, nrhs = S->nrhs;
    size_t NA = S->NA;
    gf_dist_lu *lu = gf_dist_lu_alloc(P->comm, S->na, P->nb, err);
    if (!lu)
        return err->code;
    *solver_name = "lu-scalapack";
    int blas_old = openblas_get_num_threads();
    openblas_set_num_threads(inner_threads);
    for (int p = 0; p < S->npar && !rc; p++) {
        double complex *Ap = S->A + (size_t)p * S->MR * NA;
        if (!(rc = gf_dist_lu_factor(lu, Ap, err)))
            rc = gf_dist_lu_solve(lu, Ap, S->x + (size_t)p * nrhs * NA, nrhs, err);
        *flops += gf_dist_lu_flops(S->na);
    }
    openblas_set_num_threads(blas_old);
    gf_dist_lu_free(&lu);
    return rc;
}

/* Factor and solve the system of every parity (x: right-hand sides in, solutions out). */
static int solve_parities(job_state *S, int inner_threads, int *iters, double *flops, const char **solver_name,
                          gf_error *err)
{
    int rc = GF_OK, nrhs = S->nrhs;
    size_t NA = S->NA;
    gf_linear_options lo = linear_options(S->P->opt, nrhs, S->P->memory_avail);
    lo.threads = inner_threads;
    gf_linear_solver *ls = gf_linear_solver_alloc(S->na, &lo, err);
    if (!ls)
        return err->code;
    *solver_name = gf_linear_solver_name(ls);
    for (int p = 0; p < S->npar; p++) {
        if ((rc = gf_linear_solver_factor(ls, S->A + (size_t)p * NA * NA, NULL, NULL, err)))
            break;
        if ((rc = gf_linear_solver_solve(ls, S->x + (size_t)p * nrhs * NA, nrhs, err)))
            break;
        gf_linear_stats st = gf_linear_solver_stats(ls);
        *flops += st.factor_flops;
        if (st.iterations > *iters)
            *iters = st.iterations;
    }
    gf_linear_solver_free(&ls);
    return rc;
}

/* The potential on the whole wetted body from the parities: phi(g(j)) = sum_p chi_p(g) x_p(j). */
static void recombine(job_state *S)
{
    const problem *P = S->P;
    int nfw = S->nfw;
    for (int r = 0; r < S->nrhs; r++)
        for (int g = 0; g < S->nimg; g++)
            for (int j = 0; j < S->nw; j++) {
                double complex acc = 0;
                for (int p = 0; p < S->npar; p++)
                    acc += chi(P->symmetry, p, g) * S->x[((size_t)p * S->nrhs + r) * S->NA + j];
                S->phif[(size_t)r * nfw + (size_t)full_index(P, g, j)] = acc;
            }
}

/* Added mass and damping of the slot from the radiation pressures: -rho int phi_j n_i dS =
 * A_ij - i B_ij / w (into the limits' added mass for w = 0 and w = inf). */
static void radiation_coefficients(job_state *S)
{
    const problem *P = S->P;
    const gf_bem_options *o = P->opt;
    gf_hydro *h = P->res->hydro;
    int f = S->J->slot, nfw = S->nfw;
    double *coef = S->limit ? (f == -1 ? h->added_mass_zero : h->added_mass_inf) : NULL;
    for (int i = 0; i < 6; i++)
        for (int jm = 0; jm < 6; jm++) {
            double complex acc = 0;
            for (int q = 0; q < nfw; q++)
                acc += S->phif[(size_t)jm * nfw + q] * P->gnormal[q][i] * P->fa[q];
            if (S->limit) {
                coef[i * 6 + jm] = -o->rho * creal(acc);
            } else {
                h->added_mass[gf_hydro_ij(f, i, jm)] = -o->rho * creal(acc);
                h->damping[gf_hydro_ij(f, i, jm)] = S->J->omega * o->rho * cimag(acc);
            }
        }
}

/* Froude-Krylov, scattering and excitation forces i w rho int phi n_i dS of every heading, and
 * the excitation by the Haskind relation. */
static void wave_forces(job_state *S)
{
    const problem *P = S->P;
    gf_hydro *h = P->res->hydro;
    int f = S->J->slot, nfw = S->nfw;
    double complex iwr = I * S->J->omega * P->opt->rho;
    for (int b = 0; b < S->nh; b++)
        for (int i = 0; i < 6; i++) {
            double complex fk = 0, sc = 0, hk = 0;
            for (int q = 0; q < nfw; q++) {
                double w = P->gnormal[q][i] * P->fa[q];
                double complex pI = S->phiI[(size_t)b * nfw + q];
                fk += pI * w;
                sc += S->phif[(size_t)(6 + b) * nfw + q] * w;
                /* Haskind: phi_I n_i - phi_i dphi_I/dn, and dphi_I/dn = -v_n of the diffraction problem */
                hk += pI * w + S->phif[(size_t)i * nfw + q] * S->vfull[(size_t)(6 + b) * nfw + q] * P->fa[q];
            }
            h->froude_krylov[gf_hydro_fhm(h, f, b, i)] = iwr * fk;
            h->scattering[gf_hydro_fhm(h, f, b, i)] = iwr * sc;
            h->excitation[gf_hydro_fhm(h, f, b, i)] = iwr * (fk + sc);
            P->res->haskind[gf_hydro_fhm(h, f, b, i)] = iwr * hk;
        }
}

/* The potentials of the slot kept on the whole body (keep_solution): phi on the wetted panels,
 * the auxiliary density mu recombined on the lid panels. */
static void keep_potentials(job_state *S)
{
    const problem *P = S->P;
    gf_bem_result *R = P->res;
    int f = S->J->slot, nfw = S->nfw, nh = S->nh, nfull = P->full->npanel;
    for (int r = 0; r < S->nrhs; r++) {
        double complex *pot = r < 6 ? R->radiation_potential + ((size_t)f * 6 + r) * nfull
                                    : R->diffraction_potential + ((size_t)f * nh + (r - 6)) * nfull;
        for (int q = 0; q < nfw; q++)
            pot[q] = S->phif[(size_t)r * nfw + q];
        for (int g = 0; g < S->nimg; g++)
            for (int j = S->nw; j < S->na; j++) {
                double complex acc = 0;
                for (int p = 0; p < S->npar; p++)
                    acc += chi(P->symmetry, p, g) * S->x[((size_t)p * S->nrhs + r) * S->NA + j];
                pot[full_index(P, g, j)] = acc;
            }
    }
}

/* The compressed solve of a job (solver/bem/bem_compressed.c; one block: the mesh is solved whole),
 * its block statistics kept in the result (the largest over the jobs). */
static int compressed_job(job_state *S, int threads, double *t_asm, double *t_sol, int *iters, const char **solver_name,
                          gf_error *err)
{
    problem *P = S->P;
    if (S->npar != 1)
        return GF_ERROR(err, GF_EINTERNAL, "bem compressed: expected the whole body (one block), got %d", S->npar);
    gf_bem_compressed_job J = {.kernel = P->kernel, .state = S->state, .panel = P->pan[0], .nw = S->nw, .na = S->na,
                               .nrhs = S->nrhs, .vn = S->vn, .x = S->x, .opt = P->opt, .threads = threads,
                               .memory_avail = P->memory_avail, .omega = S->J->omega};
    int rc = gf_bem_compressed_solve(&J, err);
    if (rc)
        return rc;
    *t_asm += J.time_fill;
    *t_sol += J.time_solve;
    *iters = J.iterations > *iters ? J.iterations : *iters;
    *solver_name = "compressed";
    gf_bem_result *R = P->res;
    double dense = 32.0 * (double)S->na * (double)S->na;
    double ratio = (double)(J.stats.near_bytes + J.stats.far_bytes) / dense;
    R->memory_far = J.stats.far_bytes > R->memory_far ? J.stats.far_bytes : R->memory_far;
    R->compressed_rank_max = J.stats.rank_max > R->compressed_rank_max ? J.stats.rank_max : R->compressed_rank_max;
    R->compressed_ratio = ratio > R->compressed_ratio ? ratio : R->compressed_ratio;
    return GF_OK;
}

/* Solve one job: assemble, factor, solve, fill the coefficients of its slot. Distributed, every
 * rank assembles its rows and its part of the right-hand sides (zero elsewhere, so that their sum
 * over the ranks is the whole), and a failure on any rank stops every rank at the next
 * collective step with that rank's message. */
static int solve_job(problem *P, const job *J, workspace *ws, int inner_threads, double *t_asm, double *t_sol, double *c_asm,
                     double *c_sol, double *c_set, int *iters, double *flops, const char **solver_name, gf_error *err)
{
    const gf_bem_options *o = P->opt;
    job_state S = {.P = P, .J = J, .limit = J->slot < 0, .nw = P->nw, .nimg = P->nimg, .npar = P->nimg,
                   .nfw = P->nfull_w, .NAC = (size_t)(P->nw + P->nl)};
    S.na = S.limit ? S.nw : S.nw + P->nl;
    S.nh = S.limit ? 0 : o->nheading;
    S.nrhs = 6 + S.nh;
    S.NA = (size_t)S.na;
    S.NW = (size_t)S.nw;
    S.MR = (size_t)held_rows(P, S.na);
    S.k = S.limit ? 0 : gf_wavenumber(J->omega, o->depth, o->g);
    double cs0 = cpu_time(P->cpu_clock);
    int rc = P->kernel->setup(P->kernel->user, o->depth, J->K, &S.state, err);
    *c_set += cpu_time(P->cpu_clock) - cs0;
    int have_state = rc == GF_OK;
    double t0 = gf_wall_time(), c0 = cpu_time(P->cpu_clock);
    if (rc == GF_OK && (rc = job_alloc(&S, ws, err)) == GF_OK) {
        normal_velocities(&S);
        if ((rc = active_rhs(&S, err)) == GF_OK && is_compressed(o)) {
            if ((rc = compressed_job(&S, inner_threads, t_asm, t_sol, iters, solver_name, err)) == GF_OK) {
                *c_asm += cpu_time(P->cpu_clock) - c0;
                goto solved;
            }
        } else if (rc == GF_OK && (rc = assembly_coefficients(&S, err)) == GF_OK)
            rc = assemble(&S, inner_threads, err);
    }
    if (P->nrank > 1) {
        rc = gf_comm_join_status(P->comm, rc, err);
        if (rc == GF_OK)
            rc = gf_comm_allreduce_double(P->comm, (double *)S.x, 2 * (size_t)S.npar * (size_t)S.nrhs * S.NA, GF_COMM_SUM,
                                          err);
    }
    if (rc)
        goto out;
    *t_asm += gf_wall_time() - t0;
    /* the kernel's set-up over the panels' reach counts as set-up, not assembly */
    *c_asm += cpu_time(P->cpu_clock) - c0 - S.c_prepare;
    *c_set += S.c_prepare;
    t0 = gf_wall_time();
    c0 = cpu_time(P->cpu_clock);
    rc = P->nrank > 1 ? solve_parities_distributed(&S, inner_threads, flops, solver_name, err)
                      : solve_parities(&S, inner_threads, iters, flops, solver_name, err);
    if (rc)
        goto out;
    *t_sol += gf_wall_time() - t0;
    *c_sol += cpu_time(P->cpu_clock) - c0;
solved:
    /* Recombine on the whole body and integrate the pressures */
    recombine(&S);
    radiation_coefficients(&S);
    wave_forces(&S);
    if (o->keep_solution && !S.limit)
        keep_potentials(&S);
out:
    if (have_state)
        job_free(&S);
    return rc;
}

/* Bytes allowed: the options' limit, else MemAvailable now (0: unknown). */
static size_t memory_budget(const gf_bem_options *opt)
{
    return opt->memory_limit ? opt->memory_limit : gf_memory_available();
}

/* The compressed solver's plan: the blocks of the whole body's panels (the mesh expanded if it is
 * stored in part), exact for the near blocks and at the rank bound for the far ones
 * (gf_bem_compressed_plan), plus the right-hand sides and results as the dense plan counts them.
 * Before a generated lid exists (nlid_stored lid panels the mesh does not hold yet), the plan of
 * the wetted panels scaled by (na log na) / (nw log nw), the growth of the blocks' storage with
 * the panel count at a fixed rank. SIZE_MAX if it cannot be made. */
static size_t compressed_memory_plan(const gf_mesh *mesh, const gf_bem_options *opt, int nlid_stored,
                                     gf_hmatrix_stats *st_out)
{
    gf_error e = {0};
    int nimg = nimages(mesh->symmetry);
    gf_mesh *whole = nimg > 1 ? whole_body(mesh, &e) : NULL;
    const gf_mesh *m = nimg > 1 ? whole : mesh;
    if (!m)
        return SIZE_MAX;
    int nw = 0, nl = 0;
    for (int p = 0; p < m->npanel; p++)
        nw += m->part[p] != GF_PART_LID, nl += m->part[p] == GF_PART_LID;
    int nl_plan = nimg * nlid_stored, have_lid = nl == nl_plan && nl_plan > 0;
    int na = nw + (have_lid ? nl : 0);
    double(*xc)[3] = gf_malloc((size_t)(na > 0 ? na : 1), sizeof *xc, &e);
    size_t bytes = SIZE_MAX;
    gf_hmatrix_stats st = {0};
    int threads = opt->threads > 0 ? opt->threads : omp_get_max_threads();
    if (xc && na > 0) {
        int q = 0;
        for (int lid = 0; lid < 2; lid++)
            for (int p = 0; p < m->npanel; p++)
                if ((m->part[p] == GF_PART_LID) == lid && (!lid || have_lid))
                    memcpy(xc[q++], m->centroid + 3 * (size_t)p, sizeof xc[0]);
        size_t nrhs = 6 + (size_t)opt->nheading;
        if (!gf_bem_compressed_plan(nw, na, (const double(*)[3])xc, (int)nrhs, opt, threads, &bytes, &st, &e)) {
            size_t NA = (size_t)(nw + nl_plan);
            if (!have_lid && nl_plan > 0) {
                double s = ((double)NA * log((double)NA + 1)) / ((double)nw * log((double)nw + 1));
                bytes = (size_t)(bytes * s);
                st.near_bytes = (size_t)(st.near_bytes * s);
                st.far_bytes = (size_t)(st.far_bytes * s);
            }
            size_t nf = (size_t)opt->nfreq, NW = (size_t)nw;
            bytes += 2 * NA * nrhs * 16 + 3 * NW * nrhs * 16 + (opt->keep_solution ? 2 * nf * nrhs * NA * 16 : 0) +
                     nf * (nrhs * 6 * 16 + 2 * 36 * 8);
        }
    }
    free(xc);
    gf_mesh_free(&whole);
    if (st_out)
        *st_out = st;
    return bytes;
}

/* Bytes one process needs: with nrank > 1 the rank holding the most rows (rank 0) of the
 * block-cyclic distribution (a share of each system matrix and ScaLAPACK's work in place of the
 * dense solver's); the right-hand sides, potentials and results stay whole on every rank. */
static size_t memory_plan(const gf_mesh *mesh, const gf_bem_options *opt, int nlid_stored, size_t avail, int nrank)
{
    if (is_compressed(opt))
        return compressed_memory_plan(mesh, opt, nlid_stored, NULL);
    int nw = 0;
    for (int p = 0; p < mesh->npanel; p++)
        nw += mesh->part[p] != GF_PART_LID;
    int nimg = nimages(mesh->symmetry);
    size_t na = (size_t)nw + (size_t)nlid_stored, nrhs = 6 + (size_t)opt->nheading;
    size_t rows = nrank > 1 ? (size_t)gf_dist_rows((int)na, GF_DIST_LU_NB, 0, nrank) : na;
    size_t per = (size_t)nimg * rows * na * 16 + 2 * (size_t)nimg * na * nrhs * 16 +
                 3 * (size_t)nimg * (size_t)nw * nrhs * 16;
    gf_linear_options lo = linear_options(opt, (int)nrhs, avail);
    per += nrank > 1 ? gf_dist_lu_work_bytes((int)na, GF_DIST_LU_NB, (int)nrhs)
                     : gf_linear_memory((int)na, (int)nrhs, gf_linear_choose((int)na, &lo), &lo);
    /* the row tables' shared data (gf_panel_row_plan) at the largest
     * wavenumber of the run, which has the most t-axis levels */
    if (isfinite(opt->depth)) {
        double zmax = 0.0, kmax = 0.0;
        for (int v = 0; v < mesh->nvertex; v++) /* (the deepest vertex bounds the deepest centroid) */
            zmax = -mesh->vertex[3 * v + 2] > zmax ? -mesh->vertex[3 * v + 2] : zmax;
        for (int f = 0; f < opt->nfreq; f++) {
            double k = gf_wavenumber(opt->omega[f], opt->depth, opt->g);
            kmax = k > kmax ? k : kmax;
        }
        per += gf_panel_row_plan_bytes(kmax, zmax, nimg * (int)na);
    } else {
        /* deep water: the rows' shared table over the whole body's reach (2 max |x|, 2 max |y| bound
         * its box also when a symmetric part is stored) */
        double ax = 0.0, ay = 0.0, zmax = 0.0, kmax = 0.0;
        for (int v = 0; v < mesh->nvertex; v++) {
            ax = fmax(ax, fabs(mesh->vertex[3 * v]));
            ay = fmax(ay, fabs(mesh->vertex[3 * v + 1]));
            zmax = fmax(zmax, -mesh->vertex[3 * v + 2]);
        }
        for (int f = 0; f < opt->nfreq; f++)
            kmax = fmax(kmax, opt->omega[f] * opt->omega[f] / opt->g);
        per += gf_panel_row_plan_bytes_deep(kmax, 2.0 * hypot(ax, ay), 2.0 * zmax, nimg * (int)na);
    }
    size_t nfull = (size_t)nimg * na, nf = (size_t)opt->nfreq;
    size_t keep = opt->keep_solution ? 2 * nf * nrhs * nfull * 16 : 0;
    return per + keep + nf * (nrhs * 6 * 16 + 2 * 36 * 8);
}

size_t gf_bem_memory_plan(const gf_mesh *mesh, const gf_bem_options *opt, int nlid_stored)
{
    return memory_plan(mesh, opt, nlid_stored, memory_budget(opt), gf_comm_size(opt->comm));
}

/* ---------------------------------------------------------------- the run */

/* Frequency-parallel mode: at most this many threads, one work space each. */
enum { MAX_JOB_THREADS = 64 };

/* The working stored mesh: a copy of mesh with its wetted panels first, then its lid panels
 * if they are used (use_mesh_lid), else none. */
static int working_mesh(const gf_mesh *mesh, int use_mesh_lid, gf_mesh **out, gf_error *err)
{
    gf_mesh *m1 = gf_mesh_copy(mesh, err);
    if (!m1)
        return err->code;
    int np = 0;
    for (int pass = 0; pass < 2; pass++)
        for (int p = 0; p < mesh->npanel; p++) {
            int lid = mesh->part[p] == GF_PART_LID;
            if (lid != pass || (lid && !use_mesh_lid))
                continue;
            memcpy(m1->panel + 4 * np, mesh->panel + 4 * p, sizeof(int) * 4);
            m1->part[np++] = mesh->part[p];
        }
    m1->npanel = np;
    int rc = gf_mesh_update_geometry(m1, err);
    if (rc) {
        gf_mesh_free(&m1);
        return rc;
    }
    *out = m1;
    return GF_OK;
}

/* A lid generated on the whole-body wetted surface (gf_bem_lid_generate) appended to the
 * working mesh *work, of which the lid panels in the stored sector are kept (centroid y > 0
 * for the y symmetry, x > 0 for the x symmetry, both for xy). */
static int generate_lid(gf_mesh **work, double lid_size, int symmetry, gf_error *err)
{
    gf_mesh *w = *work, *gen = NULL;
    gf_mesh *fullwet = whole_body(w, err);
    if (!fullwet)
        return err->code;
    int rc = gf_bem_lid_generate(fullwet, lid_size, &gen, err);
    gf_mesh_free(&fullwet);
    if (rc) {
        gf_mesh_free(&gen);
        return rc;
    }
    int nadd = 0;
    int nwetgen = gen->npanel - count_lid(gen);
    gf_mesh *m2 = gf_mesh_alloc(w->nvertex + gen->nvertex, w->npanel + count_lid(gen), err);
    if (!m2) {
        gf_mesh_free(&gen);
        return err->code;
    }
    memcpy(m2->vertex, w->vertex, sizeof(double) * 3 * w->nvertex);
    memcpy(m2->vertex + 3 * w->nvertex, gen->vertex, sizeof(double) * 3 * gen->nvertex);
    memcpy(m2->panel, w->panel, sizeof(int) * 4 * w->npanel);
    memcpy(m2->part, w->part, sizeof(int) * w->npanel);
    for (int p = nwetgen; p < gen->npanel; p++) {
        const double *c = gen->centroid + 3 * p;
        int keep = 1;
        if (symmetry == GF_SYM_Y || symmetry == GF_SYM_XY)
            keep &= c[1] > 0;
        if (symmetry == GF_SYM_X || symmetry == GF_SYM_XY)
            keep &= c[0] > 0;
        if (!keep)
            continue;
        int q = w->npanel + nadd++;
        for (int a = 0; a < 4; a++)
            m2->panel[4 * q + a] = gen->panel[4 * p + a] < 0 ? -1 : gen->panel[4 * p + a] + w->nvertex;
        m2->part[q] = GF_PART_LID;
    }
    m2->npanel = w->npanel + nadd;
    m2->symmetry = w->symmetry;
    snprintf(m2->name, sizeof m2->name, "%s", w->name);
    gf_mesh_free(&gen);
    gf_mesh_free(work);
    *work = m2;
    return gf_mesh_update_geometry(m2, err);
}

/* The memory plan of a generated lid, before it is generated: the lid panels of a cell size h over
 * the waterplane (area A, waterline length Lw) number about A / h^2 + Lw / h (whole cells inside, cut
 * cells along the waterline), of which the stored part is 1 / nimg; GF_ENOMEM, with the planned and
 * the available bytes, if the solve would not fit with them (or the count exceeds what the mesh can
 * index). The plan after generation (plan_memory) then checks the exact count. */
static int lid_plan_check(problem *P, const gf_mesh *work, double lid_size, gf_error *err)
{
    gf_mesh *whole = whole_body(work, err);
    double *seg = NULL;
    int nseg = 0, rc = GF_OK;
    if (!whole || (rc = gf_bem_waterline(whole, &seg, &nseg, err))) {
        gf_mesh_free(&whole);
        return rc ? rc : err->code;
    }
    gf_mesh_free(&whole);
    double area2 = 0, len = 0;
    for (int q = 0; q < nseg; q++) {
        const double *e = seg + 4 * q;
        area2 += e[0] * e[3] - e[2] * e[1];
        len += hypot(e[2] - e[0], e[3] - e[1]);
    }
    free(seg);
    if (nseg == 0)
        return GF_OK;
    double h = lid_size > 0 ? lid_size : len / nseg, area = 0.5 * fabs(area2);
    double nlid = (area / (h * h) + len / h) / P->nimg;
    int nw = 0;
    for (int p = 0; p < work->npanel; p++)
        nw += work->part[p] != GF_PART_LID;
    size_t avail = memory_budget(P->opt);
    if (P->nrank > 1 && !P->opt->memory_limit)
        avail /= (size_t)gf_comm_node_size(P->comm); /* (the node's, shared by its ranks) */
    if (!(nlid < 0.25 * INT32_MAX - nw))
        return GF_ERROR(err, GF_ENOMEM,
                        "bem: a lid of %g m panels over the waterplane (%.4g m^2) would have about %.3g panels, more than "
                        "a mesh indexes; give bem.lid_size near the waterline panels' size (%.3g m)",
                        h, area, nlid * P->nimg, len / nseg);
    size_t need = memory_plan(work, P->opt, (int)nlid, avail, P->nrank);
    if (avail && need > avail)
        return GF_ERROR(err, GF_ENOMEM,
                        "bem: a lid of %g m panels (about %.0f over the waterplane of %.4g m^2) makes the problem need "
                        "%.2f GiB but only %.2f GiB is available; give a larger bem.lid_size (the waterline panels' "
                        "size %.3g m is the default)",
                        h, nlid * P->nimg, area, need / 1073741824.0, avail / 1073741824.0, len / nseg);
    return GF_OK;
}

/* The lid panels of work whose centroid lies within the gap of the whole body's waterline are
 * dropped: *gap_used the gap (lid_gap, or the default below if 0), *ndropped the stored lid
 * panels dropped. */
static int apply_lid_gap(gf_mesh *work, double lid_gap, double *gap_used, int *ndropped, gf_error *err)
{
    int rc = GF_OK;
    gf_mesh *whole = whole_body(work, err);
    double *seg = NULL;
    int nseg = 0;
    if (!whole || (rc = gf_bem_waterline(whole, &seg, &nseg, err))) {
        gf_mesh_free(&whole);
        return rc ? rc : err->code;
    }
    gf_mesh_free(&whole);
    double mean = 0;
    for (int s = 0; s < nseg; s++)
        mean += hypot(seg[4 * s + 2] - seg[4 * s], seg[4 * s + 3] - seg[4 * s + 1]);
    mean = nseg ? mean / nseg : 0;
    /* Default gap: 2.5 waterline edges, but never more than half the largest distance of a
     * lid centroid to the waterline (about the waterplane's half-breadth), so that the inner
     * half of the lid is always kept: on a coarse mesh of a slender waterplane the edge rule
     * alone drops nearly everything (the tug at 2 m panels: mean waterline edge about 2 m,
     * half-breadth 4.55 m; it would keep 4 of 122 lid panels and leave the irregular
     * frequency near 2 rad/s). The kept middle pushes the remaining sloshing modes of the
     * ring above sqrt(g pi / gap). */
    double dmax = 0;
    for (int p = 0; p < work->npanel; p++)
        if (work->part[p] == GF_PART_LID) {
            const double *c = work->centroid + 3 * p;
            double d = waterline_distance(seg, nseg, c);
            if (isfinite(d))
                dmax = fmax(dmax, d);
        }
    double gap = lid_gap > 0 ? lid_gap : fmin(2.5 * mean, 0.5 * dmax);
    int q = 0, nd = 0;
    for (int p = 0; p < work->npanel; p++) {
        if (work->part[p] == GF_PART_LID) {
            const double *c = work->centroid + 3 * p;
            double d = waterline_distance(seg, nseg, c);
            if (d < gap) {
                nd++;
                continue;
            }
        }
        memcpy(work->panel + 4 * q, work->panel + 4 * p, sizeof(int) * 4);
        work->part[q++] = work->part[p];
    }
    work->npanel = q;
    free(seg);
    *gap_used = gap;
    *ndropped = nd;
    return gf_mesh_update_geometry(work, err);
}

/* What a run will use, decided before the big allocations. */
typedef struct run_plan {
    int threads;              /* OpenMP threads */
    int freq_par;             /* 1: frequencies in parallel, one thread each (no BLAS threads) */
    int ncache;               /* Rankine groups cached (0: none) */
    size_t cache_bytes;       /* bytes of that cache */
    size_t planned;           /* bytes of the matrices and work spaces (the cache apart) */
    gf_linear_options lmain;  /* the linear solver's options of the frequencies */
    gf_hmatrix_stats blocks;  /* compressed: the planned blocks */
} run_plan;

/* The memory plan of the working mesh (P->nw, P->nl set): threads, frequency-parallel mode if
 * it fits, the Rankine cache if it fits next to the rest; GF_ENOMEM if the problem does not fit
 * the budget at all. */
static int plan_memory(problem *P, const gf_mesh *work, run_plan *pl, gf_error *err)
{
    const gf_bem_options *opt = P->opt;
    int threads = opt->threads > 0 ? opt->threads : omp_get_max_threads();
    if (threads > MAX_JOB_THREADS)
        threads = MAX_JOB_THREADS;
    /* (memory_plan counts the wetted panels of work and adds the stored lid panels it is told of:
     * P->nl, those kept after the gap) */
    size_t avail = memory_budget(opt);
    if (P->nrank > 1 && !opt->memory_limit) {
        /* MemAvailable is the node's, shared by its ranks; the smallest share decides for all
         * (every rank then makes the same plan) */
        avail /= (size_t)gf_comm_node_size(P->comm);
        double a = (double)avail;
        gf_error e = {0};
        if (gf_comm_allreduce_double(P->comm, &a, 1, GF_COMM_MIN, &e))
            return GF_ERROR(err, e.code, "%s", e.message);
        avail = (size_t)a;
    }
    P->memory_avail = avail;
    size_t need = memory_plan(work, opt, P->nl, avail, P->nrank);
    int na = P->nw + P->nl;
    /* the solver of the frequencies (the limits, radiation only on the wetted panels, may choose
     * otherwise by the same rule) */
    gf_linear_options lmain = linear_options(opt, 6 + opt->nheading, avail);
    int nslot = opt->nfreq;
    /* Small problems: frequencies in parallel, one thread each (no BLAS threads) */
    int freq_par = P->nrank == 1 && threads > 1 && na <= 1500 && nslot >= 2 * threads && !is_compressed(opt);
    size_t per_job = need - (opt->keep_solution ? 2 * (size_t)opt->nfreq * (6 + (size_t)opt->nheading) *
                                                      (size_t)P->nimg * (size_t)na * 16
                                                : 0);
    size_t planned = freq_par ? need + (size_t)(threads - 1) * per_job : need;
    /* The frequency-independent Rankine integrals, kept when they fit next to the rest */
    int ncache = 0;
    size_t cache_bytes = 0;
    if (!is_compressed(opt) && opt->rankine_cache >= 0 && P->kernel->rankine_count && P->kernel->rankine && P->kernel->rankine_coef &&
        P->kernel->wave) {
        ncache = P->kernel->rankine_count(P->kernel->user, opt->depth);
        ncache = ncache < 0 ? 0 : ncache > GF_BEM_MAX_RANKINE ? GF_BEM_MAX_RANKINE : ncache;
        /* (the rows of the rank holding the most, so that every rank makes the same choice) */
        size_t rows = P->nrank > 1 ? (size_t)gf_dist_rows(na, P->nb, 0, P->nrank) : (size_t)na;
        cache_bytes = (size_t)ncache * (size_t)P->nimg * rows * ((size_t)na + (size_t)P->nw) * sizeof(double);
        if (avail && planned + cache_bytes > avail)
            ncache = 0, cache_bytes = 0;
    }
    if (avail && planned > avail) {
        if (freq_par && need <= avail) {
            freq_par = 0;
            planned = need;
        } else {
            return GF_ERROR(err, GF_ENOMEM,
                            "bem: the problem needs %.2f GiB%s (%d unknowns per block x %d block%s, %s) but only %.2f "
                            "GiB is available%s; %s",
                            planned / 1073741824.0, P->nrank > 1 ? " per rank" : "", na, P->nimg,
                            P->nimg > 1 ? "s" : "",
                            P->nrank > 1 ? "lu-scalapack" : gf_linear_method_name(gf_linear_choose(na, &lmain)),
                            avail / 1073741824.0, P->nrank > 1 ? " to each rank" : "",
                            P->nrank > 1 ? "use a coarser mesh (--size), symmetry, or more ranks on more nodes"
                            : is_compressed(opt) ? "use a coarser mesh (--size), or plan a lower far-block rank "
                                                   "(bem.compressed_plan_rank) with a looser bem.compressed_tol"
                                                 : "use a coarser mesh (--size), symmetry, --solver gmres or "
                                                   "compressed, or more MPI ranks");
        }
    }
    if (is_compressed(opt))
        compressed_memory_plan(work, opt, P->nl, &pl->blocks);
    *pl = (run_plan){.blocks = pl->blocks,
                     .threads = threads,
                     .freq_par = freq_par,
                     .ncache = ncache,
                     .cache_bytes = cache_bytes,
                     .planned = planned,
                     .lmain = lmain};
    return GF_OK;
}

/* The whole body of the working mesh and its images' panels: P->full; the images' gf_panel and
 * gf_panel_brief one image after another in one block (the row pass takes them in one call);
 * the centroids, normals and areas of the whole wetted body, and its generalised normals
 * (n, r x n) with r from the reference point. name: the caller's mesh, for the messages. */
static int prepare_images(problem *P, const gf_mesh *work, const char *name, gf_error *err)
{
    const double *ref = P->opt->ref;
    if (!(P->full = whole_body(work, err)))
        return err->code;
    P->nfull_w = P->nimg * P->nw;
    P->gnormal = gf_malloc((size_t)P->nfull_w, sizeof *P->gnormal, err);
    P->fc = P->gnormal ? gf_malloc((size_t)P->nfull_w, sizeof *P->fc, err) : NULL;
    P->fn = P->fc ? gf_malloc((size_t)P->nfull_w, sizeof *P->fn, err) : NULL;
    P->fa = P->fn ? gf_malloc((size_t)P->nfull_w, sizeof *P->fa, err) : NULL;
    if (!P->fa)
        return err->code;
    if (!(P->pan[0] = gf_malloc((size_t)P->nimg * (size_t)work->npanel, sizeof(gf_panel), err)) ||
        !(P->brief[0] = gf_malloc((size_t)P->nimg * (size_t)work->npanel, sizeof(gf_panel_brief), err)))
        return err->code;
    for (int g = 1; g < P->nimg; g++) {
        P->pan[g] = P->pan[0] + (size_t)g * (size_t)work->npanel;
        P->brief[g] = P->brief[0] + (size_t)g * (size_t)work->npanel;
    }
    for (int g = 0; g < P->nimg; g++) {
        for (int j = 0; j < work->npanel; j++) {
            int rc = gf_panel_from_mesh(&P->pan[g][j], P->full, full_index(P, g, j), err);
            if (rc) {
                gf_error_prefix(err, "bem: mesh '%s' panel %d", name, j + 1);
                return rc;
            }
        }
        for (int j = 0; j < work->npanel; j++)
            gf_panel_brief_init(&P->pan[g][j], &P->brief[g][j]);
        for (int j = 0; j < P->nw; j++) {
            int q = full_index(P, g, j);
            memcpy(P->fc[q], P->pan[g][j].centroid, sizeof P->fc[q]);
            memcpy(P->fn[q], P->pan[g][j].normal, sizeof P->fn[q]);
            P->fa[q] = P->pan[g][j].area;
        }
    }
    for (int q = 0; q < P->nfull_w; q++) {
        const double *n = P->fn[q], *c = P->fc[q];
        double r[3] = {c[0] - ref[0], c[1] - ref[1], c[2] - ref[2]};
        P->gnormal[q][0] = n[0];
        P->gnormal[q][1] = n[1];
        P->gnormal[q][2] = n[2];
        P->gnormal[q][3] = r[1] * n[2] - r[2] * n[1];
        P->gnormal[q][4] = r[2] * n[0] - r[0] * n[2];
        P->gnormal[q][5] = r[0] * n[1] - r[1] * n[0];
    }
    return GF_OK;
}

/* The result P->res: its arrays, and what is known before the jobs run (sizes, the lid and its
 * gap, the plan, the solver of the frequencies). */
static int result_alloc(problem *P, const run_plan *pl, double gap_used, int ndropped, gf_error *err)
{
    const gf_bem_options *opt = P->opt;
    int nf = opt->nfreq, nh = opt->nheading, nfull = P->full->npanel, na = P->nw + P->nl;
    gf_bem_result *R = P->res = gf_calloc(1, sizeof *R, err);
    if (!R)
        return err->code;
    R->hydro = gf_hydro_alloc(nf, nh, err);
    R->haskind = gf_calloc((size_t)nf * (size_t)nh * 6 + 1, sizeof *R->haskind, err);
    if (!R->hydro || !R->haskind)
        return err->code;
    if (opt->keep_solution) {
        R->radiation_potential = gf_calloc((size_t)nf * 6 * (size_t)nfull + 1, sizeof(double complex), err);
        R->diffraction_potential = gf_calloc((size_t)nf * (size_t)nh * (size_t)nfull + 1, sizeof(double complex), err);
        if (!R->radiation_potential || !R->diffraction_potential)
            return err->code;
    }
    gf_hydro *h = R->hydro;
    if (nf)
        memcpy(h->omega, opt->omega, sizeof(double) * (size_t)nf);
    if (nh)
        memcpy(h->heading, opt->heading, sizeof(double) * (size_t)nh);
    h->rho = opt->rho;
    h->g = opt->g;
    h->depth = opt->depth;
    memcpy(h->ref, opt->ref, sizeof h->ref);
    memcpy(h->cg, opt->ref, sizeof h->cg);
    R->nblock = P->nimg;
    R->nunknown = na;
    R->nlid = P->nimg * P->nl;
    R->nlid_dropped = P->nimg * ndropped;
    R->lid_gap = gap_used;
    R->omega_irregular = P->nl == 0 ? 0 : gap_used > 0 ? sqrt(opt->g * M_PI / gap_used) : INFINITY;
    R->npanel_wetted = P->nfull_w;
    R->threads = pl->threads;
    R->freq_parallel = pl->freq_par;
    R->memory_planned = pl->planned;
    R->memory_near_planned = pl->blocks.near_bytes;
    R->memory_far_planned = pl->blocks.far_bytes;
    R->compressed_near_blocks = pl->blocks.nnear;
    R->compressed_far_blocks = pl->blocks.nfar;
    R->solver = P->nrank > 1 ? "lu-scalapack" : gf_linear_method_name(gf_linear_choose(na, &pl->lmain));
    R->nrank = P->nrank;
    R->rank_memory_peak = gf_calloc((size_t)P->nrank, sizeof *R->rank_memory_peak, err);
    return R->rank_memory_peak ? GF_OK : err->code;
}

/* The arrays of the planned Rankine cache (P->ncache groups), counted in the result's plan. */
static int rankine_cache_alloc(problem *P, const run_plan *pl, gf_error *err)
{
    size_t na = (size_t)(P->nw + P->nl);
    P->ncache = pl->ncache;
    for (int t = 0; t < P->ncache; t++) {
        size_t rows = (size_t)P->nrow_cache;
        P->cache_S[t] = alloc_big((size_t)P->nimg * rows * na, sizeof(double), err);
        P->cache_D[t] = alloc_big((size_t)P->nimg * rows * (size_t)P->nw, sizeof(double), err);
        if (!P->cache_S[t] || !P->cache_D[t])
            return err->code;
    }
    P->res->rankine_cached = P->ncache > 0;
    P->res->memory_rankine = pl->cache_bytes;
    P->res->memory_planned += pl->cache_bytes;
    return GF_OK;
}

/* The jobs of a run: the limits first (they are cheaper: no lid, radiation only), then the
 * frequencies. */
static job *job_list(const gf_bem_options *opt, int *njob, gf_error *err)
{
    int nf = opt->nfreq;
    job *jobs = gf_malloc((size_t)(nf + (opt->limits ? 2 : 0)) + 1, sizeof *jobs, err);
    if (!jobs)
        return NULL;
    int nj = 0;
    if (opt->limits) {
        jobs[nj++] = (job){.omega = 0, .K = 0, .slot = -1};
        jobs[nj++] = (job){.omega = INFINITY, .K = INFINITY, .slot = -2};
    }
    for (int f = 0; f < nf; f++)
        jobs[nj++] = (job){.omega = opt->omega[f], .K = opt->omega[f] * opt->omega[f] / opt->g, .slot = f};
    *njob = nj;
    return jobs;
}

/* Timings and counts summed over the jobs of a run. */
typedef struct run_totals {
    double t_asm, t_sol;  /* wall time of the assemblies (with the Rankine cache) and of the solves (s) */
    double c_asm, c_sol;  /* their CPU time (s) */
    double c_set;         /* CPU time of the kernel's per-frequency set-ups (s) */
    double flops;         /* flops of the first frequency's factorisations */
    int iters;            /* largest GMRES iteration count */
    const char *solver;   /* the linear solver's name */
} run_totals;

/* The Rankine cache (if planned) built, its time counted in the assembly's. */
static int rankine_cache_timed(problem *P, int threads, run_totals *tot, gf_error *err)
{
    if (!P->ncache)
        return GF_OK;
    double c0 = cpu_time(CLOCK_PROCESS_CPUTIME_ID), t0 = gf_wall_time();
    int rc = rankine_cache_build(P, threads, err);
    if (rc)
        return rc;
    P->prog_base += PROGRESS_STEPS;
    if (P->opt->progress && P->prog_total)
        P->opt->progress(P->opt->progress_user, P->prog_base, P->prog_total);
    P->res->cpu_rankine = cpu_time(CLOCK_PROCESS_CPUTIME_ID) - c0;
    tot->c_asm += P->res->cpu_rankine;
    tot->t_asm += gf_wall_time() - t0;
    return GF_OK;
}

/* Every job solved, in parallel over the jobs with one thread each (frequency-parallel mode,
 * one work space per thread), else one after another with all threads in each. */
static int run_jobs(problem *P, const run_plan *pl, const job *jobs, int nj, run_totals *tot, gf_error *err)
{
    const gf_bem_options *opt = P->opt;
    int rc = GF_OK, threads = pl->threads, nf = opt->nfreq;
    double t_asm = tot->t_asm, t_sol = tot->t_sol, c_asm = tot->c_asm, c_sol = tot->c_sol, c_set = tot->c_set,
           flops = tot->flops;
    int iters = tot->iters;
    long done = 0;
    const char *sname = tot->solver;
    int blas_old = openblas_get_num_threads();
    workspace wsp[MAX_JOB_THREADS];
    memset(wsp, 0, sizeof wsp);
    if (pl->freq_par) {
        openblas_set_num_threads(1);
        int fail = 0;
        gf_error first = {0};
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) reduction(+ : t_asm, t_sol, c_asm, c_sol, c_set)
        for (int q = 0; q < nj; q++) {
            if (fail)
                continue;
            gf_error e = {0};
            double ta = 0, ts = 0, fl = 0;
            int it = 0;
            const char *nm = NULL;
            double ca = 0, cs = 0, ce = 0;
            int r = solve_job(P, &jobs[q], &wsp[omp_get_thread_num()], 1, &ta, &ts, &ca, &cs, &ce, &it, &fl, &nm, &e);
            t_asm += ta;
            t_sol += ts;
            c_asm += ca;
            c_sol += cs;
            c_set += ce;
#pragma omp critical(gf_bem_progress)
            {
                if (r && !fail) {
                    fail = 1;
                    first = e;
                }
                if (it > iters)
                    iters = it;
                if (jobs[q].slot == 0)
                    flops = fl;
                done++;
                if (opt->progress && omp_get_thread_num() == 0)
                    opt->progress(opt->progress_user, done * PROGRESS_STEPS, (long)nj * PROGRESS_STEPS);
            }
        }
        if (fail)
            rc = GF_ERROR(err, first.code, "%s", first.message);
    } else {
        for (int q = 0; q < nj && !rc; q++) {
            double fl = 0;
            rc = solve_job(P, &jobs[q], &wsp[0], threads, &t_asm, &t_sol, &c_asm, &c_sol, &c_set, &iters, &fl,
                           &sname, err);
            if (jobs[q].slot == 0 || (nf == 0 && q == 0))
                flops = fl;
            P->prog_base += PROGRESS_STEPS;
            if (opt->progress)
                opt->progress(opt->progress_user, P->prog_base, P->prog_total);
        }
    }
    openblas_set_num_threads(blas_old);
    for (int t = 0; t < MAX_JOB_THREADS; t++)
        free(wsp[t].A);
    *tot = (run_totals){.t_asm = t_asm,
                        .t_sol = t_sol,
                        .c_asm = c_asm,
                        .c_sol = c_sol,
                        .c_set = c_set,
                        .flops = flops,
                        .iters = iters,
                        .solver = sname};
    return rc;
}

/* The run's totals into the result, which takes the whole body. */
static void result_finish(problem *P, const run_totals *tot, double t_start)
{
    gf_bem_result *R = P->res;
    R->hydro->has_limits = P->opt->limits;
    R->solver = tot->solver;
    R->time_assembly = tot->t_asm;
    R->time_solve = tot->t_sol;
    R->cpu_assembly = tot->c_asm;
    R->cpu_solve = tot->c_sol;
    R->cpu_setup = tot->c_set;
    R->factor_flops = tot->flops;
    R->gmres_iterations = tot->iters;
    R->mesh = P->full;
    P->full = NULL;
    R->time_total = gf_wall_time() - t_start;
}

static void problem_free(problem *P)
{
    gf_bem_result_free(&P->res);
    free(P->pan[0]);
    free(P->brief[0]);
    for (int t = 0; t < GF_BEM_MAX_RANKINE; t++) {
        free(P->cache_S[t]);
        free(P->cache_D[t]);
    }
    free(P->fc);
    free(P->fn);
    free(P->fa);
    gf_mesh_free(&P->full);
    free(P->gnormal);
    free(P->row_local);
}

/* Distributed: every rank must have been given the same problem (the row blocks of different
 * matrices would make no system at all); checked first, so that every later step, which
 * depends on these inputs only, succeeds or fails on all ranks alike. */
static int ranks_agree(const gf_mesh *mesh, const gf_bem_options *opt, gf_error *err)
{
    const gf_comm *c = opt->comm;
    struct {
        double rho, g, depth, ref[3], lid_size, lid_gap, tol;
        int nvertex, npanel, symmetry, nfreq, nheading, limits, lid, method, keep, rankine_cache;
    } key;
    memset(&key, 0, sizeof key); /* (padding bytes too: they are compared) */
    key.rho = opt->rho, key.g = opt->g, key.depth = opt->depth;
    memcpy(key.ref, opt->ref, sizeof key.ref);
    key.lid_size = opt->lid_size, key.lid_gap = opt->lid_gap, key.tol = opt->linear.tol;
    key.nvertex = mesh->nvertex, key.npanel = mesh->npanel, key.symmetry = mesh->symmetry;
    key.nfreq = opt->nfreq, key.nheading = opt->nheading, key.limits = opt->limits, key.lid = opt->lid;
    key.method = opt->linear.method, key.keep = opt->keep_solution, key.rankine_cache = opt->rankine_cache;
    int rc = gf_comm_agree(c, &key, sizeof key, "BEM options and mesh size", err);
    if (!rc)
        rc = gf_comm_agree(c, mesh->vertex, sizeof(double) * 3 * (size_t)mesh->nvertex, "mesh vertices", err);
    if (!rc)
        rc = gf_comm_agree(c, mesh->panel, sizeof(int) * 4 * (size_t)mesh->npanel, "mesh panels", err);
    if (!rc)
        rc = gf_comm_agree(c, mesh->part, sizeof(int) * (size_t)mesh->npanel, "mesh panel parts", err);
    if (!rc)
        rc = gf_comm_agree(c, opt->omega, sizeof(double) * (size_t)opt->nfreq, "frequencies", err);
    if (!rc)
        rc = gf_comm_agree(c, opt->heading, sizeof(double) * (size_t)opt->nheading, "headings", err);
    return rc;
}

/* The rows this process holds (P->nw, P->nl set): all of them serially; distributed, the
 * block-cyclic share of solver/mpi/dist_lu.h, the same for the system matrices of every job
 * (a row's owner and local index depend on its index only) and for the Rankine cache. */
static int distribute_rows(problem *P, gf_error *err)
{
    int na = P->nw + P->nl;
    P->nrow_cache = na;
    if (P->nrank == 1)
        return GF_OK;
    int rank = gf_comm_rank(P->comm);
    if (!(P->row_local = gf_malloc((size_t)na + 1, sizeof *P->row_local, err)))
        return err->code;
    for (int i = 0; i < na; i++)
        P->row_local[i] = gf_dist_owner(i, P->nb, P->nrank) == rank ? gf_dist_local_row(i, P->nb, P->nrank) : -1;
    P->nrow_cache = gf_dist_rows(na, P->nb, rank, P->nrank);
    return GF_OK;
}

int gf_bem_solve(const gf_mesh *mesh, const gf_bem_options *opt, gf_bem_result **out, gf_error *err)
{
    gf_error local = {0};
    if (!err)
        err = &local;
    if (!out)
        return GF_ERROR(err, GF_EINVAL, "bem: no output pointer");
    *out = NULL;
    int nrank = gf_comm_size(opt->comm);
    if (nrank > 1 && (opt->linear.method == GF_LINEAR_GMRES || is_compressed(opt)))
        return GF_ERROR(err, GF_EUNSUPPORTED,
                        "bem: --solver %s does not run across MPI ranks (%d here); use lu or auto (ScaLAPACK's LU), "
                        "or run without mpirun", is_compressed(opt) ? "compressed" : "gmres", nrank);
    int rc = nrank > 1 ? ranks_agree(mesh, opt, err) : GF_OK;
    if (!rc)
        rc = gf_bem_check(mesh, opt, err);
    if (rc)
        return rc;
    double t_start = gf_wall_time();
    /* The compressed solver takes the whole body (one block): its far blocks already exploit what
     * the symmetry blocks would, and one tree over the body keeps the block structure simple. */
    gf_mesh *expanded = NULL;
    if (is_compressed(opt) && nimages(mesh->symmetry) > 1) {
        if (!(expanded = whole_body(mesh, err)))
            return err->code;
        mesh = expanded;
    }
    problem P = {.opt = opt, .symmetry = mesh->symmetry, .nimg = nimages(mesh->symmetry), .comm = opt->comm,
                 .nrank = nrank, .nb = GF_DIST_LU_NB};
    P.kernel = opt->kernel ? opt->kernel : gf_bem_default_kernel();
    /* The working stored mesh: wetted panels, then the lid panels (mesh's, generated or none). */
    int nlid_mesh = count_lid(mesh);
    int use_mesh_lid = (opt->lid == GF_BEM_LID_DEFAULT && nlid_mesh > 0) || opt->lid == GF_BEM_LID_MESH;
    if (opt->lid == GF_BEM_LID_MESH && nlid_mesh == 0)
        return GF_ERROR(err, GF_EINVAL, "bem: --lid mesh asked for but mesh '%s' has no lid panels", mesh->name);
    int generate = (opt->lid == GF_BEM_LID_DEFAULT && nlid_mesh == 0) || opt->lid == GF_BEM_LID_AUTO;
    gf_mesh *work = NULL;
    if ((rc = working_mesh(mesh, use_mesh_lid, &work, err))) {
        gf_mesh_free(&expanded);
        return rc;
    }
    double gap_used = 0;
    int ndropped = 0, nj = 0;
    run_plan pl = {0};
    run_totals tot = {0};
    job *jobs = NULL;
    if (generate && ((rc = lid_plan_check(&P, work, opt->lid_size, err)) ||
                     (rc = generate_lid(&work, opt->lid_size, P.symmetry, err))))
        goto fail;
    if (count_lid(work) > 0 && opt->lid_gap >= 0 && (rc = apply_lid_gap(work, opt->lid_gap, &gap_used, &ndropped, err)))
        goto fail;
    P.nl = count_lid(work);
    P.nw = work->npanel - P.nl;
    if ((rc = distribute_rows(&P, err)) || (rc = plan_memory(&P, work, &pl, err)))
        goto fail;
    if ((rc = prepare_images(&P, work, mesh->name, err)) || (rc = result_alloc(&P, &pl, gap_used, ndropped, err)) ||
        (rc = rankine_cache_alloc(&P, &pl, err)))
        ;
    else if (!(jobs = job_list(opt, &nj, err)))
        rc = err->code;
    /* (an allocation that failed on one rank stops all of them) */
    if ((rc = gf_comm_join_status(P.comm, rc, err)))
        goto fail;
    P.cpu_clock = pl.freq_par ? CLOCK_THREAD_CPUTIME_ID : CLOCK_PROCESS_CPUTIME_ID;
    /* progress in steps within each frequency when they run one after another (PROGRESS_STEPS) */
    P.prog_base = 0;
    P.prog_total = pl.freq_par ? 0 : ((long)nj + (pl.ncache > 0)) * PROGRESS_STEPS;
    rc = rankine_cache_timed(&P, pl.threads, &tot, err);
    if ((rc = gf_comm_join_status(P.comm, rc, err)))
        goto fail;
    tot.solver = P.res->solver;
    if ((rc = run_jobs(&P, &pl, jobs, nj, &tot, err)))
        goto fail;
    result_finish(&P, &tot, t_start);
    /* every rank's peak memory, for the report of the plan against what was used */
    double peak = gf_memory_peak();
    if ((rc = gf_comm_allgather_double(P.comm, &peak, 1, P.res->rank_memory_peak, err)))
        goto fail;
    *out = P.res;
    P.res = NULL;
fail:
    free(jobs);
    problem_free(&P);
    gf_mesh_free(&work);
    gf_mesh_free(&expanded);
    return rc;
}

/* ---------------------------------------------------------------- RAOs */

int gf_bem_rao(gf_hydro *h, gf_error *err)
{
    if (!h)
        return GF_ERROR(err, GF_EINVAL, "rao: no hydro");
    free(h->rao);
    h->rao = gf_calloc((size_t)h->nfreq * (size_t)h->nheading * 6 + 1, sizeof *h->rao, err);
    if (!h->rao)
        return err->code;
    /* Per frequency: the 6 x 6 impedance Z (row-major, i.e. Z^T in LAPACK's column-major
     * order, hence the transposed solve) factored once, all headings solved together. */
    const int n = 6, nrhs = h->nheading;
    for (int f = 0; f < h->nfreq && nrhs > 0; f++) {
        double w = h->omega[f];
        double complex Z[36];
        int ipiv[6], info = 0;
        for (int k = 0; k < 36; k++)
            Z[k] = -w * w * (h->mass[k] + h->added_mass[(long)f * 36 + k]) +
                   I * w * (h->damping[(long)f * 36 + k] + h->external_damping[k]) + h->restoring[k];
        zgetrf_(&n, &n, Z, &n, ipiv, &info);
        if (info > 0)
            return GF_ERROR(err, GF_ENUMERIC,
                            "rao: the equation of motion is singular at w = %g rad/s (a mode with no mass, "
                            "restoring or damping?)",
                            w);
        if (info < 0)
            return GF_ERROR(err, GF_ELIB, "rao: zgetrf argument %d invalid", -info);
        /* the excitation of frequency f is [heading][mode]: one column of 6 per heading */
        double complex *x = h->rao + gf_hydro_fhm(h, f, 0, 0);
        memcpy(x, h->excitation + gf_hydro_fhm(h, f, 0, 0), sizeof *x * 6 * (size_t)nrhs);
        zgetrs_("T", &n, &nrhs, Z, &n, ipiv, x, &n, &info, 1);
        if (info < 0)
            return GF_ERROR(err, GF_ELIB, "rao: zgetrs argument %d invalid", -info);
    }
    return GF_OK;
}
