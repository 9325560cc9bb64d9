#include "tests/support/test_support.h"

#include <complex.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *gf_test_path(const char *relative)
{
    static char slots[8][4096];
    static int next = 0;
    char *buf = slots[next];
    next = (next + 1) % 8;
    snprintf(buf, sizeof slots[0], "%s/%s", GF_SOURCE_DIR, relative);
    return buf;
}

const char *gf_test_tmpdir(void)
{
    static char dir[256];
    const char *base = getenv("TMPDIR");
    snprintf(dir, sizeof dir, "%s/gftest.XXXXXX", base && *base ? base : "/tmp");
    if (mkdtemp(dir) == NULL)
        return NULL;
    return dir;
}

double gf_max_rel_diff(const double *a, const double *b, int n)
{
    double d = 0, s = 0;
    for (int k = 0; k < n; k++) {
        d = fmax(d, fabs(a[k] - b[k]));
        s = fmax(s, fabs(b[k]));
    }
    return d / s;
}

double gf_max_rel_diff_complex(const double complex *a, const double complex *b, int n)
{
    double d = 0, s = 0;
    for (int k = 0; k < n; k++) {
        d = fmax(d, cabs(a[k] - b[k]));
        s = fmax(s, cabs(b[k]));
    }
    return d / s;
}
