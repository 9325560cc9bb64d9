#include "solver/io/run_read.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <hdf5.h>

#include "solver/io/h5_util.h"
#include "solver/io/run_layout.h"

/* Read a 1-D or 2-D double dataset; *rows, *cols from its shape (cols 1 for 1-D). */
static int read_dataset(hid_t f, const char *path, const char *name, double **out, long *rows, long *cols,
                        int required, gf_error *err)
{
    *out = NULL;
    if (!gf_h5_exists(f, name))
        return required ? GF_ERROR(err, GF_EPARSE, "%s: no dataset %s (not a gyroflume run.h5?)", path, name) : GF_OK;
    hid_t ds = H5Dopen2(f, name, H5P_DEFAULT);
    if (ds < 0)
        return GF_ERROR(err, GF_EIO, "%s: cannot open %s", path, name);
    hid_t sp = H5Dget_space(ds);
    int rank = H5Sget_simple_extent_ndims(sp);
    hsize_t dims[2] = {0, 1};
    int rc = GF_OK;
    if (rank < 1 || rank > 2) {
        rc = GF_ERROR(err, GF_EPARSE, "%s: %s has rank %d, expected 1 or 2", path, name, rank);
    } else {
        H5Sget_simple_extent_dims(sp, dims, NULL);
        if (rank == 1)
            dims[1] = 1;
        size_t count = (size_t)(dims[0] * dims[1]);
        *out = malloc(sizeof(double) * (count ? count : 1));
        if (*out == NULL)
            rc = GF_ERROR(err, GF_ENOMEM, "%s: no memory for %s (%zu values)", path, name, count);
        else if (count && H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, *out) < 0)
            rc = GF_ERROR(err, GF_EIO, "%s: reading %s failed", path, name);
    }
    H5Sclose(sp);
    H5Dclose(ds);
    if (rc) {
        free(*out);
        *out = NULL;
        return rc;
    }
    *rows = (long)dims[0];
    *cols = (long)dims[1];
    return GF_OK;
}

static int read_all(hid_t f, const char *path, gf_run_data *r, gf_error *err)
{
    long rows, cols, nt;
    int rc = read_dataset(f, path, GF_RUN_TIME, &r->t, &nt, &cols, 1, err);
    if (rc)
        return rc;
    r->nt = (int)nt;
    struct {
        const char *name;
        double **dst;
        long want_cols; /* 0: the number of gyros */
        int required;
    } sets[] = {
        {GF_RUN_MOTIONS, &r->motions, 6, 1},
        {GF_RUN_VELOCITIES, &r->velocities, 6, 1},
        {GF_RUN_ETA, &r->eta, 1, 1},
        {gf_run_gyro_path[GF_TD_ATT_ANGLE], &r->gyro_angle, 0, 0},
        {gf_run_gyro_path[GF_TD_ATT_RATE], &r->gyro_rate, 0, 0},
        {gf_run_gyro_path[GF_TD_ATT_SPIN], &r->gyro_spin, 0, 0},
        {gf_run_gyro_path[GF_TD_ATT_TORQUE], &r->gimbal_torque, 0, 0},
        {gf_run_force_path[GF_RUN_FORCE_GYRO], &r->gyro_moment, 6, 0},
    };
    r->ngyro = -1;
    for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++) {
        rc = read_dataset(f, path, sets[k].name, sets[k].dst, &rows, &cols, sets[k].required, err);
        if (rc)
            return rc;
        if (*sets[k].dst == NULL)
            continue;
        if (rows != nt)
            return GF_ERROR(err, GF_EPARSE, "%s: %s has %ld rows, /time has %ld", path, sets[k].name, rows, nt);
        if (sets[k].want_cols == 0) {
            if (r->ngyro >= 0 && cols != r->ngyro)
                return GF_ERROR(err, GF_EPARSE, "%s: %s has %ld gyros, expected %d", path, sets[k].name, cols,
                                r->ngyro);
            r->ngyro = (int)cols;
        } else if (cols != sets[k].want_cols) {
            return GF_ERROR(err, GF_EPARSE, "%s: %s has %ld columns, expected %ld", path, sets[k].name, cols,
                            sets[k].want_cols);
        }
    }
    if (r->ngyro <= 0) {
        r->ngyro = 0;
        free(r->gyro_angle), free(r->gyro_rate), free(r->gyro_spin), free(r->gimbal_torque);
        r->gyro_angle = r->gyro_rate = r->gyro_spin = r->gimbal_torque = NULL;
    }
    double *dst[GF_RUN_NSUMMARY] = {&r->roll_mean_amplitude_deg, &r->roll_significant_amplitude_deg, &r->roll_rms_deg,
                     &r->precession_max_deg, &r->gimbal_torque_rms, &r->wave_hs_measured, &r->anti_roll_rate};
    int have_summary = gf_h5_exists(f, GF_RUN_SUMMARY);
    for (int k = 0; k < GF_RUN_NSUMMARY; k++)
        *dst[k] = have_summary ? gf_h5_read_attr_double(f, GF_RUN_SUMMARY, gf_run_summary_key[k]) : NAN;
    int have_waves = gf_h5_exists(f, GF_RUN_COMPONENTS);
    r->wave_hs_target = have_waves ? gf_h5_read_attr_double(f, GF_RUN_COMPONENTS, GF_RUN_COMP_HS_TARGET) : NAN;
    r->wave_tp = have_waves ? gf_h5_read_attr_double(f, GF_RUN_COMPONENTS, GF_RUN_COMP_TP) : NAN;
    r->wave_heading = have_waves ? gf_h5_read_attr_double(f, GF_RUN_COMPONENTS, GF_RUN_COMP_HEADING) : NAN;
    char *s = NULL;
    if (have_waves) {
        hid_t g = H5Gopen2(f, GF_RUN_COMPONENTS, H5P_DEFAULT);
        if (g >= 0) {
            s = gf_h5_read_attr_string(g, GF_RUN_COMP_SPECTRUM);
            H5Gclose(g);
        }
    }
    snprintf(r->wave_spectrum, sizeof r->wave_spectrum, "%s", s ? s : "");
    free(s);
    s = gf_h5_read_attr_string(f, GF_RUN_ATTR_CASE_HASH);
    snprintf(r->case_hash, sizeof r->case_hash, "%s", s ? s : "");
    free(s);
    s = gf_h5_read_attr_string(f, GF_RUN_ATTR_RADIATION);
    snprintf(r->radiation, sizeof r->radiation, "%s", s ? s : "");
    free(s);
    r->case_text = gf_h5_read_attr_string(f, GF_RUN_ATTR_CASE_TEXT);
    if (r->case_text == NULL)
        r->case_text = calloc(1, 1);
    return GF_OK;
}

int gf_run_read(const char *path, gf_run_data *r, gf_error *err)
{
    memset(r, 0, sizeof *r);
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    int rc;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        rc = GF_ERROR(err, GF_EIO, "cannot open %s as HDF5 (missing or not an HDF5 file)", path);
    } else {
        rc = read_all(f, path, r, err);
        H5Fclose(f);
    }
    gf_h5_restore(&quiet);
    if (rc)
        gf_run_data_release(r);
    return rc;
}

void gf_run_data_release(gf_run_data *r)
{
    free(r->t), free(r->motions), free(r->velocities), free(r->eta);
    free(r->gyro_angle), free(r->gyro_rate), free(r->gyro_spin), free(r->gimbal_torque);
    free(r->gyro_moment), free(r->case_text);
    memset(r, 0, sizeof *r);
}

int gf_run_gyro_active(const gf_run_data *r)
{
    if (r->gyro_spin == NULL)
        return 0;
    for (long k = 0; k < (long)r->nt * r->ngyro; k++)
        if (fabs(r->gyro_spin[k]) > 0)
            return 1;
    return 0;
}

int gf_h5_file_kind(const char *path)
{
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    int kind = GF_H5_UNREADABLE;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f >= 0) {
        if (gf_h5_exists(f, GF_RUN_TIME) && gf_h5_exists(f, GF_RUN_MOTIONS))
            kind = GF_H5_RUN;
        else if (gf_h5_exists(f, "/simulation_parameters") && gf_h5_exists(f, "/body1/hydro_coeffs"))
            kind = GF_H5_HYDRO;
        else
            kind = GF_H5_UNKNOWN;
        H5Fclose(f);
    }
    gf_h5_restore(&quiet);
    return kind;
}
