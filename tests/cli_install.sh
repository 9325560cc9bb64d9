#!/bin/sh
# `make install` stands alone: install the build's binary into a temporary PREFIX (the same
# BUILD, nothing rebuilt), then from a folder outside the source tree, with the tree itself out
# of reach where a private mount namespace can hide it (unshare -m, a tmpfs over the tree):
#   - the default case and a study case are found under PREFIX/share/gyroflume (not in the tree),
#     $GYROFLUME_DATA and the working directory come first, and with the installed cases gone
#     the default case is not found (exit 3) instead of being read from the tree;
#   - `gyroflume run` of the default case runs there (analytic hydrodynamics, 60 s: seconds),
#     writing run.h5 and run_gyro_off.h5 into the working directory;
#   - the man page is valid roff (groff -ww, no warning) and opens with man, one section per
#     command; the bash completion completes commands, options, values and case keys;
#   - a C program compiles against every installed header and links with
#     `pkg-config --cflags --libs gyroflume`, and prints gf_version();
#   - DESTDIR stages the same tree under DESTDIR/PREFIX (the .pc names PREFIX); make uninstall
#     removes every file it installed.
# usage: sh tests/cli_install.sh BUILD/gyroflume
set -u
top=$(cd "$(dirname "$0")/.." && pwd)
gf=$(cd "$(dirname "${1:?usage: cli_install.sh BUILD/gyroflume}")" && pwd)/$(basename "$1")
[ -x "$gf" ] || { echo "no binary $gf"; exit 1; }
case "$gf" in
  "$top"/*) build=${gf#"$top"/}; build=${build%/*} ;;
  *) build=${gf%/*} ;;
esac
san=0; case "$build" in *-san) san=1 ;; esac
tmp=$(mktemp -d /tmp/gf_install.XXXXXX) || exit 1
trap 'rm -rf "$tmp"' EXIT
trap 'exit 1' HUP INT TERM PIPE
fail() { echo "cli_install: $*"; exit 1; }
# make from the top of the tree, not as a sub-make of the `make test` running this script.
mk() { (cd "$top" && env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make --no-print-directory -s BUILD="$build" SANITIZE=$san "$@"); }

p=$tmp/prefix
mk install PREFIX="$p" > "$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; fail "make install PREFIX=$p failed"; }
for f in bin/gyroflume share/gyroflume/cases/tug.cfg share/gyroflume/cases/README.md \
         share/gyroflume/cases/studies/spin_rate.cfg share/gyroflume/cases/studies/paper_reference.tsv \
         share/gyroflume/cases/studies/run_paper_studies.sh share/doc/gyroflume/README.md \
         share/doc/gyroflume/VALIDATION.md share/doc/gyroflume/LICENSE share/man/man1/gyroflume.1 \
         share/bash-completion/completions/gyroflume lib/libgyroflume.a lib/pkgconfig/gyroflume.pc \
         include/gyroflume/solver/base/version.h include/gyroflume/solver/base/status.h include/gyroflume/cases/case.h; do
  [ -f "$p/$f" ] || fail "make install did not install $f"
done
cmp -s "$gf" "$p/bin/gyroflume" || fail "the installed binary is not the build's $gf"
[ -x "$p/share/gyroflume/cases/studies/run_paper_studies.sh" ] || fail "run_paper_studies.sh is not executable"
[ -e "$p/include/gyroflume/solver/cli" ] && fail "the command-line headers (solver/cli) were installed"

# Run CMD... from $tmp/work with the source tree hidden when a private mount namespace can be made.
mkdir -p "$tmp/work" "$tmp/data/cases"
hide=""
for u in "unshare -m --propagation private" "unshare -rm --propagation private"; do
  if $u sh -c 'mount -t tmpfs gf-hidden "$1" && [ ! -e "$1/Makefile" ]' sh "$top" 2>/dev/null; then hide=$u; break; fi
done
out_of_tree() {
  if [ -n "$hide" ]; then
    (cd "$tmp/work" && $hide sh -c 't=$1; shift; mount -t tmpfs gf-hidden "$t" && exec "$@"' sh "$top" "$@")
  else
    (cd "$tmp/work" && "$@")
  fi
}
[ -n "$hide" ] || echo "cli_install: note: no private mount namespace here; the tree stays visible (the checks below still require the installed files)" >&2
source_of() { sed -n 's/^ *"source": "\(.*\)",$/\1/p'; }
g=$p/bin/gyroflume

s=$(out_of_tree "$g" case --json | source_of)
[ "$s" = "$p/share/gyroflume/cases/tug.cfg" ] || fail "default case from '$s', expected $p/share/gyroflume/cases/tug.cfg"
# With the tree in sight too: the install comes before the tree the binary was built from.
s=$(cd "$tmp/work" && "$g" case --json | source_of)
[ "$s" = "$p/share/gyroflume/cases/tug.cfg" ] || fail "with the tree visible the default case is '$s', not the installed one"
s=$(out_of_tree "$g" case cases/studies/spin_rate.cfg --json | source_of)
[ "$s" = "$p/share/gyroflume/cases/studies/spin_rate.cfg" ] || fail "study case from '$s'"
sed 's/^\(  *name = \)"[^"]*"/\1"from_env"/' "$p/share/gyroflume/cases/tug.cfg" > "$tmp/data/cases/tug.cfg"
s=$(GYROFLUME_DATA=$tmp/data out_of_tree "$g" case --json | source_of)
[ "$s" = "$tmp/data/cases/tug.cfg" ] || fail "\$GYROFLUME_DATA does not come before the install: '$s'"
mkdir -p "$tmp/work/cases" && cp "$tmp/data/cases/tug.cfg" "$tmp/work/cases/tug.cfg"
s=$(GYROFLUME_DATA=$tmp/data out_of_tree "$g" case --json | source_of)
[ "$s" = "cases/tug.cfg" ] || fail "the working directory does not come first: '$s'"
rm -r "$tmp/work/cases"

out_of_tree "$g" run --set 'sim.hydro="analytic"' --set sim.duration=60 --set sim.transient=20 --quiet --json \
    > "$tmp/run.json" 2> "$tmp/run.err" || fail "installed run failed: $(cat "$tmp/run.err")"
grep -q '"gyro_on"' "$tmp/run.json" || fail "run --json has no gyro_on: $(cat "$tmp/run.json")"
[ -f "$tmp/work/run.h5" ] && [ -f "$tmp/work/run_gyro_off.h5" ] || fail "run did not write run.h5 and run_gyro_off.h5 into the working directory"

mv "$p/share/gyroflume/cases" "$p/share/gyroflume/cases.away"
if [ -n "$hide" ]; then
  out_of_tree "$g" case --quiet 2> "$tmp/err"; rc=$?
  [ $rc -eq 3 ] || fail "without the installed cases and the tree: exit $rc, expected 3"
  grep -q "cases/tug.cfg was not found" "$tmp/err" || fail "not-found message: $(cat "$tmp/err")"
else
  s=$(out_of_tree "$g" case --json | source_of)
  [ "$s" = "$top/cases/tug.cfg" ] || fail "without the installed cases: from '$s', expected the source tree"
fi
mv "$p/share/gyroflume/cases.away" "$p/share/gyroflume/cases"

# The man page: valid roff, one section per command, the exit codes.
man1=$p/share/man/man1/gyroflume.1
commands=$("$g" --help | awk '/^commands:/ {on = 1; next} on && /^$/ {exit} on && /^  [a-z]/ {print $1}')
if command -v groff > /dev/null 2>&1; then
  groff -man -Tutf8 -ww -z "$man1" > "$tmp/groff.err" 2>&1 || fail "groff failed on the man page: $(cat "$tmp/groff.err")"
  [ -s "$tmp/groff.err" ] && fail "groff warns on the man page: $(cat "$tmp/groff.err")"
fi
if command -v man > /dev/null 2>&1; then
  MANWIDTH=100 man -P cat -l "$man1" > "$tmp/man.txt" 2> "$tmp/man.err" || fail "man -l failed: $(cat "$tmp/man.err")"
  MANWIDTH=100 man -P cat -M "$p/share/man" gyroflume > "$tmp/man2.txt" 2>&1 || fail "man -M PREFIX/share/man gyroflume failed"
  cmp -s "$tmp/man.txt" "$tmp/man2.txt" || fail "man -M finds another page"
  for c in $commands; do grep -q "^   gyroflume $c\$" "$tmp/man.txt" || fail "man page has no section for $c"; done
  grep -q "^EXIT STATUS" "$tmp/man.txt" && grep -q "GYROFLUME_DATA" "$tmp/man.txt" || fail "man page lacks EXIT STATUS or ENVIRONMENT"
  grep -q -- "--gyro-on-only" "$tmp/man.txt" || fail "man page lacks run's options"
else
  grep -q '^\.TH GYROFLUME 1' "$man1" || fail "man page has no .TH"
fi

# The bash completion.
comp() { bash -c '. "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _gyroflume; echo "${COMPREPLY[*]}"' sh \
         "$p/share/bash-completion/completions/gyroflume" "$@"; }
[ "$(comp gyroflume b)" = "bem batch" ] || fail "completion of 'gyroflume b': $(comp gyroflume b)"
comp gyroflume run --c | grep -q -- "--cache" || fail "completion of 'run --c': $(comp gyroflume run --c)"
[ "$(comp gyroflume plot --format '')" = "png svg" ] || fail "completion of 'plot --format': $(comp gyroflume plot --format '')"
[ "$(comp gyroflume sim --set sim.dur)" = "sim.duration=" ] || fail "completion of 'sim --set sim.dur': $(comp gyroflume sim --set sim.dur)"

# The library: every installed header in one translation unit, and gf_version() linked.
export PKG_CONFIG_PATH=$p/lib/pkgconfig
pkg-config --exists gyroflume || fail "pkg-config does not find gyroflume in $PKG_CONFIG_PATH"
(cd "$p/include/gyroflume" && find . -name '*.h' | sort | sed 's|^\./\(.*\)|#include "\1"|') > "$tmp/all.c"
cat >> "$tmp/all.c" <<'EOF'
#include <stdio.h>
int main(void)
{
    printf("%s\n", gf_version());
    return 0;
}
EOF
# shellcheck disable=SC2046
cc -std=c11 -Wall -Wextra -Werror $(pkg-config --cflags gyroflume) "$tmp/all.c" -o "$tmp/all" $(pkg-config --libs gyroflume) \
    > "$tmp/cc.err" 2>&1 || fail "cannot build against the installed library: $(cat "$tmp/cc.err")"
v=$("$tmp/all") || fail "the linked program failed"
[ "$v" = "$("$g" --version | awk '{print $2; exit}')" ] || fail "gf_version() = '$v', gyroflume --version = '$("$g" --version)'"

# DESTDIR staging, and uninstall.
mk install DESTDIR="$tmp/stage" PREFIX=/opt/gyroflume > "$tmp/stage.log" 2>&1 || { cat "$tmp/stage.log"; fail "make install DESTDIR= failed"; }
grep -qx 'prefix=/opt/gyroflume' "$tmp/stage/opt/gyroflume/lib/pkgconfig/gyroflume.pc" || fail "the staged .pc does not name PREFIX"
s=$(out_of_tree "$tmp/stage/opt/gyroflume/bin/gyroflume" case --json | source_of)
[ "$s" = "$tmp/stage/opt/gyroflume/share/gyroflume/cases/tug.cfg" ] || fail "staged binary reads '$s'"
for d in "$p" "$tmp/stage"; do
  if [ "$d" = "$p" ]; then mk uninstall PREFIX="$p" > /dev/null 2>&1; else mk uninstall DESTDIR="$d" PREFIX=/opt/gyroflume > /dev/null 2>&1; fi ||
    fail "make uninstall failed for $d"
  left=$(find "$d" -type f | head -5)
  [ -z "$left" ] || fail "make uninstall left: $left"
done
exit 0
