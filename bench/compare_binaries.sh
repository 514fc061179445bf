#!/usr/bin/env bash
# Two ugvr binaries on one scene, alternated: the way to compare builds on a machine whose speed drifts by
# 10-50 % over minutes (docs/benchmarks.md, "Reading the numbers"). Each round renders the scene's orbit with
# both binaries back to back (which goes first alternates from round to round), so that a slow spell meets
# both; the per-round ratios and their median are what to quote, not either binary's figures alone. For two
# configurations of one binary, `ugvr bench --interleave frames` does the same frame by frame.
#
#   bench/compare_binaries.sh OLD_UGVR NEW_UGVR [--scene S.json] [--mesh M.vtu] [--threads N] [--frames F]
#                             [--rounds R] [--csv OUT.csv] [-- RENDER_OPTION...]
#
# Options after `--` go to both renders in place of --threads (e.g. `-- --projectors 2 --mergers 2`).
# Prints one line a round (each binary's median frame time over the F views, and old / new: above 1 means the
# new binary is faster) and the median of the ratios. Defaults: onera-m6.vtu, the wing close-up, 2 threads,
# 10 frames, 6 rounds.
set -euo pipefail
usage() { sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 1; }
[[ $# -ge 2 ]] || usage
old=$1 new=$2
shift 2
mesh=../shared/data/onera-m6/onera-m6.vtu scene=bench/scenes/onera-wing.json threads=2 frames=10 rounds=6 csv=""
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --scene) scene=$2; shift 2 ;;
    --mesh) mesh=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --frames) frames=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --csv) csv=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    *) echo "compare_binaries.sh: unknown option '$1'" >&2; usage ;;
  esac
done
for b in "$old" "$new"; do
  [[ -x "$b" ]] || { echo "compare_binaries.sh: '$b' is not an executable" >&2; exit 1; }
done
for f in "$mesh" "$scene"; do
  [[ -f "$f" ]] || { echo "compare_binaries.sh: '$f' not found" >&2; exit 1; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() {  # binary, stats file
  local how=(--threads "$threads")
  ((${#extra[@]} == 0)) || how=("${extra[@]}")
  "$1" render "$mesh" --scene "$scene" --frames "$frames" "${how[@]}" -o "$work/frame.png" \
    --stats "$2" --quiet
}
results="$work/results.csv"
echo "round,old_ms,new_ms,old_over_new" > "$results"
for ((r = 1; r <= rounds; ++r)); do
  if ((r % 2)); then
    run "$old" "$work/old.json"; run "$new" "$work/new.json"
  else
    run "$new" "$work/new.json"; run "$old" "$work/old.json"
  fi
  /usr/bin/python3 - "$work/old.json" "$work/new.json" "$r" >> "$results" <<'PY'
import json, sys
o, n = (json.load(open(p))["frame_ms_median"] for p in sys.argv[1:3])
print(f"{sys.argv[3]},{o:.2f},{n:.2f},{o / n:.4f}")
PY
  tail -n 1 "$results" | awk -F, '{printf "round %s: old %s ms, new %s ms, old/new %s\n", $1, $2, $3, $4}'
done
/usr/bin/python3 - "$results" <<'PY'
import csv, statistics, sys
ratios = [float(r["old_over_new"]) for r in csv.DictReader(open(sys.argv[1]))]
print(f"median old/new over {len(ratios)} rounds: {statistics.median(ratios):.4f} "
      f"(min {min(ratios):.4f}, max {max(ratios):.4f}; above 1: the new binary is faster)")
PY
if [[ -n "$csv" ]]; then cp "$results" "$csv"; fi
