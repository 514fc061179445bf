#!/usr/bin/python3
"""Writes one small surface with VTK's own writers, for the surface-reader tests (python3-vtk9).

Usage: /usr/bin/python3 make_surface_files.py OUTPUT_DIR

Writes surface-{ascii,binary,appended,compressed}.vtp (vtkXMLPolyDataWriter), surface-{ascii,binary}.stl
(vtkSTLWriter), surface.obj and surface-normals.obj (vtkOBJWriter, the second with point normals and texture
coordinates, so that faces are written as v/vt/vn), and expected.json: the points, the triangles a reader must
give (polygons fanned, strips decomposed as vtkTriangleStrip does) and the point arrays.

Coordinates are multiples of 1/4, exact in float32 and in the writers' decimal text.
"""
import json
import sys

import vtk

POINTS = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0.5, 1.5, 0.25), (2, 0, 0), (2, 1, -0.5), (1.5, 2, 1)]
POLYS = [(3, 2, 4), (0, 1, 2, 3), (1, 5, 6, 2, 4), (2, 6, 7)]
STRIPS = [(1, 5, 2, 6), (0, 1, 3, 2, 4, 7)]
TEMPERATURE = [10.5, 11, 12, 13, 14, 15, 16, 17.25]
VELOCITY = [(3, 4, 0), (0, 0, 2), (1, 2, 2), (0, 0, 0), (6, 8, 0), (2, 3, 6), (4, 4, 7), (0, 0.75, 1)]


def fan(polygon):
    return [(polygon[0], polygon[i], polygon[i + 1]) for i in range(1, len(polygon) - 1)]


def decompose(strip):
    out = []
    for i in range(len(strip) - 2):
        a, b, c = strip[i], strip[i + 1], strip[i + 2]
        out.append((b, a, c) if i % 2 else (a, b, c))
    return out


def cells(lists):
    array = vtk.vtkCellArray()
    for ids in lists:
        array.InsertNextCell(len(ids), ids)
    return array


def polydata(polys, strips, extras=False):
    pd = vtk.vtkPolyData()
    points = vtk.vtkPoints()
    for p in POINTS:
        points.InsertNextPoint(p)
    pd.SetPoints(points)
    pd.SetPolys(cells(polys))
    pd.SetStrips(cells(strips))
    pd.SetVerts(cells([(0,)]))          # not read: a surface draws no vertices or lines
    pd.SetLines(cells([(0, 7)]))
    temperature = vtk.vtkDoubleArray()
    temperature.SetName("temperature")
    for v in TEMPERATURE:
        temperature.InsertNextValue(v)
    velocity = vtk.vtkFloatArray()
    velocity.SetName("velocity")
    velocity.SetNumberOfComponents(3)
    for v in VELOCITY:
        velocity.InsertNextTuple3(*v)
    pd.GetPointData().AddArray(temperature)
    pd.GetPointData().AddArray(velocity)
    if extras:
        normals = vtk.vtkFloatArray()
        normals.SetNumberOfComponents(3)
        tcoords = vtk.vtkFloatArray()
        tcoords.SetNumberOfComponents(2)
        for _ in POINTS:
            normals.InsertNextTuple3(0, 0, 1)
            tcoords.InsertNextTuple2(0.5, 0.5)
        pd.GetPointData().SetNormals(normals)
        pd.GetPointData().SetTCoords(tcoords)
    return pd


def write_vtp(out, name, pd, mode, compressed, header64):
    w = vtk.vtkXMLPolyDataWriter()
    w.SetFileName(f"{out}/{name}")
    w.SetInputData(pd)
    {"ascii": w.SetDataModeToAscii, "binary": w.SetDataModeToBinary, "appended": w.SetDataModeToAppended}[mode]()
    if mode == "appended":
        w.EncodeAppendedDataOff()
    if compressed:
        w.SetCompressorTypeToZLib()
    else:
        w.SetCompressorTypeToNone()
    if header64:
        w.SetHeaderTypeToUInt64()
    else:
        w.SetHeaderTypeToUInt32()
    assert w.Write() == 1


def main():
    out = sys.argv[1]
    pd = polydata(POLYS, STRIPS)
    write_vtp(out, "surface-ascii.vtp", pd, "ascii", False, False)
    write_vtp(out, "surface-binary.vtp", pd, "binary", True, False)
    write_vtp(out, "surface-appended.vtp", pd, "appended", False, True)
    write_vtp(out, "surface-compressed.vtp", pd, "appended", True, True)

    # vtkSTLWriter triangulates polygons its own way: give it triangles and strips only.
    triangles_only = [p for p in POLYS if len(p) == 3]
    stl = polydata(triangles_only, STRIPS)
    for kind in ("ascii", "binary"):
        w = vtk.vtkSTLWriter()
        w.SetFileName(f"{out}/surface-{kind}.stl")
        w.SetInputData(stl)
        w.SetFileTypeToASCII() if kind == "ascii" else w.SetFileTypeToBinary()
        assert w.Write() == 1

    for name, extras in (("surface.obj", False), ("surface-normals.obj", True)):
        w = vtk.vtkOBJWriter()
        w.SetFileName(f"{out}/{name}")
        w.SetInputData(polydata(POLYS, STRIPS, extras))
        assert w.Write() == 1

    triangles = [t for p in POLYS for t in fan(p)] + [t for s in STRIPS for t in decompose(s)]
    stl_triangles = [t for p in triangles_only for t in fan(p)] + [t for s in STRIPS for t in decompose(s)]
    expected = {
        "points": [list(map(float, p)) for p in POINTS],
        "triangles": triangles,
        "stlTriangles": stl_triangles,
        "temperature": TEMPERATURE,
        "velocity": [list(map(float, v)) for v in VELOCITY],
    }
    with open(f"{out}/expected.json", "w") as f:
        json.dump(expected, f, indent=1)


if __name__ == "__main__":
    main()
