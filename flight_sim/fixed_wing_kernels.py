"""Compiled kernels of the stability-derivative fixed wing: the right-hand side
:func:`sd_plant_rhs` and the RK4 step and run over it (:func:`sd_rk4_step`, :func:`sd_rk4_run`).

They stay module-level functions of this module because numba caches a kernel beside the file that
compiles it (:mod:`flight_sim.jit`).  The plant :class:`flight_sim.fixed_wing.FixedWingPlant` packs
their parameters (:meth:`~flight_sim.fixed_wing.FixedWingPlant.kernel_params`, layouts ``C_*``,
``T_*``, ``O_*`` below); the α̇ solve is derived in the :mod:`flight_sim.fixed_wing` docstring."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from flight_sim import (
    kernels,
)
from flight_sim.aero.stability_derivative_model import sd_forces_moments
from flight_sim.atmosphere_kernel import us76_table_eval
from flight_sim.jit import jit
from flight_sim.kernels import (
    add_alpha_dot,
    airspeed_alpha_beta,
    alpha_dot_solve,
    ned_to_frd,
    normalize_quaternion,
    rigid_body_derivatives,
    rk4_run,
    rk4_step,
)

#: A float64 array (state, inputs, 3-vectors); the shapes are in each docstring.
_F64 = npt.NDArray[np.float64]


# ----------------------------------------------------------------------------------------------
# Kernel (stability-derivative aero + throttle thrust).  Layout of ``cst``:
# mass [kg], g [m/s²], density override [kg/m³] (<= 0: US76), wind NED [m/s] (3), sound-speed
# override [m/s] (<= 0: US76).
C_MASS, C_G, C_RHO_OVR, C_WN, C_WE, C_WD, C_A_OVR = range(7)
# Layout of ``thr``: T_max, rho_ref, exponent, offset_z, throttle_min, throttle_max
T_MAX, T_RHOREF, T_EXP, T_ZOFF, T_MIN, T_MAXTHR = range(6)
# The kernel's parameters are ``(flat, atm, work)`` (few arrays: the Python -> compiled call
# unboxes each one).  ``flat`` concatenates coef (36), thr (6), cst (7), inertia (9), inertia_inv
# (9); ``atm`` is the US76 table of :mod:`flight_sim.atmosphere_kernel`; ``work`` holds aero_out
# (12), force (3), moment (3).
O_COEF, O_THR, O_CST, O_J, O_JI, N_FLAT = 0, 36, 42, 49, 58, 67


def sd_plant_rhs_py(
    t: float, x: _F64, u: _F64, params: tuple[_F64, _F64, _F64], out: _F64
) -> _F64:
    """ẋ (13,) of the stability-derivative fixed wing; ``params`` from
    :meth:`FixedWingPlant.kernel_params`.

    Steps: air data (steady wind, tabulated US76 or the density / sound-speed overrides;
    :func:`~flight_sim.kernels.airspeed_alpha_beta`) → aerodynamic forces at α̇ = 0
    (:func:`flight_sim.aero.stability_derivative_model.sd_forces_moments`) + thrust → rigid body
    (:func:`flight_sim.kernels.rigid_body_derivatives`) → exact α̇ solve
    (:func:`flight_sim.kernels.alpha_dot_solve`, module docstring).
    """
    flat, atm, work = params
    coef = flat[O_COEF:O_THR]
    thr = flat[O_THR:O_CST]
    cst = flat[O_CST:O_J]
    inertia = flat[O_J:O_JI].reshape((3, 3))
    inertia_inv = flat[O_JI:N_FLAT].reshape((3, 3))
    aero_out = work[0:12]
    force = work[12:15]
    moment = work[15:18]
    wfx, wfy, wfz = ned_to_frd(x, cst[C_WN], cst[C_WE], cst[C_WD])  # steady wind in FRD
    ua = x[7] - wfx
    va = x[8] - wfy
    wa = x[9] - wfz
    p = x[10]
    q = x[11]
    r = x[12]
    # Atmosphere: the US76 table (outside -5 .. 86 km extrapolated, reported by check_validity),
    # then the overrides.
    rho, a_snd, _ = us76_table_eval(-x[2], atm)
    if cst[C_RHO_OVR] > 0.0:
        rho = cst[C_RHO_OVR]
    if cst[C_A_OVR] > 0.0:
        a_snd = cst[C_A_OVR]
    vel, alpha, beta = airspeed_alpha_beta(ua, va, wa)
    qbar = 0.5 * rho * (ua * ua + va * va + wa * wa)
    sd_forces_moments(
        alpha, beta, vel, qbar, vel / a_snd, p, q, r, u[0], u[1], u[2], coef, aero_out
    )
    tau = u[3]
    if tau < thr[T_MIN]:
        tau = thr[T_MIN]
    elif tau > thr[T_MAXTHR]:
        tau = thr[T_MAXTHR]
    thrust = tau * thr[T_MAX] * (rho / thr[T_RHOREF]) ** thr[T_EXP]
    force[0] = aero_out[0] + thrust
    force[1] = aero_out[1]
    force[2] = aero_out[2]
    moment[0] = aero_out[3]
    moment[1] = aero_out[4] + thr[T_ZOFF] * thrust
    moment[2] = aero_out[5]
    mass = cst[C_MASS]
    rigid_body_derivatives(x, force, moment, mass, inertia, inertia_inv, cst[C_G], out)
    alpha_dot = alpha_dot_solve(
        ua, wa, wfx, wfy, wfz, p, q, r, out[7], out[9], aero_out[6], aero_out[8], mass
    )
    add_alpha_dot(alpha_dot, aero_out[6:9], aero_out[9:12], mass, inertia_inv, out)
    return out


#: Compiled kernel (numba, cached) — the same function when numba is absent or FLIGHT_SIM_JIT=0.
sd_plant_rhs = jit(sd_plant_rhs_py)


def _sd_rk4_step_src(
    t: float, x: _F64, u: _F64, params: tuple[_F64, _F64, _F64], dt: float, work: _F64
) -> _F64:
    """One RK4 step (:func:`flight_sim.kernels.rk4_step`) of the stability-derivative plant, then
    quaternion renormalization; x in place, ``work`` is (5, 13).  numba specialises the shared step
    to :func:`sd_plant_rhs` and caches it here (``kernels`` docstring)."""
    rk4_step(sd_plant_rhs, t, x, u, params, dt, work)
    normalize_quaternion(x)
    return x


def _sd_rk4_run_src(
    t0: float,
    x: _F64,
    u: _F64,
    params: tuple[_F64, _F64, _F64],
    dt: float,
    n_steps: int,
    work: _F64,
) -> _F64:
    """``n_steps`` RK4 steps with constant inputs; x in place."""
    return rk4_run(sd_rk4_step, t0, x, u, params, dt, n_steps, work)


sd_rk4_step = jit(_sd_rk4_step_src)
sd_rk4_run = jit(_sd_rk4_run_src)
#: Pure-Python twin of :func:`sd_rk4_step` (``kernels.python_twin``; the reference of the tests).
sd_rk4_step_py = kernels.python_twin(sd_rk4_step)
