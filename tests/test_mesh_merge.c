/* Vertex merging (gf_mesh_merge_vertices) against the definition it implements: vertices within
 * tol of each other in every coordinate join one group, chained (a union of all such pairs), and
 * a group keeps one vertex. Random clouds on a lattice of spacing 0.07 (0.01 jitter) with tol 0.1
 * put pairs in every one of the 27 neighbouring grid cells of the merge's search; each group count
 * is checked against the all-pairs union. */
#include "tests/support/test_support.h"

#include <math.h>
#include <stdlib.h>

#include "mesh/mesh.h"
#include "mesh/mesh_ops.h"

static int root(const int *p, int i)
{
    while (p[i] != i)
        i = p[i];
    return i;
}

static void test_merge_matches_all_pairs(void **state)
{
    (void)state;
    unsigned seed = 7;
    for (int trial = 0; trial < 300; trial++) {
        seed = seed * 1103515245u + 12345u;
        const int n = 3 * (1 + (int)(seed >> 16) % 60);
        const double tol = 0.1;
        gf_error err = {0};
        gf_mesh *m = gf_mesh_alloc(n, n / 3, &err);
        assert_non_null(m);
        for (int i = 0; i < 3 * n; i++) {
            seed = seed * 1103515245u + 12345u;
            const unsigned r = seed >> 16;
            m->vertex[i] = (double)(r % 9) * 0.07 + (double)((r / 9) % 3) * 0.01;
        }
        for (int i = 0; i < n / 3; i++) { /* every vertex used by a panel: none is dropped unused */
            m->panel[4 * i] = 3 * i, m->panel[4 * i + 1] = 3 * i + 1, m->panel[4 * i + 2] = 3 * i + 2;
            m->panel[4 * i + 3] = -1;
        }
        int *p = malloc(sizeof(int) * (size_t)n);
        assert_non_null(p);
        for (int i = 0; i < n; i++)
            p[i] = i;
        for (int i = 0; i < n; i++)
            for (int j = i + 1; j < n; j++) {
                const double *a = m->vertex + 3 * i, *b = m->vertex + 3 * j;
                if (fabs(a[0] - b[0]) <= tol && fabs(a[1] - b[1]) <= tol && fabs(a[2] - b[2]) <= tol) {
                    const int ri = root(p, i), rj = root(p, j);
                    if (ri < rj)
                        p[rj] = ri;
                    else if (rj < ri)
                        p[ri] = rj;
                }
            }
        int groups = 0;
        for (int i = 0; i < n; i++)
            groups += root(p, i) == i;
        free(p);
        (void)gf_mesh_merge_vertices(m, tol, &err); /* (merged triangles may be degenerate: the count is what is checked) */
        assert_int_equal(m->nvertex, groups);
        gf_mesh_free(&m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_merge_matches_all_pairs),
    };
    return cmocka_run_group_tests_name("mesh_merge", tests, NULL, NULL);
}
