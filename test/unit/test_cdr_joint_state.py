"""flight_ros.cdr_joint_state against rclpy's own (de)serializer (rmw_fastrtps_cpp CDR)."""

import random

from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState

from flight_ros import cdr_joint_state as cj
from flight_ros import ros_convert as rc


def random_joint_state(rng, with_extra=True):
    m = JointState()
    m.header.stamp.sec = rng.randint(-(2**31), 2**31 - 1)
    m.header.stamp.nanosec = rng.randint(0, 10**9 - 1)
    m.header.frame_id = "".join(rng.choice("abcé_ü9") for _ in range(rng.randint(0, 9)))
    m.name = [
        "".join(rng.choice("xyzä") for _ in range(rng.randint(0, 7)))
        for _ in range(rng.randint(0, 6))
    ]
    m.position = [rng.uniform(-1e3, 1e3) for _ in range(rng.randint(0, 6))]
    if with_extra:
        m.velocity = [rng.random() for _ in range(rng.randint(0, 3))]
        m.effort = [rng.random() for _ in range(rng.randint(0, 3))]
    return m


def fields_of(ref):
    return (
        ref.header.stamp.sec * 10**9 + ref.header.stamp.nanosec,
        ref.header.frame_id,
        list(ref.name),
        list(ref.position),
    )


def test_parse_equals_rclpy_deserializer():
    rng = random.Random(1)
    for _ in range(2000):
        raw = serialize_message(random_joint_state(rng))
        got = cj.parse(raw)
        assert got is not None
        assert got[:4] == fields_of(deserialize_message(raw, JointState))


def test_template_bytes_decode_to_the_intended_message():
    rng = random.Random(2)
    for _ in range(500):
        m = random_joint_state(rng, with_extra=False)
        t = cj.Template(m)
        values = [rng.uniform(-1.0, 1.0) for _ in m.position]
        t_ns = rng.randint(0, 10**13)
        want = JointState(name=m.name, position=values)
        want.header.frame_id = m.header.frame_id
        want.header.stamp.sec, want.header.stamp.nanosec = divmod(t_ns, 10**9)
        assert deserialize_message(t.serialize(t_ns, values), JointState) == want


def test_cached_reader_follows_name_and_frame_changes():
    rng = random.Random(3)
    reader = cj.CachedNamesReader()
    names = rc.aero_state_names(["elevator", "aileron"])
    for k in range(600):
        m = JointState(
            name=names if k % 7 else names[:-1] + ["zz" * (k % 5)],
            position=[rng.random() for _ in range(len(names) - (k % 3 == 0))],
        )
        m.header.frame_id = "x" if k % 11 else "yy"
        raw = (
            serialize_message(m)
            if k % 2
            else cj.Template(m).serialize(k * 10**9, list(m.position))
        )
        ref = deserialize_message(raw, JointState)
        got = reader.parse(raw)
        assert (got[0], got[1], list(got[2]), got[3]) == (
            k * 10**9 if k % 2 == 0 else 0,
            *fields_of(ref)[1:],
        )


def test_truncated_foreign_and_hostile_bytes_return_none_not_raise():
    raw = serialize_message(JointState(name=["a", "bb"], position=[1.0, 2.0]))
    full = cj.parse(raw)
    # layout (empty frame_id): encapsulation 0-3, stamp 4-11, frame_id 12-16, name count 20-23, "a"
    # 24-29, "bb" 32-38, position count 40-43, values 44-59, velocity/effort counts 60-67, then
    # rclpy's padding
    for i in range(len(raw)):
        got = cj.parse(raw[:i])
        assert got is None if i < 68 else got == full, i
    assert cj.parse(b"\x00\x00" + raw[2:]) is None  # big-endian encapsulation: not ours to read
    hostile = bytearray(raw)
    hostile[20:24] = (2**31).to_bytes(4, "little")  # absurd name count
    assert cj.parse(bytes(hostile)) is None
    bad_utf8 = bytearray(serialize_message(JointState(name=["ab"])))
    bad_utf8[28] = 0xFF  # first byte of "ab"
    assert cj.parse(bytes(bad_utf8)) is None
    assert deserialize_message(serialize_message(JointState(name=["ab"])), JointState).name == [
        "ab"
    ]
