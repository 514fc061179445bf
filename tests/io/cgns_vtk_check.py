#!/usr/bin/python3
"""Reads a CGNS file with VTK's own reader (vtkCGNSReader, python3-vtk9) and prints what it holds as JSON: the
points and cells of every block, the VTK cell types, and each point array's components and sum. The CGNS reader's
tests use it as an independent check that the files the CGNS library writes for them are CGNS as VTK reads it.

Usage: cgns_vtk_check.py FILE.cgns
"""
import json
import sys

import vtk

r = vtk.vtkCGNSReader()
r.SetFileName(sys.argv[1])
r.UpdateInformation()
r.EnableAllPointArrays()
r.Update()
out = {"points": 0, "cells": 0, "types": {}, "point_arrays": {}}
it = r.GetOutput().NewIterator()
it.InitTraversal()
while not it.IsDoneWithTraversal():
    b = it.GetCurrentDataObject()
    out["points"] += b.GetNumberOfPoints()
    out["cells"] += b.GetNumberOfCells()
    for c in range(b.GetNumberOfCells()):
        t = str(b.GetCellType(c))
        out["types"][t] = out["types"].get(t, 0) + 1
    pd = b.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        a = pd.GetArray(i)
        entry = out["point_arrays"].setdefault(a.GetName(), {"components": a.GetNumberOfComponents(), "sum": 0.0})
        entry["sum"] += sum(a.GetComponent(t, 0) for t in range(a.GetNumberOfTuples()))
    it.GoToNextItem()
print(json.dumps(out))
