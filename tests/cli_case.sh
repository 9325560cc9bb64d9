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
# --keys --json: the same keys as the text table, each with key, type, default (typed, equal to
# the Markdown table's default), range, unit and description
$g case --keys --json > "$tmp/keys.json" || fail "--keys --json exit code"
$g case --keys --markdown > "$tmp/keys.md" || fail "--keys --markdown"
python3 - "$tmp/keys.json" "$tmp/keys.md" <<'PY' || fail "--keys --json"
import json, sys
keys = json.load(open(sys.argv[1]))["keys"]
md = {}
for line in open(sys.argv[2]):
    cells = [c.strip() for c in line.strip().strip('|').split('|')]
    if line.startswith('| `'):
        md[cells[0].strip('`')] = cells[2].strip('`')
assert [k["key"] for k in keys] == list(md), "keys differ from the Markdown table"
def libconfig(text, ty):  # the schema default as the case file writes it
    text = text.strip()
    if ty == "numbers":
        return [float(x) for x in text.strip('[]').split(',') if x.strip()]
    if ty == "bool":
        return text == "true"
    if ty == "string":
        return text.strip('"')
    if text.strip('"') in ("inf", "-inf"):
        return text.strip('"')
    return float(text)
for k in keys:
    assert set(k) >= {"key", "type", "default", "range", "unit", "description"}, k
    assert k["description"], k["key"]
    want = libconfig(md[k["key"]], k["type"])
    got = k["default"]
    if k["type"] == "numbers":
        assert [float(x) for x in got] == want, (k["key"], got, want)
    else:
        assert got == want, (k["key"], got, want)
    if k["type"] in ("number", "integer"):
        assert set(k["range"]) == {"min", "max"}, k
    if k["type"] == "string" and k["range"] is not None:
        assert k["default"] in k["range"]["choices"], k
size = [k for k in keys if k["key"] == "mesh.size"][0]
assert size["default"] == 0.5 and size["unit"] == "m" and size["range"]["min"] == 0.005, size
PY
$g case --keys --markdown --json > /dev/null 2>&1; [ $? -eq 2 ] || fail "--keys --markdown --json is not a usage error"
$g case --bogus 2>/dev/null; [ $? -eq 2 ] || fail "usage error exit code"
$g case cases/tug.cfg --json | python3 -c 'import json,sys; d=json.load(sys.stdin); assert len(d["hash"])==64' || fail "--json"
# an argument that is neither a case nor a readable mesh file is an error, not an empty case
$g case /nonexistent/x 2>/dev/null; [ $? -eq 1 ] || fail "a path without a case or mesh extension was taken"
: > "$tmp/a.conf"; $g case "$tmp/a.conf" 2>/dev/null; [ $? -eq 1 ] || fail "a .conf file was taken as a mesh"
$g case /nonexistent/x.gdf 2>/dev/null; [ $? -eq 3 ] || fail "a missing mesh file was not an I/O error"
# a number beyond the double range is refused, not taken as "inf"
$g case cases/tug.cfg --set environment.depth=1e999 2>"$tmp/err" >/dev/null; [ $? -eq 1 ] || fail "depth 1e999 accepted"
grep -q "not a finite number" "$tmp/err" || fail "depth 1e999: $(cat "$tmp/err")"
# cases/README.md carries the key table as the schema prints it (the one home of the defaults)
sed -n '/^<!-- keys -->$/,$p' cases/README.md | tail -n +2 > "$tmp/readme_keys.md"
$g case --keys --markdown > "$tmp/schema_keys.md" || fail "--keys --markdown"
cmp -s "$tmp/readme_keys.md" "$tmp/schema_keys.md" || fail "cases/README.md's key table differs from gyroflume case --keys --markdown (regenerate it as the README says)"
exit 0
