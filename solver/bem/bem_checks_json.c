/* The consistency checks of solver/bem/bem_checks.h as JSON, for `gyroflume bem --json`. */
#include <math.h>
#include <stdlib.h>

#include "solver/bem/bem_checks.h"
#include "solver/base/json.h"

int gf_bem_consistency_json(gf_json *j, const gf_bem_result *r, int nfarfield, gf_error *err)
{
    if (!j || !r || !r->hydro)
        return GF_ERROR(err, GF_EINVAL, "consistency json: need a writer and a BEM result");
    int nf = r->hydro->nfreq;
    gf_bem_consistency *c = gf_malloc((size_t)nf + 1, sizeof *c, err);
    if (!c)
        return err->code;
    for (int f = 0; f < nf; f++) {
        int rc = gf_bem_consistency_at(r, f, nfarfield, &c[f], err);
        if (rc) {
            free(c);
            return rc;
        }
    }
    gf_json_array_begin(j, "consistency");
    for (int f = 0; f < nf; f++) {
        double wh, we, wf;
        gf_bem_consistency_worst(&c[f], 0.01, &wh, &we, &wf);
        gf_json_object_begin(j, NULL);
        gf_json_number(j, "omega", c[f].omega);
        gf_json_number(j, "symmetry_added_mass", c[f].symmetry_added_mass);
        gf_json_number(j, "symmetry_damping", c[f].symmetry_damping);
        gf_json_number(j, "damping_eig_min", c[f].damping_eig_min);
        gf_json_numbers(j, "haskind_error", c[f].haskind_error, 6);
        gf_json_numbers(j, "energy_error", c[f].energy_error, 6);
        gf_json_int(j, "farfield_headings", c[f].nheading_farfield);
        gf_json_numbers(j, "farfield_error", c[f].farfield_error, 6);
        gf_json_number(j, "worst_haskind", wh);
        gf_json_number(j, "worst_energy", we);
        gf_json_number(j, "worst_farfield", wf);
        gf_json_object_end(j);
    }
    gf_json_array_end(j);
    free(c);
    return GF_OK;
}
