#!/usr/bin/env python3
"""Reads the runner's output with VTK's own readers and checks it against the runner's summary.

usage: read_output.py OUTPUT_DIR SUMMARY_FILE

The .pvd collection is read for its DataSet entries; each .vtu with VTK's
vtkXMLUnstructuredGridReader. Checked: the point count and the particle kinds against the
summary, every array's tuple count, finite values, kind in {0, 1, 2}, ids a permutation, and
physical ranges of a dam break (column width L, height 2L) before the surge front reaches
the far wall. The CSV probe files must start with a header line. Exits non-zero on the first
failure; a missing VTK module is a failure, never a skip.
"""
import csv
import math
import pathlib
import re
import sys
import xml.etree.ElementTree as ElementTree

try:
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError as error:  # CI installs python3-vtk9: a missing module must fail the test
    sys.exit(f"FAIL: VTK's Python module is not available ({error}); install python3-vtk9")

import numpy as np

G = 9.81
RHO = 1000.0
L = 0.146  # dam-break column width [m] (mps::DamBreakParameters)


def fail(message):
    sys.exit(f"FAIL: {message}")


def check(condition, message):
    if not condition:
        fail(message)


def read_summary(path):
    text = pathlib.Path(path).read_text()
    particles = re.search(r"particles\s+(\d+) fluid, (\d+) wall, (\d+) dummy \((\d+)\)", text)
    steps = re.search(r"steps\s+(\d+) to t = ([0-9.eE+-]+)", text)
    frames = re.search(r"output\s+(\d+) frames in (\S+), probes in (\S+)", text)
    check(particles and steps and frames, f"summary not understood:\n{text}")
    fluid, wall, dummy, total = (int(v) for v in particles.groups())
    check(fluid + wall + dummy == total, "summary: kinds do not add up to the total")
    return {
        "fluid": fluid, "wall": wall, "dummy": dummy, "total": total,
        "steps": int(steps.group(1)), "end_time": float(steps.group(2)),
        "frames": int(frames.group(1)), "csv": frames.group(3),
    }


class ErrorObserver:
    """Collects VTK's error events (a reader reports bad files through them, not exceptions)."""

    def __init__(self):
        self.messages = []

    def __call__(self, caller, event):
        self.messages.append(f"{event} from {caller.GetClassName()}")


def read_vtu(path):
    reader = vtk.vtkXMLUnstructuredGridReader()
    errors = ErrorObserver()
    reader.AddObserver("ErrorEvent", errors)
    reader.GetExecutive().AddObserver("ErrorEvent", errors)
    reader.SetFileName(str(path))
    reader.Update()
    check(not errors.messages, f"{path}: VTK reported {errors.messages}")
    grid = reader.GetOutput()
    check(grid is not None and grid.GetNumberOfPoints() > 0, f"{path}: no points read")
    return grid


def array(grid, name, components, path):
    data = grid.GetPointData().GetArray(name)
    check(data is not None, f"{path}: no point array '{name}'")
    check(data.GetNumberOfComponents() == components,
          f"{path}: '{name}' has {data.GetNumberOfComponents()} components, not {components}")
    check(data.GetNumberOfTuples() == grid.GetNumberOfPoints(),
          f"{path}: '{name}' has {data.GetNumberOfTuples()} tuples for "
          f"{grid.GetNumberOfPoints()} points")
    values = vtk_to_numpy(data)
    check(np.all(np.isfinite(values)), f"{path}: '{name}' has non-finite values")
    return values


def check_frame(path, time, summary):
    grid = read_vtu(path)
    n = grid.GetNumberOfPoints()
    check(n == summary["total"], f"{path}: {n} points, the summary says {summary['total']}")
    check(grid.GetNumberOfCells() == n, f"{path}: {grid.GetNumberOfCells()} cells for {n} points")
    points = vtk_to_numpy(grid.GetPoints().GetData())
    check(np.all(np.isfinite(points)), f"{path}: non-finite positions")
    velocity = array(grid, "velocity", 3, path)
    pressure = array(grid, "pressure", 1, path)
    number_density = array(grid, "number_density", 1, path)
    kind = array(grid, "kind", 1, path)
    condition = array(grid, "condition", 1, path)
    ids = array(grid, "id", 1, path)

    check(set(np.unique(kind)) <= {0, 1, 2}, f"{path}: kind outside {{0, 1, 2}}")
    counts = [int(np.sum(kind == k)) for k in (0, 1, 2)]
    check(counts == [summary["fluid"], summary["wall"], summary["dummy"]],
          f"{path}: kinds {counts} differ from the summary")
    check(set(np.unique(condition)) <= {0, 1, 2}, f"{path}: condition outside {{0, 1, 2}}")
    check(np.array_equal(np.sort(ids), np.arange(n)), f"{path}: ids are not a permutation of 0..n-1")

    fluid = kind == 0
    # Fixed walls do not move.
    check(np.all(velocity[~fluid] == 0.0), f"{path}: a wall or dummy particle moves")
    # Energy bound: no fluid particle falls faster than from the column top, sqrt(2 g 2L),
    # except by the collision step's kicks; a factor 2 leaves room for those.
    speed = np.linalg.norm(velocity[fluid], axis=1)
    bound = 2.0 * math.sqrt(2 * G * 2 * L)
    check(speed.max() <= bound, f"{path}: fluid speed {speed.max()} m/s above {bound} m/s")
    # Fluid stays in the tank: interior [0, 4L] wide; it cannot rise above the column top 2L.
    x, up = points[fluid, 0], points[fluid, 1]
    check(x.min() >= 0 and x.max() <= 4 * L, f"{path}: fluid outside the tank in x")
    check(up.min() >= 0 and up.max() <= 2 * L, f"{path}: fluid outside [floor, column top]")
    # Pressures are clamped at zero (Options::clamp_negative_pressure); the hydrostatic bottom
    # pressure of the column is rho g 2L, and MPS pressure noise reaches a few times it
    # (Khayyer & Gotoh 2009): a factor 10 bounds a sane run.
    check(pressure.min() >= 0, f"{path}: negative pressure {pressure.min()}")
    check(pressure.max() <= 10 * RHO * G * 2 * L, f"{path}: pressure {pressure.max()} Pa")
    check(np.all(number_density >= 0), f"{path}: negative number density")
    if time == 0.0:  # the initial state: nothing computed yet
        check(np.all(pressure == 0.0), f"{path}: pressure before the first step")
    else:  # before the surge reaches the far wall no fluid particle is alone (no splash yet)
        check(np.all(number_density[fluid] > 0), f"{path}: fluid particle without neighbours")


def check_csv(path, summary):
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    check(len(rows) >= 2, f"{path}: no data rows")
    header = rows[0]
    check(all(re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name) for name in header),
          f"{path}: the first line is not a header of column names: {header}")
    check(len(set(header)) == len(header), f"{path}: repeated column names")
    for number, row in enumerate(rows[1:], start=2):
        check(len(row) == len(header), f"{path}:{number}: {len(row)} fields, header has "
              f"{len(header)}")
        values = [float(value) for value in row]
        for name, value in zip(header, values):
            if number == 2 and name == "volume_drift":
                # The initial state: no number density computed yet, so the drift is NaN
                # (mps::volume_drift), where it read -1 before.
                check(math.isnan(value), f"{path}:2: volume_drift {value} before the first step")
            else:
                check(math.isfinite(value), f"{path}:{number}: {name} = {value}, not finite")
    # One row for the initial state and one per step.
    check(len(rows) - 1 == summary["steps"] + 1,
          f"{path}: {len(rows) - 1} rows for {summary['steps']} steps")


def check_summary_csv(path, summary):
    """summary.csv: key,value rows that agree with the printed summary."""
    with open(path, newline="") as handle:
        rows = list(csv.reader(handle))
    check(rows and rows[0] == ["key", "value"], f"{path}: header {rows[:1]}, expected key,value")
    values = {row[0]: row[1] for row in rows[1:]}
    for key in ("fluid", "wall", "dummy", "steps"):
        check(key in values and int(values[key]) == summary[key],
              f"{path}: {key} = {values.get(key)}, the summary says {summary[key]}")
    check(abs(float(values["end_time"]) - summary["end_time"]) <= 1e-9 * max(1.0, summary["end_time"]),
          f"{path}: end_time {values['end_time']}, the summary says {summary['end_time']}")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    output, summary = pathlib.Path(sys.argv[1]), read_summary(sys.argv[2])
    collections = list(output.glob("*.pvd"))
    check(len(collections) == 1, f"{output}: expected one .pvd, found {collections}")
    datasets = ElementTree.parse(collections[0]).getroot().findall("./Collection/DataSet")
    check(len(datasets) == summary["frames"],
          f"{collections[0]}: {len(datasets)} DataSet entries, the summary says "
          f"{summary['frames']} frames")
    check(len(datasets) >= 2, "expected at least two frames")
    times = [float(entry.get("timestep")) for entry in datasets]
    check(times[0] == 0.0 and all(b > a for a, b in zip(times, times[1:])),
          f"frame times not increasing from 0: {times}")
    check(times[-1] <= summary["end_time"] + 1e-9, f"frame after the end time: {times[-1]}")
    for entry, time in zip(datasets, times):
        check_frame(collections[0].parent / entry.get("file"), time, summary)
    probes = pathlib.Path(summary["csv"])
    check(probes.parent == output and probes.exists(), f"{probes}: not the run's probe file")
    check_csv(probes, summary)
    check_summary_csv(output / "summary.csv", summary)
    print(f"read {len(datasets)} frames of {summary['total']} particles, {probes.name} and "
          f"summary.csv with VTK {vtk.vtkVersion.GetVTKVersion()}: all checks pass")


if __name__ == "__main__":
    main()
