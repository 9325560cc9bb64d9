/* Viscous roll damping: linear, quadratic, Ikeda components at zero speed (see roll_damping.h).
 * Sign convention throughout: OG > 0 when the roll axis lies BELOW the still waterline
 * (Ikeda; Kawahara, Maekawa & Ikeda 2009). */
#include "bodies/roll_damping.h"

#include <math.h>

#define GF_PI 3.14159265358979323846

double gf_roll_damping_moment(const gf_roll_damping *d, double phi_dot)
{
    return -d->linear * phi_dot - d->quadratic * fabs(phi_dot) * phi_dot;
}

/* Equal energy per cycle: int_0^T B2 |phi'|^3 dt = (8/(3 pi)) w phi_a B2 * int_0^T phi'^2 dt
 * for phi = phi_a sin(w t). */
double gf_roll_damping_equivalent(const gf_roll_damping *d, double omega, double phi_a)
{
    return d->linear + 8.0 / (3.0 * GF_PI) * omega * phi_a * d->quadratic;
}

double gf_roll_damping_quadratic_from_equivalent(double B_eq, double omega, double phi_a)
{
    return B_eq / (8.0 / (3.0 * GF_PI) * omega * phi_a);
}

void gf_ikeda_hull_default(gf_ikeda_hull *h)
{
    h->length = 32.2;
    h->breadth = 9.1;
    h->draft = 3.8;
    h->block_coefficient = 0.45;
    h->midship_coefficient = 0.85;
    /* KB ~ 0.55 d = 2.1 m, BM = I_T / V ~ 1.9 m, so KM ~ 4.0 m and KG = KM - GM ~ 3.0 m:
       G about 0.8 m below the waterline. An estimate (the paper gives only GM). */
    h->og = 0.8;
    h->bilge_radius = 0.0;
    h->bk_length = 10.0; /* assumption: the paper says the bilge keels were modelled but not their size */
    h->bk_breadth = 0.3;
    h->rho = 1025.0;
    h->nu = 1.14e-6;
}

int gf_ikeda_check(const gf_ikeda_hull *h, gf_error *err)
{
    if (!(h->length > 0 && h->breadth > 0 && h->draft > 0))
        return GF_ERROR(err, GF_EINVAL, "ikeda: L %g, B %g, d %g must be positive", h->length, h->breadth, h->draft);
    if (!(h->block_coefficient > 0 && h->block_coefficient <= 1) ||
        !(h->midship_coefficient > GF_PI / 4 * 0.5 && h->midship_coefficient < 1.0))
        return GF_ERROR(err, GF_EINVAL, "ikeda: Cb %g must lie in (0, 1], Cm %g in (0.39, 1)", h->block_coefficient,
                        h->midship_coefficient);
    if (!(h->og < h->draft))
        return GF_ERROR(err, GF_EINVAL, "ikeda: roll axis OG %g m must lie above the keel (draft %g m)", h->og,
                        h->draft);
    if (!(h->bk_length >= 0 && h->bk_breadth >= 0) || !(h->rho > 0) || !(h->nu > 0) || !(h->bilge_radius >= 0))
        return GF_ERROR(err, GF_EINVAL, "ikeda: bilge keel %g x %g m, rho %g, nu %g, bilge radius %g invalid",
                        h->bk_length, h->bk_breadth, h->rho, h->nu, h->bilge_radius);
    return GF_OK;
}

/* Kato (1958) laminar skin friction of an oscillating surface, as in Ikeda/Himeno (1981) Eq. (3.2):
 * C_f = 1.328 Re^-1/2 with Re = 0.512 (r_f phi_a)^2 w / nu; ITTC (2011) adds 0.014 Re^-0.114. */
double gf_ikeda_friction_kato(double rho, double nu, double S, double r_f, double omega, double phi_a, int turbulent)
{
    const double Re = 0.512 * (r_f * phi_a) * (r_f * phi_a) * omega / nu;
    double Cf = 1.328 / sqrt(Re);
    if (turbulent)
        Cf += 0.014 * pow(Re, -0.114);
    return 4.0 / (3.0 * GF_PI) * rho * S * r_f * r_f * r_f * phi_a * omega * Cf;
}

/* Lewis form: x + i y = M [ zeta + a1 / zeta + a3 / zeta^3 ]; half-breadth M (1 + a1 + a3),
 * draft M (1 - a1 + a3). Given H0 = (B/2)/d and sigma (Lewis 1929; e.g. Journee & Massie 2001 Eq. 3.75):
 * c1 = (3 + 4 sigma/pi) + (1 - 4 sigma/pi) ((H0 - 1)/(H0 + 1))^2,
 * a3 = (-c1 + 3 + sqrt(9 - 2 c1)) / c1, a1 = (H0 - 1)(a3 + 1) / (H0 + 1). */
void gf_lewis_coefficients(double H0, double sigma, double *a1, double *a3)
{
    const double r = (H0 - 1.0) / (H0 + 1.0);
    const double c1 = (3.0 + 4.0 * sigma / GF_PI) + (1.0 - 4.0 * sigma / GF_PI) * r * r;
    double disc = 9.0 - 2.0 * c1;
    if (disc < 0.0)
        disc = 0.0; /* outside the Lewis range: the closest Lewis form */
    *a3 = (-c1 + 3.0 + sqrt(disc)) / c1;
    *a1 = r * (*a3 + 1.0);
}

double gf_lewis_sigma(double a1, double a3)
{
    return GF_PI / 4.0 * (1.0 - a1 * a1 - 3.0 * a3 * a3) / ((1.0 + a3) * (1.0 + a3) - a1 * a1);
}

static double lewis_r(double M, double a1, double a3, double psi)
{
    const double u = (1.0 + a1) * sin(psi) - a3 * sin(3.0 * psi);
    const double v = (1.0 - a1) * cos(psi) + a3 * cos(3.0 * psi);
    return M * sqrt(u * u + v * v);
}

/* Ikeda's empirical bilge radius (Himeno 1981): R_b = 2 d sqrt(H0 (sigma - 1) / (pi - 4)),
 * limited to d (H0 >= 1) or B/2 (H0 < 1). */
static double bilge_radius_estimate(double B, double d, double sigma)
{
    const double H0 = B / (2.0 * d);
    double s = sigma < 0.99 ? sigma : 0.99;
    double R = 2.0 * d * sqrt(H0 * (s - 1.0) / (GF_PI - 4.0));
    if (H0 >= 1.0 && R > d)
        R = d;
    if (H0 < 1.0 && R > 0.5 * B)
        R = 0.5 * B;
    return R;
}

/* Ikeda (1978), eddy-making damping of a naked section at zero speed (Himeno 1981 Eqs. 3.9-3.14):
 *   B_E' = 4/(3 pi) rho d^4 w phi_a C_R  (per unit length),
 *   C_R = (r_max/d)^2 C_p [ (1 - f1 R_b/d)(1 - OG/d - f1 R_b/d) + f2 (H0 - f1 R_b/d)^2 ],
 *   C_p = 1/2 (0.87 e^-gamma - 4 e^(-0.187 gamma) + 3),
 *   gamma = sqrt(pi) f3 (r_max + 2 M / H sqrt(A^2 + B^2)) / (2 d (1 - OG/d) sqrt(H0' sigma')),
 *   f1 = 1/2 (1 + tanh(20 (sigma - 0.7))), f2 = 1/2 (1 - cos(pi sigma)) - 1.5 (1 - e^(-5 (1 - sigma))) sin^2(pi sigma),
 *   f3 = 1 + 4 exp(-1.65e5 (1 - sigma)^2), H0' = H0 / (1 - OG/d), sigma' = (sigma - OG/d) / (1 - OG/d),
 * with r_max the largest distance of the Lewis contour from its centre (at psi = 0 or
 * psi = 1/2 acos(a1 (1 + a3) / (4 a3))). */
double gf_ikeda_eddy_coefficient(double B, double d, double sigma, double og, double R_b)
{
    const double H0 = B / (2.0 * d);
    double a1, a3;
    gf_lewis_coefficients(H0, sigma, &a1, &a3);
    const double M = 0.5 * B / (1.0 + a1 + a3);
    double psi = 0.0, rmax = lewis_r(M, a1, a3, 0.0);
    if (a3 != 0.0) {
        double c = a1 * (1.0 + a3) / (4.0 * a3);
        if (fabs(c) <= 1.0) {
            double psi2 = 0.5 * acos(c), r2 = lewis_r(M, a1, a3, psi2);
            if (r2 > rmax) {
                rmax = r2;
                psi = psi2;
            }
        }
    }
    const double A = -2.0 * a3 * cos(5.0 * psi) + a1 * (1.0 - a3) * cos(3.0 * psi) +
                     ((6.0 - 3.0 * a1) * a3 * a3 + (a1 * a1 - 3.0 * a1) * a3 + a1 * a1) * cos(psi);
    const double Bc = -2.0 * a3 * sin(5.0 * psi) + a1 * (1.0 - a3) * sin(3.0 * psi) +
                      ((6.0 + 3.0 * a1) * a3 * a3 + (a1 * a1 + 3.0 * a1) * a3 + a1 * a1) * sin(psi);
    const double H = 1.0 + a1 * a1 + 9.0 * a3 * a3 + 2.0 * a1 * (1.0 - 3.0 * a3) * cos(2.0 * psi) -
                     6.0 * a3 * cos(4.0 * psi);
    const double f1 = 0.5 * (1.0 + tanh(20.0 * (sigma - 0.7)));
    const double sp = sin(GF_PI * sigma);
    const double f2 = 0.5 * (1.0 - cos(GF_PI * sigma)) - 1.5 * (1.0 - exp(-5.0 * (1.0 - sigma))) * sp * sp;
    const double f3 = 1.0 + 4.0 * exp(-1.65e5 * (1.0 - sigma) * (1.0 - sigma));
    const double q = 1.0 - og / d;
    const double H0p = H0 / q, sigp = (sigma - og / d) / q;
    const double vmax = f3 * (rmax + 2.0 * M / H * sqrt(A * A + Bc * Bc));
    const double gamma = sqrt(GF_PI) * vmax / (2.0 * d * q * sqrt(H0p * sigp));
    const double Cp = 0.5 * (0.87 * exp(-gamma) - 4.0 * exp(-0.187 * gamma) + 3.0);
    const double rb = f1 * R_b / d;
    return (rmax / d) * (rmax / d) * Cp * ((1.0 - rb) * (q - rb) + f2 * (H0 - rb) * (H0 - rb));
}

int gf_ikeda_estimate(const gf_ikeda_hull *h, double omega, double phi_a, gf_ikeda_components *c, gf_error *err)
{
    int rc = gf_ikeda_check(h, err);
    if (rc)
        return rc;
    if (!(omega > 0.0) || !(phi_a > 0.0))
        return GF_ERROR(err, GF_EINVAL, "ikeda: frequency %g rad/s and roll amplitude %g rad must be positive", omega,
                        phi_a);
    const double L = h->length, B = h->breadth, d = h->draft, Cb = h->block_coefficient, s = h->midship_coefficient;
    const double OG = h->og, rho = h->rho, H0 = B / (2.0 * d);

    /* Friction (Kato, Ikeda): S_F = L (1.7 d + Cb B),
       r_f = [(0.887 + 0.145 Cb)(S_F / L) - 2 OG] / pi (OG downward positive). */
    c->wetted_surface = L * (1.7 * d + Cb * B);
    c->r_f = ((0.887 + 0.145 * Cb) * (c->wetted_surface / L) - 2.0 * OG) / GF_PI;
    c->friction = gf_ikeda_friction_kato(rho, h->nu, c->wetted_surface, c->r_f, omega, phi_a, 1);

    /* Eddy (Ikeda 1978) of the midship section over the prismatic length L Cb / Cm (approximation). */
    c->bilge_radius = h->bilge_radius > 0.0 ? h->bilge_radius : bilge_radius_estimate(B, d, s);
    gf_lewis_coefficients(H0, s, &c->lewis_a1, &c->lewis_a3);
    c->eddy_coefficient = gf_ikeda_eddy_coefficient(B, d, s, OG, c->bilge_radius);
    const double L_eff = L * Cb / s;
    c->eddy = 4.0 / (3.0 * GF_PI) * rho * pow(d, 4) * omega * phi_a * c->eddy_coefficient * L_eff;

    /* Bilge keels (Ikeda, Komatsu, Himeno & Tanaka 1976; Himeno 1981 Eqs. 3.15-3.24), a pair of keels at the
       45-degree point of the bilge circle, r_b = d sqrt((H0 - 0.293 R_b/d)^2 + (1 - OG/d - 0.293 R_b/d)^2). */
    const double Rb = c->bilge_radius, m1 = Rb / d;
    c->r_b = d * hypot(H0 - (1.0 - sqrt(0.5)) * m1, 1.0 - OG / d - (1.0 - sqrt(0.5)) * m1);
    c->bk_normal = c->bk_pressure = 0.0;
    if (h->bk_length > 0.0 && h->bk_breadth > 0.0) {
        const double lbk = h->bk_length, bbk = h->bk_breadth, rb = c->r_b;
        /* flow speed-up at the bilge */
        const double f = 1.0 + 0.3 * exp(-160.0 * (1.0 - s));
        /* Normal force: B_BKN = 8/(3 pi) rho r_b^3 l_BK b_BK w phi_a f^2 C_D,
           C_D = 22.5 b_BK / (pi r_b phi_a f) + 2.4 (Keulegan-Carpenter dependence). */
        const double CD = 22.5 * bbk / (GF_PI * rb * phi_a * f) + 2.4;
        c->bk_normal = 8.0 / (3.0 * GF_PI) * rho * rb * rb * rb * lbk * bbk * omega * phi_a * f * f * CD;
        /* Hull pressure: B_BKH = 4/(3 pi) rho r_b^2 d^2 w phi_a f^2 l_BK (-A C_p- + B C_p+),
           C_p+ = 1.2, C_p- = -22.5 b_BK / (pi r_b phi_a f) - 1.2, pressure over a girth
           S0 = 0.3 pi f r_b phi_a + 1.95 b_BK behind the keel; A and B are the girth integrals of
           Ikeda's idealised pressure distribution over a section with a circular bilge (m1..m8). */
        const double m2 = OG / d, m3 = 1.0 - m1 - m2, m4 = H0 - m1;
        const double den = (H0 - 0.215 * m1) * (1.0 - 0.215 * m1);
        const double m5 = (0.414 * H0 + 0.0651 * m1 * m1 - (0.382 * H0 + 0.0106) * m1) / den;
        const double m6 = (0.414 * H0 + 0.0651 * m1 * m1 - (0.382 + 0.0106 * H0) * m1) / den;
        const double S0 = 0.3 * GF_PI * f * rb * phi_a + 1.95 * bbk;
        double m7, m8;
        if (S0 > 0.25 * GF_PI * Rb) {
            m7 = S0 / d - 0.25 * GF_PI * m1;
            m8 = m7 + 0.414 * m1;
        } else {
            m7 = 0.0;
            m8 = m7 + 1.414 * m1 * (1.0 - cos(Rb > 0.0 ? S0 / Rb : 0.0));
        }
        const double Aint = (m3 + m4) * m8 - m7 * m7;
        const double Bint = m4 * m4 * m4 / (3.0 * (H0 - 0.215 * m1)) +
                            (1.0 - m1) * (1.0 - m1) * (2.0 * m3 - m2) / (6.0 * (1.0 - 0.215 * m1)) +
                            m1 * (m3 * m5 + m4 * m6);
        const double Cpp = 1.2, Cpm = -22.5 * bbk / (GF_PI * rb * phi_a * f) - 1.2;
        c->bk_pressure = 4.0 / (3.0 * GF_PI) * rho * rb * rb * d * d * omega * phi_a * f * f * lbk *
                         (-Aint * Cpm + Bint * Cpp);
    }
    /* Lift: proportional to forward speed (Ikeda 1978 hull lift), zero here. */
    c->lift = 0.0;
    c->total = c->friction + c->eddy + c->bk_normal + c->bk_pressure + c->lift;
    return GF_OK;
}
