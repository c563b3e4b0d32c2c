"""Compare live controller commands with recorded ones (the replay node's compare mode); pure.

A command message is reduced to a flat mapping ``{field path: float}`` (numbers, bools and numeric
arrays; strings and the header are skipped: they carry no command).  Live and recorded commands
are paired by their key: the message's ``(header.stamp [ns], header.frame_id)`` when it has a
header (a controller stamps its command with the state it answers and names itself in the frame
id, so the same state gives the same key), otherwise the order of arrival.
:func:`compare_commands` reports, per field, the largest absolute difference and the RMS difference
over the paired commands, and the commands left unpaired on either side.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any


def flatten(values: Any, prefix: str = "") -> dict[str, float]:
    """Flatten nested ``{name: value}`` (values: numbers, sequences, mappings) into
    ``{path: float}``."""
    out = {}
    if isinstance(values, dict):
        for k, v in values.items():
            if prefix == "" and k == "header":
                continue
            out.update(flatten(v, f"{prefix}{k}" if not prefix else f"{prefix}.{k}"))
    elif isinstance(values, bool):
        out[prefix] = float(values)
    elif isinstance(values, (int, float)):
        out[prefix] = float(values)
    elif isinstance(values, (list, tuple)):
        for i, v in enumerate(values):
            out.update(flatten(v, f"{prefix}[{i}]"))
    return out


@dataclass
class FieldDifference:
    """Largest and RMS absolute difference of one field over the paired commands."""

    max_abs: float = 0.0
    sum_sq: float = 0.0
    n: int = 0

    @property
    def rms(self) -> float:
        return math.sqrt(self.sum_sq / self.n) if self.n else 0.0


@dataclass
class CommandComparison:
    """Result of :func:`compare_commands` (``fields`` maps field path →
    :class:`FieldDifference`)."""

    paired: int = 0
    only_recorded: int = 0
    only_live: int = 0
    fields: dict[str, FieldDifference] = field(default_factory=dict)
    missing_fields: set[str] = field(default_factory=set)

    @property
    def max_abs(self) -> float:
        return max((f.max_abs for f in self.fields.values()), default=0.0)

    def within(self, tolerance: float) -> bool:
        """True when every paired field differs by at most ``tolerance`` and the field sets
        agree."""
        return self.paired > 0 and self.max_abs <= tolerance and not self.missing_fields

    def to_dict(self) -> dict[str, Any]:
        return {
            "paired": self.paired,
            "only_recorded": self.only_recorded,
            "only_live": self.only_live,
            "max_abs_difference": self.max_abs,
            "fields": {
                k: {"max_abs": v.max_abs, "rms": v.rms} for k, v in sorted(self.fields.items())
            },
            "missing_fields": sorted(self.missing_fields),
        }


def compare_commands(
    recorded: Sequence[tuple[Any, Mapping[str, Any]]],
    live: Sequence[tuple[Any, Mapping[str, Any]]],
) -> CommandComparison:
    """Pair and compare commands.

    Parameters
    ----------
    recorded, live : sequence of (key, mapping)
        ``key`` is the stamp [ns] or None (then pairing is by order); ``mapping`` is
        ``{field path: float}`` from :func:`flatten`.

    Returns
    -------
    CommandComparison
    """
    res = CommandComparison()
    use_keys = all(k is not None for k, _ in recorded) and all(k is not None for k, _ in live)
    if use_keys:
        rec: dict[Any, Mapping[str, Any]] = {}
        for k, v in recorded:
            rec.setdefault(k, v)
        liv: dict[Any, Mapping[str, Any]] = {}
        for k, v in live:
            liv.setdefault(k, v)
        keys = sorted(set(rec) & set(liv))
        res.only_recorded = len(set(rec) - set(liv))
        res.only_live = len(set(liv) - set(rec))
        pairs = [(rec[k], liv[k]) for k in keys]
    else:
        n = min(len(recorded), len(live))
        pairs = [(recorded[i][1], live[i][1]) for i in range(n)]
        res.only_recorded = len(recorded) - n
        res.only_live = len(live) - n
    for r, lv in pairs:
        res.paired += 1
        res.missing_fields |= set(r) ^ set(lv)
        for name in set(r) & set(lv):
            d = abs(r[name] - lv[name])
            fd = res.fields.setdefault(name, FieldDifference())
            fd.max_abs = max(fd.max_abs, d) if math.isfinite(d) else math.inf
            fd.sum_sq += d * d
            fd.n += 1
    return res
