#include "solver/io/run_h5.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "solver/base/version.h"
#include "solver/io/h5_util.h"
#include "solver/io/run_layout.h"

/* The file being written and the first error met. */
typedef struct run_writer {
    const char *path;
    gf_error *err;
} run_writer;

/* The error of a failed gf_h5_write_dataset (rc) of name: 1. */
static int dataset_failed(const run_writer *rw, int rc, const char *name)
{
    if (rc == GF_H5_ENONFINITE)
        GF_ERROR(rw->err, GF_ENUMERIC, "%s: dataset '%s' holds a value that is not finite: refusing to write it",
                 rw->path, name);
    else
        GF_ERROR(rw->err, GF_ELIB, "%s: HDF5 cannot write the dataset '%s'", rw->path, name);
    return 1;
}

/* A double dataset [d0] (rank 1) or [d0][d1] (rank 2) with its units and description; 1 on failure. */
static int put(const run_writer *rw, hid_t loc, const char *name, int rank, hsize_t d0, hsize_t d1,
               const double *data, const char *units, const char *desc)
{
    hsize_t dims[2] = {d0, d1};
    int rc = gf_h5_write_dataset(loc, name, H5T_NATIVE_DOUBLE, rank, dims, data, H5P_DEFAULT, units, desc);
    return rc ? dataset_failed(rw, rc, name) : 0;
}
/* The recorded series of run.h5 (run_layout.h) as strided views of gf_td_results: element
 * (k, j) of dataset path at base[k row_stride + j col_stride]. */
enum { RUN_NSERIES = 6 + GF_TD_ATT_NOUT + GF_RUN_NFORCE };
typedef struct run_series {
    const char *path;
    const double *base;
    long row_stride, col_stride;
    int rank;
    hsize_t n1; /* 1 for rank 1 */
} run_series;

static int run_series_list(const gf_td_results *r, run_series s[RUN_NSERIES])
{
    const long ng = r->natt;
    int n = 0;
    s[n++] = (run_series){GF_RUN_TIME, r->t, 1, 1, 1, 1};
    s[n++] = (run_series){GF_RUN_MOTIONS, r->x, 6, 1, 2, 6};
    s[n++] = (run_series){GF_RUN_VELOCITIES, r->v, 6, 1, 2, 6};
    s[n++] = (run_series){GF_RUN_ENERGY, r->energy, 1, 1, 1, 1};
    s[n++] = (run_series){GF_RUN_ETA, r->eta, 1, 1, 1, 1};
    for (int q = 0; q < GF_TD_ATT_NOUT; q++)
        s[n++] = (run_series){gf_run_gyro_path[q], r->att + q, ng * GF_TD_ATT_NOUT, GF_TD_ATT_NOUT, 2, (hsize_t)ng};
    for (int q = 0; q < GF_RUN_NFORCE; q++)
        s[n++] = (run_series){gf_run_force_path[q], r->force + q * 6, 30, 1, 2, 6};
    return n;
}

struct gf_run_packer {
    int n, nt, natt;
    run_series s[RUN_NSERIES];
    gf_h5_packed p[RUN_NSERIES];
};

gf_run_packer *gf_run_packer_alloc(const gf_td_results *r, gf_error *err)
{
    gf_run_packer *pk = gf_calloc(1, sizeof *pk, err);
    if (pk == NULL)
        return NULL;
    pk->n = run_series_list(r, pk->s);
    pk->nt = r->nt;
    pk->natt = r->natt;
    for (int k = 0; k < pk->n; k++) {
        const run_series *s = &pk->s[k];
        if (gf_h5_pack_init(&pk->p[k], s->base, s->row_stride, s->col_stride, (hsize_t)r->nt, s->n1)) {
            gf_run_packer_free(&pk);
            GF_ERROR(err, GF_ENOMEM, "run.h5: no memory for the compressed series of %d records", r->nt);
            return NULL;
        }
    }
    return pk;
}

void gf_run_packer_advance(gf_run_packer *pk, long nready)
{
    for (int k = 0; k < pk->n; k++)
        gf_h5_pack_advance(&pk->p[k], (hsize_t)(nready > 0 ? nready : 0));
}

void gf_run_packer_free(gf_run_packer **ppk)
{
    if (ppk == NULL || *ppk == NULL)
        return;
    for (int k = 0; k < (*ppk)->n; k++)
        gf_h5_pack_free(&(*ppk)->p[k]);
    free(*ppk);
    *ppk = NULL;
}

/* A time series [d0 = Nt] or [Nt][d1] of r: chunked and compressed (gf_h5_write_packed), with
 * the chunks of the packer when it was made for these results, else compressed here. */
static int put_series(const run_writer *rw, const gf_run_packer *pk, const gf_td_results *r, hid_t loc,
                      const char *name, const char *units, const char *desc)
{
    run_series s[RUN_NSERIES];
    int n = run_series_list(r, s), k = 0;
    while (k < n && strcmp(s[k].path, name) != 0)
        k++;
    if (k == n)
        return dataset_failed(rw, GF_H5_EDATASET, name);
    const int rank = s[k].rank;
    int rc;
    if (pk && pk->nt == r->nt && pk->natt == r->natt && pk->s[k].base == s[k].base) {
        rc = gf_h5_write_packed(loc, name, rank, (gf_h5_packed *)&pk->p[k], H5P_DEFAULT, units, desc);
    } else {
        gf_h5_packed p;
        rc = gf_h5_pack_init(&p, s[k].base, s[k].row_stride, s[k].col_stride, (hsize_t)r->nt, s[k].n1);
        if (rc == 0)
            rc = gf_h5_write_packed(loc, name, rank, &p, H5P_DEFAULT, units, desc);
        gf_h5_pack_free(&p);
    }
    return rc ? dataset_failed(rw, rc, name) : 0;
}
/* The vertices of the hull moved by pose x[6]: p = ref + (x1, x2, x3) + Rz(x6) Ry(x5) Rx(x4) (v - ref). */
static void move_vertices(const gf_run_hull *hl, const double x[6], double *out)
{
    double c4 = cos(x[3]), s4 = sin(x[3]), c5 = cos(x[4]), s5 = sin(x[4]), c6 = cos(x[5]), s6 = sin(x[5]);
    double R[9] = {c6 * c5, c6 * s5 * s4 - s6 * c4, c6 * s5 * c4 + s6 * s4,
                   s6 * c5, s6 * s5 * s4 + c6 * c4, s6 * s5 * c4 - c6 * s4,
                   -s5,     c5 * s4,                c5 * c4};
    for (int v = 0; v < hl->nvertex; v++) {
        double d[3] = {hl->vertex[3 * v] - hl->ref[0], hl->vertex[3 * v + 1] - hl->ref[1], hl->vertex[3 * v + 2] - hl->ref[2]};
        for (int i = 0; i < 3; i++)
            out[3 * v + i] = hl->ref[i] + x[i] + R[3 * i] * d[0] + R[3 * i + 1] * d[1] + R[3 * i + 2] * d[2];
    }
}

/* /field/hull (run_layout.h) of nf frames; 1 on failure. */
static int write_hull(const run_writer *rw, hid_t f, const gf_run_hull *hl, int nf)
{
    if (hl->nframe != nf) {
        GF_ERROR(rw->err, GF_EINTERNAL, "%s: the hull has %d frames, the field %d", rw->path, hl->nframe, nf);
        return 1;
    }
    double *pts = gf_malloc((size_t)nf * hl->nvertex * 3 + 1, sizeof *pts, rw->err);
    if (pts == NULL)
        return 1;
    for (int k = 0; k < nf; k++)
        move_vertices(hl, hl->pose + 6L * k, pts + (long)k * hl->nvertex * 3);
    hid_t g = H5Gcreate2(f, GF_RUN_HULL, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int bad = g < 0;
    hsize_t nv = (hsize_t)hl->nvertex, np = (hsize_t)hl->npanel, n3[3] = {(hsize_t)nf, nv, 3};
    bad |= put(rw, f, GF_RUN_HULL_VERTICES, 2, nv, 3, hl->vertex, GF_RUN_FIELD_UNITS, "hull vertices at rest [Nv][3]");
    hsize_t d2[2] = {np, 4};
    int rc = gf_h5_write_dataset(f, GF_RUN_HULL_PANELS, H5T_NATIVE_INT, 2, d2, hl->panel, H5P_DEFAULT, "",
                                 "wetted panels [Np][4]: vertex indices (0-based), a triangle repeats its third");
    bad |= rc ? dataset_failed(rw, rc, GF_RUN_HULL_PANELS) : 0;
    bad |= put(rw, f, GF_RUN_HULL_CENTROIDS, 2, np, 3, hl->centroid, GF_RUN_FIELD_UNITS, "panel centroids at rest [Np][3]");
    bad |= put(rw, f, GF_RUN_HULL_NORMALS, 2, np, 3, hl->normal, "", "unit panel normals out of the body [Np][3]");
    bad |= put(rw, f, GF_RUN_HULL_AREAS, 1, np, 0, hl->area, "m^2", "panel areas [Np]");
    bad |= put(rw, f, GF_RUN_HULL_POSE, 2, (hsize_t)nf, 6, hl->pose, GF_RUN_MOTIONS_UNITS,
               "body displacement at the frame times [Nf][6]: surge..yaw");
    rc = gf_h5_write_dataset(f, GF_RUN_HULL_POINTS, H5T_NATIVE_DOUBLE, 3, n3, pts, H5P_DEFAULT, GF_RUN_FIELD_UNITS,
                             "hull vertices moved by the pose [Nf][Nv][3]: ref + (x1, x2, x3) + Rz(x6) Ry(x5) Rx(x4) (v - ref)");
    bad |= rc ? dataset_failed(rw, rc, GF_RUN_HULL_POINTS) : 0;
    bad |= put(rw, f, GF_RUN_HULL_PRESSURE, 2, (hsize_t)nf, np, hl->pressure, GF_RUN_HULL_PRESSURE_UNITS,
               hl->pressure_description ? hl->pressure_description : "panel pressure [Nf][Np]");
    if (g >= 0)
        bad |= gf_h5_attr_double(g, "reference_point_x", hl->ref[0]) | gf_h5_attr_double(g, "reference_point_y", hl->ref[1]) |
               gf_h5_attr_double(g, "reference_point_z", hl->ref[2]);
    if (g >= 0)
        H5Gclose(g);
    free(pts);
    return bad;
}

/* write_all's datasets, each through put or put_series with its writer rw */
#define dataset(loc, ...) put(rw, loc, __VA_ARGS__)
#define series(loc, name, units, desc) put_series(rw, m ? m->packer : NULL, r, loc, name, units, desc)

static int write_all(const run_writer *rw, hid_t f, const gf_td_results *r, const gf_waves *w, const gf_run_meta *m)
{
    int bad = 0, nt = r->nt;
    bad |= gf_h5_attr_string(f, GF_RUN_ATTR_SOFTWARE, "gyroflume");
    char version[160];
    snprintf(version, sizeof version, "%s (%s)", gf_version(), gf_source_revision());
    bad |= gf_h5_attr_string(f, GF_RUN_ATTR_VERSION, version);
    bad |= gf_h5_attr_string(f, GF_RUN_ATTR_CASE_TEXT, m && m->case_text ? m->case_text : "");
    bad |= gf_h5_attr_string(f, GF_RUN_ATTR_CASE_HASH, m && m->case_hash ? m->case_hash : "");
    bad |= gf_h5_attr_string(f, GF_RUN_ATTR_RADIATION, m && m->radiation ? m->radiation : "");
    bad |= gf_h5_attr_double(f, GF_RUN_ATTR_DT, m ? m->dt : NAN);
    bad |= gf_h5_attr_string(f, GF_RUN_ATTR_CONVENTIONS,
                             "SI units; x forward, y port, z up; origin at the design waterplane centre; modes 1..6 "
                             "surge, sway, heave, roll, pitch, yaw about the reference point; time factor "
                             "exp(+i w t); heading = direction the waves travel from +x counter-clockwise");
    bad |= series(f, GF_RUN_TIME, GF_RUN_TIME_UNITS, "time of the recorded samples");
    hid_t b = H5Gcreate2(f, GF_RUN_BODY, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    bad |= series(f, GF_RUN_MOTIONS, GF_RUN_MOTIONS_UNITS,
                   "displacements [Nt][6]: surge..yaw");
    bad |= series(f, GF_RUN_VELOCITIES, GF_RUN_VELOCITIES_UNITS, "velocities [Nt][6]");
    bad |= series(f, GF_RUN_ENERGY, GF_RUN_ENERGY_UNITS,
                   "mechanical energy 1/2 v'(M+A_inf)v + 1/2 x'Cx + gyro kinetic energy");
    H5Gclose(b);

    hid_t g = H5Gcreate2(f, GF_RUN_GYRO, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const char *descs[GF_TD_ATT_NOUT] = {"precession (gimbal) angle [Nt][Ngyro]", "precession rate [Nt][Ngyro]",
                                         "flywheel spin rate [Nt][Ngyro]",
                                         "gimbal torque: damper + brake + stops + actuator [Nt][Ngyro]",
                                         "controller gain level [Nt][Ngyro]"};
    for (int q = 0; q < GF_TD_ATT_NOUT; q++)
        bad |= series(f, gf_run_gyro_path[q], gf_run_gyro_units[q], descs[q]);
    H5Gclose(g);

    hid_t wv = H5Gcreate2(f, GF_RUN_WAVES, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    bad |= series(f, GF_RUN_ETA, GF_RUN_ETA_UNITS,
                   "wave elevation at the origin (with the ramp)");
    hid_t c = H5Gcreate2(f, GF_RUN_COMPONENTS, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    int nc = w ? w->n : 0;
    double zero = 0.0;
    bad |= dataset(f, GF_RUN_COMP_AMPLITUDE, 1, (hsize_t)nc, 0, w ? w->amplitude : &zero,
                   GF_RUN_COMP_AMPLITUDE_UNITS, "component amplitudes a_k");
    bad |= dataset(f, GF_RUN_COMP_OMEGA, 1, (hsize_t)nc, 0, w ? w->omega : &zero, GF_RUN_COMP_OMEGA_UNITS,
                   "component frequencies");
    bad |= dataset(f, GF_RUN_COMP_WAVENUMBER, 1, (hsize_t)nc, 0, w ? w->wavenumber : &zero,
                   GF_RUN_COMP_WAVENUMBER_UNITS, "component wavenumbers");
    bad |= dataset(f, GF_RUN_COMP_PHASE, 1, (hsize_t)nc, 0, w ? w->phase : &zero, GF_RUN_COMP_PHASE_UNITS,
                   "phases: eta = sum a cos(w t - k (x cos b + y sin b) + phase)");
    bad |= gf_h5_attr_double(c, GF_RUN_COMP_HEADING, w ? w->heading : NAN);
    bad |= gf_h5_attr_string(c, GF_RUN_COMP_SPECTRUM, w ? w->spectrum : "none");
    bad |= gf_h5_attr_double(c, GF_RUN_COMP_HS_TARGET, w ? w->hs_target : NAN);
    bad |= gf_h5_attr_double(c, GF_RUN_COMP_TP, w ? w->tp : NAN);
    H5Gclose(c);
    H5Gclose(wv);

    if (m && m->field_dt > 0.0 && w && nt > 0) {
        int nx = (int)m->field_grid[2], ny = (int)m->field_grid[5];
        double tend = r->t[nt - 1];
        int nf = (int)floor(tend / m->field_dt + 1e-9) + 1;
        double *x = malloc(sizeof(double) * (size_t)nx), *y = malloc(sizeof(double) * (size_t)ny);
        double *tt = malloc(sizeof(double) * (size_t)nf), *e = malloc(sizeof(double) * (size_t)nf * nx * ny);
        if (!x || !y || !tt || !e) {
            free(x);
            free(y);
            free(tt);
            free(e);
            return 1;
        }
        for (int i = 0; i < nx; i++)
            x[i] = m->field_grid[0] + (nx > 1 ? (m->field_grid[1] - m->field_grid[0]) * i / (nx - 1) : 0.0);
        for (int i = 0; i < ny; i++)
            y[i] = m->field_grid[3] + (ny > 1 ? (m->field_grid[4] - m->field_grid[3]) * i / (ny - 1) : 0.0);
        gf_waves_grid *wg = gf_waves_grid_alloc(w, x, nx, y, ny, rw->err);
        if (wg == NULL) {
            free(x);
            free(y);
            free(tt);
            free(e);
            return 1;
        }
        for (int k = 0; k < nf; k++) {
            tt[k] = k * m->field_dt;
            double *fr = e + (long)k * nx * ny;
            gf_waves_grid_eval(wg, tt[k], fr);
            double rmp = (m->ramp_s > 0.0 && tt[k] < m->ramp_s) ? 0.5 * (1.0 - cos(M_PI * tt[k] / m->ramp_s)) : 1.0;
            const double *sc = m->field_scattered ? m->field_scattered + (long)k * nx * ny : NULL;
            for (long q = 0; q < (long)nx * ny; q++)
                fr[q] = fr[q] * rmp + (sc ? sc[q] : 0.0);
        }
        gf_waves_grid_free(&wg);
        hid_t fg = H5Gcreate2(f, GF_RUN_FIELD, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        bad |= dataset(f, GF_RUN_FIELD_X, 1, (hsize_t)nx, 0, x, GF_RUN_FIELD_UNITS, "grid x (forward)");
        bad |= dataset(f, GF_RUN_FIELD_Y, 1, (hsize_t)ny, 0, y, GF_RUN_FIELD_UNITS, "grid y (to port)");
        bad |= dataset(f, GF_RUN_FIELD_TIME, 1, (hsize_t)nf, 0, tt, GF_RUN_TIME_UNITS, "time of the frames");
        hsize_t d3[3] = {(hsize_t)nf, (hsize_t)ny, (hsize_t)nx};
        int erc = m->field_scattered
                      ? gf_h5_write_doubles_unknown(f, GF_RUN_FIELD_ELEVATION, 3, d3, e, H5P_DEFAULT,
                                                    GF_RUN_FIELD_UNITS,
                                                    m->field_description
                                                        ? m->field_description
                                                        : "incident + diffracted + radiated elevation [Nf][ny][nx] "
                                                          "(NaN: not in the water)")
                      : gf_h5_write_dataset(f, GF_RUN_FIELD_ELEVATION, H5T_NATIVE_DOUBLE, 3, d3, e, H5P_DEFAULT,
                                            GF_RUN_FIELD_UNITS,
                                            "incident-wave elevation [Nf][ny][nx] (the hydro.h5 holds no panel "
                                            "solution: no diffracted or radiated waves)");
        bad |= erc ? dataset_failed(rw, erc, GF_RUN_FIELD_ELEVATION) : 0;
        if (m->hull)
            bad |= write_hull(rw, f, m->hull, nf);
        H5Gclose(fg);
        free(x);
        free(y);
        free(tt);
        free(e);
    }

    hid_t fo = H5Gcreate2(f, GF_RUN_FORCES, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    for (int q = 0; q < GF_RUN_NFORCE; q++) {
        char d[160];
        snprintf(d, sizeof d, "%s force on the ship [Nt][6]%s", strrchr(gf_run_force_path[q], '/') + 1,
                 q == 1 ? " (memory + -A_inf x'')" : "");
        bad |= series(f, gf_run_force_path[q], GF_RUN_FORCE_UNITS, d);
    }
    H5Gclose(fo);

    hid_t s = H5Gcreate2(f, GF_RUN_SUMMARY, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const gf_td_summary *u = &r->summary;
    bad |= gf_h5_attr_double(s, gf_run_summary_key[0], u->roll_mean_amplitude_deg);
    bad |= gf_h5_attr_double(s, gf_run_summary_key[1], u->roll_significant_amplitude_deg);
    bad |= gf_h5_attr_double(s, gf_run_summary_key[2], u->roll_rms_deg);
    bad |= gf_h5_attr_double(s, gf_run_summary_key[3], u->precession_max_deg);
    bad |= gf_h5_attr_double(s, gf_run_summary_key[4], u->gimbal_torque_rms);
    bad |= gf_h5_attr_double(s, gf_run_summary_key[5], u->wave_hs_measured);
    bad |= gf_h5_attr_double(s, GF_RUN_SUMMARY_NPEAKS, u->npeaks);
    bad |= gf_h5_attr_double(s, GF_RUN_SUMMARY_WALL, u->wall_s);
    bad |= gf_h5_attr_double(s, gf_run_summary_key[6], m ? m->anti_roll_rate : NAN);
    bad |= gf_h5_attr_string(s, GF_RUN_SUMMARY_DEFINITIONS,
                       "mean amplitude: mean of |roll| peaks of the half cycles between zero crossings (the paper's "
                       "average amplitude); significant: mean of the highest third; rms about zero; statistics "
                       "after the transient");
    bad |= gf_h5_attr_double(s, GF_RUN_SUMMARY_TRANSIENT, u->transient_s);
    bad |= gf_h5_attr_double(s, GF_RUN_SUMMARY_RECORD, u->record_s);
    bad |= gf_h5_attr_double(s, GF_RUN_SUMMARY_CYCLES, u->ncycles);
    bad |= gf_h5_attr_double(s, GF_RUN_SUMMARY_MEAN_CI_LOW, u->roll_mean_amplitude_ci_deg[0]);
    bad |= gf_h5_attr_double(s, GF_RUN_SUMMARY_MEAN_CI_HIGH, u->roll_mean_amplitude_ci_deg[1]);
    bad |= gf_h5_attr_double(s, GF_RUN_SUMMARY_SIG_CI_LOW, u->roll_significant_amplitude_ci_deg[0]);
    bad |= gf_h5_attr_double(s, GF_RUN_SUMMARY_SIG_CI_HIGH, u->roll_significant_amplitude_ci_deg[1]);
    bad |= gf_h5_attr_double(s, GF_RUN_SUMMARY_MEAN_SE, u->roll_mean_amplitude_se_deg);
    bad |= gf_h5_attr_double(s, GF_RUN_SUMMARY_SIG_SE, u->roll_significant_amplitude_se_deg);
    bad |= gf_h5_attr_double(s, GF_RUN_SUMMARY_PEAKS_EFFECTIVE, u->peaks_effective);
    bad |= gf_h5_attr_string(s, GF_RUN_SUMMARY_FLAG, gf_td_stats_flag_name(u->flag));
    char note[512];
    gf_td_summary_note(u, note, sizeof note);
    bad |= gf_h5_attr_string(s, GF_RUN_SUMMARY_NOTE, note);
    bad |= gf_h5_attr_string(s, GF_RUN_SUMMARY_CI_METHOD, gf_td_stats_ci_method());
    if (u->decay.analysed) {
        /* Froude's free-decay analysis (solver/td/decay.h) */
        const gf_td_decay *dc = &u->decay;
        bad |= gf_h5_attr_double(s, "decay_npeaks", dc->npeaks);
        bad |= gf_h5_attr_double(s, "decay_first_peak_deg", dc->phi0_deg);
        bad |= gf_h5_attr_double(s, "decay_period_s", dc->period_s);
        bad |= gf_h5_attr_double(s, "decay_a", dc->a);
        bad |= gf_h5_attr_double(s, "decay_b_per_rad", dc->b);
        bad |= gf_h5_attr_double(s, "decay_restoring_N_m_per_rad", dc->restoring);
        bad |= gf_h5_attr_double(s, "decay_B1_N_m_s_per_rad", dc->b1);
        bad |= gf_h5_attr_double(s, "decay_B2_N_m_s2_per_rad2", dc->b2);
        bad |= gf_h5_attr_double(s, "decay_fit_rms", dc->fit_rms);
        bad |= gf_h5_attr_string(s, "decay_method",
                                 "Froude: delta_phi = a phi_m + b phi_m^2 per half cycle (rad), B1 = 2 a C / (pi w), "
                                 "B2 = 3 b C / (4 w^2), w = 2 pi / T (Himeno 1981; ITTC 7.5-02-07-04.5)");
    }
    H5Gclose(s);
    return bad;
}

#undef dataset

void gf_run_xmf_path(const char *path, char *buf, size_t size)
{
    size_t len = strlen(path);
    if (len > 3 && strcmp(path + len - 3, ".h5") == 0)
        snprintf(buf, size, "%.*s.xmf", (int)(len - 3), path);
    else
        snprintf(buf, size, "%s.xmf", path);
}

int gf_run_h5_writes_xmf(const gf_td_results *r, const gf_waves *w, const gf_run_meta *meta)
{
    return meta && meta->field_dt > 0.0 && w && r && r->nt > 0;
}

/* The hull of frame k of nf in run.xmf: the panels on the moved vertices, the pressure per cell. */
static void write_xmf_hull(FILE *f, const gf_run_hull *hl, const char *base, int k, int nf)
{
    int nv = hl->nvertex, np = hl->npanel;
    fprintf(f, "    <Grid Name=\"hull\" GridType=\"Uniform\">\n");
    fprintf(f, "     <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"%d\">\n", np);
    fprintf(f, "      <DataItem Dimensions=\"%d 4\" NumberType=\"Int\" Precision=\"4\" Format=\"HDF\">%s:%s</DataItem>\n", np,
            base, GF_RUN_HULL_PANELS);
    fprintf(f, "     </Topology>\n     <Geometry GeometryType=\"XYZ\">\n");
    fprintf(f, "      <DataItem ItemType=\"HyperSlab\" Dimensions=\"1 %d 3\" Type=\"HyperSlab\">\n", nv);
    fprintf(f, "       <DataItem Dimensions=\"3 3\" Format=\"XML\">%d 0 0 1 1 1 1 %d 3</DataItem>\n", k, nv);
    fprintf(f, "       <DataItem Dimensions=\"%d %d 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s:%s</DataItem>\n", nf,
            nv, base, GF_RUN_HULL_POINTS);
    fprintf(f, "      </DataItem>\n     </Geometry>\n");
    fprintf(f, "     <Attribute Name=\"pressure\" AttributeType=\"Scalar\" Center=\"Cell\">\n");
    fprintf(f, "      <DataItem ItemType=\"HyperSlab\" Dimensions=\"1 %d\" Type=\"HyperSlab\">\n", np);
    fprintf(f, "       <DataItem Dimensions=\"3 2\" Format=\"XML\">%d 0 1 1 1 %d</DataItem>\n", k, np);
    fprintf(f, "       <DataItem Dimensions=\"%d %d\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s:%s</DataItem>\n", nf,
            np, base, GF_RUN_HULL_PRESSURE);
    fprintf(f, "      </DataItem>\n     </Attribute>\n    </Grid>\n");
}

/* run.xmf (XDMF 2): a temporal collection over /field/elevation of the run.h5 path, into tmp. */
static int write_xmf(const char *path, const char *xmf, const char *tmp, const gf_run_meta *m, int nf, gf_error *err)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    FILE *f = fopen(tmp, "w");
    if (f == NULL)
        return GF_ERROR(err, GF_EIO, "%s: cannot open the temporary file %s", xmf, tmp);
    int nx = (int)m->field_grid[2], ny = (int)m->field_grid[5];
    double dx = nx > 1 ? (m->field_grid[1] - m->field_grid[0]) / (nx - 1) : 1.0;
    double dy = ny > 1 ? (m->field_grid[4] - m->field_grid[3]) / (ny - 1) : 1.0;
    fprintf(f, "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"2.0\">\n <Domain>\n");
    fprintf(f, "  <Grid Name=\"free_surface\" GridType=\"Collection\" CollectionType=\"Temporal\">\n");
    for (int k = 0; k < nf; k++) {
        if (m->hull) {
            fprintf(f, "   <Grid Name=\"frame%d\" GridType=\"Collection\" CollectionType=\"Spatial\">\n", k);
            fprintf(f, "    <Time Value=\"%.9g\"/>\n", k * m->field_dt);
            write_xmf_hull(f, m->hull, base, k, nf);
        }
        if (m->hull)
            fprintf(f, "   <Grid Name=\"free_surface\" GridType=\"Uniform\">\n");
        else
            fprintf(f, "   <Grid Name=\"frame%d\" GridType=\"Uniform\">\n", k);
        if (!m->hull)
            fprintf(f, "    <Time Value=\"%.9g\"/>\n", k * m->field_dt);
        fprintf(f, "    <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"1 %d %d\"/>\n", ny, nx);
        fprintf(f, "    <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n");
        fprintf(f, "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Format=\"XML\">0 %.9g %.9g</DataItem>\n",
                m->field_grid[3], m->field_grid[0]);
        fprintf(f, "     <DataItem Dimensions=\"3\" NumberType=\"Float\" Format=\"XML\">1 %.9g %.9g</DataItem>\n", dy, dx);
        fprintf(f, "    </Geometry>\n");
        fprintf(f, "    <Attribute Name=\"elevation\" AttributeType=\"Scalar\" Center=\"Node\">\n");
        fprintf(f, "     <DataItem ItemType=\"HyperSlab\" Dimensions=\"1 %d %d\" Type=\"HyperSlab\">\n", ny, nx);
        fprintf(f, "      <DataItem Dimensions=\"3 3\" Format=\"XML\">%d 0 0 1 1 1 1 %d %d</DataItem>\n", k, ny, nx);
        fprintf(f, "      <DataItem Dimensions=\"%d %d %d\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s:/field/elevation</DataItem>\n",
                nf, ny, nx, base);
        fprintf(f, "     </DataItem>\n    </Attribute>\n   </Grid>\n");
        if (m->hull)
            fprintf(f, "   </Grid>\n");
    }
    fprintf(f, "  </Grid>\n </Domain>\n</Xdmf>\n");
    int bad = ferror(f);
    if (fclose(f) != 0 || bad)
        return GF_ERROR(err, GF_EIO, "%s: cannot write: %s", xmf, strerror(errno));
    return GF_OK;
}

int gf_run_h5_reserve(const char *path, const gf_run_meta *meta, gf_output outs[2], gf_error *err)
{
    gf_output_init(&outs[0]);
    gf_output_init(&outs[1]);
    if (path == NULL)
        return GF_ERROR(err, GF_EINVAL, "run.h5 writer needs a path");
    int rc = gf_output_begin(path, &outs[0], err);
    if (rc == GF_OK && meta && meta->field_dt > 0.0) {
        char xmf[PATH_MAX];
        gf_run_xmf_path(path, xmf, sizeof xmf);
        rc = gf_output_begin(xmf, &outs[1], err);
    }
    if (rc)
        gf_output_abort(&outs[0]);
    return rc;
}

int gf_run_h5_write_reserved(gf_output outs[2], const gf_td_results *r, const gf_waves *w, const gf_run_meta *meta,
                             gf_error *err)
{
    gf_error local = {0};
    if (err == NULL)
        err = &local;
    const char *path = outs[0].path;
    int rc = GF_OK;
    if (r == NULL)
        rc = GF_ERROR(err, GF_EINVAL, "run.h5 writer needs results");
    if (rc == GF_OK && meta && meta->field_dt > 0.0) {
        double nx = meta->field_grid[2], ny = meta->field_grid[5];
        if (!(nx >= 1 && ny >= 1 && nx == floor(nx) && ny == floor(ny) && nx * ny <= 1e6))
            rc = GF_ERROR(err, GF_EINVAL, "field grid needs integer nx, ny >= 1 with nx ny <= 1e6 (got %g, %g)", nx, ny);
        else if (r->nt > 0 && r->t[r->nt - 1] / meta->field_dt > 1e5)
            rc = GF_ERROR(err, GF_EINVAL, "sim.field_every = %g s gives more than 1e5 frames", meta->field_dt);
    }
    /* outs[0] run.h5, the primary; outs[1] run.xmf, its companion (gf_output_publish) */
    int with_xmf = rc == GF_OK && gf_run_h5_writes_xmf(r, w, meta);
    if (rc == GF_OK && with_xmf && outs[1].tmp[0] == '\0')
        rc = GF_ERROR(err, GF_EINTERNAL, "%s: run.xmf was not reserved", path);
    if (rc == GF_OK && !with_xmf)
        gf_output_abort(&outs[1]);
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    hid_t f = rc ? -1 : gf_h5_create_memory(outs[0].tmp);
    if (rc == GF_OK && f < 0) {
        rc = GF_ERROR(err, GF_ELIB, "%s: HDF5 cannot create the file", path);
    } else if (rc == GF_OK) {
        run_writer rw = {path, err};
        if (write_all(&rw, f, r, w, meta)) {
            rc = err->code ? err->code : GF_ERROR(err, GF_ELIB, "%s: HDF5 cannot write the run", path);
            H5Fclose(f);
        } else {
            rc = gf_h5_save(f, &outs[0], err);
        }
    }
    gf_h5_restore(&quiet);
    if (rc == GF_OK && meta && meta->before_publish)
        rc = meta->before_publish(outs[0].tmp, meta->before_publish_user, err);
    if (rc == GF_OK && with_xmf)
        rc = write_xmf(path, outs[1].path, outs[1].tmp, meta, (int)floor(r->t[r->nt - 1] / meta->field_dt + 1e-9) + 1,
                       err);
    if (rc == GF_OK)
        return gf_output_publish(outs, with_xmf ? 2 : 1, err);
    gf_output_abort(&outs[0]);
    gf_output_abort(&outs[1]);
    return rc;
}

int gf_run_h5_write(const char *path, const gf_td_results *r, const gf_waves *w, const gf_run_meta *meta,
                    gf_error *err)
{
    gf_output outs[2];
    int rc = gf_run_h5_reserve(path, meta, outs, err);
    return rc ? rc : gf_run_h5_write_reserved(outs, r, w, meta, err);
}
