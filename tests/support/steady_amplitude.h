/* Steady-state complex amplitude of a time-domain record, for comparing time-domain runs with
 * frequency-domain RAOs in the tests. */
#ifndef GF_TEST_STEADY_AMPLITUDE_H
#define GF_TEST_STEADY_AMPLITUDE_H

#include <complex.h>

#include "solver/td/td.h"

/* Complex amplitude of mode i (0..5) at w over the last `periods` periods of r: least squares
 * of a cos + b sin + c; x = a - i b for x(t) = Re(x exp(i w t)). */
double complex gf_test_steady_amplitude(const gf_td_results *r, int i, double w, double periods);

#endif
