# Size (~410 lines): the simulator and controller nodes' topic cases share one probe harness.
"""Topic-level tests of the simulator and controller nodes (HIL style): the nodes run as
subprocesses from the venv on a unique ROS_DOMAIN_ID with localhost discovery (``ros_env``); this
test process is a *probe* node (in-process rclpy on its own context) that plays the lockstep
participant, so every frame advances only when the test says so.  Waits are on events (a message
with a given stamp, a service), each with an explicit wall-clock timeout; exit codes are checked
after SIGINT/SIGTERM.
The probe and the start/stop harness are in test/node_harness.py.

References: REP-103 (ENU world, FLU body; yaw measured from east, counter-clockwise), the Etkin 747
flight condition (40,000 ft = 12,192 m, level flight so the accelerometer reads +g up in FLU with
the vehicle file's g = 9.81 m/s²), and the protocol of docs/topics.md.
"""

import math
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")
from nav_msgs.msg import Odometry  # noqa: E402 (after importorskip)
from std_srvs.srv import SetBool, Trigger  # noqa: E402 (after importorskip)

# The harness lives in test/node_harness.py; its names are re-exported here for the test files that
# import them from test_nodes (test_lockstep, test_lockstep_recovery, test_simulator_guards).
from node_harness import (  # noqa: E402, F401 (after importorskip; re-exported, a pytest fixture)
    EVENT_TIMEOUT_S,
    FRAME_NS,
    START_TIMEOUT_S,
    VENV_BIN,
    Probe,
    log_text,
    probe_env,
    stamp_ns,
    start,
    stop,
)


def enu_yaw_pitch_roll(o):
    """(yaw, pitch, roll) [rad] of a ROS (x, y, z, w) quaternion, ZYX about the parent's axes (tf
    convention)."""
    x, y, z, w = o.x, o.y, o.z, o.w
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    return yaw, pitch, roll


# -------------------------------------------------------------------------------------------------
def test_simulator_rep103_lockstep_failsafe_services_and_parameters(probe_env, tmp_path):
    """One simulator (747 trimmed in a 20° right bank, heading 30°) with participants probe and
    ghost."""
    sim = start(
        "simulator",
        [
            "-p",
            "vehicle:=b747_cruise",
            "-p",
            "initial.bank_deg:=20.0",
            "-p",
            "initial.heading_deg:=30.0",
            "-p",
            "lockstep_controllers:=[probe, ghost]",
            "-p",
            "startup_timeout_s:=3.0",
            "-p",
            # far above the probe's longest silence below (the negative cases check that frame 2
            # does not come while the probe withholds its answer; with 2 s a loaded clean-clone run
            # timed the probe out and the simulator went on without it)
            "lockstep_timeout_s:=30.0",
            "-p",
            "command_timeout_s:=0.05",
        ],
        probe_env,
        tmp_path,
    )
    probe = Probe(probe_env)
    try:
        odom = probe.wait_frame(0, START_TIMEOUT_S)
        # REP-103: world ENU 'odom', body FLU 'base_link'; altitude up; heading 30° from north =
        # yaw 60° from east; right bank (φ > 0 about x_frd) is positive roll about x_flu; level-ish
        # pitch.
        assert odom.header.frame_id == "odom" and odom.child_frame_id == "base_link"
        assert odom.pose.pose.position.z == pytest.approx(12192.0, abs=1e-6)
        yaw, pitch, roll = enu_yaw_pitch_roll(odom.pose.pose.orientation)
        assert math.degrees(yaw) == pytest.approx(
            60.0, abs=0.5
        )  # ψ = 30° at t = 0, ±β/turn geometry
        assert math.degrees(roll) == pytest.approx(20.0, abs=0.5)
        assert abs(math.degrees(pitch)) < 3.0
        # body-frame twist in FLU: forward speed ≈ 235.9 m/s (Etkin u0), x_flu = x_frd
        assert odom.twist.twist.linear.x == pytest.approx(235.9, abs=1.0)
        # the accelerometer in a coordinated 20° turn reads n = 1/cos φ times g along the lift
        # (body up)
        probe.spin_until(
            lambda: 0 in probe.imu and probe.clock, EVENT_TIMEOUT_S, "imu and /clock of frame 0"
        )
        imu = probe.imu[0]
        f = np.array(
            [imu.linear_acceleration.x, imu.linear_acceleration.y, imu.linear_acceleration.z]
        )
        assert np.linalg.norm(f) == pytest.approx(9.81 / math.cos(math.radians(20.0)), rel=2e-3)
        assert f[2] > 9.0
        assert probe.clock and probe.clock[0] == 0

        # frame 0: the ghost never answers -> reported by name after startup_timeout_s, then no
        # longer awaited
        probe.answer(0)
        probe.spin_until(
            lambda: any("ghost" in e for e in probe.events()), 20.0, "a diagnostic naming ghost"
        )
        probe.wait_frame(FRAME_NS)
        # without the probe's answer the simulator does not advance (negative case)
        probe.spin_for(0.5)
        assert 2 * FRAME_NS not in probe.odom

        # a future stamp is a protocol error (counted for the sender), and does not advance the
        # frame
        probe.answer(5 * FRAME_NS)
        probe.spin_until(
            lambda: (
                (probe.diag_values("simulator: lockstep")[0] or {}).get("protocol_errors.probe")
                == "1"
            ),
            10.0,
            "protocol error counted for probe",
        )
        assert 2 * FRAME_NS not in probe.odom

        # failsafe: elevator commanded once, then only empty answers -> after 50 ms back to neutral
        # + WARN
        neutral = probe.act[0]["elevator"]
        probe.answer(FRAME_NS, ["elevator"], [neutral + 0.05])
        t = FRAME_NS
        for _ in range(3):
            t += FRAME_NS
            probe.wait_frame(t)
            probe.answer(t)
        assert probe.act[t]["elevator"] == pytest.approx(neutral + 0.05, abs=1e-12)  # held
        for _ in range(4):
            t += FRAME_NS
            probe.wait_frame(t)
            probe.answer(t)
        t += FRAME_NS
        probe.wait_frame(t)
        assert probe.act[t]["elevator"] == pytest.approx(neutral, abs=1e-12)  # 70 ms > 50 ms
        probe.spin_until(
            lambda: (
                (probe.diag_values("simulator: failsafe")[0] or {}).get("channels") == "elevator"
            ),
            10.0,
            "failsafe diagnostic naming elevator",
        )
        probe.answer(t, ["elevator"], [neutral + 0.02])  # recovery
        probe.wait_frame(t + FRAME_NS)
        assert probe.act[t + FRAME_NS]["elevator"] == pytest.approx(neutral + 0.02, abs=1e-12)

        # parameters: read-only and out-of-range values refused with a reason; a valid change
        # accepted
        res = probe.set_param("simulator", "rate_hz", 50.0)
        assert not res.successful and res.reason
        res = probe.set_param("simulator", "command_timeout_s", -1.0)
        assert not res.successful and res.reason
        assert probe.set_param("simulator", "command_timeout_s", 0.5).successful

        # reset service: back to t = 0 and the initial state
        reply = probe.call(Trigger, "/simulator/reset", Trigger.Request())
        assert reply.success
        probe.odom.clear()
        probe.spin_until(lambda: 0 in probe.odom, EVENT_TIMEOUT_S, "state t = 0 after reset")
        assert probe.odom[0].pose.pose.position.z == pytest.approx(12192.0, abs=1e-6)
        # re-trim service: trims again at the configured condition and answers with the trim inputs
        reply = probe.call(Trigger, "/simulator/retrim", Trigger.Request())
        assert reply.success and "elevator=" in reply.message, reply.message
        assert sim.poll() is None, log_text(sim)
    finally:
        probe.close()
        codes = stop([sim], signal.SIGTERM)
    assert codes == [0], log_text(sim)


def test_invalid_start_parameters_exit_2_with_a_reason(probe_env, tmp_path):
    bad_vehicle = start("simulator", ["-p", "vehicle:=no_such_plane"], probe_env, tmp_path)
    bad_gain = start("pitch_hold", ["-p", "pitch_hold.k:=1000.0"], probe_env, tmp_path)
    bad_mode = start("simulator", ["-p", "mode:=warp"], probe_env, tmp_path)
    bad_remap = start(
        "yaw_damper", ["-r", "__node:=1bad"], probe_env, tmp_path
    )  # rcl: invalid node name
    procs = (bad_vehicle, bad_gain, bad_mode, bad_remap)
    deadline = time.monotonic() + START_TIMEOUT_S
    while time.monotonic() < deadline and any(p.poll() is None for p in procs):
        time.sleep(0.05)
    codes = stop(procs)  # "hung" for any still running; its log then holds its threads' stacks
    assert codes == [2, 2, 2, 2], [log_text(p) for p in procs]
    assert "no_such_plane" in log_text(bad_vehicle) and "b747_cruise" in log_text(
        bad_vehicle
    )  # known list
    assert "pitch_hold: cannot start" in log_text(bad_gain) and "pitch_hold.k" in log_text(
        bad_gain
    )
    assert "warp" in log_text(bad_mode) and "lockstep" in log_text(bad_mode)
    assert "yaw_damper: cannot start" in log_text(bad_remap) and "__node" in log_text(bad_remap)
    assert not any("Traceback" in log_text(p) for p in procs), [log_text(p) for p in procs]


ROS_NODE_EXECUTABLES = {
    "simulator": [],
    "pitch_hold": [],
    "roll_autopilot": [],
    "yaw_damper": [],
    "altitude_hold": [],
    "heading_hold": [],
    "quad_controller": [],
    "analysis": [],
    "replay": [str(Path(__file__).resolve().parents[2] / "bags" / "quad_hover_step")],
}


@pytest.mark.parametrize("exe", sorted(ROS_NODE_EXECUTABLES))
def test_unknown_ros_arguments_exit_2_with_a_reason(probe_env, tmp_path, exe):
    """rcl refuses ``--ros-args --no-such-flag`` in ``rcl_parse_arguments`` (rclpy:
    UnknownROSArgsError): every node says ``<executable>: cannot start`` and names the argument,
    with status 2 and no traceback."""
    p = subprocess.run(
        [str(VENV_BIN / exe), *ROS_NODE_EXECUTABLES[exe], "--ros-args", "--no-such-flag"],
        env=probe_env,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=START_TIMEOUT_S,
    )
    out = p.stdout + p.stderr
    assert p.returncode == 2, out
    assert f"{exe}: cannot start: unknown ROS arguments" in out and "--no-such-flag" in out, out
    assert "Traceback" not in out, out


def _run_bank(probe, frames, t_change=None, change=None):
    """Drive frames 0..frames-1 (probe answers each after the controller did); returns aileron
    commands."""
    ail = []
    for k in range(frames):
        t = k * FRAME_NS
        probe.wait_frame(t)
        probe.spin_until(
            lambda t=t: any(
                stamp_ns(c.header.stamp) == t and c.header.frame_id == "roll_autopilot"
                for c in probe.cmds[-5:]
            ),
            EVENT_TIMEOUT_S,
            f"roll_autopilot answer t = {t}",
        )
        cmd = [
            c
            for c in probe.cmds
            if stamp_ns(c.header.stamp) == t and c.header.frame_id == "roll_autopilot"
        ][-1]
        ail.append(cmd.position[0])
        if t_change is not None and t == t_change:
            res = probe.set_param("roll_autopilot", *change)
            assert res.successful, res.reason
        probe.answer(t)
    return np.array(ail)


def test_live_gain_change_takes_effect_and_engage_service(probe_env, tmp_path):
    sim = start(
        "simulator",
        ["-p", "vehicle:=b747_cruise", "-p", "lockstep_controllers:=[probe, roll_autopilot]"],
        probe_env,
        tmp_path,
    )
    ctl = start("roll_autopilot", ["-p", "wait_for_setpoint:=true"], probe_env, tmp_path)
    probe = Probe(probe_env)
    try:
        probe.setpoint("/setpoint/roll", math.radians(2.0))
        probe.wait_frame(0, START_TIMEOUT_S)
        # out-of-range and invalid gains are refused with a reason, nothing changes
        res = probe.set_param("roll_autopilot", "roll.k_phi", -1.0)
        assert not res.successful and res.reason
        res = probe.set_param("roll_autopilot", "roll.phi_ref_limit_rad", 3.0)
        assert not res.successful and res.reason
        n, k_change = 120, 40
        run1 = _run_bank(probe, n)
        assert probe.call(Trigger, "/simulator/reset", Trigger.Request()).success
        probe.odom.clear()
        probe.act.clear()
        probe.cmds.clear()
        run2 = _run_bank(probe, n, t_change=k_change * FRAME_NS, change=("roll.k_p", -6.0))
        # identical before the change (deterministic lockstep, reset to the same state) ...
        np.testing.assert_array_equal(run1[: k_change + 1], run2[: k_change + 1])
        # ... bumpless at the change (the next command moves by no more than the run's own
        # step-to-step) ...
        step = np.max(np.abs(np.diff(run1[k_change - 5 : k_change + 5])))
        assert abs(run2[k_change + 1] - run2[k_change]) <= 3.0 * step + 1e-9
        # ... and the larger inner gain changes the commands that follow
        assert np.max(np.abs(run2[k_change + 10 :] - run1[k_change + 10 :])) > 1e-4, (run1, run2)
        # disengaged: the node commands the trim aileron (neutral at t = 0) and keeps answering
        trim = probe.act[0]["aileron"]
        assert probe.call(SetBool, "/roll_autopilot/engage", SetBool.Request(data=False)).success
        probe.answer(
            n * FRAME_NS
        )  # frame n was answered (engaged) before the request; n + 1 is not
        t = (n + 1) * FRAME_NS
        probe.wait_frame(t)
        probe.spin_until(
            lambda: any(
                stamp_ns(c.header.stamp) == t and c.header.frame_id == "roll_autopilot"
                for c in probe.cmds
            ),
            EVENT_TIMEOUT_S,
            "answer while disengaged",
        )
        cmd = [
            c
            for c in probe.cmds
            if stamp_ns(c.header.stamp) == t and c.header.frame_id == "roll_autopilot"
        ][-1]
        assert cmd.position[0] == pytest.approx(trim, abs=1e-12)
    finally:
        probe.close()
        codes = stop([ctl, sim])
    assert codes == [0, 0], (log_text(ctl), log_text(sim))


def test_odometry_conversion_is_rep103_and_round_trips():
    """Pure conversion (no processes): REP-103 says a level body facing north has ENU yaw +90° and
    a nose-up pitch is a negative rotation about the FLU y (left) axis; the conversion must invert
    exactly."""
    from flight_ros import ros_convert as rc
    from flight_sim import frames

    x = np.zeros(13)
    x[3:7] = frames.quat_from_euler(0.0, math.radians(10.0), 0.0)  # nose 10° up, facing north
    x[0:3] = (100.0, 20.0, -300.0)  # 100 m north, 20 m east, 300 m up
    x[7:10] = (50.0, 2.0, -1.0)
    x[10:13] = (0.1, 0.2, 0.3)
    m = rc.state_to_odometry(x, 1_500_000_000, Odometry())
    assert (m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z) == (
        20.0,
        100.0,
        300.0,
    )
    yaw, pitch, roll = enu_yaw_pitch_roll(m.pose.pose.orientation)
    assert math.degrees(yaw) == pytest.approx(90.0, abs=1e-9)
    assert math.degrees(pitch) == pytest.approx(-10.0, abs=1e-9)
    assert roll == pytest.approx(0.0, abs=1e-12)
    assert (m.twist.twist.angular.x, m.twist.twist.angular.y, m.twist.twist.angular.z) == (
        0.1,
        -0.2,
        -0.3,
    )
    assert stamp_ns(m.header.stamp) == 1_500_000_000
    np.testing.assert_allclose(rc.odometry_to_state(m), x, atol=1e-12)
    names = rc.aero_state_names(("elevator", "throttle"))
    assert names[:3] == ["x_n_m", "y_e_m", "z_d_m"] and names[-2:] == [
        "applied_elevator",
        "applied_throttle",
    ]


@pytest.mark.parametrize("subscribers", [1, 0])
def test_realtime_clock_waits_for_the_listeners_it_is_told_of(probe_env, tmp_path, subscribers):
    """Real time with ``realtime_start_subscribers:=1``: a listener that joins 2 s after the
    simulator started still gets the run from its first frame (fly and its recorder start this
    way; a 2 s run used to end before fly had matched).  Negative case: with 0 the clock starts at
    once and a 1 s run is over (or nearly) before the late listener joins."""
    sim = start(
        "simulator",
        [
            "-p",
            "vehicle:=x500",
            "-p",
            "mode:=realtime",
            "-p",
            "stop_at_s:=1.0",
            "-p",
            f"realtime_start_subscribers:={subscribers}",
        ],
        probe_env,
        tmp_path,
    )
    try:
        end = time.monotonic() + START_TIMEOUT_S
        while "vehicle x500, realtime" not in log_text(sim) and time.monotonic() < end:
            assert sim.poll() is None, log_text(sim)
            time.sleep(0.1)
        assert "vehicle x500, realtime" in log_text(sim), log_text(sim)
        if subscribers:
            time.sleep(2.0)  # longer than the whole 1 s run: without the hold it is over by now
        else:
            # the run is over before the listener joins (it would never end if the clock waited);
            # waiting on the simulator's own word, not a fixed time, holds on a loaded machine
            while "finished at t = 1.000000 s" not in log_text(sim) and time.monotonic() < end:
                assert sim.poll() is None, log_text(sim)
                time.sleep(0.1)
            assert "finished at t = 1.000000 s" in log_text(sim), log_text(sim)
        probe = Probe(probe_env)
        try:
            if subscribers:
                probe.wait_frame(1_000_000_000, EVENT_TIMEOUT_S)
                first = min(probe.odom)
                assert first <= 20_000_000, f"first frame received at t = {first * 1e-9:.3f} s"
            else:
                probe.spin_for(3.0)
                assert not probe.odom or min(probe.odom) >= 500_000_000, sorted(probe.odom)[:3]
        finally:
            probe.close()
    finally:
        assert stop([sim]) == [0], log_text(sim)
