#!/bin/sh
# gyroflume plot: a short run gives non-empty PNG figures (and SVG on request); bad input gets
# one error line and leaves no figure. Fails when gnuplot is not installed (it draws the figures).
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
"$gf" plot --quiet --format svg --what roll "$dir/run.h5" -o "$dir/svg" || { echo "svg failed"; exit 1; }
grep -q "<svg" "$dir/svg/roll.svg" || { echo "roll.svg is not SVG"; exit 1; }
ls -A "$dir/figs" "$dir/svg" | grep -q "\.tmp\." && { echo "temporary file left"; exit 1; }
# not an HDF5 file: exit 3, one line
echo nonsense > "$dir/x.h5"
"$gf" plot --quiet "$dir/x.h5" -o "$dir/bad" 2>"$dir/err"; rc=$?
[ "$rc" -eq 3 ] || { echo "expected exit 3, got $rc"; cat "$dir/err"; exit 1; }
[ "$(wc -l < "$dir/err")" -eq 1 ] || { echo "expected one error line"; cat "$dir/err"; exit 1; }
[ -e "$dir/bad/roll.png" ] && { echo "figure written for bad input"; exit 1; }
exit 0
