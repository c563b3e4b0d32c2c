"""Propulsion models: the seed-000 rocket/jet thrust law and a simple throttle-to-thrust model.

Both implement :class:`flight_sim.aero.base.PropulsionModel`: ``forces_moments_frd(air, throttle)``
returns the thrust force [N] and its moment about the CG [N m] in FRD.  The thrust line is the body
x axis shifted by ``offset_z_m`` = z_T (positive down), so a thrust T gives M_y = T · z_T
(seed 000: "the thrust is on x_E axis"; its M_f term is this moment).

Throttle τ is a fraction clipped to [throttle_min, throttle_max]; :meth:`throttle_for_thrust` tells
whether a wanted thrust is reachable instead of clipping silently.  Both models share the signature
``thrust_n(throttle, env)`` with ``env = model.environment(air)`` (P_a for the rocket, ρ for the
jet): the :class:`ThrustLaw` protocol.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

from flight_sim import vehicle_declarations as vd
from flight_sim.aero.base import AirData
from flight_sim.config import ConfigReader
from flight_sim.constants import G0_SEED_MPS2, RHO0_SL_KGPM3


class ThrustLaw(Protocol):
    """A propulsion model with a throttle-to-thrust law (:class:`RocketThrust`,
    :class:`ThrottleThrust`), what the seed-000 trim and derivatives need:
    ``env = model.environment(air)`` is the atmospheric quantity the thrust depends on, passed back
    to :meth:`thrust_n` and :meth:`throttle_for_thrust`."""

    offset_z_m: float

    def environment(self, air: AirData) -> float:
        """The atmospheric quantity of ``air`` (an AirData) the thrust depends on."""

    def thrust_n(self, throttle: float, env: float) -> float:
        """Thrust [N] at throttle τ [-] in environment ``env``."""

    def throttle_for_thrust(self, thrust_n: float, env: float) -> float:
        """Throttle τ [-] giving ``thrust_n`` [N] in ``env``; ValueError when out of reach."""


def _finite(name: str, value: object) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")


@dataclass(frozen=True)
class RocketThrust:
    """Seed-000 thrust law with throttle-controlled propellant mass flow.

    ``F = q_e(τ) g0 ISP + (P_e − P_a) A_e``  (seed 000, "Thrust force, expressed in aircraft
    frame"), ``q_e(τ) = q_e,min + τ (q_e,max − q_e,min)``  ("the command τ makes the propellant
    mass flow vary"; the seed gives no law, a linear one is the simplest that spans the engine's
    range).

    Attributes
    ----------
    isp_s : vacuum specific impulse ISP [s] (> 0)
    mass_flow_min_kgps, mass_flow_max_kgps : propellant flow q_e at τ = 0 and τ = 1 [kg/s]
    exit_pressure_pa : nozzle exit pressure P_e [Pa]
    exit_area_m2 : nozzle exit area A_e [m²]
    g0_mps2 : gravity in the ISP definition; the seed uses 9.81 m/s² [m/s²]
    offset_z_m : thrust line below the CG [m] (> 0 gives a nose-up moment M_y = z_T T; 0 in the
        seed)
    throttle_min, throttle_max : throttle limits [-] (τ is clipped to them)
    """

    isp_s: float
    mass_flow_min_kgps: float
    mass_flow_max_kgps: float
    exit_pressure_pa: float
    exit_area_m2: float
    g0_mps2: float = G0_SEED_MPS2
    offset_z_m: float = 0.0
    throttle_min: float = 0.0
    throttle_max: float = 1.0

    def __post_init__(self) -> None:
        for name in (
            "isp_s",
            "mass_flow_min_kgps",
            "mass_flow_max_kgps",
            "exit_pressure_pa",
            "exit_area_m2",
            "g0_mps2",
            "offset_z_m",
            "throttle_min",
            "throttle_max",
        ):
            _finite(f"RocketThrust.{name}", getattr(self, name))
        if self.isp_s <= 0.0 or self.g0_mps2 <= 0.0:
            raise ValueError("RocketThrust: isp_s and g0_mps2 must be > 0")
        if not 0.0 <= self.mass_flow_min_kgps < self.mass_flow_max_kgps:
            raise ValueError("RocketThrust: need 0 <= mass_flow_min_kgps < mass_flow_max_kgps")
        if self.exit_pressure_pa < 0.0 or self.exit_area_m2 < 0.0:
            raise ValueError("RocketThrust: exit_pressure_pa and exit_area_m2 must be >= 0")
        if not 0.0 <= self.throttle_min < self.throttle_max <= 1.0:
            raise ValueError("RocketThrust: need 0 <= throttle_min < throttle_max <= 1")

    def mass_flow_kgps(self, throttle: float) -> float:
        """Propellant mass flow q_e(τ) [kg/s] (τ clipped to the throttle limits)."""
        tau = min(max(throttle, self.throttle_min), self.throttle_max)
        return self.mass_flow_min_kgps + tau * (self.mass_flow_max_kgps - self.mass_flow_min_kgps)

    def thrust_n(self, throttle: float, pressure_pa: float) -> float:
        """Thrust F [N] at throttle τ [-] and ambient pressure P_a [Pa] (seed 000 formula)."""
        return (
            self.mass_flow_kgps(throttle) * self.g0_mps2 * self.isp_s
            + (self.exit_pressure_pa - pressure_pa) * self.exit_area_m2
        )

    def throttle_for_thrust(self, thrust_n: float, pressure_pa: float) -> float:
        """Throttle τ giving ``thrust_n`` at ambient pressure P_a [Pa]; raises ValueError naming
        the reachable thrust range when τ would leave [throttle_min, throttle_max]."""
        pressure_term = (self.exit_pressure_pa - pressure_pa) * self.exit_area_m2
        q_e = (thrust_n - pressure_term) / (self.g0_mps2 * self.isp_s)
        tau = (q_e - self.mass_flow_min_kgps) / (self.mass_flow_max_kgps - self.mass_flow_min_kgps)
        if not self.throttle_min - 1e-12 <= tau <= self.throttle_max + 1e-12:
            lo = self.thrust_n(self.throttle_min, pressure_pa)
            hi = self.thrust_n(self.throttle_max, pressure_pa)
            raise ValueError(
                f"thrust {thrust_n:.1f} N not reachable at P_a = {pressure_pa:.0f} Pa "
                f"(range [{lo:.1f}, {hi:.1f}] N; throttle would be {tau:.3f})"
            )
        return tau

    def environment(self, air: AirData) -> float:
        """The atmospheric quantity this model's thrust depends on: P_a [Pa]."""
        return air.pressure_pa

    def forces_moments_frd(
        self, air: AirData, throttle: float
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Thrust along +x_FRD and its pitching moment about the CG (PropulsionModel protocol)."""
        t = self.thrust_n(throttle, air.pressure_pa)
        return np.array([t, 0.0, 0.0]), np.array([0.0, t * self.offset_z_m, 0.0])


@dataclass(frozen=True)
class ThrottleThrust:
    """Simple throttle-to-thrust model: ``T = τ T_max (ρ / ρ_ref)^n`` (τ clipped to its limits).

    Thrust does not depend on airspeed (the "constant thrust (jet)" case of seed 001, C_Tu = −2
    C_T0).

    Attributes
    ----------
    max_thrust_n : T_max at ρ_ref [N] (> 0)
    rho_ref_kgpm3 : density at which T_max is given [kg/m³] (> 0)
    density_exponent : n (0 = thrust independent of altitude; ≈ 0.7 for jets) [-], in [0, 2]
    offset_z_m : thrust line below the CG [m] (> 0 gives a nose-up moment M_y = z_T T)
    throttle_min, throttle_max : throttle limits [-]
    """

    max_thrust_n: float
    rho_ref_kgpm3: float = RHO0_SL_KGPM3
    density_exponent: float = 0.0
    offset_z_m: float = 0.0
    throttle_min: float = 0.0
    throttle_max: float = 1.0

    def __post_init__(self) -> None:
        for name in (
            "max_thrust_n",
            "rho_ref_kgpm3",
            "density_exponent",
            "offset_z_m",
            "throttle_min",
            "throttle_max",
        ):
            _finite(f"ThrottleThrust.{name}", getattr(self, name))
        if self.max_thrust_n <= 0.0 or self.rho_ref_kgpm3 <= 0.0:
            raise ValueError("ThrottleThrust: max_thrust_n and rho_ref_kgpm3 must be > 0")
        if not 0.0 <= self.density_exponent <= 2.0:
            raise ValueError("ThrottleThrust: density_exponent must be in [0, 2]")
        if not 0.0 <= self.throttle_min < self.throttle_max <= 1.0:
            raise ValueError("ThrottleThrust: need 0 <= throttle_min < throttle_max <= 1")

    def thrust_n(self, throttle: float, rho_kgpm3: float) -> float:
        """Thrust [N] at throttle τ [-] and density ρ [kg/m³]."""
        tau = min(max(throttle, self.throttle_min), self.throttle_max)
        return tau * self.max_thrust_n * (rho_kgpm3 / self.rho_ref_kgpm3) ** self.density_exponent

    def throttle_for_thrust(self, thrust_n: float, rho_kgpm3: float) -> float:
        """Throttle τ giving ``thrust_n`` at ρ; ValueError naming the reachable range when
        impossible."""
        available = self.max_thrust_n * (rho_kgpm3 / self.rho_ref_kgpm3) ** self.density_exponent
        tau = thrust_n / available
        if not self.throttle_min - 1e-12 <= tau <= self.throttle_max + 1e-12:
            raise ValueError(
                f"thrust {thrust_n:.1f} N not reachable at rho = {rho_kgpm3:.4f} kg/m^3 "
                f"(range [{self.throttle_min * available:.1f}, "
                f"{self.throttle_max * available:.1f}] N)"
            )
        return tau

    def environment(self, air: AirData) -> float:
        """The atmospheric quantity this model's thrust depends on: ρ [kg/m³]."""
        return air.rho_kgpm3

    def forces_moments_frd(
        self, air: AirData, throttle: float
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Thrust along +x_FRD and its pitching moment about the CG."""
        t = self.thrust_n(throttle, air.rho_kgpm3)
        return np.array([t, 0.0, 0.0]), np.array([0.0, t * self.offset_z_m, 0.0])


PROPULSION_MODELS = ("rocket", "throttle")


class NoThrust:
    """Engines off: no thrust and no moment at any throttle (a glider; the plant contract test's
    free body)."""

    def environment(self, air: AirData) -> float:
        """No atmospheric dependence: 0."""
        return 0.0

    def forces_moments_frd(
        self, air: AirData, throttle: float
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Zero force [N] and moment [N m] (PropulsionModel protocol)."""
        return np.zeros(3), np.zeros(3)


def load(reader: ConfigReader) -> RocketThrust | ThrottleThrust:
    """Build a propulsion model from the ``propulsion`` section of a vehicle file.

    ``model: rocket`` → :class:`RocketThrust` (keys isp_s, mass_flow_min_kgps, mass_flow_max_kgps,
    exit_pressure_pa, exit_area_m2, optional g0_mps2, offset_z_m, throttle_min, throttle_max);
    ``model: throttle`` → :class:`ThrottleThrust` (max_thrust_n, optional rho_ref_kgpm3,
    density_exponent, offset_z_m, throttle_min, throttle_max; declared in
    :mod:`flight_sim.vehicle_declarations`).  Unknown keys are refused; errors
    name file and key.
    """
    kind = reader.string("model", choices=PROPULSION_MODELS)
    common = vd.read_group(vd.PROPULSION, reader)
    if common["throttle_min"] >= common["throttle_max"]:
        raise reader.error("throttle_max", "must be greater than throttle_min")
    if kind == "rocket":
        kw = vd.read_group(vd.PROPULSION_ROCKET, reader)
        if kw["mass_flow_min_kgps"] >= kw["mass_flow_max_kgps"]:
            raise reader.error("mass_flow_max_kgps", "must be greater than mass_flow_min_kgps")
        reader.finish()
        return RocketThrust(**kw, **common)
    kw = vd.read_group(vd.PROPULSION_THROTTLE, reader)
    reader.finish()
    return ThrottleThrust(**kw, **common)
