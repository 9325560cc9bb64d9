#!/bin/sh
# Prints the path of a python3 that has h5py and numpy (Debian: python3-h5py, python3-numpy; the
# system /usr/bin/python3 first, since another python3 on PATH may lack them); exit 1 if none.
for p in /usr/bin/python3 python3; do
  if "$p" -c 'import h5py, numpy' 2>/dev/null; then echo "$p"; exit 0; fi
done
exit 1
