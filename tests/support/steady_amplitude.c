#include "tests/support/steady_amplitude.h"

#include <math.h>

double complex gf_test_steady_amplitude(const gf_td_results *r, int i, double w, double periods)
{
    double T = 2 * M_PI / w, t1 = r->t[r->nt - 1], t0 = t1 - periods * T;
    double M[3][3] = {{0}}, y[3] = {0};
    for (int k = 0; k < r->nt; k++) {
        if (r->t[k] < t0)
            continue;
        double f[3] = {cos(w * r->t[k]), sin(w * r->t[k]), 1.0}, x = r->x[(long)k * 6 + i];
        for (int a = 0; a < 3; a++) {
            y[a] += f[a] * x;
            for (int b = 0; b < 3; b++)
                M[a][b] += f[a] * f[b];
        }
    }
    /* 3x3 normal equations by Gaussian elimination (symmetric positive definite) */
    for (int c = 0; c < 3; c++)
        for (int rr = c + 1; rr < 3; rr++) {
            double m = M[rr][c] / M[c][c];
            for (int q = c; q < 3; q++)
                M[rr][q] -= m * M[c][q];
            y[rr] -= m * y[c];
        }
    double s[3];
    for (int c = 2; c >= 0; c--) {
        double v = y[c];
        for (int q = c + 1; q < 3; q++)
            v -= M[c][q] * s[q];
        s[c] = v / M[c][c];
    }
    return s[0] - I * s[1];
}
