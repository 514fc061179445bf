#!/usr/bin/env bash
# Ranks x memory under MPI (docs/distributed.md, "Per-piece loading"): the peak resident set of every rank
# (/usr/bin/time's maximum RSS, one file per rank) when each rank reads only its own pieces of a .pvtu
# (--mpi-load every), against rank 0 reading the .pvtu and sending the shares (--mpi-load root), and every rank
# reading the whole .vtu (--mpi-load every on the .vtu), for both strategies. The .pvtu is written first from
# the mesh by VTK's own parallel writer (tests/distributed/make_pvtu.py: raw appended arrays, spatial slabs as a
# solver's domain decomposition gives), once, into the work directory.
#
#   bench/mpi_memory.sh                    # onera-m6-large in 4 pieces, 1 2 4 ranks, both strategies
#   options: --build DIR (default build)  --mesh FILE.vtu (default ../shared/data/onera-m6/onera-m6-large.vtu)
#            --pieces N (default 4)  --ranks "1 2 4"  --strategies "segments composite"  --loads "pieces root whole"
#            --size PX (default 200)  --threads N (per rank, default 1)  --work DIR (default a temporary directory,
#            removed at the end; a given one is kept and its .pvtu reused)  --csv FILE (also write the rows there)
#
# Prints one line per run: strategy, ranks, load, each rank's peak RSS in MiB (rank order) and their sum.
# Memory, not time: the figures do not depend on how busy the machine is.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"
mesh="$here/../shared/data/onera-m6/onera-m6-large.vtu"
pieces=4
ranks="1 2 4"
strategies="segments composite"
loads="pieces root whole"
size=200
threads=1
work=""
csv=""
while [ $# -gt 0 ]; do
    case "$1" in
        --build) build="$(cd "$2" && pwd)"; shift 2 ;;
        --mesh) mesh="$2"; shift 2 ;;
        --pieces) pieces="$2"; shift 2 ;;
        --ranks) ranks="$2"; shift 2 ;;
        --strategies) strategies="$2"; shift 2 ;;
        --loads) loads="$2"; shift 2 ;;
        --size) size="$2"; shift 2 ;;
        --threads) threads="$2"; shift 2 ;;
        --work) work="$2"; shift 2 ;;
        --csv) csv="$2"; shift 2 ;;
        -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
        *) echo "mpi_memory.sh: unknown option $1" >&2; exit 2 ;;
    esac
done

ugvr="$build/apps/ugvr"
[ -x "$ugvr" ] || { echo "mpi_memory.sh: $ugvr not built" >&2; exit 1; }
[ -f "$mesh" ] || { echo "mpi_memory.sh: $mesh is missing" >&2; exit 1; }
[ -x /usr/bin/time ] || { echo "mpi_memory.sh: /usr/bin/time is missing (Debian package time)" >&2; exit 1; }
command -v mpirun > /dev/null || { echo "mpi_memory.sh: mpirun not found" >&2; exit 1; }
python=${UGVR_PYTHON:-/usr/bin/python3}
# Open MPI refuses root unless told twice; CI and these machines run as root.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

if [ -z "$work" ]; then
    work="$(mktemp -d)"
    trap 'rm -rf "$work"' EXIT
fi
mkdir -p "$work"
name="$(basename "$mesh" .vtu)"
pvtu="$work/$name-$pieces.pvtu"
if [ ! -f "$pvtu" ]; then
    echo "writing $pvtu ($pieces pieces) with vtkXMLPUnstructuredGridWriter" >&2
    "$python" "$here/tests/distributed/make_pvtu.py" "$mesh" "$pvtu" "$pieces" raw slabs
fi
scene="$here/bench/scenes/onera-full.json"

[ -z "$csv" ] || echo "strategy,ranks,load,rank,max_rss_mib" > "$csv"
printf '%-10s %5s %-7s %s\n' strategy ranks load "peak RSS per rank, MiB (sum)"
for strategy in $strategies; do
    for r in $ranks; do
        for load in $loads; do
            case $load in
                pieces) input="$pvtu"; flag=every ;;
                root) input="$pvtu"; flag=root ;;
                whole) input="$mesh"; flag=every ;;
                *) echo "mpi_memory.sh: unknown load $load (pieces, root, whole)" >&2; exit 2 ;;
            esac
            rm -f "$work"/rss.*
            # Each rank under its own /usr/bin/time; the rank number from Open MPI's (or MPICH's) environment.
            mpirun --oversubscribe --bind-to none -np "$r" sh -c '
                exec /usr/bin/time -f %M -o "$0/rss.${OMPI_COMM_WORLD_RANK:-${PMI_RANK:-0}}" "$@"' "$work" \
                "$ugvr" render "$input" --scene "$scene" --width "$size" --height "$size" --frames 1 \
                -o "$work/img.png" --threads "$threads" --quiet --mpi-strategy "$strategy" --mpi-load "$flag"
            line="" sum=0
            for ((k = 0; k < r; k++)); do
                kib=$(tail -n 1 "$work/rss.$k")
                mib=$(awk -v k="$kib" 'BEGIN { printf "%.1f", k / 1024 }')
                line="$line $mib"
                sum=$(awk -v s="$sum" -v m="$mib" 'BEGIN { printf "%.1f", s + m }')
                [ -z "$csv" ] || echo "$strategy,$r,$load,$k,$mib" >> "$csv"
            done
            printf '%-10s %5s %-7s%s (%s)\n' "$strategy" "$r" "$load" "$line" "$sum"
        done
    done
done
