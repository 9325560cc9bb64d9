#!/bin/sh
# The BEM on 2 MPI ranks against the serial run on the same cores (docs/MPI.md): one matrix
# (a whole hemisphere, deep water, no lid, one frequency), serial with 2 OpenMP threads (zgetrf
# of OpenBLAS on 2 threads) against mpirun -np 2 with 1 thread each (pzgetrf of ScaLAPACK on
# a 1 x 2 grid). Prints the largest relative difference of hydro.h5, the assembly and
# factorisation times and their ratios, and each rank's peak memory against the serial peak
# (the difference beyond half: what every process holds whatever the matrix, the libraries,
# the Green-function tables and the whole-body arrays, stated as the overhead of a 1-panel-size
# run). Figures only: nothing here fails on timing.
#   sh tests/bench_mpi.sh BUILD [SIZE]
build=${1:-build}
size=${2:-0.06}
g=$build/gyroflume
command -v mpirun >/dev/null || { echo "  (no mpirun: Open MPI is not installed)"; exit 0; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
here=$(cd "$(dirname "$0")" && pwd)
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
printf 'mesh = { source = "hemisphere"; radius = 1.0; symmetry = "none"; size = %s; };\nenvironment = { depth = "inf"; };\nbem = { omega = [1.5, 1.5, 1.0]; headings = [0.0]; limits = false; lid = "none"; solver = "lu"; };\n' "$size" > "$dir/h.cfg"
printf 'mesh = { source = "hemisphere"; radius = 1.0; symmetry = "xy"; size = 0.5; };\nenvironment = { depth = "inf"; };\nbem = { omega = [1.5, 1.5, 1.0]; headings = [0.0]; limits = false; lid = "none"; };\n' > "$dir/tiny.cfg"
OMP_NUM_THREADS=2 $g bem "$dir/h.cfg" --quiet --json -o "$dir/serial.h5" > "$dir/serial.json" || { echo "  (serial bem failed)"; exit 0; }
OMP_NUM_THREADS=1 mpirun -np 2 --oversubscribe $g bem "$dir/h.cfg" --quiet --json -o "$dir/mpi.h5" > "$dir/mpi.json" \
    || { echo "  (mpirun bem failed)"; exit 0; }
OMP_NUM_THREADS=1 mpirun -np 2 --oversubscribe $g bem "$dir/tiny.cfg" --quiet --json -o "$dir/tiny.h5" > "$dir/tiny.json" \
    || { echo "  (mpirun bem of the tiny case failed)"; exit 0; }
/usr/bin/python3 "$here/support/h5_compare.py" "$dir/serial.h5" "$dir/mpi.h5" 1 | sed 's/^/  hydro.h5 2 ranks against serial: /'
/usr/bin/python3 - "$dir/serial.json" "$dir/mpi.json" "$dir/tiny.json" <<'PY'
import json, sys
s, m, t = (json.load(open(p)) for p in sys.argv[1:4])
n = s["unknowns"]
print("  %d unknowns, 1 block, 1 frequency; serial 2 threads (%s) against 2 ranks x 1 thread (%s)" % (n, s["solver"], m["solver"]))
print("  assembly  serial %.2f s, 2 ranks %.2f s: ratio %.2f" % (s["assembly_time_s"], m["assembly_time_s"], s["assembly_time_s"] / m["assembly_time_s"]))
print("  LU+solve  serial %.2f s (zgetrf), 2 ranks %.2f s (pzgetrf): ratio %.2f; %.1f / %.1f GFlop/s"
      % (s["solve_time_s"], m["solve_time_s"], s["solve_time_s"] / m["solve_time_s"],
         8.0 * n ** 3 / 3 / s["solve_time_s"] / 1e9, 8.0 * n ** 3 / 3 / m["solve_time_s"] / 1e9))
over = max(r["peak_bytes"] for r in t["rank_memory"])
print("  memory    serial planned %.1f MB, peak %.1f MB" % (s["memory_planned_bytes"] / 1e6, s["peak_memory_bytes"] / 1e6))
for r in m["rank_memory"]:
    print("            rank %d planned %.1f MB, peak %.1f MB: %.2f of the serial peak; (peak - overhead) / (serial - overhead) %.2f"
          % (r["rank"], r["planned_bytes"] / 1e6, r["peak_bytes"] / 1e6, r["peak_bytes"] / s["peak_memory_bytes"],
             (r["peak_bytes"] - over) / (s["peak_memory_bytes"] - over)))
print("            overhead: %.1f MB per rank (the peak of a 2-rank run of %d unknowns)" % (over / 1e6, t["unknowns"]))
PY
