"""Wings-level trim over a round Earth: the pitch attitude, elevator and throttle at which the
round-Earth fixed wing (:class:`flight_sim.round_earth_plant.RoundEarthPlant`) flies straight at a
given geodetic point, height and Earth-relative NED velocity, with no acceleration along its body
x and z axes and no pitch acceleration.

The residual is the view's own derivative (:mod:`flight_sim.round_earth_kernels`): u̇, ẇ (FRD
velocity relative to the Earth) and q̇ from the plant's ``rhs``, so gravitation, the centrifugal
and Coriolis terms and the turning of the local horizon under the vehicle (the body rates are set
to the local NED frame's inertial rate) are all in it, as in the NESC check cases' trim
(simupy-flight's ``nesc_case11.run_trimmer``: θ, throttle and stick against the translational and
angular accelerations, aileron and rudder at zero).  Solved by
:func:`scipy.optimize.least_squares` from the flat plant's trim.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
import numpy.typing as npt

from flight_sim import frames, rigid_body
from flight_sim.aero.base import ELEVATOR, THROTTLE
from flight_sim.initial_condition import InitialCondition
from flight_sim.plant import Plant

_F64 = npt.NDArray[np.float64]


class RoundEarthFixedWing(Protocol):
    """What the trim uses of :class:`flight_sim.round_earth_plant.RoundEarthPlant` (which
    imports this module, hence the protocol)."""

    N_STATES: int

    @property
    def inner(self) -> Plant: ...

    @property
    def n_inner(self) -> int: ...

    def rhs(self, t: float, x: _F64, u: _F64, out: _F64) -> _F64: ...

    def state_from_view(self, xv: _F64, add_frame_rate: bool = True) -> _F64: ...


@dataclass(frozen=True)
class RoundEarthTrim:
    """A round-Earth trim: the whole state (the plant's layout), the inputs, the pitch attitude
    [rad] and the residual (u̇, ẇ [m/s²], q̇ [rad/s²]) left."""

    state: _F64
    inputs: _F64
    theta_rad: float
    residual: _F64


def trim_level(
    plant: RoundEarthFixedWing,
    height_m: float,
    v_ned_mps: npt.ArrayLike,
    heading_rad: float,
    tolerance: float = 1e-10,
) -> RoundEarthTrim:
    """Trim ``plant`` (a fixed wing over a round Earth, at its origin's latitude and longitude)
    wings level at geodetic height ``height_m`` [m] with the Earth-relative velocity
    ``v_ned_mps`` (3,) [m/s] in local NED and heading ``heading_rad`` [rad].

    Raises ValueError when the residual stays above ``tolerance`` (m/s², rad/s²).
    """
    v_ned = np.asarray(v_ned_mps, dtype=float)
    flat_x, flat_u = plant.inner.initial_state_and_inputs(
        InitialCondition(
            airspeed_mps=float(np.linalg.norm(v_ned)), altitude_m=height_m, heading_rad=heading_rad
        )
    )
    return trim_level_from(plant, flat_x, flat_u, height_m, v_ned, heading_rad, tolerance)


def trim_level_from(
    plant: RoundEarthFixedWing,
    flat_x: _F64,
    flat_u: _F64,
    height_m: float,
    v_ned_mps: npt.ArrayLike,
    heading_rad: float,
    tolerance: float = 1e-10,
) -> RoundEarthTrim:
    """:func:`trim_level` from the flat plant's trim ``flat_x`` (n,), ``flat_u`` (the start of
    the solve, and the extra states and inputs kept)."""
    v_ned = np.asarray(v_ned_mps, dtype=float)
    theta0 = frames.euler_from_quat(flat_x[rigid_body.QUAT])[1]
    u = flat_u.copy()

    def state(theta: float) -> _F64:
        xv = np.zeros(plant.n_inner)
        xv[: plant.n_inner] = flat_x
        xv[rigid_body.POS_NED] = (0.0, 0.0, -height_m)
        q = frames.quat_from_euler(0.0, theta, heading_rad)
        xv[rigid_body.QUAT] = q
        xv[rigid_body.VEL_FRD] = frames.dcm_frd_from_ned(q) @ v_ned
        xv[rigid_body.OMEGA_FRD] = 0.0
        return plant.state_from_view(xv, add_frame_rate=True)

    def residual(z: _F64) -> _F64:
        u[ELEVATOR], u[THROTTLE] = z[1], z[2]
        xdot = plant.rhs(0.0, state(z[0]), u, np.empty(plant.N_STATES))
        return np.array([xdot[7], xdot[9], xdot[11]])

    z0 = np.array([theta0, flat_u[ELEVATOR], flat_u[THROTTLE]])
    from scipy import optimize  # here: a flat-Earth simulator process never imports it

    sol = optimize.least_squares(residual, z0, xtol=1e-15, ftol=1e-15, gtol=1e-15)
    res = residual(sol.x)
    if not np.all(np.abs(res) <= tolerance):
        raise ValueError(f"round-Earth trim did not converge: residual {res} (u̇, ẇ, q̇)")
    u[ELEVATOR], u[THROTTLE] = sol.x[1], sol.x[2]
    return RoundEarthTrim(state(sol.x[0]), u.copy(), float(sol.x[0]), res)
