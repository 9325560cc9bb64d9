#!/bin/sh
# Options win over the case keys they name (gyroflume bem, mesh, sim): --omega over the case's
# bem.periods, --periods, --depth, --headings, --size, --cog over ship.gm_t and every --set, a
# later --set over an earlier one; each overridden key and each key without effect (bem.omega
# beside bem.periods, a key that does not apply to the mesh source) is a one-line note on stderr
# (none with --quiet) and an entry of --json's "notes". Small quarter hemispheres, one or two
# frequencies.
set -u
g=${1:-build/gyroflume}
fail() { echo "FAIL: $*"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
py=$(sh "$(dirname "$0")/support/find_h5py.sh") || fail "no python3 with h5py and numpy (Debian: apt-get install python3-h5py python3-numpy)"
cat > "$tmp/h.cfg" <<'CFG'
environment = { depth = 10.0; };
ship = { gm_t = 0.2; radii_of_gyration = [0.4, 0.4, 0.4]; };
mesh = { source = "hemisphere"; radius = 1.0; symmetry = "xy"; size = 0.5; };
bem = { periods = [4.0, 5.0, 6.0]; headings = [0.0]; limits = false; lid = "none"; };
CFG
# the JSON field F of stdin, or a check on the notes
field() { "$py" -c 'import json,sys; d=json.load(sys.stdin); print(d[sys.argv[1]])' "$1"; }
notes_have() { "$py" -c 'import json,sys; d=json.load(sys.stdin); n=d["notes"]; sys.exit(0 if any(sys.argv[1] in x for x in n) else 1)' "$1"; }
bem() { $g bem "$tmp/h.cfg" --json -o "$tmp/o.h5" "$@" 2>"$tmp/err"; }
# the case as it is: its 3 periods, no notes
out=$(bem) || fail "plain run: $(cat "$tmp/err")"
[ "$(echo "$out" | field frequencies)" = 3 ] || fail "case periods: $out"
[ "$(echo "$out" | field notes)" = "[]" ] || fail "notes without options: $out"
[ ! -s "$tmp/err" ] || fail "stderr without options: $(cat "$tmp/err")"
# --omega replaces the case's bem.periods, with a note on stderr and in the JSON
out=$(bem --omega 1.0:2.0:1.0) || fail "--omega run"
[ "$(echo "$out" | field frequencies)" = 2 ] || fail "--omega ignored: $out"
echo "$out" | notes_have "bem.periods" || fail "--omega: no note in the JSON: $out"
grep -q "note: bem.periods .*--omega 1.0:2.0:1.0" "$tmp/err" || fail "--omega: no note on stderr: $(cat "$tmp/err")"
"$py" -c "import h5py,sys; w=h5py.File(sys.argv[1])['/simulation_parameters/w'][()]; assert list(w)==[1.0,2.0], w" "$tmp/o.h5" || fail "--omega frequencies in hydro.h5"
# --set bem.omega does the same; --quiet keeps stderr empty but the JSON keeps the note
out=$(bem --set 'bem.omega=[0.5, 1.5, 1.0]' --quiet) || fail "--set bem.omega run"
[ "$(echo "$out" | field frequencies)" = 2 ] || fail "--set bem.omega ignored: $out"
echo "$out" | notes_have "bem.periods" || fail "--set bem.omega: no note: $out"
[ ! -s "$tmp/err" ] || fail "--quiet printed: $(cat "$tmp/err")"
# --periods over the case's periods
out=$(bem --periods 3,4) || fail "--periods run"
[ "$(echo "$out" | field frequencies)" = 2 ] || fail "--periods ignored: $out"
echo "$out" | notes_have "overridden by --periods 3,4" || fail "--periods: no note: $out"
# --depth over environment.depth
out=$(bem --depth 5) || fail "--depth run"
"$py" -c "import h5py,sys; d=h5py.File(sys.argv[1])['/simulation_parameters/water_depth'][()]; assert float(d)==5.0, d" "$tmp/o.h5" || fail "--depth not used"
echo "$out" | notes_have "environment.depth = 10" || fail "--depth: no note: $out"
# --headings over bem.headings
out=$(bem --headings 0,90) || fail "--headings run"
[ "$(echo "$out" | field headings)" = 2 ] || fail "--headings ignored: $out"
echo "$out" | notes_have "bem.headings" || fail "--headings: no note: $out"
# --size over mesh.size: fewer panels
p05=$(bem | field panels)
out=$(bem --size 0.8) || fail "--size run"
[ "$(echo "$out" | field panels)" -lt "$p05" ] || fail "--size ignored: $out"
echo "$out" | notes_have "overridden by --size 0.8" || fail "--size: no note: $out"
# a later --set wins over an option naming the same key, with a note naming both
out=$(bem --depth 5 --set environment.depth=7) || fail "--depth and --set"
"$py" -c "import h5py,sys; d=h5py.File(sys.argv[1])['/simulation_parameters/water_depth'][()]; assert float(d)==7.0, d" "$tmp/o.h5" || fail "the later --set does not win"
echo "$out" | notes_have "--depth 5 overridden by --set environment.depth=7" || fail "--depth/--set note: $out"
# --cog wins over the case's ship.gm_t (which would move the CoG's height)
out=$(bem --cog 0,0,-0.1) || fail "--cog run"
"$py" -c "import h5py,sys; cg=h5py.File(sys.argv[1])['/body1/properties/cg'][()]; assert abs(cg[2]+0.1)<1e-15, cg" "$tmp/o.h5" || fail "--cog not taken"
echo "$out" | notes_have "ship.gm_t = 0.2" || fail "--cog: no note on ship.gm_t: $out"
# keys that have no effect: bem.omega beside bem.periods in the case itself; mesh.depth (a
# sphere's) on a hemisphere; --size on a mesh file without a Gmsh lid
out=$(bem --set mesh.depth=3 --set 'bem.periods=[4.0]' --set 'bem.omega=[1.0, 2.0, 1.0]') || fail "unused keys run"
[ "$(echo "$out" | field frequencies)" = 1 ] || fail "bem.periods given on the command line does not win: $out"
echo "$out" | notes_have "bem.omega has no effect" || fail "no note on bem.omega: $out"
echo "$out" | notes_have "mesh.depth does not apply to mesh.source = \"hemisphere\"" || fail "no note on mesh.depth: $out"
$g mesh --set 'mesh.source="hemisphere"' --set mesh.size=0.5 -o "$tmp/m" --quiet || fail "mesh -o"
out=$($g bem "$tmp/m/mesh.gdf" --size 0.3 --omega 1:1:1 --headings 0 --set bem.limits=false --json -o "$tmp/f.h5" 2>"$tmp/err") || fail "file run: $(cat "$tmp/err")"
echo "$out" | notes_have "--size 0.3 has no effect: mesh.size does not apply to mesh.source = \"file\"" || fail "no note on --size: $out"
grep -q "note: --size 0.3 has no effect" "$tmp/err" || fail "--size note not on stderr"
# gyroflume mesh: --size and --set in the same way, and the notes in its JSON
out=$($g mesh "$tmp/h.cfg" --size 0.8 --json 2>/dev/null) || fail "mesh --size"
echo "$out" | notes_have "mesh.size = 0.5 ($tmp/h.cfg) overridden by --size 0.8" || fail "mesh --size note: $out"
# gyroflume sim: --set over a case key, noted; the JSON carries the notes
out=$($g sim --set 'sim.hydro="analytic"' --set sim.duration=2 --set sim.dt=0.05 --set gyro.count=0 --json -o "$tmp/r.h5" 2>"$tmp/err") || fail "sim: $(cat "$tmp/err")"
echo "$out" | notes_have "sim.duration = 600" || fail "sim note: $out"
exit 0
