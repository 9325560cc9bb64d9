#!/bin/sh
# The include rules of the source tree (README "Architecture"), checked file by file.
# Each library folder may include the project headers of the folders listed for it, and
# only solver/io/ may include HDF5, only solver/mpi/ MPI. Prints every forbidden include as FILE:LINE and the rule;
# exit 0 when there is none, 1 otherwise. Run from the top of the tree (make test does).
#
#   folder          may include (besides itself and the C library)
#   solver/base     -
#   mesh            solver/base
#   bodies          solver/base
#   cases           solver/base
#   solver/green    solver/base
#   solver/panel    solver/base mesh solver/green
#   solver/mpi      solver/base   (and mpi.h)
#   solver/bem      solver/base mesh bodies solver/green solver/panel solver/mpi
#   solver/td       solver/base bodies
#   solver/io       solver/base mesh bodies solver/bem solver/td   (and hdf5.h)
#   postproc        solver/base solver/io
#   solver/setup    everything but solver/cli
#   solver/cli      everything
cd "$(dirname "$0")/.." || exit 2
allowed() {
    case "$1" in
        solver/base) echo "solver/base" ;;
        mesh) echo "solver/base mesh" ;;
        bodies) echo "solver/base bodies" ;;
        cases) echo "solver/base cases" ;;
        solver/green) echo "solver/base solver/green" ;;
        solver/panel) echo "solver/base mesh solver/green solver/panel" ;;
        solver/mpi) echo "solver/base solver/mpi" ;;
        solver/bem) echo "solver/base mesh bodies solver/green solver/panel solver/mpi solver/bem" ;;
        solver/td) echo "solver/base bodies solver/td" ;;
        solver/io) echo "solver/base mesh bodies solver/bem solver/td solver/io" ;;
        postproc) echo "solver/base solver/io postproc" ;;
        solver/setup) echo "solver/base mesh bodies cases solver/green solver/panel solver/mpi solver/bem solver/td solver/io postproc solver/setup" ;;
        solver/cli) echo "*" ;;
        *) echo "?" ;;
    esac
}
bad=0
for f in $(find solver mesh bodies cases postproc -name '*.[ch]' | sort); do
    dir=$(dirname "$f")
    ok=$(allowed "$dir")
    if [ "$ok" = "?" ]; then
        echo "$f: folder $dir is not in the include rules (tests/check_includes.sh)"; bad=1; continue
    fi
    # quoted project includes and the HDF5 header, with their line numbers
    out=$(grep -n '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]' "$f" | while IFS= read -r line; do
        n=${line%%:*}; inc=$(echo "$line" | sed 's/.*include[[:space:]]*[<"]\([^>"]*\)[>"].*/\1/')
        case "$inc" in
            hdf5.h|hdf5_hl.h|H5*.h)
                [ "$dir" = solver/io ] || echo "$f:$n: includes <$inc>: only solver/io/ touches HDF5" ;;
            mpi.h|mpi_*.h|pmpi.h)
                [ "$dir" = solver/mpi ] || echo "$f:$n: includes <$inc>: only solver/mpi/ touches MPI" ;;
        esac
        case "$line" in *'"'*) ;; *) continue ;; esac
        case "$inc" in tests/*) echo "$f:$n: includes $inc: library code never includes tests/"; continue ;; esac
        incdir=$(dirname "$inc")
        [ "$ok" = "*" ] && continue
        hit=0
        for a in $ok; do [ "$incdir" = "$a" ] && hit=1; done
        [ $hit = 1 ] || echo "$f:$n: includes $inc: $dir may include only: $ok"
    done)
    if [ -n "$out" ]; then echo "$out"; bad=1; fi
done
# nothing outside the command-line program includes it
if [ $bad = 0 ]; then echo "include rules: ok"; fi
exit $bad
