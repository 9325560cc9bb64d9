/* Batches (solver/setup/batch.h, gyroflume batch): the cartesian product and its order, member
 * names, bad sweeps named in the error, --resume running only the members not done, and a
 * member that fails recorded with its own status and message while the others run. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "solver/setup/batch.h"
#include "solver/cli/commands.h"

static void product_and_order(void **state)
{
    (void)state;
    gf_batch_plan p;
    gf_batch_plan_init(&p);
    gf_error err = {0};
    assert_int_equal(gf_batch_plan_add(&p, "gyro.spin_rpm=0, 1000,2000", &err), GF_OK);
    assert_int_equal(gf_batch_plan_add(&p, "waves.hs=0.5,1.5", &err), GF_OK);
    assert_int_equal(gf_batch_plan_add(&p, "gyro.controller=paper,\"damper\"", &err), GF_OK);
    assert_int_equal(p.nmember, 3 * 2 * 2);
    /* nested loops in the order given, the last sweep fastest; every combination once */
    int seen[3][2][2] = {{{0}}};
    for (long m = 0; m < p.nmember; m++) {
        int idx[GF_BATCH_SWEEP_MAX];
        gf_batch_member_indices(&p, m, idx);
        assert_int_equal(idx[0], (int)(m / 4));
        assert_int_equal(idx[1], (int)((m / 2) % 2));
        assert_int_equal(idx[2], (int)(m % 2));
        seen[idx[0]][idx[1]][idx[2]]++;
    }
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 2; b++)
            for (int c = 0; c < 2; c++)
                assert_int_equal(seen[a][b][c], 1);
    char buf[256];
    gf_batch_member_override(&p, 5, 1, buf, sizeof buf);
    assert_string_equal(buf, "waves.hs=0.5");
    gf_batch_member_override(&p, 5, 0, buf, sizeof buf);
    assert_string_equal(buf, "gyro.spin_rpm=1000");
    gf_batch_member_override(&p, 11, 2, buf, sizeof buf);
    assert_string_equal(buf, "gyro.controller=\"damper\"");
    gf_batch_member_name(&p, 11, buf, sizeof buf);
    assert_string_equal(buf, "011_spin_rpm-2000_hs-1.5_controller-_damper_");
    gf_batch_plan_release(&p);
    /* a list as in study.sweep */
    gf_batch_plan_init(&p);
    assert_int_equal(gf_batch_plan_add_list(&p, "waves.period=2,3,4,5; waves.heading = 30,60,90 ;", &err), GF_OK);
    assert_int_equal(p.nsweep, 2);
    assert_int_equal(p.nmember, 12);
    assert_string_equal(p.sweep[1].key, "waves.heading");
    assert_string_equal(p.sweep[1].value[2], "90");
    gf_batch_plan_release(&p);
}

static void bad_sweeps(void **state)
{
    (void)state;
    gf_batch_plan p;
    gf_batch_plan_init(&p);
    gf_error err = {0};
    assert_int_equal(gf_batch_plan_add(&p, "gyro.spinrpm=0,1000", &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "'gyro.spinrpm'"));
    gf_error_clear(&err);
    assert_int_equal(gf_batch_plan_add(&p, "waves.hs", &err), GF_EINVAL);
    gf_error_clear(&err);
    assert_int_equal(gf_batch_plan_add(&p, "waves.hs=1,,2", &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "empty value"));
    gf_error_clear(&err);
    assert_int_equal(gf_batch_plan_add(&p, "waves.hs=1,2", &err), GF_OK);
    assert_int_equal(gf_batch_plan_add(&p, "waves.hs=3", &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "twice"));
    assert_int_equal(p.nsweep, 1);
    assert_int_equal(p.nmember, 2);
    gf_batch_plan_release(&p);
}

static int run_batch(const char *dir, int resume, const char *extra)
{
    char *argv[32];
    int n = 0;
    argv[n++] = "batch";
    argv[n++] = "--quiet";
    argv[n++] = "-o";
    argv[n++] = (char *)dir;
    argv[n++] = "--set";
    argv[n++] = "sim.hydro=\"analytic\"";
    argv[n++] = "--set";
    argv[n++] = "sim.duration=12";
    argv[n++] = "--set";
    argv[n++] = "sim.transient=2";
    argv[n++] = "--set";
    argv[n++] = "sim.ramp=2";
    if (extra) {
        argv[n++] = "--set";
        argv[n++] = (char *)extra;
    }
    argv[n++] = "--sweep";
    argv[n++] = "gyro.spin_rpm=0,2000";
    argv[n++] = "--sweep";
    argv[n++] = "waves.hs=0.5,1.5";
    if (resume)
        argv[n++] = "--resume";
    argv[n] = NULL;
    return gf_cmd_batch(n, argv);
}

static int exists(const char *dir, const char *member)
{
    char p[4096];
    snprintf(p, sizeof p, "%s/%s/run.h5", dir, member);
    return access(p, R_OK) == 0;
}

static int count_lines(const char *path)
{
    FILE *f = fopen(path, "r");
    if (f == NULL)
        return -1;
    int n = 0, c;
    while ((c = fgetc(f)) != EOF)
        n += c == '\n';
    fclose(f);
    return n;
}

static void resume_skips_done_members(void **state)
{
    (void)state;
    const char *tmp = gf_test_tmpdir();
    assert_non_null(tmp);
    char dir[512], results[600];
    snprintf(dir, sizeof dir, "%s/b", tmp);
    snprintf(results, sizeof results, "%s/batch.jsonl", dir);
    const char *names[4] = {"000_spin_rpm-0_hs-0.5", "001_spin_rpm-0_hs-1.5", "002_spin_rpm-2000_hs-0.5",
                            "003_spin_rpm-2000_hs-1.5"};
    assert_int_equal(run_batch(dir, 0, NULL), 0);
    assert_int_equal(count_lines(results), 4);
    for (int k = 0; k < 4; k++)
        assert_true(exists(dir, names[k]));
    /* an existing batch.jsonl without --resume is an error, and nothing runs */
    assert_int_equal(run_batch(dir, 0, NULL), 1);
    /* keep the lines of members 0 and 3, add half a line (a crash while writing), remove
     * every run.h5: --resume must rerun exactly members 1 and 2 */
    FILE *f = fopen(results, "r");
    char *line = NULL, *keep = calloc(1, 1 << 16);
    size_t cap = 0;
    int k = 0;
    while (getline(&line, &cap, f) > 0) {
        if (k == 0 || k == 3)
            strcat(keep, line);
        k++;
    }
    free(line);
    fclose(f);
    f = fopen(results, "w");
    fputs(keep, f);
    fputs("{\"member\":1,\"name\":\"001_spin_rpm-0_hs-1.5\",\"ok\":tr", f);
    fclose(f);
    free(keep);
    for (int m = 0; m < 4; m++) {
        char p[4096];
        snprintf(p, sizeof p, "%s/%s/run.h5", dir, names[m]);
        assert_int_equal(remove(p), 0);
    }
    assert_int_equal(run_batch(dir, 1, NULL), 0);
    assert_false(exists(dir, names[0]));
    assert_true(exists(dir, names[1]));
    assert_true(exists(dir, names[2]));
    assert_false(exists(dir, names[3]));
    assert_int_equal(count_lines(results), 4); /* the broken line is gone */
    /* a changed case (another hash) reruns every member */
    assert_int_equal(run_batch(dir, 1, "waves.seed=7"), 0);
    for (int m = 0; m < 4; m++)
        assert_true(exists(dir, names[m]));
    assert_int_equal(count_lines(results), 4);
}

static void bad_sweep_key_from_the_command(void **state)
{
    (void)state;
    const char *tmp = gf_test_tmpdir();
    char dir[512];
    snprintf(dir, sizeof dir, "%s/bad", tmp);
    char *argv[] = {"batch", "--quiet", "-o", dir, "--sweep", "gyro.spin_rmp=1,2", NULL};
    assert_int_equal(gf_cmd_batch(6, argv), 1);
    assert_int_equal(access(dir, F_OK), -1); /* nothing created before the sweeps are checked */
}

/* The whole of a text file (NUL-terminated, to free), or NULL. */
static char *read_all(const char *path)
{
    FILE *f = fopen(path, "r");
    if (f == NULL)
        return NULL;
    char *text = calloc(1, 1 << 20);
    size_t n = fread(text, 1, (1 << 20) - 1, f);
    text[n] = '\0';
    fclose(f);
    return text;
}

static void failing_member_recorded(void **state)
{
    (void)state;
    const char *tmp = gf_test_tmpdir();
    char dir[512], results[600], missing[600];
    snprintf(dir, sizeof dir, "%s/fail", tmp);
    snprintf(results, sizeof results, "%s/batch.jsonl", dir);
    snprintf(missing, sizeof missing, "sim.hydro=\"%s/no-such-hydro.h5\",\"analytic\"", tmp);
    char *argv[] = {"batch", "--quiet", "-o", dir, "--set", "sim.duration=12", "--set", "sim.transient=2",
                    "--set", "sim.ramp=2", "--sweep", missing, "--sweep", "waves.hs=0.5,1.5", NULL};
    /* members 0 and 1 cannot read their hydro.h5; 2 and 3 run after them */
    const int code = gf_cmd_batch(14, argv);
    char *text = read_all(results);
    assert_non_null(text);
    assert_int_equal(count_lines(results), 4);
    char *line[4];
    line[0] = strtok(text, "\n");
    for (int k = 1; k < 4; k++)
        line[k] = strtok(NULL, "\n");
    int status = -1;
    for (int k = 0; k < 2; k++) {
        assert_non_null(strstr(line[k], "\"ok\":false"));
        assert_non_null(strstr(line[k], "no-such-hydro.h5")); /* the library's own message */
        const char *sc = strstr(line[k], "\"status_code\":");
        assert_non_null(sc);
        status = atoi(sc + strlen("\"status_code\":"));
        assert_true(status > GF_OK && status != GF_EINTERNAL);
        char name[96];
        snprintf(name, sizeof name, "\"status\":\"%s\"", gf_status_name(status));
        assert_non_null(strstr(line[k], name));
        char exit_code[48];
        snprintf(exit_code, sizeof exit_code, "\"exit_code\":%d", gf_status_exit_code(status));
        assert_non_null(strstr(line[k], exit_code));
        assert_non_null(strstr(line[k], "\"result\":null"));
    }
    for (int k = 2; k < 4; k++) {
        assert_non_null(strstr(line[k], "\"ok\":true"));
        assert_non_null(strstr(line[k], "\"status\":\"ok\",\"status_code\":0"));
        assert_non_null(strstr(line[k], "\"roll_mean_amplitude_deg\""));
        /* 10 s of record: the statistics flag on the line; the duration and hydro.h5 in its result */
        assert_non_null(strstr(line[k], "\"wall_s\":"));
        assert_non_null(strstr(line[k], "\"statistics\":\"few_cycles\""));
        assert_non_null(strstr(line[k], "\"duration_s\":12"));
        assert_non_null(strstr(line[k], "\"hydro\":{\"path\":\"analytic\""));
    }
    assert_int_equal(code, gf_status_exit_code(status)); /* the first failure's exit code */
    /* the members after the failures wrote their run.h5 */
    for (int k = 2; k < 4; k++) {
        const char *o = strstr(line[k], "\"output\":\"");
        assert_non_null(o);
        o += strlen("\"output\":\"");
        char p[4096];
        snprintf(p, sizeof p, "%s/%.*s", dir, (int)(strchr(o, '"') - o), o);
        assert_int_equal(access(p, R_OK), 0);
    }
    free(text);
}

/* The statistics flag of a result: sim's own, the worse of run's two, none for bem. */
static void result_statistics_flag(void **state)
{
    (void)state;
    const char *text[4] = {"{\"roll_mean_amplitude_deg\": 1, \"statistics\": \"ok\"}",
                           "{\"gyro_off\": {\"statistics\": \"ok\"}, \"gyro_on\": {\"statistics\": \"few_cycles\"}}",
                           "{\"gyro_on\": {\"statistics\": \"record_shorter_than_transient\"}}",
                           "{\"panels\": 12}"};
    const char *want[4] = {"ok", "few_cycles", "record_shorter_than_transient", NULL};
    for (int k = 0; k < 4; k++) {
        gf_jv *v = NULL;
        gf_error err = {0};
        assert_int_equal(gf_jv_parse(text[k], &v, &err), GF_OK);
        const char *got = gf_batch_result_statistics(v);
        if (want[k])
            assert_string_equal(got, want[k]);
        else
            assert_null(got);
        gf_jv_free(&v);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(product_and_order),
        cmocka_unit_test(bad_sweeps),
        cmocka_unit_test(resume_skips_done_members),
        cmocka_unit_test(bad_sweep_key_from_the_command),
        cmocka_unit_test(failing_member_recorded),
        cmocka_unit_test(result_statistics_flag),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
