#!/bin/sh
# gyroflume sim without sim.hydro: the case's hydro.h5 in the cache, computed there the first
# time and reused after, the same file and cache key as `gyroflume run` finds; --json names it
# with its source and key beside the case and the files written. The small cylinder of
# tests/cli_run_cache.sh keeps the BEM cheap.
gf=${1:-build/gyroflume}
case "$gf" in /*) ;; *) gf="$(pwd)/$gf" ;; esac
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
flat() { tr -d '\n ' < "$1"; }
key() { flat "$1" | sed -n 's/.*"cache_key":"\([0-9a-f]*\)".*/\1/p'; }
path() { flat "$1" | sed -n 's/.*"hydro":{"path":"\([^"]*\)".*/\1/p'; }
export OMP_NUM_THREADS=1
"$gf" sim "$dir/cyl.cfg" --json --quiet -o "$dir/a.h5" --cache "$dir/cache" >"$dir/a.json" || { echo "sim failed"; cat "$dir/a.json"; exit 1; }
flat "$dir/a.json" | grep -q '"source":"computed"' || { echo "first sim did not compute the hydro.h5:"; cat "$dir/a.json"; exit 1; }
k1=$(key "$dir/a.json"); p1=$(path "$dir/a.json")
[ ${#k1} -eq 64 ] || { echo "no 64-hex cache key:"; cat "$dir/a.json"; exit 1; }
[ -s "$p1" ] || { echo "the hydro.h5 $p1 is not there"; exit 1; }
case "$p1" in "$dir/cache/hydro-"*.h5) ;; *) echo "hydro.h5 $p1 not in the cache folder"; exit 1 ;; esac
flat "$dir/a.json" | grep -q "\"run_h5\":\"$dir/a.h5\"" || { echo "run_h5 not named:"; cat "$dir/a.json"; exit 1; }
flat "$dir/a.json" | grep -q "\"case\":\"$dir/cyl.cfg\"" || { echo "case not named:"; cat "$dir/a.json"; exit 1; }
flat "$dir/a.json" | grep -q "\"written\":\[\"$p1\",\"$dir/a.h5\"\]" || { echo "written files:"; cat "$dir/a.json"; exit 1; }
# again: reused, the same file, said on stderr
"$gf" sim "$dir/cyl.cfg" --json -o "$dir/b.h5" --cache "$dir/cache" >"$dir/b.json" 2>"$dir/err" || { echo "second sim failed"; exit 1; }
flat "$dir/b.json" | grep -q '"source":"reused"' || { echo "second sim did not reuse:"; cat "$dir/b.json"; exit 1; }
[ "$(path "$dir/b.json")" = "$p1" ] || { echo "second sim used another file:"; cat "$dir/b.json"; exit 1; }
"$gf" sim "$dir/cyl.cfg" -o "$dir/b.h5" --cache "$dir/cache" >"$dir/out" 2>"$dir/err" || { echo "text sim failed"; exit 1; }
grep -q "hydro.h5 reused (cache $p1)" "$dir/err" || { echo "no reuse note:"; cat "$dir/err"; exit 1; }
grep -q "hydro.h5 $p1 (reused)" "$dir/out" || { echo "the text does not name the hydro.h5:"; cat "$dir/out"; exit 1; }
# run with the same cache: the same hydro.h5 and key, both run files among those written
"$gf" run "$dir/cyl.cfg" --json --quiet -o "$dir/r.h5" --cache "$dir/cache" >"$dir/r.json" || { echo "run failed"; exit 1; }
[ "$(key "$dir/r.json")" = "$k1" ] && [ "$(path "$dir/r.json")" = "$p1" ] || { echo "run found another hydro.h5:"; cat "$dir/r.json"; exit 1; }
flat "$dir/r.json" | grep -q "\"written\":\[\"$dir/r_gyro_off.h5\",\"$dir/r.h5\"\]" || { echo "run's written files:"; cat "$dir/r.json"; exit 1; }
# the default cache folder is run's: gyroflume-cache in the current folder
(cd "$dir" && "$gf" sim cyl.cfg --quiet -o c.h5) || { echo "sim with the default cache failed"; exit 1; }
ls "$dir"/gyroflume-cache/hydro-"$(echo "$k1" | cut -c1-16)".h5 >/dev/null 2>&1 || { echo "no hydro.h5 in ./gyroflume-cache"; exit 1; }
exit 0
