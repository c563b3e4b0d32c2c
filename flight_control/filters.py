"""First-order discrete filters for the autopilot loops (washout, lead/lag, low-pass).

Every filter is a first-order continuous transfer function

    H(s) = (b1 s + b0) / (a1 s + a0)

discretized with the bilinear (Tustin) substitution ``s = (2/T) (z − 1)/(z + 1)`` at the sample
time ``T = dt_s`` of the controller that owns it.  Substituting and collecting powers of z⁻¹ gives
the difference equation implemented by :meth:`FirstOrderFilter.update`

    y_k = (n0 u_k + n1 u_{k−1} − d1 y_{k−1}),
    n0 = (2 b1/T + b0)/c,  n1 = (b0 − 2 b1/T)/c,  d1 = (a0 − 2 a1/T)/c,  c = 2 a1/T + a0.

Tustin maps the stable left half-plane onto the unit disc (a stable H stays stable at any T) and
keeps the DC gain H(0) = b0/a0 exactly; it warps frequencies, ω_d = (2/T) tan(ω_c T/2), which at
100 Hz and ω ≤ 10 rad/s is below 0.1 %.  An optional ``prewarp_radps`` makes the response exact at
that frequency.

The washout W(s) = s/(s + ω0) is seed 001's "Washout / High Pass Filter" of the 747 yaw damper
(ω0 = 0.1 rad/s): it passes the dutch-roll band (|W(jω)| → 1 for ω ≫ ω0) and blocks the steady yaw
rate of a turn (W(0) = 0).

Inputs and outputs are floats in the units of the signal being filtered (a washout of r [rad/s]
returns [rad/s]); corner frequencies are [rad/s], sample times [s].
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class FirstOrderTF:
    """Continuous first-order transfer function H(s) = (b1 s + b0)/(a1 s + a0).

    Attributes
    ----------
    b1, b0 : float   numerator coefficients [output·s/input], [output/input]
    a1, a0 : float   denominator coefficients; not both zero; a1 ≠ 0 or a0 ≠ 0
    """

    b1: float
    b0: float
    a1: float
    a0: float

    def __post_init__(self) -> None:
        for name in ("b1", "b0", "a1", "a0"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ValueError(f"FirstOrderTF.{name} must be a finite number, got {v!r}")
        if self.a1 == 0.0 and self.a0 == 0.0:
            raise ValueError("FirstOrderTF denominator a1 s + a0 must not be identically zero")

    @property
    def dc_gain(self) -> float:
        """H(0) = b0/a0 (``inf`` for a pure integrator a0 = 0)."""
        return self.b0 / self.a0 if self.a0 != 0.0 else math.copysign(math.inf, self.b0 or 1.0)

    def num_den(self) -> tuple[list[float], list[float]]:
        """``([b1, b0], [a1, a0])``, highest power first (for ``control.tf`` /
        ``scipy.signal``)."""
        return [float(self.b1), float(self.b0)], [float(self.a1), float(self.a0)]

    def frequency_response(self, omega_radps: float) -> complex:
        """H(jω) as a complex number."""
        s = 1j * omega_radps
        return (self.b1 * s + self.b0) / (self.a1 * s + self.a0)


def _check_positive(name: str, value: float, allow_inf: bool = False) -> float:
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, float))
        or math.isnan(value)
        or value <= 0.0
        or (math.isinf(value) and not allow_inf)
    ):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


class FirstOrderFilter:
    """Tustin discretization of a :class:`FirstOrderTF` running at a fixed sample time.

    Parameters
    ----------
    tf : FirstOrderTF
    dt_s : float
        Sample time T [s] (> 0); the filter must be called exactly once per T.
    prewarp_radps : float, optional
        Frequency [rad/s] at which the discrete response matches the continuous one exactly
        (Tustin with pre-warping: 2/T is replaced by ω_p / tan(ω_p T/2)); must satisfy ω_p T < π.
    """

    def __init__(self, tf: FirstOrderTF, dt_s: float, prewarp_radps: float | None = None) -> None:
        if not isinstance(tf, FirstOrderTF):
            raise TypeError(f"tf must be a FirstOrderTF, got {type(tf).__name__}")
        self.tf = tf
        self.dt_s = _check_positive("dt_s", dt_s)
        if prewarp_radps is None:
            k = 2.0 / self.dt_s
        else:
            wp = _check_positive("prewarp_radps", prewarp_radps)
            if wp * self.dt_s >= math.pi:
                raise ValueError(
                    f"prewarp_radps * dt_s must be < pi (Nyquist), got {wp * self.dt_s:.3g}"
                )
            k = wp / math.tan(0.5 * wp * self.dt_s)
        c = tf.a1 * k + tf.a0
        if c == 0.0:
            raise ValueError("filter pole sits at the Tustin singularity s = 2/T; change dt_s")
        self.n0 = (tf.b1 * k + tf.b0) / c
        self.n1 = (tf.b0 - tf.b1 * k) / c
        self.d1 = (tf.a0 - tf.a1 * k) / c
        self._u_prev = 0.0
        self._y_prev = 0.0

    @property
    def coefficients(self) -> tuple[list[float], list[float]]:
        """Discrete transfer function ``([n0, n1], [1, d1])`` in powers of z⁻¹."""
        return [self.n0, self.n1], [1.0, self.d1]

    @property
    def output(self) -> float:
        """The last output y_k."""
        return self._y_prev

    def reset(self, u0: float = 0.0) -> None:
        """Put the filter in the steady state for a constant input ``u0`` (y = H(0) u0).

        For a filter with an integrator (a0 = 0) the steady state is undefined; the state is set to
        zero.
        """
        u0 = float(u0)
        if not math.isfinite(u0):
            raise ValueError(f"reset input must be finite, got {u0!r}")
        self._u_prev = u0
        self._y_prev = self.tf.b0 / self.tf.a0 * u0 if self.tf.a0 != 0.0 else 0.0

    def update(self, u: float) -> float:
        """Advance one sample with input ``u`` (float, units of the signal); returns y_k."""
        u = float(u)
        if not math.isfinite(u):
            raise ValueError(f"filter input must be finite, got {u!r}")
        y = self.n0 * u + self.n1 * self._u_prev - self.d1 * self._y_prev
        self._u_prev = u
        self._y_prev = y
        return y


class Washout(FirstOrderFilter):
    """High-pass washout W(s) = s/(s + ω0) (seed 001, 747 yaw damper; ω0 = 0.1 rad/s there).

    Parameters
    ----------
    omega0_radps : float   corner frequency ω0 [rad/s] (> 0): |W(jω0)| = 1/√2, W(0) = 0
    dt_s : float           sample time [s]
    """

    def __init__(self, omega0_radps: float, dt_s: float) -> None:
        self.omega0_radps = _check_positive("omega0_radps", omega0_radps)
        super().__init__(FirstOrderTF(1.0, 0.0, 1.0, self.omega0_radps), dt_s)


class LowPass(FirstOrderFilter):
    """First-order low-pass H(s) = ω_c/(s + ω_c), unit DC gain.

    Parameters
    ----------
    omega_c_radps : float   corner frequency [rad/s] (> 0)
    dt_s : float            sample time [s]
    """

    def __init__(self, omega_c_radps: float, dt_s: float) -> None:
        self.omega_c_radps = _check_positive("omega_c_radps", omega_c_radps)
        super().__init__(FirstOrderTF(0.0, self.omega_c_radps, 1.0, self.omega_c_radps), dt_s)


class LeadLag(FirstOrderFilter):
    """Lead/lag compensator H(s) = k (s/ω_z + 1)/(s/ω_p + 1).

    A lead (ω_z < ω_p) adds phase, at most asin((ω_p − ω_z)/(ω_p + ω_z)) at ω = √(ω_z ω_p); a lag
    (ω_z > ω_p) has a low-frequency gain ω_z/ω_p times its high-frequency gain.

    Parameters
    ----------
    zero_radps, pole_radps : float   ω_z, ω_p [rad/s] (> 0)
    gain : float                     DC gain k [output/input] (finite)
    dt_s : float                     sample time [s]
    """

    def __init__(
        self, zero_radps: float, pole_radps: float, dt_s: float, gain: float = 1.0
    ) -> None:
        self.zero_radps = _check_positive("zero_radps", zero_radps)
        self.pole_radps = _check_positive("pole_radps", pole_radps)
        if isinstance(gain, bool) or not isinstance(gain, (int, float)) or not math.isfinite(gain):
            raise ValueError(f"gain must be a finite number, got {gain!r}")
        self.gain = float(gain)
        super().__init__(
            FirstOrderTF(self.gain / self.zero_radps, self.gain, 1.0 / self.pole_radps, 1.0), dt_s
        )

    @property
    def max_phase_rad(self) -> float:
        """Phase extremum [rad] at ω = √(ω_z ω_p): positive for a lead, negative for a lag."""
        r = self.pole_radps / self.zero_radps
        return math.asin((r - 1.0) / (r + 1.0))
