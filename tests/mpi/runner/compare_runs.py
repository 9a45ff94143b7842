"""Compares a run of mps_run on one process with the same run under mpirun: the same probe rows
(times, steps and energies within 1e-6 relative, particle-probe values within 1e-6 of the column width:
what the order of the sums leaves, docs/scaling.md), and the frames, each a .pvtu of one piece
per rank read by VTK's own reader, holding every particle of the one-process frame. Particle by
particle the two runs part as the flow amplifies rounding (a hundredfold every 0.05 s once the
surge runs, docs/scaling.md): positions are held to 1e-6 of the column width up to t = 0.1 s, and
the gap of the later frames is printed.

Usage: compare_runs.py ONE_PROCESS_FOLDER DISTRIBUTED_FOLDER RANKS
"""
import csv
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOXML import vtkXMLPUnstructuredGridReader, vtkXMLUnstructuredGridReader

COLUMN_WIDTH = 0.146  # L of the dam break [m]


def rows(folder):
    with open(Path(folder) / "probes.csv", newline="") as handle:
        return list(csv.DictReader(handle))


HORIZON = 0.11  # [s] frames compared particle by particle: those of the first 0.1 s


def frames(folder):
    """(time, path) of every frame of the run's .pvd."""
    sets = ElementTree.parse(Path(folder) / "particles.pvd").getroot().iter("DataSet")
    return [(float(s.get("timestep")), Path(folder) / s.get("file")) for s in sets]


def read(path):
    reader = vtkXMLPUnstructuredGridReader() if path.suffix == ".pvtu" else vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(path))
    reader.Update()
    grid = reader.GetOutput()
    ids = vtk_to_numpy(grid.GetPointData().GetArray("id"))
    points = vtk_to_numpy(grid.GetPoints().GetData())
    order = np.argsort(ids)
    return ids[order], points[order]


def main(one_folder, split_folder, ranks):
    failures = []
    one, split = rows(one_folder), rows(split_folder)
    if len(one) != len(split):
        failures.append(f"{len(one)} probe rows alone, {len(split)} on {ranks} ranks")
    gaps = {}
    for a, b in zip(one, split):
        for key in a:
            if key.startswith("cg_") or key in ("volume_drift",):
                continue  # the solver's own figures differ by design; the drift is a mean of 1e-3
            x, y = float(a[key]), float(b[key])
            if key.startswith("energies_") or key in ("t", "dt"):
                # relative: the step follows the fastest particle (CFL), the time adds the steps
                gap = abs(x - y) / max(abs(x), 1e-3 if key.startswith("energies_") else 1e-6)
                bound = 1e-6
            else:
                gap, bound = abs(x - y), 1e-6 * COLUMN_WIDTH
            gaps[key] = max(gaps.get(key, 0.0), gap)
            if gap > bound:
                failures.append(f"{key} at t = {a['t']}: {x} alone, {y} on {ranks} ranks")
    one_frames, split_frames = frames(one_folder), frames(split_folder)
    if len(one_frames) != len(split_frames) or len(one_frames) < 2:
        failures.append(f"{len(one_frames)} frames alone, {len(split_frames)} on {ranks} ranks")
    later = []
    for (time, one_path), (split_time, pvtu) in zip(one_frames, split_frames):
        pieces = sorted(Path(split_folder).glob(pvtu.stem + "_*.vtu"))
        # The frames pair up where their times agree as the probe rows' times must (1e-6
        # relative): the last frame sits at the end step, whose time adds every step's dt.
        if pvtu.suffix != ".pvtu" or len(pieces) != ranks or abs(time - split_time) > 1e-6 * max(time, 1e-6):
            failures.append(f"frame {pvtu.name} at t = {split_time}: {len(pieces)} pieces")
            continue
        one_ids, one_points = read(one_path)
        split_ids, split_points = read(pvtu)
        if not np.array_equal(one_ids, split_ids):
            failures.append(f"frame at t = {time}: ids differ ({one_ids.size} alone, "
                            f"{split_ids.size} on {ranks} ranks)")
            continue
        moved = np.abs(one_points - split_points).max()
        if time <= HORIZON + 1e-9:
            gaps["frame positions"] = max(gaps.get("frame positions", 0.0), moved)
            if moved > 1e-6 * COLUMN_WIDTH:
                failures.append(f"frame at t = {time}: positions differ by up to {moved} m")
        else:
            later.append(f"t = {time:.3g} s: {moved:.3g} m")
    for failure in failures[:20]:
        print("FAIL:", failure)
    print(f"{Path(one_folder).name} vs {ranks} ranks: {len(one)} rows, {len(one_frames)} frames; "
          + ", ".join(f"{k} {v:.3g}" for k, v in gaps.items() if k not in ("t",))
          + ("; later frames' positions: " + ", ".join(later) if later else ""))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2], int(sys.argv[3])))
