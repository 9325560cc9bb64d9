/* Independent reference for the free-surface Green functions: see green_reference.h.
 * Everything here is adaptive and slow; it shares no code with solver/green*.c. */
#include "tests/support/green_reference.h"

#include <math.h>
#include <string.h>

#define NF 4     /* components integrated together */
#define NGL 12   /* Gauss-Legendre points per panel */
#define MAXDEPTH 30

typedef void (*ref_fn)(double t, const void *ctx, double *out);

typedef struct adapt {
    ref_fn f;
    const void *ctx;
    int nf;
    double tol;
    double x[NGL], w[NGL];
} adapt;

static void ref_gauss(double *x, double *w)
{
    for (int i = 0; i < NGL; i++) {
        double z = cos(M_PI * (i + 0.75) / (NGL + 0.5)), p1 = 0, p2 = 0, pp = 1;
        for (int it = 0; it < 100; it++) {
            p1 = 1.0;
            p2 = 0.0;
            for (int j = 1; j <= NGL; j++) {
                double p3 = p2;
                p2 = p1;
                p1 = ((2.0 * j - 1.0) * z * p2 - (j - 1.0) * p3) / j;
            }
            pp = NGL * (z * p1 - p2) / (z * z - 1.0);
            double dz = p1 / pp;
            z -= dz;
            if (fabs(dz) < 1e-16) break;
        }
        x[i] = z;
        w[i] = 2.0 / ((1.0 - z * z) * pp * pp);
    }
}

static void rule(const adapt *A, double a, double b, double *out)
{
    double c = 0.5 * (a + b), hw = 0.5 * (b - a), v[NF];
    for (int k = 0; k < A->nf; k++) out[k] = 0.0;
    for (int i = 0; i < NGL; i++) {
        A->f(c + hw * A->x[i], A->ctx, v);
        for (int k = 0; k < A->nf; k++) out[k] += A->w[i] * v[k];
    }
    for (int k = 0; k < A->nf; k++) out[k] *= hw;
}

static void rec(const adapt *A, double a, double b, const double *whole, double *res, int depth)
{
    double m = 0.5 * (a + b), l[NF], r[NF];
    int ok = 1;
    rule(A, a, m, l);
    rule(A, m, b, r);
    for (int k = 0; k < A->nf; k++) {
        /* absolute tolerance, with a floor at the rounding level of the panel */
        double e = fabs(l[k] + r[k] - whole[k]);
        if (e > A->tol + 1e-14 * (fabs(l[k]) + fabs(r[k]))) ok = 0;
    }
    if (ok || depth >= MAXDEPTH) {
        for (int k = 0; k < A->nf; k++) res[k] += l[k] + r[k];
        return;
    }
    rec(A, a, m, l, res, depth + 1);
    rec(A, m, b, r, res, depth + 1);
}

/* res += int_a^b f, adaptively, starting from panels no longer than lmax (geometric growth from
 * grow_from when > 0: panel length <= max(t - grow_from, small)). */
static void integrate(ref_fn f, const void *ctx, int nf, double a, double b, double lmax, double tol,
                      double *res)
{
    adapt A = {f, ctx, nf, tol, {0}, {0}};
    ref_gauss(A.x, A.w);
    double t = a;
    while (t < b) {
        double l = lmax;
        if (t > 0.0 && l > t) l = t; /* geometric away from 0 */
        if (t == 0.0 && l > 1.0) l = 1.0;
        if (t + l > b) l = b - t;
        double whole[NF];
        rule(&A, t, t + l, whole);
        rec(&A, t, t + l, whole, res, 0);
        t += l;
    }
}

/* ---------- modified Bessel functions ---------- */

typedef struct kctx {
    double x;
} kctx;

static void k_integrand(double t, const void *ctx, double *out)
{
    double x = ((const kctx *)ctx)->x, ch = cosh(t), e = exp(-x * (ch - 1.0));
    out[0] = e;
    out[1] = e * ch;
}

void gf_ref_bessel_k(double x, double *k0, double *k1)
{
    kctx c = {x};
    double res[2] = {0, 0}, tmax = acosh(1.0 + 48.0 / x);
    integrate(k_integrand, &c, 2, 0.0, tmax, 0.5, 1e-15, res);
    double ex = exp(-x);
    *k0 = res[0] * ex;
    *k1 = res[1] * ex;
}

/* ---------- deep-water L ---------- */

typedef struct lctx {
    double X, Y;
} lctx;

/* direct: f(t) = e^{-tY} J0(tX)/(t-1), folded about t = 1 on [0, 2] */
static void l_direct_term(double t, double tm1, const lctx *c, double *o)
{
    double e = exp(-t * c->Y) / tm1; /* tm1 = t - 1 passed exactly (no cancellation near the pole) */
    o[0] = e * j0(t * c->X);
    o[1] = -t * e * j1(t * c->X);
    o[2] = -t * e * j0(t * c->X);
}

static void l_direct_fold(double u, const void *ctx, double *out)
{
    double a[3], b[3];
    l_direct_term(1.0 + u, u, ctx, a);
    l_direct_term(1.0 - u, -u, ctx, b);
    for (int k = 0; k < 3; k++) out[k] = a[k] + b[k];
}

static void l_direct_tail(double t, const void *ctx, double *out) { l_direct_term(t, t - 1.0, ctx, out); }

/* rotated: -(2/pi) K0(uX) (cos uY + u sin uY)/(1+u^2), with u = w^2 near 0 */
static void l_rot_term(double u, const lctx *c, double *o)
{
    double k0, k1;
    gf_ref_bessel_k(u * c->X, &k0, &k1);
    double cs = cos(u * c->Y), sn = sin(u * c->Y), q = 1.0 / (1.0 + u * u);
    o[0] = -M_2_PI * k0 * (cs + u * sn) * q;
    o[1] = M_2_PI * u * k1 * (cs + u * sn) * q;
    o[2] = -M_2_PI * k0 * (-u * sn + u * u * cs) * q;
}

static void l_rot_sq(double w, const void *ctx, double *out)
{
    l_rot_term(w * w, ctx, out);
    for (int k = 0; k < 3; k++) out[k] *= 2.0 * w;
}

static void l_rot_tail(double u, const void *ctx, double *out) { l_rot_term(u, ctx, out); }

double gf_ref_deep_L(double X, double Y, int method, double *LX, double *LY)
{
    lctx c = {X, Y};
    if (method == 0) method = X > Y ? 2 : 1;
    double res[3] = {0, 0, 0};
    /* L ~ -1/rho far out, where G = 1/r + 1/r1 + 2K L cancels: hold L to 1e-15 relative there */
    double rho = hypot(X, Y), tol = 1e-15 * (rho > 1.0 ? 1.0 / rho : 1.0);
    if (method == 1) {
        double cap = X > 0 ? 2.0 / X : 1e300;
        integrate(l_direct_fold, &c, 3, 0.0, 1.0, 0.125, tol, res);
        integrate(l_direct_tail, &c, 3, 2.0, 2.0 + 48.0 / Y, cap, tol, res);
    } else {
        double cap = Y > 0 ? 2.0 / Y : 1e300;
        integrate(l_rot_sq, &c, 3, 0.0, 1.0, 0.25, tol, res);
        integrate(l_rot_tail, &c, 3, 1.0, 1.0 + 48.0 / X, cap, tol, res);
        double eY = exp(-Y);
        res[0] += -M_PI * eY * y0(X);
        res[1] += M_PI * eY * y1(X);
        res[2] += M_PI * eY * y0(X);
    }
    *LX = res[1];
    *LY = res[2];
    return res[0];
}

/* ---------- finite depth: the k integral ---------- */

typedef struct fctx {
    double h, K, k0, R, z, zeta;
    int kind; /* 0 finite K, 1 K = 0, 2 K = inf */
} fctx;

/* e^{-kh} cosh(k s)/D(k) and e^{-kh} sinh(k s)/D(k), D = k sinh kh - K cosh kh (or the K = 0 / inf limits
 * divided by k resp. -K: sinh kh resp. -cosh kh) */
static void ratio(const fctx *c, double k, double u, int near, double s, double *rc, double *rs)
{
    double h = c->h, K = c->K;
    /* near the pole (k = k0 + u): D = u sinh(kh) + k0 sinh(uh)/cosh(k0 h), exact without cancellation */
    if (near && k * h < 30.0) {
        double uh = u * h, k0h = c->k0 * h, q;
        if (fabs(uh) < 20.0) q = sinh(uh) / cosh(k0h);
        else q = (uh < 0 ? -1.0 : 1.0) * exp(fabs(uh) - k0h) * (1.0 - exp(-2.0 * fabs(uh))) / (1.0 + exp(-2.0 * k0h));
        double D = u * sinh(k * h) + c->k0 * q;
        double e = exp(-k * h);
        *rc = e * cosh(k * s) / D;
        *rs = e * sinh(k * s) / D;
    } else if (near) {
        /* the same times 2 e^{-kh}:  u (1 - e^{-2kh}) + 2 k0 sinh(uh) e^{-kh}/cosh(k0 h) */
        double E = exp(-2.0 * k * h), k0 = c->k0;
        double D = u * (1.0 - E) + 4.0 * k0 * sinh(u * h) * exp(-(k + k0) * h) / (1.0 + exp(-2.0 * k0 * h));
        double ep = exp(k * (fabs(s) - 2.0 * h)), em = exp(-k * (fabs(s) + 2.0 * h));
        *rc = (ep + em) / D;
        *rs = (s < 0 ? -1.0 : 1.0) * (ep - em) / D;
    } else if (k * h < 30.0) {
        double D = c->kind == 0 ? k * sinh(k * h) - K * cosh(k * h) : (c->kind == 1 ? sinh(k * h) : -cosh(k * h));
        double e = exp(-k * h);
        *rc = e * cosh(k * s) / D;
        *rs = e * sinh(k * s) / D;
    } else {
        double E = exp(-2.0 * k * h);
        double D = c->kind == 0 ? (k - K) - (k + K) * E : (c->kind == 1 ? 1.0 - E : -(1.0 + E));
        double ep = exp(k * (fabs(s) - 2.0 * h)), em = exp(-k * (fabs(s) + 2.0 * h));
        *rc = (ep + em) / D;
        *rs = (s < 0 ? -1.0 : 1.0) * (ep - em) / D;
    }
}

/* 2 I_FD: value, d/dR, d/dz (field point) */
static void fd_term(double k, double u, int near, const fctx *c, double *o)
{
    double h = c->h, s1 = c->z + c->zeta + 2.0 * h, s2 = c->z - c->zeta, a1, b1, a2, b2;
    ratio(c, k, u, near, s1, &a1, &b1);
    ratio(c, k, u, near, s2, &a2, &b2);
    double pre = c->kind == 0 ? k + c->K : 1.0; /* K = 0: (k)/(k sinh) ; K = inf: -(1)/(cosh) */
    double J0 = j0(k * c->R), J1 = j1(k * c->R);
    o[0] = pre * (a1 + a2) * J0;
    o[1] = -pre * (a1 + a2) * k * J1;
    o[2] = pre * k * (b1 + b2) * J0;
    if (c->kind == 1) o[0] -= 2.0 * exp(-k * h) / (k * h);
}

/* the deep-water asymptote B = (k + K) e^{kZ} J0 / (k - K) (K = 0: e^{kZ} J0; K = inf: -e^{kZ} J0) */
static void as_term(double k, double kmK, const fctx *c, double *o)
{
    double Z = c->z + c->zeta, q;
    if (c->kind == 0) q = (k + c->K) / kmK; /* kmK = k - K, exact near the pole */
    else q = c->kind == 1 ? 1.0 : -1.0;
    double e = q * exp(k * Z), J0 = j0(k * c->R), J1 = j1(k * c->R);
    o[0] = e * J0;
    o[1] = -e * k * J1;
    o[2] = e * k * J0;
}

static void fd_fold(double u, const void *ctx, double *out)
{
    const fctx *c = ctx;
    double a[3], b[3];
    fd_term(c->k0 + u, u, 1, c, a);
    fd_term(c->k0 - u, -u, 1, c, b);
    for (int k = 0; k < 3; k++) out[k] = a[k] + b[k];
}

static void as_fold(double u, const void *ctx, double *out)
{
    const fctx *c = ctx;
    double a[3], b[3];
    as_term(c->K + u, u, c, a);
    as_term(c->K - u, -u, c, b);
    for (int k = 0; k < 3; k++) out[k] = -(a[k] + b[k]);
}

static void as_only(double k, const void *ctx, double *out)
{
    const fctx *c = ctx;
    as_term(k, k - c->K, c, out);
    for (int i = 0; i < 3; i++) out[i] = -out[i];
}

static void fd_minus_as(double k, const void *ctx, double *out)
{
    const fctx *c = ctx;
    double a[3], b[3];
    fd_term(k, 0.0, 0, c, a);
    as_term(k, k - c->K, c, b);
    for (int i = 0; i < 3; i++) out[i] = a[i] - b[i];
}

static double ref_k0(double h, double K)
{
    double a = K * h, x = a > 1 ? a : sqrt(a);
    for (int it = 0; it < 200; it++) {
        double f = x * tanh(x) - a, fp = tanh(x) + x / (cosh(x) * cosh(x));
        if (!isfinite(fp)) fp = 1.0;
        double dx = f / fp;
        x -= dx;
        if (fabs(dx) < 1e-16 * x) break;
    }
    return x / h;
}

/* C0 cosh k0(z+h) cosh k0(zeta+h), in logs to avoid overflow */
static double ref_c0cc(double h, double K, double k0, double z, double zeta, double *dz)
{
    /* k0 - K = K (coth k0h - 1) = 2K / (e^{2 k0 h} - 1), in logs */
    double x2 = 2.0 * k0 * h, ldk = log(2.0 * K) - (x2 > 40.0 ? x2 : log(expm1(x2)));
    double lnum = ldk + log(k0 + K), num = exp(lnum);
    double lc0 = lnum - log(h * num + K);
    double a = k0 * (z + h), b = k0 * (zeta + h);
    double la = a + log1p(exp(-2.0 * a)) - M_LN2, lb = b + log1p(exp(-2.0 * b)) - M_LN2;
    double v = exp(lc0 + la + lb);
    *dz = v * k0 * tanh(a);
    return v;
}

static int ref_fd_integral(double h, double K, int kind, double R, double z, double zeta, double complex *G,
                           double complex *GR, double complex *Gz)
{
    fctx c = {h, K, 0.0, R, z, zeta, kind};
    double Z = z + zeta, res[3] = {0, 0, 0};
    double lmax = fmin(0.5 / h, R > 0 ? 1.0 / R : 1e300), tol = 1e-12 / h;
    double tail = 50.0 / h;
    if (kind == 0) {
        c.k0 = ref_k0(h, K);
        double k0 = c.k0;
        if (K * h <= 3.0) {
            /* poles well apart: fold each over [0, 2 pole] */
            integrate(fd_fold, &c, 3, 0.0, k0, fmin(lmax, 0.25 * k0), tol, res);
            integrate(as_fold, &c, 3, 0.0, K, fmin(lmax, 0.25 * K), tol, res);
            integrate(as_only, &c, 3, 2.0 * K, 2.0 * k0, lmax, tol, res);
            integrate(fd_minus_as, &c, 3, 2.0 * k0, 2.0 * k0 + tail, lmax, tol, res);
        } else {
            /* k0 - K = 2K/(e^{2k0h}-1) small: nested folds sharing the left edge k0 - d */
            double d = fmin(k0, 5.0 / h), dK = d - (k0 - K);
            if (k0 - d > 0.0) integrate(fd_minus_as, &c, 3, 0.0, k0 - d, lmax, tol, res);
            integrate(fd_fold, &c, 3, 0.0, d, fmin(lmax, 0.25 * d), tol, res);
            integrate(as_fold, &c, 3, 0.0, dK, fmin(lmax, 0.25 * dK), tol, res);
            if (k0 + d > K + dK) integrate(as_only, &c, 3, K + dK, k0 + d, lmax, tol, res);
            integrate(fd_minus_as, &c, 3, k0 + d, k0 + d + tail, lmax, tol, res);
        }
    } else {
        integrate(fd_minus_as, &c, 3, 0.0, tail, lmax, tol, res);
    }
    /* + the asymptote in closed form: 1/r1 + 2K L(KR, -KZ) (K = 0: 1/r1, K = inf: -1/r1) */
    double r1 = hypot(R, Z);
    double sgn = kind == 2 ? -1.0 : 1.0;
    double v = res[0] + sgn / r1, vR = res[1] - sgn * R / (r1 * r1 * r1), vz = res[2] - sgn * Z / (r1 * r1 * r1);
    if (kind == 0) {
        double LX, LY, L = gf_ref_deep_L(K * R, -K * Z, 0, &LX, &LY);
        v += 2.0 * K * L;
        vR += 2.0 * K * K * LX;
        vz -= 2.0 * K * K * LY;
    }
    if (kind == 1) v += -2.0 / h * M_LN2;
    /* Rankine 1/r + 1/r2 */
    double dz[2] = {z - zeta, Z + 2.0 * h};
    for (int k = 0; k < 2; k++) {
        double r = hypot(R, dz[k]);
        if (r == 0.0) return -1;
        v += 1.0 / r;
        vR -= R / (r * r * r);
        vz -= dz[k] / (r * r * r);
    }
    double complex w = v, wR = vR, wz = vz;
    if (kind == 0) {
        double dcz, cc = ref_c0cc(h, K, c.k0, z, zeta, &dcz);
        w -= 2.0 * M_PI * I * cc * j0(c.k0 * R);
        wR += 2.0 * M_PI * I * cc * c.k0 * j1(c.k0 * R);
        wz -= 2.0 * M_PI * I * dcz * j0(c.k0 * R);
    }
    *G = w;
    *GR = wR;
    *Gz = wz;
    return 0;
}

static int ref_fd_john(double h, double K, int kind, double R, double z, double zeta, double complex *G,
                       double complex *GR, double complex *Gz)
{
    if (!(R > 0.0)) return -1;
    double complex v = 0, vR = 0, vz = 0;
    double a = K * h;
    if (kind == 0) {
        double k0 = ref_k0(h, K), dcz, cc = ref_c0cc(h, K, k0, z, zeta, &dcz);
        double x = k0 * R;
        v = -2.0 * M_PI * cc * (y0(x) + I * j0(x));
        vR = 2.0 * M_PI * cc * k0 * (y1(x) + I * j1(x));
        vz = -2.0 * M_PI * dcz * (y0(x) + I * j0(x));
    } else if (kind == 1) {
        v = -2.0 / h * log(R / h);
        vR = -2.0 / (h * R);
    }
    for (int n = 1; n < 100000; n++) {
        double x;
        if (kind == 1) x = n * M_PI;
        else if (kind == 2) x = (n - 0.5) * M_PI;
        else {
            /* root of a cos x + x sin x in ((n - 1/2) pi, n pi): Newton safeguarded by bisection */
            double lo = (n - 0.5) * M_PI, hi = n * M_PI;
            x = 0.5 * (lo + hi);
            for (int it = 0; it < 200; it++) {
                double f = a * cos(x) + x * sin(x), fp = -a * sin(x) + sin(x) + x * cos(x);
                double flo = a * cos(lo) + lo * sin(lo);
                if ((f < 0) == (flo < 0)) lo = x;
                else hi = x;
                double xn = x - f / fp;
                if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
                if (fabs(xn - x) < 1e-15 * x) {
                    x = xn;
                    break;
                }
                x = xn;
            }
        }
        double kn = x / h;
        /* stop when the terms (decaying like e^{-k_n R}) no longer matter relative to the sum */
        if (kn * R > 700.0) break;
        if (kn * R > 50.0 && exp(-kn * R) * 4.0 / h < 1e-18 * cabs(v)) break;
        double coef = kind == 0 ? (kn * kn + K * K) / (h * (kn * kn + K * K) - K) : 1.0 / h;
        double k0v, k1v;
        gf_ref_bessel_k(kn * R, &k0v, &k1v);
        double ca = cos(kn * (z + h)), cb = cos(kn * (zeta + h));
        v += 4.0 * coef * ca * cb * k0v;
        vR -= 4.0 * coef * ca * cb * kn * k1v;
        vz -= 4.0 * coef * kn * sin(kn * (z + h)) * cb * k0v;
    }
    *G = v;
    *GR = vR;
    *Gz = vz;
    return 0;
}

int gf_ref_green(double depth, double K, const double x[3], const double xi[3], int method, double complex *G,
                 double complex dG[3])
{
    double dx = x[0] - xi[0], dy = x[1] - xi[1], R = hypot(dx, dy), z = x[2], zeta = xi[2];
    double complex v = 0, vR = 0, vz = 0;
    int kind = K == 0.0 ? 1 : (isinf(K) ? 2 : 0);
    if (isinf(depth)) {
        double Z = z + zeta, r = hypot(R, z - zeta), r1 = hypot(R, Z);
        if (r == 0.0) return -1;
        double s = kind == 2 ? -1.0 : 1.0;
        v = 1.0 / r + s / r1;
        vR = -R / (r * r * r) - s * R / (r1 * r1 * r1);
        vz = -(z - zeta) / (r * r * r) - s * Z / (r1 * r1 * r1);
        if (kind == 0) {
            if (R == 0.0 && Z == 0.0) return -1;
            double LX, LY, L = gf_ref_deep_L(K * R, -K * Z, 0, &LX, &LY), e = exp(K * Z);
            v += 2.0 * K * L - 2.0 * M_PI * I * K * e * j0(K * R);
            vR += 2.0 * K * K * LX + 2.0 * M_PI * I * K * K * e * j1(K * R);
            vz += -2.0 * K * K * LY - 2.0 * M_PI * I * K * K * e * j0(K * R);
        }
    } else {
        if (method == GF_REF_AUTO) method = R >= 0.5 * depth ? GF_REF_JOHN : GF_REF_INTEGRAL;
        if (kind == 0 && R == 0.0 && z + zeta == 0.0) return -1;
        int rc = method == GF_REF_JOHN ? ref_fd_john(depth, K, kind, R, z, zeta, &v, &vR, &vz)
                                       : ref_fd_integral(depth, K, kind, R, z, zeta, &v, &vR, &vz);
        if (rc) return rc;
    }
    *G = v;
    dG[0] = R > 0 ? vR * dx / R : 0.0;
    dG[1] = R > 0 ? vR * dy / R : 0.0;
    dG[2] = vz;
    return 0;
}
