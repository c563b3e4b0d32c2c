"""The launcher's child processes: their command lines and params files, start, CPU-idle wait,
stop.

Children are spawned before the launcher starts ROS (no DDS threads are running at ``fork``), each
in its own session, with ``PR_SET_PDEATHSIG = SIGTERM`` so that they end even if the launcher is
SIGKILLed.  Their output goes to ``<run dir>/<name>.log``.  Stopping: first the simulator, then
every other child: SIGINT, SIGTERM to those still running after the stop timeout, SIGKILL after
another; every child is reaped.
"""

import contextlib
import ctypes
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import yaml

_PR_SET_PDEATHSIG = 1


def _child_setup():
    """In the child before exec: end with the launcher (Linux PR_SET_PDEATHSIG); no-op
    elsewhere."""
    with contextlib.suppress(OSError, AttributeError):  # not Linux/glibc: no parent-death signal
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)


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
        self.signal_needed = None  # "SIGINT" | "SIGTERM" | "SIGKILL": what stopped it

    def start(self, env):
        self.log = open(self.log_path, "wb")
        self.proc = subprocess.Popen(
            self.argv,
            stdin=subprocess.DEVNULL,
            stdout=self.log,
            stderr=subprocess.STDOUT,
            env=env,
            start_new_session=True,
            preexec_fn=_child_setup,
        )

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
    sim_params = [
        ("vehicle", scenario.vehicle),
        ("mode", scenario.mode),
        ("lockstep_timeout_s", float(scenario.lockstep_timeout_s)),
        ("stop_at_s", float(scenario.duration_s)),
    ]
    sim_params += list(scenario.simulator_parameters)
    if scenario.mode == "realtime":
        # fly's own odom subscription, and the recorder's: the clock waits for both to match
        # (a 2 s run could otherwise end before fly has discovered the simulator)
        sim_params.append(("realtime_start_subscribers", 1 + (bag_path is not None)))
    if scenario.mode == "lockstep":
        sim_params.append(
            (
                "lockstep_controllers",
                [c.participant for c in scenario.controllers if c.lockstep] + ["fly"],
            )
        )
    pf = write_params_file(run_dir, "simulator", sim_params)
    procs.append(
        ProcessSpec(
            "simulator",
            [
                str(bin_dir / "simulator"),
                "--ros-args",
                "-r",
                "__node:=simulator",
                "--params-file",
                str(pf),
            ],
            run_dir / "simulator.log",
        )
    )
    for c in scenario.controllers:
        params = [("use_sim_time", True)] + list(c.parameters)
        if c.executable and c.lockstep_rate_hz > 0 and "rate_hz" not in dict(c.parameters):
            params.append(
                ("rate_hz", float(c.lockstep_rate_hz))
            )  # the node answers at the rate awaited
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
        params = [
            ("use_sim_time", True),
            ("record", True),
            ("bag", str(bag_path)),
            ("vehicle", scenario.vehicle),
        ]
        if scenario.mode == "lockstep":
            # byte-identical bags on every run (issue 8): canonical recording of the scenario's
            # topics only
            params += [("deterministic", True), ("topics", recorded_topics(scenario))]
        pf = write_params_file(run_dir, "analysis", params)
        procs.append(
            ProcessSpec(
                "analysis",
                [
                    str(bin_dir / "analysis"),
                    "--ros-args",
                    "-r",
                    "__node:=analysis",
                    "--params-file",
                    str(pf),
                ],
                run_dir / "analysis.log",
            )
        )
    return procs


#: What the simulator publishes every frame (docs/topics.md; ``/rotors`` only for a quadrotor).
SIMULATOR_TOPICS = (
    "/clock",
    "/aero/state",
    "/aero/euler_ned",
    "/aero/rates_frd",
    "/aero/air_data",
    "/actuators",
    "/rotors",
    "/imu",
    "/odom",
)


def recorded_topics(scenario):
    """Topics the recorder records in a lockstep run (sorted, absolute): the simulator's state
    topics, ``/actuator_cmd`` (every controller's and the launcher's answers) and the scenario's
    setpoint topics. ``/diagnostics`` is left out: its content (latencies) is wall-clock
    measurement, and the bag's users (``flight-analyze bag``, replay) do not read it."""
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
    """Wait until process ``p`` has used at most ``max_ticks`` CPU ticks in ``window_s`` of wall
    time (the recorder has drained its queues); returns False on timeout.  ``stop()`` true ends the
    wait."""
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
            with contextlib.suppress(ProcessLookupError, PermissionError):  # already gone
                os.killpg(p.proc.pid, signal.SIGKILL)
        if p.log is not None:
            p.log.close()
            p.log = None


def _escalate(procs, timeout_s, out):
    for sig, name in (
        (signal.SIGINT, "SIGINT"),
        (signal.SIGTERM, "SIGTERM"),
        (signal.SIGKILL, "SIGKILL"),
    ):
        alive = [p for p in procs if p.running()]
        if not alive:
            break
        for p in alive:
            p.signal_needed = name
            with contextlib.suppress(ProcessLookupError):  # exited meanwhile
                os.killpg(p.proc.pid, sig)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline and any(p.running() for p in alive):
            time.sleep(0.02)
        if name != "SIGINT":
            for p in alive:
                print(f"fly: {p.name} needed {name}", file=out)


def clean_exit(p):
    """A child stopped cleanly: status 0 (or died of the SIGINT we sent) after SIGINT."""
    return p.exit_code in (0, -signal.SIGINT, 128 + signal.SIGINT) and p.signal_needed in (
        None,
        "SIGINT",
    )
