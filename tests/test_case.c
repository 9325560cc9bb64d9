/* Case files: schema checks, errors with file/line/key, overrides, canonical text and hash. */
#include "tests/support/test_support.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cases/case.h"
#include "solver/base/sha256.h"

static void test_schema_well_formed(void **state)
{
    (void)state;
    int n;
    const gf_case_key *k = gf_case_schema(&n);
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err); /* parses every default: fails if one is malformed */
    assert_non_null(c);
    for (int i = 0; i < n; i++) {
        const char *dot = strchr(k[i].name, '.');
        if (dot == NULL || strchr(dot + 1, '.') != NULL)
            fail_msg("schema key '%s' is not section.key", k[i].name);
        for (int j = 0; j < i; j++)
            if (strcmp(k[i].name, k[j].name) == 0)
                fail_msg("schema key '%s' appears twice", k[i].name);
        assert_non_null(k[i].doc);
    }
    gf_case_free(&c);
    assert_null(c);
}

static void test_defaults_and_values(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err);
    assert_int_equal(gf_case_load_string(c, "mesh = { size = 1; };\nwaves: { spectrum = \"jonswap\"; hs = 2.5; };\n"
                                            "ship = { cog = [0.0, 0.0, -0.5]; };\n",
                                         "t.cfg", &err),
                     GF_OK);
    gf_assert_close(gf_case_double(c, "mesh.size"), 1.0, 0);
    gf_assert_close(gf_case_double(c, "waves.hs"), 2.5, 0);
    gf_assert_close(gf_case_double(c, "waves.period"), 4.0, 0); /* default */
    assert_string_equal(gf_case_string(c, "waves.spectrum"), "jonswap");
    double cog[3];
    assert_int_equal(gf_case_doubles(c, "ship.cog", cog, 3), 3);
    gf_assert_close(cog[2], -0.5, 0);
    assert_true(gf_case_is_set(c, "mesh.size"));
    assert_false(gf_case_is_set(c, "waves.period"));
    assert_true(isnan(gf_case_double(c, "no.such")));
    gf_case_free(&c);
}

static void expect_error(const char *text, const char *needle)
{
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err);
    int rc = gf_case_load_string(c, text, "bad.cfg", &err);
    if (rc == GF_OK)
        fail_msg("case '%s' was accepted", text);
    if (strstr(err.message, needle) == NULL)
        fail_msg("message '%s' lacks '%s'", err.message, needle);
    gf_case_free(&c);
}

static void test_errors_name_file_line_key(void **state)
{
    (void)state;
    expect_error("mesh = {\n  sise = 1.0;\n};\n", "bad.cfg:2: unknown key 'mesh.sise'");
    expect_error("mesh = {\n  sise = 1.0;\n};\n", "did you mean 'mesh.size'");
    expect_error("\nmesh = { size = \"big\"; };\n", "bad.cfg:2: key 'mesh.size' must be a number");
    expect_error("mesh = { size = -1.0; };\n", "out of range");
    expect_error("waves = { spectrum = \"bretschneider\"; };\n", "is not one of regular|pm|jonswap");
    expect_error("waves = { seed = 1.5; };\n", "must be an integer");
    expect_error("ship = { cog = [1.0, 2.0]; };\n", "has 2 values, expected 3");
    expect_error("mesh = { size = 1.0 \n", "bad.cfg:");
}

static void test_file_errors(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err);
    assert_int_equal(gf_case_load_file(c, "/nonexistent/x.cfg", &err), GF_EIO);
    assert_non_null(strstr(err.message, "/nonexistent/x.cfg"));
    gf_case_free(&c);
    /* An error inside an @include names the included file. */
    const char *dir = gf_test_tmpdir();
    char main_path[512], inc_path[512];
    snprintf(main_path, sizeof main_path, "%s/main.cfg", dir);
    snprintf(inc_path, sizeof inc_path, "%s/inc.cfg", dir);
    FILE *f = fopen(inc_path, "w");
    fputs("waves = {\n  hs = 1.0;\n  colour = \"blue\";\n};\n", f);
    fclose(f);
    f = fopen(main_path, "w");
    fputs("@include \"inc.cfg\"\n", f);
    fclose(f);
    gf_error_clear(&err);
    c = gf_case_alloc(&err);
    assert_int_not_equal(gf_case_load_file(c, main_path, &err), GF_OK);
    assert_non_null(strstr(err.message, "inc.cfg:3: unknown key 'waves.colour'"));
    gf_case_free(&c);
    remove(main_path);
    remove(inc_path);
}

static void test_overrides(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err);
    assert_int_equal(gf_case_set(c, "mesh.size=0.25", &err), GF_OK);
    assert_int_equal(gf_case_set(c, "waves.spectrum=regular", &err), GF_OK);
    assert_int_equal(gf_case_set(c, "environment.depth=inf", &err), GF_OK);
    assert_int_equal(gf_case_set(c, "ship.cog=1,2,3", &err), GF_OK);
    gf_assert_close(gf_case_double(c, "mesh.size"), 0.25, 0);
    assert_true(isinf(gf_case_double(c, "environment.depth")));
    assert_string_equal(gf_case_string(c, "waves.spectrum"), "regular");
    double cog[3];
    gf_case_doubles(c, "ship.cog", cog, 3);
    gf_assert_close(cog[1], 2.0, 0);
    assert_int_equal(gf_case_set(c, "mesh.sizes=1", &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "unknown key 'mesh.sizes'"));
    gf_error_clear(&err);
    assert_int_equal(gf_case_set(c, "mesh.size", &err), GF_EINVAL);
    gf_error_clear(&err);
    assert_int_equal(gf_case_set(c, "waves.hs=-3", &err), GF_EINVAL);
    gf_case_free(&c);
}

/* The canonical text reloads to the same case and the same hash; a change changes the hash. */
static void test_text_and_hash(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_case *a = gf_case_alloc(&err);
    gf_case_load_string(a, "waves = { hs = 0.1; spectrum = \"pm\"; };\nmesh = { size = 2; source = \"box\"; };\n"
                           "environment = { depth = \"inf\"; };\n", "a", &err);
    gf_case *b = gf_case_alloc(&err);
    assert_int_equal(gf_case_load_string(b, gf_case_text(a), "b", &err), GF_OK);
    assert_string_equal(gf_case_text(a), gf_case_text(b));
    assert_string_equal(gf_case_hash(a), gf_case_hash(b));
    assert_int_equal(strlen(gf_case_hash(a)), 64);
    gf_assert_close(gf_case_double(b, "waves.hs"), 0.1, 0);
    gf_case_set(b, "waves.hs=0.1000001", &err);
    assert_string_not_equal(gf_case_hash(a), gf_case_hash(b));
    gf_case_free(&a);
    gf_case_free(&b);
}

/* Cases on shared defaults (gf_case_alloc_with_defaults) read, print, hash and refuse exactly as
 * cases with their own: every getter on every key of cases/tug.cfg, the canonical text, and the
 * message of an unknown key with its suggestion. */
static void test_shared_defaults(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_case_defaults *d = gf_case_schema_defaults_alloc(&err);
    assert_non_null(d);
    assert_null(gf_case_alloc_with_defaults(NULL, &err));
    assert_int_equal(err.code, GF_EINVAL);
    gf_error_clear(&err);
    gf_case *own = gf_case_alloc(&err), *shared = gf_case_alloc_with_defaults(d, &err),
            *other = gf_case_alloc_with_defaults(d, &err);
    assert_non_null(own);
    assert_non_null(shared);
    assert_non_null(other);
    assert_int_equal(gf_case_load_file(own, GF_SOURCE_DIR "/cases/tug.cfg", &err), GF_OK);
    assert_int_equal(gf_case_load_file(shared, GF_SOURCE_DIR "/cases/tug.cfg", &err), GF_OK);
    assert_int_equal(gf_case_set(other, "mesh.size=0.25", &err), GF_OK); /* the defaults stay shared */
    int n;
    const gf_case_key *k = gf_case_schema(&n);
    for (int i = 0; i < n; i++) {
        double a[64], b[64];
        const double x = gf_case_double(own, k[i].name), y = gf_case_double(shared, k[i].name);
        if (!(x == y || (x != x && y != y)) || gf_case_int(own, k[i].name) != gf_case_int(shared, k[i].name) ||
            gf_case_bool(own, k[i].name) != gf_case_bool(shared, k[i].name) ||
            strcmp(gf_case_string(own, k[i].name), gf_case_string(shared, k[i].name)) != 0)
            fail_msg("key '%s' reads differently on shared defaults", k[i].name);
        const int na = gf_case_doubles(own, k[i].name, a, 64), nb = gf_case_doubles(shared, k[i].name, b, 64);
        assert_int_equal(na, nb);
        for (int j = 0; j < na && j < 64; j++)
            gf_assert_close(a[j], b[j], 0);
    }
    assert_string_equal(gf_case_text(own), gf_case_text(shared));
    assert_string_equal(gf_case_hash(own), gf_case_hash(shared));
    gf_assert_close(gf_case_double(other, "mesh.size"), 0.25, 0);
    char m1[sizeof err.message];
    gf_error_clear(&err);
    assert_int_not_equal(gf_case_load_string(own, "mesh = { sise = 1.0; };", "x.cfg", &err), GF_OK);
    snprintf(m1, sizeof m1, "%s", err.message);
    gf_error_clear(&err);
    assert_int_not_equal(gf_case_load_string(shared, "mesh = { sise = 1.0; };", "x.cfg", &err), GF_OK);
    assert_string_equal(m1, err.message);
    assert_non_null(strstr(m1, "did you mean 'mesh.size'"));
    gf_case_free(&own);
    gf_case_free(&shared);
    gf_case_free(&other);
    gf_case_defaults_free(&d);
    assert_null(d);
}

/* FIPS 180-4 test vectors. */
static void test_sha256_vectors(void **state)
{
    (void)state;
    char hex[65];
    gf_sha256_hex("abc", 3, hex);
    assert_string_equal(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    gf_sha256_hex("", 0, hex);
    assert_string_equal(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    const char *m = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    gf_sha256_hex(m, strlen(m), hex);
    assert_string_equal(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

/* The schema's defaults are neutral (a body from a file is not the tug); the tug's values
 * live in cases/tug.cfg. */
static void test_neutral_defaults_and_tug(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_case *c = gf_case_alloc(&err);
    assert_non_null(c);
    assert_true(isinf(gf_case_double(c, "environment.depth")));
    gf_assert_close(gf_case_double(c, "ship.roll_inertia"), 0.0, 0);
    gf_assert_close(gf_case_double(c, "ship.pitch_gyradius"), 0.0, 0);
    gf_assert_close(gf_case_double(c, "ship.yaw_gyradius"), 0.0, 0);
    gf_assert_close(gf_case_double(c, "ship.roll_damping_linear"), 0.0, 0);
    gf_assert_close(gf_case_double(c, "ship.mass"), 0.0, 0);
    double x[9];
    assert_int_equal(gf_case_doubles(c, "ship.radii_of_gyration", x, 9), 0);
    assert_int_equal(gf_case_doubles(c, "ship.inertia", x, 9), 0);
    assert_string_equal(gf_case_string(c, "ship.name"), "body");
    assert_int_equal(gf_case_load_file(c, gf_test_path("cases/tug.cfg"), &err), GF_OK);
    gf_assert_close(gf_case_double(c, "environment.depth"), 16.0, 0);
    gf_assert_close(gf_case_double(c, "ship.roll_inertia"), 2370000.0, 0);
    gf_assert_close(gf_case_double(c, "ship.pitch_gyradius"), 0.25, 0);
    gf_assert_close(gf_case_double(c, "ship.yaw_gyradius"), 0.25, 0);
    gf_assert_close(gf_case_double(c, "ship.roll_damping_linear"), 53360.0, 0);
    gf_case_free(&c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_schema_well_formed), cmocka_unit_test(test_defaults_and_values),
        cmocka_unit_test(test_errors_name_file_line_key), cmocka_unit_test(test_file_errors),
        cmocka_unit_test(test_overrides), cmocka_unit_test(test_text_and_hash),
        cmocka_unit_test(test_sha256_vectors),
        cmocka_unit_test(test_neutral_defaults_and_tug), cmocka_unit_test(test_shared_defaults),
    };
    return cmocka_run_group_tests_name("case", tests, NULL, NULL);
}
