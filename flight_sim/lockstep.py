"""Lockstep bookkeeping: the two pacing modes, participants and the per-frame barrier.

Each configured participant answers every frame whose stamp is a multiple of its own period (its
decimation; default every frame).  The frame is complete when every due, live participant has
answered with the frame's stamp.  A participant that has not answered within a wall-clock timeout
is reported by name and marked *timed out*: later frames no longer wait for it (the run continues
with its held commands and the failsafe) until it answers again, when it rejoins.

Rejoining
---------
A timed-out participant rejoins on its first answer stamped with the frame it timed out on or any
later one, **stale or current**: an answer proves it is alive again.  It is then awaited again from
the current frame on (if it is due now; else from its next due frame).  Only answering the current
frame would not do: with nothing else pacing the simulator, frames run as fast as the simulator can
step once everyone has timed out, so every answer of the late participant arrives after its frame
has gone, and it stayed "timed out" for the rest of the run while ~65 answers/s were refused as
stale (issue 18).  Answers older than the frame it timed out on may be samples that were under way
before it stalled and do not count.  Each rejoin is kept in :attr:`LockstepBarrier.rejoined` for
the caller to report.

Deferring
---------
An answer may name the participant's next due frame (:data:`NEXT_DUE_ENTRY`, the stamp [ns] of
that frame): the due frames before it are not awaited.  ``fly`` uses it: it records every frame
but has to hold the simulator only where a setpoint changes and every few frames (backpressure),
and a participant answering every frame was one more process woken, one more answer and one more
hop on the critical path of every frame (b747_bank_turn: flight 8.0 s of wall time for 4,101
frames on the quiet 2-core machine; bench_fly figures in docs/scenarios.md).  A deferral lasts
until the named frame, an answer without the entry, or a reset.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

from flight_sim.commands import ACCEPTED, FUTURE, STALE
from flight_sim.simtime import NS_PER_S

#: Pacing modes: ``lockstep`` advances when every due participant answered; ``realtime`` on
#: wall-clock deadlines.

#: The one JointState entry (name) of a lockstep answer that is no plant channel: its ``position``
#: is the stamp [ns] of the next frame the participant will answer (module docstring,
#: "Deferring").  The stamp is a whole number of ns, exact in a float64 below 2**53 ns (104 days).
NEXT_DUE_ENTRY = "lockstep.next_due_ns"


@dataclass(frozen=True)
class Participant:
    """One lockstep participant: a controller name and its period in frames (1 = every frame)."""

    name: str
    every_frames: int = 1

    def __post_init__(self) -> None:
        if not self.name or any(c.isspace() for c in self.name):
            raise ValueError(f"participant name must be a non-empty word, got {self.name!r}")
        if self.every_frames < 1:
            raise ValueError(
                f"participant {self.name}: every_frames must be >= 1, got {self.every_frames}"
            )


def parse_participants(specs: Iterable[str], frame_ns: int) -> tuple[Participant, ...]:
    """Parse lockstep participant specs ``"name"`` or ``"name@RATE_HZ"``.

    Parameters
    ----------
    specs : sequence of str
    frame_ns : int
        Frame period [ns]; a participant's period ``1/RATE_HZ`` must be a whole number of frames.

    Returns
    -------
    tuple of Participant

    Raises
    ------
    ValueError
        naming the bad spec and what is allowed.
    """
    out = []
    seen = set()
    for spec in specs:
        if not isinstance(spec, str) or not spec.strip():
            raise ValueError(f"lockstep participant {spec!r}: must be 'name' or 'name@rate_hz'")
        name, _, rate = spec.strip().partition("@")
        every = 1
        if rate:
            try:
                rate_hz = float(rate)
            except ValueError:
                raise ValueError(
                    f"lockstep participant {spec!r}: rate {rate!r} is not a number"
                ) from None
            if not (rate_hz > 0.0 and math.isfinite(rate_hz)):
                raise ValueError(f"lockstep participant {spec!r}: rate must be > 0 Hz")
            period_ns = NS_PER_S / rate_hz
            every = int(round(period_ns / frame_ns))
            if every < 1 or abs(every * frame_ns - period_ns) > 1.0:
                raise ValueError(
                    f"lockstep participant {spec!r}: period {period_ns * 1e-9:g} s must be a "
                    "whole "
                    f"multiple of the frame period {frame_ns * 1e-9:g} s"
                )
        if name in seen:
            raise ValueError(f"lockstep participant {name!r} listed twice")
        seen.add(name)
        out.append(Participant(name, every))
    return tuple(out)


class LockstepBarrier:
    """Which participants answered the current frame; who is late; who timed out (see module
    doc)."""

    def __init__(self, participants: Iterable[Participant] = ()) -> None:
        self.participants = tuple(participants)
        self._by_name = {p.name: p for p in self.participants}
        self.frame_index = 0
        self.stamp_ns = 0
        self._waiting: set[str] = set()
        self.timed_out: set[str] = set()
        self.timeout_counts = {p.name: 0 for p in self.participants}
        self.rejoin_counts = {p.name: 0 for p in self.participants}
        # name -> stamp [ns] of the frame it timed out on; answers from then on rejoin it
        self._timed_out_at_ns: dict[str, int] = {}
        #: (name, stamp of the answer that rejoined it [ns]) since the caller last cleared it
        self.rejoined: list[tuple[str, int]] = []
        # name -> stamp [ns] before which its due frames are not awaited ("Deferring")
        self._next_due_ns: dict[str, int] = {}
        self.protocol_errors: dict[str, int] = {}
        self.frame_open_wall_s = 0.0

    def is_participant(self, name: str) -> bool:
        return name in self._by_name

    def open(self, frame_index: int, stamp_ns: int, wall_s: float = 0.0) -> None:
        """Start waiting for frame ``frame_index`` with stamp ``stamp_ns``."""
        self.frame_index = int(frame_index)
        self.stamp_ns = int(stamp_ns)
        self.frame_open_wall_s = wall_s
        self._waiting = {
            p.name
            for p in self.participants
            if self.frame_index % p.every_frames == 0
            and p.name not in self.timed_out
            and self.stamp_ns >= self._next_due_ns.get(p.name, 0)
        }

    def due(self, name: str) -> bool:
        """True if ``name`` is expected to answer the current frame (live or timed out)."""
        p = self._by_name.get(name)
        return (
            p is not None
            and self.frame_index % p.every_frames == 0
            and self.stamp_ns >= self._next_due_ns.get(name, 0)
        )

    def answer(self, name: str, stamp_ns: int, next_due_ns: int | None = None) -> str:
        """Record an answer; returns ACCEPTED, STALE or FUTURE (non-participants: always
        ACCEPTED).  ``next_due_ns``: the stamp [ns] of the next frame ``name`` will answer (module
        docstring, "Deferring"); taken from an accepted answer of a participant only, and None
        ends a deferral."""
        if stamp_ns > self.stamp_ns:
            self.protocol_errors[name] = self.protocol_errors.get(name, 0) + 1
            return FUTURE
        if stamp_ns < self.stamp_ns:
            if name in self.timed_out and stamp_ns >= self._timed_out_at_ns.get(name, 0):
                self._rejoin(name, stamp_ns)
                if self.due(name):
                    self._waiting.add(name)  # awaited from this frame on again
            return STALE
        self._waiting.discard(name)
        if name in self._by_name:
            if next_due_ns is not None and next_due_ns > stamp_ns:
                self._next_due_ns[name] = int(next_due_ns)
            else:
                self._next_due_ns.pop(name, None)
        if name in self.timed_out:
            self._rejoin(name, stamp_ns)
        return ACCEPTED

    def _rejoin(self, name: str, stamp_ns: int) -> None:
        self.timed_out.discard(name)
        self._timed_out_at_ns.pop(name, None)
        if name in self.rejoin_counts:
            self.rejoin_counts[name] += 1
            if len(self.rejoined) < 64:  # bounded if the caller never reports
                self.rejoined.append((name, int(stamp_ns)))

    @property
    def complete(self) -> bool:
        return not self._waiting

    def awaited(self, name: str) -> bool:
        """True if the current frame still waits for ``name``'s answer."""
        return name in self._waiting

    @property
    def waiting(self) -> tuple[str, ...]:
        """Names still awaited for this frame, sorted."""
        return tuple(sorted(self._waiting))

    def expire(self, wall_s: float, timeout_s: float) -> tuple[str, ...]:
        """Give up on late participants if ``timeout_s`` of wall time passed; returns their
        names."""
        if self._waiting and wall_s - self.frame_open_wall_s >= timeout_s:
            late = self.waiting
            for name in late:
                self.timed_out.add(name)
                self._timed_out_at_ns[name] = self.stamp_ns
                self.timeout_counts[name] += 1
            self._waiting.clear()
            return late
        return ()
