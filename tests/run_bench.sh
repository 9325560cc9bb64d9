#!/bin/sh
# Run every benchmark program in BUILD/tests (bench_*). Benchmarks print figures and
# ratios against their targets; they never fail the build on timing.
build=${1:-build}
for b in "$build"/tests/bench_*; do
  [ -x "$b" ] || continue
  echo "== $(basename "$b")"
  "$b" || echo "(benchmark $(basename "$b") exited with $?)"
done
