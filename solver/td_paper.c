#include "solver/td_paper.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "solver/hydro_h5.h"
#include "solver/td_case.h"
#include "solver/waves.h"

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
