# Size (~560 lines): one bag-writing and replay harness shared by every replay case; split, each
# file would copy it.
"""``replay``: record → replay → record, filters/offset/remap, damaged bags, compare mode, bad
input.

The second recording runs with ``use_sim_time``, so its log times come from the ``/clock`` the
replay publishes from the bag: the issue's acceptance is identical payloads and log times within
1 ms at the 99th percentile.  Bags for the damaged-bag and compare tests are written with the
core writer and CDR-serialized by the independent ``rosbags`` library.
"""

import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from rosbags.typesys import Stores, get_typestore

from flight_sim.bag.compare import compare_commands, flatten
from flight_sim.bag.reader import BagReader
from flight_sim.bag.schema import QosProfile
from flight_sim.bag.writer import BagWriter, WriterOptions
from test_bag_logger import metadata_count, start_logger, start_publisher, stop, wait_line

TS = get_typestore(Stores.ROS2_JAZZY)
T = TS.types


def odometry(i, t_ns):
    sec, nsec = divmod(t_ns, 1_000_000_000)
    return bytes(
        TS.serialize_cdr(
            T["nav_msgs/msg/Odometry"](
                header=T["std_msgs/msg/Header"](
                    stamp=T["builtin_interfaces/msg/Time"](sec=sec, nanosec=nsec), frame_id="odom"
                ),
                child_frame_id="base_link",
                pose=T["geometry_msgs/msg/PoseWithCovariance"](
                    pose=T["geometry_msgs/msg/Pose"](
                        position=T["geometry_msgs/msg/Point"](x=float(i), y=0.0, z=0.0),
                        orientation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
                    ),
                    covariance=np.zeros(36),
                ),
                twist=T["geometry_msgs/msg/TwistWithCovariance"](
                    twist=T["geometry_msgs/msg/Twist"](
                        linear=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                        angular=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                    ),
                    covariance=np.zeros(36),
                ),
            ),
            "nav_msgs/msg/Odometry",
        )
    )


def command(x, t_ns):
    sec, nsec = divmod(t_ns, 1_000_000_000)
    return bytes(
        TS.serialize_cdr(
            T["geometry_msgs/msg/Vector3Stamped"](
                header=T["std_msgs/msg/Header"](
                    stamp=T["builtin_interfaces/msg/Time"](sec=sec, nanosec=nsec), frame_id=""
                ),
                vector=T["geometry_msgs/msg/Vector3"](x=x, y=0.0, z=1.0),
            ),
            "geometry_msgs/msg/Vector3Stamped",
        )
    )


def run_replay(env, *args, timeout=60):
    p = subprocess.run(
        ["replay", *map(str, args)], env=env, capture_output=True, text=True, timeout=timeout
    )
    return p.returncode, p.stdout, p.stderr


def test_compare_commands_pairs_by_stamp():
    rec = [(1, {"x": 1.0}), (2, {"x": 2.0}), (3, {"x": 3.0})]
    live = [(2, {"x": 2.5}), (3, {"x": 3.0}), (4, {"x": 9.0})]
    r = compare_commands(rec, live)
    assert (r.paired, r.only_recorded, r.only_live) == (2, 1, 1)
    assert r.fields["x"].max_abs == pytest.approx(0.5) and r.fields["x"].rms == pytest.approx(
        0.5 / np.sqrt(2)
    )
    assert not r.within(0.1) and r.within(0.5)
    assert flatten({"header": {"stamp": 1}, "vector": {"x": 1, "y": [2, 3]}, "name": "n"}) == {
        "vector.x": 1.0,
        "vector.y[0]": 2.0,
        "vector.y[1]": 3.0,
    }
    assert not compare_commands([], []).within(1.0)  # nothing compared is not a pass


def test_record_replay_record_identical(ros_env, tmp_path):
    first, second = tmp_path / "first", tmp_path / "second"
    logger = start_logger(ros_env, first)
    pub = start_publisher(ros_env, 300, 250.0)
    try:
        wait_line(pub, "READY", 30)
        wait_line(pub, "DONE", 30)
        assert pub.wait(timeout=20) == 0
        deadline = time.monotonic() + 10
        while metadata_count(first) < 600 and time.monotonic() < deadline:
            time.sleep(0.1)
    finally:
        if pub.poll() is None:
            pub.kill()
        rc, out = stop(logger)
    assert rc == 0, out
    logger2 = start_logger(ros_env, second, "use_sim_time:=true")
    try:
        rc, out, err = run_replay(ros_env, first, "--wait-for-subscribers", "20")
        assert rc == 0, err
        deadline = time.monotonic() + 10
        while metadata_count(second) < 600 and time.monotonic() < deadline:
            time.sleep(0.1)
    finally:
        rc2, out2 = stop(logger2)
    assert rc2 == 0, out2
    a, b = BagReader(first), BagReader(second)
    assert set(b.topics()) == {"/chatter", "/state", "/clock"}
    for topic in ("/chatter", "/state"):
        ma, mb = list(a.messages([topic])), list(b.messages([topic]))
        assert len(ma) == len(mb) == 300
        assert all(x.data == y.data for x, y in zip(ma, mb, strict=True))
        dt = np.abs([y.log_time_ns - x.log_time_ns for x, y in zip(ma, mb, strict=True)])
        assert np.percentile(dt, 99) < 1e6, (
            f"{topic}: p99 timing error {np.percentile(dt, 99) / 1e6:.3f} ms"
        )


def write_state_bag(path, n=200, gain=2.0, with_commands=True, options=None):
    w = BagWriter(path, options)
    w.add_topic("/state", "nav_msgs/msg/Odometry", [QosProfile()])
    if with_commands:
        w.add_topic("/cmd", "geometry_msgs/msg/Vector3Stamped", [QosProfile()])
    t0 = 5_000_000_000
    for i in range(n):
        t = t0 + i * 10_000_000  # 100 Hz
        w.write("/state", odometry(i, t), t)
        if with_commands:
            w.write("/cmd", command(gain * i, t), t + 2_000_000)
    w.close()
    return t0


# A stand-in controller: cmd.x = GAIN * state.x, stamped with the state's stamp.
CONTROLLER = textwrap.dedent("""
    import sys, rclpy
    from rclpy.executors import ExternalShutdownException
    from nav_msgs.msg import Odometry
    from geometry_msgs.msg import Vector3Stamped
    gain = float(sys.argv[1])
    rclpy.init()
    n = rclpy.create_node('test_controller')
    pub = n.create_publisher(Vector3Stamped, '/cmd', 10)
    def on_state(m):
        c = Vector3Stamped(); c.header.stamp = m.header.stamp
        c.vector.x = gain * m.pose.pose.position.x; c.vector.z = 1.0
        pub.publish(c)
    n.create_subscription(Odometry, '/state', on_state, 10)
    print('READY', flush=True)
    try:
        rclpy.spin(n)
    except (KeyboardInterrupt, ExternalShutdownException):
        print('STOPPING', flush=True)  # interrupted by the test: shut down below
    rclpy.try_shutdown()
""")


@pytest.mark.parametrize("gain,expect_rc", [(2.0, 0), (2.5, 4)])
def test_compare_mode_reports_command_differences(ros_env, tmp_path, gain, expect_rc):
    bag = tmp_path / "cmp"
    write_state_bag(bag, n=100, gain=2.0)
    ctrl = subprocess.Popen(
        [sys.executable, "-c", CONTROLLER, str(gain)],
        env=ros_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        wait_line(ctrl, "READY", 30)
        report = tmp_path / "report.json"
        rc, out, err = run_replay(
            ros_env,
            bag,
            "--compare-command",
            "/cmd",
            "--tolerance",
            "1e-9",
            "--wait-for-subscribers",
            "20",
            "--report",
            report,
        )
    finally:
        rcc, _ = stop(ctrl)
    assert rcc == 0
    assert rc == expect_rc, err
    import json

    doc = json.loads(report.read_text())
    assert doc == json.loads(out)
    assert (
        doc["paired"] >= 95 and doc["only_live"] == 0
    )  # reliable localhost: ~all states answered
    # recorded x = 2 i; live x = gain i; i <= 99 -> largest difference (gain - 2) * 99 on a full
    # pairing
    assert doc["fields"]["vector.x"]["max_abs"] == pytest.approx(
        abs(gain - 2.0) * 99, abs=abs(gain - 2.0) * 5
    )
    assert doc["fields"]["vector.z"]["max_abs"] == 0.0
    assert doc["within_tolerance"] is (expect_rc == 0)


def test_filter_offset_remap_and_damaged_bag(ros_env, tmp_path):
    bag = tmp_path / "dmg"
    t0 = write_state_bag(bag, n=300, options=WriterOptions(chunk_size_bytes=4096))
    f = bag / "dmg_0.mcap"
    os.truncate(f, int(f.stat().st_size * 0.6))
    readable = [m for m in BagReader(bag).messages(["/state"])]
    assert 0 < len(readable) < 300
    out_bag = tmp_path / "out"
    logger = start_logger(ros_env, out_bag, "use_sim_time:=true", "topics:=['/replayed']")
    try:
        rc, out, err = run_replay(
            ros_env,
            bag,
            "--topics",
            "/state",
            "--remap",
            "/state=/replayed",
            "--start-offset",
            "0.5",
            "--rate",
            "4",
            "--wait-for-subscribers",
            "20",
        )
        expected = [m for m in readable if m.log_time_ns >= t0 + 500_000_000]
        deadline = time.monotonic() + 10
        while metadata_count(out_bag) < len(expected) and time.monotonic() < deadline:
            time.sleep(0.1)
    finally:
        rc_log, log_out = stop(logger)
    assert rc == 3, err
    assert "damaged bag" in err and "dmg_0.mcap" in err and "truncated" in err
    got = list(BagReader(out_bag).messages())
    assert {m.topic for m in got} == {"/replayed"}
    assert [m.data for m in got] == [m.data for m in expected]
    assert [m.log_time_ns for m in got] == [m.log_time_ns for m in expected]  # /clock from the bag


def test_bad_arguments(ros_env, tmp_path):
    rc, _, err = run_replay(ros_env, tmp_path / "nope")
    assert rc == 2 and "no such bag" in err
    write_state_bag(tmp_path / "ok", n=5, with_commands=False)
    rc, _, err = run_replay(ros_env, tmp_path / "ok", "--rate", "0")
    assert rc == 2 and "--rate must be > 0" in err
    rc, _, err = run_replay(ros_env, tmp_path / "ok", "--topics", "/missing")
    assert rc == 2 and "/missing" in err and "/state" in err


def test_loop_until_sigint_and_no_clock(ros_env, tmp_path):
    bag = tmp_path / "short"
    write_state_bag(bag, n=5, with_commands=False)  # 40 ms of bag time
    out_bag = tmp_path / "looped"
    logger = start_logger(ros_env, out_bag, "topics:=['/state', '/clock']")
    rp = None
    try:
        rp = subprocess.Popen(
            ["replay", str(bag), "--loop", "--no-clock", "--wait-for-subscribers", "20"],
            env=ros_env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        deadline = time.monotonic() + 30
        while metadata_count(out_bag) < 20 and time.monotonic() < deadline:
            time.sleep(0.1)
        assert rp.poll() is None  # still looping
        rc_rp, _ = stop(rp)
    finally:
        if rp is not None and rp.poll() is None:
            rp.kill()
        rc_log, log_out = stop(logger)
    assert rc_rp == 0 and rc_log == 0, (
        f"replay exit {rc_rp}: {rp.stderr.read()[-2000:]}\nlogger exit {rc_log}: {log_out}"
    )
    got = BagReader(out_bag).topics()
    assert got["/state"].count >= 20 and "/clock" not in got  # looped; --no-clock honoured


# ----------------------------------------------------------- untrusted bags (issue 18, items 5, 9)
def write_raw_mcap(path, channels):
    """An MCAP file written with the ``mcap`` library directly, so that schema names and payloads
    can be anything: ``channels`` is ``[(topic, schema name, schema text, [(log_ns, bytes)])]``."""
    from mcap.writer import Writer

    with open(path, "wb") as f:
        w = Writer(f)
        w.start(profile="ros2", library="test_replay")
        messages = []
        for topic, schema_name, schema_text, msgs in channels:
            sid = w.register_schema(schema_name, "ros2msg", schema_text.encode())
            cid = w.register_channel(topic, "cdr", sid)
            messages += [(t, cid, data) for t, data in msgs]
        for seq, (t, cid, data) in enumerate(sorted(messages, key=lambda x: x[0])):
            w.add_message(cid, log_time=t, data=data, publish_time=t, sequence=seq)
        w.finish()
    return path


ZEN_LINE = "Beautiful is better than ugly"


def test_bag_schema_names_are_never_imported(ros_env, tmp_path):
    """``this/msg/Zen`` printed the Zen of Python and ``os/path/join`` ended in an AttributeError
    traceback: a type is looked up only among the installed interface packages (ament index)."""
    states = [(5_000_000_000 + i * 10_000_000, odometry(i, 5_000_000_000)) for i in range(3)]
    bag = write_raw_mcap(
        tmp_path / "hostile.mcap",
        [
            ("/zen", "this/msg/Zen", "string data\n", [(5_000_000_000, b"\x00\x01\x00\x00")]),
            ("/join", "os/path/join", "string data\n", [(5_000_000_000, b"\x00\x01\x00\x00")]),
            ("/state", "nav_msgs/msg/Odometry", "", states),
        ],
    )
    rc, out, err = run_replay(ros_env, bag)
    assert ZEN_LINE not in out + err and "Traceback" not in err, err
    assert rc == 0, err
    assert (
        "replay: not playing /zen: message type 'this/msg/Zen' is not installed (no interface "
        "package 'this' listing msg/Zen in the ament index)" in err
    )
    assert "replay: not playing /join: 'os/path/join' is not a ROS message type name" in err
    assert "played 3 messages" in err  # the valid topic still plays

    only_zen = write_raw_mcap(
        tmp_path / "zen.mcap",
        [("/zen", "this/msg/Zen", "string data\n", [(5_000_000_000, b"\x00\x01\x00\x00")])],
    )
    rc, out, err = run_replay(ros_env, only_zen)
    assert ZEN_LINE not in out + err and "Traceback" not in err, err
    assert rc == 2 and err.strip().splitlines() == [
        "replay: nothing to play: /zen: message type 'this/msg/Zen' is not installed (no "
        "interface package 'this' listing msg/Zen in the ament index)"
    ], err
    rc, out, err = run_replay(ros_env, bag, "--topics", "/zen", "/state")
    assert rc == 2 and "replay: --topics /zen: message type 'this/msg/Zen' is not installed" in err
    assert ZEN_LINE not in out + err and "Traceback" not in err


def test_message_class_resolves_installed_types_only():
    from nav_msgs.msg import Odometry
    from rcl_interfaces.srv import SetParameters_Event

    from flight_ros.messages import UnknownMessageType, message_class

    assert message_class("nav_msgs/msg/Odometry") is Odometry
    assert message_class("rcl_interfaces/srv/SetParameters_Event") is SetParameters_Event
    for bad in (
        "this/msg/Zen",
        "antigravity/msg/Fly",
        "os/path/join",
        "std_msgs/msg/NoSuchType",
        "std_msgs/msg/String\n",
        "../../x/msg/Y",
        "std_msgs/msg/String_Event",  # a suffix only for srv/action
        42,
    ):
        with pytest.raises(UnknownMessageType):
            message_class(bad)
    assert "antigravity" not in sys.modules and "this" not in sys.modules


PROBE = textwrap.dedent("""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from nav_msgs.msg import Odometry
    rclpy.init()
    n = rclpy.create_node('gap_probe')
    def on_state(m):
        print('GOT', flush=True)
    n.create_subscription(Odometry, '/state', on_state, 10)
    print('READY', flush=True)
    try:
        rclpy.spin(n)
    except (KeyboardInterrupt, ExternalShutdownException):
        print('STOPPING', flush=True)  # interrupted by the test: shut down below
    rclpy.try_shutdown()
""")


def _ignore_sigint():
    """A child started in the background of a script: SIGINT ignored, as a shell's ``&`` does."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@pytest.mark.parametrize(
    "sig,preexec", [(signal.SIGTERM, None), (signal.SIGINT, _ignore_sigint)], ids=["TERM", "INT"]
)
def test_stops_at_once_in_a_long_gap_between_log_times(ros_env, tmp_path, sig, preexec):
    """A 30 s gap after the second message: SIGINT (no Python handler) and SIGTERM sat the gap
    out (measured 30.3 s for SIGTERM before the fix); now the replay ends within 5 s (the wait
    checks the context every 50 ms; the rest is teardown on a loaded machine, ~0.8 s)."""
    bag = tmp_path / "gap"
    w = BagWriter(bag)
    w.add_topic("/state", "nav_msgs/msg/Odometry", [QosProfile()])
    for i, t in enumerate((5_000_000_000, 5_100_000_000, 35_100_000_000)):
        w.write("/state", odometry(i, t), t)
    w.close()
    probe = subprocess.Popen(
        [sys.executable, "-c", PROBE], env=ros_env, stdout=subprocess.PIPE, text=True
    )
    rp = None
    try:
        wait_line(probe, "READY", 30)
        rp = subprocess.Popen(
            ["replay", str(bag), "--wait-for-subscribers", "20"],
            env=ros_env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            preexec_fn=preexec,
        )
        wait_line(probe, "GOT", 60)
        wait_line(probe, "GOT", 10)  # the second message: the replay is in the gap now
        time.sleep(0.5)
        t0 = time.monotonic()
        rp.send_signal(sig)
        rc = rp.wait(timeout=25)
        elapsed = time.monotonic() - t0
    finally:
        if rp is not None and rp.poll() is None:
            rp.kill()
        stop(probe)
    err = rp.stderr.read()
    assert rc == 0, err
    assert elapsed < 5.0, f"replay took {elapsed:.1f} s to stop"
    assert "replay: log 0.100 s" in err  # the final progress line: the last message played
    assert "sent 2 messages" in err


def test_compare_mode_counts_undecodable_commands(ros_env, tmp_path):
    """Recorded commands that do not deserialize ended compare mode in an RMWError traceback:
    now they are skipped, counted and reported, and the rest is compared."""
    t0 = 5_000_000_000
    states, commands = [], []
    for i in range(40):
        t = t0 + i * 10_000_000
        states.append((t, odometry(i, t)))
        # every fourth recorded command is garbage (a truncated CDR payload)
        commands.append(
            (t + 2_000_000, b"\x00\x01\x00\x00\xff" if i % 4 == 0 else command(2.0 * i, t))
        )
    bag = write_raw_mcap(
        tmp_path / "bad_cmd.mcap",
        [
            ("/state", "nav_msgs/msg/Odometry", "", states),
            ("/cmd", "geometry_msgs/msg/Vector3Stamped", "", commands),
        ],
    )
    ctrl = subprocess.Popen(
        [sys.executable, "-c", CONTROLLER, "2.0"],
        env=ros_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        wait_line(ctrl, "READY", 30)
        rc, out, err = run_replay(
            ros_env, bag, "--compare-command", "/cmd", "--wait-for-subscribers", "20"
        )
    finally:
        stop(ctrl)
    assert "Traceback" not in err, err
    assert rc == 3, err  # within tolerance, but the bag is damaged
    assert (
        "replay: damaged bag: 10 message(s) on /cmd do not deserialize as their type, skipped"
        in err
    )
    import json

    doc = json.loads(out)
    assert doc["within_tolerance"] and doc["paired"] >= 25  # of the 30 decodable commands


def test_bad_numbers_are_one_line_exit_2(ros_env, tmp_path):
    """``--start-offset nan`` ended in "cannot convert float NaN to integer" (a traceback)."""
    write_state_bag(tmp_path / "ok", n=5, with_commands=False)
    rc, out, err = run_replay(ros_env, tmp_path / "ok", "--start-offset", "nan")
    assert rc == 2 and err.strip().splitlines() == [
        "replay: --start-offset must be a finite number, got nan (see replay --help)"
    ], err


def test_progress_in_place_on_a_terminal(ros_env, tmp_path):
    """On a TTY the progress line is rewritten in place (CR, erase to end of line) and ends with a
    newline; 1 s of bag at rate 1 gives at least two refreshes (every 0.25 s)."""
    import pty

    bag = tmp_path / "prog"
    w = BagWriter(bag)
    w.add_topic("/state", "nav_msgs/msg/Odometry", [QosProfile()])
    for i in range(11):
        t = 5_000_000_000 + i * 100_000_000
        w.write("/state", odometry(i, t), t)
    w.close()
    leader, follower = pty.openpty()
    try:
        p = subprocess.Popen(
            ["replay", str(bag)], env=ros_env, stdout=subprocess.DEVNULL, stderr=follower
        )
        os.close(follower)
        chunks = []
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                data = os.read(leader, 4096)
            except OSError:  # EIO: the child closed the terminal
                break
            if not data:
                break
            chunks.append(data)
        rc = p.wait(timeout=30)
    finally:
        os.close(leader)
    text = b"".join(chunks).decode(errors="replace")
    assert rc == 0, text
    assert text.count("\rreplay: log ") >= 3, text  # >= 2 refreshes + the final line
    assert "\x1b[K" in text
    assert "replay: log 1.000 s" in text and "sent 11 messages" in text


def test_undecodable_played_messages_are_counted_not_published(ros_env, tmp_path):
    """A subscriber's middleware drops a payload that does not deserialize without a word (an
    rclpy subscriber got 5 of these 10 messages and no error): replay checks each one, does not
    publish the bad ones and reports them as damage (exit 3); before, it published all 10 and
    exited 0."""
    t0 = 5_000_000_000
    msgs = [
        (t0 + i * 10_000_000, b"\x00\x01\x00\x00\xff\xff" if i % 2 else odometry(i, t0))
        for i in range(10)
    ]
    bag = write_raw_mcap(
        tmp_path / "bad_state.mcap", [("/state", "nav_msgs/msg/Odometry", "", msgs)]
    )
    rc, out, err = run_replay(ros_env, bag, "--progress", "never")
    assert rc == 3, err
    assert "played 5 messages" in err
    assert (
        "replay: damaged bag: 5 message(s) on /state do not deserialize as their type, skipped "
        "(first: failed to deserialize ROS message: Fast CDR exception deserializing message of "
        "type nav_msgs::msg::dds_::Odometry_.)"
    ) in err, err
