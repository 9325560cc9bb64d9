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

# The real-time factor of a 3 h run at the case defaults on the tug's own hydro.h5 (case (d)
# of bench_td: the integration, then the writing of its run.h5), the one
# `gyroflume run` uses (from the cache, computed there first if missing: about 1-3 min).
echo "== bench_td (d): the default tug's hydro.h5"
dir=$(mktemp -d)
hydro=$("$build"/gyroflume run cases/tug.cfg --gyro-on-only -o "$dir/run.h5" 2>&1 >/dev/null |
  sed -n 's/^gyroflume run: .*(cache \(.*\))$/\1/p' | tail -n 1)
if [ -n "$hydro" ] && [ -r "$hydro" ]; then
  # three runs: the first after a fresh allocation can pay the kernel's huge-page compaction
  for k in 1 2 3; do
    cp "$hydro" "$dir/hydro.h5" && OMP_NUM_THREADS=1 "$build"/tests/bench_td --only d --hydro "$dir/hydro.h5" --duration 10800 | tail -n 2
  done
else
  echo "  (no tug hydro.h5: gyroflume run cases/tug.cfg failed)"
fi
rm -rf "$dir"

# The free-surface frames of sim.field_every (incident + diffracted + radiated elevation on the
# grid, with the frequency-domain fields of the grid x table computed at set-up; the hull's pose
# and panel pressure) on the same hydro.h5: a 600 s run with frames every 0.5 s on a 201 x 101 grid
# against the same run without frames (target: at most 2x the run's wall time).
echo "== sim: 600 s with sim.field_every = 0.5 on a 201 x 101 grid (target: at most 2x the run without frames)"
if [ -n "$hydro" ] && [ -r "$hydro" ]; then
  dir=$(mktemp -d)
  s0=$(date +%s.%N)
  "$build"/gyroflume sim cases/tug.cfg --set sim.hydro="\"$hydro\"" --set sim.duration=600 -o "$dir/plain.h5" --quiet
  s1=$(date +%s.%N)
  "$build"/gyroflume sim cases/tug.cfg --set sim.hydro="\"$hydro\"" --set sim.duration=600 --set sim.field_every=0.5 \
    --set 'sim.field_grid=[-100.0, 100.0, 201.0, -50.0, 50.0, 101.0]' -o "$dir/field.h5" --quiet
  s2=$(date +%s.%N)
  awk -v a="$s0" -v b="$s1" -v c="$s2" 'BEGIN { printf "  without frames %.2f s, with frames %.2f s: ratio %.2f\n", b - a, c - b, (c - b) / (b - a) }'
  ls -l "$dir/field.h5" | awk '{ printf "  run.h5 with frames: %.0f MB\n", $5 / 1e6 }'
  rm -rf "$dir"
else
  echo "  (no tug hydro.h5)"
fi

# gyroflume operability on the same hydro.h5: 10 Hs x 10 Tp x 3 headings x 3 gyro sizes (900
# gyro-on and 300 gyro-off runs of 600 s; target under 15 min on 2 cores). The diagram is a
# uniform 10 x 10 grid made here for the timing (not a sea area's statistics).
echo "== operability: 10 Hs x 10 Tp x 3 headings x 3 gyro sizes, 600 s runs (target < 15 min on 2 cores)"
if [ -n "$hydro" ] && [ -r "$hydro" ]; then
  dir=$(mktemp -d)
  awk 'BEGIN { print "# timing grid, uniform probabilities"; print "hs_m,tp_s,probability";
               for (i = 0; i < 10; i++) for (k = 0; k < 10; k++) printf "%g,%g,0.01\n", 0.5 + 0.5 * i, 3 + 0.7 * k }' > "$dir/grid.csv"
  t0=$(date +%s)
  if OMP_NUM_THREADS=2 "$build"/gyroflume operability cases/tug.cfg --scatter "$dir/grid.csv" --headings 90,60,30 \
       --sweep gyro.spin_inertia=640,1275,1900 --set sim.hydro="\"$hydro\"" --threads 2 --quiet -o "$dir/op" --json \
       > "$dir/op.json"; then
    t1=$(date +%s)
    /usr/bin/python3 - "$dir/op.json" "$((t1 - t0))" <<'PY'
import json, sys
o = json.load(open(sys.argv[1])); wall = float(sys.argv[2])
print("  %d runs of %g s in %.0f s wall (%.2f s per run on 2 threads); target 900 s: ratio %.2f" % (o["runs"], o["duration_s"], wall, wall / o["runs"], wall / 900.0))
for v in o["variants"]:
    print("  %s: operability on %s (off %s)" % (v["overrides"], ["%.3f" % x for x in v["operability_gyro_on"]], ["%.3f" % x for x in o["operability_gyro_off"]]))
PY
  else
    echo "  (gyroflume operability failed)"
  fi
  rm -rf "$dir"
else
  echo "  (no tug hydro.h5)"
fi

# gyroflume field on the same hydro.h5: the whole table (11 frequencies x 7 headings + 6 modes)
# on a 41 x 21 grid of the flume (5 m spacing), extrapolated per point to the default 201 x 101
# grid at 1 m (target under 60 s per frequency on 2 cores; the per-frequency set-up, the Green
# function and the far points' multipole coefficients, is paid once per frequency whatever the
# grid, so the extrapolation is an upper bound). bench_field above splits the cost per point of
# the panel sum and of the expansion on the 2 m mesh.
echo "== field: default tug table on a 41 x 21 grid, extrapolated to 201 x 101 (target < 60 s per frequency on 2 cores)"
if [ -n "$hydro" ] && [ -r "$hydro" ]; then
  dir=$(mktemp -d)
  if OMP_NUM_THREADS=2 "$build"/gyroflume field "$hydro" --grid -100,100,41,-50,50,21 --json -o "$dir/field.h5" \
       > "$dir/field.json"; then
    /usr/bin/python3 - "$dir/field.json" <<'PY'
import json, sys
o = json.load(open(sys.argv[1]))
per = o["seconds"] / o["points"]
full = per * 201 * 101
print("  %d points (%d in the water), %d frequencies, %d headings, %d panels: %.1f s wall, %.3f s per point" % (o["points"], o["points_water"], o["frequencies"], o["headings"], o["panels"], o["seconds"], per))
print("  201 x 101 grid extrapolated: %.0f s, %.1f s per frequency; target 60 s per frequency: ratio %.2f" % (full, full / o["frequencies"], full / o["frequencies"] / 60.0))
PY
  else
    echo "  (gyroflume field failed)"
  fi
  rm -rf "$dir"
else
  echo "  (no tug hydro.h5)"
fi

# The largest tug mesh by the iterative path. The default tug (port half, hub only) at
# 0.145 m panels has about 20,500 unknowns per symmetry block; target under 10 min per frequency
# on 2 cores within 16 GiB. Needs about 14 GiB; the memory plan refuses the run, with a message,
# where that is not available.
echo "== tug, 0.145 m panels, GMRES (target: 20,000 unknowns per block, < 10 min on 2 cores, 16 GiB)"
dir=$(mktemp -d)
"$build"/gyroflume bem cases/tug.cfg --size 0.145 --periods 6 --headings 90 --set bem.limits=false --set tug.panels_across_size=0 \
  --solver gmres --quiet --json -o "$dir/hydro.h5" >"$dir/summary.json" 2>"$dir/stderr" &&
  /usr/bin/python3 - "$dir/summary.json" <<'PY' || cat "$dir/stderr"
import json, sys
s = json.load(open(sys.argv[1]))
cpu = s["assembly_cpu_s"] + s["setup_cpu_s"] + s["rankine_cpu_s"] + s["solve_cpu_s"]
print("  %d unknowns x %d blocks, %s (%d iterations), %d threads" % (s["unknowns"], s["blocks"], s["solver"], s["gmres_iterations"], s["threads"]))
print("  per frequency: assembly %.0f s CPU, solve %.0f s CPU; %.1f min per core, wall %.1f min (target < 10 min on 2 cores)" % (s["assembly_cpu_s"] + s["setup_cpu_s"] + s["rankine_cpu_s"], s["solve_cpu_s"], cpu / s["threads"] / 60, s["time_per_frequency_s"] / 60))
print("  memory planned %.2f GiB, peak %.2f GiB (target 16 GiB)" % (s["memory_planned_bytes"] / 2**30, s["peak_memory_bytes"] / 2**30))
PY
rm -rf "$dir"

# The BEM across 2 MPI ranks against the serial run on the same matrix and cores.
echo "== bem on 2 MPI ranks against serial (tests/bench_mpi.sh)"
sh tests/bench_mpi.sh "$build"

# Whole-model convergence of the default tug: 5 panel sizes from 2 to 0.35 m (ratio about 1.55)
# at the default frequency table, each a `gyroflume run` in the case's sea through the batch
# (target under 30 min on 2 cores). Prints the wall time, the finest level's share of it and
# the time-domain figures' orders, limits and GCIs.
echo "== converge --what run: default tug, sizes 2,1.3,0.85,0.55,0.35 m (target < 30 min on 2 cores)"
dir=$(mktemp -d)
t0=$(date +%s)
if OMP_NUM_THREADS=2 "$build"/gyroflume converge cases/tug.cfg --what run --sizes 2,1.3,0.85,0.55,0.35 -o "$dir/c" \
     --json --quiet > "$dir/c.json"; then
  t1=$(date +%s)
  /usr/bin/python3 - "$dir/c.json" "$dir/c/batch/batch.jsonl" "$((t1 - t0))" <<'PY'
import json, sys
c = json.load(open(sys.argv[1])); lines = [json.loads(l) for l in open(sys.argv[2])]; wall = float(sys.argv[3])
members = sum(l["wall_s"] for l in lines); finest = max(lines, key=lambda l: l["member"])
print("  %.0f s wall (target 1800 s: ratio %.2f); the finest size's run %.0f s, %.0f %% of the members' %.0f s"
      % (wall, wall / 1800.0, finest["wall_s"], 100 * finest["wall_s"] / members, members))
print("  panels per size: %s" % [int(v) for v in c["quantities"][0]["values"]])
f = lambda spec, x: spec % x if isinstance(x, (int, float)) else "n/a"
for q in c["quantities"]:
    if q["name"] in ("roll_mean_off", "roll_mean_on", "anti_roll_rate"):
        gci = 100 * q["gci_fine"] if isinstance(q["gci_fine"], (int, float)) else None
        print("  %-15s %s  order %s  limit %s  GCI %s %%  (%s)" % (q["name"], [f("%.4g", v) for v in q["values"]],
              f("%.2f", q["order"]), f("%.4g", q["extrapolated"]), f("%.2f", gci), q["status"]))
PY
else
  echo "  (gyroflume converge --what run failed)"
fi
rm -rf "$dir"
