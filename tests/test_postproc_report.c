/* The batch report (postproc/report.h): table rows from batch.jsonl lines with known numbers,
 * the anti-roll rate derived for a sim spin sweep, failed members, a broken line skipped,
 * and the reference comparison (values and trends). */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "postproc/report.h"

static char *render(const char *jsonl, const char *ref)
{
    gf_report r;
    gf_error err = {0};
    assert_int_equal(gf_report_parse(jsonl, &r, &err), GF_OK);
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    const char *fig[1] = {"figures/sweep_spin_rpm.png"};
    assert_int_equal(gf_report_write_markdown(m, &r, "T", ref, fig, 1, ""), GF_OK);
    fclose(m);
    gf_report_release(&r);
    return buf;
}

#define RUN_LINE(m, rpm, off, on, anti)                                                                        \
    "{\"member\":" #m ",\"name\":\"00" #m "_spin_rpm-" #rpm "\",\"command\":\"run\",\"overrides\":{\"gyro.spin_rpm\":\"" #rpm \
    "\"},\"case_hash\":\"h\",\"ok\":true,\"exit_code\":0,\"output\":\"00" #m "_spin_rpm-" #rpm "/run.h5\",\"wall_s\":1,"    \
    "\"result\":{\"gyro_off\":{\"roll_mean_amplitude_deg\":" #off ",\"wave_hs_measured\":1.5},\"gyro_on\":{"                \
    "\"roll_mean_amplitude_deg\":" #on ",\"precession_max_deg\":55,\"gimbal_torque_rms\":12000,"                           \
    "\"wave_hs_measured\":1.5},\"anti_roll_rate\":" #anti "}}\n"

static void run_table(void **state)
{
    (void)state;
    const char *jsonl = RUN_LINE(1, 1000, 8.1, 4.5, 0.444444) RUN_LINE(0, 0, 8.1, 8.1, 0)
        "{\"member\":2,\"name\":\"002_spin_rpm-2000\",\"command\":\"run\",\"overrides\":{\"gyro.spin_rpm\":\"2000\"},"
        "\"case_hash\":\"h\",\"ok\":false,\"exit_code\":4,\"output\":\"\",\"wall_s\":1,\"error\":\"step too large\","
        "\"result\":null}\n"
        "{\"member\":3,\"name\":\"003_sp"; /* a line cut by a crash */
    const char *ref = "# comment\n"
                      "gyro.spin_rpm\t1000\troll_on_deg\t4.0\tmade-up reference\n"
                      "gyro.spin_rpm\t*\troll_on_deg\tdecreasing\ttrend\n"
                      "waves.hs\t1.5\troll_on_deg\t2.9\tnot in this batch\n";
    char *md = render(jsonl, ref);
    /* rows sorted by member, columns: off, on, anti-roll %, precession, torque (kN m), Hs */
    const char *r0 = "| 000_spin_rpm-0 | 0 | 8.1 | 8.1 | 0 | 55 | 12 | 1.5 |";
    const char *r1 = "| 001_spin_rpm-1000 | 1000 | 8.1 | 4.5 | 44.44 | 55 | 12 | 1.5 |";
    assert_non_null(strstr(md, r0));
    assert_non_null(strstr(md, r1));
    assert_true(strstr(md, r0) < strstr(md, r1));
    assert_non_null(strstr(md, "| 002_spin_rpm-2000 | 2000 | failed |"));
    assert_non_null(strstr(md, "- `002_spin_rpm-2000`: step too large"));
    assert_null(strstr(md, "003_sp"));
    /* reference: 4.5 against 4.0 is +12.5 %; the trend over the successful members 8.1 -> 4.5 */
    assert_non_null(strstr(md, "| gyro.spin_rpm | 1000 | roll_on_deg | 4.5 | 4.0 | +12.5 % | made-up reference |"));
    assert_non_null(strstr(md, "8.1 → 4.5 (decreasing) | decreasing | same trend |"));
    assert_null(strstr(md, "not in this batch"));
    assert_non_null(strstr(md, "![figures/sweep_spin_rpm.png](figures/sweep_spin_rpm.png)"));
    free(md);
}

#define SIM_LINE(m, rpm, hs, roll)                                                                             \
    "{\"member\":" #m ",\"name\":\"m" #m "\",\"command\":\"sim\",\"overrides\":{\"gyro.spin_rpm\":\"" #rpm      \
    "\",\"waves.hs\":\"" #hs "\"},\"case_hash\":\"h\",\"ok\":true,\"exit_code\":0,\"output\":\"m/run.h5\","  \
    "\"wall_s\":1,\"result\":{\"roll_mean_amplitude_deg\":" #roll ",\"roll_rms_deg\":1}}\n"

static void sim_spin_sweep_anti_roll(void **state)
{
    (void)state;
    /* anti-roll rate of each member against the spin-0 member of the same wave height */
    const char *jsonl = SIM_LINE(0, 0, 0.5, 4.0) SIM_LINE(1, 0, 1.5, 10.0) SIM_LINE(2, 2000, 0.5, 1.0)
        SIM_LINE(3, 2000, 1.5, 4.0);
    gf_report r;
    gf_error err = {0};
    assert_int_equal(gf_report_parse(jsonl, &r, &err), GF_OK);
    int ca = gf_report_column(&r, "anti_roll_pct");
    assert_true(ca >= 0);
    gf_assert_close(r.row[2].col[ca], 75.0, 1e-12);
    gf_assert_close(r.row[3].col[ca], 60.0, 1e-12);
    gf_assert_close(r.row[0].col[ca], 0.0, 1e-12);
    gf_report_release(&r);
}

/* The conditions of each member (sea, durations, cycles, flag, hydro.h5) in their own section
 * and beside every comparison with the reference. */
#define RUN_LINE_FULL(m, hs, cycles, flag)                                                                     \
    "{\"member\":" #m ",\"name\":\"m" #m "\",\"command\":\"run\",\"overrides\":{\"waves.hs\":\"" #hs "\"},"        \
    "\"case_hash\":\"h\",\"ok\":true,\"exit_code\":0,\"output\":\"m/run.h5\",\"wall_s\":1,\"statistics\":\"" flag   \
    "\",\"result\":{\"gyro_off\":{\"roll_mean_amplitude_deg\":8,\"roll_mean_amplitude_se_deg\":0.5,"                \
    "\"roll_cycles\":" #cycles ",\"transient_s\":50,\"record_s\":550,\"statistics\":\"" flag "\"},"                 \
    "\"gyro_on\":{\"roll_mean_amplitude_deg\":3,\"roll_cycles\":130,\"transient_s\":50,\"record_s\":550,"          \
    "\"statistics\":\"ok\"},\"anti_roll_rate\":0.625,\"files\":{\"hydro\":{\"path\":\"cache/hydro-ab.h5\","           \
    "\"source\":\"reused\"}},\"sea\":{\"spectrum\":\"pm\",\"hs\":" #hs ",\"tp\":4,\"heading\":90},"              \
    "\"duration_s\":600}}\n"

static void conditions(void **state)
{
    (void)state;
    const char *jsonl = RUN_LINE_FULL(0, 1.5, 121, "ok") RUN_LINE_FULL(1, 2.5, 40, "few_cycles");
    const char *ref = "waves.hs\t1.5\troll_on_deg\t2.9\tSec. 5.3.1\n"
                      "waves.hs\t*\troll_on_deg\tdecreasing\ttrend\n";
    gf_report r;
    gf_error err = {0};
    assert_int_equal(gf_report_parse(jsonl, &r, &err), GF_OK);
    assert_int_equal(r.row[0].cycles, 121);
    assert_int_equal(r.row[1].cycles, 40);
    assert_string_equal(r.row[1].statistics, "few_cycles");
    assert_string_equal(r.row[0].hydro, "cache/hydro-ab.h5");
    gf_assert_close(r.row[1].hs, 2.5, 0);
    gf_assert_close(r.row[0].duration_s, 600, 0);
    gf_assert_close(r.row[0].col[gf_report_column(&r, "roll_off_se_deg")], 0.5, 0);
    gf_assert_close(r.row[1].col[gf_report_column(&r, "cycles")], 40, 0);
    gf_report_release(&r);
    char *md = render(jsonl, ref);
    assert_non_null(strstr(md, "## Conditions"));
    assert_non_null(strstr(md, "| m0 | PM Hs 1.5 m, Tp 4 s, 90 deg | 600 | 50 | 550 | 121 | ok | `cache/hydro-ab.h5` |"));
    assert_non_null(strstr(md, "| m1 | PM Hs 2.5 m, Tp 4 s, 90 deg | 600 | 50 | 550 | 40 | few_cycles |"));
    /* beside the comparison: the member's sea, durations, cycles and hydro.h5 */
    assert_non_null(strstr(md, "| waves.hs | 1.5 | roll_on_deg | 3 | 2.9 | +3.4 % | Sec. 5.3.1 | PM Hs 1.5 m, Tp 4 s, "
                               "heading 90 deg; 600 s, transient 50 s; hydro.h5 `cache/hydro-ab.h5`; 121 roll cycles |"));
    assert_non_null(strstr(md, "| trend | per member (section Conditions) |"));
    free(md);
}

static void not_a_batch(void **state)
{
    (void)state;
    gf_report r;
    gf_error err = {0};
    assert_int_equal(gf_report_parse("{\"a\": 1}\nnot json\n", &r, &err), GF_EPARSE);
    assert_non_null(strstr(err.message, "no member lines"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(run_table),
        cmocka_unit_test(sim_spin_sweep_anti_roll),
        cmocka_unit_test(conditions),
        cmocka_unit_test(not_a_batch),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
