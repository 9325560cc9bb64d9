/* The parametric tug's geometry from a case file (see solver/setup/tug_case.h). */
#include "solver/setup/tug_case.h"

#include <stddef.h>
#include <string.h>

#include "cases/case.h"

/* Case keys of the tug geometry (cases/case_schema.c, section "tug"), field by field. */
static const struct tug_key {
    const char *key; /* case key */
    size_t offset;   /* offsetof(gf_tug_geometry, field) */
    int type;        /* 0: double field, 1: int, 2: int from a boolean key */
} tug_keys[] = {
    {"tug.nstation", offsetof(gf_tug_geometry, nstation), 1},
    {"tug.x_parallel_aft", offsetof(gf_tug_geometry, x_parallel_aft), 0},
    {"tug.x_parallel_fwd", offsetof(gf_tug_geometry, x_parallel_fwd), 0},
    {"tug.x_forefoot", offsetof(gf_tug_geometry, x_forefoot), 0},
    {"tug.stem_half_width", offsetof(gf_tug_geometry, stem_half_width), 0},
    {"tug.stem_depth", offsetof(gf_tug_geometry, stem_depth), 0},
    {"tug.transom_half_breadth", offsetof(gf_tug_geometry, transom_half_breadth), 0},
    {"tug.transom_immersion", offsetof(gf_tug_geometry, transom_immersion), 0},
    {"tug.section_n_mid", offsetof(gf_tug_geometry, section_n_mid), 0},
    {"tug.section_n_bow", offsetof(gf_tug_geometry, section_n_bow), 0},
    {"tug.section_n_transom", offsetof(gf_tug_geometry, section_n_transom), 0},
    {"tug.skeg_x_fwd", offsetof(gf_tug_geometry, skeg_x_fwd), 0},
    {"tug.skeg_x_aft", offsetof(gf_tug_geometry, skeg_x_aft), 0},
    {"tug.skeg_thickness", offsetof(gf_tug_geometry, skeg_thickness), 0},
    {"tug.propeller_diameter", offsetof(gf_tug_geometry, propeller_diameter), 0},
    {"tug.propeller_x", offsetof(gf_tug_geometry, propeller_x), 0},
    {"tug.shaft_height", offsetof(gf_tug_geometry, shaft_height), 0},
    {"tug.propeller_blades", offsetof(gf_tug_geometry, propeller_blades), 1},
    {"tug.propeller_pitch_ratio", offsetof(gf_tug_geometry, propeller_pitch_ratio), 0},
    {"tug.hub_diameter", offsetof(gf_tug_geometry, hub_diameter), 0},
    {"tug.blade_chord", offsetof(gf_tug_geometry, blade_chord), 0},
    {"tug.blade_thickness", offsetof(gf_tug_geometry, blade_thickness), 0},
    {"tug.tip_clearance", offsetof(gf_tug_geometry, tip_clearance), 0},
    {"tug.nozzle_length", offsetof(gf_tug_geometry, nozzle_length), 0},
    {"tug.nozzle_thickness", offsetof(gf_tug_geometry, nozzle_thickness), 0},
    {"tug.strut_thickness", offsetof(gf_tug_geometry, strut_thickness), 0},
    {"tug.rudder_chord", offsetof(gf_tug_geometry, rudder_chord), 0},
    {"tug.rudder_thickness_ratio", offsetof(gf_tug_geometry, rudder_thickness_ratio), 0},
    {"tug.rudder_gap", offsetof(gf_tug_geometry, rudder_gap), 0},
    {"tug.rudder_bottom_height", offsetof(gf_tug_geometry, rudder_bottom_height), 0},
    {"tug.bilge_keel_x_aft", offsetof(gf_tug_geometry, bilge_keel_x_aft), 0},
    {"tug.bilge_keel_x_fwd", offsetof(gf_tug_geometry, bilge_keel_x_fwd), 0},
    {"tug.bilge_keel_depth", offsetof(gf_tug_geometry, bilge_keel_depth), 0},
    {"tug.bilge_keel_thickness", offsetof(gf_tug_geometry, bilge_keel_thickness), 0},
    {"tug.skeg", offsetof(gf_tug_geometry, with_skeg), 2},
    {"tug.propeller", offsetof(gf_tug_geometry, with_propeller), 2},
    {"tug.nozzle", offsetof(gf_tug_geometry, with_nozzle), 2},
    {"tug.rudder", offsetof(gf_tug_geometry, with_rudder), 2},
    {"tug.bilge_keels", offsetof(gf_tug_geometry, with_bilge_keels), 2},
    {"tug.panels_across", offsetof(gf_tug_geometry, panels_across), 1},
    {"tug.panels_across_size", offsetof(gf_tug_geometry, panels_across_size), 0},
    {"tug.tip_panel_ratio", offsetof(gf_tug_geometry, tip_panel_ratio), 0},
};

int gf_tug_geometry_from_case(const gf_case *c, gf_tug_geometry *g, gf_error *err)
{
    memset(g, 0, sizeof *g);
    g->length_overall = gf_case_double(c, "ship.length");
    g->breadth = gf_case_double(c, "ship.breadth");
    g->depth = gf_case_double(c, "ship.depth");
    g->draft = gf_case_double(c, "ship.draft");
    for (size_t i = 0; i < sizeof tug_keys / sizeof tug_keys[0]; i++) {
        char *field = (char *)g + tug_keys[i].offset;
        if (tug_keys[i].type == 2)
            *(int *)field = gf_case_bool(c, tug_keys[i].key) != 0;
        else if (tug_keys[i].type == 1)
            *(int *)field = gf_case_int(c, tug_keys[i].key);
        else
            *(double *)field = gf_case_double(c, tug_keys[i].key);
    }
    /* mesh.symmetry: the tug is meshed whole or as its port half */
    const char *sym = gf_case_string(c, "mesh.symmetry");
    int rc = GF_OK;
    if (strcmp(sym, "y") == 0)
        g->half = 1;
    else if (strcmp(sym, "none") != 0)
        rc = GF_ERROR(err, GF_EINVAL, "mesh.symmetry = \"%s\": the tug is symmetric about y = 0 only (none or y)", sym);
    if (rc == GF_OK)
        rc = gf_tug_geometry_check(g, err);
    if (rc)
        gf_error_prefix(err, "case %s", gf_case_source(c));
    return rc;
}

/* The defaults are the schema's (cases/case_schema.c), the one place they are written. */
int gf_tug_geometry_default(gf_tug_geometry *g, gf_error *err)
{
    memset(g, 0, sizeof *g);
    gf_case *c = gf_case_alloc(err);
    if (c == NULL)
        return err->code;
    int rc = gf_case_load_string(c, "", "defaults", err);
    if (rc == GF_OK)
        rc = gf_tug_geometry_from_case(c, g, err);
    gf_case_free(&c);
    return rc;
}
