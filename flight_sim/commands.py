"""Command bookkeeping of the simulator: results of a command, the held value of each channel, and
the bounded counters of refused commands.

A command is a set of ``(channel, value)`` pairs with a stamp (the sim time of the state it
answers) and a source (the answering controller's name).  Values are held (zero-order hold) until
the next command of that channel; a channel whose last command is older than the command timeout of
sim time falls back to its neutral value (failsafe) until a fresh command arrives.  The rules that
use these records are in :class:`flight_sim.simulation.Simulation`.
"""

from collections.abc import Iterable
from dataclasses import dataclass

#: Results of :meth:`flight_sim.simulation.Simulation.command`.  ``duplicate_channel``: one channel
#: named twice in one command (``[elevator, elevator]``: which value was meant is unknown, so the
#: whole command is refused rather than letting the last one win).
ACCEPTED, STALE, FUTURE, UNKNOWN_CHANNEL, NOT_FINITE, DUPLICATE_CHANNEL = (
    "accepted",
    "stale",
    "future",
    "unknown_channel",
    "not_finite",
    "duplicate_channel",
)
#: Refusal of the simulator node's per-sender admission (:class:`Admission`), before parsing.
OVER_BUDGET = "over_budget"


@dataclass
class ChannelState:
    """Held command of one channel (mutable bookkeeping)."""

    value: float
    stamp_ns: int = -1  # stamp of the last accepted command; -1: never commanded
    source: str = ""
    failsafe: bool = False


class RejectionCounts(dict[tuple[str, str], int]):
    """Refused commands counted by ``(source, reason)`` -> count, with a bounded number of sources.

    Distinct sources are counted by name up to :attr:`MAX_COUNTED_SOURCES`; later new names are
    counted as ``"<other>"`` (a hostile sender inventing a new frame_id per message must not grow
    memory and the diagnostics without bound).
    """

    MAX_COUNTED_SOURCES = 32

    def count(self, source: str, reason: str) -> str:
        """Count one refused command of ``source`` for ``reason``; returns ``reason``."""
        key = (source, reason)
        if key not in self:
            sources = {s for s, _ in self}
            if source not in sources and len(sources) >= self.MAX_COUNTED_SOURCES:
                key = ("<other>", reason)
        self[key] = self.get(key, 0) + 1
        return reason


class Admission:
    """Per-sender admission of command samples, frame by frame (the simulator node's intake).

    Every sample is first attributed to its sender (``header.frame_id``) and stamp; a participant's
    answer that the barrier still awaits (``priority``) is always admitted.  Anything else counts
    against its sender's budget of :attr:`MAX_PER_FRAME` samples per frame, and a frame admits
    samples of at most :attr:`MAX_SOURCES` senders; the rest is refused as ``over_budget``
    without being parsed.  A controller sends one command per frame, so the budget never touches
    a well-behaved sender; a flood (290,000 samples in 10 s in issue 18, which cut lockstep from
    390 to 21 frames/s) then costs a peek at a header per sample instead of a full parse, and
    cannot starve a participant's answer behind it.
    """

    MAX_PER_FRAME = 4
    MAX_SOURCES = 32

    def __init__(self) -> None:
        self._frame = -1
        self._counts: dict[str, int] = {}

    def admit(self, source: str, frame_index: int, priority: bool) -> bool:
        """True if the sample of ``source`` arriving during frame ``frame_index`` is to be
        handled; ``priority``: an answer the barrier awaits (always admitted, not counted)."""
        if frame_index != self._frame:
            self._frame = frame_index
            self._counts.clear()
        if priority:
            return True
        n = self._counts.get(source, 0)
        if n >= self.MAX_PER_FRAME or (n == 0 and len(self._counts) >= self.MAX_SOURCES):
            return False
        self._counts[source] = n + 1
        return True


class SenderLog:
    """The sender behind each participant's name (``header.frame_id``), per participant.

    A DDS writer numbers its samples 1, 2, 3, … (the publication sequence number the receiving
    side sees), so the samples one writer sends under a name carry rising numbers.  A number that
    does not rise means that another writer answers under the name (an impostor, or a second copy
    of the controller) or that the participant restarted: :meth:`note` reports it, counted in
    :attr:`changes`.  A number that jumps by more than one means samples of that writer that never
    reached the simulator (a controller's writer sends nothing but its answers): counted in
    :attr:`lost`.  :attr:`gid` holds the publisher GID the graph gives for the node of that
    name (the message info of a Jazzy rclpy callback carries no GID, so it is looked up by node
    name: :meth:`note_gid`).
    """

    def __init__(self, names: Iterable[str]) -> None:
        names = list(names)
        self.last_seq: dict[str, int | None] = {n: None for n in names}
        self.changes = {n: 0 for n in names}
        self.lost = {n: 0 for n in names}
        self.gid = {n: "" for n in names}

    def note(self, name: str, seq: int | None) -> int | None:
        """One sample of ``name`` with publication sequence number ``seq``; returns the number
        of the previous sample if the sender changed, else None (also for non-participants and
        unknown numbers)."""
        if seq is None or name not in self.last_seq:
            return None
        last = self.last_seq[name]
        self.last_seq[name] = seq
        if last is not None and seq <= last:
            self.changes[name] += 1
            return last
        if last is not None:
            self.lost[name] += seq - last - 1
        return None

    def note_gid(self, name: str, gid: str) -> str | None:
        """The graph's GID for the node named ``name``; returns the previous one when it changed
        (a new process under the name), else None."""
        if name not in self.gid:
            return None
        last = self.gid[name]
        self.gid[name] = gid
        if last and gid and gid != last:
            self.changes[name] += 1
            return last
        return None
