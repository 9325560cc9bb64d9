#include "solver/setup/td_paper.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "solver/io/hydro_h5.h"
#include "solver/setup/td_case.h"
#include "solver/td/waves.h"

int gf_paper_slope_from_hydro(const gf_hydro *h, double period, double heading_deg, gf_paper_slope *out,
                              gf_error *err)
{
    memset(out, 0, sizeof *out);
    if (h == NULL || h->nfreq < 1)
        return GF_ERROR(err, GF_EINVAL, "effective wave slope: the hydro table has no frequencies");
    if (!(period > 0.0) || !isfinite(period))
        return GF_ERROR(err, GF_EINVAL, "effective wave slope: period %g s must be finite and > 0", period);
    double w = 2.0 * M_PI / period;
    const double tol = 1e-9 * h->omega[h->nfreq - 1];
    if (w < h->omega[0] - tol || w > h->omega[h->nfreq - 1] + tol)
        return GF_ERROR(err, GF_EINVAL,
                        "effective wave slope: T = %g s (w = %g rad/s) lies outside the hydro table's %g .. %g rad/s "
                        "(add the period to bem.periods)",
                        period, w, h->omega[0], h->omega[h->nfreq - 1]);
    const double c44 = h->restoring[3 * 6 + 3];
    if (!(c44 > 0.0))
        return GF_ERROR(err, GF_EINVAL, "effective wave slope: the table's roll restoring C44 = %g N m/rad is not > 0",
                        c44);
    double complex x[6];
    int rc = gf_hydro_excitation_at(h, w, heading_deg, x, err);
    if (rc)
        return rc;
    out->omega = w;
    out->depth = h->depth;
    out->wavenumber = gf_wavenumber(w, h->depth, h->g);
    out->roll_excitation = cabs(x[3]);
    out->c44 = c44;
    out->heading = heading_deg;
    out->factor = out->roll_excitation / (c44 * out->wavenumber);
    return GF_OK;
}

int gf_paper_slope_from_case(const gf_case *c, gf_paper_params *p, gf_paper_slope *info, int *used, gf_error *err)
{
    *used = 0;
    const char *src = gf_case_string(c, "paper.slope_hydro");
    if (*src == '\0')
        return GF_OK;
    char path[4096];
    size_t n = strlen(src);
    int rc = GF_OK;
    if (n > 4 && strcmp(src + n - 4, ".cfg") == 0) {
        /* The hull case's cached hydro.h5, as `gyroflume run` names it. */
        gf_case *hull = gf_case_alloc(err);
        if (hull == NULL)
            return err->code;
        rc = gf_case_load_file(hull, src, err);
        char key[65];
        if (rc == GF_OK)
            rc = gf_hydro_cache_key(hull, key, err);
        gf_case_free(&hull);
        if (rc) {
            gf_error_prefix(err, "paper.slope_hydro = \"%s\"", src);
            return rc;
        }
        snprintf(path, sizeof path, "%s/hydro-%.16s.h5", gf_case_string(c, "paper.slope_cache"), key);
        if (access(path, R_OK) != 0)
            return GF_ERROR(err, GF_EIO,
                            "paper.slope_hydro = \"%s\": its hydro.h5 is not in the cache (%s); run `gyroflume run %s "
                            "--cache %s` first",
                            src, path, src, gf_case_string(c, "paper.slope_cache"));
    } else {
        snprintf(path, sizeof path, "%s", src);
    }
    gf_hydro *h = NULL;
    rc = gf_hydro_read_h5(path, &h, err);
    if (rc) {
        gf_error_prefix(err, "paper.slope_hydro");
        return rc;
    }
    gf_paper_slope s;
    rc = gf_paper_slope_from_hydro(h, p->wave_period, gf_case_double(c, "waves.heading"), &s, err);
    gf_hydro_free(&h);
    if (rc) {
        gf_error_prefix(err, "paper.slope_hydro = \"%s\"", path);
        return rc;
    }
    snprintf(s.hydro, sizeof s.hydro, "%s", path);
    p->slope_factor = s.factor;
    if (info)
        *info = s;
    *used = 1;
    return GF_OK;
}

int gf_paper_model_params_from_case(const gf_case *c, gf_paper_params *p, gf_error *err)
{
    gf_paper_params_default(p);
    p->roll_inertia = gf_case_double(c, "ship.roll_inertia");
    p->damping = gf_case_double(c, "ship.roll_damping_linear");
    p->length = gf_case_double(c, "ship.length");
    p->breadth = gf_case_double(c, "ship.breadth");
    p->draft = gf_case_double(c, "ship.draft");
    p->rho = gf_case_double(c, "environment.rho");
    p->g = gf_case_double(c, "environment.g");
    double gm = gf_case_double(c, "ship.gm_t");
    if (gm > 0.0)
        p->gm = gm;
    double mass = gf_case_double(c, "ship.mass");
    p->displacement = mass > 0.0 ? mass * p->g : 0.0;
    p->block_coefficient = gf_case_double(c, "paper.block_coefficient");
    p->spin_inertia = gf_case_double(c, "gyro.spin_inertia");
    p->spin_rpm = gf_case_double(c, "gyro.spin_rpm");
    const char *units = gf_case_string(c, "paper.spin_units");
    if (strcmp(units, "rad_s") == 0)
        p->spin_units = GF_PAPER_SPIN_RAD_S;
    else if (strcmp(units, "rpm_as_rad_s") == 0)
        p->spin_units = GF_PAPER_SPIN_RPM_AS_RAD_S;
    else
        return GF_ERROR(err, GF_EINVAL, "paper.spin_units = \"%s\": expected \"rad_s\" or \"rpm_as_rad_s\"", units);
    p->wave_height = gf_case_double(c, "waves.hs");
    p->wave_period = gf_case_double(c, "waves.period");
    p->depth = gf_case_bool(c, "paper.finite_depth") ? gf_case_double(c, "environment.depth") : INFINITY;
    p->slope_factor = gf_case_double(c, "paper.slope_factor");
    p->alpha = gf_case_double(c, "paper.alpha");
    p->chi = gf_case_double(c, "paper.chi");
    double g5[GF_PAPER_LEVELS], th[GF_PAPER_LEVELS - 1];
    if (gf_case_doubles(c, "paper.gamma", g5, GF_PAPER_LEVELS) != GF_PAPER_LEVELS)
        return GF_ERROR(err, GF_EINVAL, "paper.gamma: expected %d gains (levels 0..4)", GF_PAPER_LEVELS);
    if (gf_case_doubles(c, "paper.rate_thresholds", th, GF_PAPER_LEVELS - 1) != GF_PAPER_LEVELS - 1)
        return GF_ERROR(err, GF_EINVAL, "paper.rate_thresholds: expected %d roll rates", GF_PAPER_LEVELS - 1);
    memcpy(p->gamma, g5, sizeof g5);
    memcpy(p->rate_threshold, th, sizeof th);
    p->window = gf_case_double(c, "paper.window");
    p->gyro_on = gf_case_double(c, "paper.gyro_on");
    p->gyro_off = gf_case_double(c, "paper.gyro_off");
    p->duration = gf_case_double(c, "sim.duration");
    p->dt = gf_case_double(c, "sim.dt");
    p->metric_split = p->gyro_on;
    double D, a, k, H;
    return gf_paper_model_derived(p, &D, &a, &k, &H, err);
}
