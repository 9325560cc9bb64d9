#!/bin/sh
# The diffracted and radiated waves in the free-surface frames of `gyroflume sim` (run.h5
# /field/elevation, solver/setup/field_frames.h), on a box (4 x 2 x 1 m, 0.5 m panels) in 10 m
# of water, table 0.2 .. 6 rad/s by 0.1:
#  1. TD = FD: in a regular wave of 0.1 m amplitude at one of the table's frequencies (3 rad/s)
#     and headings (45 deg), heave free, the steady frame elevation (its first harmonic fitted
#     over the last two periods) at the 60 water points of a 9 x 7 grid around the box equals the
#     frequency-domain total a (I + D + i w RAO_3 R_3) of `gyroflume field` on the same grid, RAO_3
#     the FD heave response of the hydro.h5's matrices, within 1 % of the amplitude a; the
#     points under the hull are NaN in both; the check fails without the diffracted (74 % of a)
#     or the radiated (9 % of a) part;
#  2. causality: the free roll decay from 5 deg with no waves radiates an outgoing ring along
#     +y: the frame at t = 0 is zero, the envelope's peak arrives later at each farther point,
#     and before rho / (10 m/s) (the fastest group velocity of the table's waves in 10 m of water
#     is 9.9 m/s) a point 12 m or more away holds less than 3 % of its peak;
#  3. a 1000 x 1000 grid is refused (exit 5) with the sizes it would need.
set -u
g=${1:-build/gyroflume}
fail() { echo "FAIL: $*"; exit 1; }
py=$(sh "$(dirname "$0")/support/find_h5py.sh") || fail "no python3 with h5py and numpy (Debian: apt-get install python3-h5py python3-numpy)"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
common='environment = { rho = 1025.0; g = 9.81; depth = 10.0; };
ship = { gm_t = 0.8; radii_of_gyration = [0.8, 1.2, 1.2]; };
mesh = { source = "box"; length = 4.0; breadth = 2.0; draft = 1.0; size = 0.5; symmetry = "xy"; };
bem = { omega = [0.2, 6.0, 0.1]; headings = [0.0, 45.0]; limits = true; };'
cat > "$tmp/wave.cfg" <<CFG
$common
waves = { spectrum = "regular"; hs = 0.2; period = 2.0943951023931953; heading = 45.0; };
sim = { duration = 60.0; dt = 0.01; ramp = 10.0; modes = [3]; memory = 30.0; field_every = 0.2617993877991494;
        field_grid = [-8.0, 8.0, 9.0, -6.0, 6.0, 7.0]; };
CFG
cat > "$tmp/decay.cfg" <<CFG
$common
waves = { spectrum = "regular"; hs = 0.0; period = 2.0943951023931953; heading = 45.0; };
sim = { duration = 40.0; dt = 0.01; ramp = 0.0; modes = [4]; memory = 30.0; initial_roll = 5.0; field_every = 0.25;
        field_grid = [0.0, 0.0, 1.0, 4.0, 28.0, 7.0]; };
CFG
$g sim "$tmp/wave.cfg" -o "$tmp/run.h5" --cache "$tmp/cache" --quiet || fail "sim of the box in a regular wave"
hydro=$(ls "$tmp/cache"/hydro-*.h5)
$g field "$hydro" --grid -8,8,9,-6,6,7 --no-velocity --direct -o "$tmp/field.h5" --quiet || fail "gyroflume field"
"$py" - "$tmp/run.h5" "$tmp/field.h5" "$hydro" <<'PYEOF' || fail "TD frame elevation against the FD total"
import sys
import h5py, numpy as np
r, fd, hy = (h5py.File(p, 'r') for p in sys.argv[1:4])
w0, beta, a = 3.0, 45.0, 0.1
ws = fd['w'][()]; f = int(np.argmin(abs(ws - w0))); assert abs(ws[f] - w0) < 1e-9
hb = int(np.argmin(abs(fd['wave_dir'][()] - beta))); assert abs(fd['wave_dir'][hb] - beta) < 1e-9
c = lambda g: g['re'][()] + 1j * g['im'][()]
I = c(fd['incident/elevation'])[f, hb].ravel()
D = c(fd['diffraction/elevation'])[f, hb].ravel()
R = c(fd['radiation/elevation'])[f].reshape(6, -1)
d = 'gyroflume/dimensional/body1/hydro_coeffs/'
M = hy['gyroflume/body1/mass_matrix'][()][2, 2]
A = hy[d + 'added_mass/all'][()][2, 2, f]
B = hy[d + 'radiation_damping/all'][()][2, 2, f] + hy['gyroflume/body1/external_damping'][()][2, 2]
C = hy[d + 'linear_restoring_stiffness'][()][2, 2]
X = c(hy[d + 'excitation'])[2, hb, f]
rao = X / (-w0**2 * (M + A) + 1j * w0 * B + C)
rad = 1j * w0 * rao * R[2]
Z = I + D + rad
tf = r['field/time'][()]; e = r['field/elevation'][()].reshape(len(tf), -1)
sel = tf > tf[-1] - 2 * (2 * np.pi / w0) - 1e-9
G = np.stack([np.cos(w0 * tf[sel]), -np.sin(w0 * tf[sel])], 1)
cf = np.linalg.lstsq(G, e[sel], rcond=None)[0]
Ztd = cf[0] + 1j * cf[1]
ok = np.isfinite(Z)
assert ok.sum() == 60, ok.sum()
assert np.array_equal(np.isfinite(e).all(axis=0), ok) and np.isnan(e[:, ~ok]).all(), 'NaN points differ from field.h5'
err = abs(Ztd[ok] - a * Z[ok]).max() / a
no_rad = abs(Ztd[ok] - a * (Z - rad)[ok]).max() / a
no_dif = abs(Ztd[ok] - a * (Z - D)[ok]).max() / a
print('TD - FD total elevation: max %.4g of a (without the radiated part %.3g, without the diffracted %.3g)' %
      (err, no_rad, no_dif))
assert err < 0.01, err
assert no_rad > 0.05 and no_dif > 0.5, (no_rad, no_dif)
PYEOF
$g sim "$tmp/decay.cfg" -o "$tmp/decay.h5" --cache "$tmp/cache" --quiet || fail "roll decay of the box"
"$py" - "$tmp/decay.h5" <<'PYEOF' || fail "the radiated ring of the roll decay is not causal"
import sys
import h5py, numpy as np
r = h5py.File(sys.argv[1], 'r')
e = r['field/elevation'][()][:, :, 0]; t = r['field/time'][()]; y = r['field/y'][()]
assert np.isfinite(e).all() and (e[0] == 0).all(), e[0]
peak = abs(e).max(axis=0); tpeak = t[abs(e).argmax(axis=0)]
early = np.array([abs(e[t < yy / 10.0, j]).max() for j, yy in enumerate(y)]) / peak
np.set_printoptions(precision=4)
print('ring: peak (m)', peak, 'at t (s)', tpeak, 'before rho / 10 m/s, of the peak', early)
assert peak.min() > 1e-3, peak
assert (np.diff(tpeak) > 0).all(), tpeak
assert (early[y >= 12.0] < 0.03).all(), early
PYEOF
# 3. a grid whose transfer functions and kernels do not fit is refused before the fields, naming the sizes
$g sim "$tmp/wave.cfg" -o "$tmp/big.h5" --cache "$tmp/cache" --quiet --set sim.duration=2 \
  --set 'sim.field_grid=[-100.0, 100.0, 1000.0, -50.0, 50.0, 1000.0]' 2> "$tmp/big.err"
rc=$?
[ $rc -eq 5 ] || fail "a 1000 x 1000 field grid: exit $rc, expected 5 (out of memory)"
grep -q "field frames: .* need .* GB" "$tmp/big.err" || { cat "$tmp/big.err"; fail "the refusal does not name the sizes"; }
[ ! -e "$tmp/big.h5" ] || fail "a refused run left big.h5"
echo "PASS: cli_td_field_frames"
