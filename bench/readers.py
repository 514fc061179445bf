#!/usr/bin/python3
"""Reading speed of ugvr against VTK's own readers, the same files, interleaved in one run.

Writes SOURCE.vtu again in each variant the readers take (with VTK's writers, and meshio's for Gmsh), then, for
R rounds, reads each file with VTK's reader in a process of its own (reader.Update(), timed around it) and with
`ugvr render --stats` (its `read_ms`: the file to the in-memory grid, before tetrahedralisation and the scene),
alternating the two. Prints a Markdown table of medians: file size, VTK ms, ugvr ms, VTK / ugvr (above 1: ugvr
faster), and ugvr's `.pvtu` in P pieces against the single `.vtu` of the same encoding. The pieces are a
domain decomposition (recursive coordinate bisection of the cells, each piece with only its own points, as a
parallel solver writes them); VTK's vtkExtractUnstructuredGridPiece (ranges of cell ids) is timed as well.
Appended data are raw (not base64) unless the label says base64.

usage: bench/readers.py UGVR SOURCE.vtu [--rounds R] [--pieces P] [--threads N] [--work DIR] [--keep]
example: bench/readers.py build/apps/ugvr ../shared/data/onera-m6/onera-m6-large.vtu --rounds 5
"""
import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import vtk


def read_vtu(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def set_compressor(w, compressor):
    if compressor == "None":
        w.SetCompressorTypeToNone()
    else:
        getattr(w, "SetCompressorTypeTo" + compressor)()


def write_xml(grid, path, compressor, mode, encode=False):
    """VTK's .vtu writer; appended data raw unless `encode` (base64, VTK's default)."""
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetInputData(grid)
    w.SetFileName(path)
    set_compressor(w, compressor)
    getattr(w, "SetDataModeTo" + mode)()
    w.SetEncodeAppendedData(encode)
    if w.Write() != 1:
        sys.exit("writing %s failed" % path)


def extract_piece_pvtu(grid, path, pieces, compressor, encode):
    """VTK's own parallel writer over vtkExtractUnstructuredGridPiece: the pieces are ranges of cell ids, each with
    every point its cells use. On a mesh whose cells are not ordered in space (ONERA M6: far-field cells span the
    domain) each piece holds most of the points; kept to show that case, not what a solver writes."""
    extract = vtk.vtkExtractUnstructuredGridPiece()
    extract.SetInputData(grid)
    w = vtk.vtkXMLPUnstructuredGridWriter()
    w.SetInputConnection(extract.GetOutputPort())
    w.SetFileName(path)
    w.SetNumberOfPieces(pieces)
    w.SetStartPiece(0)
    w.SetEndPiece(pieces - 1)
    set_compressor(w, compressor)
    w.SetDataModeToAppended()
    w.SetEncodeAppendedData(encode)
    if w.Write() != 1:
        sys.exit("writing %s failed" % path)


def bisect_cells(centroids, ids, pieces):
    """Recursive coordinate bisection: `ids` split into `pieces` groups of (nearly) equal size, each cut across the
    longest side of its cells' centroids, as a solver's domain decomposition gives compact regions."""
    import numpy as np
    if pieces == 1:
        return [ids]
    c = centroids[ids]
    axis = int(np.argmax(c.max(axis=0) - c.min(axis=0)))
    left = pieces // 2
    cut = len(ids) * left // pieces
    order = np.argsort(c[:, axis], kind="stable")
    return (bisect_cells(centroids, np.sort(ids[order[:cut]]), left) +
            bisect_cells(centroids, np.sort(ids[order[cut:]]), pieces - left))


def piece_grid(grid, conn, offsets, types, cells):
    """The cells `cells` of the grid with only the points they use (renumbered), every array of the same type."""
    import numpy as np
    from vtk.util import numpy_support as ns
    sizes = offsets[1:][cells] - offsets[:-1][cells]
    starts = offsets[:-1][cells]
    gather = np.repeat(starts - np.concatenate(([0], np.cumsum(sizes)[:-1])), sizes) + np.arange(sizes.sum())
    used, local = np.unique(conn[gather], return_inverse=True)
    out = vtk.vtkUnstructuredGrid()
    pts = vtk.vtkPoints()
    pts.SetData(ns.numpy_to_vtk(np.ascontiguousarray(ns.vtk_to_numpy(grid.GetPoints().GetData())[used]), deep=True))
    out.SetPoints(pts)
    ca = vtk.vtkCellArray()
    ca.SetData(ns.numpy_to_vtk(np.concatenate(([0], np.cumsum(sizes))).astype(offsets.dtype), deep=True),
               ns.numpy_to_vtk(local.astype(conn.dtype), deep=True))
    out.SetCells(ns.numpy_to_vtk(types[cells], deep=True, array_type=vtk.VTK_UNSIGNED_CHAR), ca)
    for data, index in ((grid.GetPointData(), used), (grid.GetCellData(), cells)):
        target = out.GetPointData() if index is used else out.GetCellData()
        for i in range(data.GetNumberOfArrays()):
            a = ns.numpy_to_vtk(np.ascontiguousarray(ns.vtk_to_numpy(data.GetArray(i))[index]), deep=True)
            a.SetName(data.GetArrayName(i))
            target.AddArray(a)
    return out


def domain_pvtu(grid, path, pieces, compressor, encode):
    """A domain decomposition as a parallel solver writes it: the cells cut into `pieces` compact regions
    (bisect_cells), each written by VTK's .vtu writer with the single file's settings and array types, and the
    .pvtu index that names them (VTK's format: the pieces' array declarations as PDataArray)."""
    import re
    import numpy as np
    from vtk.util import numpy_support as ns
    cells = grid.GetCells()
    offsets = ns.vtk_to_numpy(cells.GetOffsetsArray())
    conn = ns.vtk_to_numpy(cells.GetConnectivityArray())
    types = ns.vtk_to_numpy(grid.GetCellTypesArray())
    pts = ns.vtk_to_numpy(grid.GetPoints().GetData())
    sizes = np.diff(offsets)
    centroids = np.add.reduceat(pts[conn], offsets[:-1], axis=0) / sizes[:, None]
    base = os.path.splitext(os.path.basename(path))[0]
    sources = []
    for k, ids in enumerate(bisect_cells(centroids, np.arange(len(types)), pieces)):
        sources.append("%s_%d.vtu" % (base, k))
        write_xml(piece_grid(grid, conn, offsets, types, ids), os.path.join(os.path.dirname(path), sources[-1]),
                  compressor, "Appended", encode)
    with open(os.path.join(os.path.dirname(path), sources[0]), "rb") as f:
        head = f.read(1 << 16).split(b"<AppendedData")[0].decode()

    def declared(section):
        m = re.search(r"<%s[^>]*>(.*?)</%s>" % (section, section), head, re.S)
        return "".join('      <PDataArray %s/>\n' % " ".join(
            a for a in re.findall(r'\w+="[^"]*"', d) if a.split("=")[0] in ("type", "Name", "NumberOfComponents"))
            for d in re.findall(r"<DataArray([^>]*)/>", m.group(1) if m else ""))
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="PUnstructuredGrid" version="1.0" byte_order="LittleEndian" '
                'header_type="UInt32">\n  <PUnstructuredGrid GhostLevel="0">\n'
                "    <PPointData>\n%s    </PPointData>\n    <PCellData>\n%s    </PCellData>\n"
                "    <PPoints>\n%s    </PPoints>\n" % (declared("PointData"), declared("CellData"), declared("Points")))
        for s in sources:
            f.write('    <Piece Source="%s"/>\n' % s)
        f.write("  </PUnstructuredGrid>\n</VTKFile>\n")


def write_legacy(grid, path):
    w = vtk.vtkUnstructuredGridWriter()
    w.SetInputData(grid)
    w.SetFileName(path)
    w.SetFileTypeToBinary()
    if w.Write() != 1:
        sys.exit("writing %s failed" % path)


def write_msh(src, path, fmt, binary):
    import meshio  # optional: only for the Gmsh rows
    meshio.write(path, meshio.read(src), file_format=fmt, binary=binary)


def vtk_reader_for(path):
    if path.endswith(".pvtu"):
        return vtk.vtkXMLPUnstructuredGridReader()
    if path.endswith(".vtu"):
        return vtk.vtkXMLUnstructuredGridReader()
    if path.endswith(".vtk"):
        return vtk.vtkUnstructuredGridReader()
    if path.endswith(".msh"):
        return None  # VTK has no Gmsh reader; meshio is timed instead
    return None


def time_vtk_here(path):
    r = vtk_reader_for(path)
    t0 = time.perf_counter()
    if r is None:
        import meshio
        meshio.read(path)
    else:
        r.SetFileName(path)
        r.Update()
    return 1000.0 * (time.perf_counter() - t0)


def time_vtk(path):
    """In a process of its own, as ugvr's read is: a warm heap from earlier reads would favour it."""
    out = subprocess.run([sys.executable, os.path.abspath(__file__), "--time-vtk", path], check=True,
                         capture_output=True, text=True).stdout
    return float(out.split()[-1])


def time_ugvr(ugvr, path, threads, work):
    stats = os.path.join(work, "stats.json")
    cmd = [ugvr, "render", path, "-o", os.path.join(work, "out.png"), "--width", "16", "--height", "16",
           "--threads", str(threads), "--quiet", "--stats", stats]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(stats) as f:
        return json.load(f)["read_ms"]


def variants(src, grid, work, pieces):
    """(label, path) of every file to read, written now."""
    out = []

    def add(label, name, writer):
        path = os.path.join(work, name)
        writer(path)
        out.append((label, path))

    add("vtu appended raw", "raw.vtu", lambda p: write_xml(grid, p, "None", "Appended"))
    add("vtu appended base64 (uncompressed)", "b64raw.vtu", lambda p: write_xml(grid, p, "None", "Appended", True))
    add("vtu appended zlib", "zlib.vtu", lambda p: write_xml(grid, p, "ZLib", "Appended"))
    add("vtu appended lz4", "lz4.vtu", lambda p: write_xml(grid, p, "LZ4", "Appended"))
    add("vtu appended lzma", "lzma.vtu", lambda p: write_xml(grid, p, "LZMA", "Appended"))
    add("vtu inline base64 zlib", "b64.vtu", lambda p: write_xml(grid, p, "ZLib", "Binary"))
    add("legacy vtk binary", "legacy.vtk", lambda p: write_legacy(grid, p))
    add("pvtu %d pieces raw" % pieces, "raw%d.pvtu" % pieces, lambda p: domain_pvtu(grid, p, pieces, "None", False))
    add("pvtu %d pieces zlib" % pieces, "zlib%d.pvtu" % pieces, lambda p: domain_pvtu(grid, p, pieces, "ZLib", False))
    add("pvtu %d pieces raw, cell-id ranges (vtkExtractUnstructuredGridPiece)" % pieces, "ranges%d.pvtu" % pieces,
        lambda p: extract_piece_pvtu(grid, p, pieces, "None", False))
    try:
        import meshio  # noqa: F401
        add("msh 4.1 binary (vs meshio)", "b41.msh", lambda p: write_msh(src, p, "gmsh", True))
        add("msh 2.2 binary (vs meshio)", "b22.msh", lambda p: write_msh(src, p, "gmsh22", True))
    except ImportError:
        print("meshio not installed: no Gmsh rows", file=sys.stderr)
    return out


def file_bytes(path):
    """The file's size, with its pieces' for a .pvtu."""
    size = os.path.getsize(path)
    if path.endswith(".pvtu"):
        import re
        with open(path) as f:
            for src in re.findall(r'<Piece\s+Source="([^"]+)"', f.read()):
                size += os.path.getsize(os.path.join(os.path.dirname(path), src))
    return size


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--time-vtk":
        print(time_vtk_here(sys.argv[2]))
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("ugvr")
    ap.add_argument("source")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--pieces", type=int, default=4)
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--work", default=None, help="folder for the written files (default: a temporary one)")
    ap.add_argument("--keep", action="store_true", help="keep the written files")
    args = ap.parse_args()

    work = args.work or tempfile.mkdtemp(prefix="ugvr-readers-")
    os.makedirs(work, exist_ok=True)
    grid = read_vtu(args.source)
    files = variants(args.source, grid, work, args.pieces)
    del grid

    times = {label: ([], []) for label, _ in files}
    for _ in range(args.rounds):
        for label, path in files:
            times[label][0].append(time_vtk(path))
            times[label][1].append(time_ugvr(args.ugvr, path, args.threads, work))

    rev = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                         cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip()
    cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")),
               platform.processor())
    print("%s, %d cores, commit %s, %s, %d rounds (medians), ugvr --threads %d\n"
          % (cpu, os.cpu_count(), rev, os.path.basename(args.source), args.rounds, args.threads))
    print("| file | MB | VTK ms | ugvr ms | VTK / ugvr |")
    print("|---|---|---|---|---|")
    med = {}
    paths = dict(files)
    for label, path in files:
        v, u = (statistics.median(t) for t in times[label])
        med[label] = u
        mb = file_bytes(path) / 1e6
        print("| %s | %.0f | %.0f | %.0f | %.2f |" % (label, mb, v, u, v / u))
    for enc in ("raw", "zlib"):
        single, split = med["vtu appended %s" % enc], med["pvtu %d pieces %s" % (args.pieces, enc)]
        print("\nugvr, %s: one .vtu %.0f ms (%.0f MB), .pvtu in %d pieces %.0f ms (%.0f MB): %.2f x" %
              (enc, single, file_bytes(paths["vtu appended %s" % enc]) / 1e6, args.pieces, split,
               file_bytes(paths["pvtu %d pieces %s" % (args.pieces, enc)]) / 1e6, single / split))
    if not args.keep and args.work is None:
        shutil.rmtree(work)


if __name__ == "__main__":
    main()
