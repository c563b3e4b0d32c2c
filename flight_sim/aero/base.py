"""The contract between a fixed-wing plant and its aerodynamic / propulsion models.

Sign conventions (seed 001, conventional aircraft):

* α = atan2(w_a, u_a), β = asin(v_a / V_a) with (u_a, v_a, w_a) the air-relative velocity in FRD.
  Positive β: air comes from the right of the nose.
* Positive elevator δe: trailing edge down (gives a nose-down pitching moment, C_mδe < 0).
  Positive aileron δa: right aileron down (gives a negative, left-wing-down rolling moment).
  Positive rudder δr: trailing edge left (gives a negative yawing moment, C_nδr < 0).
  Throttle: fraction in [0, 1].
* Forces and moments are returned in FRD, moments about the **current CG**.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

#: Input vector layout of every fixed-wing plant (also the JointState names on the ROS side).
CONTROL_NAMES = ("elevator", "aileron", "rudder", "throttle")
CONTROL_UNITS = ("rad", "rad", "rad", "-")
ELEVATOR, AILERON, RUDDER, THROTTLE = range(4)


@dataclass
class AirData:
    """Air-relative quantities at one instant (mutable so the plant can reuse one instance per
    step).

    Attributes
    ----------
    v_air_frd_mps : ndarray (3,)   air-relative velocity of the CG, FRD [m/s]
    airspeed_mps : float           V_a [m/s]
    alpha_rad, beta_rad : float    angle of attack, sideslip [rad]
    mach : float                   V_a / a [-]
    qbar_pa : float                dynamic pressure ½ ρ V_a² [Pa]
    rho_kgpm3 : float              air density [kg/m³]
    pressure_pa : float            static pressure [Pa]
    sound_speed_mps : float        speed of sound [m/s]
    altitude_m : float             geometric altitude above the flat-Earth origin (−z_ned) [m]
    alpha_dot_radps : float        α̇ [rad/s] (for C_Lα̇ / C_mα̇ terms; 0 where the plant does not
                                   supply it)
    """

    v_air_frd_mps: npt.NDArray[np.float64]
    airspeed_mps: float
    alpha_rad: float
    beta_rad: float
    mach: float
    qbar_pa: float
    rho_kgpm3: float
    pressure_pa: float
    sound_speed_mps: float
    altitude_m: float
    alpha_dot_radps: float = 0.0


class AeroModel(Protocol):
    """Aerodynamic forces and moments of one vehicle."""

    def forces_moments_frd(
        self,
        air: AirData,
        omega_frd_radps: npt.NDArray[np.float64],
        controls: npt.NDArray[np.float64],
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Return ``(force_frd_N (3,), moment_frd_Nm (3,))`` about the current CG.

        ``controls`` follows :data:`CONTROL_NAMES` (rad, rad, rad, fraction).
        """


class AlphaDotAeroModel(AeroModel, Protocol):
    """An aero model with α̇ terms (C_Lα̇, C_mα̇): also their force and moment per unit α̇
    (``FixedWingPlant`` probes for it once, on construction)."""

    def alpha_dot_sensitivity(
        self, air: AirData
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """``(dforce_frd (3,) [N s/rad], dmoment_frd (3,) [N m s/rad])`` per unit α̇."""
        ...


class PropulsionModel(Protocol):
    """Thrust (and its moment) of one vehicle."""

    def forces_moments_frd(
        self, air: AirData, throttle: float
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Return ``(force_frd_N (3,), moment_frd_Nm (3,))`` about the current CG."""
