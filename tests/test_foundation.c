/* The shared foundation: error reporting, number formatting, JSON writer, mesh geometry. */
#include "tests/support/test_support.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/mesh.h"
#include "solver/base/format.h"
#include "solver/base/json.h"
#include "solver/base/status.h"

static void test_error_first_wins(void **state)
{
    (void)state;
    gf_error err = {0};
    assert_int_equal(GF_ERROR(&err, GF_EINVAL, "first %d", 1), GF_EINVAL);
    GF_ERROR(&err, GF_EIO, "second");
    assert_int_equal(err.code, GF_EINVAL);
    assert_string_equal(err.message, "first 1");
    assert_non_null(strstr(err.file, "test_foundation.c"));
    gf_error_prefix(&err, "reading %s", "x.gdf");
    assert_string_equal(err.message, "reading x.gdf: first 1");
    assert_int_equal(gf_status_exit_code(GF_EPARSE), 1);
    assert_int_equal(GF_ERROR(NULL, GF_EIO, "no sink"), GF_EIO);
}

/* Numbers print in the shortest form that reads back exactly: no 4.4000000000000004, no -0,
 * %.15g's layout (fixed for exponents -4 .. 14), and subnormals with the digits they need. */
static void test_format_double(void **state)
{
    (void)state;
    const struct {
        double x;
        const char *text;
    } cases[] = {{0.1, "0.1"},
                 {4.4, "4.4"},
                 {1e300, "1e+300"},
                 {5e-324, "5e-324"},
                 {-0.0, "0"},
                 {2.0 / 3.0, "0.6666666666666666"},
                 {0.1 + 0.2, "0.30000000000000004"},
                 {9.81, "9.81"},
                 {30.0, "30"},
                 {2000.0, "2000"},
                 {-1.5e-7, "-1.5e-07"},
                 {1e15, "1e+15"},
                 {123456789012345.0, "123456789012345"},
                 {DBL_MAX, "1.7976931348623157e+308"},
                 {-DBL_MIN, "-2.2250738585072014e-308"},
                 {INFINITY, "inf"},
                 {-INFINITY, "-inf"}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char s[GF_FORMAT_DOUBLE_MAX];
        int n = gf_format_double(s, sizeof s, cases[i].x);
        assert_string_equal(s, cases[i].text);
        assert_int_equal(n, (int)strlen(cases[i].text));
        if (isfinite(cases[i].x))
            assert_true(strtod(s, NULL) == cases[i].x);
    }
    /* every double of a sweep over many binades reads back, never as "-0" */
    double x = 1e-310;
    for (int k = 0; k < 20000; k++, x *= -1.0371) {
        char s[GF_FORMAT_DOUBLE_MAX];
        gf_format_double(s, sizeof s, x);
        assert_true(strtod(s, NULL) == x);
        assert_true(strlen(s) <= 24);
    }
}

static void test_json_nesting(void **state)
{
    (void)state;
    char buf[512];
    FILE *f = fmemopen(buf, sizeof buf, "w");
    gf_json j;
    gf_json_init(&j, f, 0);
    gf_json_object_begin(&j, NULL);
    gf_json_int(&j, "panels", 12);
    double v[4] = {1.5, 0.0 / 0.0, -0.0, 4.4};
    gf_json_numbers(&j, "v", v, 4);
    gf_json_number(&j, "third", 1.0 / 3.0);
    gf_json_object_begin(&j, "parts");
    gf_json_int(&j, "hull", 3);
    gf_json_object_end(&j);
    gf_json_string(&j, "name", "a\"b");
    gf_json_object_end(&j);
    fclose(f);
    assert_string_equal(buf, "{\"panels\":12,\"v\":[1.5,null,0,4.4],\"third\":0.3333333333333333,\"parts\":{\"hull\":3},\"name\":\"a\\\"b\"}");
}

/* A unit square quad and a right triangle: area, normal, centroid exact. */
static void test_mesh_geometry(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = gf_mesh_alloc(5, 2, &err);
    assert_non_null(m);
    const double v[15] = {0, 0, -1, 2, 0, -1, 2, 1, -1, 0, 1, -1, 0, 0, -3};
    memcpy(m->vertex, v, sizeof v);
    /* Bottom face seen from below (outward normal -z): counter-clockwise from below. */
    const int p[8] = {0, 3, 2, 1, 0, 1, 4, -1};
    memcpy(m->panel, p, sizeof p);
    assert_int_equal(gf_mesh_update_geometry(m, &err), GF_OK);
    gf_assert_close(m->area[0], 2.0, 1e-15);
    gf_assert_close(m->normal[2], -1.0, 1e-15);
    gf_assert_close(m->centroid[0], 1.0, 1e-15);
    gf_assert_close(m->centroid[1], 0.5, 1e-15);
    gf_assert_close(m->area[1], 2.0, 1e-15); /* legs 2 and 2 in the plane y = 0 */
    gf_assert_close(m->normal[3 + 1], 1.0, 1e-15); /* (2,0,0) x (0,0,-2) = (0,4,0) */
    gf_assert_close(m->centroid[3 + 2], -5.0 / 3.0, 1e-15);
    m->panel[0] = 7;
    assert_int_equal(gf_mesh_update_geometry(m, &err), GF_EINVAL);
    assert_non_null(strstr(err.message, "panel 1"));
    gf_mesh_free(&m);
    assert_null(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_error_first_wins),
        cmocka_unit_test(test_format_double),
        cmocka_unit_test(test_json_nesting),
        cmocka_unit_test(test_mesh_geometry),
    };
    return cmocka_run_group_tests_name("foundation", tests, NULL, NULL);
}
