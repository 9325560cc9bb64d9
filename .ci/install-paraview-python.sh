#!/bin/sh
# ParaView's Python modules for pvbatch (the `paraview` package of .ci/packages.txt), which
# tests/cli_paraview.sh runs to read run.xmf with ParaView's own XDMF reader. Debian 12's
# python3-paraview conflicts with python3-vtk9 (which tests/cli_mesh.sh needs), so it is not
# installed: its .deb is fetched with apt-get download and unpacked into $GF_PARAVIEW_PYTHON
# (default /opt/gyroflume/paraview-python), whose usr/lib/python3/dist-packages pvbatch gets on
# PYTHONPATH. Nothing to do when pvbatch already imports paraview.simple or the folder is there.
# Exit codes: 0 done (or nothing to do), 1 could not (not root, no apt-get, download failed).
set -u
dest=${GF_PARAVIEW_PYTHON:-/opt/gyroflume/paraview-python}
site=$dest/usr/lib/python3/dist-packages
command -v pvbatch >/dev/null 2>&1 || { echo "gyroflume: no pvbatch (Debian: apt-get install paraview)" >&2; exit 1; }
[ -f "$site/paraview/simple.py" ] && exit 0
probe=$(mktemp) || exit 1
echo 'import paraview.simple' > "$probe"
if pvbatch "$probe" >/dev/null 2>&1; then rm -f "$probe"; exit 0; fi
rm -f "$probe"
if [ "$(id -u)" != "0" ] || ! command -v apt-get >/dev/null 2>&1; then
  echo "gyroflume: ParaView's Python modules are missing. As root: sh .ci/install-paraview-python.sh" >&2
  exit 1
fi
work=$(mktemp -d) && chmod 755 "$work" || exit 1
trap 'rm -rf "$work"' EXIT
echo "gyroflume: unpacking python3-paraview into $dest (it conflicts with python3-vtk9 as a package)" >&2
(cd "$work" && apt-get download -qq python3-paraview >&2) || { echo "gyroflume: apt-get download python3-paraview failed" >&2; exit 1; }
mkdir -p "$dest" && dpkg-deb -x "$work"/python3-paraview_*.deb "$dest" || exit 1
[ -f "$site/paraview/simple.py" ] || { echo "gyroflume: $site/paraview/simple.py missing after unpacking" >&2; exit 1; }
