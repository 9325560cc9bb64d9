#include "solver/setup/pipeline.h"

#include <errno.h>
#include <math.h>
#include <omp.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <time.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "mesh/mesh_io.h"
#include "solver/base/clock.h"
#include "solver/io/hydro_h5.h"
#include "solver/io/wamit.h"
#include "solver/base/output_file.h"
#include "solver/io/radiation_h5.h"
#include "solver/io/run_h5.h"
#include "solver/setup/field_frames.h"
#include "solver/setup/hull_frames.h"
#include "solver/setup/mesh_case.h"
#include "solver/setup/td_case.h"

static void announce(const gf_pipeline_monitor *m, gf_pipeline_stage stage, long total, const char *detail)
{
    if (m && m->stage)
        m->stage(m->user, stage, total, detail);
}

/* ---- case -> mesh ---- */

void gf_pipeline_mesh_options_init(gf_pipeline_mesh_options *o)
{
    memset(o, 0, sizeof *o);
}

void gf_pipeline_mesh_result_free(gf_pipeline_mesh_result **r)
{
    if (r == NULL || *r == NULL)
        return;
    gf_check_report_free(&(*r)->check);
    gf_mesh_free(&(*r)->mesh);
    free(*r);
    *r = NULL;
}

/* mesh.vtu and mesh.gdf in dir (created): both or neither. */
static int write_mesh_files(const gf_mesh *m, const char *dir, double g, gf_error *err)
{
    if (mkdir(dir, 0777) != 0 && errno != EEXIST)
        return GF_ERROR(err, GF_EIO, "cannot create output folder %s: %s", dir, strerror(errno));
    struct stat sb;
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode))
        return GF_ERROR(err, GF_EIO, "output path %s is not a folder", dir);
    char vtu[GF_PIPELINE_PATH_MAX + 16], gdf[GF_PIPELINE_PATH_MAX + 16];
    snprintf(vtu, sizeof vtu, "%s/mesh.vtu", dir);
    snprintf(gdf, sizeof gdf, "%s/mesh.gdf", dir);
    /* all or none: ParaView's VTU, then WAMIT's GDF, NEMOH's .dat and HAMS's .pnl */
    int rc = gf_mesh_write_vtu(m, vtu, 1, err);
    if (rc == GF_OK && (rc = gf_mesh_write_gdf(m, gdf, g, err)) != GF_OK)
        unlink(vtu);
    if (rc == GF_OK && (rc = gf_mesh_write_exchange(m, dir, err)) != GF_OK) {
        unlink(vtu);
        unlink(gdf);
    }
    return rc;
}

int gf_pipeline_mesh(const gf_case *c, const gf_pipeline_mesh_options *o, gf_pipeline_mesh_result **out,
                     gf_error *err)
{
    *out = NULL;
    gf_pipeline_mesh_result *r = calloc(1, sizeof *r);
    if (r == NULL)
        return GF_ERROR(err, GF_ENOMEM, "no memory for the mesh result");
    announce(&o->monitor, GF_PIPELINE_MESH, 0, NULL);
    int rc;
    if ((rc = gf_mesh_from_case(c, &r->mesh, err)) != GF_OK ||
        (rc = gf_hydrostatics_compute(r->mesh, &r->hs, err)) != GF_OK ||
        (rc = gf_mesh_case_stability(c, &r->hs, o->cog, o->rho, o->g, &r->have_cog, &r->st, &r->rho, &r->g, err)) !=
            GF_OK) {
        gf_pipeline_mesh_result_free(&r);
        return rc;
    }
    gf_check_options opt;
    gf_check_options_default(&opt);
    opt.wavelength_min = gf_case_double(c, "mesh.wavelength_min");
    opt.panels_per_wavelength = gf_case_double(c, "mesh.panels_per_wavelength");
    if ((rc = gf_mesh_check(r->mesh, &opt, &r->check, err)) != GF_OK) {
        gf_pipeline_mesh_result_free(&r);
        return rc;
    }
    r->check_failed = o->strict && r->check.nerror > 0;
    if (!r->check_failed && o->outdir) {
        if ((rc = write_mesh_files(r->mesh, o->outdir, r->g, err)) != GF_OK) {
            gf_pipeline_mesh_result_free(&r);
            return rc;
        }
        r->wrote = 1;
    }
    *out = r;
    return GF_OK;
}

/* ---- case -> hydro.h5 ---- */

void gf_pipeline_bem_options_init(gf_pipeline_bem_options *o)
{
    memset(o, 0, sizeof *o);
    o->output = "hydro.h5";
}

void gf_pipeline_bem_result_free(gf_pipeline_bem_result **r)
{
    if (r == NULL || *r == NULL)
        return;
    gf_bem_result_free(&(*r)->bem);
    gf_bem_resolution_free(&(*r)->resolution);
    free(*r);
    *r = NULL;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Rigid-body mass matrix about ref of mass m with its CoG at cog and the inertia tensor I_ref
 * about ref (3 x 3, row-major): [[m 1, -m [r]x], [m [r]x, I_ref]] with r = cog - ref (force
 * = m (a + alpha x r)). A NaN tensor (inertia not given) leaves the rotational block NaN. */
static void mass_matrix(double m, const double cog[3], const double ref[3], const double inertia_ref[9], double M[36])
{
    memset(M, 0, sizeof(double) * 36);
    double r[3] = {cog[0] - ref[0], cog[1] - ref[1], cog[2] - ref[2]};
    for (int k = 0; k < 3; k++)
        M[k * 6 + k] = m;
    double X[9] = {0, -r[2], r[1], r[2], 0, -r[0], -r[1], r[0], 0}; /* [r]x */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            M[i * 6 + 3 + j] = -m * X[i * 3 + j];
            M[(3 + i) * 6 + j] = m * X[i * 3 + j];
            M[(3 + i) * 6 + 3 + j] = inertia_ref[i * 3 + j];
        }
}

/* The circular frequencies of bem.periods (sorted ascending) or else of the range bem.omega,
 * into *omega (malloc'ed, *nf of them), and the headings of bem.headings into *heading. */
static int bem_frequencies(const gf_case *c, double **omega, int *nf, double **heading, int *nh, gf_error *err)
{
    double per[1000], hd[360], om[3];
    *nf = 0;
    int np = gf_case_doubles(c, "bem.periods", per, 1000);
    if (np > 0) {
        *omega = malloc(sizeof(double) * (size_t)np);
        if (*omega == NULL)
            return GF_ERROR(err, GF_ENOMEM, "no memory for %d frequencies", np);
        for (int k = 0; k < np; k++) {
            if (!(per[k] > 0) || !isfinite(per[k]))
                return GF_ERROR(err, GF_EINVAL, "bem.periods: period %d is %g s; periods must be finite and > 0",
                                k + 1, per[k]);
            (*omega)[(*nf)++] = 2 * M_PI / per[k];
        }
        qsort(*omega, (size_t)*nf, sizeof(double), cmp_double);
    } else {
        gf_case_doubles(c, "bem.omega", om, 3);
        if (!(om[0] > 0) || !(om[1] >= om[0]) || !(om[2] > 0))
            return GF_ERROR(err, GF_EINVAL,
                            "bem.omega = [%g, %g, %g]: need first > 0, last >= first, step > 0 (rad/s); the limits "
                            "w = 0 and w = inf are solved separately (bem.limits)",
                            om[0], om[1], om[2]);
        /* counted in double: a range of 1e300 steps must not wrap an int */
        double count = floor((om[1] - om[0]) / om[2] + 1e-9) + 1;
        if (!(count <= 100000))
            return GF_ERROR(err, GF_EINVAL, "bem.omega = [%g, %g, %g] gives %.17g frequencies (at most 100000)",
                            om[0], om[1], om[2], count);
        int n = (int)count;
        *omega = malloc(sizeof(double) * (size_t)n);
        if (*omega == NULL)
            return GF_ERROR(err, GF_ENOMEM, "no memory for %d frequencies", n);
        for (int k = 0; k < n; k++)
            (*omega)[(*nf)++] = om[0] + k * om[2];
    }
    for (int k = 1; k < *nf; k++)
        if (!((*omega)[k] > (*omega)[k - 1]))
            return GF_ERROR(err, GF_EINVAL, "bem: frequencies repeat (%g rad/s twice)", (*omega)[k]);
    *nh = gf_case_doubles(c, "bem.headings", hd, 360);
    *heading = malloc(sizeof(double) * (size_t)(*nh > 0 ? *nh : 1));
    if (*heading == NULL)
        return GF_ERROR(err, GF_ENOMEM, "no memory for %d headings", *nh);
    memcpy(*heading, hd, sizeof(double) * (size_t)*nh);
    return GF_OK;
}

/* The stability of the mesh's hydrostatics by the rule of `gyroflume mesh`
 * (gf_mesh_case_stability): cog as given; else ship.cog with its height from ship.gm_t when
 * that is set (the paper gives GM, not KG), on the vertical through the centre of buoyancy;
 * else ship.cog (default the origin) about ship.reference_point (default the CoG). */
static int bem_stability(const gf_case *c, const gf_hydrostatics *hs, const double *cog_given, gf_stability *st,
                         double *rho, double *g, gf_error *err)
{
    int have_cog = 0;
    int rc = gf_mesh_case_stability(c, hs, cog_given, 0.0, 0.0, &have_cog, st, rho, g, err);
    if (rc || have_cog)
        return rc;
    double cog[3], ref[3];
    gf_case_doubles(c, "ship.cog", cog, 3);
    if (gf_case_doubles(c, "ship.reference_point", ref, 3) != 3)
        memcpy(ref, cog, sizeof ref);
    return gf_hydrostatics_stability(hs, *rho, *g, gf_case_double(c, "ship.mass"), cog, ref, st, err);
}

/* The BEM options of the case's bem.* keys. */
static void bem_options_from_case(const gf_case *c, double rho, double g, const double ref[3], int threads_default,
                                  gf_bem_options *o)
{
    gf_bem_options_init(o);
    o->rho = rho;
    o->g = g;
    o->depth = gf_case_double(c, "environment.depth");
    memcpy(o->ref, ref, sizeof o->ref);
    o->limits = gf_case_bool(c, "bem.limits");
    const char *lid = gf_case_string(c, "bem.lid");
    o->lid = !strcmp(lid, "auto") ? GF_BEM_LID_AUTO : !strcmp(lid, "mesh") ? GF_BEM_LID_MESH
           : !strcmp(lid, "none") ? GF_BEM_LID_NONE : GF_BEM_LID_DEFAULT;
    o->lid_size = gf_case_double(c, "bem.lid_size");
    o->lid_gap = gf_case_double(c, "bem.lid_gap");
    const char *sol = gf_case_string(c, "bem.solver");
    o->linear.method = !strcmp(sol, "lu")           ? GF_LINEAR_LU
                       : !strcmp(sol, "gmres")      ? GF_LINEAR_GMRES
                       : !strcmp(sol, "compressed") ? GF_LINEAR_COMPRESSED
                                                    : GF_LINEAR_AUTO;
    o->compressed.tol = gf_case_double(c, "bem.compressed_tol");
    o->compressed.eta = gf_case_double(c, "bem.compressed_eta");
    o->compressed.max_rank = gf_case_int(c, "bem.compressed_max_rank");
    o->compressed.plan_rank = gf_case_int(c, "bem.compressed_plan_rank");
    o->linear.tol = gf_case_double(c, "bem.gmres_tol");
    o->threads = gf_case_int(c, "bem.threads");
    if (o->threads <= 0)
        o->threads = threads_default;
    o->keep_solution = gf_case_bool(c, "bem.keep_solution");
}

/* Body properties, restoring, the rigid-body mass matrix (the inertia of the case's form,
 * gf_mesh_case_inertia), the external linear roll damping ship.roll_damping_linear (0 unless
 * the case gives it) and the RAOs. Without an inertia the mass matrix's rotational block is
 * NaN (unknown) and the RAOs are left out: A, B and X do not depend on the mass. */
static int bem_body(const gf_case *c, const gf_hydrostatics *hs, const gf_stability *st, int nf, int nh, gf_hydro *h,
                    gf_error *err)
{
    memcpy(h->cg, st->cog, sizeof h->cg);
    memcpy(h->cb, hs->cob, sizeof h->cb);
    h->volume = hs->volume;
    memcpy(h->restoring, st->restoring, sizeof h->restoring);
    double inertia[9];
    int given = 0;
    int rc = gf_mesh_case_inertia(c, st, inertia, &given, err);
    if (rc)
        return rc;
    mass_matrix(st->mass, st->cog, st->ref, inertia, h->mass);
    memset(h->external_damping, 0, sizeof h->external_damping);
    h->external_damping[3 * 6 + 3] = gf_case_double(c, "ship.roll_damping_linear");
    return given && nf > 0 && nh > 0 ? gf_bem_rao(h, err) : GF_OK;
}

/* The time-domain inputs every hydro.h5 carries (WEC-Sim reads them from the file): the radiation
 * impulse response K(t) on BEMIO's default grid (radiationIRF: 0 .. 100 s in 1001 samples, past
 * WEC-Sim's default cicEndTime of 60 s), the state space of all 36 pairs as `sim` fits it
 * (sim.ss_tolerance, sim.ss_max_order; all six modes, so a run of all six takes it as it is) and
 * the excitation impulse response on BEMIO's default grid (excitationIRF: -100 .. 100 s in 1001
 * times, 1001 frequencies over the table's band). Nothing with fewer than two frequencies. */
#define BEM_IRF_T_END 100.0
#define BEM_IRF_NT 1001
#define BEM_IRF_NW 1001

typedef struct bem_memory {
    gf_retardation *ret;
    gf_radiation_ss *ss;
    gf_radiation_fit_settings fit;
    gf_excitation_irf *exc;
} bem_memory;

static void bem_memory_free(bem_memory *m)
{
    gf_retardation_free(&m->ret);
    gf_radiation_ss_free(&m->ss);
    gf_excitation_irf_free(&m->exc);
}

static int bem_memory_compute(const gf_case *c, const gf_hydro *h, bem_memory *m, gf_error *err)
{
    memset(m, 0, sizeof *m);
    if (h->nfreq < 2)
        return GF_OK;
    m->fit.tolerance = gf_case_double(c, "sim.ss_tolerance");
    m->fit.max_order = gf_case_int(c, "sim.ss_max_order");
    m->fit.modes = 63;
    m->fit.method = GF_RADIATION_FIT_METHOD;
    int rc = gf_retardation_compute(h, BEM_IRF_T_END, BEM_IRF_T_END / (BEM_IRF_NT - 1), &m->ret, err);
    if (rc == GF_OK) {
        /* A_inf enters only the fit's diagnostics (table_error): the table's, or the estimate */
        const double *ainf = h->has_limits ? h->added_mass_inf : m->ret->added_mass_inf;
        rc = gf_radiation_ss_identify(h, ainf, m->fit.tolerance, m->fit.max_order, &m->ss, err);
    }
    if (rc == GF_OK)
        rc = gf_excitation_irf_compute(h, BEM_IRF_T_END, BEM_IRF_NT, BEM_IRF_NW, &m->exc, err);
    if (rc) {
        gf_error_prefix(err, "the radiation memory and excitation impulse response of hydro.h5");
        bem_memory_free(m);
    }
    return rc;
}

/* hydro.h5 with the time-domain inputs, the solver options, timings and provenance. */
static int bem_write(const gf_case *c, const gf_bem_options *o, const gf_bem_result *res, const bem_memory *mem,
                     const gf_bem_resolution *resolution, const char *path, gf_output *out, gf_error *err)
{
    const char *tnames[3] = {"assembly", "solve", "total"};
    double tsec[3] = {res->time_assembly, res->time_solve, res->time_total};
    char opts[1024], comp[400] = "";
    if (res->compressed_near_blocks) /* the compressed solver's settings and blocks by type */
        snprintf(comp, sizeof comp,
                 ",\"compressed\":{\"tol\":%g,\"eta\":%g,\"leaf\":%d,\"max_rank\":%d,\"near_blocks\":%d,"
                 "\"far_blocks\":%d,\"near_bytes\":%zu,\"far_bytes_planned\":%zu,\"far_bytes\":%zu,\"rank_max\":%d,"
                 "\"ratio_to_dense\":%.4g}",
                 o->compressed.tol, o->compressed.eta, o->compressed.leaf, o->compressed.max_rank,
                 res->compressed_near_blocks, res->compressed_far_blocks, res->memory_near_planned,
                 res->memory_far_planned, res->memory_far, res->compressed_rank_max, res->compressed_ratio);
    snprintf(opts, sizeof opts,
             "{\"formulation\":\"direct, constant panels\",\"solver\":\"%s\",\"gmres_tol\":%g,\"lid\":\"%s\","
             "\"lid_panels\":%d,\"lid_gap\":%g,\"blocks\":%d,\"unknowns_per_block\":%d,\"threads\":%d,\"limits\":%s%s}",
             res->solver, o->linear.tol, gf_case_string(c, "bem.lid"), res->nlid, res->lid_gap, res->nblock,
             res->nunknown, res->threads, o->limits ? "true" : "false", comp);
    gf_hydro_h5_extras ex = {.body_name = gf_case_string(c, "ship.name"),
                             .mesh = res->mesh,
                             .radiation_potential = res->radiation_potential,
                             .diffraction_potential = res->diffraction_potential,
                             .solver_options = opts,
                             .ntiming = 3,
                             .timing_name = tnames,
                             .timing_seconds = tsec,
                             .case_text = gf_case_text(c),
                             .case_hash = gf_case_hash(c),
                             .retardation = mem->ret,
                             .state_space = mem->ss,
                             .state_space_fit = mem->ss ? &mem->fit : NULL,
                             .excitation_irf = mem->exc,
                             .resolution = resolution};
    return gf_hydro_write_h5_begin(path, res->hydro, &ex, out, err);
}

int gf_pipeline_bem(const gf_case *c, const gf_pipeline_bem_options *o, gf_pipeline_bem_result **out,
                    gf_error *err)
{
    /* the OpenMP thread count before any meshing: Gmsh sets it to its own General.NumThreads (1)
     * when it initialises, which would leave the BEM on one thread */
    int threads_at_start = omp_get_max_threads();
    *out = NULL;
    /* the outputs checked before the work: a device or a folder there fails at once */
    int writer = gf_comm_rank(o->comm) == 0; /* the rank that writes the files */
    int rc = GF_OK;
    if (writer && o->output)
        rc = gf_output_check(o->output, NULL, err);
    for (int k = 0; writer && rc == GF_OK && o->wamit && k < 2; k++) {
        char p[GF_PIPELINE_PATH_MAX + 8];
        snprintf(p, sizeof p, "%s.%s", o->wamit, k == 0 ? "1" : "hst");
        rc = gf_output_check(p, NULL, err);
    }
    if ((rc = gf_comm_join_status(o->comm, rc, err)))
        return rc;
    gf_pipeline_bem_result *r = calloc(1, sizeof *r);
    if (r == NULL)
        return GF_ERROR(err, GF_ENOMEM, "no memory for the BEM result");
    gf_mesh *mesh = NULL;
    double *omega = NULL, *heading = NULL;
    rc = bem_frequencies(c, &omega, &r->nfreq, &heading, &r->nheading, err);
    if (rc == GF_OK) {
        announce(&o->monitor, GF_PIPELINE_MESH, 0, NULL);
        rc = gf_mesh_from_case(c, &mesh, err);
    }
    if (rc == GF_OK)
        rc = gf_hydrostatics_compute(mesh, &r->hs, err);
    gf_stability st;
    double rho = 0.0, g = 0.0;
    if (rc == GF_OK)
        rc = bem_stability(c, &r->hs, o->cog, &st, &rho, &g, err);
    if (rc == GF_OK) { /* the inertia's keys checked before the solve (bem_body uses them) */
        double inertia[9];
        int given;
        rc = gf_mesh_case_inertia(c, &st, inertia, &given, err);
    }
    gf_bem_options bo;
    if (rc == GF_OK) {
        bem_options_from_case(c, rho, g, st.ref, threads_at_start, &bo);
        bo.nfreq = r->nfreq;
        bo.omega = omega;
        bo.nheading = r->nheading;
        bo.heading = heading;
        r->limits = bo.limits;
        rc = gf_bem_check(mesh, &bo, err); /* every check before any work */
    }
    if (rc == GF_OK) {
        announce(&o->monitor, GF_PIPELINE_BEM, r->nfreq + (bo.limits ? 2 : 0), NULL);
        bo.progress = o->monitor.progress;
        bo.progress_user = o->monitor.user;
        bo.comm = o->comm;
        rc = gf_bem_solve(mesh, &bo, &r->bem, err);
    }
    if (rc == GF_OK)
        rc = gf_bem_resolution_compute(r->bem->mesh, r->bem->npanel_wetted, r->bem->hydro,
                                       gf_case_double(c, "bem.panels_per_wavelength_min"), &r->resolution, err);
    if (rc == GF_OK)
        rc = bem_body(c, &r->hs, &st, r->nfreq, r->nheading, r->bem->hydro, err);
    bem_memory mem = {0};
    if (rc == GF_OK)
        rc = bem_memory_compute(c, r->bem->hydro, &mem, err);
    /* hydro.h5 the primary and the WAMIT files its companions: both complete as temporary
     * files, then published together (gf_output_publish: no WAMIT file of another run beside
     * this hydro.h5) */
    gf_output outs[1 + GF_WAMIT_NFILES];
    for (int k = 0; k < 1 + GF_WAMIT_NFILES; k++)
        gf_output_init(&outs[k]);
    if (rc == GF_OK && writer)
        rc = bem_write(c, &bo, r->bem, &mem, &r->resolution, o->output, &outs[0], err);
    bem_memory_free(&mem);
    if (rc == GF_OK && writer && o->wamit)
        rc = gf_hydro_write_wamit_begin(o->wamit, r->bem->hydro, outs + 1, err);
    if (rc == GF_OK && writer)
        rc = gf_output_publish(outs, o->wamit ? 1 + GF_WAMIT_NFILES : 1, err);
    /* every rank returns the writer's status (a failed write fails the whole run) */
    rc = gf_comm_join_status(o->comm, rc, err);
    for (int k = 0; k < 1 + GF_WAMIT_NFILES; k++)
        gf_output_abort(&outs[k]);
    gf_mesh_free(&mesh);
    free(omega);
    free(heading);
    if (rc) {
        gf_pipeline_bem_result_free(&r);
        return rc;
    }
    *out = r;
    return GF_OK;
}

const char *gf_pipeline_hydro_source_name(gf_pipeline_hydro_source source)
{
    return source == GF_PIPELINE_HYDRO_REUSED ? "reused" : source == GF_PIPELINE_HYDRO_COMPUTED ? "computed" : "given";
}

int gf_pipeline_hydro(const gf_case *c, const char *cache_dir, const gf_pipeline_monitor *monitor,
                      gf_pipeline_hydro_result *out, gf_error *err)
{
    memset(out, 0, sizeof *out);
    const char *given = gf_case_string(c, "sim.hydro");
    if (*given) {
        /* the case names its hydro.h5 (or the analytic model): no mesh, no BEM */
        snprintf(out->path, sizeof out->path, "%s", given);
        out->source = GF_PIPELINE_HYDRO_GIVEN;
        return GF_OK;
    }
    char key[65];
    int rc = gf_hydro_cache_key(c, key, err);
    if (rc)
        return rc;
    if (mkdir(cache_dir, 0777) != 0 && errno != EEXIST)
        return GF_ERROR(err, GF_EIO, "cannot create the cache folder %s", cache_dir);
    snprintf(out->path, sizeof out->path, "%s/hydro-%.16s.h5", cache_dir, key);
    memcpy(out->cache_key, key, sizeof out->cache_key);
    if (access(out->path, R_OK) == 0) {
        out->source = GF_PIPELINE_HYDRO_REUSED;
        announce(monitor, GF_PIPELINE_HYDRO_CACHED, 0, out->path);
        return GF_OK;
    }
    out->source = GF_PIPELINE_HYDRO_COMPUTED;
    announce(monitor, GF_PIPELINE_HYDRO_COMPUTE, 0, out->path);
    gf_pipeline_bem_options bo;
    gf_pipeline_bem_options_init(&bo);
    bo.output = out->path;
    if (monitor)
        bo.monitor = *monitor;
    gf_pipeline_bem_result *br = NULL;
    rc = gf_pipeline_bem(c, &bo, &br, err);
    gf_pipeline_bem_result_free(&br);
    if (rc)
        gf_error_prefix(err, "the BEM stage (into %s)", out->path);
    return rc;
}

/* ---- hydro.h5 -> run.h5 ---- */

void gf_pipeline_sim_options_init(gf_pipeline_sim_options *o)
{
    memset(o, 0, sizeof *o);
    o->gyro_on = 1;
    o->fields = 1;
    o->anti_roll_rate = NAN;
    o->cache_dir = "gyroflume-cache";
}

/* sim.model = "paper": the seed paper's roll-only model (bodies/paper_model.h), its series
 * mapped onto the run.h5 layout (roll as mode 4, one gyro); the summary is computed by the
 * same statistics as the Cummins runs, after sim.transient. */
static int sim_paper(const gf_case *c, const gf_pipeline_sim_options *o, gf_pipeline_sim_result *out,
                     gf_error *err)
{
    gf_paper_params pp;
    int rc = gf_paper_model_params_from_case(c, &pp, err);
    if (rc)
        return rc;
    /* paper.slope_hydro: the effective wave slope from the hull's BEM roll excitation */
    rc = gf_paper_slope_from_case(c, &pp, &out->slope, &out->slope_from_bem, err);
    if (rc)
        return rc;
    out->wave_period = pp.wave_period;
    out->sea = (gf_pipeline_sea){.spectrum = "regular", .hs = pp.wave_height, .tp = pp.wave_period, .heading = NAN};
    out->duration_s = pp.duration;
    gf_paper_result pr;
    memset(&pr, 0, sizeof pr);
    double wall0 = gf_wall_time();
    rc = gf_paper_model_run(&pp, &pr, err);
    double wall = gf_wall_time() - wall0;
    if (rc)
        return rc;
    gf_td_results r;
    memset(&r, 0, sizeof r);
    r.nt = pr.nt;
    r.natt = 1;
    r.t = pr.t;
    r.x = calloc((size_t)pr.nt * 6, sizeof(double));
    r.v = calloc((size_t)pr.nt * 6, sizeof(double));
    r.eta = calloc((size_t)pr.nt, sizeof(double));
    r.att = calloc((size_t)pr.nt * GF_TD_ATT_NOUT, sizeof(double));
    r.force = calloc((size_t)pr.nt * 30, sizeof(double));
    r.energy = calloc((size_t)pr.nt, sizeof(double));
    if (!r.x || !r.v || !r.eta || !r.att || !r.force || !r.energy) {
        rc = GF_ERROR(err, GF_ENOMEM, "paper model: no memory for %d samples", pr.nt);
    } else {
        for (int k = 0; k < pr.nt; k++) {
            r.x[(long)k * 6 + 3] = pr.phi[k];
            r.v[(long)k * 6 + 3] = pr.phi_dot[k];
            /* regular wave of height H: elevation at the origin (sin, as the paper's alpha_m) */
            r.eta[k] = 0.5 * pp.wave_height * sin(2 * M_PI / pp.wave_period * pr.t[k]);
            double *a = r.att + (long)k * GF_TD_ATT_NOUT;
            a[GF_TD_ATT_ANGLE] = pr.beta[k];
            a[GF_TD_ATT_RATE] = pr.beta_dot[k];
            a[GF_TD_ATT_SPIN] = pp.spin_inertia > 0 ? pr.H / pp.spin_inertia : 0.0;
            a[GF_TD_ATT_TORQUE] = 0.0; /* the paper's law is a kinematic precession rate: no gimbal torque */
            a[GF_TD_ATT_GAIN] = pr.level[k];
            r.force[(long)k * 30 + 4 * 6 + 3] = pr.moment[k];
        }
        rc = gf_td_statistics(&r, gf_case_double(c, "sim.transient"), &r.summary, err);
        r.summary.wall_s = wall;
        out->summary = r.summary;
        out->phi_b = pr.phi_b;
        out->phi_a = pr.phi_a;
        out->anti_roll = pr.anti_roll;
        out->beta_max = pr.beta_max;
        gf_run_meta meta = {.case_text = gf_case_text(c), .case_hash = gf_case_hash(c),
                            .radiation = "paper model (roll only)", .dt = pp.dt, .anti_roll_rate = pr.anti_roll};
        if (rc == GF_OK && o->output)
            rc = gf_run_h5_write(o->output, &r, NULL, &meta, err);
    }
    r.t = NULL;
    free(r.x);
    free(r.v);
    free(r.eta);
    free(r.att);
    free(r.force);
    free(r.energy);
    gf_paper_result_free(&pr);
    return rc;
}

/* The radiation memory into the run.h5 before it is published (gf_run_meta.before_publish). */
typedef struct store_radiation {
    const gf_case *c;
    const gf_sim *s;
} store_radiation;
static int store_radiation_hook(const char *tmp_path, void *user, gf_error *err)
{
    const store_radiation *sr = user;
    return gf_sim_store_radiation(sr->c, sr->s, tmp_path, err);
}

/* The run.h5 series compressed on a thread of their own while the integrator runs: the
 * integrator's progress (every 1000 steps, gf_td_run) publishes the records done so far
 * (release), the packer thread compresses the chunks below them (acquire). The bytes are those
 * of a compression after the run (gf_h5_packed). */
typedef struct sim_packing {
    const gf_pipeline_monitor *monitor;
    gf_run_packer *packer;
    long every;          /* steps per record */
    atomic_long ready;   /* records complete */
    atomic_int finished; /* the run has ended */
} sim_packing;

static void sim_packing_progress(void *user, long done, long total)
{
    sim_packing *sp = user;
    atomic_store_explicit(&sp->ready, done / sp->every + 1, memory_order_release);
    if (sp->monitor->progress)
        sp->monitor->progress(sp->monitor->user, done, total);
}

static void *sim_packing_thread(void *user)
{
    sim_packing *sp = user;
    long done = 0;
    for (;;) {
        int fin = atomic_load_explicit(&sp->finished, memory_order_acquire);
        long ready = atomic_load_explicit(&sp->ready, memory_order_acquire);
        if (ready > done) {
            gf_run_packer_advance(sp->packer, ready);
            done = ready;
        }
        if (fin)
            return NULL; /* the rest (the last records) is the writer's */
        if (ready <= done) {
            struct timespec pause = {0, 2000000}; /* 2 ms: some 200 records at the defaults */
            nanosleep(&pause, NULL);
        }
    }
}

/* Cummins' equation (solver/td) set up by gf_sim_setup. */
static int sim_cummins(const gf_case *c, const gf_pipeline_sim_options *o, gf_pipeline_sim_result *out,
                       gf_error *err)
{
    gf_sim s;
    int rc = gf_sim_setup(c, o->hydro, o->gyro_on, &s, err);
    if (rc)
        return rc;
    out->excitation_outside = gf_td_excitation_outside_fraction(s.td);
    const gf_radiation_ss *ss = gf_td_state_space(s.td);
    out->table_min_eig = ss ? ss->table_min_eig : 0.0;
    out->table_min_eig_omega = ss ? ss->table_min_eig_omega : 0.0;
    out->hs_target = s.waves->hs_target;
    snprintf(out->sea.spectrum, sizeof out->sea.spectrum, "%s", s.waves->spectrum);
    out->sea.hs = s.waves->hs_target;
    out->sea.tp = s.waves->tp;
    out->sea.heading = s.waves->heading;
    out->duration_s = s.params.duration;
    gf_run_meta meta = {.case_text = gf_case_text(c), .case_hash = gf_case_hash(c), .radiation = s.radiation,
                        .dt = s.params.dt, .anti_roll_rate = o->anti_roll_rate};
    if (o->fields) {
        meta.field_dt = gf_case_double(c, "sim.field_every");
        gf_case_doubles(c, "sim.field_grid", meta.field_grid, 6);
        meta.ramp_s = s.params.ramp_s;
    }
    store_radiation sr = {c, &s};
    meta.before_publish = store_radiation_hook; /* no run.h5 without the memory it was asked to hold */
    meta.before_publish_user = &sr;
    /* the output's temporary files exist from before the run: a folder that cannot take them
     * fails before the work, and an interrupted run has them removed (solver/base/output_file.h) */
    gf_output outs[2];
    gf_output_init(&outs[0]);
    gf_output_init(&outs[1]);
    if (o->output)
        rc = gf_run_h5_reserve(o->output, &meta, outs, err);
    if (rc == GF_OK) {
        announce(&o->monitor, o->gyro_on ? GF_PIPELINE_SIM_GYRO_ON : GF_PIPELINE_SIM_GYRO_OFF,
                 (long)(s.params.duration / s.params.dt + 0.5), NULL);
        /* with a run.h5, its series are compressed beside the run (sim_packing) */
        sim_packing sp = {.monitor = &o->monitor, .every = s.params.output_every};
        atomic_init(&sp.ready, 0);
        atomic_init(&sp.finished, 0);
        pthread_t packer;
        int threaded = 0;
        if (o->output && (sp.packer = gf_run_packer_alloc(gf_td_get_results(s.td), err)) == NULL)
            rc = err->code;
        if (rc == GF_OK && sp.packer)
            threaded = pthread_create(&packer, NULL, sim_packing_thread, &sp) == 0;
        if (rc == GF_OK)
            rc = threaded ? gf_sim_run(&s, sim_packing_progress, &sp, err)
                          : gf_sim_run(&s, o->monitor.progress, o->monitor.user, err);
        if (threaded) {
            atomic_store_explicit(&sp.finished, 1, memory_order_release);
            pthread_join(packer, NULL);
        }
        meta.packer = sp.packer;
    }
    gf_hull_frames hull = {0};
    double *scattered = NULL;
    char field_desc[400];
    if (rc == GF_OK && o->output && gf_run_h5_writes_xmf(gf_td_get_results(s.td), s.waves, &meta) && o->hydro &&
        strcmp(o->hydro, "analytic") != 0 && !gf_wamit_is_result(o->hydro)) {
        /* the hull in the frames when the hydro.h5 holds its panels and diffraction potentials */
        const gf_td_results *r = gf_td_get_results(s.td);
        int nframe = (int)floor(r->t[r->nt - 1] / meta.field_dt + 1e-9) + 1, have = 0;
        rc = gf_hull_frames_build(o->hydro, s.hydro, s.waves, s.params.ramp_s, s.params.memory_s, r, meta.field_dt, nframe, &hull, &have,
                                  err);
        if (rc == GF_OK && have)
            meta.hull = &hull.hull;
        /* the diffracted and radiated waves in the frames, from the same panel solution */
        gf_field_frames_options fo = {.memory_s = s.params.memory_s, .radiated = 1, .user = o->monitor.user};
        fo.progress = o->monitor.progress;
        if (rc == GF_OK && gf_hydro_has_solution_h5(o->hydro))
            announce(&o->monitor, GF_PIPELINE_FIELD_FRAMES, s.hydro->nfreq, NULL);
        if (rc == GF_OK)
            rc = gf_field_frames_build(o->hydro, s.hydro, s.waves, s.params.ramp_s, r, meta.field_dt, nframe,
                                       meta.field_grid, &fo, &scattered, &have, &out->field, err);
        if (rc == GF_OK && have) {
            meta.field_scattered = scattered;
            char modes[16] = "";
            for (int m = 0, k = 0; m < 6; m++)
                if (out->field.radiated_modes & (1 << m))
                    k += snprintf(modes + k, sizeof modes - (size_t)k, "%s%d", k ? "," : "", m + 1);
            snprintf(field_desc, sizeof field_desc,
                     "incident + diffracted + radiated elevation [Nf][ny][nx] (NaN: not in the water; radiated "
                     "from the velocity of modes [%s] through impulse responses of %.4g s at steps of %.4g s, their "
                     "largest part at negative times %.2g of their peak: solver/setup/field_frames.h)",
                     modes, out->field.memory_s, out->field.dtau, out->field.causality);
            meta.field_description = field_desc;
        }
    }
    if (rc == GF_OK) {
        out->summary = gf_td_get_results(s.td)->summary;
        if (o->output)
            rc = gf_run_h5_write_reserved(outs, gf_td_get_results(s.td), s.waves, &meta, err);
        if (rc == GF_OK && o->output && gf_run_h5_writes_xmf(gf_td_get_results(s.td), s.waves, &meta))
            gf_run_xmf_path(o->output, out->output_xmf, sizeof out->output_xmf);
    }
    gf_output_abort(&outs[0]);
    gf_output_abort(&outs[1]);
    gf_run_packer_free(&meta.packer);
    gf_hull_frames_release(&hull);
    free(scattered);
    gf_sim_release(&s);
    return rc;
}

int gf_pipeline_sim(const gf_case *c, const gf_pipeline_sim_options *o, gf_pipeline_sim_result *out,
                    gf_error *err)
{
    memset(out, 0, sizeof *out);
    if (o->output && gf_output_check(o->output, NULL, err) != GF_OK)
        return err->code; /* before the run: a device or a folder there fails at once */
    out->paper = strcmp(gf_case_string(c, "sim.model"), "paper") == 0;
    if (out->paper)
        return sim_paper(c, o, out, err);
    /* the hydro.h5: the option, else sim.hydro, else the case's in the cache (as `run` finds it) */
    const char *given = o->hydro ? o->hydro : gf_case_string(c, "sim.hydro");
    if (*given) {
        snprintf(out->hydro.path, sizeof out->hydro.path, "%s", given);
        out->hydro.source = GF_PIPELINE_HYDRO_GIVEN;
        return sim_cummins(c, o, out, err);
    }
    int rc = gf_pipeline_hydro(c, o->cache_dir ? o->cache_dir : "gyroflume-cache", &o->monitor, &out->hydro, err);
    if (rc)
        return rc;
    gf_pipeline_sim_options so = *o;
    so.hydro = out->hydro.path;
    return sim_cummins(c, &so, out, err);
}

/* ---- case -> hydro.h5 -> run.h5 with the gyros off and on ---- */

void gf_pipeline_run_options_init(gf_pipeline_run_options *o)
{
    memset(o, 0, sizeof *o);
    o->cache_dir = "gyroflume-cache";
    o->output = "run.h5";
}

int gf_pipeline_run(const gf_case *c, const gf_pipeline_run_options *o, gf_pipeline_run_result *out,
                    gf_error *err)
{
    memset(out, 0, sizeof *out);
    out->anti_roll_rate = NAN;
    if (o->output && gf_output_check(o->output, NULL, err) != GF_OK)
        return err->code;
    int rc = gf_pipeline_hydro(c, o->cache_dir, &o->monitor, &out->hydro, err);
    if (rc)
        return rc;
    gf_pipeline_sim_options so;
    gf_pipeline_sim_options_init(&so);
    so.hydro = out->hydro.path;
    so.monitor = o->monitor;
    gf_pipeline_sim_result sr;
    if (!o->gyro_on_only) {
        size_t len = strlen(o->output);
        if (len > 3 && strcmp(o->output + len - 3, ".h5") == 0)
            snprintf(out->output_off, sizeof out->output_off, "%.*s_gyro_off.h5", (int)(len - 3), o->output);
        else
            snprintf(out->output_off, sizeof out->output_off, "%s_gyro_off", o->output);
        so.gyro_on = 0;
        so.output = out->output_off;
        memset(&sr, 0, sizeof sr);
        if ((rc = sim_cummins(c, &so, &sr, err)) != GF_OK)
            return rc;
        out->off = sr.summary;
        memcpy(out->output_off_xmf, sr.output_xmf, sizeof sr.output_xmf);
    }
    so.gyro_on = 1;
    so.output = o->output;
    memset(&sr, 0, sizeof sr);
    if ((rc = sim_cummins(c, &so, &sr, err)) != GF_OK)
        return rc;
    out->on = sr.summary;
    memcpy(out->output_xmf, sr.output_xmf, sizeof sr.output_xmf);
    out->sea = sr.sea;
    out->duration_s = sr.duration_s;
    if (!o->gyro_on_only && out->off.roll_mean_amplitude_deg > 0.0)
        out->anti_roll_rate =
            (out->off.roll_mean_amplitude_deg - out->on.roll_mean_amplitude_deg) / out->off.roll_mean_amplitude_deg;
    return GF_OK;
}
