"""Compiled kernels of the quadrotor autopilot (:mod:`flight_control.quadrotor`): the control law,
the prioritised allocation and the fused closed loop, written once in plain Python on float64
arrays and compiled by numba when it is available (``*_py`` = the interpreted reference).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from flight_sim.jit import jit, python_twin
from flight_sim.kernels import quat_dcm_frd_from_ned, rotate_ned_from_frd
from flight_sim.quadrotor_kernels import quad_rk4_step
from flight_sim.quadrotor_params import N_ROTORS

if TYPE_CHECKING:
    from flight_sim.quadrotor_params import QuadrotorParams

#: Layout of the controller parameter vector (:meth:`QuadrotorController.kernel_params`).
C_KLAT, C_KLON, C_KVERT, C_KSPIN = 0, 4, 8, 10
C_TILT, C_VMAX, C_VZMAX, C_MASS, C_G, C_KF, C_FLO, C_FHI = range(12, 20)
C_MINV = 20  # 16 entries: M⁻¹ row-major (rows rotors, columns Z_c, L_c, M_c, N_c)
C_MIX = 36  # 16 entries: M row-major
N_CPARAMS = 52
#: Modes of :func:`control_law`: position hold (setpoint x, y, z [m], ψ [rad]) or attitude hold
#: (setpoint φ, θ, ψ [rad], z [m]).
MODE_POSITION, MODE_ATTITUDE = 0, 1


def allocate_py(
    minv: npt.NDArray[np.float64],
    lo: float,
    hi: float,
    z: float,
    l: float,  # noqa: E741 (l, m, n: the body roll, pitch, yaw moments' textbook names)
    m: float,
    n: float,
    f: npt.NDArray[np.float64],
) -> npt.NDArray[np.float64]:
    """Prioritised allocation (see :func:`allocate`) into ``f`` (4,); ``minv`` (16,) M⁻¹
    row-major."""
    fmin = 1e300
    fmax = -1e300
    for i in range(4):
        f[i] = minv[4 * i + 1] * l + minv[4 * i + 2] * m
        fmin = min(fmin, f[i])
        fmax = max(fmax, f[i])
    spread = fmax - fmin
    if spread > hi - lo:
        s = (hi - lo) / spread
        for i in range(4):
            f[i] *= s
    z_lo = -1e300
    z_hi = 1e300
    for i in range(4):
        c = minv[4 * i]
        if c != 0.0:
            a = (lo - f[i]) / c
            b = (hi - f[i]) / c
            if a > b:
                a, b = b, a
            z_lo = max(z_lo, a)
            z_hi = min(z_hi, b)
    if z_lo <= z_hi:
        z = min(max(z, z_lo), z_hi)
    for i in range(4):
        f[i] += minv[4 * i] * z
    beta = 1.0
    for i in range(4):
        d = minv[4 * i + 3] * n
        if d > 0.0 and f[i] + d > hi:
            beta = min(beta, max(0.0, (hi - f[i]) / d))
        elif d < 0.0 and f[i] + d < lo:
            beta = min(beta, max(0.0, (lo - f[i]) / d))
    for i in range(4):
        f[i] = min(max(f[i] + beta * minv[4 * i + 3] * n, lo), hi)
    return f


def attitude_and_ned_velocity_py(
    q0: float, q1: float, q2: float, q3: float, u: float, v: float, w: float
) -> tuple[float, float, float, float, float, float, float, float]:
    """(φ, θ, ψ) [rad], NED velocity (ẋ, ẏ, ż) [m/s], cos θ, cos φ from a unit quaternion [w, x, y,
    z] (FRD from NED) and the FRD velocity [m/s]."""
    r = quat_dcm_frd_from_ned(q0, q1, q2, q3)  # R_E^B row-major: r[0] = R11, r[1] = R12, ...
    theta = math.asin(min(1.0, max(-1.0, -r[2])))
    phi = math.atan2(r[5], r[8])
    psi = math.atan2(r[1], r[0])
    vn, ve, vd = rotate_ned_from_frd(r, u, v, w)
    return phi, theta, psi, vn, ve, vd, math.cos(theta), math.cos(phi)


allocate_kernel = jit(allocate_py)
attitude_and_ned_velocity = jit(attitude_and_ned_velocity_py)


def _control_law_src(
    x: npt.NDArray[np.float64],
    sp: npt.NDArray[np.float64],
    mode: int,
    cp: npt.NDArray[np.float64],
    out: npt.NDArray[np.float64],
) -> npt.NDArray[np.float64]:
    """Autopilot output for state ``x`` (≥13,) and setpoint ``sp`` (4,) in ``mode``.

    Writes ``out`` (12,): rotor speed commands [rad/s] (0:4), desired wrench [Z_c, L_c, M_c, N_c]
    (4:8) and the allocated wrench M f (8:12).  Module docstring: the laws and limits.
    """
    phi, theta, psi, vn, ve, vd, ct, cph = attitude_and_ned_velocity(
        x[3], x[4], x[5], x[6], x[7], x[8], x[9]
    )
    p = x[10]
    q = x[11]
    r = x[12]
    a2 = cp[C_KLAT + 2]
    b2 = cp[C_KLON + 2]
    tilt = cp[C_TILT]
    if mode == MODE_POSITION:
        cpsi = math.cos(psi)
        spsi = math.sin(psi)
        ex = x[0] - sp[0]
        ey = x[1] - sp[1]
        exh = cpsi * ex + spsi * ey
        eyh = -spsi * ex + cpsi * ey
        uh = cpsi * vn + spsi * ve
        vh = -spsi * vn + cpsi * ve
        vmax = cp[C_VMAX]
        # φ_c = −(K0 e + K1 v)/K2 = −(K1/K2)(v − v_c), v_c = −(K0/K1) e, both limited.
        a0 = cp[C_KLAT]
        a1 = cp[C_KLAT + 1]
        if a1 != 0.0:
            vc = min(max(-a0 / a1 * eyh, -vmax), vmax)
            phi_c = -a1 / a2 * (vh - vc)
        else:
            phi_c = -a0 / a2 * eyh
        b0 = cp[C_KLON]
        b1 = cp[C_KLON + 1]
        if b1 != 0.0:
            uc = min(max(-b0 / b1 * exh, -vmax), vmax)
            theta_c = -b1 / b2 * (uh - uc)
        else:
            theta_c = -b0 / b2 * exh
        phi_c = min(max(phi_c, -tilt), tilt)
        theta_c = min(max(theta_c, -tilt), tilt)
        psi_c = sp[3]
        z_c = sp[2]
    else:
        phi_c = sp[0]
        theta_c = sp[1]
        psi_c = sp[2]
        z_c = sp[3]
    lc = -a2 * (phi - phi_c) - cp[C_KLAT + 3] * p
    mc = -b2 * (theta - theta_c) - cp[C_KLON + 3] * q
    epsi = (psi - psi_c + math.pi) % (2.0 * math.pi) - math.pi
    nc = -cp[C_KSPIN] * epsi - cp[C_KSPIN + 1] * r
    # ΔZ_c = −(K0 e_z + K1 ż) = −K1 (ż − ż_c), ż_c = −(K0/K1) e_z limited; thrust / (cos φ cos θ).
    c0 = cp[C_KVERT]
    c1 = cp[C_KVERT + 1]
    ez = x[2] - z_c
    if c1 != 0.0:
        vzm = cp[C_VZMAX]
        vz_c = min(max(-c0 / c1 * ez, -vzm), vzm)
        dz = -c1 * (vd - vz_c)
    else:
        dz = -c0 * ez
    zc = (-cp[C_MASS] * cp[C_G] + dz) / max(ct * cph, 0.5)
    out[4] = zc
    out[5] = lc
    out[6] = mc
    out[7] = nc
    f = out[0:4]
    allocate_kernel(cp[C_MINV : C_MINV + 16], cp[C_FLO], cp[C_FHI], zc, lc, mc, nc, f)
    for j in range(4):
        acc = 0.0
        for i in range(4):
            acc += cp[C_MIX + 4 * j + i] * f[i]
        out[8 + j] = acc
    inv_kf = 1.0 / cp[C_KF]
    for i in range(4):
        f[i] = math.sqrt(f[i] * inv_kf)
    return out


#: The control law as interpreted Python (its two helpers are the compiled kernels when numba is
#: present).
control_law_py = _control_law_src
#: The control law used by :class:`QuadrotorController` (compiled and cached when numba is
#: available).
control_law = jit(_control_law_src)


def _closed_loop_run_src(
    t0: float,
    x: npt.NDArray[np.float64],
    sp: npt.NDArray[np.float64],
    mode: int,
    cp: npt.NDArray[np.float64],
    prm: npt.NDArray[np.float64],
    dt: float,
    n_steps: int,
    work: npt.NDArray[np.float64],
    out: npt.NDArray[np.float64],
) -> npt.NDArray[np.float64]:
    """``n_steps`` closed-loop steps (control law, then one RK4 plant step) from t0 [s]; x in
    place."""
    t = t0
    for _ in range(n_steps):
        control_law(x, sp, mode, cp, out)
        quad_rk4_step(t, x, out[0:4], prm, dt, work)
        t += dt
    return x


#: Fused closed loop (compiled when numba is available): the same calls as
#: ``QuadrotorController.step`` followed by ``QuadrotorPlant.step``, without the interpreter
#: between them.
closed_loop_run = jit(_closed_loop_run_src)


def allocate(
    params: QuadrotorParams, wrench: Sequence[float] | npt.NDArray[np.float64]
) -> npt.NDArray[np.float64]:
    """Rotor thrusts [N] (4,) for a desired wrench [Z_c, L_c, M_c, N_c], respecting the thrust
    limits.

    Priority when the rotors saturate (attitude first):

    1. roll/pitch differential thrust ``M⁻¹ [0, L, M, 0]``; if its spread exceeds the thrust range
       it is scaled down (direction kept);
    2. the collective part ``M⁻¹ [Z, 0, 0, 0]`` is clipped to what is left of the range;
    3. the yaw part ``M⁻¹ [0, 0, 0, N]`` is scaled by the largest factor in [0, 1] that still fits.

    Within the limits the result is exactly ``M⁻¹ wrench``.
    """
    f = np.empty(N_ROTORS)
    w = [float(v) for v in wrench]
    return allocate_kernel(
        np.ascontiguousarray(params.mixer_inv.ravel()),
        params.thrust_min_n,
        params.thrust_max_n,
        w[0],
        w[1],
        w[2],
        w[3],
        f,
    )


#: plain-float twin (every compiled kernel it calls replaced by its Python source): no dispatch per
#: call
_attitude_and_ned_velocity_twin = python_twin(attitude_and_ned_velocity_py)


def attitude_and_ned_velocity_scalar(
    q0: float, q1: float, q2: float, q3: float, u: float, v: float, w: float
) -> tuple[float, float, float, float, float, float, float, float]:
    """Python access to :func:`attitude_and_ned_velocity` (for analysis and tests)."""
    return _attitude_and_ned_velocity_twin(
        float(q0), float(q1), float(q2), float(q3), float(u), float(v), float(w)
    )
