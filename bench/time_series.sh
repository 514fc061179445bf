#!/usr/bin/env bash
# A time series against one step (issue 28's target: a 10-step .pvd renders in at most 1.3 x the time of 10
# frames of one step). Writes MESH again as STEPS steps (VTK's writer, appended zlib as solvers' writers give,
# every point field scaled a little per step so that every step is a different file to read) indexed by a .pvd, then
# alternates, for R rounds, the wall time of
#   ugvr render series.pvd --time all           (one frame per step, the next step read while one renders; the
#                                               steps share the mesh, so all but the first keep it: printed)
#   ugvr render step-0.vtu --frames STEPS       (the same frames of one step: one read, one preprocessing)
# both with the same scene and PNG frames written to disk, and prints the median ratio.
#
#   bench/time_series.sh MESH SCENE.json [--steps N] [--rounds R] [--threads N] [--ugvr BINARY]
# example: bench/time_series.sh ../shared/data/onera-m6/onera-m6.vtu bench/scenes/onera-full.json
# Run it on an otherwise idle machine.
set -euo pipefail
[[ $# -ge 2 ]] || { sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 1; }
mesh=$1 scene=$2
shift 2
steps=10 rounds=3 threads=2 ugvr=build/apps/ugvr
while [[ $# -gt 0 ]]; do
  case $1 in
    --steps) steps=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --ugvr) ugvr=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 1 ;;
  esac
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

/usr/bin/python3 - "$mesh" "$work" "$steps" <<'EOF'
import sys, vtk
src, work, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
r = vtk.vtkXMLUnstructuredGridReader(); r.SetFileName(src); r.Update()
grid = r.GetOutput()
pd = grid.GetPointData()
# Every point array scaled (whichever one the scene renders), one-component ones only.
names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays()) if pd.GetArray(i).GetNumberOfComponents() == 1]
bases = {}
for name in names:
    bases[name] = vtk.vtkDoubleArray(); bases[name].DeepCopy(pd.GetArray(name))
with open(f"{work}/series.pvd", "w") as pvd:
    pvd.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n')
    for k in range(steps):
        for name in names:
            a, base = pd.GetArray(name), bases[name]
            for i in range(a.GetNumberOfTuples()):
                a.SetTuple1(i, base.GetTuple1(i) * (1 + 0.01 * k))
            a.Modified()
        w = vtk.vtkXMLUnstructuredGridWriter(); w.SetInputData(grid); w.SetFileName(f"{work}/step-{k}.vtu")
        w.SetCompressorTypeToZLib(); w.SetDataModeToAppended()
        if w.Write() != 1: sys.exit("writing failed")
        pvd.write(f'<DataSet timestep="{k}" file="step-{k}.vtu"/>\n')
    pvd.write('</Collection>\n</VTKFile>\n')
EOF

wall() {  # seconds of one command
  local t0 t1
  t0=$(date +%s.%N)
  "$@" > /dev/null 2> "$work/stderr" || { cat "$work/stderr" >&2; exit 1; }
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc -l
}
series=() single=()
for ((r = 0; r < rounds; ++r)); do
  rm -rf "$work/out"; mkdir -p "$work/out"
  series+=("$(wall "$ugvr" render "$work/series.pvd" --time all --frames "$steps" --scene "$scene" --threads "$threads" --quiet -o "$work/out/s.png" --stats "$work/stats.json")")
  reused=$(/usr/bin/python3 -c 'import json, sys; print(sum(bool(f.get("geometry_reused")) for f in json.load(open(sys.argv[1]))["frames"]))' "$work/stats.json")
  rm -rf "$work/out"; mkdir -p "$work/out"
  single+=("$(wall "$ugvr" render "$work/step-0.vtu" --frames "$steps" --scene "$scene" --threads "$threads" --quiet -o "$work/out/f.png")")
  printf 'round %d: series %.2f s (%d of %d steps on the kept mesh), one step %.2f s\n' "$r" "${series[-1]}" "$reused" "$steps" "${single[-1]}"
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
ms=$(median "${series[@]}") m1=$(median "${single[@]}")
printf '%s, %d cores, commit %s, %s, %d steps, %s, %d rounds\n' \
  "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')" "$(nproc)" \
  "$(git -C "$(dirname "$0")" rev-parse --short HEAD)" "$(basename "$mesh")" "$steps" "$(basename "$scene")" "$rounds"
printf 'median: series %.2f s, %d frames of one step %.2f s: ratio %.2f (target <= 1.3)\n' "$ms" "$steps" "$m1" \
  "$(echo "$ms / $m1" | bc -l)"
