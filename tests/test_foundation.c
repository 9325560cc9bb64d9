/* The shared foundation: error reporting, JSON writer, mesh geometry. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <string.h>

#include "mesh/mesh.h"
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

static void test_json_nesting(void **state)
{
    (void)state;
    char buf[512];
    FILE *f = fmemopen(buf, sizeof buf, "w");
    gf_json j;
    gf_json_init(&j, f, 0);
    gf_json_object_begin(&j, NULL);
    gf_json_int(&j, "panels", 12);
    double v[2] = {1.5, 0.0 / 0.0};
    gf_json_numbers(&j, "v", v, 2);
    gf_json_object_begin(&j, "parts");
    gf_json_int(&j, "hull", 3);
    gf_json_object_end(&j);
    gf_json_string(&j, "name", "a\"b");
    gf_json_object_end(&j);
    fclose(f);
    assert_string_equal(buf, "{\"panels\":12,\"v\":[1.5,null],\"parts\":{\"hull\":3},\"name\":\"a\\\"b\"}");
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
        cmocka_unit_test(test_json_nesting),
        cmocka_unit_test(test_mesh_geometry),
    };
    return cmocka_run_group_tests_name("foundation", tests, NULL, NULL);
}
