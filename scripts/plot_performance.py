#!/usr/bin/python3
"""Plots the wall time of one Simulation step against the particle count (log-log), 2D and 3D,
from Google Benchmark JSON output of bench_kernels:

    build-bench/bench/bench_kernels --benchmark_filter=BM_step \
        --benchmark_out=step.json --benchmark_out_format=json
    /usr/bin/python3 scripts/plot_performance.py step.json -o docs/img/step_time_vs_n.png

Several JSON files may be given (their BM_step entries are pooled). With repetitions, the
median aggregate is used; otherwise the plain iteration rows (several rows of one size: their
median). The dashed lines show linear scaling through each curve's smallest size.
"""

import argparse
import json
import re
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NAME = re.compile(r"^(?P<kernel>BM_[a-z_]+)/(?P<dim>[23]D)/N:(?P<n>\d+)")
SECONDS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def step_times(paths, kernel):
    """{dim: {particles: [seconds per iteration, ...]}} for the benchmark `kernel`."""
    medians, plain = {}, {}
    for path in paths:
        with open(path, encoding="utf-8") as handle:
            data = json.load(handle)
        for row in data.get("benchmarks", []):
            match = NAME.match(row.get("run_name", row["name"]))
            if not match or match["kernel"] != kernel or "error_occurred" in row:
                continue
            particles = row.get("particles", float(match["n"]))
            seconds = row["real_time"] * SECONDS[row.get("time_unit", "ns")]
            if row.get("run_type") == "aggregate":
                if row.get("aggregate_name") == "median":
                    medians.setdefault(match["dim"], {}).setdefault(particles, []).append(seconds)
            else:
                plain.setdefault(match["dim"], {}).setdefault(particles, []).append(seconds)
    # Median aggregates where there are any, plain rows elsewhere.
    result = {}
    for dim in set(medians) | set(plain):
        result[dim] = dict(plain.get(dim, {}))
        result[dim].update(medians.get(dim, {}))
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("json", nargs="+", help="Google Benchmark JSON output file(s)")
    parser.add_argument("-o", "--output", default="docs/img/step_time_vs_n.png")
    parser.add_argument("--kernel", default="BM_step", help="benchmark to plot (default BM_step)")
    parser.add_argument("--title", default=None)
    args = parser.parse_args()

    times = step_times(args.json, args.kernel)
    if not times:
        sys.exit(f"plot_performance: no {args.kernel} rows in {', '.join(args.json)}")

    figure, axes = plt.subplots(figsize=(6.4, 4.6))
    styles = {"2D": ("tab:blue", "o"), "3D": ("tab:red", "s")}
    for dim in sorted(times):
        points = sorted((n, statistics.median(values)) for n, values in times[dim].items())
        xs = [n for n, _ in points]
        ys = [t for _, t in points]
        colour, marker = styles.get(dim, ("black", "x"))
        axes.loglog(xs, ys, marker=marker, color=colour, label=f"{dim}")
        offset = (-14, 8) if dim == "2D" else (6, -12)
        for x, y in points:
            axes.annotate(f"{y:.3g} s", (x, y), textcoords="offset points", xytext=offset,
                          fontsize=8, color=colour, ha="right" if dim == "2D" else "left")
        if len(xs) > 1:
            axes.loglog([xs[0], xs[-1]], [ys[0], ys[0] * xs[-1] / xs[0]], linestyle="--",
                        color=colour, alpha=0.5, label=f"{dim} linear in N")
    axes.set_xlabel("particles N (fluid + wall + dummy)")
    axes.set_ylabel("wall time per step [s]")
    axes.set_title(args.title or "mps: one Simulation step (bench_kernels BM_step)")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(args.output, dpi=120)
    print(f"plot_performance: wrote {args.output}")


if __name__ == "__main__":
    main()
