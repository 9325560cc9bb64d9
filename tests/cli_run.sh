#!/bin/sh
# gyroflume run on the closed-form model (no mesh/BEM): gyro off and on in the same sea,
# JSON with both summaries and the anti-roll rate; both run files written.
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
exit 0
