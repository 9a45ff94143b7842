"""The 2D dam break's surge front against Martin & Moyce (1952), plotted to a PNG.

    /usr/bin/python3 samples/python/dam_break_front.py [--resolution 20] [--output FILE.png]

Runs the built-in dam_break_2d (column L = 0.146 m, 2L high) to t = 0.3 s, reads the front
after every step and plots Z = x / L against T = t sqrt(2 g / L) over the experiment's points,
with the RMS error of Z at the experiment's times T <= 3 (raw, and with the usual +0.175 shift
in T for the gate's release): the figures of docs/validation.md.
"""

import argparse
import math

import numpy

from _find_mps import front_errors, import_mps, martin_moyce

mps = import_mps()

G, L = 9.81, 0.146


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--resolution", type=float, default=20, help="L / l0 (default 20)")
    parser.add_argument("--end-time", type=float, default=0.3, help="simulated time [s]")
    parser.add_argument("--output", default="out/python/dam_break_front.png", help="PNG file")
    args = parser.parse_args()

    simulation = mps.Simulation("dam_break_2d", resolution=args.resolution)
    t, front = [0.0], [simulation.surge_front()]

    def record(sim, report):
        t.append(sim.time)
        front.append(sim.surge_front())

    simulation.add_step_observer(record)
    run = simulation.advance_to(args.end_time, progress=True)
    T = numpy.array(t) * math.sqrt(2 * G / L)
    Z = numpy.array(front) / L
    T_ref, Z_ref = martin_moyce()
    raw, shifted = front_errors(t, front)

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from pathlib import Path
    figure, axes = plt.subplots(figsize=(6, 4))
    axes.plot(T, Z, label=f"mps, L/l0 = {args.resolution:g} ({simulation.counts()['fluid']} fluid)")
    axes.plot(T + 0.175, Z, "--", label="mps, T + 0.175 (gate release)")
    axes.plot(T_ref, Z_ref, "ko", label="Martin & Moyce (1952)")
    axes.set_xlabel("T = t sqrt(2g/L)")
    axes.set_ylabel("Z = x / L")
    axes.set_title(f"surge front: RMS error {raw:.3f} raw, {shifted:.3f} shifted")
    axes.legend()
    Path(args.output).parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(args.output, dpi=120, bbox_inches="tight")
    print(f"{run.steps} steps in {run.wall_seconds:.2f} s; front RMS error {raw:.3f} raw, "
          f"{shifted:.3f} shifted; plot in {args.output}")


if __name__ == "__main__":
    main()
