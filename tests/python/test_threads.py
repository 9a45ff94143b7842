"""The GIL is released while the engine steps: another Python thread runs (and cancels the run)
while a simulation advances, and two simulations in two threads give the results they give one
after the other (the speed-up is measured by bench/python_overhead.py, not asserted here)."""

import threading
import time

import numpy

import mps


def dam_break(resolution):
    return mps.Simulation(mps.builtin_scene("dam_break_2d", resolution=resolution), threads=1)


def test_a_run_is_cancelled_from_another_thread_while_it_steps():
    # With the GIL held for the whole call, this thread could not run until the call returned,
    # and the run would reach its end (tens of seconds of stepping) instead of being cancelled.
    simulation = dam_break(40)
    control = mps.RunControl()
    result = {}
    worker = threading.Thread(target=lambda: result.update(run=simulation.advance_to(20.0, control=control)))
    worker.start()
    time.sleep(0.5)
    control.cancel()
    worker.join(timeout=120)
    assert not worker.is_alive()
    assert result["run"].status == "cancelled"
    assert 0 < simulation.time < 20.0
    assert control.cancelled


def test_two_simulations_in_two_threads_match_their_sequential_runs():
    def run(simulation):
        simulation.advance_to(0.05)
        return simulation.particles(copy=True)

    sequential = [run(dam_break(20)), run(dam_break(20))]
    pair = [dam_break(20), dam_break(20)]
    threads = [threading.Thread(target=s.advance_to, args=(0.05,)) for s in pair]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    for simulation, alone in zip(pair, sequential):
        together = simulation.particles()
        assert numpy.array_equal(together.x, alone.x)
        assert numpy.array_equal(together.pressure, alone.pressure)


def test_a_simulation_stepping_in_one_thread_refuses_the_others():
    simulation = dam_break(40)
    control = mps.RunControl()
    started = threading.Event()
    worker = threading.Thread(target=lambda: simulation.advance_to(
        20.0, progress=lambda fraction: started.set(), control=control))
    worker.start()
    assert started.wait(timeout=60)
    try:
        for call in (simulation.step, simulation.particles, simulation.counts,
                     lambda: simulation.advance_to(30.0)):
            try:
                call()
                raise AssertionError(f"{call} ran while another thread stepped")
            except RuntimeError as error:
                assert "another thread" in str(error)
    finally:
        control.cancel()
        worker.join(timeout=120)
    assert not worker.is_alive()
    simulation.step()  # free again once the call returned


def test_a_callback_reads_but_does_not_step_its_simulation():
    simulation = dam_break(10)
    seen = []
    simulation.add_step_observer(lambda sim, report: seen.append(sim.particles().size))
    simulation.advance_to(0.005)
    assert seen and all(size == seen[0] for size in seen)
    simulation.add_step_observer(lambda sim, report: sim.step())
    try:
        simulation.step()
        raise AssertionError("an observer stepped its own simulation")
    except RuntimeError as error:
        assert "own callbacks" in str(error)
