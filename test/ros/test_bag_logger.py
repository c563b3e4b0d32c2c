"""The ``analysis`` node as a logger, with publisher subprocesses (ROS over localhost DDS).

Read-back references: ``rosbags`` 0.11.9 (rosbag2 directory reader, Jazzy type store) and the
``mcap`` 1.6.0 reader with ``mcap_ros2``'s decoder (decodes from the schema stored in the bag).
Each test waits on events (files reporting messages, process exit) with explicit timeouts and
checks exit codes.
"""

import os
import signal
import subprocess
import sys
import textwrap
import time

import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader as RosbagsReader
from rosbags.typesys import Stores, get_typestore

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)

# Publishes /chatter (String "i wall_ns", reliable) and /state (Odometry, best effort, x = i) at
# RATE Hz, COUNT times (0 = until killed); prints READY when /chatter (and /state if the third
# argument is 1) has a subscriber.
PUBLISHER = textwrap.dedent("""
    import sys, time, rclpy
    from std_msgs.msg import String
    from nav_msgs.msg import Odometry
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    count, rate = int(sys.argv[1]), float(sys.argv[2])
    rclpy.init()
    n = rclpy.create_node('test_publisher')
    p1 = n.create_publisher(String, '/chatter', 10)
    p2 = n.create_publisher(
        Odometry, '/state', QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT))
    t0 = time.monotonic()
    need_state = sys.argv[3] == '1'
    while (p1.get_subscription_count() == 0 or (need_state and p2.get_subscription_count() == 0)) \
            and time.monotonic() - t0 < 30:
        time.sleep(0.05)
    print('READY', flush=True)
    time.sleep(0.3)
    i = 0
    start = time.monotonic()
    while count == 0 or i < count:
        p1.publish(String(data=f'{i} {time.time_ns()}'))
        o = Odometry(); o.pose.pose.position.x = float(i); p2.publish(o)
        i += 1
        time.sleep(max(0.0, start + i / rate - time.monotonic()))
    print('DONE', i, flush=True)
    time.sleep(0.5)
    n.destroy_node(); rclpy.shutdown()
""")


def start_logger(env, bag, *params):
    cmd = ["analysis", "--ros-args", "-p", f"bag:={bag}", "-p", "discovery_period_s:=0.2"]
    for p in params:
        cmd += ["-p", p]
    return subprocess.Popen(
        cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True
    )


def start_publisher(env, count, rate, need_state=True):
    return subprocess.Popen(
        [sys.executable, "-c", PUBLISHER, str(count), str(rate), "1" if need_state else "0"],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def wait_line(proc, word, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        line = proc.stdout.readline()
        if not line:
            if proc.poll() is not None:
                break
            continue
        if line.startswith(word):
            return line
    raise AssertionError(f"no {word!r} from {proc.args[:3]} within {timeout} s")


def metadata_count(bag):
    try:
        return yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"][
            "message_count"
        ]
    except (OSError, TypeError, KeyError, yaml.YAMLError):
        return 0


def stop(proc, sig=signal.SIGINT, timeout=20):
    if proc.poll() is None:
        proc.send_signal(sig)
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        out, _ = proc.communicate()
        raise AssertionError(
            f"{proc.args[:3]} did not exit within {timeout} s after {sig}"
        ) from None
    return proc.returncode, out


def read_all(bag):
    with RosbagsReader(bag) as r:
        rb = [
            (c.topic, t, TYPESTORE.deserialize_cdr(raw, c.msgtype)) for c, t, raw in r.messages()
        ]
    mc = []
    for f in sorted(bag.glob("*.mcap")):
        with open(f, "rb") as fh:
            rd = make_reader(fh, decoder_factories=[DecoderFactory()])
            mc += [
                (ch.topic, m.log_time, dec)
                for _, ch, m, dec in rd.iter_decoded_messages(log_time_order=False)
            ]
    return rb, mc


def test_records_all_topics_and_closes_on_sigterm(ros_env, tmp_path):
    bag = tmp_path / "rec"
    logger = start_logger(ros_env, bag)
    pub = start_publisher(ros_env, 100, 100.0)
    try:
        wait_line(pub, "READY", 30)
        wait_line(pub, "DONE", 30)
        assert pub.wait(timeout=20) == 0
        deadline = time.monotonic() + 10
        while metadata_count(bag) < 200 and time.monotonic() < deadline:
            time.sleep(0.1)
    finally:
        if pub.poll() is None:
            pub.kill()
        rc, out = stop(logger, signal.SIGTERM)
    assert rc == 0, out
    rb, mc = read_all(bag)
    for msgs in (rb, mc):
        chatter = [m.data.split()[0] for t, _, m in msgs if t == "/chatter"]
        state = [m.pose.pose.position.x for t, _, m in msgs if t == "/state"]
        assert chatter == [str(i) for i in range(100)]
        assert state == [float(i) for i in range(100)]
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    topics = {t["topic_metadata"]["name"]: t for t in meta["topics_with_message_count"]}
    assert (
        topics["/state"]["topic_metadata"]["offered_qos_profiles"][0]["reliability"]
        == "best_effort"
    )
    assert (
        topics["/chatter"]["topic_metadata"]["offered_qos_profiles"][0]["reliability"]
        == "reliable"
    )
    assert (
        topics["/chatter"]["topic_metadata"]["type_description_hash"]
        == "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18"
    )
    # the clean close writes the rosbag2 metadata record (a killed logger's files have none)
    with open(bag / "rec_0.mcap", "rb") as fh:
        assert [m.name for m in make_reader(fh).iter_metadata()] == ["rosbag2"]


def test_kill_9_leaves_bag_readable_up_to_last_flush(ros_env, tmp_path):
    bag = tmp_path / "killed"
    logger = start_logger(ros_env, bag, "flush_period_s:=0.5", "topics:=['/chatter']")
    pub = start_publisher(ros_env, 0, 100.0, need_state=False)
    try:
        wait_line(pub, "READY", 30)
        deadline = time.monotonic() + 30
        while metadata_count(bag) < 150 and time.monotonic() < deadline:
            time.sleep(0.05)
        assert metadata_count(bag) >= 150
        t_kill_ns = time.time_ns()
        os.kill(logger.pid, signal.SIGKILL)
        assert logger.wait(timeout=10) == -signal.SIGKILL
    finally:
        if logger.poll() is None:
            logger.kill()
            logger.wait()
        pub.kill()
        pub.communicate()
    rb, mc = read_all(bag)
    assert {t for t, _, _ in rb} == {"/chatter"}  # topic selection honoured
    for msgs in (rb, mc):
        idx = [int(m.data.split()[0]) for _, _, m in msgs]
        assert len(idx) >= 150
        assert idx == list(range(idx[0], idx[0] + len(idx)))  # no gaps, every message decoded
        last_sent_ns = int(msgs[-1][2].data.split()[1])
        # flush period 0.5 s: the bag lost at most ~1 s before the kill (0.5 s + delivery and
        # scheduling delay); 1.5 s bound because the CI machine (2 cores) runs the suite in
        # parallel with other process-heavy tests (load average 10+ observed)
        assert t_kill_ns - last_sent_ns < 1.5e9


def test_unwritable_bag_directory_is_a_clear_error(ros_env, tmp_path):
    (tmp_path / "afile").write_text("not a directory")
    logger = start_logger(ros_env, tmp_path / "afile" / "bag")
    rc, out = (
        stop(logger, signal.SIGINT, timeout=30)
        if logger.poll() is not None
        else (logger.wait(timeout=30), logger.stdout.read())
    )
    assert rc == 1
    assert "afile/bag" in out and "cannot create bag directory" in out


LATCHED_THEN_CLOCK = textwrap.dedent("""
    import time, rclpy
    from std_msgs.msg import String
    from rosgraph_msgs.msg import Clock
    from rclpy.qos import QoSProfile, DurabilityPolicy
    rclpy.init()
    n = rclpy.create_node('latched_publisher')
    latched = n.create_publisher(
        String, '/config', QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
    latched.publish(String(data='latched before any clock'))
    clock = n.create_publisher(Clock, '/clock', 10)
    t0 = time.monotonic()
    while latched.get_subscription_count() == 0 and time.monotonic() - t0 < 30:
        time.sleep(0.05)
    time.sleep(1.0)
    for k in range(20):
        c = Clock(); c.clock.sec = 42; c.clock.nanosec = k * 1000
        clock.publish(c)
        time.sleep(0.05)
    print('DONE', flush=True)
    time.sleep(0.5)
    rclpy.shutdown()
""")


def test_message_before_first_clock_gets_first_sim_time(ros_env, tmp_path):
    """With use_sim_time a latched message delivered before any /clock is stamped with the first
    clock value (42 s here), not 0, so replay timing of the bag stays sane."""
    bag = tmp_path / "latched"
    logger = start_logger(ros_env, bag, "use_sim_time:=true")
    pub = subprocess.Popen(
        [sys.executable, "-c", LATCHED_THEN_CLOCK],
        env=ros_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        wait_line(pub, "DONE", 40)
        assert pub.wait(timeout=20) == 0
    finally:
        if pub.poll() is None:
            pub.kill()
        rc, out = stop(logger)
    assert rc == 0, out
    from flight_sim.bag.reader import BagReader

    msgs = list(BagReader(bag).messages(["/config"]))
    assert len(msgs) == 1 and msgs[0].log_time_ns == 42_000_000_000
