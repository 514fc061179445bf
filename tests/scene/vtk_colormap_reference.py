#!/usr/bin/env python3
"""Evaluates ParaView preset files with VTK's own vtkColorTransferFunction and vtkPiecewiseFunction: the
reference for ugvr's colour maps (colormap_vtk_test.cpp).

usage: vtk_colormap_reference.py PRESETS.json OUT.txt SAMPLES

For each preset with RGBPoints, SAMPLES values spread evenly over the nodes' range and a little beyond it;
writes "color INDEX X R G B" lines and, for presets with Points, "opacity INDEX X A" lines (INDEX counts the
presets with RGBPoints, in file order). The presets are set up as ParaView applies them: ColorSpace as given
(Lab when absent), HSVWrap off unless the preset turns it on.
"""
import json
import sys

import vtk

SPACES = {"rgb": "SetColorSpaceToRGB", "hsv": "SetColorSpaceToHSV", "lab": "SetColorSpaceToLab",
          "cielab": "SetColorSpaceToLab", "diverging": "SetColorSpaceToDiverging", "step": "SetColorSpaceToStep"}


def sample_xs(lo, hi, n):
    span = hi - lo if hi > lo else 1.0
    a, b = lo - 0.05 * span, hi + 0.05 * span
    return [a + (b - a) * i / (n - 1) for i in range(n)]


def main():
    presets_path, out_path, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
    with open(presets_path) as f:
        presets = json.load(f)
    lines = []
    index = 0
    for p in presets:
        if "RGBPoints" not in p:
            continue
        ctf = vtk.vtkColorTransferFunction()
        getattr(ctf, SPACES[p.get("ColorSpace", "Lab").lower()])()
        ctf.SetHSVWrap(1 if p.get("HSVWrap", 0) else 0)
        pts = p["RGBPoints"]
        for k in range(0, len(pts), 4):
            ctf.AddRGBPoint(pts[k], pts[k + 1], pts[k + 2], pts[k + 3])
        xs = pts[0::4]
        for x in sample_xs(min(xs), max(xs), n):
            r, g, b = ctf.GetColor(x)
            lines.append("color %d %.17g %.17g %.17g %.17g" % (index, x, r, g, b))
        if "Points" in p:
            pwf = vtk.vtkPiecewiseFunction()
            op = p["Points"]
            for k in range(0, len(op), 4):
                pwf.AddPoint(op[k], op[k + 1], op[k + 2], op[k + 3])
            xs = op[0::4]
            for x in sample_xs(min(xs), max(xs), n):
                lines.append("opacity %d %.17g %.17g" % (index, x, pwf.GetValue(x)))
        index += 1
    with open(out_path, "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
