/* Frequency-domain hydrodynamic coefficients of one rigid body: what the BEM computes,
 * what hydro.h5 stores (WEC-Sim BEMIO layout, see solver/hydro_h5.h) and what the time
 * domain reads. Plain data; every array is owned by the struct.
 *
 * Conventions: modes 0..5 = surge, sway, heave, roll, pitch, yaw about the reference
 * point ref; time factor exp(+i w t); excitation per unit wave amplitude, phase relative
 * to the incident crest at the origin; heading = direction the waves travel, from +x
 * counter-clockwise. Matrices [6][6] row-major: A[i][j] = force in mode i due to motion j. */
#ifndef GF_HYDRO_H
#define GF_HYDRO_H

#include <complex.h>

#include "solver/base/status.h"

typedef struct gf_hydro {
    int nfreq;                          /* number of wave frequencies */
    double *omega;                      /* [nfreq] circular frequencies (rad/s), increasing */
    int nheading;                       /* number of wave headings */
    double *heading;                    /* [nheading] headings (deg) */
    double rho;                         /* water density (kg/m^3) */
    double g;                           /* gravity (m/s^2) */
    double depth;                       /* water depth (m); INFINITY for deep water */
    double ref[3];                      /* reference point of the rotational modes (m) */
    double cg[3];                       /* centre of gravity (m) */
    double cb[3];                       /* centre of buoyancy (m) */
    double volume;                      /* displaced volume (m^3) */
    double mass[36];                    /* [6][6] rigid-body mass matrix about ref (kg, kg m, kg m^2) */
    double restoring[36];               /* [6][6] hydrostatic (+gravity) restoring about ref (N/m, N, N m/rad) */
    double external_damping[36];        /* [6][6] extra linear damping used for RAOs (N s/m, N m s/rad) */
    double added_mass_inf[36];          /* [6][6] A(w = inf) */
    double added_mass_zero[36];         /* [6][6] A(w = 0) */
    int has_limits;                     /* 1 if added_mass_inf / added_mass_zero were computed */
    double *added_mass;                 /* [nfreq][6][6] A(w) (kg, kg m, kg m^2) */
    double *damping;                    /* [nfreq][6][6] B(w) (N s/m, N s, N m s/rad) */
    double complex *excitation;         /* [nfreq][nheading][6] X = froude_krylov + scattering (N/m, N m/m) */
    double complex *froude_krylov;      /* [nfreq][nheading][6] incident-wave pressure part */
    double complex *scattering;         /* [nfreq][nheading][6] diffraction part */
    double complex *rao;                /* [nfreq][nheading][6] motion per unit wave amplitude (m/m, rad/m), or NULL */
} gf_hydro;

gf_hydro *gf_hydro_alloc(int nfreq, int nheading, gf_error *err);
void gf_hydro_free(gf_hydro **hydro);

/* Index helpers for the flat arrays. */
static inline long gf_hydro_ij(int f, int i, int j) { return (long)f * 36 + i * 6 + j; }
static inline long gf_hydro_fhm(const gf_hydro *h, int f, int b, int m) { return ((long)f * h->nheading + b) * 6 + m; }

#endif
