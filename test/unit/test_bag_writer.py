"""The bag writer/reader core (no ROS): rosbag2 compatibility checked with two independent readers.

References
----------
* MCAP reader: the ``mcap`` library (1.6.0) with ``mcap_ros2``'s decoder, which decodes every
  message from the ``ros2msg`` schema stored in the file (so a wrong concatenated definition
  fails).
* ``rosbags`` 0.11.9 (Ternaris), its rosbag2 directory reader (``metadata.yaml`` + MCAP storage)
  and its built-in Jazzy type store for CDR decoding.
* rosbag2's ``docs/message_definition_encoding.md`` and ``LocalMessageDefinitionSource``: the
  ros2msg form (80 ``=``, ``MSG: pkg/Type``, dependencies depth-first, each once, sorted).
* RIHS01 hashes: ``share/<pkg>/msg/<Type>.json`` of the installed ROS wheels; the std_msgs/String
  hash is also the one printed by ``ros2 interface`` on Jazzy:
  RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18.
"""

import os
import struct
import subprocess
import sys
import textwrap

import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader as RosbagsReader
from rosbags.typesys import Stores, get_typestore

from flight_sim.bag import schema
from flight_sim.bag.reader import BagReader
from flight_sim.bag.writer import BagWriteError, BagWriter, WriterOptions

TYPESTORE = get_typestore(Stores.ROS2_JAZZY)


def cdr_string(text):
    b = text.encode() + b"\0"
    return b"\x00\x01\x00\x00" + struct.pack("<I", len(b)) + b


def cdr_float64(x):
    return b"\x00\x01\x00\x00" + struct.pack("<d", x)


def odometry_cdr(i):
    msg = TYPESTORE.types["nav_msgs/msg/Odometry"]
    hdr = TYPESTORE.types["std_msgs/msg/Header"]
    t = TYPESTORE.types["builtin_interfaces/msg/Time"]
    g = TYPESTORE.types
    import numpy as np

    odo = msg(
        header=hdr(stamp=t(sec=i, nanosec=0), frame_id="odom"),
        child_frame_id="base_link",
        pose=g["geometry_msgs/msg/PoseWithCovariance"](
            pose=g["geometry_msgs/msg/Pose"](
                position=g["geometry_msgs/msg/Point"](x=float(i), y=0.0, z=0.0),
                orientation=g["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
            ),
            covariance=np.zeros(36),
        ),
        twist=g["geometry_msgs/msg/TwistWithCovariance"](
            twist=g["geometry_msgs/msg/Twist"](
                linear=g["geometry_msgs/msg/Vector3"](x=1.0, y=2.0, z=3.0),
                angular=g["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
            ),
            covariance=np.zeros(36),
        ),
    )
    return bytes(TYPESTORE.serialize_cdr(odo, "nav_msgs/msg/Odometry"))


def write_example(path, n=300, options=None, flush_every=100):
    w = BagWriter(path, options)
    w.add_topic("/chatter", "std_msgs/msg/String", [schema.QosProfile()])
    w.add_topic(
        "/x", "std_msgs/msg/Float64", [schema.QosProfile(reliability="best_effort", depth=5)]
    )
    w.add_topic(
        "/state",
        "nav_msgs/msg/Odometry",
        [schema.QosProfile(durability="transient_local", depth=1)],
    )
    for i in range(n):
        t = 1_000_000_000 + i * 4_000_000  # 250 Hz
        w.write("/chatter", cdr_string(f"hello {i}"), t)
        w.write("/x", cdr_float64(0.5 * i), t + 1)
        w.write("/state", odometry_cdr(i), t + 2)
        if flush_every and i % flush_every == flush_every - 1:
            w.flush()
    return w


def read_rosbags(path):
    out = []
    with RosbagsReader(path) as r:
        for conn, t, raw in r.messages():
            out.append((conn.topic, t, TYPESTORE.deserialize_cdr(raw, conn.msgtype)))
        conns = {c.topic: c for c in r.connections}
    return out, conns


def read_mcap(file):
    with open(file, "rb") as f:
        rd = make_reader(f, decoder_factories=[DecoderFactory()])
        summary = rd.get_summary()
        msgs = [
            (ch.topic, m.log_time, dec)
            for _, ch, m, dec in rd.iter_decoded_messages(log_time_order=False)
        ]
        meta = list(rd.iter_metadata())
        header = rd.get_header()
    return header, summary, msgs, meta


def test_message_definition_follows_rosbag2_form():
    text = schema.message_definition("geometry_msgs/msg/PoseStamped")
    parts = text.split("\n" + "=" * 80 + "\n")
    # top level first, then dependencies depth-first in sorted order, each once (rosbag2 rule)
    names = [p.split("\n", 1)[0] for p in parts[1:]]
    assert names == [
        "MSG: geometry_msgs/Pose",
        "MSG: geometry_msgs/Point",
        "MSG: geometry_msgs/Quaternion",
        "MSG: std_msgs/Header",
        "MSG: builtin_interfaces/Time",
    ]
    assert parts[0].rstrip().endswith("Pose pose")
    assert text.count("MSG: builtin_interfaces/Time") == 1


def test_type_hash_matches_published_value():
    assert (
        schema.type_hash("std_msgs/msg/String")
        == "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18"
    )
    assert schema.type_hash("nosuch_msgs/msg/Nothing") == ""
    with pytest.raises(schema.SchemaError, match="pkg/msg/Type"):
        schema.message_definition("not a type")


def test_qos_round_trip_and_validation():
    q = schema.QosProfile(
        reliability="best_effort", durability="transient_local", depth=3, deadline_ns=1_500_000_000
    )
    assert schema.parse_qos_yaml(schema.qos_yaml([q])) == [q]
    assert q.to_dict()["deadline"] == {"sec": 1, "nsec": 500_000_000}
    with pytest.raises(ValueError, match="reliability"):
        schema.QosProfile(reliability="sometimes")


def test_bag_reads_back_in_rosbags_and_mcap(tmp_path):
    bag = tmp_path / "flight"
    write_example(bag, n=300).close()
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["version"] == 9 and meta["storage_identifier"] == "mcap"
    assert meta["relative_file_paths"] == ["flight_0.mcap"] and meta["message_count"] == 900

    msgs, conns = read_rosbags(bag)
    assert len(msgs) == 900
    assert conns["/x"].ext.offered_qos_profiles[0].depth == 5
    assert conns["/state"].digest == schema.type_hash("nav_msgs/msg/Odometry") != ""
    strings = [m.data for topic, _, m in msgs if topic == "/chatter"]
    assert strings == [f"hello {i}" for i in range(300)]
    odo = [m for topic, _, m in msgs if topic == "/state"]
    assert [o.pose.pose.position.x for o in odo] == [float(i) for i in range(300)]

    header, summary, mmsgs, meta_records = read_mcap(bag / "flight_0.mcap")
    assert header.profile == "ros2"
    assert summary.statistics.message_count == 900 and summary.statistics.channel_count == 3
    assert summary.chunk_indexes and all(ci.compression == "zstd" for ci in summary.chunk_indexes)
    assert all(ci.message_index_offsets for ci in summary.chunk_indexes)
    assert {s.encoding for s in summary.schemas.values()} == {"ros2msg"}
    assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
    assert all(
        {"offered_qos_profiles", "topic_type_hash"} <= set(c.metadata)
        for c in summary.channels.values()
    )
    assert len(mmsgs) == 900 and [m.data for t, _, m in mmsgs if t == "/x"] == [
        0.5 * i for i in range(300)
    ]
    rosbag2 = [m for m in meta_records if m.name == "rosbag2"]
    assert (
        rosbag2
        and yaml.safe_load(rosbag2[0].metadata["serialized_metadata"])["message_count"] == 900
    )

    r = BagReader(bag)
    assert {k: v.count for k, v in r.topics().items()} == {
        "/chatter": 300,
        "/x": 300,
        "/state": 300,
    }
    assert [m.log_time_ns for m in r.messages(["/x"])][:2] == [1_000_000_001, 1_004_000_001]
    assert r.problems == []


def test_split_by_size_and_duration(tmp_path):
    opts = WriterOptions(chunk_size_bytes=4096, max_file_bytes=20_000)
    write_example(tmp_path / "big", n=300, options=opts).close()
    files = sorted((tmp_path / "big").glob("*.mcap"))
    assert len(files) >= 2
    # a file (data + last summary) is closed at the first message after it reached the limit: it
    # exceeds it by at most one chunk (4096 B uncompressed) and the summary's growth since
    for f in files[:-1]:
        assert 20_000 <= f.stat().st_size <= 20_000 + 2 * 4096
    msgs, _ = read_rosbags(tmp_path / "big")
    assert len(msgs) == 900
    for f in files:
        _, summary, mm, _ = read_mcap(f)
        assert summary.statistics.message_count == len(mm) > 0
    # duration split: 300 messages at 4 ms = 1.2 s of log time, split every 0.5 s -> 3 files
    write_example(
        tmp_path / "dur", n=300, options=WriterOptions(max_file_duration_ns=500_000_000)
    ).close()
    assert len(list((tmp_path / "dur").glob("*.mcap"))) == 3
    assert len(read_rosbags(tmp_path / "dur")[0]) == 900


def test_unflushed_writer_state_is_a_valid_bag(tmp_path):
    """What a SIGKILL leaves: the files as of the last flush (copied before close) open in both
    readers."""
    bag = tmp_path / "killed"
    w = write_example(bag, n=250, flush_every=100)  # flushed after 100 and 200; 50 pending
    copy = tmp_path / "copy"
    copy.mkdir()
    for f in bag.iterdir():
        (copy / f.name).write_bytes(f.read_bytes())
    (copy / "metadata.yaml").rename(copy / "metadata.yaml")
    w.close()
    # the copy's files are named after the original bag
    msgs, _ = read_rosbags(copy)
    assert len(msgs) == 600
    _, summary, mm, _ = read_mcap(copy / "killed_0.mcap")
    assert summary.statistics.message_count == 600 == len(mm)


def test_truncated_file_reads_up_to_damage(tmp_path):
    bag = tmp_path / "t"
    write_example(bag, n=300, options=WriterOptions(chunk_size_bytes=4096), flush_every=0).close()
    f = bag / "t_0.mcap"
    size = f.stat().st_size
    os.truncate(f, size // 2)
    r = BagReader(bag)
    got = list(r.messages())
    assert 0 < len(got) < 900
    assert r.problems and "truncated" in r.problems[0] and "t_0.mcap" in r.problems[0]
    # what was read is a prefix of what was written
    assert [m.data for m in got if m.topic == "/x"] == [
        cdr_float64(0.5 * i) for i in range(len([m for m in got if m.topic == "/x"]))
    ]


def test_existing_or_unwritable_directory_is_refused(tmp_path):
    (tmp_path / "full").mkdir()
    (tmp_path / "full" / "x").write_text("x")
    with pytest.raises(BagWriteError, match="not empty"):
        BagWriter(tmp_path / "full")
    (tmp_path / "afile").write_text("x")
    with pytest.raises(BagWriteError, match="cannot create"):
        BagWriter(tmp_path / "afile" / "bag")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["afile", "full"]


FULL_DISK_SCRIPT = textwrap.dedent("""
    import resource, signal, struct, sys
    from flight_sim.bag.writer import BagWriter, BagWriteError, WriterOptions
    from flight_sim.bag.schema import QosProfile
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    w = BagWriter(sys.argv[1], WriterOptions(chunk_size_bytes=4096, commit_bytes=8192))
    w.add_topic("/x", "std_msgs/msg/Float64", [QosProfile()])
    resource.setrlimit(resource.RLIMIT_FSIZE, (60000, 60000))   # the 'disk' is full at 60 kB
    try:
        for i in range(100000):
            w.write("/x", b"\\x00\\x01\\x00\\x00" + struct.pack("<d", float(i)), 1000 + i * 1000)
            if i % 500 == 0:
                w.flush()
    except BagWriteError as exc:
        print("ERROR", exc)
        try:
            w.write("/x", b"", 0)
        except BagWriteError:
            print("REFUSED")
        w.close()
        sys.exit(3)
""")


def test_full_disk_gives_clear_error_and_readable_file(tmp_path):
    """RLIMIT_FSIZE stands in for a full disk: pwrite fails with EFBIG exactly as with ENOSPC."""
    bag = tmp_path / "full"
    p = subprocess.run(
        [sys.executable, "-c", FULL_DISK_SCRIPT, str(bag)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.returncode == 3, p.stderr
    assert (
        "ERROR" in p.stdout
        and "full_0.mcap" in p.stdout
        and "readable up to its last flush" in p.stdout
    )
    assert "REFUSED" in p.stdout
    msgs, _ = read_rosbags(bag)
    assert len(msgs) > 1000
    assert [m.data for _, _, m in msgs] == [float(i) for i in range(len(msgs))]
    _, summary, mm, _ = read_mcap(bag / "full_0.mcap")
    assert summary.statistics.message_count == len(mm) == len(msgs)
    assert (bag / "full_0.mcap").stat().st_size <= 60000


def test_sim_clock_stamper_is_independent_of_delivery_order():
    """Messages are stamped with the last /clock *sent* before them, whatever the arrival order."""
    from flight_sim.bag.simclock import SimClockStamper

    s = SimClockStamper(max_hold_ns=500)
    assert s.on_message(5, 0, "/latched", b"a") == []  # before any clock: held
    assert s.on_clock(10, 1000) == [
        ("/latched", b"a", 1000)
    ]  # ... and given the first clock value
    assert s.on_message(15, 1, "/x", b"b") == []  # sent after clock@10: wait for a later clock
    # the data sample sent at 25 arrives before the clock sent at 20 (cross-topic reordering)
    assert s.on_message(25, 2, "/x", b"c") == []
    assert s.on_clock(20, 2000) == [("/x", b"b", 1000)]
    assert s.on_clock(30, 3000) == [("/x", b"c", 2000)]
    assert s.on_message(12, 3, "/late", b"d") == [
        ("/late", b"d", 1000)
    ]  # old sample: stamped at once
    assert s.on_message(35, 100, "/y", b"e") == []
    assert s.expire(599) == [] and s.expire(600) == [("/y", b"e", 3000)]  # the clock stopped
    s.on_message(40, 700, "/z", b"f")
    assert s.drain() == [("/z", b"f", 3000)] and s.held == 0


@pytest.mark.parametrize("compression", ["lz4", "none"])
def test_other_chunk_compressions_read_back(tmp_path, compression):
    bag = tmp_path / compression
    write_example(bag, n=50, options=WriterOptions(compression=compression)).close()
    msgs, _ = read_rosbags(bag)
    assert len(msgs) == 150
    _, summary, mm, _ = read_mcap(bag / f"{compression}_0.mcap")
    assert len(mm) == 150
    assert {ci.compression for ci in summary.chunk_indexes} == {
        "" if compression == "none" else "lz4"
    }
    with pytest.raises(ValueError, match="compression"):
        WriterOptions(compression="gzip")
