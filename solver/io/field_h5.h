/* field.h5: the frequency-domain wave fields of solver/bem/field.h, and the reading of the
 * per-panel solution of a hydro.h5 they are computed from.
 *
 * Layout (arrays in C order, the slowest index first; complex quantities as separate re and im
 * datasets; points that are not in the water are NaN, with their class in `class`):
 *   /w[Nf] (rad/s), /wave_dir[Nh] (deg, the direction the waves travel)
 *   /simulation_parameters/{rho, g, water_depth ("infinite" or a number, m)}
 * and per point set S: the z = 0 grid at the root (S = ""), points of a file at the root too,
 * a vertical slice under /slice:
 *   grid:   S/grid/x[nx], S/grid/y[ny]; the point axes [ny][nx] (z = 0)
 *   points: S/points/xyz[Np][3]; the point axis [Np]
 *   slice:  S/grid/s[ns] (x or y along the slice), S/grid/z[nz], S/grid/plane ("x = X0" or
 *           "y = Y0"); the point axes [nz][ns]
 *   S/class[points]      0 water, 1 inside the hull, 2 under it (z = 0 within the waterline),
 *                        3 on the hull surface (solver/bem/field.h)
 *   S/incident/{elevation, pressure}/{re, im}[Nf][Nh][points], .../velocity/{re, im}[Nf][Nh][points][3]
 *   S/diffraction/...    the same for the scattered wave
 *   S/radiation/{elevation, pressure}/{re, im}[Nf][6][points], velocity [Nf][6][points][3]
 *                        per unit velocity amplitude of each mode
 * (the velocity datasets are left out when the fields were computed without it, `field --no-velocity`);
 * elevation (m per m of wave amplitude; radiation m per m/s or per rad/s) only where z = 0: the
 * slice has none, a point of a file below z = 0 has NaN there; pressure in Pa per unit, velocity
 * in m/s per unit. Conventions of hydro.h5: exp(+i w t), heading, reference point.
 *   /provenance/{version, git_rev, hydro (the path read), hydro_sha256 (of its bytes),
 *                case_hash (of the hydro.h5's case, when it has one), command (the grid and
 *                slice as asked)}
 * Every value of a point in the water is checked finite before the file is published. */
#ifndef GF_FIELD_H5_H
#define GF_FIELD_H5_H

#include <complex.h>

#include "mesh/mesh.h"
#include "solver/base/hydro.h"
#include "solver/base/status.h"
#include "solver/bem/field.h"

/* The per-panel potentials of a hydro.h5 (/gyroflume/solution/radiation_potential
 * [Nf][6][Np] and diffraction_potential [Nf][Nh][Np]), for the mesh and table read from it.
 * GF_EPARSE naming the file when either is missing (a table solved without
 * bem.keep_solution, or a BEMIO file of another code) or of the wrong size. */
int gf_field_read_solution_h5(const char *path, const gf_mesh *mesh, const gf_hydro *hydro,
                              double complex **radiation_potential, double complex **diffraction_potential,
                              gf_error *err);

/* /gyroflume/provenance/case_hash of a hydro.h5 into hash[65] (64 hex): 1 when found, 0 when the
 * file has none (hash = ""). */
int gf_field_read_case_hash_h5(const char *path, char hash[65]);

typedef enum gf_field_set_kind {
    GF_FIELD_SET_GRID = 0,   /* z = 0 grid [ny][nx] */
    GF_FIELD_SET_POINTS = 1, /* points of a file [Np] */
    GF_FIELD_SET_SLICE = 2   /* vertical slice [nz][ns] */
} gf_field_set_kind;

/* One set of points: its kind, axes and points (not owned). */
typedef struct gf_field_set {
    int kind;                 /* gf_field_set_kind */
    long n;                   /* points */
    const double (*xyz)[3];   /* [n][3] */
    const unsigned char *cls; /* [n] classes */
    int n0, n1;               /* grid: nx, ny; slice: ns, nz (points: n, 1) */
    const double *axis0;      /* grid x[nx], slice s[ns] */
    const double *axis1;      /* grid y[ny], slice z[nz] */
    const char *plane;        /* slice: "x = 10" */
} gf_field_set;

typedef struct gf_field_h5_info {
    const gf_hydro *hydro;    /* w, headings, rho, g, depth */
    int nset;                 /* 1 or 2 (the grid or points, then a slice) */
    const gf_field_set *set;  /* [nset] */
    const char *hydro_path;   /* the hydro.h5 read */
    const char *hydro_sha256; /* 64 hex of its bytes */
    const char *case_hash;    /* its case's hash, or NULL */
    const char *command;      /* the request as text */
    int no_velocity;          /* 1: no velocity datasets (the fields computed without it) */
} gf_field_h5_info;

typedef struct gf_field_h5 gf_field_h5;

/* Bytes the file image takes in memory (it is built in memory and written at the end). */
size_t gf_field_h5_bytes(const gf_field_h5_info *info);
/* Start path: the temporary output, the in-memory file with its axes, parameters and
 * provenance and every field dataset created. Nothing is left behind on failure. */
int gf_field_h5_begin(const char *path, const gf_field_h5_info *info, gf_field_h5 **out, gf_error *err);
/* The values of frequency ifreq for set iset (v as filled by gf_field_frequency for the set's
 * points; elevation arrays may be NULL for a slice). */
int gf_field_h5_write(gf_field_h5 *w, int iset, int ifreq, const gf_field_values *v, gf_error *err);
/* Publish the file (temp + rename) and free w; on failure nothing is left. */
int gf_field_h5_commit(gf_field_h5 **w, gf_error *err);
/* Drop the file and free w (NULL is fine). */
void gf_field_h5_abort(gf_field_h5 **w);

/* ---- reading a field.h5 (what `gyroflume plot` draws) ----------------------------------------- */

/* The axes of a field.h5's root set (the z = 0 grid or the points of a file), read whole; the
 * fields themselves are read one (frequency, heading or mode) at a time. */
typedef struct gf_field_file {
    int kind;           /* GF_FIELD_SET_GRID or GF_FIELD_SET_POINTS */
    int nf, nh;         /* frequencies, headings */
    double *w;          /* [nf] rad/s */
    double *wave_dir;   /* [nh] deg */
    int nx, ny;         /* grid: its axes' lengths; points: npoint, 1 */
    double *x, *y;      /* grid: x[nx], y[ny] (m); points: NULL */
    long npoint;        /* points of the set: nx * ny */
    int has_slice;      /* 1: the file has a /slice too (not read) */
} gf_field_file;

/* Read the axes of path. GF_EIO when it cannot be opened, GF_EPARSE naming what is missing when
 * it is not a field.h5 (/w, /wave_dir, /class and /grid/{x,y} or /points/xyz). */
int gf_field_file_read(const char *path, gf_field_file *f, gf_error *err);
/* One field of the root set: wave "incident", "diffraction" or "radiation", quantity "elevation"
 * or "pressure", frequency ifreq, heading (incident, diffraction) or mode (radiation, 0..5)
 * index, into re[npoint] and im[npoint] (NaN where the point is not in the water). GF_EPARSE
 * when the file has no such dataset or its shape is not [nf][nh or 6][points]. */
int gf_field_file_values(const char *path, const gf_field_file *f, const char *wave, const char *quantity, int ifreq,
                         int index, double *re, double *im, gf_error *err);
void gf_field_file_release(gf_field_file *f);

#endif
