"""Gains of the autopilot loops (:mod:`flight_control.autopilot`): frozen dataclasses validated on
construction.
Size: each loop's SettingGroup (names, units, ranges) sits next to the frozen dataclass it
validates, seven pairs; the gains-file reader is already in gains_file.py.

Units: SI and radians; the seed's values are the defaults (see the package docstring for their
sources).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

from flight_control.pid import PIDGains
from flight_sim.settings import Setting, SettingGroup

PITCH_VARIANTS: tuple[str, ...] = ("P", "PI", "PID")


#: Surface deflection limit |δ − δ_trim|: 60 deg, the gains files' bound (the dataclasses allowed
#: 90 deg, a hinge at right angles; no surface of the project's vehicles moves beyond 30 deg).
_SURFACE_LIMIT: dict[str, Any] = dict(min=math.radians(0.1), max=math.radians(60.0))
#: Surface rate limit: [0, 1000] deg/s, 0 = none.  Not inf for "none": rclpy's parameter-file
#: loader (``ros2 param load``, ``parameter_dict_from_yaml_file``) re-reads a dumped ``.inf`` as
#: the string 'inf' (it parses ``str(value)``), so a dump of an inf parameter could not be loaded
#: back; a zero rate limit would freeze the surface, so 0 is free to mean "no limit".
_SURFACE_RATE: dict[str, Any] = dict(min=0.0, max=math.radians(1000.0))
#: Magnitude bound of a gain (the files' 100).  Each gain's sign is fixed by the sign conventions
#: of flight_sim.aero.base (docs/autopilot.md, "Sign conventions"): the opposite sign turns the
#: loop into positive feedback, so it is refused (negative gains: (-100, 0); positive: (0, 100]).
_GAIN_NEG: dict[str, Any] = dict(min=-100.0, max=0.0, max_exclusive=True)
_GAIN_NONPOS: dict[str, Any] = dict(min=-100.0, max=0.0)
_GAIN_POS: dict[str, Any] = dict(min=0.0, min_exclusive=True, max=100.0)
_GAIN_NONNEG: dict[str, Any] = dict(min=0.0, max=100.0)
#: Yaw damper k_r: [-5, 0).  On the seed's 747 lateral model (design.seed001_b747_lat) the closed
#: loop gets a right-half-plane pole from k_r = -6.1 on (ω0 0 or 0.1 rad/s; -6.3 at ω0 = 1), so
#: -5 keeps a 20 % gain margin; -1.9 is the seed's.
_YAW_DAMPER_GAIN: dict[str, Any] = dict(min=-5.0, max=0.0, max_exclusive=True)


def rate_limit(rate_radps: float) -> float:
    """A surface rate-limit setting [rad/s] as :class:`PIDGains` takes it: 0 (none) → inf."""
    return rate_radps if rate_radps > 0.0 else math.inf


#: Commanded bank limit |φ_r|: [1, 80] deg (80 deg: the simulator's bank limit,
#: flight_sim.settings).
_PHI_REF: dict[str, Any] = dict(min=math.radians(1.0), max=math.radians(80.0))
#: Commanded pitch limits: ±45 deg (the files' bound; the dataclass allowed ±90 deg).
_THETA_REF: dict[str, Any] = dict(min=-math.radians(45.0), max=math.radians(45.0))

PITCH_HOLD = SettingGroup(
    "gains: pitch_hold",
    "Pitch-attitude hold δe = K (1 + k_i/s + k_d s)(θ_r − θ).",
    (
        Setting(
            "k",
            "rad/rad",
            "K; < 0: θ_r > θ must give δe < 0, nose up (seed: -0.5)",
            -0.5,
            **_GAIN_NEG,
        ),
        Setting("variant", "-", "P, PI or PID", "PID", kind="str", choices=PITCH_VARIANTS),
        Setting("integral_per_s", "1/s", "k_i (seed: 1), used by PI and PID", 1.0, **_GAIN_NONNEG),
        Setting("derivative_s", "s", "k_d (seed: 1), used by PID", 1.0, **_GAIN_NONNEG),
        Setting(
            "derivative_filter_s",
            "s",
            "τ of the derivative low-pass (0: none / measured θ̇ used)",
            0.0,
            min=0.0,
            max=10.0,
        ),
        Setting(
            "elevator_limit_rad",
            "rad",
            "|δe − δe_trim| limit",
            math.radians(20.0),
            file_key="elevator_limit_deg",
            **_SURFACE_LIMIT,
        ),
        Setting(
            "elevator_rate_radps",
            "rad/s",
            "δe rate limit; 0 = none",
            0.0,
            file_key="elevator_rate_degps",
            **_SURFACE_RATE,
        ),
    ),
    param_prefix="pitch_hold.",
)

PITCH_SAS = SettingGroup(
    "gains: pitch_sas",
    "θ and q feedback δe = δe_trim − k_θ (θ − θ_r) − k_q q.",
    (
        Setting("k_theta", "rad/rad", "k_θ, ≤ 0 as K (seed: -0.5)", -0.5, **_GAIN_NONPOS),
        Setting(
            "k_q",
            "s",
            "k_q [rad/(rad/s)], ≤ 0: q > 0 must give δe > 0, damping (seed root locus: -1)",
            -1.0,
            **_GAIN_NONPOS,
        ),
        replace(PITCH_HOLD["elevator_limit_rad"], param=""),
    ),
    param_prefix="pitch_sas.",
)

YAW_DAMPER = SettingGroup(
    "gains: yaw_damper",
    "Yaw damper δr = δr_trim − k_r W(s) r − k_β β.",
    (
        Setting(
            "k_r",
            "s",
            "k_r [rad δr/(rad/s)], < 0: r > 0 must give δr > 0, N_δr δr < 0 (seed: -1.9)",
            -1.9,
            **_YAW_DAMPER_GAIN,
        ),
        Setting(
            "washout_omega0_radps",
            "rad/s",
            "washout corner ω0 (seed 0.1); 0 = no washout",
            0.1,
            min=0.0,
            max=10.0,
        ),
        Setting(
            "k_beta",
            "rad/rad",
            "sideslip feedback k_β ≥ 0 (seed 0): turn coordination",
            0.0,
            **_GAIN_NONNEG,
        ),
        Setting(
            "rudder_limit_rad",
            "rad",
            "|δr − δr_trim| limit",
            math.radians(25.0),
            file_key="rudder_limit_deg",
            **_SURFACE_LIMIT,
        ),
        Setting(
            "rudder_rate_radps",
            "rad/s",
            "δr rate limit; 0 = none",
            0.0,
            file_key="rudder_rate_degps",
            **_SURFACE_RATE,
        ),
    ),
    param_prefix="yaw_damper.",
)

ROLL = SettingGroup(
    "gains: roll",
    "Roll autopilot: inner δa = k_p (p_r − p), outer p_r = k_φ (φ_r − φ) + k_iφ ∫.",
    (
        Setting(
            "k_p",
            "s",
            "inner gain [rad δa/(rad/s)], < 0 because L_δa < 0 (seed -1)",
            -1.0,
            **_GAIN_NEG,
        ),
        Setting("k_phi", "1/s", "outer gain, > 0 (seed 1.5)", 1.5, **_GAIN_POS),
        Setting("ki_phi_per_s2", "1/s²", "outer-loop integral gain (seed 0)", 0.0, **_GAIN_NONNEG),
        Setting(
            "p_ref_limit_radps",
            "rad/s",
            "|p_r| limit",
            math.radians(10.0),
            min=0.0,
            min_exclusive=True,
            max=math.radians(360.0),
            file_key="p_ref_limit_degps",
        ),
        Setting(
            "phi_ref_limit_rad",
            "rad",
            "|φ_r| limit",
            math.radians(35.0),
            file_key="phi_ref_limit_deg",
            **_PHI_REF,
        ),
        Setting(
            "aileron_limit_rad",
            "rad",
            "|δa − δa_trim| limit",
            math.radians(20.0),
            file_key="aileron_limit_deg",
            **_SURFACE_LIMIT,
        ),
        Setting(
            "aileron_rate_radps",
            "rad/s",
            "δa rate limit; 0 = none",
            0.0,
            file_key="aileron_rate_degps",
            **_SURFACE_RATE,
        ),
    ),
    param_prefix="roll.",
)

ALTITUDE_HOLD = SettingGroup(
    "gains: altitude_hold",
    "θ_r = θ_trim + k_h (h_r − h) + k_ih ∫(h_r − h) − k_hdot ḣ, limited to [θ_min, θ_max].",
    (
        Setting(
            "k_h_radpm",
            "rad/m",
            "altitude gain (> 0: climb when below the target)",
            5.0e-4,
            min=0.0,
            min_exclusive=True,
            max=1.0,
        ),
        Setting("ki_h_radpm_s", "rad/(m s)", "altitude integral gain", 0.0, min=0.0, max=1.0),
        Setting("k_hdot_radpmps", "rad/(m/s)", "climb-rate damping", 5.0e-3, min=0.0, max=1.0),
        Setting(
            "theta_ref_min_rad",
            "rad",
            "lower limit of the commanded θ (< the upper)",
            math.radians(-5.0),
            file_key="theta_ref_min_deg",
            **_THETA_REF,
        ),
        Setting(
            "theta_ref_max_rad",
            "rad",
            "upper limit of the commanded θ",
            math.radians(8.0),
            file_key="theta_ref_max_deg",
            **_THETA_REF,
        ),
    ),
    param_prefix="altitude_hold.",
)

HEADING_HOLD = SettingGroup(
    "gains: heading_hold",
    "φ_r = k_ψ wrap(ψ_r − ψ) + k_iψ ∫ wrap(ψ_r − ψ), limited to ±φ_max.",
    (
        Setting("k_psi", "rad/rad", "heading gain, > 0: turn toward ψ_r", 1.0, **_GAIN_POS),
        Setting("ki_psi_per_s", "1/s", "heading integral gain", 0.0, min=0.0, max=10.0),
        replace(ROLL["phi_ref_limit_rad"], default=math.radians(30.0), param=""),
    ),
    param_prefix="heading_hold.",
)

AIRSPEED_HOLD = SettingGroup(
    "gains: airspeed_hold",
    "Throttle δt = δt_trim + k_v (V_r − V) + k_iv ∫(V_r − V) in [0, 1].",
    (
        Setting("k_v_per_mps", "1/(m/s)", "airspeed gain", 0.05, min=0.0, max=10.0),
        Setting("ki_v_per_m", "1/m", "airspeed integral gain", 0.005, min=0.0, max=10.0),
    ),
    param_prefix="airspeed_hold.",
)

#: Gains-file section -> its declarations, in the order of the files.
GAIN_GROUPS: dict[str, SettingGroup] = {
    "pitch_hold": PITCH_HOLD,
    "pitch_sas": PITCH_SAS,
    "yaw_damper": YAW_DAMPER,
    "roll": ROLL,
    "altitude_hold": ALTITUDE_HOLD,
    "heading_hold": HEADING_HOLD,
    "airspeed_hold": AIRSPEED_HOLD,
}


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
    elevator_rate_radps : float  δe rate limit [rad/s] (≥ 0; 0 = none)
    """

    k: float = PITCH_HOLD["k"].default
    variant: str = PITCH_HOLD["variant"].default
    integral_per_s: float = PITCH_HOLD["integral_per_s"].default
    derivative_s: float = PITCH_HOLD["derivative_s"].default
    derivative_filter_s: float = PITCH_HOLD["derivative_filter_s"].default
    elevator_limit_rad: float = PITCH_HOLD["elevator_limit_rad"].default
    elevator_rate_radps: float = PITCH_HOLD["elevator_rate_radps"].default

    def __post_init__(self) -> None:
        PITCH_HOLD.check(self)  # the declared ranges (one declaration: files, nodes, docs)

    def pid_gains(self, trim: float = 0.0) -> PIDGains:
        """The equivalent :class:`PIDGains` (limits centred on the trim deflection ``trim``
        [rad])."""
        ki = self.k * self.integral_per_s if self.variant in ("PI", "PID") else 0.0
        kd = self.k * self.derivative_s if self.variant == "PID" else 0.0
        return PIDGains(
            kp=self.k,
            ki_per_s=ki,
            kd_s=kd,
            derivative_filter_s=self.derivative_filter_s,
            output_min=trim - self.elevator_limit_rad,
            output_max=trim + self.elevator_limit_rad,
            rate_limit_per_s=rate_limit(self.elevator_rate_radps),
            anti_windup="clamp",
        )


@dataclass(frozen=True)
class PitchSASGains:
    """θ and q feedback δe = δe_trim − k_θ (θ − θ_r) − k_q q (seed 001, phugoid/short-period SAS).

    Attributes
    ----------
    k_theta : float             k_θ [rad/rad] (seed: −0.5)
    k_q : float                 k_q [rad/(rad/s)] = [s] (seed root locus: −1)
    elevator_limit_rad : float  |δe − δe_trim| limit [rad]
    """

    k_theta: float = PITCH_SAS["k_theta"].default
    k_q: float = PITCH_SAS["k_q"].default
    elevator_limit_rad: float = PITCH_SAS["elevator_limit_rad"].default

    def __post_init__(self) -> None:
        PITCH_SAS.check(self)  # the declared ranges (one declaration: files, nodes, docs)

    def pid_gains(self, trim: float = 0.0) -> PIDGains:
        return PIDGains(
            kp=self.k_theta,
            kd_s=self.k_q,
            output_min=trim - self.elevator_limit_rad,
            output_max=trim + self.elevator_limit_rad,
        )


@dataclass(frozen=True)
class YawDamperGains:
    """Yaw damper δr = δr_trim − k_r W(s) r (seed 001).

    Attributes
    ----------
    k_r : float                 k_r [rad δr/(rad/s)] = [s]; seed −1.9 (see module docstring for
                                the sign)
    washout_omega0_radps : float  washout corner ω0 [rad/s] (seed 0.1); 0 = no washout (pure r
                                feedback)
    k_beta : float              sideslip feedback δr −= k_β β [rad/rad] (≥ 0; seed 0): turn
                                coordination, positive β (air from the right) → δr < 0 (nose
                                right, into the wind)
    rudder_limit_rad : float    |δr − δr_trim| limit [rad]
    rudder_rate_radps : float   δr rate limit [rad/s] (0 = none)
    """

    k_r: float = YAW_DAMPER["k_r"].default
    washout_omega0_radps: float = YAW_DAMPER["washout_omega0_radps"].default
    k_beta: float = YAW_DAMPER["k_beta"].default
    rudder_limit_rad: float = YAW_DAMPER["rudder_limit_rad"].default
    rudder_rate_radps: float = YAW_DAMPER["rudder_rate_radps"].default

    def __post_init__(self) -> None:
        if self.k_r == 0.0:  # the more useful message first
            raise ValueError("YawDamperGains.k_r must be nonzero (disable the yaw damper instead)")
        YAW_DAMPER.check(self)  # the declared ranges (one declaration: files, nodes, docs)

    def pid_gains(self, trim: float = 0.0) -> PIDGains:
        return PIDGains(
            kp=self.k_r,
            output_min=trim - self.rudder_limit_rad,
            output_max=trim + self.rudder_limit_rad,
            rate_limit_per_s=rate_limit(self.rudder_rate_radps),
        )


@dataclass(frozen=True)
class RollGains:
    """Roll autopilot: inner δa = k_p (p_r − p), outer p_r = k_φ (φ_r − φ) (seed 001).

    Attributes
    ----------
    k_p : float                 inner gain [rad δa/(rad/s)] = [s] (seed −1)
    k_phi : float               outer gain [1/s] (seed 1.5)
    ki_phi_per_s2 : float       outer-loop integral gain [1/s²] (≥ 0; seed 0): p_r += k_iφ
                                ∫(φ_r − φ); removes the bank error of a P loop, which needs a
                                steady δa in a turn
    p_ref_limit_radps : float   |p_r| limit [rad/s]
    phi_ref_limit_rad : float   |φ_r| limit [rad]
    aileron_limit_rad : float   |δa − δa_trim| limit [rad]
    aileron_rate_radps : float  δa rate limit [rad/s] (0 = none)
    """

    k_p: float = ROLL["k_p"].default
    k_phi: float = ROLL["k_phi"].default
    ki_phi_per_s2: float = ROLL["ki_phi_per_s2"].default
    p_ref_limit_radps: float = ROLL["p_ref_limit_radps"].default
    phi_ref_limit_rad: float = ROLL["phi_ref_limit_rad"].default
    aileron_limit_rad: float = ROLL["aileron_limit_rad"].default
    aileron_rate_radps: float = ROLL["aileron_rate_radps"].default

    def __post_init__(self) -> None:
        ROLL.check(self)  # the declared ranges (one declaration: files, nodes, docs)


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

    k_h_radpm: float = ALTITUDE_HOLD["k_h_radpm"].default
    ki_h_radpm_s: float = ALTITUDE_HOLD["ki_h_radpm_s"].default
    k_hdot_radpmps: float = ALTITUDE_HOLD["k_hdot_radpmps"].default
    theta_ref_min_rad: float = ALTITUDE_HOLD["theta_ref_min_rad"].default
    theta_ref_max_rad: float = ALTITUDE_HOLD["theta_ref_max_rad"].default

    def __post_init__(self) -> None:
        ALTITUDE_HOLD.check(self)  # the declared ranges (one declaration: files, nodes, docs)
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

    k_psi: float = HEADING_HOLD["k_psi"].default
    ki_psi_per_s: float = HEADING_HOLD["ki_psi_per_s"].default
    phi_ref_limit_rad: float = HEADING_HOLD["phi_ref_limit_rad"].default

    def __post_init__(self) -> None:
        HEADING_HOLD.check(self)  # the declared ranges (one declaration: files, nodes, docs)


@dataclass(frozen=True)
class AirspeedHoldGains:
    """Throttle δt = δt_trim + k_v (V_r − V) + k_iv ∫(V_r − V), limited to [0, 1].

    Attributes
    ----------
    k_v_per_mps : float         [1/(m/s)] (≥ 0)
    ki_v_per_m : float          [1/m] (≥ 0)
    """

    k_v_per_mps: float = AIRSPEED_HOLD["k_v_per_mps"].default
    ki_v_per_m: float = AIRSPEED_HOLD["ki_v_per_m"].default

    def __post_init__(self) -> None:
        AIRSPEED_HOLD.check(self)  # the declared ranges (one declaration: files, nodes, docs)
