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
        else if (gf_h5_exists(f, "/w") && gf_h5_exists(f, "/wave_dir") && gf_h5_exists(f, "/class") &&
                 gf_h5_exists(f, "/provenance/hydro_sha256"))
            kind = GF_H5_FIELD;
        else
            kind = GF_H5_UNKNOWN;
        H5Fclose(f);
    }
    gf_h5_restore(&quiet);
    return kind;
}

void gf_run_field_release(gf_run_field *f)
{
    free(f->x);
    free(f->y);
    free(f->time);
    free(f->vertex);
    free(f->panel);
    memset(f, 0, sizeof *f);
}

/* The length of the 1-D dataset name, or -1. */
static long field_length(hid_t f, const char *name)
{
    return gf_h5_exists(f, name) ? gf_h5_dataset_size(f, name) : -1;
}

int gf_run_field_read(const char *path, gf_run_field *fd, gf_error *err)
{
    memset(fd, 0, sizeof *fd);
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    int rc = GF_OK;
    if (f < 0) {
        gf_h5_restore(&quiet);
        return GF_ERROR(err, GF_EIO, "%s: cannot open as HDF5", path);
    }
    long nx = field_length(f, GF_RUN_FIELD_X), ny = field_length(f, GF_RUN_FIELD_Y), nt = field_length(f, GF_RUN_FIELD_TIME);
    if (nx < 1 || ny < 1 || nt < 1 || field_length(f, GF_RUN_FIELD_ELEVATION) != nx * ny * nt) {
        rc = GF_ERROR(err, GF_EPARSE, "%s: no free-surface field (%s with x, y, time and elevation[time][y][x]; "
                                      "sim.field_every > 0 writes it)", path, GF_RUN_FIELD);
        goto out;
    }
    fd->nx = (int)nx, fd->ny = (int)ny, fd->nframe = (int)nt;
    fd->x = gf_malloc((size_t)nx, sizeof(double), err);
    fd->y = gf_malloc((size_t)ny, sizeof(double), err);
    fd->time = gf_malloc((size_t)nt, sizeof(double), err);
    if (!fd->x || !fd->y || !fd->time) {
        rc = GF_ENOMEM;
        goto out;
    }
    if (gf_h5_read_doubles(f, GF_RUN_FIELD_X, fd->x) || gf_h5_read_doubles(f, GF_RUN_FIELD_Y, fd->y) ||
        gf_h5_read_doubles(f, GF_RUN_FIELD_TIME, fd->time)) {
        rc = GF_ERROR(err, GF_EPARSE, "%s: cannot read the grid of %s", path, GF_RUN_FIELD);
        goto out;
    }
    if (gf_h5_exists(f, GF_RUN_HULL_PANELS)) {
        long nv3 = field_length(f, GF_RUN_HULL_VERTICES), np4 = field_length(f, GF_RUN_HULL_PANELS);
        if (nv3 < 3 || nv3 % 3 || np4 < 4 || np4 % 4 || field_length(f, GF_RUN_HULL_POINTS) != nv3 * nt ||
            field_length(f, GF_RUN_HULL_PRESSURE) != np4 / 4 * nt) {
            rc = GF_ERROR(err, GF_EPARSE, "%s: %s is inconsistent (vertices, panels, points[frame], pressure[frame])",
                          path, GF_RUN_HULL);
            goto out;
        }
        fd->nvertex = (int)(nv3 / 3), fd->npanel = (int)(np4 / 4);
        fd->vertex = gf_malloc((size_t)nv3, sizeof(double), err);
        fd->panel = gf_malloc((size_t)np4, sizeof(int), err);
        if (!fd->vertex || !fd->panel) {
            rc = GF_ENOMEM;
            goto out;
        }
        if (gf_h5_read_doubles(f, GF_RUN_HULL_VERTICES, fd->vertex) || gf_h5_read_ints(f, GF_RUN_HULL_PANELS, fd->panel)) {
            rc = GF_ERROR(err, GF_EPARSE, "%s: cannot read %s", path, GF_RUN_HULL);
            goto out;
        }
        for (long q = 0; q < np4; q++)
            if (fd->panel[q] < 0 || fd->panel[q] >= fd->nvertex) {
                rc = GF_ERROR(err, GF_EPARSE, "%s: %s panel %ld has vertex %d outside 0..%d", path, GF_RUN_HULL_PANELS,
                              q / 4 + 1, fd->panel[q], fd->nvertex - 1);
                goto out;
            }
    }
out:
    H5Fclose(f);
    gf_h5_restore(&quiet);
    if (rc)
        gf_run_field_release(fd);
    return rc;
}

/* Row k of the dataset name seen as [n0][row] doubles into out; 0 or -1. */
static int read_row(hid_t f, const char *name, int k, hsize_t row, double *out)
{
    hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    if (d < 0)
        return -1;
    hid_t s = H5Dget_space(d);
    int rank = H5Sget_simple_extent_ndims(s), bad = rank < 1 || rank > 3;
    hsize_t start[3] = {(hsize_t)k, 0, 0}, count[3] = {1, 1, 1}, dims[3] = {0, 0, 0};
    if (!bad) {
        H5Sget_simple_extent_dims(s, dims, NULL);
        hsize_t n = 1;
        for (int i = 1; i < rank; i++)
            n *= (count[i] = dims[i]);
        bad = n != row || (hsize_t)k >= dims[0];
    }
    hid_t m = bad ? -1 : H5Screate_simple(1, &row, NULL);
    if (!bad)
        bad = H5Sselect_hyperslab(s, H5S_SELECT_SET, start, NULL, count, NULL) < 0 ||
              H5Dread(d, H5T_NATIVE_DOUBLE, m, s, H5P_DEFAULT, out) < 0;
    if (m >= 0)
        H5Sclose(m);
    H5Sclose(s);
    H5Dclose(d);
    return bad ? -1 : 0;
}

int gf_run_field_frame(const char *path, const gf_run_field *fd, int k, double *elevation, double *points,
                       double *pressure, gf_error *err)
{
    if (k < 0 || k >= fd->nframe)
        return GF_ERROR(err, GF_EINVAL, "%s: frame %d of 0..%d", path, k, fd->nframe - 1);
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    int rc = GF_OK;
    if (f < 0) {
        rc = GF_ERROR(err, GF_EIO, "%s: cannot open as HDF5", path);
    } else {
        if (read_row(f, GF_RUN_FIELD_ELEVATION, k, (hsize_t)fd->nx * fd->ny, elevation))
            rc = GF_ERROR(err, GF_EPARSE, "%s: cannot read frame %d of %s", path, k, GF_RUN_FIELD_ELEVATION);
        if (rc == GF_OK && points && fd->npanel && read_row(f, GF_RUN_HULL_POINTS, k, (hsize_t)fd->nvertex * 3, points))
            rc = GF_ERROR(err, GF_EPARSE, "%s: cannot read frame %d of %s", path, k, GF_RUN_HULL_POINTS);
        if (rc == GF_OK && pressure && fd->npanel && read_row(f, GF_RUN_HULL_PRESSURE, k, (hsize_t)fd->npanel, pressure))
            rc = GF_ERROR(err, GF_EPARSE, "%s: cannot read frame %d of %s", path, k, GF_RUN_HULL_PRESSURE);
        H5Fclose(f);
    }
    gf_h5_restore(&quiet);
    return rc;
}
