/* Dense LU and preconditioned GMRES: agree with each other and with the true residual,
 * converge on a BEM-like second-kind matrix, and report a singular matrix. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <stdlib.h>
#include <string.h>

#include "solver/bem/linear_solver.h"

static double urand(unsigned long long *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

/* residual ||b - A x|| / ||b|| with A row-major */
static double residual(const double complex *A, const double complex *x, const double complex *b, int n)
{
    double r = 0, bn = 0;
    for (int i = 0; i < n; i++) {
        double complex s = b[i];
        for (int j = 0; j < n; j++)
            s -= A[(size_t)i * n + j] * x[j];
        r += creal(s * conj(s));
        bn += creal(b[i] * conj(b[i]));
    }
    return sqrt(r / bn);
}

static void solve_with(int method, const double complex *A0, const double complex *b0, double complex *x, int n,
                       int nrhs, const int *rowptr, const int *col, int *iters)
{
    gf_error err = {0};
    double complex *A = malloc(sizeof *A * (size_t)n * n);
    memcpy(A, A0, sizeof *A * (size_t)n * n);
    memcpy(x, b0, sizeof *x * (size_t)n * nrhs);
    gf_linear_options o = {.method = method, .tol = 1e-12, .threads = 2};
    gf_linear_solver *s = gf_linear_solver_alloc(n, &o, &err);
    assert_non_null(s);
    assert_string_equal(gf_linear_solver_name(s), method == GF_LINEAR_LU ? "lu" : "gmres");
    if (gf_linear_solver_factor(s, A, rowptr, col, &err) != GF_OK || gf_linear_solver_solve(s, x, nrhs, &err) != GF_OK)
        fail_msg("%s", err.message);
    if (iters)
        *iters = gf_linear_solver_stats(s).iterations;
    gf_linear_solver_free(&s);
    assert_null(s);
    free(A);
}

static void test_random_systems_agree(void **state)
{
    (void)state;
    unsigned long long seed = 42;
    int n = 300, nrhs = 5;
    double complex *A = malloc(sizeof *A * (size_t)n * n), *b = malloc(sizeof *b * (size_t)n * nrhs);
    double complex *x1 = malloc(sizeof *b * (size_t)n * nrhs), *x2 = malloc(sizeof *b * (size_t)n * nrhs);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            A[(size_t)i * n + j] = (urand(&seed) - 0.5 + I * (urand(&seed) - 0.5)) / sqrt(n) + (i == j ? 2.0 : 0.0);
    for (int k = 0; k < n * nrhs; k++)
        b[k] = urand(&seed) - 0.5 + I * (urand(&seed) - 0.5);
    int it = 0;
    solve_with(GF_LINEAR_LU, A, b, x1, n, nrhs, NULL, NULL, NULL);
    solve_with(GF_LINEAR_GMRES, A, b, x2, n, nrhs, NULL, NULL, &it);
    for (int k = 0; k < nrhs; k++) {
        assert_true(residual(A, x1 + k * n, b + k * n, n) < 1e-13);
        assert_true(residual(A, x2 + k * n, b + k * n, n) < 1e-11);
    }
    double dmax = 0, xmax = 0;
    for (int k = 0; k < n * nrhs; k++) {
        dmax = fmax(dmax, cabs(x1[k] - x2[k]));
        xmax = fmax(xmax, cabs(x1[k]));
    }
    if (!(dmax <= 1e-10 * xmax))
        fail_msg("LU and GMRES differ by %.3g (max |x| %.3g)", dmax, xmax);
    assert_true(it > 0);
    free(A);
    free(b);
    free(x1);
    free(x2);
}

/* A second-kind BEM-like matrix: 1/2 I + double-layer kernel of collocation points on a
 * sphere with a complex wave-like factor; the preconditioner uses a given geometric
 * near-field pattern (the 20 nearest points). */
static void test_gmres_bem_like(void **state)
{
    (void)state;
    int n = 800;
    double *p = malloc(sizeof(double) * 3 * n);
    for (int i = 0; i < n; i++) { /* Fibonacci sphere, radius 1 */
        double z = 1 - (2.0 * i + 1) / n, r = sqrt(1 - z * z), phi = i * M_PI * (3 - sqrt(5.0));
        p[3 * i] = r * cos(phi);
        p[3 * i + 1] = r * sin(phi);
        p[3 * i + 2] = z;
    }
    double area = 4 * M_PI / n, k = 1.3;
    double complex *A = malloc(sizeof *A * (size_t)n * n), *b = malloc(sizeof *b * n);
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) {
            if (i == j) {
                A[(size_t)i * n + j] = 0.5;
                continue;
            }
            double d[3] = {p[3 * i] - p[3 * j], p[3 * i + 1] - p[3 * j + 1], p[3 * i + 2] - p[3 * j + 2]};
            double r = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            double dn = d[0] * p[3 * j] + d[1] * p[3 * j + 1] + d[2] * p[3 * j + 2]; /* normal at j = p_j */
            A[(size_t)i * n + j] = area / (4 * M_PI) * dn / (r * r * r) * (1 + I * k * r) * cexp(-I * k * r);
        }
        b[i] = p[3 * i + 2];
    }
    /* near-field pattern: 20 nearest by brute force */
    int nn = 20, *rowptr = malloc(sizeof(int) * (n + 1)), *col = malloc(sizeof(int) * n * nn);
    double *dist = malloc(sizeof(double) * n);
    for (int i = 0; i < n; i++) {
        rowptr[i] = i * nn;
        for (int j = 0; j < n; j++)
            dist[j] = hypot(hypot(p[3 * i] - p[3 * j], p[3 * i + 1] - p[3 * j + 1]), p[3 * i + 2] - p[3 * j + 2]);
        for (int q = 0; q < nn; q++) {
            int best = -1;
            for (int j = 0; j < n; j++)
                if (dist[j] >= 0 && (best < 0 || dist[j] < dist[best]))
                    best = j;
            col[i * nn + q] = best;
            dist[best] = -1;
        }
    }
    rowptr[n] = n * nn;
    double complex *x1 = malloc(sizeof *b * n), *x2 = malloc(sizeof *b * n);
    int it = 0;
    solve_with(GF_LINEAR_LU, A, b, x1, n, 1, NULL, NULL, NULL);
    solve_with(GF_LINEAR_GMRES, A, b, x2, n, 1, rowptr, col, &it);
    assert_true(residual(A, x2, b, n) < 1e-11);
    double dmax = 0, xmax = 0;
    for (int i = 0; i < n; i++) {
        dmax = fmax(dmax, cabs(x1[i] - x2[i]));
        xmax = fmax(xmax, cabs(x1[i]));
    }
    assert_true(dmax <= 1e-10 * xmax);
    assert_true(it > 0 && it < 200);
    free(p);
    free(A);
    free(b);
    free(rowptr);
    free(col);
    free(dist);
    free(x1);
    free(x2);
}

/* The compressed method: GMRES on an operator known by its product (here a dense product) and
 * by given near-field entries (the diagonal and its neighbours), against LU; it refuses a dense
 * matrix. */
typedef struct dense_op {
    const double complex *A;
    int n;
} dense_op;

static void dense_apply(void *user, const double complex *X, double complex *Y, int cnt)
{
    const dense_op *o = user;
    for (int c = 0; c < cnt; c++)
        for (int i = 0; i < o->n; i++) {
            double complex s = 0;
            for (int j = 0; j < o->n; j++)
                s += o->A[(size_t)i * o->n + j] * X[(size_t)c * o->n + j];
            Y[(size_t)c * o->n + i] = s;
        }
}

static void test_operator_gmres(void **state)
{
    (void)state;
    unsigned long long seed = 7;
    int n = 200, nrhs = 3;
    double complex *A = malloc(sizeof *A * (size_t)n * n), *b = malloc(sizeof *b * (size_t)n * nrhs);
    double complex *x1 = malloc(sizeof *b * (size_t)n * nrhs), *x2 = malloc(sizeof *b * (size_t)n * nrhs);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            A[(size_t)i * n + j] = (urand(&seed) - 0.5 + I * (urand(&seed) - 0.5)) / sqrt(n) +
                                   (i == j ? 2.0 : abs(i - j) == 1 ? 0.7 : 0.0);
    for (int k = 0; k < n * nrhs; k++)
        b[k] = urand(&seed) - 0.5 + I * (urand(&seed) - 0.5);
    solve_with(GF_LINEAR_LU, A, b, x1, n, nrhs, NULL, NULL, NULL);
    int *rowptr = malloc(sizeof(int) * (n + 1)), *col = malloc(sizeof(int) * 3 * n);
    double complex *val = malloc(sizeof *val * 3 * n);
    rowptr[0] = 0;
    for (int i = 0; i < n; i++) {
        int q = rowptr[i];
        for (int j = i - 1; j <= i + 1; j++)
            if (j >= 0 && j < n) {
                col[q] = j;
                val[q++] = A[(size_t)i * n + j];
            }
        rowptr[i + 1] = q;
    }
    dense_op d = {A, n};
    gf_linear_operator op = {.apply = dense_apply, .user = &d, .near_rowptr = rowptr, .near_col = col, .near_val = val};
    gf_error err = {0};
    gf_linear_options o = {.method = GF_LINEAR_COMPRESSED, .tol = 1e-12, .threads = 2};
    gf_linear_solver *s = gf_linear_solver_alloc(n, &o, &err);
    assert_non_null(s);
    assert_string_equal(gf_linear_solver_name(s), "compressed");
    assert_int_equal(gf_linear_solver_factor(s, A, NULL, NULL, &err), GF_EINVAL); /* needs an operator */
    memcpy(x2, b, sizeof *b * (size_t)n * nrhs);
    if (gf_linear_solver_factor_operator(s, &op, &err) != GF_OK || gf_linear_solver_solve(s, x2, nrhs, &err) != GF_OK)
        fail_msg("%s", err.message);
    assert_true(gf_linear_solver_stats(s).iterations > 0);
    gf_linear_solver_free(&s);
    double dmax = 0, xmax = 0;
    for (int k = 0; k < n * nrhs; k++) {
        dmax = fmax(dmax, cabs(x1[k] - x2[k]));
        xmax = fmax(xmax, cabs(x1[k]));
    }
    if (!(dmax <= 1e-10 * xmax))
        fail_msg("LU and operator GMRES differ by %.3g (max |x| %.3g)", dmax, xmax);
    free(A);
    free(b);
    free(x1);
    free(x2);
    free(rowptr);
    free(col);
    free(val);
}

static void test_choice_and_errors(void **state)
{
    (void)state;
    gf_linear_options o = {0};
    assert_int_equal(gf_linear_choose(1000, &o), GF_LINEAR_LU);
    assert_int_equal(gf_linear_choose(50000, &o), GF_LINEAR_GMRES);
    o.method = GF_LINEAR_LU;
    assert_int_equal(gf_linear_choose(50000, &o), GF_LINEAR_LU);
    assert_true(gf_linear_memory(20000, 8, GF_LINEAR_GMRES, NULL) > gf_linear_memory(20000, 8, GF_LINEAR_LU, NULL));
    /* The whole tug with blades at 0.25 m: 16,398 unknowns, 6 + 36 right-hand sides, measured on
     * one core LU 221.9 s, GMRES 213.6 s in 55 iterations: at the assumed iterations (twice the
     * most measured) the cost model picks LU */
    gf_linear_options tug = {.nrhs = 42};
    assert_int_equal(gf_linear_choose(16398, &tug), GF_LINEAR_LU);
    /* ... and GMRES if it were known to need 30 iterations */
    tug.gmres_iterations = 30;
    assert_int_equal(gf_linear_choose(16398, &tug), GF_LINEAR_GMRES);
    tug.gmres_iterations = 0;
    /* the same system with one right-hand side: GMRES */
    tug.nrhs = 1;
    assert_int_equal(gf_linear_choose(16398, &tug), GF_LINEAR_GMRES);
    /* 0.5 m (7135 unknowns, 42 right-hand sides): LU 18.4 s, GMRES 34.2 s: LU */
    tug.nrhs = 42;
    assert_int_equal(gf_linear_choose(7135, &tug), GF_LINEAR_LU);
    /* the tug without blades at 0.145 m (20,503 unknowns, 7 right-hand sides): GMRES (43 iterations) */
    tug.nrhs = 7;
    assert_int_equal(gf_linear_choose(20503, &tug), GF_LINEAR_GMRES);
    /* memory: the matrix fits but not GMRES's Krylov bases on top of it: LU */
    tug.nrhs = 4;
    int n = 30000;
    assert_int_equal(gf_linear_choose(n, &tug), GF_LINEAR_GMRES);
    tug.memory_limit = (size_t)n * n * 16 + gf_linear_memory(n, 4, GF_LINEAR_GMRES, &tug) / 2;
    assert_int_equal(gf_linear_choose(n, &tug), GF_LINEAR_LU);
    tug.memory_limit = (size_t)n * n * 16 + gf_linear_memory(n, 4, GF_LINEAR_GMRES, &tug) * 2;
    assert_int_equal(gf_linear_choose(n, &tug), GF_LINEAR_GMRES);
    /* an explicit method is kept whatever the estimate */
    tug.method = GF_LINEAR_LU;
    assert_int_equal(gf_linear_choose(n, &tug), GF_LINEAR_LU);
    assert_true(gf_memory_available() > 0);
    /* singular: a zero row */
    n = 4;
    double complex A[16] = {1, 2, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1, 0, 0, 1};
    gf_error err = {0};
    gf_linear_solver *s = gf_linear_solver_alloc(n, &(gf_linear_options){.method = GF_LINEAR_LU}, &err);
    assert_int_equal(gf_linear_solver_factor(s, A, NULL, NULL, &err), GF_ENUMERIC);
    assert_non_null(strstr(err.message, "singular"));
    double complex b[4] = {1, 1, 1, 1};
    gf_error e2 = {0};
    assert_int_equal(gf_linear_solver_solve(s, b, 1, &e2), GF_EINTERNAL);
    gf_linear_solver_free(&s);
    gf_error e3 = {0};
    assert_null(gf_linear_solver_alloc(0, NULL, &e3));
    assert_int_equal(e3.code, GF_EINVAL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_random_systems_agree),
        cmocka_unit_test(test_gmres_bem_like),
        cmocka_unit_test(test_operator_gmres),
        cmocka_unit_test(test_choice_and_errors),
    };
    return cmocka_run_group_tests_name("linear_solver", tests, NULL, NULL);
}
