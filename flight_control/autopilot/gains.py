"""Gains of the autopilot loops (:mod:`flight_control.autopilot`): frozen dataclasses validated on construction.

Units: SI and radians; the seed's values are the defaults (see the package docstring for their sources).
"""
import math
from dataclasses import dataclass

from flight_control.pid import PIDGains

PITCH_VARIANTS = ("P", "PI", "PID")


def check_number(owner, name, value, lo=None, hi=None, lo_open=False, allow_inf=False):
    """Raise ValueError naming ``owner.name`` unless ``value`` is a finite number in the range (``inf`` if allowed)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or math.isnan(value) \
            or (math.isinf(value) and not allow_inf):
        raise ValueError(f"{owner}.{name} must be a finite number, got {value!r}")
    if lo is not None and (value < lo or (lo_open and value == lo)):
        raise ValueError(f"{owner}.{name} = {value!r} out of range ({'(' if lo_open else '['}{lo:g}, {hi if hi is not None else 'inf'}])")
    if hi is not None and value > hi:
        raise ValueError(f"{owner}.{name} = {value!r} out of range ([{lo if lo is not None else '-inf'}, {hi:g}])")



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
        check_number(o, "k", self.k)
        if self.variant not in PITCH_VARIANTS:
            raise ValueError(f"{o}.variant must be one of {', '.join(PITCH_VARIANTS)}, got {self.variant!r}")
        check_number(o, "integral_per_s", self.integral_per_s, 0.0)
        check_number(o, "derivative_s", self.derivative_s, 0.0)
        check_number(o, "derivative_filter_s", self.derivative_filter_s, 0.0)
        check_number(o, "elevator_limit_rad", self.elevator_limit_rad, 0.0, math.pi / 2, lo_open=True)
        check_number(o, "elevator_rate_radps", self.elevator_rate_radps, 0.0, lo_open=True, allow_inf=True)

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
        check_number("PitchSASGains", "k_theta", self.k_theta)
        check_number("PitchSASGains", "k_q", self.k_q)
        check_number("PitchSASGains", "elevator_limit_rad", self.elevator_limit_rad, 0.0, math.pi / 2, lo_open=True)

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
        check_number(o, "k_r", self.k_r)
        if self.k_r == 0.0:
            raise ValueError(f"{o}.k_r must be nonzero (disable the yaw damper instead)")
        check_number(o, "washout_omega0_radps", self.washout_omega0_radps, 0.0)
        check_number(o, "k_beta", self.k_beta, 0.0)
        check_number(o, "rudder_limit_rad", self.rudder_limit_rad, 0.0, math.pi / 2, lo_open=True)
        check_number(o, "rudder_rate_radps", self.rudder_rate_radps, 0.0, lo_open=True, allow_inf=True)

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
        check_number(o, "k_p", self.k_p)
        check_number(o, "k_phi", self.k_phi, 0.0)
        check_number(o, "ki_phi_per_s2", self.ki_phi_per_s2, 0.0)
        check_number(o, "p_ref_limit_radps", self.p_ref_limit_radps, 0.0, lo_open=True)
        check_number(o, "phi_ref_limit_rad", self.phi_ref_limit_rad, 0.0, math.radians(80.0), lo_open=True)
        check_number(o, "aileron_limit_rad", self.aileron_limit_rad, 0.0, math.pi / 2, lo_open=True)
        check_number(o, "aileron_rate_radps", self.aileron_rate_radps, 0.0, lo_open=True, allow_inf=True)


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
        check_number(o, "k_h_radpm", self.k_h_radpm, 0.0)
        check_number(o, "ki_h_radpm_s", self.ki_h_radpm_s, 0.0)
        check_number(o, "k_hdot_radpmps", self.k_hdot_radpmps, 0.0)
        check_number(o, "theta_ref_min_rad", self.theta_ref_min_rad, -math.pi / 2, math.pi / 2)
        check_number(o, "theta_ref_max_rad", self.theta_ref_max_rad, -math.pi / 2, math.pi / 2)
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
        check_number("HeadingHoldGains", "k_psi", self.k_psi, 0.0)
        check_number("HeadingHoldGains", "ki_psi_per_s", self.ki_psi_per_s, 0.0)
        check_number("HeadingHoldGains", "phi_ref_limit_rad", self.phi_ref_limit_rad, 0.0, math.radians(80.0), lo_open=True)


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
        check_number("AirspeedHoldGains", "k_v_per_mps", self.k_v_per_mps, 0.0)
        check_number("AirspeedHoldGains", "ki_v_per_m", self.ki_v_per_m, 0.0)
