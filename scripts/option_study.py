#!/usr/bin/python3
"""Accuracy and cost of one option's values: the chart that sets a default.

For each value of --option (--values), the script runs, through `mps_run --set OPTION=VALUE`:

  - the dam break (`dam_break_2d` or `dam_break_3d`, --dimension) at the L/l0 of
    --dam-resolutions to t = 0.3 s: surge front (raw, shifted, to the converged VOF answer) and
    residual height against Martin & Moyce (1952), with the metrics of
    scripts/validation_report.py;
  - the hydrostatic tank (`hydrostatic_2d` / `hydrostatic_3d`) at H/l0 = --hydro-resolution for
    --hydro-end seconds: the mean and the noise (std / mean) of the bottom-centre and the corner
    pressure over t in [1, --hydro-end] s against rho g H, and the volume drift at the end;

two runner processes at a time, one thread each; then, one after another on two threads, the
reference case of `mps_scene_bench --case 2d|3d` for the cost (steps, wall time, ms per step,
CG iterations, list builds, peak memory; --bench-repeat runs each value that many times,
alternating the values, and keeps the median). It prints one Markdown table and draws the
speed-against-accuracy chart (--chart). --reuse keeps finished runs.

    # the Laplacian radius in 3D (performance.md, "Laplacian radius")
    /usr/bin/python3 scripts/option_study.py --option re_laplacian --values 2.1,2.4,2.7,3.1 \
        --dimension 3 --earlier 3.1 --default 2.4 --work out/radius \
        --chart docs/img/performance/radius_3d.png
    # the CG tolerance (performance.md, "CG tolerance")
    /usr/bin/python3 scripts/option_study.py --option solver.tolerance \
        --values 1e-8,1e-6,1e-5,1e-4,1e-3 --dimension 2 --earlier 1e-8 --default 1e-5 ...
"""
import argparse
import json
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from types import SimpleNamespace

sys.path.insert(0, str(Path(__file__).resolve().parent))
import validation_report as report  # noqa: E402  (the campaign's metric definitions)

ROOT = Path(__file__).resolve().parent.parent


def runner_case(args, scene, resolution, value, end_time):
    folder = Path(args.work) / f"{scene}-r{resolution}-{value}"
    command = [args.runner, "--scene", scene, "--resolution", str(resolution), "--end-time",
               f"{end_time:g}", "--output-interval", "0", "--threads", "1", "--quiet",
               "--output", str(folder), "--set", f"{args.option}={value}"]
    done = folder / "stdout.txt"
    if not (args.reuse and done.exists() and "summary:" in done.read_text()):
        folder.mkdir(parents=True, exist_ok=True)
        result = subprocess.run(command, capture_output=True, text=True)
        done.write_text(result.stdout + result.stderr)
        if result.returncode != 0:
            raise RuntimeError(f"{' '.join(command)} failed:\n{result.stderr}")
    return folder, report.parse_summary(done.read_text())


def dam_case(args, resolution, value, reference):
    scene = f"dam_break_{args.dimension}d"
    folder, summary = runner_case(args, scene, resolution, value, report.DAM_END)
    metrics = report.dam_metrics(SimpleNamespace(folder=folder, resolution=resolution), reference)
    return {"front_raw": metrics["front_raw"]["rms"], "front_shift": metrics["front_shift"]["rms"],
            "front_vof": metrics["front_vof"]["rms"], "height": metrics["height_raw"]["rms"],
            "energy_gain": metrics["energy_gain"], "summary": summary}


def hydro_case(args, value):
    scene = f"hydrostatic_{args.dimension}d"
    folder, summary = runner_case(args, scene, args.hydro_resolution, value, args.hydro_end)
    metrics = report.hydro_metrics(SimpleNamespace(folder=folder))
    return {"mean": metrics["p_mean"], "noise": metrics["p_noise"],
            "corner": metrics["corner_mean"], "corner_noise": metrics["corner_noise"],
            "drift": metrics["volume_drift_end"], "summary": summary}


def bench_case(args, value, run):
    path = Path(args.work) / f"bench{args.dimension}d-{value}-run{run}.csv"
    if not (args.reuse and path.exists()):
        subprocess.run([args.bench, "--case", f"{args.dimension}d", "--threads", "2", "--csv",
                        str(path), "--set", f"{args.option}={value}"], check=True,
                       capture_output=True)
    lines = path.read_text().splitlines()
    return dict(zip(lines[0].split(","), lines[1].split(",")))


def median_run(runs):
    """The run of median wall time (its other columns with it)."""
    order = sorted(runs, key=lambda row: float(row["wall_s"]))
    return dict(order[len(order) // 2], wall_s_all=[float(row["wall_s"]) for row in runs],
                wall_s_median=statistics.median(float(row["wall_s"]) for row in runs))


def chart(args, rows, path):
    """Error against the reference case's cost, one point per value; the axes start at 0."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    resolutions = args.dam_resolutions
    markers = "os^D"
    dam = [(f"dam{r}", markers[i % len(markers)]) for i, r in enumerate(resolutions)]
    legend = ", ".join(f"L/{r} {markers[i % len(markers)]}" for i, r in enumerate(resolutions))
    panels = [(f"dam break: front RMS to VOF ({legend})", [(c, "front_vof", m) for c, m in dam], 1.0),
              (f"dam break: front RMS, shifted ({legend})", [(c, "front_shift", m) for c, m in dam], 1.0),
              (f"dam break: height RMS ({legend})", [(c, "height", m) for c, m in dam], 1.0),
              (f"tank H/{args.hydro_resolution}: |mean bottom p / rho g H - 1| [%]",
               [("hydro", "bias", "o")], 100.0),
              (f"tank H/{args.hydro_resolution}: bottom noise std / mean [%]",
               [("hydro", "noise", "o")], 100.0)]
    fig, axes = plt.subplots(1, len(panels), figsize=(18, 3.9))
    for ax, (title, series, scale) in zip(axes, panels):
        for value, row in rows.items():
            bench = row["bench"]
            seconds = float(bench["wall_s_median"]) / float(bench["simulated_s"])
            colour = "C3" if value == args.earlier else "C2" if value == args.default else "C0"
            for case, metric, marker in series:
                item = row[case]
                number = abs(item["mean"] - 1) if metric == "bias" else item[metric]
                ax.plot(seconds, scale * number, marker, color=colour)
                ax.annotate(value, (seconds, scale * number), fontsize=7, xytext=(3, 3),
                            textcoords="offset points")
        ax.set_ylim(bottom=0)
        ax.set_xlim(left=0)
        ax.set_title(title, fontsize=8)
        ax.set_xlabel(f"{args.dimension}D reference case: wall s / simulated s", fontsize=8)
        ax.grid(alpha=0.3)
    fig.suptitle(f"{args.option} in {args.dimension}D: red = {args.earlier} (the earlier default), "
                 f"green = {args.default} (the default)", fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)


def table(args, rows):
    heads = [f"dam L/{r}: front raw / shifted / to VOF, height" for r in args.dam_resolutions]
    print(f"| {args.option} | " + " | ".join(heads) +
          f" | tank H/{args.hydro_resolution}: bottom mean, noise; corner mean, noise; drift | "
          "reference case: steps, wall s (median), ms per step, CG, builds, peak MiB |")
    print("| ---: | " + " | ".join("---" for _ in heads) + " | --- | --- |")
    for value, row in rows.items():
        cells = []
        for r in args.dam_resolutions:
            d = row[f"dam{r}"]
            cells.append(f"{d['front_raw']:.3f} / {d['front_shift']:.3f} / {d['front_vof']:.3f}, "
                         f"{d['height']:.4f}")
        h = row["hydro"]
        cells.append(f"{h['mean']:.4f}, {100 * h['noise']:.2f} %; {h['corner']:.4f}, "
                     f"{100 * h['corner_noise']:.2f} %; {100 * h['drift']:+.2f} %")
        bench = row.get("bench")
        cost = "-"
        if bench:
            steps = int(bench["steps"])
            seconds = float(bench["wall_s_median"])
            cost = (f"{steps}, {seconds:.2f}, {1000 * seconds / steps:.2f}, "
                    f"{float(bench['cg_mean']):.1f}, {bench['neighbor_builds']}, "
                    f"{float(bench['peak_rss_mib']):.0f}")
        cells.append(cost)
        print(f"| {value} | " + " | ".join(cells) + " |")


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--option", required=True, help="an option key of `mps_run --list-options`")
    parser.add_argument("--values", required=True, help="comma-separated values, as --set takes them")
    parser.add_argument("--dimension", type=int, choices=(2, 3), default=2)
    parser.add_argument("--earlier", help="the value drawn red (the earlier default)")
    parser.add_argument("--default", help="the value drawn green (the default)")
    parser.add_argument("--runner", default=str(ROOT / "build/samples/mps_run"))
    parser.add_argument("--bench", default=str(ROOT / "build/bench/mps_scene_bench"))
    parser.add_argument("--work", default=str(ROOT / "out/option_study"))
    parser.add_argument("--dam-resolutions", help="L / l0 of the dam breaks (2D: 20,40,80; 3D: 10,20)")
    parser.add_argument("--hydro-resolution", type=int, help="H / l0 of the tank (2D: 40; 3D: 20)")
    parser.add_argument("--hydro-end", type=float, help="simulated s of the tank (2D: 5; 3D: 3)")
    parser.add_argument("--bench-repeat", type=int, default=1)
    parser.add_argument("--no-bench", action="store_true", help="skip the reference-case timing")
    parser.add_argument("--reuse", action="store_true")
    parser.add_argument("--chart", help="the chart's path (none without it)")
    args = parser.parse_args()
    three = args.dimension == 3
    args.dam_resolutions = [int(r) for r in (args.dam_resolutions or ("10,20" if three else
                                                                       "20,40,80")).split(",")]
    args.hydro_resolution = args.hydro_resolution or (20 if three else 40)
    args.hydro_end = args.hydro_end or (3.0 if three else 5.0)
    values = args.values.split(",")
    reference = report.read_reference()
    rows = {v: {} for v in values}
    with ThreadPoolExecutor(max_workers=2) as pool:
        jobs = {}
        for v in values:
            jobs[(v, "hydro")] = pool.submit(hydro_case, args, v)
            for r in args.dam_resolutions:
                jobs[(v, f"dam{r}")] = pool.submit(dam_case, args, r, v, reference)
        for (v, name), job in jobs.items():
            rows[v][name] = job.result()
    if not args.no_bench:
        runs = {v: [] for v in values}
        for run in range(args.bench_repeat):
            for v in values:
                runs[v].append(bench_case(args, v, run))
        for v in values:
            rows[v]["bench"] = median_run(runs[v])
    table(args, rows)
    Path(args.work).mkdir(parents=True, exist_ok=True)
    (Path(args.work) / "option_study.json").write_text(json.dumps(rows, indent=1, default=str))
    if args.chart and not args.no_bench:
        chart(args, rows, Path(args.chart))


if __name__ == "__main__":
    main()
