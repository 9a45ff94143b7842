#!/usr/bin/python3
"""Accuracy and cost of the Laplacian radius re_laplacian in 3D.

For each radius (--radii, in l0) the script runs, through `mps_run --set re_laplacian=R`:

  - the 3D dam break (`dam_break_3d`) at L/l0 = 10 and 20 to t = 0.3 s: surge front and residual
    height against Martin & Moyce (1952), with the metrics of scripts/validation_report.py;
  - the 3D hydrostatic tank (`hydrostatic_3d`) at H/l0 = 20 for --hydro-end seconds: the mean and
    the noise (std / mean) of the bottom-centre and the corner pressure over t in
    [1, --hydro-end] s against rho g H;

two runner processes at a time, one thread each; then, one after another on two threads, the 3D
reference case of `mps_scene_bench --case 3d` (64,000 fluid particles, 0.5 s) for the cost:
steps, wall time, ms per step, CG iterations, list builds and peak memory.
It prints one Markdown table and draws the speed-against-accuracy chart
(docs/img/performance/radius_3d.png). --reuse keeps finished runs.

    /usr/bin/python3 scripts/radius_study.py --runner build/samples/mps_run \
        --bench build/bench/mps_scene_bench --work out/radius
"""
import argparse
import json
import math
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from types import SimpleNamespace

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import validation_report as report  # noqa: E402  (the campaign's metric definitions)

ROOT = Path(__file__).resolve().parent.parent


def runner_case(args, scene, resolution, radius, end_time):
    folder = Path(args.work) / f"{scene}-r{resolution}-re{radius:g}"
    command = [args.runner, "--scene", scene, "--resolution", str(resolution), "--end-time",
               f"{end_time:g}", "--output-interval", "0", "--threads", "1", "--quiet",
               "--output", str(folder), "--set", f"re_laplacian={radius:g}"]
    done = folder / "stdout.txt"
    if not (args.reuse and done.exists() and "summary:" in done.read_text()):
        folder.mkdir(parents=True, exist_ok=True)
        result = subprocess.run(command, capture_output=True, text=True)
        done.write_text(result.stdout + result.stderr)
        if result.returncode != 0:
            raise RuntimeError(f"{' '.join(command)} failed:\n{result.stderr}")
    return folder, report.parse_summary(done.read_text())


def dam_case(args, resolution, radius, reference):
    folder, summary = runner_case(args, "dam_break_3d", resolution, radius, report.DAM_END)
    metrics = report.dam_metrics(SimpleNamespace(folder=folder, resolution=resolution), reference)
    return {"front_raw": metrics["front_raw"]["rms"], "front_shift": metrics["front_shift"]["rms"],
            "height": metrics["height_raw"]["rms"], "summary": summary}


def hydro_case(args, radius):
    folder, summary = runner_case(args, "hydrostatic_3d", 20, radius, args.hydro_end)
    data = report.read_csv(folder / "probes.csv")[1:]
    window = data["t"] >= 1.0
    bottom = data["p_bottom_over_rho_g_H"][window]
    corner = data["p_corner_over_rho_g_H"][window]
    return {"mean": float(np.mean(bottom)), "noise": float(np.std(bottom) / np.mean(bottom)),
            "corner": float(np.mean(corner)),
            "corner_noise": float(np.std(corner) / np.mean(corner)), "summary": summary}


def bench_case(args, radius):
    path = Path(args.work) / f"bench3d-re{radius:g}.csv"
    if not (args.reuse and path.exists()):
        subprocess.run([args.bench, "--case", "3d", "--threads", "2", "--csv", str(path),
                        "--set", f"re_laplacian={radius:g}"], check=True, capture_output=True)
    lines = path.read_text().splitlines()
    return dict(zip(lines[0].split(","), lines[1].split(",")))


def chart(rows, path, old_default=3.1, new_default=2.4):
    """Error against the 3D reference case's cost, one point per radius; the axes start at 0."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    panels = [
        ("dam break: front RMS, shifted (L/10 o, L/20 s)",
         [("dam10", "front_shift", "o"), ("dam20", "front_shift", "s")], 1.0),
        ("dam break: height RMS (L/10 o, L/20 s)",
         [("dam10", "height", "o"), ("dam20", "height", "s")], 1.0),
        ("tank H/20: |mean bottom p / rho g H - 1| [%]", [("hydro", "bias", "o")], 100.0),
        ("tank H/20: bottom noise std / mean [%]", [("hydro", "noise", "o")], 100.0),
    ]
    fig, axes = plt.subplots(1, len(panels), figsize=(15, 3.8))
    for ax, (title, series, scale) in zip(axes, panels):
        for radius, row in rows.items():
            seconds = float(row["bench"]["wall_s"]) / float(row["bench"]["simulated_s"])
            colour = "C3" if radius == old_default else "C2" if radius == new_default else "C0"
            for case, metric, marker in series:
                value = (abs(row[case]["mean"] - 1) if metric == "bias" else row[case][metric])
                ax.plot(seconds, scale * value, marker, color=colour)
                ax.annotate(f"{radius:g}", (seconds, scale * value), fontsize=8,
                            xytext=(3, 3), textcoords="offset points")
        ax.set_ylim(bottom=0)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("3D reference case: wall s / simulated s", fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"re_laplacian in 3D (l0): red = {old_default:g} (the earlier default), "
                 f"green = {new_default:g} (the default)", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runner", default=str(ROOT / "build/samples/mps_run"))
    parser.add_argument("--bench", default=str(ROOT / "build/bench/mps_scene_bench"))
    parser.add_argument("--work", default=str(ROOT / "out/radius"))
    parser.add_argument("--radii", default="2.1,2.4,2.7,3.1")
    parser.add_argument("--hydro-end", type=float, default=3.0)
    parser.add_argument("--no-bench", action="store_true", help="skip the reference-case timing")
    parser.add_argument("--reuse", action="store_true")
    parser.add_argument("--chart", default=str(ROOT / "docs/img/performance/radius_3d.png"))
    args = parser.parse_args()
    radii = [float(r) for r in args.radii.split(",")]
    reference = report.read_reference()
    rows = {r: {} for r in radii}
    with ThreadPoolExecutor(max_workers=2) as pool:
        jobs = {}
        for r in radii:
            jobs[(r, "hydro")] = pool.submit(hydro_case, args, r)
            jobs[(r, "dam10")] = pool.submit(dam_case, args, 10, r, reference)
            jobs[(r, "dam20")] = pool.submit(dam_case, args, 20, r, reference)
        for (r, name), job in jobs.items():
            rows[r][name] = job.result()
    if not args.no_bench:
        for r in radii:
            rows[r]["bench"] = bench_case(args, r)
    print("| re_laplacian | dam L/10 front raw / shifted, height | dam L/20 front raw / shifted, "
          "height | tank H/20 bottom mean, noise; corner mean, noise | reference case: steps, "
          "wall s, ms per step, CG, builds, peak MiB |")
    print("| ---: | --- | --- | --- | --- |")
    for r in radii:
        row = rows[r]
        d10, d20, h = row["dam10"], row["dam20"], row["hydro"]
        bench = row.get("bench")
        cost = "-"
        if bench:
            steps = int(bench["steps"])
            cost = (f"{steps}, {float(bench['wall_s']):.1f}, "
                    f"{1000 * float(bench['wall_s']) / steps:.0f}, {float(bench['cg_mean']):.1f}, "
                    f"{bench['neighbor_builds']}, {float(bench['peak_rss_mib']):.0f}")
        print(f"| {r:g} | {d10['front_raw']:.3f} / {d10['front_shift']:.3f}, {d10['height']:.4f} | "
              f"{d20['front_raw']:.3f} / {d20['front_shift']:.3f}, {d20['height']:.4f} | "
              f"{h['mean']:.4f}, {100 * h['noise']:.2f} %; {h['corner']:.4f}, "
              f"{100 * h['corner_noise']:.2f} % | {cost} |")
    (Path(args.work) / "radius_study.json").write_text(json.dumps(
        {f"{r:g}": rows[r] for r in radii}, indent=1, default=str))
    if not args.no_bench:
        chart(rows, Path(args.chart))


if __name__ == "__main__":
    main()
