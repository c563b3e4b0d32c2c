"""Seed 000 ("Control of aircraft"): the level-flight equilibrium by successive approximation on
the coefficient model of :mod:`flight_sim.aero.coefficient_model` (the derivatives and the
state-space model built on it: :mod:`flight_sim.seed000`).

Equilibrium (seed pages "Search for equilibrium conditions", "Fin deflection at equilibrium",
"Incidence at equilibrium", "Initializations").  The algorithm's flow chart did not survive the
extraction of the slides; from the equations it chains, it is (level flight, γ = q = 0)::

    V = M a(z),  Q = ½ ρ(z) V²,  α = α0,  F = 0
    repeat
        C_z  = (m g0 − F sin α) / (Q S)                        lift balance  (γ̇ = 0)
        C_x  = C_x0 + k C_z²                                   polar
        C_xδm = 2 k C_z C_zδm
        C_N  = C_x sin α + C_z cos α,   C_Nδm = C_xδm sin α + C_zδm cos α
        δm   = δm0 − (C_N / C_Nδm) · X / (Y − X),   δm0 = −C_m0 ℓ_ref / (C_Nδm (Y − X))   (C_m = 0)
        α    = α0 + C_z / C_zα − (C_zδm / C_zα) δm
        F    = Q S C_x / cos α                                 drag balance (V̇ = 0)
    until α, δm and F stop changing

At convergence all three equations V̇ = γ̇ = q̇ = 0 of the model hold exactly (a test checks it).
"""

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from flight_sim.aero.base import AirData
from flight_sim.aero.coefficient_model import CoefficientAeroModel
from flight_sim.atmosphere import us76_scalar
from flight_sim.constants import G0_SEED_MPS2
from flight_sim.propulsion import ThrustLaw


def atmosphere_at(
    altitude_m: float, rho_override_kgpm3: float | None = None
) -> tuple[float, float, float, str]:
    """(ρ [kg/m³], p [Pa], a [m/s], source) at geometric altitude [m] from US76, ρ optionally
    overridden.

    The override exists because the seed's numerical application used ρ = 1.170 kg/m³ at 500 m
    where US76 gives 1.1673 kg/m³; speed of sound and pressure stay US76.
    """
    _, p, rho, a = us76_scalar(altitude_m)
    if rho_override_kgpm3 is None:
        return rho, p, a, "US76"
    if not (math.isfinite(rho_override_kgpm3) and rho_override_kgpm3 > 0.0):
        raise ValueError(
            f"rho_override_kgpm3 must be a positive finite number, got {rho_override_kgpm3!r}"
        )
    return float(rho_override_kgpm3), p, a, "override"


@dataclass(frozen=True)
class Seed000Trim:
    """Level-flight equilibrium found by the seed's successive approximation.

    Attributes
    ----------
    mach, altitude_m : flight condition [-, m]
    rho_kgpm3, pressure_pa, sound_speed_mps : atmosphere used [kg/m³, Pa, m/s]; ``density_source``
        says "US76" or "override"
    airspeed_mps, qbar_pa : V_eq [m/s] and Q [Pa]
    cz, cx, cn, cn_deltam, cx_deltam : coefficients at equilibrium [-] (C_Nδm, C_xδm per rad)
    alpha_rad, deltam_rad : α_eq, δm_eq [rad]
    thrust_n : F_eq [N]
    g0_mps2 : gravity used [m/s²]
    iterations : number of successive-approximation passes
    """

    mach: float
    altitude_m: float
    rho_kgpm3: float
    pressure_pa: float
    sound_speed_mps: float
    density_source: str
    airspeed_mps: float
    qbar_pa: float
    cz: float
    cx: float
    cn: float
    cn_deltam: float
    cx_deltam: float
    alpha_rad: float
    deltam_rad: float
    thrust_n: float
    g0_mps2: float
    iterations: int

    def air_data(self) -> AirData:
        """:class:`flight_sim.aero.base.AirData` at the equilibrium (wings level, β = 0, still
        air)."""
        v, a = self.airspeed_mps, self.alpha_rad
        return AirData(
            np.array([v * math.cos(a), 0.0, v * math.sin(a)]),
            v,
            a,
            0.0,
            self.mach,
            self.qbar_pa,
            self.rho_kgpm3,
            self.pressure_pa,
            self.sound_speed_mps,
            self.altitude_m,
        )


def trim_level(
    aero: CoefficientAeroModel,
    mass_kg: float,
    mach: float,
    altitude_m: float,
    *,
    rho_override_kgpm3: float | None = None,
    g0_mps2: float = G0_SEED_MPS2,
    validity: Any = None,
    tol: float = 1e-12,
    max_iter: int = 200,
) -> Seed000Trim:
    """The seed's successive-approximation equilibrium for level flight at (Mach, altitude).

    Parameters
    ----------
    aero : CoefficientAeroModel
    mass_kg : float  vehicle mass [kg]
    mach : float     flight Mach number [-]
    altitude_m : float  geometric altitude [m]
    rho_override_kgpm3 : float, optional  density to use instead of US76 (seed: 1.170)
    g0_mps2 : float  gravity (seed: 9.81 m/s²)
    validity : object with ``violations(alpha, beta, mach)``, optional (the plant's validity range)

    Returns
    -------
    Seed000Trim

    Raises
    ------
    ValueError
        On bad inputs, when the iteration does not converge, or when the equilibrium leaves the
        model's validity range (the reason is in the message).
    """
    p = aero.params
    for name, value in (("mass_kg", mass_kg), ("mach", mach), ("altitude_m", altitude_m)):
        if not math.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")
    if mass_kg <= 0.0 or mach <= 0.0:
        raise ValueError(f"mass_kg and mach must be > 0 (got {mass_kg!r}, {mach!r})")
    rho, pressure, a, source = atmosphere_at(altitude_m, rho_override_kgpm3)
    v = mach * a
    qbar = 0.5 * rho * v * v
    qs = qbar * p.s_ref_m2
    l_ref = p.l_ref_m
    x_eff = p.x_m + p.x_ref_m - p.x_cg  # X about the current CG
    y_eff = p.y_m + p.x_ref_m - p.x_cg
    alpha, thrust, deltam = p.alpha0_rad, 0.0, 0.0
    for it in range(1, max_iter + 1):  # noqa: B007 (read after the loop: iterations=it)
        sa, ca = math.sin(alpha), math.cos(alpha)
        cz = (mass_kg * g0_mps2 - thrust * sa) / qs
        cx = p.cx0 + p.k_polar * cz * cz
        cx_dm = 2.0 * p.k_polar * cz * p.cz_deltam
        cn = cx * sa + cz * ca
        cn_dm = cx_dm * sa + p.cz_deltam * ca
        deltam0 = -p.cm0 * l_ref / (cn_dm * (y_eff - x_eff))
        deltam_new = deltam0 - cn / cn_dm * x_eff / (y_eff - x_eff)
        alpha_new = p.alpha0_rad + cz / p.cz_alpha - p.cz_deltam / p.cz_alpha * deltam_new
        thrust_new = qs * cx / math.cos(alpha_new)
        done = (
            abs(alpha_new - alpha) < tol
            and abs(deltam_new - deltam) < tol
            and abs(thrust_new - thrust) < tol * max(1.0, abs(thrust_new))
        )
        alpha, deltam, thrust = alpha_new, deltam_new, thrust_new
        if done:
            break
    else:
        raise ValueError(
            f"seed-000 trim did not converge in {max_iter} iterations at Mach {mach}, "
            f"{altitude_m} m"
        )
    # Final coefficients at the converged point.
    sa, ca = math.sin(alpha), math.cos(alpha)
    cz = (mass_kg * g0_mps2 - thrust * sa) / qs
    cx = p.cx0 + p.k_polar * cz * cz
    cx_dm = 2.0 * p.k_polar * cz * p.cz_deltam
    bad = validity.violations(alpha, 0.0, mach) if validity is not None else []
    if bad:
        raise ValueError(
            f"seed-000 trim at Mach {mach}, {altitude_m} m leaves the model's validity range: "
            + "; ".join(bad)
        )
    return Seed000Trim(
        mach=float(mach),
        altitude_m=float(altitude_m),
        rho_kgpm3=rho,
        pressure_pa=pressure,
        sound_speed_mps=a,
        density_source=source,
        airspeed_mps=v,
        qbar_pa=qbar,
        cz=cz,
        cx=cx,
        cn=cx * sa + cz * ca,
        cn_deltam=cx_dm * sa + p.cz_deltam * ca,
        cx_deltam=cx_dm,
        alpha_rad=alpha,
        deltam_rad=deltam,
        thrust_n=thrust,
        g0_mps2=g0_mps2,
        iterations=it,
    )


def trim_throttle(trim: Seed000Trim, propulsion: ThrustLaw) -> float:
    """Throttle τ [-] at which ``propulsion`` (a :class:`flight_sim.propulsion.ThrustLaw`) gives
    the trim thrust F_eq in the trim's atmosphere; ValueError naming the reachable range when it
    cannot."""
    return propulsion.throttle_for_thrust(trim.thrust_n, propulsion.environment(trim.air_data()))
