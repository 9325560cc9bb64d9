/* solver/mpi as a build without MPI compiles it (GF_HAVE_MPI 0, the sources included here so
 * that this test exercises that variant whatever the library's build): more than one rank asked
 * for by a launcher is refused with GF_EUNSUPPORTED (exit code 6), one rank or none is the
 * serial run, the distributed LU is unsupported; and, for any build, the block-cyclic row
 * distribution (every row on exactly one rank, local indices dense) and the batch queue of a
 * serial run (every member not done, once, in order). */
#define GF_HAVE_MPI 0
#include "solver/mpi/comm.c"
#include "solver/mpi/dist_lu.c"

#include "tests/support/test_support.h"

#include <stdlib.h>
#include <string.h>

#include "solver/setup/batch.h"

static void clear_launcher(void)
{
    unsetenv("OMPI_COMM_WORLD_SIZE");
    unsetenv("PMI_SIZE");
    unsetenv("PMIX_SIZE");
}

static void test_refuses_ranks_without_mpi(void **state)
{
    (void)state;
    clear_launcher();
    assert_int_equal(gf_comm_built(), 0);
    assert_int_equal(gf_comm_launched(), 0);
    gf_comm *c = (gf_comm *)1;
    gf_error err = {0};
    assert_int_equal(gf_comm_world_alloc(&c, &err), GF_OK);
    assert_null(c); /* no launcher: the serial run */
    setenv("OMPI_COMM_WORLD_SIZE", "1", 1);
    assert_int_equal(gf_comm_world_alloc(&c, &err), GF_OK);
    assert_null(c);
    setenv("OMPI_COMM_WORLD_SIZE", "2", 1);
    assert_int_equal(gf_comm_launched(), 2);
    int rc = gf_comm_world_alloc(&c, &err);
    assert_int_equal(rc, GF_EUNSUPPORTED);
    assert_int_equal(gf_status_exit_code(rc), 6);
    assert_non_null(strstr(err.message, "has no MPI"));
    clear_launcher();
    gf_error_clear(&err);
    assert_null(gf_dist_lu_alloc(NULL, 10, 64, &err));
    assert_int_equal(err.code, GF_EUNSUPPORTED);
}

static void test_serial_communicator(void **state)
{
    (void)state;
    gf_error err = {0};
    assert_int_equal(gf_comm_rank(NULL), 0);
    assert_int_equal(gf_comm_size(NULL), 1);
    double v[2] = {1.5, -2.0}, all[2];
    assert_int_equal(gf_comm_allreduce_double(NULL, v, 2, GF_COMM_SUM, &err), GF_OK);
    assert_true(v[0] == 1.5 && v[1] == -2.0);
    assert_int_equal(gf_comm_allgather_double(NULL, v, 2, all, &err), GF_OK);
    assert_true(all[0] == 1.5 && all[1] == -2.0);
    assert_int_equal(gf_comm_join_status(NULL, GF_EIO, &err), GF_EIO);
    assert_int_equal(gf_comm_agree(NULL, v, sizeof v, "values", &err), GF_OK);
    gf_comm_counter *q = gf_comm_counter_alloc(NULL, &err);
    assert_non_null(q);
    for (long k = 0; k < 5; k++)
        assert_int_equal(gf_comm_counter_next(q), k);
    gf_comm_counter_free(&q);
    assert_null(q);
}

static void test_block_cyclic_rows(void **state)
{
    (void)state;
    const int nb = GF_DIST_LU_NB;
    const int sizes[] = {1, 63, 64, 65, 200, 1000};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++)
        for (int P = 1; P <= 5; P++) {
            int n = sizes[s], total = 0;
            int *seen = calloc((size_t)n * (size_t)P, sizeof *seen);
            assert_non_null(seen);
            for (int i = 0; i < n; i++) {
                int r = gf_dist_owner(i, nb, P), l = gf_dist_local_row(i, nb, P);
                assert_true(r >= 0 && r < P);
                assert_true(l >= 0 && l < gf_dist_rows(n, nb, r, P));
                seen[(size_t)r * n + l]++;
            }
            for (int r = 0; r < P; r++) {
                int rows = gf_dist_rows(n, nb, r, P);
                total += rows;
                assert_true(rows <= gf_dist_rows(n, nb, 0, P)); /* rank 0 holds the most (the plan's) */
                for (int l = 0; l < rows; l++)
                    assert_int_equal(seen[(size_t)r * n + l], 1); /* dense local indices, each row once */
            }
            assert_int_equal(total, n);
            free(seen);
        }
}

static void test_serial_batch_queue(void **state)
{
    (void)state;
    gf_error err = {0};
    unsigned char done[6] = {1, 0, 0, 1, 0, 1};
    gf_batch_queue *q = gf_batch_queue_alloc(NULL, done, 6, &err);
    assert_non_null(q);
    assert_int_equal(gf_batch_queue_next(q), 1);
    assert_int_equal(gf_batch_queue_next(q), 2);
    assert_int_equal(gf_batch_queue_next(q), 4);
    assert_int_equal(gf_batch_queue_next(q), -1);
    assert_int_equal(gf_batch_queue_next(q), -1);
    gf_batch_queue_free(&q);
    assert_null(q);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_refuses_ranks_without_mpi),
        cmocka_unit_test(test_serial_communicator),
        cmocka_unit_test(test_block_cyclic_rows),
        cmocka_unit_test(test_serial_batch_queue),
    };
    return cmocka_run_group_tests_name("mpi_serial", tests, NULL, NULL);
}
