/* Cylindrical multipole expansion of the field representation (solver/bem/field_expansion.h). */
#include "solver/bem/field_expansion.h"

#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>

/* Largest |Y_m| or scaled |K_m| admitted at the body's radius: the orders of the expansion stop
 * before the functions of the second kind leave double range (with room for the products). */
#define EXP_BIG 1e280
/* Orders examined for the a-priori bound. */
#define EXP_MTRY 4000

struct gf_field_expansion {
    int nr, nmode, mmax;
    double c[2];     /* centre (m) */
    double Rb, re;   /* body radius and expansion radius (m) */
    double h;        /* depth (m) */
    double *k;       /* [nmode] k_0, k_1 ... (1/m) */
    int *M;          /* [nmode] kept orders |m| <= M[n] */
    size_t *off;     /* [nmode] A of mode n at A + off[n], [(2 M[n] + 1)][nr], m = -M .. M */
    double complex *A;
};

/* ---- Bessel functions of integer order, whole sequences ------------------------------------------ */

/* Miller's backward recurrence start for orders up to M at x. */
static int miller_start(int M, double x)
{
    double a = fmax(M + 1.0, x);
    int s = (int)(a + 20 + sqrt(40 * a));
    return s + (s & 1);
}

/* J_0 .. J_{M+1}(x), x >= 0 (backward recurrence normalised by J_0 + 2 sum J_2k = 1). */
static void bes_j(double x, int M, double *J)
{
    memset(J, 0, (size_t)(M + 2) * sizeof *J);
    if (x == 0) {
        J[0] = 1;
        return;
    }
    int s = miller_start(M, x);
    double bp = 0, b = 1e-30, sum = 0;
    for (int m = s; m >= 1; m--) {
        double bm = 2.0 * m / x * b - bp;
        bp = b;
        b = bm; /* J_{m-1} unnormalised */
        if (m - 1 <= M + 1)
            J[m - 1] = b;
        if (m - 1 > 0 && !((m - 1) & 1))
            sum += 2 * b;
        if (fabs(b) > 1e250) {
            b *= 1e-250, bp *= 1e-250, sum *= 1e-250;
            for (int i = m - 1; i <= M + 1; i++)
                J[i] *= 1e-250;
        }
    }
    sum += b;
    for (int i = 0; i <= M + 1; i++)
        J[i] /= sum;
}

/* e^{-x} I_0 .. I_{M+1}(x), x >= 0 (backward recurrence normalised by I_0 + 2 sum I_k = e^x). */
static void bes_i_scaled(double x, int M, double *In)
{
    memset(In, 0, (size_t)(M + 2) * sizeof *In);
    if (x == 0) {
        In[0] = 1;
        return;
    }
    int s = miller_start(M, x);
    double bp = 0, b = 1e-30, sum = 0;
    for (int m = s; m >= 1; m--) {
        double bm = 2.0 * m / x * b + bp;
        bp = b;
        b = bm;
        if (m - 1 <= M + 1)
            In[m - 1] = b;
        if (m - 1 > 0)
            sum += 2 * b;
        if (b > 1e250) {
            b *= 1e-250, bp *= 1e-250, sum *= 1e-250;
            for (int i = m - 1; i <= M + 1; i++)
                In[i] *= 1e-250;
        }
    }
    sum += b;
    for (int i = 0; i <= M + 1; i++)
        In[i] /= sum;
}

/* Y_0 .. Y_{M+1}(x), x > 0 (forward recurrence, stable for Y); stops (returns the last order
 * computed) before |Y| exceeds EXP_BIG. */
static int bes_y(double x, int M, double *Y)
{
    Y[0] = y0(x);
    if (M + 1 >= 1)
        Y[1] = y1(x);
    for (int m = 1; m <= M; m++) {
        double v = 2.0 * m / x * Y[m] - Y[m - 1];
        if (!(fabs(v) < EXP_BIG))
            return m;
        Y[m + 1] = v;
    }
    return M + 1;
}

/* e^x K_0 .. K_{M+1}(x), x > 0: K_0, K_1 from K_v(x) = int_0^inf e^{-x cosh t} cosh(v t) dt by the
 * trapezoidal rule (exponentially convergent for this analytic, doubly decaying integrand; step
 * 0.1 and at most 0.5 / sqrt(x), error below e^{-60}), then the forward recurrence (stable for K);
 * stops like bes_y. */
static int bes_k_scaled(double x, int M, double *Kt)
{
    double step = fmin(0.1, 0.5 / sqrt(x)), k0 = 0.5, k1 = 0.5; /* t = 0 with weight 1/2 */
    for (int i = 1;; i++) {
        double t = i * step, e = exp(-x * (cosh(t) - 1));
        k0 += e;
        k1 += e * cosh(t);
        if (x * (cosh(t) - 1) > 50)
            break;
    }
    Kt[0] = k0 * step;
    if (M + 1 >= 1)
        Kt[1] = k1 * step;
    for (int m = 1; m <= M; m++) {
        double v = Kt[m - 1] + 2.0 * m / x * Kt[m];
        if (!(v < EXP_BIG))
            return m;
        Kt[m + 1] = v;
    }
    return M + 1;
}

/* ---- modes ------------------------------------------------------------------------------------- */

/* k_n, n >= 1: the root of u tan u = -K h in ((n - 1/2) pi, n pi), u = k_n h (bisection). */
static double evanescent_root(int n, double K, double h)
{
    double lo = (n - 0.5) * M_PI, hi = n * M_PI;
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; i++) {
        double u = 0.5 * (lo + hi);
        if (u * tan(u) + K * h < 0)
            lo = u;
        else
            hi = u;
    }
    return 0.5 * (lo + hi) / h;
}

/* Z_n(z) and dZ_n/dz (header); Z_0 normalised by cosh k_0 h, overflow-free. */
static void mode_z(int n, double k, double h, double z, double *Z, double *dZ)
{
    if (n > 0) {
        *Z = cos(k * (z + h));
        *dZ = -k * sin(k * (z + h));
        return;
    }
    double e = exp(-2 * k * (z + h)), d = 1 + exp(-2 * k * h);
    *Z = exp(k * z) * (1 + e) / d;
    *dZ = k * exp(k * z) * (1 - e) / d;
}

static double complex mode_weight(int n, double k, double K, double h)
{
    if (n == 0)
        return -2 * M_PI * I * k * k / (h * (k * k - K * K) + K);
    return 4 * (k * k + K * K) / (h * (k * k + K * K) - K);
}

/* |F_{n m}(r)| sequence at the radius r for the a-priori bounds and the trimming: the magnitude of
 * the field-side function H_m(k r) or K_m(k r) e^{k R_b}. Returns the last order available. */
static int field_side(int n, double k, double r, double Rb, int M, double *F, double *tmp)
{
    if (n == 0) {
        int my = bes_y(k * r, M, tmp);
        bes_j(k * r, my, F);
        for (int m = 0; m <= my; m++)
            F[m] = hypot(F[m], tmp[m]);
        return my;
    }
    int mk = bes_k_scaled(k * r, M, F);
    double s = exp(-k * (r - Rb));
    for (int m = 0; m <= mk; m++)
        F[m] *= s;
    return mk;
}

/* ---- the panels' quadrature -------------------------------------------------------------------- */

static const double GL4_X[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
static const double GL4_W[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};

/* Point (u, v) in [-1, 1]^2 of the panel's bilinear map (a triangle: vertex 3 = vertex 2) and the
 * Jacobian |x_u x x_v|. */
static double bilinear(const gf_panel *P, double u, double v, double x[3])
{
    const double(*V)[3] = (const double(*)[3])P->vertex;
    double N[4] = {(1 - u) * (1 - v), (1 + u) * (1 - v), (1 + u) * (1 + v), (1 - u) * (1 + v)};
    double du[4] = {-(1 - v), (1 - v), (1 + v), -(1 + v)}, dv[4] = {-(1 - u), -(1 + u), (1 + u), (1 - u)};
    double xu[3] = {0, 0, 0}, xv[3] = {0, 0, 0};
    int nv = P->nvertex;
    for (int i = 0; i < 3; i++) {
        x[i] = 0;
        for (int a = 0; a < 4; a++) {
            const double *Va = V[a < nv ? a : nv - 1];
            x[i] += 0.25 * N[a] * Va[i];
            xu[i] += 0.25 * du[a] * Va[i];
            xv[i] += 0.25 * dv[a] * Va[i];
        }
    }
    double c0 = xu[1] * xv[2] - xu[2] * xv[1], c1 = xu[2] * xv[0] - xu[0] * xv[2], c2 = xu[0] * xv[1] - xu[1] * xv[0];
    return sqrt(c0 * c0 + c1 * c1 + c2 * c2);
}

/* ---- build ------------------------------------------------------------------------------------- */

void gf_field_expansion_free(gf_field_expansion **e)
{
    if (!e || !*e)
        return;
    free((*e)->k);
    free((*e)->M);
    free((*e)->off);
    free((*e)->A);
    free(*e);
    *e = NULL;
}

/* Coefficients of mode n up to order M into A[(2M + 1)][nr] (zeroed by the caller). work: 8 (M + 2)
 * doubles and 2 (2M + 1) complex values. */
static void mode_coefficients(const gf_panel *panel, int np, const double complex *dip, const double complex *src,
                              int nr, const gf_field_expansion *e, int n, int M, double tol, double q,
                              double complex *A, double *bw, double complex *sw)
{
    double k = e->k[n], h = e->h, Rb = e->Rb;
    double *b = bw, *db = bw + (M + 2), *tb = bw + 2 * (M + 2);
    double complex *S = sw, *D = sw + (2 * M + 1);
    int nm = 2 * M + 1;
    for (int p = 0; p < np; p++) {
        const gf_panel *P = &panel[p];
        const double *nrm = P->normal;
        int has_dip = 0;
        for (int r = 0; r < nr && !has_dip; r++)
            has_dip = dip[(size_t)p * nr + r] != 0;
        /* subdivisions s of the 4 x 4 Gauss rule: its error on e^{i kappa t} over a cell of half-width
         * delta / s is about 3e-7 (kappa delta / s)^8; the wavenumber and, for the order m, the angular
         * rate m / rho of the term, weighed by what the term contributes at r_e (q^m, and e^{-k_n d} of
         * an evanescent mode), held below 0.1 tol */
        double del = P->radius, rp = fmax(hypot(P->centroid[0] - e->c[0], P->centroid[1] - e->c[1]), del);
        double mstar = 8 / log(1 / q), ang = pow(mstar * del / rp, 8) * pow(q, mstar);
        double est = fmax(pow(k * del, 8), ang) * 3e-7 * (n > 0 ? exp(-k * (e->re - Rb)) : 1);
        int s = 1;
        while (s < 16 && est / pow(s, 8) > 0.1 * tol)
            s++;
        for (int m = 0; m < nm; m++)
            S[m] = D[m] = 0;
        for (int iu = 0; iu < s; iu++)
            for (int iv = 0; iv < s; iv++)
                for (int a = 0; a < 4; a++)
                    for (int c = 0; c < 4; c++) {
                        double u = -1 + (2 * iu + 1 + GL4_X[a]) / s, v = -1 + (2 * iv + 1 + GL4_X[c]) / s, x[3];
                        double w = bilinear(P, u, v, x) * GL4_W[a] * GL4_W[c] / ((double)s * s);
                        double dx = x[0] - e->c[0], dy = x[1] - e->c[1], rho = hypot(dx, dy);
                        double ca = rho > 0 ? dx / rho : 1, sa = rho > 0 ? dy / rho : 0;
                        double Z, dZ;
                        mode_z(n, k, h, x[2], &Z, &dZ);
                        if (n == 0) {
                            bes_j(k * rho, M, b);
                        } else {
                            bes_i_scaled(k * rho, M, b);
                            double sc = exp(k * (rho - Rb));
                            for (int m = 0; m <= M + 1; m++)
                                b[m] *= sc;
                        }
                        /* b' and (m / x) b by the recurrences of J (n = 0) and I */
                        for (int m = 0; m <= M; m++) {
                            double lo = m > 0 ? b[m - 1] : (n == 0 ? -b[1] : b[1]);
                            db[m] = n == 0 ? 0.5 * (lo - b[m + 1]) : 0.5 * (lo + b[m + 1]);
                            tb[m] = n == 0 ? 0.5 * (lo + b[m + 1]) : 0.5 * (lo - b[m + 1]);
                        }
                        double complex ei = CMPLX(ca, -sa), em = 1; /* e^{-i m alpha} */
                        for (int m = 0; m <= M; m++) {
                            for (int sg = (m == 0 ? 1 : -1); sg <= 1; sg += 2) {
                                int mm = sg * m;
                                double complex E = sg > 0 ? em : conj(em);
                                double complex B = b[m] * E;
                                S[M + mm] += w * Z * B;
                                if (has_dip) {
                                    double complex Br = k * db[m] * E, Ba = -I * sg * k * tb[m] * E;
                                    double complex Bx = ca * Br - sa * Ba, By = sa * Br + ca * Ba;
                                    D[M + mm] += w * (nrm[2] * dZ * B + Z * (nrm[0] * Bx + nrm[1] * By));
                                }
                            }
                            em *= ei;
                        }
                    }
        const double complex *ds = dip + (size_t)p * nr, *ss = src + (size_t)p * nr;
        for (int m = 0; m < nm; m++) {
            double complex *a = A + (size_t)m * nr;
            for (int r = 0; r < nr; r++)
                a[r] += S[m] * ss[r] + (has_dip ? D[m] * ds[r] : 0);
        }
    }
}

void gf_field_expansion_circle(const gf_panel *panel, int np, double c[2], double *R_b)
{
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (int p = 0; p < np; p++)
        for (int v = 0; v < panel[p].nvertex; v++)
            for (int i = 0; i < 2; i++) {
                lo[i] = fmin(lo[i], panel[p].vertex[v][i]);
                hi[i] = fmax(hi[i], panel[p].vertex[v][i]);
            }
    c[0] = 0.5 * (lo[0] + hi[0]);
    c[1] = 0.5 * (lo[1] + hi[1]);
    *R_b = 0;
    for (int p = 0; p < np; p++)
        for (int v = 0; v < panel[p].nvertex; v++)
            *R_b = fmax(*R_b, hypot(panel[p].vertex[v][0] - c[0], panel[p].vertex[v][1] - c[1]));
}

/* The a-priori truncation of the expansion about e's circle (e->h, e->c, e->Rb, e->re set): the
 * modes (e->nmode, e->k; e->M and e->off allocated) and the orders Mp[nmode] of each (header,
 * "Orders are first taken ..."); *tbuf the work of 4 (EXP_MTRY + 8) doubles the caller frees. */
static int expansion_apriori(gf_field_expansion *e, double K, double depth, double k0, double tol, double **tbuf,
                             int **Mp_out, gf_error *err)
{
    *tbuf = NULL;
    *Mp_out = NULL;
    double d = e->re - e->Rb;
    /* a-priori modes: e^{-k_n (r_e - R_b)} >= 1e-3 tol */
    int nmax = 1;
    while (exp(-evanescent_root(nmax, K, depth) * d) >= 1e-3 * tol && nmax < 100000)
        nmax++;
    e->k = gf_malloc((size_t)nmax, sizeof *e->k, err);
    e->M = e->k ? gf_calloc((size_t)nmax, sizeof *e->M, err) : NULL;
    e->off = e->M ? gf_calloc((size_t)nmax, sizeof *e->off, err) : NULL;
    double *t1 = e->off ? gf_malloc(4 * (size_t)(EXP_MTRY + 8), sizeof *t1, err) : NULL;
    if (!t1)
        return err->code;
    double *t2 = t1 + (EXP_MTRY + 8), *t3 = t2 + (EXP_MTRY + 8), *t4 = t3 + (EXP_MTRY + 8);
    e->nmode = nmax;
    e->k[0] = k0;
    for (int n = 1; n < nmax; n++)
        e->k[n] = evanescent_root(n, K, depth);
    /* a-priori orders: the source bound b_m F_m(r_e) below 1e-3 tol of its largest, past k r_e,
     * and the functions of the second kind at R_b finite */
    int *Mp = malloc((size_t)nmax * sizeof *Mp);
    if (!Mp) {
        free(t1);
        return GF_ERROR(err, GF_ENOMEM, "field expansion: no memory");
    }
    double ref = 0;
    for (int n = 0; n < nmax; n++) {
        double k = e->k[n], wn = cabs(mode_weight(n, k, K, depth));
        int mcap = field_side(n, k, e->Rb, e->Rb, EXP_MTRY, t1, t2) - 1; /* finite at R_b */
        int mre = field_side(n, k, e->re, e->Rb, mcap, t3, t2);
        if (n == 0)
            bes_j(k * e->Rb, mre, t4);
        else
            bes_i_scaled(k * e->Rb, mre, t4); /* I_m(k R_b) e^{-k R_b} */
        int M = 0;
        for (int m = 0; m < mre; m++) {
            double t = wn * fabs(t4[m]) * t3[m];
            if (n == 0)
                ref = fmax(ref, t);
            M = m;
            if (m > k * e->re && t < 1e-3 * tol * ref)
                break;
        }
        Mp[n] = M;
    }
    *tbuf = t1;
    *Mp_out = Mp;
    return GF_OK;
}

long gf_field_expansion_terms(const gf_panel *panel, int np, double depth, double K, double k0, double tol,
                              double factor)
{
    if (!isfinite(depth) || !(K > 0) || !isfinite(K) || !(factor > 1) || !(tol > 0))
        return -1;
    gf_error err = {0};
    gf_field_expansion *e = gf_calloc(1, sizeof *e, &err);
    if (!e)
        return -1;
    e->h = depth;
    gf_field_expansion_circle(panel, np, e->c, &e->Rb);
    e->re = factor * e->Rb;
    double *t1 = NULL;
    int *Mp = NULL;
    long terms = -1;
    if (expansion_apriori(e, K, depth, k0, tol, &t1, &Mp, &err) == GF_OK) {
        terms = 0;
        for (int n = 0; n < e->nmode; n++)
            terms += 2L * Mp[n] + 1;
    }
    free(Mp);
    free(t1);
    gf_field_expansion_free(&e);
    return terms;
}

int gf_field_expansion_alloc(const gf_panel *panel, int np, const double complex *dip, const double complex *src,
                             int nr, double depth, double K, double k0, double tol, double factor, int threads,
                             gf_field_expansion **out, gf_error *err)
{
    *out = NULL;
    if (!isfinite(depth) || !(K > 0) || !isfinite(K))
        return GF_ERROR(err, GF_EUNSUPPORTED, "field expansion: finite depth and 0 < K < inf only");
    if (!(factor > 1) || !(tol > 0))
        return GF_ERROR(err, GF_EINVAL, "field expansion: radius factor %g (expected > 1), tolerance %g (> 0)", factor,
                        tol);
    gf_field_expansion *e = gf_calloc(1, sizeof *e, err);
    if (!e)
        return err->code;
    e->nr = nr;
    e->h = depth;
    gf_field_expansion_circle(panel, np, e->c, &e->Rb);
    e->re = factor * e->Rb;
    double q = 1 / factor;
    double *t1 = NULL;
    int *Mp = NULL;
    int rc = expansion_apriori(e, K, depth, k0, tol, &t1, &Mp, err);
    if (rc) {
        gf_field_expansion_free(&e);
        return rc;
    }
    const int nmax = e->nmode;
    double *t2 = t1 + (EXP_MTRY + 8), *t3 = t2 + (EXP_MTRY + 8);
    /* coefficients, modes on threads (each mode summed in panel order by one thread) */
    size_t tot = 0;
    size_t *aoff = malloc((size_t)nmax * sizeof *aoff);
    if (!aoff) {
        free(Mp);
        free(t1);
        gf_field_expansion_free(&e);
        return GF_ERROR(err, GF_ENOMEM, "field expansion: no memory");
    }
    for (int n = 0; n < nmax; n++) {
        aoff[n] = tot;
        tot += (size_t)(2 * Mp[n] + 1) * nr;
    }
    double complex *A = gf_calloc(tot, sizeof *A, err);
    if (!A) {
        free(aoff);
        free(Mp);
        free(t1);
        gf_field_expansion_free(&e);
        return err->code;
    }
    int failed = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads > 0 ? threads : omp_get_max_threads())
    for (int n = 0; n < nmax; n++) {
        int M = Mp[n];
        double *bw = malloc(3 * (size_t)(M + 2) * sizeof *bw);
        double complex *sw = malloc(2 * (size_t)(2 * M + 1) * sizeof *sw);
        if (!bw || !sw) {
#pragma omp atomic write
            failed = 1;
        } else {
            mode_coefficients(panel, np, dip, src, nr, e, n, M, tol, q, A + aoff[n], bw, sw);
            double complex wgt = mode_weight(n, e->k[n], K, depth) / (4 * M_PI);
            for (size_t i = 0; i < (size_t)(2 * M + 1) * nr; i++)
                A[aoff[n] + i] *= wgt;
        }
        free(bw);
        free(sw);
    }
    if (failed) {
        free(A);
        free(aoff);
        free(Mp);
        free(t1);
        gf_field_expansion_free(&e);
        return GF_ERROR(err, GF_ENOMEM, "field expansion: no memory for the coefficients");
    }
    /* trimming (header): field scale Phi_r from the propagating mode on r_e, then every term kept
     * whose magnitude at r_e, with its geometric tail, exceeds tol Phi_r / nmode */
    double *phi2 = calloc((size_t)nr, sizeof *phi2);
    if (!phi2) {
        free(A);
        free(aoff);
        free(Mp);
        free(t1);
        gf_field_expansion_free(&e);
        return GF_ERROR(err, GF_ENOMEM, "field expansion: no memory");
    }
    field_side(0, e->k[0], e->re, e->Rb, Mp[0], t3, t2);
    for (int m = -Mp[0]; m <= Mp[0]; m++)
        for (int r = 0; r < nr; r++) {
            double complex a = A[aoff[0] + (size_t)(m + Mp[0]) * nr + r];
            phi2[r] += creal(a * conj(a)) * t3[abs(m)] * t3[abs(m)];
        }
    int last = 0;
    for (int n = 0; n < nmax; n++) {
        int M = Mp[n];
        field_side(n, e->k[n], e->re, e->Rb, M, t3, t2);
        int keep = -1;
        for (int m = -M; m <= M; m++)
            for (int r = 0; r < nr; r++) {
                double t = cabs(A[aoff[n] + (size_t)(m + M) * nr + r]) * t3[abs(m)] / (1 - q);
                if (phi2[r] > 0 && t > tol * sqrt(phi2[r]) / nmax)
                    keep = abs(m) > keep ? abs(m) : keep;
            }
        e->M[n] = keep;
        if (keep >= 0)
            last = n;
    }
    e->nmode = last + 1;
    tot = 0;
    for (int n = 0; n < e->nmode; n++) {
        if (e->M[n] < 0)
            e->M[n] = 0;
        e->off[n] = tot;
        tot += (size_t)(2 * e->M[n] + 1) * nr;
        e->mmax = e->M[n] > e->mmax ? e->M[n] : e->mmax;
    }
    e->A = gf_malloc(tot ? tot : 1, sizeof *e->A, err);
    if (e->A)
        for (int n = 0; n < e->nmode; n++)
            for (int m = -e->M[n]; m <= e->M[n]; m++)
                memcpy(e->A + e->off[n] + (size_t)(m + e->M[n]) * nr, A + aoff[n] + (size_t)(m + Mp[n]) * nr,
                       (size_t)nr * sizeof *A);
    free(phi2);
    free(A);
    free(aoff);
    free(Mp);
    free(t1);
    if (!e->A) {
        gf_field_expansion_free(&e);
        return err->code;
    }
    *out = e;
    return GF_OK;
}

/* ---- evaluation -------------------------------------------------------------------------------- */

int gf_field_expansion_covers(const gf_field_expansion *e, const double x[3])
{
    return hypot(x[0] - e->c[0], x[1] - e->c[1]) >= e->re;
}

size_t gf_field_expansion_work(const gf_field_expansion *e) { return 2 * (size_t)(e->mmax + 3) + 4 * (size_t)e->nr; }

void gf_field_expansion_size(const gf_field_expansion *e, int *nmode, int *mmax, double *r_e, double *R_b)
{
    *nmode = e->nmode;
    *mmax = e->mmax;
    *r_e = e->re;
    *R_b = e->Rb;
}

void gf_field_expansion_eval(const gf_field_expansion *e, const double x[3], double complex *phi,
                             double complex (*grad)[3], double complex *work)
{
    int nr = e->nr;
    double dx = x[0] - e->c[0], dy = x[1] - e->c[1], r = hypot(dx, dy), ct = dx / r, st = dy / r;
    double complex *F = work, *ac = work + 2 * (e->mmax + 3);
    double *fr = (double *)(work + (e->mmax + 3)); /* 2 (mmax + 3) doubles */
    double complex *gr = ac + nr, *gt = gr + nr, *gz = gt + nr;
    for (int q = 0; q < nr; q++)
        phi[q] = gr[q] = gt[q] = gz[q] = 0;
    for (int n = 0; n < e->nmode; n++) {
        int M = e->M[n];
        double k = e->k[n], Z, dZ;
        mode_z(n, k, e->h, x[2], &Z, &dZ);
        /* F_m(r) = H_m(k r) (n = 0) or K_m(k r) e^{k R_b} */
        if (n == 0) {
            double *Jr = fr, *Yr = fr + (M + 2);
            bes_j(k * r, M, Jr);
            bes_y(k * r, M, Yr);
            for (int m = 0; m <= M + 1; m++)
                F[m] = CMPLX(Jr[m], -Yr[m]);
        } else {
            bes_k_scaled(k * r, M, fr);
            double s = exp(-k * (r - e->Rb));
            for (int m = 0; m <= M + 1; m++)
                F[m] = fr[m] * s;
        }
        for (int q = 0; q < nr; q++)
            ac[q] = 0;
        const double complex *A = e->A + e->off[n];
        double complex ei = CMPLX(ct, st), em = 1;
        for (int m = 0; m <= M; m++) {
            /* F'_m by the recurrences of H (J-type) and K */
            double complex lo = m > 0 ? F[m - 1] : (n == 0 ? -F[1] : F[1]);
            double complex dF = n == 0 ? 0.5 * (lo - F[m + 1]) : -0.5 * (lo + F[m + 1]);
            for (int sg = (m == 0 ? 1 : -1); sg <= 1; sg += 2) {
                int mm = sg * m;
                double complex E = sg > 0 ? em : conj(em);
                double complex t0 = F[m] * E, tr = k * dF * E, tt = I * mm / r * F[m] * E;
                const double complex *a = A + (size_t)(mm + M) * nr;
                if (grad)
                    for (int q = 0; q < nr; q++) {
                        ac[q] += a[q] * t0;
                        gr[q] += Z * a[q] * tr;
                        gt[q] += Z * a[q] * tt;
                    }
                else
                    for (int q = 0; q < nr; q++)
                        ac[q] += a[q] * t0;
            }
            em *= ei;
        }
        for (int q = 0; q < nr; q++) {
            phi[q] += Z * ac[q];
            gz[q] += dZ * ac[q];
        }
    }
    if (grad)
        for (int q = 0; q < nr; q++) {
            grad[q][0] = ct * gr[q] - st * gt[q];
            grad[q][1] = st * gr[q] + ct * gt[q];
            grad[q][2] = gz[q];
        }
}
