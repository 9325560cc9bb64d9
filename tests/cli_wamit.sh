#!/bin/sh
# WAMIT files of a BEM run, read three ways: np.loadtxt reads each numeric file (.1, .3, .hst
# as they are; .3fk and .3sc after their one title line); the values times WAMIT's scales
# (A = rho Abar, B = rho w Bbar, X = rho g Xbar, C = rho g Cbar, ULEN = 1) equal hydro.h5's
# dimensional values to the seven printed digits; the .out parsed the way BEMIO's readWAMIT.m
# parses it (blank lines dropped; gravity, depth, hydrostatics, periods, A(0), A(inf), A, B,
# |X| and phase per heading; .3fk and .3sc from their second line) gives the same normalised
# numbers; and `gyroflume sim` on the .out (our reader) gives the statistics of the same sim on
# the hydro.h5.
set -u
g=${1:-build/gyroflume}
fail() { echo "FAIL: $*"; exit 1; }
py=$(sh "$(dirname "$0")/support/find_h5py.sh") || fail "no python3 with h5py and numpy (Debian: apt-get install python3-h5py python3-numpy)"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# A quarter hemisphere in deep water: 2 frequencies, 3 headings, A(0) and A(inf).
printf 'mesh = { source = "hemisphere"; radius = 1.0; symmetry = "xy"; size = 0.3; };\nship = { radii_of_gyration = [0.6, 0.6, 0.6]; };\ngyro = { count = 1; positions = [0.0, 0.0, 0.5]; spin_rpm = 2000.0; controller = "damper"; spin_inertia = 0.2; mass = 10.0; gimbal_inertia = 0.5; transverse_inertia = 0.5; };\nenvironment = { depth = "inf"; };\nbem = { omega = [1.0, 2.0, 1.0]; headings = [0.0, 45.0, 90.0]; limits = true; };\n' > "$tmp/h.cfg"
$g bem "$tmp/h.cfg" --quiet -o "$tmp/h.h5" --wamit "$tmp/w" > /dev/null 2>"$tmp/err" || fail "bem: $(cat "$tmp/err")"
for e in 1 3 3fk 3sc hst out; do [ -s "$tmp/w.$e" ] || fail "no w.$e"; done
ls "$tmp" | grep -q tmp && fail "temporary files left: $(ls "$tmp")"

"$py" - "$tmp/h.h5" "$tmp/w" <<'PYEOF' || fail "WAMIT files against hydro.h5"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], 'r')
w = f['/simulation_parameters/w'][()]
beta = f['/simulation_parameters/wave_dir'][()]
rho, g = f['/simulation_parameters/rho'][()], f['/simulation_parameters/g'][()]
hc = '/gyroflume/dimensional/body1/hydro_coeffs/'  # the dimensional copy (/body1 is normalised as BEMIO)
A = f[hc + 'added_mass/all'][()]; B = f[hc + 'radiation_damping/all'][()]
Ainf = f[hc + 'added_mass/inf_freq'][()]; A0 = f['/gyroflume/body1/added_mass_zero'][()]
C = f[hc + 'linear_restoring_stiffness'][()]
def ex(p):
    return f[hc + 'excitation/' + p + 're'][()] + 1j * f[hc + 'excitation/' + p + 'im'][()]
X = {'3': ex(''), '3fk': ex('froude-krylov/'), '3sc': ex('scattering/')}
P = sys.argv[2]
def digits(ours, exact, what):  # seven significant digits: |printed - exact| <= 5e-7 |exact|
    ours, exact = np.asarray(ours, float), np.asarray(exact, float)
    bad = np.abs(ours - exact) > 5.01e-7 * np.abs(exact) + 1e-300
    assert not bad.any(), (what, ours[bad][:3], exact[bad][:3])
# .1: 4 columns for PER = -1 (w = 0) and 0 (w = inf), 5 otherwise; longest period first
t1 = np.loadtxt(P + '.1', usecols=range(4))
lim = t1[:72]; assert (lim[:36, 0] == -1).all() and (lim[36:, 0] == 0).all()
i, j = lim[:, 1].astype(int) - 1, lim[:, 2].astype(int) - 1
digits(rho * lim[:36, 3], A0[i[:36], j[:36]], 'A(0)')
digits(rho * lim[36:, 3], Ainf[i[36:], j[36:]], 'A(inf)')
rows = [l.split() for l in open(P + '.1')][72:]
assert all(len(r) == 5 for r in rows)
t = np.loadtxt([' '.join(r) for r in rows])
assert t.shape == (36 * len(w), 5)
k = np.array([int(np.argmin(abs(2 * np.pi / w - per))) for per in t[:, 0]])
assert (np.diff(t[:, 0]) <= 0).all(), 'periods from the longest'
digits(t[:, 0], 2 * np.pi / w[k], 'PER')
i, j = t[:, 1].astype(int) - 1, t[:, 2].astype(int) - 1
digits(rho * t[:, 3], A[i, j, k], 'A')
digits(rho * w[k] * t[:, 4], B[i, j, k], 'B')
# .3, .3fk, .3sc
for e, x in X.items():
    t = np.loadtxt(P + '.' + e, skiprows=0 if e == '3' else 1)
    assert t.shape == (6 * len(beta) * len(w), 7), (e, t.shape)
    k = np.array([int(np.argmin(abs(2 * np.pi / w - per))) for per in t[:, 0]])
    q = np.array([int(np.argmin(abs(beta - b))) for b in t[:, 1]])
    i = t[:, 2].astype(int) - 1
    digits(rho * g * t[:, 5], x[i, q, k].real, e + ' Re')
    digits(rho * g * t[:, 6], x[i, q, k].imag, e + ' Im')
    digits(rho * g * t[:, 3], abs(x[i, q, k]), e + ' |X|')
t = np.loadtxt(P + '.hst')
digits(rho * g * t[:, 2], C[t[:, 0].astype(int) - 1, t[:, 1].astype(int) - 1], 'C')

# the .out as readWAMIT.m reads it: lines without the blank ones, keyed by their wording
raw = [l.rstrip('\n') for l in open(P + '.out') if l.strip()]
after = lambda s: [float(v) for v in s[s.rindex(':') + 1:].split()]
T, Ao, Bo, ma, ph, theta, body, K = [], [], [], [], [], [], [], np.zeros((6, 6))
A0o, Ainfo = np.zeros((6, 6)), np.zeros((6, 6))
for n, l in enumerate(raw):
    if 'Input from Geometric Data File' in l and '.gdf' in l:
        body.append(l.replace('.', ' ').split()[-2])
    if 'Gravity:' in l:
        grav = float(l.split()[1]); assert l.split()[2:4] == ['Length', 'scale:'] and float(l.split()[4]) == 1.0
    if 'Water depth:' in l:
        depth = l.split()[2]
    if 'Hydrostatic and gravitational' in l:
        r3, r4, r5 = after(raw[n + 1]), after(raw[n + 2]), after(raw[n + 3])
        K[2, 2:5] = r3; K[2:5, 2] = r3; K[3, 3:6] = r4; K[3:5, 3] = r4[:2]; K[4, 4:6] = r5
    if 'Wave period' in l:
        m = 0 if 'Wave period = infinite' in l else 1 if 'Wave period = zero' in l else 2
        if m == 2:
            T.append(float(l[l.index('=') + 1:].split()[0])); Ao.append(np.zeros((6, 6))); Bo.append(np.zeros((6, 6)))
        i = n + 4
        while '*****' not in raw[i] and 'EXCITING FORCES AND MOMENTS' not in raw[i]:
            v = [float(s) for s in raw[i].split()]
            a, b = int(v[0]) - 1, int(v[1]) - 1
            if m == 0: A0o[a, b] = v[2]
            if m == 1: Ainfo[a, b] = v[2]
            if m == 2: Ao[-1][a, b] = v[2]; Bo[-1][a, b] = v[3]
            i += 1
    if 'DIFFRACTION EXCITING FORCES AND MOMENTS' in l:
        i = n + 1; th = []
        mf, pf = np.zeros((6, len(beta))), np.zeros((6, len(beta)))
        while i < len(raw) and 'Wave Heading' in raw[i]:
            th.append(after(raw[i])[0]); i += 2
            while i < len(raw) and '*****' not in raw[i] and 'Wave Heading' not in raw[i]:
                v = [float(s) for s in raw[i].split()]
                mf[int(v[0]) - 1, len(th) - 1] = v[1]; pf[int(v[0]) - 1, len(th) - 1] = np.deg2rad(v[2])
                i += 1
        theta = th; ma.append(mf); ph.append(pf)
assert body == ['w'], body
assert abs(grav - g) < 1e-5 and depth == 'infinite', (grav, depth)
assert np.allclose(theta, beta) and len(T) == len(w) and len(ma) == len(w)
wo = 2 * np.pi / np.array(T); k = [int(np.argmin(abs(w - x))) for x in wo]
digits(wo, w[k], 'w of the .out')
digits(rho * A0o, A0, '.out A(0)'); digits(rho * Ainfo, Ainf, '.out A(inf)')
for n, kk in enumerate(k):
    digits(rho * Ao[n], A[:, :, kk], '.out A'); digits(rho * w[kk] * Bo[n], B[:, :, kk], '.out B')
    digits(rho * g * ma[n], abs(X['3'][:, :, kk]), '.out |X|')
    d = np.angle(np.exp(1j * (ph[n] - np.angle(X['3'][:, :, kk]))))
    assert (abs(d) <= np.deg2rad(0.5) + 1e-9).all(), ('.out phase in whole degrees', d)
# the hydrostatics in G13.5: five digits
assert np.allclose(rho * g * K, np.where(K != 0, C, 0), rtol=5.01e-5, atol=1e-9 * abs(C).max())
# readWAMIT's .3sc/.3fk reading: the second line on, as many modes as non-zero |X|
ndof = round(np.count_nonzero(np.array(ma)) / len(w) / len(beta))
for e in ('3fk', '3sc'):
    lines = [l for l in open(P + '.' + e) if l.strip()]
    n = 0
    for kk in range(len(w)):
        for q in range(len(beta)):
            for _ in range(ndof):
                n += 1
                v = [float(s) for s in lines[n].split()]
                x = X[e][int(v[2]) - 1, q, k[kk]]
                assert abs(rho * g * (v[5] + 1j * v[6]) - x) <= 1e-6 * abs(x) + 1e-300, (e, kk, q, v)
PYEOF

# our reader: `sim` on the .out and on the hydro.h5 give the same statistics (to the seventh
# digit of the WAMIT files)
for hy in h.h5 w.out; do
  $g sim "$tmp/h.cfg" --set sim.hydro="\"$tmp/$hy\"" --set sim.duration=60 --set sim.transient=10 \
    --set sim.store_radiation=false -o "$tmp/r_$hy.h5" --json --quiet > "$tmp/s_$hy.json" 2>"$tmp/err" \
    || fail "sim on $hy: $(cat "$tmp/err")"
done
"$py" - "$tmp/s_h.h5.json" "$tmp/s_w.out.json" <<'PYEOF' || fail "sim on the WAMIT set differs from sim on hydro.h5"
import sys, json
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
for key in ('roll_mean_amplitude_deg', 'roll_rms_deg', 'precession_max_deg', 'gimbal_torque_rms'):
    assert a[key] > 0 and abs(a[key] - b[key]) <= 1e-4 * abs(a[key]), (key, a[key], b[key])
PYEOF

# bad input: a WAMIT set without its .3 is refused with the file named, exit non-zero
rm "$tmp/w.3"
$g sim "$tmp/h.cfg" --set sim.hydro="\"$tmp/w.out\"" --set sim.duration=5 -o "$tmp/r_bad.h5" --quiet \
  > /dev/null 2>"$tmp/err" && fail "sim accepted a WAMIT set without .3"
grep -q "w.3" "$tmp/err" || fail "the error does not name w.3: $(cat "$tmp/err")"
[ -e "$tmp/r_bad.h5" ] && fail "a run.h5 was written for a refused sim"
echo "cli_wamit: ok"
