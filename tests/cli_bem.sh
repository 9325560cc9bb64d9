#!/bin/sh
# gyroflume bem: clear errors before work (frequencies <= 0, depth shallower than the draft,
# inside-out mesh, missing file), usage errors, and, when this build has a Green function,
# a small run whose --json summary and hydro.h5 are checked (WAMIT's h = 3 m cylinder, with
# its own interior free-surface panels as the lid).
set -u
g=${1:-build/gyroflume}
fail() { echo "FAIL: $*"; exit 1; }
gdf=tests/reference/wamit_v72_cylinder_h3m_wecsim/cyl.gdf
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
$g bem --help | grep -q "usage: gyroflume bem" || fail "--help"
out=$($g bem $gdf --depth 3 --omega 0:1:0.1 -o "$tmp/x.h5" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "omega 0 exit code $rc"; echo "$out" | grep -q "first > 0" || fail "omega message: $out"
out=$($g bem $gdf --depth 0.3 --omega 1:2:0.5 -o "$tmp/x.h5" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "shallow exit code $rc"; echo "$out" | grep -q "shallower than the draft" || fail "depth message: $out"
out=$($g bem $gdf --periods 2,-1 -o "$tmp/x.h5" 2>&1); [ $? -eq 1 ] || fail "negative period accepted"
out=$($g bem "$tmp/none.gdf" 2>&1); [ $? -eq 3 ] || fail "missing file exit code"
$g bem $gdf --solver qr 2>/dev/null; [ $? -eq 2 ] || fail "bad --solver not a usage error"
$g bem $gdf --omega 1:2 2>/dev/null; [ $? -eq 2 ] || fail "bad --omega not a usage error"
# inside-out: reverse the vertex order of every panel of the GDF (lines of 4 vertices after the header)
awk 'NR<=4 {print; next} {l[(NR-5)%4]=$0} (NR-5)%4==3 {print l[3]; print l[2]; print l[1]; print l[0]}' $gdf > "$tmp/flip.gdf"
out=$($g bem "$tmp/flip.gdf" --depth 3 --omega 1:2:0.5 -o "$tmp/x.h5" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "inside-out exit code $rc ($out)"; echo "$out" | grep -q "inside-out" || fail "inside-out message: $out"
[ ! -e "$tmp/x.h5" ] || fail "output left behind after an error"
# a run (only if the build has the Green function)
out=$($g bem $gdf --depth 3 --omega 2:4:2 --headings 0 --json --quiet -o "$tmp/h.h5" 2>&1); rc=$?
if [ $rc -eq 6 ]; then echo "$out" | grep -q "no panel-influence kernel" || fail "$out"; exit 0; fi
[ $rc -eq 0 ] || fail "run: $out"
echo "$out" | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d["frequencies"]==2 and d["unknowns"]>0 and d["panels"]==1008, d' || fail "json: $out"
[ -s "$tmp/h.h5" ] || fail "no hydro.h5"
exit 0
