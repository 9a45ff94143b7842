"""mps: the Moving Particle Semi-implicit fluid engine (C++), in Python.

The same engine as the C++ library, not a second one: scenes (built-in, .toml files, or
built field by field), the options of the one option table, 2D and 3D simulations, observers,
progress and cancellation, probes, VTK output and checkpoints. Particle columns are read-only
NumPy views of the engine's storage (no copy), valid until the next call that steps or edits
the simulation. The engine steps with the GIL released. docs/python.md is the reference.
"""

from ._core import (AdvanceResult, CheckpointError, InputError, Options, OptionSection,
                    RunControl, Scene, SimulationError, SolverReport, StageTimes, StepReport,
                    builtin_scene, builtin_scene_names, load_scene, parse_scene,
                    read_checkpoint_header)
from ._core import Simulation as _Simulation

__all__ = ["AdvanceResult", "CheckpointError", "InputError", "Options", "OptionSection",
           "Particles", "RunControl", "Scene", "Simulation", "SimulationError", "SolverReport",
           "StageTimes", "StepReport", "builtin_scene", "builtin_scene_names", "load_scene",
           "parse_scene", "read_checkpoint_header", "scene"]


def scene(source, **size):
    """A Scene from a built-in name, a .toml path, or a Scene (returned as it is).

    `size` (resolution=, l0=, solid_layer=) applies to built-in scenes only.
    """
    if isinstance(source, Scene):
        return source
    text = str(source)
    if text.endswith(".toml"):
        if size:
            raise InputError(f"{', '.join(size)}: a scene file fixes its own size")
        return load_scene(text)
    return builtin_scene(text, **size)


class Particles:
    """The particle columns at one moment: `position` and `velocity` (one array per axis),
    `pressure`, `number_density`, `kind` (0 fluid, 1 wall, 2 dummy), `condition` (0 solved,
    1 free surface, 2 not solved), `id` (stable through reorders), `body` (moving wall index or
    -1). Views of the engine's storage unless copied: valid until the next step or edit."""

    FLUID, WALL, DUMMY = 0, 1, 2

    def __init__(self, columns, time, step):
        self.__dict__.update(columns)
        self.time = time
        self.step = step

    @property
    def size(self):
        return len(self.pressure)

    def __len__(self):
        return self.size

    @property
    def x(self):
        return self.position[0]

    @property
    def y(self):
        return self.position[1]

    @property
    def z(self):
        return self.position[2]

    def positions(self):
        """An (N, dimension) copy of the positions."""
        import numpy
        return numpy.stack(self.position, axis=1)

    def fluid(self):
        """A boolean mask of the fluid particles."""
        return self.kind == self.FLUID

    def __repr__(self):
        return f"<mps.Particles {self.size} at t = {self.time:g} s>"


def _tqdm_progress(total_label):
    """A progress callable drawing a tqdm bar (None when tqdm is not installed)."""
    try:
        from tqdm import tqdm
    except ImportError:
        return None, None
    bar = tqdm(total=1000, desc=total_label, unit="‰", leave=False)

    def update(fraction):
        target = int(fraction * 1000)
        if target > bar.n:
            bar.update(target - bar.n)

    return update, bar


class Simulation(_Simulation):
    """An MPS simulation of the scene's dimension.

    Simulation(scene, options=None, threads=None): `scene` is a Scene, a built-in name or a
    .toml path; `options` replaces the scene's options; `threads` overrides options.threads.
    Raises InputError naming the first bad field.
    """

    def __init__(self, scene_or_name, options=None, threads=None, **size):
        super().__init__(scene(scene_or_name, **size), options, threads)

    def particles(self, copy=False):
        """The particle columns (Particles): read-only views of the engine's storage, valid
        until the next call that steps or edits the simulation; copy=True for arrays of your
        own."""
        return Particles(self._columns(copy), self.time, self.step_count)

    def advance_to(self, end_time, on_step=None, progress=None, control=None):
        """Steps until time >= end_time. on_step(report) after each step; progress: a
        callable(fraction), or True for a tqdm bar when tqdm is installed; control: a
        RunControl to cancel from another thread. Returns an AdvanceResult."""
        bar = None
        if progress is True:
            progress, bar = _tqdm_progress(f"t -> {end_time:g} s")
        try:
            return super().advance_to(end_time, on_step, progress or None, control)
        finally:
            if bar is not None:
                bar.close()

    def advance_for(self, wall_seconds, progress=None, control=None):
        """Steps for a wall-clock budget (at least one step). Returns an AdvanceResult."""
        bar = None
        if progress is True:
            progress, bar = _tqdm_progress(f"{wall_seconds:g} s")
        try:
            return super().advance_for(wall_seconds, progress or None, control)
        finally:
            if bar is not None:
                bar.close()

    def __repr__(self):
        counts = self.counts()
        return (f"<mps.Simulation {self.dimension}D '{self.scene.name}' t = {self.time:g} s, "
                f"{counts['fluid']} fluid / {counts['total']} particles>")
