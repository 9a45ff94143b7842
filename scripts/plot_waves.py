#!/usr/bin/python3
"""Pictures of the breaking-wave runs (docs/waves.md): particles coloured by speed and velocity
vectors at the seed's instants after breaking, and the gauge / run-up time series.

usage: plot_waves.py RUN_DIR [RUN_DIR ...] --out docs/img/waves
Each RUN_DIR is an mps_run output folder of uniform_slope_2d or permeable_slope_2d
(particles.pvd, probes.csv, summary.csv).
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import vtu

# Instants after the breaking time t_b (the seed's t = 0, jet generation): section 5.2 shows
# t = 0 (jet), 0.15 s (first jet falls), 0.25 s (secondary jet); section 5.3 follows the
# permeable case up to 1.1 s (secondary jet at 0.55 s, bore front 0.7-1.1 s).
OFFSETS = {
    "uniform_slope_2d": [0.0, 0.15, 0.25, 0.40, 0.55, 0.70],
    "permeable_slope_2d": [0.0, 0.15, 0.25, 0.55, 0.70, 1.10],
    "permeable_slope_2d_solid_layer": [0.0, 0.15, 0.25, 0.55, 0.70, 1.10],
}


def read_summary(folder):
    with open(os.path.join(folder, "summary.csv")) as f:
        return {row["key"]: row["value"] for row in csv.DictReader(f)}


def read_series(folder):
    with open(os.path.join(folder, "probes.csv")) as f:
        rows = list(csv.DictReader(f))
    return {key: np.array([float(r[key]) if r[key] else np.nan for r in rows]) for key in rows[0]}


def nearest_frame(frames, t):
    return min(frames, key=lambda frame: abs(frame[0] - t))


def snapshots(folder, out, vectors):
    summary = read_summary(folder)
    name = summary["scene"]
    frames = vtu.read_pvd(os.path.join(folder, "particles.pvd"))
    t_b = float(summary["breaker_breaking_time"])
    x_b = float(summary["breaker_breaking_x"])
    h = float(summary["breaker_still_water_level"])
    offsets = OFFSETS.get(name, OFFSETS["uniform_slope_2d"])
    fig, axes = plt.subplots(len(offsets), 1, figsize=(9, 1.9 * len(offsets)), sharex=True)
    for ax, offset in zip(axes, offsets):
        t, file = nearest_frame(frames, t_b + offset)
        data = vtu.read_vtu(os.path.join(folder, file))
        p, u, kind = data["points"], data["velocity"], data["kind"]
        fluid = kind == 0
        window = (p[:, 0] > x_b - 0.6) & (p[:, 0] < x_b + 1.0) & (p[:, 1] > -0.05)
        speed = np.hypot(u[:, 0], u[:, 1])
        solid = ~fluid & window
        ax.scatter(p[solid, 0], p[solid, 1], s=1.5, c="0.6", marker="s", lw=0)
        sel = fluid & window
        if vectors:
            ax.scatter(p[sel, 0], p[sel, 1], s=0.6, c="0.75", lw=0)
            sub = sel & (np.arange(len(p)) % 2 == 0)
            q = ax.quiver(p[sub, 0], p[sub, 1], u[sub, 0], u[sub, 1], speed[sub], cmap="viridis",
                          clim=(0, 2.0), scale=40, width=0.0015)
        else:
            q = ax.scatter(p[sel, 0], p[sel, 1], s=2.5, c=speed[sel], cmap="viridis", vmin=0,
                           vmax=2.0, lw=0)
        toe = float(summary["breaker_toe"])
        xs = np.array([x_b - 0.6, x_b + 1.0])
        ax.plot(xs, 0.1 * np.maximum(xs - toe, 0), color="0.3", lw=0.6, ls="--")  # slope surface
        ax.set_xlim(x_b - 0.6, x_b + 1.0)
        ax.set_ylim(h - 0.2, h + 0.2)
        ax.set_aspect("equal")
        ax.text(0.01, 0.85, "t - t_b = %.2f s (t = %.2f s)" % (t - t_b, t), transform=ax.transAxes,
                fontsize=8)
    axes[-1].set_xlabel("x [m]")
    fig.colorbar(q, ax=axes, label="speed [m/s]", shrink=0.6)
    fig.suptitle("%s: %s (breaking at t_b = %.2f s, x = %.2f m)" %
                 (name, "velocity vectors" if vectors else "particles by speed", t_b, x_b))
    path = os.path.join(out, "%s_%s.png" % (name, "vectors" if vectors else "snapshots"))
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)
    print("wrote", path)


def series(folders, out):
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 6), sharex=False)
    for folder in folders:
        summary = read_summary(folder)
        s = read_series(folder)
        t_b = float(summary["breaker_breaking_time"])
        label = summary["scene"]
        a.plot(s["t"], s["breaker_gauge_eta"] / float(summary["piston_wave_height"]), label=label)
        b.plot(s["t"] - t_b, s["breaker_run_up"], label=label + " run-up")
        b.plot(s["t"] - t_b, s["breaker_bore"], ls="--", label=label + " bore")
    a.axhline(1.0, color="k", lw=0.6)
    a.axhspan(0.9, 1.1, color="0.9")
    a.set_xlabel("t [s]")
    a.set_ylabel("eta / H at the gauge")
    a.legend(fontsize=7)
    b.set_xlabel("t - t_b [s]")
    b.set_ylabel("elevation above still water [m]")
    b.legend(fontsize=7)
    path = os.path.join(out, "series.png")
    fig.savefig(path, dpi=130, bbox_inches="tight")
    plt.close(fig)
    print("wrote", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("runs", nargs="+")
    parser.add_argument("--out", default="docs/img/waves")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for folder in args.runs:
        snapshots(folder, args.out, vectors=False)
        snapshots(folder, args.out, vectors=True)
    series(args.runs, args.out)


if __name__ == "__main__":
    main()
