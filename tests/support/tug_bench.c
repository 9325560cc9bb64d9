#include "tests/support/tug_bench.h"

#include <stdio.h>
#include <string.h>

int gf_tug_bench_setup(const char *prog, double size, const char *const *sets, int nset, gf_tug_bench *b)
{
    gf_error err = {0};
    char set[64];
    memset(b, 0, sizeof *b);
    b->c = gf_case_alloc(&err);
    snprintf(set, sizeof set, "mesh.size=%.17g", size);
    int bad = !b->c || gf_case_load_file(b->c, GF_SOURCE_DIR "/cases/tug.cfg", &err) || gf_case_set(b->c, set, &err);
    for (int k = 0; k < nset && !bad; k++)
        bad = gf_case_set(b->c, sets[k], &err) != GF_OK;
    bad = bad || gf_mesh_from_case(b->c, &b->m, &err) || gf_hydrostatics_compute(b->m, &b->hs, &err) ||
          gf_mesh_case_stability(b->c, &b->hs, NULL, 0, 0, &b->have_cog, &b->st, &b->rho, &b->g, &err);
    if (bad) {
        fprintf(stderr, "%s: size %g: %s\n", prog, size, err.message);
        gf_tug_bench_free(b);
        return 1;
    }
    return 0;
}

void gf_tug_bench_free(gf_tug_bench *b)
{
    gf_mesh_free(&b->m);
    gf_case_free(&b->c);
}

void gf_tug_bench_options(const gf_tug_bench *b, const char *lid, gf_bem_options *o)
{
    const gf_case *c = b->c;
    gf_bem_options_init(o);
    o->rho = b->rho;
    o->g = b->g;
    o->depth = gf_case_double(c, "environment.depth");
    memcpy(o->ref, b->st.cog, sizeof o->ref);
    o->limits = 0;
    o->keep_solution = 1;
    o->lid = !strcmp(lid, "none") ? GF_BEM_LID_NONE : !strcmp(lid, "auto") ? GF_BEM_LID_AUTO : GF_BEM_LID_DEFAULT;
    const char *sol = gf_case_string(c, "bem.solver");
    o->linear.method = !strcmp(sol, "lu") ? GF_LINEAR_LU : !strcmp(sol, "gmres") ? GF_LINEAR_GMRES : GF_LINEAR_AUTO;
    o->linear.tol = gf_case_double(c, "bem.gmres_tol");
}
