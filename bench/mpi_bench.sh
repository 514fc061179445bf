#!/usr/bin/env bash
# Distributed rendering benchmark (docs/distributed.md): frame time and its breakdown for the threaded
# renderer and both MPI strategies on ONERA M6, over rank and thread counts and image sizes. Writes a CSV and
# the generated part of docs/benchmarks/mpi.md (between the GENERATED markers; the rest of that file is
# hand-written and kept).
#
#   bench/mpi_bench.sh                 # the full matrix: 1,2,4 ranks x 1,2 threads, 400 and 1024 px, both scenes
#   bench/mpi_bench.sh --reduced       # a quick check: onera-full, 400 px, 2 frames
#   options: --build DIR (default build, the Release build of ./run.sh)  --frames N (default 10, the paper's ten views)
#            --sizes "400 1024"  --ranks "1 2 4"  --threads "1 2"  --scenes "onera-full onera-wing"
#            --strategies "segments composite"  --md FILE  --csv FILE  --keep DIR (keep stats JSON there)
#            --from DIR (no runs: the tables from stats JSON kept by an earlier --keep)
#
# The first frame of every configuration (page faults, pool first touch) is left out of the medians.
# On a machine with fewer cores than ranks x threads the runs are oversubscribed: they measure the overheads
# of distribution (messages, compositing, imbalance), not speedup. The markdown says so, with the core count.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"
frames=10
sizes="400 1024"
ranks="1 2 4"
threads="1 2"
scenes="onera-full onera-wing"
strategies="segments composite"
md="$here/docs/benchmarks/mpi.md"
csv="$here/docs/benchmarks/mpi.csv"
keep=""
from=""
label=""
while [ $# -gt 0 ]; do
    case "$1" in
        --build) build="$(cd "$2" && pwd)"; shift 2 ;;
        --frames) frames="$2"; shift 2 ;;
        --sizes) sizes="$2"; shift 2 ;;
        --ranks) ranks="$2"; shift 2 ;;
        --threads) threads="$2"; shift 2 ;;
        --scenes) scenes="$2"; shift 2 ;;
        --strategies) strategies="$2"; shift 2 ;;
        --md) md="$2"; shift 2 ;;
        --csv) csv="$2"; shift 2 ;;
        --keep) keep="$2"; shift 2 ;;
        --from) from="$(cd "$2" && pwd)"; shift 2 ;;
        --reduced) frames=2; sizes=400; scenes=onera-full; label="reduced"; shift ;;
        -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
        *) echo "mpi_bench.sh: unknown option $1" >&2; exit 2 ;;
    esac
done

ugvr="$build/apps/ugvr"
shared="$here/../shared"
mesh="$shared/data/onera-m6/onera-m6.vtu"
if [ -z "$from" ]; then
    [ -x "$ugvr" ] || { echo "mpi_bench.sh: $ugvr not built (cmake -S . -B build-mpi && cmake --build build-mpi)" >&2; exit 1; }
    [ -f "$mesh" ] || { echo "mpi_bench.sh: $mesh is missing" >&2; exit 1; }
    command -v mpirun > /dev/null || { echo "mpi_bench.sh: mpirun not found" >&2; exit 1; }
fi
# Open MPI refuses root unless told twice; CI and these machines run as root.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
[ -n "$keep" ] && mkdir -p "$keep"
runs="$work/runs.txt"
: > "$runs"

run() {  # run NAME COMMAND... : one configuration, its stats JSON recorded in $runs
    local name="$1"; shift
    local stats="$work/$name.json"
    echo "== $name" >&2
    if ! timeout -k 10 1800 "$@" --stats "$stats" --quiet > "$work/$name.log" 2>&1; then
        echo "mpi_bench.sh: $name failed:" >&2
        cat "$work/$name.log" >&2
        return 1
    fi
    [ -n "$keep" ] && cp "$stats" "$keep/"
    echo "$name $stats" >> "$runs"
}

[ -n "$label" ] || label="scenes $scenes, sizes $sizes, ranks $ranks, threads $threads"
if [ -n "$from" ]; then
    label="stats kept in $from"
    for f in "$from"/*.json; do echo "$(basename "$f" .json) $f" >> "$runs"; done
    scenes=""
fi
for scene in $scenes; do
    for size in $sizes; do
        common=("$mesh" --scene "$here/bench/scenes/$scene.json" --width "$size" --height "$size" --frames "$frames")
        for t in $threads; do
            run "$scene-$size-threaded-1-$t" "$ugvr" render "${common[@]}" -o "$work/img.png" --threads "$t"
            for s in $strategies; do
                for r in $ranks; do
                    run "$scene-$size-$s-$r-$t" mpirun --oversubscribe --bind-to none -np "$r" \
                        "$ugvr" render "${common[@]}" -o "$work/img.png" --threads "$t" --mpi-strategy "$s"
                done
            done
        done
    done
done

cores="$(nproc)"
cpu="$(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //' || echo unknown)"
rev="$(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown)"
/usr/bin/python3 - "$runs" "$csv" "$md" "$cores" "$cpu" "$rev" "$label" "$frames" <<'PY'
import json, os, statistics, sys, datetime
runs, csv_path, md_path, cores, cpu, rev, label, frames = sys.argv[1:9]
cores = int(cores)
rows = []
med = lambda xs: statistics.median(xs) if xs else 0.0
for line in open(runs):
    name, path = line.split()
    scene, size, renderer, ranks, threads = name.rsplit("-", 4)
    j = json.load(open(path))
    fr = j["frames"][1:] if len(j["frames"]) > 1 else j["frames"]  # the first frame warms up
    row = dict(scene=scene, size=int(size), renderer=renderer, ranks=int(ranks), threads=int(threads),
               frame_ms=med([f["ms"] for f in fr]))
    if renderer == "threaded":
        row.update(project_ms="", merge_ms="", comm_ms="", wait_ms="", composite_ms="",
                   mb_per_frame=0.0, messages_per_frame=0, imbalance="", segments=med([f["segments"] for f in fr]),
                   joined=med([100.0 * f["segments_merged_on_arrival"] / max(1, f["segments"]) for f in fr]))
    else:
        worst = lambda key: med([max(r[key] for r in f["ranks"]) for f in fr])
        row.update(project_ms=worst("project_ms"), merge_ms=worst("merge_ms"), comm_ms=worst("comm_ms"),
                   wait_ms=worst("wait_ms"), composite_ms=worst("composite_ms"),
                   mb_per_frame=med([f["bytes_sent"] for f in fr]) / 1e6,
                   messages_per_frame=med([sum(r["messages_sent"] for r in f["ranks"]) for f in fr]),
                   imbalance=med([f["segment_imbalance"] for f in fr]),
                   segments=med([sum(r["segments"] for r in f["ranks"]) for f in fr]),
                   # (stats of builds before the merger counters were reported have no such keys)
                   joined=med([100.0 * sum(r.get("merged_on_arrival", 0) for r in f["ranks"]) /
                               max(1, sum(r.get("segments_merged", 0) for r in f["ranks"])) for f in fr])
                          if "segments_merged" in fr[0]["ranks"][0] else "")
    row["frames"] = len(j["frames"])
    rows.append(row)
kind = {"threaded": 0, "segments": 1, "composite": 2}
rows.sort(key=lambda r: (r["scene"], r["size"], r["threads"], kind[r["renderer"]], r["ranks"]))
frames = "/".join(str(n) for n in sorted({r["frames"] for r in rows}))

cols = ["scene", "size", "renderer", "ranks", "threads", "frame_ms", "project_ms", "merge_ms", "comm_ms", "wait_ms",
        "composite_ms", "mb_per_frame", "messages_per_frame", "imbalance", "segments", "joined"]
def fmt(v, c):
    if v == "": return ""
    if c in ("frame_ms", "project_ms", "merge_ms", "comm_ms", "wait_ms", "composite_ms"): return "%.1f" % v
    if c == "mb_per_frame": return "%.2f" % v
    if c == "imbalance": return "%.2f" % v
    if c == "joined": return "%.0f" % v
    if c in ("segments", "messages_per_frame"): return "%d" % v
    return str(v)
with open(csv_path, "w") as f:
    f.write(",".join(cols) + "\n")
    for r in rows: f.write(",".join(fmt(r[c], c) for c in cols) + "\n")

out = []
out.append("Run: %s; %s UTC, revision %s, %s frames per configuration (median over all but the first), %d cores (%s)." %
           (label, datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M"), rev, frames, cores, cpu))
out.append("")
over = [r for r in rows if r["ranks"] * r["threads"] > cores and r["renderer"] != "threaded"]
if over:
    out.append("**%d of %d distributed configurations are oversubscribed** (ranks x threads per rank > %d cores): "
               "their times show what distribution costs (messages, compositing, waiting), not what it gains." %
               (len(over), sum(1 for r in rows if r["renderer"] != "threaded"), cores))
    out.append("")
out.append("Columns: frame time on rank 0 (image gathered); per component the slowest rank's time; MB and messages sent "
           "per frame by all ranks together; imbalance = max/mean of the segments each rank produced; joined = segments "
           "that joined an interval at once in the mergers (arrival in depth order).")
out.append("")
hdr = ["scene", "px", "renderer", "ranks", "thr", "frame ms", "project", "merge", "comm", "wait", "composite",
       "MB/frame", "msgs", "imbal.", "segments", "joined %"]
out.append("| " + " | ".join(hdr) + " |")
out.append("|" + "|".join(["---"] * len(hdr)) + "|")
for r in rows:
    out.append("| " + " | ".join(fmt(r[c], c) for c in cols) + " |")
generated = "\n".join(out) + "\n"

begin, end = "<!-- BEGIN GENERATED (bench/mpi_bench.sh) -->", "<!-- END GENERATED -->"
text = open(md_path).read() if os.path.exists(md_path) else \
    "# Distributed rendering benchmark\n\nGenerated by `bench/mpi_bench.sh`.\n\n" + begin + "\n" + end + "\n"
if begin in text and end in text:
    a, rest = text.split(begin, 1)
    _, b = rest.split(end, 1)
    text = a + begin + "\n" + generated + end + b
else:
    text += "\n" + begin + "\n" + generated + end + "\n"
open(md_path, "w").write(text)
print("mpi_bench.sh: wrote %s and %s (%d configurations)" % (csv_path, md_path, len(rows)))
PY
