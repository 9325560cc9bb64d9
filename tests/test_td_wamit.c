/* The time domain on published BEM data: WAMIT v7.2's truncated cylinder in 3 m of water
 * (tests/reference/wamit_v72_cylinder_h3m_wecsim, WEC-Sim's BEMIO example), heave only,
 * rho = 1 and g = 9.81 with WAMIT's normalisation (A = Abar, B = Bbar w, X = Xbar g,
 * C = Cbar g, ULEN = 1), floating freely (m = rho V = 0.241762). The steady heave in small
 * regular waves equals the frequency-domain RAO from WAMIT's own A(w), B(w), X(w) at five
 * table frequencies around the heave resonance, and a free decay with the state space
 * equals the one with the direct convolution. */
#include "tests/support/test_support.h"
#include "tests/support/steady_amplitude.h"

#include <complex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "solver/io/wamit.h"
#include "solver/td/td.h"
#include "tests/support/td_defaults.h"

#define G 9.81
#define VOLUME 0.241762

/* WAMIT's cylinder through the library reader (solver/io/wamit.h), rho = 1 and floating freely
 * (m = rho V): the prefix form, without the .out, so g, depth and the mass come from here. */
static gf_hydro *read_wamit(void)
{
    gf_wamit_defaults d = {.rho = 1.0, .g = G, .depth = 3.0, .mass = VOLUME};
    gf_hydro *h = NULL;
    gf_error err = {0};
    if (gf_hydro_read_wamit(gf_test_path("tests/reference/wamit_v72_cylinder_h3m_wecsim/cyl"), &d, &h, &err))
        print_error("%s\n", err.message);
    return h;
}

static void test_heave_rao(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_hydro *h = read_wamit();
    assert_non_null(h);
    gf_assert_rel(h->restoring[14], G * M_PI * 0.35 * 0.35, 0.01); /* rho g A_wp */
    /* Heave resonance: the table frequency with the largest |RAO|. */
    int fpk = 0;
    double best = 0.0;
    for (int f = 0; f < h->nfreq; f++) {
        double w = h->omega[f];
        double complex Z = -w * w * (VOLUME + h->added_mass[gf_hydro_ij(f, 2, 2)]) +
                           I * w * h->damping[gf_hydro_ij(f, 2, 2)] + h->restoring[14];
        double r = cabs(h->excitation[gf_hydro_fhm(h, f, 0, 2)] / Z);
        if (r > best) {
            best = r;
            fpk = f;
        }
    }
    print_message("heave resonance of the WAMIT cylinder: w = %.3f rad/s, |RAO| = %.3f m/m\n", h->omega[fpk], best);
    gf_td_params p = gf_test_td_defaults();
    p.dt = 0.01;
    p.modes = 1 << 2;
    p.radiation = GF_TD_RADIATION_STATE_SPACE;
    p.ramp_s = 5.0;
    /* one state space for the five runs */
    gf_radiation_ss *ss = NULL;
    assert_int_equal(gf_radiation_ss_identify_modes(h, h->added_mass_inf, 0.002, 16, 1 << 2, &ss, &err), 0);
    p.ss = ss;
    const int offsets[5] = {-6, -3, 0, 3, 6}; /* table steps of 0.04 rad/s */
    for (int q = 0; q < 5; q++) {
        int f = fpk + offsets[q];
        double w = h->omega[f], H = 0.01;
        gf_waves wv = {0};
        double amp = 0.5 * H, om = w, k = w * w / G, ph = 0.0;
        wv.n = 1;
        wv.amplitude = &amp;
        wv.omega = &om;
        wv.wavenumber = &k;
        wv.phase = &ph;
        wv.heading = 0.0;
        wv.regular = 1;
        p.duration = 60.0 + 40 * 2 * M_PI / w; /* heave damping ratio ~0.02: 1/(zeta w) ~ 15 s */
        gf_td *td = gf_td_alloc(&p, h, &wv, NULL, 0, &err);
        if (td == NULL)
            fail_msg("%s", err.message);
        assert_int_equal(gf_td_run(td, NULL, NULL, &err), 0);
        double complex Z = -w * w * (VOLUME + h->added_mass[gf_hydro_ij(f, 2, 2)]) +
                           I * w * h->damping[gf_hydro_ij(f, 2, 2)] + h->restoring[14];
        double complex rao = amp * h->excitation[gf_hydro_fhm(h, f, 0, 2)] / Z;
        double complex xt = gf_test_steady_amplitude(gf_td_get_results(td), 2, w, 10);
        print_message("w = %.3f: |x_td| %.5g, |x_fd| %.5g, rel diff %.2e (ss order %d, fit %.2e)\n", w, cabs(xt),
                      cabs(rao), cabs(xt - rao) / cabs(rao), gf_td_state_space(td)->order[14],
                      gf_td_state_space(td)->fit_error[14]);
        assert_true(cabs(xt - rao) < 0.01 * cabs(rao));
        gf_td_free(&td);
    }
    gf_radiation_ss_free(&ss);
    gf_hydro_free(&h);
}

static void test_heave_decay_ss_vs_convolution(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_hydro *h = read_wamit();
    assert_non_null(h);
    const gf_td_results *r[2];
    gf_td *td[2];
    for (int m = 0; m < 2; m++) {
        gf_td_params p = gf_test_td_defaults();
        p.dt = 0.01;
        p.duration = 20.0;
        p.modes = 1 << 2;
        p.radiation = m ? GF_TD_RADIATION_CONVOLUTION : GF_TD_RADIATION_STATE_SPACE;
        p.memory_s = 15.0;
        p.ss_tolerance = 0.002;
        p.ss_max_order = 16;
        p.x0[2] = 0.05;
        td[m] = gf_td_alloc(&p, h, NULL, NULL, 0, &err);
        assert_non_null(td[m]);
        assert_int_equal(gf_td_run(td[m], NULL, NULL, &err), 0);
        r[m] = gf_td_get_results(td[m]);
    }
    double d = 0.0, s = 0.0;
    for (int k = 0; k < r[0]->nt; k++) {
        double a = r[0]->x[k * 6 + 2], b = r[1]->x[k * 6 + 2];
        d += (a - b) * (a - b);
        s += b * b;
    }
    print_message("heave decay: rms(ss - conv) / rms = %.2e\n", sqrt(d / s));
    assert_true(sqrt(d / s) < 0.01);
    gf_td_free(&td[0]);
    gf_td_free(&td[1]);
    gf_hydro_free(&h);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_heave_rao),
        cmocka_unit_test(test_heave_decay_ss_vs_convolution),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
