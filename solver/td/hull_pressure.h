/* Pressure on the hull panels in the time domain, linear (time factor exp(+i w t), n out of
 * the body, F_i = -int p n_i dS with the generalised normal n_i of mode i about ref):
 *
 *     p(q, t) = p_wave(q, t) + p_hs(q, t)
 *     p_wave(q, t) = r(t) Re sum_k a_k exp(i (w_k t + phi_k)) P_q(w_k, beta)              (1)
 *     P_q(w, beta) = rho g Z(z_q) exp(-i k (x_q cos beta + y_q sin beta)) - i w rho phi_D,q(w, beta)
 *     p_hs(q, t)  = -rho g (x3(t) + x4(t) (y_q - y_ref) - x5(t) (x_q - x_ref))             (2)
 *
 * (1) is the incident (Z = cosh k(z + h) / cosh kh, exp(k z) in deep water) plus the diffracted
 * pressure of the wave components, as the excitation is (waves.h), r(t) the excitation's ramp;
 * the stored diffraction potentials phi_D of each table frequency and heading at the panel
 * centroids (hydro.h5 /gyroflume/solution) are interpolated linearly in w (re, im) and in heading,
 * and held at the table's end values outside its frequencies. At the table's frequencies and
 * headings -sum_q P_q n_i a_q is the table's excitation X_i (the BEM integrates the same
 * centroid pressures), so the integral of (1) is the applied excitation to round-off; between
 * them the excitation interpolates X on magnitude and phase, the pressure P on re, im: the
 * integral then differs from the applied excitation by the difference of the two interpolations.
 * (2) is the hydrostatic pressure change at the panel's mean centroid for the heave, roll and
 * pitch of the body (small rotations); its integral is the buoyancy part of the restoring force
 * (the weight's part of C, - m g z_g in roll and pitch, is not a pressure).
 *
 * Not included: the radiated pressure (the potentials' response to the body's velocity), added
 * to the frames by solver/setup/hull_frames.h from the radiation force the integrator applied. */
#ifndef GF_HULL_PRESSURE_H
#define GF_HULL_PRESSURE_H

#include <complex.h>

#include "solver/base/hydro.h"
#include "solver/base/status.h"
#include "solver/td/waves.h"

typedef struct gf_hull_pressure gf_hull_pressure; /* opaque */

/* The wetted panels: centroid[n][3] (m) and the diffraction potentials of those panels
 * diffraction[nfreq][nheading][n] (m^2/s per m, on h's frequencies and headings). The waves' heading
 * must lie within the table's headings (or equal its one heading). The arrays are copied. */
gf_hull_pressure *gf_hull_pressure_alloc(const gf_hydro *h, const gf_waves *w, double ramp_s, int npanel,
                                         const double *centroid, const double complex *diffraction, gf_error *err);
int gf_hull_pressure_npanel(const gf_hull_pressure *hp);
/* p[n] (Pa) at time t for the body displacement x[6] (m, rad): (1) + (2). */
void gf_hull_pressure_eval(const gf_hull_pressure *hp, double t, const double x[6], double *p);
/* The wave part (1) alone. */
void gf_hull_pressure_wave(const gf_hull_pressure *hp, double t, double *p);
void gf_hull_pressure_free(gf_hull_pressure **hp);

#endif
