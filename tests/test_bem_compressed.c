/* The compressed solver (bem.solver = "compressed", solver/bem/bem_hmatrix.h) against the dense
 * one on the same mesh: A, B and X within 1e-4 of their largest entry. The meshes are small so
 * the test is quick, with leaves small enough that most of the matrix lies in far (low-rank)
 * blocks; a loose tolerance must give a measurably larger error (the comparison can fail). */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/primitives.h"
#include "mesh/tug.h"
#include "solver/setup/tug_case.h"
#include "solver/bem/bem.h"

/* max |a - b| / max |a| over A, B (6 x 6 per frequency) and X (per frequency, heading, mode) */
typedef struct compare {
    double added_mass, damping, excitation;
} compare;

static compare compare_results(const gf_bem_result *dense, const gf_bem_result *comp)
{
    const gf_hydro *a = dense->hydro, *b = comp->hydro;
    size_t n36 = (size_t)a->nfreq * 36, nx = (size_t)a->nfreq * (size_t)a->nheading * 6;
    /* relative to a's largest entry */
    return (compare){gf_max_rel_diff(b->added_mass, a->added_mass, (int)n36),
                     gf_max_rel_diff(b->damping, a->damping, (int)n36),
                     gf_max_rel_diff_complex(b->excitation, a->excitation, (int)nx)};
}

static gf_bem_result *solve(const gf_mesh *m, int method, double tol, int leaf, const double *omega, int nf, double depth)
{
    gf_bem_options o;
    gf_bem_options_init(&o);
    static const double heading[2] = {0, 60};
    o.nfreq = nf;
    o.omega = omega;
    o.nheading = 2;
    o.heading = heading;
    o.limits = 0;
    o.depth = depth;
    o.linear.method = method;
    o.linear.tol = 1e-10;
    o.compressed.tol = tol;
    o.compressed.leaf = leaf;
    gf_error err = {0};
    gf_bem_result *r = NULL;
    if (gf_bem_solve(m, &o, &r, &err) != GF_OK)
        fail_msg("%s", err.message);
    return r;
}

static void report(const char *what, const gf_bem_result *r, compare c)
{
    print_message("%s: %d unknowns, blocks %d near / %d far, near %.2f MB, far %.2f MB (planned %.2f MB), rank max %d, "
                  "ratio to dense %.3f, GMRES %d iterations; A %.2e B %.2e X %.2e of the largest entry\n",
                  what, r->nunknown, r->compressed_near_blocks, r->compressed_far_blocks, r->memory_near_planned / 1e6,
                  r->memory_far / 1e6, r->memory_far_planned / 1e6, r->compressed_rank_max, r->compressed_ratio,
                  r->gmres_iterations, c.added_mass, c.damping, c.excitation);
}

static void test_hemisphere(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = NULL;
    /* the whole body (748 wetted panels, graded to the waterline) and its lid */
    gf_primitive_options po = {.symmetry = GF_SYM_NONE, .lid = 1};
    assert_int_equal(gf_mesh_hemisphere_graded(1.0, 0.15, 0.25, &po, &m, &err), GF_OK);
    const double omega[2] = {sqrt(0.5 * 9.81), sqrt(2.0 * 9.81)}; /* ka = 0.5, 2 */
    gf_bem_result *dense = solve(m, GF_LINEAR_LU, 0, 0, omega, 2, INFINITY);
    gf_bem_result *comp = solve(m, GF_LINEAR_COMPRESSED, 1e-5, 16, omega, 2, INFINITY);
    compare c = compare_results(dense, comp);
    report("hemisphere, tol 1e-5", comp, c);
    assert_string_equal(comp->solver, "compressed");
    assert_true(comp->compressed_far_blocks > 0);
    assert_true(comp->compressed_ratio < 0.8); /* it does compress */
    assert_true(c.added_mass <= 1e-4 && c.damping <= 1e-4 && c.excitation <= 1e-4);
    /* a loose tolerance: measurably worse, so the comparison above can fail */
    gf_bem_result *loose = solve(m, GF_LINEAR_COMPRESSED, 3e-2, 16, omega, 2, INFINITY);
    compare cl = compare_results(dense, loose);
    report("hemisphere, tol 3e-2", loose, cl);
    double worst = fmax(c.added_mass, fmax(c.damping, c.excitation));
    double worst_loose = fmax(cl.added_mass, fmax(cl.damping, cl.excitation));
    assert_true(worst_loose > 1e-4 && worst_loose > 10 * worst);
    gf_bem_result_free(&dense);
    gf_bem_result_free(&comp);
    gf_bem_result_free(&loose);
    gf_mesh_free(&m);
}

/* The tug (mesh/tug.h) with skeg, rudder and bilge keels, without the propeller and nozzle (their
 * fine tip-clearance panels make the mesh too large for a quick test), coarse 2.5 m panels, port
 * half stored: in 16 m of water, the finite-depth Green function, thin appendages, the generated
 * lid; the dense solve takes the two symmetry blocks, the compressed one the whole body. */
static void test_tug(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_tug_geometry g;
    gf_mesh *m = NULL;
    if (gf_tug_geometry_default(&g, &err))
        fail_msg("%s", err.message);
    g.with_propeller = 0;
    g.with_nozzle = 0;
    g.half = 1;
    if (gf_tug_mesh(&g, 2.5, &m, &err))
        fail_msg("%s", err.message);
    const double omega[2] = {2 * M_PI / 8.0, 2 * M_PI / 4.0};
    gf_bem_result *dense = solve(m, GF_LINEAR_LU, 0, 0, omega, 2, 16.0);
    gf_bem_result *comp = solve(m, GF_LINEAR_COMPRESSED, 1e-5, 16, omega, 2, 16.0);
    compare c = compare_results(dense, comp);
    report("tug 2.5 m, tol 1e-5", comp, c);
    assert_true(comp->compressed_far_blocks > 0);
    assert_true(c.added_mass <= 1e-4 && c.damping <= 1e-4 && c.excitation <= 1e-4);
    gf_bem_result_free(&dense);
    gf_bem_result_free(&comp);
    gf_mesh_free(&m);
}

/* A budget below the plan is refused before any work, with GF_ENOMEM (exit 5 in the CLI). */
static void test_memory_refused(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options po = {.symmetry = GF_SYM_NONE, .lid = 1};
    assert_int_equal(gf_mesh_hemisphere_graded(1.0, 0.15, 0.25, &po, &m, &err), GF_OK);
    gf_bem_options o;
    gf_bem_options_init(&o);
    double w = 2.0;
    o.nfreq = 1;
    o.omega = &w;
    o.limits = 0;
    o.linear.method = GF_LINEAR_COMPRESSED;
    o.linear.tol = 1e-10;
    o.memory_limit = (size_t)1 << 40;
    int nl = 0;
    for (int p = 0; p < m->npanel; p++)
        nl += m->part[p] == GF_PART_LID;
    size_t plan = gf_bem_memory_plan(m, &o, nl);
    o.linear.method = GF_LINEAR_LU;
    size_t dense = gf_bem_memory_plan(m, &o, nl);
    print_message("plan: compressed %.1f MB, dense %.1f MB\n", plan / 1e6, dense / 1e6);
    assert_true(plan > 0 && dense > 0);
    o.linear.method = GF_LINEAR_COMPRESSED;
    o.memory_limit = plan / 2;
    gf_bem_result *r = NULL;
    assert_int_equal(gf_bem_solve(m, &o, &r, &err), GF_ENOMEM);
    assert_null(r);
    print_message("refused: %s\n", err.message);
    gf_mesh_free(&m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_memory_refused),
        cmocka_unit_test(test_hemisphere),
        cmocka_unit_test(test_tug),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
