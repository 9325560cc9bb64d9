/* Free-surface Green functions (see solver/green/green.h for the definitions and conventions).
 *
 * Methods.
 * Deep water: G = 1/r + 1/r1 + 2K L(KR, -K(z+zeta)) - 2 pi i K e^{K(z+zeta)} J0(KR), with L of
 *   solver/green/green_deep.c (exact reduction to Struve/Bessel functions and one smooth integral).
 * Finite depth, R >= R_john: John's (1950) eigenfunction series,
 *   G = -2 pi C0 cosh k0(z+h) cosh k0(zeta+h) [Y0(k0R) + i J0(k0R)]
 *       + 4 sum_n (k_n^2 + K^2) / (h (k_n^2 + K^2) - K) cos k_n(z+h) cos k_n(zeta+h) K0(k_n R),
 *   k_n tan(k_n h) = -K (exponentially convergent for R not small).
 * Finite depth, R < R_john: with s1 = z + zeta + 2h, s2 = z - zeta,
 *   2 cosh k(z+h) cosh k(zeta+h) = cosh k s1 + cosh k s2, so the integral is F(R, s1) + F(R, s2),
 *   F(R, s) = PV int (k + K) e^{-kh} cosh(ks) J0(kR) / (k sinh kh - K cosh kh) dk.
 *   F(R, s1) carries the free-surface singularity of the deep-water integrand
 *   (k + K) e^{k(z+zeta)} / (k - K); that part is the deep-water function 1/r1 + 2K L, and the
 *   remainder S(R, s1) = F(R, s1) - [1/r1 + 2K L] and F(R, s2) have integrands decaying at least
 *   like e^{-kh}: they are integrated with a fixed composite Gauss-Legendre rule in k built once
 *   per frequency, the principal values by mirror-symmetric panels about each pole (the odd part
 *   of the integrand cancels exactly). For Kh > 10 the deep-water pole K and k0 coincide to
 *   2K e^{-20}, and the subtraction uses the pole k0 instead: 1/r1 + (K + k0) L(k0 R, -k0 (z+zeta)).
 *   S, F and L are tabulated per frequency (bicubic Hermite, solver/green/green_table.c); L only over
 *   cP R <= 60, cP t <= 40, beyond which its large-distance expansion is exact to rounding.
 *   The L grids refine the S grid, so S's interpolant is added to the L nodes exactly and one
 *   (R, t) lookup serves S + L; an evaluation is two table lookups, (R, t) and (R, s).
 *   The L tables (S + L = F(R, s1) less its image and, near it, L's logarithm) also have the real part
 *   of the propagating mode, -2 pi P(s1) Y0(k0 R) (P(s) = C0 cosh(k0 s)/2; John's series), taken out,
 *   with Y0 regularised below k0 R = 6.5 (bessel_ytilde) and added back from exact factors: what is
 *   left does not oscillate on the wavelength, so beyond a corner R < 6.5/cP (fine grid) the far L
 *   table is on the S grid (at T = 2 s, h = 16 m the L tables take 5.1 MB instead of 17.4 MB, and
 *   the part a ship's panels touch about 2 MB instead of 7 MB). Only for short waves (where the far
 *   grid is coarser than the corner's; T < 3.5 s at h = 16 m). Long waves (2/cP beyond the table)
 *   take the logarithm out only for rho < rho_min (build_tables) and tabulate L itself beyond.
 *   The nearest images of the source (K = 0, inf; for 0 < K < inf the one h from F's domain) are
 *   taken out of S and F analytically; the propagating term -2 pi i C0 cosh cosh J0(k0 R) is evaluated
 *   from exact factors (1-D tables of J0, J1 and of the depth factors, cubic Hermite, ~1e-9).
 * K = 0 and K = inf use the limits of the integrands (see green.h for the K = 0 constant), with the
 *   same tables; John's series (with Chebyshev K0, K1) for R >= 4h in every case. */
#include "solver/green/green.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solver/base/dispersion.h"
#include "solver/green/green_internal.h"

/* two doubles in one register (GCC/Clang vector extension): the set-up's matrix-product kernel */
typedef double gf_v2d __attribute__((vector_size(16)));

/* sqrt(a^2 + b^2) without libm's hypot cost; hypot where the squares could overflow */
static inline double fhypot(double a, double b)
{
    if (fabs(a) < 1e150 && fabs(b) < 1e150) return sqrt(a * a + b * b);
    return hypot(a, b);
}

#define GL_N 16
/* K h above which the deep-water asymptote uses the pole k0 (one pole; its residue matches the
 * finite-depth one to O(e^{-2 k0 h}), below 2e-9); below it the pole K (two poles, finer S and F grids).
 * Above it the tables also take the K = inf images out of F (limit_images). */
#define GF_TWO_POLE_KH 10.0
/* Finite depth: John's eigenfunction series for R >= 4 h, the tables (and the k rule) below. At
 * R = 4 h the evanescent modes K0(k_n R) ~ e^{-k_n R}, k_n > (n - 1/2) pi / h, fall by e^{-4 pi} per
 * mode, so a handful of modes gives rounding accuracy, while the tables stay a few depths wide. */
#define JOHN_R_H 4.0
/* Evanescent modes stored: those with k_n R_john <= 40 (K0 below 1e-17 of order-one terms beyond);
 * per point, the modes within e^{-42} of the first one (JOHN_MODE_SPAN) are summed. */
#define JOHN_MODES_X 40.0
#define JOHN_MODE_SPAN 42.0
/* k rule with one pole (K h > GF_TWO_POLE_KH): for k0 h > 60 the pole lies beyond the rule's tail
 * (GF_GREEN_EXP_CUT / h, the integrands decaying like e^{-k h}) where its principal value is of the
 * order e^{-60}: no mirror-symmetric panels around it. */
#define KRULE_FOLD_KH 60.0
/* The L tables cover cP R <= 60 and cP t <= GF_GREEN_L_FAR_RHO; beyond either edge rho >= 40 and L
 * comes from its large-distance expansion. The table is cheaper than the expansion (whose oscillating
 * part needs Y0 and Y1), so along R, where a body's panels are many wavelengths apart, it reaches on
 * to 60 (about ten wavelengths); along t, e^{-cP t} has decayed by then. */
#define L_TABLE_X 60.0
/* The near L table, where L's logarithm at rho = 0 is taken out before tabulating: rho < 3 / K in
 * deep water, rho < 2 / cP at finite depth (unless that box would be the whole table: rho_min, see
 * build_tables); beyond, L is smooth on the grid's scale. */
#define DEEP_NEAR_RHO 3.0
#define FINITE_NEAR_RHO 2.0
/* The L table's columns X < 0.5 are evaluated node by node; from X = 0.5 on they are marched in Y
 * (the integrand 1/sqrt(X^2 + u^2) of the march is then smooth on its Gauss pieces of length <= 1). */
#define L_MARCH_X 0.5
/* The depth factors A(z), B(z) of the propagating term are tabulated for k0 h <= 100 (at most 20001
 * nodes at spacing 0.005 / k0); deeper (in wavelengths), they are evaluated from exponentials, as two
 * exponentials e^{k0 z}, e^{k0 zeta} while e^{-4 k0 h} >= e^{-600} stays above the underflow
 * (k0 h < 150), else as three. */
#define DEPTH_TABLE_KH 100.0
#define DEPTH_TWO_EXP_KH 150.0
/* The J0, J1, Yt table of the propagating term spans k0 R <= 200; beyond (very short waves) libm's
 * j0, j1, y0, y1 serve. */
#define BESSEL_TABLE_X 200.0
#define KIND_FINITE 0 /* 0 < K < inf */
#define KIND_ZERO 1   /* K = 0 */
#define KIND_INF 2    /* K = inf */

#define MASK_F 1 /* node carries the finite-depth integrands F(s1) + F(s2) */
#define MASK_D 2 /* node carries minus the deep-water asymptote of F(s1) */

struct gf_green {
    double h;          /* depth (m), INFINITY for deep water */
    double K;          /* w^2/g (1/m) */
    int deep;          /* 1 for deep water */
    int kind;          /* KIND_FINITE, KIND_ZERO, KIND_INF */
    double k0;         /* propagating wavenumber (1/m); K in deep water */
    double pden;       /* denominator of P(s) = C0 cosh(k0 s)/2 in scaled form (1/m) */
    int nroots;        /* number of evanescent wavenumbers stored */
    double *kn;        /* [nroots] k_n (1/m), k_n tan k_n h = -K */
    double *cn;        /* [nroots] 2 (k_n^2 + K^2) / (h (k_n^2 + K^2) - K) (1/m) */
    double R_john;     /* John's series for R >= R_john (m) */
    int two_pole;      /* finite depth: asymptote with pole K (1) or k0 (0) */
    double cD, cP;     /* asymptote coefficient and scale: cD L(cP R, -cP (z+zeta)) (1/m, 1/m) */
    int nk;            /* nodes of the k rule */
    double *kq;        /* [nk] nodes (1/m) */
    double *wq;        /* [nk] weights (1/m) */
    unsigned char *mq; /* [nk] MASK_F | MASK_D */
    double zero_const; /* K = 0 only: constant -(2/h) ln 2 of the regularised integral (1/m) */
    double zero_tab;   /* K = 0 with tables: zero_const plus the k rule's R-independent regularisation,
                          which the tables' nodes leave out (1/m) */
    int use_tables;    /* per-frequency tables built (else the k rule and L are evaluated directly) */
    double R_tab;      /* tables cover R <= R_tab (m) */
    double reach_R, reach_t; /* deep water: the caller's reach (gf_green_alloc_reach; INFINITY: none) (m) */
    double t_tab;      /* deep water: the L table covers -(z + zeta) <= t_tab (m) */
    double T_tab;      /* finite depth: the tables cover t = -(z + zeta) <= T_tab (2 h, or less for a caller's
                          reach; s = |z - zeta| <= t within the layer, so F's s <= min(h, T_tab)) (m) */
    gf_green_table tS; /* finite depth: S(R, t), t = -(z+zeta) in [0, T_tab] (real; 1/m) */
    gf_green_table tF; /* finite depth: F(R, s) - 2 pi i P(s) J0(k0 R), s = |z - zeta| in [0, min(h, T_tab)] (complex; 1/m) */
    gf_green_table tL; /* far from the free-surface image. Deep water: cD L(cP R, cP t) - 2 pi i P(2h - t) J0(k0 R)
                          (complex); finite depth: S + cD (L + 1/rho) + 2 pi P(s1) Yt(k0 R) (real; 1/m) */
    gf_green_table tN; /* near it (R < RN, t < tN): cD (L + e^{-Y} Lambda)(cP R, cP t) - 2 pi i P J0 (complex; 1/m) */
    double RN, tN_;    /* extent of the near table (m) */
    int ysub;          /* finite depth, short waves: the L tables hold the propagating mode's real part taken out */
    int lmid;          /* finite depth, long waves: the far table holds cD L (not cD (L + 1/rho)), see build_tables */
    gf_green_table tC; /* finite depth, short waves: the corner R < RC, t < TC of the far L table on a grid
                          fine on the wavelength's scale (the far table tL beyond it is on the S grid) */
    double RC, TC;     /* extent of the corner table (m); 0 when there is none */
    double RL, TL;     /* finite depth: extent of the far L table, R <= RL, t <= TL (m) */
    int nimS, nimF;    /* finite depth: images taken out of S and of F analytically (limit_images) */
    double imS[2][3], imF[2][3]; /* their (coef, a0, sigma) */
    double e2h;        /* e^{-2 k0 h} (finite K) */
    int nrank;         /* number of Rankine terms */
    gf_rankine_term rank[3];
    gf_green_kfit kfit; /* K0, K1 for John's series */
    int jn;             /* finite depth with tables: nodes of the J0, J1 table in x = k0 R */
    double jinv, jh;    /* inverse node spacing and spacing (-) */
    double *jtab;       /* [jn][8] J0, J1, their x-derivatives -J1, J0 - J1/x; Yt, Yt', Yt', Yt'' (bessel_ytilde) */
    int pn;             /* finite K, k0 h <= 100: nodes of the depth factors, z = -h + i / pinv */
    double pinv;        /* inverse node spacing (1/m) */
    double phk;         /* k0 / pinv, the node spacing in units of 1/k0 (-) */
    double *ptab;       /* [pn][2] A(z), B(z) (1/m^(1/2)), see build_depth_factors */
    double gl_x[GL_N], gl_w[GL_N]; /* Gauss-Legendre rule on [-1, 1] */
    int cap;                       /* allocated nodes */
    /* finite depth at the extremes of K h (green.h, "Extremes"): a set-up that serves some points */
    int sub_kind;                  /* SUB_NONE, SUB_DEEP (K h >= GF_GREEN_DEEP_KH), SUB_LONG (K h < GF_GREEN_LONG_KH) */
    struct gf_green *sub;          /* deep water at this K, or this depth at K = 0 */
    double sub_reach;              /* SUB_DEEP: the deep-water set-up serves points with R, |z|, |zeta| <= this (m) */
    double complex sub_c;          /* SUB_LONG: c(K), G = G(K = 0) + c(K) for R < R_john */
};

#define SUB_NONE 0
#define SUB_DEEP 1
#define SUB_LONG 2
/* SUB_DEEP serves points within this fraction of h of the source's surface image: the bed's
 * (algebraic) part of G, ~ (l / h)^2 and below 1e-9 |G| measured at l / h = 1e-2, is then far below
 * the accuracy target, and e^{-2 k0 h} <= e^{-2e6} vanishes. */
#define DEEP_REACH_H 1e-3

/* ---------- evanescent modes of the dispersion relation ---------- */

/* x_n = k_n h in ((n - 1/2) pi, n pi) from x sin x + a cos x = 0 (a = K h; a = inf: (n-1/2) pi). */
static double evanescent_knh(int n, double a)
{
    if (isinf(a)) return (n - 0.5) * M_PI;
    if (a == 0.0) return n * M_PI;
    double lo = (n - 0.5) * M_PI, hi = n * M_PI;
    double flo = lo * sin(lo) + a * cos(lo);
    for (int it = 0; it < 200 && hi - lo > 4e-16 * hi; it++) {
        double mid = 0.5 * (lo + hi), fm = mid * sin(mid) + a * cos(mid);
        if ((fm < 0) == (flo < 0)) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

/* ---------- k-rule construction ---------- */

static int plan_push(gf_green *g, double k, double w, unsigned char m, gf_error *err)
{
    if (g->nk == g->cap) {
        int cap = g->cap ? 2 * g->cap : 1024;
        double *kq = realloc(g->kq, cap * sizeof *kq);
        if (kq) g->kq = kq;
        double *wq = realloc(g->wq, cap * sizeof *wq);
        if (wq) g->wq = wq;
        unsigned char *mq = realloc(g->mq, cap * sizeof *mq);
        if (mq) g->mq = mq;
        if (!kq || !wq || !mq) return GF_ERROR(err, GF_ENOMEM, "green: k rule of %d nodes", cap);
        g->cap = cap;
    }
    g->kq[g->nk] = k;
    g->wq[g->nk] = w;
    g->mq[g->nk] = m;
    g->nk++;
    return GF_OK;
}

static int plan_panel(gf_green *g, double a, double b, unsigned char m, gf_error *err)
{
    double c = 0.5 * (a + b), hw = 0.5 * (b - a);
    for (int i = 0; i < GL_N; i++)
        if (plan_push(g, c + hw * g->gl_x[i], hw * g->gl_w[i], m, err)) return err->code;
    return GF_OK;
}

/* Panels on [a, b], each no longer than lmax, than its distance to a pole behind it, and than
 * half the distance to a pole ahead (so the integrand is analytic in a Bernstein ellipse). */
static int plan_graded(gf_green *g, double a, double b, unsigned char m, const double *poles, int npoles,
                       double lmax, gf_error *err)
{
    double p = a;
    int guard = 0;
    while (p < b * (1.0 - 1e-15) && guard++ < 100000) {
        double l = lmax;
        for (int i = 0; i < npoles; i++) {
            double d = p - poles[i];
            if (d >= 0.0) {
                if (d < l) l = d;
            } else if (-0.5 * d < l) {
                l = -0.5 * d;
            }
        }
        if (l <= 0.0) l = lmax;
        if (p + l > b || b - (p + l) < 1e-3 * l) l = b - p;
        if (plan_panel(g, p, p + l, m, err)) return err->code;
        p += l;
    }
    return GF_OK;
}

/* Mirror-symmetric panels on [c - d, c + d] (principal value about the pole c). */
static int plan_fold(gf_green *g, double c, double d, unsigned char m, double lmax, gf_error *err)
{
    int n = (int)ceil(d / lmax);
    if (n < 1) n = 1;
    double l = d / n;
    for (int i = 0; i < n; i++) {
        if (plan_panel(g, c - (i + 1) * l, c - i * l, m, err)) return err->code;
        if (plan_panel(g, c + i * l, c + (i + 1) * l, m, err)) return err->code;
    }
    return GF_OK;
}

static int build_plan(gf_green *g, gf_error *err)
{
    double h = g->h, K = g->K, k0 = g->k0;
    /* panel length: J0(kR) with R <= R_john resolved (at most 12 rad per 16-point panel: the
     * Gauss-Legendre error of e^{i w k} over a panel of length L is L (wL)^32 (16!)^4 / (33 (32!)^3),
     * below 1e-20 L at wL = 12), and the complex poles of 1/(k sinh kh - K cosh kh) at |Im k| >= pi/(2h)
     * outside the Bernstein ellipse: at L = 3/h its parameter is rho = 2.49, error ~ rho^-32 = 2e-13 */
    double lmax = fmin(3.0 / h, 12.0 / g->R_john);
    double tail = GF_GREEN_EXP_CUT / h; /* integrands below e^{-45} beyond */
    if (g->kind != KIND_FINITE) {
        return plan_graded(g, 0.0, tail, MASK_F | MASK_D, NULL, 0, lmax, err);
    }
    if (g->two_pole) {
        double poles[2] = {K, k0};
        if (plan_fold(g, k0, k0, MASK_F, lmax, err)) return err->code;
        if (plan_fold(g, K, K, MASK_D, lmax, err)) return err->code;
        if (plan_graded(g, 2.0 * K, 2.0 * k0, MASK_D, poles, 1, lmax, err)) return err->code;
        return plan_graded(g, 2.0 * k0, 2.0 * k0 + tail, MASK_F | MASK_D, poles, 2, lmax, err);
    }
    double poles[1] = {k0};
    if (k0 > KRULE_FOLD_KH / h) return plan_graded(g, 0.0, tail, MASK_F | MASK_D, poles, 1, lmax, err);
    double d = fmin(k0, 3.0 / h);
    if (k0 - d > 0.0 && plan_graded(g, 0.0, k0 - d, MASK_F | MASK_D, poles, 1, lmax, err)) return err->code;
    if (plan_fold(g, k0, d, MASK_F | MASK_D, lmax, err)) return err->code;
    return plan_graded(g, k0 + d, k0 + d + tail, MASK_F | MASK_D, poles, 1, lmax, err);
}


/* ---------- per-frequency tables ---------- */

static void prop_P(const gf_green *g, double s, double *P, double *Ps);

/* The analytic singular part of L near X = Y = 0 (from the expansions of H0, Y0 and of
 * int_0^Y (e^u - 1)/sqrt(X^2+u^2) du = (rho - X) + (Y rho - X^2 asinh(Y/X))/4 + ...):
 *   e^{Y} L = -[Lambda + O(rho^3 ln rho)],  Lambda = ln((Y+rho)/2) + gamma + rho + (Y rho - X^2 ln((Y+rho)/2))/4.
 * M = p(Y) Lambda and its derivatives M_X, M_Y, M_XY (MXY may be NULL), with p(Y) = sum_{k<=8} (-Y)^k/k!,
 * the Taylor polynomial of e^{-Y}: L + M = O(rho^3 ln rho) + (p - e^{-Y}) Lambda, and p - e^{-Y} = O(Y^9),
 * so the near table's remainder is as smooth as with e^{-Y} Lambda, without an exponential per evaluation
 * (finite depth, Y <= 2; with exact = 1, deep water, e^{-Y} itself). */
/* the same with rho = sqrt(X^2 + Y^2) and ir = 1/rho given (the evaluation has them from r1) */
__attribute__((always_inline)) static inline void lambda_part_r(int exact, double X, double Y, double rho, double ir, double *M, double *MX,
                                                               double *MY, double *MXY)
{
    double l = log(0.5 * (Y + rho));
    /* p = sum_{k<=8} (-Y)^k / k! and p' = -sum_{k<=7} (-Y)^k / k! by Horner (written out: the loop
     * over a constant array cost ~60 instructions per call) */
    double pd = 1.0 - Y * (1.0 / 7.0);
    pd = 1.0 - Y * (1.0 / 6.0) * pd;
    pd = 1.0 - Y * (1.0 / 5.0) * pd;
    pd = 1.0 - Y * (1.0 / 4.0) * pd;
    pd = 1.0 - Y * (1.0 / 3.0) * pd;
    pd = 1.0 - Y * (1.0 / 2.0) * pd;
    pd = 1.0 - Y * pd;
    double Y2 = Y * Y, p = pd + (Y2 * Y2) * (Y2 * Y2) * (1.0 / 40320.0);
    pd = -pd;
    if (exact) p = exp(-Y), pd = -p; /* deep water: its near box reaches Y = 3, where p8 is 2x e^{-Y} */
    double lam = l + GF_EULER_GAMMA + rho + 0.25 * (Y * rho - X * X * l);
    /* X/(rho (Y + rho)) without cancellation */
    double q = X * ir / (Y + rho);
    double lx = q + X * ir + 0.25 * (Y * X * ir - 2.0 * X * l - X * X * q);
    double ly = ir + Y * ir + 0.25 * (rho + Y * Y * ir - X * X * ir);
    *M = p * lam;
    *MX = p * lx;
    *MY = pd * lam + p * ly;
    if (MXY) {
        double ir3 = ir * ir * ir, lxy = -X * ir3 - X * Y * ir3 - 0.5 * X * Y * Y * ir3;
        *MXY = pd * lx + p * lxy;
    }
}

static inline void lambda_part(int exact, double X, double Y, double *M, double *MX, double *MY, double *MXY)
{
    double rho = fhypot(X, Y);
    lambda_part_r(exact, X, Y, rho, 1.0 / rho, M, MX, MY, MXY);
}

/* the L-table entries at one node (X, Y) from L, L_X (L_Y = -L - 1/rho, L_XY = -L_X + X/rho^3) */
static void l_node(const gf_green *g, double X, double Y, double L, double LX, int with_lambda, double *node)
{
    double cD = g->cD, cP = g->cP;
    if (!with_lambda && g->lmid) {
        /* far table of long waves (build_tables): L itself, L_Y = -L - 1/rho, L_XY = -L_X + X/rho^3 */
        double rho = fhypot(X, Y), ir = 1.0 / rho;
        node[0] = cD * L;
        node[1] = cD * cP * LX;
        node[2] = cD * cP * (-L - ir);
        node[3] = cD * cP * cP * (-LX + X * ir * ir * ir);
        return;
    }
    if (!with_lambda) {
        /* far table: L + 1/rho (L ~ -1/rho - Y/rho^3 far out; the -1/rho is the image -1/r1 and is
         * added analytically, so interpolation errors scale with the smaller remainder) */
        double rho = fhypot(X, Y), ir = 1.0 / rho, ir3 = ir * ir * ir;
        double LY = -L - ir, LXY = -LX + X * ir3;
        node[0] = cD * (L + ir);
        node[1] = cD * cP * (LX - X * ir3);
        node[2] = cD * cP * (LY - Y * ir3);
        node[3] = cD * cP * cP * (LXY + 3.0 * X * Y * ir3 * ir * ir);
        return;
    }
    if (X == 0.0 && Y == 0.0) {
        node[0] = node[1] = node[2] = node[3] = 0.0; /* L + e^{-Y} Lambda -> 0 with its derivatives */
        return;
    }
    double rho = fhypot(X, Y), LY = -L - 1.0 / rho, LXY = -LX + X / (rho * rho * rho);
    double M, MX, MY, MXY;
    lambda_part(g->deep, X, Y, &M, &MX, &MY, &MXY);
    node[0] = cD * (L + M);
    node[1] = cD * cP * (LX + MX);
    node[2] = cD * cP * (LY + MY);
    node[3] = cD * cP * cP * (LXY + MXY);
}

/* Node i of a far-table grid lies inside the near box x < edge in this direction (its nodes there are
 * used by no cell outside the box: the box's edges lie on nodes of the far grid that serves beyond
 * them, the corner table's or, without one, tL's, both of spacing dA; build_tables). Decided with a
 * tolerance of 1e-9 of the edge, not by x_i < edge: the edge (a whole number of fine cells) and the
 * node on it (lo + i (hi - lo) / n) are computed differently and can differ by an ulp, and a node on
 * the edge taken for an inside one would be left unfilled (G wrong by up to 90 % across the first
 * cell beyond the edge; tests/test_green_eval.c scans such edges). */
static inline int in_near_box(const gf_green_grid *gr, int i, double edge)
{
    return gr->x[i] < edge * (1.0 - 1e-9);
}

/* Fill the L table: for columns X >= L_MARCH_X by marching the exact relation (e^{Y} L)_Y = -e^{Y}/rho
 * in Y (L(X, Y') = e^{-(Y'-Y)} L(X, Y) - int_Y^{Y'} e^{-(Y'-u)} / sqrt(X^2 + u^2) du, by 16-point
 * Gauss-Legendre on pieces of length <= 1), closer to the axis by direct evaluation. */
static int fill_l_table(gf_green *g, gf_green_table *t, int near, gf_error *err)
{
    int nx = t->gx.n, ny = t->gy.n;
    double cP = g->cP;
    /* columns X < L_MARCH_X node by node; the others march in Y, all of them row by row (the Gauss points
     * u and the weights e^{u - Y} of a row serve every column) */
    double *Lc = malloc((size_t)nx * sizeof *Lc), *LXc = malloc((size_t)nx * sizeof *LXc);
    int cap = 4 * GL_N;
    double *uu = malloc((size_t)cap * sizeof *uu), *ee = malloc((size_t)cap * sizeof *ee);
    if (!Lc || !LXc || !uu || !ee) {
        free(Lc), free(LXc), free(uu), free(ee);
        return GF_ERROR(err, GF_ENOMEM, "green: work arrays of the L table (%d columns)", nx);
    }
    for (int b = 0; b < ny; b++) {
        double Y = cP * t->gy.x[b], Y0 = b ? cP * t->gy.x[b - 1] : 0.0, hw = 0.0, eD = 0.0;
        int np = 0;
        if (b > 0) {
            np = (int)ceil(Y - Y0);
            if (np < 1) np = 1;
            hw = 0.5 * (Y - Y0) / np;
            eD = exp(-(Y - Y0));
            if (np * GL_N > cap) {
                cap = np * GL_N;
                double *nu = realloc(uu, (size_t)cap * sizeof *uu);
                if (nu) uu = nu;
                double *ne = nu ? realloc(ee, (size_t)cap * sizeof *ee) : NULL;
                if (ne) ee = ne;
                if (!nu || !ne) {
                    free(Lc), free(LXc), free(uu), free(ee);
                    return GF_ERROR(err, GF_ENOMEM, "green: %d Gauss points of the L table", cap);
                }
            }
            for (int p = 0; p < np; p++) {
                double c = Y0 + (2 * p + 1) * hw;
                for (int i = 0; i < GL_N; i++) {
                    double u = c + hw * g->gl_x[i];
                    uu[p * GL_N + i] = u;
                    ee[p * GL_N + i] = exp(u - Y) * g->gl_w[i];
                }
            }
        }
        for (int a = 0; a < nx; a++) {
            double X = cP * t->gx.x[a], X2 = X * X, L = 0.0, LX = 0.0, *node = t->v + ((size_t)a * ny + b) * 4 * t->ncomp;
            /* far table: nodes inside the near box are never used by a cell outside it */
            int unused = !near && in_near_box(&t->gx, a, g->RN) && in_near_box(&t->gy, b, g->tN_);
            if (X < L_MARCH_X || b == 0) {
                if (unused && X < L_MARCH_X) continue; /* (a marching column still needs its start at Y = 0) */
                if (!(X == 0.0 && Y == 0.0)) {
                    double LY;
                    gf_green_deep_L(X, Y, &L, &LX, &LY);
                }
            } else {
                double sL = 0.0, sX = 0.0;
                for (int k = 0; k < np * GL_N; k++) {
                    double u = uu[k], q = X2 + u * u, iq = 1.0 / sqrt(q), e = ee[k] * iq;
                    sL += e;
                    sX += e / q;
                }
                L = eD * Lc[a] - hw * sL;
                LX = eD * LXc[a] + hw * X * sX;
            }
            Lc[a] = L;
            LXc[a] = LX;
            if (!unused) l_node(g, X, Y, L, LX, near, node);
        }
    }
    free(Lc), free(LXc), free(uu), free(ee);
    /* deep water: the imaginary part -2 pi i K e^{-K t} J0(K R) too (finite depth: the propagating
     * term is evaluated analytically, see prop_term) */
    if (g->kind != KIND_FINITE || !g->deep) return GF_OK;
    double k0 = g->k0;
    for (int a = 0; a < nx; a++) {
        double R = t->gx.x[a], J0 = j0(k0 * R), J1 = j1(k0 * R);
        for (int b = 0; b < ny; b++) {
            double tt = t->gy.x[b], P, Ps;
            if (g->deep) {
                P = g->K * exp(-g->K * tt);
                Ps = g->K * P; /* d/ds with s = -t */
            } else {
                prop_P(g, 2.0 * g->h - tt, &P, &Ps);
            }
            double *node = t->v + ((size_t)a * ny + b) * 8 + 4;
            node[0] = -2.0 * M_PI * P * J0;
            node[1] = 2.0 * M_PI * P * k0 * J1;
            node[2] = 2.0 * M_PI * Ps * J0;
            node[3] = -2.0 * M_PI * Ps * k0 * J1;
        }
    }
    return GF_OK;
}


/* K = 0 and K = inf: the nearest singularities of S(R, t) and F(R, s) are images of the source
 * (the integrands' q = -1/(1 + e^{-2kh}) or 1/(1 - e^{-2kh}) expanded in e^{-2kh}): in S at t = 4h
 * (coefficient c) and t = -2h (+1); in F at s = 2h and s = -2h (c each); c = -1 (K = inf), +1 (K = 0).
 * Short waves (K h > GF_TWO_POLE_KH) take the K = inf images: where they matter (a distance of h or more from
 * the free surface) q differs from its K = inf value by O(k/K), so the remainder is still smoother.
 * They are taken out of the table nodes and added back analytically, so the tables hold smoother
 * remainders (nearest singularity 3h away instead of h). Adds (or, with sgn = -1, removes)
 * sum coef / sqrt(R^2 + a^2), a = a0 + sigma y, with d/dR, d/dy and d2/dRdy. */
typedef struct limit_image { double coef, a0, sigma; } limit_image;

static int limit_images(const gf_green *g, int which, limit_image *im)
{
    if (g->deep) return 0;
    /* 0 < K < inf: S keeps its images (2h and more from its domain: smooth enough for its grid, and one
     * pair of square roots fewer per evaluation) */
    if (which == 0 && g->kind == KIND_FINITE) return 0;
    double c = g->kind == KIND_ZERO || (g->kind == KIND_FINITE && g->two_pole) ? 1.0 : -1.0, h = g->h;
    if (which == 0) { /* S(R, t) */
        im[0] = (limit_image){c, 4.0 * h, -1.0};
        im[1] = (limit_image){1.0, 2.0 * h, 1.0};
    } else { /* F(R, s) */
        im[0] = (limit_image){c, 2.0 * h, -1.0};
        im[1] = (limit_image){c, 2.0 * h, 1.0};
        /* 0 < K < inf: the image at s = -2h (2h from the domain) stays in the table too */
        if (g->kind == KIND_FINITE) return 1;
    }
    return 2;
}

static inline void images_add(const limit_image *im, int n, double R, double y, double *f, double *fR, double *fy,
                              double *fRy)
{
    for (int i = 0; i < n; i++) {
        double a = im[i].a0 + im[i].sigma * y, q = 1.0 / (R * R + a * a), ir = sqrt(q), ir3 = ir * q, c = im[i].coef;
        *f += c * ir;
        *fR -= c * R * ir3;
        *fy -= c * im[i].sigma * a * ir3;
        if (fRy) *fRy += c * 3.0 * im[i].sigma * R * a * ir3 * q;
    }
}

/* Take the images of limit_images(g, which) out of the node values of a one-component table t
 * (S for which = 0, F for 1), so that it holds the smoother remainder. */
static void images_remove(const gf_green *g, int which, gf_green_table *t)
{
    limit_image im[2];
    const int ni = limit_images(g, which, im), nx = t->gx.n, ny = t->gy.n;
    for (int a = 0; a < nx && ni; a++)
        for (int b = 0; b < ny; b++) {
            double *v = t->v + ((size_t)a * ny + b) * 4, f = 0, fR = 0, fy = 0, fRy = 0;
            images_add(im, ni, t->gx.x[a], t->gy.x[b], &f, &fR, &fy, &fRy);
            v[0] -= f;
            v[1] -= fR;
            v[2] -= fy;
            v[3] -= fRy;
        }
}

/* S(R, t) and F(R, s) at the table nodes from the k rule, as matrix products over the nodes:
 * value J0(kR), R-derivative -k J1(kR); s-derivatives from the s-derivatives of the integrands. */
static int fill_k_tables(gf_green *g, gf_error *err)
{
    double h = g->h, K = g->K;
    int nk = g->nk;
    gf_green_table *tS = &g->tS, *tF = &g->tF;
    int nr = tS->gx.n, nt = tS->gy.n, ns = tF->gy.n;
    double *J = gf_green_big_calloc((size_t)nr * nk, sizeof *J, err), *JR = gf_green_big_calloc((size_t)nr * nk, sizeof *JR, err);
    double *C1 = gf_green_big_calloc((size_t)nk * nt * 2, sizeof *C1, err), *C2 = gf_green_big_calloc((size_t)nk * ns * 2, sizeof *C2, err);
    if (!J || !JR || !C1 || !C2) {
        free(J);
        free(JR);
        free(C1);
        free(C2);
        return err->code;
    }
    for (int a = 0; a < nr; a++)
        for (int i = 0; i < nk; i++) {
            double k = g->kq[i], R = tS->gx.x[a];
            J[(size_t)a * nk + i] = j0(k * R);
            JR[(size_t)a * nk + i] = -k * j1(k * R);
        }
    for (int i = 0; i < nk; i++) {
        double k = g->kq[i], w = g->wq[i], E = exp(-2.0 * k * h), q = 0.0;
        unsigned char m = g->mq[i];
        if (m & MASK_F) {
            if (g->kind == KIND_FINITE) q = (k + K) / ((k - K) - (k + K) * E);
            else if (g->kind == KIND_INF) q = -1.0 / (1.0 + E);
            else q = 1.0 / (-expm1(-2.0 * k * h));
        }
        double d = 0.0;
        if (m & MASK_D) {
            if (g->kind == KIND_FINITE) d = (k + K) / (k - g->cP);
            else d = g->kind == KIND_INF ? -1.0 : 1.0;
        }
        /* S(t): s1 = 2h - t; integrand q (e^{-kt} + e^{-k(4h - t)}) - d e^{-kt}; d/dt */
        for (int b = 0; b < nt; b++) {
            double tt = tS->gy.x[b], ep = exp(-k * tt), em = exp(-k * (4.0 * h - tt));
            C1[((size_t)i * nt + b) * 2] = w * (q * (ep + em) - d * ep);
            C1[((size_t)i * nt + b) * 2 + 1] = w * k * (q * (-ep + em) + d * ep);
        }
        /* F(s): q (e^{k(s-2h)} + e^{-k(s+2h)}), d/ds */
        for (int b = 0; b < ns; b++) {
            double ss = tF->gy.x[b], ep = exp(k * (ss - 2.0 * h)), em = exp(-k * (ss + 2.0 * h));
            C2[((size_t)i * ns + b) * 2] = w * q * (ep + em);
            C2[((size_t)i * ns + b) * 2 + 1] = w * q * k * (ep - em);
        }
    }
    /* products node[a][b] = sum_i {J, JR}[a][i] C[i][b], one matrix product O = A B with the rows
     * of A the pairs (J, JR) of the R nodes and the columns of B the (value, t-derivative) pairs of
     * the S nodes, then those of the F nodes. Register-blocked (4 rows x 4 columns, B packed in
     * column quads, the sum over i in chunks that stay in cache), but every output is still one sum
     * over i in increasing order by one thread (not BLAS, whose results change with its thread
     * count): the same numbers with any number of threads. */
    int ncol = 2 * nt + 2 * ns, nq = (ncol + 3) / 4, nab = (nr + 1) / 2;
    double *Bq = gf_green_big_calloc((size_t)nq * nk * 4, sizeof *Bq, err);
    double *Aq = gf_green_big_calloc((size_t)nab * nk * 4, sizeof *Aq, err);
    if (!Bq || !Aq) {
        free(Bq);
        free(Aq);
        free(J);
        free(JR);
        free(C1);
        free(C2);
        return err->code;
    }
    for (int i = 0; i < nk; i++)
        for (int c = 0; c < ncol; c++)
            Bq[((size_t)(c / 4) * nk + i) * 4 + c % 4] = c < 2 * nt ? C1[(size_t)i * nt * 2 + c] : C2[(size_t)i * ns * 2 + c - 2 * nt];
    for (int a = 0; a < nr; a++)
        for (int i = 0; i < nk; i++) {
            double *q = Aq + ((size_t)(a / 2) * nk + i) * 4 + 2 * (a % 2);
            q[0] = J[(size_t)a * nk + i];
            q[1] = JR[(size_t)a * nk + i];
        }
    enum { ICHUNK = 64 };
#pragma omp parallel for schedule(static)
    for (int ab = 0; ab < nab; ab++) {
        /* rows J_a, JR_a, J_a+1, JR_a+1 of O for this pair of R nodes */
        double *O = calloc((size_t)nq * 16, sizeof *O);
        if (!O) continue; /* (reported below: the table stays incomplete and the set-up fails) */
        const double *A = Aq + (size_t)ab * nk * 4;
        for (int i0 = 0; i0 < nk; i0 += ICHUNK) {
            int i1 = i0 + ICHUNK < nk ? i0 + ICHUNK : nk;
            for (int q = 0; q < nq; q++) {
                const double *B = Bq + (size_t)q * nk * 4;
                double *o = O + (size_t)q * 16;
                /* 8 two-wide accumulators: row r, columns (0, 1) and (2, 3) */
                gf_v2d c00, c01, c10, c11, c20, c21, c30, c31;
                memcpy(&c00, o + 0, 16), memcpy(&c01, o + 2, 16), memcpy(&c10, o + 4, 16), memcpy(&c11, o + 6, 16);
                memcpy(&c20, o + 8, 16), memcpy(&c21, o + 10, 16), memcpy(&c30, o + 12, 16), memcpy(&c31, o + 14, 16);
                for (int i = i0; i < i1; i++) {
                    const double *ai = A + 4 * i, *bi = B + 4 * i;
                    gf_v2d b0, b1;
                    memcpy(&b0, bi, 16);
                    memcpy(&b1, bi + 2, 16);
                    gf_v2d a0 = {ai[0], ai[0]}, a1 = {ai[1], ai[1]}, a2 = {ai[2], ai[2]}, a3 = {ai[3], ai[3]};
                    c00 += a0 * b0, c01 += a0 * b1, c10 += a1 * b0, c11 += a1 * b1;
                    c20 += a2 * b0, c21 += a2 * b1, c30 += a3 * b0, c31 += a3 * b1;
                }
                memcpy(o + 0, &c00, 16), memcpy(o + 2, &c01, 16), memcpy(o + 4, &c10, 16), memcpy(o + 6, &c11, 16);
                memcpy(o + 8, &c20, 16), memcpy(o + 10, &c21, 16), memcpy(o + 12, &c30, 16), memcpy(o + 14, &c31, 16);
            }
        }
        for (int p = 0; p < 2 && 2 * ab + p < nr; p++) {
            int a = 2 * ab + p;
            double *nS = tS->v + (size_t)a * nt * 4, *nF = tF->v + (size_t)a * ns * 4;
            for (int c = 0; c < ncol; c++) {
                const double *o = O + (size_t)(c / 4) * 16 + c % 4;
                double vj = o[4 * (2 * p)], vjr = o[4 * (2 * p + 1)]; /* (J, JR) row times column c */
                double *node = c < 2 * nt ? nS + 4 * (c / 2) : nF + 4 * ((c - 2 * nt) / 2);
                /* column 2b: value (entries f, f_R), 2b + 1: t-derivative (f_t, f_Rt) */
                node[2 * (c % 2)] = vj;
                node[2 * (c % 2) + 1] = vjr;
            }
        }
        free(O);
    }
    free(Aq);
    free(Bq);
    free(J);
    free(JR);
    free(C1);
    free(C2);
    /* K = 0, inf: the nearest images out of the nodes (see limit_images) */
    images_remove(g, 0, tS);
    images_remove(g, 1, tF);
    return GF_OK;
}

/* The regularised Y0 of the propagating mode's real part (the oscillation taken out of the L tables,
 * see add_propagating_real): Yt(x) = Y0(x) - (1 - S(x)) E(x), E(x) = (2/pi)(ln(x/2) + gamma) J0(x) the
 * logarithmic part of Y0 (Abramowitz & Stegun 9.1.13), S the C4 smooth step from 0 at x = YT_A to 1 at
 * x = YT_B, S(u) = u^5 (126 - 420 u + 540 u^2 - 315 u^3 + 70 u^4) (S' = 630 u^4 (1-u)^4: derivatives
 * 1 to 4 vanish at both ends). So Yt = Y0 exactly for x >= YT_B, and below YT_A it is the regular part
 * Y0 - E = (2/pi) sum_{m>=1} (-1)^{m+1} H_m (x^2/4)^m / (m!)^2 (A&S 9.1.13, H_m harmonic numbers), an
 * entire function of x^2. Outputs Yt, Yt', Yt''. */
/* YT_A: the regular series (12 terms of (x^2/4)^m / (m!)^2) is exact to rounding below x = 0.5;
 * YT_B: the smooth step spans 6 rad, about one wavelength of Y0, so that Yt's derivatives stay of the
 * size of Y0's and the far L table needs no finer grid than the wavelength's beyond it. */
#define YT_A 0.5
#define YT_B 6.5
static void bessel_ytilde(double x, double *Y, double *Yp, double *Ypp)
{
    if (x < YT_A) {
        /* the regular series: term_m = c_m q^m, q = x^2/4; d/dx q^m = m q^{m-1} x/2, d2/dx2 = m (m - 1/2) q^{m-1} */
        double q = 0.25 * x * x, qm1 = 1.0, H = 0.0, fact2 = 1.0, y = 0.0, yp = 0.0, ypp = 0.0;
        for (int m = 1; m <= 12; m++) {
            H += 1.0 / m;
            fact2 *= (double)m * m;
            double c = (m % 2 ? 1.0 : -1.0) * H / fact2;
            y += c * qm1 * q;
            yp += c * m * qm1 * 0.5 * x;
            ypp += c * m * (m - 0.5) * qm1;
            qm1 *= q;
        }
        *Y = M_2_PI * y;
        *Yp = M_2_PI * yp;
        *Ypp = M_2_PI * ypp;
        return;
    }
    double J0 = j0(x), J1 = j1(x), Y0 = y0(x), Y1 = y1(x);
    double Y0p = -Y1, Y0pp = -Y0 + Y1 / x; /* Bessel's equation: y'' = -y - y'/x */
    *Y = Y0;
    *Yp = Y0p;
    *Ypp = Y0pp;
    if (x >= YT_B) return;
    double w = YT_B - YT_A, u = (x - YT_A) / w, u4 = u * u * u * u, v = 1.0 - u, v3 = v * v * v, v4 = v3 * v;
    double S = u4 * u * (126.0 - 420.0 * u + 540.0 * u * u - 315.0 * u * u * u + 70.0 * u4);
    double Sp = 630.0 * u4 * v4 / w, Spp = 2520.0 * u * u * u * v3 * (1.0 - 2.0 * u) / (w * w);
    double lg = M_2_PI * (log(0.5 * x) + GF_EULER_GAMMA), J0p = -J1, J0pp = -J0 + J1 / x;
    double E = lg * J0, Ep = M_2_PI * J0 / x + lg * J0p, Epp = -M_2_PI * J0 / (x * x) + 2.0 * M_2_PI * J0p / x + lg * J0pp;
    double om = 1.0 - S; /* (1 - S)' = -S' */
    *Y = Y0 - om * E;
    *Yp = Y0p + Sp * E - om * Ep;
    *Ypp = Y0pp + Spp * E + 2.0 * Sp * Ep - om * Epp;
}

/* J0(x), J1(x) and the regularised Yt(x), Yt'(x) on x in [0, min(k0 R_tab, BESSEL_TABLE_X)] with spacing 0.02 for
 * the propagating term: each by cubic Hermite interpolation of its value and exact derivative (error
 * 0.02^4/384 max|f''''|, below 1e-9); J0' = -J1 is then the interpolated J1, as accurate as the values.
 * One node is one 64-byte line: J0, J1, J0', J1', Yt, Yt', Yt', Yt''. */
static int build_bessel_j(gf_green *g, gf_error *err)
{
    double xmax = fmin(g->k0 * g->R_tab, BESSEL_TABLE_X);
    int n = (int)ceil(xmax / 0.02) + 2;
    g->jtab = aligned_alloc(64, (size_t)n * 8 * sizeof *g->jtab);
    if (!g->jtab) return GF_ERROR(err, GF_ENOMEM, "green: Bessel table of %d nodes", n);
    g->jn = n;
    g->jinv = 50.0;
    g->jh = 0.02;
    for (int i = 0; i < n; i++) {
        double x = 0.02 * i, J0 = j0(x), J1 = j1(x), Y, Yp, Ypp, *node = g->jtab + 8 * i;
        bessel_ytilde(x, &Y, &Yp, &Ypp);
        node[0] = J0;
        node[1] = J1;
        node[2] = -J1;
        node[3] = x > 0.0 ? J0 - J1 / x : 0.5;
        node[4] = Y;
        node[5] = Yp;
        node[6] = Yp;
        node[7] = Ypp;
    }
    return GF_OK;
}

/* J0, J1 and (Yv may be NULL) Yt, Yt' at x >= 0 */
static inline void bessel_jy(const gf_green *g, double x, double *J0, double *J1, double *Yv, double *Ypv)
{
    double p = x * g->jinv;
    if (!(p < g->jn - 1)) { /* beyond the table (and before any int conversion could overflow) */
        *J0 = j0(x);
        *J1 = j1(x);
        if (Yv) { /* x > YT_B here: Yt = Y0 */
            *Yv = y0(x);
            *Ypv = -y1(x);
        }
        return;
    }
    int i = (int)p;
    double u = p - i, u2 = u * u, u3 = u2 * u, hx = g->jh;
    double h0 = 2 * u3 - 3 * u2 + 1, h1 = 1 - h0, g0 = (u3 - 2 * u2 + u) * hx, g1 = (u3 - u2) * hx;
    /* (J0, J1) and (Yt, Yt') in two lanes each (a node is J0, J1, J0', J1', Yt, Yt', Yt', Yt'') */
    const double *a = g->jtab + 8 * i, *b = a + 8;
    gf_green_v2d va, vda, vb, vdb;
    memcpy(&va, a, 16), memcpy(&vda, a + 2, 16), memcpy(&vb, b, 16), memcpy(&vdb, b + 2, 16);
    gf_green_v2d J = h0 * va + g0 * vda + h1 * vb + g1 * vdb;
    *J0 = J[0], *J1 = J[1];
    if (Yv) {
        memcpy(&va, a + 4, 16), memcpy(&vda, a + 6, 16), memcpy(&vb, b + 4, 16), memcpy(&vdb, b + 6, 16);
        gf_green_v2d Y = h0 * va + g0 * vda + h1 * vb + g1 * vdb;
        *Yv = Y[0], *Ypv = Y[1];
    }
}

/* The propagating term of finite depth, -2 pi i C0 cosh k0(z+h) cosh k0(zeta+h) J0(k0 R), evaluated
 * exactly (not tabulated: its gradient then vanishes on the bed exactly and is as accurate as J0, J1):
 * imaginary parts of the term, of d/dR and of d/dz. Overflow-free scaled form
 * C0 cosh a cosh b = k0^2 e^{k0 (z+zeta)} (1 + e^{-2a})(1 + e^{-2b}) / pden. */
/* C0 cosh k0(z+h) cosh k0(zeta+h) = A(z) A(zeta) with A(z) = k0 e^{k0 z} (1 + e^{-2 k0 (z+h)}) / sqrt(pden),
 * and its z-derivative k0 B(z) A(zeta), B(z) = k0 e^{k0 z} (1 - e^{-2 k0 (z+h)}) / sqrt(pden); A' = k0 B and
 * B' = k0 A, so cubic Hermite interpolation of both from their nodes needs no other data. Spacing
 * 0.005 / k0: error (k0 dz)^4 / 384 < 2e-12 relative. Only for k0 h <= DEPTH_TABLE_KH. */
static int build_depth_factors(gf_green *g, gf_error *err)
{
    double k0 = g->k0, h = g->h;
    if (!(k0 * h <= DEPTH_TABLE_KH)) return GF_OK;
    int n = (int)ceil(k0 * h / 0.005 - 1e-9);
    if (n < 64) n = 64;
    g->ptab = gf_malloc((size_t)(n + 1) * 2, sizeof *g->ptab, err);
    if (!g->ptab) return err->code;
    double sq = 1.0 / sqrt(g->pden);
    for (int i = 0; i <= n; i++) {
        double z = -h + h * i / n, e = exp(k0 * z), m = exp(-2.0 * k0 * (z + h));
        g->ptab[2 * i] = k0 * e * (1.0 + m) * sq;
        g->ptab[2 * i + 1] = k0 * e * (1.0 - m) * sq;
    }
    g->pn = n + 1;
    g->pinv = n / h;
    g->phk = k0 * h / n;
    return GF_OK;
}

/* A and B at z (lane 0) and zeta (lane 1) from the table (both in [-h, 0]): cubic Hermite in both
 * lanes at once, the same operations as one lane at a time */
static inline void depth_factors2(const gf_green *g, double z, double zeta, double *Az, double *Bz, double *Aq, double *Bq)
{
    gf_green_v2d p = ((gf_green_v2d){z, zeta} + g->h) * g->pinv;
    int iz = p[0] > 0.0 ? (int)p[0] : 0, iq = p[1] > 0.0 ? (int)p[1] : 0;
    if (iz > g->pn - 2) iz = g->pn - 2;
    if (iq > g->pn - 2) iq = g->pn - 2;
    /* derivative data scaled to the cell: k0 dz */
    gf_green_v2d u = p - (gf_green_v2d){(double)iz, (double)iq}, u2 = u * u, hk = {g->phk, g->phk}, one = {1.0, 1.0};
    gf_green_v2d h1 = u2 * (3.0 - 2.0 * u), g0 = u * (one - u) * (one - u) * hk, g1 = u2 * (u - one) * hk;
    const double *a = g->ptab + 2 * iz, *b = a + 2, *c = g->ptab + 2 * iq, *d = c + 2;
    gf_green_v2d a0 = {a[0], c[0]}, a1 = {a[1], c[1]}, b0 = {b[0], d[0]}, b1 = {b[1], d[1]};
    gf_green_v2d A = a0 + h1 * (b0 - a0) + g0 * a1 + g1 * b1, B = a1 + h1 * (b1 - a1) + g0 * a0 + g1 * b0;
    *Az = A[0], *Aq = A[1], *Bz = B[0], *Bq = B[1];
}

/* The propagating mode at (R, z, zeta). wi[0..3]: the imaginary parts of -2 pi i C0 cosh k0(z+h)
 * cosh k0(zeta+h) J0(k0 R) and of its R-, z- and zeta-derivatives. With ysub, wr[0..3] the same for the
 * real part -2 pi P(s1) Yt(k0 R) that add_propagating_real took out of the L tables (P(s) = C0 cosh(k0 s)/2,
 * s1 = z + zeta + 2h; C0 cosh a cosh b = P(s1) + P(s2), and with A, B of build_depth_factors
 * P(s1) = (A(z) A(zeta) + B(z) B(zeta))/2, dP(s1)/ds1 = k0 (B(z) A(zeta) + A(z) B(zeta))/2). */
static inline void prop_term(const gf_green *g, double R, double z, double zeta, int ysub, double *wi, double *wr)
{
    double k0 = g->k0, h = g->h, cc, cz, cq, P1, P1s, J0, J1, Yt = 0.0, Ytp = 0.0;
    bessel_jy(g, k0 * R, &J0, &J1, ysub ? &Yt : NULL, &Ytp);
    if (g->ptab) {
        double Az, Bz, Aq, Bq;
        depth_factors2(g, z, zeta, &Az, &Bz, &Aq, &Bq);
        cc = Az * Aq;
        cz = k0 * Bz * Aq;
        cq = k0 * Az * Bq;
        P1 = 0.5 * (cc + Bz * Bq);
        P1s = 0.5 * (cz + cq);
    } else {
        double E, ea, eb;
        if (k0 * h < DEPTH_TWO_EXP_KH) {
            /* two exponentials: e^{-2 k0 (z+h)} = e^{-2 k0 h} e^{-2 k0 z} (no underflow of E^2 >= e^{-4 k0 h}) */
            double ez = exp(k0 * z), ezeta = exp(k0 * zeta);
            E = ez * ezeta;
            double q = g->e2h / (E * E);
            ea = q * ezeta * ezeta;
            eb = q * ez * ez;
        } else {
            E = exp(k0 * (z + zeta));
            ea = exp(-2.0 * k0 * (z + h));
            eb = exp(-2.0 * k0 * (zeta + h));
        }
        /* C0 cosh a cosh b = F (1 + ea)(1 + eb), F = k0^2 e^{k0 (z+zeta)} / pden, ea = e^{-2a}, eb = e^{-2b};
         * P(s1) = F (1 + ea eb) */
        double F = k0 * k0 * E / g->pden;
        cc = F * (1.0 + ea) * (1.0 + eb);
        cz = k0 * F * (1.0 - ea) * (1.0 + eb);
        cq = k0 * F * (1.0 + ea) * (1.0 - eb);
        P1 = F * (1.0 + ea * eb);
        P1s = k0 * F * (1.0 - ea * eb);
    }
    wi[0] = -2.0 * M_PI * cc * J0;
    wi[1] = 2.0 * M_PI * cc * k0 * J1;
    wi[2] = -2.0 * M_PI * cz * J0;
    wi[3] = -2.0 * M_PI * cq * J0;
    if (ysub) {
        wr[0] = -2.0 * M_PI * P1 * Yt;
        wr[1] = -2.0 * M_PI * P1 * k0 * Ytp;
        wr[2] = wr[3] = -2.0 * M_PI * P1s * Yt;
    }
}

/* The oscillating real part of the propagating mode of F(R, s1), -2 pi P(s1) Y0(k0 R) (John's 1950
 * series: F(R, s) minus its image terms is -2 pi P(s) Y0(k0 R) plus evanescent modes K0(k_n R)), taken
 * out of the nodes of an L table (which holds S + L: F(R, s1) with the free-surface image and L's
 * logarithm removed), with Y0 replaced by the regular Yt of bessel_ytilde (= Y0 for k0 R >= YT_B).
 * What remains (evanescent modes, the smooth parts of L, and Y0 - Yt below k0 R = YT_B) varies on the
 * scales of h, of the distance to the free-surface image and (below YT_B / k0 only) of the wavelength,
 * so beyond the corner box the far table needs no wavelength-fine grid; finite_tables adds it back. */
static void add_propagating_real(const gf_green *g, gf_green_table *t)
{
    int nx = t->gx.n, ny = t->gy.n;
    double k0 = g->k0, h = g->h;
    for (int a = 0; a < nx; a++) {
        double Yt, Ytp, Ytpp;
        bessel_ytilde(k0 * t->gx.x[a], &Yt, &Ytp, &Ytpp);
        for (int b = 0; b < ny; b++) {
            double P, Ps, *node = t->v + ((size_t)a * ny + b) * 4;
            prop_P(g, 2.0 * h - t->gy.x[b], &P, &Ps); /* d/dt = -d/ds1 */
            node[0] += 2.0 * M_PI * P * Yt;
            node[1] += 2.0 * M_PI * P * k0 * Ytp;
            node[2] -= 2.0 * M_PI * Ps * Yt;
            node[3] -= 2.0 * M_PI * Ps * k0 * Ytp;
        }
    }
}

#define TABLE_MAX_NODES 800000

/* A piecewise uniform grid: spacing d1 on [lo, x1], d2 on [x1, hi] (the caller makes both pieces
 * whole numbers of cells; nodes are lo + i d1 and x1 + j d2, not accumulated sums). */
static int grid_pw(gf_green_grid *gr, double lo, double x1, double d1, double hi, double d2, gf_error *err)
{
    /* counted in floating point first: extreme K h asks for more nodes than an int holds */
    double c1 = round((x1 - lo) / d1), c2 = x1 < hi ? round((hi - x1) / d2) : 0.0;
    if (!(c1 + c2 < TABLE_MAX_NODES)) return -1; /* beyond the set-up budget: direct evaluation */
    int n1 = (int)c1, n2 = (int)c2;
    if (n1 < 1) n1 = 1;
    double *x = malloc((size_t)(n1 + n2 + 1) * sizeof *x);
    if (!x) return GF_ERROR(err, GF_ENOMEM, "green: grid of %d nodes", n1 + n2 + 1);
    for (int i = 0; i < n1; i++) x[i] = lo + i * ((x1 - lo) / n1);
    for (int j = 0; j < n2; j++) x[n1 + j] = x1 + j * ((hi - x1) / n2);
    x[n1 + n2] = hi;
    return gf_green_grid_from_nodes(gr, x, n1 + n2 + 1, err);
}

/* A grid refining the uniform grid of spacing dS on [lo, hi] (hi - lo a whole number of dS): each
 * dS cell is split into ceil(dS / d) equal cells, d = dfine below lo + xfine and above it
 * min(dcoarse, dfine + growth (x - lo - xfine)) at the cell's start (x in m, growth in m per m). */
static int grid_nested(gf_green_grid *gr, double lo, double hi, double dS, double dfine, double xfine, double growth,
                       double dcoarse, gf_error *err)
{
    double ncd = round((hi - lo) / dS), capd = 0.0;
    if (!(ncd < TABLE_MAX_NODES)) return -1; /* beyond the set-up budget: direct evaluation */
    int nc = (int)ncd, n = 0, cap = 0;
    if (nc < 1) nc = 1;
    for (int j = 0; j < nc && capd < TABLE_MAX_NODES; j++) {
        double p = lo + j * dS, d = p - lo < xfine ? dfine : fmin(dcoarse, dfine + growth * (p - lo - xfine));
        capd += ceil(dS / d - 1e-9);
    }
    if (!(capd < TABLE_MAX_NODES)) return -1;
    cap = (int)capd;
    double *x = malloc((size_t)(cap + 1) * sizeof *x);
    if (!x) return GF_ERROR(err, GF_ENOMEM, "green: grid of %d nodes", cap + 1);
    for (int j = 0; j < nc; j++) {
        double p = lo + j * dS, d = p - lo < xfine ? dfine : fmin(dcoarse, dfine + growth * (p - lo - xfine));
        int m = (int)ceil(dS / d - 1e-9);
        for (int i = 0; i < m; i++) x[n++] = p + i * (dS / m);
    }
    x[n++] = hi;
    return gf_green_grid_from_nodes(gr, x, n, err);
}

/* Decide the grids and build the tables; on a grid too large for the set-up budget, leave
 * use_tables = 0 (direct evaluation). */
static int build_tables(gf_green *g, gf_error *err)
{
    int rc;
    if (g->deep) {
        if (g->kind != KIND_FINITE) return GF_OK;
        double K = g->K, d = 0.08 / K, dn = 0.02 / K;
        /* the tables span what L's expansion does not serve cheaply, or only the caller's reach
         * (gf_green_alloc_reach): beyond it the same L is evaluated directly */
        g->R_tab = fmin(L_TABLE_X / K, g->reach_R);
        g->t_tab = fmin(GF_GREEN_L_FAR_RHO / K, g->reach_t);
        g->RN = fmin(DEEP_NEAR_RHO / K, g->R_tab);
        g->tN_ = fmin(DEEP_NEAR_RHO / K, g->t_tab);
        g->RL = g->R_tab; /* the far table is all of the table region (beyond it: gf_green_deep_L_far) */
        g->TL = g->t_tab;
        rc = gf_green_grid_build_bp(&g->tL.gx, 0.0, g->R_tab, d, 0.0, d, INFINITY, d, g->RN, TABLE_MAX_NODES, err);
        if (!rc) rc = gf_green_grid_build_bp(&g->tL.gy, 0.0, g->t_tab, d, 0.0, d, 20.0 / K, 0.25 / K, g->tN_, TABLE_MAX_NODES, err);
        if (!rc) rc = gf_green_grid_build(&g->tN.gx, 0.0, g->RN, dn, 0.0, dn, INFINITY, dn, TABLE_MAX_NODES, err);
        if (!rc) rc = gf_green_grid_build(&g->tN.gy, 0.0, g->tN_, dn, 0.0, dn, INFINITY, dn, TABLE_MAX_NODES, err);
        if (rc == -1) return GF_OK; /* too many nodes: direct evaluation */
        if (rc) return rc;
        if ((long)g->tL.gx.n * g->tL.gy.n + (long)g->tN.gx.n * g->tN.gy.n > TABLE_MAX_NODES) return GF_OK;
        if ((rc = gf_green_table_alloc(&g->tL, 2, err))) return rc;
        if ((rc = gf_green_table_alloc(&g->tN, 2, err))) return rc;
        if ((rc = fill_l_table(g, &g->tN, 1, err)) || (rc = fill_l_table(g, &g->tL, 0, err))) return rc;
        g->use_tables = 1;
        return GF_OK;
    }
    /* K = 0 and K = inf (the w = 0 and w = inf problems) use the same tables with the limits of the integrands */
    double h = g->h, k0 = g->k0, cP = g->cP, cD = g->cD;
    /* S and F: smooth on the scale of h, and of the wavelength while the poles k0, K matter */
    /* short waves: finer, for the near-bed gradients of the remainders (their images are K = inf ones
     * only to O(k/K)) */
    double dS0 = g->kind == KIND_FINITE && !g->two_pole ? h / 96.0 : h / 64.0;
    if (g->kind == KIND_FINITE && g->two_pole) dS0 = fmin(dS0, 0.08 / k0);
    /* uniform, and h a whole number of cells: every finer grid below is a refinement of this one */
    int nS = (int)ceil(h / dS0 - 1e-9);
    if (g->kind == KIND_FINITE) {
        /* the L grids below split each S cell into m1 cells of at most dfine: choose nS (at most 1.5x
         * finer than needed) so that nS m1, the L table's cells per h, is smallest */
        double dfine = fmin(h / 32.0, 0.05 / fmax(k0, cP));
        int best = nS, bestp = 0;
        for (int n = nS; n <= nS + nS / 2 && h / dfine < TABLE_MAX_NODES; n++) { /* (else: direct, below) */
            int p = n * (int)ceil(h / (n * dfine) - 1e-9);
            if (!bestp || p < bestp) {
                bestp = p;
                best = n;
            }
        }
        nS = best;
    }
    double dS = h / nS;
    /* the horizontal direction: a caller's reach below 4 h, rounded up to a whole number of h by the
     * set-up, is rounded here to a whole number of S cells instead (at least h, for John's series
     * beyond): the same nodes from 0 as the whole layer's grids. (The k rule does not change: it
     * resolves J0(kR) up to 4 h whatever R_john <= 4 h.) */
    if (isfinite(g->reach_R) && g->reach_R < g->R_john) {
        double Rc = fmax(h, ceil(g->reach_R / dS - 1e-9) * dS);
        if (Rc < g->R_john) g->R_john = g->R_tab = Rc;
    }
    double Rt = g->R_john; /* 4 h, or less for a caller's reach (a whole number of S cells) */
    g->R_tab = Rt;
    /* the depth direction: t = -(z + zeta) up to the caller's reach (the body's depths: 2 x its draft),
     * rounded up to a whole number of S cells, else the layer's 2 h; s = |z - zeta| <= t for points in
     * the layer, so F needs s <= min(h, T_tab). The nodes are those of the whole layer's grids (a whole
     * number of the same cells from 0), so the values there are the same; beyond T_tab the k rule is
     * evaluated directly (wave_part). */
    double Tt = 2.0 * h;
    if (isfinite(g->reach_t) && g->reach_t < 2.0 * h) Tt = fmin(2.0 * h, fmax(1.0, ceil(g->reach_t / dS - 1e-9)) * dS);
    double Ts = fmin(h, Tt);
    g->T_tab = Tt;
    rc = grid_pw(&g->tS.gx, 0.0, Rt, dS, Rt, dS, err);
    if (!rc) rc = grid_pw(&g->tS.gy, 0.0, Tt, dS, Tt, dS, err);
    if (!rc) rc = grid_pw(&g->tF.gx, 0.0, Rt, dS, Rt, dS, err);
    if (!rc) rc = grid_pw(&g->tF.gy, 0.0, Ts, dS, Ts, dS, err);
    if (g->kind == KIND_FINITE && !rc) {
        /* The L tables cover cP R <= L_TABLE_X and cP t <= GF_GREEN_L_FAR_RHO (short waves: a box smaller
         * than the layer);
         * beyond, L comes from its large-distance expansion (gf_green_deep_L_far). Their grids refine
         * the S grid (spacings dS / integer, box edges on S nodes), so S's interpolant is carried onto
         * them exactly and one lookup serves S and L (merge_s_into_l). */
        double dk = fmax(k0, cP), dfine = fmin(h / 32.0, 0.05 / dk);
        /* (extreme K h: more cells than the set-up budget, and than an int counts: direct evaluation) */
        if (!(dS / dfine < TABLE_MAX_NODES && dS * cP / 0.2 < TABLE_MAX_NODES)) return GF_OK;
        int m1 = (int)ceil(dS / dfine - 1e-9);
        double dA = dS / m1;
        /* The boxes and grids are decided for the whole layer (RL0, TL0, T10, R <= 4 h, t <= 2 h) and
         * then cut at a caller's reach (Rt, Tt: whole numbers of S cells), so that a reach changes
         * where the tables end, not their nodes or their form (lmid) */
        double RL0 = fmin(JOHN_R_H * h, ceil(L_TABLE_X / cP / dS - 1e-9) * dS),
               TL0 = fmin(2.0 * h, ceil(GF_GREEN_L_FAR_RHO / cP / dS - 1e-9) * dS);
        g->RL = fmin(Rt, RL0);
        g->TL = fmin(Tt, TL0);
        /* fine in t while the oscillating part e^{-cP t} matters (below e^{-10} beyond), then
         * growing slowly to min(h/32, 0.3/cP) */
        double T10 = fmin(TL0, ceil(10.0 / cP / dS - 1e-9) * dS), T1 = fmin(g->TL, T10);
        /* the near box (where L's logarithm is taken out) ends on nodes of the far grid: rho < FINITE_NEAR_RHO / cP,
         * or, for long waves where 2/cP spans the whole table, rho < rho_min, from where on the fine
         * grid dA interpolates L with its logarithm cD e^{-Y} ln rho well enough: cubic Hermite errors with
         * |(ln rho)''''| <= 6/rho^4 are cD dA^4/(64 rho^4) in value and cD dA^3/(20.8 rho^4) in
         * gradient; against |G| ~ 2/rho and |grad G| ~ 2/rho^2 these are below 1e-9 and 1e-7 for
         * rho^3 >= 7.8e6 cD dA^4 and rho^2 >= 2.4e5 cD dA^3 (and rho >= 8 dA) */
        double rho_min = fmax(8.0 * dA, fmax(cbrt(7.8e6 * cD * dA * dA * dA * dA), sqrt(2.4e5 * cD * dA * dA * dA)));
        double nbox = FINITE_NEAR_RHO / cP;
        if (nbox >= RL0 && nbox >= T10 && rho_min < nbox) {
            /* the box rho < 2/cP would be the whole table: the far table holds S + cD L itself (lmid;
             * its form L + 1/rho would be singular for cP rho << 1), and the near box shrinks to
             * rho_min. In the table cP rho <= 2 sqrt(2), where L is its logarithm plus terms smooth
             * on the scale 1/cP, so the error model above applies. */
            g->lmid = 1;
            nbox = rho_min;
        }
        double RN0 = fmin(fmax(dA, round(nbox / dA) * dA), RL0), tN0 = fmin(fmax(dA, round(nbox / dA) * dA), T10);
        g->RN = fmin(RN0, g->RL);
        g->tN_ = fmin(tN0, T1);
        double dn0 = fmin(fmin(0.02 / cP, 0.05 / k0), fmin(RN0, tN0) / 8.0);
        if (!(dA / dn0 < TABLE_MAX_NODES)) return GF_OK;
        int m2 = (int)ceil(dA / dn0 - 1e-9);
        double dn = dA / m2;
        /* far L table: the S grid (the wavelength's oscillation is taken out, add_propagating_real);
         * where the remainder still varies on the wavelength's scale (k0 R < YT_B and the smooth parts of
         * L for cP R < YT_B, while e^{-cP t} matters) the corner table on the fine grid */
        int m3 = (int)ceil(dS * cP / 0.2 - 1e-9);
        double dB = dS / m3;
        rc = grid_pw(&g->tL.gx, 0.0, g->RL, dB, g->RL, dB, err);
        if (!rc) rc = grid_pw(&g->tL.gy, 0.0, g->TL, dB, g->TL, dB, err);
        if (m1 > m3) {
            /* (only then: where the far grid is as fine as the corner's, the subtraction would only add
             * the smooth step's derivatives to what the grid interpolates) */
            g->ysub = 1;
            g->RC = fmin(g->RL, ceil(YT_B / cP / dS - 1e-9) * dS);
            g->TC = g->TL;
            if (!rc) rc = grid_pw(&g->tC.gx, 0.0, g->RC, dA, g->RC, dA, err);
            if (!rc) rc = grid_nested(&g->tC.gy, 0.0, g->TC, dS, dA, T1, 0.01, fmin(h / 32.0, 0.3 / cP), err);
        }
        if (!rc) rc = grid_pw(&g->tN.gx, 0.0, g->RN, dn, g->RN, dn, err);
        if (!rc) rc = grid_pw(&g->tN.gy, 0.0, g->tN_, dn, g->tN_, dn, err);
    }
    if (rc == -1) return GF_OK; /* a grid beyond the set-up budget: direct evaluation */
    if (rc) return rc;
    long nodes = (long)g->tS.gx.n * g->tS.gy.n + (long)g->tF.gx.n * g->tF.gy.n + (long)g->tL.gx.n * g->tL.gy.n +
                 (long)g->tN.gx.n * g->tN.gy.n + (long)g->tC.gx.n * g->tC.gy.n;
    if (nodes > TABLE_MAX_NODES) return GF_OK;
    if ((rc = gf_green_table_alloc(&g->tS, 1, err))) return rc;
    if ((rc = gf_green_table_alloc(&g->tF, 1, err))) return rc;
    if ((rc = fill_k_tables(g, err))) return rc;
    if (g->kind == KIND_FINITE) {
        if ((rc = gf_green_table_alloc(&g->tL, 1, err))) return rc;
        if ((rc = gf_green_table_alloc(&g->tN, 1, err))) return rc;
        if (g->RC > 0.0 && (rc = gf_green_table_alloc(&g->tC, 1, err))) return rc;
        if ((rc = fill_l_table(g, &g->tN, 1, err)) || (rc = fill_l_table(g, &g->tL, 0, err))) return rc;
        if (g->RC > 0.0 && (rc = fill_l_table(g, &g->tC, 0, err))) return rc;
        /* S into the L tables (their grids refine tS's, so this is exact: a bicubic Hermite
         * interpolant reproduces S's interpolant, bicubic on each finer cell) */
        if ((rc = gf_green_table_add_to(&g->tS, &g->tN, err)) || (rc = gf_green_table_add_to(&g->tS, &g->tL, err))) return rc;
        if (g->RC > 0.0 && (rc = gf_green_table_add_to(&g->tS, &g->tC, err))) return rc;
        if (g->ysub) {
            add_propagating_real(g, &g->tN);
            add_propagating_real(g, &g->tL);
            add_propagating_real(g, &g->tC);
        }
        if ((rc = build_bessel_j(g, err)) || (rc = build_depth_factors(g, err))) return rc;
    }
    if (g->kind == KIND_ZERO) {
        /* the R-independent regularisation of the k rule */
        g->zero_tab = g->zero_const;
        for (int i = 0; i < g->nk; i++) g->zero_tab -= g->wq[i] * 2.0 * exp(-g->kq[i] * h) / (g->kq[i] * h);
    }
    g->use_tables = 1;
    return GF_OK;
}

/* wave part from the tables (R <= R_tab); t = -(z+zeta), s2 = z - zeta */

static void wave_tables(const gf_green *g, double R, double t, double complex *W, double complex *WR,
                        double complex *Wz)
{
    /* deep water (finite depth: finite_tables): the near or the far L table, or L's expansion beyond */
    double wr = 0.0, wi = 0.0, wRr = 0.0, wRi = 0.0, wtr = 0.0, wti = 0.0, cP = g->cP, cD = g->cD;
    gf_green_cell cL;
    if (R < g->RN && t < g->tN_) {
        double M, MX, MY;
        gf_green_locate_inline(&g->tN, R, t, &cL);
        gf_green_cell_eval_k(&cL, 0, &wr, &wRr, &wtr);
        gf_green_cell_eval_k(&cL, 1, &wi, &wRi, &wti);
        lambda_part(g->deep, cP * R, cP * t, &M, &MX, &MY, NULL);
        wr -= cD * M;
        wRr -= cD * cP * MX;
        wtr -= cD * cP * MY;
    } else {
        gf_green_locate_inline(&g->tL, R, t, &cL);
        gf_green_cell_eval_k(&cL, 0, &wr, &wRr, &wtr);
        gf_green_cell_eval_k(&cL, 1, &wi, &wRi, &wti);
        double r1 = fhypot(R, t), c = cD / cP, ir1 = 1.0 / r1, ir3 = ir1 * ir1 * ir1;
        wr -= c * ir1;
        wRr += c * R * ir3;
        wtr += c * t * ir3;
    }
    /* (the caller keeps R <= RL, t <= TL: the L box is the whole deep-water table region) */
    *W = CMPLX(wr, wi);
    *WR = CMPLX(wRr, wRi);
    *Wz = CMPLX(-wtr, -wti);
}

/* Finite depth from the tables (R < R_john): the wave part W(R, z, zeta) with dW/dR and dW/dz, and
 * with full = 1 the Rankine terms too (G itself). Two lookups: the (R, t) table holding S and the
 * remainder of L (or S alone beyond the L box), and the (R, s) table of F. The 1/r1 term of the far-L
 * split and the free-surface image share one square root. Returns GF_EINVAL on a Rankine singularity. */
static int finite_tables(const gf_green *g, double R, double z, double zeta, int full, double complex *W,
                         double complex *WR, double complex *Wz, double complex *Wq)
{
    double h = g->h, t = -(z + zeta), s2 = z - zeta, s = fabs(s2), sg = s2 < 0 ? -1.0 : 1.0, R2 = R * R;
    const gf_green_table *tA = &g->tS;
    int lmode = 0; /* 0: K = 0 or inf, 1: near L table, 2: far L table, 3: beyond the L box */
    if (g->kind == KIND_FINITE) {
        if (R < g->RN && t < g->tN_) {
            lmode = 1;
            tA = &g->tN;
        } else if (R < g->RC && t <= g->TC) { /* (TC = TL: the corner spans the far box's t range) */
            lmode = 2;
            tA = &g->tC;
        } else if (R <= g->RL && t <= g->TL) {
            lmode = 2;
            tA = &g->tL;
        } else {
            lmode = 3;
        }
    }
    gf_green_cell cA, cF;
    gf_green_locate_inline(tA, R, t, &cA);
    gf_green_locate_inline(&g->tF, R, s, &cF);
    /* The independent chains first in program order (the propagating mode's Bessel and depth-factor
     * lookups, the roots and L's logarithm), the bicubic interpolation after them, so that their
     * latencies overlap instead of queueing behind it (the sums below keep their order). */
    double pi[4] = {0.0, 0.0, 0.0, 0.0}, pr[4] = {0.0, 0.0, 0.0, 0.0};
    int ysub = g->ysub && lmode != 3;
    if (g->kind == KIND_FINITE) prop_term(g, R, z, zeta, ysub, pi, pr);
    double wr, wRr, wtr, fF, fFR, fFs, wzr = 0.0, wqr = 0.0;
    double c1 = full ? g->rank[1].coef : 0.0, cP = g->cP, cD = g->cD;
    if (lmode == 2 && !g->lmid) c1 -= cD / cP;
    /* r1, the distance to the free-surface image: for its term and for L's logarithm in the near box */
    /* and the distance to F's first image (limit_images), the two roots and reciprocals in two lanes */
    int need1 = c1 != 0.0 || lmode == 1, nimF = g->nimF;
    double r1 = 0.0, ir1 = 0.0, aF = nimF ? g->imF[0][1] + g->imF[0][2] * s : 0.0, irF = 0.0;
    if (need1 || nimF) {
        gf_green_v2d rr = gf_green_sqrt2((gf_green_v2d){need1 ? R2 + t * t : 1.0, nimF ? R2 + aF * aF : 1.0});
        gf_green_v2d iv = (gf_green_v2d){1.0, 1.0} / rr;
        r1 = rr[0], ir1 = iv[0], irF = iv[1];
        if (c1 != 0.0 && r1 < GF_GREEN_COINCIDENT) return GF_EINVAL;
    }
    /* the source 1/r and the bed image 1/r2 (coefficients 1), their roots and reciprocals in two lanes */
    double d2 = 2.0 * h - t;
    gf_green_v2d irr = {0.0, 0.0};
    if (full) {
        gf_green_v2d rr = gf_green_sqrt2((gf_green_v2d){R2 + s2 * s2, R2 + d2 * d2});
        if (rr[0] < GF_GREEN_COINCIDENT || rr[1] < GF_GREEN_COINCIDENT) return GF_EINVAL;
        irr = (gf_green_v2d){1.0, 1.0} / rr;
    }
    double M = 0.0, MX = 0.0, MY = 0.0;
    if (lmode == 1) lambda_part_r(g->deep, cP * R, cP * t, cP * r1, ir1 / cP, &M, &MX, &MY, NULL);
    {
        /* both lookups at once (lane 0 the (R, t) table, lane 1 F) */
        double f2[2], fR2[2], fy2[2];
        gf_green_cell_eval_pair(&cA, &cF, f2, fR2, fy2);
        wr = f2[0], wRr = fR2[0], wtr = fy2[0];
        fF = f2[1], fFR = fR2[1], fFs = fy2[1];
    }
    if (lmode == 1) {
        wr -= cD * M;
        wRr -= cD * cP * MX;
        wtr -= cD * cP * MY;
    } else if (lmode == 3) {
        /* beyond the L box (short waves; cP r1 >= GF_GREEN_L_FAR_RHO): the expansion of L */
        double L, LX, LY;
        gf_green_deep_L_far(cP * R, cP * t, &L, &LX, &LY);
        wr += cD * L;
        wRr += cD * cP * LX;
        wtr += cD * cP * LY;
    }
    /* the images taken out of the tables (limit_images) */
    for (int i = 0; i < g->nimS; i++) {
        const double *m = g->imS[i];
        double a = m[1] + m[2] * t, q = 1.0 / (R2 + a * a), ir = sqrt(q), cir3 = m[0] * ir * q;
        wr += m[0] * ir;
        wRr -= R * cir3;
        wtr -= m[2] * a * cir3;
    }
    if (nimF) {
        const double *m = g->imF[0];
        double cir3 = m[0] * irF * irF * irF;
        fF += m[0] * irF;
        fFR -= R * cir3;
        fFs -= m[2] * aF * cir3;
    }
    for (int i = 1; i < nimF; i++) {
        const double *m = g->imF[i];
        double a = m[1] + m[2] * s, q = 1.0 / (R2 + a * a), ir = sqrt(q), cir3 = m[0] * ir * q;
        fF += m[0] * ir;
        fFR -= R * cir3;
        fFs -= m[2] * a * cir3;
    }
    wr += fF + g->zero_tab;
    wRr += fFR;
    if (c1 != 0.0) {
        double cir3 = c1 * ir1 * ir1 * ir1;
        wr += c1 * ir1;
        wRr -= R * cir3;
        wtr -= t * cir3;
    }
    if (full) {
        double ir = irr[0], ir3 = ir * ir * ir, ir2 = irr[1], ir23 = ir2 * ir2 * ir2;
        wr += ir + ir2;
        wRr -= R * (ir3 + ir23);
        wzr = -s2 * ir3 - d2 * ir23;
        wqr = s2 * ir3 - d2 * ir23;
    }
    /* the propagating mode: its imaginary part, and (L tables) its real part taken out of them */
    double wi = pi[0], wRi = pi[1], wzi = pi[2], wqi = pi[3];
    if (g->kind == KIND_FINITE) {
        if (ysub) {
            wr += pr[0];
            wRr += pr[1];
            wzr += pr[2];
            wqr += pr[3];
        }
    }
    *W = CMPLX(wr, wi);
    *WR = CMPLX(wRr, wRi);
    *Wz = CMPLX(-wtr + sg * fFs + wzr, wzi);
    /* d/dzeta: t = -(z + zeta) as for z, s2 = z - zeta with the opposite sign */
    if (Wq) *Wq = CMPLX(-wtr - sg * fFs + wqr, wqi);
    return GF_OK;
}

/* ---------- alloc / free ---------- */

/* tables = 0: no per-frequency tables (direct evaluation; gf_green_alloc_direct) */
static gf_green *green_alloc_reach(double depth, double K, int tables, double reach_R, double reach_t, gf_error *err);

static gf_green *green_alloc(double depth, double K, int tables, gf_error *err)
{
    return green_alloc_reach(depth, K, tables, INFINITY, INFINITY, err);
}

static gf_green *green_alloc_reach(double depth, double K, int tables, double reach_R, double reach_t, gf_error *err)
{
    if (!(depth > 0.0) || isnan(depth)) {
        GF_ERROR(err, GF_EINVAL, "green: depth %g m must be > 0 (or inf for deep water)", depth);
        return NULL;
    }
    if (!(K >= 0.0)) {
        GF_ERROR(err, GF_EINVAL, "green: K = w^2/g = %g 1/m must be >= 0 (or inf)", K);
        return NULL;
    }
    if (isfinite(depth) && !(depth >= GF_GREEN_DEPTH_MIN && depth <= GF_GREEN_DEPTH_MAX)) {
        GF_ERROR(err, GF_EINVAL, "green: depth %g m outside [%g, %g] m (inf for deep water)", depth, GF_GREEN_DEPTH_MIN,
                 GF_GREEN_DEPTH_MAX);
        return NULL;
    }
    if (K > 0.0 && isfinite(K) && !(K >= GF_GREEN_K_MIN && K <= GF_GREEN_K_MAX)) {
        GF_ERROR(err, GF_EINVAL, "green: K = %g 1/m outside [%g, %g] 1/m (0 and inf are the w = 0 and w = inf limits)",
                 K, GF_GREEN_K_MIN, GF_GREEN_K_MAX);
        return NULL;
    }
    gf_green *g = gf_calloc(1, sizeof *g, err);
    if (!g) return NULL;
    g->h = depth;
    g->K = K;
    g->deep = isinf(depth);
    g->reach_R = reach_R;
    g->reach_t = reach_t;
    g->kind = K == 0.0 ? KIND_ZERO : (isinf(K) ? KIND_INF : KIND_FINITE);
    gf_green_gauss_legendre(GL_N, g->gl_x, g->gl_w);
    gf_green_kfit_build(&g->kfit);
    if (g->deep) {
        g->k0 = K;
        g->rank[0] = (gf_rankine_term){1.0, 1.0, 0.0};
        g->rank[1] = (gf_rankine_term){g->kind == KIND_INF ? -1.0 : 1.0, -1.0, 0.0};
        g->nrank = 2;
        g->cP = K;
        g->cD = 2.0 * K;
        if (tables && build_tables(g, err)) gf_green_free(&g);
        return g;
    }
    double h = depth;
    g->rank[0] = (gf_rankine_term){1.0, 1.0, 0.0};
    g->rank[1] = (gf_rankine_term){g->kind == KIND_INF ? -1.0 : 1.0, -1.0, 0.0};
    g->rank[2] = (gf_rankine_term){1.0, -1.0, -2.0 * h};
    g->nrank = 3;
    double a = K * h;
    if (g->kind == KIND_FINITE) {
        g->k0 = gf_dispersion_kh(a) / h;
        double k0 = g->k0, E2 = exp(-2.0 * k0 * h);
        g->e2h = E2;
        g->pden = 4.0 * h * k0 * k0 * E2 + K * (1.0 + E2) * (1.0 + E2);
        g->two_pole = a <= GF_TWO_POLE_KH;
        g->cP = g->two_pole ? K : k0;
        g->cD = g->two_pole ? 2.0 * K : K + k0;
    } else {
        g->k0 = g->kind == KIND_INF ? INFINITY : 0.0;
        g->cD = 0.0;
        g->cP = 0.0;
        if (g->kind == KIND_ZERO) g->zero_const = -2.0 / h * M_LN2;
    }
    /* tables (and the k rule behind them) cover R <= R_tab; John's series beyond */
    g->R_tab = JOHN_R_H * h;
    g->R_john = g->R_tab;
    if (tables && isfinite(reach_R) && reach_R < g->R_john) {
        /* a caller's reach below 4 h: the tables end at it, rounded up to a whole number of h here (their
         * grids' cells divide h; build_tables, which knows the cells, rounds to a whole number of them)
         * and at least h, John's series beyond (from R = h on its modes fall by e^{-pi} each; the stored
         * ones reach e^{-48} there, as for the direct evaluation below) */
        g->R_john = fmax(h, h * ceil(reach_R / h - 1e-12));
        if (g->R_john > JOHN_R_H * h) g->R_john = JOHN_R_H * h;
        g->R_tab = g->R_john;
    }
    /* evanescent modes: K0(k_n R) ~ e^{-k_n R} below 1e-17 for k_n R_john > JOHN_MODES_X */
    int nmax = (int)ceil(JOHN_MODES_X / M_PI) + 3; /* enough for R_john >= h */
    g->kn = gf_malloc(nmax, sizeof *g->kn, err);
    g->cn = gf_malloc(nmax, sizeof *g->cn, err);
    if (!g->kn || !g->cn) {
        gf_green_free(&g);
        return NULL;
    }
    g->nroots = nmax;
    for (int n = 1; n <= nmax; n++) {
        double kn = evanescent_knh(n, a) / h;
        g->kn[n - 1] = kn;
        g->cn[n - 1] = g->kind == KIND_FINITE ? 2.0 * (kn * kn + K * K) / (h * (kn * kn + K * K) - K) : 2.0 / h;
    }
    if (g->kind == KIND_FINITE && a < GF_GREEN_LONG_KH) {
        /* very long waves: G(K) = G(0) + c(K) + O(K h) within R_john (green.h, "Extremes"); John's series
         * (with this K) beyond. No k rule or tables of this K. */
        g->sub_kind = SUB_LONG;
        g->sub_c = gf_green_k0_constant(g);
        if (!(g->sub = green_alloc(h, 0.0, tables, err))) gf_green_free(&g);
        return g;
    }
    if (g->kind == KIND_FINITE && a >= GF_GREEN_DEEP_KH) {
        /* very short waves on a deep layer: the deep-water set-up near the surface image (green.h) */
        g->sub_kind = SUB_DEEP;
        g->sub_reach = DEEP_REACH_H * h;
        if (!(g->sub = green_alloc(INFINITY, K, tables, err))) {
            gf_green_free(&g);
            return NULL;
        }
    }
    {
        limit_image im[2];
        g->nimS = limit_images(g, 0, im);
        for (int i = 0; i < g->nimS; i++) {
            g->imS[i][0] = im[i].coef;
            g->imS[i][1] = im[i].a0;
            g->imS[i][2] = im[i].sigma;
        }
        g->nimF = limit_images(g, 1, im);
        for (int i = 0; i < g->nimF; i++) {
            g->imF[i][0] = im[i].coef;
            g->imF[i][1] = im[i].a0;
            g->imF[i][2] = im[i].sigma;
        }
    }
    if (build_plan(g, err) || (tables && build_tables(g, err))) {
        gf_green_free(&g);
        return NULL;
    }
    if (!g->use_tables && g->R_john > h) {
        /* no tables (grids beyond the set-up budget): direct evaluation, cheapest with
         * John's series from R = h on and a k rule that only has to resolve J0(kR) up to R = h */
        g->R_john = h;
        g->nk = 0;
        if (build_plan(g, err)) {
            gf_green_free(&g);
            return NULL;
        }
    }
    return g;
}

gf_green *gf_green_alloc(double depth, double K, gf_error *err) { return green_alloc(depth, K, 1, err); }

gf_green *gf_green_alloc_direct(double depth, double K, gf_error *err) { return green_alloc(depth, K, 0, err); }

gf_green *gf_green_alloc_reach(double depth, double K, double reach_R, double reach_t, gf_error *err)
{
    if (!(reach_R >= 0.0) || !(reach_t >= 0.0)) {
        GF_ERROR(err, GF_EINVAL, "green: reach R %g m, t %g m (expected >= 0, or inf)", reach_R, reach_t);
        return NULL;
    }
    if (reach_R == 0.0 || reach_t == 0.0) return green_alloc(depth, K, 0, err); /* no tables at all */
    return green_alloc_reach(depth, K, 1, reach_R, reach_t, err);
}

gf_green *gf_green_alloc_points(double depth, double K, double points, gf_error *err)
{
    if (!(points >= 0.0)) {
        GF_ERROR(err, GF_EINVAL, "green: %g points expected (expected >= 0)", points);
        return NULL;
    }
    return green_alloc(depth, K, points >= GF_GREEN_TABLE_POINTS, err);
}

/* width of the cell of grid gr holding v (v inside the grid) */
static double cell_width(const gf_green_grid *gr, double v)
{
    int c = gf_green_grid_cell(gr, v);
    return gr->x[c + 1] - gr->x[c];
}

static int edge_push(gf_green_edge *e, int n, int max, int axis, double at, double lo, double hi, double cell, const char *what)
{
    if (n < max) e[n] = (gf_green_edge){axis, at, lo, hi, cell, what};
    return n + 1;
}

int gf_green_edges(const gf_green *g, gf_green_edge *e, int max)
{
    int n = 0;
    if (!g->use_tables) return 0;
    if (g->deep) {
        if (g->kind != KIND_FINITE) return 0;
        const gf_green_table *N = &g->tN, *L = &g->tL;
        n = edge_push(e, n, max, 0, g->RN, 0.0, g->tN_, fmax(cell_width(&N->gx, g->RN), cell_width(&L->gx, g->RN)), "near L table, R = RN");
        n = edge_push(e, n, max, 1, g->tN_, 0.0, g->RN, fmax(cell_width(&N->gy, g->tN_), cell_width(&L->gy, g->tN_)), "near L table, t = tN");
        n = edge_push(e, n, max, 0, g->R_tab, 0.0, g->t_tab, cell_width(&L->gx, g->R_tab), "L table end, R = R_tab");
        n = edge_push(e, n, max, 1, g->t_tab, 0.0, g->R_tab, cell_width(&L->gy, g->t_tab), "L table end, t = t_tab");
        return n;
    }
    const gf_green_table *S = &g->tS;
    if (g->kind == KIND_FINITE) {
        const gf_green_table *N = &g->tN, *C = g->RC > 0.0 ? &g->tC : &g->tL, *L = &g->tL;
        n = edge_push(e, n, max, 0, g->RN, 0.0, g->tN_, fmax(cell_width(&N->gx, g->RN), cell_width(&C->gx, g->RN)), "near L table, R = RN");
        n = edge_push(e, n, max, 1, g->tN_, 0.0, g->RN, fmax(cell_width(&N->gy, g->tN_), cell_width(&C->gy, g->tN_)), "near L table, t = tN");
        if (g->RC > 0.0 && g->RC < g->RL)
            n = edge_push(e, n, max, 0, g->RC, 0.0, g->TC, fmax(cell_width(&C->gx, g->RC), cell_width(&L->gx, g->RC)), "corner table, R = RC");
        if (g->ysub) {
            /* the regularised Y0 of the real part taken out (bessel_ytilde): series / Bessel functions at
             * k0 R = YT_A, the smooth step's end at YT_B */
            double xs[2] = {YT_A / g->k0, YT_B / g->k0};
            for (int i = 0; i < 2; i++)
                if (xs[i] < g->RL)
                    n = edge_push(e, n, max, 0, xs[i], 0.0, g->TL, fmax(0.02 / g->k0, cell_width(xs[i] < g->RC ? &C->gx : &L->gx, xs[i])),
                                  i ? "Yt smooth step end, k0 R = YT_B" : "Yt series end, k0 R = YT_A");
        }
        if (g->RL < g->R_john)
            n = edge_push(e, n, max, 0, g->RL, 0.0, g->TL, fmax(cell_width(&L->gx, g->RL), cell_width(&S->gx, g->RL)), "far L table end, R = RL");
        if (g->TL < g->T_tab)
            n = edge_push(e, n, max, 1, g->TL, 0.0, g->RL, fmax(cell_width(&L->gy, g->TL), cell_width(&S->gy, g->TL)), "far L table end, t = TL");
    }
    if (g->T_tab < 2.0 * g->h)
        n = edge_push(e, n, max, 1, g->T_tab, 0.0, g->R_john, cell_width(&S->gy, g->T_tab), "tables end (reach), t = T_tab");
    n = edge_push(e, n, max, 0, g->R_john, 0.0, 2.0 * g->h, cell_width(&S->gx, g->R_john), "John's series, R = R_john");
    return n;
}

void gf_green_free(gf_green **g)
{
    if (!g || !*g) return;
    free((*g)->kn);
    free((*g)->cn);
    free((*g)->kq);
    free((*g)->wq);
    free((*g)->mq);
    free((*g)->jtab);
    free((*g)->ptab);
    gf_green_free(&(*g)->sub);
    gf_green_table_free(&(*g)->tS);
    gf_green_table_free(&(*g)->tF);
    gf_green_table_free(&(*g)->tL);
    gf_green_table_free(&(*g)->tN);
    gf_green_table_free(&(*g)->tC);
    free(*g);
    *g = NULL;
}

double gf_green_depth(const gf_green *g) { return g->h; }
double gf_green_K(const gf_green *g) { return g->K; }
double gf_green_wavenumber(const gf_green *g) { return g->k0; }

double complex gf_green_k0_constant(const gf_green *g)
{
    if (g->deep || g->kind != KIND_FINITE) return 0.0;
    return -2.0 / g->h * (log(0.5 * g->k0 * g->h) + GF_EULER_GAMMA) - I * M_PI / g->h;
}

int gf_green_rankine_terms(const gf_green *g, gf_rankine_term *terms, int max)
{
    int n = g->nrank < max ? g->nrank : max;
    for (int i = 0; i < n; i++) terms[i] = g->rank[i];
    return n;
}

/* ---------- evaluation ---------- */

/* P(s) = C0 cosh(k0 s) / 2 and dP/ds, overflow-free (s in [-2h, 2h]) */
static void prop_P(const gf_green *g, double s, double *P, double *Ps)
{
    double k0 = g->k0, as = fabs(s), e = exp(k0 * (as - 2.0 * g->h)), m = exp(-2.0 * k0 * as);
    *P = k0 * k0 * e * (1.0 + m) / g->pden;
    *Ps = (s < 0 ? -1.0 : 1.0) * k0 * k0 * k0 * e * (1.0 - m) / g->pden;
}

/* John's series: the full finite-depth G and dG/dR, dG/ds1, dG/ds2 (R > 0). */
static void john_series(const gf_green *g, double R, double s1, double s2, double complex *G,
                        double complex *GR, double complex *G1, double complex *G2)
{
    double complex v = 0.0, vR = 0.0, v1 = 0.0, v2 = 0.0;
    if (g->kind == KIND_FINITE) {
        double k0 = g->k0, x = k0 * R, P1, P1s, P2, P2s;
        prop_P(g, s1, &P1, &P1s);
        prop_P(g, s2, &P2, &P2s);
        double complex H = y0(x) + I * j0(x), Hp = -k0 * (y1(x) + I * j1(x));
        v = -2.0 * M_PI * (P1 + P2) * H;
        vR = -2.0 * M_PI * (P1 + P2) * Hp;
        v1 = -2.0 * M_PI * P1s * H;
        v2 = -2.0 * M_PI * P2s * H;
    } else if (g->kind == KIND_ZERO) {
        v = -2.0 / g->h * log(R / g->h);
        vR = -2.0 / (g->h * R);
    }
    /* K = 0 and inf: k_n = (n + off) pi / h equally spaced, cos/sin k_n s by the angle-addition recurrence */
    int equal = g->kind != KIND_FINITE;
    double c1 = 0, s1n = 0, c2 = 0, s2n = 0, ca1 = 0, sa1 = 0, ca2 = 0, sa2 = 0;
    if (equal) {
        double dk = M_PI / g->h;
        sincos(g->kn[0] * s1, &s1n, &c1);
        sincos(g->kn[0] * s2, &s2n, &c2);
        sincos(dk * s1, &sa1, &ca1);
        sincos(dk * s2, &sa2, &ca2);
    }
    /* the modes that matter: e^{-k_n R} above e^{-JOHN_MODE_SPAN} of the first mode's (and not underflowing) */
    double xs[32], K0s[32], K1s[32];
    int nm = 0;
    double xcut = fmin(g->kn[0] * R + JOHN_MODE_SPAN, GF_GREEN_K01_XMAX);
    while (nm < g->nroots && nm < 32 && g->kn[nm] * R <= xcut) {
        xs[nm] = g->kn[nm] * R;
        nm++;
    }
    gf_green_k01_many(&g->kfit, nm, xs, K0s, K1s);
    for (int n = 0; n < nm; n++) {
        double kn = g->kn[n], K0 = K0s[n], K1 = K1s[n];
        if (!equal) {
            sincos(kn * s1, &s1n, &c1);
            sincos(kn * s2, &s2n, &c2);
        } else if (n > 0) {
            double t = c1 * ca1 - s1n * sa1;
            s1n = s1n * ca1 + c1 * sa1;
            c1 = t;
            t = c2 * ca2 - s2n * sa2;
            s2n = s2n * ca2 + c2 * sa2;
            c2 = t;
        }
        double cn = g->cn[n];
        v += cn * (c1 + c2) * K0;
        vR -= cn * (c1 + c2) * kn * K1;
        v1 -= cn * kn * s1n * K0;
        v2 -= cn * kn * s2n * K0;
    }
    *G = v;
    *GR = vR;
    *G1 = v1;
    *G2 = v2;
}

/* Finite-depth integrands at node k for s1, s2 (scaled form, no overflow):
 * fF(k, s) = (k + K)(e^{k(s - 2h)} + e^{-k(s + 2h)}) / ((k - K) - (k + K) e^{-2kh}),  fD = (k + K) e^{k(s1-2h)} / (k - cP). */
static void integrand(const gf_green *g, double k, unsigned char m, double s1, double s2, double *f, double *f1,
                      double *f2)
{
    double h = g->h, K = g->K, num = 0.0, den = 1.0;
    double e1p = exp(k * (s1 - 2.0 * h)), e1m = exp(-k * (s1 + 2.0 * h));
    double e2p = exp(k * (fabs(s2) - 2.0 * h)), e2m = exp(-k * (fabs(s2) + 2.0 * h));
    double sg = s2 < 0 ? -1.0 : 1.0;
    double v = 0.0, v1 = 0.0, v2 = 0.0;
    if (m & MASK_F) {
        double E = exp(-2.0 * k * h);
        if (g->kind == KIND_FINITE) {
            num = k + K;
            den = (k - K) - (k + K) * E;
        } else if (g->kind == KIND_INF) {
            num = -1.0;
            den = 1.0 + E;
        } else {
            num = 1.0;
            den = -expm1(-2.0 * k * h);
        }
        double q = num / den;
        v += q * (e1p + e1m + e2p + e2m);
        v1 += q * k * (e1p - e1m);
        v2 += q * k * sg * (e2p - e2m);
    }
    if (m & MASK_D) {
        double d;
        if (g->kind == KIND_FINITE) d = (k + K) / (k - g->cP);
        else d = g->kind == KIND_INF ? -1.0 : 1.0;
        v -= d * e1p;
        v1 -= d * k * e1p;
    }
    *f = v;
    *f1 = v1;
    *f2 = v2;
}

/* Integral part T = S(R, s1) + F(R, s2) and its derivatives by the k rule. */
static void k_integral(const gf_green *g, double R, double s1, double s2, double *T, double *TR, double *T1,
                       double *T2)
{
    double t = 0.0, tR = 0.0, t1 = 0.0, t2 = 0.0;
    for (int i = 0; i < g->nk; i++) {
        double k = g->kq[i], w = g->wq[i], f, f1, f2;
        integrand(g, k, g->mq[i], s1, s2, &f, &f1, &f2);
        double J0 = j0(k * R), J1 = j1(k * R);
        t += w * f * J0;
        /* K = 0: the R-independent regularisation -2 e^{-kh}/(kh) of the 1/(kh) behaviour at k -> 0 */
        if (g->kind == KIND_ZERO) t -= w * 2.0 * exp(-k * g->h) / (k * g->h);
        tR -= w * f * k * J1;
        t1 += w * f1 * J0;
        t2 += w * f2 * J0;
    }
    *T = t;
    *TR = tR;
    *T1 = t1;
    *T2 = t2;
}

/* The wave part (FULL minus the Rankine terms) as a function of R, Z = z + zeta, s2 = z - zeta,
 * with derivatives dW/dR and dW/dz (field point). */
static int wave_part(const gf_green *g, double R, double z, double zeta, int part, double complex *W,
                     double complex *WR, double complex *Wz)
{
    double Z = z + zeta;
    if (g->deep) {
        if (g->kind != KIND_FINITE) {
            *W = *WR = *Wz = 0.0;
            return GF_OK;
        }
        if (g->use_tables && R <= g->R_tab && -Z <= g->t_tab) {
            wave_tables(g, R, -Z, W, WR, Wz);
            return 0;
        }
        double K = g->K, L, LX, LY;
        if (K * fhypot(R, Z) >= GF_GREEN_L_FAR_RHO) gf_green_deep_L_far(K * R, -K * Z, &L, &LX, &LY);
        else gf_green_deep_L(K * R, -K * Z, &L, &LX, &LY);
        double eZ = exp(K * Z), x = K * R;
        *W = 2.0 * K * L - 2.0 * M_PI * I * K * eZ * j0(x);
        *WR = 2.0 * K * K * LX + 2.0 * M_PI * I * K * K * eZ * j1(x);
        *Wz = -2.0 * K * K * LY - 2.0 * M_PI * I * K * K * eZ * j0(x);
        return GF_OK;
    }
    double h = g->h, s1 = Z + 2.0 * h, s2 = z - zeta;
    if (R >= g->R_john) {
        double complex G, GR, G1, G2;
        john_series(g, R, s1, s2, &G, &GR, &G1, &G2);
        if (part == GF_GREEN_FULL) {
            /* returned as is: adding and removing the Rankine terms would cost digits where G is small */
            *W = G;
            *WR = GR;
            *Wz = G1 + G2;
            return 1;
        }
        /* subtract the Rankine terms */
        double dz[3] = {z - zeta, Z, Z + 2.0 * h};
        double complex w = G, wR = GR, wz = G1 + G2;
        for (int k = 0; k < g->nrank; k++) {
            double r = fhypot(R, dz[k]), c = g->rank[k].coef;
            w -= c / r;
            wR += c * R / (r * r * r);
            wz += c * dz[k] / (r * r * r);
        }
        *W = w;
        *WR = wR;
        *Wz = wz;
        return 0;
    }
    if (g->use_tables && -Z <= g->T_tab) { /* (gf_green_eval calls finite_tables itself) */
        finite_tables(g, R, z, zeta, 0, W, WR, Wz, NULL);
        return 0;
    }
    double T, TR, T1, T2;
    k_integral(g, R, s1, s2, &T, &TR, &T1, &T2);
    double complex w = T, wR = TR, wz = T1 + T2;
    if (g->kind == KIND_FINITE) {
        double L, LX, LY, c = g->cP;
        if (c * fhypot(R, Z) >= GF_GREEN_L_FAR_RHO) gf_green_deep_L_far(c * R, -c * Z, &L, &LX, &LY);
        else gf_green_deep_L(c * R, -c * Z, &L, &LX, &LY);
        w += g->cD * L;
        wR += g->cD * c * LX;
        wz -= g->cD * c * LY;
        double P1, P1s, P2, P2s, x = g->k0 * R;
        prop_P(g, s1, &P1, &P1s);
        prop_P(g, s2, &P2, &P2s);
        double J0 = j0(x), J1 = j1(x);
        w -= 2.0 * M_PI * I * (P1 + P2) * J0;
        wR += 2.0 * M_PI * I * (P1 + P2) * g->k0 * J1;
        wz -= 2.0 * M_PI * I * (P1s + P2s) * J0;
    } else if (g->kind == KIND_ZERO) {
        w += g->zero_const;
    }
    *W = w;
    *WR = wR;
    *Wz = wz;
    return GF_OK;
}

/* The common case: finite depth from the tables, the source strictly inside the layer and the field
 * point inside or on the free surface (no clamping; of the boundary identities of gf_green_eval only
 * the free-surface one applies), finite coordinates. Returns -1 when the case does not apply, else the
 * status; dGxi (may be NULL) receives the gradient with respect to the source point. */
__attribute__((always_inline)) static inline int eval_common(const gf_green *g, const double x[3], const double xi[3], int part, double complex *G,
                       double complex dG[3], double complex dGxi[3])
{
    double fz = x[2], fzeta = xi[2], fdx = x[0] - xi[0], fdy = x[1] - xi[1];
    if (!(g->use_tables && !g->deep && fz <= 0.0 && fzeta < 0.0 && fz > -g->h && fzeta > -g->h && fabs(fdx) < 1e150 &&
          fabs(fdy) < 1e150))
        return -1;
    double R2 = fdx * fdx + fdy * fdy, R = sqrt(R2), Z = fz + fzeta;
    if (!(R < g->R_john) || !(-Z <= g->T_tab) ||
        (g->kind == KIND_FINITE && R2 + Z * Z < GF_GREEN_COINCIDENT * GF_GREEN_COINCIDENT))
        return -1;
    double complex W, WR, Wz, Wq;
    if (finite_tables(g, R, fz, fzeta, part == GF_GREEN_FULL, &W, &WR, &Wz, dGxi ? &Wq : NULL)) {
        *G = 0.0;
        if (dG) dG[0] = dG[1] = dG[2] = 0.0;
        if (dGxi) dGxi[0] = dGxi[1] = dGxi[2] = 0.0;
        return GF_EINVAL;
    }
    if (fz == 0.0 && part == GF_GREEN_FULL) {
        /* on the free surface exactly (as in gf_green_eval): dG/dz = K G; K = 0: 0; K = inf: G = 0 */
        if (g->kind == KIND_FINITE) Wz = g->K * W;
        else if (g->kind == KIND_ZERO) Wz = 0.0;
        else W = WR = Wq = 0.0;
    }
    *G = W;
    double iR = R > 0.0 ? 1.0 / R : 0.0;
    if (dG) {
        dG[0] = WR * (fdx * iR);
        dG[1] = WR * (fdy * iR);
        dG[2] = Wz;
    }
    if (dGxi) {
        dGxi[0] = -WR * (fdx * iR);
        dGxi[1] = -WR * (fdy * iR);
        dGxi[2] = Wq;
    }
    return GF_OK;
}

/* The points a finite-depth set-up at extreme K h hands to its sub set-up (green.h, "Extremes"):
 * -1 when they are not such points, else the status of the evaluation. */
static int sub_eval(const gf_green *g, const double x[3], const double xi[3], int part, double complex *G,
                    double complex dG[3])
{
    double z = x[2], zeta = xi[2], dx = x[0] - xi[0], dy = x[1] - xi[1];
    if (!(isfinite(dx) && isfinite(dy) && isfinite(z) && isfinite(zeta))) return -1;
    double R = fhypot(dx, dy), Z = z + zeta;
    if (R * R + Z * Z < GF_GREEN_COINCIDENT * GF_GREEN_COINCIDENT) return -1; /* the log singularity of this K */
    if (g->sub_kind == SUB_LONG) {
        if (!(R < g->R_john)) return -1;
        int rc = gf_green_eval(g->sub, x, xi, part, G, dG);
        if (!rc) *G += g->sub_c;
        return rc;
    }
    double reach = g->sub_reach;
    if (!(R <= reach && z <= 0.0 && zeta <= 0.0 && -z <= reach && -zeta <= reach)) return -1;
    int rc = gf_green_eval(g->sub, x, xi, part, G, dG);
    if (rc || part != GF_GREEN_WAVE) return rc;
    /* the wave part of this depth also has the bed image 1/r2 taken out */
    double dz2 = Z + 2.0 * g->h, r2 = fhypot(R, dz2), ir2 = 1.0 / r2, ir3 = ir2 * ir2 * ir2;
    *G -= ir2;
    if (dG) {
        dG[0] += dx * ir3;
        dG[1] += dy * ir3;
        dG[2] += dz2 * ir3;
    }
    return GF_OK;
}

int gf_green_eval(const gf_green *g, const double x[3], const double xi[3], int part, double complex *G,
                  double complex dG[3])
{
    if (g->sub) {
        int rs = sub_eval(g, x, xi, part, G, dG);
        if (rs >= 0) return rs;
    }
    int rc = eval_common(g, x, xi, part, G, dG, NULL);
    if (rc >= 0) return rc;
    *G = 0.0;
    if (dG) dG[0] = dG[1] = dG[2] = 0.0;
    for (int i = 0; i < 3; i++)
        if (!isfinite(x[i]) || !isfinite(xi[i]))
            return GF_ERROR(NULL, GF_EINVAL, "green: non-finite coordinate");
    double z = x[2], zeta = xi[2], h = g->h, tol = g->deep ? 1e-9 : 1e-9 * h;
    if (z > 0.0 && z <= tol) z = 0.0;
    if (zeta > 0.0 && zeta <= tol) zeta = 0.0;
    if (!g->deep) {
        if (z < -h && z >= -h - tol) z = -h;
        if (zeta < -h && zeta >= -h - tol) zeta = -h;
    }
    if (z > 0.0 || zeta > 0.0 || (!g->deep && (z < -h || zeta < -h))) return GF_EINVAL;
    double dx = x[0] - xi[0], dy = x[1] - xi[1], R = fhypot(dx, dy), Z = z + zeta;
    double rankdz[3] = {z - zeta, Z, Z + 2.0 * h};
    /* closer than GF_GREEN_COINCIDENT to a singular point counts as on it (1/r^2 must stay finite) */
    int singular_log = g->kind == KIND_FINITE && R * R + Z * Z < GF_GREEN_COINCIDENT * GF_GREEN_COINCIDENT;
    double complex W = 0.0, WR = 0.0, Wz = 0.0;
    if (singular_log) return GF_EINVAL;
    int is_full = 0;
    if (!g->deep && g->use_tables && R < g->R_john && -Z <= g->T_tab) {
        if (finite_tables(g, R, z, zeta, part == GF_GREEN_FULL, &W, &WR, &Wz, NULL)) return GF_EINVAL;
        is_full = 1;
    } else {
        is_full = wave_part(g, R, z, zeta, part, &W, &WR, &Wz);
    }
    if (part == GF_GREEN_FULL && !is_full) {
        double rr = 0.0, rR = 0.0, rz = 0.0;
        for (int k = 0; k < g->nrank; k++) {
            double r = fhypot(R, rankdz[k]), c = g->rank[k].coef;
            if (r < GF_GREEN_COINCIDENT) {
                *G = 0.0;
                return GF_EINVAL;
            }
            double ir = 1.0 / r, cir3 = c * ir * ir * ir;
            rr += c * ir;
            rR -= cir3 * R;
            rz -= cir3 * rankdz[k];
        }
        W += rr;
        WR += rR;
        Wz += rz;
    }
    /* the boundary conditions hold exactly at boundary points (the tables would leave ~1e-10 there):
     * bed dG/dz = 0; free surface dG/dz = K G (K = 0: 0) for the full G */
    if (part == GF_GREEN_FULL && !g->deep && z == -h) Wz = 0.0;
    if (part == GF_GREEN_FULL && z == 0.0 && g->kind == KIND_ZERO) Wz = 0.0;
    if (part == GF_GREEN_FULL && z == 0.0 && g->kind == KIND_FINITE) Wz = g->K * W;
    if (g->kind == KIND_INF && part == GF_GREEN_FULL && (z == 0.0 || zeta == 0.0)) {
        /* phi = 0 on z = 0: G vanishes exactly (and with it its tangential derivatives) */
        W = 0.0;
        WR = 0.0;
        if (zeta == 0.0) Wz = 0.0;
    }
    *G = W;
    if (dG) {
        double iR = R > 0.0 ? 1.0 / R : 0.0;
        dG[0] = WR * (dx * iR);
        dG[1] = WR * (dy * iR);
        dG[2] = Wz;
    }
    return GF_OK;
}

int gf_green_eval_both(const gf_green *g, const double x[3], const double xi[3], int part, double complex *G,
                       double complex dG[3], double complex dGxi[3])
{
    int rc = eval_common(g, x, xi, part, G, dG, dGxi);
    if (rc >= 0) return rc;
    /* elsewhere by reciprocity, G(x, xi) = G(xi, x) (every Rankine term is symmetric too) */
    rc = gf_green_eval(g, x, xi, part, G, dG);
    double complex Gs;
    int rs = gf_green_eval(g, xi, x, part, &Gs, dGxi);
    return rc ? rc : rs;
}

int gf_green_eval_many(const gf_green *g, int n, const double (*x)[3], const double (*xi)[3], int part,
                       double complex *G, double complex (*dG)[3])
{
    int rc = GF_OK;
    for (int i = 0; i < n; i++) {
        int r = gf_green_eval(g, x[i], xi[i], part, &G[i], dG ? dG[i] : NULL);
        if (r && !rc) rc = r;
    }
    return rc;
}
