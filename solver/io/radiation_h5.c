/* Writer of the radiation memory into hydro.h5 (see solver/io/radiation_h5.h). */
#include "solver/io/radiation_h5.h"

#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "solver/io/h5_util.h"

/* A double dataset with its units and description, replacing one of the same name. */
static int write_dataset(hid_t loc, const char *name, int rank, const hsize_t *dims, const double *data,
                         const char *units, const char *desc)
{
    if (H5Lexists(loc, name, H5P_DEFAULT) > 0)
        H5Ldelete(loc, name, H5P_DEFAULT);
    return gf_h5_write_dataset(loc, name, H5T_NATIVE_DOUBLE, rank, dims, data, H5P_DEFAULT, units, desc) ? -1 : 0;
}

static hid_t open_or_create_group(hid_t loc, const char *path)
{
    /* Create intermediate groups as needed. */
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    hid_t g;
    if (H5Lexists(loc, path, H5P_DEFAULT) > 0)
        g = H5Gopen2(loc, path, H5P_DEFAULT);
    else
        g = H5Gcreate2(loc, path, lcpl, H5P_DEFAULT, H5P_DEFAULT);
    H5Pclose(lcpl);
    return g;
}

int gf_radiation_write_h5(const char *path, const gf_hydro *h, const gf_retardation *r,
                          const gf_radiation_ss *ss, gf_error *err)
{
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    int rc = GF_OK;
    hid_t file = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    if (file < 0) {
        rc = GF_ERROR(err, GF_EIO, "cannot open hydro file %s for writing the radiation memory", path);
        goto out;
    }
    const char *base = "/body1/hydro_coeffs/radiation_damping";
    if (r) {
        char p[256];
        snprintf(p, sizeof p, "%s/impulse_response_fun", base);
        hid_t g = open_or_create_group(file, p);
        double *K = malloc(sizeof(double) * 36 * (size_t)r->nt), *t = malloc(sizeof(double) * (size_t)r->nt);
        if (g < 0 || !K || !t) {
            free(K);
            free(t);
            if (g >= 0)
                H5Gclose(g);
            rc = GF_ERROR(err, GF_EIO, "cannot create %s in %s", p, path);
            goto close;
        }
        for (int it = 0; it < r->nt; it++) {
            t[it] = it * r->dt;
            for (int q = 0; q < 36; q++)
                K[(long)q * r->nt + it] = r->K[(long)it * 36 + q];
        }
        hsize_t dk[3] = {6, 6, (hsize_t)r->nt}, dt[1] = {(hsize_t)r->nt}, dw[1] = {(hsize_t)h->nfreq};
        int bad = write_dataset(g, "K", 3, dk, K, "N/m/s, N/rad/s, N m/m/s, N m/rad/s",
                                "retardation functions K(t) = (2/pi) int B(w) cos(w t) dw, [6][6][Nt]");
        bad |= write_dataset(g, "t", 1, dt, t, "s", "time of the retardation samples");
        bad |= write_dataset(g, "w", 1, dw, h->omega, "rad/s", "frequencies of the B(w) used");
        free(K);
        free(t);
        H5Gclose(g);
        if (bad) {
            rc = GF_ERROR(err, GF_EIO, "cannot write impulse_response_fun into %s", path);
            goto close;
        }
    }
    if (ss) {
        char p[256];
        snprintf(p, sizeof p, "%s/state_space", base);
        hid_t g = open_or_create_group(file, p);
        int n = 1;
        for (int q = 0; q < 36; q++)
            n = ss->order[q] > n ? ss->order[q] : n;
        double *A = calloc((size_t)36 * n * n, sizeof(double)), *B = calloc((size_t)36 * n, sizeof(double));
        double *C = calloc((size_t)36 * n, sizeof(double)), D[36] = {0}, it[36], r2t[36];
        if (g < 0 || !A || !B || !C) {
            free(A);
            free(B);
            free(C);
            if (g >= 0)
                H5Gclose(g);
            rc = GF_ERROR(err, GF_EIO, "cannot create %s in %s", p, path);
            goto close;
        }
        for (int q = 0; q < 36; q++) {
            int o = ss->order[q];
            it[q] = o;
            r2t[q] = 1.0 - ss->fit_error[q] * ss->fit_error[q];
            for (int a = 0; a < o; a++) {
                B[(long)q * n + a] = ss->B[ss->offset[q] + a];
                C[(long)q * n + a] = ss->C[ss->offset[q] + a];
                for (int b = 0; b < o; b++)
                    A[((long)q * n + a) * n + b] = ss->A[ss->a_offset[q] + a * o + b];
            }
        }
        const char *sub[4] = {"A", "B", "C", "D"};
        int bad = 0;
        for (int s = 0; s < 4; s++) {
            hid_t gs = open_or_create_group(g, sub[s]);
            hsize_t d4[4] = {6, 6, (hsize_t)n, (hsize_t)n};
            if (s == 1)
                d4[3] = 1;
            if (s == 2) {
                d4[2] = 1;
                d4[3] = (hsize_t)n;
            }
            const double *data = s == 0 ? A : s == 1 ? B : s == 2 ? C : D;
            bad |= write_dataset(gs, "all", s == 3 ? 2 : 4, d4, data, "SI",
                                 "radiation state space per mode pair (BEMIO layout), zero padded to max order");
            H5Gclose(gs);
        }
        hsize_t d2[2] = {6, 6};
        bad |= write_dataset(g, "it", 2, d2, it, "", "state-space order of each mode pair");
        bad |= write_dataset(g, "r2t", 2, d2, r2t, "", "1 - (relative RMS fit error)^2 of each pair");
        free(A);
        free(B);
        free(C);
        H5Gclose(g);
        if (bad) {
            rc = GF_ERROR(err, GF_EIO, "cannot write state_space into %s", path);
            goto close;
        }
    }
close:
    if (H5Fclose(file) < 0 && rc == GF_OK)
        rc = GF_ERROR(err, GF_EIO, "closing %s failed", path);
out:
    gf_h5_restore(&quiet);
    return rc;
}
