#!/bin/sh
# gyroflume plot: a short run gives non-empty PNG figures (and SVG on request), each with its CSV,
# the target spectrum beside the measured one; a hemisphere's hydro.h5 gives the RAO and coupling
# figures with A66 (1e-29 kg m^2) drawn as negligible and A33 not; converge draws the quantities
# against panel size with their Richardson limit; the sweep axis of gyro.spin_rpm is in r/min;
# bad input gets one error line and leaves no figure. Fails when gnuplot is not installed.
gf=${1:-build/gyroflume}
command -v gnuplot >/dev/null 2>&1 || { echo "gnuplot is not on PATH (it draws the figures)"; exit 1; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$gf" run --quiet -o "$dir/run.h5" --set 'sim.hydro="analytic"' --set sim.duration=40 --set sim.transient=5 \
  || { echo "run failed"; exit 1; }
"$gf" plot --quiet "$dir/run_gyro_off.h5" "$dir/run.h5" -o "$dir/figs" || { echo "plot failed"; exit 1; }
for f in roll precession waves spectrum; do
  [ -s "$dir/figs/$f.png" ] || { echo "no $f.png"; exit 1; }
  head -c 4 "$dir/figs/$f.png" | od -An -c | grep -q 'P   N   G' || { echo "$f.png is not a PNG"; exit 1; }
done
for f in roll precession waves spectrum spectrum_target; do
  [ -s "$dir/figs/$f.csv" ] || { echo "no $f.csv"; exit 1; }
done
head -1 "$dir/figs/spectrum_target.csv" | grep -q '^source,omega (rad/s),S_eta target (m^2 s/rad)$' \
  || { echo "spectrum_target.csv header: $(head -1 "$dir/figs/spectrum_target.csv")"; exit 1; }
"$gf" plot --quiet --format svg --what spectrum "$dir/run.h5" -o "$dir/svgs" || { echo "svg spectrum failed"; exit 1; }
grep -q "target Pierson-Moskowitz H_s" "$dir/svgs/spectrum.svg" || { echo "no target spectrum drawn"; exit 1; }
"$gf" plot --quiet --format svg --what roll "$dir/run.h5" -o "$dir/svg" || { echo "svg failed"; exit 1; }
grep -q "<svg" "$dir/svg/roll.svg" || { echo "roll.svg is not SVG"; exit 1; }
ls -A "$dir/figs" "$dir/svg" | grep -q "\.tmp\." && { echo "temporary file left"; exit 1; }
# a hemisphere (A66 vanishes by symmetry about the vertical axis): figures, CSVs, negligible A66
"$gf" bem --quiet --set 'mesh.source="hemisphere"' --set mesh.size=0.3 --omega 0.5:2.5:0.5 --headings 0,90 \
  -o "$dir/hemi.h5" || { echo "hemisphere bem failed"; exit 1; }
"$gf" plot --quiet --format svg "$dir/hemi.h5" -o "$dir/hemi" || { echo "hemisphere plot failed"; exit 1; }
for f in hydro_added_mass hydro_damping hydro_coupling_added_mass hydro_coupling_damping hydro_excitation \
         hydro_rao_amplitude hydro_rao_phase; do
  grep -q "<svg" "$dir/hemi/$f.svg" && [ -s "$dir/hemi/$f.csv" ] || { echo "no $f.svg / .csv"; exit 1; }
done
grep -q "max |A66|" "$dir/hemi/hydro_added_mass.svg" || { echo "A66 of the hemisphere not drawn as negligible"; exit 1; }
grep -q "max |A33|" "$dir/hemi/hydro_added_mass.svg" && { echo "A33 drawn as negligible"; exit 1; }
grep -q "frequency ω (rad/s)" "$dir/hemi/hydro_added_mass.svg" || { echo "no unit on the frequency axis"; exit 1; }
head -1 "$dir/hemi/hydro_added_mass.csv" | grep -q '^omega (rad/s),A11 (kg),.*,A66 (kg m^2)$' \
  || { echo "hydro_added_mass.csv header: $(head -1 "$dir/hemi/hydro_added_mass.csv")"; exit 1; }
# converge: each quantity against panel size with its Richardson limit, and the table
"$gf" converge --quiet --set 'mesh.source="hemisphere"' --sizes 0.4,0.2,0.1 -o "$dir/conv" || { echo "converge failed"; exit 1; }
[ -s "$dir/conv/converge_mesh.png" ] && [ -s "$dir/conv/converge_mesh.csv" ] && [ -s "$dir/conv/converge.csv" ] \
  || { echo "no converge figure or table"; exit 1; }
grep -q '^"volume (m^3)",\|^volume (m^3),' "$dir/conv/converge.csv" || { echo "converge.csv lacks the volume"; exit 1; }
# the sweep axis carries the key's unit from the case schema
"$gf" batch --quiet -o "$dir/b" --set 'sim.hydro="analytic"' --set sim.duration=15 --set sim.transient=3 \
  --set sim.ramp=3 --sweep gyro.spin_rpm=1000,2000 || { echo "batch failed"; exit 1; }
"$gf" report "$dir/b" --quiet --format svg || { echo "report failed"; exit 1; }
grep -q "r/min" "$dir/b/figures/sweep_spin_rpm.svg" || { echo "sweep axis without r/min"; exit 1; }
# not an HDF5 file: exit 3, one line
echo nonsense > "$dir/x.h5"
"$gf" plot --quiet "$dir/x.h5" -o "$dir/bad" 2>"$dir/err"; rc=$?
[ "$rc" -eq 3 ] || { echo "expected exit 3, got $rc"; cat "$dir/err"; exit 1; }
[ "$(wc -l < "$dir/err")" -eq 1 ] || { echo "expected one error line"; cat "$dir/err"; exit 1; }
[ -e "$dir/bad/roll.png" ] && { echo "figure written for bad input"; exit 1; }
exit 0
