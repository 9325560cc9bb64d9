/* Internal pieces of the Green-function module (solver/green*.c); not a public interface. */
#ifndef GF_GREEN_INTERNAL_H
#define GF_GREEN_INTERNAL_H

#define GF_EULER_GAMMA 0.57721566490153286061

/* The deep-water wave integral in units of K (X = K R, Y = -K (z + zeta) >= 0):
 *   L(X, Y) = PV int_0^inf e^{-tY} J0(tX) / (t - 1) dt,
 * evaluated from the exact reduction (L_Y + L = -1/rho, rho = sqrt(X^2 + Y^2)):
 *   L = -e^{-Y} [ (pi/2)(H0(X) + Y0(X)) + int_0^Y e^u / sqrt(X^2 + u^2) du ]
 * (H0 Struve, Y0 Bessel; cf. Newman 1985, J. Eng. Math. 19; Telste & Noblesse 1986) with the
 * logarithmic singularity at rho -> 0 taken out analytically. Outputs L, dL/dX, dL/dY. */
void gf_green_deep_L(double X, double Y, double *L, double *LX, double *LY);

/* Modified Bessel functions K0(x), K1(x) for x > 0 (exponentially scaled: returns e^x K). */
void gf_green_bessel_k01_scaled(double x, double *k0s, double *k1s);

/* Chebyshev interpolants of sqrt(x) e^x K0(x), sqrt(x) e^x K1(x) in 1/x on x in [2, 8] and x >= 8;
 * below x = 2 the ascending series. Accurate to a few 1e-15 relative (tests/test_green_eval.c). */
#define GF_GREEN_KFIT_NA 18
#define GF_GREEN_KFIT_NB 14
typedef struct gf_green_kfit {
    double a0[GF_GREEN_KFIT_NA], a1[GF_GREEN_KFIT_NA]; /* x in [2, 8]: coefficients for K0, K1 (-) */
    double b0[GF_GREEN_KFIT_NB], b1[GF_GREEN_KFIT_NB]; /* x >= 8 (-) */
} gf_green_kfit;
void gf_green_kfit_build(gf_green_kfit *f);
void gf_green_k01(const gf_green_kfit *f, double x, double *K0, double *K1);
void gf_green_k01_many(const gf_green_kfit *f, int n, const double *x, double *K0, double *K1); /* n <= 32 */

/* Gauss-Legendre nodes and weights on [-1, 1] for n points (n <= 64). */
void gf_green_gauss_legendre(int n, double *x, double *w);

#include "solver/status.h"

/* A graded 1-D grid with O(1) cell lookup. */
typedef struct gf_green_grid {
    int n;       /* nodes */
    double *x;   /* [n] increasing node positions */
    double lo;   /* x[0] */
    double hi;   /* x[n-1] */
    double inv;  /* bins per unit length of the lookup */
    int nlut;    /* lookup bins */
    int *lut;    /* [nlut] cell index of each bin */
} gf_green_grid;

/* Bicubic Hermite table: per node f, f_x, f_y, f_xy for ncomp components, layout [a][b][comp][4]. */
typedef struct gf_green_table {
    gf_green_grid gx, gy; /* the two node sets */
    int ncomp;            /* real components */
    double *v;            /* [gx.n][gy.n][ncomp][4] */
} gf_green_table;

int gf_green_grid_build(gf_green_grid *g, double lo, double hi, double dmin, double growth, double dfine,
                        double xfine, double dcoarse, int maxnodes, gf_error *err);
int gf_green_grid_build_bp(gf_green_grid *g, double lo, double hi, double dmin, double growth, double dfine,
                           double xfine, double dcoarse, double xb, int maxnodes, gf_error *err);
void gf_green_grid_free(gf_green_grid *g);
int gf_green_table_alloc(gf_green_table *t, int ncomp, gf_error *err);
void gf_green_table_free(gf_green_table *t);
void gf_green_table_eval(const gf_green_table *t, double x, double y, double *f, double *fx, double *fy);

#endif
