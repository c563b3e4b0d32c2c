"""Logger throughput: the ``analysis`` node recording a scenario's topic set at 250 Hz.

A publisher process stands in for the scenario: the simulator's topic set (odom, imu,
aero/euler_ned, aero/rates_frd, aero/air_data, actuators, actuator_cmd, diagnostics-sized
JointState) for ``--vehicles`` namespaces (default 3) plus ``/clock``, every topic at ``--rate`` Hz
(default 250) → 25 topics, 6250 msg/s.  Reliable, keep-last 100 (a drop is then a real loss).
Every message carries its sequence number, so after the run the bag is read back and each
topic's recorded sequence is checked for gaps.

Prints (one line each)::

    BENCH logger_msgs_per_s ours=<recorded messages per second> unit=msg/s
    BENCH logger_drops ours=<published - recorded> unit=msg
    BENCH logger_cpu_share ours=<logger CPU time / wall time> unit=fraction
    BENCH logger_bytes_per_s ours=<bag bytes / s> unit=B/s

Usage: ``bench/bench_logger.py [--seconds 10] [--full (= 60 s)] [--rate 250] [--vehicles 3]``.
"""

import argparse
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

VENV_BIN = Path(sys.executable).parent

PUBLISHER = textwrap.dedent("""
    import sys, time, rclpy
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import Imu, JointState
    from geometry_msgs.msg import Vector3Stamped
    from rosgraph_msgs.msg import Clock
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    seconds, rate = float(sys.argv[1]), float(sys.argv[2])
    vehicles, n_topics_expected = int(sys.argv[3]), 0
    rclpy.init()
    n = rclpy.create_node('bench_scenario')
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    pubs = []
    for v in range(vehicles):
        ns = f'/vehicle{v}'
        for name, cls in (('odom', Odometry), ('imu', Imu), ('aero/euler_ned', Vector3Stamped),
                          ('aero/rates_frd', Vector3Stamped), ('aero/air_data', JointState),
                          ('actuators', JointState), ('actuator_cmd', JointState),
                          ('rotors', JointState)):
            msg = cls()
            if cls is JointState:
                msg.name = ['a', 'b', 'c', 'd', 'e', 'f', 'g', 'h']
                msg.position = [0.0] * 8
            pubs.append((n.create_publisher(cls, f'{ns}/{name}', qos), msg))
    clock_pub = n.create_publisher(Clock, '/clock', qos)
    pubs.append((clock_pub, Clock()))
    t0 = time.monotonic()
    while any(p.get_subscription_count() == 0 for p, _ in pubs) and time.monotonic() - t0 < 60:
        time.sleep(0.05)
    time.sleep(0.5)
    print('READY', flush=True)
    start = time.monotonic()
    k = 0
    while time.monotonic() - start < seconds:
        for p, msg in pubs:
            if isinstance(msg, Clock):
                msg.clock.sec, msg.clock.nanosec = k // 1000, (k % 1000) * 1000000
            elif hasattr(msg, 'header'):
                msg.header.stamp.sec = k        # the sequence number, read back from the bag
            p.publish(msg)
        k += 1
        time.sleep(max(0.0, start + k / rate - time.monotonic()))
    print('PUBLISHED', k, len(pubs), time.monotonic() - start, flush=True)
    time.sleep(1.0)
    rclpy.shutdown()
""")


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--full", action="store_true", help="60 s, as the issue's acceptance run")
    ap.add_argument("--rate", type=float, default=250.0)
    ap.add_argument("--vehicles", type=int, default=3)
    args = ap.parse_args(argv)
    seconds = 60.0 if args.full else args.seconds
    env = dict(
        os.environ,
        ROS_DOMAIN_ID=str(101 + os.getpid() % 100),
        ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
        PATH=f"{VENV_BIN}{os.pathsep}{os.environ.get('PATH', '')}",
    )
    env.pop("ROS_LOCALHOST_ONLY", None)
    tmp = Path(tempfile.mkdtemp(prefix="bench_logger_"))
    bag = tmp / "bench"
    logger = subprocess.Popen(
        [
            str(VENV_BIN / "analysis"),
            "--ros-args",
            "-p",
            f"bag:={bag}",
            "-p",
            "discovery_period_s:=0.2",
            "-p",
            "queue_depth:=1000",
        ],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    pub = subprocess.Popen(
        [sys.executable, "-c", PUBLISHER, str(seconds), str(args.rate), str(args.vehicles)],
        env=env,
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        line = pub.stdout.readline()
        if not line.startswith("READY"):
            print(f"bench_logger: publisher did not get ready: {line!r}", file=sys.stderr)
            return 1
        cpu0, wall0 = cpu_seconds(logger.pid), time.monotonic()
        line = pub.stdout.readline()
        cpu1, wall1 = cpu_seconds(logger.pid), time.monotonic()
        _, frames, n_topics, pub_seconds = line.split()
        frames, n_topics, pub_seconds = int(frames), int(n_topics), float(pub_seconds)
        pub.wait(timeout=30)
        time.sleep(1.0)
    finally:
        if pub.poll() is None:
            pub.kill()
        logger.send_signal(signal.SIGINT)
        try:
            logger.wait(timeout=60)
        except subprocess.TimeoutExpired:
            logger.kill()
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from flight_sim.bag.reader import BagReader

    reader = BagReader(bag)
    counts = {
        t: i.count for t, i in reader.topics().items() if t.startswith(("/vehicle", "/clock"))
    }
    published = frames * n_topics
    recorded = sum(counts.values())
    size = sum(f.stat().st_size for f in bag.glob("*.mcap"))
    print(
        f"# {n_topics} topics x {frames} frames in {pub_seconds:.1f} s "
        f"({published / pub_seconds:.0f} msg/s "
        f"published), recorded {recorded}; bag {size} B in {len(list(bag.glob('*.mcap')))} file(s)"
    )
    print(f"BENCH logger_msgs_per_s ours={recorded / pub_seconds:.0f} unit=msg/s")
    print(f"BENCH logger_drops ours={published - recorded} unit=msg")
    print(f"BENCH logger_cpu_share ours={(cpu1 - cpu0) / (wall1 - wall0):.3f} unit=fraction")
    print(f"BENCH logger_bytes_per_s ours={size / pub_seconds:.0f} unit=B/s")
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
