#!/usr/bin/python3
"""Writes a volume mesh's walls with VTK's own filters and writers, for the surface-file tests (python3-vtk9).

Usage: /usr/bin/python3 write_walls.py MESH.vtu OUTPUT_DIR

VTK extracts the boundary (vtkDataSetSurfaceFilter) and this script keeps the faces not lying in a plane of the
bounding box (docs/scene-format.md's walls), an extraction independent of ugvr's. Writes walls.vtp
(vtkXMLPolyDataWriter, appended and zlib-compressed, with the point data), walls.stl (vtkSTLWriter, binary:
float32 coordinates), walls.obj (vtkOBJWriter: no field) and walls-cells.vtp (the point data averaged onto the
triangles by vtkPointDataToCellData: cell data only).
"""
import os
import sys

import vtk

mesh, out = sys.argv[1:3]
reader = vtk.vtkXMLUnstructuredGridReader()
reader.SetFileName(mesh)
reader.Update()
grid = reader.GetOutput()
surface = vtk.vtkDataSetSurfaceFilter()
surface.SetInputData(grid)
surface.Update()
boundary = surface.GetOutput()

lo, hi = grid.GetBounds()[0::2], grid.GetBounds()[1::2]
tol = 1e-6 * max(h - l for l, h in zip(lo, hi))
points = boundary.GetPoints()
walls = vtk.vtkCellArray()
for c in range(boundary.GetNumberOfCells()):
    ids = boundary.GetCell(c).GetPointIds()
    corners = [points.GetPoint(ids.GetId(k)) for k in range(ids.GetNumberOfIds())]
    in_plane = any(all(abs(p[a] - plane) <= tol for p in corners) for a in range(3) for plane in (lo[a], hi[a]))
    if not in_plane:
        walls.InsertNextCell(ids)
result = vtk.vtkPolyData()
result.SetPoints(points)
result.SetPolys(walls)
result.GetPointData().ShallowCopy(boundary.GetPointData())
clean = vtk.vtkCleanPolyData()  # drops the far field's points; merges nothing (tolerance 0)
clean.SetInputData(result)
clean.PointMergingOff()
clean.Update()
walls_pd = clean.GetOutput()

vtp = vtk.vtkXMLPolyDataWriter()
vtp.SetFileName(os.path.join(out, "walls.vtp"))
vtp.SetInputData(walls_pd)
vtp.SetDataModeToAppended()
vtp.SetCompressorTypeToZLib()
vtp.Write()
stl = vtk.vtkSTLWriter()
stl.SetFileName(os.path.join(out, "walls.stl"))
stl.SetInputData(walls_pd)
stl.SetFileTypeToBinary()
stl.Write()
obj = vtk.vtkOBJWriter()
obj.SetFileName(os.path.join(out, "walls.obj"))
obj.SetInputData(walls_pd)
obj.Write()
print(walls_pd.GetNumberOfCells(), "walls")

to_cells = vtk.vtkPointDataToCellData()
to_cells.SetInputData(walls_pd)
to_cells.PassPointDataOff()
to_cells.Update()
cells_vtp = vtk.vtkXMLPolyDataWriter()
cells_vtp.SetFileName(os.path.join(out, "walls-cells.vtp"))
cells_vtp.SetInputData(to_cells.GetOutput())
cells_vtp.SetDataModeToBinary()
cells_vtp.Write()
