/* The paper's roll model (Li et al. 2022, Section 4); decisions documented in paper_model.h. */
#include "bodies/paper_model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bodies/roll_model.h"
#include "solver/base/dispersion.h"

#define GF_PI 3.14159265358979323846

void gf_paper_params_default(gf_paper_params *p)
{
    memset(p, 0, sizeof *p);
    p->roll_inertia = 2370000.0; /* Table 2 */
    p->damping = 53360.0;        /* Table 2 */
    p->displacement = 0.0;       /* from dimensions */
    p->length = 32.2;
    p->breadth = 9.1;
    p->draft = 3.8;
    p->block_coefficient = 0.45;
    p->rho = 1025.0;
    p->g = 9.81;
    p->gm = 1.052;               /* Table 2 */
    p->spin_inertia = 1275.0;    /* Table 1 */
    p->spin_rpm = 2000.0;        /* Table 1 */
    p->spin_units = GF_PAPER_SPIN_RAD_S;
    p->wave_height = 1.5;
    p->wave_period = 3.0;        /* Section 4.2 */
    p->depth = INFINITY;
    p->slope_factor = 1.0;
    p->alpha = 9.545;            /* Section 4.2 */
    p->chi = 1.2;
    gf_controller_params cp;
    gf_controller_params_default(&cp);
    memcpy(p->gamma, cp.gamma, sizeof p->gamma);
    memcpy(p->rate_threshold, cp.rate_threshold, sizeof p->rate_threshold);
    p->window = 0.0;
    p->gyro_on = 100.0;
    p->gyro_off = 200.0;
    p->duration = 200.0;
    p->dt = 0.005;
    p->metric_split = 100.0;
}

int gf_paper_model_derived(const gf_paper_params *p, double *D, double *alpha_m0, double *k, double *H, gf_error *err)
{
    if (!(p->roll_inertia > 0.0) || !(p->damping >= 0.0) || !(p->gm > 0.0) || !(p->spin_inertia >= 0.0) ||
        !(p->spin_rpm >= 0.0))
        return GF_ERROR(err, GF_EINVAL,
                        "paper model: roll inertia %g > 0, damping %g >= 0, GM %g > 0, J_R %g >= 0, spin %g r/min >= 0 "
                        "required",
                        p->roll_inertia, p->damping, p->gm, p->spin_inertia, p->spin_rpm);
    if (!(p->wave_period > 0.0) || !(p->wave_height >= 0.0) || !(p->depth > 0.0) || !(p->slope_factor >= 0.0))
        return GF_ERROR(err, GF_EINVAL,
                        "paper model: wave period %g s > 0, height %g m >= 0, depth %g m > 0, slope factor %g >= 0 "
                        "required",
                        p->wave_period, p->wave_height, p->depth, p->slope_factor);
    if (p->spin_units != GF_PAPER_SPIN_RAD_S && p->spin_units != GF_PAPER_SPIN_RPM_AS_RAD_S)
        return GF_ERROR(err, GF_EINVAL, "paper model: spin units %d unknown", p->spin_units);
    double Dw = p->displacement;
    if (Dw == 0.0) {
        if (!(p->length > 0.0 && p->breadth > 0.0 && p->draft > 0.0 && p->block_coefficient > 0.0 &&
              p->block_coefficient <= 1.0))
            return GF_ERROR(err, GF_EINVAL,
                            "paper model: displacement 0 needs L %g, B %g, T %g > 0 and Cb %g in (0, 1]", p->length,
                            p->breadth, p->draft, p->block_coefficient);
        Dw = p->rho * p->g * p->block_coefficient * p->length * p->breadth * p->draft;
    }
    if (!(Dw > 0.0))
        return GF_ERROR(err, GF_EINVAL, "paper model: displacement (weight) %g N must be positive", Dw);
    const double w = 2.0 * GF_PI / p->wave_period;
    const double kk = gf_wavenumber(w, p->depth, p->g);
    const double theta = p->spin_units == GF_PAPER_SPIN_RAD_S ? p->spin_rpm * 2.0 * GF_PI / 60.0 : p->spin_rpm;
    if (D)
        *D = Dw;
    if (k)
        *k = kk;
    if (alpha_m0)
        *alpha_m0 = p->slope_factor * kk * p->wave_height / 2.0;
    if (H)
        *H = p->spin_inertia * theta;
    return GF_OK;
}

void gf_paper_result_free(gf_paper_result *r)
{
    if (!r)
        return;
    gf_free_ptr(&r->t);
    gf_free_ptr(&r->phi);
    gf_free_ptr(&r->phi_dot);
    gf_free_ptr(&r->beta);
    gf_free_ptr(&r->beta_dot);
    gf_free_ptr(&r->moment);
    gf_free_ptr(&r->level);
    r->nt = 0;
}

typedef struct pm {
    double inertia, K, C, H, F, w, alpha, chi, gamma; /* gamma: held over the step; H = 0 while off */
    int on;
} pm;

/* y = (phi, phi', beta). beta' is given by Eq. (8) while the gyro works; else beta is held. */
static void pm_rhs(const pm *m, double t, const double *y, double *dy, double *moment)
{
    double bd = m->on ? m->gamma * m->alpha * y[1] - m->chi * y[2] : 0.0;
    double M = m->on ? -m->H * bd * cos(y[2]) : 0.0;
    dy[0] = y[1];
    dy[1] = (m->F * sin(m->w * t) - m->K * y[1] - m->C * y[0] + M) / m->inertia;
    dy[2] = bd;
    if (moment)
        *moment = M;
}

int gf_paper_model_run(const gf_paper_params *p, gf_paper_result *res, gf_error *err)
{
    memset(res, 0, sizeof *res);
    double D, a0, k, H;
    int rc = gf_paper_model_derived(p, &D, &a0, &k, &H, err);
    if (rc)
        return rc;
    if (!(p->dt > 0.0) || !(p->duration > p->dt) || !(p->gyro_off >= p->gyro_on) || !(p->chi >= 0.0) ||
        !(p->alpha >= 0.0))
        return GF_ERROR(err, GF_EINVAL,
                        "paper model: dt %g s > 0, duration %g s > dt, gyro_off %g >= gyro_on %g, alpha %g, chi %g >= "
                        "0 required",
                        p->dt, p->duration, p->gyro_off, p->gyro_on, p->alpha, p->chi);
    for (int i = 0; i + 1 < GF_PAPER_LEVELS - 1; i++)
        if (!(p->rate_threshold[i] < p->rate_threshold[i + 1]))
            return GF_ERROR(err, GF_EINVAL, "paper model: roll-rate thresholds must increase (%g then %g)",
                            p->rate_threshold[i], p->rate_threshold[i + 1]);
    const double C = D * p->gm;
    const double Tn = 2.0 * GF_PI * sqrt(p->roll_inertia / C);
    const double window = p->window > 0.0 ? p->window : 1.1 * Tn;
    pm m = {p->roll_inertia, p->damping, C, H, C * a0, 2.0 * GF_PI / p->wave_period, p->alpha, p->chi, 0.0, 0};
    const long nsteps = (long)floor(p->duration / p->dt + 0.5);
    const int nt = (int)nsteps + 1;
    const int nwin = (int)ceil(window / p->dt) + 1; /* samples in the window, including the current */
    res->t = gf_malloc((size_t)nt, sizeof(double), err);
    res->phi = gf_malloc((size_t)nt, sizeof(double), err);
    res->phi_dot = gf_malloc((size_t)nt, sizeof(double), err);
    res->beta = gf_malloc((size_t)nt, sizeof(double), err);
    res->beta_dot = gf_malloc((size_t)nt, sizeof(double), err);
    res->moment = gf_malloc((size_t)nt, sizeof(double), err);
    res->level = gf_malloc((size_t)nt, sizeof(int), err);
    int *deque = gf_malloc((size_t)nwin + 2, sizeof(int), err); /* indices of decreasing |phi'| (sliding max) */
    if (!res->t || !res->phi || !res->phi_dot || !res->beta || !res->beta_dot || !res->moment || !res->level ||
        !deque) {
        free(deque);
        gf_paper_result_free(res);
        return GF_ENOMEM;
    }
    res->nt = nt;
    gf_controller_params cp;
    gf_controller_params_default(&cp);
    memcpy(cp.gamma, p->gamma, sizeof cp.gamma);
    memcpy(cp.rate_threshold, p->rate_threshold, sizeof cp.rate_threshold);

    double y[3] = {0.0, 0.0, 0.0}, k1[3], k2[3], k3[3], k4[3], tmp[3];
    int head = 0, tail = 0; /* deque as a ring: [head, tail) */
    const int cap = nwin + 2; /* one slot more than the most the deque holds (nwin + 1) */
    double beta_max = 0.0;
    for (long n = 0; n <= nsteps; n++) {
        const double t = (double)n * p->dt;
        res->phi_dot[n] = y[1];
        /* Sliding maximum of |phi'| over (t - tau, t] (Eq. 11) with a monotone deque. */
        while (head != tail && fabs(res->phi_dot[deque[(tail - 1 + cap) % cap]]) <= fabs(y[1]))
            tail = (tail - 1 + cap) % cap;
        deque[tail] = (int)n;
        tail = (tail + 1) % cap;
        while ((long)deque[head] <= n - nwin)
            head = (head + 1) % cap;
        const double pmax = fabs(res->phi_dot[deque[head]]);
        m.on = t >= p->gyro_on - 1e-9 * p->dt && t < p->gyro_off - 1e-9 * p->dt;
        int level = gf_controller_paper_level(&cp, pmax);
        m.gamma = p->gamma[level];
        double dy[3], M;
        pm_rhs(&m, t, y, dy, &M);
        res->t[n] = t;
        res->phi[n] = y[0];
        res->beta[n] = y[2];
        res->beta_dot[n] = dy[2];
        res->moment[n] = M;
        res->level[n] = m.on ? level : -1;
        if (fabs(y[2]) > beta_max)
            beta_max = fabs(y[2]);
        if (!isfinite(y[0]) || !isfinite(y[1]) || !isfinite(y[2])) {
            free(deque);
            gf_paper_result_free(res);
            return GF_ERROR(err, GF_ENUMERIC, "paper model: state not finite at t = %g s (step %g s too large?)", t,
                            p->dt);
        }
        if (n == nsteps)
            break;
        const double h = p->dt;
        pm_rhs(&m, t, y, k1, NULL);
        for (int i = 0; i < 3; i++)
            tmp[i] = y[i] + 0.5 * h * k1[i];
        pm_rhs(&m, t + 0.5 * h, tmp, k2, NULL);
        for (int i = 0; i < 3; i++)
            tmp[i] = y[i] + 0.5 * h * k2[i];
        pm_rhs(&m, t + 0.5 * h, tmp, k3, NULL);
        for (int i = 0; i < 3; i++)
            tmp[i] = y[i] + h * k3[i];
        pm_rhs(&m, t + h, tmp, k4, NULL);
        for (int i = 0; i < 3; i++)
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    free(deque);
    res->H = H;
    res->displacement = D;
    res->wave_slope = a0;
    res->wavenumber = k;
    res->roll_period = Tn;
    res->window = window;
    res->phi_b = gf_mean_peak_amplitude(res->t, res->phi, nt, 0.0, p->metric_split, NULL);
    res->phi_a = gf_mean_peak_amplitude(res->t, res->phi, nt, p->metric_split, p->duration, NULL);
    res->anti_roll = (res->phi_b - res->phi_a) / res->phi_b;
    res->beta_max = beta_max;
    const double w = m.w;
    res->steady_amplitude_off = C * a0 / hypot(C - p->roll_inertia * w * w, p->damping * w);
    return GF_OK;
}
