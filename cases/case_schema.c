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
    /* waves: time-domain helper's rows (solver/waves.h) */
    {"waves.period_type", GF_KEY_STRING, "\"peak\"", 0, 0, "peak|mean|zero", "",
     "which period waves.period is: peak Tp (default; the paper's T = 4.0 s of its PM sea read as Tp, "
     "STAR-CCM+'s PM input), mean T1 = 2 pi m0/m1 or zero-crossing Tz = 2 pi sqrt(m0/m2)"},
    {"waves.gamma", GF_KEY_DOUBLE, "3.3", 1, 20, NULL, "", "JONSWAP peak enhancement factor"},
    {"waves.components", GF_KEY_INT, "200", 1, 100000, NULL, "",
     "number of wave components (random frequency inside each of equal bins)"},
    {"waves.omega_min", GF_KEY_DOUBLE, "0.0", 0, 100, NULL, "rad/s",
     "lower end of the component band; 0 = where 0.5 % of the energy lies below"},
    {"waves.omega_max", GF_KEY_DOUBLE, "0.0", 0, 100, NULL, "rad/s",
     "upper end of the component band; 0 = where 0.5 % of the energy lies above"},

    /* --- gyro --- */
    {"gyro.spin_rpm", GF_KEY_DOUBLE, "2000.0", 0, 100000, NULL, "r/min", "flywheel spin rate"},
    {"gyro.controller", GF_KEY_STRING, "\"paper\"", 0, 0, NULL, "", "precession controller"},

    /* --- sim --- */
    {"sim.duration", GF_KEY_DOUBLE, "600.0", 0, 1e7, NULL, "s", "simulated time"},
    {"sim.dt", GF_KEY_DOUBLE, "0.01", 1e-6, 10, NULL, "s", "time step"},
    /* sim: time-domain helper's rows (solver/td.h) */
    {"sim.model", GF_KEY_STRING, "\"cummins\"", 0, 0, "cummins|paper", "",
     "cummins: 6-DOF Cummins equation on hydro.h5; paper: the seed paper's roll-only model (its Section 4)"},
    {"sim.hydro", GF_KEY_STRING, "\"\"", 0, 0, NULL, "",
     "hydro.h5 to read; \"\" = the cached BEM result of `gyroflume run`; \"analytic\" = the closed-form test model of solver/td_analytic.h (not a hull)"},
    {"sim.radiation", GF_KEY_STRING, "\"state_space\"", 0, 0, "state_space|convolution|none", "",
     "radiation memory: state space fitted to K(jw), direct convolution of K(t) (reference), or none"},
    {"sim.modes", GF_KEY_DOUBLES, "[1, 2, 3, 4, 5, 6]", 1, 6, NULL, "",
     "modes solved (1 surge .. 6 yaw); the others are held at zero"},
    {"sim.memory", GF_KEY_DOUBLE, "40.0", 1, 1000, NULL, "s", "length of the convolution memory"},
    {"sim.ss_tolerance", GF_KEY_DOUBLE, "0.01", 1e-6, 0.5, NULL, "", "relative RMS tolerance of the state-space fit"},
    {"sim.ss_max_order", GF_KEY_INT, "10", 2, 20, NULL, "", "largest state-space order per mode pair"},
    {"sim.ramp", GF_KEY_DOUBLE, "20.0", 0, 1e6, NULL, "s", "excitation ramp-in time (half cosine)"},
    {"sim.transient", GF_KEY_DOUBLE, "50.0", 0, 1e7, NULL, "s", "statistics ignore t < transient"},
    {"sim.output_every", GF_KEY_INT, "1", 1, 1000000, NULL, "", "record every n-th step in run.h5"},
    {"sim.initial_roll", GF_KEY_DOUBLE, "0.0", -90, 90, NULL, "deg", "initial roll angle (free decay)"},
};

const gf_case_key *gf_case_schema(int *nkeys)
{
    if (nkeys)
        *nkeys = (int)(sizeof schema / sizeof schema[0]);
    return schema;
}
