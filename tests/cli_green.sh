#!/bin/sh
# gyroflume green: the stdin protocol (8 numbers per line, # and blank lines copied,
# errors naming the line). Values checked against FinGreen3D's table (Test01, R/h = 0.8; their
# exp(-i w t) convention, so Im G has the opposite sign) and against exact identities.
bin=${1:-build/gyroflume}
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fail() { echo "cli_green: $*"; exit 1; }

"$bin" green --help | grep -q "h K x y z xi eta zeta" || fail "--help does not describe the input"

printf '# header line\n\n1 5 0 0 0 0.8 0 0\ninf 0 0 0 -1 0 0 -3\n' | "$bin" green --quiet > "$tmp/out" 2> "$tmp/err" || fail "exit code $?"
[ -s "$tmp/err" ] && fail "unexpected stderr: $(cat "$tmp/err")"
[ "$(sed -n 1p "$tmp/out")" = "# header line" ] || fail "comment not copied"
[ -z "$(sed -n 2p "$tmp/out")" ] || fail "blank line not copied"
n=$(sed -n 3p "$tmp/out" | awk '{print NF}')
[ "$n" = 8 ] || fail "expected 8 numbers, got $n"
# FinGreen3D Test01 at R/h = 0.8: G = 0.680832096631 - 12.4670285174 i (exp(-iwt)); dG/dR = 62.0288072240 + 10.3891611523 i
sed -n 3p "$tmp/out" | awk '{
  re = 0.680832096631; im = 12.4670285174; gr = 62.0288072240; gi = 10.3891611523;
  e = sqrt(($1 - re)^2 + ($2 - im)^2) / sqrt(re^2 + im^2);
  # ours = conj(theirs); source at x = 0.8, field at 0: dG/dx = -dG/dR = -gr + i gi
  eg = sqrt(($3 + gr)^2 + ($4 - gi)^2) / sqrt(gr^2 + gi^2);
  if (e > 1e-6 || eg > 1e-5) { print "rel errors", e, eg; exit 1 } }' || fail "G differs from FinGreen3D Test01"
# deep water, K = 0: G = 1/r + 1/r1 = 1/2 + 1/4 exactly, printed in its shortest exact form
sed -n 4p "$tmp/out" | awk '{ if ($1 != 0.75 || $2 != 0) { print $1, $2; exit 1 } }' || fail "K = 0 deep G wrong"
[ "$(sed -n 4p "$tmp/out")" = "0.75 0 0 0 0 0 -0.1875 0" ] || fail "format: $(sed -n 4p "$tmp/out")"
# no negative zero (dG/dy vanishes on y = 0, with either sign from round-off), and each number
# is exact with no more significant digits than Python's repr, the shortest that reads back
# (deep water, K = 0, r = 1, r1 = 3: G = 1 + 1/3 to within an ulp, which 15 digits miss by 3e-15)
printf '16 0.5 0 0 -1 2 0 -1\n1 5 0 0 0 0.8 0 0\ninf 0 0 0 -1 0 0 -2\n' | "$bin" green > "$tmp/out" || fail "exit code $?"
tr ' ' '\n' < "$tmp/out" | grep -qx -- '-0' && fail "negative zero printed: $(cat "$tmp/out")"
python3 - "$tmp/out" <<'PY' || fail "numbers not in their shortest exact form: $(cat "$tmp/out")"
import sys
def digits(t):  # significant digits of a decimal text
    return len(t.lower().split('e')[0].lstrip('-').replace('.', '').strip('0'))
for line in open(sys.argv[1]):
    for t in line.split():
        assert digits(t) <= digits(repr(float(t))), (t, repr(float(t)))
g = float(open(sys.argv[1]).read().splitlines()[2].split()[0])
assert abs(g - 4.0 / 3.0) <= 4.5e-16, repr(g)
PY

# a bad line names its number and exits non-zero
printf '16 0.5 0 0 -1 2 0 -1\n16 0.5 0 0 -1 2 0\n' | "$bin" green > "$tmp/out" 2> "$tmp/err"
rc=$?
[ "$rc" -ne 0 ] || fail "bad line accepted"
grep -q "line 2" "$tmp/err" || fail "error does not name line 2: $(cat "$tmp/err")"
[ "$(wc -l < "$tmp/out")" -eq 1 ] || fail "the good line before the bad one was not printed"
printf '16 0.5 0 0 3 2 0 -1\n' | "$bin" green > /dev/null 2> "$tmp/err" && fail "point above the surface accepted"
grep -q "line 1" "$tmp/err" || fail "no line number for a point outside the fluid"
printf '16 abc 0 0 -1 2 0 -1\n' | "$bin" green > /dev/null 2>&1 && fail "non-number accepted"
"$bin" green --bogus < /dev/null > /dev/null 2>&1
[ $? -eq 2 ] || fail "unknown option is not a usage error (2)"
# --wave subtracts the Rankine terms: deep water K = 0 leaves nothing
echo "inf 0 0 0 -1 0 0 -3" | "$bin" green --wave | awk '{ if ($1 != 0) exit 1 }' || fail "--wave at K = 0 deep is not 0"
exit 0
