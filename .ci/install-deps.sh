#!/bin/sh
# Install the Debian packages listed in .ci/packages.txt (or in the list given as the first
# argument, e.g. .ci/packages-fuzz.txt for `make fuzz`) that are missing.
# As root: apt-get installs them. Otherwise: print the apt-get line and fail.
# Exit codes: 0 all present (or installed), 1 something is missing and could not be installed.
set -u
here=$(dirname "$0")
missing=""
list=${1:-$here/packages.txt}
for p in $(grep -v '^#' "$list" | grep -v '^$'); do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing="$missing $p"
  fi
done
# ParaView's Python modules beside the default list's paraview (.ci/install-paraview-python.sh)
extra() { [ -n "${1:-}" ] || sh "$here/install-paraview-python.sh"; }
[ -z "$missing" ] && { extra "${1:-}"; exit $?; }
if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null 2>&1; then
  echo "gyroflume: installing missing Debian packages:$missing" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq >&2 && apt-get install -y -qq $missing >&2 && { extra "${1:-}"; exit $?; }
  echo "gyroflume: apt-get failed; install by hand: apt-get install$missing" >&2
  exit 1
fi
echo "gyroflume: missing Debian packages. Run as root:" >&2
echo "  apt-get update && apt-get install -y$missing" >&2
exit 1
