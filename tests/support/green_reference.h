/* Independent high-accuracy reference for the free-surface Green functions (tests only).
 *
 * Slow on purpose: adaptive Gauss-Legendre quadrature of the defining wavenumber integrals
 * (principal values by folding about each pole), John's (1950) eigenfunction series
 * where it converges, and for deep water near the free surface the contour-rotated form
 *   PV int_0^inf e^{-tY} J0(tX)/(t-1) dt = -pi e^{-Y} Y0(X) - (2/pi) int_0^inf K0(uX) (cos uY + u sin uY)/(1+u^2) du
 * (Cauchy's theorem with H0^(1), the quarter circle in the first quadrant). Modified Bessel
 * functions by adaptive quadrature of K_nu(x) = int_0^inf e^{-x cosh t} cosh(nu t) dt.
 * Shares no code with solver/green*.c. Conventions as solver/green/green.h (exp(+i w t), no 1/(4 pi)). */
#ifndef GF_GREEN_REFERENCE_H
#define GF_GREEN_REFERENCE_H

#include <complex.h>

enum { GF_REF_AUTO = 0, GF_REF_INTEGRAL = 1, GF_REF_JOHN = 2 };

/* L(X, Y) = PV int_0^inf e^{-tY} J0(tX)/(t-1) dt, dL/dX, dL/dY. method: 0 auto, 1 direct
 * k-integral (needs Y > 0), 2 contour-rotated K0 form (needs X > 0). */
double gf_ref_deep_L(double X, double Y, int method, double *LX, double *LY);

/* The full G and grad_x G at x for a source at xi; depth INFINITY for deep water; K may be 0
 * or INFINITY (the limits of solver/green/green.h, including the K = 0 finite-depth constant).
 * method: GF_REF_AUTO, GF_REF_INTEGRAL (any R), GF_REF_JOHN (R > 0, finite depth).
 * Returns 0, or -1 at a singular point. */
int gf_ref_green(double depth, double K, const double x[3], const double xi[3], int method, double complex *G,
                 double complex dG[3]);

/* K0(x), K1(x) by adaptive quadrature (x > 0). */
void gf_ref_bessel_k(double x, double *k0, double *k1);

#endif
