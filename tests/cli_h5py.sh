#!/bin/sh
# hydro.h5 and run.h5 opened by an independent reader (h5py, Debian's python3-h5py):
# every dataset WEC-Sim's readBEMIOH5 reads without a fallback is there with the BEMIO shapes
# (C order: added_mass/all [6][6][Nf], excitation [6][Nh][Nf]); the coefficients equal those
# of the WAMIT .1/.3 text files written by the same run (a second, independent output path,
# so a transposed or misordered array fails); excitation = Froude-Krylov + scattering; the
# provenance hash is the SHA-256 of the recorded case text; run.h5's summary equals the
# --json output, and run.xmf points at a dataset of the shape it declares.
set -u
g=${1:-build/gyroflume}
fail() { echo "FAIL: $*"; exit 1; }
py=""
for p in /usr/bin/python3 python3; do
  if "$p" -c 'import h5py, numpy' 2>/dev/null; then py=$p; break; fi
done
[ -n "$py" ] || fail "no python3 with h5py and numpy (Debian: apt-get install python3-h5py python3-numpy)"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# A quarter hemisphere in deep water: 2 frequencies, 3 headings, WAMIT files too.
printf 'mesh = { source = "hemisphere"; radius = 1.0; symmetry = "xy"; size = 0.3; };\nenvironment = { depth = "inf"; };\nbem = { omega = [1.0, 2.0, 1.0]; headings = [0.0, 45.0, 90.0]; };\n' > "$tmp/h.cfg"
$g bem "$tmp/h.cfg" --quiet -o "$tmp/h.h5" --wamit "$tmp/w" > /dev/null 2>"$tmp/err" || fail "bem: $(cat "$tmp/err")"
"$py" - "$tmp/h.h5" "$tmp/w" <<'PYEOF' || fail "hydro.h5 read by h5py"
import sys, hashlib, h5py, numpy as np
f = h5py.File(sys.argv[1], 'r')
wamit = sys.argv[2]
required = ['/simulation_parameters/scaled', '/simulation_parameters/wave_dir', '/simulation_parameters/water_depth',
            '/simulation_parameters/w', '/simulation_parameters/T', '/body1/properties/name',
            '/body1/properties/body_number', '/body1/properties/cg', '/body1/properties/cb',
            '/body1/properties/disp_vol', '/body1/hydro_coeffs/linear_restoring_stiffness',
            '/body1/hydro_coeffs/excitation/re', '/body1/hydro_coeffs/excitation/im',
            '/body1/hydro_coeffs/added_mass/all', '/body1/hydro_coeffs/added_mass/inf_freq',
            '/body1/hydro_coeffs/radiation_damping/all']
missing = [p for p in required if p not in f]
assert not missing, missing
w = f['/simulation_parameters/w'][()]; nf = len(w)
beta = f['/simulation_parameters/wave_dir'][()]; nh = len(beta)
assert nf == 2 and np.allclose(w, [1.0, 2.0]) and np.allclose(beta, [0, 45, 90]), (w, beta)
assert np.allclose(f['/simulation_parameters/T'][()], 2 * np.pi / w, rtol=1e-14)
hc = '/body1/hydro_coeffs/'
A = f[hc + 'added_mass/all'][()]; B = f[hc + 'radiation_damping/all'][()]
assert A.shape == (6, 6, nf) and B.shape == (6, 6, nf) and f[hc + 'added_mass/inf_freq'].shape == (6, 6)
ex = {k: f[hc + 'excitation/' + k][()] for k in ('re', 'im', 'mag', 'phase')}
assert all(v.shape == (6, nh, nf) for v in ex.values()), {k: v.shape for k, v in ex.items()}
X = ex['re'] + 1j * ex['im']
assert np.allclose(ex['mag'], abs(X), rtol=1e-12, atol=0) and np.allclose(np.exp(1j * ex['phase']) * abs(X), X, rtol=1e-9, atol=1e-9 * abs(X).max())
fk = f[hc + 'excitation/froude-krylov/re'][()] + 1j * f[hc + 'excitation/froude-krylov/im'][()]
sc = f[hc + 'excitation/scattering/re'][()] + 1j * f[hc + 'excitation/scattering/im'][()]
assert np.allclose(fk + sc, X, rtol=0, atol=1e-12 * abs(X).max())
def numeric(name, obj):
    if isinstance(obj, h5py.Dataset) and obj.dtype.kind in 'fc' and name.startswith(('body1', 'simulation')):
        assert 'units' in obj.attrs and 'description' in obj.attrs, name + ' lacks units/description'
f.visititems(numeric)
# the same coefficients through the WAMIT text files (A/rho, B/(rho w), X/(rho g); L = 1)
rho, g = f['/simulation_parameters/rho'][()], f['/simulation_parameters/g'][()]
n1 = 0
for line in open(wamit + '.1'):
    p = line.split()
    if len(p) != 5:
        continue
    per, i, j, a, b = float(p[0]), int(p[1]) - 1, int(p[2]) - 1, float(p[3]), float(p[4])
    k = int(np.argmin(abs(2 * np.pi / w - per)))
    assert abs(2 * np.pi / w[k] - per) < 1e-5 * per
    scale = abs(A[:, :, k]).max() / rho
    assert abs(A[i, j, k] / rho - a) <= 1e-5 * scale, (i, j, A[i, j, k] / rho, a)
    assert abs(B[i, j, k] / (rho * w[k]) - b) <= 1e-5 * abs(B[:, :, k]).max() / (rho * w[k]), (i, j)
    n1 += 1
assert n1 >= 2 * 6, n1
n3 = 0
for line in open(wamit + '.3'):
    p = line.split()
    if len(p) != 7:
        continue
    per, b, i, re, im = float(p[0]), float(p[1]), int(p[2]) - 1, float(p[5]), float(p[6])
    k = int(np.argmin(abs(2 * np.pi / w - per))); q = int(np.argmin(abs(beta - b)))
    assert abs(beta[q] - b) < 1e-6
    scale = abs(X[:, :, k]).max() / (rho * g)
    assert abs(X[i, q, k] / (rho * g) - (re + 1j * im)) <= 1e-5 * scale, (i, b, per, X[i, q, k] / (rho * g), re, im)
    n3 += 1
assert n3 >= 2 * 3 * 3, n3
text = f['/gyroflume/provenance/case_text'][()].decode()
digest = f['/gyroflume/provenance/case_hash'][()].decode().rstrip('\0')
assert hashlib.sha256(text.encode()).hexdigest() == digest, 'case_hash is not the SHA-256 of case_text'
assert f['/gyroflume/provenance/version'][()].decode() and f['/gyroflume/provenance/git_rev'][()].decode()
PYEOF

# A short time-domain run (closed-form stand-in hydrodynamics) with free-surface frames.
$g sim --set sim.hydro=analytic --set sim.duration=20 --set sim.field_every=1 \
  --set "sim.field_grid=[-20.0,20.0,9.0,-10.0,10.0,5.0]" -o "$tmp/r.h5" --json --quiet > "$tmp/r.json" \
  2>"$tmp/err" || fail "sim: $(cat "$tmp/err")"
[ -s "$tmp/r.xmf" ] || fail "no run.xmf"
"$py" - "$tmp/r.h5" "$tmp/r.json" "$tmp/r.xmf" <<'PYEOF' || fail "run.h5 read by h5py"
import sys, json, hashlib, re, h5py, numpy as np
f = h5py.File(sys.argv[1], 'r'); summary = json.load(open(sys.argv[2])); xmf = open(sys.argv[3]).read()
t = f['time'][()]; nt = len(t)
assert nt > 100 and np.all(np.diff(t) > 0)
assert f['body1/motions'].shape == (nt, 6) and f['waves/elevation_origin'].shape == (nt,)
s = f['summary'].attrs
for k, v in summary.items():
    if k == 'notes':  # the command's notes, not a statistic
        continue
    assert abs(s[k] - v) <= 1e-9 * max(1.0, abs(v)), (k, s[k], v)
text = f.attrs['case_text'].decode()
assert hashlib.sha256(text.encode()).hexdigest() == f.attrs['case_hash'].decode()
# run.xmf: every frame points at r.h5:/field/elevation with the shape it declares
dims = re.findall(r'Dimensions="(\d+) (\d+) (\d+)"[^>]*Format="HDF">[^:<]+:(/[^<]+)<', xmf)
assert dims, 'no HDF DataItem in run.xmf'
for nf, ny, nx, path in dims:
    assert f[path].shape == (int(nf), int(ny), int(nx)), (path, f[path].shape)
assert len(re.findall(r'<Time Value=', xmf)) == f['field/time'].shape[0]
# the frame at the grid point nearest the origin is the elevation at the origin at that time
x, y, e, tf = f['field/x'][()], f['field/y'][()], f['field/elevation'][()], f['field/time'][()]
i, j = int(np.argmin(abs(x))), int(np.argmin(abs(y)))
assert x[i] == 0 and y[j] == 0, (x, y)
eta0 = np.interp(tf, t, f['waves/elevation_origin'][()])
assert np.allclose(e[:, j, i], eta0, rtol=0, atol=1e-9 * max(1e-3, abs(eta0).max())), (e[:, j, i], eta0)
PYEOF
exit 0
