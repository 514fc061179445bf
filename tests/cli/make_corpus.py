#!/usr/bin/python3
"""Writes the bad-input corpus of the command-line tests (tests/cli/corpus/), deterministic, committed.

Usage: /usr/bin/python3 tests/cli/make_corpus.py

Two kinds of files:
- real ones: a 24-tetrahedron piece of the ONERA M6 mesh (data/onera-m6-small.vtu) written by VTK's own writers
  in the file's own format (appended raw data, zlib, UInt64 headers) and as legacy binary .vtk, then truncated
  and with bytes flipped at chosen places;
- hand-written ones: a tiny ASCII grid edited one way per case (every value, structure and format problem).
cases.json says what `ugvr render` must answer for each; cli_test.cpp runs them. The test also truncates and
flips the whole data/onera-m6-small.vtu at run time (too big to commit in many copies).
"""
import base64
import os
import shutil
import struct
import zlib

import vtk

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
OUT = os.path.join(HERE, "corpus")
GOOD = os.path.join(OUT, "good")
MESH = os.path.join(OUT, "mesh")
ODD = os.path.join(OUT, "odd")
SCENES = os.path.join(OUT, "scenes")


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(path, "wb") as f:
        f.write(data)


# ------------------------------------------------------------------------------------------ the real piece
def onera_piece():
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(os.path.join(ROOT, "data", "onera-m6-small.vtu"))
    r.Update()
    ids = vtk.vtkIdList()
    for c in range(1000, 1024):
        ids.InsertNextId(c)
    ex = vtk.vtkExtractCells()
    ex.SetInputConnection(r.GetOutputPort())
    ex.SetCellList(ids)
    ex.Update()
    g = ex.GetOutput()
    pd = g.GetPointData()
    for name in [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]:
        if name not in ("Cp", "U"):
            pd.RemoveArray(name)
    g.GetCellData().RemoveArray("vtkOriginalCellIds")
    return g


def write_vtu(g, path):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(g)
    w.SetDataModeToAppended()
    w.EncodeAppendedDataOff()
    w.SetCompressorTypeToZLib()
    w.SetHeaderTypeToUInt64()
    w.Write()


def write_vtk(g, path):
    w = vtk.vtkUnstructuredGridWriter()
    w.SetFileName(path)
    w.SetInputData(g)
    w.SetFileTypeToBinary()
    w.Write()


piece = onera_piece()
if os.path.isdir(OUT):
    shutil.rmtree(OUT)
write_vtu(piece, os.path.join(GOOD, "onera-piece.vtu"))
write_vtk(piece, os.path.join(GOOD, "onera-piece.vtk"))
b = piece.GetBounds()
centre = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
size = max(b[1] - b[0], b[3] - b[2], b[5] - b[4])
print("piece bounds", b)

GOOD_SCENE = """{
  "field": "Cp",
  "width": 32, "height": 24,
  "background": [0.2, 0.4, 0.6],
  "camera": {"position": [%.6f, %.6f, %.6f], "focal_point": [%.6f, %.6f, %.6f], "view_up": [0, 0, 1], "view_angle_deg": 30},
  "transfer_function": {
    "color_points": [[-0.3, 0.2, 0.3, 0.8], [0.0, 0.9, 0.9, 0.9], [0.5, 0.8, 0.1, 0.1]],
    "opacity_points": [[-0.3, 1.0], [0.0, 0.3], [0.5, 1.0]],
    "unit_distance": %.6f
  }
}
""" % (centre[0], centre[1] - 3 * size, centre[2] + size, centre[0], centre[1], centre[2], size / 4)
write(os.path.join(GOOD, "scene.json"), GOOD_SCENE)

real = open(os.path.join(GOOD, "onera-piece.vtu"), "rb").read()
appended = real.index(b"_", real.index(b"<AppendedData")) + 1
# Truncations: inside the XML, just after the '_' marker, inside the first compressed block, in the last array.
write(os.path.join(MESH, "real-truncated-in-xml.vtu"), real[:700])
write(os.path.join(MESH, "real-truncated-after-marker.vtu"), real[:appended + 3])
write(os.path.join(MESH, "real-truncated-in-block.vtu"), real[:appended + 200])
write(os.path.join(MESH, "real-truncated-near-end.vtu"), real[:len(real) - 40])


def flipped(data, pos, mask=0xFF):
    d = bytearray(data)
    d[pos] ^= mask
    return bytes(d)


# Flipped bytes: the zlib header of the first block, the middle of its deflate stream, the block header's
# declared size (its high byte: an absurd size), the Adler-32 checksum at the end of the first stream.
hdr = struct.unpack_from("<QQQQ", real, appended)  # blocks, block size, last size, compressed size of block 0
first_stream = appended + 8 * (3 + hdr[0])
write(os.path.join(MESH, "real-flipped-zlib-header.vtu"), flipped(real, first_stream))
write(os.path.join(MESH, "real-flipped-deflate-data.vtu"), flipped(real, first_stream + hdr[3] // 2, 0x55))
write(os.path.join(MESH, "real-flipped-block-size.vtu"), flipped(real, appended + 8 + 6, 0x40))
write(os.path.join(MESH, "real-flipped-adler.vtu"), flipped(real, first_stream + hdr[3] - 1, 0x01))
# A flipped byte in the XML: an attribute name, the end tag of an element.
xml_flip = real.index(b"NumberOfPoints")
write(os.path.join(MESH, "real-flipped-xml-attribute.vtu"), flipped(real, xml_flip + 2, 0x20))
write(os.path.join(MESH, "real-flipped-xml-tag.vtu"), real.replace(b"</Points>", b"</Pointz>", 1))

legacy = open(os.path.join(GOOD, "onera-piece.vtk"), "rb").read()
cells_at = legacy.index(b"CELLS")
write(os.path.join(MESH, "real-legacy-truncated.vtk"), legacy[:cells_at + 60])
write(os.path.join(MESH, "real-legacy-flipped-keyword.vtk"), flipped(legacy, legacy.index(b"CELL_TYPES"), 0x01))
write(os.path.join(MESH, "real-legacy-points-count.vtk"), legacy.replace(b"POINTS 92", b"POINTS 9200", 1))

# ------------------------------------------------------------------------------------------ hand-written
# Two tetrahedra sharing the face (1, 2, 3); a point array s (linear: s = x + y + z) and a cell array c.
POINTS = "0 0 0  1 0 0  0 1 0  0 0 1  1 1 1"
CONN = "0 1 2 3  1 2 3 4"
OFFS = "4 8"
TYPES = "10 10"
S = "0 1 1 1 3"
C = "5 7"


def tiny(points=POINTS, conn=CONN, offs=OFFS, types=TYPES, s=S, c=C, npts=5, ncells=2, conn_type="Int64",
         file_type="UnstructuredGrid", root="UnstructuredGrid", extra_attr="", points_fmt='format="ascii"'):
    return f"""<?xml version="1.0"?>
<VTKFile type="{file_type}" version="1.0" byte_order="LittleEndian" header_type="UInt64"{extra_attr}>
  <{root}>
    <Piece NumberOfPoints="{npts}" NumberOfCells="{ncells}">
      <PointData Scalars="s">
        <DataArray type="Float64" Name="s" format="ascii">{s}</DataArray>
      </PointData>
      <CellData>
        <DataArray type="Float32" Name="c" format="ascii">{c}</DataArray>
      </CellData>
      <Points>
        <DataArray type="Float64" NumberOfComponents="3" {points_fmt}>{points}</DataArray>
      </Points>
      <Cells>
        <DataArray type="{conn_type}" Name="connectivity" format="ascii">{conn}</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">{offs}</DataArray>
        <DataArray type="UInt8" Name="types" format="ascii">{types}</DataArray>
      </Cells>
    </Piece>
  </{root}>
</VTKFile>
"""


write(os.path.join(GOOD, "tiny.vtu"), tiny())
cases = {
    "nan-coordinate.vtu": tiny(points="0 0 0  1 0 0  0 nan 0  0 0 1  1 1 1"),
    "inf-coordinate.vtu": tiny(points="0 0 0  1 0 0  0 1 0  0 0 -inf  1 1 1"),
    "nan-scalar.vtu": tiny(s="0 1 nan 1 3"),
    "inf-scalar.vtu": tiny(s="0 1 1 inf 3"),
    "nan-cell-scalar.vtu": tiny(c="5 nan"),
    "negative-index.vtu": tiny(conn="0 1 2 3  1 2 -3 4"),
    "index-out-of-range.vtu": tiny(conn="0 1 2 3  1 2 3 5"),
    "huge-index.vtu": tiny(conn="0 1 2 3  1 2 3 9223372036854775807"),
    "wrong-vertex-count.vtu": tiny(conn="0 1 2 3  1 2 3 4 0", offs="4 9"),
    "offsets-decrease.vtu": tiny(offs="4 3"),
    "offsets-overrun.vtu": tiny(offs="4 9"),
    "offsets-short.vtu": tiny(offs="4"),
    "points-short.vtu": tiny(points="0 0 0  1 0 0  0 1 0  0 0 1  1 1"),
    "point-array-short.vtu": tiny(s="0 1 1 1"),
    "point-array-long.vtu": tiny(s="0 1 1 1 3 4"),
    "cell-array-short.vtu": tiny(c="5"),
    "unknown-cell-type.vtu": tiny(types="10 99"),
    "cell-type-256.vtu": tiny(types="10 256"),
    "bad-number.vtu": tiny(s="0 1 1.5x 1 3"),
    "float-connectivity.vtu": tiny(conn_type="Float32"),
    "unsupported-compressor.vtu": tiny(extra_attr=' compressor="vtkBZip2DataCompressor"',
                                       points_fmt='format="binary"', points="AAAAAAAAAAA="),
    "polydata.vtu": tiny(file_type="PolyData", root="PolyData"),
    "imagedata.vtu": tiny(file_type="ImageData", root="ImageData"),
    "declared-points-huge.vtu": tiny(npts=10**12),
    "declared-cells-huge.vtu": tiny(ncells=4 * 10**15),
    "malformed-xml-unclosed.vtu": tiny().replace("</DataArray>\n      </Points>", "\n      </Points>", 1),
    "malformed-xml-garbage.vtu": tiny().replace("<Cells>", "<Cells <<>", 1),
    "not-xml.vtu": "this is not a mesh file\n",
    "empty.vtu": "",
    "binary-garbage.vtu": bytes(range(256)) * 4,
}

# Binary (inline base64) variants: header UInt64 = byte count, then the data.
def b64_block(raw):
    return base64.b64encode(struct.pack("<Q", len(raw)) + raw).decode()


pts = struct.pack("<15d", *[float(v) for v in POINTS.split()])
cases["invalid-base64.vtu"] = tiny(points_fmt='format="binary"', points=b64_block(pts)[:40] + "!!!!" + b64_block(pts)[44:])
cases["base64-truncated.vtu"] = tiny(points_fmt='format="binary"', points=b64_block(pts)[:60])
cases["base64-size-mismatch.vtu"] = tiny(points_fmt='format="binary"',
                                         points=base64.b64encode(struct.pack("<Q", 10**9) + pts).decode())


# zlib-compressed inline binary: header = [blocks, block size, last block size, compressed sizes...].
def zlib_block(raw, declared=None, stream=None):
    comp = stream if stream is not None else zlib.compress(raw)
    size = len(raw) if declared is None else declared
    return base64.b64encode(struct.pack("<QQQQ", 1, size, size, len(comp)) + comp).decode()


Z = ' compressor="vtkZLibDataCompressor"'
cases["zlib-corrupt-stream.vtu"] = tiny(extra_attr=Z, points_fmt='format="binary"',
                                        points=zlib_block(pts, stream=bytes(b ^ 0x5A for b in zlib.compress(pts))))
# A decompression bomb: 64 MiB of zeros compress to 64 KiB; the header declares the 120 bytes the points need.
bomb = zlib.compress(bytes(64 << 20), 9)
cases["zlib-bomb.vtu"] = tiny(extra_attr=Z, points_fmt='format="binary"', points=zlib_block(pts, stream=bomb))
cases["zlib-declared-huge.vtu"] = tiny(extra_attr=Z, points_fmt='format="binary"', points=zlib_block(pts, declared=1 << 40))

# Appended raw data that ends early (no closing tag either).
app = tiny(points_fmt='format="appended" offset="0"', points="").replace(
    "</VTKFile>", '<AppendedData encoding="raw">\n_').encode() + struct.pack("<Q", len(pts)) + pts[:50]
cases["appended-truncated.vtu"] = app
app2 = tiny(points_fmt='format="appended" offset="0"', points="").replace(
    "</VTKFile>", '<AppendedData encoding="raw">\n_').encode() + struct.pack("<Q", len(pts)) + pts[:50] + \
    b"\n</AppendedData>\n</VTKFile>\n"
cases["appended-short.vtu"] = app2
cases["appended-offset-beyond.vtu"] = tiny(points_fmt='format="appended" offset="99999"', points="").replace(
    "</VTKFile>", '<AppendedData encoding="raw">\n_').encode() + struct.pack("<Q", len(pts)) + pts + \
    b"\n</AppendedData>\n</VTKFile>\n"

for name, data in cases.items():
    write(os.path.join(MESH, name), data)

# Legacy .vtk, hand-written.
LEGACY = """# vtk DataFile Version 4.2
tiny
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 5 double
0 0 0  1 0 0  0 1 0  0 0 1  1 1 1
CELLS 2 10
4 0 1 2 3
4 1 2 3 4
CELL_TYPES 2
10
10
POINT_DATA 5
SCALARS s double 1
LOOKUP_TABLE default
0 1 1 1 3
"""
write(os.path.join(GOOD, "tiny.vtk"), LEGACY)
legacy_cases = {
    "legacy-nan-coordinate.vtk": LEGACY.replace("0 0 1  1 1 1", "0 0 nan  1 1 1"),
    "legacy-index-out-of-range.vtk": LEGACY.replace("4 1 2 3 4", "4 1 2 3 7"),
    "legacy-wrong-vertex-count.vtk": LEGACY.replace("CELLS 2 10\n4 0 1 2 3\n4 1 2 3 4", "CELLS 2 11\n4 0 1 2 3\n5 1 2 3 4 0"),
    "legacy-unknown-cell-type.vtk": LEGACY.replace("10\n10\nPOINT", "10\n99\nPOINT"),
    "legacy-short-scalars.vtk": LEGACY.replace("0 1 1 1 3\n", "0 1 1\n"),
    "legacy-polydata.vtk": LEGACY.replace("UNSTRUCTURED_GRID", "POLYDATA"),
    "legacy-bad-header.vtk": LEGACY.replace("# vtk DataFile Version 4.2", "# vtk DataFeil Version 4.2"),
    "legacy-bad-number.vtk": LEGACY.replace("0 1 0  0 0 1", "0 1 0  0 0 1e"),
    "legacy-declared-huge.vtk": LEGACY.replace("POINTS 5 double", "POINTS 900000000000 double"),
    "legacy-unknown-type.vtk": LEGACY.replace("POINTS 5 double", "POINTS 5 quaternion"),
}
for name, data in legacy_cases.items():
    write(os.path.join(MESH, name), data)
write(os.path.join(MESH, "unknown-format.dat"), "solid cube\n  facet normal 0 0 1\n")

# ------------------------------------------------------------------------------------------ odd but legal
flat = "0 0 0  1 0 0  0 1 0  1 1 0  2 2 0"  # every point on z = 0: both tetrahedra flat
write(os.path.join(ODD, "all-degenerate.vtu"), tiny(points=flat))
write(os.path.join(ODD, "duplicate-points.vtu"), tiny(conn="0 1 2 2  1 1 3 3"))
write(os.path.join(ODD, "duplicate-points-one-good.vtu"), tiny(conn="0 1 2 3  1 1 3 3"))
write(os.path.join(ODD, "only-unsupported-cells.vtu"), tiny(conn="0 1 2  1 2 3", offs="3 6", types="5 5"))
write(os.path.join(ODD, "no-cells.vtu"), tiny(conn="", offs="", types="", c="", ncells=0))
write(os.path.join(ODD, "no-points-no-cells.vtu"), tiny(points="", conn="", offs="", types="", s="", c="", npts=0, ncells=0))

# ------------------------------------------------------------------------------------------ scenes
TINY_SCENE = {
    "field": "s",
    "width": 24, "height": 16,
    "background": [0.2, 0.4, 0.6],
    "camera": {"position": [3, -4, 2.5], "focal_point": [0.4, 0.4, 0.4], "view_up": [0, 0, 1], "view_angle_deg": 30},
    "transfer_function": {"color_points": [[0, 0.1, 0.2, 0.9], [3, 0.9, 0.3, 0.1]],
                          "opacity_points": [[0, 0.5], [3, 1.0]], "unit_distance": 0.5},
}
import copy
import json


def scene_with(edit):
    s = copy.deepcopy(TINY_SCENE)
    edit(s)
    return json.dumps(s, indent=1) + "\n"


write(os.path.join(GOOD, "tiny.json"), scene_with(lambda s: None))
# Colours from a built-in map over a given range; colours and opacity from a ParaView preset file beside it.
write(os.path.join(GOOD, "tiny-colormap.json"),
      scene_with(lambda s: (s.update({"colormap": {"name": "Viridis (matplotlib)", "range": [0, 3]}}),
                            s["transfer_function"].pop("color_points"))))
write(os.path.join(GOOD, "tiny-preset.json"),
      scene_with(lambda s: (s.update({"colormap": {"preset": "maps.json", "name": "Ramp"}}), s.pop("transfer_function"))))
write(os.path.join(GOOD, "maps.json"), json.dumps([
    {"Name": "Ramp", "ColorSpace": "Diverging", "RGBPoints": [0, 0.23, 0.3, 0.75, 1, 0.7, 0.02, 0.15],
     "Points": [0, 0.2, 0.5, 0, 0.6, 0.5, 0.3, 0.4, 1, 1, 0.5, 0], "NanColor": [1, 1, 0]}], indent=1) + "\n")


def setp(path, value):
    def edit(s):
        keys = path.split(".")
        d = s
        for k in keys[:-1]:
            d = d[k]
        d[keys[-1]] = value
    return edit


def delp(path):
    def edit(s):
        keys = path.split(".")
        d = s
        for k in keys[:-1]:
            d = d[k]
        del d[keys[-1]]
    return edit


scenes = {
    "missing-camera.json": delp("camera"),
    "missing-position.json": delp("camera.position"),
    "missing-transfer-function.json": delp("transfer_function"),
    "missing-opacity-points.json": delp("transfer_function.opacity_points"),
    "width-string.json": setp("width", "wide"),
    "width-float.json": setp("width", 32.5),
    "camera-array.json": setp("camera", [1, 2, 3]),
    "position-two-numbers.json": setp("camera.position", [1, 2]),
    "position-string-component.json": setp("camera.position", [1, "2", 3]),
    "width-zero.json": setp("width", 0),
    "height-negative.json": setp("height", -16),
    "width-huge.json": setp("width", 1000000),
    "image-too-many-pixels.json": lambda s: (setp("width", 16384)(s), setp("height", 16384)(s)),
    "width-beyond-int.json": setp("width", 1e12),
    "unit-distance-zero.json": setp("transfer_function.unit_distance", 0),
    "unit-distance-negative.json": setp("transfer_function.unit_distance", -0.5),
    "negative-opacity.json": setp("transfer_function.opacity_points", [[0, 0.5], [3, -0.25]]),
    "empty-color-points.json": setp("transfer_function.color_points", []),
    "empty-opacity-points.json": setp("transfer_function.opacity_points", []),
    "color-out-of-range.json": setp("transfer_function.color_points", [[0, 0.1, 1.5, 0.9]]),
    "unsorted-points.json": setp("transfer_function.opacity_points", [[3, 0.5], [0, 1.0]]),
    "eye-at-focal-point.json": setp("camera.position", [0.4, 0.4, 0.4]),
    "view-up-parallel.json": setp("camera.view_up", [2.6, -4.4, 2.1]),
    "view-up-zero.json": setp("camera.view_up", [0, 0, 0]),
    "view-angle-zero.json": setp("camera.view_angle_deg", 0),
    "view-angle-180.json": setp("camera.view_angle_deg", 180),
    "view-angle-negative.json": setp("camera.view_angle_deg", -30),
    "unknown-field.json": setp("field", "pressure"),
    "field-number.json": setp("field", 7),
    "component-word.json": setp("component", "first"),
    "component-too-big.json": setp("component", 3),
    "frames-zero.json": setp("orbit", {"frames": 0, "azimuth_deg": 10}),
    "background-out-of-range.json": setp("background", [0, 0, 2]),
    "parallel-not-bool.json": setp("camera.parallel", "yes"),
    "surfaces-number.json": setp("surfaces", 3),
    "surfaces-empty-source.json": setp("surfaces", {"source": ""}),
    "surfaces-color-word.json": setp("surfaces", {"source": "walls", "color": "red"}),
    "surfaces-color-out-of-range.json": setp("surfaces", {"color": [0.5, 1.5, 0.5]}),
    "surfaces-negative-diffuse.json": setp("surfaces", {"diffuse": -0.5}),
    "surfaces-edges-word.json": setp("surfaces", {"edges": "thin"}),
    "surfaces-edges-zero-width.json": setp("surfaces", {"edges": {"width": 0}}),
    "surfaces-missing-file.json": setp("surfaces", {"source": "no-such-wing.stl"}),
    "surfaces-unknown-type.json": setp("surfaces", {"source": "tiny.json"}),
    "colormap-unknown.json": lambda s: (setp("colormap", "no-such-map")(s), delp("transfer_function.color_points")(s)),
    "colormap-with-color-points.json": setp("colormap", "viridis"),
    "colormap-no-opacity.json": lambda s: (setp("colormap", "viridis")(s), delp("transfer_function")(s)),
    "colormap-missing-preset.json": lambda s: (setp("colormap", {"preset": "no-such-maps.json"})(s),
                                               delp("transfer_function.color_points")(s)),
    "colormap-bad-range.json": lambda s: (setp("colormap", {"name": "jet", "range": [3, 0]})(s),
                                          delp("transfer_function.color_points")(s)),
}
for name, edit in scenes.items():
    write(os.path.join(SCENES, name), scene_with(edit))
write(os.path.join(SCENES, "not-json.json"), '{"field": "s", "camera": {"position": [1, 2, 3],\n')
write(os.path.join(SCENES, "json-trailing-garbage.json"), scene_with(lambda s: None) + "}\n")
write(os.path.join(SCENES, "not-an-object.json"), "[1, 2, 3]\n")
write(os.path.join(SCENES, "empty.json"), "")
write(os.path.join(SCENES, "number-overflow.json"), scene_with(lambda s: None).replace('"width": 24', '"width": 1e999'))
write(os.path.join(SCENES, "unknown-keys.json"), scene_with(lambda s: (s.update({"colour": "red"}), s["camera"].update({"zoom": 2}))))
# Time series (.pvd, patterns) and Gmsh files: bad ones, and a good series of two steps of tiny.vtu.
SERIES = os.path.join(OUT, "series")


def pvd(datasets):
    rows = "".join('    <DataSet %s/>\n' % d for d in datasets)
    return '<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n  <Collection>\n%s  </Collection>\n</VTKFile>\n' % rows


write(os.path.join(SERIES, "step_2.vtu"), tiny())
write(os.path.join(SERIES, "step_10.vtu"), tiny(s="0 1 1 1 2"))
write(os.path.join(SERIES, "good.pvd"), pvd(['timestep="0" file="step_2.vtu"', 'timestep="0.5" file="step_10.vtu"']))
write(os.path.join(SERIES, "missing-file.pvd"), pvd(['timestep="0" file="step_2.vtu"', 'timestep="1" file="nowhere.vtu"']))
write(os.path.join(SERIES, "bad-timestep.pvd"), pvd(['timestep="soon" file="step_2.vtu"']))
write(os.path.join(SERIES, "no-datasets.pvd"), pvd([]))
write(os.path.join(SERIES, "nested.pvd"), pvd(['file="good.pvd"']))
TINY_MSH = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n" \
           "$Elements\n1\n1 4 0 1 2 3 4\n$EndElements\n"
write(os.path.join(SERIES, "unknown-node.msh"), TINY_MSH.replace("1 4 0 1 2 3 4", "1 4 0 1 2 3 9"))
write(os.path.join(SERIES, "truncated.msh"), TINY_MSH[:TINY_MSH.index("3 0 1 0")])
write(os.path.join(SERIES, "version-3.msh"), TINY_MSH.replace("2.2 0 8", "3.0 0 8"))
print("corpus:", sum(len(fs) for _, _, fs in os.walk(OUT)), "files")
