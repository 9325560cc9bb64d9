#!/bin/sh
# gyroflume run on the closed-form model (no mesh/BEM): gyro off and on in the same sea,
# JSON with both summaries and the anti-roll rate, every file read and written, the sea and
# the duration; both run files written; the table's lines and what follows them.
gf=${1:-build/gyroflume}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
out=$("$gf" run --quiet --json -o "$dir/run.h5" --cache "$dir/cache" --set 'sim.hydro="analytic"' \
      --set sim.duration=120 --set sim.transient=20 --set 'gyro.controller="damper"') || { echo "run failed"; exit 1; }
for k in gyro_off gyro_on anti_roll_rate roll_mean_amplitude_deg wave_hs_measured; do
  echo "$out" | grep -q "\"$k\"" || { echo "missing key $k in: $out"; exit 1; }
done
[ -s "$dir/run.h5" ] && [ -s "$dir/run_gyro_off.h5" ] || { echo "run files not written"; exit 1; }
# the damper gyro reduces roll: anti-roll rate strictly between 0 and 1
rate=$(echo "$out" | sed -n 's/.*"anti_roll_rate": *\([-0-9.eE+]*\).*/\1/p')
awk -v r="$rate" 'BEGIN { exit !(r > 0 && r < 1) }' || { echo "anti-roll rate $rate not in (0, 1)"; exit 1; }
# --json names every file read and written, the sea, the duration and the statistics' basis
flat=$(echo "$out" | tr -d '\n ')
for k in '"files":{' '"case":"' '"hydro":{"path":"analytic","source":"given","cache_key":null}' \
         "\"run_h5\":\"$dir/run.h5\"" "\"run_gyro_off_h5\":\"$dir/run_gyro_off.h5\"" \
         "\"written\":[\"$dir/run_gyro_off.h5\",\"$dir/run.h5\"]" '"sea":{"spectrum":"pm","hs":1.5,"tp":4,"heading":90}' \
         '"duration_s":120' '"record_s":100' '"roll_cycles":' '"roll_mean_amplitude_ci95_deg":[' '"notes":['; do
  echo "$flat" | grep -qF "$k" || { echo "missing $k in: $out"; exit 1; }
done
# the free-surface field: run.xmf and run_gyro_off.xmf named too
out=$("$gf" run --quiet --json -o "$dir/f.h5" --cache "$dir/cache" --set 'sim.hydro="analytic"' \
      --set sim.duration=20 --set sim.transient=5 --set sim.field_every=5 \
      --set 'sim.field_grid=[-20.0, 20.0, 3.0, -10.0, 10.0, 3.0]') || { echo "run with field failed"; exit 1; }
echo "$out" | tr -d '\n ' | grep -qF "\"run_xmf\":\"$dir/f.xmf\"" || { echo "run_xmf not named: $out"; exit 1; }
echo "$out" | tr -d '\n ' | grep -qF "\"run_gyro_off_xmf\":\"$dir/f_gyro_off.xmf\"" || { echo "run_gyro_off_xmf not named: $out"; exit 1; }
[ -s "$dir/f.xmf" ] && [ -s "$dir/f_gyro_off.xmf" ] || { echo "the .xmf files named are not there"; exit 1; }
# the table: its lines as they were, then the intervals, the cycles, the sea and the hydro.h5
"$gf" run -o "$dir/t.h5" --cache "$dir/cache" --set 'sim.hydro="analytic"' --set sim.duration=60 \
  --set sim.transient=10 >"$dir/table" 2>"$dir/err" || { echo "run (table) failed"; exit 1; }
sed -n 9p "$dir/table" | grep -qF "(the paper's figures: Li et al. 2022, PM Hs 1.5 m, T 4.0 s, beam seas, 2000 r/min)" \
  || { echo "line 9 of the table moved:"; cat "$dir/table"; exit 1; }
for k in "95 % CI of the mean roll amplitude (deg): " "95 % CI of the significant roll (deg): " \
         "roll cycles in the window: " "in the 50 s after the 10 s transient of 60 s runs" \
         "our sea: pm Hs 1.5 m, Tp 4 s, heading 90 deg; hydro.h5 analytic (given)"; do
  grep -qF "$k" "$dir/table" || { echo "the table lacks '$k':"; cat "$dir/table"; exit 1; }
done
grep -q "note: gyro on: the statistics rest on" "$dir/err" || { echo "no few-cycles note:"; cat "$dir/err"; exit 1; }
exit 0
