"""The speed-vs-accuracy chart in a few lines: the 2D dam break at several resolutions, the
surge front's RMS error against Martin & Moyce (1952) over the wall time of each run.

    /usr/bin/python3 samples/python/resolution_sweep.py [--resolutions 10 20 40] [--scheme default koshizuka_oka_1996]

Each run is the built-in dam_break_2d to t = 0.3 s on --threads threads; the error is that of
Z = x / L at the experiment's times T <= 3 (raw), as docs/validation.md has it. Writes a PNG and prints the table.
"""

import argparse
from _find_mps import front_errors, import_mps

mps = import_mps()


def front_error(resolution, scheme, threads, end_time):
    scene = mps.builtin_scene("dam_break_2d", resolution=resolution)
    scene.options = mps.Options(scene.options.to_dict() | {
        key: value for key, value in mps.Options(scheme=scheme).to_dict().items()
        if key.startswith("scheme.")})
    simulation = mps.Simulation(scene, threads=threads)
    t, front = [0.0], [simulation.surge_front()]
    simulation.add_step_observer(lambda sim, report: (t.append(sim.time), front.append(sim.surge_front())))
    run = simulation.advance_to(end_time)
    error = front_errors(t, front)[0]
    return run.wall_seconds, error, run.steps


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--resolutions", type=float, nargs="+", default=[10, 20, 40])
    parser.add_argument("--scheme", nargs="+", default=["default", "koshizuka_oka_1996"])
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--end-time", type=float, default=0.3)
    parser.add_argument("--output", default="out/python/resolution_sweep.png")
    args = parser.parse_args()

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from pathlib import Path
    figure, axes = plt.subplots(figsize=(6, 4))
    print("| scheme | L/l0 | steps | wall s | front RMS error |\n|---|---|---|---|---|")
    for scheme in args.scheme:
        points = [front_error(r, scheme, args.threads, args.end_time) for r in args.resolutions]
        for resolution, (wall, error, steps) in zip(args.resolutions, points):
            print(f"| {scheme} | {resolution:g} | {steps} | {wall:.2f} | {error:.3f} |")
        axes.plot([p[0] for p in points], [p[1] for p in points], "o-", label=scheme)
        for resolution, (wall, error, _) in zip(args.resolutions, points):
            axes.annotate(f"L/{resolution:g}", (wall, error), textcoords="offset points", xytext=(4, 4))
    axes.set_xscale("log")
    axes.set_xlabel("wall time [s]")
    axes.set_ylabel("surge front RMS error in Z (raw)")
    axes.set_title("2D dam break against Martin & Moyce (1952)")
    axes.legend()
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(args.output, dpi=120, bbox_inches="tight")
    print(f"chart in {args.output}")


if __name__ == "__main__":
    main()
