#!/bin/sh
# A body read from a mesh file is itself: the hemisphere of `gyroflume mesh -o` read back as a
# GDF file gets deep water, no external damping and the mass rho V; without inertia keys the
# BEM writes A, B and X but no RAOs (a note names the keys) and `sim` on its hydro.h5 refuses
# naming them; with ship.radii_of_gyration it gets m k^2 and its RAOs.
set -u
g=${1:-build/gyroflume}
fail() { echo "FAIL: $*"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
py=$(sh "$(dirname "$0")/support/find_h5py.sh") || fail "no python3 with h5py and numpy (Debian: apt-get install python3-h5py python3-numpy)"
$g mesh --set mesh.source='"hemisphere"' --set mesh.size=0.5 -o "$tmp/m" --quiet || fail "mesh -o"
gdf="$tmp/m/mesh.gdf"
out=$($g bem "$gdf" --cog 0,0,-0.3 --omega 1:2:1 --headings 0,90 -o "$tmp/h.h5" --json 2>"$tmp/err"); rc=$?
if [ $rc -eq 6 ]; then grep -q "no panel-influence kernel" "$tmp/err" || fail "$(cat "$tmp/err")"; exit 0; fi
[ $rc -eq 0 ] || fail "bem: $(cat "$tmp/err")"
grep -q "note: RAOs left out.*ship.radii_of_gyration.*ship.inertia" "$tmp/err" || fail "no note on the RAOs: $(cat "$tmp/err")"
echo "$out" | "$py" -c 'import json,sys; n=json.load(sys.stdin)["notes"]; assert any("RAOs left out" in x for x in n), n' || fail "RAO note not in the JSON"
"$py" - "$tmp/h.h5" <<'PY' || fail "hydro.h5 of the file body"
import h5py, math, sys
f = h5py.File(sys.argv[1])
assert f['/simulation_parameters/water_depth'][()] in (b'infinite', 'infinite', float('inf')), f['/simulation_parameters/water_depth'][()]
M = f['/gyroflume/body1/mass_matrix'][()]
V = float(f['/body1/properties/disp_vol'][()])
assert abs(M[0, 0] - 1025.0 * V) < 1e-12 * M[0, 0], (M[0, 0], V)       # mass rho V
assert all(math.isnan(M[i, j]) for i in range(3, 6) for j in range(3, 6)), M  # inertia unknown
assert M[0, 4] == 0, M[0, 4]                                           # reference point = the CoG
B = f['/gyroflume/body1/external_damping'][()]
assert (B == 0).all(), B                                               # no external damping
assert 'rao' not in f['/gyroflume/body1'], list(f['/gyroflume/body1'])
A = f['/body1/hydro_coeffs/added_mass/all'][()]
X = f['/body1/hydro_coeffs/excitation/re'][()]
assert A.shape[2] == 2 and math.isfinite(A[2, 2, 0]) and A[2, 2, 0] > 0, A.shape
assert math.isfinite(abs(X).max()) and abs(X).max() > 0
PY
# sim on it refuses, naming the keys, and writes nothing
out=$($g sim --set "sim.hydro=\"$tmp/h.h5\"" --set sim.duration=2 -o "$tmp/run.h5" --quiet 2>&1); rc=$?
[ $rc -eq 1 ] || fail "sim on a body without inertia: exit $rc ($out)"
echo "$out" | grep -q "ship.radii_of_gyration" && echo "$out" | grep -q "ship.inertia" || fail "sim message: $out"
[ ! -e "$tmp/run.h5" ] || fail "sim left a run.h5"
# with radii of gyration about the reference point (the CoG): m k^2 and the RAOs
$g bem "$gdf" --cog 0,0,-0.3 --omega 1:2:1 --headings 0,90 -o "$tmp/k.h5" --quiet \
  --set 'ship.radii_of_gyration=[0.5, 0.6, 0.7]' || fail "bem with radii"
"$py" - "$tmp/k.h5" <<'PY' || fail "hydro.h5 with radii of gyration"
import h5py, sys
f = h5py.File(sys.argv[1])
M = f['/gyroflume/body1/mass_matrix'][()]
m = M[0, 0]
for i, k in enumerate((0.5, 0.6, 0.7)):
    assert abs(M[3 + i, 3 + i] - m * k * k) < 1e-12 * m, (i, M[3 + i, 3 + i])
r = f['/gyroflume/body1/rao'][()]
assert r.shape[0] == 2 and r.shape[1] == 2, r.shape
PY
# an inertia tensor that is not a body is refused before the solve
out=$($g bem "$gdf" --omega 1:1:1 --headings 0 -o "$tmp/bad.h5" --set 'ship.inertia=[1.0, 1.0, 1.0, 0.0]' 2>&1); rc=$?
[ $rc -eq 1 ] || fail "bad ship.inertia: exit $rc"; echo "$out" | grep -q "ship.inertia" || fail "bad ship.inertia message: $out"
[ ! -e "$tmp/bad.h5" ] || fail "bad ship.inertia left a file"
exit 0
