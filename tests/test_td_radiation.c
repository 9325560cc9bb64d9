/* The radiation states of the time domain (solver/td/td.c advances them by the closed form of
 * RK4 on their linear equations, with the stage outputs from C A^m s): a coupled sway-roll
 * state space written here by hand (modal 2x2 and 1x1 blocks, one pair given as a dense
 * similarity transform, so that both of td.c's forms are used) against a plain RK4 on the whole
 * state [x, x', s] written in this test. */
#include "tests/support/test_support.h"

#include <stdlib.h>
#include <string.h>

#include "solver/td/td.h"
#include "solver/td/td_analytic.h"
#include "tests/support/td_defaults.h"

#define SWAY 1
#define ROLL 3

/* pairs: (sway, sway) 4 states, (sway, roll) 2, (roll, sway) 2, (roll, roll) 3 */
static const int pair_i[4] = {SWAY, SWAY, ROLL, ROLL}, pair_j[4] = {SWAY, ROLL, SWAY, ROLL}, pair_n[4] = {4, 2, 2, 3};

/* Modal blocks: [[a, w], [-w, a]] for a + i w, and real poles. */
static void modal(int q, double *A)
{
    int n = pair_n[q];
    memset(A, 0, sizeof(double) * (size_t)n * n);
    const double blocks[4][2][2] = {{{-0.30, 2.0}, {-0.80, 1.1}}, {{-0.45, 1.6}, {0, 0}}, {{-0.45, 1.6}, {0, 0}},
                                    {{-0.25, 2.3}, {0, 0}}};
    if (q == 3) {
        A[0] = -1.5; /* real pole first, then a complex pair */
        A[1 * 3 + 1] = A[2 * 3 + 2] = blocks[3][0][0];
        A[1 * 3 + 2] = blocks[3][0][1];
        A[2 * 3 + 1] = -blocks[3][0][1];
        return;
    }
    for (int b = 0; 2 * b < n; b++) {
        int k = 2 * b;
        A[k * n + k] = A[(k + 1) * n + k + 1] = blocks[q][b][0];
        A[k * n + k + 1] = blocks[q][b][1];
        A[(k + 1) * n + k] = -blocks[q][b][1];
    }
}

/* The state space; dense_roll: give the (roll, roll) pair as T^-1 A T, T^-1 B, C T with a full T. */
static gf_radiation_ss *build(int dense_roll)
{
    gf_radiation_ss *ss = calloc(1, sizeof *ss);
    int off = 0, aoff = 0;
    for (int q = 0; q < 4; q++) {
        int p = pair_i[q] * 6 + pair_j[q];
        ss->order[p] = pair_n[q];
        ss->offset[p] = off;
        ss->a_offset[p] = aoff;
        off += pair_n[q];
        aoff += pair_n[q] * pair_n[q];
    }
    ss->nstates = off;
    ss->A = calloc((size_t)aoff, sizeof(double));
    ss->B = calloc((size_t)off, sizeof(double));
    ss->C = calloc((size_t)off, sizeof(double));
    /* gains: sway memory ~6e5 N/(m/s), roll ~3e5 N m/(rad/s), couplings ~1e5 */
    const double gain[4] = {6.0e5, 1.2e5, -0.9e5, 3.0e5};
    for (int q = 0; q < 4; q++) {
        int p = pair_i[q] * 6 + pair_j[q], n = pair_n[q];
        double *A = ss->A + ss->a_offset[p], *B = ss->B + ss->offset[p], *C = ss->C + ss->offset[p];
        modal(q, A);
        for (int k = 0; k < n; k++) {
            B[k] = 1.0 + 0.3 * k;
            C[k] = gain[q] / n * (k % 2 ? 0.4 : 1.0);
        }
        if (q == 3 && dense_roll) {
            /* T = [[1, .2, -.3], [.1, 1, .4], [-.2, .3, 1]]; Tinv by Cramer's rule */
            const double T[9] = {1.0, 0.2, -0.3, 0.1, 1.0, 0.4, -0.2, 0.3, 1.0};
            double Ti[9];
            double det = T[0] * (T[4] * T[8] - T[5] * T[7]) - T[1] * (T[3] * T[8] - T[5] * T[6]) +
                         T[2] * (T[3] * T[7] - T[4] * T[6]);
            Ti[0] = (T[4] * T[8] - T[5] * T[7]) / det;
            Ti[1] = (T[2] * T[7] - T[1] * T[8]) / det;
            Ti[2] = (T[1] * T[5] - T[2] * T[4]) / det;
            Ti[3] = (T[5] * T[6] - T[3] * T[8]) / det;
            Ti[4] = (T[0] * T[8] - T[2] * T[6]) / det;
            Ti[5] = (T[2] * T[3] - T[0] * T[5]) / det;
            Ti[6] = (T[3] * T[7] - T[4] * T[6]) / det;
            Ti[7] = (T[1] * T[6] - T[0] * T[7]) / det;
            Ti[8] = (T[0] * T[4] - T[1] * T[3]) / det;
            double AT[9], A2[9], B2[3], C2[3];
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++) {
                    AT[r * 3 + c] = 0.0;
                    for (int k = 0; k < 3; k++)
                        AT[r * 3 + c] += A[r * 3 + k] * T[k * 3 + c];
                }
            for (int r = 0; r < 3; r++) {
                B2[r] = C2[r] = 0.0;
                for (int c = 0; c < 3; c++) {
                    A2[r * 3 + c] = 0.0;
                    for (int k = 0; k < 3; k++)
                        A2[r * 3 + c] += Ti[r * 3 + k] * AT[k * 3 + c];
                    B2[r] += Ti[r * 3 + c] * B[c];
                    C2[r] += C[c] * T[c * 3 + r];
                }
            }
            memcpy(A, A2, sizeof A2);
            memcpy(B, B2, sizeof B2);
            memcpy(C, C2, sizeof C2);
        }
    }
    return ss;
}

static void free_ss(gf_radiation_ss *ss)
{
    free(ss->A);
    free(ss->B);
    free(ss->C);
    free(ss);
}

/* Plain RK4 on z = [x_sway, x_roll, v_sway, v_roll, s...] with the same matrices. */
typedef struct ref_model {
    const gf_radiation_ss *ss;
    double m[2], c[2]; /* M + A_inf and restoring of sway, roll */
} ref_model;

static void ref_rhs(const ref_model *r, const double *z, double *dz)
{
    const gf_radiation_ss *ss = r->ss;
    const int mode[2] = {SWAY, ROLL};
    const double *s = z + 4;
    double F[2] = {-r->c[0] * z[0], -r->c[1] * z[1]};
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++) {
            int p = mode[a] * 6 + mode[b], n = ss->order[p];
            const double *A = ss->A + ss->a_offset[p], *B = ss->B + ss->offset[p], *C = ss->C + ss->offset[p];
            const double *sp = s + ss->offset[p];
            double *dsp = dz + 4 + ss->offset[p];
            for (int k = 0; k < n; k++) {
                F[a] -= C[k] * sp[k];
                double d = B[k] * z[2 + b];
                for (int l = 0; l < n; l++)
                    d += A[k * n + l] * sp[l];
                dsp[k] = d;
            }
        }
    dz[0] = z[2];
    dz[1] = z[3];
    dz[2] = F[0] / r->m[0];
    dz[3] = F[1] / r->m[1];
}

static void test_state_space_closed_form(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_analytic_ship ship;
    gf_analytic_ship_default(&ship);
    gf_hydro *h = NULL;
    assert_int_equal(gf_analytic_hydro(&ship, &h, &err), 0);
    const double dt = 0.01, T = 60.0;
    for (int dense = 0; dense < 2; dense++) {
        gf_radiation_ss *ss = build(dense);
        gf_td_params p = gf_test_td_defaults();
        p.dt = dt;
        p.duration = T;
        p.modes = (1 << SWAY) | (1 << ROLL);
        p.radiation = GF_TD_RADIATION_STATE_SPACE;
        p.ss = ss;
        p.x0[ROLL] = 0.1;
        p.v0[SWAY] = 0.2;
        gf_td *td = gf_td_alloc(&p, h, NULL, NULL, 0, &err);
        assert_non_null(td);
        assert_int_equal(gf_td_run(td, NULL, NULL, &err), 0);
        const gf_td_results *r = gf_td_get_results(td);

        ref_model m = {ss, {ship.mode[SWAY].mass + ship.mode[SWAY].added_mass_inf,
                            ship.mode[ROLL].mass + ship.mode[ROLL].added_mass_inf},
                       {ship.mode[SWAY].restoring, ship.mode[ROLL].restoring}};
        int nz = 4 + ss->nstates;
        double z[32] = {0}, k1[32], k2[32], k3[32], k4[32], zs[32];
        z[1] = 0.1;
        z[2] = 0.2;
        double worst = 0.0, scale[2] = {0.0, 0.0};
        for (int n = 0; n < r->nt; n++) {
            for (int a = 0; a < 2; a++)
                scale[a] = fmax(scale[a], fabs(z[a]));
            worst = fmax(worst, fabs(r->x[n * 6 + SWAY] - z[0]) / 0.05);
            worst = fmax(worst, fabs(r->x[n * 6 + ROLL] - z[1]) / 0.1);
            ref_rhs(&m, z, k1);
            for (int q = 0; q < nz; q++)
                zs[q] = z[q] + 0.5 * dt * k1[q];
            ref_rhs(&m, zs, k2);
            for (int q = 0; q < nz; q++)
                zs[q] = z[q] + 0.5 * dt * k2[q];
            ref_rhs(&m, zs, k3);
            for (int q = 0; q < nz; q++)
                zs[q] = z[q] + dt * k3[q];
            ref_rhs(&m, zs, k4);
            for (int q = 0; q < nz; q++)
                z[q] += dt / 6.0 * (k1[q] + 2.0 * k2[q] + 2.0 * k3[q] + k4[q]);
        }
        print_message("%s (roll, roll) pair: max |x - RK4| %.2e of the scale (sway %.3f m, roll %.3f rad)\n",
                      dense ? "dense" : "modal", worst, scale[0], scale[1]);
        /* the motion is not trivial: sway and roll both move and couple */
        assert_true(scale[0] > 0.05 && scale[1] > 0.05);
        assert_true(worst < 1e-10);
        gf_td_free(&td);
        free_ss(ss);
    }
    gf_hydro_free(&h);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_state_space_closed_form),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
