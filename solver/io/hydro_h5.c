/* hydro.h5 reader and writer (BEMIO layout) and the WAMIT .1/.3/.hst writers.
 * See solver/io/hydro_h5.h for the layout. */
#include "solver/io/hydro_h5.h"

#include <errno.h>
#include <limits.h>
#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "solver/base/version.h"
#include "solver/io/h5_util.h"
#include "solver/io/radiation_groups.h"

/* ---------------------------------------------------------------- writing helpers */

typedef struct h5w {
    hid_t file;
    hid_t lcpl;    /* link creation: create intermediate groups */
    hid_t ctype;   /* compound {r, i} */
    const char *path;
    gf_error *err;
    int failed;
} h5w;

/* The h5w's error for a failed gf_h5_write_dataset or gf_h5_write_string (rc < 0) of name. */
static void write_failed(h5w *w, int rc, const char *what, const char *name)
{
    if (rc == GF_H5_ENONFINITE)
        GF_ERROR(w->err, GF_ENUMERIC, "%s: %s '%s' holds a value that is not finite: refusing to write it", w->path,
                 what, name);
    else if (rc == GF_H5_EATTRIBUTE)
        GF_ERROR(w->err, GF_ELIB, "%s: cannot write the attributes of '%s'", w->path, name);
    else
        GF_ERROR(w->err, GF_ELIB, "%s: cannot write %s '%s'", w->path, what, name);
    w->failed = 1;
}

/* A dataset of rank dims of the given memory type, with units and description. */
static void write_array(h5w *w, const char *name, hid_t type, int rank, const hsize_t *dims, const void *data,
                        const char *units, const char *description)
{
    if (w->failed)
        return;
    int rc = gf_h5_write_dataset(w->file, name, type, rank, dims, data, w->lcpl, units, description);
    if (rc)
        write_failed(w, rc, "dataset", name);
}

static void write_doubles(h5w *w, const char *name, int rank, const hsize_t *dims, const double *data,
                          const char *units, const char *description)
{
    write_array(w, name, H5T_NATIVE_DOUBLE, rank, dims, data, units, description);
}

static void write_scalar(h5w *w, const char *name, double v, const char *units, const char *description)
{
    write_doubles(w, name, 0, NULL, &v, units, description);
}

static void write_string(h5w *w, const char *name, const char *value, const char *description)
{
    if (w->failed)
        return;
    int rc = gf_h5_write_string(w->file, name, value, w->lcpl, description);
    if (rc)
        write_failed(w, rc, "string dataset", name);
}

/* [6][6][Nf] (C order) from [Nf][6][6], each frequency's matrix times scale[f] (NULL: 1). */
static void transpose_f66(const double *src, const double *scale, double *dst, int nf)
{
    for (int f = 0; f < nf; f++)
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++)
                dst[((long)i * 6 + j) * nf + f] = src[gf_hydro_ij(f, i, j)] * (scale ? scale[f] : 1.0);
}

/* Write {re, im, mag, phase}[6][Nh][Nf] of scale x[Nf][Nh][6] under group. */
static void write_excitation(h5w *w, const gf_hydro *h, const double complex *x, double scale, const char *group,
                             const char *what, double *buf)
{
    int nf = h->nfreq, nh = h->nheading;
    hsize_t dims[3] = {6, (hsize_t)nh, (hsize_t)nf};
    const char *part[4] = {"re", "im", "mag", "phase"};
    int normalised = scale != 1.0;
    for (int p = 0; p < 4; p++) {
        for (int m = 0; m < 6; m++)
            for (int b = 0; b < nh; b++)
                for (int f = 0; f < nf; f++) {
                    double complex v = x[gf_hydro_fhm(h, f, b, m)] * scale;
                    double out = p == 0 ? creal(v) : p == 1 ? cimag(v) : p == 2 ? cabs(v) : carg(v);
                    buf[((long)m * nh + b) * nf + f] = out;
                }
        char name[256], desc[640];
        snprintf(name, sizeof name, "%s/%s", group, part[p]);
        snprintf(desc, sizeof desc,
                 "%s per unit wave amplitude%s, %s, [mode 1..6][heading][frequency]; exp(+i w t), phase relative to "
                 "the incident crest at the origin",
                 what,
                 p == 3        ? ""
                 : normalised ? " (normalized by rho g: X/(rho g), as BEMIO's normalizeBEM)"
                              : " (dimensional)",
                 p == 0 ? "real part" : p == 1 ? "imaginary part" : p == 2 ? "magnitude" : "phase atan2(im, re)");
        write_doubles(w, name, 3, dims, buf,
                      p == 3       ? "rad"
                      : normalised ? "m^2/m (modes 1-3), m^3/m (modes 4-6): X/(rho g)"
                                   : "N/m (modes 1-3), N m/m (modes 4-6)",
                      desc);
    }
}

static void write_complex(h5w *w, const char *name, int rank, const hsize_t *dims, const double complex *data,
                          const char *units, const char *description)
{
    write_array(w, name, w->ctype, rank, dims, data, units, description);
}

/* /simulation_parameters and /bem_data: g, rho, frequencies, periods, headings, depth, code. */
static void write_parameters(h5w *w, const gf_hydro *h, const gf_hydro_h5_extras *ex, double *buf)
{
    int nf = h->nfreq, nh = h->nheading;
    hsize_t d1[1];
    write_scalar(w, "/simulation_parameters/scaled", 0.0, "1",
                 "0, as WEC-Sim's writeBEMIOH5 writes it: the coefficients of /body1 are not multiplied by rho and "
                 "g but normalized (added mass / rho, radiation damping / (rho w), excitation / (rho g), restoring / "
                 "(rho g), radiation impulse response and state-space C, D / rho, excitation impulse response / "
                 "(rho g)), and WEC-Sim's bodyClass multiplies them back; the dimensional values are under "
                 "/gyroflume/dimensional");
    write_scalar(w, "/simulation_parameters/g", h->g, "m/s^2", "gravitational acceleration");
    write_scalar(w, "/simulation_parameters/rho", h->rho, "kg/m^3", "water density");
    d1[0] = (hsize_t)nf;
    write_doubles(w, "/simulation_parameters/w", 1, d1, h->omega, "rad/s", "wave circular frequencies");
    for (int f = 0; f < nf; f++)
        buf[f] = 2 * M_PI / h->omega[f];
    write_doubles(w, "/simulation_parameters/T", 1, d1, buf, "s", "wave periods 2 pi / w");
    d1[0] = (hsize_t)nh;
    write_doubles(w, "/simulation_parameters/wave_dir", 1, d1, h->heading, "deg",
                  "wave headings: direction the waves travel, from +x counter-clockwise (180 = head seas)");
    if (isinf(h->depth))
        write_string(w, "/simulation_parameters/water_depth", "infinite", "water depth: deep water");
    else
        write_scalar(w, "/simulation_parameters/water_depth", h->depth, "m", "water depth (sea bed at z = -h)");
    char code[128];
    snprintf(code, sizeof code, "gyroflume %s", ex && ex->version ? ex->version : gf_version());
    write_string(w, "/bem_data/code", code, "BEM code that produced the file");
}

/* /body1/properties: name, centres of gravity and buoyancy, volume, degrees of freedom. */
static void write_body(h5w *w, const gf_hydro *h, const gf_hydro_h5_extras *ex)
{
    hsize_t d1[1];
    write_string(w, "/body1/properties/name", ex && ex->body_name ? ex->body_name : "body", "body name");
    write_scalar(w, "/body1/properties/body_number", 1.0, "1", "body number");
    d1[0] = 3;
    write_doubles(w, "/body1/properties/cg", 1, d1, h->cg, "m", "centre of gravity (x forward, y port, z up)");
    write_doubles(w, "/body1/properties/cb", 1, d1, h->cb, "m", "centre of buoyancy");
    write_scalar(w, "/body1/properties/disp_vol", h->volume, "m^3", "displaced volume");
    write_scalar(w, "/body1/properties/dof", 6.0, "1", "degrees of freedom");
    write_scalar(w, "/body1/properties/dof_start", 1.0, "1", "first degree of freedom (1-based)");
    write_scalar(w, "/body1/properties/dof_end", 6.0, "1", "last degree of freedom (1-based)");
}

/* group (/body1/hydro_coeffs normalised as BEMIO, or its dimensional copy under
 * /gyroflume/dimensional): restoring, added mass, radiation damping, the excitations and, when
 * given, the radiation and excitation impulse responses and the radiation state space. */
static void write_coefficients(h5w *w, const gf_hydro *h, const gf_hydro_h5_extras *ex, const char *group,
                               int normalised, double *buf)
{
    int nf = h->nfreq;
    hsize_t d2[2], d3[3];
    char name[256];
    double rho = h->rho, rg = h->rho * h->g;
    double sa = normalised ? 1.0 / rho : 1.0, sx = normalised ? 1.0 / rg : 1.0;
    double *sb = buf + 36L * nf; /* per-frequency factors of B: 1 / (rho w) */
    for (int f = 0; f < nf; f++)
        sb[f] = normalised ? 1.0 / (rho * h->omega[f]) : 1.0;
    const char *mass_units = normalised ? "m^3, m^4, m^5 by mode pair: A/rho" : "kg, kg m, kg m^2 by mode pair";
    const char *norm_a = normalised ? " (normalized by rho: A/rho, as BEMIO's normalizeBEM)" : " (dimensional)";
    d2[0] = d2[1] = 6;
    double Cs[36], Ai[36];
    for (int q = 0; q < 36; q++)
        Cs[q] = h->restoring[q] / (normalised ? rg : 1.0);
    snprintf(name, sizeof name, "%s/linear_restoring_stiffness", group);
    char desc[512];
    snprintf(desc, sizeof desc, "hydrostatic and gravity restoring matrix C[i][j] about the reference point%s",
             normalised ? " (normalized by rho g: C/(rho g), as BEMIO's normalizeBEM)" : " (dimensional)");
    write_doubles(w, name, 2, d2, Cs, normalised ? "m^2, m^3, m^4 by mode pair: C/(rho g)" : "N/m, N, N m/rad by mode pair",
                  desc);
    d3[0] = d3[1] = 6;
    d3[2] = (hsize_t)nf;
    transpose_f66(h->added_mass, NULL, buf, nf);
    for (long k = 0; k < 36L * nf; k++)
        buf[k] *= sa;
    snprintf(name, sizeof name, "%s/added_mass/all", group);
    snprintf(desc, sizeof desc, "added mass A[i][j][frequency]%s: force in mode i per unit acceleration in mode j",
             norm_a);
    write_doubles(w, name, 3, d3, buf, mass_units, desc);
    const double *ainf = h->has_limits ? h->added_mass_inf : h->added_mass + (nf > 0 ? (long)(nf - 1) * 36 : 0);
    for (int q = 0; q < 36; q++)
        Ai[q] = ainf[q] * sa;
    snprintf(name, sizeof name, "%s/added_mass/inf_freq", group);
    snprintf(desc, sizeof desc, "%s%s",
             h->has_limits ? "infinite-frequency added mass A(w = inf), solved with phi = 0 on z = 0"
                           : "APPROXIMATION: infinite-frequency limit not computed; the added mass at the highest "
                             "frequency is stored",
             norm_a);
    write_doubles(w, name, 2, d2, Ai, mass_units, desc);
    transpose_f66(h->damping, sb, buf, nf);
    snprintf(name, sizeof name, "%s/radiation_damping/all", group);
    snprintf(desc, sizeof desc, "radiation damping B[i][j][frequency]%s",
             normalised ? " (normalized by rho w: B/(rho w), as BEMIO's normalizeBEM)" : " (dimensional)");
    write_doubles(w, name, 3, d3, buf,
                  normalised ? "m^3, m^4, m^5 by mode pair: B/(rho w)" : "N s/m, N s, N m s/rad by mode pair", desc);
    snprintf(name, sizeof name, "%s/excitation", group);
    write_excitation(w, h, h->excitation, sx, name, "total excitation (Froude-Krylov + scattering)", buf);
    snprintf(name, sizeof name, "%s/excitation/froude-krylov", group);
    write_excitation(w, h, h->froude_krylov, sx, name, "Froude-Krylov excitation (incident-wave pressure)", buf);
    snprintf(name, sizeof name, "%s/excitation/scattering", group);
    write_excitation(w, h, h->scattering, sx, name, "scattering (diffraction) excitation", buf);
    if (w->failed || !ex)
        return;
    gf_h5_scaling sc = {normalised ? 1.0 / rho : 1.0, sx, normalised};
    snprintf(name, sizeof name, "%s/radiation_damping", group);
    int bad = (ex->retardation || ex->state_space)
                  ? gf_radiation_groups_put(w->file, w->lcpl, name, h, ex->retardation, ex->state_space,
                                            ex->state_space_fit, &sc, !normalised)
                  : 0;
    if (bad) {
        GF_ERROR(w->err, bad & GF_H5_PUT_NONFINITE ? GF_ENUMERIC : GF_ELIB, "%s: cannot write the radiation memory under %s%s",
                 w->path, name, bad & GF_H5_PUT_NONFINITE ? ": a value is not finite" : "");
        w->failed = 1;
        return;
    }
    snprintf(name, sizeof name, "%s/excitation", group);
    bad = ex->excitation_irf ? gf_excitation_irf_groups_put(w->file, w->lcpl, name, ex->excitation_irf, &sc) : 0;
    if (bad) {
        GF_ERROR(w->err, bad & GF_H5_PUT_NONFINITE ? GF_ENUMERIC : GF_ELIB,
                 "%s: cannot write the excitation impulse response under %s%s", w->path, name,
                 bad & GF_H5_PUT_NONFINITE ? ": a value is not finite" : "");
        w->failed = 1;
    }
}

/* /gyroflume/body1: reference point, mass matrix, external damping, A(0), the RAOs. */
static void write_body_extras(h5w *w, const gf_hydro *h)
{
    int nf = h->nfreq, nh = h->nheading;
    hsize_t d1[1], d2[2] = {6, 6}, d3[3];
    d1[0] = 3;
    write_doubles(w, "/gyroflume/body1/reference_point", 1, d1, h->ref, "m",
                  "point about which rotational modes 4-6 and moments are taken");
    /* the one dataset with NaN by design: the rotational block of a body without an inertia */
    int rc = w->failed ? 0
                       : gf_h5_write_doubles_unknown(w->file, "/gyroflume/body1/mass_matrix", 2, d2, h->mass, w->lcpl,
                                                     "kg, kg m, kg m^2 by mode pair",
                                                     "rigid-body mass matrix about the reference point (used for the "
                                                     "RAOs); NaN where the case gave no inertia");
    if (rc)
        write_failed(w, rc, "dataset", "/gyroflume/body1/mass_matrix");
    write_doubles(w, "/gyroflume/body1/external_damping", 2, d2, h->external_damping, "N s/m, N m s/rad by mode pair",
                  "extra linear damping used for the RAOs (e.g. viscous roll damping)");
    write_doubles(w, "/gyroflume/body1/added_mass_zero", 2, d2, h->added_mass_zero, "kg, kg m, kg m^2 by mode pair",
                  h->has_limits ? "zero-frequency added mass A(w = 0), solved with dphi/dz = 0 on z = 0"
                                : "not computed (zeros)");
    write_scalar(w, "/gyroflume/body1/has_limits", h->has_limits, "",
                 "1 if added_mass/inf_freq and added_mass_zero were solved for");
    if (h->rao) {
        d3[0] = (hsize_t)nf;
        d3[1] = (hsize_t)nh;
        d3[2] = 6;
        write_complex(w, "/gyroflume/body1/rao", 3, d3, h->rao, "m/m (modes 1-3), rad/m (modes 4-6)",
                      "motion response amplitude operators [frequency][heading][mode], complex {r, i}, exp(+i w t)");
    }
}

/* /gyroflume/mesh and /gyroflume/solution: the stored panels and the potentials and sources on them. */
static void write_mesh_solution(h5w *w, const gf_hydro *h, const gf_hydro_h5_extras *ex)
{
    int nf = h->nfreq, nh = h->nheading;
    const gf_mesh *m = ex->mesh;
    hsize_t dv[2] = {(hsize_t)m->nvertex, 3}, dp[2] = {(hsize_t)m->npanel, 4}, dn[1] = {(hsize_t)m->npanel};
    hsize_t dc[2] = {(hsize_t)m->npanel, 3};
    write_doubles(w, "/gyroflume/mesh/vertices", 2, dv, m->vertex, "m", "mesh vertices x, y, z");
    write_array(w, "/gyroflume/mesh/panels", H5T_NATIVE_INT, 2, dp, m->panel, "",
                "panel vertex indices (0-based), counter-clockwise seen from the water; -1 = triangle");
    char parts[512] = "part tags: ";
    for (int p = 0; p < GF_PART_COUNT; p++) {
        char one[48];
        snprintf(one, sizeof one, "%s%d = %s", p ? ", " : "", p, gf_part_name(p));
        strncat(parts, one, sizeof parts - strlen(parts) - 1);
    }
    write_array(w, "/gyroflume/mesh/part", H5T_NATIVE_INT, 1, dn, m->part, "", parts);
    write_doubles(w, "/gyroflume/mesh/normals", 2, dc, m->normal, "", "unit normals out of the body into the water");
    write_doubles(w, "/gyroflume/mesh/centroids", 2, dc, m->centroid, "m", "panel centroids (collocation points)");
    write_doubles(w, "/gyroflume/mesh/areas", 1, dn, m->area, "m^2", "panel areas");
    write_string(w, "/gyroflume/mesh/symmetry", gf_symmetry_name(m->symmetry),
                 "symmetry of the stored mesh (the solution arrays refer to the stored panels)");
    hsize_t dr[3] = {(hsize_t)nf, 6, (hsize_t)m->npanel}, dd[3] = {(hsize_t)nf, (hsize_t)nh, (hsize_t)m->npanel};
    if (ex->radiation_potential)
        write_complex(w, "/gyroflume/solution/radiation_potential", 3, dr, ex->radiation_potential,
                      "m^2/s per m/s (modes 1-3), m^2/s per rad/s (modes 4-6)",
                      "radiation velocity potential at panel centroids per unit body velocity [frequency][mode][panel]; "
                      "pressure p = -i w rho phi");
    if (ex->radiation_source)
        write_complex(w, "/gyroflume/solution/radiation_source", 3, dr, ex->radiation_source,
                      "m/s per unit velocity", "radiation source strength sigma [frequency][mode][panel]");
    if (ex->diffraction_potential)
        write_complex(w, "/gyroflume/solution/diffraction_potential", 3, dd, ex->diffraction_potential,
                      "m^2/s per m", "scattered potential at panel centroids per unit wave amplitude "
                                     "[frequency][heading][panel] (add the incident potential for the total)");
    if (ex->diffraction_source)
        write_complex(w, "/gyroflume/solution/diffraction_source", 3, dd, ex->diffraction_source,
                      "m/s per m", "scattering source strength sigma [frequency][heading][panel]");
}

/* /gyroflume/resolution: the wetted panel size and the panels per wavelength of each frequency. */
static void write_resolution(h5w *w, const gf_hydro *h, const gf_bem_resolution *res)
{
    if (!res || !res->panels_per_wavelength || res->nfreq != h->nfreq)
        return;
    hsize_t d1[1] = {(hsize_t)h->nfreq};
    write_scalar(w, "/gyroflume/resolution/panel_size", res->panel_size, "m",
                 "90th percentile over the wetted panels (lid left out) of the longest edge");
    write_scalar(w, "/gyroflume/resolution/panels_per_wavelength_min", res->panels_per_wavelength_min, "",
                 "threshold below which a frequency is unresolved (bem.panels_per_wavelength_min)");
    write_doubles(w, "/gyroflume/resolution/panels_per_wavelength", 1, d1, res->panels_per_wavelength, "",
                  "wavelength 2 pi / k over panel_size at each frequency of /simulation_parameters/w");
    write_scalar(w, "/gyroflume/resolution/unresolved", res->nunresolved, "",
                 "number of frequencies below panels_per_wavelength_min");
}

/* Solver options, timings, provenance and the conventions. */
static void write_provenance(h5w *w, const gf_hydro_h5_extras *ex)
{
    hsize_t d1[1];
    if (ex && ex->solver_options)
        write_string(w, "/gyroflume/solver_options", ex->solver_options, "solver options used (JSON)");
    if (ex && ex->ntiming > 0) {
        d1[0] = (hsize_t)ex->ntiming;
        write_doubles(w, "/gyroflume/timings/seconds", 1, d1, ex->timing_seconds, "s", "wall time of each stage");
        size_t len = 0;
        for (int k = 0; k < ex->ntiming; k++)
            len += strlen(ex->timing_name[k]) + 2;
        char *names = gf_malloc(len + 1, 1, w->err);
        if (names) {
            names[0] = '\0';
            for (int k = 0; k < ex->ntiming; k++) {
                strcat(names, ex->timing_name[k]);
                if (k + 1 < ex->ntiming)
                    strcat(names, ",");
            }
            write_string(w, "/gyroflume/timings/names", names, "comma-separated names of the timed stages");
            free(names);
        } else {
            w->failed = 1;
        }
    }
    write_string(w, "/gyroflume/provenance/version", ex && ex->version ? ex->version : gf_version(), "gyroflume version");
    write_string(w, "/gyroflume/provenance/git_rev", gf_source_revision(), "source revision (git describe)");
    if (ex && ex->case_text)
        write_string(w, "/gyroflume/provenance/case_text", ex->case_text, "the effective case (libconfig text)");
    if (ex && ex->case_hash)
        write_string(w, "/gyroflume/provenance/case_hash", ex->case_hash, "SHA-256 of the case text");
    write_string(w, "/gyroflume/conventions",
                 "SI units; x forward, y port, z up, origin at the design waterplane centre; free surface z = 0; "
                 "modes 1..6 surge, sway, heave, roll, pitch, yaw about reference_point; time factor exp(+i w t); "
                 "heading = direction waves travel from +x counter-clockwise (deg)",
                 "conventions of every dataset in this file");
}

static int do_write(h5w *w, const gf_hydro *h, const gf_hydro_h5_extras *ex)
{
    int nf = h->nfreq, nh = h->nheading;
    long nbuf = (long)37 * (nf > 0 ? nf : 1);
    if ((long)6 * nh * nf > nbuf)
        nbuf = (long)6 * nh * nf;
    if (ex && ex->mesh && (long)ex->mesh->npanel * 4 > nbuf)
        nbuf = (long)ex->mesh->npanel * 4;
    double *buf = gf_malloc((size_t)nbuf, sizeof(double), w->err);
    if (!buf)
        return w->err->code;
    write_parameters(w, h, ex, buf);
    write_body(w, h, ex);
    write_coefficients(w, h, ex, "/body1/hydro_coeffs", 1, buf);
    write_coefficients(w, h, ex, GF_HYDRO_H5_DIMENSIONAL, 0, buf);
    write_body_extras(w, h);
    if (ex && ex->mesh)
        write_mesh_solution(w, h, ex);
    if (ex)
        write_resolution(w, h, ex->resolution);
    write_provenance(w, ex);
    free(buf);
    return w->failed ? (w->err->code ? w->err->code : GF_ELIB) : GF_OK;
}

int gf_hydro_write_h5_begin(const char *path, const gf_hydro *hydro, const gf_hydro_h5_extras *extras,
                            gf_output *out, gf_error *err)
{
    gf_output_init(out);
    if (!path || !hydro)
        return GF_ERROR(err, GF_EINVAL, "gf_hydro_write_h5: need a path and a hydro");
    if (extras && extras->mesh == NULL &&
        (extras->radiation_potential || extras->radiation_source || extras->diffraction_potential ||
         extras->diffraction_source))
        return GF_ERROR(err, GF_EINVAL, "%s: per-panel solution given without its mesh", path);
    int rc = gf_output_begin(path, out, err);
    if (rc)
        return rc;
    /* HDF5 prints its error stack by default; this library never prints. */
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    h5w w = {.path = path, .err = err};
    w.file = gf_h5_create_memory(out->tmp);
    if (w.file < 0) {
        rc = GF_ERROR(err, GF_ELIB, "%s: HDF5 cannot create the file", path);
    } else {
        w.lcpl = H5Pcreate(H5P_LINK_CREATE);
        H5Pset_create_intermediate_group(w.lcpl, 1);
        w.ctype = H5Tcreate(H5T_COMPOUND, sizeof(double complex));
        H5Tinsert(w.ctype, "r", 0, H5T_NATIVE_DOUBLE);
        H5Tinsert(w.ctype, "i", sizeof(double), H5T_NATIVE_DOUBLE);
        rc = do_write(&w, hydro, extras);
        H5Tclose(w.ctype);
        H5Pclose(w.lcpl);
        if (rc == GF_OK)
            rc = gf_h5_save(w.file, out, err);
        else
            H5Fclose(w.file);
    }
    gf_h5_restore(&quiet);
    if (rc)
        gf_output_abort(out);
    return rc;
}

int gf_hydro_write_h5(const char *path, const gf_hydro *hydro, const gf_hydro_h5_extras *extras, gf_error *err)
{
    gf_error local = {0};
    if (!err)
        err = &local;
    gf_output out;
    int rc = gf_hydro_write_h5_begin(path, hydro, extras, &out, err);
    return rc ? rc : gf_output_commit(&out, err);
}

/* ---------------------------------------------------------------- reading */

typedef struct h5r {
    hid_t file;
    const char *path;
    gf_error *err;
} h5r;

/* Read a double dataset of exactly n elements (in file order). */
static int read_doubles(h5r *r, const char *name, double *out, long n, int required)
{
    if (!gf_h5_exists(r->file, name)) {
        if (required)
            return GF_ERROR(r->err, GF_EPARSE, "%s: dataset '%s' is missing (not a BEMIO hydro file?)", r->path, name);
        return -1;
    }
    long have = gf_h5_dataset_size(r->file, name);
    if (have != n)
        return GF_ERROR(r->err, GF_EPARSE, "%s: dataset '%s' has %ld values, expected %ld", r->path, name, have, n);
    if (n > 0 && gf_h5_read_doubles(r->file, name, out) < 0)
        return GF_ERROR(r->err, GF_EPARSE, "%s: cannot read dataset '%s' as numbers", r->path, name);
    return GF_OK;
}

static int read_f66(h5r *r, const char *name, double *dst, int nf, double *buf)
{
    int rc = read_doubles(r, name, buf, 36L * nf, 1);
    if (rc)
        return rc;
    for (int f = 0; f < nf; f++)
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++)
                dst[gf_hydro_ij(f, i, j)] = buf[((long)i * 6 + j) * nf + f];
    return GF_OK;
}

static int read_excitation(h5r *r, const gf_hydro *h, const char *group, double complex *dst, double *re, double *im,
                           int required)
{
    char name[256];
    int nf = h->nfreq, nh = h->nheading;
    long n = 6L * nh * nf;
    snprintf(name, sizeof name, "%s/re", group);
    int rc = read_doubles(r, name, re, n, required);
    if (rc)
        return rc;
    snprintf(name, sizeof name, "%s/im", group);
    if ((rc = read_doubles(r, name, im, n, 1)))
        return rc;
    for (int m = 0; m < 6; m++)
        for (int b = 0; b < nh; b++)
            for (int f = 0; f < nf; f++) {
                long k = ((long)m * nh + b) * nf + f;
                dst[gf_hydro_fhm(h, f, b, m)] = re[k] + I * im[k];
            }
    return GF_OK;
}

/* A scalar string dataset, allocated (free it), or NULL. */
static char *read_string(h5r *r, const char *name)
{
    if (!gf_h5_exists(r->file, name))
        return NULL;
    hid_t d = H5Dopen2(r->file, name, H5P_DEFAULT);
    hid_t t = d >= 0 ? H5Dget_type(d) : -1;
    char *s = NULL;
    if (t >= 0 && H5Tget_class(t) == H5T_STRING && !H5Tis_variable_str(t)) {
        size_t n = H5Tget_size(t);
        s = calloc(n + 1, 1);
        hid_t mt = H5Tcopy(H5T_C_S1);
        H5Tset_size(mt, n);
        if (s && H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, s) < 0) {
            free(s);
            s = NULL;
        }
        H5Tclose(mt);
    }
    if (t >= 0)
        H5Tclose(t);
    if (d >= 0)
        H5Dclose(d);
    return s;
}

/* The description attribute of dataset name, allocated, or NULL. */
static char *read_description(h5r *r, const char *name)
{
    if (!gf_h5_exists(r->file, name))
        return NULL;
    hid_t d = H5Dopen2(r->file, name, H5P_DEFAULT);
    if (d < 0)
        return NULL;
    char *s = gf_h5_read_attr_string(d, "description");
    H5Dclose(d);
    return s;
}

/* 1 if s contains "normali" (normalised, normalized), case-insensitive. */
static int says_normalised(const char *s)
{
    for (; s && *s; s++)
        if (strncasecmp(s, "normali", 7) == 0)
            return 1;
    return 0;
}

/* The coefficients under group H (restoring, A(w), A_inf, B(w), the excitations) as stored. */
static int read_coefficients(h5r *r, gf_hydro *h, const char *H, double *b1, double *b2)
{
    char name[256];
    int nf = h->nfreq, rc;
    snprintf(name, sizeof name, "%s/linear_restoring_stiffness", H);
    if ((rc = read_doubles(r, name, h->restoring, 36, 1)))
        return rc;
    snprintf(name, sizeof name, "%s/added_mass/all", H);
    if ((rc = read_f66(r, name, h->added_mass, nf, b1)))
        return rc;
    snprintf(name, sizeof name, "%s/added_mass/inf_freq", H);
    if ((rc = read_doubles(r, name, h->added_mass_inf, 36, 1)))
        return rc;
    snprintf(name, sizeof name, "%s/radiation_damping/all", H);
    if ((rc = read_f66(r, name, h->damping, nf, b1)))
        return rc;
    snprintf(name, sizeof name, "%s/excitation", H);
    if ((rc = read_excitation(r, h, name, h->excitation, b1, b2, 1)))
        return rc;
    snprintf(name, sizeof name, "%s/excitation/froude-krylov", H);
    int a = read_excitation(r, h, name, h->froude_krylov, b1, b2, 0);
    snprintf(name, sizeof name, "%s/excitation/scattering", H);
    int c = a > 0 ? a : read_excitation(r, h, name, h->scattering, b1, b2, 0);
    return a > 0 || c > 0 ? r->err->code : GF_OK;
}

/* BEMIO's normalisation undone: A rho, B rho w, X rho g, C rho g. */
static void denormalise(gf_hydro *h)
{
    double rho = h->rho, rg = h->rho * h->g;
    for (int q = 0; q < 36; q++) {
        h->restoring[q] *= rg;
        h->added_mass_inf[q] *= rho;
    }
    for (int f = 0; f < h->nfreq; f++)
        for (int q = 0; q < 36; q++) {
            h->added_mass[(long)f * 36 + q] *= rho;
            h->damping[(long)f * 36 + q] *= rho * h->omega[f];
        }
    for (long k = 0; k < 6L * h->nheading * h->nfreq; k++) {
        h->excitation[k] *= rg;
        h->froude_krylov[k] *= rg;
        h->scattering[k] *= rg;
    }
}

/* max |a - b| <= 1e-9 max |b| over n doubles. */
static int agree(const double *a, const double *b, long n)
{
    double d = 0.0, m = 0.0;
    for (long k = 0; k < n; k++) {
        d = fmax(d, fabs(a[k] - b[k]));
        m = fmax(m, fabs(b[k]));
    }
    return d <= 1e-9 * m;
}

/* Is the normalisation of the file the one its scaled says (see gf_hydro_read_h5)? h holds the
 * /body1 values as stored. */
static int check_normalisation(h5r *r, const gf_hydro *h, int normalised)
{
    const char *hc = "/body1/hydro_coeffs/added_mass/all";
    char *desc = read_description(r, hc);
    int claims = says_normalised(desc);
    free(desc);
    if (!normalised && claims)
        return GF_ERROR(r->err, GF_EPARSE,
                        "%s: /simulation_parameters/scaled = 1 (dimensional) but %s says its values are normalized: "
                        "cannot tell which holds, refusing the file",
                        r->path, hc);
    char *code = read_string(r, "/bem_data/code");
    int ours = code && strncmp(code, "gyroflume", 9) == 0;
    free(code);
    if (ours && !gf_h5_exists(r->file, GF_HYDRO_H5_DIMENSIONAL))
        return GF_ERROR(r->err, GF_EPARSE,
                        "%s: a gyroflume hydro.h5 without %s: such files hold dimensional values under "
                        "/simulation_parameters/scaled = 0, which BEMIO reads as normalized; its normalisation "
                        "cannot be told: compute it again with `gyroflume bem`",
                        r->path, GF_HYDRO_H5_DIMENSIONAL);
    if (!(h->volume > 0.0))
        return GF_OK;
    double a33 = 0.0;
    for (int f = 0; f < h->nfreq; f++)
        a33 = fmax(a33, fabs(h->added_mass[gf_hydro_ij(f, 2, 2)]));
    double ra = a33 / h->volume, rc = fabs(h->restoring[2 * 6 + 2]) / pow(h->volume, 2.0 / 3.0);
    if (normalised && ra > 200.0 && rc > 200.0)
        return GF_ERROR(r->err, GF_EPARSE,
                        "%s: /simulation_parameters/scaled = 0 (BEMIO's normalisation: A/rho, C/(rho g)) but the "
                        "values look dimensional (max A33 / disp_vol = %.3g, C33 / disp_vol^(2/3) = %.3g, both "
                        "> 200): cannot tell the normalisation, refusing the file",
                        r->path, ra, rc);
    if (!normalised && ra > 0.0 && rc > 0.0 && ra < 5.0 && rc < 50.0)
        return GF_ERROR(r->err, GF_EPARSE,
                        "%s: /simulation_parameters/scaled = 1 (dimensional) but the values look normalized (max "
                        "A33 / disp_vol = %.3g < 5, C33 / disp_vol^(2/3) = %.3g < 50): cannot tell the "
                        "normalisation, refusing the file",
                        r->path, ra, rc);
    return GF_OK;
}

/* The dimensional copy under /gyroflume/dimensional, checked against /body1 (already made
 * dimensional in h) and then taken as the values. */
static int take_dimensional(h5r *r, gf_hydro *h, double *b1, double *b2)
{
    gf_hydro *d = gf_hydro_alloc(h->nfreq, h->nheading, r->err);
    if (!d)
        return r->err->code;
    memcpy(d->omega, h->omega, sizeof(double) * (size_t)h->nfreq);
    int rc = read_coefficients(r, d, GF_HYDRO_H5_DIMENSIONAL, b1, b2);
    long nx = 12L * h->nheading * h->nfreq;
    if (rc == GF_OK) {
        const char *bad = !agree(h->restoring, d->restoring, 36)                         ? "linear_restoring_stiffness"
                          : !agree(h->added_mass, d->added_mass, 36L * h->nfreq)         ? "added_mass/all"
                          : !agree(h->added_mass_inf, d->added_mass_inf, 36)             ? "added_mass/inf_freq"
                          : !agree(h->damping, d->damping, 36L * h->nfreq)               ? "radiation_damping/all"
                          : !agree((double *)h->excitation, (double *)d->excitation, nx) ? "excitation"
                          : !agree((double *)h->froude_krylov, (double *)d->froude_krylov, nx)
                              ? "excitation/froude-krylov"
                          : !agree((double *)h->scattering, (double *)d->scattering, nx) ? "excitation/scattering"
                                                                                         : NULL;
        if (bad)
            rc = GF_ERROR(r->err, GF_EPARSE,
                          "%s: /body1/hydro_coeffs/%s times its normalisation disagrees with %s/%s (beyond 1e-9 of its "
                          "largest value): the file is inconsistent, refusing it",
                          r->path, bad, GF_HYDRO_H5_DIMENSIONAL, bad);
    }
    if (rc == GF_OK) {
        memcpy(h->restoring, d->restoring, sizeof h->restoring);
        memcpy(h->added_mass_inf, d->added_mass_inf, sizeof h->added_mass_inf);
        memcpy(h->added_mass, d->added_mass, sizeof(double) * 36 * (size_t)h->nfreq);
        memcpy(h->damping, d->damping, sizeof(double) * 36 * (size_t)h->nfreq);
        memcpy(h->excitation, d->excitation, sizeof(double complex) * (size_t)(nx / 2));
        memcpy(h->froude_krylov, d->froude_krylov, sizeof(double complex) * (size_t)(nx / 2));
        memcpy(h->scattering, d->scattering, sizeof(double complex) * (size_t)(nx / 2));
    }
    gf_hydro_free(&d);
    return rc;
}

static int read_all(h5r *r, gf_hydro **out)
{
    long nf = gf_h5_dataset_size(r->file, "/simulation_parameters/w");
    long nh = gf_h5_dataset_size(r->file, "/simulation_parameters/wave_dir");
    if (nf < 0 || nh < 0)
        return GF_ERROR(r->err, GF_EPARSE, "%s: /simulation_parameters/w or wave_dir is missing (not a BEMIO hydro file?)",
                        r->path);
    gf_hydro *h = gf_hydro_alloc((int)nf, (int)nh, r->err);
    if (!h)
        return r->err->code;
    long nbuf = 36 * (nf > 0 ? nf : 1);
    if (6 * nh * nf > nbuf)
        nbuf = 6 * nh * nf;
    double *b1 = gf_malloc((size_t)nbuf, sizeof(double), r->err);
    double *b2 = gf_malloc((size_t)nbuf, sizeof(double), r->err);
    int rc = (!b1 || !b2) ? GF_ENOMEM : GF_OK;
    double scaled = 0;
    if (!rc && !gf_h5_exists(r->file, "/simulation_parameters/scaled"))
        rc = GF_ERROR(r->err, GF_EPARSE,
                      "%s: /simulation_parameters/scaled is missing: cannot tell whether the values are normalized "
                      "(BEMIO: scaled = 0) or dimensional (scaled = 1), refusing the file",
                      r->path);
    if (!rc)
        rc = read_doubles(r, "/simulation_parameters/scaled", &scaled, 1, 1);
    if (!rc && scaled != 0 && scaled != 1)
        rc = GF_ERROR(r->err, GF_EPARSE,
                      "%s: /simulation_parameters/scaled = %g: neither 0 (BEMIO's normalized values) nor 1 "
                      "(dimensional), refusing the file",
                      r->path, scaled);
    int normalised = scaled == 0;
    if (!rc)
        rc = read_doubles(r, "/simulation_parameters/w", h->omega, nf, 1);
    if (!rc)
        rc = read_doubles(r, "/simulation_parameters/wave_dir", h->heading, nh, 1);
    if (!rc) {
        int a = read_doubles(r, "/simulation_parameters/rho", &h->rho, 1, 0);
        int b = a > 0 ? a : read_doubles(r, "/simulation_parameters/g", &h->g, 1, 0);
        if (a > 0 || b > 0)
            rc = r->err->code;
        else if (normalised && (a < 0 || b < 0 || !(h->rho > 0) || !(h->g > 0)))
            rc = GF_ERROR(r->err, GF_EPARSE,
                          "%s: normalized values (scaled = 0) but no positive /simulation_parameters/rho and g to "
                          "multiply them back by",
                          r->path);
    }
    if (!rc) {
        const char *wd = "/simulation_parameters/water_depth";
        if (!gf_h5_exists(r->file, wd)) {
            rc = GF_ERROR(r->err, GF_EPARSE, "%s: dataset '%s' is missing", r->path, wd);
        } else {
            hid_t d = H5Dopen2(r->file, wd, H5P_DEFAULT);
            hid_t t = H5Dget_type(d);
            if (H5Tget_class(t) == H5T_STRING) {
                h->depth = INFINITY; /* BEMIO writes the text "infinite" */
            } else {
                if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &h->depth) < 0)
                    rc = GF_ERROR(r->err, GF_EPARSE, "%s: cannot read %s", r->path, wd);
            }
            H5Tclose(t);
            H5Dclose(d);
        }
    }
    if (!rc)
        rc = read_doubles(r, "/body1/properties/cg", h->cg, 3, 1);
    if (!rc)
        rc = read_doubles(r, "/body1/properties/cb", h->cb, 3, 1);
    if (!rc)
        rc = read_doubles(r, "/body1/properties/disp_vol", &h->volume, 1, 1);
    for (long f = 0; !rc && f < nf; f++)
        if (!(h->omega[f] > 0) || (f > 0 && !(h->omega[f] > h->omega[f - 1])))
            rc = GF_ERROR(r->err, GF_EPARSE, "%s: frequencies must be positive and increasing (w[%ld] = %g)", r->path, f,
                          h->omega[f]);
    if (!rc)
        rc = read_coefficients(r, h, "/body1/hydro_coeffs", b1, b2);
    if (!rc)
        rc = check_normalisation(r, h, normalised);
    if (!rc && normalised)
        denormalise(h);
    if (!rc && gf_h5_exists(r->file, GF_HYDRO_H5_DIMENSIONAL))
        rc = take_dimensional(r, h, b1, b2);
    /* gyroflume extras; other codes' files hold the reference point at the CoG */
    memcpy(h->ref, h->cg, sizeof h->ref);
    if (!rc && read_doubles(r, "/gyroflume/body1/reference_point", h->ref, 3, 0) > 0)
        rc = r->err->code;
    if (!rc && read_doubles(r, "/gyroflume/body1/mass_matrix", h->mass, 36, 0) > 0)
        rc = r->err->code;
    if (!rc && read_doubles(r, "/gyroflume/body1/external_damping", h->external_damping, 36, 0) > 0)
        rc = r->err->code;
    if (!rc && read_doubles(r, "/gyroflume/body1/added_mass_zero", h->added_mass_zero, 36, 0) > 0)
        rc = r->err->code;
    double lim = 0;
    if (!rc) {
        int q = read_doubles(r, "/gyroflume/body1/has_limits", &lim, 1, 0);
        if (q > 0)
            rc = q;
        h->has_limits = q == 0 && lim != 0;
    }
    if (!rc && gf_h5_exists(r->file, "/gyroflume/body1/rao")) {
        h->rao = gf_malloc((size_t)(6 * nh * nf), sizeof(double complex), r->err);
        if (!h->rao) {
            rc = GF_ENOMEM;
        } else {
            hid_t ct = H5Tcreate(H5T_COMPOUND, sizeof(double complex));
            H5Tinsert(ct, "r", 0, H5T_NATIVE_DOUBLE);
            H5Tinsert(ct, "i", sizeof(double), H5T_NATIVE_DOUBLE);
            hid_t d = H5Dopen2(r->file, "/gyroflume/body1/rao", H5P_DEFAULT);
            hid_t s = H5Dget_space(d);
            if (H5Sget_simple_extent_npoints(s) != 6 * nh * nf ||
                (nf * nh > 0 && H5Dread(d, ct, H5S_ALL, H5S_ALL, H5P_DEFAULT, h->rao) < 0))
                rc = GF_ERROR(r->err, GF_EPARSE, "%s: /gyroflume/body1/rao is not [%ld][%ld][6] complex", r->path, nf, nh);
            H5Sclose(s);
            H5Dclose(d);
            H5Tclose(ct);
        }
    }
    free(b1);
    free(b2);
    if (rc) {
        gf_hydro_free(&h);
        return rc;
    }
    *out = h;
    return GF_OK;
}

int gf_hydro_read_h5(const char *path, gf_hydro **hydro, gf_error *err)
{
    gf_error local = {0};
    if (!err)
        err = &local;
    if (!path || !hydro)
        return GF_ERROR(err, GF_EINVAL, "gf_hydro_read_h5: need a path and an output pointer");
    *hydro = NULL;
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    int rc;
    if (access(path, R_OK) != 0) {
        rc = GF_ERROR(err, GF_EIO, "%s: cannot open: %s", path, strerror(errno));
    } else {
        hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
        if (f < 0) {
            rc = GF_ERROR(err, GF_EPARSE, "%s: not an HDF5 file", path);
        } else {
            h5r r = {.file = f, .path = path, .err = err};
            rc = read_all(&r, hydro);
            H5Fclose(f);
        }
    }
    gf_h5_restore(&quiet);
    return rc;
}

static int read_mesh(hid_t f, const char *path, gf_mesh **mesh, gf_error *err)
{
    const long nv3 = gf_h5_dataset_size(f, "/gyroflume/mesh/vertices");
    const long np4 = gf_h5_dataset_size(f, "/gyroflume/mesh/panels");
    const long np = gf_h5_dataset_size(f, "/gyroflume/mesh/part");
    if (nv3 <= 0 || nv3 % 3 || np <= 0 || np4 != 4 * np || nv3 / 3 > INT_MAX || np > INT_MAX)
        return GF_ERROR(err, GF_EPARSE, "%s: /gyroflume/mesh: %ld vertex coordinates, %ld panel indices and %ld parts "
                        "(expected [Nv][3], [Np][4] and [Np])", path, nv3, np4, np);
    gf_mesh *m = gf_mesh_alloc((int)(nv3 / 3), (int)np, err);
    if (m == NULL)
        return GF_ENOMEM;
    int rc = GF_OK;
    if (gf_h5_read_doubles(f, "/gyroflume/mesh/vertices", m->vertex) < 0 ||
        gf_h5_read_ints(f, "/gyroflume/mesh/panels", m->panel) < 0 ||
        gf_h5_read_ints(f, "/gyroflume/mesh/part", m->part) < 0) {
        rc = GF_ERROR(err, GF_EPARSE, "%s: /gyroflume/mesh cannot be read", path);
    } else {
        char sym[16] = "none";
        if (gf_h5_exists(f, "/gyroflume/mesh/symmetry")) {
            hid_t d = H5Dopen2(f, "/gyroflume/mesh/symmetry", H5P_DEFAULT);
            hid_t t = d >= 0 ? H5Dget_type(d) : -1;
            if (t >= 0 && H5Tis_variable_str(t) > 0) {
                char *v = NULL;
                hid_t mt = H5Tcopy(H5T_C_S1);
                H5Tset_size(mt, H5T_VARIABLE);
                if (H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) >= 0 && v) {
                    snprintf(sym, sizeof sym, "%s", v);
                    H5free_memory(v);
                }
                H5Tclose(mt);
            } else if (t >= 0) {
                char v[16] = {0};
                if (H5Tget_size(t) < sizeof v && H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0)
                    snprintf(sym, sizeof sym, "%s", v);
            }
            if (t >= 0)
                H5Tclose(t);
            if (d >= 0)
                H5Dclose(d);
        }
        m->symmetry = strcmp(sym, "y") == 0 ? GF_SYM_Y : strcmp(sym, "x") == 0 ? GF_SYM_X
                      : strcmp(sym, "xy") == 0 ? GF_SYM_XY : GF_SYM_NONE;
        for (long i = 0; i < np && rc == GF_OK; i++)
            if (m->part[i] < 0 || m->part[i] >= GF_PART_COUNT)
                rc = GF_ERROR(err, GF_EPARSE, "%s: /gyroflume/mesh/part[%ld] = %d is not a part", path, i, m->part[i]);
        if (rc == GF_OK)
            rc = gf_mesh_update_geometry(m, err);
        snprintf(m->name, sizeof m->name, "%s /gyroflume/mesh", path);
    }
    if (rc)
        gf_mesh_free(&m);
    *mesh = m;
    return rc;
}

int gf_hydro_read_mesh_h5(const char *path, gf_mesh **mesh, gf_error *err)
{
    *mesh = NULL;
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    int rc = GF_OK;
    hid_t f = access(path, R_OK) == 0 ? H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT) : -1;
    if (f < 0)
        rc = GF_ERROR(err, GF_EIO, "%s: cannot open as HDF5", path);
    else {
        if (gf_h5_exists(f, "/gyroflume/mesh/part"))
            rc = read_mesh(f, path, mesh, err);
        H5Fclose(f);
    }
    gf_h5_restore(&quiet);
    return rc;
}

int gf_hydro_has_solution_h5(const char *path)
{
    gf_h5_errors quiet;
    gf_h5_quiet(&quiet);
    hid_t f = access(path, R_OK) == 0 ? H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT) : -1;
    int has = f >= 0 && gf_h5_exists(f, "/gyroflume/solution/radiation_potential") &&
              gf_h5_exists(f, "/gyroflume/solution/diffraction_potential");
    if (f >= 0)
        H5Fclose(f);
    gf_h5_restore(&quiet);
    return has;
}
