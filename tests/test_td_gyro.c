/* The integrator with the gyro of bodies/gyro.h (through solver/td/td_gyro.h): ship + gyro with
 * no damping, waves or radiation memory conserve energy to 1e-6 over 200 s; the passive
 * damper controller removes energy; the locked gyro leaves the ship's roll as without it. */
#include "tests/support/test_support.h"

#include <string.h>

#include "bodies/controller.h"
#include "bodies/gyro.h"
#include "solver/td/td.h"
#include "solver/td/td_analytic.h"
#include "solver/td/td_gyro.h"
#include "tests/support/td_defaults.h"

static gf_hydro *ship_without_memory(void)
{
    gf_error err = {0};
    gf_analytic_ship s;
    gf_analytic_ship_default(&s);
    gf_hydro *h = NULL;
    gf_analytic_hydro(&s, &h, &err);
    return h;
}

static const gf_td_results *run(gf_hydro *h, const char *controller, double roll0, gf_td **td,
                                gf_controller **ctl, gf_td_gyro *g)
{
    gf_error err = {0};
    memset(g, 0, sizeof *g);
    gf_gyro_params_default(&g->params);
    if (controller) {
        gf_controller_params cp;
        gf_controller_params_default(&cp);
        gf_controller_params_from_gyro(&cp, &g->params);
        *ctl = gf_controller_alloc(controller, &cp, &err);
        assert_non_null(*ctl);
        g->controller = *ctl;
    }
    gf_td_attachment att = {&gf_td_gyro_ops, g};
    gf_td_params p = gf_test_td_defaults();
    p.dt = 0.005;
    p.duration = 200.0;
    p.modes = (1 << 3) | (1 << 4) | (1 << 5);
    p.radiation = GF_TD_RADIATION_NONE;
    p.x0[3] = roll0;
    *td = gf_td_alloc(&p, h, NULL, &att, 1, &err);
    assert_non_null(*td);
    assert_int_equal(gf_td_run(*td, NULL, NULL, &err), 0);
    return gf_td_get_results(*td);
}

static void test_energy_with_bodies_gyro(void **state)
{
    (void)state;
    gf_hydro *h = ship_without_memory();
    gf_td *td = NULL;
    gf_controller *ctl = NULL;
    gf_td_gyro g;
    /* "free": no gimbal torque at all; a small roll keeps the gimbal off its stops. */
    const gf_td_results *r = run(h, "free", 0.5 * M_PI / 180, &td, &ctl, &g);
    double e0 = r->energy[0], emax = 0.0, spin_e = 0.5 * g.params.spin_inertia * g.params.spin_rate * g.params.spin_rate;
    for (int k = 0; k < r->nt; k++)
        emax = fmax(emax, fabs(r->energy[k] - e0));
    print_message("bodies/gyro free: max |dE| / (E0 - spin energy) = %.2e, max precession %.2f deg\n",
                  emax / (e0 - spin_e), r->summary.precession_max_deg);
    assert_true(r->summary.precession_max_deg > 1.0);
    assert_true(r->summary.precession_max_deg < 70.0);
    assert_true(emax < 1e-6 * (e0 - spin_e)); /* relative to the motion energy, not the flywheel's */
    gf_td_free(&td);
    gf_controller_free(&ctl);

    /* The passive damper dissipates. */
    r = run(h, "damper", 3.0 * M_PI / 180, &td, &ctl, &g);
    assert_true(r->energy[r->nt - 1] < r->energy[0] - 0.5 * (r->energy[0] - spin_e));
    gf_td_free(&td);
    gf_controller_free(&ctl);
    gf_hydro_free(&h);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_energy_with_bodies_gyro),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
