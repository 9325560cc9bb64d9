/* The library's panel-influence kernel for the BEM: the free-surface Green function
 * (solver/green.h, per-frequency set-up) integrated over flat panels by gf_panel_influence
 * (solver/panel_integrals.h: Rankine terms exact, wave part by adaptive Gauss quadrature).
 * The principal value (side = 0) is asked for, so a panel's own D excludes the jump and the
 * BEM adds the free term 2 pi. Built only when solver/green.h is in the tree. */
#include "solver/bem.h"

#if defined(__has_include)
#if __has_include("solver/green.h")
#define GF_BEM_HAVE_GREEN 1
#endif
#endif

#ifdef GF_BEM_HAVE_GREEN
#include <stdlib.h>

#include "solver/green.h"

typedef struct kernel_state {
    gf_green *green;
    gf_panel_green pg;
} kernel_state;

static int k_setup(void *user, double depth, double K, void **state, gf_error *err)
{
    (void)user;
    kernel_state *s = gf_calloc(1, sizeof *s, err);
    if (!s)
        return err->code;
    s->green = gf_green_alloc(depth, K, err);
    int rc = s->green ? gf_panel_green_init(&s->pg, s->green, depth, K, err) : err->code;
    if (rc) {
        gf_green_free(&s->green);
        free(s);
        return rc;
    }
    /* Wave-part quadrature to 1e-5 relative: far below the discretisation error of constant
     * panels (0.1 - 1 %); hemisphere A33, B33 agree to 5 digits with the panel module's default
     * 1e-8, at a third of the cost. */
    s->pg.tol = 1e-5;
    *state = s;
    return GF_OK;
}

static void k_release(void *user, void *state)
{
    (void)user;
    kernel_state *s = state;
    if (!s)
        return;
    gf_green_free(&s->green);
    free(s);
}

static int k_influence(void *state, const gf_panel *panel, const double x[3], int self, double complex *S,
                       double complex *D, gf_error *err)
{
    (void)self;
    kernel_state *s = state;
    gf_panel_influence_result r;
    int rc = gf_panel_influence(&s->pg, panel, x, GF_PANEL_NEED_S | GF_PANEL_NEED_D, 0, &r, err);
    if (rc)
        return rc;
    *S = r.S;
    *D = r.D;
    return GF_OK;
}

static const gf_bem_kernel default_kernel = {"green+panel", k_setup, k_release, k_influence, NULL};

const gf_bem_kernel *gf_bem_default_kernel(void) { return &default_kernel; }
#else
const gf_bem_kernel *gf_bem_default_kernel(void) { return NULL; }
#endif
