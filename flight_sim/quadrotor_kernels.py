"""Compiled kernels of the quadrotor: the right-hand side :func:`quad_rhs` and the RK4 step
:func:`quad_rk4_step` over a flat parameter vector (``P_*`` layout below), written once as plain
Python on float64 arrays and compiled by numba when available (``*_py``: the uncompiled
references).

They stay module-level functions of this module because numba caches a kernel beside the file that
compiles it (:mod:`flight_sim.jit`); :class:`flight_sim.quadrotor.QuadrotorPlant` packs the
parameters (:meth:`~flight_sim.quadrotor.QuadrotorPlant.kernel_params`) and the quadrotor
controller fuses its closed loop around :func:`quad_rk4_step`
(:mod:`flight_control.quadrotor.kernels`)."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from flight_sim import kernels
from flight_sim.jit import jit
from flight_sim.kernels import (
    normalize_quaternion,
    quat_dcm_frd_from_ned,
    quat_kinematics,
    rk4_step,
    rotate_frd_from_ned,
    rotate_ned_from_frd,
)

#: A float64 array (state, inputs, parameters); the shapes are in each docstring.
_F64 = npt.NDArray[np.float64]

# ----------------------------------------------------------------------------------------------
# Kernels: the right-hand side and an RK4 step as plain Python on float64 arrays, compiled by numba
# when available (``*_py`` are the uncompiled reference versions).

#: Layout of the parameter vector the kernels read (:meth:`QuadrotorPlant.kernel_params`).
P_MASS, P_IX, P_IY, P_IZ, P_G, P_KF, P_INV_TAU, P_WMIN, P_WMAX, P_NU, P_MU = range(11)
P_MIX = 11  # 16 entries: the mixer M row-major (rows Z_c, L_c, M_c, N_c)
P_WIND = 27  # 3 entries: wind NED [m/s]
N_PARAMS = 30


def quad_rhs_py(t: float, x: _F64, u: _F64, prm: _F64, out: _F64) -> _F64:
    """ẋ of the 17-entry quadrotor state (module docstring) for rotor commands ``u`` [rad/s].

    Parameters
    ----------
    t : float [s];  x : float64 (17,);  u : float64 (4,) commanded rotor speeds [rad/s]
    prm : float64 (N_PARAMS,) parameter vector (P_* layout; wind NED in prm[P_WIND:P_WIND+3])
    out : float64 (17,) receives ẋ

    The equations of :mod:`flight_sim.rigid_body` specialised to a diagonal inertia, with the rotor
    forces f_i = k_f ω_i|ω_i| through the mixer, drag −ν V_a v_a and −μ|ω|ω, and the motor lag.

    Why not :func:`flight_sim.kernels.rigid_body_derivatives`: calling it (with the inertia as
    views of ``prm`` and a force/moment scratch) was measured 2.5× slower for the whole fused
    closed-loop step (1.0 µs against 0.41 µs on the bench machine; the kernel itself 200 ns against
    30 ns): each array view and argument costs reference counting in the compiled call, which the
    specialised scalar form avoids.  ``test_quadrotor.py`` checks this kernel against
    :func:`flight_sim.rigid_body.derivatives` (the general form), so the two cannot drift apart.
    """
    qw = x[3]
    qx = x[4]
    qy = x[5]
    qz = x[6]
    uu = x[7]
    vv = x[8]
    ww = x[9]
    p = x[10]
    q = x[11]
    r = x[12]
    kf = prm[P_KF]
    zc = 0.0
    lc = 0.0
    mc = 0.0
    nc = 0.0
    inv_tau = prm[P_INV_TAU]
    wmin = prm[P_WMIN]
    wmax = prm[P_WMAX]
    for i in range(4):
        wi = x[13 + i]
        fi = kf * wi * abs(wi)
        zc += prm[P_MIX + i] * fi
        lc += prm[P_MIX + 4 + i] * fi
        mc += prm[P_MIX + 8 + i] * fi
        nc += prm[P_MIX + 12 + i] * fi
        ci = u[i]
        if ci < wmin:
            ci = wmin
        elif ci > wmax:
            ci = wmax
        out[13 + i] = (ci - wi) * inv_tau
    # R_E^B (NED -> FRD) entries; air-relative velocity v_a = v − R_E^B wind_ned.
    dcm = quat_dcm_frd_from_ned(qw, qx, qy, qz)
    wind_x, wind_y, wind_z = rotate_frd_from_ned(
        dcm, prm[P_WIND], prm[P_WIND + 1], prm[P_WIND + 2]
    )
    ua = uu - wind_x
    va = vv - wind_y
    wa = ww - wind_z
    # Drag (seed: −ν V_a v_a, −μ |ω| ω).
    nu_v = prm[P_NU] * math.sqrt(ua * ua + va * va + wa * wa)
    mu_w = prm[P_MU] * math.sqrt(p * p + q * q + r * r)
    inv_m = 1.0 / prm[P_MASS]
    g = prm[P_G]
    ix = prm[P_IX]
    iy = prm[P_IY]
    iz = prm[P_IZ]
    out[0], out[1], out[2] = rotate_ned_from_frd(dcm, uu, vv, ww)
    out[3], out[4], out[5], out[6] = quat_kinematics(qw, qx, qy, qz, p, q, r)
    out[7] = -nu_v * ua * inv_m + g * dcm[2] - (q * ww - r * vv)
    out[8] = -nu_v * va * inv_m + g * dcm[5] - (r * uu - p * ww)
    out[9] = (zc - nu_v * wa) * inv_m + g * dcm[8] - (p * vv - q * uu)
    out[10] = (lc - mu_w * p - (iz - iy) * q * r) / ix
    out[11] = (mc - mu_w * q - (ix - iz) * r * p) / iy
    out[12] = (nc - mu_w * r - (iy - ix) * p * q) / iz
    return out


quad_rhs = jit(quad_rhs_py)


def _quad_rk4_step_src(t: float, x: _F64, u: _F64, prm: _F64, dt: float, work: _F64) -> _F64:
    """One RK4 step (:func:`flight_sim.kernels.rk4_step`) of ``x`` (17,) in place, u held, then
    quaternion renormalization; ``work`` float64 (5, 17).  numba specialises the shared step to
    :func:`quad_rhs` and caches it here (``kernels`` docstring)."""
    rk4_step(quad_rhs, t, x, u, prm, dt, work)
    normalize_quaternion(x)
    return x


#: RK4 step ``(t, x, u, prm, dt, work) -> x`` over :func:`quad_rhs` (compiled when numba is
#: available); the same algorithm as :class:`flight_sim.integrate.RK4` followed by ``post_step``.
quad_rk4_step = jit(_quad_rk4_step_src)
#: Pure-Python twin of :func:`quad_rk4_step` (``kernels.python_twin``; the reference of the tests).
quad_rk4_step_py = kernels.python_twin(quad_rk4_step)
