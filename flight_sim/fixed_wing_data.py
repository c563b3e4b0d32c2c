"""Value types of the fixed-wing plant (:class:`flight_sim.fixed_wing.FixedWingPlant`) and its
vehicle file: actuator position and rate limits (:class:`ActuatorLimits`), the validity range of
the aerodynamic data and its report (:class:`ValidityRange`, :class:`ValidityStatus`) and the
nominal flight condition (:class:`NominalCondition`)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from flight_sim.aero.base import (
    CONTROL_NAMES,
    CONTROL_UNITS,
)

#: A float64 array (state, inputs, 3-vectors); the shapes are in each docstring.
_F64 = npt.NDArray[np.float64]


@dataclass(frozen=True)
class ActuatorLimits:
    """Position and rate limits of the four fixed-wing channels (order :data:`CONTROL_NAMES`).

    Attributes
    ----------
    lower, upper : tuple of 4 floats   position limits [rad, rad, rad, -] (lower < upper)
    rate : tuple of 4 floats           rate limits [rad/s, rad/s, rad/s, 1/s] (> 0; inf = none)
    """

    lower: tuple[float, ...]
    upper: tuple[float, ...]
    rate: tuple[float, ...]

    def __post_init__(self) -> None:
        for name in ("lower", "upper", "rate"):
            value = tuple(float(v) for v in getattr(self, name))
            if len(value) != 4 or any(math.isnan(v) for v in value):
                raise ValueError(
                    f"ActuatorLimits.{name} must be 4 numbers, got {getattr(self, name)!r}"
                )
            object.__setattr__(self, name, value)
        for i, ch in enumerate(CONTROL_NAMES):
            if not (
                math.isfinite(self.lower[i])
                and math.isfinite(self.upper[i])
                and self.lower[i] < self.upper[i]
            ):
                raise ValueError(
                    f"ActuatorLimits {ch}: need finite lower < upper, "
                    f"got [{self.lower[i]}, {self.upper[i]}]"
                )
            if not self.rate[i] > 0.0:
                raise ValueError(f"ActuatorLimits {ch}: rate must be > 0, got {self.rate[i]}")

    def apply(
        self,
        u_cmd: Sequence[float] | _F64,
        u_prev: Sequence[float] | _F64,
        dt_s: float,
        out: _F64 | None = None,
    ) -> _F64:
        """Deflections after one step of ``dt_s`` [s]: rate-limited from ``u_prev``, then
        position-limited.

        Returns ``out`` (4,) (allocated when not given); pure in its arguments.
        """
        if out is None:
            out = np.empty(4)
        for i in range(4):
            d = u_cmd[i] - u_prev[i]
            step = self.rate[i] * dt_s
            if d > step:
                d = step
            elif d < -step:
                d = -step
            out[i] = min(max(u_prev[i] + d, self.lower[i]), self.upper[i])
        return out

    def violations(self, u: Sequence[float] | _F64) -> list[str]:
        """Text of every channel of ``u`` outside its position limit (empty when all inside)."""
        out = []
        for i, ch in enumerate(CONTROL_NAMES):
            unit_deg = CONTROL_UNITS[i] == "rad"
            if not self.lower[i] <= u[i] <= self.upper[i]:
                if unit_deg:
                    out.append(
                        f"{ch} {math.degrees(u[i]):.2f} deg outside "
                        f"[{math.degrees(self.lower[i]):.1f}, "
                        f"{math.degrees(self.upper[i]):.1f}] deg"
                    )
                else:
                    out.append(f"{ch} {u[i]:.3f} outside [{self.lower[i]:g}, {self.upper[i]:g}]")
        return out


@dataclass(frozen=True)
class ValidityRange:
    """Range of the aerodynamic data: α, β [rad], Mach [-]; the plant adds the atmosphere-table
    altitude."""

    alpha_min_rad: float
    alpha_max_rad: float
    beta_min_rad: float
    beta_max_rad: float
    mach_min: float
    mach_max: float

    def __post_init__(self) -> None:
        for name in (
            "alpha_min_rad",
            "alpha_max_rad",
            "beta_min_rad",
            "beta_max_rad",
            "mach_min",
            "mach_max",
        ):
            value = getattr(self, name)
            if not math.isfinite(value):
                raise ValueError(f"ValidityRange.{name} must be finite, got {value!r}")
        if not (
            self.alpha_min_rad < self.alpha_max_rad
            and self.beta_min_rad < self.beta_max_rad
            and 0.0 <= self.mach_min < self.mach_max
        ):
            raise ValueError(
                "ValidityRange: need alpha_min < alpha_max, beta_min < beta_max, "
                "0 <= mach_min < mach_max"
            )

    def violations(self, alpha_rad: float, beta_rad: float, mach: float) -> list[str]:
        """Text of every limit that (α [rad], β [rad], M) leaves; empty list inside."""
        out = []
        if not self.alpha_min_rad <= alpha_rad <= self.alpha_max_rad:
            out.append(
                f"alpha {math.degrees(alpha_rad):.2f} deg outside "
                f"[{math.degrees(self.alpha_min_rad):.1f}, "
                f"{math.degrees(self.alpha_max_rad):.1f}] deg"
            )
        if not self.beta_min_rad <= beta_rad <= self.beta_max_rad:
            out.append(
                f"beta {math.degrees(beta_rad):.2f} deg outside "
                f"[{math.degrees(self.beta_min_rad):.1f}, "
                f"{math.degrees(self.beta_max_rad):.1f}] deg"
            )
        if not self.mach_min <= mach <= self.mach_max:
            out.append(f"Mach {mach:.3f} outside [{self.mach_min:g}, {self.mach_max:g}]")
        return out


@dataclass(frozen=True)
class ValidityStatus:
    """Result of :meth:`FixedWingPlant.check_validity`: ``ok`` and the reasons when not."""

    ok: bool
    reasons: tuple[str, ...]
    alpha_rad: float
    beta_rad: float
    mach: float
    altitude_m: float


@dataclass(frozen=True)
class NominalCondition:
    """The vehicle file's nominal flight condition (default for trim and analysis tools).

    ``altitude_m`` [m], ``airspeed_mps`` [m/s]; the flight-path group (docs/trim.md):
    ``gamma_rad`` [rad], ``throttle`` [-] (None: the trim solves for it), ``solve_for``.
    """

    altitude_m: float
    airspeed_mps: float
    gamma_rad: float = 0.0
    throttle: float | None = None
    solve_for: str = "auto"

    def flight_path_keywords(self) -> dict[str, Any]:
        """The :class:`flight_sim.trim.TrimSpec` keywords of the flight-path group."""
        return {
            "gamma_rad": self.gamma_rad,
            "throttle": self.throttle,
            "solve_for": self.solve_for,
        }
