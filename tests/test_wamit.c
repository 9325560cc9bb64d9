/* WAMIT result files both ways (solver/io/wamit.h), on WAMIT v7.2's own files of the truncated
 * cylinder in 3 m of water (tests/reference/wamit_v72_cylinder_h3m_wecsim): the reader gives
 * WAMIT's numbers dimensionalised (A = rho Abar, B = rho w Bbar, X = rho g Xbar, C = rho g Cbar,
 * ULEN = 1) and the .out's gravity, depth, volume and centre of buoyancy; the writer gives back
 * WAMIT's .1 and .hst line for line and the .3, .3fk, .3sc in WAMIT's columns (|X| and the
 * phase recomputed from the printed Re, Im may differ in the seventh digit); writer -> reader
 * keeps every value to the printed digits; bad files are refused with file and line. */
#include "tests/support/test_support.h"

#include <complex.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "solver/io/wamit.h"

#define REF "tests/reference/wamit_v72_cylinder_h3m_wecsim/"
#define RHO 1000.0
#define G 9.81

/* A folder with WAMIT's cyl.1/.3/.3fk/.3sc/.hst and the first 600 lines of its cyl.out. */
static const char *reference_set(void)
{
    static char dir[512];
    snprintf(dir, sizeof dir, "%s", gf_test_tmpdir());
    const char *ext[6] = {"1", "3", "3fk", "3sc", "hst", "out"};
    for (int k = 0; k < 6; k++) {
        char src[600], dst[600];
        snprintf(src, sizeof src, "%s", gf_test_path(k < 5 ? REF "cyl.x" : REF "cyl.out_header_lines1-600.txt"));
        if (k < 5)
            snprintf(strrchr(src, '.') + 1, 8, "%s", ext[k]);
        snprintf(dst, sizeof dst, "%s/cyl.%s", dir, ext[k]);
        if (symlink(src, dst) != 0)
            return NULL;
    }
    return dir;
}

static gf_wamit_defaults defaults(void)
{
    gf_wamit_defaults d = {.rho = RHO, .g = 1.0, .depth = 100.0, .cg = {0, 0, -0.1}, .inertia = {1, 2, 3}};
    return d;
}

static int omega_index(const gf_hydro *h, double per)
{
    for (int f = 0; f < h->nfreq; f++)
        if (fabs(2 * M_PI / h->omega[f] - per) <= 1e-6 * per)
            return f;
    return -1;
}

static void test_read_reference(void **state)
{
    (void)state;
    const char *dir = reference_set();
    assert_non_null(dir);
    char path[600];
    snprintf(path, sizeof path, "%s/cyl.out", dir);
    assert_true(gf_wamit_is_result(path));
    gf_wamit_defaults d = defaults();
    gf_hydro *h = NULL;
    gf_error err = {0};
    if (gf_hydro_read_wamit(path, &d, &h, &err))
        fail_msg("%s", err.message);
    /* the .out: g 9.81 (not the default 1), depth 3, V 0.241761 (median), Zb -0.315 */
    assert_int_equal(h->nfreq, 525);
    assert_int_equal(h->nheading, 1);
    assert_true(h->has_limits);
    gf_assert_close(h->g, G, 0);
    gf_assert_close(h->depth, 3.0, 0);
    gf_assert_close(h->volume, 0.241761, 0);
    gf_assert_close(h->cb[2], -0.315, 0);
    gf_assert_close(h->cg[2], 0.0, 0);                   /* the .out's CG, not the default */
    gf_assert_rel(h->mass[0], RHO * 0.241761, 1e-15);     /* rho V */
    gf_assert_close(h->mass[3 * 7], 1.0, 1e-12); /* no radii in the .out: I_cg from the defaults */
    for (int f = 1; f < h->nfreq; f++)
        assert_true(h->omega[f] > h->omega[f - 1]);
    /* every number of WAMIT's files, dimensionalised */
    FILE *f = fopen(gf_test_path(REF "cyl.1"), "r");
    char line[256];
    int n = 0;
    while (fgets(line, sizeof line, f)) {
        double per, a, b;
        int i, j, k = sscanf(line, "%lf %d %d %lf %lf", &per, &i, &j, &a, &b);
        if (k < 4)
            continue;
        n++;
        if (per == -1.0)
            gf_assert_rel(h->added_mass_zero[(i - 1) * 6 + j - 1], RHO * a, 1e-14);
        else if (per == 0.0)
            gf_assert_rel(h->added_mass_inf[(i - 1) * 6 + j - 1], RHO * a, 1e-14);
        else {
            int q = omega_index(h, per);
            assert_true(q >= 0);
            gf_assert_rel(h->added_mass[gf_hydro_ij(q, i - 1, j - 1)], RHO * a, 1e-14);
            gf_assert_rel(h->damping[gf_hydro_ij(q, i - 1, j - 1)], RHO * h->omega[q] * b, 1e-14);
        }
    }
    fclose(f);
    assert_int_equal(n, 36 * 527);
    const char *x3[3] = {REF "cyl.3", REF "cyl.3fk", REF "cyl.3sc"};
    const double complex *xs[3] = {h->excitation, h->froude_krylov, h->scattering};
    for (int s = 0; s < 3; s++) {
        f = fopen(gf_test_path(x3[s]), "r");
        n = 0;
        while (fgets(line, sizeof line, f)) {
            double per, beta, mod, pha, re, im;
            int i;
            if (sscanf(line, "%lf %lf %d %lf %lf %lf %lf", &per, &beta, &i, &mod, &pha, &re, &im) != 7)
                continue;
            int q = omega_index(h, per);
            if (s > 0) /* six digits of PER in .3fk/.3sc */
                for (int k = 0; k < h->nfreq; k++)
                    if (fabs(2 * M_PI / h->omega[k] - per) <= 1e-5 * per)
                        q = k;
            assert_true(q >= 0);
            double complex x = xs[s][gf_hydro_fhm(h, q, 0, i - 1)];
            gf_assert_rel(creal(x), RHO * G * re, 1e-14);
            gf_assert_rel(cimag(x), RHO * G * im, 1e-14);
            n++;
        }
        fclose(f);
        assert_int_equal(n, 6 * 525);
    }
    f = fopen(gf_test_path(REF "cyl.hst"), "r");
    while (fgets(line, sizeof line, f)) {
        int i, j;
        double c;
        if (sscanf(line, "%d %d %lf", &i, &j, &c) == 3)
            gf_assert_rel(h->restoring[(i - 1) * 6 + j - 1], RHO * G * c, 1e-14);
    }
    fclose(f);
    gf_assert_rel(h->restoring[14], RHO * G * M_PI * 0.35 * 0.35, 0.003); /* rho g A_wp */
    gf_hydro_free(&h);
}

/* The lines of a file from line `skip` on. */
static char **read_lines(const char *path, int skip, int *n)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return NULL;
    char **v = NULL, line[512];
    int cap = 0, ln = 0;
    *n = 0;
    while (fgets(line, sizeof line, f)) {
        if (ln++ < skip)
            continue;
        if (*n == cap) {
            cap = cap ? 2 * cap : 1024;
            v = realloc(v, sizeof *v * (size_t)cap);
        }
        v[(*n)++] = strdup(line);
    }
    fclose(f);
    return v;
}

static void free_lines(char **v, int n)
{
    for (int k = 0; k < n; k++)
        free(v[k]);
    free(v);
}

static void test_write_layout(void **state)
{
    (void)state;
    const char *dir = reference_set();
    assert_non_null(dir);
    char path[600], prefix[600];
    snprintf(path, sizeof path, "%s/cyl", dir); /* the prefix form */
    assert_true(gf_wamit_is_result(path));
    gf_wamit_defaults d = defaults();
    memset(d.inertia, 0, sizeof d.inertia); /* WAMIT's zero radii of gyration come back */
    gf_hydro *h = NULL;
    gf_error err = {0};
    assert_int_equal(gf_hydro_read_wamit(path, &d, &h, &err), GF_OK);
    snprintf(prefix, sizeof prefix, "%s/ours", dir);
    if (gf_hydro_write_wamit(prefix, h, &err))
        fail_msg("%s", err.message);
    /* .1 and .hst: WAMIT's lines exactly (WAMIT's own files carry a title line, ours not) */
    const char *same[2] = {"1", "hst"};
    for (int s = 0; s < 2; s++) {
        int na, nb;
        char pa[600], pb[600];
        snprintf(pa, sizeof pa, "%s/cyl.%s", dir, same[s]);
        snprintf(pb, sizeof pb, "%s.%s", prefix, same[s]);
        char **a = read_lines(pa, 1, &na), **b = read_lines(pb, 0, &nb);
        assert_int_equal(na, nb);
        for (int k = 0; k < na; k++)
            if (strcmp(a[k], b[k]) != 0)
                fail_msg("%s line %d: WAMIT '%s', ours '%s'", same[s], k + 1, a[k], b[k]);
        free_lines(a, na);
        free_lines(b, nb);
    }
    /* .3, .3fk, .3sc: same lines in the same columns; PER, BETA, I, Re, Im as WAMIT printed
     * them; |X| and phase from those Re, Im to the printed digits */
    const char *ex[3] = {"3", "3fk", "3sc"};
    for (int s = 0; s < 3; s++) {
        int na, nb;
        char pa[600], pb[600];
        snprintf(pa, sizeof pa, "%s/cyl.%s", dir, ex[s]);
        snprintf(pb, sizeof pb, "%s.%s", prefix, ex[s]);
        char **a = read_lines(pa, 1, &na), **b = read_lines(pb, s ? 1 : 0, &nb);
        assert_int_equal(na, nb);
        for (int k = 0; k < na; k++) {
            assert_int_equal(strlen(a[k]), strlen(b[k]));
            assert_int_equal(strlen(a[k]), 91);
            /* .3fk/.3sc: WAMIT rounds its single-precision period to six digits, ours the
             * double one: the two may differ in the sixth digit (6.28318 for 2 pi) */
            int from = s ? 14 : 0;
            if (strncmp(a[k] + from, b[k] + from, 34 - from) != 0 || strcmp(a[k] + 62, b[k] + 62) != 0)
                fail_msg("%s line %d: WAMIT '%s', ours '%s'", ex[s], k + 1, a[k], b[k]);
            if (s) {
                assert_true(a[k][2] == '0' && b[k][2] == '0' && a[k][3] == '.' && b[k][3] == '.');
                double pa = strtod(a[k], NULL); /* one unit in the sixth digit */
                gf_assert_close(strtod(b[k], NULL), pa, 1.01 * pow(10, floor(log10(pa)) + 1 - 6));
            }
            double re, im, mod;
            assert_int_equal(sscanf(b[k] + 34, "%lf", &mod), 1);
            assert_int_equal(sscanf(b[k] + 62, "%lf %lf", &re, &im), 2);
            gf_assert_rel(mod, cabs(re + I * im), 6e-7);
        }
        free_lines(a, na);
        free_lines(b, nb);
    }
    /* the .out: WAMIT's header lines that readWAMIT parses, as WAMIT wrote them */
    int na, nb;
    char pa[600], pb[600];
    snprintf(pa, sizeof pa, "%s/cyl.out", dir);
    snprintf(pb, sizeof pb, "%s.out", prefix);
    char **a = read_lines(pa, 0, &na), **b = read_lines(pb, 0, &nb);
    const char *keys[] = {"Gravity:", "Water depth:", "XBODY =", "Center of Buoyancy", "C(3,3)", "C(4,4)", "C(5,5)",
                          "Center of Gravity", "Radii of gyration", NULL};
    for (int q = 0; keys[q]; q++) {
        const char *la = NULL, *lb = NULL;
        for (int k = 0; k < na && !la; k++)
            la = strstr(a[k], keys[q]) ? a[k] : NULL;
        for (int k = 0; k < nb && !lb; k++)
            lb = strstr(b[k], keys[q]) ? b[k] : NULL;
        assert_non_null(la);
        assert_non_null(lb);
        /* WAMIT pads some lines with blanks to 65 or 74 columns */
        size_t ma = strlen(la), mb = strlen(lb);
        while (ma > 0 && (la[ma - 1] == ' ' || la[ma - 1] == '\n'))
            ma--;
        while (mb > 0 && (lb[mb - 1] == ' ' || lb[mb - 1] == '\n'))
            mb--;
        if (ma != mb || strncmp(la, lb, ma) != 0)
            fail_msg(".out '%s': WAMIT '%s', ours '%s'", keys[q], la, lb);
    }
    int periods = 0;
    for (int k = 0; k < nb; k++)
        periods += strstr(b[k], "Wave period (sec) =") != NULL;
    assert_int_equal(periods, 525);
    free_lines(a, na);
    free_lines(b, nb);
    /* writer -> reader: the .out of ours gives the same body and the values to printed digits */
    gf_hydro *h2 = NULL;
    snprintf(path, sizeof path, "%s.out", prefix);
    if (gf_hydro_read_wamit(path, &d, &h2, &err))
        fail_msg("%s", err.message);
    assert_int_equal(h2->nfreq, h->nfreq);
    gf_assert_close(h2->g, h->g, 0);
    gf_assert_close(h2->depth, h->depth, 0);
    assert_true(gf_max_rel_diff(h2->added_mass, h->added_mass, 36 * h->nfreq) < 1e-12);
    assert_true(gf_max_rel_diff(h2->damping, h->damping, 36 * h->nfreq) < 1e-12);
    assert_true(gf_max_rel_diff(h2->restoring, h->restoring, 36) < 1e-12);
    assert_true(gf_max_rel_diff((double *)h2->excitation, (double *)h->excitation, 12 * h->nfreq) < 1e-12);
    gf_hydro_free(&h2);
    gf_hydro_free(&h);
}

/* A made-up body off the origin with every entry non-zero: written and read back, every
 * value agrees to the seven printed digits, mass and CG come back from the .out. */
static void test_roundtrip_synthetic(void **state)
{
    (void)state;
    gf_error err = {0};
    gf_hydro *h = gf_hydro_alloc(4, 3, &err);
    h->rho = 1025.0;
    h->g = 9.80665;
    h->depth = INFINITY;
    double om[4] = {0.3, 0.71, 1.2, 2.5}, hd[3] = {0, 45, 180};
    memcpy(h->omega, om, sizeof om);
    memcpy(h->heading, hd, sizeof hd);
    h->ref[0] = 1.5;
    h->ref[2] = -0.25;
    h->cg[0] = 1.5;
    h->cg[2] = -0.75;
    h->volume = 12.5;
    double m = h->rho * h->volume, r[3] = {0, 0, -0.5};
    double Icg[3] = {m * 4.0, m * 9.0, m * 9.0};
    for (int k = 0; k < 3; k++)
        h->mass[k * 7] = m;
    h->mass[0 * 6 + 4] = m * r[2];
    h->mass[1 * 6 + 3] = -m * r[2];
    h->mass[4 * 6 + 0] = m * r[2];
    h->mass[3 * 6 + 1] = -m * r[2];
    for (int k = 0; k < 3; k++)
        h->mass[(3 + k) * 7] = Icg[k] + m * (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] - r[k] * r[k]);
    h->has_limits = 1;
    unsigned s = 12345;
    for (int k = 0; k < 36; k++) {
        s = s * 1103515245u + 12345u;
        h->added_mass_zero[k] = 1e3 * ((s >> 8) % 1000 + 1);
        h->added_mass_inf[k] = 0.7 * h->added_mass_zero[k];
        h->restoring[k] = 10.0 * h->added_mass_zero[k];
        for (int f = 0; f < 4; f++) {
            h->added_mass[f * 36 + k] = h->added_mass_zero[k] * (1 + 0.1 * f);
            h->damping[f * 36 + k] = h->added_mass_zero[k] * 0.3 * (f + 1) * (k % 2 ? -1 : 1);
        }
    }
    for (int k = 0; k < 4 * 3 * 6; k++) {
        h->froude_krylov[k] = (1e4 + 37 * k) * cexp(I * 0.1 * k);
        h->scattering[k] = (2e3 + 11 * k) * cexp(-I * 0.07 * k);
        h->excitation[k] = h->froude_krylov[k] + h->scattering[k];
    }
    char prefix[600];
    snprintf(prefix, sizeof prefix, "%s/syn", gf_test_tmpdir());
    if (gf_hydro_write_wamit(prefix, h, &err))
        fail_msg("%s", err.message);
    gf_wamit_defaults d = {.rho = 1025.0, .g = 1.0, .depth = 1.0};
    gf_hydro *b = NULL;
    char path[640];
    snprintf(path, sizeof path, "%s.out", prefix);
    if (gf_hydro_read_wamit(path, &d, &b, &err))
        fail_msg("%s", err.message);
    assert_int_equal(b->nfreq, 4);
    assert_int_equal(b->nheading, 3);
    gf_assert_close(b->g, 9.80665, 0);
    assert_true(isinf(b->depth));
    for (int k = 0; k < 3; k++) {
        gf_assert_close(b->heading[k], hd[k], 0);
        gf_assert_close(b->ref[k], h->ref[k], 1e-12);
        gf_assert_close(b->cg[k], h->cg[k], 1e-12);
    }
    for (int f = 0; f < 4; f++)
        gf_assert_rel(b->omega[f], om[f], 1e-6);
    double tol = 6e-7; /* 7 significant digits */
    for (int k = 0; k < 36; k++) {
        gf_assert_rel(b->added_mass_zero[k], h->added_mass_zero[k], tol);
        gf_assert_rel(b->added_mass_inf[k], h->added_mass_inf[k], tol);
        gf_assert_rel(b->restoring[k], h->restoring[k], tol);
        for (int f = 0; f < 4; f++) {
            gf_assert_rel(b->added_mass[f * 36 + k], h->added_mass[f * 36 + k], tol);
            gf_assert_rel(b->damping[f * 36 + k], h->damping[f * 36 + k], 2 * tol); /* PER has 7 digits too */
        }
    }
    for (int k = 0; k < 4 * 3 * 6; k++) {
        gf_assert_close(cabs(b->excitation[k] - h->excitation[k]), 0, tol * cabs(h->excitation[k]) * 1.5);
        gf_assert_close(cabs(b->froude_krylov[k] - h->froude_krylov[k]), 0, tol * cabs(h->froude_krylov[k]) * 1.5);
        gf_assert_close(cabs(b->scattering[k] - h->scattering[k]), 0, tol * cabs(h->scattering[k]) * 1.5);
    }
    /* mass rho V and the radii of gyration of the .out (six decimals) give the inertia */
    gf_assert_rel(b->mass[0], m, 1e-6);
    for (int k = 3; k < 6; k++)
        gf_assert_rel(b->mass[k * 7], h->mass[k * 7], 2e-6);
    gf_assert_rel(b->mass[0 * 6 + 4], h->mass[0 * 6 + 4], 1e-6);
    gf_hydro_free(&b);
    gf_hydro_free(&h);
}

static void write_text(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void test_bad_input(void **state)
{
    (void)state;
    const char *dir = gf_test_tmpdir();
    char p[600], q[600];
    gf_wamit_defaults d = defaults();
    d.mass = 1.0;
    gf_hydro *h = NULL;
    gf_error err = {0};
#define RESET() memset(&err, 0, sizeof err)
    /* a line that is not numbers: file and line named */
    snprintf(p, sizeof p, "%s/bad.1", dir);
    write_text(p, "  1.0  1  1  2.0  3.0\n  1.0  1  2  oops  3.0\n");
    snprintf(q, sizeof q, "%s/bad.3", dir);
    write_text(q, "  1.0  0.0  1  1.0  0.0  1.0  0.0\n");
    assert_int_equal(gf_hydro_read_wamit(p, &d, &h, &err), GF_EPARSE);
    assert_non_null(strstr(err.message, "bad.1:2"));
    assert_null(h);
    /* a missing .3 */
    RESET();
    snprintf(p, sizeof p, "%s/lone.1", dir);
    write_text(p, "  1.0  1  1  2.0  3.0\n");
    assert_int_equal(gf_hydro_read_wamit(p, &d, &h, &err), GF_EIO);
    if (!strstr(err.message, "lone.3"))
        fail_msg("%s", err.message);
    /* a row of the wrong width */
    RESET();
    snprintf(p, sizeof p, "%s/wide.1", dir);
    write_text(p, "  1.0  1  1  2.0  3.0  4.0\n");
    snprintf(q, sizeof q, "%s/wide.3", dir);
    write_text(q, "  1.0  0.0  1  1.0  0.0  1.0  0.0\n");
    assert_int_equal(gf_hydro_read_wamit(p, &d, &h, &err), GF_EPARSE);
    assert_non_null(strstr(err.message, "wide.1:1"));
    /* an excitation period the .1 does not have */
    RESET();
    snprintf(p, sizeof p, "%s/per.1", dir);
    write_text(p, "  1.0  1  1  2.0  3.0\n");
    snprintf(q, sizeof q, "%s/per.3", dir);
    write_text(q, "  2.0  0.0  1  1.0  0.0  1.0  0.0\n");
    assert_int_equal(gf_hydro_read_wamit(p, &d, &h, &err), GF_EPARSE);
    /* two bodies */
    RESET();
    snprintf(q, sizeof q, "%s/two.3", dir);
    write_text(q, "  1.0  0.0  1  1.0  0.0  1.0  0.0\n");
    snprintf(q, sizeof q, "%s/two.1", dir);
    write_text(q, "  1.0  1  1  2.0  3.0\n");
    snprintf(p, sizeof p, "%s/two.out", dir);
    write_text(p, " XBODY =    0.0000 YBODY =    0.0000 ZBODY =    0.0000 PHIBODY =   0.0\n"
                  " XBODY =    5.0000 YBODY =    0.0000 ZBODY =    0.0000 PHIBODY =   0.0\n");
    assert_int_equal(gf_hydro_read_wamit(p, &d, &h, &err), GF_EUNSUPPORTED);
    /* the writer leaves nothing behind when it cannot write */
    RESET();
    gf_hydro *w = gf_hydro_alloc(1, 1, &err);
    w->omega[0] = 1.0;
    snprintf(p, sizeof p, "%s/no/such/dir/x", dir);
    assert_int_equal(gf_hydro_write_wamit(p, w, &err), GF_EIO);
    RESET();
    snprintf(p, sizeof p, "%s/ok", dir);
    w->omega[0] = 0.0;
    assert_int_equal(gf_hydro_write_wamit(p, w, &err), GF_EINVAL);
    snprintf(p, sizeof p, "%s/ok.1", dir);
    assert_int_equal(access(p, F_OK), -1);
    gf_hydro_free(&w);
    /* a hydro.h5 is not a WAMIT set */
    assert_false(gf_wamit_is_result(gf_test_path("tests/reference/wamit_v72_cylinder_h3m_wecsim/cyl.gdf")));
    assert_false(gf_wamit_is_result("x.h5"));
    assert_true(gf_wamit_is_result("x.out"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_read_reference),
        cmocka_unit_test(test_write_layout),
        cmocka_unit_test(test_roundtrip_synthetic),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
