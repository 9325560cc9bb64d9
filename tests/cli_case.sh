#!/bin/sh
# gyroflume case: valid case passes; bad keys fail with file:line:key; --set overrides change the hash.
set -u
g=${1:-build/gyroflume}
fail() { echo "FAIL: $*"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
$g case --help | grep -q "usage: gyroflume case" || fail "--help"
$g case cases/tug.cfg --quiet || fail "tug.cfg is not valid"
h1=$($g case cases/tug.cfg | sed -n 's/^# sha256 //p')
h2=$($g case cases/tug.cfg --set mesh.size=0.75 | sed -n 's/^# sha256 //p')
[ -n "$h1" ] && [ "$h1" != "$h2" ] || fail "--set does not change the hash ($h1 $h2)"
$g case cases/tug.cfg --set mesh.size=0.75 | grep -q "size = 0.75;" || fail "--set value not in text"
# numbers in the effective text in their shortest exact form: 4.4, not 4.4000000000000004
$g case cases/tug.cfg --set mesh.size=4.4 | grep -q "^  size = 4.4;" || fail "4.4 not printed as 4.4"
$g case cases/tug.cfg --set environment.g=9.81 --set 'bem.headings=[0.0, 30.0]' --set ship.cog='[0.1, -0.0, 5e-324]' \
    > "$tmp/short.txt" || fail "shortest-form case"
grep -q "^  g = 9.81;" "$tmp/short.txt" || fail "9.81: $(grep ' g =' "$tmp/short.txt")"
grep -q "^  headings = \[0.0, 30.0\];" "$tmp/short.txt" || fail "headings: $(grep headings "$tmp/short.txt")"
grep -q "^  cog = \[0.1, 0.0, 5e-324\];" "$tmp/short.txt" || fail "cog: $(grep cog "$tmp/short.txt")"
grep -q "0000000000\|9999999999" "$tmp/short.txt" && fail "17-digit noise in the case text"
# the text reads back to the same case (the same hash)
sed '1,2d' "$tmp/short.txt" > "$tmp/short.cfg"
[ "$($g case "$tmp/short.cfg" | sed -n 2p)" = "$(sed -n 2p "$tmp/short.txt")" ] || fail "the short text does not read back"
printf 'mesh = {\n  size = 0.5;\n  colour = "red";\n};\n' > "$tmp/bad.cfg"
out=$($g case "$tmp/bad.cfg" 2>&1); rc=$?
[ $rc -eq 1 ] || fail "bad key exit code $rc"
echo "$out" | grep -q "bad.cfg:3: unknown key 'mesh.colour'" || fail "message: $out"
out=$($g case cases/tug.cfg --set waves.hs=abc 2>&1); [ $? -eq 1 ] || fail "bad --set accepted"
$g case --keys | grep -q "^mesh.size" || fail "--keys"
$g case --bogus 2>/dev/null; [ $? -eq 2 ] || fail "usage error exit code"
$g case cases/tug.cfg --json | python3 -c 'import json,sys; d=json.load(sys.stdin); assert len(d["hash"])==64' || fail "--json"
exit 0
