/* The pipeline of ../shared/DESIGN.md "The flow" as library functions: case -> mesh (+
 * hydrostatics, checks) -> hydro.h5 (the BEM, cached under a hash of its inputs) -> run.h5
 * (the time domain). `gyroflume mesh`, `bem`, `sim`, `run`, `batch` and `converge` call these
 * stages directly; none of them prints: a failure comes back as its gf_status with the message
 * in gf_error, and a caller that wants to show progress passes a gf_pipeline_monitor.
 *
 *   gf_pipeline_run_options o;
 *   gf_pipeline_run_options_init(&o);
 *   o.cache_dir = "gyroflume-cache";
 *   o.output = "run.h5";
 *   gf_pipeline_run_result r;
 *   int rc = gf_pipeline_run(c, &o, &r, &err);   // hydro.h5 (cached), gyro off, gyro on
 *   if (rc == GF_OK) printf("%.1f %%\n", 100 * r.anti_roll_rate);
 *
 * Stages with owned memory (mesh, BEM) return an allocated result freed by the matching
 * _free, which NULLs the pointer; the others fill a plain struct. */
#ifndef GF_PIPELINE_H
#define GF_PIPELINE_H

#include "bodies/paper_model.h"
#include "cases/case.h"
#include "mesh/hydrostatics.h"
#include "mesh/mesh.h"
#include "mesh/mesh_check.h"
#include "solver/base/status.h"
#include "solver/bem/bem.h"
#include "solver/bem/bem_checks.h"
#include "solver/setup/field_frames.h"
#include "solver/setup/td_paper.h"
#include "solver/td/td.h"

#define GF_PIPELINE_PATH_MAX 4096

/* What the pipeline is about to do, announced through gf_pipeline_monitor.stage. */
typedef enum gf_pipeline_stage {
    GF_PIPELINE_MESH = 0,      /* meshing the case and its hydrostatics */
    GF_PIPELINE_BEM,           /* the BEM solve; total = frequencies (+ 2 with bem.limits) */
    GF_PIPELINE_HYDRO_CACHED,  /* hydro.h5 found in the cache (detail: its path): no mesh, no BEM */
    GF_PIPELINE_HYDRO_COMPUTE, /* hydro.h5 not in the cache (detail: its path): mesh and BEM follow */
    GF_PIPELINE_SIM_GYRO_OFF,  /* the time domain with the gyros off; total = time steps */
    GF_PIPELINE_SIM_GYRO_ON,   /* the time domain with the gyros on; total = time steps */
    GF_PIPELINE_FIELD_FRAMES,  /* the frequency-domain fields on the frame grid; total = table frequencies */
    GF_PIPELINE_STAGE_COUNT
} gf_pipeline_stage;

/* Optional observer of a stage's progress (every field may be NULL). */
typedef struct gf_pipeline_monitor {
    /* Called when a stage starts, with its number of steps (0 when it has none) and a detail
     * (the hydro.h5 path for the HYDRO stages, else NULL). */
    void (*stage)(void *user, gf_pipeline_stage stage, long total, const char *detail);
    /* Called as the stage advances, in the form the kernels take (gf_bem_options.progress,
     * gf_td_run): done of total steps. */
    void (*progress)(void *user, long done, long total);
    void *user; /* passed to both */
} gf_pipeline_monitor;

/* ---- case -> mesh ---- */

typedef struct gf_pipeline_mesh_options {
    const double *cog;      /* centre of gravity (m) taken as given, or NULL: the case's rule
                               (gf_mesh_case_stability: ship.cog, its height from ship.gm_t) */
    double rho;             /* water density (kg/m^3), 0 = environment.rho */
    double g;               /* gravity (m/s^2), 0 = environment.g */
    int strict;             /* 1: a check error leaves outdir unwritten (result check_failed = 1) */
    const char *outdir;     /* folder for mesh.vtu and mesh.gdf (created), or NULL for none */
    gf_pipeline_monitor monitor;
} gf_pipeline_mesh_options;

typedef struct gf_pipeline_mesh_result {
    gf_mesh *mesh;          /* the mesh of the case (owned) */
    gf_hydrostatics hs;     /* its hydrostatics (whole body) */
    int have_cog;           /* 1 if the case or cog gave a centre of gravity (st is then set) */
    gf_stability st;        /* CoG, mass, reference point, GM, restoring */
    double rho, g;          /* the density and gravity used */
    gf_check_report check;  /* the mesh checks (mesh.wavelength_min, mesh.panels_per_wavelength) */
    int check_failed;       /* 1 with strict and a check error (then nothing was written) */
    int wrote;              /* 1 if outdir/mesh.vtu and outdir/mesh.gdf were written */
} gf_pipeline_mesh_result;

void gf_pipeline_mesh_options_init(gf_pipeline_mesh_options *o);
/* The mesh of the case, its hydrostatics, stability and checks; writes outdir when given
 * (both files or neither). A check error is a result (check_failed), not a failure. */
int gf_pipeline_mesh(const gf_case *c, const gf_pipeline_mesh_options *o, gf_pipeline_mesh_result **out,
                     gf_error *err);
void gf_pipeline_mesh_result_free(gf_pipeline_mesh_result **r);

/* ---- case -> hydro.h5 ---- */

typedef struct gf_pipeline_bem_options {
    const char *output;     /* the hydro.h5 to write (BEMIO layout + /gyroflume extras) */
    const char *wamit;      /* also WAMIT PREFIX.1, .3, .3fk, .3sc, .hst, or NULL */
    const double *cog;      /* centre of gravity (m) taken as given, or NULL: the case's rule */
    const gf_comm *comm;    /* NULL: this process alone; more ranks: the BEM solve shared by them
                               (gf_bem_options.comm), every rank calling with the same case, rank 0
                               writing the files (the others write nothing) */
    gf_pipeline_monitor monitor;
} gf_pipeline_bem_options;

typedef struct gf_pipeline_bem_result {
    gf_bem_result *bem;     /* the solve (owned): hydro with mass, restoring, damping and RAOs set */
    gf_hydrostatics hs;     /* hydrostatics of the mesh solved */
    int nfreq;              /* frequencies solved (bem.periods or bem.omega) */
    int nheading;           /* headings (bem.headings) */
    int limits;             /* 1 if w = 0 and w = inf were solved too (bem.limits) */
    gf_bem_resolution resolution; /* panels per wavelength at each frequency against
                                     bem.panels_per_wavelength_min (solver/bem/bem_checks.h) */
} gf_pipeline_bem_result;

void gf_pipeline_bem_options_init(gf_pipeline_bem_options *o);
/* Frequencies and headings (bem.periods or bem.omega, bem.headings), the mesh and its
 * hydrostatics, the CoG by the rule of gf_mesh_case_stability (the given cog as it is), the
 * BEM (bem.*: lid, solver, threads; bem.threads 0 = the OpenMP threads at the call), body
 * properties, restoring, the mass matrix from ship.* and the RAOs; written to o->output. */
int gf_pipeline_bem(const gf_case *c, const gf_pipeline_bem_options *o, gf_pipeline_bem_result **out,
                    gf_error *err);
void gf_pipeline_bem_result_free(gf_pipeline_bem_result **r);

/* Where the hydro.h5 of a case comes from. */
typedef enum gf_pipeline_hydro_source {
    GF_PIPELINE_HYDRO_GIVEN = 0, /* the case's sim.hydro (a file, or "analytic") */
    GF_PIPELINE_HYDRO_REUSED,    /* found in the cache */
    GF_PIPELINE_HYDRO_COMPUTED   /* computed into the cache by gf_pipeline_bem */
} gf_pipeline_hydro_source;

typedef struct gf_pipeline_hydro_result {
    char path[GF_PIPELINE_PATH_MAX];   /* the hydro.h5 to run with (or "analytic") */
    gf_pipeline_hydro_source source;   /* where it came from */
    char cache_key[65];                /* gf_hydro_cache_key (64 hex) of a cached file; "" when given */
} gf_pipeline_hydro_result;

/* "given", "reused", "computed". */
const char *gf_pipeline_hydro_source_name(gf_pipeline_hydro_source source);

/* The case's sim.hydro when set; else cache_dir/hydro-<first 16 hex of gf_hydro_cache_key>.h5
 * (cache_dir created), computed by gf_pipeline_bem when it is not there yet. */
int gf_pipeline_hydro(const gf_case *c, const char *cache_dir, const gf_pipeline_monitor *monitor,
                      gf_pipeline_hydro_result *out, gf_error *err);

/* ---- hydro.h5 -> run.h5 ---- */

typedef struct gf_pipeline_sim_options {
    const char *hydro;      /* hydro.h5 (or "analytic") instead of sim.hydro, or NULL */
    const char *cache_dir;  /* with neither hydro nor sim.hydro: the cache of gf_pipeline_hydro
                               (the case's cached hydro.h5, computed there when missing) */
    int gyro_on;            /* 1: the gyros as the case gives them; 0: zero spin, gimbal locked */
    const char *output;     /* the run.h5 to write, or NULL for none */
    int fields;             /* 1: run.h5 holds the free-surface frames of sim.field_every and
                               sim.field_grid; 0: none (the excitation ramp not recorded either) */
    double anti_roll_rate;  /* stored in run.h5's summary; NaN for none */
    gf_pipeline_monitor monitor;
} gf_pipeline_sim_options;

/* The sea a run was made in (from the synthesised waves). */
typedef struct gf_pipeline_sea {
    char spectrum[16];      /* "pm" | "jonswap" | "regular" */
    double hs;              /* target significant height (m); for regular the wave height */
    double tp;              /* peak period of the target (s); for regular the period */
    double heading;         /* direction the waves travel, from +x counter-clockwise (deg);
                               NaN for the paper model (roll only) */
} gf_pipeline_sea;

typedef struct gf_pipeline_sim_result {
    int paper;              /* 1: sim.model = "paper" (the seed paper's roll-only model) */
    gf_td_summary summary;  /* the statistics after sim.transient */
    gf_pipeline_hydro_result hydro; /* the hydro.h5 used (path "" for the paper model) */
    char output_xmf[GF_PIPELINE_PATH_MAX + 8]; /* the run.xmf written beside the output ("" for none) */
    gf_pipeline_sea sea;    /* the sea of the run */
    double duration_s;      /* simulated time (s) */
    double hs_target;       /* the sea's target significant height (m; Cummins) */
    double excitation_outside; /* fraction of the wave variance outside the hydro table's
                                  frequencies, where the excitation is held at the end values */
    double table_min_eig;   /* smallest eigenvalue of the table's unit-free B(w) (gf_radiation_ss; < 0: not
                               passive, the memory uses its passive projection); 0 without a state space */
    double table_min_eig_omega; /* its frequency (rad/s) */
    gf_field_frames_info field; /* the diffracted and radiated waves of the frames (nwater 0: none) */
    /* sim.model = "paper" */
    int slope_from_bem;     /* 1 if paper.slope_hydro set the effective wave slope (slope) */
    gf_paper_slope slope;   /* that slope */
    double wave_period;     /* the paper model's wave period (s) */
    double phi_b, phi_a;    /* mean roll amplitude with the gyro off and on (rad) */
    double anti_roll;       /* (phi_b - phi_a) / phi_b */
    double beta_max;        /* max |precession| (rad) */
} gf_pipeline_sim_result;

/* gyro_on = 1, fields = 1, anti_roll_rate = NaN, cache_dir "gyroflume-cache", the rest NULL. */
void gf_pipeline_sim_options_init(gf_pipeline_sim_options *o);
/* One time-domain run of the case (sim.model: cummins, or paper), written to o->output. The
 * Cummins run takes o->hydro, else sim.hydro, else the case's hydro.h5 in o->cache_dir as
 * gf_pipeline_hydro finds or computes it (o->monitor sees those stages). */
int gf_pipeline_sim(const gf_case *c, const gf_pipeline_sim_options *o, gf_pipeline_sim_result *out,
                    gf_error *err);

/* ---- case -> hydro.h5 -> run.h5 with the gyros off and on ---- */

typedef struct gf_pipeline_run_options {
    const char *cache_dir;  /* folder of the cached hydro.h5 files */
    const char *output;     /* run.h5 of the gyro-on run; the gyro-off run goes to <output
                               without .h5>_gyro_off.h5 */
    int gyro_on_only;       /* 1: no gyro-off run (no anti-roll rate) */
    gf_pipeline_monitor monitor;
} gf_pipeline_run_options;

typedef struct gf_pipeline_run_result {
    gf_pipeline_hydro_result hydro;      /* the hydro.h5 used */
    char output_off[GF_PIPELINE_PATH_MAX + 16]; /* the gyro-off run.h5 ("" with gyro_on_only) */
    char output_xmf[GF_PIPELINE_PATH_MAX + 8];      /* run.xmf of the gyro-on run ("" for none) */
    char output_off_xmf[GF_PIPELINE_PATH_MAX + 24]; /* run.xmf of the gyro-off run ("" for none) */
    gf_pipeline_sea sea;                 /* the sea of both runs */
    double duration_s;                   /* simulated time of each run (s) */
    gf_td_summary off;                   /* gyro off (zero with gyro_on_only) */
    gf_td_summary on;                    /* gyro on */
    double anti_roll_rate;               /* (Phi_off - Phi_on) / Phi_off on the mean roll amplitude
                                            (Li et al. 2022, Eq. 14); NaN without a gyro-off run */
} gf_pipeline_run_result;

/* cache_dir "gyroflume-cache", output "run.h5", both runs. */
void gf_pipeline_run_options_init(gf_pipeline_run_options *o);
/* gf_pipeline_hydro, then Cummins' equation (whatever sim.model says) twice in the same sea
 * (same seed): the gyros off (the paper's reference, zero spin) and on, each with its
 * free-surface frames; the anti-roll rate is not stored in the run files. */
int gf_pipeline_run(const gf_case *c, const gf_pipeline_run_options *o, gf_pipeline_run_result *out,
                    gf_error *err);

#endif
