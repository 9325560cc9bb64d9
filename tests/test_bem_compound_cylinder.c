/* Validation in finite depth against a semi-analytic solution: heaving compound (stepped)
 * vertical cylinders of OpenFLASH's tests, solved there by the matched eigenfunction
 * expansion method (MEEM, 100 terms per region) and by Capytaine on 5,000-12,000 panels
 * (tests/reference/openflash_meem_vs_capytaine_finite_depth). The water depth is about
 * twice the draft (h = 1.0 to 1.9 m for drafts up to 1.1 m), so the sea bed matters: this
 * is the regime where finite-depth Green functions are hardest. Wavenumber m0 = 1 1/m,
 * i.e. w^2 / g = m0 tanh(m0 h); rho = 1023 kg/m^3, g = 9.81 m/s^2.
 * Compared: A33 and B33 (dimensional) within 2 % of MEEM. Configurations 4-6 of the file
 * heave only some regions (several bodies) and are not used. */
#include "tests/support/test_support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh/primitives.h"
#include "solver/bem/bem.h"

typedef struct meem_config {
    int id;               /* configuration number in the file */
    double h;             /* depth (m) */
    int nregion;          /* regions */
    double a[8], d[8];    /* outer radius and draft of each region (m) */
    double cpt_a, cpt_b;  /* Capytaine's A33 (kg) and B33 (N s/m) */
    double meem_a, meem_b;/* MEEM's */
} meem_config;

/* Parse "[0.5, 0.25]" into v; returns the count. */
static int parse_list(const char *s, double *v, int max)
{
    int n = 0;
    while (*s && *s != '[')
        s++;
    while (*s && *s != ']' && n < max) {
        char *end;
        s++;
        v[n] = strtod(s, &end);
        if (end == s)
            break;
        n++;
        s = end;
        while (*s == ' ')
            s++;
    }
    return n;
}

/* The rigid configurations (every region heaving) of the reference file. */
static int read_configs(meem_config *c, int max)
{
    FILE *f = fopen(gf_test_path("tests/reference/openflash_meem_vs_capytaine_finite_depth/"
                                 "compound_cylinders_meem_vs_capytaine.csv"), "r");
    assert_non_null(f);
    char line[1024];
    int n = 0;
    while (fgets(line, sizeof line, f) && n < max) {
        if (line[0] == '#' || strncmp(line, "config", 6) == 0)
            continue;
        /* config,h,"[d]","[a]","[heaving]",panels,CPT A,CPT B,CPT phase,MEEM A,MEEM B,MEEM phase */
        char *q[8];
        int nq = 0;
        for (char *p = line; *p && nq < 8; p++)
            if (*p == '"')
                q[nq++] = p;
        assert_int_equal(nq, 6);
        meem_config *m = &c[n];
        m->id = atoi(line);
        m->h = atof(strchr(line, ',') + 1);
        double heaving[8];
        int nd = parse_list(q[0], m->d, 8), na = parse_list(q[2], m->a, 8), nh = parse_list(q[4], heaving, 8);
        assert_true(nd == na && na == nh && nd > 0);
        m->nregion = nd;
        int rigid = 1;
        for (int i = 0; i < nh; i++)
            rigid &= heaving[i] == 1.0;
        double panels, phase;
        assert_int_equal(sscanf(q[5] + 1, ",%lf,%lf,%lf,%lf,%lf,%lf", &panels, &m->cpt_a, &m->cpt_b, &phase,
                                &m->meem_a, &m->meem_b),
                         6);
        if (rigid)
            n++;
    }
    fclose(f);
    return n;
}

static void run_config(const meem_config *c, double size, double *a33, double *b33, int *npanel)
{
    gf_error err = {0};
    gf_mesh *m = NULL;
    gf_primitive_options po = {.symmetry = GF_SYM_XY, .lid = 0};
    if (gf_mesh_compound_cylinder(c->nregion, c->a, c->d, size, &po, &m, &err) != GF_OK)
        fail_msg("%s", err.message);
    const double m0 = 1.0, g = 9.81, rho = 1023.0;
    double omega = sqrt(g * m0 * tanh(m0 * c->h));
    gf_bem_options o;
    gf_bem_options_init(&o);
    o.rho = rho;
    o.g = g;
    o.depth = c->h;
    o.nfreq = 1;
    o.omega = &omega;
    o.nheading = 0;
    o.limits = 0;
    o.lid = GF_BEM_LID_NONE; /* m0 a <= 1.6: well below the first irregular frequency */
    gf_bem_result *r = NULL;
    if (gf_bem_solve(m, &o, &r, &err) != GF_OK)
        fail_msg("config %d: %s", c->id, err.message);
    *a33 = r->hydro->added_mass[gf_hydro_ij(0, 2, 2)];
    *b33 = r->hydro->damping[gf_hydro_ij(0, 2, 2)];
    *npanel = r->npanel_wetted;
    gf_bem_result_free(&r);
    gf_mesh_free(&m);
}

static void test_meem_heave(void **state)
{
    (void)state;
    meem_config c[8];
    int n = read_configs(c, 8);
    int ran = 0;
    for (int k = 0; k < n; k++) {
        if (c[k].h > 10.0) /* the deep spar (h = 100 m, m0 h = 100) runs in the bench */
            continue;
        double a33, b33;
        int np;
        double size = getenv("GF_MEEM_SIZE") ? atof(getenv("GF_MEEM_SIZE")) : 0.1;
        run_config(&c[k], size, &a33, &b33, &np);
        print_message("config %d (h %.3f m, %d regions, %d panels whole body): A33 %.2f kg (MEEM %.2f, %+.2f%%; "
                      "Capytaine %+.2f%%)  B33 %.2f N s/m (MEEM %.2f, %+.2f%%; Capytaine %+.2f%%)\n",
                      c[k].id, c[k].h, c[k].nregion, np, a33, c[k].meem_a, 100 * (a33 / c[k].meem_a - 1),
                      100 * (c[k].cpt_a / c[k].meem_a - 1), b33, c[k].meem_b, 100 * (b33 / c[k].meem_b - 1),
                      100 * (c[k].cpt_b / c[k].meem_b - 1));
        gf_assert_rel(a33, c[k].meem_a, 0.02);
        gf_assert_rel(b33, c[k].meem_b, 0.02);
        ran++;
    }
    assert_int_equal(ran, 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_meem_heave),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
