"""VTK output and checkpoints from Python: frames that VTK's own reader opens, and a
checkpoint written from Python that the C++ runner restarts bit for bit, and back."""

import subprocess
import xml.etree.ElementTree as ElementTree

import numpy
import pytest

import mps


def dam_break():
    return mps.Simulation(mps.builtin_scene("dam_break_2d", resolution=10), threads=1)


def test_frames_are_written_and_vtk_reads_them(tmp_path):
    vtk = pytest.importorskip("vtk")  # python3-vtk9; scripts/setup.sh test checks that it imports
    simulation = dam_break()
    simulation.write_frames(tmp_path, 0.02)
    simulation.advance_to(0.1)
    simulation.finish_frames()
    frames = ElementTree.parse(tmp_path / "particles.pvd").getroot().findall(".//DataSet")
    assert len(frames) == 6  # t = 0 and five intervals
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(str(tmp_path / frames[-1].get("file")))
    reader.Update()
    assert reader.GetOutput().GetNumberOfPoints() == simulation.counts()["total"]
    simulation.write_vtu(tmp_path / "now.vtu")
    assert (tmp_path / "now.vtu").stat().st_size > 0


def same_state(a, b):
    for axis in range(2):
        assert numpy.array_equal(a.position[axis], b.position[axis])
        assert numpy.array_equal(a.velocity[axis], b.velocity[axis])
    assert numpy.array_equal(a.pressure, b.pressure)
    assert numpy.array_equal(a.id, b.id)


def test_checkpoints_restart_bit_for_bit_between_python_and_cpp(tmp_path, mps_run):
    straight = dam_break()
    straight.advance_to(0.1)
    straight_at_01 = straight.particles(copy=True)
    straight.advance_to(0.15)

    first = dam_break()
    first.advance_to(0.05)
    first.save_checkpoint(tmp_path / "python.mpsckpt")
    header = mps.read_checkpoint_header(tmp_path / "python.mpsckpt")
    assert header["dimension"] == 2 and header["step"] == first.step_count

    # C++ continues Python's checkpoint to 0.1 s and writes its own there.
    subprocess.run([mps_run, "--scene", "dam_break_2d", "--resolution", "10", "--threads", "1",
                    "--restart", str(tmp_path / "python.mpsckpt"), "--end-time", "0.1",
                    "--checkpoint-interval", "0.1", "--output-interval", "0", "--quiet",
                    "--output", str(tmp_path / "cpp")], check=True, stdout=subprocess.DEVNULL)
    resumed = dam_break()
    resumed.restore_checkpoint(tmp_path / "cpp" / "checkpoint.mpsckpt")
    assert resumed.time == pytest.approx(0.1, abs=1e-3)
    same_state(resumed.particles(), straight_at_01)
    # ... and Python continues C++'s checkpoint.
    resumed.advance_to(0.15)
    assert resumed.step_count == straight.step_count
    same_state(resumed.particles(), straight.particles())


def test_a_checkpoint_of_another_scene_is_refused(tmp_path):
    simulation = dam_break()
    simulation.save_checkpoint(tmp_path / "a.mpsckpt")
    other = mps.Simulation(mps.builtin_scene("dam_break_2d", resolution=12), threads=1)
    with pytest.raises(mps.CheckpointError) as error:
        other.restore_checkpoint(tmp_path / "a.mpsckpt")
    assert isinstance(error.value, mps.InputError)
    assert error.value.field.startswith("checkpoint.")
    assert other.time == 0.0


def test_probe_values_match_the_cpp_runner_step_by_step(tmp_path, mps_run):
    # The runner writes a probes.csv row after every step (10 significant digits); the same
    # scene stepped from Python gives the same values at the same steps.
    subprocess.run([mps_run, "--scene", "dam_break_2d", "--resolution", "10", "--threads", "1",
                    "--end-time", "0.05", "--output-interval", "0", "--quiet",
                    "--output", str(tmp_path)], check=True, stdout=subprocess.DEVNULL)
    rows = numpy.genfromtxt(tmp_path / "probes.csv", delimiter=",", names=True)
    simulation = dam_break()
    python_rows = [(0.0, simulation.probes())]
    simulation.add_step_observer(lambda sim, report: python_rows.append((sim.time, sim.probes())))
    simulation.advance_to(0.05)
    assert len(python_rows) == len(rows)
    for row, (t, values) in zip(rows, python_rows):
        assert row["t"] == pytest.approx(t, rel=1e-9, abs=1e-12)
        for column in ("surge_front", "column_height", "energies_kinetic", "energies_potential"):
            assert row[column] == pytest.approx(values[column], rel=1e-9, abs=1e-12), column
