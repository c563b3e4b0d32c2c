"""The launcher's child processes: their command lines and params files, start, stop.

Children are spawned before the launcher starts ROS (no DDS threads are running at ``fork``), each
in its own session, with ``PR_SET_PDEATHSIG = SIGTERM`` so that they end even if the launcher is
SIGKILLed.  Their output goes to ``<run dir>/<name>.log``.  Stopping: every child but the recorder
at once, then the recorder (it closes its bag, and gets the time that takes while it works):
SIGINT, SIGTERM to those still running after the stop timeout, SIGKILL after another; every child
is reaped.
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

from flight_apps.fly.forked import entry_point, start_forked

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
        value = entry_point(self.argv[0])
        if value is not None:
            self.proc = start_forked(value, self.argv, env, self.log)
            return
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
        # this package's controllers run on the stamps of aero/state and need no /clock (one
        # delivery per frame and controller less for the simulator: flight_control.nodes.
        # controller_base, "Time base"); a user's command gets sim time as every other node
        params = [("use_sim_time", not c.executable)] + list(c.parameters)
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


#: What the simulator publishes every frame (docs/topics.md; ``/rotors`` only for a quadrotor,
#: ``/engine`` only for a vehicle with an engine state).
SIMULATOR_TOPICS = (
    "/clock",
    "/aero/state",
    "/aero/euler_ned",
    "/aero/rates_frd",
    "/aero/air_data",
    "/actuators",
    "/rotors",
    "/engine",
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


def stop_processes(procs, timeout_s=5.0, out=sys.stderr, recorder_limit_s=600.0):
    """Stop every child but the recorder at once (the run is over: no more state flows), then the
    recorder (``analysis``), which closes its bag after SIGINT: it gets ``timeout_s`` at a time for
    as long as it keeps working (:func:`_escalate` with ``working``), up to ``recorder_limit_s``,
    since a long run's bag takes long to close (issue 18: 300 s logged, "analysis needed
    SIGTERM").  Each group: SIGINT to its sessions, then SIGTERM, then SIGKILL after ``timeout_s``
    each.  Reap all; record exit codes."""
    last = [p for p in procs if p.name == "analysis"]
    _escalate([p for p in procs if p not in last], timeout_s, out)
    _escalate(last, timeout_s, out, working_limit_s=recorder_limit_s)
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


def _escalate(procs, timeout_s, out, working_limit_s=0.0):
    """SIGINT, SIGTERM, SIGKILL to the sessions of ``procs``, ``timeout_s`` apart.  With
    ``working_limit_s`` > 0 the wait after SIGINT is extended, ``timeout_s`` at a time up to that
    limit, while any of them used CPU in the last ``timeout_s`` (it is closing its files)."""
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
        start = time.monotonic()
        deadline = start + timeout_s
        ticks = {p.name: _cpu_ticks(p.proc.pid) for p in alive}
        while any(p.running() for p in alive):
            now = time.monotonic()
            if now >= deadline:
                if name != "SIGINT" or now - start >= working_limit_s:
                    break
                before, ticks = ticks, {p.name: _cpu_ticks(p.proc.pid) for p in alive}
                if not any(
                    t is not None and before.get(n) is not None and t > before[n]
                    for n, t in ticks.items()
                ):
                    break  # none of them worked in the last timeout_s: stuck, not busy
                deadline = now + timeout_s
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
