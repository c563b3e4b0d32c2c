"""``fly SCENARIO.yaml``: start every node of a scenario in its own process, drive its setpoints on the
sim clock, record what its acceptance criteria need, stop everything, print the tracking-metrics table.

Processes
---------
``simulator``, one process per controller of the scenario (``<venv>/bin/<executable> --ros-args …`` or
the scenario's own command for a user's controller) and, with logging, the ``analysis`` node (an MCAP bag
under ``--log-dir``; in lockstep with ``deterministic: true`` and the topics of :func:`recorded_topics`,
so that two runs give byte-identical bags, docs/bags.md).  Parameters go through a params file per
process; every node but the simulator gets ``use_sim_time: true``.  Children are spawned before this
process starts ROS (no DDS threads are running at ``fork``), each in its own session, with
``PR_SET_PDEATHSIG = SIGTERM`` so that they end even if the launcher is SIGKILLed.  Their output goes to ``<log dir>/<name>.log``.

Lockstep (the simulator node's protocol, docs/topics.md)
--------------------------------------------------------
The launcher is itself a lockstep participant named ``fly``: for frame k it waits until both state
topics stamped t_k have arrived (``aero/air_data`` and ``odom``; the Euler angles and body rates are
computed from ``odom``'s quaternion and twist, the same numbers ``aero/euler_ned`` / ``aero/rates_frd``
carry), records the sample and answers on ``actuator_cmd`` with an empty JointState stamped t_k
(``frame_id = fly``).  When a setpoint changes at t_{k+1}, the answer waits: first until every due
controller has answered frame k (the launcher listens to ``actuator_cmd``), so that no controller
computes frame k with the new value; then the new setpoints are published and the launcher waits until
every subscriber has acknowledged them (reliable QoS, ``wait_for_all_acked``); then it answers.  The
simulator therefore cannot publish the state t_{k+1} before the setpoints for t_{k+1} sit in every
controller's queue, and no controller sees them before its answer to t_k (a controller must create its
setpoint subscriptions before its state subscriptions, so that its executor serves them first): two
runs give identical state sequences.  The first setpoints go out after frame 0 is answered (a
controller with ``wait_for_setpoint`` would therefore never answer).

Frame 0 is answered only once every participating controller node is in the graph, every setpoint topic has a
subscriber and (with logging) the recorder subscribes to the state topics, plus ``RECORDER_SETTLE_S``
for the publishers to match it (the simulator re-offers frame 0 meanwhile, so the bag starts at t = 0).
Setpoints are published reliable and transient-local (depth 1), so a late subscriber still gets the
present value.

In real-time mode the launcher only listens and publishes the setpoint of the latest state.

Stopping
--------
At the end of the duration (sim time) — with logging, once the recorder has drained its queues (its CPU
use has dropped to idle) — on SIGINT/SIGTERM to the launcher, when a node dies or when sim
time stalls: first the simulator, then every other child: SIGINT, SIGTERM to those still running after
``--stop-timeout`` s, SIGKILL after another ``--stop-timeout`` s; every child is reaped.

Exit status: 0 all criteria passed; 1 a criterion failed; 2 bad scenario or arguments; 3 a node died,
did not stop cleanly, or the run stalled / timed out; 130 interrupted (SIGINT/SIGTERM).
"""
import argparse
import ctypes
import dataclasses
import math
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from datetime import datetime
from pathlib import Path

import numpy as np
import yaml

from flight_sim import frames
from flight_sim import scenario as sc
from flight_sim.config import ConfigError

EXIT_OK, EXIT_CRITERIA, EXIT_USAGE, EXIT_NODE, EXIT_INTERRUPTED = 0, 1, 2, 3, 130

#: Parts of a complete lockstep sample (bit per state topic).
_AIR, _ODOM = 1, 2
_COMPLETE = _AIR | _ODOM

_PR_SET_PDEATHSIG = 1
#: Wall time a setpoint publication may take to be acknowledged by every subscriber [s].
ACK_TIMEOUT_S = 5.0
#: Wall time between "the recorder subscribes to every state topic" and the first lockstep answer [s].
RECORDER_SETTLE_S = 2.0
#: Longest wait for the recorder to drain its queues after the end of the run [s].
RECORDER_DRAIN_TIMEOUT_S = 60.0


def _child_setup():
    """In the child before exec: end with the launcher (Linux PR_SET_PDEATHSIG); no-op elsewhere."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)
    except (OSError, AttributeError):
        pass


def _nest(params):
    """{'initial.kind': 'trim'} -> {'initial': {'kind': 'trim'}} (the ROS params-file layout)."""
    out = {}
    for key, value in params:
        d = out
        parts = key.split(".")
        for p in parts[:-1]:
            d = d.setdefault(p, {})
        d[parts[-1]] = value
    return out


def write_params_file(directory, name, params):
    """Write a ``--params-file`` for one node (wildcard node name); returns its path."""
    path = Path(directory) / f"{name}.params.yaml"
    path.write_text(yaml.safe_dump({"/**": {"ros__parameters": _nest(params)}}, sort_keys=True))
    return path


def default_log_dir():
    """Where a scenario with ``logging: true`` logs without ``--log-dir``: ``<repo>/out`` in a source tree
    (gitignored; not the repository's ``bags/``), else ``./out``."""
    from flight_sim.config import REPO_ROOT
    if (REPO_ROOT / ".git").exists() and os.access(REPO_ROOT, os.W_OK):
        return REPO_ROOT / "out"
    return Path.cwd() / "out"


def frame_ns(scenario):
    """Frame period [ns] of the scenario's simulator (rate_hz default 100, publish_every default 1)."""
    rate = float(scenario.simulator_parameter("rate_hz", 100.0))
    return int(round(1e9 / rate)) * int(scenario.simulator_parameter("publish_every", 1))


class ProcessSpec:
    """One child process: name, argv, log file."""

    def __init__(self, name, argv, log_path):
        self.name = name
        self.argv = list(argv)
        self.log_path = Path(log_path)
        self.proc = None
        self.log = None
        self.exit_code = None
        self.died_early = False
        self.signal_needed = None   # "SIGINT" | "SIGTERM" | "SIGKILL": what stopped it

    def start(self, env):
        self.log = open(self.log_path, "wb")
        self.proc = subprocess.Popen(self.argv, stdin=subprocess.DEVNULL, stdout=self.log, stderr=subprocess.STDOUT,
                                     env=env, start_new_session=True, preexec_fn=_child_setup)

    def running(self):
        return self.proc is not None and self.proc.poll() is None

    def tail(self, n=15):
        try:
            lines = self.log_path.read_text(errors="replace").splitlines()
        except OSError:
            return ""
        return "\n".join("    " + ln for ln in lines[-n:])


def build_processes(scenario, run_dir, bin_dir, log_dir=None, bag_path=None):
    """The process list of a scenario: simulator, controllers, analysis (when ``bag_path``)."""
    run_dir = Path(run_dir)
    bin_dir = Path(bin_dir)
    procs = []
    sim_params = [("vehicle", scenario.vehicle), ("mode", scenario.mode),
                  ("lockstep_timeout_s", float(scenario.lockstep_timeout_s)),
                  ("stop_at_s", float(scenario.duration_s))]
    sim_params += list(scenario.simulator_parameters)
    if scenario.mode == "lockstep":
        sim_params.append(("lockstep_controllers", [c.participant for c in scenario.controllers if c.lockstep] + ["fly"]))
    pf = write_params_file(run_dir, "simulator", sim_params)
    procs.append(ProcessSpec("simulator", [str(bin_dir / "simulator"), "--ros-args", "-r", "__node:=simulator",
                                           "--params-file", str(pf)], run_dir / "simulator.log"))
    for c in scenario.controllers:
        params = [("use_sim_time", True)] + list(c.parameters)
        if c.executable and c.lockstep_rate_hz > 0 and "rate_hz" not in dict(c.parameters):
            params.append(("rate_hz", float(c.lockstep_rate_hz)))   # the node answers at the rate awaited
        pf = write_params_file(run_dir, c.name, params)
        head = [str(bin_dir / c.executable)] if c.executable else list(c.command)
        argv = head + ["--ros-args", "-r", f"__node:={c.name}"]
        if c.params_file:
            argv += ["--params-file", c.params_file]
        argv += ["--params-file", str(pf)]
        for src, dst in c.remap:
            argv += ["-r", f"{src}:={dst}"]
        procs.append(ProcessSpec(c.name, argv, run_dir / f"{c.name}.log"))
    if bag_path is not None:
        params = [("use_sim_time", True), ("record", True), ("bag", str(bag_path)), ("vehicle", scenario.vehicle)]
        if scenario.mode == "lockstep":
            # byte-identical bags on every run (issue 8): canonical recording of the scenario's topics only
            params += [("deterministic", True), ("topics", recorded_topics(scenario))]
        pf = write_params_file(run_dir, "analysis", params)
        procs.append(ProcessSpec("analysis", [str(bin_dir / "analysis"), "--ros-args", "-r", "__node:=analysis",
                                              "--params-file", str(pf)], run_dir / "analysis.log"))
    return procs


#: What the simulator publishes every frame (docs/topics.md; ``/rotors`` only for a quadrotor).
SIMULATOR_TOPICS = ("/clock", "/aero/state", "/aero/euler_ned", "/aero/rates_frd", "/aero/air_data", "/actuators",
                    "/rotors", "/imu", "/odom")


def recorded_topics(scenario):
    """Topics the recorder records in a lockstep run (sorted, absolute): the simulator's state topics,
    ``/actuator_cmd`` (every controller's and the launcher's answers) and the scenario's setpoint topics.
    ``/diagnostics`` is left out: its content (latencies) is wall-clock measurement, and the bag's users
    (``flight-analyze bag``, replay) do not read it."""
    setpoints = {s.topic if s.topic.startswith("/") else "/" + s.topic for s in scenario.setpoints}
    return sorted(set(SIMULATOR_TOPICS) | {"/actuator_cmd"} | setpoints)


def _cpu_ticks(pid):
    """utime + stime of a process [clock ticks], or None when it is gone."""
    try:
        fields = (Path("/proc") / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()
        return int(fields[11]) + int(fields[12])
    except (OSError, IndexError, ValueError):
        return None


def wait_until_idle(p, timeout_s, window_s=0.5, max_ticks=2, stop=lambda: False):
    """Wait until process ``p`` has used at most ``max_ticks`` CPU ticks in ``window_s`` of wall time
    (the recorder has drained its queues); returns False on timeout.  ``stop()`` true ends the wait."""
    deadline = time.monotonic() + timeout_s
    last = _cpu_ticks(p.proc.pid)
    while last is not None and time.monotonic() < deadline and not stop():
        time.sleep(window_s)
        now = _cpu_ticks(p.proc.pid)
        if now is None or now - last <= max_ticks:
            return True
        last = now
    return last is None or time.monotonic() < deadline


def stop_processes(procs, timeout_s=5.0, out=sys.stderr):
    """Stop the simulator first (no more state flows, so the others are idle when they get their
    signal), then every other child; each group: SIGINT to its sessions, then SIGTERM, then SIGKILL
    after ``timeout_s`` each.  Reap all; record exit codes."""
    first = [p for p in procs if p.name == "simulator"]
    _escalate(first, timeout_s, out)
    _escalate([p for p in procs if p not in first], timeout_s, out)
    for p in procs:
        if p.proc is not None:
            try:
                p.exit_code = p.proc.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                p.exit_code = None
            # the session may hold grandchildren: make sure none is left
            try:
                os.killpg(p.proc.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
        if p.log is not None:
            p.log.close()
            p.log = None


def _escalate(procs, timeout_s, out):
    for sig, name in ((signal.SIGINT, "SIGINT"), (signal.SIGTERM, "SIGTERM"), (signal.SIGKILL, "SIGKILL")):
        alive = [p for p in procs if p.running()]
        if not alive:
            break
        for p in alive:
            p.signal_needed = name
            try:
                os.killpg(p.proc.pid, sig)
            except ProcessLookupError:
                pass
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and any(p.running() for p in alive):
            time.sleep(0.02)
        if name != "SIGINT":
            for p in alive:
                print(f"fly: {p.name} needed {name}", file=out)


def clean_exit(p):
    """A child stopped cleanly: status 0 (or died of the SIGINT we sent) after SIGINT."""
    return p.exit_code in (0, -signal.SIGINT, 128 + signal.SIGINT) and p.signal_needed in (None, "SIGINT")


class _Interrupted:
    def __init__(self):
        self.signum = None

    def __call__(self, signum, frame):
        self.signum = signum


def run(scenario, *, log_dir=None, record_path=None, bin_dir=None, stop_timeout_s=5.0, stall_timeout_s=30.0,
        startup_timeout_s=60.0, out=sys.stdout, err=sys.stderr, interrupted=None):
    """Fly ``scenario``; returns ``(exit status, Recording or None, metrics list)``.  See the module doc."""
    bin_dir = Path(bin_dir or Path(sys.executable).parent)
    interrupted = interrupted or _Interrupted()
    if log_dir is None and scenario.logging:
        log_dir = default_log_dir()
    keep_dir = log_dir is not None
    if log_dir is not None:
        stamp = datetime.now().strftime("%Y%m%d_%H%M%S")
        run_dir = Path(log_dir) / f"{scenario.name}_{stamp}_{os.getpid()}"
        run_dir.mkdir(parents=True, exist_ok=False)
        bag_path = run_dir / "bag"
    else:
        run_dir = Path(tempfile.mkdtemp(prefix=f"fly_{scenario.name}_"))
        bag_path = None
    procs = build_processes(scenario, run_dir, bin_dir, bag_path=bag_path)
    missing = [p.argv[0] for p in procs if not (Path(p.argv[0]).exists() or shutil.which(p.argv[0]))]
    if missing:
        print(f"fly: executable not found: {', '.join(missing)}", file=err)
        shutil.rmtree(run_dir, ignore_errors=True) if not keep_dir else None
        return EXIT_USAGE, None, []
    env = dict(os.environ)
    env.setdefault("PYTHONUNBUFFERED", "1")
    status = EXIT_OK
    rec = None
    metrics = []
    try:
        for p in procs:
            p.start(env)
        runner = _Runner(scenario, procs, out, err, interrupted, stall_timeout_s, startup_timeout_s,
                         expect_recorder=bag_path is not None)
        status = runner.spin()
        rec = runner.recording()
        if bag_path is not None and status == EXIT_OK:
            recorder = next(p for p in procs if p.name == "analysis")
            if not wait_until_idle(recorder, RECORDER_DRAIN_TIMEOUT_S, stop=lambda: interrupted.signum is not None):
                print(f"fly: the recorder was still busy after {RECORDER_DRAIN_TIMEOUT_S:g} s; the bag may miss the "
                      "end of the run", file=err)
    finally:
        stop_processes(procs, stop_timeout_s, out=err)
    for p in procs:
        if p.died_early:
            continue
        if not clean_exit(p):
            print(f"fly: {p.name} did not stop cleanly (exit {p.exit_code}, needed {p.signal_needed}); log "
                  f"{p.log_path}:\n{p.tail()}", file=err)
            if status == EXIT_OK:
                status = EXIT_NODE
    if rec is not None and rec.t_s.size:
        metrics = sc.evaluate(scenario, rec, runner.offsets_by_name())
        print(sc.format_table(metrics, f"tracking metrics: {scenario.name} ({scenario.vehicle}, {scenario.mode}, "
                                       f"{rec.end_s:.2f} s sim time, {rec.t_s.size} samples)"), file=out)
        if status == EXIT_OK and not sc.all_passed(metrics):
            status = EXIT_CRITERIA
        if record_path is not None:
            np.savez(record_path, t_s=rec.t_s, data=rec.data, x=rec.x, signal_names=np.array(sc.SIGNAL_NAMES))
    if bag_path is not None:
        print(f"fly: bag {bag_path}", file=out)
    verdict = {EXIT_OK: "PASS", EXIT_CRITERIA: "FAIL (acceptance criteria)", EXIT_NODE: "FAIL (node/run error)",
               EXIT_INTERRUPTED: "INTERRUPTED"}.get(status, f"status {status}")
    print(f"fly: {scenario.name}: {verdict}", file=out)
    if keep_dir:
        print(f"fly: node logs in {run_dir}", file=out)
    elif status == EXIT_OK:
        shutil.rmtree(run_dir, ignore_errors=True)
    else:
        print(f"fly: node logs kept in {run_dir}", file=err)
    return status, rec, metrics


class _Runner:
    """The launcher's ROS side: recording, setpoints, lockstep answers, supervision."""

    def __init__(self, scenario, procs, out, err, interrupted, stall_timeout_s, startup_timeout_s, expect_recorder):
        self.sc = scenario
        self.procs = procs
        self.out, self.err = out, err
        self.interrupted = interrupted
        self.stall_timeout_s = stall_timeout_s
        self.startup_timeout_s = startup_timeout_s
        self.expect_recorder = expect_recorder
        self.lockstep = scenario.mode == "lockstep"
        self.frame_ns = frame_ns(scenario)
        self.end_ns = int(round(scenario.duration_s * 1e9))
        self.rows = {}      # t_ns -> [mask, signals (len SIGNAL_NAMES), x (13)]
        self.done_ns = set()
        self.last_t_ns = -1
        self.ready = False
        self.offsets = None
        self.last_sent = {}
        self.finished = False
        self.diag_errors = []
        self.recorder_match = None      # (arrival [monotonic s], {topic: (matched, in graph)}) from the recorder
        self.publishers_seen_at = None  # when every lockstep publisher of actuator_cmd was first in the graph
        self.ready_since = None
        self.answers = {}           # t_ns -> participants that answered that frame
        self.answered_ns = -1       # last frame the launcher answered
        self.pending_ns = None      # frame whose answer waits for the controllers' answers
        self.pending_since = 0.0
        self.pending_missing = set()
        fns = frame_ns(scenario)
        self.participants = []
        for c in scenario.controllers:
            if c.lockstep:
                every = 1 if c.lockstep_rate_hz <= 0 else max(1, int(round(1e9 / c.lockstep_rate_hz / fns)))
                self.participants.append((c.name, every))

    # -- ROS set-up ---------------------------------------------------------------------------------
    def _init_ros(self):
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import PointStamped, Vector3Stamped
        from nav_msgs.msg import Odometry
        from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
        from rclpy.signals import SignalHandlerOptions
        from sensor_msgs.msg import JointState
        from std_msgs.msg import Float64

        from flight_sim.nodes import ros_convert as rc
        self.rc = rc
        rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
        self.rclpy = rclpy
        self.node = rclpy.create_node("fly")
        state_qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100, reliability=ReliabilityPolicy.RELIABLE,
                               durability=DurabilityPolicy.VOLATILE)
        sp_qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                            durability=DurabilityPolicy.TRANSIENT_LOCAL)
        n = self.node
        n.create_subscription(JointState, "aero/air_data", self._on_air, state_qos)
        n.create_subscription(Odometry, "odom", self._on_odom, state_qos)
        n.create_subscription(DiagnosticArray, "/diagnostics", self._on_diag, 50)
        if self.lockstep:
            n.create_subscription(JointState, "actuator_cmd", self._on_cmd, state_qos)
        self.pub_cmd = n.create_publisher(JointState, "actuator_cmd", state_qos)
        self.m_cmd = JointState()
        self.m_cmd.header.frame_id = "fly"
        types = {"float64": Float64, "point": PointStamped, "vector3": Vector3Stamped}
        self.sp_pubs = []
        for s in self.sc.setpoints:
            self.sp_pubs.append((s, n.create_publisher(types[s.msg_type], s.topic, sp_qos), types[s.msg_type]))
        from rclpy.duration import Duration
        self.ack_timeout = Duration(seconds=ACK_TIMEOUT_S)
        self.executor = rc.make_executor()
        self.executor.add_node(n)

    # -- recording ------------------------------------------------------------------------------------
    def _row(self, t_ns):
        row = self.rows.get(t_ns)
        if row is None:
            if t_ns in self.done_ns:
                return None
            row = [0, np.full(len(sc.SIGNAL_NAMES), np.nan), np.full(13, np.nan)]
            self.rows[t_ns] = row
        return row

    def _on_air(self, msg):
        t_ns = self.rc.stamp_to_ns(msg.header.stamp)
        row = self._row(t_ns)
        if row is None:
            return
        idx = sc.SIGNAL_INDEX
        for name, value in zip(msg.name, msg.position):
            if name in idx:
                row[1][idx[name]] = value
        row[0] |= _AIR
        self._maybe_complete(t_ns, row)

    def _on_odom(self, msg):
        t_ns = self.rc.stamp_to_ns(msg.header.stamp)
        row = self._row(t_ns)
        if row is None:
            return
        x = self.rc.odometry_to_state(msg, row[2])
        i = sc.SIGNAL_INDEX
        sig = row[1]
        sig[i["phi_rad"]:i["phi_rad"] + 3] = frames.euler_from_quat(x[3:7])
        sig[i["p_radps"]:i["p_radps"] + 3] = x[10:13]
        sig[i["north_m"]], sig[i["east_m"]], sig[i["down_m"]] = x[0], x[1], x[2]
        row[0] |= _ODOM
        self._maybe_complete(t_ns, row)

    def _on_diag(self, msg):
        for s in msg.status:
            if s.name == "analysis: recording":
                try:
                    counts = {kv.key: tuple(int(v) for v in kv.value.split("/")) for kv in s.values}
                except ValueError:
                    continue
                self.recorder_match = (time.monotonic(), counts)
            level = s.level[0] if isinstance(s.level, (bytes, bytearray)) else int(s.level)
            if level >= 2 and s.name.startswith("simulator"):
                text = f"{s.name}: {s.message}"
                if text not in self.diag_errors:
                    self.diag_errors.append(text)
                    print(f"fly: diagnostics: {text}", file=self.err)

    def _maybe_complete(self, t_ns, row):
        if row[0] != _COMPLETE:
            return
        if self.offsets is None:
            self.offsets = {s.name: s.offsets(row[1]) for s in self.sc.setpoints}
        if t_ns > self.last_t_ns:          # progress = a new frame (not frame 0 offered again)
            self.last_t_ns = t_ns
            self.last_progress = time.monotonic()
        if self.lockstep:
            if self.ready:
                self._answer(t_ns)
        else:
            self._publish_setpoints(t_ns)
        if t_ns >= self.end_ns:
            self.finished = True

    def _on_cmd(self, msg):
        """Answers of the controllers (``actuator_cmd``): which participant answered which frame."""
        src = msg.header.frame_id
        if src == "fly":
            return
        t_ns = self.rc.stamp_to_ns(msg.header.stamp)
        self.answers.setdefault(t_ns, set()).add(src)
        if self.pending_ns == t_ns:
            self._answer(t_ns)

    def _due(self, t_ns):
        """Lockstep participants (controllers) due to answer the frame stamped ``t_ns``."""
        k = t_ns // self.frame_ns
        return {name for name, every in self.participants if k % every == 0}

    def _answer(self, t_ns, force=False):
        """Lockstep answer of frame k (see the module docstring): when a setpoint changes at t_{k+1},
        first wait until every due controller has answered frame k, publish the setpoints and wait for
        their acknowledgements; then the empty answer stamped t_k."""
        if t_ns <= self.answered_ns:
            self._send_answer(t_ns)          # frame re-offered by the simulator: answer again
            return
        changes = self._setpoint_changes(t_ns + self.frame_ns)
        if changes and not force:
            missing = self._due(t_ns) - self.answers.get(t_ns, set())
            if missing:
                if self.pending_ns != t_ns:
                    self.pending_ns, self.pending_since, self.pending_missing = t_ns, time.monotonic(), missing
                return
        self.pending_ns = None
        self._publish_setpoints(t_ns + self.frame_ns, changes)
        self.answered_ns = t_ns
        for old in [t for t in self.answers if t < t_ns]:
            del self.answers[old]
        self._send_answer(t_ns)

    def _send_answer(self, t_ns):
        self.rc.set_stamp(self.m_cmd.header.stamp, t_ns)
        self.pub_cmd.publish(self.m_cmd)

    def _setpoint_changes(self, t_ns):
        """[(spec, publisher, class, value)] of the setpoints whose value at ``t_ns`` differs from the last sent."""
        if self.offsets is None:
            return []
        t_s = t_ns * 1e-9
        out = []
        for s, pub, cls in self.sp_pubs:
            v = s.value_at(t_s, self.offsets[s.name])
            last = self.last_sent.get(s.name)
            if last is None or not np.array_equal(last, v):
                out.append((s, pub, cls, v))
        return out

    def _publish_setpoints(self, t_ns, changes=None):
        """Publish ``changes`` (default: every setpoint whose value at ``t_ns`` changed); in lockstep wait
        until every subscriber acknowledged them (reliable QoS), so that they sit in the controllers'
        queues before the simulator can publish the state they apply to."""
        from flight_sim.nodes import ros_convert as rc
        if changes is None:
            changes = self._setpoint_changes(t_ns)
        sent = []
        for s, pub, cls, v in changes:
            self.last_sent[s.name] = v
            m = cls()
            if s.msg_type == "float64":
                m.data = float(v[0])
            else:
                rc.set_stamp(m.header.stamp, t_ns)
                m.header.frame_id = s.frame_id
                tgt = m.point if s.msg_type == "point" else m.vector
                tgt.x, tgt.y, tgt.z = (float(e) for e in v)
            pub.publish(m)
            sent.append((s, pub))
        if self.lockstep:
            for s, pub in sent:
                if not pub.wait_for_all_acked(self.ack_timeout):
                    print(f"fly: setpoint {s.topic} not acknowledged within {ACK_TIMEOUT_S:g} s", file=self.err)

    def offsets_by_name(self):
        return self.offsets

    def recording(self):
        ts = sorted(t for t, row in self.rows.items() if row[0] == _COMPLETE and t <= self.end_ns)
        if not ts:
            return sc.Recording(np.zeros(0), np.zeros((0, len(sc.SIGNAL_NAMES))), np.zeros((0, 13)))
        return sc.Recording(np.array(ts) * 1e-9, np.array([self.rows[t][1] for t in ts]),
                            np.array([self.rows[t][2] for t in ts]))

    # -- readiness and supervision ---------------------------------------------------------------------
    def _check_ready(self):
        n = self.node
        names = {name for name, _ns in n.get_node_names_and_namespaces()}
        # nodes awaited in the graph: the simulator, the recorder and the lockstep participants (a
        # non-participant controller may be any process and is not waited for)
        awaited = {"simulator", "analysis"} | {name for name, _every in self.participants}
        waiting = [p.name for p in self.procs if p.name in awaited and p.name not in names]
        for s, _pub, _cls in self.sp_pubs:
            if n.count_subscribers(s.topic) < 1:
                waiting.append(f"a subscriber on {s.topic}")
        if self.expect_recorder:
            for topic in ("/odom", "/aero/air_data", "/aero/euler_ned", "/actuators", "/actuator_cmd", "/clock"):
                if "analysis" not in {i.node_name for i in n.get_subscriptions_info_by_topic(topic)}:
                    waiting.append(f"analysis subscribed to {topic}")
            if not waiting:
                waiting += self._recorder_unmatched()
        return waiting

    def _recorder_unmatched(self):
        """What keeps the recorder from receiving every publisher's messages from frame 0 on: the graph
        shows a publisher before DDS has matched it with the recorder's subscription (seconds under load),
        so wait for the recorder's own count (``analysis: recording`` on /diagnostics), sent after every
        lockstep participant's actuator_cmd publisher is in the graph."""
        now = time.monotonic()
        want = {name for name, _every in self.participants} | {"fly"}
        have = {i.node_name for i in self.node.get_publishers_info_by_topic("/actuator_cmd")}
        if not want <= have:
            self.publishers_seen_at = None
            return [f"a publisher on /actuator_cmd from {', '.join(sorted(want - have))}"]
        if self.publishers_seen_at is None:
            self.publishers_seen_at = now
        if self.recorder_match is None or self.recorder_match[0] <= self.publishers_seen_at:
            return ["the recorder's match status (analysis: recording on /diagnostics)"]
        counts = self.recorder_match[1]
        short = [f"{t} ({m} of {g})" for t, (m, g) in sorted(counts.items()) if m < g]
        if counts.get("/actuator_cmd", (0, 0))[0] < len(want):
            matched = counts.get("/actuator_cmd", (0, 0))[0]
            short.append(f"/actuator_cmd ({matched} of {len(want)} lockstep publishers)")
        return [f"the recorder to match {', '.join(short)}"] if short else []

    def spin(self):
        """Run to the end; returns the exit status so far (EXIT_OK, EXIT_NODE, EXIT_INTERRUPTED)."""
        self._init_ros()
        try:
            return self._spin()
        finally:
            try:
                self.executor.shutdown(timeout_sec=1.0)
                self.node.destroy_node()
            except Exception:
                pass
            self.rclpy.try_shutdown()

    def _spin(self):
        t_start = time.monotonic()
        self.last_progress = t_start
        waiting = ["?"]
        last_check = 0.0
        while True:
            self.executor.spin_once(timeout_sec=0.02)
            now = time.monotonic()
            if self.interrupted.signum is not None:
                print(f"fly: {signal.Signals(self.interrupted.signum).name} received: stopping every node", file=self.err)
                return EXIT_INTERRUPTED
            dead = [p for p in self.procs if not p.running()]
            if dead:
                for p in dead:
                    p.died_early = True
                    p.exit_code = p.proc.returncode
                    print(f"fly: node {p.name} died (exit {p.exit_code}) at sim time {max(self.last_t_ns, 0) * 1e-9:.3f} s; "
                          f"log {p.log_path}:\n{p.tail()}", file=self.err)
                return EXIT_NODE
            if self.finished:
                # the answer to the last frame must reach the recorder before this node goes away
                self.pub_cmd.wait_for_all_acked(self.ack_timeout)
                return EXIT_OK
            if self.pending_ns is not None and now - self.pending_since > self.sc.lockstep_timeout_s:
                missing = sorted(self.pending_missing - self.answers.get(self.pending_ns, set()))
                print(f"fly: no answer from {', '.join(missing)} for t = {self.pending_ns * 1e-9:.3f} s within "
                      f"{self.sc.lockstep_timeout_s:g} s; publishing the setpoints anyway", file=self.err)
                self._answer(self.pending_ns, force=True)
            if self.lockstep and not self.ready and now - last_check > 0.1:
                last_check = now
                waiting = self._check_ready()
                if not waiting and self.expect_recorder and self.ready_since is None:
                    # the graph shows the recorder's subscriptions before every publisher has matched
                    # them: give discovery time (frame 0 is re-offered meanwhile, so nothing is lost)
                    self.ready_since = now
                if not waiting and (not self.expect_recorder or now - self.ready_since >= RECORDER_SETTLE_S):
                    self.ready = True
                    self.last_progress = now
                    for t in sorted(t for t, row in self.rows.items() if row[0] == _COMPLETE):
                        self._answer(t)
                elif now - t_start > self.startup_timeout_s:
                    print(f"fly: not ready after {self.startup_timeout_s:g} s, waiting for: {', '.join(waiting)}",
                          file=self.err)
                    return EXIT_NODE
            if (self.ready or not self.lockstep) and now - self.last_progress > self.stall_timeout_s:
                print(f"fly: sim time stalled at {max(self.last_t_ns, 0) * 1e-9:.3f} s for {self.stall_timeout_s:g} s "
                      "of wall time", file=self.err)
                return EXIT_NODE
            if not self.lockstep and self.last_t_ns < 0 and now - t_start > self.startup_timeout_s:
                print(f"fly: no state received within {self.startup_timeout_s:g} s", file=self.err)
                return EXIT_NODE


def main(argv=None):
    """Console script ``fly``."""
    parser = argparse.ArgumentParser(prog="fly", description="Fly a scenario: start its nodes, drive its setpoints, "
                                     "check its acceptance criteria (exit 0 pass, 1 criteria failed, 2 bad input, "
                                     "3 node/run error, 130 interrupted).")
    parser.add_argument("scenario", help="scenario file (path) or name under config/scenarios/")
    sc.SCENARIO["duration_s"].add_argument(parser, "--duration", help="override the scenario duration (sim time)")
    parser.add_argument("--log-dir", default=None, help="log the run (MCAP bag via the analysis node, node logs) "
                        "under this directory")
    parser.add_argument("--no-log", action="store_true", help="no bag even if the scenario has logging: true")
    parser.add_argument("--record", default=None, help="write the recorded samples to this .npz file")
    parser.add_argument("--stop-timeout", type=float, default=5.0, help="wall seconds per stop signal (default 5)")
    parser.add_argument("--stall-timeout", type=float, default=30.0, help="wall seconds without sim progress "
                        "before the run is declared stalled (default 30)")
    args = parser.parse_args(argv)
    try:
        scen = sc.load_scenario(args.scenario)
        if args.duration is not None:
            scen = scen.with_duration(sc.SCENARIO["duration_s"].option_value(args.duration, "--duration"))
        if args.no_log:
            if args.log_dir is not None:
                raise ValueError("--no-log and --log-dir exclude each other")
            scen = dataclasses.replace(scen, logging=False)
        for name, v in (("--stop-timeout", args.stop_timeout), ("--stall-timeout", args.stall_timeout)):
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"{name} must be > 0, got {v!r}")
    except (ConfigError, ValueError) as exc:
        print(f"fly: {exc}", file=sys.stderr)
        return EXIT_USAGE
    handler = _Interrupted()
    old = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        status, _rec, _metrics = run(scen, log_dir=args.log_dir, record_path=args.record,
                                     stop_timeout_s=args.stop_timeout, stall_timeout_s=args.stall_timeout,
                                     interrupted=handler)
    except OSError as exc:
        print(f"fly: {exc}", file=sys.stderr)
        status = EXIT_NODE
    finally:
        for s, h in old.items():
            signal.signal(s, h)
    return status


if __name__ == "__main__":
    sys.exit(main())
