/* The linear dispersion relation of gravity waves on water of depth h and what follows from it. */
#ifndef GF_DISPERSION_H
#define GF_DISPERSION_H

/* Wavenumber from the dispersion relation w^2 = g k tanh(k h) (deep water for h = INFINITY). */
double gf_wavenumber(double omega, double depth, double g);

/* Group velocity C_g = dw/dk of linear waves of frequency omega, wavenumber k, depth h
 * (INFINITY: deep water) (m/s). */
double gf_group_velocity(double omega, double k, double depth, double g);

#endif
