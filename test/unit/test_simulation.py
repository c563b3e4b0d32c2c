"""The simulator's pure core (flight_sim.simulation): no ROS, no processes.

References: analytic kinematics (free fall z = ½ g t², exact for RK4 on a quadratic), the
definitions of α, β (seed 001, "Aerodynamic angles": α = atan2(w, u), β = asin(v / V)), hover
equilibrium (specific force = −g along z_frd), the Etkin 747 flight condition (u0 = 774 ft/s =
235.9 m/s at 40,000 ft = 12,192 m, ../shared/reference/b747_etkin.yaml), and the lockstep /
failsafe rules stated in the module docstring of flight_sim.simulation and in docs/topics.md (run
rules: flight_sim.run_control).
"""

import math

import numpy as np
import pytest

from flight_sim import rigid_body
from flight_sim.commands import (
    ACCEPTED,
    DUPLICATE_CHANNEL,
    FUTURE,
    NOT_FINITE,
    STALE,
    UNKNOWN_CHANNEL,
    Admission,
    SenderLog,
)
from flight_sim.constants import G0_MPS2
from flight_sim.initial_condition import InitialCondition
from flight_sim.integrate import RK4
from flight_sim.limits import ChannelLimits
from flight_sim.lockstep import parse_participants
from flight_sim.outputs import flight_outputs
from flight_sim.plant import ConstantForcePlant
from flight_sim.sim_builder import build_simulation
from flight_sim.simulation import Simulation
from flight_sim.simulator_settings import SimulatorSettings
from flight_sim.timing import RollingStats


class TwoInputPlant(ConstantForcePlant):
    """Rigid body whose FRD x-force is input 'thrust' [N] and z-moment input 'yaw' [N m]."""

    INPUT_NAMES = ("thrust", "yaw")
    INPUT_UNITS = ("N", "N m")

    def rhs(self, t, x, u, out):
        return rigid_body.derivatives(
            x, (u[0], 0.0, 0.0), (0.0, 0.0, u[1]), self.mass_props, self.g_mps2, out
        )

    def step(self, t, x, u, dt):
        # the parent's compiled step integrates its constant force; this plant's force is the input
        return RK4(self.rhs, 13, self.post_step).step(t, x, u, dt)


def _plant(g=G0_MPS2):
    return TwoInputPlant(
        rigid_body.MassProperties(2.0, rigid_body.inertia_tensor(1.0, 1.0, 1.0)), g=g
    )


def _x0():
    x = np.zeros(13)
    x[3] = 1.0
    return x


def _sim(**kw):
    limits = [ChannelLimits("thrust", -10.0, 10.0, 1.0), ChannelLimits("yaw", -1.0, 1.0, 0.0)]
    return Simulation(_plant(), _x0(), limits=limits, **kw)


def test_free_fall_matches_half_g_t_squared():
    sim = Simulation(
        ConstantForcePlant(rigid_body.MassProperties(1.0, np.eye(3))), _x0(), rate_hz=100.0
    )
    for _ in range(100):
        sim.step()
    assert sim.t_ns == 1_000_000_000  # integer ns: exact after 100 steps of 10 ms
    # RK4 integrates the quadratic z(t) exactly; tolerance = round-off of 100 steps
    assert sim.x[2] == pytest.approx(0.5 * G0_MPS2 * 1.0**2, rel=1e-12)
    # in free fall an accelerometer reads zero specific force
    np.testing.assert_allclose(sim.specific_force_frd(), 0.0, atol=1e-12)


def test_commands_are_held_and_clipped_to_limits():
    sim = _sim(mode="lockstep")
    assert sim.u_applied.tolist() == [1.0, 0.0]  # neutral before any command
    assert sim.command("ctl", ["thrust"], [50.0], 0) == ACCEPTED
    sim.advance_frame()
    assert sim.u_applied.tolist() == [10.0, 0.0]  # clipped to max, other channel untouched
    # ẋ = F/m = 10 N / 2 kg over 10 ms (force constant along x_frd, no rotation): u = 0.05 m/s
    assert sim.x[7] == pytest.approx(0.05, rel=1e-12)


def test_bad_commands_change_nothing():
    sim = _sim()
    assert sim.command("ctl", ["nozzle"], [1.0], 0) == UNKNOWN_CHANNEL
    assert sim.command("ctl", ["thrust", "yaw"], [1.0], 0) == UNKNOWN_CHANNEL  # length mismatch
    assert sim.command("ctl", ["thrust"], [math.nan], 0) == NOT_FINITE
    assert sim.command("ctl", ["thrust", "yaw"], [2.0, math.inf], 0) == NOT_FINITE
    assert [c.stamp_ns for c in sim.channels] == [-1, -1]
    assert sim.rejections[("ctl", UNKNOWN_CHANNEL)] == 2
    assert sim.rejections[("ctl", NOT_FINITE)] == 2


def test_lockstep_stale_and_future_stamps():
    sim = _sim(participants=parse_participants(["a"], 10_000_000))
    sim.command("a", [], [], 0)
    sim.advance_frame()  # now t = 10 ms
    assert sim.command("a", ["thrust"], [3.0], 0) == STALE  # answer to the previous frame
    assert sim.command("a", ["thrust"], [3.0], 20_000_000) == FUTURE  # protocol error
    assert sim.barrier.protocol_errors == {"a": 1}
    assert not sim.can_advance()
    assert sim.channels[0].stamp_ns == -1  # neither was applied
    assert sim.command("a", ["thrust"], [3.0], 10_000_000) == ACCEPTED
    assert sim.can_advance()


def test_barrier_waits_for_every_due_participant_with_decimation():
    frame = 10_000_000
    parts = parse_participants(["fast", "slow@50"], frame)  # slow: every 2nd frame (20 ms)
    assert parts[1].every_frames == 2
    sim = _sim(participants=parts)
    assert sim.barrier.waiting == ("fast", "slow")
    sim.command("fast", [], [], 0)
    assert not sim.can_advance() and sim.barrier.waiting == ("slow",)
    sim.command("slow", ["yaw"], [0.5], 0)
    assert sim.can_advance()
    sim.advance_frame()  # frame 1: only fast is due
    assert sim.barrier.waiting == ("fast",)
    sim.command("fast", [], [], frame)
    sim.advance_frame()  # frame 2: both again
    assert sim.barrier.waiting == ("fast", "slow")


def test_participant_period_must_be_whole_frames():
    with pytest.raises(ValueError, match="whole multiple"):
        parse_participants(["x@30"], 10_000_000)  # 33.3 ms is not a multiple of 10 ms
    with pytest.raises(ValueError, match="listed twice"):
        parse_participants(["x", "x@50"], 10_000_000)
    with pytest.raises(ValueError, match="not a number"):
        parse_participants(["x@fast"], 10_000_000)


def test_silent_participant_is_reported_by_name_then_rejoins():
    frame = 10_000_000
    sim = _sim(participants=parse_participants(["pitch", "roll"], frame))
    sim.barrier.open(0, 0, wall_s=100.0)
    sim.command("pitch", [], [], 0)
    assert sim.barrier.expire(100.5, 1.0) == ()  # not yet
    assert sim.barrier.expire(101.0, 1.0) == ("roll",)  # reported by name
    assert sim.can_advance()
    sim.advance_frame(wall_s=101.0)
    assert sim.barrier.waiting == ("pitch",)  # roll no longer awaited...
    assert sim.barrier.timeout_counts == {"pitch": 0, "roll": 1}
    sim.command("roll", [], [], frame)  # ...until it answers again
    sim.command("pitch", [], [], frame)
    sim.advance_frame(wall_s=101.1)
    assert sim.barrier.waiting == ("pitch", "roll")


def test_failsafe_after_timeout_and_recovery():
    sim = _sim(command_timeout_s=0.05)
    sim.command("ctl", ["thrust"], [4.0], 0)
    for _ in range(5):  # 50 ms: age = timeout, still valid
        sim.advance_frame()
        sim.command("ctl", [], [], sim.t_ns)
    assert sim.failsafe_channels == () and sim.u_applied[0] == 4.0
    sim.advance_frame()  # 60 ms > 50 ms
    assert sim.failsafe_channels == ("thrust",)
    assert sim.u_applied[0] == 1.0  # neutral (trim) value
    assert sim.u_applied[1] == 0.0  # never-commanded channel: not in failsafe
    sim.command("ctl", ["thrust"], [5.0], sim.t_ns)
    sim.advance_frame()
    assert sim.failsafe_channels == () and sim.u_applied[0] == 5.0


def test_realtime_accepts_older_stamps_but_not_out_of_order():
    sim = _sim(mode="realtime")
    for _ in range(3):
        sim.advance_frame()
    assert sim.command("ctl", ["thrust"], [2.0], 20_000_000) == ACCEPTED  # answers an older frame
    assert sim.command("ctl", ["thrust"], [3.0], 10_000_000) == STALE  # older than the last one
    assert sim.command("ctl", ["thrust"], [3.0], 40_000_000) == FUTURE
    assert sim.channels[0].value == 2.0


def test_latency_is_receive_minus_publish_wall_time():
    sim = _sim(mode="realtime")
    sim.mark_published(10.0)
    sim.command("ctl", ["yaw"], [0.1], 0, wall_s=10.0015)
    assert sim.latency.count == 1
    assert sim.latency.percentile(50) == pytest.approx(0.0015, abs=1e-12)


def test_reset_restores_initial_state_and_clears_commands():
    sim = _sim()
    sim.command("ctl", ["thrust"], [9.0], 0)
    for _ in range(10):
        sim.advance_frame()
    sim.reset()
    assert sim.t_ns == 0 and sim.step_index == 0
    np.testing.assert_array_equal(sim.x, _x0())
    assert sim.u_applied.tolist() == [1.0, 0.0] and sim.channels[0].stamp_ns == -1
    with pytest.raises(ValueError):
        sim.reset(x0=np.zeros(5))  # refused, nothing changed
    np.testing.assert_array_equal(sim.x, _x0())


@pytest.mark.parametrize(
    "kw, text",
    [
        (dict(mode="turbo"), "mode"),
        (dict(rate_hz=0.5), "rate_hz"),
        (dict(publish_every=0), "publish_every"),
        (dict(command_timeout_s=0.0), "command_timeout_s"),
    ],
)
def test_bad_settings_are_refused(kw, text):
    with pytest.raises(ValueError, match=text):
        _sim(**kw)


def test_flight_outputs_aerodynamic_angles_and_wind():
    x = _x0()
    x[7:10] = (100.0, 10.0, 5.0)  # body velocity, level attitude
    out = flight_outputs(x)
    v = math.sqrt(100.0**2 + 10.0**2 + 5.0**2)
    assert out.airspeed_mps == pytest.approx(v, rel=1e-15)
    assert out.alpha_rad == pytest.approx(math.atan2(5.0, 100.0), rel=1e-15)
    assert out.beta_rad == pytest.approx(math.asin(10.0 / v), rel=1e-15)
    assert out.chi_rad == pytest.approx(math.atan2(10.0, 100.0), rel=1e-15)  # course over ground
    assert out.gamma_rad == pytest.approx(-math.asin(5.0 / v), rel=1e-14)  # w > 0 descends (NED)
    # a 10 m/s head wind (air moving south) adds 10 m/s of airspeed, no angle change in u alone
    out_w = flight_outputs(x, wind_ned_mps=(-10.0, 0.0, 0.0))
    assert out_w.airspeed_mps == pytest.approx(math.sqrt(110.0**2 + 10.0**2 + 5.0**2), rel=1e-15)


def test_quadrotor_hover_build_and_specific_force():
    built = build_simulation(
        SimulatorSettings(vehicle="x500", initial=InitialCondition(altitude_m=10.0))
    )
    sim = built.sim
    assert sim.input_names == ("rotor_0", "rotor_1", "rotor_2", "rotor_3")
    assert built.extra_state_names == (
        "omega_rotor_0_radps",
        "omega_rotor_1_radps",
        "omega_rotor_2_radps",
        "omega_rotor_3_radps",
    )
    for _ in range(100):
        sim.advance_frame()
    # hover: position held to round-off over 1 s, accelerometer reads −g along z_frd (thrust
    # balances weight)
    assert abs(sim.x[2] + 10.0) < 1e-9
    np.testing.assert_allclose(sim.specific_force_frd(), [0.0, 0.0, -G0_MPS2], atol=1e-9)


def test_b747_trim_initial_condition_is_the_etkin_flight_condition():
    built = build_simulation(SimulatorSettings(vehicle="b747_cruise"))
    out = built.outputs()
    # Etkin & Reid 747 case: u0 = 774 ft/s = 235.9 m/s at 40,000 ft = 12,192 m (b747_etkin.yaml)
    assert out.airspeed_mps == pytest.approx(235.9, abs=0.01)
    assert out.altitude_m == pytest.approx(12192.0, abs=1e-6)
    sim = built.sim
    for _ in range(500):  # 5 s at trim inputs: still in trim
        sim.advance_frame()
    out = built.outputs()
    assert abs(out.altitude_m - 12192.0) < 0.05 and abs(out.theta_rad) < 1e-5


def test_bad_initial_conditions_are_refused():
    with pytest.raises(ValueError, match="initial.state"):
        InitialCondition(kind="state")
    with pytest.raises(ValueError, match="not both"):
        InitialCondition(airspeed_mps=200.0, mach=0.8)
    with pytest.raises(ValueError, match="17 finite numbers"):
        build_simulation(
            SimulatorSettings(
                vehicle="x500", initial=InitialCondition(kind="state", state=(0.0,) * 13)
            )
        )
    with pytest.raises(ValueError, match="wind_ned_mps"):
        SimulatorSettings(wind_ned_mps=(1.0, 2.0))


def test_rolling_stats_percentiles_past_the_exact_buffer_within_the_stated_resolution():
    """Beyond EXACT_SAMPLES the percentiles come from the log histogram: within ±0.25 % (half a
    bin) of numpy's exact percentile of the same samples (lognormal latencies, 0.1 .. 10 ms)."""
    rng = np.random.default_rng(7)
    samples = np.exp(rng.normal(math.log(1e-3), 0.8, 50_000))
    stats = RollingStats()
    for v in samples:
        stats.add(v)
    assert stats.count == samples.size and stats.max == samples.max()
    for pct in (50, 90, 99, 99.9):
        assert stats.percentile(pct) == pytest.approx(np.percentile(samples, pct), rel=0.0026)
    stats.reset()
    assert stats.count == 0 and math.isnan(stats.percentile(50))


def test_timed_out_participant_rejoins_on_a_stale_answer_when_nothing_else_paces():
    """Issue 18: with the only participant timed out, frames run free, so every answer it sends
    after it wakes up is stale by the time it arrives; the first of them (stamped at or after the
    frame it timed out on) puts it back in the barrier, and the run waits for it again."""
    frame = 10_000_000
    sim = _sim(participants=parse_participants(["pitch"], frame))
    for k in range(3):
        assert sim.command("pitch", [], [], k * frame) == ACCEPTED
        sim.advance_frame(wall_s=100.0)
    assert sim.barrier.expire(101.0, 1.0) == ("pitch",)  # silent at frame 3
    for _ in range(50):  # nothing paces the run now
        assert sim.can_advance()
        sim.advance_frame(wall_s=101.0)
    assert sim.barrier.timed_out == {"pitch"}
    # an answer older than the frame it timed out on (under way before it stalled) does not count
    assert sim.command("pitch", [], [], 2 * frame) == STALE
    assert sim.barrier.timed_out == {"pitch"} and sim.can_advance()
    assert sim.command("pitch", [], [], 7 * frame) == STALE  # woken, answering its backlog
    assert sim.barrier.timed_out == set() and sim.barrier.rejoined == [("pitch", 7 * frame)]
    assert sim.barrier.rejoin_counts == {"pitch": 1}
    assert not sim.can_advance() and sim.barrier.waiting == ("pitch",)  # awaited again, now
    assert sim.command("pitch", [], [], 8 * frame) == STALE  # the rest of its backlog
    assert sim.command("pitch", [], [], sim.t_ns) == ACCEPTED  # the current frame
    assert sim.can_advance()
    sim.advance_frame(wall_s=102.0)
    assert sim.barrier.waiting == ("pitch",) and sim.barrier.rejoin_counts == {"pitch": 1}


def test_timed_out_decimated_participant_is_awaited_from_its_next_due_frame():
    frame = 10_000_000
    sim = _sim(participants=parse_participants(["fast", "slow@50"], frame))
    sim.barrier.open(0, 0, wall_s=100.0)
    sim.command("fast", [], [], 0)
    assert sim.barrier.expire(101.0, 1.0) == ("slow",)
    sim.advance_frame(wall_s=101.0)  # frame 1: slow not due
    assert sim.command("slow", [], [], 0) == STALE  # alive again
    assert sim.barrier.waiting == ("fast",)  # not due at frame 1
    sim.command("fast", [], [], frame)
    sim.advance_frame(wall_s=101.0)  # frame 2
    assert sim.barrier.waiting == ("fast", "slow")


def test_a_channel_named_twice_refuses_the_whole_command():
    sim = _sim()
    assert sim.command("ctl", ["thrust", "thrust"], [1.0, 2.0], 0) == DUPLICATE_CHANNEL
    assert sim.channels[0].stamp_ns == -1  # nothing applied, neither value wins
    assert sim.rejections[("ctl", DUPLICATE_CHANNEL)] == 1
    assert sim.command("ctl", ["thrust"], [2.0], 0) == ACCEPTED


def test_admission_budget_per_sender_and_frame_but_never_for_an_awaited_answer():
    adm = Admission()
    assert all(adm.admit("flood", 0, False) for _ in range(Admission.MAX_PER_FRAME))
    assert not adm.admit("flood", 0, False)  # over its budget in this frame
    assert adm.admit("pilot", 0, False)  # another sender has its own budget
    assert all(adm.admit("flood", 0, True) for _ in range(100))  # awaited answers always pass
    assert adm.admit("flood", 1, False)  # a new frame, a new budget
    for k in range(Admission.MAX_SOURCES):
        assert adm.admit(f"s{k}", 2, False)
    assert not adm.admit("one_more", 2, False)  # bounded number of senders per frame
    assert adm.admit("s0", 2, False)  # a sender already counted keeps its budget


def test_sender_log_reports_a_second_writer_under_one_name():
    log = SenderLog(n for n in ["pitch"])  # any iterable
    assert [log.note("pitch", s) for s in (1, 2, 3)] == [None, None, None]
    assert log.note("pitch", 1) == 3  # another writer's numbering (or a restart)
    assert log.changes == {"pitch": 1} and log.lost == {"pitch": 0}
    assert log.note("pitch", 5) is None and log.lost == {"pitch": 3}  # 2, 3, 4 never arrived
    assert log.note("other", 1) is None and log.note("pitch", None) is None
    assert log.note_gid("pitch", "aa") is None and log.note_gid("pitch", "aa") is None
    assert log.note_gid("pitch", "bb") == "aa" and log.changes == {"pitch": 2}
