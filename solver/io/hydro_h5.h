/* hydro.h5: frequency-domain results in the WEC-Sim BEMIO layout (../shared/DESIGN.md),
 * so that WEC-Sim's readBEMIOH5 and BEMRosetta load them, plus gyroflume's extras.
 *
 * Layout written (arrays in C order, the slowest index first; scaled = 0, so every value
 * is dimensional; every numeric dataset has `units` and `description` attributes):
 *   /simulation_parameters/{scaled, g, rho, w[Nf], T[Nf], wave_dir[Nh] (deg),
 *                           water_depth ("infinite" or a number, m)}
 *   /bem_data/code                                        "gyroflume <version>"
 *   /body1/properties/{name, body_number, cg[3], cb[3], disp_vol, dof, dof_start, dof_end}
 *   /body1/hydro_coeffs/linear_restoring_stiffness[6][6]
 *   /body1/hydro_coeffs/added_mass/{all[6][6][Nf], inf_freq[6][6]}
 *   /body1/hydro_coeffs/radiation_damping/all[6][6][Nf]
 *   /body1/hydro_coeffs/excitation/{re, im, mag, phase}[6][Nh][Nf]
 *   /body1/hydro_coeffs/excitation/froude-krylov/{re, im, mag, phase}[6][Nh][Nf]
 *   /body1/hydro_coeffs/excitation/scattering/{re, im, mag, phase}[6][Nh][Nf]
 *   /gyroflume/body1/{reference_point[3], mass_matrix[6][6], external_damping[6][6],
 *                     added_mass_zero[6][6], rao[Nf][Nh][6] (complex, if computed)}
 *   /gyroflume/mesh/{vertices[Nv][3], panels[Np][4] (-1: triangle), part[Np], normals[Np][3],
 *                    centroids[Np][3], areas[Np]}          (if a mesh is given)
 *   /gyroflume/solution/{radiation_potential[Nf][6][Np], radiation_source[Nf][6][Np],
 *                        diffraction_potential[Nf][Nh][Np], diffraction_source[Nf][Nh][Np]}
 *   /gyroflume/solver_options (text), /gyroflume/timings/{name[], seconds[]},
 *   /gyroflume/provenance/{version, git_rev, case_text, case_hash}
 * Complex datasets of /gyroflume use the compound {r, i} of two doubles (what h5py reads as
 * complex). The time-domain stage adds radiation_damping/impulse_response_fun and
 * state_space into an existing file with its own writer.
 *
 * Sign and time conventions: exp(+i w t) throughout; excitation phase relative to the
 * incident wave crest at the origin; phase = atan2(im, re) in radians (BEMIO). */
#ifndef GF_HYDRO_H5_H
#define GF_HYDRO_H5_H

#include <complex.h>

#include "mesh/mesh.h"
#include "solver/base/hydro.h"
#include "solver/base/status.h"

/* Everything beyond gf_hydro that goes under /gyroflume. Every field may be NULL / 0. */
typedef struct gf_hydro_h5_extras {
    const char *body_name;                      /* /body1/properties/name ("body" if NULL) */
    const gf_mesh *mesh;                        /* the panels solved (with part tags), or NULL */
    /* Per-panel solution at the panel centroids of mesh (npanel = mesh->npanel):
     * radiation: velocity potential phi_j of unit body velocity in mode j (m^2/s per m/s,
     * per rad/s for rotations) and the source strength sigma_j (m/s per unit velocity);
     * diffraction: scattered potential per unit wave amplitude (m^2/s per m) and its source
     * strength. Pressure follows as p = -i w rho phi. */
    const double complex *radiation_potential;   /* [nfreq][6][npanel] or NULL */
    const double complex *radiation_source;      /* [nfreq][6][npanel] or NULL */
    const double complex *diffraction_potential; /* [nfreq][nheading][npanel] or NULL */
    const double complex *diffraction_source;    /* [nfreq][nheading][npanel] or NULL */
    const char *solver_options;                 /* free text (JSON) of the solver options used */
    int ntiming;                                /* number of timings */
    const char *const *timing_name;             /* [ntiming] what was timed ("assembly", ...) */
    const double *timing_seconds;               /* [ntiming] wall time (s) */
    const char *version;                        /* program version (gf_version() if NULL) */
    const char *case_text;                      /* the effective case text, or NULL */
    const char *case_hash;                      /* SHA-256 of case_text (64 hex), or NULL */
} gf_hydro_h5_extras;

/* Write hydro (and extras, may be NULL) to path: first to a temporary file in the same
 * folder, renamed onto path on success; on failure nothing is left behind. */
int gf_hydro_write_h5(const char *path, const gf_hydro *hydro, const gf_hydro_h5_extras *extras,
                      gf_error *err);

/* Read the BEMIO part of path (any BEMIO file: WEC-Sim's own, or ours) into a new gf_hydro;
 * the /gyroflume/body1 extras (reference point, mass, external damping, A(0), RAOs) when
 * present. has_limits is 1 when /gyroflume says A(0) and A(inf) were computed. */
int gf_hydro_read_h5(const char *path, gf_hydro **hydro, gf_error *err);

#endif
