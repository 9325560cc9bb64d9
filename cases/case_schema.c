/* The schema of case files: every key a case may hold, with its type, default, range,
 * unit and documentation. Unknown keys are errors. Names are "section.key" (exactly one
 * dot). Rows are grouped by section; each area keeps its rows together.
 * `gyroflume case --keys` prints this table; cases/README.md is generated from it. */
#include <math.h>
#include <string.h>

#include "cases/case.h"

#define INF INFINITY

static const gf_case_key schema[] = {
    /* --- case: identification --- */
    {"case.name", GF_KEY_STRING, "\"unnamed\"", 0, 0, NULL, "", "short name of the case, used in output file names"},
    {"case.description", GF_KEY_STRING, "\"\"", 0, 0, NULL, "", "free text describing the case"},

    /* --- environment --- */
    {"environment.rho", GF_KEY_DOUBLE, "1025.0", 500, 2000, NULL, "kg/m^3", "water density"},
    {"environment.g", GF_KEY_DOUBLE, "9.81", 1, 20, NULL, "m/s^2", "acceleration of gravity"},
    {"environment.depth", GF_KEY_DOUBLE, "\"inf\"", 0.01, INF, NULL, "m",
     "water depth; \"inf\" (the default) for deep water"},

    /* --- ship: mass properties (neutral defaults: a body is given its own in its case file;
     * the tug's are in cases/tug.cfg) and the principal dimensions of the parametric tug --- */
    {"ship.name", GF_KEY_STRING, "\"body\"", 0, 0, NULL, "", "name of the body (hydro.h5 /body1/properties/name)"},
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
    {"ship.radii_of_gyration", GF_KEY_DOUBLES, "[]", 0, 3, NULL, "m",
     "radii of gyration [kxx, kyy, kzz] about the reference point: inertia m k^2 (m the mass); [] = not given "
     "(one of the inertia forms is needed for the RAOs and the time domain)"},
    {"ship.inertia", GF_KEY_DOUBLES, "[]", 0, 9, NULL, "kg m^2",
     "inertia tensor about the reference point, [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] or its 9 entries row by row "
     "(as in the mass matrix: Ixy = -integral of x y dm); [] = not given"},
    {"ship.roll_inertia", GF_KEY_DOUBLE, "0.0", 0, 1e13, NULL, "kg m^2",
     "roll moment of inertia about the CoG, with ship.pitch_gyradius and ship.yaw_gyradius (the form of the seed "
     "paper's Table 2, cases/tug.cfg: 2,370,000); 0 = not given"},
    {"ship.pitch_gyradius", GF_KEY_DOUBLE, "0.0", 0, 1, NULL, "1/L",
     "pitch radius of gyration about the CoG / ship.length (beside ship.roll_inertia); 0 = not given"},
    {"ship.yaw_gyradius", GF_KEY_DOUBLE, "0.0", 0, 1, NULL, "1/L",
     "yaw radius of gyration about the CoG / ship.length (beside ship.roll_inertia); 0 = not given"},
    {"ship.roll_damping_linear", GF_KEY_DOUBLE, "0.0", 0, 1e12, NULL, "N m s/rad",
     "external linear viscous roll damping (the tug's: 53,360, cases/tug.cfg); 0 = none"},

    /* --- mesh --- */
    {"mesh.source", GF_KEY_STRING, "\"tug\"", 0, 0, "tug|hemisphere|sphere|cylinder|compound_cylinder|box|file|cad", "",
     "where the panels come from"},
    {"mesh.file", GF_KEY_STRING, "\"\"", 0, 0, NULL, "", "mesh file (.gdf .dat .pnl .stl .msh .vtu) or CAD file (.step .iges .brep)"},
    {"mesh.lid_file", GF_KEY_STRING, "\"\"", 0, 0, NULL, "",
     "mesh.source = file: a second mesh file holding the lid (panels on z = 0, e.g. HAMS's WaterplaneMesh.pnl)"},
    {"mesh.size", GF_KEY_DOUBLE, "0.5", 0.005, 100, NULL, "m", "target panel size"},
    /* mesh helper: primitives (mesh/primitives.h) and checks (mesh/mesh_check.h) */
    {"mesh.radius", GF_KEY_DOUBLE, "1.0", 1e-3, 1000, NULL, "m", "hemisphere, sphere and cylinder radius"},
    {"mesh.depth", GF_KEY_DOUBLE, "2.0", 1e-3, 10000, NULL, "m", "sphere: depth of its centre below z = 0 (> radius)"},
    {"mesh.draft", GF_KEY_DOUBLE, "1.0", 1e-3, 1000, NULL, "m", "cylinder and box draft"},
    {"mesh.edge_ratio", GF_KEY_DOUBLE, "1.0", 0.01, 1, NULL, "",
     "hemisphere and cylinder: panel size at the waterline (and the cylinder's bottom edge) over the largest, "
     "graded smoothly (1: uniform)"},
    {"mesh.radii", GF_KEY_DOUBLES, "[0.5, 1.0]", 1, 16, NULL, "m",
     "compound_cylinder: outer radius of each coaxial region, inner to outer (increasing)"},
    {"mesh.drafts", GF_KEY_DOUBLES, "[0.5, 0.25]", 1, 16, NULL, "m",
     "compound_cylinder: draft of each region's flat bottom (one per radius)"},
    {"mesh.length", GF_KEY_DOUBLE, "10.0", 1e-3, 10000, NULL, "m", "box length (along x)"},
    {"mesh.breadth", GF_KEY_DOUBLE, "4.0", 1e-3, 10000, NULL, "m", "box breadth (along y)"},
    {"mesh.symmetry", GF_KEY_STRING, "\"none\"", 0, 0, "none|y|x|xy", "",
     "primitives: mesh only the half y >= 0 (y), x >= 0 (x) or the quarter (xy); files carry their own"},
    {"mesh.lid", GF_KEY_BOOL, "false", 0, 0, NULL, "", "add lid panels on the interior waterplane z = 0 (primitives; files without a lid: meshed by Gmsh at mesh.size)"},
    {"mesh.cut_waterline", GF_KEY_BOOL, "false", 0, 0, NULL, "",
     "files: cut the mesh at z = 0 and keep what is below (a closed hull given with its above-water part)"},
    {"mesh.wavelength_min", GF_KEY_DOUBLE, "0.0", 0, 1e6, NULL, "m",
     "checks: shortest wavelength the mesh must resolve; 0 = no panel-size check"},
    {"mesh.panels_per_wavelength", GF_KEY_DOUBLE, "6.0", 1, 100, NULL, "", "checks: panels required per wavelength"},
    {"mesh.stl_tolerance", GF_KEY_DOUBLE, "0.0", 0, 1, NULL, "m",
     "STL files: distance under which vertices are merged; 0 = 1e-6 of the body size"},

    /* --- bem: frequency-domain radiation/diffraction (solver/bem/bem.h, gyroflume bem) --- */
    {"bem.omega", GF_KEY_DOUBLES, "[0.2, 3.0, 0.1]", 3, 3, NULL, "rad/s",
     "circular frequencies as [first, last, step] (used unless bem.periods is set)"},
    {"bem.periods", GF_KEY_DOUBLES, "[]", 0, 1000, NULL, "s", "wave periods instead of bem.omega"},
    {"bem.headings", GF_KEY_DOUBLES, "[0.0, 45.0, 90.0, 135.0, 180.0]", 0, 360, NULL, "deg",
     "wave headings: direction the waves travel, from +x counter-clockwise (0 and 360 are the same direction)"},
    {"bem.limits", GF_KEY_BOOL, "true", 0, 0, NULL, "", "also solve w = 0 and w = inf (A(0), A(inf))"},
    {"bem.lid", GF_KEY_STRING, "\"default\"", 0, 0, "default|auto|mesh|none", "",
     "irregular-frequency lid: the mesh's lid if it has one else generated (default), always generated, the "
     "mesh's, or none"},
    {"bem.lid_size", GF_KEY_DOUBLE, "0.0", 0, 100, NULL, "m", "panel size of a generated lid; 0 = mean waterline edge"},
    {"bem.lid_gap", GF_KEY_DOUBLE, "0.0", -1, 1000, NULL, "m",
     "lid panels closer than this to the waterline are left out (partial lid); 0 = 2.5 waterline edges, -1 = none"},
    {"bem.solver", GF_KEY_STRING, "\"auto\"", 0, 0, "auto|lu|gmres|compressed", "",
     "linear solver: dense LU, preconditioned GMRES, chosen by memory and estimated cost (unknowns, right-hand sides), or "
     "GMRES on compressed influence matrices (low-rank far blocks, never assembled dense)"},
    {"bem.compressed_tol", GF_KEY_DOUBLE, "1e-5", 1e-12, 1e-1, NULL, "",
     "compressed solver: relative tolerance of the low-rank far blocks (ACA, recompressed)"},
    {"bem.compressed_eta", GF_KEY_DOUBLE, "1.0", 0.05, 10, NULL, "",
     "compressed solver: blocks with min(diameter) <= eta x distance are far (low rank)"},
    {"bem.compressed_max_rank", GF_KEY_INT, "128", 1, 100000, NULL, "",
     "compressed solver: most terms of a far block (a block needing more is an error)"},
    {"bem.compressed_plan_rank", GF_KEY_INT, "16", 1, 100000, NULL, "",
     "compressed solver: far-block rank the memory plan assumes (the fill stops if the ranks reached do not fit)"},
    {"bem.gmres_tol", GF_KEY_DOUBLE, "1e-10", 1e-15, 1e-2, NULL, "", "GMRES relative residual tolerance"},
    {"bem.threads", GF_KEY_INT, "0", 0, 4096, NULL, "", "OpenMP threads; 0 = all"},
    {"bem.panels_per_wavelength_min", GF_KEY_DOUBLE, "8.0", 1, 1000, NULL, "",
     "resolution guard: a frequency whose wavelength is under this many wetted-panel sizes (90th percentile of "
     "the longest edge) is reported as unresolved"},
    {"bem.keep_solution", GF_KEY_BOOL, "true", 0, 0, NULL, "",
     "store the per-panel potentials of every mode, frequency and heading in hydro.h5"},
    /* --- tug geometry (mesh/tug.h; principal dimensions from ship.*) -- tug helper.
     * The paper gives only Table 2; these are a designed typical single-screw harbour tug. --- */
    {"tug.nstation", GF_KEY_INT, "21", 7, 400, NULL, "", "number of lofted hull stations (cosine-spaced)"},
    {"tug.x_parallel_aft", GF_KEY_DOUBLE, "-1.0", -250, 250, NULL, "m", "aft end of the parallel middle body (x from midships); aft of it the keel rises and the breadth falls"},
    {"tug.x_parallel_fwd", GF_KEY_DOUBLE, "4.0", -250, 250, NULL, "m", "forward end of the parallel middle body; forward of it the waterline narrows (elliptic)"},
    {"tug.x_forefoot", GF_KEY_DOUBLE, "8.0", -250, 250, NULL, "m", "forward of it the keel rises elliptically to the stem foot"},
    {"tug.stem_half_width", GF_KEY_DOUBLE, "0.15", 0.001, 50, NULL, "m", "half-width of the blunt stem face"},
    {"tug.stem_depth", GF_KEY_DOUBLE, "1.9", 0.001, 50, NULL, "m", "depth of the stem foot below the waterline"},
    {"tug.transom_half_breadth", GF_KEY_DOUBLE, "4.1", 0.01, 50, NULL, "m", "waterline half-breadth at the transom"},
    {"tug.transom_immersion", GF_KEY_DOUBLE, "0.4", 0.05, 50, NULL, "m", "depth of the transom's lowest point below the waterline"},
    {"tug.section_n_mid", GF_KEY_DOUBLE, "3.5", 1.5, 12, NULL, "", "super-ellipse exponent of the midship section (2 ellipse; larger: fuller, harder bilge)"},
    {"tug.section_n_bow", GF_KEY_DOUBLE, "2.0", 1.5, 12, NULL, "", "super-ellipse exponent at the stem"},
    {"tug.section_n_transom", GF_KEY_DOUBLE, "4.5", 1.5, 12, NULL, "", "super-ellipse exponent at the transom"},
    {"tug.skeg_x_fwd", GF_KEY_DOUBLE, "-4.0", -250, 250, NULL, "m", "forward end of the skeg"},
    {"tug.skeg_x_aft", GF_KEY_DOUBLE, "-11.6", -250, 250, NULL, "m", "aft end of the skeg (the shaft leaves it)"},
    {"tug.skeg_thickness", GF_KEY_DOUBLE, "0.8", 0.05, 20, NULL, "m", "skeg thickness"},
    {"tug.propeller_diameter", GF_KEY_DOUBLE, "2.2", 0.1, 20, NULL, "m", "propeller diameter over the blade tips"},
    {"tug.propeller_x", GF_KEY_DOUBLE, "-13.3", -250, 250, NULL, "m", "x of the propeller plane (the nozzle's mid-chord)"},
    {"tug.shaft_height", GF_KEY_DOUBLE, "1.4", 0.05, 50, NULL, "m", "shaft axis height above the keel"},
    {"tug.propeller_blades", GF_KEY_INT, "4", 0, 7, NULL, "", "number of propeller blades (0: the hub only; 1 is refused)"},
    {"tug.propeller_pitch_ratio", GF_KEY_DOUBLE, "1.0", 0.2, 3, NULL, "", "propeller pitch / diameter"},
    {"tug.hub_diameter", GF_KEY_DOUBLE, "0.6", 0.01, 10, NULL, "m", "propeller hub diameter"},
    {"tug.blade_chord", GF_KEY_DOUBLE, "0.6", 0.01, 10, NULL, "m", "blade chord at 0.7 R (0.75 of it at root and tip)"},
    {"tug.blade_thickness", GF_KEY_DOUBLE, "0.1", 0.001, 2, NULL, "m", "blade root thickness (0.5 of it at 0.7 R, 0.25 at the tip)"},
    {"tug.tip_clearance", GF_KEY_DOUBLE, "0.03", 0.001, 1, NULL, "m", "radial gap between blade tips and nozzle"},
    {"tug.nozzle_length", GF_KEY_DOUBLE, "1.1", 0.05, 20, NULL, "m", "Kort nozzle chord (19A: 0.5 D)"},
    {"tug.nozzle_thickness", GF_KEY_DOUBLE, "0.187", 0.01, 5, NULL, "m", "nozzle maximum wall thickness (19A: 0.17 chord)"},
    {"tug.strut_thickness", GF_KEY_DOUBLE, "0.2", 0.01, 5, NULL, "m", "thickness of the headbox strut carrying the nozzle"},
    {"tug.rudder_chord", GF_KEY_DOUBLE, "1.6", 0.05, 20, NULL, "m", "rudder chord"},
    {"tug.rudder_thickness_ratio", GF_KEY_DOUBLE, "0.18", 0.05, 0.4, NULL, "", "rudder NACA 00xx thickness / chord"},
    {"tug.rudder_gap", GF_KEY_DOUBLE, "0.15", 0.001, 5, NULL, "m", "gap between nozzle trailing edge and rudder leading edge"},
    {"tug.rudder_bottom_height", GF_KEY_DOUBLE, "0.35", 0.001, 50, NULL, "m", "height of the rudder's lower edge above the keel"},
    {"tug.bilge_keel_x_aft", GF_KEY_DOUBLE, "-6.0", -250, 250, NULL, "m", "aft end of the bilge keels"},
    {"tug.bilge_keel_x_fwd", GF_KEY_DOUBLE, "5.0", -250, 250, NULL, "m", "forward end of the bilge keels"},
    {"tug.bilge_keel_depth", GF_KEY_DOUBLE, "0.4", 0.01, 5, NULL, "m", "bilge keel height out of the hull"},
    {"tug.bilge_keel_thickness", GF_KEY_DOUBLE, "0.05", 0.001, 1, NULL, "m", "bilge keel plate thickness"},
    {"tug.skeg", GF_KEY_BOOL, "true", 0, 0, NULL, "", "build the skeg (the propeller needs it)"},
    {"tug.propeller", GF_KEY_BOOL, "true", 0, 0, NULL, "", "build the propeller (hub and blades)"},
    {"tug.nozzle", GF_KEY_BOOL, "true", 0, 0, NULL, "", "build the Kort nozzle and its strut"},
    {"tug.rudder", GF_KEY_BOOL, "true", 0, 0, NULL, "", "build the rudder"},
    {"tug.bilge_keels", GF_KEY_BOOL, "true", 0, 0, NULL, "", "build the two bilge keels"},
    {"tug.panels_across", GF_KEY_INT, "3", 3, 50, NULL, "", "minimum panels across the span of a thin appendage (bilge keel, blade, rudder, nozzle)"},
    {"tug.panels_across_size", GF_KEY_DOUBLE, "0.5", 0, 1000, NULL, "m", "0: tug.panels_across at every mesh.size; > 0: below this mesh.size the panels across grow as panels_across * panels_across_size / mesh.size, so that the appendages refine with the hull (the default: the default mesh.size, whose mesh it leaves as it is; above it the appendages keep tug.panels_across, the fewest Gmsh meshes)"},
    {"tug.tip_panel_ratio", GF_KEY_DOUBLE, "1.0", 0, 10, NULL, "", "panel size at the blade tips and on the nozzle bore facing them / tug.tip_clearance, graded to the blade and nozzle sizes (0: no local refinement; used with blades and nozzle only)"},
    {"cad.waterplane_z", GF_KEY_DOUBLE, "0.0", -1e4, 1e4, NULL, "m",
     "mesh.source = cad: height of the design waterplane in the CAD file's axes (moved to z = 0, cut there)"},

    /* --- bem --- */

    /* --- waves --- */
    {"waves.spectrum", GF_KEY_STRING, "\"pm\"", 0, 0, "regular|pm|jonswap", "",
     "regular wave, Pierson-Moskowitz or JONSWAP irregular sea"},
    {"waves.hs", GF_KEY_DOUBLE, "1.5", 0, 30, NULL, "m", "significant wave height (the wave height of a regular wave)"},
    {"waves.period", GF_KEY_DOUBLE, "4.0", 0.5, 60, NULL, "s", "wave period (see cases/README.md for which)"},
    {"waves.heading", GF_KEY_DOUBLE, "90.0", -360, 360, NULL, "deg",
     "direction the waves travel, from +x counter-clockwise (90: beam seas from starboard)"},
    {"waves.seed", GF_KEY_INT, "1", 0, 2147483647, NULL, "", "seed of the random wave phases"},
    /* waves: time-domain helper's rows (solver/td/waves.h) */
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
    {"gyro.controller", GF_KEY_STRING, "\"paper\"", 0, 0, "paper|damper|adaptive|locked|free", "",
     "precession controller (bodies/controller.h): the paper's variable-gain law, passive damper, our adaptive law"},
    /* gyro unit (bodies/gyro.h): none unless the case fits one and gives its own values (the
     * paper's Table 1 flywheel is in cases/tug.cfg) */
    {"gyro.count", GF_KEY_INT, "0", 0, 8, NULL, "", "number of identical gyros (0 = none)"},
    {"gyro.positions", GF_KEY_DOUBLES, "[]", 0, 24, NULL, "m",
     "flywheel centres x, y, z per gyro (3 numbers for all, or 3 x count; required with gyro.count > 0)"},
    {"gyro.spin_inertia", GF_KEY_DOUBLE, "0.0", 0, 1e9, NULL, "kg m^2",
     "flywheel polar inertia (> 0 with gyro.count > 0)"},
    {"gyro.gimbal_inertia", GF_KEY_DOUBLE, "0.0", 0, 1e9, NULL, "kg m^2",
     "flywheel transverse + gimbal inertia about the precession axis (> 0 with gyro.count > 0)"},
    {"gyro.mass", GF_KEY_DOUBLE, "0.0", 0, 1e8, NULL, "kg", "mass of one gyro unit"},
    {"gyro.transverse_inertia", GF_KEY_DOUBLE, "0.0", 0, 1e9, NULL, "kg m^2",
     "unit inertia about its own x and z axes (mass matrix only)"},
    {"gyro.spin_up", GF_KEY_BOOL, "false", 0, 0, NULL, "", "start at zero spin and spin up with gyro.motor_torque"},
    {"gyro.motor_torque", GF_KEY_DOUBLE, "0.0", 0, 1e9, NULL, "N m", "spin motor torque limit (0 = constant spin)"},
    {"gyro.damper", GF_KEY_DOUBLE, "0.0", 0, 1e12, NULL, "N m s/rad",
     "linear precession damper always present (the damper controller adds its own gyro.damper_design)"},
    {"gyro.damper_design", GF_KEY_DOUBLE, "0.0", 0, 1e12, NULL, "N m s/rad",
     "damper controller's c; 0 = design value H p_d / (w_d beta_d) (bodies/controller.c)"},
    {"gyro.brake_torque", GF_KEY_DOUBLE, "0.0", 0, 1e12, NULL, "N m", "brake torque at full application"},
    {"gyro.stop_angle", GF_KEY_DOUBLE, "70.0", 0.1, 179, NULL, "deg", "end stops at +-angle (soft stops)"},
    {"gyro.stop_stiffness", GF_KEY_DOUBLE, "1e8", 0, 1e15, NULL, "N m/rad", "soft end-stop spring (> 0)"},
    {"gyro.stop_damping", GF_KEY_DOUBLE, "1e5", 0, 1e15, NULL, "N m s/rad", "soft end-stop damper"},
    {"gyro.actuator_limit", GF_KEY_DOUBLE, "\"inf\"", 0, INF, NULL, "N m", "actuator (servo) torque limit"},
    {"gyro.controller_rate", GF_KEY_DOUBLE, "100.0", 0.01, 1e5, NULL, "Hz", "controller sample rate (zero-order hold)"},
    {"gyro.servo_bandwidth", GF_KEY_DOUBLE, "20.0", 0.01, 1e5, NULL, "rad/s",
     "precession-rate servo bandwidth (must be < controller rate)"},
    {"gyro.window", GF_KEY_DOUBLE, "4.5", 0.01, 1e4, NULL, "s",
     "sliding window of the roll-rate maximum (paper Eq. 11: slightly longer than the roll period)"},
    {"gyro.roll_period", GF_KEY_DOUBLE, "4.2", 0.1, 1e3, NULL, "s", "roll period first guess (adaptive law)"},
    {"gyro.beta_target", GF_KEY_DOUBLE, "105.0", 0.1, 3600, NULL, "deg",
     "adaptive law: precession amplitude its linear gain aims at (above the stops: the guard shapes the top)"},
    {"gyro.gain_max", GF_KEY_DOUBLE, "40.0", 0.001, 1e6, NULL, "", "adaptive law: largest gain b'/phi'"},

    /* --- paper: the seed paper's Section 4 model and variable-gain law (bodies/paper_model.h) -- gyro helper --- */
    {"paper.alpha", GF_KEY_DOUBLE, "9.545", 0, 1e6, NULL, "", "control standard parameter alpha (Section 4.2)"},
    {"paper.chi", GF_KEY_DOUBLE, "1.2", 0, 1e6, NULL, "1/s", "precession-angle feedback gain chi"},
    {"paper.gamma", GF_KEY_DOUBLES, "[0.0, 0.050, 0.139, 0.347, 1.000]", 5, 5, NULL, "",
     "variable gains of levels 0..4 (Tables 3-4; level 4 at the smallest roll rates)"},
    {"paper.rate_thresholds", GF_KEY_DOUBLES, "[0.100, 0.120, 0.281, 0.503]", 4, 4, NULL, "rad/s",
     "roll-rate thresholds phi'_1..phi'_4 (Table 4), increasing"},
    {"paper.spin_units", GF_KEY_STRING, "\"rad_s\"", 0, 0, "rad_s|rpm_as_rad_s", "",
     "paper model: spin in rad/s as printed, or the r/min number read as rad/s (reproduces Table 5)"},
    {"paper.block_coefficient", GF_KEY_DOUBLE, "0.45", 0.05, 1, NULL, "",
     "paper model: Cb on length overall for the displacement when ship.mass = 0"},
    {"paper.slope_factor", GF_KEY_DOUBLE, "1.0", 0, 10, NULL, "", "paper model: effective wave slope factor r"},
    {"paper.slope_hydro", GF_KEY_STRING, "\"\"", 0, 0, NULL, "",
     "paper model: derive r = abs(X_4) / (C44 k) at waves.period from this hydro.h5, or from the cached hydro.h5 of this case file "
     "(.cfg, as gyroflume run caches it); \"\" = use paper.slope_factor"},
    {"paper.slope_cache", GF_KEY_STRING, "\"gyroflume-cache\"", 0, 0, NULL, "",
     "paper model: cache folder for a paper.slope_hydro case file (gyroflume run --cache)"},
    {"paper.finite_depth", GF_KEY_BOOL, "false", 0, 0, NULL, "",
     "paper model: wavenumber at environment.depth instead of deep water"},
    {"paper.window", GF_KEY_DOUBLE, "0.0", 0, 1e4, NULL, "s", "paper model: window tau; 0 = 1.1 x roll period"},
    {"paper.gyro_on", GF_KEY_DOUBLE, "100.0", 0, 1e7, NULL, "s", "paper model: gyro switched on (Section 4.2)"},
    {"paper.gyro_off", GF_KEY_DOUBLE, "200.0", 0, 1e7, NULL, "s", "paper model: gyro switched off"},

    /* --- sim --- */
    {"sim.duration", GF_KEY_DOUBLE, "600.0", 0, 1e7, NULL, "s", "simulated time"},
    {"sim.dt", GF_KEY_DOUBLE, "0.01", 1e-6, 10, NULL, "s", "time step"},
    /* sim: time-domain helper's rows (solver/td/td.h) */
    {"sim.model", GF_KEY_STRING, "\"cummins\"", 0, 0, "cummins|paper", "",
     "cummins: 6-DOF Cummins equation on hydro.h5; paper: the seed paper's roll-only model (its Section 4)"},
    {"sim.hydro", GF_KEY_STRING, "\"\"", 0, 0, NULL, "",
     "hydro.h5 to read; \"\" = the cached BEM result of `gyroflume run`; \"analytic\" = the closed-form test model of solver/td/td_analytic.h (not a hull)"},
    {"sim.radiation", GF_KEY_STRING, "\"state_space\"", 0, 0, "state_space|convolution|none", "",
     "radiation memory: state space fitted to K(jw), direct convolution of K(t) (reference), or none"},
    {"sim.modes", GF_KEY_DOUBLES, "[1, 2, 3, 4, 5, 6]", 1, 6, NULL, "",
     "modes solved (1 surge .. 6 yaw); the others are held at zero"},
    {"sim.memory", GF_KEY_DOUBLE, "40.0", 1, 1000, NULL, "s", "length of the convolution memory"},
    {"sim.ss_tolerance", GF_KEY_DOUBLE, "0.002", 1e-6, 0.5, NULL, "",
     "relative RMS tolerance of the state-space fit (0.002: 1e-3 agreement with the convolution on WAMIT data)"},
    {"sim.ss_max_order", GF_KEY_INT, "16", 2, 20, NULL, "", "largest state-space order per mode pair"},
    {"sim.ramp", GF_KEY_DOUBLE, "20.0", 0, 1e6, NULL, "s", "excitation ramp-in time (half cosine)"},
    {"sim.transient", GF_KEY_DOUBLE, "50.0", 0, 1e7, NULL, "s", "statistics ignore t < transient"},
    {"sim.output_dt", GF_KEY_DOUBLE, "0.1", 1e-6, 1e6, NULL, "s",
     "interval of the recorded series in run.h5, to the nearest whole number of steps (the integrator keeps sim.dt; the summary uses every step)"},
    {"sim.output_every", GF_KEY_INT, "0", 0, 1000000, NULL, "",
     "record every n-th step in run.h5 instead (1 = every step); 0 = every sim.output_dt"},
    {"sim.field_every", GF_KEY_DOUBLE, "0.0", 0, 1e6, NULL, "s",
     "interval of the free-surface frames in run.h5 and run.xmf (the incident elevation on the grid; the hull's "
     "pose and panel pressure when the hydro.h5 keeps its panel potentials: docs/field_frames.md); 0 = none"},
    {"sim.field_grid", GF_KEY_DOUBLES, "[-100.0, 100.0, 81.0, -50.0, 50.0, 41.0]", 6, 6, NULL, "m",
     "free-surface grid x_min, x_max, nx, y_min, y_max, ny (the paper's 200 m x 100 m flume)"},
    {"sim.store_radiation", GF_KEY_BOOL, "true", 0, 0, NULL, "",
     "write the run's radiation memory (K(t) over sim.memory, the state space used) into run.h5 /radiation; the "
     "hydro.h5 read is never written"},
    {"sim.roll_damping", GF_KEY_STRING, "\"linear\"", 0, 0, "linear|quadratic|ikeda|ikeda_nonlinear", "",
     "viscous roll damping: ship.roll_damping_linear; plus sim.roll_damping_quadratic; Ikeda's components "
     "(friction linear, eddy + bilge keel as quadratic at the spectral peak and sim.ikeda_amplitude); or Ikeda's "
     "components strip by strip along the mesh's sections and bilge keels as a nonlinear moment of the "
     "instantaneous roll rate (bodies/roll_damping.h)"},
    {"sim.roll_damping_quadratic", GF_KEY_DOUBLE, "0.0", 0, 1e14, NULL, "N m s^2/rad^2",
     "quadratic roll damping B2 (M = -B1 phi' - B2 |phi'| phi') when sim.roll_damping = quadratic"},
    {"sim.ikeda_amplitude", GF_KEY_DOUBLE, "5.0", 0.1, 45, NULL, "deg",
     "roll amplitude at which Ikeda's equivalent components are converted to B2"},
    {"sim.initial_roll", GF_KEY_DOUBLE, "0.0", -90, 90, NULL, "deg",
     "initial roll angle; with waves.hs = 0 a free decay, whose summary carries Froude's decay analysis (linear and "
     "quadratic damping, solver/td/decay.h)"},

    /* --- study: batches and studies (postproc/, gyroflume batch) --- */
    {"study.sweep", GF_KEY_STRING, "\"\"", 0, 0, NULL, "",
     "sweeps expanded by `gyroflume batch`: \"key=v1,v2,...; key2=...\" (cartesian product, last varies fastest)"},
    {"study.command", GF_KEY_STRING, "\"sim\"", 0, 0, "sim|run|bem|mesh", "",
     "what `gyroflume batch` runs for each member (run: gyro off and on, anti-roll rate)"},
    {"study.criterion", GF_KEY_STRING, "\"roll_rms_deg<=6\"", 0, 0, NULL, "",
     "`gyroflume operability`'s criterion KEY<=VALUE on a run's statistic (NORDFORSK 1987: RMS roll 6 deg, merchant ships)"},
};

/* The values of arrays of numbers (the rows' min and max above are the arrays' lengths). */
static const gf_case_items items[] = {
    {"bem.headings", -360, 360, 360},
};

const gf_case_items *gf_case_key_items(const char *name)
{
    for (size_t i = 0; i < sizeof items / sizeof items[0]; i++)
        if (strcmp(items[i].name, name) == 0)
            return &items[i];
    return NULL;
}

const gf_case_key *gf_case_schema(int *nkeys)
{
    if (nkeys)
        *nkeys = (int)(sizeof schema / sizeof schema[0]);
    return schema;
}
