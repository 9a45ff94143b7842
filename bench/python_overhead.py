"""What the Python module costs over the C++ engine: the 2D reference case of mps_scene_bench
driven from Python, side by side with mps_scene_bench itself, and two simulations in two
Python threads against the same two one after the other.

    /usr/bin/python3 bench/python_overhead.py [--build build] [--repeat 3] [--threads 2]

Each repetition runs mps_scene_bench --case 2d (its median of one run) and the same scene and
options from Python, advance_to in one call and a loop of step() calls, alternating, so that a
slow moment of a shared machine falls on both. Prints the medians and the ratios as a table.
The 2D reference case: bench/scene_benchmark.cpp (scene_2d, options_2d): a column 0.25 m wide
and 0.5 m high in a 1 m x 0.6 m tank, l0 = 5 mm, fixed dt 2e-4 s, 0.2 s (1,000 steps).
"""

import argparse
import csv
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def reference_case_2d(mps, threads):
    scene = mps.Scene(2)
    scene.name = "2d"
    scene.l0 = 0.005
    scene.gravity = (0.0, -9.81)
    scene.tank = ((0.0, 0.0), (1.0, 0.6))
    scene.fluid_blocks = [((0.0, 0.0), (0.25, 0.5))]
    scene.end_time = 0.2
    options = mps.Options()
    options.time_step.cfl = 0.0
    options.time_step.dt_max = 2e-4
    options.threads = threads
    scene.options = options
    return scene


def scene_bench(build, threads):
    with tempfile.TemporaryDirectory() as folder:
        table = Path(folder) / "table.csv"
        subprocess.run([str(build / "bench" / "mps_scene_bench"), "--case", "2d", "--threads",
                        str(threads), "--repeat", "1", "--csv", str(table)], check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        row = next(csv.DictReader(table.open()))
        return float(row["wall_s"]), int(row["steps"])


def python_advance_to(mps, threads):
    simulation = mps.Simulation(reference_case_2d(mps, threads))
    start = time.perf_counter()
    simulation.advance_to(0.2)
    return time.perf_counter() - start, simulation.step_count


def python_step_loop(mps, threads):
    simulation = mps.Simulation(reference_case_2d(mps, threads))
    start = time.perf_counter()
    while simulation.time < 0.2:
        simulation.step()
    return time.perf_counter() - start, simulation.step_count


def pair(mps, in_threads):
    """Two 2D dam breaks at L/40 to 0.3 s on one engine thread each."""
    simulations = [mps.Simulation(mps.builtin_scene("dam_break_2d", resolution=40), threads=1)
                   for _ in range(2)]
    start = time.perf_counter()
    if in_threads:
        workers = [threading.Thread(target=s.advance_to, args=(0.3,)) for s in simulations]
        for worker in workers:
            worker.start()
        for worker in workers:
            worker.join()
    else:
        for simulation in simulations:
            simulation.advance_to(0.3)
    return time.perf_counter() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build", help="the build folder (default build)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--threads", type=int, default=2, help="engine threads (default 2)")
    args = parser.parse_args()
    build = (ROOT / args.build).resolve()
    sys.path.insert(0, str(build / "python"))
    import mps

    runs = {"mps_scene_bench": [], "Python advance_to": [], "Python step() loop": []}
    steps = {}
    for k in range(args.repeat):
        for name, run in (("mps_scene_bench", lambda: scene_bench(build, args.threads)),
                          ("Python advance_to", lambda: python_advance_to(mps, args.threads)),
                          ("Python step() loop", lambda: python_step_loop(mps, args.threads))):
            wall, steps[name] = run()
            runs[name].append(wall)
            print(f"  run {k + 1}/{args.repeat} {name}: {wall:.3f} s, {steps[name]} steps",
                  file=sys.stderr)
    base = statistics.median(runs["mps_scene_bench"])
    print(f"2D reference case, {args.threads} threads, medians of {args.repeat} "
          f"({os.cpu_count()} CPUs):\n")
    print("| driver | steps | wall s (median) | runs | ratio to mps_scene_bench |")
    print("|---|---|---|---|---|")
    for name, walls in runs.items():
        median = statistics.median(walls)
        print(f"| {name} | {steps[name]} | {median:.3f} | "
              f"{' / '.join(f'{w:.3f}' for w in walls)} | {median / base:.3f} |")

    sequential, threaded = [], []
    for k in range(args.repeat):
        sequential.append(pair(mps, in_threads=False))
        threaded.append(pair(mps, in_threads=True))
    s, t = statistics.median(sequential), statistics.median(threaded)
    print(f"\nTwo 2D dam breaks at L/40 to 0.3 s, one engine thread each, medians of {args.repeat}:\n")
    print("| how | wall s (median) | runs |\n|---|---|---|")
    print(f"| one after the other | {s:.3f} | {' / '.join(f'{w:.3f}' for w in sequential)} |")
    print(f"| two Python threads | {t:.3f} | {' / '.join(f'{w:.3f}' for w in threaded)} |")
    print(f"\nspeed-up of the threads: {s / t:.2f}x")


if __name__ == "__main__":
    main()
