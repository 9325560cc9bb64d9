/* Radiation memory of the Cummins equation (Cummins 1962; Ogilvie 1964):
 *     F_rad(t) = -A_inf x''(t) - int_0^t K(t - s) x'(s) ds
 * with the retardation functions
 *     K(t) = (2/pi) int_0^inf B(w) cos(w t) dw                                   (1)
 * and, in the frequency domain (time factor exp(+i w t)),
 *     K^(jw) = int_0^inf K(t) exp(-j w t) dt = B(w) + j w (A(w) - A_inf)          (2)
 * Ogilvie's relations, used as a check of (1) against the table's A(w):
 *     A(w) = A_inf - (1/w) int_0^inf K(t) sin(w t) dt,  B(w) = int_0^inf K(t) cos(w t) dt.
 *
 * (1) is integrated exactly for B piecewise linear in w (Filon-type: exact products of linear
 * B with cos(w t) on each table interval), with B(0) = 0 (deep or finite-depth floating body)
 * below the first frequency, and beyond the last frequency w_N a tail
 *     B(w) = B(w_N) (w_N / w)^n,  n = the log-log slope of the last three table points
 * clamped to [2, 8] (2 is the slowest decay of 3-D surface-piercing bodies; a table whose last
 * points change sign or vanish gets no tail). The tail is integrated the same way on a
 * geometric grid up to 200 w_N; beyond it the tail is dropped (it only matters near t = 0).
 *
 * State space: for each mode pair (i, j) a rational fit K^_ij(s) = C (sI - A)^-1 B of (2) on
 * the table frequencies (plus K^(0) = 0), by vector fitting (Gustavsen & Semlyen 1999, pole
 * relocation with a real-valued basis for complex pole pairs), unstable poles flipped into
 * the left half plane on every iteration. The order is the smallest even order 2..max_order
 * whose relative RMS error sqrt(sum |K^fit - K^|^2 / sum |K^|^2) is below the tolerance. Passivity of the diagonal pairs (Re K^_ii(jw) >= 0
 * for all w) is checked on a dense grid up to 4 w_N (and log-spaced up to 1000 w_N) and
 * enforced by refitting the residues with the poles fixed and weighted rows Re K^(jw_v) = 0+
 * at the deepest point of each violating interval, weights growing until none is left (a
 * residue-perturbation approximation of Gustavsen & Semlyen 2001); the lowest order that is
 * both passive and within the tolerance is kept (else the best passive one). Starting poles
 * are spread logarithmically over the table's band. Off-diagonal pairs are fitted the same
 * way without a passivity constraint (the 6x6 matrix passivity is not enforced).
 * Pairs whose K^ is below 1e-9 of the diagonal scale are zero (order 0). */
#ifndef GF_RADIATION_MEMORY_H
#define GF_RADIATION_MEMORY_H

#include "solver/hydro.h"
#include "solver/status.h"

/* Retardation functions on a uniform time grid. */
typedef struct gf_retardation {
    int nt;             /* number of samples (t = 0 .. (nt-1) dt) */
    double dt;          /* time step of the samples (s) */
    double *K;          /* [nt][6][6] K_ij(t) (N/m/s ... N m/rad/s) */
    double tail_n[36];  /* [6][6] exponent n of the tail B ~ w^-n (0: no tail) */
    double added_mass_inf[36]; /* [6][6] A_inf used (from the table, or estimated, see has_inf) */
    int inf_estimated;  /* 1 if A_inf was estimated by Ogilvie's relation (table had no limits) */
} gf_retardation;

/* K(t) for t = 0 .. t_max with step dt from h's B(w) (and A_inf from h->added_mass_inf when
 * h->has_limits, otherwise estimated from A(w) by Ogilvie's relation averaged over the upper
 * half of the table's frequencies). */
int gf_retardation_compute(const gf_hydro *h, double t_max, double dt, gf_retardation **out, gf_error *err);
void gf_retardation_free(gf_retardation **r);

/* Ogilvie check: A_rec[f][6][6] = A_inf - (1/w) int K sin, B_rec[f][6][6] = int K cos at the
 * table's frequencies (either may be NULL). max_err_A / max_err_B (may be NULL): the largest
 * |rec - table| over frequencies relative to the largest |table| value of the same pair,
 * taken over the diagonal pairs. */
int gf_retardation_ogilvie(const gf_retardation *r, const gf_hydro *h, double *A_rec, double *B_rec,
                           double *max_err_A, double *max_err_B, gf_error *err);

/* Radiation state space of all pairs. */
typedef struct gf_radiation_ss {
    int order[36];      /* [6][6] number of states of pair (i, j); 0 = no memory */
    int offset[36];     /* [6][6] index of the pair's first state in the state vector */
    int nstates;        /* total number of states */
    double *A;          /* per pair, order^2 entries row-major, at a_offset */
    int a_offset[36];   /* [6][6] index into A of the pair's block */
    double *B;          /* [nstates] input vector (per pair, at offset) */
    double *C;          /* [nstates] output vector (per pair, at offset) */
    double fit_error[36]; /* [6][6] RMS error of the fit of (2) on the fit grid, relative to the RMS of
                             sqrt(|K^_ii| |K^_jj|) (for a diagonal pair: its own relative RMS error) */
    double table_error[36]; /* [6][6] the same against the table's own A(w), B(w) at its frequencies */
    double min_real[36];  /* [6][6] min over the check grid of Re K^fit(jw) / max |K^| (diagonal) */
    int passive;        /* 1 if every diagonal pair is passive on the check grid */
    double matrix_min_eig; /* min over the check grid of the smallest eigenvalue of the symmetric part of
                              Re K^(jw) (6x6), relative to its largest diagonal entry (>= 0: passive as a matrix) */
    double tolerance;   /* fit tolerance used */
} gf_radiation_ss;

/* K^_ij(jw) of (2) for the B(w) the memories use (the table, B(0) = 0, the tail) with A(w) - A_inf
 * from Kramers-Kronig: the causal response that the state space fits and that K(t) transforms to. */
int gf_radiation_response(const gf_hydro *h, int i, int j, int n, const double *omega, double _Complex *K,
                          gf_error *err);

int gf_radiation_ss_identify(const gf_hydro *h, const double *added_mass_inf, double tolerance, int max_order,
                             gf_radiation_ss **out, gf_error *err);
/* The same for the pairs of the modes in the bit mask modes only (bit 0 surge .. bit 5 yaw). */
int gf_radiation_ss_identify_modes(const gf_hydro *h, const double *added_mass_inf, double tolerance, int max_order,
                                   int modes, gf_radiation_ss **out, gf_error *err);
void gf_radiation_ss_free(gf_radiation_ss **ss);
/* K^_ij(jw) of the fitted model. */
double _Complex gf_radiation_ss_eval(const gf_radiation_ss *ss, int i, int j, double omega);
/* K_ij(t) of the fitted model (its impulse response C exp(A t) B, by the pole expansion). */
double gf_radiation_ss_impulse(const gf_radiation_ss *ss, int i, int j, double t);

/* Write impulse_response_fun {K[6][6][Nt], t[Nt], w[Nf]} and state_space {A/all[6][6][n][n],
 * B/all[6][6][n][1], C/all[6][6][1][n], D/all[6][6], it[6][6], r2t[6][6]} (n = max order,
 * zero padded; BEMIO's layout) under /body1/hydro_coeffs/radiation_damping/ of an existing
 * hydro.h5, replacing what is there. Either r or ss may be NULL. */
int gf_radiation_write_h5(const char *path, const gf_hydro *h, const gf_retardation *r,
                          const gf_radiation_ss *ss, gf_error *err);

#endif
