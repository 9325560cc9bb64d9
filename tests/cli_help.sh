#!/bin/sh
# Every command's --help is complete: for each command `gyroflume --help` lists, --help exits 0
# on stdout, names every option the command's parser accepts, and ends with an "exit codes:"
# paragraph whose items are the codes of gf_status_exit_code (solver/base/status.c) under
# their names. The options a parser accepts are read from the sources: the rows of the
# command's option table (GF_CLI_OPT_*("--name", ...) in solver/cli/cmd_NAME.c) and the common
# options of solver/cli/cli.c (strcmp(a, "--name")). Option rows kept elsewhere (a table shared
# by several commands) are found by asking each command's parser for them.
set -u
g=${1:-build/gyroflume}
src=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d) || exit 1
trap 'rm -rf "$tmp"' EXIT
fail() { echo "cli_help: $*"; exit 1; }

"$g" --help > "$tmp/main.txt" || fail "gyroflume --help exit code $?"
commands=$(sed -n '/^commands:/,/^$/s/^  \([a-z][a-z_-]*\) .*/\1/p' "$tmp/main.txt")
[ "$(echo "$commands" | wc -w)" -ge 10 ] || fail "gyroflume --help lists too few commands: $commands"

common=$(grep -oE 'strcmp\(a, "-[-a-z][^"]*"\)' "$src/solver/cli/cli.c" | sed 's/.*"\(.*\)".*/\1/' | sort -u)
for o in --help -h --quiet -q --json -o --output --set; do
  echo "$common" | grep -qx -- "$o" || fail "cli.c no longer has the common option $o where this test looks (strcmp(a, \"$o\"))"
done
# option rows outside the command files: accepted by which commands only the parser can tell
shared=$(grep -ohE 'GF_CLI_OPT_[A-Z]+\("-[^"]+"' $(ls "$src"/solver/cli/*.[ch] | grep -v '/cmd_') | sed 's/.*("//; s/"$//' | sort -u)

for c in $commands; do
  [ -f "$src/solver/cli/cmd_$c.c" ] || fail "no solver/cli/cmd_$c.c for the command $c"
  "$g" "$c" --help > "$tmp/$c.txt" 2> "$tmp/$c.err" || fail "$c --help exit code $?"
  [ -s "$tmp/$c.err" ] && fail "$c --help wrote on stderr: $(cat "$tmp/$c.err")"
  grep -q "^usage: gyroflume $c" "$tmp/$c.txt" || fail "$c --help does not start with its usage line"
  { echo "$common"; grep -ohE 'GF_CLI_OPT_[A-Z]+\("-[^"]+"' "$src/solver/cli/cmd_$c.c" | sed 's/.*("//; s/"$//'; } \
    > "$tmp/$c.accepted"
  for o in $shared; do
    # "1" is the value of an option that takes one (or a positional): never read, --help stops first
    "$g" "$c" --help "$o" 1 > /dev/null 2> "$tmp/probe.err"
    grep -q "unknown option" "$tmp/probe.err" || echo "$o" >> "$tmp/$c.accepted"
  done
done

python3 - "$src" "$tmp" $commands <<'PY' || exit 1
import re, sys
src, tmp, commands = sys.argv[1], sys.argv[2], sys.argv[3:]
# gf_status_exit_code's codes and the names gyroflume --help gives them
names = {0: "success", 1: "bad input", 2: "usage error", 3: "I/O error", 4: "numerical failure",
         5: "out of memory", 6: "unsupported", 7: "library failure", 70: "internal error"}
# ... which are those gf_status_exit_code returns
status = open(f"{src}/solver/base/status.c").read()
body = status[status.index("int gf_status_exit_code"):]
body = body[:body.index("\n}")]
returned = {int(x) for x in re.findall(r"return (\d+);", body)}
usage = re.search(r"#define GF_EXIT_USAGE (\d+)", open(f"{src}/solver/base/status.h").read())
returned.add(int(usage.group(1)))
assert returned == set(names), f"gf_status_exit_code returns {sorted(returned)}, the test knows {sorted(names)}"
main = open(f"{tmp}/main.txt").read()
for code, name in names.items():
    assert f"{code} {name}" in main, f"gyroflume --help does not list '{code} {name}'"

def top_level_split(text, sep):
    """Split at sep outside parentheses."""
    out, depth, cur, i = [], 0, "", 0
    while i < len(text):
        ch = text[i]
        depth += ch == "("
        depth -= ch == ")"
        if depth == 0 and text.startswith(sep, i):
            out.append(cur); cur = ""; i += len(sep); continue
        cur += ch; i += 1
    out.append(cur)
    return out

bad = []
for c in commands:
    text = open(f"{tmp}/{c}.txt").read()
    if not text.endswith("\n"):
        bad.append(f"{c}: --help does not end with a newline")
    paragraphs = [p for p in re.split(r"\n\s*\n", text.strip("\n")) if p.strip()]
    last = " ".join(paragraphs[-1].split())
    if not last.startswith("exit codes:"):
        bad.append(f"{c}: the last paragraph of --help is not 'exit codes: ...': {last[:60]!r}")
        continue
    body = last[len("exit codes:"):].strip()
    items = top_level_split(top_level_split(body, "; ")[0], ", ")
    codes = []
    for item in items:
        m = re.fullmatch(r"(\d+) (.+?)(?: \((.+)\))?", item.strip())
        if not m or int(m.group(1)) not in names or m.group(2) != names[int(m.group(1))]:
            bad.append(f"{c}: exit code item {item.strip()!r} is not 'N name' with the name of gyroflume --help")
            continue
        codes.append(int(m.group(1)))
    if codes != sorted(set(codes)):
        bad.append(f"{c}: exit codes not in increasing order: {codes}")
    for needed in (0, 2):
        if needed not in codes:
            bad.append(f"{c}: exit code {needed} missing")
    # every option the parser accepts appears in the help as a word of its own
    for o in open(f"{tmp}/{c}.accepted").read().split():
        if not re.search(r"(?<![A-Za-z0-9-])" + re.escape(o) + r"(?![A-Za-z0-9-])", text):
            bad.append(f"{c}: --help does not mention {o}, which its parser accepts")
for b in bad:
    print("cli_help:", b)
sys.exit(1 if bad else 0)
PY
exit 0
