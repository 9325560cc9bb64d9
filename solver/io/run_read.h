/* Reader of run.h5 (the layout of solver/io/run_layout.h, written by `gyroflume sim` and
 * `run`), for plots and reports; it fails with the dataset's name when one is missing. */
#ifndef GF_RUN_READ_H
#define GF_RUN_READ_H

#include "solver/base/status.h"

typedef struct gf_run_data {
    int nt;                 /* number of recorded times */
    int ngyro;              /* number of gyros (columns of the /gyro datasets; 0 if none) */
    double *t;              /* [nt] time (s) */
    double *motions;        /* [nt][6] surge..yaw (m, rad) */
    double *velocities;     /* [nt][6] (m/s, rad/s) */
    double *eta;            /* [nt] wave elevation at the origin (m) */
    double *gyro_angle;     /* [nt][ngyro] precession angle (rad), or NULL when ngyro = 0 */
    double *gyro_rate;      /* [nt][ngyro] precession rate (rad/s) */
    double *gyro_spin;      /* [nt][ngyro] flywheel spin (rad/s) */
    double *gimbal_torque;  /* [nt][ngyro] gimbal torque (N m) */
    double *gyro_moment;    /* [nt][6] /forces/gyro: moment of the gyros on the ship (N, N m), or NULL */
    /* /summary attributes (NaN when absent) */
    double roll_mean_amplitude_deg, roll_significant_amplitude_deg, roll_rms_deg;
    double precession_max_deg, gimbal_torque_rms, wave_hs_measured, anti_roll_rate;
    /* /waves/components attributes: the target sea (NaN / "" when absent) */
    char wave_spectrum[16]; /* "regular" | "pm" | "jonswap" | "none" */
    double wave_hs_target;  /* significant height of the target (m); for regular the height H */
    double wave_tp;         /* peak period of the target (s); for regular the period */
    double wave_heading;    /* direction the waves travel (deg) */
    char case_hash[72];     /* root attribute case_hash ("" if absent) */
    char radiation[64];     /* root attribute radiation */
    char *case_text;        /* root attribute case_text (owned; "" if absent) */
} gf_run_data;

int gf_run_read(const char *path, gf_run_data *r, gf_error *err);
void gf_run_data_release(gf_run_data *r);
/* 1 if any gyro spins (|spin| > 0 at some sample), else 0. */
int gf_run_gyro_active(const gf_run_data *r);

/* The free-surface field of a run.h5 (/field, run_layout.h): its grid and frame times, and the
 * hull's panels when /field/hull is there. The frames are read one at a time
 * (gf_run_field_frame): a long run's /field/elevation is large. */
typedef struct gf_run_field {
    int nx, ny, nframe;
    double *x, *y, *time;  /* [nx], [ny], [nframe] (m, m, s) */
    int nvertex, npanel;   /* the hull's vertices and panels; 0 when the run has no /field/hull */
    double *vertex;        /* [nvertex][3] at rest (m) */
    int *panel;            /* [npanel][4] vertex indices */
} gf_run_field;

/* GF_EPARSE naming the dataset when the file has no /field or an inconsistent one. */
int gf_run_field_read(const char *path, gf_run_field *f, gf_error *err);
/* Frame k: elevation[ny][nx] (m) and, with a hull, points[nvertex][3] (the vertices moved by the
 * frame's pose; may be NULL) and pressure[npanel] (Pa; may be NULL). */
int gf_run_field_frame(const char *path, const gf_run_field *f, int k, double *elevation, double *points,
                       double *pressure, gf_error *err);
void gf_run_field_release(gf_run_field *f);

/* What an HDF5 file holds: GF_H5_RUN (/time and /body1/motions), GF_H5_HYDRO (BEMIO:
 * /simulation_parameters and /body1/hydro_coeffs), GF_H5_FIELD (`gyroflume field`'s field.h5:
 * /w, /wave_dir, /class and /provenance/hydro_sha256), GF_H5_UNKNOWN, or GF_H5_UNREADABLE. */
enum { GF_H5_UNREADABLE = -1, GF_H5_UNKNOWN = 0, GF_H5_RUN = 1, GF_H5_HYDRO = 2, GF_H5_FIELD = 3 };
int gf_h5_file_kind(const char *path);

#endif
