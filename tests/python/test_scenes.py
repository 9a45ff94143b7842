"""mps.Scene: built-in scenes, scene files, text round trips and scenes built field by field,
which run the same particles as the built-in scene they copy."""

import os

import numpy
import pytest

import mps


def test_builtin_scenes_by_name_and_size():
    assert "dam_break_2d" in mps.builtin_scene_names()
    scene = mps.builtin_scene("dam_break_2d", resolution=40)
    assert scene.dimension == 2
    assert scene.l0 == pytest.approx(0.146 / 40)
    assert mps.builtin_scene("hydrostatic_3d", resolution=10).dimension == 3
    with pytest.raises(mps.InputError) as error:
        mps.builtin_scene("no_such_scene")
    assert error.value.field == "scene"


def test_scene_files_load_and_round_trip(scenes_dir, tmp_path):
    path = os.path.join(scenes_dir, "lobovsky_2014_h300.toml")
    scene = mps.load_scene(path)
    text = scene.to_toml()
    again = mps.parse_scene(text)
    assert again.to_toml() == text
    assert again.probe_columns == scene.probe_columns
    copy = tmp_path / "copy.toml"
    copy.write_text(text)
    assert mps.scene(str(copy)).to_toml() == text


def test_bad_scene_text_names_key_and_line():
    with pytest.raises(mps.InputError) as error:
        mps.parse_scene('dimension = 2\nl0 = "fine"\n', "bad.toml")
    assert "l0" in error.value.field
    assert "bad.toml" in str(error.value)


def dam_break_from_fields(resolution):
    """The built-in dam_break_2d, field by field (include/mps/scene.hpp, dam_break_scene)."""
    width = 0.146
    scene = mps.Scene(2)
    scene.name = "dam_break_2d"
    scene.l0 = width / resolution
    scene.gravity = (0.0, -9.81)
    scene.tank = ((0.0, 0.0), (4 * width, 3 * width))
    scene.fluid_blocks = [((0.0, 0.0), (width, 2 * width))]
    scene.end_time = 1.0
    return scene


def test_a_scene_built_from_fields_runs_as_the_builtin_one():
    built = mps.Simulation(dam_break_from_fields(10), threads=1)
    builtin = mps.Simulation(mps.builtin_scene("dam_break_2d", resolution=10), threads=1)
    assert built.counts() == builtin.counts()
    built.advance_to(0.05)
    builtin.advance_to(0.05)
    a, b = built.particles(), builtin.particles()
    assert built.step_count == builtin.step_count
    for axis in range(2):
        assert numpy.array_equal(a.position[axis], b.position[axis])
    assert numpy.array_equal(a.pressure, b.pressure)


def test_field_errors_name_the_field():
    scene = mps.Scene(2)
    with pytest.raises(mps.InputError) as error:
        scene.tank = ((0.0, 0.0), (1.0, 2.0, 3.0))
    assert error.value.field == "scene.tank.hi"
    with pytest.raises(mps.InputError) as error:
        scene.l0 = "small"
    assert error.value.field == "scene.l0"
    with pytest.raises(mps.InputError) as error:
        mps.Scene(4)
    assert error.value.field == "dimension"
    scene = dam_break_from_fields(10)
    scene.l0 = -0.01
    with pytest.raises(mps.InputError) as error:
        mps.Simulation(scene)
    assert error.value.field == "scene.l0"
    assert error.value.value.startswith("-0.01")


def test_scene_options_are_a_copy_to_assign_back():
    scene = mps.builtin_scene("dam_break_2d")
    options = scene.options
    default = mps.Options().solver.tolerance
    options.solver.tolerance = default / 10
    assert scene.options.solver.tolerance == default
    scene.options = options
    assert scene.options.solver.tolerance == default / 10
    assert mps.Simulation(scene).options.solver.tolerance == default / 10
