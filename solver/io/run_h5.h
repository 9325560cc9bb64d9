/* run.h5: the results of one time-domain run, in the layout of solver/io/run_layout.h
 * (../shared/DESIGN.md "run.h5"). Written to a temporary file in the same folder and renamed
 * on success; on failure nothing is left. The /field group is written when meta.field_dt > 0,
 * and with it run.xmf (XDMF 2, a temporal collection of a 3DCoRectMesh with nz = 1 and the
 * elevation as a point attribute, hyperslabs of /field/elevation) next to run.h5 (same name,
 * .xmf) for ParaView. With meta.hull, each time step of run.xmf is a spatial collection of the
 * free surface and the hull: its panels (quadrilaterals; a triangle a quadrilateral with a
 * repeated vertex) at the vertices moved by the frame's pose (/field/hull/points[Nf][Nv][3]:
 * p = ref + (x1, x2, x3) + Rz(x6) Ry(x5) Rx(x4) (v - ref), the finite rotation of the
 * displacement's angles, for the picture) with the panel pressure as a cell attribute. */
#ifndef GF_RUN_H5_H
#define GF_RUN_H5_H

#include <stddef.h>

#include "solver/base/output_file.h"
#include "solver/base/status.h"
#include "solver/td/td.h"
#include "solver/td/waves.h"

/* The series of a run compressed while it runs (gf_run_packer_advance), for
 * gf_run_h5_write_reserved to store: the compression off the integrator's thread. */
typedef struct gf_run_packer gf_run_packer;

/* The hull in the frames of the field (written with them under /field/hull): its wetted panels
 * at rest, the body's displacement and the panel pressure at each frame time. */
typedef struct gf_run_hull {
    int nvertex, npanel;    /* vertices and wetted panels */
    const double *vertex;   /* [nvertex][3] at rest (m) */
    const int *panel;       /* [npanel][4] vertex indices (a triangle repeats its third vertex) */
    const double *centroid; /* [npanel][3] (m) */
    const double *normal;   /* [npanel][3] unit normals out of the body */
    const double *area;     /* [npanel] (m^2) */
    double ref[3];          /* the reference point the rotations are about (m) */
    int nframe;             /* frames (those of /field/time) */
    const double *pose;     /* [nframe][6] displacement x1..x6 at the frame times (m, rad) */
    const double *pressure; /* [nframe][npanel] panel pressure (Pa) */
    const char *pressure_description; /* what the pressure holds */
} gf_run_hull;

typedef struct gf_run_meta {
    const char *case_text;  /* effective case text (libconfig) */
    const char *case_hash;  /* its SHA-256 (hex) */
    const char *radiation;  /* "state_space" | "convolution" | "none" | "paper model" */
    double dt;              /* time step (s) */
    double anti_roll_rate;  /* (Phi_off - Phi_on) / Phi_off, or NaN */
    double field_dt;        /* interval of the free-surface frames (s); 0 = no field */
    double field_grid[6];   /* x_min, x_max, nx, y_min, y_max, ny of the field grid (m, m, -, m, m, -) */
    double ramp_s;          /* the excitation ramp, applied to the field as to the excitation (s) */
    const gf_run_hull *hull; /* the hull in the field's frames, or NULL */
    /* [Nf][ny][nx] the diffracted + radiated elevation at the frames (m), added to the incident
     * wave in /field/elevation (NaN at the points not in the water: solver/setup/field_frames.h),
     * or NULL: the frames hold the incident wave only */
    const double *field_scattered;
    const char *field_description; /* /field/elevation's description with field_scattered */
    /* called with the complete run.h5 temporary file before it is published, to add to it (the
     * radiation memory: gf_sim_store_radiation); a failure drops the run.h5. NULL for none. */
    int (*before_publish)(const char *tmp_path, void *user, gf_error *err);
    void *before_publish_user;
    /* the series compressed already (gf_run_packer_alloc on these results), or NULL: the writer
       compresses them */
    gf_run_packer *packer;
} gf_run_meta;

/* A packer of the recorded series of r (allocated for r->nt records, those of the whole run;
 * the arrays read as the run fills them). NULL with err on a failure of memory. */
gf_run_packer *gf_run_packer_alloc(const gf_td_results *r, gf_error *err);
/* Compress the chunks of records [0, nready) not compressed yet (no HDF5 call; one thread at a
 * time on a packer: the records below nready must be final and visible to this thread). */
void gf_run_packer_advance(gf_run_packer *pk, long nready);
void gf_run_packer_free(gf_run_packer **pk);

/* Write the run to path, and run.xmf beside it when gf_run_h5_writes_xmf: both as temporary
 * files (solver/base/output_file.h), published as a pair with run.h5 the primary (the old
 * run.xmf removed first, the new one renamed last), so that a run.xmf on disk always points at
 * the run.h5 it was written with. A dataset with a value that is not finite is refused:
 * GF_ENUMERIC naming it, nothing published. */
int gf_run_h5_write(const char *path, const gf_td_results *r, const gf_waves *w, const gf_run_meta *meta,
                    gf_error *err);
/* The same in two steps: gf_run_h5_reserve creates the empty temporary files of path (and of its
 * run.xmf when meta asks for a field) before a run, so that a folder that cannot take them is
 * an error before the work and an interrupted run leaves nothing (the temporary files are
 * registered for the signal cleanup of solver/base/output_file.h); gf_run_h5_write_reserved
 * fills and publishes them, or drops them on failure. */
int gf_run_h5_reserve(const char *path, const gf_run_meta *meta, gf_output outs[2], gf_error *err);
int gf_run_h5_write_reserved(gf_output outs[2], const gf_td_results *r, const gf_waves *w, const gf_run_meta *meta,
                             gf_error *err);
/* The run.xmf that goes with the run.h5 path (.h5 replaced by .xmf, else .xmf appended). */
void gf_run_xmf_path(const char *path, char *buf, size_t size);
/* 1 if gf_run_h5_write writes that run.xmf for these arguments (a field interval, waves, samples). */
int gf_run_h5_writes_xmf(const gf_td_results *r, const gf_waves *w, const gf_run_meta *meta);

#endif
