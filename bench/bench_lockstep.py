"""Lockstep throughput: simulator + 3 fixed-wing controller processes, against the rclpy ping-pong limit.

* ours: frames per second of wall time of ``simulator`` (b747_cruise, 100 Hz frames, lockstep) with
  ``pitch_hold``, ``roll_autopilot`` and ``yaw_damper`` as participants, each its own process, measured
  on ``/clock`` over a window after start-up.
* peer: the round-trip rate 1/RTT of two rclpy processes that bounce a sensor_msgs/JointState
  (``ping`` → ``pong`` → ``ping`` …, reliable, SingleThreadedExecutor): the ceiling of any protocol that
  needs one message each way per step.  Measured in the same run, on the same machine load.

Prints ``BENCH lockstep_steps ours=<steps/s> peer=<round trips/s> ratio=<ours/peer> unit=steps/s``.
Options: ``--seconds`` (measurement window of each part, default 8).
"""
import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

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
        while count[0] == 0 and time.monotonic() < t_end:   # discovery: keep serving until the echo answers
            pub.publish(msg)
            ex.spin_once(timeout_sec=0.1)
        n0, t0 = count[0], time.monotonic()
        while time.monotonic() - t0 < seconds:
            ex.spin_once(timeout_sec=0.1)
        return (count[0] - n0) / (time.monotonic() - t0)
    finally:
        node.destroy_node()
        rclpy.shutdown(context=ctx)
        echo.send_signal(2)
        echo.wait(timeout=30)


def lockstep(env, seconds):
    """Frames per second of simulator + pitch_hold + roll_autopilot + yaw_damper."""
    import rclpy
    from rosgraph_msgs.msg import Clock
    procs = [subprocess.Popen([str(BIN / "simulator"), "--ros-args", "-p", "vehicle:=b747_cruise",
                               "-p", "lockstep_controllers:=[pitch_hold, roll_autopilot, yaw_damper]"],
                              env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    for exe in ("pitch_hold", "roll_autopilot", "yaw_damper"):
        procs.append(subprocess.Popen([str(BIN / exe)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(env["ROS_DOMAIN_ID"]))
    node = rclpy.create_node("bench_clock", context=ctx)
    ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    last = [None]
    node.create_subscription(Clock, "/clock", lambda m: last.__setitem__(0, m.clock.sec + m.clock.nanosec * 1e-9), 10)
    try:
        t_end = time.monotonic() + 120.0
        while (last[0] is None or last[0] < 1.0) and time.monotonic() < t_end:   # start-up and first second
            ex.spin_once(timeout_sec=0.1)
        if last[0] is None:
            raise RuntimeError("the simulator never published /clock")
        s0, t0 = last[0], time.monotonic()
        while time.monotonic() - t0 < seconds:
            ex.spin_once(timeout_sec=0.1)
        return (last[0] - s0) / 0.01 / (time.monotonic() - t0)
    finally:
        node.destroy_node()
        rclpy.shutdown(context=ctx)
        for p in procs:
            p.send_signal(2)
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                print(f"# {p.args[0]} did not stop within 30 s of SIGINT; killed", file=sys.stderr)
                p.kill()
                p.wait()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=8.0)
    args = ap.parse_args(argv)
    env = dict(os.environ, ROS_DOMAIN_ID=str(150 + os.getpid() % 50), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    os.environ.update(ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    peer = ping_pong(env, args.seconds)
    ours = lockstep(env, args.seconds)
    print(f"BENCH lockstep_steps ours={ours:.1f} peer={peer:.1f} ratio={ours / peer:.3f} unit=steps/s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
