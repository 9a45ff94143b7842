"""Particle snapshots of a runner output folder, coloured by pressure.

usage: /usr/bin/python3 scripts/plot_snapshots.py OUTPUT_DIR TIMES OUT.png
  e.g. build/samples/mps_run --resolution 40 --end-time 0.6 --output-interval 0.1 --output out/db40
       /usr/bin/python3 scripts/plot_snapshots.py out/db40 0.1,0.2,0.4,0.6 docs/img/dam_break_2d.png
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vtu import read_pvd, read_vtu  # noqa: E402


def main():
    folder, times, target = sys.argv[1], [float(t) for t in sys.argv[2].split(",")], sys.argv[3]
    frames = read_pvd(os.path.join(folder, "particles.pvd"))
    columns = 2
    rows = (len(times) + columns - 1) // columns
    figure, axes = plt.subplots(rows, columns, figsize=(10, 2.6 * rows), squeeze=False)
    for axis, wanted in zip(axes.flat, times):
        time, name = min(frames, key=lambda frame: abs(frame[0] - wanted))
        data = read_vtu(os.path.join(folder, name))
        points, kind = data["points"], data["kind"]
        fluid = kind == 0
        axis.scatter(points[~fluid, 0], points[~fluid, 1], s=1, c="0.6")
        scatter = axis.scatter(points[fluid, 0], points[fluid, 1], s=2, c=data["pressure"][fluid],
                               cmap="viridis", vmin=0)
        axis.set_aspect("equal")
        axis.set_title(f"t = {time:.2f} s")
        figure.colorbar(scatter, ax=axis, label="pressure [Pa]", shrink=0.8)
    for axis in list(axes.flat)[len(times):]:
        axis.axis("off")
    figure.tight_layout()
    figure.savefig(target, dpi=80)


if __name__ == "__main__":
    main()
