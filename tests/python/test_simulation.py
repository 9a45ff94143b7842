"""mps.Simulation: 2D and 3D by the scene's dimension, stepping, observers, zero-copy views of
the engine's columns, probes, editing, and the engine's errors as Python exceptions."""

import gc

import numpy
import pytest

import mps


def small_dam_break(**options):
    scene = mps.builtin_scene("dam_break_2d", resolution=10)
    values = scene.options
    values.threads = 1
    values.update(options)
    scene.options = values
    return scene


def test_dimension_follows_the_scene():
    assert mps.Simulation(small_dam_break()).dimension == 2
    simulation = mps.Simulation("hydrostatic_3d", resolution=4, threads=1)
    assert simulation.dimension == 3
    particles = simulation.particles()
    assert len(particles.position) == 3
    assert particles.z.shape == (particles.size,)


def test_step_advance_to_and_advance_for():
    simulation = mps.Simulation(small_dam_break())
    report = simulation.step()
    assert report.step == 1 and report.time == simulation.time > 0
    assert report.solver.converged and report.solver.iterations > 0
    assert report.dt_limit in ("fixed", "dt_max", "cfl", "viscous", "guard")
    result = simulation.advance_to(0.05)
    assert result.status == "reached"
    assert simulation.time >= 0.05
    assert result.steps == simulation.step_count - 1
    budget = simulation.advance_for(0.01)
    assert budget.status == "budget_spent" and budget.steps >= 1


def test_observers_and_callbacks_are_called():
    simulation = mps.Simulation(small_dam_break())
    steps, frames, fractions, reports = [], [], [], []
    observer = simulation.add_step_observer(lambda sim, report: steps.append((sim.time, report.step)))
    simulation.add_frame_observer(0.01, lambda sim, frame: frames.append(frame))
    result = simulation.advance_to(0.05, on_step=reports.append, progress=fractions.append)
    assert len(steps) == len(reports) == result.steps
    assert steps[-1] == (simulation.time, simulation.step_count)
    assert frames == [1, 2, 3, 4, 5]
    assert fractions[-1] == pytest.approx(1.0) and fractions == sorted(fractions)
    assert simulation.remove_observer(observer)
    simulation.step()
    assert len(steps) == result.steps


def test_an_exception_in_an_observer_reaches_the_caller():
    simulation = mps.Simulation(small_dam_break())

    def fail(sim, report):
        raise KeyError("from the observer")

    simulation.add_step_observer(fail)
    with pytest.raises(KeyError, match="from the observer"):
        simulation.step()


def test_views_are_the_engine_columns_without_copies():
    simulation = mps.Simulation(small_dam_break())
    simulation.advance_to(0.02)
    particles = simulation.particles()
    assert particles.pressure.__array_interface__["data"][0] == simulation._column_address("pressure")
    assert particles.x.__array_interface__["data"][0] == simulation._column_address("position0")
    assert particles.id.__array_interface__["data"][0] == simulation._column_address("id")
    assert not particles.pressure.flags.writeable and not particles.pressure.flags.owndata
    with pytest.raises(ValueError):
        particles.pressure[0] = 1.0
    copied = simulation.particles(copy=True)
    assert copied.pressure.flags.owndata and copied.pressure.flags.writeable
    assert numpy.array_equal(copied.pressure, particles.pressure)
    counts = simulation.counts()
    assert particles.size == counts["total"]
    assert int(numpy.count_nonzero(particles.kind == mps.Particles.FLUID)) == counts["fluid"]
    assert int(numpy.count_nonzero(particles.kind == mps.Particles.WALL)) == counts["wall"]
    assert sorted(particles.id.tolist()) == list(range(particles.size))
    assert particles.positions().shape == (particles.size, 2)


def test_views_keep_the_simulation_alive():
    particles = mps.Simulation(small_dam_break()).particles()
    gc.collect()
    assert numpy.isfinite(particles.x).all()


def test_probes_agree_with_the_named_probe_functions():
    simulation = mps.Simulation(small_dam_break())
    simulation.advance_to(0.1)
    values = simulation.probes()
    assert list(values) == simulation.scene.probe_columns
    assert values["surge_front"] == simulation.surge_front()
    assert values["column_height"] == simulation.column_height()
    kinetic, potential = simulation.fluid_energies()
    assert kinetic > 0 and potential > 0
    assert abs(simulation.volume_drift()) < 0.05
    assert 0 < simulation.water_level(0.05) < 0.3


def test_edits_go_through_the_engine():
    simulation = mps.Simulation(small_dam_break())
    before = simulation.counts()["fluid"]
    added = simulation.add_fluid((0.3, 0.2), (0.4, 0.3), velocity=(0.0, -1.0))
    assert added > 0 and simulation.counts()["fluid"] == before + added
    removed = simulation.remove_fluid((0.3, 0.2), (0.4, 0.3))
    assert removed == added
    simulation.set_gravity((0.0, 0.0))
    simulation.step()
    with pytest.raises(mps.InputError) as error:
        simulation.set_gravity((0.0, 0.0, 1.0))
    assert error.value.field == "gravity"
    with pytest.raises(mps.InputError):
        simulation.wall_velocity(0)  # no moving walls in this scene


def test_an_unstable_run_raises_simulation_error_and_keeps_its_state():
    scene = small_dam_break(**{"time_step.cfl": 0.0, "time_step.dt_max": 0.02,
                               "guard.policy": "stop"})
    simulation = mps.Simulation(scene)
    with pytest.raises(mps.SimulationError) as error:
        for _ in range(50):
            kept = simulation.particles(copy=True)
            simulation.step()
    assert isinstance(error.value, RuntimeError)
    assert error.value.check == "cfl"
    assert error.value.particle >= 0
    assert error.value.time == simulation.time
    assert numpy.array_equal(simulation.particles().y, kept.y)


def test_bad_option_in_a_scene_is_refused_at_construction():
    scene = mps.parse_scene(small_dam_break().to_toml().replace("beta = 0.97", "beta = 1.5"))
    with pytest.raises(mps.InputError) as error:
        mps.Simulation(scene)
    assert error.value.field == "options.beta"


def test_progress_true_drives_a_tqdm_bar(monkeypatch):
    # tqdm may not be installed: a stand-in module records what the bar is told.
    import sys
    import types

    bars = []

    class Bar:
        def __init__(self, total, **kwargs):
            self.total, self.n, self.closed = total, 0, False
            bars.append(self)

        def update(self, count):
            self.n += count

        def close(self):
            self.closed = True

    monkeypatch.setitem(sys.modules, "tqdm", types.SimpleNamespace(tqdm=Bar))
    simulation = mps.Simulation(small_dam_break())
    simulation.advance_to(0.02, progress=True)
    assert len(bars) == 1 and bars[0].closed
    assert bars[0].n == bars[0].total  # the bar reached its end


def test_a_moving_wall_is_driven_and_given_a_table():
    simulation = mps.Simulation(mps.builtin_scene("uniform_slope_2d", l0=0.04), threads=1)
    assert simulation.moving_wall_count == 1
    simulation.set_wall_motion(0, [0.0, 1.0], [[0.0, 0.0], [0.1, 0.0]], [[0.1, 0.0], [0.1, 0.0]])
    simulation.advance_to(0.05)
    assert simulation.wall_displacement(0)[0] == pytest.approx(0.1 * simulation.time, rel=1e-9)
    assert simulation.wall_velocity(0) == pytest.approx([0.1, 0.0])
    simulation.drive_wall(0, (0.0, 0.0))  # stopped where it is
    where = simulation.wall_displacement(0)
    simulation.step()
    assert simulation.wall_displacement(0) == pytest.approx(where)
    with pytest.raises(mps.InputError) as error:
        simulation.set_wall_motion(0, [1.0, 0.0], [[0, 0], [0, 0]], [[0, 0], [0, 0]])
    assert "motion" in error.value.field


def test_the_simulation_scene_is_a_copy():
    simulation = mps.Simulation(small_dam_break())
    scene = simulation.scene
    scene.name = "changed"
    assert simulation.scene.name == "dam_break_2d"
