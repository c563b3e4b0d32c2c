"""Command bookkeeping of the simulator: results of a command, the held value of each channel, and
the bounded counters of refused commands.

A command is a set of ``(channel, value)`` pairs with a stamp (the sim time of the state it
answers) and a source (the answering controller's name).  Values are held (zero-order hold) until
the next command of that channel; a channel whose last command is older than the command timeout of
sim time falls back to its neutral value (failsafe) until a fresh command arrives.  The rules that
use these records are in :class:`flight_sim.simulation.Simulation`.
"""

from dataclasses import dataclass

#: Results of :meth:`flight_sim.simulation.Simulation.command`.
ACCEPTED, STALE, FUTURE, UNKNOWN_CHANNEL, NOT_FINITE = (
    "accepted",
    "stale",
    "future",
    "unknown_channel",
    "not_finite",
)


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
