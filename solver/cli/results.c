#include "solver/cli/results.h"

#include <stdio.h>

#include "mesh/mesh_check.h"
#include "mesh/mesh_ops.h"
#include "solver/bem/bem_checks.h"
#include "solver/bem/linear_solver.h"

void gf_cli_json_summary(gf_json *j, const char *key, const gf_td_summary *s)
{
    gf_json_object_begin(j, key);
    gf_json_number(j, "roll_mean_amplitude_deg", s->roll_mean_amplitude_deg);
    gf_json_number(j, "roll_significant_amplitude_deg", s->roll_significant_amplitude_deg);
    gf_json_number(j, "roll_rms_deg", s->roll_rms_deg);
    gf_json_number(j, "precession_max_deg", s->precession_max_deg);
    gf_json_number(j, "gimbal_torque_rms", s->gimbal_torque_rms);
    gf_json_number(j, "wave_hs_measured", s->wave_hs_measured);
    gf_json_number(j, "wall_s", s->wall_s);
    gf_json_object_end(j);
}

void gf_cli_json_run(gf_json *j, const gf_pipeline_run_result *r, int gyro_on_only)
{
    gf_json_object_begin(j, NULL);
    if (!gyro_on_only)
        gf_cli_json_summary(j, "gyro_off", &r->off);
    gf_cli_json_summary(j, "gyro_on", &r->on);
    gf_json_number(j, "anti_roll_rate", r->anti_roll_rate);
    gf_json_object_end(j);
}

void gf_cli_json_bem(gf_json *j, const gf_pipeline_bem_result *r, const char *output, double wall_s)
{
    const gf_bem_result *res = r->bem;
    gf_json_object_begin(j, NULL);
    gf_json_string(j, "output", output);
    gf_json_int(j, "panels", res->npanel_wetted);
    gf_json_int(j, "lid_panels", res->nlid);
    gf_json_int(j, "lid_panels_dropped", res->nlid_dropped);
    gf_json_number(j, "omega_irregular_estimate", res->omega_irregular);
    gf_json_int(j, "blocks", res->nblock);
    gf_json_int(j, "unknowns", res->nunknown);
    gf_json_int(j, "frequencies", r->nfreq);
    gf_json_int(j, "headings", r->nheading);
    gf_json_string(j, "solver", res->solver);
    gf_json_int(j, "gmres_iterations", res->gmres_iterations);
    gf_json_int(j, "threads", res->threads);
    gf_json_number(j, "wall_time_s", wall_s);
    gf_json_number(j, "bem_time_s", res->time_total);
    gf_json_number(j, "assembly_time_s", res->time_assembly);
    gf_json_number(j, "solve_time_s", res->time_solve);
    gf_json_number(j, "assembly_cpu_s", res->cpu_assembly);
    gf_json_number(j, "rankine_cpu_s", res->cpu_rankine);
    gf_json_number(j, "solve_cpu_s", res->cpu_solve);
    gf_json_bool(j, "rankine_cached", res->rankine_cached);
    gf_json_number(j, "rankine_cache_bytes", (double)res->memory_rankine);
    int nj = r->nfreq + (r->limits ? 2 : 0);
    gf_json_number(j, "time_per_frequency_s", nj ? res->time_total / nj : 0);
    gf_json_number(j, "memory_planned_bytes", (double)res->memory_planned);
    gf_json_number(j, "peak_memory_bytes", gf_memory_peak());
    gf_json_number(j, "volume_m3", r->hs.volume);
    gf_error cerr = {0}; /* the consistency checks of the solve (solver/bem/bem_checks.h) */
    if (gf_bem_consistency_json(j, res, 72, &cerr))
        gf_json_string(j, "consistency_error", cerr.message);
    gf_json_object_end(j);
}

void gf_cli_json_mesh(gf_json *j, const gf_pipeline_mesh_result *r, int check, const char *outdir)
{
    const gf_mesh *m = r->mesh;
    const gf_hydrostatics *hs = &r->hs;
    const gf_stability *st = &r->st;
    const gf_check_report *cr = &r->check;
    const int have_cog = r->have_cog;
    const double rho = r->rho, g = r->g;
    gf_json_object_begin(j, NULL);
    gf_json_string(j, "name", m->name);
    gf_json_int(j, "panels", m->npanel);
    gf_json_int(j, "vertices", m->nvertex);
    gf_json_string(j, "symmetry", gf_symmetry_name(m->symmetry));
    gf_json_int(j, "panels_wetted_whole_body", hs->npanel_wetted);
    int counts[GF_PART_COUNT];
    gf_mesh_part_counts(m, counts);
    gf_json_object_begin(j, "parts");
    for (int k = 0; k < GF_PART_COUNT; k++)
        if (counts[k])
            gf_json_int(j, gf_part_name(k), counts[k]);
    gf_json_object_end(j);
    gf_json_number(j, "rho", rho);
    gf_json_number(j, "g", g);
    gf_json_number(j, "volume", hs->volume);
    gf_json_numbers(j, "volume_xyz", hs->volume_xyz, 3);
    gf_json_numbers(j, "cob", hs->cob, 3);
    gf_json_number(j, "wetted_area", hs->wetted_area);
    gf_json_number(j, "waterplane_area", hs->waterplane_area);
    gf_json_numbers(j, "waterplane_centroid", hs->waterplane_centroid, 2);
    gf_json_numbers(j, "waterplane_inertia", hs->waterplane_inertia, 2);
    gf_json_number(j, "bm_t", hs->bm_t);
    gf_json_number(j, "bm_l", hs->bm_l);
    gf_json_matrix(j, "bbox", &hs->bbox[0][0], 2, 3);
    gf_json_number(j, "length_overall", hs->bbox[1][0] - hs->bbox[0][0]);
    gf_json_number(j, "draft", hs->draft);
    gf_json_number(j, "waterline_length", hs->waterline_box[1][0] - hs->waterline_box[0][0]);
    gf_json_number(j, "waterline_breadth", hs->waterline_box[1][1] - hs->waterline_box[0][1]);
    gf_json_number(j, "displacement", rho * hs->volume);
    gf_json_number(j, "kb", hs->cob[2] + hs->draft);
    gf_json_number(j, "km_t", hs->cob[2] + hs->draft + hs->bm_t);
    gf_json_bool(j, "closed", cr->closed);
    gf_json_bool(j, "oriented", cr->oriented);
    if (have_cog) {
        gf_json_numbers(j, "cog", st->cog, 3);
        gf_json_number(j, "mass", st->mass);
        gf_json_numbers(j, "reference_point", st->ref, 3);
        gf_json_number(j, "gm_t", st->gm_t);
        gf_json_number(j, "gm_l", st->gm_l);
        gf_json_matrix(j, "restoring", st->restoring, 6, 6);
    }
    if (check) {
        gf_json_object_begin(j, "check");
        gf_json_bool(j, "passed", cr->nerror == 0);
        gf_json_int(j, "errors", cr->nerror);
        gf_json_int(j, "warnings", cr->nwarning);
        gf_json_object_begin(j, "counts");
        for (int k = 0; k < GF_CHECK_KIND_COUNT; k++)
            gf_json_int(j, gf_check_kind_name(k), cr->count[k]);
        gf_json_object_end(j);
        gf_json_number(j, "panel_size_max", cr->panel_size_max);
        gf_json_number(j, "aspect_max", cr->aspect_max);
        gf_json_number(j, "warp_max", cr->warp_max);
        gf_json_array_begin(j, "issues");
        char line[512];
        for (int k = 0; k < cr->nissue; k++) {
            gf_json_object_begin(j, NULL);
            gf_json_string(j, "kind", gf_check_kind_name(cr->issue[k].kind));
            gf_json_int(j, "panel", cr->issue[k].panel >= 0 ? cr->issue[k].panel + 1 : 0);
            if (cr->issue[k].other >= 0)
                gf_json_int(j, "other", cr->issue[k].other + 1);
            gf_check_issue_text(m, &cr->issue[k], line, sizeof line);
            gf_json_string(j, "message", line);
            gf_json_object_end(j);
        }
        gf_json_array_end(j);
        gf_json_object_end(j);
    }
    if (outdir) {
        gf_json_object_begin(j, "files");
        char p[4200];
        snprintf(p, sizeof p, "%s/mesh.vtu", outdir);
        gf_json_string(j, "vtu", p);
        snprintf(p, sizeof p, "%s/mesh.gdf", outdir);
        gf_json_string(j, "gdf", p);
        gf_json_object_end(j);
    }
    gf_json_object_end(j);
}
