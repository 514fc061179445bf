#!/usr/bin/env bash
# Small-cell meshes (issue 29, item 1): ugvr's segments per second and frame time on the VTKData scenes
# (../shared/data/vtkdata/: Blunt Fin, combustor, office, post; 512x512), 2 threads, and VTK's
# vtkUnstructuredGridVolumeRayCastMapper's frame time on the same scene in the same run (bench/vtk_compare.py,
# under xvfb-run), with the ONERA M6 close-up and full view (400x400) for comparison.
# Target: >= 150 M segments/s on every vtkdata scene; ONERA close-up <= 120 ms, full <= 80 ms.
# Writes docs/benchmarks/small-cells.md and the CSVs behind it. Run it on a quiet machine.
#   bench/small_cells.sh            # everything
#   VTK=0 bench/small_cells.sh      # ugvr only (no VTK comparison)
set -euo pipefail
cd "$(dirname "$0")/.."
UGVR=${UGVR:-build/apps/ugvr}
DATA=../shared/data
OUT=${OUT:-docs/benchmarks}
THREADS=${THREADS:-2}
VTK=${VTK:-1}
mkdir -p "$OUT"
scenes="bluntfin combustor office vtk_post"
for s in $scenes; do
  "$UGVR" bench "$DATA/vtkdata/$s/$s.vtu" --scene "$DATA/vtkdata/$s/$s.json" --sweep threads=$THREADS --views 8 --rounds 3 \
    --label "small-cells-$s" --csv "$OUT/small-cells-$s.csv" --quiet
  if [[ "$VTK" == 1 ]]; then
    xvfb-run -a -s "-screen 0 1280x1024x24" /usr/bin/python3 bench/vtk_compare.py --mesh "$DATA/vtkdata/$s/$s.vtu" \
      --scene "$DATA/vtkdata/$s/$s.json" --ugvr "$UGVR" --out "$OUT/small-cells-vtk-$s" --views 4 --threads $THREADS \
      --mappers raycast-linear > /dev/null
  fi
done
for view in wing full; do
  "$UGVR" bench "$DATA/onera-m6/onera-m6.vtu" --scene "bench/scenes/onera-$view.json" --sweep threads=$THREADS --views 8 \
    --rounds 3 --label "small-cells-onera-$view" --csv "$OUT/small-cells-onera-$view.csv" --quiet
done
/usr/bin/python3 - "$OUT" "$scenes" "$VTK" <<'PY'
import csv, os, sys
out, scenes, vtk = sys.argv[1], sys.argv[2].split(), sys.argv[3] == "1"
def bench(name):
    with open(f"{out}/small-cells-{name}.csv") as f:
        return list(csv.DictReader(f))[0]
def vtk_frame(name):
    p = f"{out}/small-cells-vtk-{name}.csv"
    if not os.path.exists(p):
        return None
    with open(p) as f:
        rows = [r for r in csv.DictReader(f) if r["renderer"] == "VTK raycast-linear"]
    return float(rows[0]["frame_s"]) if rows else None
lines = ["| scene | tets | frame (ms, median) | segments / frame (M) | M segments / s | merged on arrival (%) | VTK ray caster frame (ms) | VTK / ugvr |",
         "|---|---|---|---|---|---|---|---|"]
for name in scenes + ["onera-wing", "onera-full"]:
    r = bench(name)
    ms, seg = float(r["frame_ms_median"]), float(r["segments_per_frame"])
    merged = float(r["segments_merged_on_arrival"]) / seg * 100 if seg else 0
    v = vtk_frame(name) if vtk else None
    vcol = f"{v * 1000:.0f} | {v * 1000 / ms:.1f}" if v else "- | -"
    lines.append(f"| {name} | {r['tets']} | {ms:.1f} | {seg / 1e6:.2f} | {seg / ms / 1e3:.0f} | {merged:.0f} | {vcol} |")
r = bench(scenes[0])
text = (f"Small-cell meshes: {r['threads']} threads, {r['cpu_model']}, git {r['git_revision']}, kernels {r['kernels']} "
        f"(bench/small_cells.sh).\n\n" + "\n".join(lines) + "\n")
open(f"{out}/small-cells.md", "w").write(text)
print(text)
PY
