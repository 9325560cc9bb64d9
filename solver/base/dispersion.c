#include "solver/base/dispersion.h"

#include <math.h>

double gf_wavenumber(double omega, double depth, double g)
{
    double k0 = omega * omega / g;
    if (!isfinite(depth) || k0 * depth > 20.0)
        return k0;
    /* Newton on f(k) = k tanh(k h) - k0 from the shallow-water guess. */
    double k = omega / sqrt(g * depth);
    if (k < k0)
        k = k0;
    for (int it = 0; it < 50; it++) {
        double t = tanh(k * depth);
        double f = k * t - k0;
        double df = t + k * depth * (1.0 - t * t);
        double dk = f / df;
        k -= dk;
        if (fabs(dk) < 1e-14 * k)
            break;
    }
    return k;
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
