"""Stamping recorded messages with sim time, independent of delivery order (pure; no ROS).

With ``use_sim_time`` the recorder must say *which sim time* a message belongs to.  Reading the
node's clock in the callback is not reproducible: ``/clock`` and the data are different topics, DDS
does not order samples across topics, and the executor may serve a data callback before the
``/clock`` sample that preceded it (or after the next one) depending on machine load.

:class:`SimClockStamper` uses the DDS *source timestamps* (the sender's system clock at write
time; one machine, one clock) instead: a message is stamped with the value of the last ``/clock``
sample *sent* before it.  Since a publisher's samples arrive in order (per topic, reliable FIFO),
once a clock sample sent after the message has arrived no earlier clock sample can still be on
its way, so the message is held until then (at most one clock period) and then stamped.  This is
the receive time on the sim clock whenever the recorder keeps up, and the same answer when it
does not.  Messages held longer than ``max_hold_ns`` of wall time (the clock stopped) get the
last value known.

Messages sent before the first ``/clock`` sample the recorder received (a recorder started by hand
beside a running simulation: latched history, or samples matched before its clock reader) have no
clock in effect to take.  A message whose type begins with a ``std_msgs/Header`` gets its header
stamp when that is a plausible sim time (0 <= stamp <= the first clock value: the sender stamped it
with its own sim clock, which cannot run ahead of the clock); any other gets the first clock value.
Before, every such message got the first clock value, so a hand-started recorder logged the first
seconds of commands all at one instant (issue 17 item 8).
"""

from __future__ import annotations

import bisect
import struct
from collections import deque
from collections.abc import Hashable
from functools import cache

from flight_sim.bag import schema as schema_mod

# std_msgs/Header's stamp in CDR, little endian, after the 4-byte encapsulation header: int32 sec,
# uint32 nanosec (the first field of a message that begins with a header).
_STAMP_CDR = struct.Struct("<iI")


@cache
def starts_with_header(type_name: str) -> bool:
    """True when the first field of ``type_name`` (``pkg/msg/Type``) is a ``std_msgs/Header``
    (from its installed ``.msg`` text); False for an unknown type."""
    try:
        text = schema_mod.message_definition(type_name)
    except (schema_mod.SchemaError, ValueError, OSError):
        return False
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            return line.split()[0] in ("std_msgs/Header", "Header")
    return False


def header_stamp_ns(type_name: str, data: bytes) -> int | None:
    """The header stamp [ns] of a CDR little-endian message of ``type_name``, or None (no header,
    big-endian or short data, negative time)."""
    if len(data) < 12 or data[:2] != b"\x00\x01" or not starts_with_header(type_name):
        return None
    sec, nanosec = _STAMP_CDR.unpack_from(data, 4)
    if sec < 0 or nanosec >= 1_000_000_000:
        return None
    return sec * 1_000_000_000 + nanosec


class SimClockStamper:
    """Hold-and-stamp queue (see module docstring).

    Each method returns the list of released ``(topic, data, log_time_ns)`` in arrival order.

    Parameters
    ----------
    max_hold_ns : int
        Longest wall time [ns] a message waits for a later clock sample.
    history : int
        Clock samples kept for the lookup.
    max_held : int
        Messages held at most; beyond, the oldest are released with the last clock value.
    """

    def __init__(
        self, max_hold_ns: int = 500_000_000, history: int = 4096, max_held: int = 100_000
    ) -> None:
        self.max_hold_ns = int(max_hold_ns)
        self.history = int(history)
        self.max_held = int(max_held)
        self._src: list[int] = []  # source timestamps of clock samples [ns], ascending
        self._sim: list[int] = []  # their sim times [ns]
        # (src_ns, wall_ns, topic, data, header stamp or None); ``topic`` is any key of the caller
        self._held: deque[tuple[int, int, Hashable, bytes, int | None]] = deque()
        self._trimmed = False  # clock samples dropped from the lookup (history)

    @property
    def held(self) -> int:
        return len(self._held)

    def before_first_clock(self, src_ns: int) -> bool:
        """True when a message sent at ``src_ns`` precedes every clock sample received so far
        (its header stamp may then be used; module docstring)."""
        return not self._trimmed and (not self._src or int(src_ns) < self._src[0])

    def _stamp(self, src_ns: int, header_ns: int | None = None) -> int:
        k = bisect.bisect_right(self._src, src_ns) - 1
        if k < 0 and not self._trimmed and header_ns is not None and header_ns <= self._sim[0]:
            return header_ns  # sent before the first clock sample (module docstring)
        value = self._sim[max(k, 0)]
        # Clock samples lost between the two known around the message (the simulator's depth-1
        # clock writer overwrites them when frames come in a burst, as when fly answers every 8th
        # frame): a header stamp after the clock before and not after the clock after is the sim
        # time then in effect (a lockstep frame's topics carry their frame's stamp).
        if (
            header_ns is not None
            and 0 <= k < len(self._sim) - 1
            and value < header_ns <= self._sim[k + 1]
        ):
            return header_ns
        return value

    def on_clock(self, src_ns: int, sim_ns: int) -> list[tuple[Hashable, bytes, int]]:
        """A ``/clock`` sample sent at ``src_ns`` [ns, sender's system clock] carrying ``sim_ns``.

        The same sample may be given twice (the recorder feeds both its own ``/clock`` subscription
        and the recorded ``/clock`` messages: with a depth-1 clock writer either reader can miss a
        sample under load); the copy is ignored.  A sample older than the newest known is
        put in its place in the lookup (it is still the clock in effect at its source time)."""
        src_ns, sim_ns = int(src_ns), int(sim_ns)
        k = bisect.bisect_left(self._src, src_ns)
        while k < len(self._src) and self._src[k] == src_ns:
            if self._sim[k] == sim_ns:
                return []
            k += 1
        self._src.insert(k, src_ns)
        self._sim.insert(k, sim_ns)
        if len(self._src) > self.history:
            del self._src[: self.history // 2]
            del self._sim[: self.history // 2]
            self._trimmed = True
        newest = self._src[-1]
        out: list[tuple[Hashable, bytes, int]] = []
        keep: deque[tuple[int, int, Hashable, bytes, int | None]] = deque()
        for item in self._held:
            if item[0] < newest:
                out.append((item[2], item[3], self._stamp(item[0], item[4])))
            else:
                keep.append(item)
        self._held = keep
        return out

    def on_message(
        self,
        src_ns: int,
        wall_ns: int,
        topic: Hashable,
        data: bytes,
        header_ns: int | None = None,
    ) -> list[tuple[Hashable, bytes, int]]:
        """A data sample sent at ``src_ns``, arrived at wall time ``wall_ns``; ``header_ns`` its
        header stamp [ns] if it has one (used only if it was sent before the first clock
        sample)."""
        src_ns = int(src_ns)
        if self._src and src_ns < self._src[-1]:
            return [(topic, data, self._stamp(src_ns, header_ns))]
        self._held.append((src_ns, int(wall_ns), topic, bytes(data), header_ns))
        out: list[tuple[Hashable, bytes, int]] = []
        while len(self._held) > self.max_held:
            item = self._held.popleft()
            out.append((item[2], item[3], self._sim[-1] if self._sim else 0))
        return out

    def expire(self, wall_ns: int) -> list[tuple[Hashable, bytes, int]]:
        """Release messages held longer than ``max_hold_ns`` (stamped with the last clock
        value)."""
        if not self._sim:
            return []
        out: list[tuple[Hashable, bytes, int]] = []
        keep: deque[tuple[int, int, Hashable, bytes, int | None]] = deque()
        for item in self._held:
            if wall_ns - item[1] >= self.max_hold_ns:
                out.append((item[2], item[3], self._stamp(item[0], item[4])))
            else:
                keep.append(item)
        self._held = keep
        return out

    def drain(self) -> list[tuple[Hashable, bytes, int]]:
        """Release everything (at close); without any clock sample the stamp is 0."""
        out = [(i[2], i[3], self._stamp(i[0], i[4]) if self._sim else 0) for i in self._held]
        self._held.clear()
        return out
