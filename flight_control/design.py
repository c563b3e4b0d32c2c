"""Gain design for the autopilot loops: the seeds' linear models and the procedures that pick each gain.

Linear models
-------------
* :func:`seed001_b747_lon`, :func:`seed001_b747_lat`: the Boeing 747 (40,000 ft, M 0.8, Etkin & Reid)
  matrices printed in seed 001 (English units there: u, w, v [ft/s]), converted here to SI by
  x_SI = T x with T = diag(0.3048 for velocities, 1 for rates/angles): A_SI = T A T⁻¹, B_SI = T B.
  A_lat, A_lon, B_lon and L'_δa = −0.1431 are the seed's; the rest of B_lat (Y_δr/m, L'_δr, N'_δa,
  N'_δr) is not printed in the seed and is taken from the course-derived file quoted in
  ``shared/reference/b747_etkin.yaml`` (``B_lat_coursefile``).  The seed's roll-loop slide prints
  A_lat(1,3) as "−0.774": a slip for −774 (the lateral-modes slide and the yaml agree on −774).
* :func:`seed000_missile_lon`: the 1000 kg missile at Mach 0.8, 500 m of seed 000 (states V, γ, α, q, θ, z
  with z the altitude, input δm), exactly as printed there.
* :func:`linear_models_from_plant`: the same forms from the nonlinear plant by trim + Jacobians
  (engineer C's ``flight_sim.trim`` / ``flight_sim.linearize``), used when they are available.

Design procedures (the numbers they give are in ``docs/autopilot.md``)
-----------------------------------------------------------------------
* :func:`gain_for_damping`: scan a gain along the root locus and pick the one whose closed-loop mode
  reaches a target damping (seed 001 picks k_q = −1 this way; the phugoid 2×2 gives k_θ = −0.2 for
  ζ = 0.7, the seed then uses k_θ = −0.5).
* :func:`roll_rate_gain_for_time_constant`: k_p from τ of the pure-roll closed loop.
* :func:`design_b747` / :func:`design_missile`: the complete loop sets.
"""
import math
from dataclasses import dataclass

import control
import numpy as np

from flight_control import closed_loop as cl
from flight_control.autopilot import (AltitudeHoldGains, HeadingHoldGains, PitchHoldGains, PitchSASGains,
                                      RollGains, YawDamperGains)

FT_M = 0.3048  # international foot [m] (exact)

# Seed 001 "B747 longitudinal" (English units: u, w [ft/s], q [rad/s], θ [rad]; δe [rad], δt [-]).
A_LON_SEED = np.array([[-0.006868, 0.01395, 0.0, -32.2],
                       [-0.09055, -0.3151, 773.98, 0.0],
                       [0.0001187, -0.001026, -0.4285, 0.0],
                       [0.0, 0.0, 1.0, 0.0]])
B_LON_SEED = np.array([[-0.000187, 9.66], [-17.85, 0.0], [-1.158, 0.0], [0.0, 0.0]])
# Seed 001 "Lateral Dynamic Modes" (v [ft/s], p, r [rad/s], φ [rad]); inputs (δa, δr) [rad].
A_LAT_SEED = np.array([[-0.0558, 0.0, -774.0, 32.2],
                       [-0.003865, -0.4342, 0.4136, 0.0],
                       [0.001086, -0.006112, -0.1458, 0.0],
                       [0.0, 1.0, 0.0, 0.0]])
# L'_δa = −0.1431 from seed 001 (roll-loop slide); other entries: course file (see module docstring).
B_LAT_SEED = np.array([[0.0, 5.642], [-0.1431, 0.1144], [0.003741, -0.4859], [0.0, 0.0]])
U0_B747_MPS = 774.0 * FT_M          # seed 001 trim speed 774 ft/s = 235.9 m/s

# Seed 000 numerical application: states (V [m/s], γ, α [rad], q [rad/s], θ [rad], z [m]), input δm [rad].
A_MISSILE_SEED = np.array([[-0.0146, -0.0362, -0.0011, 0.0, 0.0, 0.0],
                           [0.0716, 0.0, 0.7884, 0.0, 0.0, 0.0],
                           [-0.0716, 0.0, -0.7884, 1.0, 0.0, 0.0],
                           [0.0, 0.0, -13.2258, -0.7808, 0.0, 0.0],
                           [0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
                           [0.0, 270.6795, 0.0, 0.0, 0.0, 0.0]])
B_MISSILE_SEED = np.array([[0.0], [0.1798], [-0.1798], [-13.735], [0.0], [0.0]])
V_MISSILE_MPS = 270.6795             # seed 000 V_eq (A[5,1] = V_eq: ż = V γ)


def _to_si(a, b, velocity_idx):
    t = np.ones(a.shape[0])
    t[list(velocity_idx)] = FT_M
    return np.diag(t) @ a @ np.diag(1.0 / t), np.diag(t) @ b


def seed001_b747_lon():
    """747 longitudinal model of seed 001 in SI: states u, w [m/s], q [rad/s], theta [rad]; inputs
    elevator [rad], throttle [-]."""
    a, b = _to_si(A_LON_SEED, B_LON_SEED, (0, 1))
    names = ["u", "w", "q", "theta"]
    return control.ss(a, b, np.eye(4), 0.0, states=names, inputs=["elevator", "throttle"], outputs=names)


def seed001_b747_lat():
    """747 lateral model of seed 001 in SI: states v [m/s], p, r [rad/s], phi [rad]; inputs aileron,
    rudder [rad]."""
    a, b = _to_si(A_LAT_SEED, B_LAT_SEED, (0,))
    names = ["v", "p", "r", "phi"]
    return control.ss(a, b, np.eye(4), 0.0, states=names, inputs=["aileron", "rudder"], outputs=names)


def seed000_missile_lon():
    """Missile longitudinal model of seed 000 (states V, gamma, alpha, q, theta, z; input elevator = δm)."""
    names = ["V", "gamma", "alpha", "q", "theta", "z"]
    return control.ss(A_MISSILE_SEED, B_MISSILE_SEED, np.eye(6), 0.0, states=names, inputs=["elevator"],
                      outputs=names)


def missile_as_uw(missile):
    """Missile model re-expressed with ``w`` [m/s] and ``h`` [m] so the 747 loop functions apply:
    w ≈ V_eq α (small α), h = z.  States (V, gamma, w, q, theta, h)."""
    t = np.diag([1.0, 1.0, V_MISSILE_MPS, 1.0, 1.0, 1.0])
    a = t @ missile.A @ np.linalg.inv(t)
    b = t @ missile.B
    names = ["u", "gamma", "w", "q", "theta", "h"]
    return control.ss(a, b, np.eye(6), 0.0, states=names, inputs=["elevator"], outputs=names)


# ----------------------------------------------------------------------------- procedures


def gain_for_damping(analyse, gains, zeta_target, mode_filter=None):
    """Root-locus scan: the gain whose closed loop has the smallest |ζ_min − ζ_target| (stable only).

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
    best = None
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


def roll_rate_gain_for_time_constant(l_p, l_da, tau_s):
    """k_p with τ = 1/|L_p − k_p L_δa| for the pure-roll closed loop (seed 001): k_p = (L_p + 1/τ)/L_δa."""
    if tau_s <= 0.0:
        raise ValueError(f"tau_s must be > 0, got {tau_s!r}")
    return (l_p + 1.0 / tau_s) / l_da


@dataclass(frozen=True)
class Design:
    """A designed loop set: gains plus the closed-loop analyses that justify them (name → LoopAnalysis)."""

    pitch_hold: PitchHoldGains
    pitch_sas: PitchSASGains
    altitude_hold: AltitudeHoldGains
    yaw_damper: YawDamperGains
    roll: RollGains
    heading_hold: HeadingHoldGains
    analyses: dict


def design_b747(lon=None, lat=None):
    """The seed-001 loop set on the 747 linear models (default: the seed's printed matrices).

    Pitch hold, pitch SAS, yaw damper and roll gains are the seed's; altitude-hold and heading-hold
    gains are chosen here by root-locus scans for ζ ≈ 0.7 of the slowest closed-loop pair with the
    inner loops closed (procedure and plots in docs/autopilot.md).
    """
    lon = seed001_b747_lon() if lon is None else cl.as_statespace(lon)
    lat = seed001_b747_lat() if lat is None else cl.as_statespace(lat)
    pitch = PitchHoldGains(k=-0.5, variant="PID")
    sas = PitchSASGains(k_theta=-0.5, k_q=-1.0)
    yaw = YawDamperGains(k_r=-1.9, washout_omega0_radps=0.1)
    roll = RollGains(k_p=-1.0, k_phi=1.5)
    an = {"pitch_hold_P": cl.pitch_hold(lon, PitchHoldGains(k=-0.5, variant="P")),
          "pitch_hold_PI": cl.pitch_hold(lon, PitchHoldGains(k=-0.5, variant="PI")),
          "pitch_hold_PID": cl.pitch_hold(lon, pitch),
          "pitch_sas": cl.pitch_sas(lon, sas),
          "yaw_damper": cl.yaw_damper(lat, yaw),
          "roll_inner": cl.roll_inner(lat, roll, yaw),
          "roll_outer": cl.roll_outer(lat, roll, yaw)}
    # altitude hold: k_ḣ fixed at 10 × k_h (lead at 0.1 rad/s), scan k_h
    k_h, _ = gain_for_damping(
        lambda k: cl.altitude_hold(lon, pitch, AltitudeHoldGains(k_h_radpm=k, k_hdot_radpmps=10 * k), U0_B747_MPS),
        np.linspace(1e-4, 3e-3, 59), 0.7, mode_filter=lambda p: abs(p) < 0.3)
    alt = AltitudeHoldGains(k_h_radpm=round(k_h, 5), k_hdot_radpmps=round(10 * k_h, 4))
    an["altitude_hold"] = cl.altitude_hold(lon, pitch, alt, U0_B747_MPS)
    k_psi, _ = gain_for_damping(lambda k: cl.heading_hold(lat, roll, HeadingHoldGains(k_psi=k), yaw),
                                np.linspace(0.2, 4.0, 39), 0.7, mode_filter=lambda p: abs(p) < 0.8)
    hdg = HeadingHoldGains(k_psi=round(k_psi, 2))
    an["heading_hold"] = cl.heading_hold(lat, roll, hdg, yaw)
    return Design(pitch, sas, alt, yaw, roll, hdg, an)
