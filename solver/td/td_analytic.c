#include "solver/td/td_analytic.h"

#include <complex.h>
#include <math.h>
#include <string.h>

double complex gf_analytic_K_hat(const gf_analytic_ship *s, int i, double w)
{
    const gf_analytic_mode *m = &s->mode[i];
    double complex sum = 0.0, jw = I * w;
    for (int q = 0; q < GF_ANALYTIC_TERMS; q++)
        if (m->k[q] != 0.0)
            sum += m->k[q] * jw / (jw * jw + 2.0 * m->zeta[q] * m->omega0[q] * jw + m->omega0[q] * m->omega0[q]);
    return sum;
}

double gf_analytic_K(const gf_analytic_ship *s, int i, double t)
{
    const gf_analytic_mode *m = &s->mode[i];
    double sum = 0.0;
    for (int q = 0; q < GF_ANALYTIC_TERMS; q++) {
        if (m->k[q] == 0.0)
            continue;
        double a = m->zeta[q] * m->omega0[q], wd = m->omega0[q] * sqrt(1.0 - m->zeta[q] * m->zeta[q]);
        sum += m->k[q] * exp(-a * t) * (cos(wd * t) - a / wd * sin(wd * t));
    }
    return sum;
}

int gf_analytic_hydro(const gf_analytic_ship *s, gf_hydro **out, gf_error *err)
{
    *out = NULL;
    if (s->nfreq < 2 || !(s->omega_max > s->omega_min) || !(s->omega_min > 0.0))
        return GF_ERROR(err, GF_EINVAL, "analytic ship: need nfreq >= 2 and 0 < omega_min < omega_max");
    for (int i = 0; i < 6; i++)
        for (int q = 0; q < GF_ANALYTIC_TERMS; q++)
            if (s->mode[i].k[q] != 0.0 && !(s->mode[i].zeta[q] > 0.0 && s->mode[i].zeta[q] < 1.0 && s->mode[i].omega0[q] > 0.0))
                return GF_ERROR(err, GF_EINVAL, "analytic ship mode %d term %d: need 0 < zeta < 1, omega0 > 0", i + 1, q);
    gf_hydro *h = gf_hydro_alloc(s->nfreq, 1, err);
    if (h == NULL)
        return GF_ENOMEM;
    h->heading[0] = s->heading;
    h->has_limits = 1;
    for (int i = 0; i < 6; i++) {
        const gf_analytic_mode *m = &s->mode[i];
        h->mass[i * 6 + i] = m->mass;
        h->restoring[i * 6 + i] = m->restoring;
        h->added_mass_inf[i * 6 + i] = m->added_mass_inf;
        double a0 = m->added_mass_inf;
        for (int q = 0; q < GF_ANALYTIC_TERMS; q++)
            if (m->k[q] != 0.0)
                a0 += m->k[q] / (m->omega0[q] * m->omega0[q]);
        h->added_mass_zero[i * 6 + i] = a0;
    }
    for (int f = 0; f < s->nfreq; f++) {
        double w = s->omega_min + (s->omega_max - s->omega_min) * f / (s->nfreq - 1);
        h->omega[f] = w;
        for (int i = 0; i < 6; i++) {
            double complex K = gf_analytic_K_hat(s, i, w);
            h->damping[gf_hydro_ij(f, i, i)] = creal(K);
            h->added_mass[gf_hydro_ij(f, i, i)] = s->mode[i].added_mass_inf + cimag(K) / w;
            double complex X = s->mode[i].x * exp(-(w / s->omega_x) * (w / s->omega_x)) * cexp(-I * w * s->mode[i].tau);
            h->excitation[gf_hydro_fhm(h, f, 0, i)] = X;
            h->froude_krylov[gf_hydro_fhm(h, f, 0, i)] = X;
        }
    }
    *out = h;
    return GF_OK;
}

void gf_analytic_ship_default(gf_analytic_ship *s)
{
    memset(s, 0, sizeof *s);
    /* Displacement ~600 t, roll inertia 2.37e6 kg m^2 (the paper's tug), GM ~1.05 m. */
    const double mass = 6.0e5, rho_g_awp = 1025 * 9.81 * 32.2 * 9.1 * 0.8;
    const double c44 = 6.0e5 * 9.81 * 1.052;
    gf_analytic_mode def[6] = {
        {mass, 0.0, 0.08 * mass, {2.0e4, 0}, {0.6, 0}, {1.5, 0}, 2.0e4, 0.3},
        {mass, 0.0, 0.9 * mass, {6.0e5, 1.0e5}, {0.5, 0.4}, {1.8, 3.5}, 1.5e5, 0.0},
        {mass, rho_g_awp, 0.9 * mass, {1.2e6, 0}, {0.6, 0}, {2.2, 0}, 2.3e6, 0.05},
        {2.0e6, c44, 0.37e6, {3.6e5, 2.0e4}, {0.3, 0.5}, {2.2, 4.0}, 1.2e6, 0.02},
        {1.2e7, 1.2e8, 0.8e7, {2.0e7, 0}, {0.6, 0}, {2.5, 0}, 1.0e6, 0.4},
        {1.2e7, 0.0, 0.3e7, {2.0e6, 0}, {0.6, 0}, {2.0, 0}, 1.0e5, 0.4},
    };
    memcpy(s->mode, def, sizeof def);
    s->omega_x = 4.0;
    s->nfreq = 60;
    s->omega_min = 0.1;
    s->omega_max = 6.0;
    s->heading = 90.0;
}
