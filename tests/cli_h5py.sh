#!/bin/sh
# hydro.h5 and run.h5 opened by an independent reader (h5py, Debian's python3-h5py):
# every dataset WEC-Sim's readBEMIOH5 reads is there with the BEMIO shapes (C order:
# added_mass/all [6][6][Nf], excitation [6][Nh][Nf]) and BEMIO's normalisation (A/rho,
# B/(rho w), X/(rho g), C/(rho g), K/rho; scaled = 0); the normalised coefficients equal those
# of the WAMIT .1/.3 text files written by the same run (a second, independent output path,
# so a transposed or misordered array fails); an emulation of readBEMIOH5 + WEC-Sim's bodyClass
# (which multiplies by rho, rho w, rho g) gives back the dimensional A, B, X, C, A_inf, K(t) and
# state-space C of /gyroflume/dimensional to round-off, and the tug's heave natural frequency
# from it equals sqrt(C33 / (M + A33(w))) from the dimensional values; excitation = Froude-Krylov
# + scattering; the provenance hash is the SHA-256 of the recorded case text; `sim` on a
# read-only hydro.h5 runs and leaves it byte for byte as it was (the radiation memory goes into
# run.h5); run.h5's summary equals the --json output, and run.xmf points at a dataset of the
# shape it declares.
set -u
g=${1:-build/gyroflume}
fail() { echo "FAIL: $*"; exit 1; }
py=$(sh "$(dirname "$0")/support/find_h5py.sh") || fail "no python3 with h5py and numpy (Debian: apt-get install python3-h5py python3-numpy)"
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
            '/body1/hydro_coeffs/radiation_damping/all',
            '/body1/hydro_coeffs/radiation_damping/impulse_response_fun/K',
            '/body1/hydro_coeffs/radiation_damping/impulse_response_fun/t',
            '/body1/hydro_coeffs/radiation_damping/state_space/it',
            '/body1/hydro_coeffs/radiation_damping/state_space/A/all',
            '/body1/hydro_coeffs/radiation_damping/state_space/B/all',
            '/body1/hydro_coeffs/radiation_damping/state_space/C/all',
            '/body1/hydro_coeffs/radiation_damping/state_space/D/all',
            '/body1/hydro_coeffs/excitation/impulse_response_fun/f',
            '/body1/hydro_coeffs/excitation/impulse_response_fun/t']
missing = [p for p in required if p not in f]
assert not missing, missing
w = f['/simulation_parameters/w'][()]; nf = len(w)
beta = f['/simulation_parameters/wave_dir'][()]; nh = len(beta)
assert nf == 2 and np.allclose(w, [1.0, 2.0]) and np.allclose(beta, [0, 45, 90]), (w, beta)
assert np.allclose(f['/simulation_parameters/T'][()], 2 * np.pi / w, rtol=1e-14)
assert f['/simulation_parameters/scaled'][()] == 0
hc = '/body1/hydro_coeffs/'
A = f[hc + 'added_mass/all'][()]; B = f[hc + 'radiation_damping/all'][()]
t = f[hc + 'radiation_damping/impulse_response_fun/t'][()]
assert t[-1] >= 60 and abs(t[1] - t[0] - 0.1) < 1e-12, t  # past WEC-Sim's cicEndTime, BEMIO's step
assert A.shape == (6, 6, nf) and B.shape == (6, 6, nf) and f[hc + 'added_mass/inf_freq'].shape == (6, 6)
ex = {k: f[hc + 'excitation/' + k][()] for k in ('re', 'im', 'mag', 'phase')}
assert all(v.shape == (6, nh, nf) for v in ex.values()), {k: v.shape for k, v in ex.items()}
X = ex['re'] + 1j * ex['im']
assert np.allclose(ex['mag'], abs(X), rtol=1e-12, atol=0) and np.allclose(np.exp(1j * ex['phase']) * abs(X), X, rtol=1e-9, atol=1e-9 * abs(X).max())
fk = f[hc + 'excitation/froude-krylov/re'][()] + 1j * f[hc + 'excitation/froude-krylov/im'][()]
sc = f[hc + 'excitation/scattering/re'][()] + 1j * f[hc + 'excitation/scattering/im'][()]
assert np.allclose(fk + sc, X, rtol=0, atol=1e-12 * abs(X).max())
def numeric(name, obj):
    if isinstance(obj, h5py.Dataset) and obj.dtype.kind in 'fc' and name.startswith(('body1', 'simulation', 'gyroflume/dimensional')):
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
    scale = abs(A[:, :, k]).max()
    assert abs(A[i, j, k] - a) <= 1e-5 * scale, (i, j, A[i, j, k], a)
    assert abs(B[i, j, k] - b) <= 1e-5 * abs(B[:, :, k]).max(), (i, j)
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
    scale = abs(X[:, :, k]).max()
    assert abs(X[i, q, k] - (re + 1j * im)) <= 1e-5 * scale, (i, b, per, X[i, q, k], re, im)
    n3 += 1
assert n3 >= 2 * 3 * 3, n3
# normalised datasets say so (BEMIO's wording in the description)
for name in ('added_mass/all', 'radiation_damping/all', 'excitation/re', 'linear_restoring_stiffness',
             'radiation_damping/impulse_response_fun/K', 'excitation/impulse_response_fun/f'):
    assert 'normalized by rho' in f[hc + name].attrs['description'].decode(), name
text = f['/gyroflume/provenance/case_text'][()].decode()
digest = f['/gyroflume/provenance/case_hash'][()].decode().rstrip('\0')
assert hashlib.sha256(text.encode()).hexdigest() == digest, 'case_hash is not the SHA-256 of case_text'
assert f['/gyroflume/provenance/version'][()].decode() and f['/gyroflume/provenance/git_rev'][()].decode()
PYEOF

# readBEMIOH5 + bodyClass emulated on the tug (--size 2): the dimensional values come back;
# the heave natural frequency from the emulation is the one of the dimensional values.
$g bem cases/tug.cfg --size 2 --quiet -o "$tmp/tug.h5" > /dev/null 2>"$tmp/err" || fail "tug bem: $(cat "$tmp/err")"
"$py" - "$tmp/tug.h5" "$tmp/h.h5" <<'PYEOF' || fail "readBEMIOH5 + bodyClass emulation"
import sys, h5py, numpy as np
def emulate(path):
    f = h5py.File(path, 'r')
    rho, g = f['/simulation_parameters/rho'][()], f['/simulation_parameters/g'][()]
    w = f['/simulation_parameters/w'][()]
    hc = '/body1/hydro_coeffs/'
    # what readBEMIOH5 reads, then bodyClass's hydroForcePre / irfInfAddedMassAndDamping
    d = {'C': f[hc + 'linear_restoring_stiffness'][()] * rho * g,
         'A': f[hc + 'added_mass/all'][()] * rho,
         'Ainf': f[hc + 'added_mass/inf_freq'][()] * rho,
         'B': f[hc + 'radiation_damping/all'][()] * rho * w,
         'X': (f[hc + 'excitation/re'][()] + 1j * f[hc + 'excitation/im'][()]) * rho * g,
         'K': f[hc + 'radiation_damping/impulse_response_fun/K'][()] * rho,
         'ssC': f[hc + 'radiation_damping/state_space/C/all'][()] * rho,
         'fe': f[hc + 'excitation/impulse_response_fun/f'][()] * rho * g}
    dc = '/gyroflume/dimensional/body1/hydro_coeffs/'
    ref = {'C': f[dc + 'linear_restoring_stiffness'][()], 'A': f[dc + 'added_mass/all'][()],
           'Ainf': f[dc + 'added_mass/inf_freq'][()], 'B': f[dc + 'radiation_damping/all'][()],
           'X': f[dc + 'excitation/re'][()] + 1j * f[dc + 'excitation/im'][()],
           'K': f[dc + 'radiation_damping/impulse_response_fun/K'][()],
           'ssC': f[dc + 'radiation_damping/state_space/C/all'][()],
           'fe': f[dc + 'excitation/impulse_response_fun/f'][()]}
    for k in d:
        err = abs(d[k] - ref[k]).max() / abs(ref[k]).max()
        assert err < 1e-14, (path, k, err)
    return f, w, d, ref
f, w, d, ref = emulate(sys.argv[1])
emulate(sys.argv[2])
M = f['/gyroflume/body1/mass_matrix'][()][2, 2]
def heave(A33, C33):
    wn = 1.0
    for _ in range(200):  # w^2 = C33 / (M + A33(w)), A33 linear in w (np.interp, ends held)
        wn = np.sqrt(C33 / (M + np.interp(wn, w, A33)))
    return wn
we = heave(d['A'][2, 2], d['C'][2, 2])
wd = heave(ref['A'][2, 2], ref['C'][2, 2])
assert abs(we - wd) <= 1e-12 * wd, (we, wd)
assert 0.5 < wd < 3.0, wd  # a heave period of a few seconds (the dimensional misreading gave 6.17 rad/s)
print('tug heave natural frequency %.4f rad/s (emulated %.4f)' % (wd, we))
PYEOF

# sim on a read-only hydro.h5: it runs and the file is unchanged; its memory is in run.h5.
chmod 0444 "$tmp/tug.h5"
sum0=$(sha256sum "$tmp/tug.h5" | cut -d' ' -f1)
$g sim cases/tug.cfg --set "sim.hydro=\"$tmp/tug.h5\"" --set sim.duration=5 --set sim.transient=0 \
  -o "$tmp/ro.h5" --quiet > /dev/null 2>"$tmp/err" || fail "sim on a read-only hydro.h5: $(cat "$tmp/err")"
$g sim cases/tug.cfg --set "sim.hydro=\"$tmp/tug.h5\"" --set sim.duration=5 --set sim.transient=0 \
  --set sim.ss_tolerance=0.01 -o "$tmp/ro2.h5" --quiet > /dev/null 2>"$tmp/err" ||
  fail "sim with another fit tolerance on a read-only hydro.h5: $(cat "$tmp/err")"
sum1=$(sha256sum "$tmp/tug.h5" | cut -d' ' -f1)
[ "$sum0" = "$sum1" ] || fail "sim changed its input hydro.h5 ($sum0 -> $sum1)"
"$py" - "$tmp/ro.h5" "$tmp/ro2.h5" "$tmp/tug.h5" <<'PYEOF' || fail "run.h5 /radiation"
import sys, h5py, numpy as np
a, b, h = (h5py.File(p, 'r') for p in sys.argv[1:4])
ss = '/gyroflume/dimensional/body1/hydro_coeffs/radiation_damping/state_space/'
# the run of the stored settings used the stored state space; the other fitted its own
assert np.array_equal(a['/radiation/state_space/it'][()], h[ss + 'it'][()])
assert np.array_equal(a['/radiation/state_space/A/all'][()], h[ss + 'A/all'][()])
assert b['/radiation/state_space'].attrs['tolerance'] == 0.01
assert a['/radiation/impulse_response_fun/K'].shape[:2] == (6, 6)
PYEOF

# A short time-domain run (closed-form stand-in hydrodynamics) with free-surface frames.
$g sim --set sim.hydro=analytic --set sim.duration=20 --set sim.transient=5 --set sim.field_every=1 \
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
# every number of the sim's --json that the summary holds, the intervals and the flag
numbers = {k: v for k, v in summary.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}
numbers.pop('duration_s')
for k, v in numbers.items():
    assert abs(s[k] - v) <= 1e-9 * max(1.0, abs(v)), (k, s[k], v)
for k, v in summary.items():  # null in JSON: NaN in run.h5 (a statistic not given)
    if v is None:
        assert np.isnan(s[k]), (k, s[k])
def same(a, b):
    return np.isnan(a) if b is None else abs(a - b) <= 1e-9 * abs(b)
for k in ('roll_mean_amplitude', 'roll_significant_amplitude'):
    lo, hi = summary[k + '_ci95_deg']
    assert same(s[k + '_ci95_low_deg'], lo) and same(s[k + '_ci95_high_deg'], hi), (k, lo, hi)
assert s['statistics_flag'].decode() == summary['statistics'], (s['statistics_flag'], summary['statistics'])
assert s['record_s'] >= 0 and s['roll_cycles'] == summary['roll_cycles'] and s['ci_method'].decode()
assert (s['note'].decode() != '') == (summary['statistics'] != 'ok')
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
