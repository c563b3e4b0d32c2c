"""Lockstep over topics with separate processes: determinism, decimation, and a user's controller.

The simulator and the controller nodes run as subprocesses (``ros_env``: own ROS_DOMAIN_ID,
localhost discovery); this test process is one more lockstep participant (``probe``, see
test_nodes.Probe) that answers each frame as soon as it has recorded it.

* Two runs from fresh processes give bit-identical state sequences (the PX4-SITL lockstep property:
  the result does not depend on machine load).
* ``yaw_damper`` at 50 Hz on 100 Hz frames answers exactly the even frames (``name@50``
  decimation).
* Replacing ``roll_autopilot`` by a node of the user's (here: the probe answering as
  ``roll_autopilot`` with the seed-001 law δa = k_p (k_φ (φ_r − φ) − p), k_p = −3, k_φ = 1.5 of
  config/gains/b747_autopilot.yaml) works with no other change: the simulator's configuration and
  the other controllers are untouched, and the aircraft holds the commanded 10° bank (seed 001: the
  outer loop's steady-state gain is 1; tolerance 1° after 8 s, the roll settles in < 10 s, issue
  5).
"""

import math
import signal

import numpy as np
from nav_msgs.msg import Odometry  # noqa: E402 (after importorskip)
from sensor_msgs.msg import JointState  # noqa: E402 (after importorskip)
from std_srvs.srv import Trigger  # noqa: E402 (after importorskip)

from test_nodes import FRAME_NS, START_TIMEOUT_S, Probe, log_text, probe_env, stamp_ns, start, stop  # noqa: F401 (pytest fixtures)

PARTICIPANTS = "lockstep_controllers:=[pitch_hold, roll_autopilot, yaw_damper@50, probe]"
BANK_RAD = math.radians(10.0)


def _state_row(m):
    p, o, t = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist
    return (
        p.x,
        p.y,
        p.z,
        o.w,
        o.x,
        o.y,
        o.z,
        t.linear.x,
        t.linear.y,
        t.linear.z,
        t.angular.x,
        t.angular.y,
        t.angular.z,
    )


class AutoProbe(Probe):
    """Answers every frame up to ``stop_ns`` from its odom callback; optionally flies the roll
    channel."""

    def __init__(self, env, stop_ns, user_roll=False):
        super().__init__(env)
        self.stop_ns = stop_ns
        self.user_roll = user_roll
        self.rows = {}
        self.required0 = set()
        self.node.create_subscription(Odometry, "odom", self._on_odom, 50)

    def _on_odom(self, m):
        t = stamp_ns(m.header.stamp)
        self.rows[t] = _state_row(m)
        if self.user_roll:
            self._fly_roll(m, t)
        if t == 0 and not self.required0 <= {
            c.header.frame_id for c in self.cmds if stamp_ns(c.header.stamp) == 0
        }:
            # hold frame 0 until this probe hears every controller (the simulator re-offers it)
            return
        if t < self.stop_ns:
            self.answer(t)

    def _fly_roll(self, m, t):
        o, w = m.pose.pose.orientation, m.twist.twist.angular
        # the user's own conversion: ROS FLU roll about x equals the FRD roll φ; p_frd = +x_flu
        # rate
        x, y, z, qw = o.x, o.y, o.z, o.w
        phi = math.atan2(2 * (qw * x + y * z), 1 - 2 * (x * x + y * y))
        p = w.x
        p_ref = max(-math.radians(10.0), min(math.radians(10.0), 1.5 * (BANK_RAD - phi)))
        aileron = max(-math.radians(20.0), min(math.radians(20.0), -3.0 * (p_ref - p)))
        msg = JointState(name=["aileron"], position=[aileron])
        msg.header.stamp = m.header.stamp
        msg.header.frame_id = "roll_autopilot"
        self.pub_cmd.publish(msg)


def _start_all(env, tmp_path, with_roll=True):
    sim = start(
        "simulator",
        [
            "-p",
            "vehicle:=b747_cruise",
            "-p",
            PARTICIPANTS,
            # generous: a participant that times out under load makes the two runs differ
            "-p",
            "lockstep_timeout_s:=30.0",
            "-p",
            f"startup_timeout_s:={START_TIMEOUT_S}",
        ],
        env,
        tmp_path,
    )
    ctls = [
        start("pitch_hold", [], env, tmp_path),
        start("yaw_damper", ["-p", "rate_hz:=50.0"], env, tmp_path),
    ]
    if with_roll:
        ctls.append(start("roll_autopilot", ["-p", "wait_for_setpoint:=true"], env, tmp_path))
    return sim, ctls


def _fly(probe, frames, what):
    probe.setpoint("/setpoint/roll", BANK_RAD)
    last = (frames - 1) * FRAME_NS
    probe.spin_until(lambda: last in probe.rows, START_TIMEOUT_S + frames * 0.05, what)
    return np.array([probe.rows[k * FRAME_NS] for k in range(frames)])


def test_fresh_runs_are_identical_decimation_holds_and_a_user_roll_controller_plugs_in(
    probe_env, tmp_path
):
    frames = 150
    runs = []
    procs, probe = [], None  # what is running, stopped in the finally below whatever fails
    try:
        for run in range(2):
            sim, ctls = _start_all(probe_env, tmp_path)
            procs = [*ctls, sim]
            probe = AutoProbe(probe_env, stop_ns=(frames - 1) * FRAME_NS)
            probe.required0 = {"pitch_hold", "yaw_damper", "roll_autopilot"}
            runs.append(_fly(probe, frames, f"run {run}: {frames} frames"))
            # the simulator had every answer to frame frames-2 before publishing frames-1; this
            # probe may receive the last of them a little later
            last_answered = (frames - 2) * FRAME_NS
            probe.spin_until(
                lambda probe=probe, last_answered=last_answered: (
                    {"roll_autopilot", "yaw_damper"}
                    <= {
                        c.header.frame_id
                        for c in probe.cmds
                        if stamp_ns(c.header.stamp) == last_answered
                    }
                ),
                10.0,
                "the answers to the last stepped frame",
            )
            yaw_stamps = sorted(
                {stamp_ns(c.header.stamp) for c in probe.cmds if c.header.frame_id == "yaw_damper"}
            )
            roll_stamps = sorted(
                {
                    stamp_ns(c.header.stamp)
                    for c in probe.cmds
                    if c.header.frame_id == "roll_autopilot"
                }
            )
            if run == 1:
                break  # keep these processes for the user-controller part
            probe.close()
            probe = None
            codes, stopped, procs = stop(procs), procs, []
            assert codes == [0] * len(codes), [log_text(p) for p in stopped]

        # 1. bit-identical state sequences from fresh processes
        np.testing.assert_array_equal(runs[0], runs[1])
        assert (
            np.max(np.abs(runs[1][-1, 10] - runs[1][0, 10])) > 1e-3
        )  # it did roll (p_flu changed)
        # 2. decimation: the 50 Hz yaw damper answered exactly the even frames; roll_autopilot
        #    every frame
        assert yaw_stamps == [k * FRAME_NS for k in range(0, frames - 1, 2)] or yaw_stamps == [
            k * FRAME_NS for k in range(0, frames, 2)
        ]
        assert roll_stamps[: frames - 1] == [k * FRAME_NS for k in range(frames - 1)]

        # 3. the user's controller replaces roll_autopilot: stop it, reset, answer as
        #    'roll_autopilot'
        roll = ctls[-1]
        procs.remove(roll)
        assert stop([roll]) == [0], log_text(roll)
        probe.user_roll = True
        probe.required0 = {"pitch_hold", "yaw_damper"}
        probe.stop_ns = 800 * FRAME_NS
        probe.rows.clear()
        assert probe.call(Trigger, "/simulator/reset", Trigger.Request()).success
        states = _fly(probe, 801, "user-controlled 8 s bank")
        qw, qx, qy, qz = states[:, 3], states[:, 4], states[:, 5], states[:, 6]
        phi = np.arctan2(2 * (qw * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy))
        assert abs(phi[-1] - BANK_RAD) < math.radians(1.0), math.degrees(phi[-1])
        assert np.max(phi) < BANK_RAD * 1.10  # overshoot < 10 % (issue 5)
        lock, _ = probe.diag_values("simulator: lockstep")
        assert lock is not None and lock.get("timed_out") == "", lock  # nobody timed out
        probe.close()
        probe = None
        codes, stopped, procs = stop(procs, signal.SIGTERM), procs, []
        assert codes == [0] * len(codes), [log_text(p) for p in stopped]
    finally:
        if probe is not None:
            probe.close()
        stop(procs, signal.SIGTERM)  # only after a failure: nothing is left running
