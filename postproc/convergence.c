#include "postproc/convergence.h"

#include <math.h>

/* Right side of (1) as a function of p. */
static double ratio(double hc, double hm, double hf, double p)
{
    return (pow(hc, p) - pow(hm, p)) / (pow(hm, p) - pow(hf, p));
}

void gf_richardson_estimate(const double h[3], const double f[3], gf_richardson *r)
{
    r->status = GF_RICHARDSON_BAD_INPUT;
    r->order = r->extrapolated = r->gci_fine = NAN;
    r->rel_change = NAN;
    for (int k = 0; k < 3; k++)
        if (!isfinite(h[k]) || !isfinite(f[k]) || h[k] <= 0)
            return;
    if (!(h[0] > h[1] && h[1] > h[2]))
        return;
    double ecm = f[1] - f[0], emf = f[2] - f[1];
    r->rel_change = f[2] != 0 ? fabs(emf) / fabs(f[2]) : NAN;
    double scale = fmax(fabs(f[0]), fmax(fabs(f[1]), fabs(f[2])));
    if (fabs(emf) <= 1e-13 * scale) {
        r->status = GF_RICHARDSON_CONVERGED;
        return;
    }
    double target = ecm / emf;
    if (!(target > 0)) {
        r->status = GF_RICHARDSON_OSCILLATORY;
        return;
    }
    /* ratio(p) increases with p from its limit at p -> 0, ln(hc/hm)/ln(hm/hf), upwards. */
    double lo = 1e-6, hi = 30.0;
    double flo = ratio(h[0], h[1], h[2], lo) - target, fhi = ratio(h[0], h[1], h[2], hi) - target;
    if (flo >= 0 || fhi <= 0) {
        r->status = GF_RICHARDSON_DIVERGENT;
        return;
    }
    for (int it = 0; it < 200 && hi - lo > 1e-13 * hi; it++) {
        double mid = 0.5 * (lo + hi);
        if (ratio(h[0], h[1], h[2], mid) - target < 0)
            lo = mid;
        else
            hi = mid;
    }
    double p = 0.5 * (lo + hi);
    double rf = pow(h[1] / h[2], p) - 1.0;
    r->status = GF_RICHARDSON_MONOTONE;
    r->order = p;
    r->extrapolated = f[2] + emf / rf;
    r->gci_fine = f[2] != 0 ? 1.25 * fabs(emf / f[2]) / rf : NAN;
}

const char *gf_richardson_status_name(int status)
{
    switch (status) {
    case GF_RICHARDSON_MONOTONE: return "monotone";
    case GF_RICHARDSON_CONVERGED: return "converged";
    case GF_RICHARDSON_OSCILLATORY: return "oscillatory";
    case GF_RICHARDSON_DIVERGENT: return "divergent";
    default: return "bad input";
    }
}
