#!/bin/sh
# gyroflume plot FIELD.h5: the amplitude and phase maps of a small hemisphere field.h5 (two
# frequencies, two headings, a 21 x 13 grid through the body): the PNGs named in --json exist,
# are PNGs of the expected pixel size and plausible bytes, one per wave and frequency; --omega
# (nearest table frequency), --heading and --quantity pressure select; an --omega outside the
# table, a heading not in it, a field.h5 of points and options of another kind of file are
# refused with the documented exit code and message, leaving no folder, figure or temporary
# file behind. (The maps' numbers against the file: tests/test_postproc_plot.c.)
set -u
g=${1:-build/gyroflume}
fail() { echo "FAIL: $*"; exit 1; }
command -v gnuplot >/dev/null 2>&1 || fail "gnuplot is not on PATH (it draws the figures)"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
py=$(sh "$(dirname "$0")/support/find_h5py.sh") || fail "no python3 with h5py and numpy (Debian: apt-get install python3-h5py python3-numpy)"
$g plot --help | grep -q "gyroflume plot FIELD.h5" || fail "--help lacks the field.h5 usage"
printf 'mesh = { source = "hemisphere"; radius = 1.0; symmetry = "xy"; size = 0.4; };\nenvironment = { depth = 3.0; };\nbem = { omega = [1.5, 2.5, 1.0]; headings = [0.0, 90.0]; limits = false; };\n' > "$tmp/h.cfg"
$g bem "$tmp/h.cfg" --quiet -o "$tmp/h.h5" || fail "bem"
$g field "$tmp/h.h5" --grid -5,5,21,-3,3,13 --no-velocity --quiet -o "$tmp/f.h5" || fail "field grid"
printf '3 0 0\n0 3 0\n' > "$tmp/p.txt"
$g field "$tmp/h.h5" --points "$tmp/p.txt" --no-velocity --quiet -o "$tmp/p.h5" || fail "field points"

# every frequency and heading: 2 x (2 total + 2 diffracted + 6 radiated) maps
$g plot "$tmp/f.h5" -o "$tmp/figs" --json > "$tmp/all.json" || fail "plot f.h5"
"$py" - "$tmp/all.json" "$tmp/figs" <<'EOF' || fail "the maps of f.h5"
import json, os, struct, sys
paths = json.load(open(sys.argv[1]))['figures']
d = sys.argv[2]
want = []
for w in ('1.5', '2.5'):
    want += ['field_elevation_%s_w%s_h%s.png' % (k, w, h) for k in ('total', 'diffraction') for h in ('0', '90')]
    want += ['field_elevation_radiation_%s_w%s.png' % (m, w) for m in ('surge', 'sway', 'heave', 'roll', 'pitch', 'yaw')]
assert sorted(os.path.basename(p) for p in paths) == sorted(want), paths
assert sorted(os.listdir(d)) == sorted(want), os.listdir(d)
for p in paths:
    b = open(p, 'rb').read()
    assert b[:8] == b'\x89PNG\r\n\x1a\n', p
    w, h = struct.unpack('>II', b[16:24])          # IHDR: two stacked maps of 1000 x 520
    assert (w, h) == (1000, 1040), (p, w, h)
    assert 15000 < len(b) < 2000000, (p, len(b))
EOF
# --omega 2.4 is nearest to 2.5; one heading; pressure
out=$($g plot "$tmp/f.h5" -o "$tmp/sel" --omega 2.4 --heading 90 --quantity pressure) || fail "plot --omega --heading"
[ "$(echo "$out" | wc -l)" -eq 8 ] || fail "expected 8 maps: $out"
for f in field_pressure_total_w2.5_h90 field_pressure_diffraction_w2.5_h90 field_pressure_radiation_heave_w2.5; do
    echo "$out" | grep -qx "wrote $tmp/sel/$f.png" || fail "$f.png not listed: $out"
    [ -s "$tmp/sel/$f.png" ] || fail "no $f.png"
done
ls "$tmp/sel" | grep -q "_h0\.\|w1\.5" && fail "an unselected map was drawn"
# svg on request, with the units and the frequency, heading or mode in the titles
$g plot "$tmp/f.h5" -o "$tmp/svg" --omega 1.5 --heading 0 --format svg --quiet || fail "plot svg"
grep -q "incident + diffracted elevation, ω = 1.5 rad/s (T = 4.19 s), heading 0°" "$tmp/svg/field_elevation_total_w1.5_h0.svg" \
    || fail "title of the total map"
grep -q "|η| (m/m)" "$tmp/svg/field_elevation_total_w1.5_h0.svg" || fail "amplitude unit of the total map"
grep -q "radiated elevation, roll (mode 4)" "$tmp/svg/field_elevation_radiation_roll_w1.5.svg" || fail "title of the roll map"
grep -q "|η| (m/(rad/s))" "$tmp/svg/field_elevation_radiation_roll_w1.5.svg" || fail "amplitude unit of the roll map"
grep -q "arg η (deg)" "$tmp/svg/field_elevation_radiation_roll_w1.5.svg" || fail "phase unit"

# refusals: exit code, one message line, nothing written
refuse() { # expected-code message-pattern args...
    code=$1; pat=$2; shift 2
    $g plot "$@" 2>"$tmp/err" >"$tmp/out"; rc=$?
    [ "$rc" -eq "$code" ] || fail "plot $*: exit $rc, expected $code ($(cat "$tmp/err"))"
    [ "$(wc -l < "$tmp/err")" -eq 1 ] || fail "plot $*: expected one error line: $(cat "$tmp/err")"
    grep -q "$pat" "$tmp/err" || fail "plot $*: message: $(cat "$tmp/err")"
    [ -e "$tmp/bad" ] && fail "plot $*: left $tmp/bad behind"
    return 0
}
refuse 1 "outside the field's frequencies 1.5 .. 2.5 rad/s" "$tmp/f.h5" -o "$tmp/bad" --omega 1.5,3
refuse 1 "outside the field's frequencies" "$tmp/f.h5" -o "$tmp/bad" --omega 1.4
refuse 1 "not a heading of the field (0, 90 deg)" "$tmp/f.h5" -o "$tmp/bad" --heading 45
refuse 1 "expected a comma list of at most 256 frequencies" "$tmp/f.h5" -o "$tmp/bad" --omega 2,x
refuse 1 "holds the points of a file" "$tmp/p.h5" -o "$tmp/bad"
refuse 2 "draw a field.h5" "$tmp/h.h5" -o "$tmp/bad" --omega 1.5
refuse 2 "not a field.h5" "$tmp/f.h5" -o "$tmp/bad" --what roll
refuse 2 "one field.h5" "$tmp/f.h5" "$tmp/f.h5" -o "$tmp/bad"
refuse 1 "quantity" "$tmp/f.h5" -o "$tmp/bad" --quantity velocity
ls -A "$tmp/figs" "$tmp/sel" "$tmp/svg" | grep -q "\.tmp\." && fail "temporary file left"
echo "cli_plot_field: ok"
