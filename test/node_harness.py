"""The harness of the multi-process node tests: start a node from the venv as a subprocess (its own
process group, ended with the test process), stop it and collect its exit code, and the in-process
*probe* node (rclpy on its own context) that records the state topics by stamp and plays a lockstep
participant, so that every frame advances only when the test says so.

Waits are on events (a message with a given stamp, a service), each with an explicit wall-clock
timeout.  Used by test_nodes, test_lockstep, test_simulator_guards, test_integer_parameters and
others; the ``ros_env`` fixture (test/conftest.py) gives each test its own ROS domain.
"""

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

rclpy = pytest.importorskip("rclpy")
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402 (after importorskip)
from nav_msgs.msg import Odometry  # noqa: E402 (after importorskip)
from rcl_interfaces.msg import Parameter as ParameterMsg  # noqa: E402 (after importorskip)
from rcl_interfaces.msg import ParameterType, ParameterValue  # noqa: E402 (after importorskip)
from rcl_interfaces.srv import SetParameters  # noqa: E402 (after importorskip)
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy  # noqa: E402 (after importorskip)
from rosgraph_msgs.msg import Clock  # noqa: E402 (after importorskip)
from sensor_msgs.msg import Imu, JointState  # noqa: E402 (after importorskip)
from std_msgs.msg import Float64  # noqa: E402 (after importorskip)

from conftest import die_with_parent, kill_hung  # noqa: E402 (after importorskip)

VENV_BIN = Path(sys.executable).parent
FRAME_NS = 10_000_000  # 100 Hz frames (the default rate of every node the tests start)
START_TIMEOUT_S = 90.0  # node start-up on a loaded 2-core machine (imports, trim, discovery)
EVENT_TIMEOUT_S = 30.0


def stamp_ns(stamp):
    return stamp.sec * 1_000_000_000 + stamp.nanosec


class InProcessNode:
    """An rclpy node of this test process on a context and executor of its own (so that several
    can coexist and each is shut down alone), with the waits every multi-process test uses.

    Subclasses set :attr:`SPIN_S`, the longest single ``spin_once`` of :meth:`spin_until` [s]: how
    late a predicate that no callback changes (a service becoming ready) is seen at most."""

    SPIN_S = 0.05

    def __init__(self, env, name):
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=int(env["ROS_DOMAIN_ID"]))
        self.node = rclpy.create_node(name, context=self.ctx)
        self.executor = rclpy.executors.SingleThreadedExecutor(context=self.ctx)
        self.executor.add_node(self.node)

    def spin_until(self, predicate, timeout_s, what):
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if predicate():
                return
            self.executor.spin_once(timeout_sec=self.SPIN_S)
        if predicate():
            return
        raise AssertionError(f"timed out after {timeout_s:g} s waiting for {what}")

    def spin_for(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.02)

    def call(self, srv_type, name, request, timeout_s=EVENT_TIMEOUT_S):
        client = self.node.create_client(srv_type, name)
        self.spin_until(client.service_is_ready, timeout_s, f"service {name}")
        future = client.call_async(request)
        self.spin_until(future.done, timeout_s, f"reply of {name}")
        return future.result()

    def set_param(self, node_name, name, value):
        """SetParameters on ``node_name``; returns the SetParametersResult."""
        pv = ParameterValue()
        if isinstance(value, bool):
            pv.type, pv.bool_value = ParameterType.PARAMETER_BOOL, value
        elif isinstance(value, float):
            pv.type, pv.double_value = ParameterType.PARAMETER_DOUBLE, value
        elif isinstance(value, int):
            pv.type, pv.integer_value = ParameterType.PARAMETER_INTEGER, value
        else:
            pv.type, pv.string_value = ParameterType.PARAMETER_STRING, value
        req = SetParameters.Request(parameters=[ParameterMsg(name=name, value=pv)])
        return self.call(SetParameters, f"/{node_name}/set_parameters", req).results[0]

    def close(self):
        self.node.destroy_node()
        self.executor.shutdown()
        rclpy.shutdown(context=self.ctx)


class Probe(InProcessNode):
    """In-process test node: records every state topic by stamp, answers lockstep frames on
    demand."""

    def __init__(self, env, name="probe"):
        super().__init__(env, name)
        rel = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
        self.odom, self.imu, self.act, self.cmds, self.clock, self.diag = {}, {}, {}, [], [], []
        n = self.node
        n.create_subscription(
            Odometry, "odom", lambda m: self.odom.__setitem__(stamp_ns(m.header.stamp), m), rel
        )
        n.create_subscription(
            Imu, "imu", lambda m: self.imu.__setitem__(stamp_ns(m.header.stamp), m), rel
        )
        n.create_subscription(
            JointState,
            "actuators",
            lambda m: self.act.__setitem__(
                stamp_ns(m.header.stamp), dict(zip(m.name, m.position, strict=False))
            ),
            rel,
        )
        # deep: every command is counted by some tests, and this process may lag under load
        deep = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        n.create_subscription(JointState, "actuator_cmd", self.cmds.append, deep)
        n.create_subscription(Clock, "/clock", lambda m: self.clock.append(stamp_ns(m.clock)), 10)
        n.create_subscription(DiagnosticArray, "/diagnostics", self.diag.append, 50)
        self.pub_cmd = n.create_publisher(JointState, "actuator_cmd", rel)
        self._sp = {}

    def wait_frame(self, t_ns, timeout_s=EVENT_TIMEOUT_S):
        self.spin_until(
            lambda: t_ns in self.odom and t_ns in self.act,
            timeout_s,
            f"state frame t = {t_ns * 1e-9:.3f} s",
        )
        return self.odom[t_ns]

    def answer(self, t_ns, names=(), values=(), frame_id="probe"):
        m = JointState()
        m.header.stamp.sec, m.header.stamp.nanosec = divmod(int(t_ns), 1_000_000_000)
        m.header.frame_id = frame_id
        m.name = list(names)
        m.position = [float(v) for v in values]
        self.pub_cmd.publish(m)

    def setpoint(self, topic, value):
        if topic not in self._sp:
            qos = QoSProfile(
                depth=1,
                reliability=ReliabilityPolicy.RELIABLE,
                durability=DurabilityPolicy.TRANSIENT_LOCAL,
            )
            self._sp[topic] = self.node.create_publisher(Float64, topic, qos)
        self._sp[topic].publish(Float64(data=float(value)))

    def diag_values(self, status_name):
        """key → value of the newest /diagnostics status named ``status_name``."""
        for arr in reversed(self.diag):
            for st in arr.status:
                if st.name == status_name:
                    return {kv.key: kv.value for kv in st.values}, st
        return None, None

    def events(self):
        return [
            st.message for arr in self.diag for st in arr.status if st.name == "simulator: event"
        ]


def fly_frames_with_probe(env, log_dir, sim_args, topics, n_frames):
    """Start the simulator (``sim_args``, lockstep with this process's probe as its one
    participant), answer frames 0 .. ``n_frames`` − 1, each once the frame's ``odom``,
    ``actuators`` and every one of ``topics`` have arrived, and stop the simulator (exit 0
    asserted).

    ``topics`` = {topic: (message type, value of a message)}; returns ({topic: {stamp [ns]:
    value}}, {stamp [ns]: Odometry}).  Frames 0 and 1 get start-up time (the first step compiles
    the kernels when numba's cache is cold); every other frame :data:`EVENT_TIMEOUT_S`."""
    sim = start("simulator", ["-p", "lockstep_controllers:=[probe]", *sim_args], env, log_dir)
    probe = Probe(env)
    got = {topic: {} for topic in topics}
    rel = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
    for topic, (msg_type, value) in topics.items():
        probe.node.create_subscription(
            msg_type,
            topic,
            lambda m, d=got[topic], v=value: d.__setitem__(stamp_ns(m.header.stamp), v(m)),
            rel,
        )

    def frame_in(t_ns):
        return all(t_ns in by_stamp for by_stamp in got.values())

    try:
        probe.spin_until(lambda: frame_in(0) and 0 in probe.odom, START_TIMEOUT_S, "frame 0")
        for k in range(n_frames):
            t_ns = k * FRAME_NS
            timeout_s = START_TIMEOUT_S if k <= 1 else EVENT_TIMEOUT_S
            probe.wait_frame(t_ns, timeout_s)
            probe.spin_until(lambda t_ns=t_ns: frame_in(t_ns), timeout_s, f"frame {k}")
            probe.answer(t_ns)
        odom = dict(probe.odom)
    finally:
        probe.close()
        codes = stop([sim])
    assert codes == [0], log_text(sim)
    return got, odom


def start(exe, ros_args, env, log_dir):
    log = open(Path(log_dir) / f"{exe}_{len(list(Path(log_dir).iterdir()))}.log", "w")
    # its own process group (the teardown in conftest ends the group), and it dies with us
    proc = subprocess.Popen(
        [str(VENV_BIN / exe), "--ros-args", *ros_args],
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
        text=True,
        start_new_session=True,
        preexec_fn=die_with_parent,
    )
    proc.log_path = log.name
    return proc


def stop(procs, sig=signal.SIGINT, timeout_s=30.0):
    """Signal every process, wait, and return their exit codes (killing any that hang)."""
    for p in procs:
        if p.poll() is None:
            p.send_signal(sig)
    codes = []
    for p in procs:
        try:
            codes.append(p.wait(timeout=timeout_s))
        except subprocess.TimeoutExpired:
            kill_hung(p)
            codes.append("hung")
    return codes


def log_text(proc):
    return Path(proc.log_path).read_text()


@pytest.fixture
def probe_env(ros_env, monkeypatch):
    """``ros_env`` (a domain of this run's locked block in conftest) with localhost discovery in
    this process too, for the in-process probe node."""
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return dict(ros_env)
