"""Position limits and neutral value of one actuator channel: the one type every plant's
``channel_limits`` returns and the simulator clips commands with (:mod:`flight_sim.simulation`).

A small module of its own so that plants can build limits without importing the simulator.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt


@dataclass(frozen=True)
class ChannelLimits:
    """Limits and neutral value of one actuator channel.

    Attributes
    ----------
    name : str
        Channel name (a plant ``INPUT_NAMES`` entry).
    min_value, max_value : float
        Position limits in the channel's unit (rad, fraction, rad/s, N); ±inf = unbounded.
    neutral : float
        Value used before any command and in failsafe (normally the trim value), channel unit.
    """

    name: str
    min_value: float = -math.inf
    max_value: float = math.inf
    neutral: float = 0.0

    def __post_init__(self) -> None:
        if not self.name:
            raise ValueError("ChannelLimits.name must be a non-empty string")
        if (
            math.isnan(self.min_value)
            or math.isnan(self.max_value)
            or self.min_value > self.max_value
        ):
            raise ValueError(
                f"channel {self.name}: min_value {self.min_value} must be <= max_value "
                f"{self.max_value}"
            )
        if not math.isfinite(self.neutral):
            raise ValueError(f"channel {self.name}: neutral must be finite, got {self.neutral}")


def unbounded_limits(
    names: Sequence[str], neutral: Sequence[float] | npt.NDArray[np.float64]
) -> tuple[ChannelLimits, ...]:
    """One unbounded :class:`ChannelLimits` per name, neutral from ``neutral`` (same order)."""
    names = tuple(names)
    if len(neutral) != len(names):
        raise ValueError(
            f"neutral must have {len(names)} entries ({', '.join(names)}), got {len(neutral)}"
        )
    return tuple(
        ChannelLimits(name, neutral=float(v)) for name, v in zip(names, neutral, strict=True)
    )


def box_limits(
    names: Sequence[str],
    lower: Sequence[float] | npt.NDArray[np.float64],
    upper: Sequence[float] | npt.NDArray[np.float64],
    neutral: Sequence[float] | npt.NDArray[np.float64],
) -> tuple[ChannelLimits, ...]:
    """:class:`ChannelLimits` of each name with position limits ``lower[i]..upper[i]`` and
    ``neutral[i]``."""
    names = tuple(names)
    if not len(lower) == len(upper) == len(neutral) == len(names):
        raise ValueError(
            f"lower, upper and neutral must have {len(names)} entries ({', '.join(names)})"
        )
    return tuple(
        ChannelLimits(n, float(lo), float(hi), float(v))
        for n, lo, hi, v in zip(names, lower, upper, neutral, strict=True)
    )
