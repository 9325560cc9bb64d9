/* The statistics of a roll record (solver/td/statistics.h): on synthetic narrow-band Gaussian
 * roll records, whose half-cycle peaks are Rayleigh-distributed with a known mean amplitude
 * sigma sqrt(pi / 2) and significant amplitude 2.0019 sigma, the 95 % confidence intervals
 * cover the truth in 90-99 % of 200 seeds and their width falls as 1 / sqrt(cycles); the
 * cycle count; the flags of a record shorter than its transient, one with fewer than 2 peaks
 * and one with fewer than 50 cycles; Student's t quantiles. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "solver/td/statistics.h"
#include "solver/td/td.h"

static uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static double uniform(uint64_t *s)
{
    return (double)(splitmix64(s) >> 11) * 0x1.0p-53;
}

enum { NCOMP = 400, SAMPLES_PER_CYCLE = 40 };
static const double T0 = 4.0, ZETA = 0.05, SIGMA = 0.1; /* natural period (s), damping ratio, std of roll (rad) */

/* A narrow-band Gaussian roll record: the response spectrum of a linear oscillator (period T0,
 * damping ratio ZETA) to white noise, S(w) ~ 1 / ((w0^2 - w^2)^2 + (2 ZETA w0 w)^2), over
 * [0.7 w0, 1.3 w0] as NCOMP components with complex Gaussian coefficients (Rayleigh amplitude,
 * uniform phase, one frequency drawn in each bin), E[phi^2] = sum S_k dw = SIGMA^2. Random
 * amplitudes, not amplitudes fixed at sqrt(2 S dw): with fixed ones every realisation has
 * nearly the same variance over a record as long as 2 pi / dw, and records would differ less
 * than records of a Gaussian process do (Tucker, Challenor and Carter 1984, Appl. Ocean Res.
 * 6, 118). The period 2 pi / dw = 2670 s exceeds the longest record (400 cycles, 1600 s).
 * phi[n], t[n] with n = ncycles SAMPLES_PER_CYCLE + 1. */
static void roll_record(uint64_t seed, int ncycles, double *t, double *phi)
{
    const double w0 = 2 * M_PI / T0, lo = 0.7 * w0, dw = 0.6 * w0 / NCOMP, dt = T0 / SAMPLES_PER_CYCLE;
    double a[NCOMP], var = 0.0;
    double complex z[NCOMP], step[NCOMP];
    uint64_t s = seed * 0x2545f4914f6cdd1dULL + 1;
    for (int k = 0; k < NCOMP; k++) {
        double w = lo + (k + uniform(&s)) * dw;
        double S = 1.0 / (pow(w0 * w0 - w * w, 2) + pow(2 * ZETA * w0 * w, 2));
        var += S * dw;
        double u1 = uniform(&s), u2 = uniform(&s);
        a[k] = sqrt(S * dw) * sqrt(-2 * log(1 - u1)); /* E[a^2] / 2 = S dw */
        z[k] = cexp(I * 2 * M_PI * u2);
        step[k] = cexp(I * w * dt);
    }
    for (int k = 0; k < NCOMP; k++)
        a[k] *= SIGMA / sqrt(var);
    int n = ncycles * SAMPLES_PER_CYCLE + 1;
    for (int i = 0; i < n; i++) {
        double x = 0.0;
        for (int k = 0; k < NCOMP; k++) {
            x += a[k] * creal(z[k]);
            z[k] *= step[k];
        }
        t[i] = i * dt;
        phi[i] = x;
    }
}

static const double DEG = 180.0 / M_PI;

/* The CI of the mean roll amplitude covers sigma sqrt(pi / 2) in 90-99 % of 200 seeds (200 cycles
 * each); the significant amplitude's covers 2.0019 sigma as often. */
static void ci_coverage(void **state)
{
    (void)state;
    const int nseed = 200, ncyc = 200, n = ncyc * SAMPLES_PER_CYCLE + 1;
    double *t = malloc(sizeof(double) * n), *phi = malloc(sizeof(double) * n);
    const double truth_mean = SIGMA * sqrt(M_PI / 2) * DEG;
    const double truth_sig = SIGMA * (sqrt(2 * log(3.0)) + 3 * sqrt(M_PI / 2) * erfc(sqrt(log(3.0)))) * DEG;
    int cover_mean = 0, cover_sig = 0;
    double avg_mean = 0.0, avg_sig = 0.0, avg_neff = 0.0, avg_cycles = 0.0;
    for (int seed = 1; seed <= nseed; seed++) {
        roll_record((uint64_t)seed, ncyc, t, phi);
        gf_td_summary s;
        memset(&s, 0, sizeof s);
        gf_error err = {0};
        assert_int_equal(gf_td_roll_statistics(t, phi, 1, n, 0.0, &s, &err), GF_OK);
        assert_int_equal(s.flag, GF_TD_STATS_OK);
        cover_mean += s.roll_mean_amplitude_ci_deg[0] <= truth_mean && truth_mean <= s.roll_mean_amplitude_ci_deg[1];
        cover_sig += s.roll_significant_amplitude_ci_deg[0] <= truth_sig &&
                     truth_sig <= s.roll_significant_amplitude_ci_deg[1];
        avg_mean += s.roll_mean_amplitude_deg / nseed;
        avg_sig += s.roll_significant_amplitude_deg / nseed;
        avg_neff += s.peaks_effective / nseed;
        avg_cycles += (double)s.ncycles / nseed;
    }
    print_message("mean amplitude: average %.4f deg (truth %.4f), CI covers in %d of %d seeds\n", avg_mean, truth_mean,
                  cover_mean, nseed);
    print_message("significant: average %.4f deg (truth %.4f), CI covers in %d of %d seeds\n", avg_sig, truth_sig,
                  cover_sig, nseed);
    print_message("effective peaks %.1f, cycles %.1f (of %d periods T0)\n", avg_neff, avg_cycles, ncyc);
    assert_true(cover_mean >= 180 && cover_mean <= 198);
    assert_true(cover_sig >= 180 && cover_sig <= 198);
    /* the estimators themselves: within 2 % of the Rayleigh values on average over the seeds */
    gf_assert_rel(avg_mean, truth_mean, 0.02);
    gf_assert_rel(avg_sig, truth_sig, 0.02);
    /* the zero up-crossing period of a narrow-band record is close to T0 */
    assert_true(avg_cycles > 0.95 * ncyc && avg_cycles < 1.05 * ncyc);
    free(t);
    free(phi);
}

/* Four times the cycles halve the standard error: its average over 50 seeds at 100 and 400
 * cycles has a ratio of 2 within 10 %; the interval's width falls by that and by the smaller t
 * quantile of more degrees of freedom (ratio 2 to 2.6). */
static void ci_width_scaling(void **state)
{
    (void)state;
    const int nseed = 50, ncyc[2] = {100, 400};
    double width[2] = {0, 0}, se[2] = {0, 0}, se_sig[2] = {0, 0};
    for (int q = 0; q < 2; q++) {
        int n = ncyc[q] * SAMPLES_PER_CYCLE + 1;
        double *t = malloc(sizeof(double) * n), *phi = malloc(sizeof(double) * n);
        for (int seed = 1; seed <= nseed; seed++) {
            roll_record((uint64_t)(1000 + seed), ncyc[q], t, phi);
            gf_td_summary s;
            memset(&s, 0, sizeof s);
            gf_error err = {0};
            assert_int_equal(gf_td_roll_statistics(t, phi, 1, n, 0.0, &s, &err), GF_OK);
            width[q] += (s.roll_mean_amplitude_ci_deg[1] - s.roll_mean_amplitude_ci_deg[0]) / nseed;
            se[q] += s.roll_mean_amplitude_se_deg / nseed;
            se_sig[q] += s.roll_significant_amplitude_se_deg / nseed;
        }
        free(t);
        free(phi);
    }
    print_message("average SE of the mean amplitude %.4f deg at %d cycles, %.4f deg at %d (ratio %.3f); of the "
                  "significant %.4f / %.4f (ratio %.3f); CI width %.4f / %.4f (ratio %.3f)\n",
                  se[0], ncyc[0], se[1], ncyc[1], se[0] / se[1], se_sig[0], se_sig[1], se_sig[0] / se_sig[1],
                  width[0], width[1], width[0] / width[1]);
    assert_true(se[0] / se[1] > 1.8 && se[0] / se[1] < 2.2);
    assert_true(se_sig[0] / se_sig[1] > 1.8 && se_sig[0] / se_sig[1] < 2.2);
    assert_true(width[0] / width[1] > 2.0 && width[0] / width[1] < 2.6);
}

/* A regular roll phi = A sin(2 pi t / T) sampled at T / 40: every peak A, no spread. */
static void regular(double *t, double *phi, int n, double amplitude)
{
    for (int i = 0; i < n; i++) {
        t[i] = i * T0 / SAMPLES_PER_CYCLE;
        phi[i] = amplitude * sin(2 * M_PI * t[i] / T0 + 0.1);
    }
}

/* The flags: no statistics for a record that ends before its transient or with fewer than 2
 * peaks (NaN, not zero); a note below 50 cycles; none at 60. */
static void flags(void **state)
{
    (void)state;
    enum { N = 60 * SAMPLES_PER_CYCLE + 1 };
    static double t[N], phi[N];
    regular(t, phi, N, 0.2);
    gf_error err = {0};
    gf_td_summary s;
    char note[512];
    /* the whole record inside the transient */
    memset(&s, 0, sizeof s);
    assert_int_equal(gf_td_roll_statistics(t, phi, 1, N, 1000.0, &s, &err), GF_OK);
    assert_int_equal(s.flag, GF_TD_STATS_SHORT_RECORD);
    assert_true(isnan(s.roll_mean_amplitude_deg) && isnan(s.roll_significant_amplitude_deg) && isnan(s.roll_rms_deg));
    assert_true(isnan(s.roll_mean_amplitude_ci_deg[0]) && isnan(s.roll_mean_amplitude_ci_deg[1]));
    assert_int_equal(s.ncycles, 0);
    assert_int_equal(gf_td_summary_note(&s, note, sizeof note), 1);
    assert_non_null(strstr(note, "transient"));
    assert_string_equal(gf_td_stats_flag_name(s.flag), "record_shorter_than_transient");
    /* one peak after the transient: 1.2 half cycles */
    double tr = t[N - 1] - 0.6 * T0;
    memset(&s, 0, sizeof s);
    assert_int_equal(gf_td_roll_statistics(t, phi, 1, N, tr, &s, &err), GF_OK);
    assert_int_equal(s.flag, GF_TD_STATS_FEW_PEAKS);
    assert_true(s.npeaks < 2);
    assert_true(isnan(s.roll_mean_amplitude_deg) && isnan(s.roll_significant_amplitude_deg));
    assert_true(s.roll_rms_deg > 0); /* the samples are there */
    assert_int_equal(gf_td_summary_note(&s, note, sizeof note), 1);
    assert_string_equal(gf_td_stats_flag_name(s.flag), "fewer_than_2_peaks");
    /* 20 cycles after a transient of 40 periods: statistics with a note */
    memset(&s, 0, sizeof s);
    assert_int_equal(gf_td_roll_statistics(t, phi, 1, N, 40 * T0, &s, &err), GF_OK);
    assert_int_equal(s.flag, GF_TD_STATS_FEW_CYCLES);
    assert_true(s.ncycles >= 19 && s.ncycles <= 20);
    gf_assert_close(s.record_s, 20 * T0, 1e-9);
    gf_assert_close(s.transient_s, 40 * T0, 0);
    gf_assert_rel(s.roll_mean_amplitude_deg, 0.2 * DEG, 1e-2); /* the largest sample of each half cycle */
    assert_int_equal(gf_td_summary_note(&s, note, sizeof note), 1);
    assert_non_null(strstr(note, "fewer than 50"));
    /* no spread between equal peaks: an interval of (nearly) zero width around the value */
    assert_true(s.roll_mean_amplitude_ci_deg[1] - s.roll_mean_amplitude_ci_deg[0] < 1e-3);
    /* the whole 60 cycles: no note */
    memset(&s, 0, sizeof s);
    assert_int_equal(gf_td_roll_statistics(t, phi, 1, N, 0.0, &s, &err), GF_OK);
    assert_int_equal(s.flag, GF_TD_STATS_OK);
    assert_true(s.ncycles >= 59 && s.ncycles <= 60);
    assert_int_equal(gf_td_summary_note(&s, note, sizeof note), 0);
    assert_string_equal(note, "");
}

/* gf_td_statistics on a results record: the short record gives NaN window statistics and
 * keeps the precession of the whole run. */
static void results_short_record(void **state)
{
    (void)state;
    enum { N = 11 };
    double t[N], x[N * 6] = {0}, eta[N] = {0}, att[N * GF_TD_ATT_NOUT] = {0};
    for (int i = 0; i < N; i++) {
        t[i] = i;
        x[i * 6 + 3] = 0.1 * sin(i);
        att[i * GF_TD_ATT_NOUT + GF_TD_ATT_ANGLE] = 0.01 * i;
    }
    gf_td_results r = {.nt = N, .natt = 1, .t = t, .x = x, .eta = eta, .att = att};
    gf_td_summary s = {.wall_s = 3.0};
    gf_error err = {0};
    assert_int_equal(gf_td_statistics(&r, 20.0, &s, &err), GF_OK);
    assert_int_equal(s.flag, GF_TD_STATS_SHORT_RECORD);
    assert_true(isnan(s.roll_mean_amplitude_deg) && isnan(s.wave_hs_measured) && isnan(s.gimbal_torque_rms));
    gf_assert_close(s.precession_max_deg, 0.1 * DEG, 1e-12);
    gf_assert_close(s.wall_s, 3.0, 0);
}

/* Student's t quantiles against tables (Abramowitz and Stegun Table 26.10), and the interval
 * of independent normal samples: 1.96 sigma / sqrt(n) within 10 %. */
static void t_quantiles_and_iid(void **state)
{
    (void)state;
    gf_assert_close(gf_td_t975(1), 12.706, 1e-3);
    gf_assert_close(gf_td_t975(2), 4.303, 1e-3);
    gf_assert_close(gf_td_t975(5), 2.571, 1e-3);
    gf_assert_close(gf_td_t975(10), 2.228, 1e-3);
    gf_assert_close(gf_td_t975(30), 2.042, 1e-3);
    gf_assert_close(gf_td_t975(1e9), 1.960, 1e-3);
    assert_true(gf_td_t975(1.5) < gf_td_t975(1) && gf_td_t975(1.5) > gf_td_t975(2));
    enum { N = 2000 };
    static double x[N];
    uint64_t s = 7;
    for (int k = 0; k < N; k += 2) { /* Box-Muller */
        double u1 = uniform(&s), u2 = uniform(&s), rr = sqrt(-2 * log(1 - u1));
        x[k] = rr * cos(2 * M_PI * u2);
        x[k + 1] = rr * sin(2 * M_PI * u2);
    }
    double nu = 0, ne = 0, hw = gf_td_t975(99) * gf_td_mean_se(x, N, &nu, &ne);
    print_message("iid: half width %.4f (1.96 / sqrt(n) = %.4f), nu %.0f, n_eff %.0f\n", hw, 1.96 / sqrt(N), nu, ne);
    gf_assert_rel(hw, 1.96 / sqrt(N), 0.1);
    assert_true(ne > 0.7 * N);
    assert_true(isnan(gf_td_mean_se(x, 1, NULL, NULL)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ci_coverage),
        cmocka_unit_test(ci_width_scaling),
        cmocka_unit_test(flags),
        cmocka_unit_test(results_short_record),
        cmocka_unit_test(t_quantiles_and_iid),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
