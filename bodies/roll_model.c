/* Roll-only ship + gyros + controller, classical RK4 (see roll_model.h). */
#include "bodies/roll_model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* State: [phi, phi', gyro states..., dissipated, wave_work]. */
typedef struct ctx {
    const gf_roll_model *m;
    const gf_gyro_command *cmd;
} ctx;

static double wave_moment(const gf_roll_model *m, double t)
{
    double s = 0.0;
    for (int i = 0; i < m->ncomponent; i++)
        s += m->moment_amp[i] * cos(m->moment_freq[i] * t + m->moment_phase[i]);
    return s;
}

static void rhs(const ctx *c, double t, const double *y, double *dy)
{
    const gf_roll_model *m = c->m;
    const double phi = y[0], pd = y[1];
    double omega[3] = {pd, 0.0, 0.0}, moment[3] = {0, 0, 0};
    double diss = 0.0;
    for (int g = 0; g < m->ngyro; g++) {
        gf_gyro_output o;
        gf_gyro_derivative(&m->gyro[g], y + 2 + GF_GYRO_NSTATE * g, omega, 0.0, &c->cmd[g],
                           dy + 2 + GF_GYRO_NSTATE * g, &o);
        moment[0] += o.moment[0];
        diss -= o.power_nonconservative;
    }
    const double damp = m->damping_linear * pd + m->damping_quadratic * fabs(pd) * pd;
    const double rest = m->restoring * (m->restoring_nonlinear ? sin(phi) : phi);
    const double Mw = wave_moment(m, t);
    dy[0] = pd;
    dy[1] = (Mw - damp - rest + moment[0]) / m->inertia;
    int k = 2 + GF_GYRO_NSTATE * m->ngyro;
    dy[k] = damp * pd + diss; /* power dissipated by ship damping and by the gimbal torques */
    dy[k + 1] = Mw * pd;     /* power of the wave moment */
}

static double energy(const gf_roll_model *m, const double *y)
{
    double e = 0.5 * m->inertia * y[1] * y[1];
    e += m->restoring_nonlinear ? m->restoring * (1.0 - cos(y[0])) : 0.5 * m->restoring * y[0] * y[0];
    for (int g = 0; g < m->ngyro; g++) {
        const double bd = y[2 + GF_GYRO_NSTATE * g + GF_GYRO_BETA_DOT];
        e += 0.5 * m->gyro[g].gimbal_inertia * bd * bd;
        /* soft-stop spring potential */
        const double over = fabs(y[2 + GF_GYRO_NSTATE * g + GF_GYRO_BETA]) - m->gyro[g].stop_angle;
        if (over > 0.0)
            e += 0.5 * m->gyro[g].stop_stiffness * over * over;
    }
    return e;
}

void gf_roll_result_free(gf_roll_result *r)
{
    if (!r)
        return;
    gf_free_ptr(&r->t);
    gf_free_ptr(&r->phi);
    gf_free_ptr(&r->phi_dot);
    gf_free_ptr(&r->beta);
    gf_free_ptr(&r->beta_dot);
    gf_free_ptr(&r->tau);
    gf_free_ptr(&r->energy);
    gf_free_ptr(&r->dissipated);
    gf_free_ptr(&r->wave_work);
    gf_free_ptr(&r->level);
    r->nt = 0;
}

int gf_roll_model_run(const gf_roll_model *m, gf_roll_result *res, gf_error *err)
{
    memset(res, 0, sizeof *res);
    if (!(m->inertia > 0.0) || !(m->restoring >= 0.0) || !(m->damping_linear >= 0.0) ||
        !(m->damping_quadratic >= 0.0))
        return GF_ERROR(err, GF_EINVAL,
                        "roll model: inertia %g must be > 0, restoring %g and dampings %g, %g >= 0", m->inertia,
                        m->restoring, m->damping_linear, m->damping_quadratic);
    if (!(m->dt > 0.0) || !(m->duration > 0.0))
        return GF_ERROR(err, GF_EINVAL, "roll model: dt %g s and duration %g s must be > 0", m->dt, m->duration);
    if (m->ngyro < 0 || m->ngyro > GF_ROLL_MAX_GYRO)
        return GF_ERROR(err, GF_EINVAL, "roll model: %d gyros (0..%d supported)", m->ngyro, GF_ROLL_MAX_GYRO);
    for (int g = 0; g < m->ngyro; g++)
        if (gf_gyro_check(&m->gyro[g], err))
            return err ? err->code : GF_EINVAL;
    const char *cname = m->controller ? m->controller : "free";
    if (m->ngyro > 0 && gf_controller_check_time_step(&m->ctrl, m->dt, err))
        return err ? err->code : GF_EINVAL;
    const long nsteps = (long)floor(m->duration / m->dt + 0.5);
    const int nt = (int)nsteps + 1;
    const int ny = 2 + GF_GYRO_NSTATE * m->ngyro + 2;
    gf_controller *ctl[GF_ROLL_MAX_GYRO] = {0};
    gf_gyro_command cmd[GF_ROLL_MAX_GYRO];
    memset(cmd, 0, sizeof cmd);
    double *y = NULL, *k1 = NULL, *k2 = NULL, *k3 = NULL, *k4 = NULL, *tmp = NULL;
    int rc = GF_OK;
    for (int g = 0; g < m->ngyro; g++) {
        gf_controller_params cp = m->ctrl;
        gf_controller_params_from_gyro(&cp, &m->gyro[g]);
        ctl[g] = gf_controller_alloc(cname, &cp, err);
        if (!ctl[g]) {
            rc = err ? err->code : GF_EINVAL;
            goto done;
        }
    }
    y = gf_calloc((size_t)ny * 6, sizeof(double), err);
    res->t = gf_malloc((size_t)nt, sizeof(double), err);
    res->phi = gf_malloc((size_t)nt, sizeof(double), err);
    res->phi_dot = gf_malloc((size_t)nt, sizeof(double), err);
    res->beta = gf_malloc((size_t)nt, sizeof(double), err);
    res->beta_dot = gf_malloc((size_t)nt, sizeof(double), err);
    res->tau = gf_malloc((size_t)nt, sizeof(double), err);
    res->energy = gf_malloc((size_t)nt, sizeof(double), err);
    res->dissipated = gf_malloc((size_t)nt, sizeof(double), err);
    res->wave_work = gf_malloc((size_t)nt, sizeof(double), err);
    res->level = gf_malloc((size_t)nt, sizeof(int), err);
    if (!y || !res->t || !res->phi || !res->phi_dot || !res->beta || !res->beta_dot || !res->tau || !res->energy ||
        !res->dissipated || !res->wave_work || !res->level) {
        rc = GF_ENOMEM;
        goto done;
    }
    res->nt = nt;
    k1 = y + ny;
    k2 = k1 + ny;
    k3 = k2 + ny;
    k4 = k3 + ny;
    tmp = k4 + ny;
    y[0] = m->phi0;
    y[1] = m->phi_dot0;
    for (int g = 0; g < m->ngyro; g++)
        gf_gyro_init_state(&m->gyro[g], 0.0, y + 2 + GF_GYRO_NSTATE * g);
    const int kd = 2 + GF_GYRO_NSTATE * m->ngyro;
    ctx c = {m, cmd};
    for (long n = 0; n <= nsteps; n++) {
        const double t = (double)n * m->dt;
        int level = -1;
        double tau0 = 0.0;
        /* Controller samples at step boundaries; the command is held over the step. */
        for (int g = 0; g < m->ngyro; g++) {
            const double *gs = y + 2 + GF_GYRO_NSTATE * g;
            gf_controller_input in = {t, y[0], y[1], 0.0, 0.0, 0.0, gs[GF_GYRO_BETA], gs[GF_GYRO_BETA_DOT],
                                      m->gyro[g].spin_inertia * gs[GF_GYRO_SPIN]};
            gf_controller_report rep;
            gf_controller_update(ctl[g], &in, &cmd[g], &rep);
            if (g == 0)
                level = rep.level;
        }
        if (m->ngyro > 0) {
            double omega[3] = {y[1], 0, 0}, d[GF_GYRO_NSTATE];
            gf_gyro_output o;
            gf_gyro_derivative(&m->gyro[0], y + 2, omega, 0.0, &cmd[0], d, &o);
            tau0 = o.tau;
        }
        res->t[n] = t;
        res->phi[n] = y[0];
        res->phi_dot[n] = y[1];
        res->beta[n] = m->ngyro ? y[2 + GF_GYRO_BETA] : 0.0;
        res->beta_dot[n] = m->ngyro ? y[2 + GF_GYRO_BETA_DOT] : 0.0;
        res->tau[n] = tau0;
        res->energy[n] = energy(m, y);
        res->dissipated[n] = y[kd];
        res->wave_work[n] = y[kd + 1];
        res->level[n] = level;
        for (int g = 0; g < m->ngyro; g++) {
            double b = fabs(y[2 + GF_GYRO_NSTATE * g]);
            if (b > res->beta_max)
                res->beta_max = b;
        }
        if (fabs(tau0) > res->tau_max)
            res->tau_max = fabs(tau0);
        if (!isfinite(y[0]) || !isfinite(y[1])) {
            rc = GF_ERROR(err, GF_ENUMERIC, "roll model: state not finite at t = %g s (time step %g s too large?)", t,
                          m->dt);
            goto done;
        }
        if (n == nsteps)
            break;
        /* Classical RK4. */
        const double h = m->dt;
        rhs(&c, t, y, k1);
        for (int i = 0; i < ny; i++)
            tmp[i] = y[i] + 0.5 * h * k1[i];
        rhs(&c, t + 0.5 * h, tmp, k2);
        for (int i = 0; i < ny; i++)
            tmp[i] = y[i] + 0.5 * h * k2[i];
        rhs(&c, t + 0.5 * h, tmp, k3);
        for (int i = 0; i < ny; i++)
            tmp[i] = y[i] + h * k3[i];
        rhs(&c, t + h, tmp, k4);
        for (int i = 0; i < ny; i++)
            y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
done:
    for (int g = 0; g < m->ngyro; g++)
        gf_controller_free(&ctl[g]);
    free(y);
    if (rc != GF_OK)
        gf_roll_result_free(res);
    return rc;
}

double gf_mean_peak_amplitude(const double *t, const double *x, int nt, double t0, double t1, int *count)
{
    double s = 0.0;
    int n = 0;
    for (int i = 1; i + 1 < nt; i++) {
        if (t[i] < t0 || t[i] > t1)
            continue;
        const double a = x[i] - x[i - 1], b = x[i + 1] - x[i];
        /* a local maximum or minimum (a sign change of the slope; plateaus count once) */
        if ((a > 0.0 && b <= 0.0) || (a < 0.0 && b >= 0.0)) {
            s += fabs(x[i]);
            n++;
        }
    }
    if (count)
        *count = n;
    return n ? s / n : NAN;
}
