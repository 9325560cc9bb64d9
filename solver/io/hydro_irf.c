#include "solver/io/hydro_irf.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "solver/io/h5_util.h"
#include "solver/io/radiation_h5.h"

#define IRF_GROUP "/body1/hydro_coeffs/radiation_damping/impulse_response_fun"
#define DIMENSIONAL_IRF GF_RADIATION_H5_DIMENSIONAL "/impulse_response_fun"

/* Dataset name of path as doubles, with its number of values. */
static int read_all_doubles(hid_t f, const char *path, const char *name, double **out, long *n, gf_error *err)
{
    *n = gf_h5_dataset_size(f, name);
    if (*n < 0)
        return GF_ERROR(err, GF_EIO, "%s: cannot open %s", path, name);
    *out = malloc(sizeof(double) * (size_t)(*n > 0 ? *n : 1));
    if (*out == NULL)
        return GF_ERROR(err, GF_ENOMEM, "%s: no memory for %s", path, name);
    if (*n > 0 && gf_h5_read_doubles(f, name, *out) < 0)
        return GF_ERROR(err, GF_EPARSE, "%s: cannot read %s as numbers", path, name);
    return GF_OK;
}

/* (2/pi) int B_qq dw by the trapezoid rule over the table (dimensional). */
static double k0_from_damping(const gf_hydro *h, int q)
{
    double s = 0;
    for (int f = 1; f < h->nfreq; f++)
        s += 0.5 * (h->damping[gf_hydro_ij(f, q, q)] + h->damping[gf_hydro_ij(f - 1, q, q)]) *
             (h->omega[f] - h->omega[f - 1]);
    return 2.0 / M_PI * s;
}

/* K_qq(0) of the largest diagonal term against (2/pi) int B_qq dw: a K of another scale (or of
 * another body) is off by a factor of the order of rho; the truncation of the table's frequency
 * range changes the integral by a few tens of per cent. */
static int check_scale(const char *path, const gf_hydro *h, const gf_hydro_irf *irf, gf_error *err)
{
    int q = -1;
    double best = 0;
    for (int i = 0; i < 6; i++) {
        double k0 = k0_from_damping(h, i);
        if (fabs(k0) > best)
            best = fabs(k0), q = i;
    }
    if (q < 0)
        return GF_OK; /* no damping to compare with */
    double kfile = irf->K[((long)q * 6 + q) * irf->nt];
    if (!(fabs(log(fabs(kfile) / best)) < log(10.0)))
        return GF_ERROR(err, GF_EPARSE,
                        "%s: impulse_response_fun/K: K_%d%d(0) = %g (dimensional, as the file's normalisation says) "
                        "is not (2/pi) int B dw = %g within a factor 10: K and B do not belong together",
                        path, q + 1, q + 1, kfile, best);
    return GF_OK;
}

int gf_hydro_irf_read(const char *path, const gf_hydro *h, gf_hydro_irf *irf, gf_error *err)
{
    memset(irf, 0, sizeof *irf);
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    int rc = GF_OK;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        gf_h5_restore(&quiet);
        return GF_ERROR(err, GF_EIO, "cannot open %s as HDF5", path);
    }
    /* gyroflume's own files hold the dimensional K beside BEMIO's normalised one; in a BEMIO file
     * K is K / rho when /simulation_parameters/scaled = 0 (WEC-Sim's bodyClass multiplies it by
     * rho) and dimensional when it is 1. */
    const char *group = NULL;
    int normalised = 0;
    if (gf_h5_exists(f, DIMENSIONAL_IRF "/K") && gf_h5_exists(f, DIMENSIONAL_IRF "/t")) {
        group = DIMENSIONAL_IRF;
    } else if (gf_h5_exists(f, IRF_GROUP "/K") && gf_h5_exists(f, IRF_GROUP "/t")) {
        group = IRF_GROUP;
        double *scaled = NULL;
        long ns = 0;
        if (!gf_h5_exists(f, "/simulation_parameters/scaled"))
            rc = GF_ERROR(err, GF_EPARSE, "%s: no /simulation_parameters/scaled: the scale of K is unknown", path);
        else
            rc = read_all_doubles(f, path, "/simulation_parameters/scaled", &scaled, &ns, err);
        if (rc == GF_OK && (ns != 1 || (scaled[0] != 0 && scaled[0] != 1)))
            rc = GF_ERROR(err, GF_EPARSE, "%s: /simulation_parameters/scaled is not 0 or 1", path);
        if (rc == GF_OK)
            normalised = scaled[0] == 0;
        free(scaled);
    }
    if (group && rc == GF_OK) {
        char name[160];
        long nt = 0, nk = 0;
        snprintf(name, sizeof name, "%s/t", group);
        rc = read_all_doubles(f, path, name, &irf->t, &nt, err);
        snprintf(name, sizeof name, "%s/K", group);
        if (rc == GF_OK)
            rc = read_all_doubles(f, path, name, &irf->K, &nk, err);
        if (rc == GF_OK && (nt < 1 || nk != 36 * nt))
            rc = GF_ERROR(err, GF_EPARSE, "%s: %s has %ld values, expected 36 x %ld (t)", path, name, nk, nt);
        if (rc == GF_OK) {
            irf->nt = (int)nt;
            irf->normalised = normalised;
            for (long k = 0; normalised && k < 36L * nt; k++)
                irf->K[k] *= h->rho;
            rc = check_scale(path, h, irf, err);
        }
    }
    H5Fclose(f);
    gf_h5_restore(&quiet);
    if (rc)
        gf_hydro_irf_release(irf);
    return rc;
}

void gf_hydro_irf_release(gf_hydro_irf *irf)
{
    free(irf->t);
    free(irf->K);
    memset(irf, 0, sizeof *irf);
}
