/* Shared helpers for the cmocka tests. */
#ifndef GF_TEST_SUPPORT_H
#define GF_TEST_SUPPORT_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <cmocka.h>

/* Path of a file in the source tree: gf_test_path("tests/reference/x") -> absolute path.
 * Returns a pointer to a static buffer per call slot (8 rotating slots). */
const char *gf_test_path(const char *relative);
/* A fresh temporary directory for a test (removed by the OS's tmp cleaning). */
const char *gf_test_tmpdir(void);
/* max_k |a_k - b_k| / max_k |b_k|: the difference of two coefficient arrays relative to b's largest entry. */
double gf_max_rel_diff(const double *a, const double *b, int n);
/* The same for complex arrays: max_k |a_k - b_k| / max_k |b_k|. */
double gf_max_rel_diff_complex(const double _Complex *a, const double _Complex *b, int n);

/* assert |a - b| <= tol, printing both on failure. */
#define gf_assert_close(a, b, tol)                                                                     \
    do {                                                                                              \
        double gf_a_ = (a), gf_b_ = (b), gf_t_ = (tol);                                              \
        if (!(fabs(gf_a_ - gf_b_) <= gf_t_))                                                          \
            fail_msg("%s = %.15g, %s = %.15g, |diff| %.3g > %.3g", #a, gf_a_, #b, gf_b_,               \
                     fabs(gf_a_ - gf_b_), gf_t_);                                                     \
    } while (0)

/* assert |a - b| <= rtol |b| */
#define gf_assert_rel(a, b, rtol)                                                                      \
    do {                                                                                              \
        double gf_a_ = (a), gf_b_ = (b), gf_t_ = (rtol);                                             \
        if (!(fabs(gf_a_ - gf_b_) <= gf_t_ * fabs(gf_b_)))                                            \
            fail_msg("%s = %.15g, %s = %.15g, rel diff %.3g > %.3g", #a, gf_a_, #b, gf_b_,             \
                     fabs(gf_a_ - gf_b_) / fabs(gf_b_), gf_t_);                                       \
    } while (0)

#endif
