"""Seed 000 ("Control of aircraft"): the equilibrium by successive approximation
(:mod:`flight_sim.seed000_trim`), the analytic longitudinal derivatives and the (V, γ, α, q, θ, z)
state-space model.
Size: derivatives, state-space matrices, point model and vehicle all use the seed's one
(V, γ, α, q, θ, z) convention; the trim iteration is already in seed000_trim.py.

Everything here works on the coefficient model of :mod:`flight_sim.aero.coefficient_model`.

Analytic derivatives (seed "Simplified longitudinal model", with F_V = F_α = 0 and no speed
dependence of the coefficients; V is the *relative* speed deviation ΔV/V_eq)::

    X_V = 2 Q S C_x / (m V)          X_α = F sin α / (m V) + Q S C_xα / (m V),  C_xα = 2 k C_z C_zα
    X_γ = g0 cos γ / V               X_δm = Q S C_xδm / (m V)   (the seed neglects it: 0)
    Z_V = 2 Q S C_z / (m V)          Z_α = F cos α / (m V) + Q S C_zα / (m V)
    Z_δm = Q S C_zδm / (m V)         Z_γ = g0 sin γ / V = 0
    m_α = Q S ℓ_ref C_mα / I_yy,     C_mα = (X / ℓ_ref) C_Nα,   C_Nα = C_xα sin α + C_zα cos α
    m_q = Q S ℓ_ref² C_mq / (I_yy V)
    m_δm = Q S ℓ_ref C_mδm / I_yy,   C_mδm = (Y / ℓ_ref) C_Nδm

The seed's C_Nα holds the rotation angle fixed.  Differentiating C_N = C_x sin α + C_z cos α and
the fin term of C_m completely adds ``C_x cos α − C_z sin α`` to C_Nα and
``(Y − X)/ℓ_ref ∂C_Nδm/∂α δm`` to C_mα: about 0.9 % of m_α for ``missile_m08``.
:func:`analytic_derivatives` gives both (``complete=False`` is the seed's formula,
``complete=True`` what the model's Jacobian must equal).

Known inconsistency (see ``docs/seed000_findings.md``): the seed's printed m_α = −13.226 and
m_δm = −13.736 are the table-based values (−32.26, −33.51) times ℓ_ref = 0.41; every other printed
entry follows from the table.  This module follows the table; the printed matrices are kept as a
separate reference model, ``config/models/seed000_printed.yaml``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from flight_sim import rigid_body
from flight_sim.aero.base import AirData
from flight_sim.aero.coefficient_model import CoefficientAeroModel
from flight_sim.constants import G0_SEED_MPS2
from flight_sim.fixed_wing import FixedWingPlant
from flight_sim.fixed_wing_data import ValidityRange
from flight_sim.linearize import jacobians, seed000_jacobians
from flight_sim.seed000_trim import Seed000Trim, atmosphere_at, trim_level, trim_throttle
from flight_sim.vehicle import load_vehicle

#: State names, units and meaning of the seed's longitudinal model.
STATE_NAMES = ("V_rel", "gamma_rad", "alpha_rad", "q_radps", "theta_rad", "z_m")
STATE_UNITS = ("-", "rad", "rad", "rad/s", "rad", "m")
STATE_DOC = (
    "ΔV/V_eq (relative speed deviation)",
    "flight-path angle",
    "incidence",
    "pitch rate",
    "pitch angle",
    "altitude (positive up)",
)
INPUT_NAMES = ("elevator", "throttle")
INPUT_UNITS = ("rad", "-")


@dataclass(frozen=True)
class LongitudinalDerivatives:
    """The seed's longitudinal derivatives (V relative: ΔV/V_eq) [1/s, 1/s², per rad ...].

    x_v, x_alpha, x_gamma, x_deltam, x_tau : [1/s] (speed equation
        ``V̇ = −X_V V − X_γ γ − X_α α − ...``)
    z_v, z_alpha, z_gamma, z_deltam, z_tau : [1/s]
        (``γ̇ = Z_V V + Z_γ γ + Z_α α + Z_δm δm + Z_τ τ``)
    m_alpha, m_deltam : [1/s²], m_q : [1/s], m_tau : [1/s²]
        (``q̇ = m_α α + m_q q + m_δm δm + m_τ τ``)
    v_eq_mps : V_eq [m/s]
    complete : False = the seed's formulas, True = complete derivative of the model's C_m
    """

    x_v: float
    x_alpha: float
    x_gamma: float
    x_deltam: float
    x_tau: float
    z_v: float
    z_alpha: float
    z_gamma: float
    z_deltam: float
    z_tau: float
    m_alpha: float
    m_q: float
    m_deltam: float
    m_tau: float
    v_eq_mps: float
    complete: bool


def analytic_derivatives(
    trim: Seed000Trim,
    aero: CoefficientAeroModel,
    mass_kg: float,
    iyy_kgm2: float,
    *,
    propulsion: Any = None,
    complete: bool = False,
) -> LongitudinalDerivatives:
    """The seed's analytic derivatives at a :class:`Seed000Trim` (formulas in the module
    docstring).

    Parameters
    ----------
    trim : Seed000Trim
    aero : CoefficientAeroModel (CG as in the model)
    mass_kg, iyy_kgm2 : mass [kg] and pitch inertia [kg m²]
    propulsion : RocketThrust or ThrottleThrust, optional — gives F_τ for the τ column
    complete : bool — False: the seed's C_Nα = C_xα sin α + C_zα cos α; True: the complete ∂C_m/∂α
        and ∂C_m/∂δm of the model (see module docstring)
    """
    p = aero.params
    m, v, qs = mass_kg, trim.airspeed_mps, trim.qbar_pa * p.s_ref_m2
    a, f, cz, cx = trim.alpha_rad, trim.thrust_n, trim.cz, trim.cx
    sa, ca = math.sin(a), math.cos(a)
    l_ref = p.l_ref_m
    x_eff = p.x_m + p.x_ref_m - p.x_cg
    y_eff = p.y_m + p.x_ref_m - p.x_cg
    cx_alpha = 2.0 * p.k_polar * cz * p.cz_alpha
    cx_dm = trim.cx_deltam
    cn_dm = trim.cn_deltam
    cn_alpha = cx_alpha * sa + p.cz_alpha * ca
    cm_alpha = x_eff / l_ref * cn_alpha
    cm_dm = y_eff / l_ref * cn_dm
    if complete:
        dm = trim.deltam_rad
        cn_alpha_full = cn_alpha + cx * ca - cz * sa
        dcndm_dalpha = (
            2.0 * p.k_polar * p.cz_alpha * p.cz_deltam * sa + cx_dm * ca - p.cz_deltam * sa
        )
        dcndm_ddm = 2.0 * p.k_polar * p.cz_deltam**2 * sa
        cm_alpha = x_eff / l_ref * cn_alpha_full + (y_eff - x_eff) / l_ref * dcndm_dalpha * dm
        cm_dm = x_eff / l_ref * cn_dm + (y_eff - x_eff) / l_ref * (cn_dm + dcndm_ddm * dm)
    f_tau = 0.0
    z_t = 0.0
    if propulsion is not None:
        h = 1e-6
        env = propulsion.environment(trim.air_data())
        tau0 = trim_throttle(trim, propulsion)
        f_tau = (propulsion.thrust_n(tau0 + h, env) - propulsion.thrust_n(tau0 - h, env)) / (2 * h)
        z_t = propulsion.offset_z_m
    cm_q = aero.cm_q_cg
    return LongitudinalDerivatives(
        x_v=2.0 * qs * cx / (m * v),
        x_alpha=f * sa / (m * v) + qs * cx_alpha / (m * v),
        x_gamma=trim.g0_mps2 / v,
        x_deltam=qs * cx_dm / (m * v),
        x_tau=-f_tau * ca / (m * v),
        z_v=2.0 * qs * cz / (m * v),
        z_alpha=f * ca / (m * v) + qs * p.cz_alpha / (m * v),
        z_gamma=0.0,
        z_deltam=qs * p.cz_deltam / (m * v),
        z_tau=f_tau * sa / (m * v),
        m_alpha=qs * l_ref * cm_alpha / iyy_kgm2,
        m_q=qs * l_ref * l_ref * cm_q / (iyy_kgm2 * v),
        m_deltam=qs * l_ref * cm_dm / iyy_kgm2,
        m_tau=f_tau * z_t / iyy_kgm2,
        v_eq_mps=v,
        complete=bool(complete),
    )


def state_space(
    d: LongitudinalDerivatives, *, with_throttle: bool = False
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The seed's 6-state model ``ẋ = A x + B u`` from :class:`LongitudinalDerivatives`.

    States :data:`STATE_NAMES` (V relative ΔV/V_eq, γ, α, q, θ, z altitude), inputs (δm[, τ]).
    Returns ``(A (6, 6), B (6, 1 or 2))`` (seed "State space model", γ_eq = 0).
    """
    a = np.zeros((6, 6))
    a[0, :3] = (-d.x_v, -d.x_gamma, -d.x_alpha)
    a[1, :3] = (d.z_v, d.z_gamma, d.z_alpha)
    a[2, :4] = (-d.z_v, -d.z_gamma, -d.z_alpha, 1.0)
    a[3, 2:4] = (d.m_alpha, d.m_q)
    a[4, 3] = 1.0
    a[5, 1] = d.v_eq_mps
    b = np.zeros((6, 2))
    b[:4, 0] = (-d.x_deltam, d.z_deltam, -d.z_deltam, d.m_deltam)
    b[:4, 1] = (-d.x_tau, d.z_tau, -d.z_tau, d.m_tau)
    return a, (b if with_throttle else b[:, :1])


class LongitudinalPointModel:
    """The seed's nonlinear longitudinal equations in (V, γ, α, q, θ, z) driven by the vehicle's
    aerodynamic (and propulsion) model — seed "Movement equations in aerodynamic frame"::

        m V̇ = F_x cos α + F_z sin α − m g0 sin γ
        −m V γ̇ = −F_x sin α + F_z cos α + m g0 cos γ
        α̇ = q − γ̇,   I_yy q̇ = M_y,   θ̇ = q,   ż = V sin γ

    with (F_x, F_z, M_y) the body-axis aerodynamic + thrust forces at β = p = r = 0.  Here V is in
    m/s and z is altitude (positive up).  Without a propulsion model the thrust is the constant
    ``thrust_n`` (the seed's "compensated thrust"), and the throttle input has no effect.
    """

    def __init__(
        self,
        aero: CoefficientAeroModel,
        mass_kg: float,
        iyy_kgm2: float,
        *,
        propulsion: Any = None,
        thrust_n: float = 0.0,
        rho_override_kgpm3: float | None = None,
        g0_mps2: float = G0_SEED_MPS2,
    ) -> None:
        self.aero = aero
        self.mass_kg = float(mass_kg)
        self.iyy_kgm2 = float(iyy_kgm2)
        self.propulsion = propulsion
        self.thrust_n = float(thrust_n)
        self.rho_override = rho_override_kgpm3
        self.g0 = float(g0_mps2)

    def f(self, x: npt.NDArray[np.float64], u: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        """ẋ for x = (V [m/s], γ, α [rad], q [rad/s], θ [rad], z [m]), u = (δm [rad], τ [-])."""
        v, gam, alpha, q, _, z = (float(c) for c in x)
        rho, pressure, a, _ = atmosphere_at(z, self.rho_override)
        qbar = 0.5 * rho * v * v
        air = AirData(
            np.array([v * math.cos(alpha), 0.0, v * math.sin(alpha)]),
            v,
            alpha,
            0.0,
            v / a,
            qbar,
            rho,
            pressure,
            a,
            z,
        )
        omega = np.array([0.0, q, 0.0])
        controls = np.array([u[0], 0.0, 0.0, u[1]])
        force, moment = self.aero.forces_moments_frd(air, omega, controls)
        if self.propulsion is not None:
            ft, mt = self.propulsion.forces_moments_frd(air, float(u[1]))
            force = force + ft
            moment = moment + mt
        else:
            force = force + np.array([self.thrust_n, 0.0, 0.0])
        fx, fz = force[0], force[2]
        sa, ca = math.sin(alpha), math.cos(alpha)
        m, g = self.mass_kg, self.g0
        v_dot = (fx * ca + fz * sa) / m - g * math.sin(gam)
        gam_dot = (fx * sa - fz * ca) / (m * v) - g * math.cos(gam) / v
        return np.array(
            [v_dot, gam_dot, q - gam_dot, moment[1] / self.iyy_kgm2, q, v * math.sin(gam)]
        )

    def trim_state(
        self, trim: Seed000Trim
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """State and input vectors (x, u) at a :class:`Seed000Trim` (throttle from the propulsion
        model)."""
        x = np.array(
            [trim.airspeed_mps, 0.0, trim.alpha_rad, 0.0, trim.alpha_rad, trim.altitude_m]
        )
        tau = 0.0
        if self.propulsion is not None:
            tau = trim_throttle(trim, self.propulsion)
        return x, np.array([trim.deltam_rad, tau])

    def linearize(
        self, trim: Seed000Trim
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Central-difference (A, B) at the trim in the seed's states, V made relative (ΔV/V_eq).

        Returns ``(A (6, 6), B (6, 2))``; compare with :func:`state_space` of
        :func:`analytic_derivatives` (``complete=True``).  The z column holds the density-gradient
        terms the seed neglects (zero with a density override).
        """
        x0, u0 = self.trim_state(trim)
        a, b = jacobians(self.f, x0, u0, rel_step=1e-6, abs_step=1e-6)
        t = np.diag([1.0 / trim.airspeed_mps, 1, 1, 1, 1, 1])
        ti = np.diag([trim.airspeed_mps, 1, 1, 1, 1, 1])
        return t @ a @ ti, t @ b


@dataclass(frozen=True)
class Seed000Vehicle:
    """What the seed's algorithms need from a ``missile_m08``-type vehicle file.

    aero : CoefficientAeroModel;  propulsion : RocketThrust / ThrottleThrust or None
    mass_kg [kg], iyy_kgm2 [kg m²], g0_mps2 [m/s²]; rho_override_kgpm3 [kg/m³] or None;
    mach, altitude_m : the file's nominal flight condition (None if absent)
    validity : the plant's validity range (α, β, Mach), checked by :meth:`trim`
    """

    aero: CoefficientAeroModel
    propulsion: Any
    mass_kg: float
    iyy_kgm2: float
    g0_mps2: float = G0_SEED_MPS2
    rho_override_kgpm3: float | None = None
    mach: float | None = None
    altitude_m: float | None = None
    validity: ValidityRange | None = None

    def trim(
        self,
        mach: float | None = None,
        altitude_m: float | None = None,
        *,
        rho_override_kgpm3: float | Literal["file"] | None = "file",
    ) -> Seed000Trim:
        """:func:`trim_level` at (mach, altitude) (defaults: the file's condition and density
        option)."""
        mach = self.mach if mach is None else mach
        altitude_m = self.altitude_m if altitude_m is None else altitude_m
        if mach is None or altitude_m is None:
            raise ValueError(
                "trim needs a Mach number and an altitude (the vehicle file gives none)"
            )
        rho = self.rho_override_kgpm3 if rho_override_kgpm3 == "file" else rho_override_kgpm3
        return trim_level(
            self.aero,
            self.mass_kg,
            mach,
            altitude_m,
            rho_override_kgpm3=rho,
            g0_mps2=self.g0_mps2,
            validity=self.validity,
        )

    def derivatives(self, trim: Seed000Trim, complete: bool = False) -> LongitudinalDerivatives:
        """:func:`analytic_derivatives` of this vehicle at ``trim``."""
        return analytic_derivatives(
            trim,
            self.aero,
            self.mass_kg,
            self.iyy_kgm2,
            propulsion=self.propulsion,
            complete=complete,
        )

    def point_model(self, trim: Seed000Trim) -> LongitudinalPointModel:
        """:class:`LongitudinalPointModel` of this vehicle with the trim's density option."""
        rho = trim.rho_kgpm3 if trim.density_source == "override" else None
        return LongitudinalPointModel(
            self.aero,
            self.mass_kg,
            self.iyy_kgm2,
            propulsion=self.propulsion,
            thrust_n=trim.thrust_n,
            rho_override_kgpm3=rho,
            g0_mps2=self.g0_mps2,
        )

    @classmethod
    def from_plant(cls, plant: FixedWingPlant, mach: float | None = None) -> Seed000Vehicle:
        """The seed view of a :class:`flight_sim.fixed_wing.FixedWingPlant` with a coefficient
        model.

        The nominal Mach is the plant's nominal airspeed over US76 a(h) unless ``mach`` is given.
        """
        if not isinstance(plant.aero, CoefficientAeroModel):
            raise ValueError(
                f"{plant.name}: the seed-000 algorithms need the coefficient aero model "
                f"(this vehicle has {type(plant.aero).__name__})"
            )
        alt = plant.nominal.altitude_m if plant.nominal is not None else None
        if mach is None and plant.nominal is not None:
            mach = plant.nominal.airspeed_mps / atmosphere_at(plant.nominal.altitude_m)[2]
        return cls(
            aero=plant.aero,
            propulsion=plant.propulsion,
            mass_kg=plant.mass_props.mass_kg,
            iyy_kgm2=float(plant.mass_props.inertia_frd_kgm2[1, 1]),
            g0_mps2=plant.g_mps2,
            rho_override_kgpm3=plant.density_override_kgpm3,
            mach=mach,
            altitude_m=alt,
            validity=plant.validity,
        )


def load_seed000_vehicle(name_or_path: str | Path, mach: float | None = None) -> Seed000Vehicle:
    """Load a vehicle file (coefficient aero model) and return its :class:`Seed000Vehicle`."""
    plant = load_vehicle(name_or_path)
    if not isinstance(plant, FixedWingPlant):
        raise ValueError(
            f"{name_or_path}: the seed-000 algorithms need a fixed-wing vehicle "
            f"(this file makes a {type(plant).__name__})"
        )
    return Seed000Vehicle.from_plant(plant, mach=mach)


def trim_state_13(
    trim: Seed000Trim, throttle: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """13-state rigid-body vector and the input (elevator, aileron, rudder, throttle) at a seed
    trim (wings level, heading north, z_ned = −altitude)."""
    e = np.zeros(12)
    e[2] = -trim.altitude_m
    e[4] = trim.alpha_rad
    e[6] = trim.airspeed_mps * math.cos(trim.alpha_rad)
    e[8] = trim.airspeed_mps * math.sin(trim.alpha_rad)
    return rigid_body.state_from_euler_state(e), np.array([trim.deltam_rad, 0.0, 0.0, throttle])


def plant_seed_form(
    plant: FixedWingPlant, trim: Seed000Trim, throttle: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Numerical (A, B) of a full 6-DOF plant in the seed's (V rel., γ, α, q, θ, z) form at a trim.

    The seed state maps onto the rigid body as u = V cos α, w = V sin α, θ_body = γ + α (wings
    level, β = p = r = 0), z_ned = −z; the seed's θ state is the integral of q, so its column is
    zero, as in the seed.  Rows: V̇ = (u u̇ + w ẇ)/V, α̇ = (u ẇ − w u̇)/V², γ̇ = q − α̇, q̇, θ̇ = q, ż =
    −ż_ned (the Jacobians of :func:`flight_sim.linearize.seed000_jacobians`), with V scaled to
    ΔV/V_eq as the seed writes it.  Inputs: (elevator, throttle).  Returns
    ``(A (6, 6), B (6, 2))``.
    """
    _, u0 = trim_state_13(trim, throttle)
    xs0 = np.array([trim.airspeed_mps, 0.0, trim.alpha_rad, 0.0, trim.alpha_rad, trim.altitude_m])
    a, b, _, _ = seed000_jacobians(plant, xs0, u0)
    t = np.diag([1.0 / trim.airspeed_mps, 1, 1, 1, 1, 1])
    ti = np.diag([trim.airspeed_mps, 1, 1, 1, 1, 1])
    return t @ a @ ti, t @ b
