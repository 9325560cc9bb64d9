/* Frequency-domain boundary-element method: radiation and diffraction of a rigid body.
 *
 * Formulation: constant flat panels, collocation at the centroids, and the direct (Green's
 * identity) formulation for the potential phi on the wetted surface S_B, normal n out of the
 * body into the water:
 *     2 pi phi(x) - PV int_SB phi(xi) dG/dn_xi dS = - int_SB G(x, xi) dphi/dn(xi) dS,   x on S_B,
 * with G the free-surface Green function of solver/green/green.h (no 1/(4 pi), exp(+i w t)).
 * Why direct rather than a source distribution: the unknown is the potential that the
 * pressures and forces need, so no second influence matrix is applied to get it, and with the
 * same panels and quadrature its discretisation error is markedly smaller (a sphere in unbounded
 * fluid, heave added mass rho V / 2: -1.8 % / -0.44 % at 288 / 1152 panels, against +3.9 % /
 * +2.7 % with a source distribution). The same matrix serves the six radiation problems and
 * every heading; the right-hand sides are S v_n.
 *
 * Irregular frequencies: the extended boundary integral equation with an interior lid S_L
 * (z = 0 inside the waterline; Lee, Newman & Zhu 1996, IJNMF 23, "An extended boundary integral
 * equation method for the removal of irregular frequency effects"). An auxiliary source
 * density mu on S_L is added to the body equation and the same combination is required to
 * vanish on the lid:
 *     x on S_B:  2 pi phi - int_SB phi G_n dS + int_SL mu G dS = - int_SB G v_n dS
 *     x on S_L:       - int_SB phi G_n dS + int_SL mu G dS = - int_SB G v_n dS
 * The true solution has mu = 0, so the exterior potential is unchanged. Uniqueness: for
 * v_n = 0 the field u = (-int_SB phi G_n + int_SL mu G) / (4 pi) vanishes on S_B from inside
 * (body rows) and on S_L (lid rows), so u = 0 in the interior (a Dirichlet problem, which has
 * no eigenvalues, unlike the interior problem with the free-surface condition on the
 * waterplane that causes irregular frequencies); then phi = -u_exterior has zero normal
 * derivative on S_B, hence phi = 0, and the lid layer, zero below z = 0, has mu = 0. The limits
 * w = 0 and w = inf have no irregular frequencies and are solved without the lid.
 * A partial lid: with constant panels the discrete Green identity is only O(h) accurate at lid
 * points within about a panel of the waterline, and imposing it there spoils the damping. So
 * lid panels whose centroid lies within lid_gap of the waterline are left out (default 2.5
 * waterline panel edges, at most half the largest distance of a lid centroid to the waterline,
 * so that the inner half of the lid is always kept). The interior problem then keeps the
 * free-surface condition only on that thin ring, whose sloshing eigenvalues lie near K = pi / gap:
 * the irregular frequencies are pushed above omega_irregular = sqrt(g pi / gap), reported in the
 * result. The lid rows are kept in first-kind form: the second-kind form (plus (4 pi / K) mu on
 * the diagonal) would give the partial lid a Neumann condition over a free-surface ring, whose
 * sloshing modes are low. Panels graded towards the waterline (gf_mesh_hemisphere_graded) reduce
 * what remains of the O(h) error there.
 *
 * Symmetry: a mesh storing half (y >= 0) or a quarter of a body is solved as 2 or 4
 * independent blocks, one per parity (even/odd under each mirror): the unknowns of parity p
 * are those of the stored panels, with influence sum_g chi_p(g) M(i, g(j)) over the mirror
 * images g of panel j. Right-hand sides are projected on each parity and the full solution
 * recombined, so the results equal the whole mesh's to round-off: the images are made by
 * gf_mesh_expand_symmetry (mesh/mesh_ops.h) in the vertex order of gf_mesh_mirror_order, which
 * mirrors each panel's derived geometry (a warped quad's centroid and mean plane) and its
 * quadrature points. Per frequency, the assembly costs half (two blocks) or a quarter (four) of
 * the whole mesh's (each row evaluates the direct and the mirror panels once for all parities),
 * the LU a quarter or a sixteenth, and the right-hand sides of a block are only the modes and
 * headings of its parity. The kernel's per-frequency set-up (the Green function's tables) is made
 * once per frequency for all blocks and costs what it costs for the whole mesh, so the speed-up
 * over the whole mesh is at most (asm + lu + setup) / (asm / 4 + lu / 16 + setup) with the whole
 * mesh's split: where the assembly dominates (a few hundred panels) nearer 4 than 16
 * (tests/bench_bem_symmetry.c prints both).
 *
 * Cost: the Rankine parts of the influence (1/r, the bed image 1/r2 and the free-surface image
 * 1/r1, integrated exactly) do not depend on the frequency except for the sign of 1/r1 at
 * w = inf: they are computed once per mesh and kept (4 real matrices, within the memory plan;
 * recomputed per frequency when they do not fit) and combined with the per-frequency wave part,
 * which is integrated by Gauss rules chosen from the panel size, the wavelength and the
 * distances to the singular points (solver/panel/panel_integrals.h, tolerance in bem_kernel.c).
 *
 * Results (per unit body velocity / unit wave amplitude; exp(+i w t); force = -int p n dS,
 * p = -i w rho phi; n_4..6 = (x - ref) x n):
 *   A_ij = -rho Re int phi_j n_i dS,  B_ij = w rho Im int phi_j n_i dS,
 *   X_i = i w rho int (phi_I + phi_S) n_i dS  (Froude-Krylov phi_I, scattering phi_S),
 *   Haskind: X_i = i w rho int (phi_I n_i - phi_i dphi_I/dn) dS  (a consistency check).
 * Incident wave (unit amplitude, crest at the origin at t = 0, travelling along heading beta):
 *   phi_I = (i g / w) cosh k(z + h) / cosh kh exp(-i k (x cos beta + y sin beta)).
 * The potential anywhere in the fluid follows from the stored panel potentials and the
 * known normal velocities by Green's representation 4 pi phi(x) = int (phi G_n - G v_n) dS.
 */
#ifndef GF_BEM_H
#define GF_BEM_H

#include <complex.h>
#include <stddef.h>

#include "mesh/mesh.h"
#include "solver/base/hydro.h"
#include "solver/panel/panel_integrals.h"
#include "solver/bem/linear_solver.h"
#include "solver/base/status.h"
#include "solver/mpi/comm.h"

/* Panel influence strategy: per (depth, K) set-up, then for a flat panel and a field point
 * x, S = int_panel G(x, xi) dS_xi and D = int_panel dG/dn_xi dS_xi (n of the panel). When x
 * is the panel's own centroid (self = 1) D is the principal value: the jump of the Rankine
 * part is excluded (the BEM adds the free term 2 pi itself). Thread-safe: influence() is
 * called concurrently on one state. */
typedef struct gf_bem_kernel {
    const char *name;
    int (*setup)(void *user, double depth, double K, void **state, gf_error *err); /* K = w^2/g; 0 or INFINITY */
    void (*release)(void *user, void *state);
    int (*influence)(void *state, const gf_panel *panel, const double x[3], int self, double complex *S,
                     double complex *D, gf_error *err);
    void *user;
    /* Optional split that lets the BEM compute the frequency-independent part once per mesh
     * (all NULL if the kernel has none; then influence() is called for everything):
     *     influence = sum_{t < rankine_count} coef_t * (S_t, D_t) + wave,
     * with S_t, D_t real integrals that depend on the depth only (e.g. 1/r + 1/r2, and the
     * free-surface image 1/r1 whose sign changes at w = inf). */
    int (*rankine_count)(void *user, double depth); /* number of groups t, <= GF_BEM_MAX_RANKINE */
    void (*rankine)(void *user, double depth, int t, const gf_panel *panel, int n, const double (*x)[3], double *S,
                    double *D); /* S_t, D_t of one panel at n field points */
    int (*rankine_coef)(void *state, int t, double *coef, gf_error *err); /* coef_t of this set-up */
    int (*wave)(void *state, const gf_panel *panel, const double x[3], double complex *S, double complex *D,
                gf_error *err); /* influence minus the Rankine groups */
    /* Optional: wave() of the n panels panel[0..n) at one field point x into S[n], D[n] (the same
     * numbers; one call per matrix row and symmetry image instead of one per entry). NULL: wave()
     * is called per entry. */
    int (*wave_row)(void *state, const gf_panel *panel, const gf_panel_brief *brief, int n, const double x[3],
                    double complex *S, double complex *D, gf_error *err); /* brief[n]: gf_panel_brief_init */
    /* Optional, with wave_row: called once per set-up, before the rows, with the panels every
     * wave_row call of that set-up will get (the kernel may prepare what the rows share). */
    int (*wave_row_prepare)(void *state, const gf_panel *panel, const gf_panel_brief *brief, int n, gf_error *err);
} gf_bem_kernel;

/* Most frequency-independent groups a kernel may split off. */
#define GF_BEM_MAX_RANKINE 2

/* The library's kernel: the Green function of solver/green/green.h integrated by
 * gf_panel_influence of solver/panel/panel_integrals.h. */
const gf_bem_kernel *gf_bem_default_kernel(void);

typedef enum gf_bem_lid_mode {
    GF_BEM_LID_DEFAULT = 0, /* the mesh's lid panels if it has any, else generate one */
    GF_BEM_LID_AUTO = 1,    /* generate a lid from the waterline (replacing any lid in the mesh) */
    GF_BEM_LID_MESH = 2,    /* use the mesh's lid panels (error if there are none) */
    GF_BEM_LID_NONE = 3     /* no irregular-frequency removal */
} gf_bem_lid_mode;

typedef struct gf_bem_options {
    double rho;                /* water density (kg/m^3) */
    double g;                  /* gravity (m/s^2) */
    double depth;              /* water depth (m), INFINITY for deep water */
    double ref[3];             /* reference point of the rotational modes (m) */
    int nfreq;                 /* number of frequencies */
    const double *omega;       /* [nfreq] circular frequencies (rad/s), > 0 */
    int nheading;              /* number of headings (0: radiation only) */
    const double *heading;     /* [nheading] wave headings (deg) */
    int limits;                /* 1: also solve w = 0 and w = inf (A(0), A(inf)) */
    int lid;                   /* gf_bem_lid_mode */
    double lid_size;           /* generated lid panel size (m); 0: the mean edge of the waterline */
    double lid_gap;            /* lid panels whose centroid is closer than this to the waterline are left out
                                  of the extended equations (m); 0: 2.5 x the mean waterline edge, at most half
                                  the largest centroid-to-waterline distance of the lid; < 0: none */
    gf_linear_options linear;  /* solver choice and GMRES settings */
    struct {                   /* linear.method GF_LINEAR_COMPRESSED (solver/bem/bem_hmatrix.h): */
        double tol;            /* relative tolerance of the low-rank far blocks (default 1e-5) */
        double eta;            /* admissibility min(diam) <= eta dist (default 1) */
        int leaf;              /* panels in a leaf cluster (default 64) */
        int max_rank;          /* most ACA terms of a far block (default 128) */
        int plan_rank;         /* rank of a far block the memory plan assumes (default 16: at tol 1e-5 the far
                                  blocks of a 2880-unknown hemisphere took 0.22 of a rank-32 plan, the largest
                                  rank 21); the fill stops with GF_ENOMEM if the ranks reached take more than the
                                  budget left */
    } compressed;
    int threads;               /* OpenMP threads (0: omp_get_max_threads()) */
    size_t memory_limit;       /* bytes allowed (0: MemAvailable of /proc/meminfo) */
    int keep_solution;         /* 1: keep per-panel potentials */
    int rankine_cache;         /* 0: keep the frequency-independent Rankine integrals of the mesh in memory and
                                  reuse them for every frequency when the memory plan allows (default);
                                  -1: never (recompute them per frequency) */
    const gf_bem_kernel *kernel; /* NULL: gf_bem_default_kernel() */
    const gf_comm *comm;       /* NULL or one rank: this process alone. More: every rank calls gf_bem_solve
                                  with the same input; each assembles only its rows of the system matrices
                                  (block-cyclic, solver/mpi/dist_lu.h, the same per-row code), the LU is
                                  ScaLAPACK's (the solver must be lu or auto), the memory plan is per rank,
                                  and every rank returns the same result */
    void (*progress)(void *user, long done, long total); /* optional: done of total steps, 64 per frequency (and 64
                                                            for the once-per-mesh Rankine integrals), the assembly's
                                                            rows reported within them; from one thread at a time */
    void *progress_user;
} gf_bem_options;

/* Defaults: rho 1025, g 9.81, deep water, ref 0, limits on, lid default, auto solver. */
void gf_bem_options_init(gf_bem_options *opt);

typedef struct gf_bem_result {
    gf_hydro *hydro;                       /* A, B, X (+ FK, scattering), limits; ref, rho, g, depth, omega,
                                              heading set; mass/restoring left for the caller */
    double complex *haskind;               /* [nfreq][nheading][6] excitation by the Haskind relation */
    gf_mesh *mesh;                         /* the whole body solved (symmetry expanded), wetted + lid panels */
    int npanel_wetted;                     /* wetted panels of mesh (they come first) */
    double complex *radiation_potential;   /* [nfreq][6][mesh->npanel] phi_j per unit velocity (keep_solution);
                                              on lid panels: the auxiliary density mu (0 for an exact solve) */
    double complex *diffraction_potential; /* [nfreq][nheading][mesh->npanel] scattered phi per unit amplitude */
    int nblock;                            /* independent symmetry blocks (1, 2 or 4) */
    int nunknown;                          /* unknowns per block (stored wetted + lid panels) */
    int nlid;                              /* lid panels of the whole body used (0 if none) */
    int nlid_dropped;                      /* lid panels of the whole body left out within lid_gap of the waterline */
    double lid_gap;                        /* the gap used (m) */
    double omega_irregular;                /* estimated lowest remaining irregular frequency sqrt(g pi / gap) (rad/s);
                                              INFINITY with no gap, 0 with no lid */
    const char *solver;                    /* "lu" or "gmres" */
    int threads;                           /* OpenMP threads used */
    int freq_parallel;                     /* 1 if frequencies ran in parallel (small problems) */
    double time_assembly;                  /* total wall time of matrix assembly (s); with freq_parallel, summed
                                              over the threads (thread-seconds) */
    double time_solve;                     /* total wall time of factorisation + solves (s); likewise */
    double time_total;                     /* wall time of gf_bem_solve (s) */
    double cpu_assembly;                   /* CPU time of the assembly summed over all threads (s), including
                                              time_rankine_cpu */
    double cpu_solve;                      /* CPU time of the factorisations and solves, all threads (s) */
    double cpu_rankine;                    /* CPU time of the once-per-mesh Rankine integrals (s; 0 without cache) */
    double cpu_setup;                      /* CPU time of the kernel's per-frequency set-ups (setup and
                                              wave_row_prepare: the Green function's tables), all frequencies and
                                              limits (s), not in cpu_assembly; once per frequency for all
                                              symmetry blocks, so the same for a whole and a symmetric mesh */
    int rankine_cached;                    /* 1 if the Rankine integrals were computed once and reused */
    size_t memory_rankine;                 /* bytes of that cache (0 without) */
    double factor_flops;                   /* flops of one frequency's factorisations */
    int gmres_iterations;                  /* largest GMRES iteration count (0 for LU) */
    size_t memory_planned;                 /* bytes planned (matrices and work), per rank when distributed */
    int nrank;                             /* ranks that shared the solve (1: this process alone) */
    double *rank_memory_peak;              /* [nrank] each rank's peak resident memory at the end (bytes; NAN
                                              unknown) */
    /* compressed solver only (0 otherwise): the blocks of the largest frequency's matrices */
    size_t memory_near_planned;            /* dense near blocks, S and D (bytes; planned = used) */
    size_t memory_far_planned;             /* low-rank far blocks at the plan's rank (bytes) */
    size_t memory_far;                     /* low-rank far blocks as computed, largest over the frequencies */
    int compressed_near_blocks, compressed_far_blocks;
    int compressed_rank_max;               /* largest rank of a far block over the frequencies */
    double compressed_ratio;               /* (near + far bytes) / the dense S and D (32 n^2 bytes), largest */
} gf_bem_result;

void gf_bem_result_free(gf_bem_result **r);

/* Bytes gf_bem_solve will need for mesh and opt (what the plan checks). */
size_t gf_bem_memory_plan(const gf_mesh *mesh, const gf_bem_options *opt, int nlid_stored);

/* Check the input before any work: panels above z = 0, an open or inside-out wetted
 * surface, a depth shallower than the draft or beyond GF_GREEN_DEPTH_MAX, frequencies <= 0 or not
 * finite, frequencies whose wavelength is shorter than 1/GF_BEM_MAX_PANEL_WAVES of the largest
 * panel (the message gives the highest frequency the mesh allows), a reference point not finite or
 * beyond GF_BEM_REF_REACH times the mesh's extent. Messages name the panel. */
#define GF_BEM_MAX_PANEL_WAVES 2.0
#define GF_BEM_REF_REACH 100.0
int gf_bem_check(const gf_mesh *mesh, const gf_bem_options *opt, gf_error *err);

/* Solve radiation (6 modes) and diffraction (every heading) at every frequency. */
int gf_bem_solve(const gf_mesh *mesh, const gf_bem_options *opt, gf_bem_result **out, gf_error *err);

/* Motion RAOs from hydro->mass, ->restoring and ->external_damping:
 * [-w^2 (M + A(w)) + i w (B(w) + B_ext) + C] xi = X; fills hydro->rao (allocated here). */
int gf_bem_rao(gf_hydro *hydro, gf_error *err);

/* Generate lid panels covering the interior waterplane of a whole-body wetted mesh
 * (solver/bem/bem_lid.c): the waterline loops (boundary edges at z = 0) are paved with the
 * cells of a square grid of the given size aligned with x = 0 and y = 0 (so that a
 * symmetric body gets a symmetric lid), each cell clipped to the loop. Returns a new mesh:
 * the wetted panels of mesh (lid panels dropped) followed by the generated lid panels. */
int gf_bem_lid_generate(const gf_mesh *mesh, double size, gf_mesh **out, gf_error *err);

/* The waterline of a whole-body mesh: boundary edges of the wetted panels lying on z = 0,
 * as nseg segments seg[4 * s ..] = (x0, y0, x1, y1) (solver/bem/bem_lid.c). */
int gf_bem_waterline(const gf_mesh *mesh, double **seg, int *nseg, gf_error *err);

#endif
