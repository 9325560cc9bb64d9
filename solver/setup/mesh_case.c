#include "solver/setup/mesh_case.h"

#include "mesh/cad.h"
#include "mesh/tug.h"
#include "solver/setup/tug_case.h"

#include <math.h>
#include <string.h>

#include "mesh/mesh_io.h"
#include "mesh/mesh_ops.h"
#include "mesh/primitives.h"
#include "mesh/waterline.h"

static int symmetry_from_name(const char *s)
{
    if (strcmp(s, "y") == 0)
        return GF_SYM_Y;
    if (strcmp(s, "x") == 0)
        return GF_SYM_X;
    if (strcmp(s, "xy") == 0)
        return GF_SYM_XY;
    return GF_SYM_NONE;
}

int gf_mesh_from_case(const gf_case *c, gf_mesh **out, gf_error *err)
{
    *out = NULL;
    const char *source = gf_case_string(c, "mesh.source");
    const double size = gf_case_double(c, "mesh.size");
    gf_primitive_options opt = {symmetry_from_name(gf_case_string(c, "mesh.symmetry")), gf_case_bool(c, "mesh.lid")};
    int rc;
    if (strcmp(source, "file") == 0) {
        const char *path = gf_case_string(c, "mesh.file");
        if (path == NULL || path[0] == '\0')
            return GF_ERROR(err, GF_EINVAL, "mesh.source = \"file\" needs mesh.file (a .gdf, .dat, .stl or .msh file)");
        if (gf_mesh_format_from_path(path) == GF_MESH_FORMAT_STL)
            rc = gf_mesh_read_stl(path, gf_case_double(c, "mesh.stl_tolerance"), out, err);
        else
            rc = gf_mesh_read(path, out, err);
        const char *lid_path = gf_case_string(c, "mesh.lid_file");
        if (rc == GF_OK && lid_path && lid_path[0]) { /* the lid from its own file, as HAMS keeps it */
            gf_mesh *lid = NULL, *both = NULL;
            rc = gf_mesh_read(lid_path, &lid, err);
            for (int i = 0; rc == GF_OK && i < lid->npanel; i++)
                if (lid->part[i] != GF_PART_LID)
                    rc = GF_ERROR(err, GF_EINVAL, "%s: panel %d is not on z = 0 (mesh.lid_file holds lid panels only)",
                                  lid_path, i + 1);
            if (rc == GF_OK && lid->symmetry != (*out)->symmetry)
                rc = GF_ERROR(err, GF_EINVAL, "%s: its symmetry differs from that of %s", lid_path, path);
            if (rc == GF_OK && (both = gf_mesh_concat(*out, lid, err)) == NULL)
                rc = err->code;
            gf_mesh_free(&lid);
            if (rc == GF_OK) {
                gf_mesh_free(out);
                *out = both;
            }
        }
        if (rc == GF_OK && gf_case_bool(c, "mesh.cut_waterline")) { /* keep what is below z = 0 */
            gf_mesh *cut = NULL;
            rc = gf_mesh_cut_waterline(*out, &cut, err);
            gf_mesh_free(out);
            *out = cut;
        }
        int has_lid = 0;
        for (int i = 0; rc == GF_OK && i < (*out)->npanel; i++)
            has_lid |= (*out)->part[i] == GF_PART_LID;
        if (rc == GF_OK && opt.lid && !has_lid) { /* mesh the interior waterplane with Gmsh */
            gf_mesh *lidded = NULL;
            rc = gf_mesh_add_lid(*out, size, &lidded, err);
            gf_mesh_free(out);
            *out = lidded;
        }
    } else if (strcmp(source, "hemisphere") == 0) {
        rc = gf_mesh_hemisphere_graded(gf_case_double(c, "mesh.radius"), size, gf_case_double(c, "mesh.edge_ratio"),
                                       &opt, out, err);
    } else if (strcmp(source, "sphere") == 0) {
        rc = gf_mesh_sphere(gf_case_double(c, "mesh.radius"), gf_case_double(c, "mesh.depth"), size, &opt, out, err);
    } else if (strcmp(source, "cylinder") == 0) {
        rc = gf_mesh_cylinder_graded(gf_case_double(c, "mesh.radius"), gf_case_double(c, "mesh.draft"), size,
                                     gf_case_double(c, "mesh.edge_ratio"), &opt, out, err);
    } else if (strcmp(source, "compound_cylinder") == 0) {
        double radius[GF_COMPOUND_MAX], draft[GF_COMPOUND_MAX];
        int nr = gf_case_doubles(c, "mesh.radii", radius, GF_COMPOUND_MAX);
        int nd = gf_case_doubles(c, "mesh.drafts", draft, GF_COMPOUND_MAX);
        if (nr != nd)
            return GF_ERROR(err, GF_EINVAL, "mesh.source = \"compound_cylinder\": %d mesh.radii but %d mesh.drafts "
                            "(expected one draft per radius)", nr, nd);
        rc = gf_mesh_compound_cylinder(nr, radius, draft, size, &opt, out, err);
    } else if (strcmp(source, "box") == 0) {
        rc = gf_mesh_box(gf_case_double(c, "mesh.length"), gf_case_double(c, "mesh.breadth"),
                         gf_case_double(c, "mesh.draft"), size, &opt, out, err);
    } else if (strcmp(source, "tug") == 0) {
        gf_tug_geometry geometry;
        rc = gf_tug_geometry_from_case(c, &geometry, err);
        if (rc == GF_OK)
            rc = gf_tug_mesh(&geometry, size, out, err);
    } else if (strcmp(source, "cad") == 0) {
        const char *path = gf_case_string(c, "mesh.file");
        if (*path == '\0')
            return GF_ERROR(err, GF_EINVAL, "mesh.source = \"cad\" needs mesh.file (a .step, .iges or .brep file)");
        rc = gf_cad_mesh(path, size, gf_case_double(c, "cad.waterplane_z"), out, err);
    } else {
        return GF_ERROR(err, GF_EINVAL, "mesh.source = \"%s\": expected tug, hemisphere, sphere, cylinder, compound_cylinder, box, file or cad",
                        source);
    }
    if (rc != GF_OK && strcmp(source, "file") != 0) /* file errors already name the file */
        gf_error_prefix(err, "mesh.source = \"%s\"", source);
    return rc;
}

int gf_mesh_case_stability(const gf_case *c, const gf_hydrostatics *hs, const double *cog_override,
                           double rho_override, double g_override, int *have_cog, gf_stability *st, double *rho,
                           double *g, gf_error *err)
{
    *have_cog = 0;
    memset(st, 0, sizeof *st);
    *rho = rho_override > 0 ? rho_override : gf_case_double(c, "environment.rho");
    *g = g_override > 0 ? g_override : gf_case_double(c, "environment.g");
    double cog[3] = {0, 0, 0};
    gf_case_doubles(c, "ship.cog", cog, 3);
    const double gm_t = gf_case_double(c, "ship.gm_t");
    if (cog_override) {
        memcpy(cog, cog_override, sizeof cog);
        *have_cog = 1;
    } else if (gm_t > 0) {
        /* GM_T = KB + BM_T - KG, heights in one frame: zg = zb + BM_T - GM_T. Unless ship.cog
         * says otherwise, the CoG stands on the vertical through the centre of buoyancy: the
         * free-floating equilibrium at the meshed draft and trim (no heel or trim moment). */
        if (!gf_case_is_set(c, "ship.cog")) {
            cog[0] = hs->cob[0];
            cog[1] = hs->cob[1];
        }
        cog[2] = hs->cob[2] + hs->bm_t - gm_t;
        *have_cog = 1;
    } else if (gf_case_is_set(c, "ship.cog")) {
        *have_cog = 1;
    }
    if (!*have_cog)
        return GF_OK;
    double ref[3];
    const int nref = gf_case_doubles(c, "ship.reference_point", ref, 3);
    if (nref == 0)
        memcpy(ref, cog, sizeof ref);
    else if (nref != 3)
        return GF_ERROR(err, GF_EINVAL, "ship.reference_point: expected [] or 3 numbers, got %d", nref);
    return gf_hydrostatics_stability(hs, *rho, *g, gf_case_double(c, "ship.mass"), cog, ref, st, err);
}
