"""Autopilot loops of seed 001 (Boeing 747 at Mach 0.8, 40,000 ft) as pure discrete-time controllers.

Every loop is a small class with the same interface, used identically by the ROS controller nodes,
by :mod:`flight_control.offline` and by the tests:

* ``Loop(gains, dt_s)``: ``gains`` a frozen, validated dataclass; ``dt_s`` the sample time [s];
* ``update(...) -> float``: one sample, SI in and out (rad, rad/s, m, m/s; throttle fraction);
* ``reset()``, ``engage(...)`` / ``disengage()`` (bumpless transfer: the first engaged output equals the
  output the actuator had), ``set_gains(**changes) -> GainChange`` (validated; refused with a reason and
  nothing changed);
* class constants ``CHANNEL`` (the actuator finally driven: one of :data:`CONTROL_NAMES`) and ``OUTPUT``
  (what :meth:`update` returns: an actuator command or the setpoint of an inner loop).

Sign conventions (those of :mod:`flight_sim.aero.base`): positive δe trailing edge down (nose-down
moment), positive δa right aileron down (left-wing-down roll, L_δa < 0), positive δr trailing edge left
(nose-left yaw, N_δr < 0); θ, φ, ψ are the 3-2-1 Euler angles of FRD from NED, p, q, r FRD body rates.

Loops and the seed's gains
--------------------------
* :class:`PitchHold`  δe = J(s) (θ_r − θ), J = K (1 + k_i/s + k_d s): P (K), PI (K(1 + 1/s)) and PID
  (K(1 + 1/s + s)), K = −0.5 (seed 001 "Designing a Pitch-Hold Controller"; the slide's PID line
  "K(1 + 1/s + 1/s²)" is a transcription slip: the chosen law printed under it is K(1 + 1/s + s)).
  K < 0 because δe > 0 pitches the nose down.
* :class:`PitchSAS`   δe = −k_θ (θ − θ_r) − k_q q, k_θ = −0.5, k_q = −1 (seed: "from root locus choose
  k_q = −1"); damps the phugoid to ζ ≈ 0.9 and the short period to ζ ≈ 0.7 on the seed's A_lon.
* :class:`YawDamper`  δr = −k_r W(s) r, W(s) = s/(s + ω0), ω0 = 0.1 rad/s, k_r = −1.9.  Sign check
  against the model: with k_r < 0 a yaw rate r > 0 (nose right) gives δr > 0, i.e. trailing edge left,
  whose moment N_δr δr < 0 (B_lat ṙ/δr = −0.4859 1/s² in the course file) opposes r: it is a damper.
  The seed's remark "in a steady right turn r > 0 and δr > 0" is the rudder fighting the turn, which the
  washout removes (W(0) = 0).
* :class:`RollRateLoop`  δa = k_p (p_r − p), k_p = −1 (k_p < 0 because L_δa < 0): pure-roll closed loop
  k_p L_δa/(s − L_p + k_p L_δa), gain 0.248, τ = 1.73 s (seed: ≈ 0.25, ≈ 1.75 s).
* :class:`RollAttitudeLoop`  p_r = k_φ (φ_r − φ), k_φ = 1.5 (seed's outer loop, k_φ > 0), p_r limited.
  :class:`RollAutopilot` chains the two and limits φ_r.
* :class:`AltitudeHold` (θ_r from the altitude error, limited to [θ_min, θ_max]),
  :class:`HeadingHold` (φ_r from the wrapped heading error, limited to ±φ_max) and
  :class:`AirspeedHold` (throttle from the airspeed error) are the outer loops users expect; their gains
  are chosen in :mod:`flight_control.design` and ``docs/autopilot.md``.
"""
import math
from dataclasses import dataclass

import numpy as np

from flight_control.filters import Washout
from flight_control.pid import PID, GainChange, PIDGains, apply_gain_changes
from flight_sim.aero.base import CONTROL_NAMES

#: Channel names (the actuator each loop finally drives), as in :data:`flight_sim.aero.base.CONTROL_NAMES`.
ELEVATOR, AILERON, RUDDER, THROTTLE = CONTROL_NAMES

PITCH_VARIANTS = ("P", "PI", "PID")


def _num(owner, name, value, lo=None, hi=None, lo_open=False, allow_inf=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value) \
            or (math.isinf(value) and not allow_inf):
        raise ValueError(f"{owner}.{name} must be a finite number, got {value!r}")
    if lo is not None and (value < lo or (lo_open and value == lo)):
        raise ValueError(f"{owner}.{name} = {value!r} out of range ({'(' if lo_open else '['}{lo:g}, {hi if hi is not None else 'inf'}])")
    if hi is not None and value > hi:
        raise ValueError(f"{owner}.{name} = {value!r} out of range ([{lo if lo is not None else '-inf'}, {hi:g}])")


def _wrap_pi(a):
    """Angle wrapped to (−π, π] [rad]."""
    return -((-a + math.pi) % (2.0 * math.pi) - math.pi)


# --------------------------------------------------------------------------------------- gains
@dataclass(frozen=True)
class PitchHoldGains:
    """Pitch-attitude hold δe = K (1 + k_i/s + k_d s)(θ_r − θ) (seed 001 pitch-hold controller).

    Attributes
    ----------
    k : float                    K [rad δe / rad θ]; < 0 for this sign convention (seed: −0.5)
    variant : str                ``"P"``, ``"PI"`` or ``"PID"``
    integral_per_s : float       k_i [1/s] (seed: 1), used by PI and PID
    derivative_s : float         k_d [s] (seed: 1), used by PID
    derivative_filter_s : float  τ of the derivative low-pass [s] (0: none / measured θ̇ used)
    elevator_limit_rad : float   |δe − δe_trim| ≤ this [rad] (> 0)
    elevator_rate_radps : float  δe rate limit [rad/s] (> 0; inf = none)
    """

    k: float = -0.5
    variant: str = "PID"
    integral_per_s: float = 1.0
    derivative_s: float = 1.0
    derivative_filter_s: float = 0.0
    elevator_limit_rad: float = math.radians(20.0)
    elevator_rate_radps: float = math.inf

    def __post_init__(self):
        o = "PitchHoldGains"
        _num(o, "k", self.k)
        if self.variant not in PITCH_VARIANTS:
            raise ValueError(f"{o}.variant must be one of {', '.join(PITCH_VARIANTS)}, got {self.variant!r}")
        _num(o, "integral_per_s", self.integral_per_s, 0.0)
        _num(o, "derivative_s", self.derivative_s, 0.0)
        _num(o, "derivative_filter_s", self.derivative_filter_s, 0.0)
        _num(o, "elevator_limit_rad", self.elevator_limit_rad, 0.0, math.pi / 2, lo_open=True)
        _num(o, "elevator_rate_radps", self.elevator_rate_radps, 0.0, lo_open=True, allow_inf=True)

    def pid_gains(self, trim=0.0):
        """The equivalent :class:`PIDGains` (limits centred on the trim deflection ``trim`` [rad])."""
        ki = self.k * self.integral_per_s if self.variant in ("PI", "PID") else 0.0
        kd = self.k * self.derivative_s if self.variant == "PID" else 0.0
        return PIDGains(kp=self.k, ki_per_s=ki, kd_s=kd, derivative_filter_s=self.derivative_filter_s,
                        output_min=trim - self.elevator_limit_rad, output_max=trim + self.elevator_limit_rad,
                        rate_limit_per_s=self.elevator_rate_radps, anti_windup="clamp")


@dataclass(frozen=True)
class PitchSASGains:
    """θ and q feedback δe = δe_trim − k_θ (θ − θ_r) − k_q q (seed 001, phugoid/short-period SAS).

    Attributes
    ----------
    k_theta : float             k_θ [rad/rad] (seed: −0.5)
    k_q : float                 k_q [rad/(rad/s)] = [s] (seed root locus: −1)
    elevator_limit_rad : float  |δe − δe_trim| limit [rad]
    """

    k_theta: float = -0.5
    k_q: float = -1.0
    elevator_limit_rad: float = math.radians(20.0)

    def __post_init__(self):
        _num("PitchSASGains", "k_theta", self.k_theta)
        _num("PitchSASGains", "k_q", self.k_q)
        _num("PitchSASGains", "elevator_limit_rad", self.elevator_limit_rad, 0.0, math.pi / 2, lo_open=True)

    def pid_gains(self, trim=0.0):
        return PIDGains(kp=self.k_theta, kd_s=self.k_q, output_min=trim - self.elevator_limit_rad,
                        output_max=trim + self.elevator_limit_rad)


@dataclass(frozen=True)
class YawDamperGains:
    """Yaw damper δr = δr_trim − k_r W(s) r (seed 001).

    Attributes
    ----------
    k_r : float                 k_r [rad δr/(rad/s)] = [s]; seed −1.9 (see module docstring for the sign)
    washout_omega0_radps : float  washout corner ω0 [rad/s] (seed 0.1); 0 = no washout (pure r feedback)
    k_beta : float              sideslip feedback δr −= k_β β [rad/rad] (≥ 0; seed 0): turn coordination,
                                positive β (air from the right) → δr < 0 (nose right, into the wind)
    rudder_limit_rad : float    |δr − δr_trim| limit [rad]
    rudder_rate_radps : float   δr rate limit [rad/s] (inf = none)
    """

    k_r: float = -1.9
    washout_omega0_radps: float = 0.1
    k_beta: float = 0.0
    rudder_limit_rad: float = math.radians(25.0)
    rudder_rate_radps: float = math.inf

    def __post_init__(self):
        o = "YawDamperGains"
        _num(o, "k_r", self.k_r)
        if self.k_r == 0.0:
            raise ValueError(f"{o}.k_r must be nonzero (disable the yaw damper instead)")
        _num(o, "washout_omega0_radps", self.washout_omega0_radps, 0.0)
        _num(o, "k_beta", self.k_beta, 0.0)
        _num(o, "rudder_limit_rad", self.rudder_limit_rad, 0.0, math.pi / 2, lo_open=True)
        _num(o, "rudder_rate_radps", self.rudder_rate_radps, 0.0, lo_open=True, allow_inf=True)

    def pid_gains(self, trim=0.0):
        return PIDGains(kp=self.k_r, output_min=trim - self.rudder_limit_rad, output_max=trim + self.rudder_limit_rad,
                        rate_limit_per_s=self.rudder_rate_radps)


@dataclass(frozen=True)
class RollGains:
    """Roll autopilot: inner δa = k_p (p_r − p), outer p_r = k_φ (φ_r − φ) (seed 001).

    Attributes
    ----------
    k_p : float                 inner gain [rad δa/(rad/s)] = [s] (seed −1)
    k_phi : float               outer gain [1/s] (seed 1.5)
    ki_phi_per_s2 : float       outer-loop integral gain [1/s²] (≥ 0; seed 0): p_r += k_iφ ∫(φ_r − φ);
                                removes the bank error of a P loop, which needs a steady δa in a turn
    p_ref_limit_radps : float   |p_r| limit [rad/s]
    phi_ref_limit_rad : float   |φ_r| limit [rad]
    aileron_limit_rad : float   |δa − δa_trim| limit [rad]
    aileron_rate_radps : float  δa rate limit [rad/s]
    """

    k_p: float = -1.0
    k_phi: float = 1.5
    ki_phi_per_s2: float = 0.0
    p_ref_limit_radps: float = math.radians(10.0)
    phi_ref_limit_rad: float = math.radians(35.0)
    aileron_limit_rad: float = math.radians(20.0)
    aileron_rate_radps: float = math.inf

    def __post_init__(self):
        o = "RollGains"
        _num(o, "k_p", self.k_p)
        _num(o, "k_phi", self.k_phi, 0.0)
        _num(o, "ki_phi_per_s2", self.ki_phi_per_s2, 0.0)
        _num(o, "p_ref_limit_radps", self.p_ref_limit_radps, 0.0, lo_open=True)
        _num(o, "phi_ref_limit_rad", self.phi_ref_limit_rad, 0.0, math.radians(80.0), lo_open=True)
        _num(o, "aileron_limit_rad", self.aileron_limit_rad, 0.0, math.pi / 2, lo_open=True)
        _num(o, "aileron_rate_radps", self.aileron_rate_radps, 0.0, lo_open=True, allow_inf=True)


@dataclass(frozen=True)
class AltitudeHoldGains:
    """θ_r = θ_trim + k_h (h_r − h) + k_ih ∫(h_r − h) − k_hdot ḣ, limited to [θ_min, θ_max].

    Attributes
    ----------
    k_h_radpm : float           [rad/m] (> 0: climb when below the target)
    ki_h_radpm_s : float        [rad/(m s)] (≥ 0)
    k_hdot_radpmps : float      climb-rate damping [rad/(m/s)] (≥ 0)
    theta_ref_min_rad, theta_ref_max_rad : float  limits on the commanded θ [rad] (min < max)
    """

    k_h_radpm: float = 5.0e-4
    ki_h_radpm_s: float = 0.0
    k_hdot_radpmps: float = 5.0e-3
    theta_ref_min_rad: float = math.radians(-5.0)
    theta_ref_max_rad: float = math.radians(8.0)

    def __post_init__(self):
        o = "AltitudeHoldGains"
        _num(o, "k_h_radpm", self.k_h_radpm, 0.0)
        _num(o, "ki_h_radpm_s", self.ki_h_radpm_s, 0.0)
        _num(o, "k_hdot_radpmps", self.k_hdot_radpmps, 0.0)
        _num(o, "theta_ref_min_rad", self.theta_ref_min_rad, -math.pi / 2, math.pi / 2)
        _num(o, "theta_ref_max_rad", self.theta_ref_max_rad, -math.pi / 2, math.pi / 2)
        if not self.theta_ref_min_rad < self.theta_ref_max_rad:
            raise ValueError("AltitudeHoldGains.theta_ref_min_rad must be < theta_ref_max_rad")


@dataclass(frozen=True)
class HeadingHoldGains:
    """φ_r = k_ψ wrap(ψ_r − ψ) + k_iψ ∫ wrap(ψ_r − ψ), limited to ±φ_max.

    Attributes
    ----------
    k_psi : float               [rad φ / rad ψ] = [-] (> 0)
    ki_psi_per_s : float        [1/s] (≥ 0)
    phi_ref_limit_rad : float   |φ_r| limit [rad]
    """

    k_psi: float = 1.0
    ki_psi_per_s: float = 0.0
    phi_ref_limit_rad: float = math.radians(30.0)

    def __post_init__(self):
        _num("HeadingHoldGains", "k_psi", self.k_psi, 0.0)
        _num("HeadingHoldGains", "ki_psi_per_s", self.ki_psi_per_s, 0.0)
        _num("HeadingHoldGains", "phi_ref_limit_rad", self.phi_ref_limit_rad, 0.0, math.radians(80.0), lo_open=True)


@dataclass(frozen=True)
class AirspeedHoldGains:
    """Throttle δt = δt_trim + k_v (V_r − V) + k_iv ∫(V_r − V), limited to [0, 1].

    Attributes
    ----------
    k_v_per_mps : float         [1/(m/s)] (≥ 0)
    ki_v_per_m : float          [1/m] (≥ 0)
    """

    k_v_per_mps: float = 0.05
    ki_v_per_m: float = 0.005

    def __post_init__(self):
        _num("AirspeedHoldGains", "k_v_per_mps", self.k_v_per_mps, 0.0)
        _num("AirspeedHoldGains", "ki_v_per_m", self.ki_v_per_m, 0.0)


# --------------------------------------------------------------------------------------- loops
class _Loop:
    """Common machinery: one :class:`PID` built from the loop's gains, engage/disengage, set_gains."""

    CHANNEL = ""
    OUTPUT = ""
    GAINS = None

    def __init__(self, gains, dt_s):
        if not isinstance(gains, self.GAINS):
            raise TypeError(f"{type(self).__name__} needs {self.GAINS.__name__}, got {type(gains).__name__}")
        self.gains = gains
        self.trim = 0.0
        self.pid = PID(self._pid_gains(gains), dt_s)
        self.dt_s = self.pid.dt_s

    def _pid_gains(self, gains):
        return gains.pid_gains(self.trim)

    @property
    def engaged(self):
        return self.pid.engaged

    @property
    def output(self):
        """Last output (units of :attr:`OUTPUT`)."""
        return self.pid.output

    def reset(self, output=0.0):
        """Clear all memories; hold ``output`` (e.g. the trim deflection)."""
        self.pid.reset(output)

    def disengage(self):
        self.pid.disengage()

    def hold(self, output):
        """While disengaged: the output that the actuator has (manual command)."""
        self.pid.hold(output)

    def set_trim(self, trim):
        """Centre the output limits on ``trim`` (the trim value of :attr:`OUTPUT`)."""
        if not math.isfinite(float(trim)):
            return GainChange(False, f"trim must be finite, got {trim!r}")
        self.trim = float(trim)
        return self.pid.set_gains(self._pid_gains(self.gains))

    def set_gains(self, **changes):
        """Change gain fields by name (validated); returns :class:`GainChange` (refused: nothing changes)."""
        new, reason = apply_gain_changes(self.gains, changes)
        if new is None:
            return GainChange(False, reason)
        try:
            pid_gains = self._pid_gains(new)
        except ValueError as exc:
            return GainChange(False, str(exc))
        res = self.pid.set_gains(pid_gains)
        if res:
            self.gains = new
        return res


class PitchHold(_Loop):
    """Pitch-attitude hold, P/PI/PID (seed 001).  ``update(theta_rad, theta_ref_rad, theta_rate_radps)``.

    The derivative term uses the measured θ̇ = q cos φ − r sin φ [rad/s] when given (no numerical
    differentiation; same J(s) on the linear model where θ̇ = q), else a filtered difference of −θ.
    Returns δe [rad].
    """

    CHANNEL = ELEVATOR
    OUTPUT = "elevator_rad"
    GAINS = PitchHoldGains

    def update(self, theta_rad, theta_ref_rad, theta_rate_radps=None):
        return self.pid.update(theta_rad, theta_ref_rad, theta_rate_radps)

    def engage(self, theta_rad, theta_ref_rad, elevator_rad=None, theta_rate_radps=None):
        self.pid.engage(theta_rad, theta_ref_rad, elevator_rad, theta_rate_radps)


class PitchSAS(_Loop):
    """θ/q stability augmentation δe = δe_trim − k_θ (θ − θ_r) − k_q q (seed 001); returns δe [rad]."""

    CHANNEL = ELEVATOR
    OUTPUT = "elevator_rad"
    GAINS = PitchSASGains

    def update(self, theta_rad, q_radps, theta_ref_rad=0.0):
        return self.pid.update(theta_rad, theta_ref_rad, q_radps)

    def engage(self, theta_rad, q_radps, theta_ref_rad=0.0, elevator_rad=None):
        self.pid.engage(theta_rad, theta_ref_rad, elevator_rad, q_radps)


class YawDamper(_Loop):
    """Washout yaw damper δr = δr_trim − k_r W(s) r (seed 001); ``update(r_radps)`` returns δr [rad].

    With ``washout_omega0_radps = 0`` the law is the seed's first design δr = −k_r r, which holds a
    rudder deflection −k_r r through a steady turn (the rudder "fights" the turn).
    """

    CHANNEL = RUDDER
    OUTPUT = "rudder_rad"
    GAINS = YawDamperGains

    def __init__(self, gains, dt_s):
        super().__init__(gains, dt_s)
        self._r_last = 0.0
        self._make_washout()

    def _make_washout(self):
        w0 = self.gains.washout_omega0_radps
        self.washout = Washout(w0, self.dt_s) if w0 > 0.0 else None

    def _filter(self, r_radps):
        self._r_last = float(r_radps)
        return self.washout.update(r_radps) if self.washout is not None else float(r_radps)

    def _signal(self, r_radps, beta_rad):
        # δr = bias − k_r (W r) − k_β β  =  bias + k_r (0 − s), s = W r + (k_β/k_r) β
        s = self._filter(r_radps)
        if self.gains.k_beta:
            s += self.gains.k_beta / self.gains.k_r * float(beta_rad)
        return s

    def update(self, r_radps, beta_rad=0.0):
        """δr [rad] from the yaw rate r [rad/s] (and sideslip β [rad] when k_β > 0)."""
        return self.pid.update(self._signal(r_radps, beta_rad), 0.0)

    def engage(self, r_radps, rudder_rad=None, beta_rad=0.0):
        """Bumpless: the washout starts in its steady state for the present r (output 0)."""
        if self.washout is not None:
            self.washout.reset(r_radps)
        self.pid.engage(self._signal(r_radps, beta_rad), 0.0, rudder_rad)

    def reset(self, output=0.0):
        super().reset(output)
        if self.washout is not None:
            self.washout.reset(0.0)

    def set_gains(self, **changes):
        old_w0 = self.gains.washout_omega0_radps
        res = super().set_gains(**changes)
        if res and self.gains.washout_omega0_radps != old_w0:
            last = self.washout.output if self.washout is not None else self._r_last
            self._make_washout()
            now = 0.0
            if self.washout is not None:
                self.washout.reset(self._r_last)   # steady state for the present r: output 0
            else:
                now = self._r_last
            # keep δr continuous: the filtered signal jumped from `last` to `now`
            self.pid.bias -= self.gains.k_r * (last - now)
        return res


class RollRateLoop(_Loop):
    """Inner roll loop δa = δa_trim + k_p (p_r − p) (seed 001); ``update(p_radps, p_ref_radps)`` → δa [rad]."""

    CHANNEL = AILERON
    OUTPUT = "aileron_rad"
    GAINS = RollGains

    def _pid_gains(self, g):
        return PIDGains(kp=g.k_p, output_min=self.trim - g.aileron_limit_rad, output_max=self.trim + g.aileron_limit_rad,
                        rate_limit_per_s=g.aileron_rate_radps)

    def update(self, p_radps, p_ref_radps):
        return self.pid.update(p_radps, p_ref_radps)

    def engage(self, p_radps, p_ref_radps, aileron_rad=None):
        self.pid.engage(p_radps, p_ref_radps, aileron_rad)


class RollAttitudeLoop(_Loop):
    """Outer roll loop p_r = k_φ (φ_r − φ) [+ k_iφ ∫(φ_r − φ)], |p_r| ≤ p_ref_limit (seed 001); returns
    p_r [rad/s]."""

    CHANNEL = AILERON
    OUTPUT = "p_ref_radps"
    GAINS = RollGains

    def _pid_gains(self, g):
        return PIDGains(kp=g.k_phi, ki_per_s=g.ki_phi_per_s2, output_min=-g.p_ref_limit_radps,
                        output_max=g.p_ref_limit_radps, anti_windup="clamp")

    def update(self, phi_rad, phi_ref_rad, inner_saturated=False):
        """``inner_saturated``: the aileron loop is at a limit, so the integrator is frozen (anti-windup)."""
        return self.pid.update(phi_rad, phi_ref_rad, hold_integral=inner_saturated)

    def engage(self, phi_rad, phi_ref_rad):
        """The outer loop carries no memory: engaging starts from the plain law (no bias)."""
        self.pid.engage(phi_rad, phi_ref_rad, self.gains.k_phi * (phi_ref_rad - phi_rad))


class RollAutopilot:
    """Outer φ loop on the inner p loop; ``update(phi_rad, p_radps, phi_ref_rad)`` → δa [rad].

    φ_r is clipped to ±``phi_ref_limit_rad`` before the outer loop.
    """

    CHANNEL = AILERON
    OUTPUT = "aileron_rad"
    GAINS = RollGains

    def __init__(self, gains, dt_s):
        self.outer = RollAttitudeLoop(gains, dt_s)
        self.inner = RollRateLoop(gains, dt_s)
        self.dt_s = self.inner.dt_s

    @property
    def gains(self):
        return self.inner.gains

    @property
    def engaged(self):
        return self.inner.engaged

    @property
    def output(self):
        return self.inner.output

    @property
    def p_ref_radps(self):
        return self.outer.output

    def update(self, phi_rad, p_radps, phi_ref_rad):
        lim = self.gains.phi_ref_limit_rad
        p_ref = self.outer.update(phi_rad, min(max(phi_ref_rad, -lim), lim), self.inner.pid.saturated)
        return self.inner.update(p_radps, p_ref)

    def engage(self, phi_rad, p_radps, phi_ref_rad, aileron_rad=None):
        lim = self.gains.phi_ref_limit_rad
        phi_ref_rad = min(max(phi_ref_rad, -lim), lim)
        self.outer.engage(phi_rad, phi_ref_rad)
        self.inner.engage(p_radps, self.outer.output, aileron_rad)

    def disengage(self):
        self.outer.disengage()
        self.inner.disengage()

    def hold(self, aileron_rad):
        self.inner.hold(aileron_rad)

    def reset(self, output=0.0):
        self.outer.reset(0.0)
        self.inner.reset(output)

    def set_trim(self, trim):
        return self.inner.set_trim(trim)

    def set_gains(self, **changes):
        new, reason = apply_gain_changes(self.inner.gains, changes)
        if new is None:
            return GainChange(False, reason)
        res = self.outer.set_gains(**changes)
        if res:
            res = self.inner.set_gains(**changes)
        return res


class AltitudeHold(_Loop):
    """Altitude hold on top of pitch hold; ``update(h_m, h_ref_m, hdot_mps)`` → θ_r [rad] (limited)."""

    CHANNEL = ELEVATOR
    OUTPUT = "theta_ref_rad"
    GAINS = AltitudeHoldGains

    def _pid_gains(self, g):
        return PIDGains(kp=g.k_h_radpm, ki_per_s=g.ki_h_radpm_s, kd_s=g.k_hdot_radpmps,
                        output_min=g.theta_ref_min_rad, output_max=g.theta_ref_max_rad, anti_windup="clamp")

    def update(self, h_m, h_ref_m, hdot_mps):
        return self.pid.update(h_m, h_ref_m, hdot_mps)

    def engage(self, h_m, h_ref_m, hdot_mps, theta_ref_rad):
        """Bumpless: the first θ_r equals ``theta_ref_rad`` (normally the present θ)."""
        self.pid.engage(h_m, h_ref_m, theta_ref_rad, hdot_mps)


class HeadingHold(_Loop):
    """Heading hold on top of the roll autopilot; ``update(psi_rad, psi_ref_rad)`` → φ_r [rad] (limited).

    The error is wrapped to (−π, π], so the aircraft turns the short way.
    """

    CHANNEL = AILERON
    OUTPUT = "phi_ref_rad"
    GAINS = HeadingHoldGains

    def _pid_gains(self, g):
        return PIDGains(kp=g.k_psi, ki_per_s=g.ki_psi_per_s, output_min=-g.phi_ref_limit_rad,
                        output_max=g.phi_ref_limit_rad)

    def update(self, psi_rad, psi_ref_rad):
        return self.pid.update(0.0, _wrap_pi(psi_ref_rad - psi_rad))

    def engage(self, psi_rad, psi_ref_rad, phi_ref_rad=None):
        e = _wrap_pi(psi_ref_rad - psi_rad)
        self.pid.engage(0.0, e, self.gains.k_psi * e if phi_ref_rad is None else phi_ref_rad)


class AirspeedHold(_Loop):
    """Auto-throttle; ``update(airspeed_mps, airspeed_ref_mps)`` → throttle [0, 1]."""

    CHANNEL = THROTTLE
    OUTPUT = "throttle"
    GAINS = AirspeedHoldGains

    def _pid_gains(self, g):
        return PIDGains(kp=g.k_v_per_mps, ki_per_s=g.ki_v_per_m, output_min=0.0, output_max=1.0, anti_windup="clamp")

    def update(self, airspeed_mps, airspeed_ref_mps):
        return self.pid.update(airspeed_mps, airspeed_ref_mps)

    def engage(self, airspeed_mps, airspeed_ref_mps, throttle=None):
        self.pid.engage(airspeed_mps, airspeed_ref_mps, throttle)


#: Every loop class, for contract tests and for the node engineer.
LOOP_CLASSES = (PitchHold, PitchSAS, YawDamper, RollRateLoop, RollAttitudeLoop, RollAutopilot,
                AltitudeHold, HeadingHold, AirspeedHold)


# ----------------------------------------------------------------------------- gain files
@dataclass(frozen=True)
class AutopilotGains:
    """All loop gains of one vehicle (one ``config/gains/<name>.yaml``); ``None`` = loop not designed."""

    vehicle: str
    rate_hz: float
    pitch_hold: PitchHoldGains
    pitch_sas: PitchSASGains
    altitude_hold: AltitudeHoldGains
    yaw_damper: YawDamperGains = None
    roll: RollGains = None
    heading_hold: HeadingHoldGains = None
    airspeed_hold: AirspeedHoldGains = None

    def __post_init__(self):
        _num("AutopilotGains", "rate_hz", self.rate_hz, 1.0, 1000.0)

    @property
    def dt_s(self):
        return 1.0 / self.rate_hz


def _read(reader, cls, spec):
    """Build ``cls`` from a section: ``spec`` maps field → ('num'|'angle'|'angle_rate'|'str', lo, hi)."""
    kwargs = {}
    for name, (kind, lo, hi) in spec.items():
        if kind == "str":
            if reader.has(name):
                kwargs[name] = reader.string(name, choices=lo)
        elif kind == "num":
            if reader.has(name):
                kwargs[name] = reader.number(name, min=lo, max=hi)
        else:  # angles: field "<base>_rad" or "<base>_radps" read from <base>_deg / <base>_degps
            base = name[: -len("_radps")] if name.endswith("_radps") else name[: -len("_rad")]
            if kind == "angle":
                if reader.has(base + "_deg") or reader.has(base + "_rad"):
                    kwargs[name] = reader.angle(base, min_deg=lo, max_deg=hi)
            else:
                if reader.has(base + "_degps"):
                    kwargs[name] = math.radians(reader.number(base + "_degps", min=lo, max=hi, min_exclusive=True))
                elif reader.has(base + "_radps"):
                    kwargs[name] = reader.number(base + "_radps", min=math.radians(lo), min_exclusive=True)
    reader.finish()
    try:
        return cls(**kwargs)
    except ValueError as exc:
        raise reader.error(None, str(exc)) from None


_SPECS = {
    "pitch_hold": (PitchHoldGains, {"k": ("num", -100.0, 100.0), "variant": ("str", PITCH_VARIANTS, None),
                                    "integral_per_s": ("num", 0.0, 100.0), "derivative_s": ("num", 0.0, 100.0),
                                    "derivative_filter_s": ("num", 0.0, 10.0),
                                    "elevator_limit_rad": ("angle", 0.1, 60.0),
                                    "elevator_rate_radps": ("angle_rate", 0.0, 1000.0)}),
    "pitch_sas": (PitchSASGains, {"k_theta": ("num", -100.0, 100.0), "k_q": ("num", -100.0, 100.0),
                                  "elevator_limit_rad": ("angle", 0.1, 60.0)}),
    "yaw_damper": (YawDamperGains, {"k_r": ("num", -100.0, 100.0), "washout_omega0_radps": ("num", 0.0, 10.0),
                                    "k_beta": ("num", 0.0, 100.0),
                                    "rudder_limit_rad": ("angle", 0.1, 60.0),
                                    "rudder_rate_radps": ("angle_rate", 0.0, 1000.0)}),
    "roll": (RollGains, {"k_p": ("num", -100.0, 100.0), "k_phi": ("num", 0.0, 100.0),
                         "ki_phi_per_s2": ("num", 0.0, 100.0),
                         "p_ref_limit_radps": ("angle_rate", 0.0, 360.0),
                         "phi_ref_limit_rad": ("angle", 1.0, 80.0), "aileron_limit_rad": ("angle", 0.1, 60.0),
                         "aileron_rate_radps": ("angle_rate", 0.0, 1000.0)}),
    "altitude_hold": (AltitudeHoldGains, {"k_h_radpm": ("num", 0.0, 1.0), "ki_h_radpm_s": ("num", 0.0, 1.0),
                                          "k_hdot_radpmps": ("num", 0.0, 1.0),
                                          "theta_ref_min_rad": ("angle", -45.0, 45.0),
                                          "theta_ref_max_rad": ("angle", -45.0, 45.0)}),
    "heading_hold": (HeadingHoldGains, {"k_psi": ("num", 0.0, 100.0), "ki_psi_per_s": ("num", 0.0, 10.0),
                                        "phi_ref_limit_rad": ("angle", 1.0, 80.0)}),
    "airspeed_hold": (AirspeedHoldGains, {"k_v_per_mps": ("num", 0.0, 10.0), "ki_v_per_m": ("num", 0.0, 10.0)}),
}


def load_gains(name_or_path):
    """Load ``config/gains/<name>.yaml`` (or a path) into :class:`AutopilotGains`.

    Errors are :class:`flight_sim.config.ConfigError` naming the file, the key and the allowed range.
    """
    from flight_sim.config import ConfigReader, resolve

    path = resolve(name_or_path, "gains")
    reader = ConfigReader.from_file(path)
    kwargs = {"vehicle": reader.string("vehicle"), "rate_hz": reader.number("rate_hz", min=1.0, max=1000.0)}
    reader.raw("source", None)   # free-text provenance
    for section, (cls, spec) in _SPECS.items():
        if reader.has(section):
            kwargs[section] = _read(reader.section(section), cls, spec)
        elif section in ("pitch_hold", "pitch_sas", "altitude_hold"):
            raise reader.error(section, "missing required section")
    reader.finish()
    return AutopilotGains(**kwargs)


# ---------------------------------------------------------------------- composite autopilot
@dataclass(frozen=True)
class AircraftMeasurement:
    """What the autopilot reads each sample (SI; Euler angles 3-2-1 of FRD from NED).

    Attributes: theta_rad, phi_rad, psi_rad; p_radps, q_radps, r_radps (FRD); altitude_m (= −z_ned);
    hdot_mps (climb rate = −ż_ned); airspeed_mps; beta_rad (sideslip, positive: air from the right).
    """

    theta_rad: float
    phi_rad: float
    psi_rad: float
    p_radps: float
    q_radps: float
    r_radps: float
    altitude_m: float
    hdot_mps: float
    airspeed_mps: float
    beta_rad: float = 0.0

    @property
    def theta_rate_radps(self):
        """θ̇ = q cos φ − r sin φ [rad/s] (3-2-1 Euler kinematics)."""
        return self.q_radps * math.cos(self.phi_rad) - self.r_radps * math.sin(self.phi_rad)


@dataclass(frozen=True)
class AutopilotReference:
    """Targets; ``None`` selects the lower mode (e.g. ``altitude_m=None`` → hold ``theta_rad``)."""

    theta_rad: float = 0.0
    phi_rad: float = 0.0
    altitude_m: float = None
    psi_rad: float = None
    airspeed_mps: float = None


@dataclass(frozen=True)
class ControlCommand:
    """Actuator commands in :data:`CONTROL_NAMES` order: δe, δa, δr [rad], throttle [0, 1]."""

    elevator_rad: float
    aileron_rad: float
    rudder_rad: float
    throttle: float

    def to_array(self):
        return np.array([self.elevator_rad, self.aileron_rad, self.rudder_rad, self.throttle])

    @classmethod
    def from_array(cls, u):
        return cls(float(u[0]), float(u[1]), float(u[2]), float(u[3]))


class FixedWingAutopilot:
    """The full loop set for one aircraft: pitch hold (+ altitude hold), roll (+ heading hold), yaw damper,
    auto-throttle.  ``update(meas, ref) -> ControlCommand``.

    Parameters
    ----------
    gains : AutopilotGains
    trim : ControlCommand
        Trim actuator values: the loops' outputs are centred on them and start from them (bumpless).
    yaw_damper : bool          engage the yaw damper
    airspeed_hold : bool       engage the auto-throttle (else throttle stays at trim)
    """

    def __init__(self, gains, trim, yaw_damper=True, airspeed_hold=False):
        dt = gains.dt_s
        self.gains = gains
        self.trim = trim
        self.pitch = PitchHold(gains.pitch_hold, dt)
        self.pitch.set_trim(trim.elevator_rad)
        self.altitude = AltitudeHold(gains.altitude_hold, dt)
        # Lateral loops only when the gain file designs them (missile_m08: longitudinal only).
        self.roll = RollAutopilot(gains.roll, dt) if gains.roll is not None else None
        if self.roll is not None:
            self.roll.set_trim(trim.aileron_rad)
        self.heading = HeadingHold(gains.heading_hold, dt) if gains.heading_hold is not None else None
        self.yaw = YawDamper(gains.yaw_damper, dt) if yaw_damper and gains.yaw_damper is not None else None
        if self.yaw is not None:
            self.yaw.set_trim(trim.rudder_rad)
        if airspeed_hold and gains.airspeed_hold is None:
            raise ValueError(f"airspeed hold requested but the gains of {gains.vehicle} have no airspeed_hold section")
        self.speed = AirspeedHold(gains.airspeed_hold, dt) if airspeed_hold else None
        self._engaged = False
        self._alt_mode = self._hdg_mode = None

    def _engage(self, m, ref):
        """Engage every loop holding the present state (setpoints = measurements, outputs = trim), so no
        loop carries an offset; the reference is then followed from the next sample on."""
        t = self.trim
        self.altitude.engage(m.altitude_m, m.altitude_m, m.hdot_mps, m.theta_rad)
        self.pitch.engage(m.theta_rad, m.theta_rad, t.elevator_rad, m.theta_rate_radps)
        if self.heading is not None:
            self.heading.engage(m.psi_rad, m.psi_rad, m.phi_rad)
        if self.roll is not None:
            self.roll.engage(m.phi_rad, m.p_radps, m.phi_rad, t.aileron_rad)
        if self.yaw is not None:
            self.yaw.engage(m.r_radps, t.rudder_rad, m.beta_rad)
        if self.speed is not None:
            self.speed.engage(m.airspeed_mps, m.airspeed_mps, t.throttle)
        if ref.psi_rad is not None and self.heading is None:
            raise ValueError(f"heading hold requested but the gains of {self.gains.vehicle} have none")
        self._alt_mode, self._hdg_mode = ref.altitude_m is not None, ref.psi_rad is not None
        self._engaged = True

    def update(self, m, ref):
        """One sample at ``gains.rate_hz``: measurement → actuator command (mode switches are bumpless)."""
        if not self._engaged:
            self._engage(m, ref)
        if (ref.altitude_m is not None) != self._alt_mode:
            if ref.altitude_m is not None:   # bumpless: start from the present θ, then follow h_ref
                self.altitude.engage(m.altitude_m, m.altitude_m, m.hdot_mps, m.theta_rad)
            self._alt_mode = ref.altitude_m is not None
        if (ref.psi_rad is not None) != self._hdg_mode:
            if ref.psi_rad is not None:
                if self.heading is None:
                    raise ValueError(f"heading hold requested but the gains of {self.gains.vehicle} have none")
                self.heading.engage(m.psi_rad, m.psi_rad, m.phi_rad)
            self._hdg_mode = ref.psi_rad is not None
        theta_ref = (self.altitude.update(m.altitude_m, ref.altitude_m, m.hdot_mps)
                     if self._alt_mode else ref.theta_rad)
        de = self.pitch.update(m.theta_rad, theta_ref, m.theta_rate_radps)
        phi_ref = self.heading.update(m.psi_rad, ref.psi_rad) if self._hdg_mode else ref.phi_rad
        da = self.roll.update(m.phi_rad, m.p_radps, phi_ref) if self.roll is not None else self.trim.aileron_rad
        dr = self.yaw.update(m.r_radps, m.beta_rad) if self.yaw is not None else self.trim.rudder_rad
        if self.speed is not None and ref.airspeed_mps is not None:
            dt_ = self.speed.update(m.airspeed_mps, ref.airspeed_mps)
        else:
            dt_ = self.trim.throttle
        return ControlCommand(de, da, dr, dt_)
