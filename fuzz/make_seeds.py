#!/usr/bin/python3
"""Writes the part of the fuzz seed corpora that is generated: small pieces of the real ONERA M6 file
(data/onera-m6-small.vtu), written by VTK's own writers in the formats users meet most, and the boundary surface
of one piece as .vtp, .stl and .obj, and the piece as Gmsh .msh 2.2 and 4.1, ASCII and binary (written by meshio,
python3-meshio, from the piece's .vtu), and as Exodus II (VTK's Exodus writer: one step, and a small grid of every
volume cell type with a point and a cell field). The rest of the seeds are copies of tests/fixtures/mesh-io files,
of the files tests/io/make_surface_files.py writes, and hand-written scenes and surfaces, committed as they are.
The CGNS seeds (fuzz/corpus/cgns) are written by the CGNS library itself, not here:
  build/tests/io/ugvr_make_cgns_seeds data/onera-m6-small.vtu tests/fixtures/mesh-io/mixed-ascii.vtu fuzz/corpus/cgns
and the Exodus seeds with side sets (VTK's writer writes none) by the Exodus library:
  build/tests/io/ugvr_make_exodus_seeds fuzz/corpus/exodus

Usage: /usr/bin/python3 fuzz/make_seeds.py   (deterministic for a given VTK version; output committed)
"""
import os

import vtk

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def onera_piece(first, count):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(os.path.join(ROOT, "data", "onera-m6-small.vtu"))
    r.Update()
    ids = vtk.vtkIdList()
    for c in range(first, first + count):
        ids.InsertNextId(c)
    ex = vtk.vtkExtractCells()
    ex.SetInputConnection(r.GetOutputPort())
    ex.SetCellList(ids)
    ex.Update()
    g = ex.GetOutput()
    # Keep two arrays (a scalar and a vector) so the files stay small.
    pd = g.GetPointData()
    for name in [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]:
        if name not in ("Cp", "U"):
            pd.RemoveArray(name)
    return g


def write_xml(w, data, path, mode, compress):
    """Writes `data` with the VTK XML writer `w` in one storage mode (raw appended data), compressed or not."""
    w.SetFileName(path)
    w.SetInputData(data)
    {"appended": w.SetDataModeToAppended, "binary": w.SetDataModeToBinary, "ascii": w.SetDataModeToAscii}[mode]()
    if mode == "appended":
        w.EncodeAppendedDataOff()
    if compress:
        w.SetCompressorTypeToZLib()
    else:
        w.SetCompressorTypeToNone()
    w.Write()


def write_vtu(g, path, mode, compress):
    write_xml(vtk.vtkXMLUnstructuredGridWriter(), g, path, mode, compress)


def write_surface(g, directory):
    """The piece's boundary triangles (with its Cp and U) in every surface format."""
    surface = vtk.vtkGeometryFilter()
    surface.SetInputData(g)
    surface.Update()
    s = surface.GetOutput()
    for name, mode, compress in (("appended-raw-zlib", "appended", True), ("binary-none", "binary", False),
                                 ("ascii", "ascii", False)):
        write_xml(vtk.vtkXMLPolyDataWriter(), s, os.path.join(directory["vtp"], f"onera-surface-{name}.vtp"), mode,
                  compress)
    for kind in ("ascii", "binary"):
        w = vtk.vtkSTLWriter()
        w.SetFileName(os.path.join(directory["stl"], f"onera-surface-{kind}.stl"))
        w.SetInputData(s)
        w.SetFileTypeToASCII() if kind == "ascii" else w.SetFileTypeToBinary()
        w.Write()
    w = vtk.vtkOBJWriter()
    w.SetFileName(os.path.join(directory["obj"], "onera-surface.obj"))
    w.SetInputData(s)
    w.Write()


def write_msh(vtu_path, directory):
    """The .vtu at `vtu_path` as Gmsh .msh 2.2 and 4.1, ASCII and binary, by meshio (skipped without it)."""
    try:
        import meshio
    except ImportError:
        print("make_seeds: python3-meshio not installed, no .msh seeds written")
        return
    import warnings
    mesh = meshio.read(vtu_path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for fmt, version in (("gmsh22", "22"), ("gmsh", "41")):
            for binary in (False, True):
                name = "onera-piece-%s-%s.msh" % (version, "binary" if binary else "ascii")
                meshio.write(os.path.join(directory, name), mesh, file_format=fmt, binary=binary)


def write_exodus(g, path):
    w = vtk.vtkExodusIIWriter()
    w.SetFileName(path)
    w.SetInputData(g)
    w.WriteAllTimeStepsOff()
    w.Write()


def every_volume_cell():
    """One unit block of each volume cell type side by side (blocks of their own in Exodus), a cell field."""
    append = vtk.vtkAppendFilter()
    for k, cell in enumerate((vtk.VTK_HEXAHEDRON, vtk.VTK_WEDGE, vtk.VTK_PYRAMID, vtk.VTK_TETRA, vtk.VTK_QUADRATIC_TETRA)):
        src = vtk.vtkCellTypeSource()
        src.SetCellType(cell)
        src.SetBlocksDimensions(1, 1, 1)
        move = vtk.vtkTransformFilter()
        t = vtk.vtkTransform()
        t.Translate(1.5 * k, 0, 0)
        move.SetTransform(t)
        move.SetInputConnection(src.GetOutputPort())
        append.AddInputConnection(move.GetOutputPort())
    append.Update()
    g = vtk.vtkUnstructuredGrid()
    g.DeepCopy(append.GetOutput())
    c = vtk.vtkDoubleArray()
    c.SetName("c")
    for i in range(g.GetNumberOfCells()):
        c.InsertNextValue(i)
    g.GetCellData().AddArray(c)
    return g


def write_vtk(g, path, binary, version42):
    w = vtk.vtkUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(g)
    if binary:
        w.SetFileTypeToBinary()
    else:
        w.SetFileTypeToASCII()
    if version42:
        w.SetFileVersion(42)
    w.Write()


g = onera_piece(1000, 24)
vtu = os.path.join(HERE, "corpus", "vtu")
vtk_dir = os.path.join(HERE, "corpus", "vtk")
os.makedirs(vtu, exist_ok=True)
os.makedirs(vtk_dir, exist_ok=True)
write_vtu(g, os.path.join(vtu, "onera-piece-appended-raw-zlib.vtu"), "appended", True)
write_vtu(g, os.path.join(vtu, "onera-piece-binary-none.vtu"), "binary", False)
write_vtu(g, os.path.join(vtu, "onera-piece-ascii.vtu"), "ascii", False)
write_vtk(g, os.path.join(vtk_dir, "onera-piece-binary-51.vtk"), True, False)
write_vtk(g, os.path.join(vtk_dir, "onera-piece-ascii-42.vtk"), False, True)
surfaces = {kind: os.path.join(HERE, "corpus", kind) for kind in ("vtp", "stl", "obj")}
for d in surfaces.values():
    os.makedirs(d, exist_ok=True)
write_surface(onera_piece(1000, 6), surfaces)
msh = os.path.join(HERE, "corpus", "msh")
os.makedirs(msh, exist_ok=True)
write_msh(os.path.join(vtu, "onera-piece-appended-raw-zlib.vtu"), msh)  # fewer cells: an ASCII STL is 20 times the size of the .vtu
exodus = os.path.join(HERE, "corpus", "exodus")
os.makedirs(exodus, exist_ok=True)
write_exodus(onera_piece(1000, 6), os.path.join(exodus, "onera-piece.exo"))
write_exodus(every_volume_cell(), os.path.join(exodus, "every-volume-cell.exo"))
