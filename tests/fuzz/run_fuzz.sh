#!/bin/sh
# Run every libFuzzer binary of BUILD/fuzz/ (made by `make fuzz` from tests/fuzz/fuzz_NAME.c) for
# FUZZ_RUNS executions or FUZZ_TIME seconds each, whichever comes first, FUZZ_JOBS at a time,
# then print a report table and one closing line.
#   sh tests/fuzz/run_fuzz.sh [BUILD]          (BUILD defaults to build-fuzz)
# Environment:
#   FUZZ_RUNS   executions per harness, the target (default 10000000)
#   FUZZ_TIME   seconds per harness at most (default 600: 10000000 executions need 16700
#               exec/s; the harnesses' rates on one core are in docs/FUZZING.md)
#   FUZZ_JOBS   harnesses run at once (default 2, the machine's cores)
#   FUZZ_ONLY   space-separated harness names to run (default: all)
#   FUZZ_OUT    work folder (default ${TMPDIR:-/tmp}/gyroflume-fuzz), outside the source tree:
#               FUZZ_OUT/NAME/corpus   the working corpus: a copy of tests/fuzz/corpus/NAME and
#                                      tests/fuzz/regress/NAME, grown by the run
#               FUZZ_OUT/NAME/crashes  crash-*, timeout-*, leak-*, oom-*, slow-unit-* inputs
#               FUZZ_OUT/NAME/log      libFuzzer's output
# Every run is under ASan + UBSan (the build), with leak detection, -timeout=1 (an input taking
# over 1 s is a hang), -rss_limit_mb=2048 and OMP_NUM_THREADS=1 (a harness is one process on one
# of the FUZZ_JOBS cores: OpenMP threads of its own only contend with the others), with tests/fuzz/NAME.dict as its dictionary when
# there is one. A harness that stops on a finding is started again on the same corpus until its
# executions or its time are used up (at most FUZZ_RESTARTS = 5 restarts), so every kind of
# finding is counted. Exit 0 when every harness ran FUZZ_RUNS executions with no crash, hang,
# leak or OOM; 1 otherwise; 2 when there is nothing to run.
build=${1:-build-fuzz}
runs_each=${FUZZ_RUNS:-10000000}
time_each=${FUZZ_TIME:-600}
jobs=${FUZZ_JOBS:-2}
restarts=${FUZZ_RESTARTS:-5}
out=${FUZZ_OUT:-${TMPDIR:-/tmp}/gyroflume-fuzz}
src=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$src/../.." && pwd)
names=""
for b in "$build"/fuzz/*; do
  [ -x "$b" ] || continue
  n=$(basename "$b")
  if [ -n "${FUZZ_ONLY:-}" ]; then
    case " $FUZZ_ONLY " in *" $n "*) ;; *) continue ;; esac
  fi
  names="$names $n"
done
if [ -z "$names" ]; then
  echo "run_fuzz: no fuzz binary in $build/fuzz/ (make fuzz builds them from tests/fuzz/fuzz_*.c)" >&2
  exit 2
fi
mkdir -p "$out" || exit 3
bin_dir=$(cd "$build/fuzz" && pwd)

# The executions of a log: libFuzzer's final statistics, summed over the restarts.
executions() {
  sed -n 's/^stat::number_of_executed_units: *\([0-9]*\).*/\1/p' "$1" | awk '{ s += $1 } END { print s + 0 }'
}

# One harness: fuzz for runs_each executions or time_each seconds in total, restarting after a
# finding.
fuzz_one() {
  n=$1
  w="$out/$n"
  rm -rf "$w/crashes" "$w/log" "$w/stats" "$w/seconds"
  dict=""
  [ -f "$src/$n.dict" ] && dict="-dict=$src/$n.dict"
  mkdir -p "$w/corpus" "$w/crashes"
  for d in "$src/corpus/$n" "$src/regress/$n"; do
    [ -d "$d" ] && find "$d" -maxdepth 1 -type f ! -name '.*' -exec cp {} "$w/corpus/" \;
  done
  left=$time_each
  runs_left=$runs_each
  t0=$(date +%s)
  tries=0
  : > "$w/log"
  while [ "$left" -gt 0 ] && [ "$runs_left" -gt 0 ] && [ "$tries" -le "$restarts" ]; do
    OMP_NUM_THREADS=1 ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:allocator_may_return_null=1 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    LSAN_OPTIONS=suppressions=$top/tests/lsan.supp \
    "$bin_dir/$n" -runs="$runs_left" -max_total_time="$left" -timeout=1 -rss_limit_mb=2048 -detect_leaks=1 \
      $dict -print_final_stats=1 -artifact_prefix="$w/crashes/" "$w/corpus" >> "$w/log" 2>&1
    rc=$?
    echo "run_fuzz: exit $rc" >> "$w/log"
    [ "$rc" -eq 0 ] && break
    tries=$((tries + 1))
    left=$((time_each - ($(date +%s) - t0)))
    runs_left=$((runs_each - $(executions "$w/log")))
  done
  echo $(($(date +%s) - t0)) > "$w/seconds"
}

# the harnesses, jobs at a time
set -- $names
while [ $# -gt 0 ]; do
  pids=""
  k=0
  while [ $# -gt 0 ] && [ "$k" -lt "$jobs" ]; do
    echo "run_fuzz: $1 for $runs_each executions or ${time_each} s (work folder $out/$1)"
    fuzz_one "$1" &
    pids="$pids $!"
    k=$((k + 1))
    shift
  done
  for p in $pids; do wait "$p"; done
done

# The report: executions summed over the restarts; the seconds the harness ran and exec/s over
# them; coverage from the last status line; findings counted from the artifacts.
bad=0
printf '%-10s %14s %8s %9s %8s %9s %6s %5s %7s %8s  %s\n' reader executions seconds exec/s crashes timeouts leaks OOMs \
  cov ft verdict
for n in $names; do
  w="$out/$n"
  execs=$(executions "$w/log")
  secs=$(cat "$w/seconds" 2>/dev/null || echo 0)
  rate=$(awk -v e="$execs" -v t="$secs" 'BEGIN { printf "%d", (t > 0 ? e / t : 0) }')
  cov=$(sed -n 's/.* cov: \([0-9]*\) ft: \([0-9]*\).*/\1 \2/p' "$w/log" | tail -n 1)
  set -- $cov
  cov_n=${1:--}; ft_n=${2:--}
  crashes=$(find "$w/crashes" -name 'crash-*' | wc -l)
  crashes=$((crashes + $(find "$w/crashes" -name 'deadly-signal-*' | wc -l)))
  timeouts=$(find "$w/crashes" -name 'timeout-*' | wc -l)
  leaks=$(find "$w/crashes" -name 'leak-*' | wc -l)
  ooms=$(find "$w/crashes" -name 'oom-*' | wc -l)
  verdict=ok
  if [ $((crashes + timeouts + leaks + ooms)) -gt 0 ]; then verdict=FAIL; bad=1; fi
  # a run that ended without libFuzzer's final statistics (killed, or never started)
  if [ "$execs" -eq 0 ]; then
    verdict="FAIL (no executions; see $w/log)"; bad=1
  elif [ "$execs" -lt "$runs_each" ] && [ "$verdict" = ok ]; then
    verdict="FAIL (fewer than $runs_each executions in ${time_each} s)"; bad=1
  fi
  printf '%-10s %14s %8s %9s %8s %9s %6s %5s %7s %8s  %s\n' "$n" "$execs" "$secs" "$rate" "$crashes" "$timeouts" "$leaks" \
    "$ooms" "$cov_n" "$ft_n" "$verdict"
done
echo "target: at least $runs_each executions per reader, no crash, hang (over 1 s), leak or OOM"
if [ "$bad" -ne 0 ]; then
  echo "findings are in $out/NAME/crashes/; each one, once fixed, goes to tests/fuzz/regress/NAME/ (docs/FUZZING.md)"
  echo "fuzz: FAIL"
  exit 1
fi
echo "fuzz: pass ($(echo $names | wc -w) readers, at least $runs_each executions each)"
