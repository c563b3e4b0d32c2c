"""The simulator node's pure helpers for its intake and its domain check (no DDS traffic): the
header peek of a serialized JointState against rclpy's own serializer, and the record that tells
the simulator's /clock samples from another writer's (docs/topics.md, "Commands under load", "One
simulator per domain")."""

import pytest

pytest.importorskip("rclpy")
from rclpy.serialization import serialize_message  # noqa: E402 (after importorskip)
from rosgraph_msgs.msg import Clock  # noqa: E402 (after importorskip)
from sensor_msgs.msg import JointState  # noqa: E402 (after importorskip)

from flight_sim.nodes.simulator_domain import ClockRecord, clock_ns  # noqa: E402
from flight_sim.nodes.simulator_intake import peek  # noqa: E402


@pytest.mark.parametrize("frame_id", ["pitch_hold", "p", "abc", "roll_autopilot_2", "ü"])
def test_peek_reads_stamp_and_sender_as_rclpy_wrote_them(frame_id):
    m = JointState(name=["elevator", "aileron"], position=[0.1, 0.2])
    m.header.stamp.sec, m.header.stamp.nanosec = 12, 340_000_000
    m.header.frame_id = frame_id
    assert peek(serialize_message(m)) == (12_340_000_000, frame_id)


def test_peek_refuses_what_it_cannot_read():
    good = bytearray(serialize_message(JointState()))  # empty frame_id: length 1 (the NUL)
    assert peek(bytes(good)) == (0, "")
    assert peek(b"\x00\x00" + bytes(good[2:])) is None  # big endian: left to the full decoder
    assert peek(bytes(good[:10])) is None  # truncated
    bad = bytearray(good)
    bad[12:16] = (10_000).to_bytes(4, "little")  # a string longer than the sample
    assert peek(bytes(bad)) is None


def test_clock_value_from_bytes():
    c = Clock()
    c.clock.sec, c.clock.nanosec = 3, 5
    assert clock_ns(serialize_message(c)) == 3_000_000_005
    assert clock_ns(b"\x00\x01\x00") is None


def test_clock_record_tells_its_own_samples_from_another_writers():
    rec = ClockRecord()
    n = ClockRecord.SIZE + 1000  # more than the record holds
    for k in range(1, 2001):  # sequence numbers 1..2000, values 10 ms apart, written at k µs
        rec.note((k - 1) * 10_000_000, k * 1000, k * 1000 + 500)
    assert rec.is_ours(2000, 1999 * 10_000_000, 2_000_200) is True
    # another simulator with the same deterministic stream: same number and value, other time
    assert rec.is_ours(2000, 1999 * 10_000_000, 9_000_000_000) is False
    assert rec.is_ours(2000, 5 * 10_000_000, 2_000_200) is False  # another value
    assert rec.is_ours(2001, 2000 * 10_000_000, 2_001_200) is False  # beyond what we wrote
    assert rec.is_ours(None, 0, 0) is None
    for k in range(2001, n + 1):
        rec.note((k - 1) * 10_000_000, k * 1000, k * 1000 + 500)
    # a number older than the record, stamped while the record was written: another writer's (a
    # simulator started later numbers from 1)
    assert rec.is_ours(5, 0, (n - 10) * 1000) is False
    # ... stamped before the record began: perhaps one of ours, very late: undecided
    assert rec.is_ours(5, 4 * 10_000_000, 5_200) is None
    assert rec.is_ours(n, (n - 1) * 10_000_000, n * 1000 + 200) is True
