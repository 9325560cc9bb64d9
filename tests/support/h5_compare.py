"""Largest relative difference between the numeric datasets two hydro.h5 files share.

    python3 h5_compare.py A.h5 B.h5 [TOL]

Every float or complex dataset of A is compared with B's (same path): max |a - b| / max |a| per
dataset (absolute when max |a| < 1e-12: such a dataset is round-off itself, e.g. the passivity
margin of an exactly passive fit). The timings (/gyroflume/timing*) are left out: they are
the wall times of the two runs; so are the phases (/phase), the angles of complex numbers that
may be round-off alone; their real and imaginary parts are compared. NaN must stand at the same
places (e.g. a mass matrix not given). Prints the worst dataset and the figure; exit 1 if a dataset is
missing in B, has another shape, or differs by more than TOL (default 1e-9)."""
import sys

import h5py
import numpy as np


def main():
    a_path, b_path = sys.argv[1], sys.argv[2]
    tol = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-9
    worst, where, bad, count = 0.0, "", [], 0
    with h5py.File(a_path, "r") as fa, h5py.File(b_path, "r") as fb:
        def visit(name, obj):
            nonlocal worst, where, count
            if not isinstance(obj, h5py.Dataset) or "timing" in name or name.endswith("/phase"):
                return
            a = obj[()]
            if not isinstance(a, np.ndarray) or a.dtype.kind not in "fc":
                return
            if name not in fb:
                bad.append(f"{name}: missing in {b_path}")
                return
            b = fb[name][()]
            if b.shape != a.shape:
                bad.append(f"{name}: shape {a.shape} against {b.shape}")
                return
            count += 1
            same_nan = np.isnan(a) == np.isnan(b)
            if not np.all(same_nan):
                bad.append(f"{name}: NaN in one file only")
                return
            a, b = np.nan_to_num(a), np.nan_to_num(b)
            scale = float(np.max(np.abs(a))) if a.size else 0.0
            d = float(np.max(np.abs(a - b))) if a.size else 0.0
            r = d / scale if scale > 1e-12 else d  # (all round-off: absolute)
            if not np.isfinite(r):
                bad.append(f"{name}: not finite")
            elif r > worst:
                worst, where = r, name
        fa.visititems(visit)
    print(f"max relative difference {worst:.3e} ({where}) over {count} datasets")
    if worst > tol:
        bad.append(f"{where}: {worst:.3e} > {tol:g}")
    for b in bad:
        print("FAIL:", b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
