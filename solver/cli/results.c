#include "solver/cli/results.h"

#include <stdio.h>
#include <string.h>

#include "mesh/mesh_check.h"
#include "mesh/mesh_ops.h"
#include "solver/bem/bem_checks.h"
#include "solver/bem/linear_solver.h"

/* The members of a summary object. */
static void summary_members(gf_json *j, const gf_td_summary *s)
{
    gf_json_number(j, "roll_mean_amplitude_deg", s->roll_mean_amplitude_deg);
    gf_json_number(j, "roll_significant_amplitude_deg", s->roll_significant_amplitude_deg);
    gf_json_number(j, "roll_rms_deg", s->roll_rms_deg);
    gf_json_number(j, "precession_max_deg", s->precession_max_deg);
    gf_json_number(j, "gimbal_torque_rms", s->gimbal_torque_rms);
    gf_json_number(j, "wave_hs_measured", s->wave_hs_measured);
    gf_json_number(j, "wall_s", s->wall_s);
    gf_json_number(j, "transient_s", s->transient_s);
    gf_json_number(j, "record_s", s->record_s);
    gf_json_int(j, "roll_cycles", s->ncycles);
    gf_json_int(j, "npeaks", s->npeaks);
    gf_json_numbers(j, "roll_mean_amplitude_ci95_deg", s->roll_mean_amplitude_ci_deg, 2);
    gf_json_numbers(j, "roll_significant_amplitude_ci95_deg", s->roll_significant_amplitude_ci_deg, 2);
    gf_json_number(j, "roll_mean_amplitude_se_deg", s->roll_mean_amplitude_se_deg);
    gf_json_number(j, "roll_significant_amplitude_se_deg", s->roll_significant_amplitude_se_deg);
    gf_json_number(j, "peaks_effective", s->peaks_effective);
    gf_json_string(j, "statistics", gf_td_stats_flag_name(s->flag));
    if (s->decay.analysed) {
        const gf_td_decay *d = &s->decay;
        gf_json_object_begin(j, "decay");
        gf_json_int(j, "npeaks", d->npeaks);
        gf_json_number(j, "first_peak_deg", d->phi0_deg);
        gf_json_number(j, "period_s", d->period_s);
        gf_json_number(j, "a", d->a);
        gf_json_number(j, "b_per_rad", d->b);
        gf_json_number(j, "restoring", d->restoring);
        gf_json_number(j, "B1", d->b1);
        gf_json_number(j, "B2", d->b2);
        gf_json_number(j, "fit_rms", d->fit_rms);
        gf_json_object_end(j);
    }
}

void gf_cli_json_summary(gf_json *j, const char *key, const gf_td_summary *s)
{
    gf_json_object_begin(j, key);
    summary_members(j, s);
    gf_json_object_end(j);
}

static void notes_add(gf_result_notes *notes, const char *prefix, const char *text)
{
    if (notes->n < GF_RESULT_NOTES_MAX)
        snprintf(notes->text[notes->n++], sizeof notes->text[0], "%s%s", prefix, text);
}

static void notes_summary(gf_result_notes *notes, const char *prefix, const gf_td_summary *s)
{
    char t[512];
    if (gf_td_summary_note(s, t, sizeof t))
        notes_add(notes, prefix, t);
}

void gf_result_notes_sim(const gf_pipeline_sim_result *r, gf_result_notes *notes)
{
    notes->n = 0;
    notes_summary(notes, "", &r->summary);
    if (!r->paper && r->excitation_outside > 0.01) {
        char t[256];
        snprintf(t, sizeof t, "%.1f %% of the wave variance lies outside the hydro table's frequencies (excitation "
                              "held at the end values there)", 100 * r->excitation_outside);
        notes_add(notes, "", t);
    }
    if (!r->paper && r->table_min_eig < -1e-3) {
        char t[256];
        snprintf(t, sizeof t, "the hydro table's B(w) is not passive at %.3g rad/s (smallest eigenvalue of the "
                              "unit-free matrix %.3g); the radiation memory uses its passive projection there",
                 r->table_min_eig_omega, r->table_min_eig);
        notes_add(notes, "", t);
    }
}

void gf_result_notes_run(const gf_pipeline_run_result *r, int gyro_on_only, gf_result_notes *notes)
{
    notes->n = 0;
    if (!gyro_on_only)
        notes_summary(notes, "gyro off: ", &r->off);
    notes_summary(notes, gyro_on_only ? "" : "gyro on: ", &r->on);
}

static void json_notes(gf_json *j, const gf_result_notes *notes)
{
    gf_json_array_begin(j, "notes");
    for (int k = 0; k < notes->n; k++)
        gf_json_string(j, NULL, notes->text[k]);
    gf_json_array_end(j);
}

static void json_sea(gf_json *j, const gf_pipeline_sea *sea)
{
    gf_json_object_begin(j, "sea");
    gf_json_string(j, "spectrum", sea->spectrum);
    gf_json_number(j, "hs", sea->hs);
    gf_json_number(j, "tp", sea->tp);
    gf_json_number(j, "heading", sea->heading);
    gf_json_object_end(j);
}

/* The files a run read and wrote: named, then as the lists "read" and "written". */
typedef struct run_files {
    const gf_case *c;
    const gf_pipeline_hydro_result *hydro; /* NULL: none (the paper model) */
    const char *h5[2], *xmf[2];            /* gyro off (or NULL), main run */
} run_files;

static int is_file(const char *hydro_path)
{
    return *hydro_path && strcmp(hydro_path, "analytic") != 0;
}

static void json_files(gf_json *j, const run_files *f)
{
    static const char *h5_key[2] = {"run_gyro_off_h5", "run_h5"}, *xmf_key[2] = {"run_gyro_off_xmf", "run_xmf"};
    const char *case_file = gf_case_source(f->c);
    const gf_pipeline_hydro_result *h = f->hydro;
    const int computed = h && h->source == GF_PIPELINE_HYDRO_COMPUTED;
    /* the mesh files a BEM of the case read (mesh.source file or cad) */
    const char *mesh_src = gf_case_string(f->c, "mesh.source");
    const int mesh_files = computed && (!strcmp(mesh_src, "file") || !strcmp(mesh_src, "cad"));
    const char *mesh_file = gf_case_string(f->c, "mesh.file"), *lid_file = gf_case_string(f->c, "mesh.lid_file");
    gf_json_object_begin(j, "files");
    if (*case_file)
        gf_json_string(j, "case", case_file);
    else
        gf_json_null(j, "case");
    gf_json_string(j, "case_hash", gf_case_hash(f->c));
    if (h) {
        gf_json_object_begin(j, "hydro");
        gf_json_string(j, "path", h->path);
        gf_json_string(j, "source", gf_pipeline_hydro_source_name(h->source));
        if (h->cache_key[0])
            gf_json_string(j, "cache_key", h->cache_key);
        else
            gf_json_null(j, "cache_key");
        gf_json_object_end(j);
    }
    for (int k = 0; k < 2; k++) {
        if (f->h5[k])
            gf_json_string(j, h5_key[k], f->h5[k]);
        if (f->xmf[k] && *f->xmf[k])
            gf_json_string(j, xmf_key[k], f->xmf[k]);
    }
    gf_json_array_begin(j, "read");
    if (*case_file)
        gf_json_string(j, NULL, case_file);
    if (mesh_files && *mesh_file)
        gf_json_string(j, NULL, mesh_file);
    if (mesh_files && *lid_file)
        gf_json_string(j, NULL, lid_file);
    if (h && is_file(h->path))
        gf_json_string(j, NULL, h->path);
    gf_json_array_end(j);
    gf_json_array_begin(j, "written");
    if (computed)
        gf_json_string(j, NULL, h->path);
    for (int k = 0; k < 2; k++) {
        if (f->h5[k])
            gf_json_string(j, NULL, f->h5[k]);
        if (f->xmf[k] && *f->xmf[k])
            gf_json_string(j, NULL, f->xmf[k]);
    }
    gf_json_array_end(j);
    gf_json_object_end(j);
}

void gf_cli_json_sim(gf_json *j, const gf_case *c, const gf_pipeline_sim_result *r, const char *output,
                     int with_notes)
{
    const gf_td_summary *s = &r->summary;
    gf_json_object_begin(j, NULL);
    summary_members(j, s); /* at the top level, as `sim --json` has always printed them */
    run_files f = {.c = c, .hydro = r->paper ? NULL : &r->hydro, .h5 = {NULL, output}, .xmf = {NULL, r->output_xmf}};
    json_files(j, &f);
    json_sea(j, &r->sea);
    gf_json_number(j, "duration_s", r->duration_s);
    if (with_notes) {
        gf_result_notes notes;
        gf_result_notes_sim(r, &notes);
        json_notes(j, &notes);
    }
    gf_json_object_end(j);
}

void gf_cli_json_run(gf_json *j, const gf_case *c, const gf_pipeline_run_result *r, const char *output,
                     int gyro_on_only, int with_notes)
{
    gf_json_object_begin(j, NULL);
    if (!gyro_on_only)
        gf_cli_json_summary(j, "gyro_off", &r->off);
    gf_cli_json_summary(j, "gyro_on", &r->on);
    gf_json_number(j, "anti_roll_rate", r->anti_roll_rate);
    run_files f = {.c = c,
                   .hydro = &r->hydro,
                   .h5 = {gyro_on_only ? NULL : r->output_off, output},
                   .xmf = {gyro_on_only ? NULL : r->output_off_xmf, r->output_xmf}};
    json_files(j, &f);
    json_sea(j, &r->sea);
    gf_json_number(j, "duration_s", r->duration_s);
    if (with_notes) {
        gf_result_notes notes;
        gf_result_notes_run(r, gyro_on_only, &notes);
        json_notes(j, &notes);
    }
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
    gf_json_number(j, "setup_cpu_s", res->cpu_setup);
    gf_json_bool(j, "rankine_cached", res->rankine_cached);
    gf_json_number(j, "rankine_cache_bytes", (double)res->memory_rankine);
    int nj = r->nfreq + (r->limits ? 2 : 0);
    gf_json_number(j, "time_per_frequency_s", nj ? res->time_total / nj : 0);
    gf_json_number(j, "memory_planned_bytes", (double)res->memory_planned);
    if (res->compressed_near_blocks) { /* the compressed solver's blocks by type */
        gf_json_object_begin(j, "compressed");
        gf_json_int(j, "near_blocks", res->compressed_near_blocks);
        gf_json_int(j, "far_blocks", res->compressed_far_blocks);
        gf_json_number(j, "near_bytes", (double)res->memory_near_planned);
        gf_json_number(j, "far_bytes_planned", (double)res->memory_far_planned);
        gf_json_number(j, "far_bytes", (double)res->memory_far);
        gf_json_int(j, "rank_max", res->compressed_rank_max);
        gf_json_number(j, "ratio_to_dense", res->compressed_ratio);
        gf_json_object_end(j);
    }
    gf_json_number(j, "peak_memory_bytes", gf_memory_peak());
    /* the ranks of an MPI run: each one's plan (the rank with the most rows) and measured peak */
    gf_json_int(j, "ranks", res->nrank);
    gf_json_array_begin(j, "rank_memory");
    for (int q = 0; q < res->nrank && res->rank_memory_peak; q++) {
        gf_json_object_begin(j, NULL);
        gf_json_int(j, "rank", q);
        gf_json_number(j, "planned_bytes", (double)res->memory_planned);
        gf_json_number(j, "peak_bytes", res->rank_memory_peak[q]);
        gf_json_object_end(j);
    }
    gf_json_array_end(j);
    gf_json_number(j, "volume_m3", r->hs.volume);
    const gf_bem_resolution *rs = &r->resolution; /* panels per wavelength (solver/bem/bem_checks.h) */
    if (rs->panels_per_wavelength) {
        gf_json_object_begin(j, "resolution");
        gf_json_number(j, "panel_size", rs->panel_size);
        gf_json_number(j, "panels_per_wavelength_min", rs->panels_per_wavelength_min);
        gf_json_numbers(j, "omega", res->hydro->omega, rs->nfreq);
        gf_json_numbers(j, "panels_per_wavelength", rs->panels_per_wavelength, rs->nfreq);
        gf_json_array_begin(j, "unresolved_omega");
        for (int f = 0; f < rs->nfreq; f++)
            if (!(rs->panels_per_wavelength[f] >= rs->panels_per_wavelength_min))
                gf_json_number(j, NULL, res->hydro->omega[f]);
        gf_json_array_end(j);
        gf_json_bool(j, "resolved", rs->nunresolved == 0);
        gf_json_object_end(j);
    }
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
        snprintf(p, sizeof p, "%s/mesh.dat", outdir);
        gf_json_string(j, "nemoh", p);
        snprintf(p, sizeof p, "%s/mesh.pnl", outdir);
        gf_json_string(j, "hams", p);
        int nlid = 0;
        for (int i = 0; i < m->npanel; i++)
            nlid += m->part[i] == GF_PART_LID;
        if (nlid) {
            snprintf(p, sizeof p, "%s/mesh_waterplane.pnl", outdir);
            gf_json_string(j, "hams_waterplane", p);
        }
        gf_json_object_end(j);
    }
    gf_json_object_end(j);
}
