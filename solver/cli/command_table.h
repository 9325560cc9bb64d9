/* Rows of the subcommand table, included by solver/cli/main.c: one line per command
 * (name, one-line summary, function declared in solver/cli/commands.h), in the order
 * `gyroflume --help` lists them. */
    {"case", "check a case file, print its effective keys and hash, list all keys", gf_cmd_case},
    {"mesh", "make or read a mesh, check it, print its hydrostatics, write mesh.vtu and mesh.gdf", gf_cmd_mesh},
    {"bem", "frequency-domain radiation and diffraction: A, B, excitation, RAOs -> hydro.h5", gf_cmd_bem},
    {"sim", "time-domain run: Cummins equation, waves, gyro; writes run.h5", gf_cmd_sim},
    {"field", "frequency-domain wave fields (incident, diffracted, radiated) on a grid from hydro.h5 -> field.h5", gf_cmd_field},
    {"green", "free-surface Green function G and its gradient for points on stdin", gf_cmd_green},
    {"run", "mesh, BEM (cached hydro.h5) and sim with the gyro off and on; anti-roll rate", gf_cmd_run},
    {"batch", "run the cartesian product of sweeps over case keys; batch.jsonl, resumable", gf_cmd_batch},
    {"operability", "gyro sizing over a wave scatter diagram: roll reduction, operability, gyro duty", gf_cmd_operability},
    {"plot", "figures of run.h5 (roll, precession, waves, spectra) and hydro.h5 (A, B, |X|) via gnuplot", gf_cmd_plot},
    {"converge", "mesh convergence over panel sizes: hydrostatics (and BEM), Richardson order", gf_cmd_converge},
    {"report", "Markdown report of a batch: result tables, sweep figures, reference comparison", gf_cmd_report},
