#!/bin/sh
# The hull in the free-surface frames of `gyroflume sim` (run.h5 /field/hull, run.xmf):
#  1. on a box in a regular wave at one of the table's frequencies and headings, surge and heave
#     free: the panel pressure (incident + diffracted + radiated + hydrostatic change) integrated
#     over the wetted panels, -sum p n_i a with the generalised normals (n, r x n), equals at
#     every frame the excitation plus the radiation force the time domain applied in all six
#     modes plus, in heave, the restoring force (1e-12 of the largest force: round-off of the
#     integration and of the radiated part's 6 x 6 solve), the radiation force is at least 1e-3
#     of the largest force in surge and heave (without the radiated pressure the check fails by
#     nine orders), and the pose is the recorded displacement;
#  2. run.xmf read by ParaView's own XDMF reader (pvbatch, paraview.simple.XDMFReader): its time
#     steps are /field/time, and at three of them the free surface has the grid's points and the
#     frame's elevation, the hull its panels as cells on the vertices moved by the frame's pose
#     and the frame's pressure as a cell array;
#  3. gyroflume plot --what field (the snapshot, its table and the animation's frames).
# pvbatch comes with Debian's paraview (.ci/packages.txt), ParaView's Python modules from
# .ci/install-paraview-python.sh (both run by `make`); without pvbatch the ParaView part says so
# and is skipped.
set -u
g=${1:-build/gyroflume}
fail() { echo "FAIL: $*"; exit 1; }
py=$(sh "$(dirname "$0")/support/find_h5py.sh") || fail "no python3 with h5py and numpy (Debian: apt-get install python3-h5py python3-numpy)"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
cat > "$tmp/box.cfg" <<'EOF'
environment = { rho = 1025.0; g = 9.81; depth = "inf"; };
ship = { gm_t = 0.8; radii_of_gyration = [0.8, 1.2, 1.2]; };
mesh = { source = "box"; length = 4.0; breadth = 2.0; draft = 1.0; size = 0.5; symmetry = "xy"; };
bem = { omega = [1.0, 4.0, 0.5]; headings = [0.0, 45.0]; limits = true; };
waves = { spectrum = "regular"; hs = 0.2; period = 2.0943951023931953; heading = 45.0; };
sim = { duration = 20.0; dt = 0.01; ramp = 5.0; modes = [1, 3]; field_every = 0.5;
        field_grid = [-10.0, 10.0, 21.0, -5.0, 5.0, 11.0]; };
EOF
$g sim "$tmp/box.cfg" -o "$tmp/run.h5" --cache "$tmp/cache" --quiet || fail "sim of the box"
[ -s "$tmp/run.xmf" ] || fail "no run.xmf"
"$py" - "$tmp/run.h5" <<'PYEOF' || fail "hull pressure against the applied forces"
import sys
import h5py, numpy as np
f = h5py.File(sys.argv[1], 'r')
h = f['field/hull']
c, n, a = h['centroids'][()], h['normals'][()], h['areas'][()]
p, pose = h['pressure'][()], h['pose'][()]
ref = np.array([h.attrs['reference_point_' + k] for k in 'xyz'])
gn = np.hstack([n, np.cross(c - ref, n)])
F = -(p * a) @ gn
t, tf = f['time'][()], f['field/time'][()]
assert p.shape == (len(tf), len(a)) and pose.shape == (len(tf), 6), (p.shape, pose.shape)
idx = np.searchsorted(t, tf - 1e-9)
assert np.allclose(t[idx], tf, atol=1e-9), 'the frames are not at recorded times'
assert np.array_equal(pose, f['body1/motions'][()][idx]), 'pose is not the recorded displacement'
rad = f['forces/radiation'][()][idx]
applied = f['forces/excitation'][()][idx] + rad
applied[:, 2] += f['forces/restoring'][()][idx, 2]
scale = np.abs(applied).max()
err = np.abs(F - applied).max(axis=0)
print('hull pressure integral - (excitation + radiation + restoring) applied, per mode, relative:', err / scale)
print('radiation force, per mode, relative:', np.abs(rad).max(axis=0) / scale)
assert scale > 100.0, 'no force to compare'
assert (np.abs(rad[:, [0, 2]]).max(axis=0) >= 1e-3 * scale).all(), 'no radiation force to check in surge and heave'
assert (err <= 1e-12 * scale).all(), err / scale
assert np.abs(pose[:, 2]).max() > 1e-3, 'the box does not heave'
assert np.abs(pose[:, 0]).max() > 1e-3, 'the box does not surge'
PYEOF
# 1b. the radiated pressure's distribution: in the steady state at the wave's frequency w0 (a
#     table frequency) the frames' pressure minus the wave and hydrostatic parts, one harmonic
#     fitted over the last three periods, against the exact linear radiated pressure at w0,
#     Re(-i w0 rho sum_m phi_m(w0) V_m e^{i w0 t}), V the recorded velocity's harmonic: the L2
#     misfit over the panels is printed and must be below 0.35 (the per-panel memory and
#     infinite-frequency shapes give 0.25 on this table; without the per-panel memory, the
#     whole force on the shapes m_inf, 0.48; on the shapes -rho Re phi(w_N), 0.6)
"$py" - "$tmp/run.h5" "$tmp/cache"/hydro-*.h5 <<'PYEOF' || fail "radiated panel pressure against the linear one at the wave's frequency"
import sys
import h5py, numpy as np
f, hy = h5py.File(sys.argv[1], 'r'), h5py.File(sys.argv[2], 'r')
h = f['field/hull']
c, n, a, p, pose = h['centroids'][()], h['normals'][()], h['areas'][()], h['pressure'][()], h['pose'][()]
ref = np.array([h.attrs['reference_point_' + k] for k in 'xyz'])
gn = np.hstack([n, np.cross(c - ref, n)])
wet = hy['gyroflume/mesh/part'][()] != 6  # GF_PART_LID
assert np.array_equal(hy['gyroflume/mesh/centroids'][()][wet], c)
w = hy['simulation_parameters/w'][()]
rho, g, amp, beta = 1025.0, 9.81, 0.1, np.pi / 4
w0 = 2 * np.pi / 2.0943951023931953
k0 = int(np.argmin(np.abs(w - w0)))
assert abs(w[k0] - w0) < 1e-9
phi = hy['gyroflume/solution/radiation_potential'][()][k0][:, wet]
phid = hy['gyroflume/solution/diffraction_potential'][()][k0, 1, wet]
def harmonic(t, y):  # Y of Re(Y e^{i w0 t}) + c0 + c1 t, least squares over the last three periods
    s = t >= t[-1] - 3 * 2 * np.pi / w0
    B = np.column_stack([np.cos(w0 * t[s]), np.sin(w0 * t[s]), np.ones(s.sum()), t[s]])
    cf = np.linalg.lstsq(B, y[s], rcond=None)[0]
    return cf[0] - 1j * cf[1]
t, tf = f['time'][()], f['field/time'][()]
V = np.array([harmonic(t, col) for col in f['body1/velocities'][()].T])
k = w0 * w0 / g
pw = amp * (rho * g * np.exp(k * c[:, 2]) * np.exp(-1j * k * (c[:, 0] * np.cos(beta) + c[:, 1] * np.sin(beta)))
            - 1j * w0 * rho * phid)
fe = np.array([harmonic(t, col) for col in f['forces/excitation'][()].T])
assert np.abs(-(pw * a) @ gn - fe).max() <= 1e-9 * np.abs(fe).max(), 'the wave part is not the applied excitation'
phs = -rho * g * (pose[:, 2:3] + pose[:, 3:4] * (c[:, 1] - ref[1]) - pose[:, 4:5] * (c[:, 0] - ref[0]))
pr = np.array([harmonic(tf, col) for col in (p - phs).T]) - pw
px = (-1j * w0 * rho * phi.T) @ V
mis = np.linalg.norm(pr - px) / np.linalg.norm(px)
print('radiated panel pressure at %.3f rad/s against the linear one: L2 misfit %.3g, largest panel %.3g' %
      (w0, mis, np.abs(pr - px).max() / np.abs(px).max()))
assert mis < 0.35, mis
PYEOF
# 3. gyroflume plot --what field: the snapshot at --frame with its table, and the animation
$g plot "$tmp/run.h5" --what field --frame 10 --animate -o "$tmp/fig" --quiet || fail "plot --what field --animate"
[ -s "$tmp/fig/field.png" ] && [ -s "$tmp/fig/field.csv" ] || fail "field.png, field.csv not written"
[ "$(ls "$tmp/fig" | grep -c '^field_[0-9]*\.png$')" -eq 41 ] || fail "expected 41 frames field_NNNN.png"
"$py" - "$tmp/run.h5" "$tmp/fig/field.csv" <<'PYEOF' || fail "field.csv is not the frame at t = 10 s"
import sys
import h5py, numpy as np
f = h5py.File(sys.argv[1], 'r')
k = int(np.argmin(np.abs(f['field/time'][()] - 10.0)))
tab = np.genfromtxt(sys.argv[2], delimiter=',', names=True)
x, y = np.meshgrid(f['field/x'][()], f['field/y'][()])
assert np.array_equal(tab['x_m'], x.ravel()) and np.array_equal(tab['y_m'], y.ravel())
assert np.array_equal(tab['elevation_m'], f['field/elevation'][k].ravel(), equal_nan=True)
PYEOF
$g plot "$tmp/run.h5" --animate -o "$tmp/fig" 2>/dev/null; [ $? -eq 2 ] || fail "--animate without --what field is not a usage error"
$g plot "$tmp/cache"/hydro-*.h5 --what field -o "$tmp/fig" 2>/dev/null; [ $? -eq 1 ] || fail "--what field of a hydro.h5 is not bad input"
if ! command -v pvbatch >/dev/null 2>&1; then
  echo "SKIP: the ParaView check of run.xmf: no pvbatch (Debian: apt-get install paraview; make installs it)"
  exit 0
fi
site=${GF_PARAVIEW_PYTHON:-/opt/gyroflume/paraview-python}/usr/lib/python3/dist-packages
[ -d "$site/paraview" ] && export PYTHONPATH="$site${PYTHONPATH:+:$PYTHONPATH}"
cat > "$tmp/pv.py" <<'PYEOF'
import sys
import h5py, numpy as np
from paraview.simple import XDMFReader, UpdatePipeline
from paraview import servermanager
from vtkmodules.util.numpy_support import vtk_to_numpy
xmf, h5 = sys.argv[1], sys.argv[2]
f = h5py.File(h5, 'r')
tf, elev = f['field/time'][()], f['field/elevation'][()]
nx, ny = len(f['field/x']), len(f['field/y'])
pts, pres, panels = f['field/hull/points'][()], f['field/hull/pressure'][()], f['field/hull/panels'][()]
r = XDMFReader(FileNames=[xmf])
r.UpdatePipelineInformation()
ts = np.array(r.TimestepValues)
assert len(ts) == len(tf) and np.allclose(ts, tf), (ts, tf)
for k in (1, len(tf) // 2, len(tf) - 1):
    UpdatePipeline(time=tf[k], proxy=r)
    d = servermanager.Fetch(r)
    blocks = {d.GetMetaData(b).Get(d.NAME()).split('[')[0]: d.GetBlock(b) for b in range(d.GetNumberOfBlocks())}
    assert set(blocks) == {'free_surface', 'hull'}, blocks.keys()
    fs, hull = blocks['free_surface'], blocks['hull']
    assert fs.GetNumberOfPoints() == nx * ny, fs.GetNumberOfPoints()
    e = vtk_to_numpy(fs.GetPointData().GetArray('elevation'))
    assert np.array_equal(e, elev[k].ravel(), equal_nan=True), 'elevation of frame %d' % k
    x0 = np.array([fs.GetPoint(i) for i in (0, nx - 1, nx * ny - 1)])
    assert np.allclose(x0[:, :2], [[f['field/x'][0], f['field/y'][0]], [f['field/x'][-1], f['field/y'][0]],
                                   [f['field/x'][-1], f['field/y'][-1]]]), x0
    assert hull.GetNumberOfCells() == len(panels), hull.GetNumberOfCells()
    hp = vtk_to_numpy(hull.GetPoints().GetData())
    assert np.array_equal(hp, pts[k]), 'hull points of frame %d' % k
    ids = vtk_to_numpy(hull.GetCells().GetConnectivityArray()).reshape(-1, 4)
    assert np.array_equal(ids, panels), 'hull panels'
    pc = vtk_to_numpy(hull.GetCellData().GetArray('pressure'))
    assert np.array_equal(pc, pres[k]), 'pressure of frame %d' % k
print('run.xmf read by ParaView %s: %d time steps, free surface and hull checked' %
      (servermanager.vtkSMProxyManager.GetParaViewSourceVersion(), len(ts)))
PYEOF
pvbatch "$tmp/pv.py" "$tmp/run.xmf" "$tmp/run.h5" > "$tmp/pv.out" 2>&1 || { cat "$tmp/pv.out"; fail "ParaView's reading of run.xmf (ParaView's Python modules: sh .ci/install-paraview-python.sh)"; }
grep "read by ParaView" "$tmp/pv.out" || { cat "$tmp/pv.out"; fail "pvbatch did not finish the check"; }
exit 0
