/* The time domain against the frequency domain in the linear limit, on a BEM table as sparse as
 * the tug's: a moored box barge (6 m x 3 m x 1.2 m draft, 5 m of water) solved by the library's
 * BEM at 8 frequencies 0.5 .. 3.3 rad/s and two headings, with A(0) and A(inf).
 *  - the radiation memories (the state space and the B(w) that K(t) is the transform of)
 *    reproduce the table's complex K^(jw) = B(w) + j w (A(w) - A_inf) at its frequencies;
 *  - the steady response to a small regular wave at every table frequency and both headings
 *    equals the frequency-domain RAO from the same table's A, B, X and the same M, C and
 *    linear damping, within 2 % in every excited mode, and the frequency-domain RAO solved
 *    with the state space's own K^ in place of the table's within 1e-4 (what is left of the
 *    difference is the memory's misfit of the table, not the integrator, its step, the
 *    transient or the amplitude's extraction);
 *  - a table whose B(w) is not positive semi-definite at one frequency is reported
 *    (table_min_eig < 0 at that frequency) and the memory is still passive.
 * The damping and the mooring are set here (not taken from any case default). */
#include "tests/support/test_support.h"
#include "tests/support/steady_amplitude.h"

#include <complex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/primitives.h"
#include "solver/base/dispersion.h"
#include "solver/bem/bem.h"
#include "solver/td/td.h"
#include "tests/support/td_defaults.h"

#define RHO 1025.0
#define G 9.81
#define DEPTH 5.0
#define LEN 6.0
#define BEAM 3.0
#define DRAFT 1.2
#define ZG (-0.2)
#define NF 8
#define NH 2

static const double omega[NF] = {0.5, 0.8, 1.1, 1.4, 1.8, 2.2, 2.7, 3.3};
static const double heading[NH] = {45.0, 90.0};
static gf_hydro *hydro;     /* the BEM's table with M and C (hydrostatics + mooring) */
static double damping[36];  /* linear damping added in both domains */

/* The box's rigid-body mass matrix about the waterline origin (CG at (0, 0, ZG)), its
 * hydrostatic restoring (exact for a box: C44 = rho g V (B^2 / (12 T) - T / 2 - zg)), soft
 * moorings in surge, sway and yaw (20 s natural period) and linear damping: 30 % of critical
 * in the moored modes, 5 % in roll. */
static void rigid_body(gf_hydro *h)
{
    double V = LEN * BEAM * DRAFT, m = RHO * V;
    double i44 = m * (0.35 * BEAM) * (0.35 * BEAM) + m * ZG * ZG, i55 = m * (0.25 * LEN) * (0.25 * LEN) + m * ZG * ZG;
    double i66 = m * (0.25 * LEN) * (0.25 * LEN);
    memset(h->mass, 0, sizeof h->mass);
    memset(h->restoring, 0, sizeof h->restoring);
    h->mass[0] = h->mass[7] = h->mass[14] = m;
    h->mass[0 * 6 + 4] = h->mass[4 * 6 + 0] = m * ZG;
    h->mass[1 * 6 + 3] = h->mass[3 * 6 + 1] = -m * ZG;
    h->mass[21] = i44;
    h->mass[28] = i55;
    h->mass[35] = i66;
    h->volume = V;
    h->cg[2] = ZG;
    h->restoring[14] = RHO * G * LEN * BEAM;
    h->restoring[21] = RHO * G * V * (BEAM * BEAM / (12 * DRAFT) - 0.5 * DRAFT - ZG);
    h->restoring[28] = RHO * G * V * (LEN * LEN / (12 * DRAFT) - 0.5 * DRAFT - ZG);
    double wm = 2 * M_PI / 20.0;
    const int moored[3] = {0, 1, 5};
    memset(damping, 0, sizeof damping);
    for (int q = 0; q < 3; q++) {
        int p = moored[q] * 7;
        double mt = h->mass[p] + h->added_mass_inf[p];
        h->restoring[p] = mt * wm * wm;
        damping[p] = 2 * 0.3 * sqrt(h->restoring[p] * mt);
    }
    damping[21] = 2 * 0.05 * sqrt(h->restoring[21] * (i44 + h->added_mass_inf[21]));
}

static int setup(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *mesh = NULL;
    gf_primitive_options po = {.symmetry = GF_SYM_NONE, .lid = 0};
    if (gf_mesh_box(LEN, BEAM, DRAFT, 0.6, &po, &mesh, &err))
        return -1;
    gf_bem_options o;
    gf_bem_options_init(&o);
    o.rho = RHO;
    o.g = G;
    o.depth = DEPTH;
    o.nfreq = NF;
    o.omega = omega;
    o.nheading = NH;
    o.heading = heading;
    o.limits = 1;
    o.threads = 1;
    gf_bem_result *r = NULL;
    int rc = gf_bem_solve(mesh, &o, &r, &err);
    gf_mesh_free(&mesh);
    if (rc) {
        print_error("%s\n", err.message);
        return -1;
    }
    hydro = r->hydro;
    r->hydro = NULL;
    gf_bem_result_free(&r);
    rigid_body(hydro);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    gf_hydro_free(&hydro);
    return 0;
}

/* The table's K^_ij(w_f) = B + i w (A - A_inf) and the largest |K^_ii| over the table. */
static double complex table_K(const gf_hydro *h, int f, int i, int j)
{
    double w = h->omega[f];
    return h->damping[gf_hydro_ij(f, i, j)] + I * w * (h->added_mass[gf_hydro_ij(f, i, j)] - h->added_mass_inf[i * 6 + j]);
}

static double diag_scale(const gf_hydro *h, int i)
{
    double s = 0.0;
    for (int f = 0; f < h->nfreq; f++)
        s = fmax(s, cabs(table_K(h, f, i, i)));
    return s;
}

/* (1) the memories' frequency response at the table's frequencies, relative to the pair's scale
 * (diagonal pairs and the couplings sway-roll and surge-pitch): the convolution's B(w) model
 * (gf_radiation_response: B and its Kramers-Kronig A) within 2 % (surge, heave, pitch, yaw to
 * 1e-5; sway 1 %: the passive projection of the corrected sway-roll B between the table's
 * frequencies), the state space within 2.5 % (found: 2.0 % at most, pitch-surge). */
static void test_memory_response_at_table(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_radiation_ss *ss = NULL;
    assert_int_equal(gf_radiation_ss_identify(hydro, hydro->added_mass_inf, 0.002, 16, &ss, &err), 0);
    assert_true(ss->passive);
    assert_true(ss->matrix_min_eig >= -1e-9);
    const int pi[10] = {0, 1, 2, 3, 4, 5, 1, 3, 0, 4}, pj[10] = {0, 1, 2, 3, 4, 5, 3, 1, 4, 0};
    for (int q = 0; q < 10; q++) {
        int i = pi[q], j = pj[q];
        double ref = sqrt(diag_scale(hydro, i) * diag_scale(hydro, j)), eb = 0.0, ea = 0.0, ec = 0.0;
        for (int f = 0; f < NF; f++) {
            double w = hydro->omega[f];
            double complex kt = table_K(hydro, f, i, j), ks = gf_radiation_ss_eval(ss, i, j, w), kc;
            assert_int_equal(gf_radiation_response(hydro, i, j, 1, &w, &kc, &err), 0);
            eb = fmax(eb, fabs(creal(ks - kt)));
            ea = fmax(ea, fabs(cimag(ks - kt)));
            ec = fmax(ec, cabs(kc - kt));
        }
        print_message("pair %d-%d: order %d, max |Re K^_ss - B| %.2e, |Im K^_ss - w (A - A_inf)| %.2e, "
                      "|K^_conv - K^_table| %.2e of the scale\n",
                      i + 1, j + 1, ss->order[i * 6 + j], eb / ref, ea / ref, ec / ref);
        assert_true(eb <= 0.025 * ref);
        assert_true(ea <= 0.025 * ref);
        assert_true(ec <= 0.02 * ref);
    }
    gf_radiation_ss_free(&ss);
}

/* The frequency-domain RAO per unit amplitude: [-w^2 (M + A) + i w (B + B_lin) + C] x = X,
 * i.e. [-w^2 (M + A_inf) + i w (K^ + B_lin) + C] x = X with K^ = B + i w (A - A_inf) the
 * table's (ss NULL) or the state space's own (gf_radiation_ss_eval). */
static void rao(const gf_hydro *h, const gf_radiation_ss *ss, int f, int b, double complex x[6])
{
    double complex Z[36];
    double w = h->omega[f];
    for (int p = 0; p < 36; p++) {
        double complex K = ss ? gf_radiation_ss_eval(ss, p / 6, p % 6, w) : table_K(h, f, p / 6, p % 6);
        Z[p] = -w * w * (h->mass[p] + h->added_mass_inf[p]) + I * w * (K + damping[p]) + h->restoring[p];
    }
    for (int i = 0; i < 6; i++)
        x[i] = h->excitation[gf_hydro_fhm(h, f, b, i)];
    for (int k = 0; k < 6; k++) { /* Gaussian elimination with partial pivoting */
        int pv = k;
        for (int r = k + 1; r < 6; r++)
            if (cabs(Z[r * 6 + k]) > cabs(Z[pv * 6 + k]))
                pv = r;
        for (int c = 0; c < 6; c++) {
            double complex t = Z[k * 6 + c];
            Z[k * 6 + c] = Z[pv * 6 + c];
            Z[pv * 6 + c] = t;
        }
        double complex t = x[k];
        x[k] = x[pv];
        x[pv] = t;
        for (int r = k + 1; r < 6; r++) {
            double complex m = Z[r * 6 + k] / Z[k * 6 + k];
            for (int c = k; c < 6; c++)
                Z[r * 6 + c] -= m * Z[k * 6 + c];
            x[r] -= m * x[k];
        }
    }
    for (int k = 5; k >= 0; k--) {
        for (int c = k + 1; c < 6; c++)
            x[k] -= Z[k * 6 + c] * x[c];
        x[k] /= Z[k * 6 + k];
    }
}

/* (2) steady state in a regular wave of 0.05 m amplitude at every table frequency, both
 * headings: |x_td - x_fd| <= 2 % |x_fd| in every excited mode: a mode whose largest response
 * over the table is at least 1 % of the largest mode's (rotations as L x angle), at the
 * frequencies where its response is at least 10 % of that largest (roll at 2.2 .. 3.3 rad/s,
 * near a zero of its excitation, 2 .. 4 % of its peak, is not). Found: 1.8 % at most (roll at
 * 0.5 and 0.8 rad/s; sway there 0.5 .. 0.9 %, surge at 2.2 rad/s, 45 deg, 1.4 %), the state
 * space's misfit of the table: the sway memory is 1.4 % of its own K^ off the table at
 * 0.5 rad/s (0.35 % of its largest |K^|), and the RAO solved with the state space's K^ in
 * place of the table's differs from the table's by the same 1.8 %. And |x_td - x_ss| <= 1e-4 |x_ss|, x_ss the RAO
 * with the state space's own K^ (found: 7e-7 at most): the time step, the transient, the
 * extraction over whole periods and the excitation at the table's own frequency add nothing
 * at this level, so what the first bound measures is the memory's misfit of the table. */
static void test_regular_wave_rao(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_radiation_ss *ss = NULL;
    assert_int_equal(gf_radiation_ss_identify(hydro, hydro->added_mass_inf, 0.002, 16, &ss, &err), 0);
    gf_td_params p = gf_test_td_defaults();
    p.dt = 0.01;
    p.modes = 63;
    p.radiation = GF_TD_RADIATION_STATE_SPACE;
    p.ss = ss;
    p.ramp_s = 10.0;
    memcpy(p.linear_damping, damping, sizeof damping);
    double worst = 0.0, worst_ss = 0.0, slow = INFINITY;
    for (int q = 0; q < 36; q++)
        for (int k = 0; k < ss->order[q]; k++)
            slow = fmin(slow, -ss->A[ss->a_offset[q] + k * ss->order[q] + k]);
    print_message("slowest state-space pole: Re = -%.3g 1/s (decay time %.0f s)\n", slow, 1.0 / slow);
    for (int b = 0; b < NH; b++) {
        double peak[6] = {0}; /* each mode's largest response over the table (L x angle for rotations) */
        for (int f = 0; f < NF; f++) {
            double complex xf[6];
            rao(hydro, NULL, f, b, xf);
            for (int i = 0; i < 6; i++)
                peak[i] = fmax(peak[i], cabs(xf[i]) * (i < 3 ? 1.0 : LEN));
        }
        double top = 0.0;
        for (int i = 0; i < 6; i++)
            top = fmax(top, peak[i]);
        for (int f = 0; f < NF; f++) {
            double w = hydro->omega[f], amp = 0.05, om = w, k = gf_wavenumber(w, DEPTH, G), ph = 0.0;
            gf_waves wv = {0};
            wv.n = 1;
            wv.amplitude = &amp;
            wv.omega = &om;
            wv.wavenumber = &k;
            wv.phase = &ph;
            wv.heading = heading[b];
            wv.regular = 1;
            /* the slowest decay: the state space's slowest pole (printed: about 25 s; 160 s left
               1.8e-3 of the surge at 2.2 rad/s, 45 deg, with a 29 s pole), the moorings (30 % of
               critical at 0.31 rad/s, 11 s) and roll (under 17 s): 360 s leaves < 1e-6 */
            p.duration = 360.0 + 10 * 2 * M_PI / w;
            gf_td *td = gf_td_alloc(&p, hydro, &wv, NULL, 0, &err);
            if (td == NULL)
                fail_msg("%s", err.message);
            assert_int_equal(gf_td_run(td, NULL, NULL, &err), 0);
            double complex xf[6], xs[6], xt[6];
            rao(hydro, NULL, f, b, xf);
            rao(hydro, ss, f, b, xs);
            for (int i = 0; i < 6; i++) {
                xt[i] = gf_test_steady_amplitude(gf_td_get_results(td), i, w, 10.0);
                if (peak[i] < 1e-2 * top || cabs(xf[i]) * (i < 3 ? 1.0 : LEN) < 0.1 * peak[i])
                    continue;
                xf[i] *= amp;
                xs[i] *= amp;
                double e = cabs(xt[i] - xf[i]) / cabs(xf[i]), es = cabs(xt[i] - xs[i]) / cabs(xs[i]);
                worst = fmax(worst, e);
                worst_ss = fmax(worst_ss, es);
                print_message("heading %3.0f w %.2f mode %d: |x_fd| %.4e |x_td| %.4e rel diff %.2e (FD with the "
                              "state space's K^: %.1e)\n", heading[b], w, i + 1, cabs(xf[i]), cabs(xt[i]), e, es);
                assert_true(es <= 1e-4);
                assert_true(e <= 0.02);
            }
            gf_td_free(&td);
        }
    }
    print_message("largest relative difference TD - FD: %.2e (FD with the state space's K^: %.2e)\n", worst,
                  worst_ss);
    gf_radiation_ss_free(&ss);
}

/* (3) a non-passive entry: the sway-roll coupling of B at one frequency made larger than
 * sqrt(B22 B44) (a negative eigenvalue of the 6x6 B there). Reported by both memories at that
 * frequency; the state space is still passive. */
static void test_nonpassive_table_reported(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_radiation_ss *ss = NULL;
    assert_int_equal(gf_radiation_ss_identify(hydro, hydro->added_mass_inf, 0.002, 16, &ss, &err), 0);
    print_message("the BEM's table: smallest eigenvalue of the unit-free B %.2e\n", ss->table_min_eig);
    assert_true(ss->table_min_eig >= -1e-3); /* the box's own table is passive to its discretisation */
    gf_radiation_ss_free(&ss);
    int f = 4;
    double *B = hydro->damping + gf_hydro_ij(f, 0, 0), keep[2] = {B[1 * 6 + 3], B[3 * 6 + 1]};
    double c = 1.5 * sqrt(B[7] * B[21]) * (keep[0] < 0.0 ? -1.0 : 1.0);
    B[1 * 6 + 3] = B[3 * 6 + 1] = c;
    assert_int_equal(gf_radiation_ss_identify(hydro, hydro->added_mass_inf, 0.002, 16, &ss, &err), 0);
    gf_retardation *r = NULL;
    assert_int_equal(gf_retardation_compute(hydro, 30.0, 0.05, &r, &err), 0);
    print_message("B_24 = 1.5 sqrt(B_22 B_44) at w = %.2f: table_min_eig %.3f at %.2f rad/s (retardation %.3f at %.2f); "
                  "state space passive %d, matrix min eig %.2e\n",
                  hydro->omega[f], ss->table_min_eig, ss->table_min_eig_omega, r->table_min_eig, r->table_min_eig_omega,
                  ss->passive, ss->matrix_min_eig);
    assert_true(ss->table_min_eig < -0.4); /* 1 - 1.5 = -0.5 in the sway-roll block */
    assert_true(r->table_min_eig < -0.4);
    gf_assert_close(ss->table_min_eig_omega, hydro->omega[f], 1e-12);
    gf_assert_close(r->table_min_eig_omega, hydro->omega[f], 1e-12);
    assert_true(ss->passive);
    assert_true(ss->matrix_min_eig >= -1e-9);
    B[1 * 6 + 3] = keep[0];
    B[3 * 6 + 1] = keep[1];
    gf_retardation_free(&r);
    gf_radiation_ss_free(&ss);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_memory_response_at_table),
        cmocka_unit_test(test_regular_wave_rao),
        cmocka_unit_test(test_nonpassive_table_reported),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
