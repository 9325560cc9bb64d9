#!/bin/sh
# Run every benchmark program in BUILD/tests (bench_*), then the iterative path on the tug's
# finest mesh. Benchmarks print figures and ratios against their targets; they never fail the
# build on timing.
build=${1:-build}
for b in "$build"/tests/bench_*; do
  [ -x "$b" ] || continue
  echo "== $(basename "$b")"
  "$b" || echo "(benchmark $(basename "$b") exited with $?)"
done

# The real-time factor on the tug's own hydro.h5 (case (d) of bench_td), the one
# `gyroflume run` uses (from the cache, computed there first if missing: about 1-3 min).
echo "== bench_td (d): the default tug's hydro.h5"
dir=$(mktemp -d)
hydro=$("$build"/gyroflume run cases/tug.cfg --gyro-on-only -o "$dir/run.h5" 2>&1 >/dev/null |
  sed -n 's/^gyroflume run: .*(cache \(.*\))$/\1/p' | tail -n 1)
if [ -n "$hydro" ] && [ -r "$hydro" ]; then
  # three runs: the first after a fresh allocation can pay the kernel's huge-page compaction
  for k in 1 2 3; do
    cp "$hydro" "$dir/hydro.h5" && OMP_NUM_THREADS=1 "$build"/tests/bench_td --only d --hydro "$dir/hydro.h5" | tail -n 1
  done
else
  echo "  (no tug hydro.h5: gyroflume run cases/tug.cfg failed)"
fi
rm -rf "$dir"

# The largest tug mesh by the iterative path. The default tug (port half, hub only) at
# 0.145 m panels has about 20,500 unknowns per symmetry block; target under 10 min per frequency
# on 2 cores within 16 GiB. Needs about 14 GiB; the memory plan refuses the run, with a message,
# where that is not available.
echo "== tug, 0.145 m panels, GMRES (target: 20,000 unknowns per block, < 10 min on 2 cores, 16 GiB)"
dir=$(mktemp -d)
"$build"/gyroflume bem cases/tug.cfg --size 0.145 --periods 6 --headings 90 --set bem.limits=false \
  --solver gmres --quiet --json -o "$dir/hydro.h5" >"$dir/summary.json" 2>"$dir/stderr" &&
  /usr/bin/python3 - "$dir/summary.json" <<'PY' || cat "$dir/stderr"
import json, sys
s = json.load(open(sys.argv[1]))
cpu = s["assembly_cpu_s"] + s["rankine_cpu_s"] + s["solve_cpu_s"]
print("  %d unknowns x %d blocks, %s (%d iterations), %d threads" % (s["unknowns"], s["blocks"], s["solver"], s["gmres_iterations"], s["threads"]))
print("  per frequency: assembly %.0f s CPU, solve %.0f s CPU; %.1f min per core, wall %.1f min (target < 10 min on 2 cores)" % (s["assembly_cpu_s"] + s["rankine_cpu_s"], s["solve_cpu_s"], cpu / s["threads"] / 60, s["time_per_frequency_s"] / 60))
print("  memory planned %.2f GiB, peak %.2f GiB (target 16 GiB)" % (s["memory_planned_bytes"] / 2**30, s["peak_memory_bytes"] / 2**30))
PY
rm -rf "$dir"
