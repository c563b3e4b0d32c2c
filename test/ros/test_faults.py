# Size (~530 lines): one fault per test on a shared process harness; split, each would copy it.
"""Faults (issue 8): kill -9 of a controller, of the simulator, of the logger; signals to ``fly``;
numerical divergence and leaving the validity range.

Every node is a subprocess (``ros_env``: own ROS domain, localhost discovery); this process
observes the topics with rclpy (:class:`test_fuzz.RosProbe`).  The vehicle is the x500 quadrotor
(config/vehicles/x500.yaml) hovering 10 m up in real time at 100 Hz with ``quad_controller`` at 100
Hz (one command period = 10 ms).

Criteria and where they come from (issue 8):

* controller killed: the simulator's failsafe engages within two command periods
  (``command_timeout_s`` = 15 ms: the channel goes to neutral at the second missed period) and says
  so on ``/diagnostics``; restarted, the controller re-engages bumplessly (its first command within
  5 % of the rotor range of the applied rotor speed) and the relaxed criterion holds: altitude
  within 0.5 m of its value before the kill over the 3 s after re-engagement.
* simulator killed: the controller reports the stale state (log and ``/diagnostics``) and sends
  nothing; restarted, the controller resumes (answers the new frames).
* logger killed: the bag is readable up to its last flush; a restarted logger writes a new bag and
  the old one is unchanged.
* ``fly`` interrupted with SIGINT or SIGTERM: every child ends and no process of the run is left.
* divergence / validity: the run stops with the reason on ``/diagnostics`` and in the log, no
  traceback.
"""

import hashlib
import math
import os
import re
import signal
import subprocess
import time
from pathlib import Path

import pytest

from conftest import REPO, VENV_BIN
from flight_sim.bag.reader import BagReadError
from test_fuzz import NodeProcess, RosProbe, stamp_ns

PERIOD_S = 0.01  # controller and simulator frame period [s] (100 Hz)
COMMAND_TIMEOUT_S = 0.015  # failsafe at the second missed command period
OMEGA_RANGE_RADPS = 1000.0  # x500 rotor range [0, 1000] rad/s (config/vehicles/x500.yaml)


def _level(status):
    """DiagnosticStatus.level as an int (rclpy gives a one-byte ``bytes``)."""
    lv = status.level
    return lv[0] if isinstance(lv, (bytes, bytearray)) else int(lv)


def _sim_args(mode="realtime", extra=()):
    return [
        "-p",
        "vehicle:=x500",
        "-p",
        f"mode:={mode}",
        "-p",
        "rate_hz:=100.0",
        "-p",
        "initial.altitude_m:=10.0",
        "-p",
        f"command_timeout_s:={COMMAND_TIMEOUT_S}",
        *extra,
    ]


class Observer:
    """Records odom (altitude), actuators, actuator_cmd and /diagnostics."""

    def __init__(self, probe):
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import Vector3Stamped
        from nav_msgs.msg import Odometry
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from sensor_msgs.msg import JointState

        # deep enough that this process never loses a sample while it lags (up to 5x real time in
        # lockstep, five topics): a lost /actuators sample would put the measured failsafe at a
        # later frame
        qos = QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE)
        self.odom, self.act, self.cmd, self.diag, self.pitch = [], [], [], [], []
        n = probe.node
        self.subs = [
            n.create_subscription(
                Odometry,
                "odom",
                lambda m: self.odom.append(
                    (stamp_ns(m.header.stamp), m.pose.pose.position.z, time.monotonic())
                ),
                qos,
            ),
            n.create_subscription(
                JointState,
                "actuators",
                lambda m: self.act.append(
                    (stamp_ns(m.header.stamp), dict(zip(m.name, m.position, strict=False)))
                ),
                qos,
            ),
            n.create_subscription(
                JointState,
                "actuator_cmd",
                lambda m: self.cmd.append(
                    (
                        stamp_ns(m.header.stamp),
                        m.header.frame_id,
                        list(m.position),
                        time.monotonic(),
                    )
                ),
                qos,
            ),
            n.create_subscription(
                DiagnosticArray,
                "/diagnostics",
                lambda m: self.diag.append((time.monotonic(), m)),
                50,
            ),
            n.create_subscription(
                Vector3Stamped,
                "aero/euler_ned",
                lambda m: self.pitch.append((stamp_ns(m.header.stamp), m.vector.y)),
                qos,
            ),
        ]

    def cmds_from(self, name, since_wall=0.0):
        return [c for c in self.cmd if c[1] == name and c[3] >= since_wall]

    def statuses(self, name_part, since_wall=0.0):
        out = []
        for t, arr in self.diag:
            if t < since_wall:
                continue
            out.extend(s for s in arr.status if name_part in s.name)
        return out


class Pacer:
    """A second lockstep participant ("pacer", as ``fly`` is one): answers each new frame with an
    empty command, at most one frame per ``period_s`` of wall time, so the simulator keeps running
    at about real time while the controller is down (alone it would free-run once the controller
    timed out)."""

    def __init__(self, probe, obs, period_s=PERIOD_S):
        import threading

        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from sensor_msgs.msg import JointState

        self.obs, self.period_s = obs, period_s
        self.pub = probe.node.create_publisher(
            JointState,
            "actuator_cmd",
            QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE),
        )
        self.msg = JointState()
        self.msg.header.frame_id = "pacer"
        self._stop = False
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        last_stamp, last_wall = -1, 0.0
        while not self._stop:
            if not self.obs.odom:
                time.sleep(0.002)
                continue
            t = self.obs.odom[-1][0]
            now = time.monotonic()
            if t == last_stamp and now - last_wall < 0.1:
                time.sleep(0.001)
                continue
            if now - last_wall < self.period_s:
                time.sleep(self.period_s - (now - last_wall))
            self.msg.header.stamp.sec, self.msg.header.stamp.nanosec = t // 10**9, t % 10**9
            self.pub.publish(self.msg)
            last_stamp, last_wall = t, time.monotonic()

    def close(self):
        self._stop = True
        self._thread.join(timeout=2)


@pytest.fixture
def b747_lockstep(ros_env):
    sim = NodeProcess(
        "simulator",
        [
            "-p",
            "vehicle:=b747_cruise",
            "-p",
            "mode:=lockstep",
            "-p",
            "rate_hz:=100.0",
            "-p",
            f"command_timeout_s:={COMMAND_TIMEOUT_S}",
            "-p",
            "lockstep_controllers:=[pitch_hold, pacer]",
            "-p",
            "lockstep_timeout_s:=1.0",
        ],
        ros_env,
    )
    ctl = NodeProcess("pitch_hold", [], ros_env)
    probe = RosProbe(ros_env)
    obs = Observer(probe)
    pacer = Pacer(probe, obs, period_s=0.002)  # up to 5x real time
    procs = {"sim": sim, "ctl": ctl}
    try:
        yield procs, probe, obs
    finally:
        pacer.close()
        probe.close()
        for p in procs.values():
            if p.alive():
                p.stop()


@pytest.fixture
def quad_rt(ros_env):
    sim = NodeProcess("simulator", _sim_args(), ros_env)
    ctl = NodeProcess(
        "quad_controller", ["-p", "vehicle:=x500", "-p", "state_timeout_s:=0.5"], ros_env
    )
    probe = RosProbe(ros_env)
    procs = {"sim": sim, "ctl": ctl}
    try:
        yield procs, probe, Observer(probe)
    finally:
        probe.close()
        for p in procs.values():
            if p.alive():
                p.stop()


def _wait_flying(probe, obs, procs, n_cmds=100):
    ok = probe.wait(
        lambda: len(obs.cmds_from("quad_controller")) > n_cmds and len(obs.odom) > n_cmds, 120
    )
    assert ok, "no closed loop:\n" + "\n".join(
        procs["sim"].output()[-15:] + procs["ctl"].output()[-15:]
    )


def _settled(count, quiet_s):
    """A condition for ``probe.wait``: true once ``count()`` has not changed for ``quiet_s``
    seconds."""
    state = {"n": None, "since": time.monotonic()}

    def check():
        n, now = count(), time.monotonic()
        if n != state["n"]:
            state["n"], state["since"] = n, now
        return now - state["since"] >= quiet_s

    return check


def test_controller_killed_failsafe_then_bumpless_restart(b747_lockstep, ros_env):
    """747 with pitch_hold (PID, seed 001) in lockstep, so that the command answering frame k is
    the one applied from frame k (no transport latency in the measurement): the last command
    answered frame s, the failsafe must show at s + 2 periods at the latest."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from std_msgs.msg import Float64

    procs, probe, obs = b747_lockstep
    theta_ref = math.radians(2.0)
    pub = probe.node.create_publisher(
        Float64,
        "setpoint/pitch",
        QoSProfile(
            depth=1,
            reliability=ReliabilityPolicy.RELIABLE,
            durability=DurabilityPolicy.TRANSIENT_LOCAL,
        ),
    )
    pub.publish(Float64(data=theta_ref))
    ok = probe.wait(lambda: len(obs.cmds_from("pitch_hold")) > 300, 120)
    assert ok, "no closed loop:\n" + "\n".join(
        procs["sim"].output()[-15:] + procs["ctl"].output()[-15:]
    )
    neutral = obs.act[0][1]["elevator"]  # trim elevator (before any command)
    last_cmd = obs.cmds_from("pitch_hold")[-1]
    assert abs(last_cmd[2][0] - neutral) > 1e-4, (
        "elevator at trim: the failsafe would not be visible"
    )
    procs["ctl"].kill9()
    t_kill = time.monotonic()
    assert probe.wait(
        lambda: any(
            _level(d) != 0 and "elevator" in d.message
            for d in obs.statuses("simulator: failsafe", t_kill)
        ),
        20,
    ), "no failsafe on /diagnostics"
    fs = [d for d in obs.statuses("simulator: failsafe", t_kill) if _level(d) != 0][0]
    print(f"\nFAULT failsafe diagnostic: level {_level(fs)} '{fs.message}'")
    # this process may still be working through queued samples when the diagnostic arrives: wait
    # until the dead controller's commands stop coming in, then for the neutral frame
    assert probe.wait(_settled(lambda: len(obs.cmds_from("pitch_hold")), quiet_s=0.5), 20)
    last_stamp = obs.cmds_from("pitch_hold")[-1][0]

    def at_neutral():
        return [
            t for t, a in list(obs.act) if t > last_stamp and abs(a["elevator"] - neutral) < 1e-12
        ]

    assert probe.wait(lambda: at_neutral(), 20), "elevator never went to neutral"
    seen = sorted({t for t, _ in list(obs.act) if last_stamp <= t <= at_neutral()[0]})
    expected = list(range(last_stamp, at_neutral()[0] + 1, int(PERIOD_S * 1e9)))
    assert seen == expected, (
        f"this probe lost /actuators frames between the last command and neutral: {seen}"
    )
    delay_s = (at_neutral()[0] - last_stamp) * 1e-9
    print(
        f"FAULT failsafe {delay_s * 1e3:.1f} ms of sim time after the last command (limit "
        f"{2 * PERIOD_S * 1e3:.0f} ms)"
    )
    assert delay_s <= 2 * PERIOD_S + 1e-9
    events = [d.message for d in obs.statuses("simulator: event", t_kill)]
    assert any("failsafe" in e for e in events), events

    # Restart: bumpless re-engagement (first command = applied elevator) and the relaxed criterion.
    ctl2 = NodeProcess("pitch_hold", [], ros_env)
    procs["ctl"] = ctl2
    t_restart = time.monotonic()
    assert probe.wait(lambda: len(obs.cmds_from("pitch_hold", t_restart)) > 10, 120), "\n".join(
        ctl2.output()[-20:]
    )
    first = obs.cmds_from("pitch_hold", t_restart)[0]
    applied = [a for t, a in obs.act if t <= first[0]][-1]["elevator"]
    jump = abs(first[2][0] - applied)
    print(
        f"FAULT restart: first elevator command {math.degrees(first[2][0]):.4f} deg, applied "
        f"{math.degrees(applied):.4f} deg: jump {math.degrees(jump):.4f} deg (limit 0.1 deg)"
    )
    assert jump <= math.radians(0.1)
    assert probe.wait(
        lambda: any(_level(d) == 0 for d in obs.statuses("simulator: failsafe", t_restart)), 20
    ), "failsafe not cleared after the restart"
    # Relaxed criterion: |theta - theta_ref| < 0.5 deg from 20 s after re-engagement to 25 s (the
    # scenario b747_pitch_step asks 0.05 deg over the last 5 s of 30 s from trim; relaxed tenfold
    # after a fault).
    t_first = first[0]
    assert probe.wait(lambda: obs.odom[-1][0] >= t_first + 25 * 10**9, 120), "run too slow"
    err = [
        abs(th - theta_ref)
        for t, th in obs.pitch
        if t_first + 20 * 10**9 <= t <= t_first + 25 * 10**9
    ]
    assert err, "no pitch samples"
    print(
        f"FAULT after re-engagement: |theta - theta_ref| <= {math.degrees(max(err)):.3f} deg over "
        "20-25 s (limit 0.5 deg)"
    )
    assert max(err) <= math.radians(0.5)
    assert procs["sim"].alive()


def test_simulator_killed_controller_reports_stale_then_resumes(quad_rt, ros_env):
    procs, probe, obs = quad_rt
    _wait_flying(probe, obs, procs)
    procs["sim"].kill9()
    t_kill = time.monotonic()
    assert procs["ctl"].wait_for(r"state stale", 10), (
        "controller did not report the stale state:\n" + "\n".join(procs["ctl"].output()[-10:])
    )
    assert probe.wait(
        lambda: any("stale" in d.message for d in obs.statuses("quad_controller: state", t_kill)),
        5,
    )
    n_cmd = len(obs.cmds_from("quad_controller", t_kill + 0.2))
    time.sleep(1.0)
    assert len(obs.cmds_from("quad_controller", t_kill + 0.2)) == n_cmd, (
        "controller commanded without state"
    )
    assert procs["ctl"].alive()
    sim2 = NodeProcess("simulator", _sim_args(), ros_env)
    procs["sim"] = sim2
    t_restart = time.monotonic()
    assert probe.wait(lambda: len(obs.cmds_from("quad_controller", t_restart)) > 100, 120), (
        "controller did not resume:\n"
        + "\n".join(procs["ctl"].output()[-10:] + sim2.output()[-10:])
    )
    assert procs["ctl"].wait_for(r"state resumed", 5)
    assert not any("Traceback" in ln for ln in procs["ctl"].output())
    assert procs["ctl"].stop() == 0


# ----------------------------------------------------------------------------- the logger
def _bag_messages(path):
    from flight_sim.bag.reader import BagReader

    r = BagReader(path)
    counts = {}
    for m in r.messages():
        counts[m.topic] = counts.get(m.topic, 0) + 1
    return counts, list(r.problems)


def _tree_digest(path):
    h = hashlib.sha256()
    for f in sorted(Path(path).rglob("*")):
        if f.is_file():
            h.update(str(f.relative_to(path)).encode())
            h.update(f.read_bytes())
    return h.hexdigest()


LEASE_S = 20.0  # Fast DDS default participant lease duration [s] (the rmw does not change it)


def _wait_for_flushed_odom(directory, old_bag, count, timeout_s):
    """Seconds until a bag in ``directory`` other than ``old_bag`` holds more than ``count``
    flushed odom messages (every flush leaves a complete MCAP: docs/bags.md), or None after
    ``timeout_s``."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout_s:
        for bag in directory.glob("flight_*"):
            if bag == old_bag:
                continue
            try:
                counts, _ = _bag_messages(bag)
            except BagReadError:  # between the directory and its first flush: nothing to read yet
                continue
            if sum(n for t, n in counts.items() if t.endswith("odom")) > count:
                return round(time.monotonic() - t0, 2)
        time.sleep(0.1)
    return None


def test_logger_killed_bag_readable_restart_writes_a_new_bag(ros_env, tmp_path):
    """The bag of a logger killed with SIGKILL holds everything up to its last flush (the analysis
    node flushes every 0.5 s: docs/bags.md); checked against the odom samples this test received
    from 1 s after the logger subscribed to 1 s (two flush periods) before the kill.  Restarted
    with the same command line in the same directory (default bag name), it writes a new bag and
    the old one stays byte-identical."""
    sim = NodeProcess("simulator", _sim_args(), ros_env)
    probe = RosProbe(ros_env)
    obs = Observer(probe)
    logger = None
    try:
        # the reference is what this test receives: wait until its own odom subscription is matched
        assert probe.wait(lambda: len(obs.odom) > 20, 60), "the test's probe received no odom"
        logger = NodeProcess(
            "analysis", [], ros_env, cwd=tmp_path
        )  # default name flight_<date>_<time>
        assert logger.wait_for(r"recording /odom", 90), "\n".join(logger.output()[-10:])
        t_sub = time.monotonic()
        time.sleep(3.0)
        logger.kill9()
        t_kill = time.monotonic()
        bags = sorted(tmp_path.glob("flight_*"))
        assert len(bags) == 1, bags
        first = bags[0]
        counts, problems = _bag_messages(first)
        odom = sum(n for t, n in counts.items() if t.endswith("odom"))
        expected = [t for t, _, w in obs.odom if t_sub + 1.0 <= w <= t_kill - 1.0]
        print(
            f"\nFAULT logger killed: {first.name} readable, {odom} odom messages ({len(expected)} "
            "required), "
            f"problems: {problems}"
        )
        assert len(expected) > 10, "too few odom samples to judge"
        assert odom >= len(expected), counts
        digest = _tree_digest(first)
        logger = NodeProcess("analysis", [], ros_env, cwd=tmp_path)
        assert logger.wait_for(r"recording /odom", 90), "restart did not record:\n" + "\n".join(
            logger.output()[-10:]
        )
        # after a SIGKILL the simulator still holds the dead recorder's participant until its lease
        # ends (Fast DDS default 20 s), and matching the new one takes longer than after a clean
        # stop (measured 0.3-3.1 s to the first flushed odom against ~0.5 s; docs/bags.md), so wait
        # for data, within the lease
        delay = _wait_for_flushed_odom(tmp_path, first, 10, LEASE_S + 5.0)
        print(
            f"FAULT restarted logger: first > 10 odom messages flushed {delay} s after it "
            "subscribed"
        )
        assert delay is not None, f"the restarted logger recorded no odom within {LEASE_S + 5.0} s"
        assert logger.stop() == 0, "\n".join(logger.output()[-10:])
        bags = sorted(tmp_path.glob("flight_*"))
        assert len(bags) == 2, f"restart did not write a new bag: {[b.name for b in bags]}"
        assert _tree_digest(first) == digest, "the first bag was modified by the restarted logger"
        second = [b for b in bags if b != first][0]
        counts2, problems2 = _bag_messages(second)
        assert sum(n for t, n in counts2.items() if t.endswith("odom")) > 10, counts2
        assert not problems2, problems2  # closed cleanly by SIGINT
    finally:
        if logger is not None and logger.alive():
            logger.stop()
        probe.close()
        sim.stop()


def test_logger_restart_with_an_existing_explicit_bag_name_overwrites_nothing(ros_env, tmp_path):
    bag = tmp_path / "my_flight"
    sim = NodeProcess("simulator", _sim_args(), ros_env)
    try:
        a = NodeProcess("analysis", ["-p", f"bag:={bag}"], ros_env)
        assert a.wait_for(r"recording .*odom", 90), "\n".join(a.output()[-10:])
        time.sleep(1.5)
        a.kill9()
        digest = _tree_digest(bag)
        b = NodeProcess("analysis", ["-p", f"bag:={bag}"], ros_env)
        recording = b.wait_for(r"recording .*odom", 30)
        if not recording:
            b.proc.wait(timeout=60)
        if b.alive():
            # accepted: it must have chosen another directory
            b.stop()
            others = [p for p in tmp_path.iterdir() if p != bag]
            assert others, "restarted logger recorded into the existing bag"
        else:
            text = "\n".join(b.output())
            assert b.proc.returncode != 0 and str(bag) in text and "exists" in text, text
            assert "Traceback" not in text, text
        assert _tree_digest(bag) == digest, "existing bag modified"
    finally:
        sim.stop()


# ----------------------------------------------------------------------------- fly and signals
def _processes_with_env(key, value):
    """PIDs (not this process) whose environment has ``key=value`` (the test's unique
    ROS_DOMAIN_ID)."""
    needle = f"{key}={value}".encode()
    out = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit() or int(d.name) == os.getpid():
            continue
        try:
            env = (d / "environ").read_bytes().split(b"\0")
            state = (d / "stat").read_text().split(")")[-1].split()[0]
        except (OSError, IndexError):
            continue
        if needle in env and state != "Z":
            out.append(int(d.name))
    return out


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_fly_stops_every_child_on_signal(ros_env, tmp_path, sig):
    env = dict(ros_env)
    env["FLIGHT_STACK_TEST_TAG"] = f"fly-{os.getpid()}-{int(sig)}"
    fly = subprocess.Popen(
        [
            str(VENV_BIN / "fly"),
            str(REPO / "config/scenarios/quad_hover_step.yaml"),
            "--duration",
            "600",
            "--log-dir",
            str(tmp_path / "logs"),
        ],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
    )
    try:
        end = time.monotonic() + 120
        children = []
        while time.monotonic() < end:
            children = [
                p
                for p in _processes_with_env("FLIGHT_STACK_TEST_TAG", env["FLIGHT_STACK_TEST_TAG"])
                if p != fly.pid
            ]
            if len(children) >= 3 and any(
                (tmp_path / "logs").rglob("*.mcap")
            ):  # simulator, controller, analysis
                break
            time.sleep(0.2)
        assert len(children) >= 3, f"fly did not start its nodes: {children}"
        time.sleep(2.0)  # mid-flight
        fly.send_signal(sig)
        out, _ = fly.communicate(timeout=60)
        left = _processes_with_env("FLIGHT_STACK_TEST_TAG", env["FLIGHT_STACK_TEST_TAG"])
        print(
            f"\nFAULT fly {sig.name}: exit {fly.returncode}, {len(children)} children, left after "
            f"exit: {left}"
        )
        assert not left, f"orphans left: {left}"
        assert fly.returncode == 130, out[-2000:]  # fly's documented status for an interrupted run
        assert "Traceback" not in out, out[-3000:]
    finally:
        if fly.poll() is None:
            fly.kill()
            fly.wait(timeout=10)
        for p in _processes_with_env("FLIGHT_STACK_TEST_TAG", env["FLIGHT_STACK_TEST_TAG"]):
            os.kill(p, signal.SIGKILL)


# ------------------------------------------------------------------- divergence and validity range
def _halt_case(ros_env, sim_args, command):
    """Start the simulator, send ``command`` = (names, values) every 50 ms stamped with the latest
    state, and return (node, observer, probe, halted diagnostic message) once the run reports it
    stopped."""
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState

    node = NodeProcess("simulator", sim_args, ros_env)
    probe = RosProbe(ros_env)
    obs = Observer(probe)
    pub = probe.node.create_publisher(
        JointState, "actuator_cmd", QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE)
    )

    def stopped():
        return [
            d
            for d in obs.statuses("simulator: lockstep")
            if _level(d) == 2 and d.message.startswith("stopped:")
        ]

    end = time.monotonic() + 120
    while time.monotonic() < end and not stopped() and node.alive():
        if command is not None and obs.odom:
            m = JointState()
            m.header.frame_id = "test"
            t = obs.odom[-1][0]
            m.header.stamp.sec, m.header.stamp.nanosec = t // 10**9, t % 10**9
            m.name, m.position = list(command[0]), [float(v) for v in command[1]]
            pub.publish(m)
        time.sleep(0.05)
    halted = stopped()
    return node, obs, probe, (halted[0].message if halted else None)


def _check_halted(node, obs, message, expect):
    assert message is not None, "the run never reported a stop:\n" + "\n".join(node.output()[-20:])
    print(f"\nFAULT halt: {message}")
    assert expect in message, message
    assert node.alive(), "simulator died instead of stopping the run"
    assert node.wait_for(r"ERROR.*" + re.escape(expect), 10), "reason not in the log"
    assert not any("Traceback" in ln for ln in node.output())
    assert all(math.isfinite(z) for _, z, _ in obs.odom)
    time.sleep(0.3)  # the frame published with the stop arrives
    n, last = len(obs.odom), obs.odom[-1][0] if obs.odom else None
    time.sleep(0.6)
    assert all(t == last for t, _, _ in obs.odom[n:]), "sim time still advancing after the stop"


def test_alpha_beyond_the_table_stops_the_run(ros_env):
    # full nose-up elevator (b747_cruise.yaml: elevator min -22 deg; negative = trailing edge up)
    # pitches the 747 beyond the data's alpha_max = 12 deg (validity section of the vehicle file)
    node, obs, probe, msg = _halt_case(
        ros_env,
        ["-p", "vehicle:=b747_cruise", "-p", "mode:=realtime"],
        (["elevator"], [math.radians(-22.0)]),
    )
    try:
        _check_halted(node, obs, msg, "validity range")
        assert "alpha" in msg and "12.0] deg" in msg, msg
    finally:
        probe.close()
        assert node.stop() == 0


def test_ground_contact_stops_the_run_and_reset_resumes(ros_env):
    from std_srvs.srv import Trigger

    # x500 0.5 m up with the rotors stopped falls to the ground in sqrt(2 h / g) = 0.32 s
    args = [
        "-p",
        "vehicle:=x500",
        "-p",
        "mode:=realtime",
        "-p",
        "rate_hz:=100.0",
        "-p",
        "initial.altitude_m:=0.5",
        "-p",
        "command_timeout_s:=1.0",
    ]  # the test re-sends every 50 ms: no failsafe in between
    node, obs, probe, msg = _halt_case(
        ros_env, args, ([f"rotor_{i}" for i in range(4)], [0.0] * 4)
    )
    try:
        _check_halted(node, obs, msg, "ground contact")
        res = probe.call(Trigger, "/simulator/reset", Trigger.Request())
        assert res is not None and res.success, res
        n = len(obs.odom)
        assert probe.wait(
            lambda: len(obs.odom) > n + 20 and obs.odom[-1][0] > obs.odom[n][0], 20
        ), "reset did not resume the run"
    finally:
        probe.close()
        assert node.stop() == 0


def test_numerical_divergence_stops_the_run(ros_env):
    # a finite but absurd initial body speed (1e160 m/s): drag ~ V^2 overflows to inf at the first
    # step
    state = [
        0.0,
        0.0,
        -10.0,
        1.0,
        0.0,
        0.0,
        0.0,
        1e160,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        600.0,
        600.0,
        600.0,
        600.0,
    ]
    args = _sim_args(extra=["-p", "initial.kind:=state", "-p", f"initial.state:={state}"])
    node, obs, probe, msg = _halt_case(ros_env, args, None)
    try:
        _check_halted(node, obs, msg, "numerical divergence")
    finally:
        probe.close()
        assert node.stop() == 0
