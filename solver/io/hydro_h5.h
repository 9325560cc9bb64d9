/* hydro.h5: frequency-domain results in the layout of WEC-Sim's BEMIO (writeBEMIOH5.m), so
 * that WEC-Sim's readBEMIOH5 + bodyClass and BEMRosetta load them, plus gyroflume's extras.
 *
 * Normalisation as BEMIO's (normalizeBEM.m, radiationIRF.m, radiationIRFSS.m, excitationIRF.m):
 * /body1 holds A/rho, B/(rho w), X/(rho g) (total, Froude-Krylov, scattering: re, im, mag; the
 * phase is unchanged), C/(rho g), K(t)/rho, the state space's C and D / rho (A and B as they
 * are) and the excitation impulse response / (rho g); /simulation_parameters/scaled = 0 as
 * writeBEMIOH5 sets it (python bemio's meaning: not multiplied by rho and g). The same
 * quantities, dimensional, are under /gyroflume/dimensional/body1/hydro_coeffs (the time domain
 * reads those, exactly). Every numeric dataset has `units` and `description` attributes; a
 * normalised one says so in both.
 *
 * Layout written (arrays in C order, the slowest index first):
 *   /simulation_parameters/{scaled, g, rho, w[Nf], T[Nf], wave_dir[Nh] (deg),
 *                           water_depth ("infinite" or a number, m)}
 *   /bem_data/code                                        "gyroflume <version>"
 *   /body1/properties/{name, body_number, cg[3], cb[3], disp_vol, dof, dof_start, dof_end}
 *   H = /body1/hydro_coeffs (normalised) and /gyroflume/dimensional/body1/hydro_coeffs:
 *   H/linear_restoring_stiffness[6][6]
 *   H/added_mass/{all[6][6][Nf], inf_freq[6][6]}
 *   H/radiation_damping/all[6][6][Nf]
 *   H/radiation_damping/impulse_response_fun/{K[6][6][Nt], t[Nt], w[Nf]}   (when given)
 *   H/radiation_damping/state_space/{A,B,C,D}/all, K/all, it, r2t, conv     (when given;
 *        solver/io/radiation_h5.h; the dimensional copy adds fit_error, table_error, min_real
 *        and the fit settings as attributes)
 *   H/excitation/{re, im, mag, phase}[6][Nh][Nf]
 *   H/excitation/froude-krylov/{re, im, mag, phase}[6][Nh][Nf]
 *   H/excitation/scattering/{re, im, mag, phase}[6][Nh][Nf]
 *   H/excitation/impulse_response_fun/{f[6][Nh][Nt], t[Nt], w[Nw]}        (when given)
 *   /gyroflume/body1/{reference_point[3], mass_matrix[6][6], external_damping[6][6],
 *                     added_mass_zero[6][6], rao[Nf][Nh][6] (complex, if computed)}
 *   /gyroflume/mesh/{vertices[Nv][3], panels[Np][4] (-1: triangle), part[Np], normals[Np][3],
 *                    centroids[Np][3], areas[Np]}          (if a mesh is given)
 *   /gyroflume/solution/{radiation_potential[Nf][6][Np], radiation_source[Nf][6][Np],
 *                        diffraction_potential[Nf][Nh][Np], diffraction_source[Nf][Nh][Np]}
 *   /gyroflume/resolution/{panel_size, panels_per_wavelength_min, panels_per_wavelength[Nf],
 *                          unresolved} (solver/bem/bem_checks.h, gf_bem_resolution),
 *   /gyroflume/solver_options (text), /gyroflume/timings/{name[], seconds[]},
 *   /gyroflume/provenance/{version, git_rev, case_text, case_hash}
 * Complex datasets of /gyroflume use the compound {r, i} of two doubles (what h5py reads as
 * complex).
 *
 * Sign and time conventions: exp(+i w t) throughout; excitation phase relative to the
 * incident wave crest at the origin; phase = atan2(im, re) in radians (BEMIO). */
#ifndef GF_HYDRO_H5_H
#define GF_HYDRO_H5_H

#include <complex.h>

#include "mesh/mesh.h"
#include "solver/base/hydro.h"
#include "solver/base/output_file.h"
#include "solver/base/status.h"
#include "solver/bem/bem_checks.h"
#include "solver/io/radiation_h5.h"
#include "solver/td/radiation_memory.h"

/* The layout's name (part of the hydro.h5 cache key, solver/setup/td_case.h). */
#define GF_HYDRO_H5_LAYOUT "BEMIO normalized, /gyroflume/dimensional, radiation and excitation IRF"
/* The dimensional copy of /body1/hydro_coeffs. */
#define GF_HYDRO_H5_DIMENSIONAL "/gyroflume/dimensional/body1/hydro_coeffs"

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
    /* The radiation memory and the excitation impulse response of the table (solver/td), each
     * written normalised under /body1 and dimensional under /gyroflume/dimensional; NULL: none. */
    const gf_retardation *retardation;          /* K(t) */
    const gf_radiation_ss *state_space;         /* the state space of all 36 pairs */
    const gf_radiation_fit_settings *state_space_fit; /* what it was fitted with */
    const gf_excitation_irf *excitation_irf;    /* f(t) */
    /* The mesh's resolution at each frequency (solver/bem/bem_checks.h), under
     * /gyroflume/resolution; NULL: none. */
    const gf_bem_resolution *resolution;
} gf_hydro_h5_extras;

/* Write hydro (and extras, may be NULL) to path: first to a temporary file in the same
 * folder (solver/base/output_file.h), renamed onto path on success; on failure nothing is left
 * behind. A dataset with a value that is not finite is refused: GF_ENUMERIC naming it. */
int gf_hydro_write_h5(const char *path, const gf_hydro *hydro, const gf_hydro_h5_extras *extras,
                      gf_error *err);
/* The same up to the rename: out holds the complete temporary file, published by the caller
 * (gf_output_commit, or gf_output_publish with its companions) or dropped (gf_output_abort).
 * On failure nothing is left behind. */
int gf_hydro_write_h5_begin(const char *path, const gf_hydro *hydro, const gf_hydro_h5_extras *extras,
                            gf_output *out, gf_error *err);

/* Read path into a new gf_hydro with dimensional values: a BEMIO file (WEC-Sim's own, one of
 * another code, or ours), the /gyroflume/body1 extras (reference point, mass, external damping,
 * A(0), RAOs) when present. has_limits is 1 when /gyroflume says A(0) and A(inf) were computed.
 * The normalisation comes from /simulation_parameters/scaled: 0 = BEMIO's (the values are
 * multiplied back by rho, rho w, rho g), 1 = dimensional as they are (python bemio's "scaled by
 * rho g"). Refused (GF_EPARSE, the message says why): no scaled; scaled neither 0 nor 1; no rho
 * or g to undo a normalisation; a file whose own descriptions, or magnitudes (A33 / V and
 * C33 / V^(2/3) both beyond 200 under scaled = 0, both below 5 and 50 under scaled = 1) contradict
 * its scaled; a gyroflume file without /gyroflume/dimensional (an older layout that stored
 * dimensional values under scaled = 0); and /body1 that disagrees with /gyroflume/dimensional
 * (beyond 1e-9 of the largest value of a quantity). With /gyroflume/dimensional the values
 * are taken from there (bit for bit what the BEM computed). */
int gf_hydro_read_h5(const char *path, gf_hydro **hydro, gf_error *err);
/* The panels stored in a hydro.h5 (/gyroflume/mesh: vertices, panels, part, symmetry), with
 * their geometry formed again (gf_mesh_update_geometry). *mesh = NULL and GF_OK when the file
 * holds no mesh (a BEMIO file from elsewhere); GF_EPARSE when the stored mesh is inconsistent. */
int gf_hydro_read_mesh_h5(const char *path, gf_mesh **mesh, gf_error *err);
/* 1 when the hydro.h5 holds the per-panel radiation and diffraction potentials
 * (/gyroflume/solution, read by gf_field_read_solution_h5 of solver/io/field_h5.h): it was solved
 * with bem.keep_solution; 0 otherwise (or when it cannot be opened). */
int gf_hydro_has_solution_h5(const char *path);

#endif
