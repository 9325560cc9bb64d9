#include "solver/td.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solver/progress.h"

struct gf_td {
    gf_td_params p;
    const gf_hydro *h;
    const gf_waves *w;
    const gf_td_attachment *att;
    int natt;
    int nsel, sel[6];           /* selected modes */
    double mass[36];            /* M + A_inf (selected block, LU factors) */
    int piv[6];
    double mfull[36];           /* M + A_inf (full, for the energy) */
    double C[36], Blin[36], Bq[6];
    /* radiation */
    gf_radiation_ss *ss_own;
    const gf_radiation_ss *ss;
    gf_retardation *ret;        /* convolution: K at dt/2 */
    int nmem;                   /* memory steps */
    double *vhist;              /* ring [nmem + 1][6] of step velocities */
    long nhist;                 /* velocities pushed */
    /* excitation: F_m = sum_k cr z_r - ci z_i, m = 0..5 modes, 6 = elevation at origin */
    int nw;
    double *cr, *ci;            /* [7][nw] */
    double *om;                 /* [nw] */
    double *zr, *zi, *tr, *ti;  /* [nw] phasors at t_n and scratch */
    double *eh_r, *eh_i;        /* [nw] exp(i w dt/2) */
    /* attachment states */
    int ny;                     /* total state size */
    int nrad, natt_states;
    int *att_off;
    long sample_every;          /* steps between controller samples (per attachment) */
    long *att_sample;
    double outside;             /* fraction of wave variance outside the hydro table's frequencies */
    gf_td_results res;
};

static void lu_factor(double *a, int n, int *piv)
{
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(a[i * n + k]) > fabs(a[p * n + k]))
                p = i;
        piv[k] = p;
        if (p != k)
            for (int j = 0; j < n; j++) {
                double t = a[k * n + j];
                a[k * n + j] = a[p * n + j];
                a[p * n + j] = t;
            }
        for (int i = k + 1; i < n; i++) {
            a[i * n + k] /= a[k * n + k];
            for (int j = k + 1; j < n; j++)
                a[i * n + j] -= a[i * n + k] * a[k * n + j];
        }
    }
}

static void lu_solve(const double *a, int n, const int *piv, double *b)
{
    for (int k = 0; k < n; k++) {
        double t = b[k];
        b[k] = b[piv[k]];
        b[piv[k]] = t;
    }
    for (int i = 1; i < n; i++)
        for (int j = 0; j < i; j++)
            b[i] -= a[i * n + j] * b[j];
    for (int i = n - 1; i >= 0; i--) {
        for (int j = i + 1; j < n; j++)
            b[i] -= a[i * n + j] * b[j];
        b[i] /= a[i * n + i];
    }
}

void gf_td_free(gf_td **ptd)
{
    if (ptd == NULL || *ptd == NULL)
        return;
    gf_td *td = *ptd;
    gf_radiation_ss_free(&td->ss_own);
    gf_retardation_free(&td->ret);
    free(td->vhist);
    free(td->cr);
    free(td->ci);
    free(td->om);
    free(td->zr);
    free(td->zi);
    free(td->tr);
    free(td->ti);
    free(td->eh_r);
    free(td->eh_i);
    free(td->att_off);
    free(td->att_sample);
    free(td->res.t);
    free(td->res.x);
    free(td->res.v);
    free(td->res.eta);
    free(td->res.att);
    free(td->res.force);
    free(td->res.energy);
    free(td);
    *ptd = NULL;
}

static const char *mode_name[6] = {"surge", "sway", "heave", "roll", "pitch", "yaw"};

gf_td *gf_td_alloc(const gf_td_params *pin, const gf_hydro *h, const gf_waves *w, const gf_td_attachment *att,
                   int natt, gf_error *err)
{
    if (pin == NULL || h == NULL) {
        GF_ERROR(err, GF_EINVAL, "time domain needs parameters and a hydro table");
        return NULL;
    }
    gf_td_params p = *pin;
    if (!(p.dt > 0.0) || !isfinite(p.dt)) {
        GF_ERROR(err, GF_EINVAL, "sim.dt must be > 0 s (got %g)", p.dt);
        return NULL;
    }
    if (!(p.duration >= p.dt) || !isfinite(p.duration)) {
        GF_ERROR(err, GF_EINVAL, "sim.duration must be >= sim.dt (got %g s, dt %g s)", p.duration, p.dt);
        return NULL;
    }
    if (natt < 0 || (natt > 0 && att == NULL)) {
        GF_ERROR(err, GF_EINVAL, "attachment list is inconsistent (%d given)", natt);
        return NULL;
    }
    if (p.modes == 0)
        p.modes = 63;
    if (p.memory_s <= 0.0)
        p.memory_s = 40.0;
    if (p.ss_tolerance <= 0.0)
        p.ss_tolerance = 0.01;
    if (p.ss_max_order <= 0)
        p.ss_max_order = 10;
    if (p.output_every <= 0)
        p.output_every = 1;
    gf_td *td = gf_calloc(1, sizeof *td, err);
    if (td == NULL)
        return NULL;
    td->p = p;
    td->h = h;
    td->w = w;
    td->att = att;
    td->natt = natt;
    for (int i = 0; i < 6; i++)
        if (p.modes & (1 << i))
            td->sel[td->nsel++] = i;
    /* Matrices: finite, and the selected mass block positive on its diagonal. */
    for (int q = 0; q < 36; q++) {
        td->mfull[q] = h->mass[q] + h->added_mass_inf[q];
        td->C[q] = h->restoring[q];
        td->Blin[q] = p.linear_damping[q];
        if (!isfinite(td->mfull[q]) || !isfinite(td->C[q]) || !isfinite(td->Blin[q])) {
            GF_ERROR(err, GF_EINVAL, "mass, A_inf, restoring or damping entry (%d, %d) is not finite", q / 6 + 1,
                     q % 6 + 1);
            gf_td_free(&td);
            return NULL;
        }
    }
    if (!h->has_limits && p.radiation != GF_TD_RADIATION_NONE) {
        GF_ERROR(err, GF_EINVAL, "hydro table has no infinite-frequency added mass (needed by Cummins' equation)");
        gf_td_free(&td);
        return NULL;
    }
    for (int a = 0; a < td->nsel && p.radiation != GF_TD_RADIATION_NONE; a++) {
        /* A mode the BEM did not solve has no A_inf, no B(w) and no excitation in the table. */
        int i = td->sel[a];
        double any = fabs(h->added_mass_inf[i * 7]);
        for (int f = 0; f < h->nfreq; f++)
            any += fabs(h->damping[gf_hydro_ij(f, i, i)]) + fabs(h->added_mass[gf_hydro_ij(f, i, i)]);
        if (any == 0.0) {
            GF_ERROR(err, GF_EINVAL,
                     "mode %d (%s) is selected (sim.modes) but the hydro table has no added mass or damping for it "
                     "(missing from hydro.h5?)",
                     i + 1, mode_name[i]);
            gf_td_free(&td);
            return NULL;
        }
    }
    for (int a = 0; a < td->nsel; a++) {
        int i = td->sel[a];
        if (!(td->mfull[i * 7] > 0.0)) {
            GF_ERROR(err, GF_EINVAL, "mode %d (%s) is selected but M + A_inf is %g there (missing from the hydro table?)",
                     i + 1, mode_name[i], td->mfull[i * 7]);
            gf_td_free(&td);
            return NULL;
        }
        for (int b = 0; b < td->nsel; b++)
            td->mass[a * td->nsel + b] = td->mfull[i * 6 + td->sel[b]];
    }
    for (int i = 0; i < 6; i++)
        td->Bq[i] = p.quadratic_damping[i];
    lu_factor(td->mass, td->nsel, td->piv);
    for (int a = 0; a < td->nsel; a++)
        if (!(fabs(td->mass[a * td->nsel + a]) > 0.0)) {
            GF_ERROR(err, GF_ENUMERIC, "M + A_inf of the selected modes is singular");
            gf_td_free(&td);
            return NULL;
        }

    /* Radiation memory. */
    if (p.radiation == GF_TD_RADIATION_STATE_SPACE) {
        if (p.ss) {
            td->ss = p.ss;
        } else {
            if (gf_radiation_ss_identify(h, h->added_mass_inf, p.ss_tolerance, p.ss_max_order, &td->ss_own, err)) {
                gf_error_prefix(err, "radiation state space");
                gf_td_free(&td);
                return NULL;
            }
            td->ss = td->ss_own;
        }
        /* RK4's stability on the fastest pole. */
        double lmax = 0.0;
        for (int q = 0; q < 36; q++) {
            int n = td->ss->order[q];
            const double *A = td->ss->A + td->ss->a_offset[q];
            for (int k = 0; k < n; k++) {
                double re = A[k * n + k], im = k + 1 < n ? A[k * n + k + 1] : 0.0;
                lmax = fmax(lmax, hypot(re, im));
            }
        }
        if (lmax * p.dt > 2.5) {
            GF_ERROR(err, GF_EINVAL,
                     "sim.dt = %g s is too large for the fastest radiation pole (|lambda| = %g rad/s): need dt < %g s",
                     p.dt, lmax, 2.5 / lmax);
            gf_td_free(&td);
            return NULL;
        }
        td->nrad = td->ss->nstates;
    } else if (p.radiation == GF_TD_RADIATION_CONVOLUTION) {
        if (gf_retardation_compute(h, p.memory_s + p.dt, 0.5 * p.dt, &td->ret, err)) {
            gf_error_prefix(err, "radiation convolution");
            gf_td_free(&td);
            return NULL;
        }
        td->nmem = (int)floor(p.memory_s / p.dt);
        td->vhist = gf_calloc((size_t)(td->nmem + 1) * 6, sizeof(double), err);
        if (td->vhist == NULL) {
            gf_td_free(&td);
            return NULL;
        }
    } else if (p.radiation != GF_TD_RADIATION_NONE) {
        GF_ERROR(err, GF_EINVAL, "unknown radiation model %d", p.radiation);
        gf_td_free(&td);
        return NULL;
    }

    /* Excitation. */
    if (w && w->n > 0) {
        int n = w->n;
        td->nw = n;
        double complex *c = gf_malloc((size_t)n * 6, sizeof(double complex), err);
        td->cr = gf_malloc((size_t)n * 7, sizeof(double), err);
        td->ci = gf_malloc((size_t)n * 7, sizeof(double), err);
        td->om = gf_malloc((size_t)n, sizeof(double), err);
        td->zr = gf_malloc((size_t)n, sizeof(double), err);
        td->zi = gf_malloc((size_t)n, sizeof(double), err);
        td->tr = gf_malloc((size_t)n, sizeof(double), err);
        td->ti = gf_malloc((size_t)n, sizeof(double), err);
        td->eh_r = gf_malloc((size_t)n, sizeof(double), err);
        td->eh_i = gf_malloc((size_t)n, sizeof(double), err);
        if (!c || !td->cr || !td->ci || !td->om || !td->zr || !td->zi || !td->tr || !td->ti || !td->eh_r ||
            !td->eh_i || gf_waves_excitation(w, h, c, &td->outside, err)) {
            free(c);
            gf_td_free(&td);
            return NULL;
        }
        for (int k = 0; k < n; k++) {
            for (int m = 0; m < 6; m++) {
                td->cr[(long)m * n + k] = creal(c[(long)k * 6 + m]);
                td->ci[(long)m * n + k] = cimag(c[(long)k * 6 + m]);
            }
            double complex e = w->amplitude[k] * cexp(I * w->phase[k]); /* elevation at the origin */
            td->cr[6L * n + k] = creal(e);
            td->ci[6L * n + k] = cimag(e);
            td->om[k] = w->omega[k];
            td->eh_r[k] = cos(0.5 * w->omega[k] * p.dt);
            td->eh_i[k] = sin(0.5 * w->omega[k] * p.dt);
        }
        free(c);
    }

    /* Attachments and controller rates. */
    td->att_off = gf_calloc((size_t)(natt > 0 ? natt : 1), sizeof(int), err);
    td->att_sample = gf_calloc((size_t)(natt > 0 ? natt : 1), sizeof(long), err);
    if (!td->att_off || !td->att_sample) {
        gf_td_free(&td);
        return NULL;
    }
    int off = 12 + td->nrad;
    for (int a = 0; a < natt; a++) {
        td->att_off[a] = off;
        off += att[a].ops->nstates(att[a].self);
        double rate = att[a].ops->rate ? att[a].ops->rate(att[a].self) : 0.0;
        if (rate > 0.0) {
            double period = 1.0 / rate, k = period / p.dt;
            if (k < 1.0 - 1e-9 || fabs(k - floor(k + 0.5)) > 1e-6 * k) {
                GF_ERROR(err, GF_EINVAL,
                         "sim.dt = %g s must divide the controller period %g s (rate %g Hz) of attachment %d",
                         p.dt, period, rate, a + 1);
                gf_td_free(&td);
                return NULL;
            }
            td->att_sample[a] = (long)floor(k + 0.5);
        } else {
            td->att_sample[a] = 0;
        }
    }
    td->ny = off;

    /* Results. */
    long nsteps = (long)floor(p.duration / p.dt + 0.5);
    long nt = nsteps / p.output_every + 1;
    td->res.nt = (int)nt;
    td->res.natt = natt;
    td->res.t = gf_calloc((size_t)nt, sizeof(double), err);
    td->res.x = gf_calloc((size_t)nt * 6, sizeof(double), err);
    td->res.v = gf_calloc((size_t)nt * 6, sizeof(double), err);
    td->res.eta = gf_calloc((size_t)nt, sizeof(double), err);
    td->res.att = gf_calloc((size_t)nt * (natt > 0 ? natt : 1) * GF_TD_ATT_NOUT, sizeof(double), err);
    td->res.force = gf_calloc((size_t)nt * 30, sizeof(double), err);
    td->res.energy = gf_calloc((size_t)nt, sizeof(double), err);
    if (!td->res.t || !td->res.x || !td->res.v || !td->res.eta || !td->res.att || !td->res.force || !td->res.energy) {
        gf_td_free(&td);
        return NULL;
    }
    return td;
}

const gf_td_results *gf_td_get_results(const gf_td *td) { return &td->res; }
const gf_radiation_ss *gf_td_state_space(const gf_td *td) { return td->ss; }
double gf_td_excitation_outside_fraction(const gf_td *td) { return td->outside; }

/* Excitation (6 modes) and elevation at the origin for phasors (zr, zi). Four partial sums
 * in a fixed order (deterministic, and independent chains the CPU can overlap). */
static void excitation_eval(const gf_td *td, const double *zr, const double *zi, double out[7])
{
    int n = td->nw, n4 = n & ~3;
    for (int m = 0; m < 7; m++) {
        const double *cr = td->cr + (long)m * n, *ci = td->ci + (long)m * n;
        double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
        for (int k = 0; k < n4; k += 4) {
            s0 += cr[k] * zr[k] - ci[k] * zi[k];
            s1 += cr[k + 1] * zr[k + 1] - ci[k + 1] * zi[k + 1];
            s2 += cr[k + 2] * zr[k + 2] - ci[k + 2] * zi[k + 2];
            s3 += cr[k + 3] * zr[k + 3] - ci[k + 3] * zi[k + 3];
        }
        for (int k = n4; k < n; k++)
            s0 += cr[k] * zr[k] - ci[k] * zi[k];
        out[m] = (s0 + s1) + (s2 + s3);
    }
}

static double ramp(const gf_td *td, double t)
{
    if (td->p.ramp_s > 0.0 && t < td->p.ramp_s)
        return 0.5 * (1.0 - cos(M_PI * t / td->p.ramp_s));
    return 1.0;
}

/* Convolution force at stage time t_n + c dt (c2 = 2c in {0, 1, 2}) with stage velocity vs:
 * trapezoid on the history, plus the partial interval [t_n, t_n + c dt]. */
static void convolution_force(const gf_td *td, int c2, const double vs[6], double F[6])
{
    memset(F, 0, sizeof(double) * 6);
    long n = td->nhist - 1; /* index of v_n */
    if (n < 0)
        return;
    const double *K = td->ret->K;
    double h = td->p.dt;
    long mlo = n - td->nmem;
    if (mlo < 0)
        mlo = 0;
    for (long m = n; m >= mlo; m--) {
        const double *v = td->vhist + (m % (td->nmem + 1)) * 6;
        long lag = 2 * (n - m) + c2;
        double wgt = (m == n || m == mlo) ? 0.5 * h : h;
        if (m == n && m == mlo)
            wgt = 0.0; /* a single sample: only the partial interval */
        if (m == n)
            wgt += 0.25 * c2 * h; /* partial interval, its v_n end */
        const double *Kl = K + lag * 36;
        for (int i = 0; i < 6; i++) {
            double s = 0.0;
            for (int j = 0; j < 6; j++)
                s += Kl[i * 6 + j] * v[j];
            F[i] += wgt * s;
        }
    }
    if (c2 > 0)
        for (int i = 0; i < 6; i++) {
            double s = 0.0;
            for (int j = 0; j < 6; j++)
                s += K[i * 6 + j] * vs[j];
            F[i] += 0.25 * c2 * h * s;
        }
}

/* Right-hand side. exc: excitation (6) at this stage; conv: convolution force (6) or NULL;
 * forces (may be NULL): [5][6] by origin. */
static void rhs(const gf_td *td, double t, const double *y, const double exc[6], const double *conv, double *dy,
                double *forces)
{
    const double *x = y, *v = y + 6, *s = y + 12;
    double Fe[6], Fr[6] = {0}, Fc[6], Fv[6], Fa[6] = {0}, F[6];
    double r = ramp(td, t);
    for (int i = 0; i < 6; i++) {
        Fe[i] = r * exc[i] + td->p.external_force[i];
        double c = 0.0, b = 0.0;
        for (int j = 0; j < 6; j++) {
            c += td->C[i * 6 + j] * x[j];
            b += td->Blin[i * 6 + j] * v[j];
        }
        Fc[i] = -c;
        Fv[i] = -b - td->Bq[i] * fabs(v[i]) * v[i];
    }
    if (td->ss) {
        const gf_radiation_ss *ss = td->ss;
        for (int p = 0; p < 36; p++) {
            int n = ss->order[p];
            if (n == 0)
                continue;
            const double *C = ss->C + ss->offset[p], *sp = s + ss->offset[p];
            double o = 0.0;
            for (int k = 0; k < n; k++)
                o += C[k] * sp[k];
            Fr[p / 6] -= o;
        }
    } else if (conv) {
        for (int i = 0; i < 6; i++)
            Fr[i] = -conv[i];
    }
    for (int a = 0; a < td->natt; a++) {
        double Fq[6];
        td->att[a].ops->force(td->att[a].self, t, y + td->att_off[a], v, Fq);
        for (int i = 0; i < 6; i++)
            Fa[i] += Fq[i];
    }
    for (int i = 0; i < 6; i++)
        F[i] = Fe[i] + Fr[i] + Fc[i] + Fv[i] + Fa[i];
    /* (M + A_inf) x'' = F on the selected modes. */
    double acc[6] = {0}, b[6];
    for (int a = 0; a < td->nsel; a++)
        b[a] = F[td->sel[a]];
    lu_solve(td->mass, td->nsel, td->piv, b);
    for (int a = 0; a < td->nsel; a++)
        acc[td->sel[a]] = b[a];
    memset(dy, 0, sizeof(double) * 12);
    for (int a = 0; a < td->nsel; a++) {
        int i = td->sel[a];
        dy[i] = v[i];
        dy[6 + i] = acc[i];
    }
    if (td->ss) {
        const gf_radiation_ss *ss = td->ss;
        for (int p = 0; p < 36; p++) {
            int n = ss->order[p];
            if (n == 0)
                continue;
            const double *A = ss->A + ss->a_offset[p], *B = ss->B + ss->offset[p], *sp = s + ss->offset[p];
            double *dsp = dy + 12 + ss->offset[p];
            double u = v[p % 6];
            for (int k = 0; k < n; k++) {
                double o = B[k] * u;
                for (int q = 0; q < n; q++)
                    o += A[k * n + q] * sp[q];
                dsp[k] = o;
            }
        }
    }
    for (int a = 0; a < td->natt; a++)
        td->att[a].ops->derivative(td->att[a].self, t, y + td->att_off[a], v, acc, dy + td->att_off[a]);
    if (forces) {
        /* Radiation as a force includes -A_inf x'' (the part of (M + A_inf) x'' that is hydrodynamic). */
        for (int i = 0; i < 6; i++) {
            double ai = 0.0;
            for (int j = 0; j < 6; j++)
                ai += td->h->added_mass_inf[i * 6 + j] * acc[j];
            forces[0 * 6 + i] = Fe[i];
            forces[1 * 6 + i] = Fr[i] - ai;
            forces[2 * 6 + i] = Fc[i];
            forces[3 * 6 + i] = Fv[i];
            forces[4 * 6 + i] = Fa[i];
        }
    }
}

static double energy(const gf_td *td, const double *y)
{
    const double *x = y, *v = y + 6;
    double e = 0.0;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            e += 0.5 * (v[i] * td->mfull[i * 6 + j] * v[j] + x[i] * td->C[i * 6 + j] * x[j]);
    for (int a = 0; a < td->natt; a++)
        if (td->att[a].ops->energy)
            e += td->att[a].ops->energy(td->att[a].self, y + td->att_off[a], v);
    return e;
}

static void push_velocity(gf_td *td, const double *v)
{
    if (!td->vhist)
        return;
    memcpy(td->vhist + (td->nhist % (td->nmem + 1)) * 6, v, sizeof(double) * 6);
    td->nhist++;
}

static void record(gf_td *td, long slot, double t, const double *y, const double exc7[7], const double *forces)
{
    gf_td_results *r = &td->res;
    r->t[slot] = t;
    memcpy(r->x + slot * 6, y, sizeof(double) * 6);
    memcpy(r->v + slot * 6, y + 6, sizeof(double) * 6);
    r->eta[slot] = exc7[6] * ramp(td, t);
    memcpy(r->force + slot * 30, forces, sizeof(double) * 30);
    for (int a = 0; a < td->natt; a++)
        td->att[a].ops->outputs(td->att[a].self, t, y + td->att_off[a], y + 6,
                                r->att + (slot * td->natt + a) * GF_TD_ATT_NOUT);
    r->energy[slot] = energy(td, y);
}

static void phasors_exact(gf_td *td, double t)
{
    for (int k = 0; k < td->nw; k++) {
        td->zr[k] = cos(td->om[k] * t);
        td->zi[k] = sin(td->om[k] * t);
    }
}

static void rotate(const gf_td *td, const double *ar, const double *ai, double *br, double *bi)
{
    for (int k = 0; k < td->nw; k++) {
        double r = ar[k] * td->eh_r[k] - ai[k] * td->eh_i[k];
        double i = ar[k] * td->eh_i[k] + ai[k] * td->eh_r[k];
        br[k] = r;
        bi[k] = i;
    }
}

int gf_td_run(gf_td *td, void (*progress)(void *user, long done, long total), void *user, gf_error *err)
{
    double wall0 = gf_wall_time();
    const gf_td_params *p = &td->p;
    int ny = td->ny;
    double *y = gf_calloc((size_t)ny * 6, sizeof(double), err);
    if (y == NULL)
        return GF_ENOMEM;
    double *k1 = y + ny, *k2 = k1 + ny, *k3 = k2 + ny, *k4 = k3 + ny, *ys = k4 + ny;
    for (int a = 0; a < td->nsel; a++) {
        int i = td->sel[a];
        y[i] = p->x0[i];
        y[6 + i] = p->v0[i];
    }
    for (int a = 0; a < td->natt; a++)
        td->att[a].ops->initial(td->att[a].self, y + td->att_off[a]);
    td->nhist = 0;
    push_velocity(td, y + 6);
    long nsteps = (long)floor(p->duration / p->dt + 0.5);
    double h = p->dt;
    double e0[7] = {0}, eh[7] = {0}, e1[7] = {0};
    if (td->nw) {
        phasors_exact(td, 0.0);
        excitation_eval(td, td->zr, td->zi, e0);
    }
    double forces[30], conv[6], vs[6];
    long slot = 0;
    int rc = GF_OK;
    for (long n = 0; n <= nsteps; n++) {
        double t = n * h;
        /* Controllers sample at their rate (zero-order hold until the next sample). */
        for (int a = 0; a < td->natt; a++)
            if (td->att_sample[a] > 0 && n % td->att_sample[a] == 0 && td->att[a].ops->sample)
                td->att[a].ops->sample(td->att[a].self, t, y, y + 6, y + td->att_off[a]);
        int rec = (n % p->output_every) == 0;
        const double *cv = NULL;
        if (td->ret) {
            convolution_force(td, 0, y + 6, conv);
            cv = conv;
        }
        rhs(td, t, y, e0, cv, k1, rec ? forces : NULL);
        if (rec)
            record(td, slot++, t, y, e0, forces);
        if (n == nsteps)
            break;
        if (!isfinite(y[6 + 3]) || !isfinite(y[3])) {
            rc = GF_ERROR(err, GF_ENUMERIC, "the motion became non-finite at t = %g s (time step too large?)", t);
            break;
        }
        if (td->nw) {
            if ((n + 1) % 1024 == 0) {
                /* exact phasors at t + dt/2 and t + dt, so rounding does not accumulate */
                for (int k = 0; k < td->nw; k++) {
                    td->tr[k] = cos(td->om[k] * (t + 0.5 * h));
                    td->ti[k] = sin(td->om[k] * (t + 0.5 * h));
                }
                excitation_eval(td, td->tr, td->ti, eh);
                phasors_exact(td, t + h);
            } else {
                rotate(td, td->zr, td->zi, td->tr, td->ti);
                excitation_eval(td, td->tr, td->ti, eh);
                rotate(td, td->tr, td->ti, td->zr, td->zi);
            }
            excitation_eval(td, td->zr, td->zi, e1);
        }
        for (int q = 0; q < ny; q++)
            ys[q] = y[q] + 0.5 * h * k1[q];
        if (td->ret) {
            memcpy(vs, ys + 6, sizeof vs);
            convolution_force(td, 1, vs, conv);
        }
        rhs(td, t + 0.5 * h, ys, eh, cv, k2, NULL);
        for (int q = 0; q < ny; q++)
            ys[q] = y[q] + 0.5 * h * k2[q];
        if (td->ret) {
            memcpy(vs, ys + 6, sizeof vs);
            convolution_force(td, 1, vs, conv);
        }
        rhs(td, t + 0.5 * h, ys, eh, cv, k3, NULL);
        for (int q = 0; q < ny; q++)
            ys[q] = y[q] + h * k3[q];
        if (td->ret) {
            memcpy(vs, ys + 6, sizeof vs);
            convolution_force(td, 2, vs, conv);
        }
        rhs(td, t + h, ys, e1, cv, k4, NULL);
        for (int q = 0; q < ny; q++)
            y[q] += h / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
        push_velocity(td, y + 6);
        memcpy(e0, e1, sizeof e0);
        if (progress && (n % 1000 == 0))
            progress(user, n, nsteps);
    }
    if (progress)
        progress(user, nsteps, nsteps);
    free(y);
    td->res.nt = (int)slot;
    gf_td_statistics(&td->res, p->transient_s, &td->res.summary);
    td->res.summary.wall_s = gf_wall_time() - wall0;
    return rc;
}

static int cmp_desc(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x < y) - (x > y);
}

void gf_td_statistics(const gf_td_results *r, double transient_s, gf_td_summary *s)
{
    double wall = s->wall_s;
    memset(s, 0, sizeof *s);
    s->wall_s = wall;
    int i0 = 0;
    while (i0 < r->nt && r->t[i0] < transient_s)
        i0++;
    int n = r->nt - i0;
    if (n <= 1)
        return;
    /* Roll peaks: the largest |phi| between successive sign changes of phi (half cycles);
     * the incomplete half cycles at both ends are dropped. */
    double *peaks = malloc(sizeof(double) * (size_t)n);
    int np = 0, started = 0;
    double cur = 0.0, sum2 = 0.0;
    for (int i = i0; i < r->nt; i++) {
        double phi = r->x[(long)i * 6 + 3];
        sum2 += phi * phi;
        if (i > i0) {
            double prev = r->x[(long)(i - 1) * 6 + 3];
            if ((prev < 0.0 && phi >= 0.0) || (prev >= 0.0 && phi < 0.0)) {
                if (started && peaks)
                    peaks[np++] = cur;
                started = 1;
                cur = 0.0;
            }
        }
        cur = fmax(cur, fabs(phi));
    }
    const double deg = 180.0 / M_PI;
    s->roll_rms_deg = sqrt(sum2 / n) * deg;
    if (np > 0 && peaks) {
        double sum = 0.0;
        for (int k = 0; k < np; k++)
            sum += peaks[k];
        s->roll_mean_amplitude_deg = sum / np * deg;
        qsort(peaks, (size_t)np, sizeof(double), cmp_desc);
        int nthird = np / 3 > 0 ? np / 3 : 1;
        double st = 0.0;
        for (int k = 0; k < nthird; k++)
            st += peaks[k];
        s->roll_significant_amplitude_deg = st / nthird * deg;
    }
    s->npeaks = np;
    free(peaks);
    if (r->natt > 0) {
        double bmax = 0.0, tq = 0.0;
        for (int i = 0; i < r->nt; i++)
            for (int a = 0; a < r->natt; a++)
                bmax = fmax(bmax, fabs(r->att[((long)i * r->natt + a) * GF_TD_ATT_NOUT + GF_TD_ATT_ANGLE]));
        for (int i = i0; i < r->nt; i++) {
            double q = r->att[((long)i * r->natt) * GF_TD_ATT_NOUT + GF_TD_ATT_TORQUE];
            tq += q * q;
        }
        s->precession_max_deg = bmax * deg;
        s->gimbal_torque_rms = sqrt(tq / n);
    }
    double m = 0.0, v = 0.0;
    for (int i = i0; i < r->nt; i++)
        m += r->eta[i] / n;
    for (int i = i0; i < r->nt; i++)
        v += (r->eta[i] - m) * (r->eta[i] - m) / n;
    s->wave_hs_measured = 4.0 * sqrt(v);
}
