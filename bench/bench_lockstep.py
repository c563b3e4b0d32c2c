"""Lockstep throughput: simulator + 3 fixed-wing controller processes, against the rclpy ping-pong
limit.

* ours: frames per second of wall time of ``simulator`` (b747_cruise, 100 Hz frames, lockstep) with
  ``pitch_hold``, ``roll_autopilot`` and ``yaw_damper`` as participants, each its own process,
  measured with the frame counter of the simulator's ``/diagnostics`` over a window after start-up.
* peer: the round-trip rate 1/RTT of two rclpy processes that bounce a sensor_msgs/JointState
  (``ping`` → ``pong`` → ``ping`` …, reliable, SingleThreadedExecutor): the ceiling of any protocol
  that needs one message each way per step.  Measured in the same run, on the same machine load.

* the protocol alone (context for the two figures above): the same fan-out with no work, one
  process publishing a JointState the size of ``aero/state`` to three echo processes that answer
  with a one-channel JointState, each waiting on a bare rclpy WaitSet as ``spin_fast`` does; the
  driver advances when all three answered.  This is the ceiling of any simulator + 3 controllers
  over rclpy on this machine.

* context: the ping-pong again with both of its processes on one CPU
  (``lockstep_ping_pong_one_core``): two processes per core, the density the lockstep run has with
  four processes on a two-core machine.

Prints ``BENCH lockstep_steps ours=<steps/s> peer=<round trips/s> ratio=<ours/peer> unit=steps/s``
(the issue's figure), ``BENCH lockstep_empty_protocol ours=<steps/s> peer=<round trips/s> ratio=…
unit=steps/s``, ``BENCH lockstep_steps_vs_empty_protocol ours=<steps/s> peer=<empty protocol
steps/s> ratio=… unit=steps/s`` and ``BENCH lockstep_ping_pong_one_core ours=<round trips/s, one
CPU> peer=<round trips/s> ratio=…``.  Options: ``--seconds`` (measurement window of each part,
default 8).
"""

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

from _procs import stop_processes

BIN = Path(sys.executable).parent

ECHO = r"""
import rclpy, sys
from rclpy.executors import ExternalShutdownException
from sensor_msgs.msg import JointState
rclpy.init()
n = rclpy.create_node('pong')
pub = n.create_publisher(JointState, 'pong', 10)
n.create_subscription(JointState, 'ping', pub.publish, 10)
try:
    rclpy.spin(n)
except (KeyboardInterrupt, ExternalShutdownException):
    pass
rclpy.try_shutdown()
"""


ECHO_WAITSET = r"""
import sys
import rclpy
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
rclpy.init()
n = rclpy.create_node('echo' + sys.argv[1])
qos = QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE)
pub = n.create_publisher(JointState, 'empty_answer', qos)
out = JointState(name=['elevator'], position=[0.0])
out.header.frame_id = 'echo' + sys.argv[1]
sub = n.create_subscription(JointState, 'empty_state', lambda m: None, qos)
ws = _rclpy.WaitSet(1, 0, 0, 0, 0, 0, n.context.handle)
try:
    with sub.handle:
        while rclpy.ok():
            ws.clear_entities()
            ws.add_subscription(sub.handle)
            ws.wait(100_000_000)
            if ws.get_ready_entities('subscription'):
                info = sub.handle.take_message(sub.msg_type, sub.raw)
                if info is not None:
                    out.header.stamp = info[0].header.stamp
                    pub.publish(out)
except BaseException:
    pass
rclpy.try_shutdown()
"""


def empty_protocol(env, seconds, participants=3):
    """Steps per second of the lockstep fan-out with no work (see the module docstring)."""
    import rclpy
    from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState

    from flight_ros.ros_convert import aero_state_names

    echos = [
        subprocess.Popen([sys.executable, "-c", ECHO_WAITSET, str(i)], env=env)
        for i in range(participants)
    ]
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(env["ROS_DOMAIN_ID"]))
    node = rclpy.create_node("empty_driver", context=ctx)
    qos = QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE)
    pub = node.create_publisher(JointState, "empty_state", qos)
    names = aero_state_names(["elevator", "aileron", "rudder", "throttle"])
    state = JointState(name=names, position=[0.0] * len(names))
    sub = node.create_subscription(JointState, "empty_answer", lambda m: None, qos)
    ws = _rclpy.WaitSet(1, 0, 0, 0, 0, 0, ctx.handle)
    try:
        t_end = time.monotonic() + 60.0
        while (
            pub.get_subscription_count() < participants or sub.get_publisher_count() < participants
        ) and time.monotonic() < t_end:
            time.sleep(0.05)
        time.sleep(0.5)
        frame, answered, steps = 0, 0, 0
        counting_from = None

        def send():
            state.header.stamp.sec = frame
            pub.publish(state)

        send()
        sent = t0 = time.monotonic()
        with sub.handle:
            while True:
                now = time.monotonic()
                if counting_from is None and now - t0 > 1.0:
                    counting_from, steps = now, 0
                if counting_from is not None and now - counting_from >= seconds:
                    return steps / (now - counting_from)
                ws.clear_entities()
                ws.add_subscription(sub.handle)
                ws.wait(10_000_000)
                while (info := sub.handle.take_message(sub.msg_type, sub.raw)) is not None:
                    answered += info[0].header.stamp.sec == frame
                if answered >= participants:
                    frame, answered, steps = frame + 1, 0, steps + 1
                    send()
                    sent = time.monotonic()
                elif time.monotonic() - sent > 0.25:  # a lost sample: offer the frame again
                    send()
                    sent = time.monotonic()
    finally:
        node.destroy_node()
        rclpy.shutdown(context=ctx)
        stop_processes(echos)


def ping_pong(env, seconds):
    """Round trips per second between this process and an echo process."""
    import rclpy
    from sensor_msgs.msg import JointState

    echo = subprocess.Popen([sys.executable, "-c", ECHO], env=env)
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(env["ROS_DOMAIN_ID"]))
    node = rclpy.create_node("ping", context=ctx)
    ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    pub = node.create_publisher(JointState, "ping", 10)
    msg = JointState(name=["elevator"], position=[0.0])
    count = [0]

    def on_pong(m):
        count[0] += 1
        pub.publish(msg)

    node.create_subscription(JointState, "pong", on_pong, 10)
    try:
        t_end = time.monotonic() + 60.0
        while (
            count[0] == 0 and time.monotonic() < t_end
        ):  # discovery: keep serving until the echo answers
            pub.publish(msg)
            ex.spin_once(timeout_sec=0.1)
        n0, t0 = count[0], time.monotonic()
        while time.monotonic() - t0 < seconds:
            ex.spin_once(timeout_sec=0.1)
        return (count[0] - n0) / (time.monotonic() - t0)
    finally:
        node.destroy_node()
        rclpy.shutdown(context=ctx)
        stop_processes([echo])


def lockstep(env, seconds):
    """Frames per second of simulator + pitch_hold + roll_autopilot + yaw_damper."""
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
                "lockstep_controllers:=[pitch_hold, roll_autopilot, yaw_damper]",
            ],
            env=env,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
    ]
    for exe in ("pitch_hold", "roll_autopilot", "yaw_damper"):
        procs.append(
            subprocess.Popen(
                [str(BIN / exe)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
            )
        )
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(env["ROS_DOMAIN_ID"]))
    node = rclpy.create_node("bench_frames", context=ctx)
    ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    # The frame counter comes from the simulator's /diagnostics (2 Hz), not from /clock: a probe
    # taking every /clock sample through an rclpy executor costs ~0.2 ms of CPU per frame on this
    # 2-core machine, which the four measured processes would have to share.
    last = [None]

    def on_diag(arr):
        for st in arr.status:
            if st.name == "simulator: lockstep":
                values = {kv.key: kv.value for kv in st.values}
                last[0] = (time.monotonic(), int(values["frame"]))

    node.create_subscription(DiagnosticArray, "/diagnostics", on_diag, 10)
    try:
        t_end = time.monotonic() + 120.0
        while (last[0] is None or last[0][1] < 100) and time.monotonic() < t_end:  # start-up
            ex.spin_once(timeout_sec=0.1)
        if last[0] is None:
            raise RuntimeError("the simulator never published its lockstep diagnostics")
        first = last[0]
        while last[0][0] - first[0] < seconds:
            ex.spin_once(timeout_sec=0.1)
        return (last[0][1] - first[1]) / (last[0][0] - first[0])
    finally:
        node.destroy_node()
        rclpy.shutdown(context=ctx)
        stop_processes(procs)


def ping_pong_one_core(seconds):
    """:func:`ping_pong` with both processes on one CPU: two processes per core, the density of the
    lockstep run (four processes on this machine's two cores), where the peer above has a core per
    process."""
    cpu = min(os.sched_getaffinity(0))
    out = subprocess.run(
        [sys.executable, __file__, "--ping-pong-only", "--seconds", str(seconds)],
        preexec_fn=lambda: os.sched_setaffinity(0, {cpu}),
        capture_output=True,
        text=True,
        timeout=seconds + 120,
    )
    if out.returncode != 0:
        raise RuntimeError(f"one-core ping-pong failed: {out.stderr[-2000:]}")
    return float(out.stdout.split()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=8.0)
    ap.add_argument("--ping-pong-only", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    env = dict(
        os.environ,
        ROS_DOMAIN_ID=str(150 + os.getpid() % 50),
        ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
    )
    os.environ.update(ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    if args.ping_pong_only:
        print(f"{ping_pong(env, args.seconds):.3f}")
        return 0
    peer = ping_pong(env, args.seconds)
    ours = lockstep(env, args.seconds)
    floor = empty_protocol(env, args.seconds)
    print(
        f"BENCH lockstep_steps ours={ours:.1f} peer={peer:.1f} ratio={ours / peer:.3f} "
        "unit=steps/s"
    )
    print(
        f"BENCH lockstep_empty_protocol ours={floor:.1f} peer={peer:.1f} ratio={floor / peer:.3f} "
        "unit=steps/s"
    )
    print(
        f"BENCH lockstep_steps_vs_empty_protocol ours={ours:.1f} peer={floor:.1f} "
        f"ratio={ours / floor:.3f} unit=steps/s"
    )
    if len(os.sched_getaffinity(0)) >= 2:
        dense = ping_pong_one_core(args.seconds)
        print(
            f"BENCH lockstep_ping_pong_one_core ours={dense:.1f} peer={peer:.1f} "
            f"ratio={dense / peer:.3f} "
            "unit=round_trips/s"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
