/* The schema of case files: every key a case may hold, with its type, default, range,
 * unit and documentation. Unknown keys are errors. Names are "section.key" (exactly one
 * dot). Rows are grouped by section; each area keeps its rows together.
 * `gyroflume case --keys` prints this table; cases/README.md is generated from it. */
#include <math.h>

#include "cases/case.h"

#define INF INFINITY

static const gf_case_key schema[] = {
    /* --- case: identification --- */
    {"case.name", GF_KEY_STRING, "\"unnamed\"", 0, 0, NULL, "", "short name of the case, used in output file names"},
    {"case.description", GF_KEY_STRING, "\"\"", 0, 0, NULL, "", "free text describing the case"},

    /* --- environment --- */
    {"environment.rho", GF_KEY_DOUBLE, "1025.0", 500, 2000, NULL, "kg/m^3", "water density"},
    {"environment.g", GF_KEY_DOUBLE, "9.81", 1, 20, NULL, "m/s^2", "acceleration of gravity"},
    {"environment.depth", GF_KEY_DOUBLE, "16.0", 0.01, INF, NULL, "m",
     "water depth; \"inf\" for deep water (the paper's flume: 16 m)"},

    /* --- ship: mass properties and the reference vessel of the seed paper (Table 2) --- */
    {"ship.name", GF_KEY_STRING, "\"tug\"", 0, 0, NULL, "", "vessel name"},
    {"ship.length", GF_KEY_DOUBLE, "32.2", 0.1, 500, NULL, "m", "length overall"},
    {"ship.breadth", GF_KEY_DOUBLE, "9.1", 0.1, 100, NULL, "m", "moulded breadth"},
    {"ship.depth", GF_KEY_DOUBLE, "4.5", 0.1, 50, NULL, "m", "moulded depth (keel to main deck)"},
    {"ship.draft", GF_KEY_DOUBLE, "3.8", 0.01, 50, NULL, "m", "design draft"},
    {"ship.mass", GF_KEY_DOUBLE, "0.0", 0, 1e10, NULL, "kg",
     "displacement mass; 0 = the displaced mass rho V from the mesh"},
    {"ship.gm_t", GF_KEY_DOUBLE, "0.0", 0, 100, NULL, "m",
     "target transverse metacentric height; > 0 places the CoG at KG = KB + BM_T - GM_T (overrides ship.cog z)"},
    {"ship.cog", GF_KEY_DOUBLES, "[0.0, 0.0, 0.0]", 3, 3, NULL, "m", "centre of gravity (x, y, z)"},
    {"ship.reference_point", GF_KEY_DOUBLES, "[]", 0, 3, NULL, "m",
     "reference point of the rotational modes; [] = the centre of gravity"},
    {"ship.roll_inertia", GF_KEY_DOUBLE, "2370000.0", 0, 1e13, NULL, "kg m^2",
     "roll moment of inertia about the CoG (the paper's 'total roll rotational inertia')"},
    {"ship.pitch_gyradius", GF_KEY_DOUBLE, "0.25", 0.01, 1, NULL, "1/L", "pitch radius of gyration / length"},
    {"ship.yaw_gyradius", GF_KEY_DOUBLE, "0.25", 0.01, 1, NULL, "1/L", "yaw radius of gyration / length"},
    {"ship.roll_damping_linear", GF_KEY_DOUBLE, "53360.0", 0, 1e12, NULL, "N m s/rad",
     "linear viscous roll damping (the paper's 53,360)"},

    /* --- mesh --- */
    {"mesh.source", GF_KEY_STRING, "\"tug\"", 0, 0, "tug|hemisphere|sphere|cylinder|box|file|cad", "",
     "where the panels come from"},
    {"mesh.file", GF_KEY_STRING, "\"\"", 0, 0, NULL, "", "mesh file (.gdf .dat .stl .msh) or CAD file (.step .iges .brep)"},
    {"mesh.size", GF_KEY_DOUBLE, "0.5", 0.005, 100, NULL, "m", "target panel size"},

    /* --- bem --- */

    /* --- waves --- */
    {"waves.spectrum", GF_KEY_STRING, "\"pm\"", 0, 0, "regular|pm|jonswap", "",
     "regular wave, Pierson-Moskowitz or JONSWAP irregular sea"},
    {"waves.hs", GF_KEY_DOUBLE, "1.5", 0, 30, NULL, "m", "significant wave height (the wave height of a regular wave)"},
    {"waves.period", GF_KEY_DOUBLE, "4.0", 0.5, 60, NULL, "s", "wave period (see cases/README.md for which)"},
    {"waves.heading", GF_KEY_DOUBLE, "90.0", -360, 360, NULL, "deg",
     "direction the waves travel, from +x counter-clockwise (90: beam seas from starboard)"},
    {"waves.seed", GF_KEY_INT, "1", 0, 2147483647, NULL, "", "seed of the random wave phases"},

    /* --- gyro --- */
    {"gyro.spin_rpm", GF_KEY_DOUBLE, "2000.0", 0, 100000, NULL, "r/min", "flywheel spin rate"},
    {"gyro.controller", GF_KEY_STRING, "\"paper\"", 0, 0, NULL, "", "precession controller"},

    /* --- sim --- */
    {"sim.duration", GF_KEY_DOUBLE, "600.0", 0, 1e7, NULL, "s", "simulated time"},
    {"sim.dt", GF_KEY_DOUBLE, "0.01", 1e-6, 10, NULL, "s", "time step"},
};

const gf_case_key *gf_case_schema(int *nkeys)
{
    if (nkeys)
        *nkeys = (int)(sizeof schema / sizeof schema[0]);
    return schema;
}
