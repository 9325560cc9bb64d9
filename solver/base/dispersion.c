#include "solver/base/dispersion.h"

#include <math.h>

/* k h from x tanh x = a (a = K h, K = w^2 / g) by Newton's method on f(x) = x tanh x - a,
 * which is convex and increasing for x > 0: from the guess a / tanh a (a >= 1; for x tanh x
 * ~ x for large x) or sqrt(a) (1 + a / 6) (the series x^2 - x^4 / 3 = a for small a), the
 * iterates decrease monotonically to the root after at most one step. Only tanh is
 * evaluated, never cosh or sinh, so nothing overflows for any k h; the loop stops when the
 * step vanishes, and is bounded because in the last ulp the iterates may alternate between
 * two neighbours of the root. */
double gf_dispersion_kh(double a)
{
    if (!(a > 0))
        return a == 0 ? 0.0 : NAN; /* the long-wave limit (or no answer) */
    if (isinf(a))
        return INFINITY;
    double x = a >= 1.0 ? a / tanh(a) : sqrt(a) * (1.0 + a / 6.0);
    if (x < sqrt(a))
        x = sqrt(a);
    for (int it = 0; it < 100; it++) {
        double t = tanh(x), f = x * t - a, fp = t + x * (1.0 - t * t);
        double dx = f / fp;
        x -= dx;
        if (fabs(dx) <= 1e-16 * x)
            break;
    }
    return x;
}

double gf_wavenumber(double omega, double depth, double g)
{
    double k0 = omega * omega / g;
    /* tanh(k h) rounds to 1 for k h > 19.1: the deep-water root k0 is then exact (and taken as
     * it is, not as (k0 h) / h) */
    if (!isfinite(depth) || k0 * depth > 20.0)
        return k0;
    return gf_dispersion_kh(k0 * depth) / depth;
}

double gf_group_velocity(double omega, double k, double depth, double g)
{
    if (!(k > 0))
        return isinf(depth) ? INFINITY : sqrt(g * depth); /* long-wave limits */
    double kh = k * depth;
    if (isinf(depth) || kh > 350)
        return omega / (2 * k); /* = g / (2 w) with w^2 = g k */
    /* C_g = (w / 2k) (1 + 2kh / sinh 2kh) */
    return omega / (2 * k) * (1 + 2 * kh / sinh(2 * kh));
}
