#!/bin/sh
# gyroflume under mpirun (docs/MPI.md): the BEM shared by 2 ranks (block-cyclic rows, ScaLAPACK
# LU) writes the hydro.h5 of the serial run to round-off (a half hemisphere, finite depth, lid);
# a batch over 2 ranks writes the serial batch.jsonl (order aside); a batch whose rank is
# killed keeps the finished members' lines whole and a resumed run repeats only the others; a
# killed bem leaves no hydro.h5; ranks given different problems, --solver gmres across ranks
# and a command that does not run across ranks are clear errors.
# Open MPI and ScaLAPACK are part of the build (.ci/packages.txt): a build or a machine without
# them fails this test.
set -u
g=${1:-build/gyroflume}
fail() { echo "FAIL: $*"; exit 1; }
command -v mpirun >/dev/null || fail "no mpirun (Debian: openmpi-bin, in .ci/packages.txt)"
py=$(sh "$(dirname "$0")/support/find_h5py.sh") || fail "no python3 with h5py and numpy"
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# the test machine runs as root in CI; one thread per rank (two ranks on the cores there are)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
export OMPI_MCA_rmaps_base_oversubscribe=1
# under the sanitizers: whole stacks for the leak report, so that tests/lsan.supp can name Open
# MPI's own allocations kept past MPI_Finalize (the fast unwinder stops in its frames)
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}fast_unwind_on_malloc=0"
mpi() { mpirun -np 2 --oversubscribe "$@"; }
# the pid of rank 1 of the run started with GF_MPI_TEST_TAG=$1 (empty if none yet)
rank1_of() {
    for p in $(pgrep -x gyroflume); do
        env=$( { tr '\0' '\n' < /proc/$p/environ; } 2>/dev/null)
        if echo "$env" | grep -qx "GF_MPI_TEST_TAG=$1" && echo "$env" | grep -qx OMPI_COMM_WORLD_RANK=1; then
            echo "$p"; return
        fi
    done
}

# ---- bem: 2 ranks against the serial run (110 unknowns per block: both ranks hold rows)
printf 'mesh = { source = "hemisphere"; radius = 1.0; symmetry = "y"; size = 0.25; };\nenvironment = { depth = 3.0; };\nbem = { omega = [1.0, 2.0, 1.0]; headings = [0.0, 45.0]; };\n' > "$tmp/h.cfg"
$g bem "$tmp/h.cfg" --quiet -o "$tmp/serial.h5" || fail "serial bem"
out=$(mpi $g bem "$tmp/h.cfg" --json -o "$tmp/mpi.h5" 2>"$tmp/err") || fail "mpirun bem: $(cat "$tmp/err")"
echo "$out" | "$py" -c 'import json,sys; d=json.load(sys.stdin); assert d["ranks"]==2 and d["solver"]=="lu-scalapack", d; \
r=d["rank_memory"]; assert len(r)==2 and all(x["planned_bytes"]>0 and x["peak_bytes"]>0 for x in r), r' || fail "json: $out"
"$py" "$here/support/h5_compare.py" "$tmp/serial.h5" "$tmp/mpi.h5" 1e-9 || fail "mpirun -np 2 bem differs from the serial run"
# (the comparison fails on a real difference: another frequency grid is not the same file)
printf 'mesh = { source = "hemisphere"; radius = 1.0; symmetry = "y"; size = 0.25; };\nenvironment = { depth = 3.0; };\nbem = { omega = [1.1, 2.1, 1.0]; headings = [0.0, 45.0]; };\n' > "$tmp/h2.cfg"
$g bem "$tmp/h2.cfg" --quiet -o "$tmp/other.h5" || fail "serial bem (other frequencies)"
"$py" "$here/support/h5_compare.py" "$tmp/serial.h5" "$tmp/other.h5" 1e-9 >/dev/null && fail "h5_compare passes different files"

# ---- errors: different problems on the ranks, gmres across ranks, a command that does not share
out=$(mpirun -np 1 $g bem "$tmp/h.cfg" --quiet -o "$tmp/x.h5" : -np 1 $g bem "$tmp/h2.cfg" --quiet -o "$tmp/x.h5" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "ranks with different cases: exit $rc ($out)"
echo "$out" | grep -q "were not given the same" || fail "mismatch message: $out"
[ ! -e "$tmp/x.h5" ] || fail "hydro.h5 written by mismatched ranks"
out=$(mpi $g bem "$tmp/h.cfg" --solver gmres --quiet -o "$tmp/x.h5" 2>&1); rc=$?
[ $rc -eq 6 ] || fail "gmres across ranks: exit $rc ($out)"
echo "$out" | grep -q "does not run across MPI ranks" || fail "gmres message: $out"
out=$(mpi $g mesh "$tmp/h.cfg" -o "$tmp/m" 2>&1); rc=$?
[ $rc -eq 6 ] || fail "mesh under mpirun: exit $rc ($out)"
echo "$out" | grep -q "only bem and batch run across ranks" || fail "mesh message: $out"

# ---- a problem that does not fit even shared by the ranks: refused before any work (exit 5)
printf 'mesh = { source = "hemisphere"; radius = 1.0; symmetry = "none"; size = 0.01; };\nenvironment = { depth = "inf"; };\nbem = { omega = [1.5, 1.5, 1.0]; headings = [0.0]; limits = false; lid = "none"; };\n' > "$tmp/huge.cfg"
out=$(mpi $g bem "$tmp/huge.cfg" --quiet -o "$tmp/x.h5" 2>&1); rc=$?
[ $rc -eq 5 ] || fail "a problem beyond memory: exit $rc ($out)"
echo "$out" | grep -q "GiB per rank" || fail "memory message: $out"
[ "$(echo "$out" | grep -c "GiB per rank")" -eq 1 ] || fail "the error printed by more than rank 0: $out"
[ ! -e "$tmp/x.h5" ] || fail "hydro.h5 written by a refused run"

# ---- a killed bem: no hydro.h5 (nor its temporary file) left
printf 'mesh = { source = "hemisphere"; radius = 1.0; symmetry = "none"; size = 0.1; };\nenvironment = { depth = 3.0; };\nbem = { periods = [2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]; headings = [0.0]; };\n' > "$tmp/big.cfg"
mkdir "$tmp/kill"
tag=bem.$$
GF_MPI_TEST_TAG=$tag mpirun -np 2 --oversubscribe $g bem "$tmp/big.cfg" --quiet -o "$tmp/kill/hydro.h5" >/dev/null 2>&1 &
mpid=$!
rank1=""
for i in $(seq 1 300); do
    rank1=$(rank1_of $tag)
    [ -n "$rank1" ] && break
    sleep 0.1
done
[ -n "$rank1" ] || fail "no rank 1 of the bem run found"
sleep 2
kill -9 "$rank1"
wait $mpid && fail "bem with a killed rank exited 0"
[ -z "$(ls -A "$tmp/kill")" ] || fail "a killed bem left: $(ls -A "$tmp/kill")"

# ---- batch: 2 ranks against the serial run
printf 'mesh = { source = "hemisphere"; radius = 1.0; symmetry = "xy"; size = 0.4; };\nenvironment = { depth = "inf"; };\nbem = { omega = [1.0, 2.0, 1.0]; headings = [0.0]; };\n' > "$tmp/b.cfg"
sweep="mesh.radius=0.8,0.9,1.0,1.1"
$g batch "$tmp/b.cfg" --command bem --sweep $sweep -o "$tmp/bs" --quiet || fail "serial batch"
out=$(mpi $g batch "$tmp/b.cfg" --command bem --sweep $sweep -o "$tmp/bm" --json 2>"$tmp/err") || fail "mpirun batch: $(cat "$tmp/err")"
echo "$out" | "$py" -c 'import json,sys; d=json.load(sys.stdin); assert d["members"]==4 and d["ran"]==4 and d["skipped"]==0 and d["failed"]==0, d' \
    || fail "batch json: $out"
"$py" "$here/support/batch_compare.py" "$tmp/bs/batch.jsonl" "$tmp/bm/batch.jsonl" || fail "mpirun batch.jsonl differs from the serial one"
sed 's/"mesh.radius":"0.8"/"mesh.radius":"0.7"/' "$tmp/bm/batch.jsonl" > "$tmp/changed.jsonl"
"$py" "$here/support/batch_compare.py" "$tmp/bs/batch.jsonl" "$tmp/changed.jsonl" >/dev/null && fail "batch_compare passes a changed line"

# ---- batch with a rank killed after the first member finished, then resumed
tag=batch.$$
GF_MPI_TEST_TAG=$tag mpirun -np 2 --oversubscribe $g batch "$tmp/b.cfg" --command bem --sweep $sweep -o "$tmp/bk" --quiet \
    >/dev/null 2>&1 &
mpid=$!
rank1=""
for i in $(seq 1 1200); do
    [ -z "$rank1" ] && rank1=$(rank1_of $tag)
    [ -n "$rank1" ] && [ -s "$tmp/bk/batch.jsonl" ] && break
    kill -0 $mpid 2>/dev/null || break
    sleep 0.1
done
[ -n "$rank1" ] || fail "no rank 1 of the batch found"
kill -9 "$rank1" 2>/dev/null
wait $mpid
lines=$(wc -l < "$tmp/bk/batch.jsonl")
[ "$lines" -ge 1 ] || fail "no member finished before the kill"
"$py" -c 'import json,sys; [json.loads(l) for l in open(sys.argv[1]) if l.strip()]' "$tmp/bk/batch.jsonl" || fail "a broken line after the kill"
out=$(mpi $g batch "$tmp/b.cfg" --command bem --sweep $sweep -o "$tmp/bk" --resume --json 2>"$tmp/err") || fail "resumed batch: $(cat "$tmp/err")"
echo "$out" | "$py" -c 'import json,sys; d=json.load(sys.stdin); n=int(sys.argv[1]); assert d["skipped"]==min(n,4) and d["ran"]==4-min(n,4) and d["failed"]==0, (d, n)' "$lines" \
    || fail "resume counts ($lines lines before): $out"
"$py" "$here/support/batch_compare.py" "$tmp/bs/batch.jsonl" "$tmp/bk/batch.jsonl" || fail "resumed batch.jsonl differs from the serial one"
exit 0
