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
does not.  Messages that arrived before any ``/clock`` get the first clock value; messages held
longer than ``max_hold_ns`` of wall time (the clock stopped) get the last value known.
"""

from __future__ import annotations

import bisect
from collections import deque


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
        self._held: deque[tuple[int, int, str, bytes]] = deque()  # (src_ns, wall_ns, topic, data)

    @property
    def held(self) -> int:
        return len(self._held)

    def _stamp(self, src_ns: int) -> int:
        k = bisect.bisect_right(self._src, src_ns) - 1
        return self._sim[max(k, 0)]

    def on_clock(self, src_ns: int, sim_ns: int) -> list[tuple[str, bytes, int]]:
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
        newest = self._src[-1]
        out: list[tuple[str, bytes, int]] = []
        keep: deque[tuple[int, int, str, bytes]] = deque()
        for item in self._held:
            if item[0] < newest:
                out.append((item[2], item[3], self._stamp(item[0])))
            else:
                keep.append(item)
        self._held = keep
        return out

    def on_message(
        self, src_ns: int, wall_ns: int, topic: str, data: bytes
    ) -> list[tuple[str, bytes, int]]:
        """A data sample sent at ``src_ns``, arrived at wall time ``wall_ns``."""
        src_ns = int(src_ns)
        if self._src and src_ns < self._src[-1]:
            return [(topic, data, self._stamp(src_ns))]
        self._held.append((src_ns, int(wall_ns), topic, bytes(data)))
        out = []
        while len(self._held) > self.max_held:
            item = self._held.popleft()
            out.append((item[2], item[3], self._sim[-1] if self._sim else 0))
        return out

    def expire(self, wall_ns: int) -> list[tuple[str, bytes, int]]:
        """Release messages held longer than ``max_hold_ns`` (stamped with the last clock
        value)."""
        if not self._sim:
            return []
        out: list[tuple[str, bytes, int]] = []
        keep: deque[tuple[int, int, str, bytes]] = deque()
        for item in self._held:
            if wall_ns - item[1] >= self.max_hold_ns:
                out.append((item[2], item[3], self._stamp(item[0])))
            else:
                keep.append(item)
        self._held = keep
        return out

    def drain(self) -> list[tuple[str, bytes, int]]:
        """Release everything (at close); without any clock sample the stamp is 0."""
        out = [(i[2], i[3], self._stamp(i[0]) if self._sim else 0) for i in self._held]
        self._held.clear()
        return out
