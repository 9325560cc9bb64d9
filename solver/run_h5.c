#include "solver/run_h5.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

static int attr_string(hid_t loc, const char *name, const char *value)
{
    hid_t ty = H5Tcopy(H5T_C_S1);
    H5Tset_size(ty, strlen(value) + 1);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t at = H5Acreate2(loc, name, ty, sp, H5P_DEFAULT, H5P_DEFAULT);
    herr_t st = at >= 0 ? H5Awrite(at, ty, value) : -1;
    if (at >= 0)
        H5Aclose(at);
    H5Sclose(sp);
    H5Tclose(ty);
    return st < 0;
}

static int attr_double(hid_t loc, const char *name, double value)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t at = H5Acreate2(loc, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT);
    herr_t st = at >= 0 ? H5Awrite(at, H5T_NATIVE_DOUBLE, &value) : -1;
    if (at >= 0)
        H5Aclose(at);
    H5Sclose(sp);
    return st < 0;
}

static int dataset(hid_t loc, const char *name, int rank, hsize_t d0, hsize_t d1, const double *data,
                   const char *units, const char *desc)
{
    hsize_t dims[2] = {d0, d1};
    hid_t sp = H5Screate_simple(rank, dims, NULL);
    hid_t ds = H5Dcreate2(loc, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int bad = ds < 0;
    if (!bad) {
        if (d0 * (rank > 1 ? d1 : 1) > 0)
            bad |= H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0;
        bad |= attr_string(ds, "units", units);
        bad |= attr_string(ds, "description", desc);
        H5Dclose(ds);
    }
    H5Sclose(sp);
    return bad;
}

static int write_all(hid_t f, const gf_td_results *r, const gf_waves *w, const gf_run_meta *m)
{
    int bad = 0, nt = r->nt, ng = r->natt;
    bad |= attr_string(f, "software", "gyroflume");
    bad |= attr_string(f, "version", GF_VERSION " (" GF_GIT_REV ")");
    bad |= attr_string(f, "case_text", m && m->case_text ? m->case_text : "");
    bad |= attr_string(f, "case_hash", m && m->case_hash ? m->case_hash : "");
    bad |= attr_string(f, "radiation", m && m->radiation ? m->radiation : "");
    bad |= attr_double(f, "dt", m ? m->dt : NAN);
    bad |= attr_string(f, "conventions",
                       "SI units; x forward, y port, z up; origin at the design waterplane centre; modes 1..6 "
                       "surge, sway, heave, roll, pitch, yaw about the reference point; time factor exp(+i w t); "
                       "heading = direction the waves travel from +x counter-clockwise");
    bad |= dataset(f, "time", 1, (hsize_t)nt, 0, r->t, "s", "time of the recorded samples");
    hid_t b = H5Gcreate2(f, "body1", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    bad |= dataset(b, "motions", 2, (hsize_t)nt, 6, r->x, "m, rad", "displacements [Nt][6]: surge..yaw");
    bad |= dataset(b, "velocities", 2, (hsize_t)nt, 6, r->v, "m/s, rad/s", "velocities [Nt][6]");
    bad |= dataset(b, "energy", 1, (hsize_t)nt, 0, r->energy, "J",
                   "mechanical energy 1/2 v'(M+A_inf)v + 1/2 x'Cx + gyro kinetic energy");
    H5Gclose(b);

    hid_t g = H5Gcreate2(f, "gyro", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const char *names[GF_TD_ATT_NOUT] = {"angle", "rate", "spin", "gimbal_torque", "gain_level"};
    const char *units[GF_TD_ATT_NOUT] = {"rad", "rad/s", "rad/s", "N m", ""};
    const char *descs[GF_TD_ATT_NOUT] = {"precession (gimbal) angle [Nt][Ngyro]", "precession rate [Nt][Ngyro]",
                                         "flywheel spin rate [Nt][Ngyro]",
                                         "gimbal torque: damper + brake + stops + actuator [Nt][Ngyro]",
                                         "controller gain level [Nt][Ngyro]"};
    for (int q = 0; q < GF_TD_ATT_NOUT; q++) {
        double *a = malloc(sizeof(double) * (size_t)(nt * (ng > 0 ? ng : 1)));
        if (a == NULL)
            return 1;
        for (int k = 0; k < nt; k++)
            for (int j = 0; j < ng; j++)
                a[(long)k * ng + j] = r->att[((long)k * ng + j) * GF_TD_ATT_NOUT + q];
        bad |= dataset(g, names[q], 2, (hsize_t)nt, (hsize_t)ng, a, units[q], descs[q]);
        free(a);
    }
    H5Gclose(g);

    hid_t wv = H5Gcreate2(f, "waves", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    bad |= dataset(wv, "elevation_origin", 1, (hsize_t)nt, 0, r->eta, "m", "wave elevation at the origin (with the ramp)");
    hid_t c = H5Gcreate2(wv, "components", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int nc = w ? w->n : 0;
    double zero = 0.0;
    bad |= dataset(c, "amplitude", 1, (hsize_t)nc, 0, w ? w->amplitude : &zero, "m", "component amplitudes a_k");
    bad |= dataset(c, "omega", 1, (hsize_t)nc, 0, w ? w->omega : &zero, "rad/s", "component frequencies");
    bad |= dataset(c, "wavenumber", 1, (hsize_t)nc, 0, w ? w->wavenumber : &zero, "rad/m", "component wavenumbers");
    bad |= dataset(c, "phase", 1, (hsize_t)nc, 0, w ? w->phase : &zero, "rad",
                   "phases: eta = sum a cos(w t - k (x cos b + y sin b) + phase)");
    bad |= attr_double(c, "heading", w ? w->heading : NAN);
    bad |= attr_string(c, "spectrum", w ? w->spectrum : "none");
    bad |= attr_double(c, "hs_target", w ? w->hs_target : NAN);
    bad |= attr_double(c, "tp", w ? w->tp : NAN);
    H5Gclose(c);
    H5Gclose(wv);

    hid_t fo = H5Gcreate2(f, "forces", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const char *fn[5] = {"excitation", "radiation", "restoring", "viscous", "gyro"};
    for (int q = 0; q < 5; q++) {
        double *a = malloc(sizeof(double) * (size_t)(nt > 0 ? nt : 1) * 6);
        if (a == NULL)
            return 1;
        for (int k = 0; k < nt; k++)
            for (int i = 0; i < 6; i++)
                a[(long)k * 6 + i] = r->force[(long)k * 30 + q * 6 + i];
        char d[160];
        snprintf(d, sizeof d, "%s force on the ship [Nt][6]%s", fn[q],
                 q == 1 ? " (memory + -A_inf x'')" : "");
        bad |= dataset(fo, fn[q], 2, (hsize_t)nt, 6, a, "N, N m", d);
        free(a);
    }
    H5Gclose(fo);

    hid_t s = H5Gcreate2(f, "summary", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const gf_td_summary *u = &r->summary;
    bad |= attr_double(s, "roll_mean_amplitude_deg", u->roll_mean_amplitude_deg);
    bad |= attr_double(s, "roll_significant_amplitude_deg", u->roll_significant_amplitude_deg);
    bad |= attr_double(s, "roll_rms_deg", u->roll_rms_deg);
    bad |= attr_double(s, "precession_max_deg", u->precession_max_deg);
    bad |= attr_double(s, "gimbal_torque_rms", u->gimbal_torque_rms);
    bad |= attr_double(s, "wave_hs_measured", u->wave_hs_measured);
    bad |= attr_double(s, "npeaks", u->npeaks);
    bad |= attr_double(s, "wall_s", u->wall_s);
    bad |= attr_double(s, "anti_roll_rate", m ? m->anti_roll_rate : NAN);
    bad |= attr_string(s, "definitions",
                       "mean amplitude: mean of |roll| peaks of the half cycles between zero crossings (the paper's "
                       "average amplitude); significant: mean of the highest third; rms about zero; statistics "
                       "after the transient");
    H5Gclose(s);
    return bad;
}

int gf_run_h5_write(const char *path, const gf_td_results *r, const gf_waves *w, const gf_run_meta *meta,
                    gf_error *err)
{
    if (path == NULL || r == NULL)
        return GF_ERROR(err, GF_EINVAL, "run.h5 writer needs a path and results");
    char tmp[4096];
    if (snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid()) >= (int)sizeof tmp)
        return GF_ERROR(err, GF_EINVAL, "output path too long: %s", path);
    H5E_auto2_t func;
    void *data;
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    int rc = GF_OK;
    hid_t f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0) {
        rc = GF_ERROR(err, GF_EIO, "cannot create %s (folder missing or not writable?)", tmp);
    } else {
        int bad = write_all(f, r, w, meta);
        if (H5Fclose(f) < 0)
            bad = 1;
        if (bad) {
            rc = GF_ERROR(err, GF_EIO, "writing %s failed (HDF5)", tmp);
            remove(tmp);
        } else if (rename(tmp, path) != 0) {
            rc = GF_ERROR(err, GF_EIO, "cannot rename %s to %s", tmp, path);
            remove(tmp);
        }
    }
    H5Eset_auto2(H5E_DEFAULT, func, data);
    return rc;
}
