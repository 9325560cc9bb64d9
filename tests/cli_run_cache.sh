#!/bin/sh
# gyroflume run's hydro.h5 cache on a small body (a 64-panel cylinder, three periods, deep water):
# the first run computes the BEM into the cache; a second run, and runs that change only the
# waves, the gyro or the time step, reuse it untouched; a change of a mesh or BEM input makes a
# new file. The cylinder's CoG comes from ship.gm_t (0.3 m; its CoG at the waterplane would
# give GM_T = -0.1 m and the run would capsize), so a successful run also checks that run hands
# the BEM the case's centre of gravity.
gf=${1:-build/gyroflume}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/cyl.cfg" <<'CFG'
environment = { depth = "inf"; };
ship = { gm_t = 0.3; radii_of_gyration = [1.44, 1.44, 1.2]; roll_damping_linear = 2000.0; };
mesh = { source = "cylinder"; radius = 2.0; draft = 1.5; size = 1.0; };
bem = { periods = [6.0, 4.0, 3.0]; headings = [90.0]; limits = false; };
waves = { spectrum = "pm"; hs = 0.5; period = 4.0; heading = 90.0; seed = 1; };
gyro = { spin_rpm = 2000.0; controller = "damper"; spin_inertia = 2.0; mass = 100.0; gimbal_inertia = 5.0; transverse_inertia = 5.0; };
sim = { duration = 40.0; dt = 0.01; transient = 10.0; };
CFG
run() { OMP_NUM_THREADS=1 "$gf" run "$dir/cyl.cfg" --cache "$dir/cache" -o "$dir/run.h5" "$@" >"$dir/out" 2>"$dir/err"; }
run || { echo "first run failed:"; cat "$dir/err"; exit 1; }
grep -q "BEM for this hull" "$dir/err" || { echo "first run did not compute the BEM:"; cat "$dir/err"; exit 1; }
n=$(ls "$dir/cache" | grep -c '^hydro-.*\.h5$')
[ "$n" -eq 1 ] || { echo "expected one cached hydro.h5, found $n"; ls -l "$dir/cache"; exit 1; }
file=$(ls "$dir/cache"/hydro-*.h5)
grep -q "anti-roll rate" "$dir/out" || { echo "no anti-roll rate printed:"; cat "$dir/out"; exit 1; }
for set in "" "waves.hs=0.8" "gyro.spin_rpm=1000" "bem.threads=1"; do
  if [ -n "$set" ]; then run --gyro-on-only --set "$set"; else run --gyro-on-only; fi || { echo "run --set $set failed:"; cat "$dir/err"; exit 1; }
  grep -q "BEM for this hull" "$dir/err" && { echo "run --set $set recomputed the BEM"; exit 1; }
  [ "$(ls "$dir/cache" | grep -c '^hydro-.*\.h5$')" -eq 1 ] || { echo "run --set $set made a new cache file"; exit 1; }
done
run --gyro-on-only --set mesh.size=0.9 || { echo "run --set mesh.size=0.9 failed:"; cat "$dir/err"; exit 1; }
grep -q "BEM for this hull" "$dir/err" || { echo "a new mesh.size did not recompute the BEM"; exit 1; }
[ "$(ls "$dir/cache" | grep -c '^hydro-.*\.h5$')" -eq 2 ] || { echo "a new mesh.size did not make a second cache file"; ls -l "$dir/cache"; exit 1; }
[ -s "$file" ] || { echo "the first cache file is gone"; exit 1; }
exit 0
