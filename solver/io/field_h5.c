/* field.h5 writer and the reading of the stored per-panel solution (solver/io/field_h5.h). */
#include "solver/io/field_h5.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "solver/base/output_file.h"
#include "solver/base/version.h"
#include "solver/io/h5_util.h"

/* ---- reading the solution --------------------------------------------------------------------- */

static int read_complex(hid_t f, const char *path, const char *name, size_t n, double complex **out, gf_error *err)
{
    *out = NULL;
    if (!gf_h5_exists(f, name))
        return GF_ERROR(err, GF_EPARSE,
                        "%s: no %s: the table was solved without the per-panel potentials (bem.keep_solution = "
                        "true stores them) or comes from another code",
                        path, name);
    long have = gf_h5_dataset_size(f, name);
    if (have < 0 || (size_t)have != n)
        return GF_ERROR(err, GF_EPARSE, "%s: %s has %ld values, expected %zu (frequencies x modes or headings x panels)",
                        path, name, have, n);
    double complex *a = gf_malloc(n ? n : 1, sizeof *a, err);
    if (!a)
        return err->code;
    hid_t ct = H5Tcreate(H5T_COMPOUND, sizeof(double complex));
    H5Tinsert(ct, "r", 0, H5T_NATIVE_DOUBLE);
    H5Tinsert(ct, "i", sizeof(double), H5T_NATIVE_DOUBLE);
    hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    int ok = d >= 0 && (n == 0 || H5Dread(d, ct, H5S_ALL, H5S_ALL, H5P_DEFAULT, a) >= 0);
    if (d >= 0)
        H5Dclose(d);
    H5Tclose(ct);
    if (!ok) {
        free(a);
        return GF_ERROR(err, GF_EPARSE, "%s: %s cannot be read as complex {r, i}", path, name);
    }
    for (size_t i = 0; i < n; i++)
        if (!isfinite(creal(a[i])) || !isfinite(cimag(a[i]))) {
            free(a);
            return GF_ERROR(err, GF_EPARSE, "%s: %s value %zu is not finite", path, name, i + 1);
        }
    *out = a;
    return GF_OK;
}

int gf_field_read_solution_h5(const char *path, const gf_mesh *mesh, const gf_hydro *hydro,
                              double complex **radiation_potential, double complex **diffraction_potential,
                              gf_error *err)
{
    *radiation_potential = *diffraction_potential = NULL;
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    hid_t f = access(path, R_OK) == 0 ? H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT) : -1;
    int rc = GF_OK;
    if (f < 0) {
        rc = GF_ERROR(err, GF_EIO, "%s: cannot open as HDF5", path);
    } else {
        size_t np = (size_t)mesh->npanel, nf = (size_t)hydro->nfreq, nh = (size_t)hydro->nheading;
        rc = read_complex(f, path, "/gyroflume/solution/radiation_potential", nf * 6 * np, radiation_potential, err);
        if (rc == GF_OK)
            rc = read_complex(f, path, "/gyroflume/solution/diffraction_potential", nf * nh * np,
                              diffraction_potential, err);
        H5Fclose(f);
    }
    gf_h5_restore(&quiet);
    if (rc) {
        gf_free_ptr(radiation_potential);
        gf_free_ptr(diffraction_potential);
    }
    return rc;
}

int gf_field_read_case_hash_h5(const char *path, char hash[65])
{
    hash[0] = 0;
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    int found = 0;
    hid_t f = access(path, R_OK) == 0 ? H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT) : -1;
    if (f >= 0) {
        const char *name = "/gyroflume/provenance/case_hash";
        hid_t d = gf_h5_exists(f, name) ? H5Dopen2(f, name, H5P_DEFAULT) : -1;
        hid_t t = d >= 0 ? H5Dget_type(d) : -1;
        if (t >= 0 && H5Tget_class(t) == H5T_STRING && !H5Tis_variable_str(t) && H5Tget_size(t) <= 65) {
            char buf[66] = {0};
            hid_t mt = H5Tcopy(t);
            if (H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0 && strlen(buf) == 64) {
                memcpy(hash, buf, 65);
                found = 1;
            }
            H5Tclose(mt);
        }
        if (t >= 0)
            H5Tclose(t);
        if (d >= 0)
            H5Dclose(d);
        H5Fclose(f);
    }
    gf_h5_restore(&quiet);
    return found;
}

/* ---- writing ---------------------------------------------------------------------------------- */

enum { NWAVE = 3, NQTY = 3 }; /* incident, diffraction, radiation x elevation, pressure, velocity */
static const char *const wave_name[NWAVE] = {"incident", "diffraction", "radiation"};
static const char *const qty_name[NQTY] = {"elevation", "pressure", "velocity"};

struct gf_field_h5 {
    gf_output out;
    hid_t file, lcpl;
    gf_field_h5_info info;
    char path[PATH_MAX];
    hid_t dset[2][NWAVE][NQTY][2]; /* [set][wave][quantity][re, im], -1 when not written */
    double *buf;                   /* one frequency's largest slab */
    size_t buf_len;
};

static long nrhs_of(const gf_field_h5 *w, int wave) { return wave == 2 ? 6 : w->info.hydro->nheading; }

size_t gf_field_h5_bytes(const gf_field_h5_info *info)
{
    size_t per = 0, nf = (size_t)info->hydro->nfreq, nh = (size_t)info->hydro->nheading;
    for (int s = 0; s < info->nset; s++)
        per += (size_t)info->set[s].n * (2 * nh + 6) * 5 * 2 * sizeof(double);
    return nf * per + ((size_t)4 << 20);
}

static const char *units_of(int wave, int q)
{
    static const char *const u[NWAVE][NQTY] = {
        {"m/m", "Pa/m", "(m/s)/m"},
        {"m/m", "Pa/m", "(m/s)/m"},
        {"m per m/s (modes 1-3), m per rad/s (modes 4-6)", "Pa per m/s (modes 1-3), Pa per rad/s (modes 4-6)",
         "(m/s) per m/s (modes 1-3), (m/s) per rad/s (modes 4-6)"}};
    return u[wave][q];
}

static int create_fields(gf_field_h5 *w, int s, const char *prefix)
{
    const gf_field_set *set = &w->info.set[s];
    int nf = w->info.hydro->nfreq;
    for (int wave = 0; wave < NWAVE; wave++)
        for (int q = 0; q < NQTY; q++)
            for (int c = 0; c < 2; c++)
                w->dset[s][wave][q][c] = -1;
    for (int wave = 0; wave < NWAVE; wave++)
        for (int q = 0; q < NQTY; q++) {
            if (q == 0 && set->kind == GF_FIELD_SET_SLICE)
                continue; /* no free surface on a vertical slice below it */
            if (q == 2 && w->info.no_velocity)
                continue;
            hsize_t dims[6];
            int rank = 0;
            dims[rank++] = (hsize_t)nf;
            dims[rank++] = (hsize_t)nrhs_of(w, wave);
            if (set->kind == GF_FIELD_SET_POINTS) {
                dims[rank++] = (hsize_t)set->n;
            } else {
                dims[rank++] = (hsize_t)set->n1;
                dims[rank++] = (hsize_t)set->n0;
            }
            if (q == 2)
                dims[rank++] = 3;
            for (int c = 0; c < 2; c++) {
                char name[256], desc[512];
                snprintf(name, sizeof name, "%s/%s/%s/%s", prefix, wave_name[wave], qty_name[q], c ? "im" : "re");
                snprintf(desc, sizeof desc,
                         "%s part of the complex %s %s of the %s wave [frequency][%s][%s]%s; exp(+i w t)%s",
                         c ? "imaginary" : "real",
                         q == 0 ? "free-surface elevation" : q == 1 ? "dynamic pressure" : "velocity (u, v, w)",
                         wave == 2 ? "per unit velocity amplitude of each mode" : "per unit wave amplitude",
                         wave == 0 ? "incident" : wave == 1 ? "scattered" : "radiated",
                         wave == 2 ? "mode" : "heading",
                         set->kind == GF_FIELD_SET_POINTS ? "point" : set->kind == GF_FIELD_SET_GRID ? "y][x" : "z][s",
                         q == 2 ? "[component]" : "",
                         "; NaN at points not in the water (class)");
                hid_t sp = H5Screate_simple(rank, dims, NULL);
                hid_t d = sp < 0 ? -1 : H5Dcreate2(w->file, name, H5T_NATIVE_DOUBLE, sp, w->lcpl, H5P_DEFAULT, H5P_DEFAULT);
                if (sp >= 0)
                    H5Sclose(sp);
                if (d < 0 || gf_h5_attr_string(d, "units", units_of(wave, q)) < 0 ||
                    gf_h5_attr_string(d, "description", desc) < 0) {
                    if (d >= 0)
                        H5Dclose(d);
                    return -1;
                }
                w->dset[s][wave][q][c] = d;
            }
        }
    return 0;
}

static int write_doubles(gf_field_h5 *w, const char *name, int rank, const hsize_t *dims, const double *data,
                         const char *units, const char *desc, gf_error *err)
{
    int rc = gf_h5_write_dataset(w->file, name, H5T_NATIVE_DOUBLE, rank, dims, data, w->lcpl, units, desc);
    if (rc == GF_H5_ENONFINITE) {
        long n = 1;
        for (int k = 0; k < rank; k++)
            n *= (long)dims[k];
        return gf_h5_check_finite(w->path, name, data, n, err);
    }
    return rc ? GF_ERROR(err, GF_ELIB, "%s: HDF5 cannot write %s", w->path, name) : GF_OK;
}

static int write_set_axes(gf_field_h5 *w, int s, const char *prefix, gf_error *err)
{
    const gf_field_set *set = &w->info.set[s];
    char name[256];
    int rc = GF_OK;
    if (set->kind == GF_FIELD_SET_POINTS) {
        hsize_t d[2] = {(hsize_t)set->n, 3};
        snprintf(name, sizeof name, "%s/points/xyz", prefix);
        rc = write_doubles(w, name, 2, d, (const double *)set->xyz, "m", "field points x, y, z", err);
    } else {
        int grid = set->kind == GF_FIELD_SET_GRID;
        hsize_t d0[1] = {(hsize_t)set->n0}, d1[1] = {(hsize_t)set->n1};
        snprintf(name, sizeof name, "%s/grid/%s", prefix, grid ? "x" : "s");
        rc = write_doubles(w, name, 1, d0, set->axis0, "m",
                           grid ? "grid x (the last axis of the fields), z = 0" : "horizontal coordinate along the slice "
                                                                                   "(the last axis of the fields)",
                           err);
        snprintf(name, sizeof name, "%s/grid/%s", prefix, grid ? "y" : "z");
        if (!rc)
            rc = write_doubles(w, name, 1, d1, set->axis1, "m",
                               grid ? "grid y (the axis before the last)" : "depth z of the slice's rows (the axis "
                                                                            "before the last), 0 down to the bed",
                               err);
        if (!rc && !grid) {
            snprintf(name, sizeof name, "%s/grid/plane", prefix);
            if (gf_h5_write_string(w->file, name, set->plane, w->lcpl, "the vertical plane of the slice") < 0)
                rc = GF_ERROR(err, GF_ELIB, "%s: HDF5 cannot write %s", w->path, name);
        }
    }
    if (rc)
        return rc;
    unsigned char *c8 = (unsigned char *)set->cls;
    hsize_t dn[2];
    int rank = 1;
    if (set->kind == GF_FIELD_SET_POINTS) {
        dn[0] = (hsize_t)set->n;
    } else {
        dn[0] = (hsize_t)set->n1;
        dn[1] = (hsize_t)set->n0;
        rank = 2;
    }
    snprintf(name, sizeof name, "%s/class", prefix);
    if (gf_h5_write_dataset(w->file, name, H5T_NATIVE_UCHAR, rank, dn, c8, w->lcpl, "",
                            "0 water, 1 inside the hull, 2 under the hull (z = 0 within the waterline), 3 on the hull "
                            "surface; the fields are NaN where it is not 0") < 0)
        return GF_ERROR(err, GF_ELIB, "%s: HDF5 cannot write %s", w->path, name);
    return GF_OK;
}

static int write_header(gf_field_h5 *w, gf_error *err)
{
    const gf_hydro *h = w->info.hydro;
    hsize_t df[1] = {(hsize_t)h->nfreq}, dh[1] = {(hsize_t)h->nheading};
    int rc = write_doubles(w, "/w", 1, df, h->omega, "rad/s", "wave circular frequencies", err);
    if (!rc)
        rc = write_doubles(w, "/wave_dir", 1, dh, h->heading, "deg",
                           "wave headings: the direction the waves travel, from +x counter-clockwise", err);
    if (!rc)
        rc = write_doubles(w, "/simulation_parameters/rho", 0, NULL, &h->rho, "kg/m^3", "water density", err);
    if (!rc)
        rc = write_doubles(w, "/simulation_parameters/g", 0, NULL, &h->g, "m/s^2", "gravitational acceleration", err);
    if (!rc) {
        if (isinf(h->depth)) {
            if (gf_h5_write_string(w->file, "/simulation_parameters/water_depth", "infinite", w->lcpl,
                                   "water depth: deep water") < 0)
                rc = GF_ERROR(err, GF_ELIB, "%s: HDF5 cannot write the depth", w->path);
        } else {
            rc = write_doubles(w, "/simulation_parameters/water_depth", 0, NULL, &h->depth, "m",
                               "water depth (sea bed at z = -h)", err);
        }
    }
    struct {
        const char *name, *value, *desc;
    } prov[] = {{"/provenance/version", gf_version(), "gyroflume version"},
                {"/provenance/git_rev", gf_source_revision(), "source revision (git describe)"},
                {"/provenance/hydro", w->info.hydro_path, "the hydro.h5 whose panel solution the fields come from"},
                {"/provenance/hydro_sha256", w->info.hydro_sha256, "SHA-256 of that file's bytes"},
                {"/provenance/case_hash", w->info.case_hash, "SHA-256 of the case text of that hydro.h5"},
                {"/provenance/command", w->info.command, "the points asked for"},
                {"/provenance/conventions",
                 "exp(+i w t); heading = direction the waves travel (deg, from +x counter-clockwise); incident wave of "
                 "unit amplitude with its crest at the origin at t = 0; elevation eta = -(i w / g) phi at z = 0, "
                 "pressure p = -i w rho phi, velocity grad phi; radiation per unit velocity amplitude of each mode "
                 "about the reference point of the hydro.h5",
                 "sign and time conventions"}};
    for (size_t k = 0; !rc && k < sizeof prov / sizeof *prov; k++)
        if (prov[k].value && gf_h5_write_string(w->file, prov[k].name, prov[k].value, w->lcpl, prov[k].desc) < 0)
            rc = GF_ERROR(err, GF_ELIB, "%s: HDF5 cannot write %s", w->path, prov[k].name);
    return rc;
}

static void close_all(gf_field_h5 *w)
{
    for (int s = 0; s < 2; s++)
        for (int wave = 0; wave < NWAVE; wave++)
            for (int q = 0; q < NQTY; q++)
                for (int c = 0; c < 2; c++)
                    if (w->dset[s][wave][q][c] >= 0) {
                        H5Dclose(w->dset[s][wave][q][c]);
                        w->dset[s][wave][q][c] = -1;
                    }
    if (w->lcpl >= 0)
        H5Pclose(w->lcpl);
    w->lcpl = -1;
}

void gf_field_h5_abort(gf_field_h5 **wp)
{
    if (!wp || !*wp)
        return;
    gf_field_h5 *w = *wp;
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    close_all(w);
    if (w->file >= 0)
        H5Fclose(w->file);
    gf_h5_restore(&quiet);
    gf_output_abort(&w->out);
    free(w->buf);
    free(w);
    *wp = NULL;
}

int gf_field_h5_begin(const char *path, const gf_field_h5_info *info, gf_field_h5 **out, gf_error *err)
{
    *out = NULL;
    if (!info || info->nset < 1 || info->nset > 2)
        return GF_ERROR(err, GF_EINVAL, "%s: field.h5 takes one or two point sets", path);
    gf_field_h5 *w = gf_calloc(1, sizeof *w, err);
    if (!w)
        return err->code;
    memset(w->dset, 0xff, sizeof w->dset); /* -1 */
    w->file = w->lcpl = -1;
    w->info = *info;
    snprintf(w->path, sizeof w->path, "%s", path);
    gf_output_init(&w->out);
    size_t most = 0;
    for (int s = 0; s < info->nset; s++)
        most = most > (size_t)info->set[s].n ? most : (size_t)info->set[s].n;
    w->buf_len = most * (size_t)(info->hydro->nheading > 6 ? info->hydro->nheading : 6) * 3;
    w->buf = gf_malloc(w->buf_len ? w->buf_len : 1, sizeof *w->buf, err);
    int rc = w->buf ? gf_output_begin(path, &w->out, err) : err->code;
    if (rc) {
        gf_field_h5_abort(&w);
        return rc;
    }
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    w->file = gf_h5_create_memory(w->out.tmp);
    if (w->file < 0)
        rc = GF_ERROR(err, GF_ELIB, "%s: HDF5 cannot create the file", path);
    if (!rc) {
        w->lcpl = H5Pcreate(H5P_LINK_CREATE);
        H5Pset_create_intermediate_group(w->lcpl, 1);
        rc = write_header(w, err);
    }
    for (int s = 0; !rc && s < info->nset; s++) {
        const char *prefix = info->set[s].kind == GF_FIELD_SET_SLICE ? "/slice" : "";
        rc = write_set_axes(w, s, prefix, err);
        if (!rc && create_fields(w, s, prefix) < 0)
            rc = GF_ERROR(err, GF_ELIB, "%s: HDF5 cannot create the field datasets", path);
    }
    gf_h5_restore(&quiet);
    if (rc) {
        gf_field_h5_abort(&w);
        return rc;
    }
    *out = w;
    return GF_OK;
}

/* The slab of one frequency: check the values of the points in the water, then write the real
 * and the imaginary parts. */
static int write_slab(gf_field_h5 *w, int s, int wave, int q, int ifreq, const double complex *v, gf_error *err)
{
    const gf_field_set *set = &w->info.set[s];
    long nr = nrhs_of(w, wave), n = set->n, nc = q == 2 ? 3 : 1;
    for (long r = 0; r < nr; r++)
        for (long i = 0; i < n; i++) {
            if (set->cls[i] != GF_FIELD_WATER)
                continue;
            if (q == 0 && set->xyz[i][2] < 0)
                continue; /* no elevation below z = 0 */
            for (long c = 0; c < nc; c++) {
                double complex z = v[(r * n + i) * nc + c];
                if (!isfinite(creal(z)) || !isfinite(cimag(z)))
                    return GF_ERROR(err, GF_ENUMERIC,
                                    "%s: the %s %s at point %ld (%g, %g, %g), frequency %d, %s %ld is not finite",
                                    w->path, wave_name[wave], qty_name[q], i + 1, set->xyz[i][0], set->xyz[i][1],
                                    set->xyz[i][2], ifreq + 1, wave == 2 ? "mode" : "heading", r + 1);
            }
        }
    size_t len = (size_t)(nr * n * nc);
    hsize_t start[5] = {(hsize_t)ifreq, 0, 0, 0, 0}, count[5];
    int rank = 0;
    count[rank++] = 1;
    count[rank++] = (hsize_t)nr;
    if (set->kind == GF_FIELD_SET_POINTS) {
        count[rank++] = (hsize_t)n;
    } else {
        count[rank++] = (hsize_t)set->n1;
        count[rank++] = (hsize_t)set->n0;
    }
    if (q == 2)
        count[rank++] = 3;
    for (int c = 0; c < 2; c++) {
        for (size_t k = 0; k < len; k++)
            w->buf[k] = c ? cimag(v[k]) : creal(v[k]);
        hid_t d = w->dset[s][wave][q][c];
        hid_t fs = H5Dget_space(d);
        hid_t ms = H5Screate_simple(rank, count, NULL);
        int ok = fs >= 0 && ms >= 0 && H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL) >= 0 &&
                 H5Dwrite(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, w->buf) >= 0;
        if (ms >= 0)
            H5Sclose(ms);
        if (fs >= 0)
            H5Sclose(fs);
        if (!ok)
            return GF_ERROR(err, GF_ELIB, "%s: HDF5 cannot write the %s %s of frequency %d", w->path, wave_name[wave],
                            qty_name[q], ifreq + 1);
    }
    return GF_OK;
}

int gf_field_h5_write(gf_field_h5 *w, int iset, int ifreq, const gf_field_values *v, gf_error *err)
{
    if (iset < 0 || iset >= w->info.nset || ifreq < 0 || ifreq >= w->info.hydro->nfreq)
        return GF_ERROR(err, GF_EINVAL, "%s: set %d, frequency %d out of range", w->path, iset, ifreq);
    const double complex *a[NWAVE][NQTY] = {
        {v->incident_elevation, v->incident_pressure, v->incident_velocity},
        {v->diffraction_elevation, v->diffraction_pressure, v->diffraction_velocity},
        {v->radiation_elevation, v->radiation_pressure, v->radiation_velocity}};
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    int rc = GF_OK;
    for (int wave = 0; !rc && wave < NWAVE; wave++)
        for (int q = 0; !rc && q < NQTY; q++) {
            if (w->dset[iset][wave][q][0] < 0)
                continue;
            if (!a[wave][q])
                rc = GF_ERROR(err, GF_EINVAL, "%s: no %s %s given for frequency %d", w->path, wave_name[wave],
                              qty_name[q], ifreq + 1);
            else
                rc = write_slab(w, iset, wave, q, ifreq, a[wave][q], err);
        }
    gf_h5_restore(&quiet);
    return rc;
}

int gf_field_h5_commit(gf_field_h5 **wp, gf_error *err)
{
    gf_field_h5 *w = *wp;
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    close_all(w);
    hid_t f = w->file;
    w->file = -1;
    int rc = gf_h5_save(f, &w->out, err);
    gf_h5_restore(&quiet);
    if (rc == GF_OK)
        rc = gf_output_commit(&w->out, err);
    gf_field_h5_abort(wp);
    return rc;
}

/* ---- reading a field.h5 ----------------------------------------------------------------------- */

void gf_field_file_release(gf_field_file *f)
{
    free(f->w);
    free(f->wave_dir);
    free(f->x);
    free(f->y);
    memset(f, 0, sizeof *f);
}

/* A 1-D dataset of doubles read whole into a new array of *n values; NULL when missing or empty. */
static double *read_axis(hid_t f, const char *name, long *n, gf_error *err)
{
    *n = gf_h5_dataset_size(f, name);
    if (*n < 1)
        return NULL;
    double *a = gf_malloc((size_t)*n, sizeof *a, err);
    if (a && gf_h5_read_doubles(f, name, a)) {
        free(a);
        a = NULL;
    }
    return a;
}

int gf_field_file_read(const char *path, gf_field_file *fd, gf_error *err)
{
    memset(fd, 0, sizeof *fd);
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        gf_h5_restore(&quiet);
        return GF_ERROR(err, GF_EIO, "%s: cannot open as HDF5", path);
    }
    int rc = GF_OK;
    long nf = 0, nh = 0, nx = 0, ny = 0;
    fd->w = read_axis(f, "/w", &nf, err);
    fd->wave_dir = read_axis(f, "/wave_dir", &nh, err);
    if (!fd->w || !fd->wave_dir || !gf_h5_exists(f, "/class")) {
        rc = GF_ERROR(err, GF_EPARSE, "%s: not a field.h5 (no /w, /wave_dir or /class)", path);
        goto out;
    }
    fd->nf = (int)nf, fd->nh = (int)nh;
    fd->has_slice = gf_h5_exists(f, "/slice/class");
    if (gf_h5_exists(f, "/grid/x")) {
        fd->kind = GF_FIELD_SET_GRID;
        fd->x = read_axis(f, "/grid/x", &nx, err);
        fd->y = read_axis(f, "/grid/y", &ny, err);
        if (!fd->x || !fd->y) {
            rc = GF_ERROR(err, GF_EPARSE, "%s: cannot read /grid/x and /grid/y", path);
            goto out;
        }
        fd->nx = (int)nx, fd->ny = (int)ny;
    } else if (gf_h5_exists(f, "/points/xyz")) {
        fd->kind = GF_FIELD_SET_POINTS;
        long n3 = gf_h5_dataset_size(f, "/points/xyz");
        fd->nx = (int)(n3 / 3), fd->ny = 1;
    } else {
        rc = GF_ERROR(err, GF_EPARSE, "%s: a field.h5 without /grid/x or /points/xyz", path);
        goto out;
    }
    fd->npoint = (long)fd->nx * fd->ny;
    if (gf_h5_dataset_size(f, "/class") != fd->npoint)
        rc = GF_ERROR(err, GF_EPARSE, "%s: /class has %ld values, the points are %ld", path,
                      gf_h5_dataset_size(f, "/class"), fd->npoint);
out:
    H5Fclose(f);
    gf_h5_restore(&quiet);
    if (rc)
        gf_field_file_release(fd);
    return rc;
}

/* Block [ifreq][index][points] of the 3-D view [nf][n1][npoint] of dataset name into out. */
static int read_block(hid_t f, const char *name, hsize_t nf, hsize_t n1, hsize_t np, int ifreq, int index,
                      double *out)
{
    hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    if (d < 0)
        return -1;
    hid_t s = H5Dget_space(d);
    int rank = H5Sget_simple_extent_ndims(s), bad = rank < 3 || rank > 4;
    hsize_t dims[4] = {0, 0, 0, 0}, start[4] = {(hsize_t)ifreq, (hsize_t)index, 0, 0}, count[4] = {1, 1, 1, 1};
    if (!bad) {
        H5Sget_simple_extent_dims(s, dims, NULL);
        hsize_t n = 1;
        for (int i = 2; i < rank; i++)
            n *= (count[i] = dims[i]);
        bad = dims[0] != nf || dims[1] != n1 || n != np;
    }
    hid_t m = bad ? -1 : H5Screate_simple(1, &np, NULL);
    if (!bad)
        bad = H5Sselect_hyperslab(s, H5S_SELECT_SET, start, NULL, count, NULL) < 0 ||
              H5Dread(d, H5T_NATIVE_DOUBLE, m, s, H5P_DEFAULT, out) < 0;
    if (m >= 0)
        H5Sclose(m);
    H5Sclose(s);
    H5Dclose(d);
    return bad ? -1 : 0;
}

int gf_field_file_values(const char *path, const gf_field_file *fd, const char *wave, const char *quantity, int ifreq,
                         int index, double *re, double *im, gf_error *err)
{
    int radiation = strcmp(wave, "radiation") == 0;
    int n1 = radiation ? 6 : fd->nh;
    if (ifreq < 0 || ifreq >= fd->nf || index < 0 || index >= n1)
        return GF_ERROR(err, GF_EINVAL, "%s: %s %s: frequency %d of 0..%d, %s %d of 0..%d", path, wave, quantity, ifreq,
                        fd->nf - 1, radiation ? "mode" : "heading", index, n1 - 1);
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    int rc = GF_OK;
    if (f < 0) {
        rc = GF_ERROR(err, GF_EIO, "%s: cannot open as HDF5", path);
    } else {
        char nre[128], nim[128];
        snprintf(nre, sizeof nre, "/%s/%s/re", wave, quantity);
        snprintf(nim, sizeof nim, "/%s/%s/im", wave, quantity);
        if (!gf_h5_exists(f, nre) || !gf_h5_exists(f, nim))
            rc = GF_ERROR(err, GF_EPARSE, "%s: no /%s/%s", path, wave, quantity);
        else if (read_block(f, nre, (hsize_t)fd->nf, (hsize_t)n1, (hsize_t)fd->npoint, ifreq, index, re) ||
                 read_block(f, nim, (hsize_t)fd->nf, (hsize_t)n1, (hsize_t)fd->npoint, ifreq, index, im))
            rc = GF_ERROR(err, GF_EPARSE, "%s: cannot read /%s/%s [%d][%d] (expected [%d][%d][%ld points])", path,
                          wave, quantity, ifreq, index, fd->nf, n1, fd->npoint);
        H5Fclose(f);
    }
    gf_h5_restore(&quiet);
    return rc;
}
