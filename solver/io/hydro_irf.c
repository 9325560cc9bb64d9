#include "solver/io/hydro_irf.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "solver/io/h5_util.h"

#define IRF_GROUP "/body1/hydro_coeffs/radiation_damping/impulse_response_fun"

/* Dataset name of path as doubles, with its number of values. */
static int read_all_doubles(hid_t f, const char *path, const char *name, double **out, long *n, gf_error *err)
{
    hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    if (d < 0)
        return GF_ERROR(err, GF_EIO, "%s: cannot open %s", path, name);
    hid_t s = H5Dget_space(d);
    *n = (long)H5Sget_simple_extent_npoints(s);
    H5Sclose(s);
    int rc = GF_OK;
    *out = malloc(sizeof(double) * (size_t)(*n > 0 ? *n : 1));
    if (*out == NULL)
        rc = GF_ERROR(err, GF_ENOMEM, "%s: no memory for %s", path, name);
    else if (*n > 0 && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, *out) < 0)
        rc = GF_ERROR(err, GF_EPARSE, "%s: cannot read %s as numbers", path, name);
    H5Dclose(d);
    return rc;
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

static int scale(const char *path, const gf_hydro *h, gf_hydro_irf *irf, gf_error *err)
{
    /* the diagonal term with the largest K(0) from B */
    int q = -1;
    double best = 0;
    for (int i = 0; i < 6; i++) {
        double k0 = k0_from_damping(h, i);
        if (fabs(k0) > best)
            best = fabs(k0), q = i;
    }
    if (q < 0 || !(h->rho > 0))
        return GF_OK; /* no damping to compare with: taken as written */
    double kfile = irf->K[((long)q * 6 + q) * irf->nt];
    double r = fabs(kfile) / best;
    double as_is = fabs(log(r)), times_rho = fabs(log(r * h->rho));
    if (!(fmin(as_is, times_rho) < log(10.0)))
        return GF_ERROR(err, GF_EPARSE,
                        "%s: K_%d%d(0) = %g matches neither (2/pi) int B dw = %g nor it over rho: unknown scale of "
                        "impulse_response_fun/K",
                        path, q + 1, q + 1, kfile, best);
    if (times_rho < as_is) {
        irf->normalised = 1;
        for (long k = 0; k < 36L * irf->nt; k++)
            irf->K[k] *= h->rho;
    }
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
    if (gf_h5_exists(f, IRF_GROUP "/K") && gf_h5_exists(f, IRF_GROUP "/t")) {
        long nt = 0, nk = 0;
        rc = read_all_doubles(f, path, IRF_GROUP "/t", &irf->t, &nt, err);
        if (rc == GF_OK)
            rc = read_all_doubles(f, path, IRF_GROUP "/K", &irf->K, &nk, err);
        if (rc == GF_OK && (nt < 1 || nk != 36 * nt))
            rc = GF_ERROR(err, GF_EPARSE, "%s: %s/K has %ld values, expected 36 x %ld (t)", path, IRF_GROUP, nk, nt);
        if (rc == GF_OK) {
            irf->nt = (int)nt;
            rc = scale(path, h, irf, err);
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
