#!/bin/sh
# gyroflume sim: --json prints the summary keys; run.h5 is written (and no temporary file is
# left); bad input gets a one-line error and exit code 1; the statistics carry their record,
# cycles, intervals and flag (a short record: null statistics, the flag, a note).
gf=${1:-build/gyroflume}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
out=$("$gf" sim --quiet --json -o "$dir/run.h5" --set 'sim.hydro="analytic"' --set sim.duration=60 \
      --set sim.transient=10 --set sim.dt=0.01) || { echo "sim failed"; exit 1; }
for k in roll_mean_amplitude_deg roll_significant_amplitude_deg roll_rms_deg precession_max_deg \
         gimbal_torque_rms wave_hs_measured wall_s; do
  echo "$out" | grep -q "\"$k\"" || { echo "missing key $k in: $out"; exit 1; }
done
[ -s "$dir/run.h5" ] || { echo "run.h5 not written"; exit 1; }
ls "$dir" | grep -q tmp && { echo "temporary file left behind"; exit 1; }
# the free-surface field: run.xmf next to run.h5, one frame per second
"$gf" sim --quiet -o "$dir/f.h5" --set 'sim.hydro="analytic"' --set sim.duration=10 --set sim.field_every=1 \
  --set 'sim.field_grid=[-20.0, 20.0, 5.0, -10.0, 10.0, 3.0]' || { echo "sim with field failed"; exit 1; }
[ -s "$dir/f.xmf" ] || { echo "f.xmf not written"; exit 1; }
[ "$(grep -c '<Time Value' "$dir/f.xmf")" -eq 11 ] || { echo "expected 11 frames in f.xmf"; exit 1; }
grep -q 'f.h5:/field/elevation' "$dir/f.xmf" || { echo "f.xmf does not point at f.h5:/field/elevation"; exit 1; }
# a time step that is not a number of the right range: usage of the case schema
"$gf" sim --quiet -o "$dir/bad.h5" --set 'sim.hydro="analytic"' --set sim.dt=-1 2>"$dir/err"; rc=$?
[ "$rc" -eq 1 ] || { echo "expected exit 1 for sim.dt=-1, got $rc"; exit 1; }
[ "$(wc -l < "$dir/err")" -eq 1 ] || { echo "expected one error line:"; cat "$dir/err"; exit 1; }
[ -e "$dir/bad.h5" ] && { echo "output left after failure"; exit 1; }
# a time step that does not divide the controller period: an error before the run
"$gf" sim --quiet -o "$dir/c.h5" --set 'sim.hydro="analytic"' --set sim.dt=0.03 2>"$dir/err"; rc=$?
[ "$rc" -eq 1 ] || { echo "expected exit 1 for sim.dt=0.03, got $rc"; exit 1; }
grep -q "controller period" "$dir/err" || { echo "error does not name the controller period:"; cat "$dir/err"; exit 1; }
# the statistics carry what they rest on: record, cycles, 95 % intervals, the flag, and a note
out=$("$gf" sim --json -o "$dir/n.h5" --set 'sim.hydro="analytic"' --set sim.duration=60 --set sim.transient=10 \
      --set sim.dt=0.01 2>"$dir/err") || { echo "sim failed"; exit 1; }
for k in record_s transient_s roll_cycles npeaks roll_mean_amplitude_ci95_deg roll_significant_amplitude_ci95_deg \
         statistics files sea duration_s notes; do
  echo "$out" | grep -q "\"$k\"" || { echo "missing key $k in: $out"; exit 1; }
done
echo "$out" | grep -q '"record_s": 50,' || { echo "record_s is not 60 - 10 s: $out"; exit 1; }
echo "$out" | grep -q '"statistics": "few_cycles"' || { echo "60 s should give fewer than 50 cycles: $out"; exit 1; }
grep -q "note: the statistics rest on [0-9]* roll cycles" "$dir/err" || { echo "no few-cycles note on stderr:"; cat "$dir/err"; exit 1; }
echo "$out" | tr -d '\n' | grep -q '"notes": \[[^]]*"the statistics rest on' || { echo "no note in --json: $out"; exit 1; }
# a record shorter than its transient: no statistics (null, not 0), the flag and a note, exit 0
out=$("$gf" sim --json -o "$dir/short.h5" --set 'sim.hydro="analytic"' --set sim.duration=20 --set sim.transient=30 \
      2>"$dir/err") || { echo "short sim failed"; exit 1; }
echo "$out" | grep -q '"roll_mean_amplitude_deg": null' || { echo "short record gave a mean amplitude: $out"; exit 1; }
echo "$out" | grep -q '"statistics": "record_shorter_than_transient"' || { echo "short record not flagged: $out"; exit 1; }
grep -q "no statistics" "$dir/err" || { echo "no note for the short record:"; cat "$dir/err"; exit 1; }
exit 0
