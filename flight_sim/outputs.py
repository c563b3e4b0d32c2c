"""What a simulator publishes besides the state: aerospace flight outputs and the IMU's specific
force.

:class:`FlightOutputs` is the record every plant's ``flight_outputs`` returns
(:mod:`flight_sim.plant`); :func:`flight_outputs` computes it from a rigid-body state, a wind and
an atmosphere, and :func:`specific_force_frd_mps2` turns a plant's ẋ into what an accelerometer at
the CG measures.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from flight_sim import atmosphere as atmosphere_module
from flight_sim import frames, kernels, rigid_body


@dataclass(frozen=True)
class FlightOutputs:
    """Aerospace outputs of a rigid-body state (published on the ``aero/*`` topics).

    Angles [rad], speeds [m/s], altitude [m] (−z_ned), pressure [Pa].  γ = asin(−ż/|v|) flight-path
    angle, χ = atan2(ė, ṅ) course over ground (both w.r.t. Earth); α = atan2(w_a, u_a),
    β = asin(v_a / V_a) of the air-relative FRD velocity (positive β: wind from the right).
    """

    phi_rad: float
    theta_rad: float
    psi_rad: float
    airspeed_mps: float
    alpha_rad: float
    beta_rad: float
    mach: float
    qbar_pa: float
    altitude_m: float
    gamma_rad: float
    chi_rad: float


def flight_outputs(
    x: Sequence[float] | npt.NDArray[np.float64],
    wind_ned_mps: Sequence[float] | npt.NDArray[np.float64] = (0.0, 0.0, 0.0),
    atmosphere: Callable[[float], tuple[float, float]] | None = None,
) -> FlightOutputs:
    """Compute :class:`FlightOutputs` of a 13+ state.

    Parameters
    ----------
    x : array (>=13,)   rigid-body state (layout of :mod:`flight_sim.rigid_body`)
    wind_ned_mps : array (3,)   wind velocity (air w.r.t. Earth) in NED [m/s]
    atmosphere : callable, optional
        ``atmosphere(altitude_m) -> (rho_kgpm3, sound_speed_mps)``; without it Mach and qbar are
        NaN.
    """
    # plain floats: this runs once per published frame, and numpy's per-call cost on 3-vectors
    # exceeds the arithmetic; the _py twins of the shared kernels are plain-float code
    w, qx, qy, qz = (float(c) for c in x[3:7])
    phi, theta, psi = frames.euler_from_quat((w, qx, qy, qz))
    dcm = kernels.quat_dcm_frd_from_ned_py(w, qx, qy, qz)
    u, v, wb = (float(c) for c in x[7:10])
    vn, ve, vd = kernels.rotate_ned_from_frd_py(dcm, u, v, wb)  # v_ned = R^T v_frd
    wind_x, wind_y, wind_z = kernels.rotate_frd_from_ned_py(dcm, *(float(c) for c in wind_ned_mps))
    va, alpha, beta = kernels.airspeed_alpha_beta_py(u - wind_x, v - wind_y, wb - wind_z)
    speed = math.sqrt(vn * vn + ve * ve + vd * vd)
    gamma = math.asin(max(-1.0, min(1.0, -vd / speed))) if speed > 0 else 0.0
    chi = math.atan2(ve, vn) if math.hypot(vn, ve) > 0 else psi
    altitude = -float(x[2])
    mach = qbar = math.nan
    if atmosphere is not None:
        rho, a = atmosphere(altitude)
        mach = va / a
        qbar = 0.5 * rho * va * va
    return FlightOutputs(phi, theta, psi, va, alpha, beta, mach, qbar, altitude, gamma, chi)


def us76_rho_a_p(altitude_m: float) -> tuple[float, float, float]:
    """(ρ [kg/m³], a [m/s], p [Pa]) of the US76 model of :mod:`flight_sim.atmosphere` at
    ``altitude_m`` [m]; NaN outside its altitude range (−5 km .. 86 km), so a quadrotor below −5 km
    or a glitch never stops a run."""
    try:
        _, p, rho, a = atmosphere_module.us76_scalar(altitude_m)
    except ValueError:
        return math.nan, math.nan, math.nan
    return rho, a, p


def us76_rho_a(altitude_m: float) -> tuple[float, float]:
    """(ρ [kg/m³], a [m/s]) of :func:`us76_rho_a_p`: the ``atmosphere`` argument of
    :func:`flight_outputs`."""
    rho, a, _ = us76_rho_a_p(altitude_m)
    return rho, a


def specific_force_frd_mps2(
    x: npt.NDArray[np.float64], xdot: npt.NDArray[np.float64], g_mps2: float
) -> npt.NDArray[np.float64]:
    """Specific force f = (F_non-gravity)/m in FRD [m/s²] from a rigid-body state and its
    derivative.

    From the rigid-body equation v̇ = f + R_E^B [0, 0, g] − ω × v (see
    :mod:`flight_sim.rigid_body`): f = v̇ + ω × v − R_E^B [0, 0, g].  What an IMU accelerometer at
    the CG measures.

    Parameters
    ----------
    x : array (>=13,)      state (layout of :mod:`flight_sim.rigid_body`)
    xdot : array (>=13,)   its derivative, as the plant's ``rhs`` writes it
    g_mps2 : float         gravity [m/s²] along +z_ned
    """
    v = x[rigid_body.VEL_FRD]
    w = x[rigid_body.OMEGA_FRD]
    g_frd = frames.dcm_frd_from_ned(x[rigid_body.QUAT])[:, 2] * g_mps2
    return xdot[rigid_body.VEL_FRD] + np.cross(w, v) - g_frd
