"""Gain design for the autopilot loops: the seeds' linear models and the procedures that pick each
gain.
Size: each seed model sits with the procedure that picks gains on it, with the provenance of
its numbers; the gain types are in flight_control.autopilot.gains.

Linear models
-------------
* :func:`seed001_b747_lon`, :func:`seed001_b747_lat`: the Boeing 747 (40,000 ft, M 0.8, Etkin &
  Reid) matrices printed in seed 001 (English units there: u, w, v [ft/s]), converted here to SI by
  x_SI = T x with T = diag(0.3048 for velocities, 1 for rates/angles): A_SI = T A T⁻¹, B_SI = T B.
  A_lat, A_lon, B_lon and L'_δa = −0.1431 are the seed's; the rest of B_lat (Y_δr/m, L'_δr, N'_δa,
  N'_δr) is not printed in the seed and is taken from the course-derived file quoted in
  ``shared/reference/b747_etkin.yaml`` (``B_lat_coursefile``).  The seed's roll-loop slide prints
  A_lat(1,3) as "−0.774": a slip for −774 (the lateral-modes slide and the yaml agree on −774).
* :func:`seed000_missile_lon`: the 1000 kg missile at Mach 0.8, 500 m of seed 000 (states V, γ, α,
  q, θ, z with z the altitude, input δm), exactly as printed there.
* :func:`linear_models_from_plant`: the same (u, w, q, θ) / (v, p, r, φ) forms from the nonlinear
  plant by trim + central-difference Jacobians (:mod:`flight_sim.trim`,
  :mod:`flight_sim.linearize`).

Design procedures (the numbers they give are in ``docs/autopilot.md``)
-----------------------------------------------------------------------
* :func:`gain_for_damping`: scan a gain along the root locus and pick the one whose closed-loop
  mode reaches a target damping (seed 001 picks k_q = −1 this way; the phugoid 2×2 gives k_θ = −0.2
  for ζ = 0.7, the seed then uses k_θ = −0.5).
* :func:`roll_rate_gain_for_time_constant`: k_p from τ of the pure-roll closed loop.
* :func:`largest_gain_meeting`: the largest gain whose closed loop keeps ζ ≥ ζ_min (and a phase
  margin).
* :func:`roll_design_scan`: grid over the roll/yaw gains on the full lateral model.
* :func:`design_b747_seed`, :func:`design_b747`, :func:`design_missile`: the complete loop sets.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import control
import numpy as np
import numpy.typing as npt

from flight_control import closed_loop as cl
from flight_control import loop_metrics as lm
from flight_control import statespace as lss
from flight_control.analysis.linear_model import load_model
from flight_control.autopilot import (
    AirspeedHoldGains,
    AltitudeHoldGains,
    HeadingHoldGains,
    PitchHoldGains,
    PitchSASGains,
    RollGains,
    YawDamperGains,
)
from flight_sim import linearize as lin
from flight_sim.constants import FT_M
from flight_sim.trim import TrimPoint, trim
from flight_sim.vehicle import load_vehicle

# Seed 001 "B747 longitudinal" (English units: u, w [ft/s], q [rad/s], θ [rad]; δe [rad], δt [-]).
A_LON_SEED = np.array(
    [
        [-0.006868, 0.01395, 0.0, -32.2],
        [-0.09055, -0.3151, 773.98, 0.0],
        [0.0001187, -0.001026, -0.4285, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ]
)
B_LON_SEED = np.array([[-0.000187, 9.66], [-17.85, 0.0], [-1.158, 0.0], [0.0, 0.0]])
# Seed 001 "Lateral Dynamic Modes" (v [ft/s], p, r [rad/s], φ [rad]); inputs (δa, δr) [rad].
A_LAT_SEED = np.array(
    [
        [-0.0558, 0.0, -774.0, 32.2],
        [-0.003865, -0.4342, 0.4136, 0.0],
        [0.001086, -0.006112, -0.1458, 0.0],
        [0.0, 1.0, 0.0, 0.0],
    ]
)
# L'_δa = −0.1431 from seed 001 (roll-loop slide); other entries: course file (see module
# docstring).
B_LAT_SEED = np.array([[0.0, 5.642], [-0.1431, 0.1144], [0.003741, -0.4859], [0.0, 0.0]])
U0_B747_MPS = 774.0 * FT_M  # seed 001 trim speed 774 ft/s = 235.9 m/s

# Seed 000 numerical application: states (V [m/s], γ, α [rad], q [rad/s], θ [rad], z [m]), input δm
# [rad].
A_MISSILE_SEED = np.array(
    [
        [-0.0146, -0.0362, -0.0011, 0.0, 0.0, 0.0],
        [0.0716, 0.0, 0.7884, 0.0, 0.0, 0.0],
        [-0.0716, 0.0, -0.7884, 1.0, 0.0, 0.0],
        [0.0, 0.0, -13.2258, -0.7808, 0.0, 0.0],
        [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 270.6795, 0.0, 0.0, 0.0, 0.0],
    ]
)
B_MISSILE_SEED = np.array([[0.0], [0.1798], [-0.1798], [-13.735], [0.0], [0.0]])
V_MISSILE_MPS = 270.6795  # seed 000 V_eq (A[5,1] = V_eq: ż = V γ)


def _to_si(
    a: npt.NDArray[np.float64], b: npt.NDArray[np.float64], velocity_idx: Sequence[int]
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    t = np.ones(a.shape[0])
    t[list(velocity_idx)] = FT_M
    return np.diag(t) @ a @ np.diag(1.0 / t), np.diag(t) @ b


def seed001_b747_lon() -> Any:
    """747 longitudinal model of seed 001 in SI: states u, w [m/s], q [rad/s], theta [rad]; inputs
    elevator [rad], throttle [-]."""
    a, b = _to_si(A_LON_SEED, B_LON_SEED, (0, 1))
    names = ["u_mps", "w_mps", "q_radps", "theta_rad"]
    return control.ss(
        a, b, np.eye(4), 0.0, states=names, inputs=["elevator", "throttle"], outputs=names
    )


def seed001_b747_lat() -> Any:
    """747 lateral model of seed 001 in SI: states v [m/s], p, r [rad/s], phi [rad]; inputs
    aileron, rudder [rad]."""
    a, b = _to_si(A_LAT_SEED, B_LAT_SEED, (0,))
    names = ["v_mps", "p_radps", "r_radps", "phi_rad"]
    return control.ss(
        a, b, np.eye(4), 0.0, states=names, inputs=["aileron", "rudder"], outputs=names
    )


def seed000_missile_lon() -> Any:
    """Missile longitudinal model of seed 000 (states V, gamma, alpha, q, theta, z; input elevator
    = δm)."""
    names = ["V_rel", "gamma_rad", "alpha_rad", "q_radps", "theta_rad", "z_m"]
    return control.ss(
        A_MISSILE_SEED,
        B_MISSILE_SEED,
        np.eye(6),
        0.0,
        states=names,
        inputs=["elevator"],
        outputs=names,
    )


def missile_theta_form(missile: Any) -> Any:
    """Seed-000 model in the minimal states (V, gamma, theta, q, z), eliminating α = θ − γ.

    In the printed form θ is a sixth state integrating q while α̇ = q − γ̇ already holds,
    so θ − α − γ is constant: an uncontrollable pole at exactly 0 that would remain in every closed
    loop.  With x_r = (V, γ, α, q) and x' = T x_r, T mapping α → θ = α + γ: A' = T A_r T⁻¹, B' = T
    B_r; z (altitude, ż = V_eq γ) is kept.  Accepts a ``control.StateSpace`` or an analysis
    ``LinearModel``.
    """
    sys = lss.as_statespace(missile)
    names = list(sys.state_labels)
    idx = [names.index(s) for s in ("V_rel", "gamma_rad", "alpha_rad", "q_radps")]
    ar = sys.A[np.ix_(idx, idx)]
    br = sys.B[idx, :]
    t = np.eye(4)
    t[2, 1] = 1.0  # θ = γ + α
    a4 = t @ ar @ np.linalg.inv(t)
    b4 = t @ br
    iz = names.index("z_m")
    zrow = sys.A[iz, idx] @ np.linalg.inv(t)
    a = np.zeros((5, 5))
    a[:4, :4] = a4
    a[4, :4] = zrow
    b = np.vstack([b4, sys.B[[iz], :]])
    xs = ["V_rel", "gamma_rad", "theta_rad", "q_radps", "z_m"]
    return control.ss(a, b, np.eye(5), 0.0, states=xs, inputs=list(sys.input_labels), outputs=xs)


# ----------------------------------------------------------------------------- procedures


def gain_for_damping(
    analyse: Callable[[float], Any],
    gains: Iterable[float],
    zeta_target: float,
    mode_filter: Callable[[complex], bool] | None = None,
) -> tuple[float, float]:
    """Root-locus scan: the gain whose closed loop has the smallest |ζ_min − ζ_target| (stable
    only).

    Parameters
    ----------
    analyse : callable ``k -> LoopAnalysis`` (or ndarray of poles)
    gains : array of candidate gains
    zeta_target : float
    mode_filter : callable ``pole -> bool`` selecting which oscillatory poles count (default: all)

    Returns
    -------
    (k, zeta) : the chosen gain and its damping
    """
    best: tuple[float, float] | None = None
    for k in gains:
        res = analyse(k)
        poles = res.poles if hasattr(res, "poles") else np.asarray(res)
        if np.max(poles.real) >= 0.0:
            continue
        osc = [p for p in poles if p.imag > 1e-9 and (mode_filter is None or mode_filter(p))]
        zeta = min((-p.real / abs(p) for p in osc), default=1.0)
        if best is None or abs(zeta - zeta_target) < abs(best[1] - zeta_target):
            best = (float(k), zeta)
    if best is None:
        raise ValueError("no stabilizing gain in the scanned range")
    return best


def roll_rate_gain_for_time_constant(l_p: float, l_da: float, tau_s: float) -> float:
    """k_p with τ = 1/|L_p − k_p L_δa| for the pure-roll closed loop (seed 001): k_p = (L_p +
    1/τ)/L_δa."""
    if tau_s <= 0.0:
        raise ValueError(f"tau_s must be > 0, got {tau_s!r}")
    return (l_p + 1.0 / tau_s) / l_da


def largest_gain_meeting(
    analyse: Callable[[float], Any],
    gains: Iterable[float],
    zeta_min: float,
    phase_margin_min_deg: float = 0.0,
) -> tuple[float, Any]:
    """Largest |k| in ``gains`` whose closed loop is stable with every oscillatory pole ζ ≥
    ``zeta_min`` and phase margin ≥ ``phase_margin_min_deg``; returns (k, LoopAnalysis)."""
    best: tuple[float, Any] | None = None
    for k in sorted(gains, key=abs):
        res = analyse(k)
        if (
            np.max(res.poles.real) < 0.0
            and res.min_damping >= zeta_min
            and (
                not np.isfinite(res.phase_margin_deg)
                or res.phase_margin_deg >= phase_margin_min_deg
            )
        ):
            best = (float(k), res)
    if best is None:
        raise ValueError(f"no gain in the scanned range reaches zeta >= {zeta_min}")
    return best


def roll_design_scan(
    lat: Any,
    airspeed_mps: float | None,
    k_p: Sequence[float] = (-1.0, -2.0, -3.0, -4.0),
    k_phi: Sequence[float] = (1.0, 1.5, 2.0),
    ki_phi: Sequence[float] = (0.0, 0.05, 0.1),
    k_beta: Sequence[float] = (0.0, 1.0, 2.0),
    overshoot_max_pct: float = 8.0,
    yaw: YawDamperGains | None = None,
) -> list[tuple[float, ...]]:
    """Grid over (k_p, k_φ, k_iφ, k_β) of the full lateral model with the washout yaw damper
    closed: rows ``(settling_5pct_s, overshoot_pct, k_p, k_phi, ki_phi, k_beta, zeta_min)`` of the
    stable sets with overshoot ≤ ``overshoot_max_pct``, fastest first (φ/φ_r unit step, 40 s)."""
    yaw = YawDamperGains() if yaw is None else yaw
    rows: list[tuple[float, ...]] = []
    for kp in k_p:
        for kphi in k_phi:
            for ki in ki_phi:
                for kb in k_beta:
                    res = cl.roll_outer(
                        lat,
                        RollGains(k_p=kp, k_phi=kphi, ki_phi_per_s2=ki),
                        YawDamperGains(
                            k_r=yaw.k_r, washout_omega0_radps=yaw.washout_omega0_radps, k_beta=kb
                        ),
                        airspeed_mps,
                    )
                    if np.max(res.poles.real) >= -1e-9:
                        continue
                    t, y = res.step_response(40.0, 2001)
                    os_ = 100.0 * max(0.0, float(np.max(y)) - 1.0)
                    out = np.where(np.abs(y - 1.0) > 0.05)[0]
                    ts = float(t[out[-1]]) if out.size else 0.0
                    if os_ <= overshoot_max_pct:
                        rows.append((ts, os_, kp, kphi, ki, kb, res.min_damping))
    return sorted(rows)


@dataclass(frozen=True)
class Design:
    """A designed loop set: gains plus the closed-loop analyses that justify them (name →
    LoopAnalysis)."""

    pitch_hold: PitchHoldGains
    pitch_sas: PitchSASGains
    altitude_hold: AltitudeHoldGains
    yaw_damper: YawDamperGains | None = None
    roll: RollGains | None = None
    heading_hold: HeadingHoldGains | None = None
    airspeed_hold: AirspeedHoldGains | None = None
    analyses: dict[str, Any] | None = None


def design_b747_seed(lon: Any = None, lat: Any = None) -> Design:
    """Seed 001's loop set on the 747 linear models (default: the seed's printed matrices): pitch
    hold P/PI/PID with K = −0.5, SAS k_θ = −0.5, k_q = −1, yaw damper k_r = −1.9 with ω0 = 0.1
    rad/s, roll k_p = −1, k_φ = 1.5.  Returns a :class:`Design` whose analyses hold every loop."""
    lon = seed001_b747_lon() if lon is None else lss.as_statespace(lon)
    lat = seed001_b747_lat() if lat is None else lss.as_statespace(lat)
    pitch = PitchHoldGains(k=-0.5, variant="PID")
    sas = PitchSASGains(k_theta=-0.5, k_q=-1.0)
    yaw = YawDamperGains(k_r=-1.9, washout_omega0_radps=0.1)
    roll = RollGains(k_p=-1.0, k_phi=1.5)
    an = {
        "pitch_hold_P": cl.pitch_hold(lon, PitchHoldGains(k=-0.5, variant="P")),
        "pitch_hold_PI": cl.pitch_hold(lon, PitchHoldGains(k=-0.5, variant="PI")),
        "pitch_hold_PID": cl.pitch_hold(lon, pitch),
        "pitch_sas": cl.pitch_sas(lon, sas),
        "yaw_damper": cl.yaw_damper(lat, yaw),
        "yaw_damper_no_washout": cl.yaw_damper(
            lat, YawDamperGains(k_r=-1.9, washout_omega0_radps=0.0)
        ),
        "roll_inner": cl.roll_inner(lat, roll, yaw),
        "roll_outer": cl.roll_outer(lat, roll, yaw),
    }
    return Design(pitch, sas, AltitudeHoldGains(), yaw, roll, None, None, an)


def design_b747(lon: Any = None, lat: Any = None, u0_mps: float = U0_B747_MPS) -> Design:
    """The flown loop set (``config/gains/b747_autopilot.yaml``), designed on the 747 linear
    models.

    * pitch hold, pitch SAS, yaw-damper k_r and ω0: the seed's (see :func:`design_b747_seed`);
    * roll: the seed's k_p = −1, k_φ = 1.5 settle slowly on the full lateral model (a steady turn
      needs a steady aileron, so a P outer loop keeps a bank error, and the sideslip built up in
      the roll slows it); :func:`roll_design_scan` shortlists (k_p, k_φ, k_iφ, k_β) by linear 5 %
      settling with overshoot ≤ 8 %; the first entry with k_iφ > 0 (no steady bank error) that also
      settles the nonlinear 30° step and roll-out within 10 s is k_p = −3, k_φ = 1.5, k_iφ = 0.05
      1/s², k_β = 2 (docs/autopilot.md lists the candidates tried);
    * auto-throttle k_v = 0.1 1/(m/s), k_iv = 0.01 1/m: at M 0.8 and constant thrust, holding
      altitude with the elevator alone is unstable on this model (pole at +0.0015 1/s: raising θ at
      constant thrust ends in a descent), so altitude hold is designed with the speed loop closed;
    * altitude hold: largest k_h (k_ḣ = 5 k_h s) with every closed-loop pair ζ ≥ 0.3;
    * heading hold: k_ψ = φ_max/15° = 2 (a 15° heading error asks for the 30° bank limit), checked
      on the lateral model with ψ.
    """
    lon = seed001_b747_lon() if lon is None else lss.as_statespace(lon)
    lat = seed001_b747_lat() if lat is None else lss.as_statespace(lat)
    seed = design_b747_seed(lon, lat)
    pitch, sas = seed.pitch_hold, seed.pitch_sas
    yaw = YawDamperGains(
        k_r=-1.9, washout_omega0_radps=0.1, k_beta=2.0, rudder_limit_rad=math.radians(10.0)
    )
    roll = RollGains(
        k_p=-3.0,
        k_phi=1.5,
        ki_phi_per_s2=0.05,
        p_ref_limit_radps=math.radians(10.0),
        phi_ref_limit_rad=math.radians(35.0),
        aileron_limit_rad=math.radians(20.0),
    )
    speed = AirspeedHoldGains(k_v_per_mps=0.1, ki_v_per_m=0.01)
    an = dict(seed.analyses or {})
    an["roll_outer_flown"] = cl.roll_outer(lat, roll, yaw, u0_mps)
    an["roll_inner_flown"] = cl.roll_inner(lat, roll, yaw, u0_mps)
    an["altitude_hold_no_throttle"] = cl.altitude_hold(
        lon, pitch, AltitudeHoldGains(k_h_radpm=5e-4, k_hdot_radpmps=2.5e-3), u0_mps
    )
    k_h, an["altitude_hold"] = largest_gain_meeting(
        lambda k: cl.altitude_hold(
            lon, pitch, AltitudeHoldGains(k_h_radpm=k, k_hdot_radpmps=5.0 * k), u0_mps, speed
        ),
        [1e-4 * i for i in range(1, 21)],
        0.3,
    )
    alt = AltitudeHoldGains(
        k_h_radpm=k_h,
        k_hdot_radpmps=5.0 * k_h,
        theta_ref_min_rad=math.radians(-5.0),
        theta_ref_max_rad=math.radians(8.0),
    )
    hdg = HeadingHoldGains(
        k_psi=math.radians(30.0) / math.radians(15.0), phi_ref_limit_rad=math.radians(30.0)
    )
    an["heading_hold"] = cl.heading_hold(lat, roll, hdg, yaw, u0_mps)
    return Design(pitch, sas, alt, yaw, roll, hdg, speed, an)


def design_missile(model: Any = None) -> Design:
    """Longitudinal loop set for ``missile_m08`` on seed 000's printed model, with the analysis
    tools.

    ``model``: default ``flight_control.analysis.linear_model.load_model("seed000_printed")``; used
    in the minimal (V, γ, θ, q, z) form of :func:`missile_theta_form`.

    1. Pitch-rate damper δm = −k_q q: root locus of k_q; the short period (named by participation
       factors, :func:`flight_control.loop_metrics.named_modes`) reaches ζ = 0.7 (open loop 0.211).
    2. Pitch hold δm = K(1 + k_i/s)(θ_r − θ) − k_q q (the PID with its derivative on the measured
       θ̇ = q,
       k_d = k_q/K): k_i = 0.2 1/s; largest |K| with every pair ζ ≥ 0.35 and phase margin ≥ 45°.
    3. Altitude hold θ_r = k_h (h_r − h) − k_ḣ ḣ, k_ḣ = 1 s · k_h: largest k_h with ζ ≥ 0.33 and
       phase margin ≥ 45° (the missile, on the front side of its drag curve, needs no
       auto-throttle).

    Lateral loops are not designed: seed 000 gives no lateral data (a cruciform missile's yaw
    channel would reuse the pitch design by symmetry).
    """
    if model is None:
        model = load_model("seed000_printed")
    full = missile_theta_form(model)
    pitch_sys = lss.drop_states(full, ["z_m"])
    # step 1 on the printed (V, γ, α, q) states, so the modes can be named from α and q
    # participation
    printed_vgaq = lss.drop_states(model, ["theta_rad", "z_m"])

    def sp_zeta(sys: Any) -> float:  # an overdamped short period splits into two real modes: ζ = 1
        try:
            return lm.find_named_mode(sys, "short period").zeta
        except KeyError:
            return 1.0

    best: tuple[float, float] | None = None
    for kq in np.linspace(-0.02, -0.6, 59):
        z = sp_zeta(cl.pitch_sas(printed_vgaq, PitchSASGains(k_theta=0.0, k_q=kq)).closed_loop)
        if best is None or abs(z - 0.7) < abs(best[1] - 0.7):
            best = (float(kq), z)
    assert best is not None  # the scan has 59 gains
    k_q = round(best[0], 2)
    ki = 0.2

    def mk(k: float) -> PitchHoldGains:
        return PitchHoldGains(k=k, variant="PID", integral_per_s=ki, derivative_s=k_q / k)

    k, pitch_an = largest_gain_meeting(
        lambda k: cl.longitudinal_loops(pitch_sys, mk(k)),
        [-0.25 * i for i in range(1, 25)],
        0.35,
        45.0,
    )
    pitch = mk(k)
    k_h, alt_an = largest_gain_meeting(
        lambda kh: cl.altitude_hold(
            full, pitch, AltitudeHoldGains(k_h_radpm=kh, k_hdot_radpmps=kh), None
        ),
        [2.5e-4 * i for i in range(1, 21)],
        0.33,
        45.0,
    )
    alt = AltitudeHoldGains(
        k_h_radpm=k_h,
        k_hdot_radpmps=k_h,
        theta_ref_min_rad=math.radians(-10.0),
        theta_ref_max_rad=math.radians(10.0),
    )
    sas = PitchSASGains(k_theta=k, k_q=k_q)
    an = {
        "q_damper": cl.pitch_sas(printed_vgaq, PitchSASGains(k_theta=0.0, k_q=k_q)),
        "pitch_hold": pitch_an,
        "pitch_sas": cl.pitch_sas(pitch_sys, sas),
        "altitude_hold": alt_an,
    }
    return Design(pitch, sas, alt, analyses=an)


def linear_models_from_plant(
    plant: Any = None, point: TrimPoint | None = None
) -> tuple[Any, Any, TrimPoint]:
    """(lon, lat, trim point) of the nonlinear plant: trim (default: the vehicle's nominal
    condition) and Jacobians, in the same named SI forms as :func:`seed001_b747_lon` /
    :func:`seed001_b747_lat`."""
    plant = load_vehicle("b747_cruise") if plant is None else plant
    point = trim(plant) if point is None else point
    full = lin.linearize(plant, point, outputs=())
    lon = lss.as_statespace(lin.etkin_longitudinal(full))
    lat = lss.as_statespace(lin.etkin_lateral(full, with_heading_position=False))
    return lon, lat, point
