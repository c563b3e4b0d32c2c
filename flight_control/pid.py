"""Discrete PID building block shared by every autopilot loop (nodes, offline runs and tests).

Control law (error ``e = setpoint − measurement``, all signals in the loop's own units)::

    u = bias + k_p e + I + D,          I = k_i ∫ e dt,
    D = k_d · d/dt(·) filtered by 1/(τ_d s + 1)

Seed 001's pitch-hold compensators map onto it directly: P ``J = K`` is (k_p, k_i, k_d) = (K, 0,
0), PI ``J = K(1 + 1/s)`` is (K, K, 0) and PID ``J = K(1 + 1/s + s)`` is (K, K, K), with K = −0.5.

Discretization at the controller's own sample time T = ``dt_s``:

* integral: forward rectangle, ``I_k+1 = I_k + k_i e_k T`` (the output at step k uses I_k, so the
  integrator adds no direct feed-through);
* derivative: Tustin of k_d s/(τ_d s + 1) when τ_d > 0, a backward difference when τ_d = 0 (Tustin
  of a pure differentiator has a pole at z = −1 and rings); or, when the caller passes the measured
  rate (``measurement_rate``, e.g. q for a θ loop), ``D = −k_d · rate`` with no differentiation at
  all;
* ``derivative_on = "measurement"`` (default) differentiates −measurement, so a setpoint step gives
  no derivative kick; ``"error"`` differentiates e (the seed's textbook J(s), used for linear
  comparisons).

Limits and anti-windup: the raw output is clipped to [output_min, output_max] and then rate limited
to ``rate_limit_per_s`` [units/s].  Anti-windup is ``"clamp"`` (conditional integration: the
integrator is frozen while the output is limited and the error would drive it further into the
limit) or ``"back_calculation"`` (``İ = k_i e + (u_limited − u_raw)/T_t``, tracking time T_t).

Engage/disengage: while disengaged :meth:`PID.update` returns the held (manual) output and only
follows the measurement; :meth:`PID.engage` initializes the bias so that the first engaged output
equals the manual output (bumpless transfer).  :meth:`PID.set_gains` validates, refuses with a
reason, and when it accepts, re-balances the integrator so that the output does not jump.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from typing import TYPE_CHECKING, Any, TypeVar

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

_G = TypeVar("_G", bound="DataclassInstance")

ANTI_WINDUP_MODES: tuple[str, ...] = ("clamp", "back_calculation")
DERIVATIVE_ON: tuple[str, ...] = ("measurement", "error")


def _finite(name: str, v: object) -> None:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ValueError(f"{name} must be a finite number, got {v!r}")


@dataclass(frozen=True)
class PIDGains:
    """Gains and limits of one PID loop; validated on construction (``ValueError`` names the
    field).

    Attributes
    ----------
    kp : float                 proportional gain [output/input]
    ki_per_s : float           integral gain k_i [output/(input·s)]
    kd_s : float               derivative gain k_d [output·s/input]
    derivative_filter_s : float  τ_d of the derivative low-pass [s] (≥ 0; 0 = backward difference)
    output_min, output_max : float  output limits [output units]; min < max; ±inf allowed
    rate_limit_per_s : float   output rate limit [output units/s] (> 0; inf = none)
    anti_windup : str          ``"clamp"`` or ``"back_calculation"``
    tracking_time_s : float    back-calculation tracking time T_t [s] (> 0)
    derivative_on : str        ``"measurement"`` or ``"error"``
    """

    kp: float
    ki_per_s: float = 0.0
    kd_s: float = 0.0
    derivative_filter_s: float = 0.0
    output_min: float = -math.inf
    output_max: float = math.inf
    rate_limit_per_s: float = math.inf
    anti_windup: str = "clamp"
    tracking_time_s: float = 1.0
    derivative_on: str = "measurement"

    def __post_init__(self) -> None:
        for name in ("kp", "ki_per_s", "kd_s", "derivative_filter_s", "tracking_time_s"):
            _finite(f"PIDGains.{name}", getattr(self, name))
        for name in ("output_min", "output_max", "rate_limit_per_s"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or math.isnan(v):
                raise ValueError(f"PIDGains.{name} must be a number (inf allowed), got {v!r}")
        if self.derivative_filter_s < 0.0:
            raise ValueError(
                f"PIDGains.derivative_filter_s must be >= 0 s, got {self.derivative_filter_s!r}"
            )
        if self.tracking_time_s <= 0.0:
            raise ValueError(
                f"PIDGains.tracking_time_s must be > 0 s, got {self.tracking_time_s!r}"
            )
        if not self.output_min < self.output_max:
            raise ValueError(
                f"PIDGains.output_min ({self.output_min!r}) must be < output_max "
                f"({self.output_max!r})"
            )
        if not self.rate_limit_per_s > 0.0:
            raise ValueError(
                "PIDGains.rate_limit_per_s must be > 0 (inf = no limit), got "
                f"{self.rate_limit_per_s!r}"
            )
        if self.anti_windup not in ANTI_WINDUP_MODES:
            raise ValueError(
                f"PIDGains.anti_windup must be one of {', '.join(ANTI_WINDUP_MODES)}, got "
                f"{self.anti_windup!r}"
            )
        if self.derivative_on not in DERIVATIVE_ON:
            raise ValueError(
                f"PIDGains.derivative_on must be one of {', '.join(DERIVATIVE_ON)}, got "
                f"{self.derivative_on!r}"
            )

    @classmethod
    def field_names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in fields(cls))


@dataclass(frozen=True)
class GainChange:
    """Result of a gain update: ``accepted`` and, when refused, the ``reason`` (truthy when
    accepted)."""

    accepted: bool
    reason: str = ""

    def __bool__(self) -> bool:
        return self.accepted


def apply_gain_changes(gains: _G, changes: dict[str, Any]) -> tuple[_G | None, str | None]:
    """``dataclasses.replace(gains, **changes)`` returning ``(new_gains, None)`` or ``(None,
    reason)``.

    Unknown names and invalid values are refused with a reason naming the field; nothing changes.
    """
    known = {f.name for f in fields(gains)}
    unknown = sorted(set(changes) - known)
    if unknown:
        return None, f"unknown gain {unknown[0]!r} (known: {', '.join(sorted(known))})"
    try:
        return replace(gains, **changes), None
    except (ValueError, TypeError) as exc:
        return None, str(exc)


class PID:
    """Discrete PID with derivative filter, limits, rate limit, anti-windup and bumpless transfer.

    Parameters
    ----------
    gains : PIDGains
    dt_s : float
        Sample time [s] (> 0); :meth:`update` must be called once per sample.
    engaged : bool
        Initial mode (default engaged, bias 0).
    """

    def __init__(self, gains: PIDGains, dt_s: float, engaged: bool = True) -> None:
        if not isinstance(gains, PIDGains):
            raise TypeError(f"gains must be a PIDGains, got {type(gains).__name__}")
        _finite("dt_s", dt_s)
        if dt_s <= 0.0:
            raise ValueError(f"dt_s must be > 0 s, got {dt_s!r}")
        self.gains = gains
        self.dt_s = float(dt_s)
        self._engaged = bool(engaged)
        self.reset()

    # ----------------------------------------------------------------- state
    def reset(self, output: float = 0.0) -> None:
        """Clear integrator, derivative and limiter memories; hold ``output`` as bias and last
        output."""
        _finite("output", output)
        self.integral: float = 0.0
        self.bias: float = float(output)
        self._d: float = 0.0
        self._x_prev: float | None = None  # previous value of the differentiated signal
        self._d_raw_prev: float | None = None  # previous −k_d·rate when the rate is measured
        self._u_prev: float = float(output)
        self._e_prev: float = 0.0
        self.saturated: bool = False
        self.last_error: float = 0.0

    @property
    def engaged(self) -> bool:
        return self._engaged

    @property
    def output(self) -> float:
        """The last output [output units]."""
        return self._u_prev

    def hold(self, output: float) -> None:
        """While disengaged: set the manual output that :meth:`update` returns and engage starts
        from."""
        _finite("output", output)
        self._u_prev = float(output)

    def engage(
        self,
        measurement: float,
        setpoint: float,
        output: float | None = None,
        measurement_rate: float | None = None,
    ) -> None:
        """Switch to automatic with bumpless transfer.

        The first engaged output, for this (measurement, setpoint[, measured rate]), equals
        ``output`` (default: the held output).  With integral action the difference ``−(k_p e +
        D)`` is loaded into the integrator, which then removes any lasting offset; without it, it
        is held in the bias, i.e. a P loop engaged with a nonzero error keeps that offset (engage
        with ``setpoint = measurement``, as :class:`flight_control.autopilot.FixedWingAutopilot`
        does, and step the setpoint afterwards).
        """
        u0 = self._u_prev if output is None else float(output)
        _finite("output", u0)
        e = float(setpoint) - float(measurement)
        self._d = 0.0
        self._d_raw_prev = None
        self._x_prev = self._diff_signal(measurement, setpoint)
        d0 = 0.0
        if measurement_rate is not None:
            _finite("measurement_rate", measurement_rate)
            d0 = -self.gains.kd_s * float(measurement_rate)
        if self.gains.ki_per_s != 0.0:
            self.bias = u0
            self.integral = -self.gains.kp * e - d0
        else:
            self.bias = u0 - self.gains.kp * e - d0
            self.integral = 0.0
        self._u_prev = u0
        self._engaged = True

    def disengage(self) -> None:
        """Switch to manual: the output is held at its last value (change it with :meth:`hold`)."""
        self._engaged = False

    def set_gains(self, gains: PIDGains | None = None, **changes: Any) -> GainChange:
        """Replace the gains (a :class:`PIDGains`) or change some fields by name.

        Returns a :class:`GainChange`; refused changes leave the controller untouched.  An accepted
        change keeps the output continuous by moving the proportional difference into the bias.
        """
        new: PIDGains | None
        if gains is not None and changes:
            return GainChange(False, "pass either a PIDGains or field changes, not both")
        if gains is not None:
            if not isinstance(gains, PIDGains):
                return GainChange(False, f"gains must be a PIDGains, got {type(gains).__name__}")
            new = gains
        else:
            new, reason = apply_gain_changes(self.gains, changes)
            if new is None:
                return GainChange(False, reason or "")
        self.bias += (self.gains.kp - new.kp) * self.last_error
        # The integral is stored in output units (k_i already applied), so it is continuous as it
        # is.
        self.gains = new
        return GainChange(True, "")

    # ---------------------------------------------------------------- update
    def _diff_signal(self, measurement: float, setpoint: float) -> float:
        if self.gains.derivative_on == "error":
            return float(setpoint) - float(measurement)
        return -float(measurement)

    def update(
        self,
        measurement: float,
        setpoint: float,
        measurement_rate: float | None = None,
        hold_integral: bool = False,
    ) -> float:
        """One sample: returns the command [output units].

        Parameters
        ----------
        measurement, setpoint : float   in the loop's input units
        measurement_rate : float, optional
            Time derivative of the measurement [input units/s] when it is measured (e.g. q for θ);
            the derivative term is then ``−k_d · measurement_rate`` (no numerical differentiation).
        hold_integral : bool
            Freeze the integrator this sample (anti-windup of an outer loop whose inner loop
            saturates).
        """
        g, dt = self.gains, self.dt_s
        measurement = float(measurement)
        setpoint = float(setpoint)
        if not (math.isfinite(measurement) and math.isfinite(setpoint)):
            raise ValueError(
                f"PID.update needs finite inputs, got measurement={measurement!r}, "
                f"setpoint={setpoint!r}"
            )
        e = setpoint - measurement
        self.last_error = e
        x = self._diff_signal(measurement, setpoint)
        if not self._engaged:
            self._x_prev = x
            return self._u_prev

        # derivative term
        if g.kd_s == 0.0:
            d = 0.0
        elif measurement_rate is not None:
            rate = float(measurement_rate)
            if not math.isfinite(rate):
                raise ValueError(f"measurement_rate must be finite, got {rate!r}")
            if g.derivative_filter_s > 0.0:
                a = (2.0 * g.derivative_filter_s - dt) / (2.0 * g.derivative_filter_s + dt)
                d_raw = -g.kd_s * rate
                if self._d_raw_prev is None:
                    self._d = self._d_raw_prev = d_raw
                d = a * self._d + 0.5 * (1.0 - a) * (d_raw + self._d_raw_prev)
                self._d_raw_prev = d_raw
            else:
                d = -g.kd_s * rate
        elif self._x_prev is None:
            d = 0.0
        elif g.derivative_filter_s > 0.0:
            tau = g.derivative_filter_s
            d = ((2.0 * tau - dt) * self._d + 2.0 * g.kd_s * (x - self._x_prev)) / (2.0 * tau + dt)
        else:
            d = g.kd_s * (x - self._x_prev) / dt
        self._d = d
        self._x_prev = x

        u_raw = self.bias + g.kp * e + self.integral + d
        u_lim = min(max(u_raw, g.output_min), g.output_max)
        if math.isfinite(g.rate_limit_per_s):
            step = g.rate_limit_per_s * dt
            u_lim = min(max(u_lim, self._u_prev - step), self._u_prev + step)
        self.saturated = u_lim != u_raw

        # integrator (used from the next sample on)
        if g.ki_per_s != 0.0 and not hold_integral:
            di = g.ki_per_s * e * dt
            if g.anti_windup == "clamp":
                pushing_out = (u_raw > u_lim and di > 0.0) or (u_raw < u_lim and di < 0.0)
                if not pushing_out:
                    self.integral += di
            else:
                self.integral += di + (u_lim - u_raw) * dt / g.tracking_time_s
        self._u_prev = u_lim
        return u_lim
