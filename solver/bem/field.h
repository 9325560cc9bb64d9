/* Frequency-domain wave fields around the body from the stored panel solution: the complex
 * free-surface elevation, dynamic pressure and velocity of the incident wave (each heading),
 * the diffracted (scattered) wave (each heading) and the radiated wave of each mode (per unit
 * body velocity), at field points in the water.
 *
 * Conventions are those of solver/bem/bem.h and hydro.h5: time factor exp(+i w t), heading =
 * direction the waves travel (deg, from +x counter-clockwise), z up with the calm free surface
 * at z = 0 and the bed at z = -h, incident wave of unit amplitude with its crest at the origin
 * at t = 0, radiation per unit velocity amplitude of mode j (m/s for 1-3, rad/s for 4-6 about
 * the reference point).
 *
 * Equations (G the free-surface Green function of solver/green/green.h, no 1/(4 pi)):
 *   potential, Green's representation of the direct formulation (bem.h) carried to a point x
 *   in the water, with the lid's auxiliary density mu of the extended equations (zero for an
 *   exact solution; kept so that the representation is the one the body rows discretise):
 *       4 pi phi(x) = int_SB [phi(xi) dG/dn_xi(x, xi) - v_n(xi) G(x, xi)] dS - int_SL mu G dS,
 *   v_n = n_j (radiation, n_4..6 = (xi - ref) x n) or -dphi_I/dn (diffraction), both at the
 *   panel centroids, as the BEM's right-hand sides;
 *   elevation eta = -(i w / g) phi at z = 0 (the linear dynamic free-surface condition; NaN
 *   for points below z = 0, where there is no free surface);
 *   dynamic pressure p = -i w rho phi;  velocity u = grad phi.
 * The panel integrals are those of the BEM (gf_panel_influence: Rankine parts exact, the wave
 * part by adaptive quadrature), one Green-function set-up per frequency shared by all points.
 * The velocity of the scattered and radiated waves is the central difference of the same
 * representation over a step of 1e-2 of the distance to the nearest panel (relative error
 * about 1e-5), with dphi/dz = K phi at z = 0 and dphi/dz = 0 on the bed (conditions every term
 * of the representation satisfies exactly); the incident wave's is analytic.
 *
 * Points that are not in the water are marked, not computed: inside the hull (below z = 0,
 * within the closed surface of the wetted panels and their mirror image in z = 0), on the free
 * surface within the waterline (under the hull), or within GF_FIELD_SURFACE_GAP of a wetted
 * panel (where the constant-panel representation is not a field value). Their values are NaN.
 *
 * Far field (the check of the scattered and radiated fields, Newman 1977 "Marine
 * Hydrodynamics" 6.18; Wehausen & Laitone 1960): with Z(z) = e^{k z} and C = K in deep water,
 * Z(z) = cosh k(z + h) and C = C0 of green.h at finite depth, G ~ -2 pi i C Z(z) Z(zeta)
 * H0^(2)(k R), so at a large horizontal distance rho in direction theta
 *     phi ~ -(i C / 2) Z(z) sqrt(2 / (pi k rho)) exp(-i (k rho - pi/4)) H(theta),
 *     H(theta) = int_SB [phi d/dn - v_n] (Z(zeta) e^{i k (xi cos theta + eta sin theta)}) dS
 *                - int_SL mu Z(0) e^{i k (xi cos theta + eta sin theta)} dS   (the Kochin function).
 *
 * Thread-safe: a gf_field is read-only after gf_field_alloc; gf_field_frequency runs its points
 * on OpenMP threads (the same numbers with any thread count). No I/O. */
#ifndef GF_FIELD_H
#define GF_FIELD_H

#include <complex.h>
#include <stddef.h>

#include "mesh/mesh.h"
#include "solver/base/hydro.h"
#include "solver/base/status.h"

/* Points closer than this to a wetted panel (m, relative to the panel's radius: gap =
 * GF_FIELD_SURFACE_GAP * radius) are marked on the hull. */
#define GF_FIELD_SURFACE_GAP 1e-3

/* Point classes (gf_field_classify). */
enum {
    GF_FIELD_WATER = 0,   /* computed */
    GF_FIELD_INSIDE = 1,  /* inside the hull */
    GF_FIELD_UNDER = 2,   /* on z = 0 within the waterline (under the hull) */
    GF_FIELD_SURFACE = 3  /* on the hull's surface (within the gap) */
};

/* What the field needs of a hydro.h5 (gf_hydro_read_h5, gf_hydro_read_mesh_h5 and the stored
 * /gyroflume/solution): not owned, kept by pointer for the life of the gf_field. */
typedef struct gf_field_input {
    const gf_mesh *mesh;                         /* the whole body solved: wetted panels and lid panels
                                                    (GF_PART_LID), symmetry none */
    const gf_hydro *hydro;                       /* omega, heading, rho, g, depth, ref */
    const double complex *radiation_potential;   /* [nfreq][6][npanel] phi_j per unit velocity (mu on lid panels) */
    const double complex *diffraction_potential; /* [nfreq][nheading][npanel] scattered phi per unit amplitude */
} gf_field_input;

/* gf_field_options.expansion: the expansion where it pays (see there) */
#define GF_FIELD_EXPANSION_AUTO 2

typedef struct gf_field_options {
    int threads;         /* OpenMP threads (0: omp_get_max_threads()) */
    double tol;          /* target relative error of the wave-part panel quadrature (default 1e-6) */
    size_t memory_limit; /* bytes allowed for the work arrays (0: MemAvailable) */
    int expansion;       /* 1 (default): points beyond expansion_radius R_b take the multipole expansion
                            (finite depth; solver/bem/field_expansion.h); 0: every point panel by panel;
                            GF_FIELD_EXPANSION_AUTO: the expansion at a frequency only where the points
                            beyond the radius outnumber its a-priori terms (gf_field_expansion_terms:
                            its set-up costs about a panel pass a term, a point summed panel by panel
                            one), so that a few points never pay a set-up larger than their sum */
    double expansion_radius; /* r_e / R_b, > 1 (default 1.25) */
    double expansion_tol;    /* relative truncation of the expansion, of the field scale (default: tol) */
} gf_field_options;

void gf_field_options_init(gf_field_options *opt);

typedef struct gf_field gf_field; /* prepared panels, normal velocities and the body's outline */

/* Prepare the panels of in (checked: panel count and solution sizes consistent, a wetted panel
 * above z = 0, a depth shallower than the body, frequencies <= 0; GF_EINVAL naming it). */
int gf_field_alloc(const gf_field_input *in, const gf_field_options *opt, gf_field **out, gf_error *err);
void gf_field_free(gf_field **field);

int gf_field_nfreq(const gf_field *field);
int gf_field_nheading(const gf_field *field);

/* Class of each of n points xyz[n][3] (m) into cls[n] (GF_FIELD_*). GF_EINVAL naming the first
 * point above z = 0 or below the bed (beyond 1e-9 of the depth), or not finite. */
int gf_field_classify(const gf_field *field, long n, const double (*xyz)[3], unsigned char *cls, gf_error *err);

/* The fields of one frequency at n points (caller-owned arrays; any may be NULL: not computed,
 * and a NULL velocity of the scattered and radiated waves saves the difference steps). Layout
 * C order, the point index fastest; points whose cls is not GF_FIELD_WATER get NaN. */
typedef struct gf_field_values {
    double complex *incident_elevation;    /* [nheading][n] m per m of wave amplitude */
    double complex *incident_pressure;     /* [nheading][n] Pa per m */
    double complex *incident_velocity;     /* [nheading][n][3] m/s per m */
    double complex *diffraction_elevation; /* [nheading][n] m per m */
    double complex *diffraction_pressure;  /* [nheading][n] Pa per m */
    double complex *diffraction_velocity;  /* [nheading][n][3] m/s per m */
    double complex *radiation_elevation;   /* [6][n] m per m/s (modes 1-3), m per rad/s (4-6) */
    double complex *radiation_pressure;    /* [6][n] Pa per m/s, Pa per rad/s */
    double complex *radiation_velocity;    /* [6][n][3] m/s per m/s, m/s per rad/s */
} gf_field_values;

/* Compute the fields of frequency index ifreq at the n points xyz with their classes cls
 * (gf_field_classify). The Green function is set up once for the call. */
int gf_field_frequency(const gf_field *field, int ifreq, long n, const double (*xyz)[3], const unsigned char *cls,
                       const gf_field_values *out, gf_error *err);

/* Bytes of work gf_field_frequency allocates for n points (beyond the caller's arrays). */
size_t gf_field_work_bytes(const gf_field *field, long n);

/* The circle beyond which gf_field_frequency takes the multipole expansion (finite depth with
 * opt.expansion; otherwise every point is summed panel by panel and *radius is INFINITY):
 * centre c (m) and radius r_e = expansion_radius R_b (m). */
void gf_field_expansion_region(const gf_field *field, double centre[2], double *radius);

/* The Kochin function H(theta) (above) of frequency ifreq at ntheta directions theta[] (rad):
 * kochin[(6 + nheading)][ntheta], the six radiation modes first, then the scattered wave of
 * each heading. */
int gf_field_kochin(const gf_field *field, int ifreq, int ntheta, const double *theta, double complex *kochin,
                    gf_error *err);
/* The far-field potential of a Kochin value H at horizontal distance rho (m) and depth z of
 * frequency ifreq: -(i C / 2) Z(z) sqrt(2 / (pi k rho)) exp(-i (k rho - pi/4)) H. */
double complex gf_field_far_potential(const gf_field *field, int ifreq, double rho, double z, double complex H);

/* The incident wave of unit amplitude (bem.h): phi_I = (i g / w) cosh k(z + h) / cosh kh
 * exp(-i k (x cos beta + y sin beta)) and its gradient, k the wavenumber of omega at depth
 * (INFINITY: deep water), beta the heading (deg). */
void gf_incident_wave(double omega, double k, double depth, double g, double heading_deg, const double x[3],
                      double complex *phi, double complex dphi[3]);

#endif
