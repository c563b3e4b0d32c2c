"""sensor_msgs/JointState in its serialized (CDR) form, for the per-frame hot path of the nodes.

rclpy turns every received message into Python objects (a JointState with a Header and a Time: ~35
µs in this project's profile of the simulator, most of a take) and converts every published one
back (``aero/state`` has 30+ name strings).  In lockstep a frame is three takes and one fan-out
publish in the simulator and one take + one publish in each controller, so these conversions are a
large share of a frame.  This module

* reads the fields the nodes need straight from the bytes (:func:`parse`,
  :class:`CachedNamesReader`), and
* writes from a serialized template made once by rclpy itself (:class:`Template`: per frame only
  the stamp and the ``position`` values are written into a copy of it), which is how ``aero/state``
  and ``actuator_cmd`` are published.

Layout (OMG CDR, little endian, as rmw_fastrtps_cpp writes it; XTypes 1.3 §7.4.3.5 "XCDR version
1"): a 4-byte encapsulation header ``00 01 00 00`` (CDR_LE), then relative to its end:
``header.stamp.sec`` int32, ``nanosec`` uint32, ``frame_id`` (uint32 length with the NUL, bytes,
NUL), ``name`` (uint32 count, each a string as above, 4-aligned), ``position``, ``velocity``,
``effort`` (uint32 count 4-aligned, then float64 values 8-aligned).  Anything else (big endian, a
truncated or hostile buffer, non-UTF-8 names) makes :func:`parse` return None, and the caller falls
back to rclpy's ``deserialize_message``, so rclpy's own checks and error messages still apply to
odd input.
"""

import struct

from rclpy.serialization import serialize_message

_ENCAPSULATION_LE = b"\x00\x01"
_U32 = struct.Struct("<I")
_STAMP = struct.Struct("<iI")
_BASE = 4  # alignment is relative to the end of the encapsulation header


def _string(data, off, end):
    """(str, next offset) of the CDR string at ``off`` (4-aligned by the caller); raises on bad
    input."""
    (n,) = _U32.unpack_from(data, off)
    off += 4
    if n == 0 or off + n > end or data[off + n - 1] != 0:
        raise ValueError("bad string")
    return data[off : off + n - 1].decode("utf-8"), off + n


def _align(off, k):
    return off + (-(off - _BASE) % k)


def parse(data):
    """Fields of a serialized JointState:
    ``(t_ns, frame_id, names, positions, positions_offset, count_offset)``.

    ``positions`` is a list of floats, ``positions_offset`` the byte offset of its first value in
    ``data`` and ``count_offset`` that of its element count (where the name block ends).
    ``velocity`` and ``effort`` are checked for well-formedness and otherwise ignored. Returns None
    when the bytes are not little-endian CDR of a well-formed JointState (the caller then uses
    rclpy's deserializer).
    """
    try:
        end = len(data)
        if data[0:2] != _ENCAPSULATION_LE:
            return None
        sec, nsec = _STAMP.unpack_from(data, 4)
        frame_id, off = _string(data, 12, end)
        off = _align(off, 4)
        (count,) = _U32.unpack_from(data, off)
        off += 4
        if (
            count > (end - off) // 5
        ):  # each name takes at least 5 bytes: a hostile count must not allocate
            return None
        names = []
        for _ in range(count):
            off = _align(off, 4)
            name, off = _string(data, off, end)
            names.append(name)
        positions = None
        positions_offset = count_offset = 0
        for _ in range(3):  # position, velocity, effort
            off = _align(off, 4)
            if positions is None:
                count_offset = off
            (n,) = _U32.unpack_from(data, off)
            off += 4
            if n:
                off = _align(off, 8)
            if off + 8 * n > end:
                return None
            if positions is None:
                positions_offset = off
                positions = list(struct.unpack_from(f"<{n}d", data, off))
            off += 8 * n
        return (
            sec * 1_000_000_000 + nsec,
            frame_id,
            names,
            positions,
            positions_offset,
            count_offset,
        )
    except (ValueError, struct.error, IndexError, UnicodeDecodeError):
        return None


def _encode(t_ns, frame_id, names, positions):
    """CDR bytes (layout of the module docstring) of a JointState with empty velocity and effort,
    every padding byte zero."""
    out = bytearray(_ENCAPSULATION_LE + b"\x00\x00")
    out += _STAMP.pack(t_ns // 1_000_000_000, t_ns % 1_000_000_000)

    def pad(k):
        out.extend(bytes(-(len(out) - _BASE) % k))

    def string(text):
        b = text.encode("utf-8") + b"\0"
        out.extend(_U32.pack(len(b)) + b)

    string(frame_id)
    pad(4)
    out += _U32.pack(len(names))
    for name in names:
        pad(4)
        string(name)
    pad(4)
    out += _U32.pack(len(positions))
    if positions:
        pad(8)
        out += struct.pack(f"<{len(positions)}d", *positions)
    for _ in range(2):  # velocity, effort: empty
        pad(4)
        out += _U32.pack(0)
    return bytes(out)


class Template:
    """Serialized JointState with fixed ``name`` and ``frame_id``, ``position`` written per
    message.

    Used for ``aero/state`` (simulator) and ``actuator_cmd`` (controllers):
    ``Publisher.publish(bytes)`` skips rclpy's per-message conversion (lockstep 1030-1080 ->
    1140-1180 steps/s in an A/B run).  It was backed out once because nodes died with SIGSEGV at
    SIGINT while it was on; the native stack later showed the cause, a race in rclpy's signal
    thread that any node could hit (fixed by
    :func:`flight_ros.node_shutdown.stop_signal_handling`), not the raw publishing.

    Built from rclpy's own serialization of ``msg`` (its ``name``, ``header.frame_id`` and
    ``len(position)`` fix the layout; velocity and effort must be empty), so the layout is exactly
    what rclpy would send; :meth:`serialize` copies them and writes the stamp and the values.  The
    padding bytes are zeroed and the bytes past the message cut: ``serialize_message`` leaves them
    uninitialized (they differed from run to run and made deterministic bags differ, issue 8).
    """

    def __init__(self, msg):
        if msg.velocity or msg.effort:
            raise ValueError("a JointState template carries position only")
        raw = serialize_message(msg)
        fields = parse(raw)
        if fields is None:
            raise ValueError("rclpy serialized a JointState this module cannot read")
        clean = _encode(*fields[:4])
        check = parse(clean)
        if (
            check is None
            or check[:3] + check[4:] != fields[:3] + fields[4:]
            or len(check[3]) != len(fields[3])
        ):
            raise ValueError(
                "rclpy serialized a JointState in a layout this module does not write"
            )
        self.n = len(msg.position)
        self._raw = bytearray(clean)
        self._pos_off = fields[4]
        self._values = struct.Struct(f"<{self.n}d")
        self.names = tuple(fields[2])

    def serialize(self, t_ns, values):
        """The bytes of the template's message stamped ``t_ns`` [ns] with ``position = values``."""
        out = bytearray(self._raw)
        _STAMP.pack_into(out, 4, t_ns // 1_000_000_000, t_ns % 1_000_000_000)
        self._values.pack_into(out, self._pos_off, *values)
        return bytes(out)


class CachedNamesReader:
    """:func:`parse` for a stream of JointStates whose ``name`` list rarely changes
    (``aero/state``).

    The serialized name block of the last message is kept; when the next message carries the same
    bytes at the same place, the names are not decoded again (the same list object is returned, so
    a caller may compare with ``is``).  Any difference falls back to a full :func:`parse`.
    """

    def __init__(self):
        self._frame_id_end = None
        self._head = None  # bytes from the frame_id length to the end of the name block
        self._frame_id = None
        self._names = None

    def parse(self, data):
        """As :func:`parse`, without ``positions_offset``:
        ``(t_ns, frame_id, names, positions)``."""
        head = self._head
        if head is not None and data[0:2] == _ENCAPSULATION_LE and data.startswith(head, 12):
            try:
                sec, nsec = _STAMP.unpack_from(data, 4)
                off = _align(12 + len(head), 4)
                (n,) = _U32.unpack_from(data, off)
                off += 4
                if n:
                    off = _align(off, 8)
                if off + 8 * n <= len(data):
                    return (
                        sec * 1_000_000_000 + nsec,
                        self._frame_id,
                        self._names,
                        list(struct.unpack_from(f"<{n}d", data, off)),
                    )
            except struct.error:
                pass
        fields = parse(data)
        if fields is None:
            return None
        t_ns, frame_id, names, positions, _, count_offset = fields
        self._head = bytes(data[12:count_offset])
        self._frame_id, self._names = frame_id, names
        return t_ns, frame_id, names, positions
