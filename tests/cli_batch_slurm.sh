#!/bin/sh
# gyroflume batch --slurm without Slurm: the job-array script (its #SBATCH settings, one task
# per member), each array task run by hand as Slurm would (SLURM_ARRAY_TASK_ID), --collect
# against the same batch run serially, a task whose result is there returning at once, the
# missing members of --collect, and the errors of the Slurm options. tests/slurm_batch.sh
# (make test-slurm) submits the script to a real Slurm.
set -u
g=$(readlink -f "${1:-build/gyroflume}")
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fail() { echo "cli_batch_slurm: $*"; exit 1; }
cd "$tmp" || exit 1
args="--sweep mesh.size=0.6,0.4,0.3 --command mesh --set mesh.source=\"hemisphere\""
"$g" batch $args -o serial --quiet || fail "the serial batch: exit $?"
"$g" batch $args -o "my dir" --slurm --partition gf --time 1:00:00 --cpus 2 --quiet || fail "--slurm: exit $?"
s="my dir/batch.sbatch"
grep -qx '#SBATCH --array=0-2' "$s" || fail "no array of 3 tasks: $(grep SBATCH "$s")"
grep -qx '#SBATCH --partition=gf' "$s" && grep -qx '#SBATCH --time=1:00:00' "$s" &&
  grep -qx '#SBATCH --cpus-per-task=2' "$s" || fail "the #SBATCH settings are not the options'"
grep -q -- "--member \"\$SLURM_ARRAY_TASK_ID\"" "$s" || fail "the tasks do not run their member"
grep -q -- "'--slurm'\|'--partition'\|'--cpus'" "$s" && fail "the tasks' command line keeps a Slurm option"
[ "$(wc -l < "my dir/members.txt")" -eq 3 ] || fail "members.txt does not list 3 members"
[ -e "my dir/batch.jsonl" ] && fail "--slurm ran the members"
for t in 2 0 1; do
  SLURM_ARRAY_TASK_ID=$t SLURM_CPUS_PER_TASK=1 sh "$s" || fail "array task $t: exit $?"
done
"$g" batch --collect "my dir" --quiet || fail "--collect: exit $?"
/usr/bin/python3 - serial/batch.jsonl "my dir/batch.jsonl" <<'PY' || fail "the array's results differ from the serial batch's"
import json, sys
a = [json.loads(l) for l in open(sys.argv[1])]
b = [json.loads(l) for l in open(sys.argv[2])]
assert [x["member"] for x in b] == [0, 1, 2], [x["member"] for x in b]
for x, y in zip(a, b):
    assert y["ok"] and x["name"] == y["name"] and x["case_hash"] == y["case_hash"], (x["name"], y["name"])
    for k in ("panels", "volume", "waterplane_area"):
        assert x["result"][k] == y["result"][k], (k, x["result"][k], y["result"][k])
PY
# a task whose result is there returns at once (its file untouched)
first=$(sed -n 1p "my dir/members.txt" | cut -d' ' -f2)
cp "my dir/$first/member.jsonl" before.jsonl
SLURM_ARRAY_TASK_ID=0 sh "$s" || fail "a finished task again: exit $?"
cmp -s before.jsonl "my dir/$first/member.jsonl" || fail "a finished task ran again"
# a lost result: --collect counts it missing (exit 1) and keeps the others
rm "my dir/$first/member.jsonl"
"$g" batch --collect "my dir" --json > c.json 2> c.err; [ $? -eq 1 ] || fail "--collect with a member missing: not exit 1"
grep -q "$first" c.err || fail "--collect does not name the missing member: $(cat c.err)"
/usr/bin/python3 -c 'import json,sys; d=json.load(open("c.json")); assert (d["ok"], d["missing"]) == (2, 1), d' ||
  fail "--collect --json does not count 2 ok and 1 missing"
[ "$(wc -l < "my dir/batch.jsonl")" -eq 2 ] || fail "--collect did not keep the 2 members' lines"
# the errors
"$g" batch $args -o x --partition gf > /dev/null 2>&1; [ $? -eq 2 ] || fail "--partition without --slurm: not a usage error"
"$g" batch $args -o x --slurm --time 'an hour' > /dev/null 2>&1; [ $? -eq 1 ] || fail "a bad --time: not a bad value"
"$g" batch $args -o x --slurm --cpus 1.5 > /dev/null 2>&1; [ $? -eq 1 ] || fail "--cpus 1.5: not a bad value"
"$g" batch $args -o x --member 3 > /dev/null 2>&1; [ $? -eq 1 ] || fail "--member out of range: not a bad value"
"$g" batch --collect nowhere > /dev/null 2>&1; [ $? -eq 3 ] || fail "--collect of a folder without members.txt: not an I/O error"
exit 0
