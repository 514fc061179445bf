#!/usr/bin/env python3
"""Writes a 4-step time series for the `ugvr render --time all` tests: SOURCE.vtu's point field FIELD shifted by
k x SHIFT at step k, each step written by VTK's own XML writer as step_k.vtu (Float64, so that the values and
their range are exact), indexed by series.pvd (times 0, 0.5, 1, ...), and range.json: the union of the steps'
ranges of FIELD and each step's own range. With MOVE_FROM, the points of steps MOVE_FROM and later are moved (a
moving mesh: their geometry differs from the steps' before). With MODES (a comma list, one a step:
binary, the writer's default (inline base64, zlib); appended-zlib, appended base64; appended-raw, raw uncompressed; binary-lz4; ascii), each
step is written so. With MOVE "one-point", the moved steps' points are those before but for one point, nudged by
a millionth of the mesh's size (the default, "all": every point moved as above).

usage: make_time_series.py SOURCE.vtu FIELD SHIFT OUTDIR [STEPS [MOVE_FROM [MODES [MOVE]]]]
"""
import json
import os
import sys

import numpy as np
import vtk
from vtk.util import numpy_support

def set_mode(writer, mode):
    if mode == "binary":
        writer.SetDataModeToBinary()
    elif mode == "binary-lz4":
        writer.SetDataModeToBinary()
        writer.SetCompressorTypeToLZ4()
    elif mode == "appended-zlib":
        writer.SetDataModeToAppended()
        writer.SetCompressorTypeToZLib()
    elif mode == "appended-raw":
        writer.SetDataModeToAppended()
        writer.SetEncodeAppendedData(0)
        writer.SetCompressorTypeToNone()
    elif mode == "ascii":
        writer.SetDataModeToAscii()
    else:
        sys.exit("unknown mode " + mode)


def main():
    source, field, shift, out = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
    steps = int(sys.argv[5]) if len(sys.argv) > 5 else 4
    move_from = int(sys.argv[6]) if len(sys.argv) > 6 else steps
    modes = sys.argv[7].split(",") if len(sys.argv) > 7 else ["binary"] * steps
    move = sys.argv[8] if len(sys.argv) > 8 else "all"
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(source)
    reader.Update()
    grid = reader.GetOutput()
    base = numpy_support.vtk_to_numpy(grid.GetPointData().GetArray(field)).astype(np.float64)
    ranges = []
    entries = []
    for k in range(steps):
        step = vtk.vtkUnstructuredGrid()
        step.DeepCopy(grid)
        if k >= move_from:
            points = numpy_support.vtk_to_numpy(step.GetPoints().GetData())
            if move == "one-point":
                points[len(points) // 2, 0] += 1e-6 * (points[:, 0].max() - points[:, 0].min())
            else:
                points[:, 0] = points[:, 0] * 1.05 + 0.1
            step.GetPoints().Modified()
        values = base + k * shift
        array = numpy_support.numpy_to_vtk(values, deep=1, array_type=vtk.VTK_DOUBLE)
        array.SetName(field)
        step.GetPointData().RemoveArray(field)
        step.GetPointData().AddArray(array)
        name = "step_%d.vtu" % k
        writer = vtk.vtkXMLUnstructuredGridWriter()
        writer.SetFileName(os.path.join(out, name))
        writer.SetInputData(step)
        set_mode(writer, modes[k])
        if writer.Write() != 1:
            sys.exit("vtkXMLUnstructuredGridWriter failed on " + name)
        ranges.append([float(values.min()), float(values.max())])
        entries.append('    <DataSet timestep="%g" part="0" file="%s"/>' % (0.5 * k, name))
    with open(os.path.join(out, "series.pvd"), "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n')
        f.write("\n".join(entries) + "\n  </Collection>\n</VTKFile>\n")
    union = [min(r[0] for r in ranges), max(r[1] for r in ranges)]
    with open(os.path.join(out, "range.json"), "w") as f:
        json.dump({"union": union, "steps": ranges}, f)


if __name__ == "__main__":
    main()
