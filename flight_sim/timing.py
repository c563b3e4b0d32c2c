"""Timing statistics of a simulation run: rolling percentiles (latency, compute time) and tick
counts."""

import math
from dataclasses import dataclass, field

import numpy as np


class RollingStats:
    """Count, maximum and percentiles of every sample since the last reset (latency / compute time)
    [s].

    Exact (``numpy.percentile`` of the stored samples) up to :attr:`EXACT_SAMPLES` samples; beyond
    that the percentiles come from a histogram with logarithmic bins of relative width
    :attr:`RESOLUTION` (0.5 %) between :attr:`LOW_S` and :attr:`HIGH_S`, so a query costs the same
    after an hour as after a second (the simulator answers them in the slack of its real-time loop:
    a percentile of 45,000 stored samples took ~0.6 ms, enough to make the next 4 ms frame late)
    and memory stays fixed.  Histogram percentiles are the geometric centre of the bin holding the
    rank, i.e. within ±0.25 % of the exact value.
    """

    EXACT_SAMPLES = 1000
    RESOLUTION = 0.005
    LOW_S = 1e-7
    HIGH_S = 1e3

    def __init__(self) -> None:
        self._inv_log_step = 1.0 / math.log1p(self.RESOLUTION)
        self._bins = int(math.ceil(math.log(self.HIGH_S / self.LOW_S) * self._inv_log_step)) + 1
        self._counts = np.zeros(self._bins, dtype=np.int64)
        self._exact: list[float] = []
        self.count = 0
        self.max = 0.0

    def add(self, value: float) -> None:
        value = float(value)
        if len(self._exact) < self.EXACT_SAMPLES:
            self._exact.append(value)
        k = int(math.log(value / self.LOW_S) * self._inv_log_step) if value > self.LOW_S else 0
        self._counts[min(k, self._bins - 1)] += 1
        self.count += 1
        if value > self.max:
            self.max = value

    def percentile(self, pct: float) -> float:
        """The ``pct`` percentile (0..100) [s]; NaN without samples."""
        if self.count == 0:
            return math.nan
        if self.count <= self.EXACT_SAMPLES:
            return float(np.percentile(self._exact, pct))
        rank = max(1, int(math.ceil(pct / 100.0 * self.count)))
        k = int(np.searchsorted(np.cumsum(self._counts), rank))
        return min(self.LOW_S * (1.0 + self.RESOLUTION) ** (k + 0.5), self.max)

    def reset(self) -> None:
        self._counts[:] = 0
        self._exact.clear()
        self.count = 0
        self.max = 0.0


@dataclass
class TickStats:
    """Real-time tick accounting: ticks run, ticks missed (a tick started after its successor was
    due)."""

    ticks: int = 0
    missed: int = 0
    overruns: int = 0
    compute: RollingStats = field(default_factory=RollingStats)
