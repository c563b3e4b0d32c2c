"""Bags that every reader accepts (issue 17 deliverable 3, issue 18 item 8), without ROS.

References
----------
* ``rosbags-convert`` (``rosbags`` 0.11.9, Ternaris): converts a rosbag2 directory to sqlite3 and
  to a ROS 1 ``.bag``; it needs the type (schema) of every topic listed in ``metadata.yaml``.
* The ``mcap`` 1.6.0 reader: the file's records in file order (``log_time_order=False``), to check
  that log times never go back as they do not in a bag of rosbag2 (log time = receive time).
* rosbag2's MCAP storage plugin writes a topic's schema and channel in ``create_topic``, before any
  message.  MCAP allows one topic on several channels of different schemas; the recorder uses that
  when it switches a clashing topic to another type (flight_sim/nodes/recorder_types.py).
"""

import struct
import subprocess
import sys
from pathlib import Path

import yaml
from mcap.reader import make_reader
from rosbags.rosbag2 import Reader as RosbagsReader
from rosbags.typesys import Stores, get_typestore

from flight_sim.bag import schema
from flight_sim.bag.writer import BagWriter, WriterOptions

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
CONVERT = Path(sys.executable).parent / "rosbags-convert"


def cdr_string(text):
    b = text.encode() + b"\0"
    return b"\x00\x01\x00\x00" + struct.pack("<I", len(b)) + b


def cdr_clock(t_ns):
    return b"\x00\x01\x00\x00" + struct.pack("<iI", t_ns // 10**9, t_ns % 10**9)


def cdr_float64(x):
    return b"\x00\x01\x00\x00" + struct.pack("<d", x)


def convert(src, dst, *extra):
    """``rosbags-convert`` as a user runs it; returns (exit status, output)."""
    p = subprocess.run(
        [str(CONVERT), "--src", str(src), "--dst", str(dst), *extra],
        capture_output=True,
        text=True,
        timeout=120,
    )
    return p.returncode, p.stdout + p.stderr


def file_records(bag):
    """[(topic, schema name, log_time, publish_time)] of every .mcap of ``bag`` in file order,
    and {topic: set of schema names} of the summary's channels."""
    rows, channels = [], {}
    for f in sorted(bag.glob("*.mcap")):
        with open(f, "rb") as fh:
            rd = make_reader(fh)
            summary = rd.get_summary()
            for ch in summary.channels.values():
                channels.setdefault(ch.topic, set()).add(summary.schemas[ch.schema_id].name)
            rows += [
                (ch.topic, sc.name, m.log_time, m.publish_time)
                for sc, ch, m in rd.iter_messages(log_time_order=False)
            ]
    return rows, channels


def metadata(bag):
    return yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]


def recorder_like_bag(path):
    """What the analysis node writes when ``~/linearize`` is never called: the linear-model topic
    declared at start, no message on it."""
    w = BagWriter(path)
    w.add_topic("/analysis/linear_model", "std_msgs/msg/String", [schema.QosProfile()])
    w.add_topic("/clock", "rosgraph_msgs/msg/Clock", [schema.QosProfile()])
    for k in range(50):
        w.write("/clock", cdr_clock(k * 10_000_000), k * 10_000_000)
    w.close()
    return path


def test_every_metadata_topic_has_its_channel_and_schema(tmp_path):
    bag = recorder_like_bag(tmp_path / "rec")
    _rows, channels = file_records(bag)
    listed = {
        t["topic_metadata"]["name"]: t["topic_metadata"]["type"]
        for t in metadata(bag)["topics_with_message_count"]
    }
    assert listed["/analysis/linear_model"] == "std_msgs/msg/String"
    assert {t: {ty} for t, ty in listed.items()} == channels


def test_rosbags_convert_to_sqlite3_and_ros1(tmp_path):
    """Failed before with TypesysError("Type 'std_msgs/msg/String' is unknown."): the 0-message
    topic was in metadata.yaml without a schema in the .mcap."""
    bag = recorder_like_bag(tmp_path / "rec")
    rc, out = convert(bag, tmp_path / "db", "--dst-storage", "sqlite3")
    assert rc == 0, out
    assert (tmp_path / "db" / "metadata.yaml").is_file()
    with RosbagsReader(tmp_path / "db") as r:
        assert r.message_count == 50
        assert {c.topic for c in r.connections} == {"/analysis/linear_model", "/clock"}
    rc, out = convert(bag, tmp_path / "ros1.bag")
    assert rc == 0, out
    assert (tmp_path / "ros1.bag").stat().st_size > 1000


def test_split_files_each_carry_every_channel(tmp_path):
    w = BagWriter(tmp_path / "split", WriterOptions(max_file_duration_ns=100_000_000))
    w.add_topic("/a", "std_msgs/msg/Float64")
    w.add_topic("/never", "std_msgs/msg/String")
    for k in range(100):
        w.write("/a", cdr_float64(k), k * 10_000_000)
        if k % 7 == 0:
            w.flush()
    w.close()
    files = sorted((tmp_path / "split").glob("*.mcap"))
    assert len(files) >= 5
    for f in files:
        with open(f, "rb") as fh:
            assert {c.topic for c in make_reader(fh).get_summary().channels.values()} == {
                "/a",
                "/never",
            }
    rc, out = convert(tmp_path / "split", tmp_path / "db", "--dst-storage", "sqlite3")
    assert rc == 0, out


def test_log_times_never_go_back_in_the_file(tmp_path):
    """A lagging topic released after newer messages (the recorder's executor queue, sim-time
    stamping): within a flush interval they are sorted; once a newer log time is in the file, a
    late one is written at that newest time, its own in publish_time, and counted."""
    w = BagWriter(tmp_path / "late")
    w.add_topic("/fast", "std_msgs/msg/Float64")
    w.add_topic("/slow", "std_msgs/msg/Float64")
    ms = 1_000_000
    for k in range(10):  # one flush interval, /slow 30 ms behind
        w.write("/fast", cdr_float64(k), 100 * ms + k * 10 * ms)
        if k >= 3:
            w.write("/slow", cdr_float64(k), 100 * ms + (k - 3) * 10 * ms)
    w.flush()
    w.write("/slow", cdr_float64(7), 170 * ms)  # older than /fast's 190 ms already written
    w.write("/fast", cdr_float64(10), 200 * ms)
    w.close()
    rows, _ = file_records(tmp_path / "late")
    logs = [r[2] for r in rows]
    assert logs == sorted(logs)
    late = [r for r in rows if r[0] == "/slow" and r[3] == 170 * ms]
    assert late == [("/slow", "std_msgs/msg/Float64", 190 * ms, 170 * ms)]
    # those sorted inside the interval keep their own log time
    assert sorted(r[2] for r in rows if r[0] == "/slow")[:7] == [
        100 * ms + i * 10 * ms for i in range(7)
    ]
    assert metadata(tmp_path / "late")["custom_data"] == {"flight_stack.late_messages": "/slow=1"}
    with RosbagsReader(tmp_path / "late") as r:
        assert r.message_count == 19


def test_two_types_on_one_topic_get_one_channel_each(tmp_path):
    """Issue 18 item 8: what was recorded of a std_msgs/String impostor on /clock before the
    recorder switched to rosgraph_msgs/Clock: each type on its own channel, readable and
    convertible."""
    w = BagWriter(tmp_path / "clash")
    w.add_topic("/clock", "std_msgs/msg/String")
    w.add_topic("/clock", "rosgraph_msgs/msg/Clock")
    for k in range(20):
        w.write("/clock", cdr_string(f"evil {k}"), k * 10_000_000, type_name="std_msgs/msg/String")
        w.write(
            "/clock",
            cdr_clock(k * 10_000_000),
            k * 10_000_000,
            type_name="rosgraph_msgs/msg/Clock",
        )
    w.close()
    bag = tmp_path / "clash"
    _rows, channels = file_records(bag)
    assert channels == {"/clock": {"std_msgs/msg/String", "rosgraph_msgs/msg/Clock"}}
    listed = sorted(
        (t["topic_metadata"]["type"], t["message_count"])
        for t in metadata(bag)["topics_with_message_count"]
    )
    assert listed == [("rosgraph_msgs/msg/Clock", 20), ("std_msgs/msg/String", 20)]
    with RosbagsReader(bag) as r:
        decoded = {}
        for c, _t, raw in r.messages():
            decoded.setdefault(c.msgtype, []).append(TYPESTORE.deserialize_cdr(raw, c.msgtype))
    assert [m.clock.nanosec for m in decoded["rosgraph_msgs/msg/Clock"]][:3] == [
        0,
        10**7,
        2 * 10**7,
    ]
    assert decoded["std_msgs/msg/String"][0].data == "evil 0"
    rc, out = convert(bag, tmp_path / "db", "--dst-storage", "sqlite3")
    assert rc == 0, out


def test_deterministic_bag_with_two_types_is_canonical(tmp_path):
    """The canonical rewrite keeps each type's channel (sorted by topic, type, bytes)."""
    bags = []
    for run, order in enumerate(((0, 1), (1, 0))):
        path = tmp_path / f"run{run}" / "bag"
        w = BagWriter(path, WriterOptions(deterministic=True))
        kinds = [("std_msgs/msg/String", cdr_string("x")), ("rosgraph_msgs/msg/Clock", None)]
        for i in order:
            w.add_topic("/clock", kinds[i][0])
        for k in range(10):
            for i in order:
                data = kinds[i][1] or cdr_clock(k)
                w.write("/clock", data, k, type_name=kinds[i][0])
        w.close()
        bags.append(path)
    a, b = (sorted(p.glob("*.mcap")) for p in bags)
    assert [f.read_bytes() for f in a] == [f.read_bytes() for f in b]
    assert (bags[0] / "metadata.yaml").read_text() == (bags[1] / "metadata.yaml").read_text()


def joint_state_cdr(sec, nanosec, value):
    """A sensor_msgs/JointState stamped (sec, nanosec) with one position."""
    msg = TYPESTORE.types["sensor_msgs/msg/JointState"]
    hdr = TYPESTORE.types["std_msgs/msg/Header"]
    t = TYPESTORE.types["builtin_interfaces/msg/Time"]
    import numpy as np

    m = msg(
        header=hdr(stamp=t(sec=sec, nanosec=nanosec), frame_id="roll_autopilot"),
        name=["aileron"],
        position=np.array([value]),
        velocity=np.array([], dtype=float),
        effort=np.array([], dtype=float),
    )
    return bytes(TYPESTORE.serialize_cdr(m, "sensor_msgs/msg/JointState"))


def test_canonical_bag_writes_a_resent_stamped_message_once(tmp_path):
    """A lockstep answer to a re-offered frame sent again after the next frame's clock (seen at
    23.38 s in the 747 bank turn: the same answer logged at 23.38 and 23.39 s): a stamped message
    with the same bytes is written once, at its first log time; an unstamped value repeated (a
    setpoint sent twice) is kept."""
    ms = 1_000_000
    w = BagWriter(tmp_path / "resend" / "bag", WriterOptions(deterministic=True))
    w.add_topic("/actuator_cmd", "sensor_msgs/msg/JointState")
    w.add_topic("/setpoint/roll", "std_msgs/msg/Float64")
    answer = joint_state_cdr(23, 380 * ms, 0.321)
    w.write("/actuator_cmd", answer, 23_380 * ms)
    w.write("/actuator_cmd", joint_state_cdr(23, 390 * ms, 0.322), 23_390 * ms)
    w.write("/actuator_cmd", answer, 23_390 * ms)
    w.write("/setpoint/roll", cdr_float64(0.5), 23_380 * ms)
    w.write("/setpoint/roll", cdr_float64(0.5), 23_390 * ms)
    w.close()
    rows, _ = file_records(tmp_path / "resend" / "bag")
    assert [(r[0], r[2]) for r in rows] == [
        ("/actuator_cmd", 23_380 * ms),
        ("/setpoint/roll", 23_380 * ms),
        ("/actuator_cmd", 23_390 * ms),
        ("/setpoint/roll", 23_390 * ms),
    ]
