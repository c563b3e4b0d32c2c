"""Setpoint schedules of a scenario and the recorded signals they refer to (see
:mod:`flight_sim.scenario`).

Schedules
---------
A schedule is a sequence of segments flown one after the other from t = 0, starting at ``initial``
(default 0).  Each segment lasts ``duration_s`` (the last one may omit it: it lasts to the end):

* ``hold``: keep the present value;
* ``step``: jump to ``value`` at the segment start and keep it;
* ``ramp``: go linearly from the present value to ``value`` over the segment;
* ``doublet``: ``+amplitude`` for the first half of the segment, ``−amplitude`` for the second
  half, then back to the value before the doublet (a zero-mean pulse pair, the classic
  identification input).

``offset_from`` (a signal name, or one per component for vector setpoints; ``null`` entries = none)
makes every value relative to that signal's value in the first recorded frame (t = 0), e.g. a pitch
step of +2° from the trim attitude or an altitude step of +100 m from the initial altitude.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

#: Recorded signals (columns of :class:`Recording`), with units.
SIGNAL_NAMES = (
    "phi_rad",
    "theta_rad",
    "psi_rad",
    "p_radps",
    "q_radps",
    "r_radps",
    "airspeed_mps",
    "alpha_rad",
    "beta_rad",
    "mach",
    "qbar_pa",
    "altitude_m",
    "gamma_rad",
    "chi_rad",
    "north_m",
    "east_m",
    "down_m",
)
SIGNAL_UNITS = (
    "rad",
    "rad",
    "rad",
    "rad/s",
    "rad/s",
    "rad/s",
    "m/s",
    "rad",
    "rad",
    "-",
    "Pa",
    "m",
    "rad",
    "rad",
    "m",
    "m",
    "m",
)
SIGNAL_INDEX = {name: i for i, name in enumerate(SIGNAL_NAMES)}

#: Setpoint message types the launcher can publish: name -> number of components.
SETPOINT_TYPES = {"float64": 1, "point": 3, "vector3": 3}
SEGMENT_KINDS = ("hold", "step", "ramp", "doublet")


def is_angular(signal: str) -> bool:
    """True for a signal in radians or radians per second (thresholds written in degrees in
    YAML)."""
    return signal.endswith("_rad") or signal.endswith("_radps")


@dataclass(frozen=True)
class Segment:
    """One schedule segment (see the module docstring).

    Attributes
    ----------
    kind : "hold" | "step" | "ramp" | "doublet"
    duration_s : float     length [s]; ``inf`` for an open last segment
    value : tuple          target of step/ramp (one entry per component, SI/radians)
    amplitude : tuple      doublet amplitude (one entry per component)
    """

    kind: str
    duration_s: float
    value: tuple[float, ...] = ()
    amplitude: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if self.kind not in SEGMENT_KINDS:
            raise ValueError(
                f"segment kind {self.kind!r} is not one of {', '.join(SEGMENT_KINDS)}"
            )
        if not self.duration_s > 0.0:
            raise ValueError(f"segment duration_s must be > 0, got {self.duration_s!r}")
        if self.kind in ("step", "ramp") and not self.value:
            raise ValueError(f"a {self.kind} segment needs a value")
        if self.kind == "ramp" and math.isinf(self.duration_s):
            raise ValueError("a ramp segment needs a finite duration_s")
        if self.kind == "doublet" and (not self.amplitude or math.isinf(self.duration_s)):
            raise ValueError("a doublet segment needs an amplitude and a finite duration_s")


@dataclass(frozen=True)
class Schedule:
    """A piecewise setpoint history: ``initial`` then ``segments`` one after the other from t = 0.

    ``value_at(t_s)`` returns an array (n,) in SI/radians (without the run's offsets).
    """

    initial: tuple[float, ...]
    segments: tuple[Segment, ...]

    def __post_init__(self) -> None:
        n = len(self.initial)
        if n < 1:
            raise ValueError("schedule initial value must have at least one component")
        for k, seg in enumerate(self.segments):
            for name in ("value", "amplitude"):
                v = getattr(seg, name)
                if v and len(v) != n:
                    raise ValueError(
                        f"segment {k}: {name} has {len(v)} components, the setpoint has {n}"
                    )
            if math.isinf(seg.duration_s) and k != len(self.segments) - 1:
                raise ValueError(f"segment {k}: only the last segment may omit duration_s")

    @property
    def size(self) -> int:
        return len(self.initial)

    @property
    def end_s(self) -> float:
        """End of the last finite segment [s] (``inf`` if the last is open)."""
        return float(sum(s.duration_s for s in self.segments))

    def value_at(self, t_s: float) -> npt.NDArray[np.float64]:
        """Setpoint at sim time ``t_s`` [s] (before t = 0: the initial value)."""
        v = np.array(self.initial, dtype=float)
        start = 0.0
        for seg in self.segments:
            end = start + seg.duration_s
            if t_s < start:
                break
            inside = t_s < end
            if seg.kind == "step":
                v = np.array(seg.value, dtype=float)
            elif seg.kind == "ramp":
                target = np.array(seg.value, dtype=float)
                if inside:
                    return v + (target - v) * ((t_s - start) / seg.duration_s)
                v = target
            elif seg.kind == "doublet" and inside:
                a = np.array(seg.amplitude, dtype=float)
                return v + a if t_s < start + 0.5 * seg.duration_s else v - a
            if inside:
                break
            start = end
        return v

    def values(self, t_s: npt.ArrayLike) -> npt.NDArray[np.float64]:
        """``value_at`` over an array of times: array (N, n)."""
        return np.array([self.value_at(t) for t in np.asarray(t_s, dtype=float)]).reshape(
            -1, self.size
        )


@dataclass(frozen=True)
class SetpointSpec:
    """A setpoint topic driven by the launcher.

    Attributes
    ----------
    name : str          id used by criteria
    topic : str         ROS topic (relative names resolve in the launcher's namespace)
    msg_type : str      "float64" (std_msgs/Float64) | "point" (geometry_msgs/PointStamped) |
                        "vector3" (geometry_msgs/Vector3Stamped)
    frame_id : str      header.frame_id of the stamped types (which frame the vector is in)
    schedule : Schedule values in SI/radians
    offset_from : tuple one signal name (or "") per component; see the module docstring
    """

    name: str
    topic: str
    msg_type: str
    schedule: Schedule
    frame_id: str = ""
    offset_from: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        if self.msg_type not in SETPOINT_TYPES:
            raise ValueError(
                f"setpoint {self.name}: type {self.msg_type!r} is not one of "
                f"{', '.join(SETPOINT_TYPES)}"
            )
        n = SETPOINT_TYPES[self.msg_type]
        if self.schedule.size != n:
            raise ValueError(
                f"setpoint {self.name}: a {self.msg_type} setpoint has {n} components, "
                f"the schedule has {self.schedule.size}"
            )
        if self.offset_from and len(self.offset_from) != n:
            raise ValueError(f"setpoint {self.name}: offset_from needs {n} entries")
        for s in self.offset_from:
            if s and s not in SIGNAL_INDEX:
                raise ValueError(
                    f"setpoint {self.name}: offset_from {s!r} is not a signal "
                    f"({', '.join(SIGNAL_NAMES)})"
                )

    def offsets(
        self, first_sample: Sequence[float] | npt.NDArray[np.float64]
    ) -> npt.NDArray[np.float64]:
        """Offsets (n,) from the first recorded frame ``first_sample`` (array
        (len(SIGNAL_NAMES),))."""
        out = np.zeros(self.schedule.size)
        for i, s in enumerate(self.offset_from):
            if s:
                out[i] = first_sample[SIGNAL_INDEX[s]]
        return out

    def value_at(self, t_s: float, offsets: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        return self.schedule.value_at(t_s) + offsets
