"""Counting what a recorder never received, from the DDS publication sequence numbers (pure; no
ROS).

Every DDS writer numbers its samples 1, 2, 3, ... (``MessageInfo``
``publication_sequence_number`` in rclpy).  A sample that never reaches the recorder's
subscription (the publisher's history overwrote it before the recorder acknowledged it, the
subscription's own queue overflowed, a best-effort sample dropped) leaves a hole in that
sequence.  rclpy does not tell which publisher a sample came from, so on a topic with several
publishers the samples are assigned to *streams*: a sample continues the stream whose last number
is the largest one below its own (one publisher's samples arrive in order); a sample that continues
none, or whose hole would be explained by a publisher not seen yet (fewer streams than the graph's
publishers), starts a stream.  The first sample of a stream counts no hole: what a publisher sent
before the recorder matched it is not recorded by any recorder (rosbag2 included).

With one publisher the count is exact.  With several publishing at equal rates (the controllers on
``/actuator_cmd``) the assignment can swap two streams, which still counts every hole once as
long as the holes are shorter than the distance between the streams' numbers; it may count a hole
that is not there only when a publisher restarts (numbers from 1 again) while another one stalls.
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass

#: rmw's "sequence numbers not supported" value (RMW_MESSAGE_INFO_SEQUENCE_NUMBER_UNSUPPORTED).
UNSUPPORTED = 2**64 - 1


@dataclass
class Gaps:
    """Holes of one connection: ``gaps`` runs of missing samples, ``lost`` samples in them."""

    gaps: int = 0
    lost: int = 0


class GapCounter:
    """Per-key (a topic and type) hole count; see the module docstring."""

    def __init__(self) -> None:
        self._streams: dict[Hashable, list[int]] = {}  # key -> last number of each stream
        self.counts: dict[Hashable, Gaps] = {}

    def observe(self, key: Hashable, seq: int | None, publishers: int = 1) -> int:
        """One received sample of ``key`` numbered ``seq`` (None or unsupported: ignored) with
        ``publishers`` publishers of it in the graph; returns the samples found missing before
        it."""
        if seq is None or seq <= 0 or seq >= UNSUPPORTED:
            return 0
        streams = self._streams.setdefault(key, [])
        best = -1
        for i, last in enumerate(streams):
            if last < seq and (best < 0 or last > streams[best]):
                best = i
        if best < 0 or (seq - streams[best] > 1 and len(streams) < max(publishers, 1)):
            streams.append(seq)
            # a publisher that left (or restarted) keeps no stream for ever: the most recent ones
            del streams[: max(0, len(streams) - max(publishers, 1) - 2)]
            return 0
        missed = seq - streams[best] - 1
        streams[best] = seq
        if missed:
            g = self.counts.setdefault(key, Gaps())
            g.gaps += 1
            g.lost += missed
        return missed

    def summary(self) -> dict[Hashable, Gaps]:
        """``{key: Gaps}`` of the keys with any hole."""
        return {k: v for k, v in self.counts.items() if v.gaps}
