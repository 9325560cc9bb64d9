#!/bin/sh
# gyroflume batch --slurm on a real one-node Slurm: installs Debian's slurm-wlm and munge
# (.ci/packages-slurm.txt), starts munged, slurmctld and slurmd as root from a slurm.conf in a
# temporary folder (its own ports, state and munge socket: nothing system-wide is touched), submits
# the batch's job array with sbatch, waits for it, collects the members' results and compares
# them with the same batch run serially: every member ok, the same case hashes, the same
# outputs (the mesh command: panels, volume, hydrostatics). Then one member's result is removed
# and the script submitted again: only that task runs (the others return at once) and --collect
# finds every member again. `make test-slurm`; needs root (the daemons), about a minute.
#   sh tests/slurm_batch.sh [build/gyroflume]
set -u
g=$(readlink -f "${1:-build/gyroflume}")
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "slurm_batch: $*"; [ -n "${tmp:-}" ] && tail -5 "$tmp"/slurmctld.log "$tmp"/slurmd.log 2>/dev/null; exit 1; }
[ "$(id -u)" = "0" ] || { echo "slurm_batch: needs root (slurmd and munged run here)"; exit 1; }
sh "$here/../.ci/install-deps.sh" "$here/../.ci/packages-slurm.txt" || exit 1
tmp=$(mktemp -d /tmp/gf-slurm.XXXXXX) || exit 1
chmod 755 "$tmp"
pids=""
cleanup() {
  for p in $pids; do kill "$p" 2>/dev/null; done
  sleep 1
  rm -rf "$tmp"
}
trap cleanup EXIT
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/work"
chmod 700 "$tmp/munge"

# munge: a key of its own, its socket in the temporary folder
mungekey --create --keyfile="$tmp/munge/munge.key" || fail "mungekey failed"
munged --force --socket="$tmp/munge/munge.socket" --key-file="$tmp/munge/munge.key" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" --seed-file="$tmp/munge/munged.seed" \
  || fail "munged did not start"
sleep 1
pids="$(cat "$tmp/munge/munged.pid")"

# ports of their own (other Slurms may run on this machine)
base=$((20000 + $$ % 20000))
host=$(hostname -s)
cat > "$tmp/slurm.conf" <<EOF
ClusterName=gftest
SlurmctldHost=$host
AuthType=auth/munge
AuthInfo=socket=$tmp/munge/munge.socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$base
SlurmdPort=$((base + 1))
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=gf Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$tmp/slurm.conf"
slurmctld -D -i > "$tmp/slurmctld.out" 2>&1 &
pids="$pids $!"
slurmd -D > "$tmp/slurmd.out" 2>&1 &
pids="$pids $!"
up=0
for i in $(seq 1 30); do
  if sinfo -h -o %T 2>/dev/null | grep -q idle; then up=1; break; fi
  sleep 1
done
[ "$up" = 1 ] || fail "the node did not come up: $(sinfo 2>&1 | tail -2; cat "$tmp/slurmctld.out" "$tmp/slurmd.out" | tail -5)"

# the batch: two members of the mesh command on the hemisphere (seconds each)
cd "$tmp/work" || exit 1
args="--sweep mesh.size=0.6,0.4 --command mesh --set mesh.source=\"hemisphere\""
"$g" batch $args -o serial --quiet || fail "the serial batch failed: exit $?"
"$g" batch $args -o array --slurm --partition gf --time 10 --cpus 1 --quiet || fail "--slurm failed: exit $?"
[ -f array/batch.sbatch ] && [ -f array/members.txt ] || fail "--slurm wrote no script or members.txt"
submit_wait() {
  job=$(sbatch --parsable array/batch.sbatch) || fail "sbatch refused the script"
  for i in $(seq 1 300); do
    [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && return 0
    sleep 1
  done
  fail "job $job did not finish in 300 s: $(squeue 2>&1 | tail -3)"
}
submit_wait
"$g" batch --collect array --quiet || fail "--collect: exit $? ($(cat array/slurm-*.out 2>/dev/null | tail -5))"
compare() {
  /usr/bin/python3 - serial/batch.jsonl array/batch.jsonl <<'PY' || fail "the array's results differ from the serial batch's"
import json, sys
a = [json.loads(l) for l in open(sys.argv[1])]
b = [json.loads(l) for l in open(sys.argv[2])]
assert len(a) == len(b) == 2, (len(a), len(b))
for x, y in zip(a, b):
    assert y["ok"] and x["member"] == y["member"] and x["name"] == y["name"], y
    assert x["case_hash"] == y["case_hash"], (x["case_hash"], y["case_hash"])
    for k in ("panels", "volume", "waterplane_area"):
        assert x["result"][k] == y["result"][k], (k, x["result"][k], y["result"][k])
PY
}
compare
# resubmitted after one member's result is lost: only that member runs again
name=$(sed -n '2p' array/members.txt | cut -d' ' -f2)
first=$(sed -n '1p' array/members.txt | cut -d' ' -f2)
rm "array/$name/member.jsonl"
t0=$(stat -c %Y "array/$first/member.jsonl")
"$g" batch --collect array --quiet > /dev/null 2>&1; [ $? -eq 1 ] || fail "--collect with a member missing does not exit 1"
submit_wait
[ -f "array/$name/member.jsonl" ] || fail "the resubmitted array did not run the missing member"
[ "$(stat -c %Y "array/$first/member.jsonl")" = "$t0" ] || fail "the resubmitted array ran a finished member again"
"$g" batch --collect array --quiet || fail "--collect after the resubmission: exit $?"
compare
echo "slurm_batch: ok"
exit 0
