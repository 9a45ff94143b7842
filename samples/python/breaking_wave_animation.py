"""A live matplotlib animation of a cnoidal wave breaking on the 1:10 slope (uniform_slope_2d).

    /usr/bin/python3 samples/python/breaking_wave_animation.py            # a window
    /usr/bin/python3 samples/python/breaking_wave_animation.py --save wave.gif --frames 40

Each animation frame advances the simulation by --frame-interval simulated seconds and redraws
the particles coloured by pressure from the engine's views (no copy). Without a display (or
with --save) it writes the frames to a file instead (Pillow for .gif, ffmpeg for .mp4).
"""

import argparse
import os

from _find_mps import import_mps

mps = import_mps()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--l0", type=float, default=0.01, help="particle spacing [m] (default 0.01)")
    parser.add_argument("--frame-interval", type=float, default=0.05, help="simulated s per frame")
    parser.add_argument("--frames", type=int, default=80, help="frames (default 80: 4 s)")
    parser.add_argument("--save", default=None, help="write the animation to this file")
    args = parser.parse_args()

    import matplotlib
    if args.save or not os.environ.get("DISPLAY"):
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    simulation = mps.Simulation("uniform_slope_2d", l0=args.l0)
    tank = simulation.scene.tank
    figure, axes = plt.subplots(figsize=(10, 3.2))
    particles = simulation.particles()
    fluid = particles.fluid()
    points = axes.scatter(particles.x[fluid], particles.y[fluid], c=particles.pressure[fluid],
                          s=2, cmap="viridis", vmin=0, vmax=2500)
    walls = ~fluid
    axes.scatter(particles.x[walls], particles.y[walls], s=1, c="0.6")
    axes.set_xlim(tank[0][0], tank[1][0])
    axes.set_ylim(tank[0][1], tank[1][1])
    axes.set_aspect("equal")
    figure.colorbar(points, ax=axes, label="pressure [Pa]")
    title = axes.set_title("")

    def update(frame):
        simulation.advance_to(simulation.time + args.frame_interval)
        view = simulation.particles()
        mask = view.fluid()
        points.set_offsets(view.positions()[mask])
        points.set_array(view.pressure[mask])
        title.set_text(f"t = {simulation.time:.2f} s, {simulation.step_count} steps")
        return points, title

    animation = FuncAnimation(figure, update, frames=args.frames, interval=30, blit=False,
                              repeat=False)
    if args.save or matplotlib.get_backend().lower() == "agg":
        target = args.save or "out/python/breaking_wave.gif"
        from pathlib import Path
        Path(target).parent.mkdir(parents=True, exist_ok=True)
        animation.save(target, writer="pillow" if target.endswith(".gif") else "ffmpeg", fps=20)
        print(f"{args.frames} frames to t = {simulation.time:.2f} s in {target}")
    else:
        plt.show()


if __name__ == "__main__":
    main()
