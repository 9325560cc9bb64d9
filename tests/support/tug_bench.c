#include "tests/support/tug_bench.h"

#include <stdio.h>
#include <string.h>

int gf_tug_bench_setup(const char *prog, double size, const char *const *sets, int nset, gf_case **c, gf_mesh **m,
                       gf_hydrostatics *hs, gf_stability *st, int *have_cog, double *rho, double *g)
{
    gf_error err = {0};
    char set[64];
    *m = NULL;
    *c = gf_case_alloc(&err);
    snprintf(set, sizeof set, "mesh.size=%.17g", size);
    int bad = !*c || gf_case_load_file(*c, GF_SOURCE_DIR "/cases/tug.cfg", &err) || gf_case_set(*c, set, &err);
    for (int k = 0; k < nset && !bad; k++)
        bad = gf_case_set(*c, sets[k], &err) != GF_OK;
    bad = bad || gf_mesh_from_case(*c, m, &err) || gf_hydrostatics_compute(*m, hs, &err) ||
          gf_mesh_case_stability(*c, hs, NULL, 0, 0, have_cog, st, rho, g, &err);
    if (bad) {
        fprintf(stderr, "%s: size %g: %s\n", prog, size, err.message);
        gf_mesh_free(m);
        gf_case_free(c);
        return 1;
    }
    return 0;
}

void gf_tug_bench_options(const gf_case *c, const gf_stability *st, double rho, double g, const char *lid,
                          gf_bem_options *o)
{
    gf_bem_options_init(o);
    o->rho = rho;
    o->g = g;
    o->depth = gf_case_double(c, "environment.depth");
    memcpy(o->ref, st->cog, sizeof o->ref);
    o->limits = 0;
    o->keep_solution = 1;
    o->lid = !strcmp(lid, "none") ? GF_BEM_LID_NONE : !strcmp(lid, "auto") ? GF_BEM_LID_AUTO : GF_BEM_LID_DEFAULT;
    const char *sol = gf_case_string(c, "bem.solver");
    o->linear.method = !strcmp(sol, "lu") ? GF_LINEAR_LU : !strcmp(sol, "gmres") ? GF_LINEAR_GMRES : GF_LINEAR_AUTO;
    o->linear.tol = gf_case_double(c, "bem.gmres_tol");
}
