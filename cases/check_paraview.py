#!/usr/bin/env pvpython
"""Open a `ratchet dem` run's particles.xdmf in ParaView's XDMF readers and check that every
time step shows every grain: one step per grid of the XDMF file, and at each step one
unstructured grid (not an empty multiblock) with as many points and vertex cells as the
snapshot file holds grains, and the point arrays the XDMF file declares. Prints a table and
exits 1 on any failure (2 on a usage error).

Usage: pvpython cases/check_paraview.py OUTPUT_DIR
(Debian: python3-paraview, which brings pvpython, and python3-h5py; no display is needed.)
Not part of ctest: tests/coupling/test_xdmf.cc checks the same files without ParaView."""
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import paraview.simple as pv

# The readers ParaView 5.11 offers for .xdmf files (the GUI asks which one), and the name of
# their file-name property.
READERS = [("XDMFReader", "FileNames"), ("Xdmf3ReaderS", "FileName"), ("Xdmf3ReaderT", "FileName")]


def xdmf_grids(path):
    """(time, snapshot file, point-array names) for each grid of the temporal collection."""
    grids = []
    for grid in ET.parse(path).getroot().iter("Grid"):
        if grid.get("GridType") != "Uniform":
            continue
        item = grid.find("Topology/DataItem")
        snapshot = item.text.strip().rsplit(":/", 1)[0]
        arrays = [a.get("Name") for a in grid.findall("Attribute")]
        grids.append((float(grid.find("Time").get("Value")), snapshot, arrays))
    return grids


def grains_in(snapshot):
    with h5py.File(snapshot, "r") as f:
        return f["radius"].shape[0]


def check_reader(name, prop, xdmf, grids, rows):
    """Append one row per time step of this reader; return the number of failures."""
    try:
        reader = getattr(pv, name)(**{prop: [xdmf]})
    except AttributeError:
        rows.append((name, "-", "-", "-", "-", "-", "-", "reader not in this ParaView: skipped"))
        return 0
    times = list(reader.TimestepValues or [])
    failures = 0
    if len(times) != len(grids):
        rows.append((name, "all", "-", "-", "-", "-", "-",
                     "FAIL: %d time steps for %d grids (grids at one time are merged)"
                     % (len(times), len(grids))))
        failures += 1
    for step, t in enumerate(times):
        reader.UpdatePipeline(t)
        info = reader.GetDataInformation()
        kind = info.GetDataSetTypeAsString()
        points, cells = info.GetNumberOfPoints(), info.GetNumberOfCells()
        matching = [g for g in grids if g[0] == t]
        problems = []
        if len(matching) != 1:
            problems.append("%d grids at this time" % len(matching))
        snapshot = matching[0][1] if matching else "-"
        grains = grains_in(os.path.join(os.path.dirname(xdmf), snapshot)) if matching else -1
        if info.DataInformation.IsCompositeDataSet() or kind != "vtkUnstructuredGrid":
            problems.append("a %s, not one unstructured grid" % kind)
        if points != grains or cells != grains:
            problems.append("%d points, %d cells for %d grains" % (points, cells, grains))
        point_data = info.GetPointDataInformation()
        missing = [a for a in (matching[0][2] if matching else [])
                   if point_data.GetArrayInformation(a) is None]
        if missing:
            problems.append("no point array " + ", ".join(missing))
        failures += bool(problems)
        rows.append((name, step, repr(t), snapshot, grains, points, kind,
                     "FAIL: " + "; ".join(problems) if problems else "ok"))
    pv.Delete(reader)
    return failures


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    # Absolute: Xdmf3 readers resolve the snapshot paths wrongly from a bare relative name.
    xdmf = os.path.abspath(os.path.join(sys.argv[1], "particles.xdmf"))
    if not os.path.isfile(xdmf):
        print("no particles.xdmf in", sys.argv[1])
        return 2
    grids = xdmf_grids(xdmf)
    rows, failures = [], 0
    for name, prop in READERS:
        failures += check_reader(name, prop, xdmf, grids, rows)
    header = ("reader", "step", "time", "snapshot", "grains", "points", "data set", "result")
    widths = [max(len(str(r[k])) for r in rows + [header]) for k in range(len(header))]
    for r in [header] + rows:
        print("  ".join(str(v).ljust(w) for v, w in zip(r, widths)).rstrip())
    print("%s: %d grids, %d failures (%s)"
          % (xdmf, len(grids), failures, pv.GetParaViewSourceVersion()))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
