"""Real-time mode at 250 Hz: state→command latency p50/p99 and missed ticks.

``simulator`` (b747_cruise, ``mode:=realtime``, ``rate_hz:=250``) with ``pitch_hold``,
``roll_autopilot`` and ``yaw_damper`` at 250 Hz, each its own process.  The simulator measures the
latency from publishing the state of frame t_k to receiving a command stamped t_k (steady clock,
per command) and counts ticks that started after the next one was due (missed ticks); both are read
from its ``/diagnostics`` ``simulator: timing`` status at the end of the window (statistics cleared
by ``~/reset`` when the window starts, so start-up is not counted).

Prints ``BENCH realtime_latency_p50 …``, ``BENCH realtime_latency_p99 …`` (unit ms; goal p99 ≤ 2
ms) and ``BENCH realtime_missed_ticks …`` (unit %, goal ≤ 0.1 %) with normal scheduling, then the
same three with ``_fifo`` appended for a second run with every node under SCHED_FIFO 10
(``realtime_priority:=10``; skipped with a note where the OS refuses it).  ``--seconds`` sets each
window (default 20 s to keep ``make bench`` short; ``--full`` = the issue's 60 s).
"""

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

from _procs import stop_processes

from flight_ros.ros_convert import realtime_priority_allowed

BIN = Path(sys.executable).parent
#: The goals of issue 17 (docs/topics.md, "Real-time mode").
GOAL_P99_MS = 2.0
GOAL_MISSED_PCT = 0.1


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=20.0)
    ap.add_argument("--full", action="store_true", help="60 s window (the issue's figure)")
    args = ap.parse_args(argv)
    seconds = 60.0 if args.full else args.seconds
    measure(seconds, 0, "")
    if realtime_priority_allowed(10):
        measure(seconds, 10, "_fifo")
    else:
        print("# SCHED_FIFO refused by the OS (needs root or CAP_SYS_NICE): no _fifo figures")
    return 0


def measure(seconds, priority, suffix):
    """One window; prints the three BENCH lines with ``suffix`` appended to their names."""
    domain = 200 + (os.getpid() + priority) % 30
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    os.environ.update(ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray

    procs = [
        subprocess.Popen(
            [
                str(BIN / "simulator"),
                "--ros-args",
                "-p",
                "vehicle:=b747_cruise",
                "-p",
                "mode:=realtime",
                "-p",
                "rate_hz:=250.0",
                "-p",
                f"realtime_priority:={priority}",
            ],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    ]
    for exe in ("pitch_hold", "roll_autopilot", "yaw_damper"):
        procs.append(
            subprocess.Popen(
                [
                    str(BIN / exe),
                    "--ros-args",
                    "-p",
                    "rate_hz:=250.0",
                    "-p",
                    f"realtime_priority:={priority}",
                ],
                env=env,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
        )
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=domain)
    node = rclpy.create_node("bench_realtime", context=ctx)
    ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    timing = {}

    def on_diag(arr):
        for st in arr.status:
            if st.name == "simulator: timing":
                timing.clear()
                timing.update({kv.key: kv.value for kv in st.values})

    node.create_subscription(DiagnosticArray, "/diagnostics", on_diag, 10)
    try:
        t_end = time.monotonic() + 120.0  # start-up: wait until every controller answers
        while int(timing.get("latency_count", "0")) < 3 * 250 and time.monotonic() < t_end:
            ex.spin_once(timeout_sec=0.1)
        # start the statistics with the window: ~/reset (back to trim, counters cleared)
        from std_srvs.srv import Trigger

        client = node.create_client(Trigger, "/simulator/reset")
        client.wait_for_service(timeout_sec=30.0)
        future = client.call_async(Trigger.Request())
        while not future.done():
            ex.spin_once(timeout_sec=0.1)
        timing.clear()
        t0 = time.monotonic()
        while time.monotonic() - t0 < seconds:
            ex.spin_once(timeout_sec=0.1)
        if not timing:
            raise RuntimeError("no simulator: timing diagnostics received")
        ticks, missed = int(timing["ticks"]), int(timing["missed_ticks"])
        print(
            f"BENCH realtime_latency_p50{suffix} ours={float(timing['latency_p50_ms']):.3f} "
            "unit=ms"
        )
        print(
            f"BENCH realtime_latency_p99{suffix} ours={float(timing['latency_p99_ms']):.3f} "
            "unit=ms"
        )
        print(
            f"BENCH realtime_missed_ticks{suffix} "
            f"ours={100.0 * missed / max(1, ticks + missed):.3f} unit=%"
        )
        p99 = float(timing["latency_p99_ms"])
        missed_pct = 100.0 * missed / max(1, ticks + missed)
        met = p99 <= GOAL_P99_MS and missed_pct <= GOAL_MISSED_PCT
        print(
            f"# goal p99 <= {GOAL_P99_MS:g} ms and <= {GOAL_MISSED_PCT:g} % missed ticks: "
            + ("met" if met else "NOT met")
            + ("" if met or priority else " (on a loaded machine it takes realtime_priority:=10)")
        )
        print(
            f"# SCHED_FIFO {priority or 'off'}, window {seconds:g} s, ticks {ticks}, missed "
            f"{missed}, commands {timing['latency_count']}, "
            f"max latency {timing['latency_max_ms']} ms, compute p99 {timing['compute_p99_ms']} ms"
        )
    finally:
        node.destroy_node()
        rclpy.shutdown(context=ctx)
        stop_processes(procs)


if __name__ == "__main__":
    sys.exit(main())
