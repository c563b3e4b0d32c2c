"""Halt, stop and real-time catch-up rules of a run (flight_sim.run_control), without ROS.

The rules are those of the module docstring of flight_sim.run_control (formerly in the simulator
node); the multi-process tests of the same rules through the node are in test_faults.py and
test_nodes.py.
"""

import math

import numpy as np
import pytest

from flight_sim import rigid_body
from flight_sim.plant import ConstantForcePlant, ValidityReport
from flight_sim.run_control import GROUND_TOLERANCE_M, MAX_CATCH_UP_FRAMES, RunControl
from flight_sim.simtime import NS_PER_S
from flight_sim.simulation import Simulation

RATE_HZ = 100.0
PERIOD_S = 0.01


class _Plant(ConstantForcePlant):
    """A body under a constant force whose validity range is |u| <= u_max_mps, and whose step can
    be made to diverge (``diverge = True``: the state becomes non-finite)."""

    u_max_mps = math.inf
    diverge = False

    def step(self, t, x, u, dt):
        super().step(t, x, u, dt)
        if self.diverge:
            x[7] = math.inf
        return x

    def check_validity(self, x):
        if abs(x[7]) > self.u_max_mps:
            return ValidityReport(
                False, (f"u {x[7]:.1f} m/s outside [-{self.u_max_mps:g}, {self.u_max_mps:g}] m/s",)
            )
        return ValidityReport()


def _run(
    force_frd=(0.0, 0.0, -9.80665), altitude_m=100.0, v_frd=(0.0, 0.0, 0.0), stop_at_ns=0, **kw
):
    plant = _Plant(rigid_body.MassProperties(1.0, np.eye(3)), force_frd=force_frd)
    x0 = np.zeros(13)
    x0[2] = -altitude_m
    x0[3] = 1.0
    x0[7:10] = v_frd
    sim = Simulation(plant, x0, rate_hz=RATE_HZ, mode="realtime")
    return sim, plant, RunControl(sim, plant, stop_at_ns=stop_at_ns, **kw)


def test_a_frame_that_diverges_is_undone_and_halts_the_run():
    sim, plant, run = _run()
    assert run.advance_frame(0.0) is None
    x_last = sim.x.copy()
    plant.diverge = True
    msg = run.advance_frame(0.0)
    # t of the failed step
    assert msg == "numerical divergence: state became non-finite at t = 0.020000 s; run stopped"
    np.testing.assert_array_equal(sim.x, x_last)  # the last finite state stays published
    assert run.halted == msg
    assert run.poll_stop() == (True, None)


def test_validity_range_and_ground_contact_halt_the_run_with_the_reason():
    sim, plant, run = _run(force_frd=(10.0, 0.0, -9.80665))
    plant.u_max_mps = 0.15  # u grows 0.1 m/s per frame
    assert run.advance_frame(0.0) is None
    msg = run.advance_frame(0.0)
    assert msg.startswith(
        "left the model's validity range: u 0.2 m/s outside [-0.15, 0.15] m/s at t = 0.020000 s"
    )
    # free fall from 1 m: ground contact once z_ned > GROUND_TOLERANCE_M
    sim, _, run = _run(force_frd=(0.0, 0.0, 0.0), altitude_m=1.0)
    msgs = [run.advance_frame(0.0) for _ in range(60)]
    halts = [m for m in msgs if m]
    assert len(halts) >= 1 and halts[0].startswith("ground contact: altitude -")
    k = msgs.index(halts[0])
    t = (k + 1) * PERIOD_S
    assert 0.5 * 9.80665 * t**2 - 1.0 > GROUND_TOLERANCE_M  # halted only below the tolerance
    t_prev = k * PERIOD_S
    assert 0.5 * 9.80665 * t_prev**2 - 1.0 <= GROUND_TOLERANCE_M + 1e-9


def test_stop_time_is_reported_once_and_a_new_stop_time_lets_the_run_go_on():
    sim, _, run = _run(stop_at_ns=3 * NS_PER_S // 100)
    seen = []
    for _ in range(10):
        stopped, finished = run.poll_stop()
        seen.append(finished)
        if not stopped:
            run.advance_frame(0.0)
    assert sim.t_ns == 30_000_000
    assert [m for m in seen if m] == ["finished at t = 0.030000 s"]
    assert run.finished
    run.stop_at_ns = 5 * NS_PER_S // 100
    assert not run.finished and run.poll_stop() == (False, None)
    run.stop_at_ns = 0
    assert run.poll_stop() == (False, None)  # 0 = never


def test_reset_clears_halt_finish_and_the_real_time_clock():
    sim, _, run = _run()
    run.halt("test")
    run.finished = True
    run.realtime_tick(5.0)
    run.reset()
    assert (
        run.halted is None and not run.finished and run.rt_start_s is None and run.rt_frames == 0
    )


def test_realtime_ticks_run_the_frames_due_on_absolute_deadlines():
    sim, _, run = _run()
    assert run.next_deadline_s(100.0) == 100.0  # not started: now
    tick = run.realtime_tick(100.0)  # the first tick starts the clock
    assert not tick.ran and sim.t_ns == 0 and run.rt_start_s == 100.0
    assert run.next_deadline_s(100.0) == pytest.approx(100.0 + PERIOD_S)
    tick = run.realtime_tick(100.0 + 0.5 * PERIOD_S)  # early: nothing due
    assert not tick.ran
    tick = run.realtime_tick(100.0 + PERIOD_S)  # on the deadline: that frame counts
    assert tick.ran and tick.frames_due == 1 and sim.frame_index == 1
    tick = run.realtime_tick(100.0 + 3.2 * PERIOD_S)  # late by two frames: catch up
    assert tick.ran and tick.frames_due == 2 and sim.frame_index == 3
    assert run.next_deadline_s(0.0) == pytest.approx(100.0 + 4 * PERIOD_S)


def test_after_a_long_stall_at_most_max_catch_up_frames_run_and_sim_time_slips():
    sim, _, run = _run()
    run.realtime_tick(0.0)
    tick = run.realtime_tick(1.0)  # 100 frames due after a 1 s stall
    assert tick.ran and tick.frames_due == 100  # the node counts frames_due - 1 missed ticks
    assert sim.frame_index == MAX_CATCH_UP_FRAMES  # not a burst through 1 s of sim time
    assert run.rt_frames == MAX_CATCH_UP_FRAMES
    # the deadlines moved on
    assert run.rt_start_s == pytest.approx((100 - MAX_CATCH_UP_FRAMES) * PERIOD_S)
    tick = run.realtime_tick(1.0 + PERIOD_S)  # the next deadline: back to one frame per tick
    assert tick.ran and tick.frames_due == 1 and sim.frame_index == MAX_CATCH_UP_FRAMES + 1


def test_catching_up_never_runs_past_the_stop_time_and_a_halt_ends_the_tick():
    sim, _, run = _run(stop_at_ns=3 * NS_PER_S // 100)
    run.realtime_tick(0.0)
    tick = run.realtime_tick(5 * PERIOD_S)
    assert tick.ran and sim.t_ns == 30_000_000
    tick = run.realtime_tick(6 * PERIOD_S)
    assert not tick.ran and tick.finished_message == "finished at t = 0.030000 s"
    assert run.next_deadline_s(7.0) == pytest.approx(7.0 + PERIOD_S)  # stopped: poll once a period
    sim, plant, run = _run(force_frd=(10.0, 0.0, -9.80665))
    plant.u_max_mps = 0.15
    run.realtime_tick(0.0)
    tick = run.realtime_tick(5 * PERIOD_S)
    assert tick.ran and tick.halt_message.startswith("left the model's validity range")
    assert sim.frame_index == 2  # stopped at the frame that left the range
    assert not run.realtime_tick(6 * PERIOD_S).ran


def test_bad_catch_up_limit_is_refused():
    sim, plant, _ = _run()
    with pytest.raises(ValueError, match="max_catch_up_frames"):
        RunControl(sim, plant, max_catch_up_frames=0)
