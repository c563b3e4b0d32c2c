"""Real-time soak: the simulator, its controllers and the logger at 100 Hz for N minutes (``make
soak``).
Size: one script: :func:`run` starts the suite, samples RSS and tick statistics and judges them
against one set of thresholds; the helpers around it exist only for that run.

Usage::

    python tools/soak.py --minutes 30            # the issue-8 soak (make soak)
    python tools/soak.py --minutes 1 --suite quad

What runs: the nodes of ``--suite`` (``b747``: simulator in ``realtime`` mode at 100 Hz flying the
747 with the autopilot controller nodes; ``quad``: the x500 with ``quad_controller``), plus the
``analysis`` node recording every topic into a bag in a temporary directory (removed afterwards
unless ``--keep-bag``).  Each node is a separate process in its own ROS domain (unique
``ROS_DOMAIN_ID``, localhost discovery).

What is measured
----------------
* RSS of every node process (``VmRSS`` of ``/proc/<pid>/status``) every ``--sample-s`` seconds.
  The first ``--warmup-s`` seconds are start-up (imports, compiled kernels, DDS discovery, first
  allocations of buffers) and are not part of the comparison.  ``rss_start`` = median of the first
  three samples after warm-up, ``rss_end`` = median of the last three.
* The simulator's tick statistics from its ``/diagnostics`` ``simulator: timing`` status: ticks,
  missed ticks (a timer callback that came more than one period late, so two or more frames were
  integrated in one callback), overruns (a tick whose computation took longer than the period),
  state→command latency.
* The same tick count for a *reference sleeper*: a process that does nothing but wake at the same
  100 Hz deadlines, beside the nodes for the whole run (``SOAK reference_sleeper``).  What it
  misses is the machine's (a VM whose host stalls it, the other processes on its cores), not the
  simulator's.

Scheduling: normal by default; ``--realtime-priority N`` (``SOAK_PRIORITY=N make soak``) runs the
simulator and the controllers under SCHED_FIFO N, as a real-time bench on a shared machine would.

Thresholds (defaults; each a command-line option)
-------------------------------------------------
* memory flat: ``rss_end - rss_start <= --max-growth-mib`` (default 10 MiB) for every node.
  CPython's allocator keeps freed arenas and Fast DDS grows its history pools up to the QoS depth,
  so a few MiB of movement is normal; a leak of one message per tick (~1 kB) would grow ~170 MiB in
  30 min at 100 Hz.
* ticks: ``missed / (ticks + missed) <= --max-missed-fraction``, the fraction of frames that were
  not integrated on their own tick (default 0.001 = 0.1 %, i.e. at most 1.8 s worth of late frames
  in 30 min).

Output: one ``SOAK`` line per node and one for the ticks, then ``SOAK result=pass|fail``.  Exit
status 0 on pass, 1 when a threshold is exceeded, 2 when a node died or never reported, or the soak
was interrupted (SIGINT/SIGTERM: every node is stopped and the figures so far are printed).
"""

import argparse
import os
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

VENV_BIN = Path(sys.executable).parent
#: Default ROS domain of the soak: outside 1..100, the range test/conftest.py gives to test runs,
#: so a soak in the background never shares a domain with a test (a shared domain mixes two
#: simulators' topics).
SOAK_DOMAIN_ID = 101

#: Node suites: (executable, ROS arguments).  The simulator runs in real time at 100 Hz.
SUITES = {
    "b747": [
        (
            "simulator",
            ["-p", "vehicle:=b747_cruise", "-p", "mode:=realtime", "-p", "rate_hz:=100.0"],
        ),
        ("pitch_hold", []),
        ("roll_autopilot", []),
        ("yaw_damper", []),
    ],
    "quad": [
        ("simulator", ["-p", "vehicle:=x500", "-p", "mode:=realtime", "-p", "rate_hz:=100.0"]),
        ("quad_controller", ["-p", "vehicle:=x500"]),
    ],
}


def rss_kib(pid):
    """Resident set size of ``pid`` [KiB], or None when the process is gone."""
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except (FileNotFoundError, ProcessLookupError):
        return None
    return None


class TickMonitor:
    """Subscribes to ``/diagnostics`` and keeps the last ``simulator: timing`` values (rclpy, own
    thread)."""

    def __init__(self, env):
        for key in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE"):
            os.environ[key] = env[key]
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.qos import QoSProfile, ReliabilityPolicy

        self._rclpy = rclpy
        from rclpy.signals import SignalHandlerOptions

        self.context = rclpy.Context()
        # the soak's own SIGINT/SIGTERM handlers stop the run (rclpy's would only end this monitor)
        rclpy.init(context=self.context, signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node("soak_monitor", context=self.context)
        self.values = {}
        self.messages = 0
        self.events = []
        self.node.create_subscription(
            DiagnosticArray,
            "/diagnostics",
            self._on_diag,
            QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE),
        )
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._stop = False
        self._thread.start()

    def _spin(self):
        while not self._stop and self.context.ok():
            self.executor.spin_once(timeout_sec=0.1)

    def _on_diag(self, msg):
        for s in msg.status:
            if s.name == "simulator: timing":
                self.values = {kv.key: kv.value for kv in s.values}
                self.messages += 1
            elif s.name == "simulator: event":
                self.events.append(s.message)

    def close(self):
        self._stop = True
        self._thread.join(timeout=2.0)
        self.node.destroy_node()
        self._rclpy.try_shutdown(context=self.context)


def _env(domain):
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(domain)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    env["PYTHONUNBUFFERED"] = "1"
    env["PATH"] = f"{VENV_BIN}{os.pathsep}{env.get('PATH', '')}"
    env.pop("ROS_LOCALHOST_ONLY", None)
    return env


def _start(exe, ros_args, env, log_dir):
    path = shutil.which(exe, path=env["PATH"])
    if path is None:
        raise SystemExit(
            f"soak: executable {exe!r} not found on PATH (is the package installed in the venv?)"
        )
    log = open(log_dir / f"{exe}.log", "w")
    proc = subprocess.Popen(
        [path, "--ros-args", *ros_args],
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    return proc, log


def _stop(proc, timeout_s=10.0):
    """SIGINT, then SIGKILL after ``timeout_s``; returns the exit code."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=timeout_s)
    return proc.returncode


#: The machine's own share of missed ticks: a process that does nothing but wake at the simulator's
#: deadlines (100 Hz, absolute, as the real-time pacer) and counts them the simulator's way (a
#: wake-up that comes a whole period or more late misses every frame it skipped).  It runs beside
#: the nodes for the whole soak, under the same scheduling, so a VM that stalls all its processes
#: at once shows here too.
REFERENCE_SLEEPER = r"""
import json, os, signal, sys, time
period = 1.0 / float(sys.argv[1])
if int(sys.argv[2]) > 0:   # SCHED_FIFO as the nodes (--realtime-priority)
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(int(sys.argv[2])))
    except OSError as exc:   # the nodes warn and run normally too
        print(f"reference sleeper: SCHED_FIFO refused ({exc}), normal scheduling", file=sys.stderr)
stop = []
signal.signal(signal.SIGINT, lambda *a: stop.append(1))
signal.signal(signal.SIGTERM, lambda *a: stop.append(1))
start = time.monotonic()
done = ticks = missed = 0
late = []
while not stop:
    deadline = start + (done + 1) * period
    time.sleep(max(0.0, deadline - time.monotonic()))
    now = time.monotonic()
    due = int((now - start) / period + 1e-9)
    if due <= done:
        continue
    ticks += 1
    missed += due - done - 1
    late.append(now - deadline)
    done = due
late.sort()
p99 = late[int(0.99 * (len(late) - 1))] if late else 0.0
print(json.dumps({"ticks": ticks, "missed": missed, "late_p99_ms": p99 * 1e3,
                  "late_max_ms": (late[-1] if late else 0.0) * 1e3}), flush=True)
"""


def _stop_reference(proc):
    """Stop the reference sleeper; its figures (dict), or None when it printed none."""
    import json

    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
    try:
        out, _ = proc.communicate(timeout=10.0)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, _ = proc.communicate()
    try:
        return json.loads(out.strip().splitlines()[-1])
    except (ValueError, IndexError):
        return None


def _median3(values):
    return statistics.median(values) if values else float("nan")


def run(args):
    duration_s = args.minutes * 60.0
    warmup_s = min(args.warmup_s, 0.25 * duration_s)
    domain = args.domain if args.domain is not None else SOAK_DOMAIN_ID
    env = _env(domain)
    work = Path(tempfile.mkdtemp(prefix="flight_soak_"))
    suite = list(SUITES[args.suite])
    if not args.no_logger:
        suite.append(("analysis", ["-p", f"bag:={work / 'soak_bag'}"]))
    procs = []
    monitor = reference = None
    code = 0
    stop = threading.Event()
    interrupted = []

    def on_signal(signum, _frame):
        interrupted.append(signal.Signals(signum).name)
        stop.set()

    previous = {sig: signal.signal(sig, on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        for exe, ros_args in suite:
            if args.realtime_priority and exe != "analysis":
                ros_args = [*ros_args, "-p", f"realtime_priority:={args.realtime_priority}"]
            procs.append((exe, *_start(exe, ros_args, env, work)))
        reference = subprocess.Popen(
            [sys.executable, "-c", REFERENCE_SLEEPER, "100", str(args.realtime_priority)],
            stdout=subprocess.PIPE,
            text=True,
            start_new_session=True,
        )
        monitor = TickMonitor(env)
        samples = {exe: [] for exe, _, _ in procs}
        t0 = time.monotonic()
        next_report = t0 + 60.0
        died = []
        while time.monotonic() - t0 < duration_s and not stop.is_set():
            stop.wait(min(args.sample_s, max(0.0, duration_s - (time.monotonic() - t0))))
            elapsed = time.monotonic() - t0
            for exe, proc, _ in procs:
                if proc.poll() is not None:
                    died.append((exe, proc.returncode))
                    continue
                kib = rss_kib(proc.pid)
                if kib is not None and elapsed >= warmup_s:
                    samples[exe].append(kib)
            if died:
                break
            if time.monotonic() >= next_report:
                v = monitor.values
                print(
                    f"soak: {elapsed / 60:.1f} min, ticks {v.get('ticks', '?')}, missed "
                    f"{v.get('missed_ticks', '?')}",
                    flush=True,
                )
                next_report += 60.0
        timing = dict(monitor.values)
        reference_figures = _stop_reference(reference)
        reference = None
        if interrupted:
            print(
                f"SOAK interrupted by {interrupted[0]} after {(time.monotonic() - t0) / 60:.1f} "
                "min: figures so far"
            )
            code = 2
        for exe, proc, _ in procs:
            s = samples[exe]
            start, end = _median3(s[:3]) / 1024.0, _median3(s[-3:]) / 1024.0
            growth = end - start
            ok = growth <= args.max_growth_mib
            code = code or (0 if ok else 1)
            print(
                f"SOAK node={exe} pid={proc.pid} rss_start_mib={start:.1f} rss_end_mib={end:.1f} "
                f"growth_mib={growth:+.2f} samples={len(s)} limit_mib={args.max_growth_mib:g} "
                f"{'ok' if ok else 'FAIL'}"
            )
        for exe, rc in died:
            print(f"SOAK node={exe} DIED exit={rc} (log: {work / (exe + '.log')})")
            code = 2
        if not timing:
            print("SOAK ticks: no 'simulator: timing' diagnostics received")
            code = 2
        else:
            ticks = int(timing.get("ticks", 0))
            missed = int(timing.get("missed_ticks", 0))
            frames = (
                ticks + missed
            )  # every frame is integrated either on its own tick or late in a batch
            frac = missed / frames if frames else float("inf")
            ok = frac <= args.max_missed_fraction
            code = code or (0 if ok else 1)
            print(
                f"SOAK ticks={ticks} missed={missed} missed_fraction={frac:.2e} "
                f"limit={args.max_missed_fraction:g} overruns={timing.get('overruns', '?')} "
                f"latency_p99_ms={timing.get('latency_p99_ms', '?')} "
                f"latency_max_ms={timing.get('latency_max_ms', '?')} "
                f"compute_p99_ms={timing.get('compute_p99_ms', '?')} {'ok' if ok else 'FAIL'}"
            )
            if reference_figures:
                r = reference_figures
                rframes = r["ticks"] + r["missed"]
                print(
                    f"SOAK reference_sleeper ticks={r['ticks']} missed={r['missed']} "
                    f"missed_fraction={(r['missed'] / rframes if rframes else 0.0):.2e} "
                    f"late_p99_ms={r['late_p99_ms']:.3f} late_max_ms={r['late_max_ms']:.3f} "
                    "(a process that only wakes at the same 100 Hz deadlines: the machine's "
                    "share)"
                )
            expected = int(duration_s * 100)
            print(f"SOAK expected_ticks~{expected} (100 Hz x {duration_s:.0f} s)")
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        if reference is not None:
            _stop_reference(reference)
        if monitor is not None:
            monitor.close()
        for exe, proc, log in procs:
            rc = _stop(proc)
            log.close()
            if rc not in (0, -signal.SIGINT) and code == 0:
                print(f"SOAK node={exe} exit={rc} after SIGINT (log: {work / (exe + '.log')})")
                code = 2
        bag = work / "soak_bag"
        if bag.exists():
            size = sum(f.stat().st_size for f in bag.rglob("*") if f.is_file())
            print(f"SOAK bag={bag} bytes={size}")
        if args.keep_bag or code:
            print(f"soak: logs and bag kept in {work}")
        else:
            shutil.rmtree(work, ignore_errors=True)
    print(f"SOAK result={'pass' if code == 0 else 'fail'}")
    return code


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument(
        "--minutes", type=float, default=30.0, help="soak duration [min] (default 30)"
    )
    parser.add_argument("--suite", choices=sorted(SUITES), default="b747")
    parser.add_argument("--sample-s", type=float, default=10.0, help="RSS sampling period [s]")
    parser.add_argument(
        "--warmup-s",
        type=float,
        default=60.0,
        help="start-up time excluded from the RSS comparison [s] (at most a quarter of the run)",
    )
    parser.add_argument("--max-growth-mib", type=float, default=10.0)
    parser.add_argument("--max-missed-fraction", type=float, default=1e-3)
    parser.add_argument(
        "--no-logger", action="store_true", help="do not run the analysis (bag) node"
    )
    parser.add_argument("--keep-bag", action="store_true")
    parser.add_argument("--domain", type=int, help=f"ROS_DOMAIN_ID (default {SOAK_DOMAIN_ID})")
    parser.add_argument(
        "--realtime-priority",
        type=int,
        default=0,
        metavar="N",
        help="run the simulator and the controllers under SCHED_FIFO N (their realtime_priority "
        "parameter; needs root or CAP_SYS_NICE); default 0 = normal scheduling",
    )
    args = parser.parse_args(argv)
    if not (args.minutes > 0 and args.sample_s > 0):
        parser.error("--minutes and --sample-s must be > 0")
    if args.minutes * 60.0 < 3 * args.sample_s:
        args.sample_s = args.minutes * 60.0 / 6.0
    return run(args)


if __name__ == "__main__":
    sys.exit(main())
