#!/bin/sh
# gyroflume field: a small hemisphere table (deep water and h = 3 m), the grid + slice and the
# points outputs read back with h5py (layout, NaN exactly where the class is not water, the
# incident elevation e^{-i k x}), and the refusals before any work: a point above z = 0 or below
# the bed, a hydro.h5 without potentials, a grid whose file would not fit in memory, a grid
# entirely under the hull, usage errors; nothing left behind after an error.
set -u
g=${1:-build/gyroflume}
fail() { echo "FAIL: $*"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
py=$(sh "$(dirname "$0")/support/find_h5py.sh") || fail "no python3 with h5py and numpy (Debian: apt-get install python3-h5py python3-numpy)"
$g field --help | grep -q "usage: gyroflume field" || fail "--help"
$g field 2>/dev/null; [ $? -eq 2 ] || fail "no file is not a usage error"
$g field a.h5 b.h5 2>/dev/null; [ $? -eq 2 ] || fail "two files is not a usage error"
$g field x.h5 --set a=b 2>/dev/null; [ $? -eq 2 ] || fail "--set is not a usage error"
$g field x.h5 --points p.txt --grid 0,1,2,0,1,2 2>/dev/null; [ $? -eq 2 ] || fail "--points with --grid is not a usage error"
$g field "$tmp/none.h5" -o "$tmp/f.h5" 2>/dev/null; [ $? -eq 3 ] || fail "missing hydro.h5 exit code"
# quarter hemisphere of radius 1 m (generated lid), two frequencies, two headings
printf 'mesh = { source = "hemisphere"; radius = 1.0; symmetry = "xy"; size = 0.3; };\nenvironment = { depth = 3.0; };\nbem = { omega = [1.5, 2.5, 1.0]; headings = [0.0, 90.0]; limits = false; };\n' > "$tmp/h.cfg"
$g bem "$tmp/h.cfg" --quiet -o "$tmp/h.h5" || fail "bem"
# the same table without its potentials (what bem.keep_solution = false writes)
cp "$tmp/h.h5" "$tmp/nosol.h5"
"$py" -c "import h5py,sys; f=h5py.File(sys.argv[1],'r+'); del f['/gyroflume/solution']" "$tmp/nosol.h5" || fail "h5py"
# refusals
for bad in "--grid 0,1,2,0,1" "--grid 0,1,0,0,1,2" "--grid 1,0,2,0,1,2" "--slice z=3" "--slice x=1 --nz 1"; do
    # shellcheck disable=SC2086
    $g field "$tmp/h.h5" $bad -o "$tmp/f.h5" 2>/dev/null; [ $? -eq 1 ] || fail "bad value '$bad' accepted"
done
out=$($g field "$tmp/nosol.h5" -o "$tmp/f.h5" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "no potentials: exit code $rc ($out)"; echo "$out" | grep -q "keep_solution" || fail "no potentials message: $out"
printf '5 0 0\n5 0 0.5\n' > "$tmp/above.txt"
out=$($g field "$tmp/h.h5" --points "$tmp/above.txt" -o "$tmp/f.h5" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "point above z = 0: exit code $rc"; echo "$out" | grep -q "point 2 .*above the free surface" || fail "above message: $out"
printf '5 0 -3.5\n' > "$tmp/below.txt"
out=$($g field "$tmp/h.h5" --points "$tmp/below.txt" -o "$tmp/f.h5" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "point below the bed: exit code $rc"; echo "$out" | grep -q "below the bed" || fail "below message: $out"
printf '5 0\n' > "$tmp/short.txt"
out=$($g field "$tmp/h.h5" --points "$tmp/short.txt" -o "$tmp/f.h5" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "short line: exit code $rc"; echo "$out" | grep -q "short.txt:1" || fail "short line message: $out"
out=$($g field "$tmp/h.h5" --grid -0.3,0.3,3,-0.3,0.3,3 -o "$tmp/f.h5" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "grid under the hull: exit code $rc"; echo "$out" | grep -q "no point" || fail "under message: $out"
out=$($g field "$tmp/h.h5" --grid -1e3,1e3,1000000,-1e3,1e3,1000000 -o "$tmp/f.h5" 2>&1); rc=$?
[ $rc -eq 5 ] || fail "huge grid: exit code $rc ($out)"; echo "$out" | grep -q "GB" || fail "huge grid message: $out"
[ ! -e "$tmp/f.h5" ] || fail "output left behind after an error"
ls -a "$tmp" | grep -q '\.tmp\.' && fail "temporary file left behind"
# grid 9 x 5 through the body with a slice at y = 0, 7 rows down to the bed
out=$($g field "$tmp/h.h5" --grid -4,4,9,-2,2,5 --slice y=0 --nz 7 --json -o "$tmp/f.h5") || fail "grid run"
echo "$out" | "$py" -c "import json,sys; j=json.load(sys.stdin); assert j['points']==45+63 and j['points_under']>=1 and j['frequencies']==2, j" || fail "json: $out"
"$py" - "$tmp/f.h5" <<'EOF' || fail "grid file"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], 'r')
w = f['w'][()]; beta = f['wave_dir'][()]
assert w.shape == (2,) and list(beta) == [0.0, 90.0]
x = f['grid/x'][()]; y = f['grid/y'][()]
assert x.shape == (9,) and y.shape == (5,)
cls = f['class'][()]
assert cls.shape == (5, 9) and cls[2, 4] == 2 and cls[0, 0] == 0
for wave, nr in (('incident', 2), ('diffraction', 2), ('radiation', 6)):
    for q, tail in (('elevation', ()), ('pressure', ()), ('velocity', (3,))):
        re = f[wave + '/' + q + '/re'][()]; im = f[wave + '/' + q + '/im'][()]
        assert re.shape == (2, nr, 5, 9) + tail, (wave, q, re.shape)
        bad = cls != 0
        m = np.broadcast_to(bad.reshape((1, 1, 5, 9) + (1,) * len(tail)), re.shape)
        assert np.all(np.isnan(re[m])) and np.all(np.isfinite(re[~m])) and np.all(np.isfinite(im[~m])), (wave, q)
# incident elevation e^{-i k x cos b - i k y sin b}, unit amplitude; depth 3 m
g = f['simulation_parameters/g'][()]; h = f['simulation_parameters/water_depth'][()]
for i, om in enumerate(w):
    k = om * om / g
    for _ in range(100):
        k = om * om / (g * np.tanh(k * h))
    X, Y = np.meshgrid(x, y)
    eta = f['incident/elevation/re'][i, 0] + 1j * f['incident/elevation/im'][i, 0]
    ok = cls == 0
    assert np.max(np.abs(eta[ok] - np.exp(-1j * k * X[ok]))) < 1e-9
# the scattered wave is not zero and the heave wave is symmetric about x = 0 and y = 0
e3 = f['radiation/elevation/re'][0, 2] + 1j * f['radiation/elevation/im'][0, 2]
ok = cls == 0
assert np.nanmax(np.abs(e3)) > 0
assert np.nanmax(np.abs(e3 - e3[:, ::-1])) < 1e-3 * np.nanmax(np.abs(e3))
s = f['slice/grid/s'][()]; z = f['slice/grid/z'][()]
assert s.shape == (9,) and np.allclose(z, np.linspace(0, -3, 7))
assert 'elevation' not in f['slice/incident']
p = f['slice/radiation/pressure/re'][()]
assert p.shape == (2, 6, 7, 9)
sc = f['slice/class'][()]
assert sc[1, 4] == 1 and sc[6, 4] == 0 and sc[0, 4] == 2   # inside at z = -0.5, water at the bed, under at z = 0
# the slice's z = 0 row is the grid's y = 0 row
pg = f['radiation/pressure/re'][:, :, 2, :]
assert np.allclose(p[:, :, 0, :][np.isfinite(pg)], pg[np.isfinite(pg)], rtol=1e-12, atol=0)
assert f['provenance/hydro_sha256'][()].decode().__len__() == 64
EOF
# points of a file
printf '# x y z\n3 0 0\n0 3 -1\n\n-2 -2 -2.5\n0 0 -0.5\n' > "$tmp/p.txt"
$g field "$tmp/h.h5" --points "$tmp/p.txt" --quiet -o "$tmp/p.h5" || fail "points run"
"$py" - "$tmp/p.h5" <<'EOF' || fail "points file"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], 'r')
xyz = f['points/xyz'][()]
assert xyz.shape == (4, 3)
assert list(f['class'][()]) == [0, 0, 0, 1]
e = f['diffraction/elevation/re'][()]
assert e.shape == (2, 2, 4)
assert np.all(np.isfinite(e[:, :, 0])) and np.all(np.isnan(e[:, :, 1:]))   # elevation at z = 0 only
v = f['radiation/velocity/im'][()]
assert v.shape == (2, 6, 4, 3) and np.all(np.isfinite(v[:, :, :3])) and np.all(np.isnan(v[:, :, 3]))
EOF
# --no-velocity: the same elevation and pressure, no velocity datasets
$g field "$tmp/h.h5" --points "$tmp/p.txt" --no-velocity --quiet -o "$tmp/pn.h5" || fail "--no-velocity run"
"$py" - "$tmp/p.h5" "$tmp/pn.h5" <<'EOF' || fail "--no-velocity file"
import sys, h5py, numpy as np
a = h5py.File(sys.argv[1], 'r'); b = h5py.File(sys.argv[2], 'r')
assert 'velocity' not in b['radiation'] and 'velocity' not in b['incident']
for k in ('radiation/pressure/re', 'diffraction/elevation/im', 'incident/pressure/im'):
    x = a[k][()]; y = b[k][()]
    assert np.array_equal(np.isnan(x), np.isnan(y)) and np.array_equal(x[~np.isnan(x)], y[~np.isnan(y)]), k
EOF
# --direct: every point by the panel sum; the default's expansion (these points are beyond
# 1.25 hull radii, depth 3 m) agrees to its tolerance (docs/FIELDS.md)
$g field "$tmp/h.h5" --points "$tmp/p.txt" --direct --quiet -o "$tmp/pd.h5" || fail "--direct run"
"$py" - "$tmp/p.h5" "$tmp/pd.h5" <<'EOF' || fail "--direct file"
import sys, h5py, numpy as np
a = h5py.File(sys.argv[1], 'r'); b = h5py.File(sys.argv[2], 'r')
for k, tol in (('radiation/pressure', 1e-5), ('diffraction/pressure', 1e-5), ('radiation/velocity', 1e-4)):
    x = a[k + '/re'][()] + 1j * a[k + '/im'][()]; y = b[k + '/re'][()] + 1j * b[k + '/im'][()]
    w = np.isfinite(y)
    assert np.array_equal(w, np.isfinite(x)), k
    d = np.abs(x[w] - y[w]).max() / np.abs(y[w]).max()
    assert 0 < d < tol, (k, d)
EOF
echo "cli_field: ok"
