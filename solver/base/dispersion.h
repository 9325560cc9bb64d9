/* The linear dispersion relation of gravity waves on water of depth h and what follows from it. */
#ifndef GF_DISPERSION_H
#define GF_DISPERSION_H

/* The dispersion relation w^2 = g k tanh(k h) in dimensionless form: k h from
 * x tanh x = a, a = K h with K = w^2 / g (0 for a = 0, INFINITY for a = INFINITY). */
double gf_dispersion_kh(double a);

/* Wavenumber from the dispersion relation w^2 = g k tanh(k h) (deep water for h = INFINITY;
 * 0 for w = 0). */
double gf_wavenumber(double omega, double depth, double g);

/* Group velocity C_g = dw/dk of linear waves of frequency omega, wavenumber k, depth h
 * (INFINITY: deep water) (m/s). */
double gf_group_velocity(double omega, double k, double depth, double g);

#endif
