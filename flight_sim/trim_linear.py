"""The seed's linear trim estimate (seed 001, "Linear Trim Estimation", Cramer's rule), for every
aero model: a fast first answer beside the nonlinear :func:`flight_sim.trim.solve_trim`.

Seed 001: with T = D and L = W, ``C_L,trim = W / (½ ρ V² S) = C_L0 + C_Lα α + C_Lδe δe`` and
``C_m = C_m0 + C_mα α + C_mδe δe = 0``; by Cramer's rule, with Δ = C_Lα C_mδe − C_Lδe C_mα,

    α_trim = (C_m0 C_Lδe + C_mδe (C_L,trim − C_L0)) / Δ,
    δe_trim = −(C_m0 C_Lα + C_mα (C_L,trim − C_L0)) / Δ

(the seed writes it with C_L0 = 0).  Here the same 2×2 system is written dimensionally, lift
L [N] and pitching moment M [N m] against α and δe, so it needs no reference geometry and works
for any :class:`flight_sim.aero.base.AeroModel`: L0, M0 and the four slopes are taken from the
model itself at α = δe = 0 (central differences of 1e-4 rad: exact for a model linear in α and
δe, the tangent otherwise).  The q̄ S (c̄) factors cancel, so for a linear model the result is the
seed's formula to round-off (``test_trim.py`` checks it against the 747 file's coefficients).

Generalised to the trim conditions of :class:`flight_sim.trim.TrimSpec`: the lift asked for is
n W with n = cos γ (straight), cos γ / cos φ (coordinated turn) or the pull-up's n, the model is
evaluated at the manoeuvre's body rates (turn: ω (0, sin φ, cos φ) at θ ≈ 0; pull-up: q = (n −
cos γ) g/V), thrust T = D + W sin γ (or, with a fixed throttle, sin γ = (T − D)/W), and the
throttle from the propulsion model's thrust at the throttle limits (affine in throttle for every
shipped law).  It ignores the thrust's lift (T sin α), the β and lateral trims, and everything
the seed linearizes away; the nonlinear trim does not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from flight_sim.aero.base import ELEVATOR, THROTTLE, AirData
from flight_sim.trim import FixedWingLike, TrimSpec

#: Step of the central differences for the slopes [rad].
SLOPE_STEP_RAD = 1e-4


@dataclass(frozen=True)
class LinearTrim:
    """The linear estimate (SI, radians).

    Attributes
    ----------
    spec : TrimSpec
    alpha_rad, elevator_rad, theta_rad, gamma_rad : the estimate [rad] (θ = α + γ, wings level)
    throttle : float          [-]; NaN when the propulsion model gives no thrust change
    thrust_n, drag_n, lift_required_n : [N]
    lift0_n, moment0_nm : L and M at α = δe = 0 [N, N m]
    lift_alpha_npr, lift_elevator_npr : ∂L/∂α, ∂L/∂δe [N/rad]
    moment_alpha_nmpr, moment_elevator_nmpr : ∂M/∂α, ∂M/∂δe [N m/rad]
    determinant : Δ = L_α M_δe − L_δe M_α [N² m / rad²]
    load_factor : n asked for [-]
    """

    spec: TrimSpec
    alpha_rad: float
    elevator_rad: float
    theta_rad: float
    gamma_rad: float
    throttle: float
    thrust_n: float
    drag_n: float
    lift_required_n: float
    lift0_n: float
    moment0_nm: float
    lift_alpha_npr: float
    lift_elevator_npr: float
    moment_alpha_nmpr: float
    moment_elevator_nmpr: float
    determinant: float
    load_factor: float

    def summary(self) -> str:
        """Readable lines (degrees for humans)."""
        return (
            f"linear estimate (seed 001, Cramer's rule): alpha {math.degrees(self.alpha_rad):.4f} "
            f"deg, elevator {math.degrees(self.elevator_rad):.4f} deg, theta "
            f"{math.degrees(self.theta_rad):.4f} deg, gamma {math.degrees(self.gamma_rad):.4f} "
            f"deg, throttle {self.throttle:.5f} (T = {self.thrust_n:.6g} N, n = "
            f"{self.load_factor:.4f})"
        )


def cramer_2x2(
    a11: float, a12: float, a21: float, a22: float, b1: float, b2: float
) -> tuple[float, float, float]:
    """``(x1, x2, Δ)`` solving [[a11, a12], [a21, a22]] x = b by Cramer's rule (seed 001);
    ValueError when Δ = a11 a22 − a12 a21 is 0 (no trim: the controls do not separate)."""
    det = a11 * a22 - a12 * a21
    if det == 0.0 or not math.isfinite(det):
        raise ValueError(
            "linear trim: the 2x2 system is singular (dL/dalpha dM/delevator = "
            "dL/delevator dM/dalpha): elevator and alpha do not separate lift and moment"
        )
    return (b1 * a22 - a12 * b2) / det, (a11 * b2 - a21 * b1) / det, det


def _air(plant: FixedWingLike, v: float, h: float, alpha: float) -> AirData:
    rho, a, p = plant.atmosphere(h)
    v_air = np.array([v * math.cos(alpha), 0.0, v * math.sin(alpha)])
    return AirData(v_air, v, alpha, 0.0, v / a, 0.5 * rho * v * v, rho, p, a, h)


def _lift_drag_moment(
    plant: FixedWingLike, spec: TrimSpec, alpha: float, elevator: float, omega: npt.NDArray
) -> tuple[float, float, float]:
    """(L [N], D [N], M [N m]) of the aero model at (α, δe), β = 0, body rates ``omega``."""
    u = np.zeros(4)
    u[ELEVATOR] = elevator
    f, m = plant.aero.forces_moments_frd(
        _air(plant, spec.airspeed_mps, spec.altitude_m, alpha), omega, u
    )
    ca, sa = math.cos(alpha), math.sin(alpha)
    # X = −D cos α + L sin α, Z = −D sin α − L cos α  (seed 001, lift and drag to body axes).
    return f[0] * sa - f[2] * ca, -(f[0] * ca + f[2] * sa), m[1]


def _thrust(plant: FixedWingLike, spec: TrimSpec, alpha: float, throttle: float) -> float:
    air = _air(plant, spec.airspeed_mps, spec.altitude_m, alpha)
    f, _ = plant.propulsion.forces_moments_frd(air, throttle)
    return float(f[0])


def linear_trim(plant: FixedWingLike, spec: TrimSpec) -> LinearTrim:
    """The seed's linear trim estimate of ``plant`` (a FixedWingPlant) at ``spec``.

    Raises
    ------
    ValueError
        For ``solve_for="airspeed"`` (the estimate is at a given speed) or a singular system.
    """
    if spec.solve_for == "airspeed":
        raise ValueError(
            "linear trim: needs the airspeed (solve_for='airspeed' has only the nonlinear trim)"
        )
    g = plant.g_mps2
    v = spec.airspeed_mps
    weight = plant.mass_props.mass_kg * g
    if spec.turn_rate_radps is not None:
        phi = math.atan(spec.turn_rate_radps * v / g)
    else:
        phi = spec.bank_rad or 0.0
    gamma = spec.gamma_rad
    t_lo, t_hi = plant.actuators.lower[THROTTLE], plant.actuators.upper[THROTTLE]
    throttle = spec.throttle
    for _ in range(3 if throttle is not None else 1):  # fixed throttle: γ from the thrust balance
        if spec.load_factor is not None:
            n = spec.load_factor
            omega = np.array([0.0, (n - math.cos(gamma)) * g / v, 0.0])
        else:
            n = math.cos(gamma) / math.cos(phi)
            rate = g * math.tan(phi) / v
            omega = np.array([0.0, rate * math.sin(phi), rate * math.cos(phi)])
        h = SLOPE_STEP_RAD
        lift0, _, m0 = _lift_drag_moment(plant, spec, 0.0, 0.0, omega)
        lp, _, mp = _lift_drag_moment(plant, spec, h, 0.0, omega)
        lm, _, mm = _lift_drag_moment(plant, spec, -h, 0.0, omega)
        ep, _, mep = _lift_drag_moment(plant, spec, 0.0, h, omega)
        em, _, mem = _lift_drag_moment(plant, spec, 0.0, -h, omega)
        l_a, m_a = (lp - lm) / (2 * h), (mp - mm) / (2 * h)
        l_e, m_e = (ep - em) / (2 * h), (mep - mem) / (2 * h)
        lift_req = n * weight
        alpha, elevator, det = cramer_2x2(l_a, l_e, m_a, m_e, lift_req - lift0, -m0)
        _, drag, _ = _lift_drag_moment(plant, spec, alpha, elevator, omega)
        t0, t1 = _thrust(plant, spec, alpha, t_lo), _thrust(plant, spec, alpha, t_hi)
        if throttle is None:
            thrust = drag + weight * math.sin(gamma)
            tau = t_lo + (thrust - t0) / (t1 - t0) * (t_hi - t_lo) if t1 != t0 else math.nan
        else:
            tau = throttle
            thrust = t0 + (t1 - t0) * (throttle - t_lo) / (t_hi - t_lo)
            gamma = math.asin(max(-1.0, min(1.0, (thrust - drag) / weight)))
    return LinearTrim(
        spec=spec,
        alpha_rad=alpha,
        elevator_rad=elevator,
        theta_rad=alpha + gamma,
        gamma_rad=gamma,
        throttle=tau,
        thrust_n=thrust,
        drag_n=drag,
        lift_required_n=lift_req,
        lift0_n=lift0,
        moment0_nm=m0,
        lift_alpha_npr=l_a,
        lift_elevator_npr=l_e,
        moment_alpha_nmpr=m_a,
        moment_elevator_nmpr=m_e,
        determinant=det,
        load_factor=n,
    )
