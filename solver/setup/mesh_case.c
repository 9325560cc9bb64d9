#include "solver/setup/mesh_case.h"

#include "mesh/cad.h"
#include "mesh/tug.h"
#include "solver/setup/tug_case.h"

#include <math.h>
#include <stdio.h>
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

/* The mesh sources each mesh.*, tug.* and cad.* key acts on ("tug." stands for every tug key). */
static const struct {
    const char *key;
    const char *sources; /* '|'-separated mesh.source values */
} key_sources[] = {
    {"mesh.file", "file|cad"},
    {"mesh.lid_file", "file"},
    {"mesh.size", "tug|hemisphere|sphere|cylinder|compound_cylinder|box|cad"},
    {"mesh.radius", "hemisphere|sphere|cylinder"},
    {"mesh.depth", "sphere"},
    {"mesh.draft", "cylinder|box"},
    {"mesh.edge_ratio", "hemisphere|cylinder"},
    {"mesh.radii", "compound_cylinder"},
    {"mesh.drafts", "compound_cylinder"},
    {"mesh.length", "box"},
    {"mesh.breadth", "box"},
    {"mesh.symmetry", "tug|hemisphere|sphere|cylinder|compound_cylinder|box"},
    {"mesh.lid", "hemisphere|sphere|cylinder|compound_cylinder|box|file"},
    {"mesh.cut_waterline", "file"},
    {"mesh.stl_tolerance", "file"},
    {"cad.waterplane_z", "cad"},
    {"tug.", "tug"},
};

static int word_in(const char *word, const char *list)
{
    size_t n = strlen(word);
    for (const char *p = list; *p;) {
        const char *bar = strchr(p, '|');
        size_t m = bar ? (size_t)(bar - p) : strlen(p);
        if (m == n && strncmp(p, word, n) == 0)
            return 1;
        p += m + (bar != NULL);
    }
    return 0;
}

static int ends_with_nocase(const char *s, const char *suffix)
{
    size_t n = strlen(s), m = strlen(suffix);
    if (n < m)
        return 0;
    for (size_t i = 0; i < m; i++) {
        char a = s[n - m + i], b = suffix[i];
        if (a >= 'A' && a <= 'Z')
            a = (char)(a - 'A' + 'a');
        if (a != b)
            return 0;
    }
    return 1;
}

int gf_mesh_case_key_applies(const gf_case *c, const char *key)
{
    const char *source = gf_case_string(c, "mesh.source");
    for (size_t i = 0; i < sizeof key_sources / sizeof key_sources[0]; i++) {
        const char *k = key_sources[i].key;
        size_t n = strlen(k);
        int match = k[n - 1] == '.' ? strncmp(key, k, n) == 0 : strcmp(key, k) == 0;
        if (!match)
            continue;
        if (!word_in(source, key_sources[i].sources)) {
            /* a mesh file's lid is meshed by Gmsh at mesh.size (mesh.lid = true) */
            return strcmp(key, "mesh.size") == 0 && strcmp(source, "file") == 0 && gf_case_bool(c, "mesh.lid");
        }
        if (strcmp(key, "mesh.stl_tolerance") == 0)
            return ends_with_nocase(gf_case_string(c, "mesh.file"), ".stl");
        return 1;
    }
    return 1;
}

gf_inertia_form gf_mesh_case_inertia_form(const gf_case *c, char *missing, size_t nmissing)
{
    double x[9];
    if (missing && nmissing)
        missing[0] = '\0';
    if (gf_case_doubles(c, "ship.inertia", x, 9) > 0)
        return GF_INERTIA_MATRIX;
    if (gf_case_doubles(c, "ship.radii_of_gyration", x, 3) > 0)
        return GF_INERTIA_RADII;
    const int roll = gf_case_double(c, "ship.roll_inertia") > 0, pitch = gf_case_double(c, "ship.pitch_gyradius") > 0,
              yaw = gf_case_double(c, "ship.yaw_gyradius") > 0;
    if (roll && pitch && yaw)
        return GF_INERTIA_TUG;
    if (missing && nmissing) {
        if (roll || pitch || yaw)
            snprintf(missing, nmissing, "%s%s%s%s%s (with the %s given), or ship.radii_of_gyration or ship.inertia instead",
                     roll ? "" : "ship.roll_inertia", !roll && (!pitch || !yaw) ? " and " : "",
                     pitch ? "" : "ship.pitch_gyradius", !pitch && !yaw ? " and " : "", yaw ? "" : "ship.yaw_gyradius",
                     roll ? "ship.roll_inertia" : pitch ? "ship.pitch_gyradius" : "ship.yaw_gyradius");
        else
            snprintf(missing, nmissing, "ship.radii_of_gyration = [kxx, kyy, kzz] (m) or ship.inertia = [Ixx, Iyy, Izz, "
                                        "Ixy, Ixz, Iyz] (kg m^2), about the reference point");
    }
    return GF_INERTIA_NONE;
}

int gf_mesh_case_inertia(const gf_case *c, const gf_stability *st, double inertia[9], int *given, gf_error *err)
{
    *given = 0;
    for (int k = 0; k < 9; k++)
        inertia[k] = NAN;
    double x[9];
    const int nmat = gf_case_doubles(c, "ship.inertia", x, 9);
    const int nrad = gf_case_doubles(c, "ship.radii_of_gyration", x, 3);
    const int tug = gf_case_double(c, "ship.roll_inertia") > 0 || gf_case_double(c, "ship.pitch_gyradius") > 0 ||
                    gf_case_double(c, "ship.yaw_gyradius") > 0;
    if ((nmat > 0) + (nrad > 0) + tug > 1)
        return GF_ERROR(err, GF_EINVAL, "the body's inertia is given in more than one form (%s%s%s): give one",
                        nmat > 0 ? "ship.inertia " : "", nrad > 0 ? "ship.radii_of_gyration " : "",
                        tug ? "ship.roll_inertia / pitch_gyradius / yaw_gyradius" : "");
    const double m = st->mass;
    const double r[3] = {st->cog[0] - st->ref[0], st->cog[1] - st->ref[1], st->cog[2] - st->ref[2]};
    const double r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    double I[9] = {0};
    switch (gf_mesh_case_inertia_form(c, NULL, 0)) {
    case GF_INERTIA_NONE:
        return GF_OK;
    case GF_INERTIA_TUG: {
        /* about the CoG, moved to the reference point: I + m (|r|^2 1 - r r^T) */
        const double L = gf_case_double(c, "ship.length");
        const double about_cog[3] = {gf_case_double(c, "ship.roll_inertia"),
                                     m * pow(gf_case_double(c, "ship.pitch_gyradius") * L, 2),
                                     m * pow(gf_case_double(c, "ship.yaw_gyradius") * L, 2)};
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                I[i * 3 + j] = (i == j ? about_cog[i] + m * r2 : 0) - m * r[i] * r[j];
        break;
    }
    case GF_INERTIA_RADII:
        if (nrad != 3)
            return GF_ERROR(err, GF_EINVAL, "ship.radii_of_gyration: expected [kxx, kyy, kzz] (3 numbers), got %d", nrad);
        gf_case_doubles(c, "ship.radii_of_gyration", x, 3);
        memset(I, 0, sizeof I);
        for (int i = 0; i < 3; i++) {
            if (!(x[i] > 0))
                return GF_ERROR(err, GF_EINVAL, "ship.radii_of_gyration: radius %d = %g m is not > 0", i + 1, x[i]);
            I[i * 4] = m * x[i] * x[i];
        }
        break;
    case GF_INERTIA_MATRIX:
        gf_case_doubles(c, "ship.inertia", x, 9);
        if (nmat == 6) {
            const double t[9] = {x[0], x[3], x[4], x[3], x[1], x[5], x[4], x[5], x[2]};
            memcpy(I, t, sizeof I);
        } else if (nmat == 9) {
            memcpy(I, x, sizeof I);
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < i; j++)
                    if (fabs(I[i * 3 + j] - I[j * 3 + i]) > 1e-12 * (fabs(I[0]) + fabs(I[4]) + fabs(I[8])))
                        return GF_ERROR(err, GF_EINVAL, "ship.inertia: entry (%d, %d) = %g differs from (%d, %d) = %g "
                                        "(the tensor is symmetric)", i + 1, j + 1, I[i * 3 + j], j + 1, i + 1, I[j * 3 + i]);
        } else {
            return GF_ERROR(err, GF_EINVAL,
                            "ship.inertia: expected 6 numbers [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] or 9 (the tensor row by row), got %d",
                            nmat);
        }
        for (int i = 0; i < 3; i++)
            if (!(I[i * 4] > 0))
                return GF_ERROR(err, GF_EINVAL, "ship.inertia: the moment I%c%c = %g kg m^2 is not > 0", "xyz"[i], "xyz"[i],
                                I[i * 4]);
        break;
    }
    /* the part about the CoG must be positive definite (leading minors > 0): radii about the
     * reference point shorter than its distance from the CoG are not a body */
    double J[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            J[i * 3 + j] = I[i * 3 + j] - ((i == j ? m * r2 : 0) - m * r[i] * r[j]);
    const double scale = fabs(I[0]) + fabs(I[4]) + fabs(I[8]);
    const double m1 = J[0], m2 = J[0] * J[4] - J[1] * J[3];
    const double m3 = J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) +
                      J[2] * (J[3] * J[7] - J[4] * J[6]);
    if (!(m1 > 1e-12 * scale && m2 > 1e-12 * scale * scale && m3 > 1e-12 * scale * scale * scale))
        return GF_ERROR(err, GF_EINVAL,
                        "the body's inertia about its CoG (the given inertia less m (|r|^2 1 - r r^T), r = CoG - reference "
                        "point, |r| = %g m) is not positive definite", sqrt(r2));
    memcpy(inertia, I, sizeof I);
    *given = 1;
    return GF_OK;
}
