#!/bin/sh
# Run every test program in BUILD/tests (cmocka), then the command-line tests
# (tests/cli_*.sh), and print one closing line "tests: N passed, N failed".
# A skipped cmocka test (its "[  SKIPPED ] N test(s)" summary line) counts as a failure: every
# piece a test needs is part of the build, so a skip means something is missing.
# Exit 0 only if every test passed.
build=${1:-build}
passed=0; failed=0; failed_names=""
export GF_BUILD="$build"
# Threads sleep when idle: on a loaded machine spinning OpenMP threads slow the tests many-fold.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-PASSIVE}
for t in "$build"/tests/test_*; do
  [ -x "$t" ] || continue
  name=$(basename "$t")
  out=$("$t" 2>&1); rc=$?
  echo "$out"
  n_ok=$(echo "$out" | sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p' | awk '{s+=$1} END {print s+0}')
  n_bad=$(echo "$out" | sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p' | awk '{s+=$1} END {print s+0}')
  n_skip=$(echo "$out" | sed -n 's/^\[  SKIPPED \] \([0-9]*\) test.*/\1/p' | awk '{s+=$1} END {print s+0}')
  n_bad=$((n_bad + n_skip))
  if [ "$rc" -ne 0 ] && [ "$n_bad" -eq 0 ]; then n_bad=1; fi
  passed=$((passed + n_ok)); failed=$((failed + n_bad))
  [ "$n_bad" -gt 0 ] && failed_names="$failed_names $name"
done
for t in tests/cli_*.sh; do
  [ -f "$t" ] || continue
  name=$(basename "$t" .sh)
  if out=$(sh "$t" "$build/gyroflume" 2>&1); then
    echo "[       OK ] $name"; passed=$((passed + 1))
  else
    echo "$out"; echo "[  FAILED  ] $name"; failed=$((failed + 1)); failed_names="$failed_names $name"
  fi
done
[ -n "$failed_names" ] && echo "failed:$failed_names"
echo "tests: $passed passed, $failed failed"
[ "$failed" -eq 0 ] && [ "$passed" -gt 0 ]
