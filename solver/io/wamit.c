/* WAMIT text files of a gf_hydro. See solver/io/wamit.h. */
#include "solver/io/wamit.h"

#include <complex.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "solver/base/version.h"

static int write_wamit_3(const char *path, const gf_hydro *h, const double complex *x, gf_error *err)
{
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f)
        return GF_ERROR(err, GF_EIO, "%s: cannot create: %s", path, strerror(errno));
    fprintf(f, " WAMIT-format excitation (gyroflume %s): PER BETA I |X| phase(deg) Re Im, X/(rho g A L^m), L = 1\n",
            gf_version());
    for (int fr = h->nfreq - 1; fr >= 0; fr--) /* WAMIT lists periods in the order given; we go by period */
        for (int b = 0; b < h->nheading; b++)
            for (int i = 0; i < 6; i++) {
                double complex v = x[gf_hydro_fhm(h, fr, b, i)] / (h->rho * h->g);
                fprintf(f, " %13.6E %13.6E %5d %13.6E %13.6E %13.6E %13.6E\n", 2 * M_PI / h->omega[fr], h->heading[b],
                        i + 1, cabs(v), carg(v) * 180 / M_PI, creal(v), cimag(v));
            }
    int bad = ferror(f);
    if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
        remove(tmp);
        return GF_ERROR(err, GF_EIO, "%s: cannot write", path);
    }
    return GF_OK;
}

int gf_hydro_write_wamit(const char *prefix, const gf_hydro *hydro, gf_error *err)
{
    gf_error local = {0};
    if (!err)
        err = &local;
    const gf_hydro *h = hydro;
    if (!prefix || !h)
        return GF_ERROR(err, GF_EINVAL, "gf_hydro_write_wamit: need a prefix and a hydro");
    if (strlen(prefix) > 4000)
        return GF_ERROR(err, GF_EINVAL, "WAMIT prefix too long");
    char path[4096], tmp[4200];
    /* .1: added mass and damping. With L = 1: Abar = A/rho, Bbar = B/(rho w). */
    snprintf(path, sizeof path, "%s.1", prefix);
    snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f)
        return GF_ERROR(err, GF_EIO, "%s: cannot create: %s", path, strerror(errno));
    fprintf(f, " WAMIT-format added mass and damping (gyroflume %s): PER I J A/(rho L^k) B/(rho w L^k), L = 1\n",
            gf_version());
    if (h->has_limits) {
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++)
                fprintf(f, " %13.6E %5d %5d %13.6E\n", -1.0, i + 1, j + 1, h->added_mass_zero[i * 6 + j] / h->rho);
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++)
                fprintf(f, " %13.6E %5d %5d %13.6E\n", 0.0, i + 1, j + 1, h->added_mass_inf[i * 6 + j] / h->rho);
    }
    for (int fr = h->nfreq - 1; fr >= 0; fr--)
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++)
                fprintf(f, " %13.6E %5d %5d %13.6E %13.6E\n", 2 * M_PI / h->omega[fr], i + 1, j + 1,
                        h->added_mass[gf_hydro_ij(fr, i, j)] / h->rho,
                        h->damping[gf_hydro_ij(fr, i, j)] / (h->rho * h->omega[fr]));
    int bad = ferror(f);
    if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
        remove(tmp);
        return GF_ERROR(err, GF_EIO, "%s: cannot write", path);
    }
    const char *ext[3] = {"3", "3fk", "3sc"};
    const double complex *src[3] = {h->excitation, h->froude_krylov, h->scattering};
    for (int k = 0; k < 3; k++) {
        snprintf(path, sizeof path, "%s.%s", prefix, ext[k]);
        int rc = write_wamit_3(path, h, src[k], err);
        if (rc)
            return rc;
    }
    /* .hst: Cbar = C/(rho g L^k) */
    snprintf(path, sizeof path, "%s.hst", prefix);
    snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
    f = fopen(tmp, "w");
    if (!f)
        return GF_ERROR(err, GF_EIO, "%s: cannot create: %s", path, strerror(errno));
    fprintf(f, " WAMIT-format hydrostatic restoring (gyroflume %s): I J C/(rho g L^k), L = 1\n", gf_version());
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            fprintf(f, " %5d %5d %13.6E\n", i + 1, j + 1, h->restoring[i * 6 + j] / (h->rho * h->g));
    bad = ferror(f);
    if (fclose(f) != 0 || bad || rename(tmp, path) != 0) {
        remove(tmp);
        return GF_ERROR(err, GF_EIO, "%s: cannot write", path);
    }
    return GF_OK;
}
