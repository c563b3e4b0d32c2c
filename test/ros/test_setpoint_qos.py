"""Setpoint QoS and the controller node's engage paths, over DDS (issue 17, deliverables 1 and 2).

A real ``roll_autopilot`` process; this test process plays the simulator: it publishes
``aero/state`` frames (the 747 at 40,000 ft, wings level, no rates; ``applied_aileron`` = the last
command received, as the simulator's zero-order hold reports it) and reads the answers on
``actuator_cmd``.  The state is frozen, so the commands are the control law's own, which the
hand derivation of docs/autopilot.md gives: with k_p = −3, k_φ = 1.5, p_r limited to 10°/s and
δa to ±20°, φ_r = 30° asks for δa = sat(k_p · 0.1745) = −0.349 rad (δa < 0 rolls right,
L_δa < 0), reached through the 1 s bumpless transfer after an engagement.

Setpoints are published as a user would: with ``ros2 topic pub``'s default QoS (reliable,
volatile, depth 10: ros2topic ``add_qos_arguments(parser, 'publish', 'default')``, rclpy's
``QoSPresetProfiles.DEFAULT``, taken from rclpy here as the CLI takes it), latched (the project's
``flight_ros.qos.SETPOINT_PUB_QOS``, what ``fly`` and ``--qos-durability transient_local`` offer),
and best effort (``--qos-reliability best_effort``: the CLI's default with that one policy
replaced), which the controller refuses (reliable setpoints) and reports.  What the subscriptions
request is the nodes' own choice (``flight_ros.qos``), checked here by what arrives.
"""

import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

rclpy = pytest.importorskip("rclpy")
from rcl_interfaces.msg import ParameterType  # noqa: E402 (after importorskip)
from rcl_interfaces.srv import GetParameters  # noqa: E402 (after importorskip)
from rclpy.event_handler import PublisherEventCallbacks  # noqa: E402 (after importorskip)
from rclpy.qos import (  # noqa: E402 (after importorskip)
    QoSPresetProfiles,
    QoSProfile,
    ReliabilityPolicy,
)
from sensor_msgs.msg import JointState  # noqa: E402 (after importorskip)
from std_msgs.msg import Float64  # noqa: E402 (after importorskip)
from std_srvs.srv import SetBool  # noqa: E402 (after importorskip)

from conftest import kill_hung  # noqa: E402 (after importorskip)
from flight_ros import ros_convert as rc  # noqa: E402 (after importorskip)
from flight_ros.qos import SETPOINT_PUB_QOS  # noqa: E402 (after importorskip)
from node_harness import (  # noqa: E402 (after importorskip)
    InProcessNode,
    probe_env,  # noqa: F401 (a pytest fixture)
)

VENV_BIN = Path(sys.executable).parent
FRAME_NS = 10_000_000  # the gains file's 100 Hz
START_TIMEOUT_S = 90.0  # node start-up on a loaded 2-core machine
EVENT_TIMEOUT_S = 30.0
K_P, K_PHI, P_LIM, DA_LIM = -3.0, 1.5, 0.17453292519943295, 0.3490658503988659
PHI_30 = 0.5236

#: ``ros2 topic pub``'s default profile, as ros2topic gets it (the 'default' preset of rclpy)
CLI_DEFAULT = QoSPresetProfiles.DEFAULT.value
#: a latched publisher: the project's (fly's) setpoint publisher profile
LATCHED = SETPOINT_PUB_QOS
#: ``ros2 topic pub --qos-reliability best_effort``: the default with the reliability overridden
BEST_EFFORT = QoSProfile(
    history=CLI_DEFAULT.history,
    depth=CLI_DEFAULT.depth,
    reliability=ReliabilityPolicy.BEST_EFFORT,
    durability=CLI_DEFAULT.durability,
)


class FakeSimulator(InProcessNode):
    """In-process node: publishes ``aero/state`` frames, collects the answers by stamp."""

    SPIN_S = 0.02

    def __init__(self, env):
        super().__init__(env, "fake_simulator")
        rel = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
        self.pub_state = self.node.create_publisher(JointState, "aero/state", rel)
        self.answers = {}  # stamp [ns] -> aileron
        self.node.create_subscription(JointState, "actuator_cmd", self._on_cmd, rel)
        self.names = rc.aero_state_names(["elevator", "aileron", "rudder", "throttle"])
        self.applied = 0.0
        self.incompatible = []

    def _on_cmd(self, m):
        if m.header.frame_id == "roll_autopilot" and "aileron" in m.name:
            t = m.header.stamp.sec * 1_000_000_000 + m.header.stamp.nanosec
            self.answers[t] = m.position[list(m.name).index("aileron")]

    def frame(self, t_ns, timeout_s=EVENT_TIMEOUT_S):
        """Publish the frozen state stamped ``t_ns`` (re-offered every 0.25 s, as the simulator
        does, until answered); returns the aileron answered; the zero-order hold follows it."""
        values = [0.0, 0.0, -12192.0, 1.0, 0.0, 0.0, 0.0, 235.9, 0.0, 0.0, 0.0, 0.0, 0.0]
        values += [235.9, 0.0, 0.0, 0.8, 8000.0, 12192.0, 0.0, 0.0][: len(rc.AIR_DATA_NAMES)]
        values += [0.0, 0.0, 0.0]  # φ, θ, ψ
        values += [0.0, self.applied, 0.0, 0.5]
        assert len(values) == len(self.names)
        m = JointState(name=list(self.names), position=values)
        m.header.stamp.sec, m.header.stamp.nanosec = divmod(int(t_ns), 1_000_000_000)
        m.header.frame_id = "odom"
        self.answers.pop(t_ns, None)  # a stamp seen before a reset: wait for the new answer
        end = time.monotonic() + timeout_s
        while t_ns not in self.answers:
            if time.monotonic() > end:
                raise AssertionError(f"no answer to the frame t = {t_ns * 1e-9:.3f} s")
            self.pub_state.publish(m)
            self._spin_briefly(t_ns, 0.25)
        self.applied = self.answers[t_ns]
        return self.applied

    def _spin_briefly(self, t_ns, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end and t_ns not in self.answers:
            self.executor.spin_once(timeout_sec=0.005)

    def run(self, t0_ns, n):
        return [self.frame(t0_ns + k * FRAME_NS) for k in range(n)]

    def publisher(self, qos):
        def on_incompatible(event):
            self.incompatible.append(event.last_policy_kind)

        return self.node.create_publisher(
            Float64,
            "setpoint/roll",
            qos,
            event_callbacks=PublisherEventCallbacks(incompatible_qos=on_incompatible),
        )

    def wait_matched(self, pub):
        self.spin_until(lambda: pub.get_subscription_count() >= 1, EVENT_TIMEOUT_S, "a match")

    def get_param(self, name):
        req = GetParameters.Request(names=[name])
        return self.call(GetParameters, "/roll_autopilot/get_parameters", req).values[0]


def _start(env, tmp_path, *extra):
    log = open(tmp_path / "roll_autopilot.log", "w")
    proc = subprocess.Popen(
        # an integer for a double at start-up (rclpy refused it: the node did not start); no
        # outer integral, so that the commands are the P law's to the last digit
        [
            str(VENV_BIN / "roll_autopilot"),
            "--ros-args",
            "-p",
            "state_timeout_s:=60.0",
            "-p",
            "roll.ki_phi_per_s2:=0",
            *extra,
        ],
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
        text=True,
    )
    proc.log_path = log.name
    return proc


def _stop(proc):
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        return proc.wait(timeout=30.0)
    except subprocess.TimeoutExpired:
        kill_hung(proc)
        return "hung"


def _toward(u, u0, sign):
    """First answer = u0 (bumpless), then monotone in ``sign``, within ±DA_LIM."""
    assert u[0] == pytest.approx(u0, abs=1e-9), u[:5]
    assert all(sign * (b - a) >= -1e-9 for a, b in zip(u, u[1:], strict=False)), u
    assert sign * (u[-1] - u0) > 0.1
    assert all(abs(v) <= DA_LIM + 1e-9 for v in u)


def test_setpoints_from_every_user_qos_and_every_engage_path(probe_env, tmp_path):
    sim = FakeSimulator(probe_env)
    # "start with a setpoint already held": published (CLI default QoS) before the node exists,
    # and again every second as `ros2 topic pub` does (-r 1): a volatile subscription gets the
    # next one
    pub_cli = sim.publisher(CLI_DEFAULT)
    proc = _start(probe_env, tmp_path)
    try:
        last_pub = 0.0
        end = time.monotonic() + START_TIMEOUT_S
        while pub_cli.get_subscription_count() < 1:
            assert time.monotonic() < end and proc.poll() is None, "roll_autopilot did not start"
            if time.monotonic() - last_pub > 1.0:
                pub_cli.publish(Float64(data=PHI_30))
                last_pub = time.monotonic()
            sim.spin_for(0.05)
        pub_cli.publish(Float64(data=PHI_30))
        sim.spin_for(0.5)  # delivered before the first state (setpoints are served first)

        # 1. engaged at the first sample with φ_r = 30° held: bumpless from trim (0), then toward
        # δa < 0 (roll right), reaching the law's -0.349 after the 1 s transfer
        u = sim.run(0, 120)
        _toward(u, 0.0, -1.0)
        assert u[1] == pytest.approx(K_P * P_LIM / 100.0, rel=1e-6)  # the ramp's first step
        assert u[-1] == pytest.approx(max(K_P * P_LIM, -DA_LIM), abs=1e-9)
        t = 120 * FRAME_NS

        # 2. a latched (transient-local) publisher reaches the controller: φ_r = −30° → δa > 0
        pub_latched = sim.publisher(LATCHED)
        sim.wait_matched(pub_latched)
        pub_latched.publish(Float64(data=-PHI_30))
        sim.spin_for(0.3)
        u = sim.run(t, 5)
        t += 5 * FRAME_NS
        assert u[-1] == pytest.approx(DA_LIM, abs=1e-9), u

        # 3. best effort is refused, and the refusal is reported on both sides
        pub_be = sim.publisher(BEST_EFFORT)
        sim.spin_until(lambda: sim.incompatible, EVENT_TIMEOUT_S, "an incompatible-QoS event")
        pub_be.publish(Float64(data=0.0))
        sim.spin_for(0.3)
        u = sim.run(t, 5)
        t += 5 * FRAME_NS
        assert u[-1] == pytest.approx(DA_LIM, abs=1e-9)  # still φ_r = −30°
        # 4. ~/engage false: trim (0); ~/engage true: bumpless from the applied value, toward
        # φ_r = −30° (δa > 0)
        res = sim.call(SetBool, "/roll_autopilot/engage", SetBool.Request(data=False))
        assert res.success
        u = sim.run(t, 3)
        t += 3 * FRAME_NS
        assert u == [0.0, 0.0, 0.0]
        res = sim.call(SetBool, "/roll_autopilot/engage", SetBool.Request(data=True))
        assert res.success
        u = sim.run(t, 120)
        t += 120 * FRAME_NS
        _toward(u, 0.0, 1.0)

        # 5. gain change: an integer for the double k_phi is taken (stored as 2.0), the command
        # stays continuous; a positive k_p is refused naming the range
        before = u[-1]
        pub_cli.publish(Float64(data=0.05))  # small error: no limit active
        sim.spin_for(0.3)
        u = sim.run(t, 150)  # φ_r step: the P law at once (no engagement), δa = k_p k_φ φ_r
        t += 150 * FRAME_NS
        assert before == pytest.approx(DA_LIM) and u[-1] == pytest.approx(K_P * K_PHI * 0.05)
        r = sim.set_param("roll_autopilot", "roll.k_phi", 2)
        assert r.successful, r.reason
        v = sim.get_param("roll.k_phi")
        assert v.type == ParameterType.PARAMETER_DOUBLE and v.double_value == 2.0
        u2 = sim.run(t, 150)
        t += 150 * FRAME_NS
        assert u2[0] == pytest.approx(u[-1], abs=1e-9)  # continuous
        assert u2[-1] == pytest.approx(K_P * 2.0 * 0.05, abs=1e-9)  # the new law, no offset
        r = sim.set_param("roll_autopilot", "roll.k_p", 1.0)
        assert not r.successful and "k_p" in r.reason and "range" in r.reason, r.reason
        # inside the ROS range (inclusive), refused by the core
        r = sim.set_param("roll_autopilot", "roll.k_p", 0.0)
        assert not r.successful and "k_p" in r.reason and "allowed" in r.reason, r.reason

        # 6. simulator reset: time goes back, the loop restarts bumpless from the trim the
        # simulator applies after its reset (0); repeated resets are logged at a limited rate
        pub_cli.publish(Float64(data=PHI_30))
        sim.spin_for(0.3)
        sim.applied = 0.0
        u = sim.run(0, 120)
        _toward(u, 0.0, -1.0)
        t_burst = time.monotonic()
        for k in range(60):  # stamps alternating back and forth: 30 resets
            sim.frame((k % 2) * 10 * FRAME_NS + 200 * FRAME_NS + k * FRAME_NS)
        burst_s = time.monotonic() - t_burst
    finally:
        code = _stop(proc)
        sim.close()
    log = Path(proc.log_path).read_text()
    assert code == 0, log[-3000:]
    # the best-effort publisher: one line naming the topic and the policy
    assert re.search(r"setpoint/roll: a publisher with incompatible QoS \(RELIABILITY\)", log), log
    # 31 resets (one, then 30 in the burst): at most one line per 2 s, each with the count
    went_back = [ln for ln in log.splitlines() if "sim time went back" in ln]
    assert 1 <= len(went_back) <= 2 + burst_s / 2.0, (burst_s, went_back)
    assert re.search(r"\d+ in all\]", went_back[-1])


def test_a_controller_started_after_a_latched_setpoint_gets_it(probe_env, tmp_path):
    """A latched setpoint published once, before the controller exists (a launch file's pattern):
    the volatile main subscription cannot get it, the node's transient-local catch-up does.  With
    ``wait_for_setpoint`` the node answers only once it has the value, so the first answer is the
    engagement at trim and the next ones go toward φ_r = −30° (δa > 0)."""
    sim = FakeSimulator(probe_env)
    pub = sim.publisher(LATCHED)
    pub.publish(Float64(data=-PHI_30))
    proc = _start(probe_env, tmp_path, "-p", "wait_for_setpoint:=true")
    try:
        sim.spin_until(lambda: pub.get_subscription_count() >= 1, START_TIMEOUT_S, "a match")
        u = sim.run(0, 120)
        _toward(u, 0.0, 1.0)
        assert u[-1] == pytest.approx(DA_LIM, abs=1e-9)
    finally:
        code = _stop(proc)
        sim.close()
    assert code == 0, Path(proc.log_path).read_text()[-3000:]


def test_commands_from_cli_and_latched_publishers_reach_the_simulator(probe_env, tmp_path):
    """``actuator_cmd`` with ``ros2 topic pub``'s default QoS and latched: both applied by a real
    time simulator (``actuators`` shows the value); best effort: refused, rclpy's warning in the
    simulator's log.  A command is stamped with the latest state's stamp (docs/topics.md)."""
    from nav_msgs.msg import Odometry

    log = open(tmp_path / "simulator.log", "w")
    proc = subprocess.Popen(
        [
            str(VENV_BIN / "simulator"),
            "--ros-args",
            "-p",
            "vehicle:=b747_cruise",
            "-p",
            "mode:=realtime",
            "-p",
            "command_timeout_s:=1000.0",
        ],
        env=probe_env,
        stdout=log,
        stderr=subprocess.STDOUT,
        text=True,
    )
    user = InProcessNode(probe_env, "user")
    user.SPIN_S = 0.02
    node = user.node
    rel = QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE)
    last = {}
    node.create_subscription(
        Odometry, "odom", lambda m: last.__setitem__("stamp", m.header.stamp), rel
    )
    node.create_subscription(
        JointState,
        "actuators",
        lambda m: last.__setitem__(
            "aileron", dict(zip(m.name, m.position, strict=True))["aileron"]
        ),
        rel,
    )
    incompatible = []
    spin_until = user.spin_until

    try:
        spin_until(lambda: "aileron" in last and "stamp" in last, START_TIMEOUT_S, "the simulator")
        for qos, value in ((CLI_DEFAULT, 0.05), (LATCHED, -0.04)):
            pub = node.create_publisher(JointState, "actuator_cmd", qos)
            spin_until(lambda pub=pub: pub.get_subscription_count() >= 1, EVENT_TIMEOUT_S, "match")
            m = JointState(name=["aileron"], position=[value])
            m.header.stamp = last["stamp"]
            m.header.frame_id = "user"
            pub.publish(m)
            spin_until(
                lambda v=value: abs(last["aileron"] - v) < 1e-12, EVENT_TIMEOUT_S, f"{value}"
            )
        be = node.create_publisher(
            JointState,
            "actuator_cmd",
            BEST_EFFORT,
            event_callbacks=PublisherEventCallbacks(
                incompatible_qos=lambda e: incompatible.append(e.last_policy_kind)
            ),
        )
        spin_until(lambda: incompatible, EVENT_TIMEOUT_S, "the incompatible-QoS event")
        m = JointState(name=["aileron"], position=[0.0])
        m.header.stamp = last["stamp"]
        be.publish(m)
        user.spin_for(1.0)
        assert last["aileron"] == pytest.approx(-0.04, abs=1e-12)  # not applied
    finally:
        code = _stop(proc)
        user.close()
    text = Path(log.name).read_text()
    assert code == 0, text[-3000:]
    assert "offering incompatible QoS" in text and "RELIABILITY" in text, text[-3000:]
