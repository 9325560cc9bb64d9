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
$g bem $gdf --solver qr 2>/dev/null; [ $? -eq 1 ] || fail "bad --solver is not a bad value (1)"
$g bem $gdf --omega 1:2 2>/dev/null; [ $? -eq 1 ] || fail "bad --omega is not a bad value (1)"
# a range of 1e300 steps is counted without wrapping an int
out=$($g bem $gdf --omega 1:1e300:1 -o "$tmp/x.h5" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "--omega 1:1e300:1 exit code $rc"; echo "$out" | grep -q "at most 100000" || fail "omega count message: $out"
# inside-out: reverse the vertex order of every panel of the GDF (lines of 4 vertices after the header)
awk 'NR<=4 {print; next} {l[(NR-5)%4]=$0} (NR-5)%4==3 {print l[3]; print l[2]; print l[1]; print l[0]}' $gdf > "$tmp/flip.gdf"
out=$($g bem "$tmp/flip.gdf" --depth 3 --omega 1:2:0.5 -o "$tmp/x.h5" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "inside-out exit code $rc ($out)"; echo "$out" | grep -q "inside-out" || fail "inside-out message: $out"
[ ! -e "$tmp/x.h5" ] || fail "output left behind after an error"
# ship.gm_t places the CoG as in gyroflume mesh (KG = KB + BM_T - GM_T), and --cog overrides it
py=$(sh "$(dirname "$0")/support/find_h5py.sh") || fail "no python3 with h5py and numpy (Debian: apt-get install python3-h5py python3-numpy)"
printf 'environment = { rho = 1000.0; g = 10.0; depth = "inf"; };\nship = { gm_t = 0.8; };\nmesh = { source = "box"; length = 4.0; breadth = 2.0; draft = 1.0; size = 0.5; symmetry = "xy"; };\nbem = { omega = [1.0, 1.0, 1.0]; headings = [0.0]; limits = false; lid = "none"; };\n' > "$tmp/gm.cfg"
$g bem "$tmp/gm.cfg" --quiet -o "$tmp/gm.h5" || fail "gm_t case"
"$py" -c "import h5py,sys; f=h5py.File(sys.argv[1]); C=f['/gyroflume/dimensional/body1/hydro_coeffs/linear_restoring_stiffness'][()]; cg=f['/body1/properties/cg'][()]; \
assert abs(C[3,3]-1e4*8.0*0.8)<1e-6*C[3,3], C[3,3]; zg=-0.5+(2.0**2/12)/1.0-0.8; assert abs(cg[2]-zg)<1e-12, cg" "$tmp/gm.h5" || fail "CoG from ship.gm_t"
$g bem "$tmp/gm.cfg" --cog 0,0,0 --quiet -o "$tmp/gm0.h5" || fail "gm_t case with --cog"
"$py" -c "import h5py,sys; f=h5py.File(sys.argv[1]); C=f['/gyroflume/dimensional/body1/hydro_coeffs/linear_restoring_stiffness'][()]; \
assert abs(C[3,3]-1e4*8.0*(-0.5+1.0/3.0))<1e-6*abs(C[3,3]), C[3,3]" "$tmp/gm0.h5" || fail "--cog 0,0,0 not taken as given"
# a small deep-water run (only if the build has the Green function): a quarter hemisphere,
# 144 panels, generated lid, two frequencies, WAMIT files too
printf 'mesh = { source = "hemisphere"; radius = 1.0; symmetry = "xy"; size = 0.3; };\nenvironment = { depth = "inf"; };\nbem = { omega = [1.0, 2.0, 1.0]; headings = [0.0, 90.0]; };\n' > "$tmp/h.cfg"
out=$($g bem "$tmp/h.cfg" --json --quiet -o "$tmp/h.h5" --wamit "$tmp/w" 2>&1); rc=$?
if [ $rc -eq 6 ]; then echo "$out" | grep -q "no panel-influence kernel\|mesh_case" || fail "$out"; exit 0; fi
[ $rc -eq 0 ] || fail "run: $out"
echo "$out" | python3 -c 'import json,sys; d=json.load(sys.stdin); assert d["frequencies"]==2 and d["headings"]==2 and d["panels"]==144 and d["blocks"]==4 and d["unknowns"]>=36, d' || fail "json: $out"
[ -s "$tmp/h.h5" ] || fail "no hydro.h5"
[ -s "$tmp/w.1" ] && [ -s "$tmp/w.3" ] && [ -s "$tmp/w.hst" ] || fail "no WAMIT files"
# the compressed solver on the same quarter hemisphere (expanded to the whole body): --json and
# hydro.h5's solver_options report its blocks by type
printf 'mesh = { source = "hemisphere"; radius = 1.0; symmetry = "xy"; size = 0.3; };\nenvironment = { depth = "inf"; };\nbem = { omega = [1.0, 1.0, 1.0]; headings = [0.0]; limits = false; };\n' > "$tmp/c.cfg"
out=$($g bem "$tmp/c.cfg" --solver compressed --json --quiet -o "$tmp/c.h5" 2>&1) || fail "compressed run: $out"
echo "$out" | python3 -c 'import json,sys; d=json.load(sys.stdin); c=d["compressed"]; assert d["solver"]=="compressed" and d["blocks"]==1 and c["near_blocks"]>0 and c["near_bytes"]>0, d' || fail "compressed json: $out"
"$py" -c "import h5py,sys,json; o=json.loads(h5py.File(sys.argv[1])['/gyroflume/solver_options'][()]); assert o['solver']=='compressed' and o['compressed']['near_blocks']>0, o" "$tmp/c.h5" || fail "compressed solver_options"
exit 0
