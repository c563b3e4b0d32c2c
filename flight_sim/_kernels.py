"""Compiled (numba) kernels of the rigid-body core, with a pure-Python/numpy fallback.

Why: the simulator takes one fixed step per call, and the project's goal is at least JSBSim's steps per
second for one vehicle.  Interpreted scalar Python spends ~10 µs per derivative; the same source
compiled by numba spends well under 1 µs.  Every kernel here is written once, as plain Python on float64
arrays, and exists twice:

* ``<name>_py``: the plain Python function (the reference, used by the physics tests);
* ``<name>``: the same function compiled with ``numba.njit(cache=True)`` when numba is installed and the
  environment variable ``FLIGHT_SIM_JIT`` is not ``"0"``; otherwise it *is* ``<name>_py``.

No ``fastmath``, no parallelism: the compiled kernels give the same results run after run (a test checks
them against the Python versions to 1e-12 relative).  The first call compiles (a few seconds); the
result is cached in ``__pycache__`` (``cache=True``), so later processes start fast.

Reuse by the vehicle models
---------------------------
A vehicle writes its right-hand side as a kernel ``rhs(t, x, u, params, out)`` (``params`` any
numba-typeable value: a tuple of floats and float64 arrays) that computes its forces and moments and
calls :func:`rigid_body_derivatives` for the first 13 states; :func:`make_rk4_step` then builds a
compiled RK4 step for it (not cacheable, see there; the vehicle modules therefore write their cached
RK4 step out at module level).  A vehicle whose force model stays in Python uses
:class:`flight_sim.integrate.RK4` with a Python ``rhs`` that calls :func:`rigid_body_derivatives`
(itself compiled), which is the simpler and still fast path.

Cache caveat: numba's on-disk cache checks only the source file of the cached function itself, not of
the kernels it calls.  After editing a kernel here, delete the ``*.nbi``/``*.nbc`` files of the
calling modules (``flight_sim/__pycache__``, ``flight_control/__pycache__``) or they keep running the
old compiled code.
"""
import math
import os

import numpy as np

try:  # numba is optional: without it every kernel runs as plain Python.
    import numba

    HAVE_NUMBA = os.environ.get("FLIGHT_SIM_JIT", "1") != "0"
except ImportError:  # pragma: no cover - depends on the install
    numba = None
    HAVE_NUMBA = False

#: Quaternion norm restoring gain [1/s] (see :mod:`flight_sim.rigid_body`).
QUAT_NORM_GAIN = 1.0


def _jit(fn):
    """Compile ``fn`` with numba (deterministic options) when available, else return it unchanged."""
    if HAVE_NUMBA:
        return numba.njit(cache=True, fastmath=False, error_model="numpy")(fn)
    return fn


# ----------------------------------------------------------------------------------------------
# Rigid-body derivative (seed 001, general equations of motion; layout in flight_sim.rigid_body).


def rigid_body_derivatives_py(x, force_frd, moment_frd, mass_kg, inertia, inertia_inv, g, out):
    """ẋ of the 13 rigid-body states written into ``out[0:13]``; returns ``out``.

    Parameters
    ----------
    x : float64 ndarray (>= 13,)
        State: pos_ned [m], quat [w, x, y, z] FRD from NED, vel_frd [m/s], omega_frd [rad/s].
    force_frd : float64 ndarray (3,)
        Non-gravity force at the CG [N], FRD.
    moment_frd : float64 ndarray (3,)
        Moment about the CG [N m], FRD.
    mass_kg : float
        Mass [kg].
    inertia, inertia_inv : float64 ndarray (3, 3)
        Inertia tensor J about the CG in FRD [kg m²] and its inverse.
    g : float
        Gravity [m/s²], along +z_ned (down).
    out : float64 ndarray (>= 13,)
        Receives the derivatives; entries past 13 are left untouched.

    Notes
    -----
    * ṗ_ned = R_B^E v_frd, with R_E^B the quaternion's DCM (``frames.dcm_frd_from_ned``);
    * q̇ = ½ q ⊗ [0, ω] + k (1 − |q|²) q, k = ``QUAT_NORM_GAIN``;
    * v̇_frd = F/m + R_E^B [0, 0, g] − ω × v;
    * ω̇ = J⁻¹ (M − ω × J ω).
    """
    q0 = x[3]
    q1 = x[4]
    q2 = x[5]
    q3 = x[6]
    u = x[7]
    v = x[8]
    w = x[9]
    p = x[10]
    q = x[11]
    r = x[12]
    # R_E^B (NED -> FRD) from the quaternion; R_B^E is its transpose.
    r11 = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3
    r12 = 2.0 * (q1 * q2 + q0 * q3)
    r13 = 2.0 * (q1 * q3 - q0 * q2)
    r21 = 2.0 * (q1 * q2 - q0 * q3)
    r22 = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3
    r23 = 2.0 * (q2 * q3 + q0 * q1)
    r31 = 2.0 * (q1 * q3 + q0 * q2)
    r32 = 2.0 * (q2 * q3 - q0 * q1)
    r33 = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3
    # Position: ṗ_ned = R_B^E v_frd.
    out[0] = r11 * u + r21 * v + r31 * w
    out[1] = r12 * u + r22 * v + r32 * w
    out[2] = r13 * u + r23 * v + r33 * w
    # Quaternion kinematics with the norm restoring term.
    k = QUAT_NORM_GAIN * (1.0 - (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3))
    out[3] = 0.5 * (-p * q1 - q * q2 - r * q3) + k * q0
    out[4] = 0.5 * (p * q0 + r * q2 - q * q3) + k * q1
    out[5] = 0.5 * (q * q0 - r * q1 + p * q3) + k * q2
    out[6] = 0.5 * (r * q0 + q * q1 - p * q2) + k * q3
    # Translation: v̇ = F/m + g_frd − ω × v.
    inv_m = 1.0 / mass_kg
    out[7] = force_frd[0] * inv_m + g * r13 - (q * w - r * v)
    out[8] = force_frd[1] * inv_m + g * r23 - (r * u - p * w)
    out[9] = force_frd[2] * inv_m + g * r33 - (p * v - q * u)
    # Rotation: ω̇ = J⁻¹ (M − ω × J ω).
    hx = inertia[0, 0] * p + inertia[0, 1] * q + inertia[0, 2] * r
    hy = inertia[1, 0] * p + inertia[1, 1] * q + inertia[1, 2] * r
    hz = inertia[2, 0] * p + inertia[2, 1] * q + inertia[2, 2] * r
    mx = moment_frd[0] - (q * hz - r * hy)
    my = moment_frd[1] - (r * hx - p * hz)
    mz = moment_frd[2] - (p * hy - q * hx)
    out[10] = inertia_inv[0, 0] * mx + inertia_inv[0, 1] * my + inertia_inv[0, 2] * mz
    out[11] = inertia_inv[1, 0] * mx + inertia_inv[1, 1] * my + inertia_inv[1, 2] * mz
    out[12] = inertia_inv[2, 0] * mx + inertia_inv[2, 1] * my + inertia_inv[2, 2] * mz
    return out


def ned_to_frd_py(x, v_n, v_e, v_d):
    """FRD components (x, y, z) of the NED vector (v_n, v_e, v_d), rotated by R_E^B of the attitude
    quaternion ``x[3:7]`` ([w, x, y, z], FRD from NED; ``frames.dcm_frd_from_ned``).  Used by the
    vehicle kernels for the wind in body axes (v_air = v_frd − R_E^B w_ned)."""
    q0 = x[3]
    q1 = x[4]
    q2 = x[5]
    q3 = x[6]
    r11 = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3
    r12 = 2.0 * (q1 * q2 + q0 * q3)
    r13 = 2.0 * (q1 * q3 - q0 * q2)
    r21 = 2.0 * (q1 * q2 - q0 * q3)
    r22 = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3
    r23 = 2.0 * (q2 * q3 + q0 * q1)
    r31 = 2.0 * (q1 * q3 + q0 * q2)
    r32 = 2.0 * (q2 * q3 - q0 * q1)
    r33 = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3
    return (r11 * v_n + r12 * v_e + r13 * v_d, r21 * v_n + r22 * v_e + r23 * v_d,
            r31 * v_n + r32 * v_e + r33 * v_d)


def normalize_quaternion_py(x):
    """Divide ``x[3:7]`` (the attitude quaternion) by its norm, in place; returns ``x``."""
    n = math.sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6])
    x[3] /= n
    x[4] /= n
    x[5] /= n
    x[6] /= n
    return x


def constant_force_rhs_py(t, x, u, params, out):
    """Kernel right-hand side of a rigid body under a constant FRD force and moment.

    ``params = (force_frd [N] (3,), moment_frd [N m] (3,), mass_kg, inertia (3, 3), inertia_inv
    (3, 3), g [m/s²])``; ``t`` and ``u`` are unused (time invariant, no inputs).
    """
    force_frd, moment_frd, mass_kg, inertia, inertia_inv, g = params
    return rigid_body_derivatives(x, force_frd, moment_frd, mass_kg, inertia, inertia_inv, g, out)


def rk4_stage_py(xs, x, h, k):
    """RK4 stage state ``xs = x + h k`` in place (element-wise; same rounding as the numpy form)."""
    for i in range(x.shape[0]):
        xs[i] = x[i] + h * k[i]
    return xs


def rk4_combine_py(x, dt, k1, k2, k3, k4):
    """RK4 update ``x += dt/6 (k1 + 2 (k2 + k3) + k4)`` in place."""
    c = dt / 6.0
    for i in range(x.shape[0]):
        x[i] += c * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])
    return x


rk4_stage = _jit(rk4_stage_py)
rk4_combine = _jit(rk4_combine_py)
rigid_body_derivatives = _jit(rigid_body_derivatives_py)
normalize_quaternion = _jit(normalize_quaternion_py)
ned_to_frd = _jit(ned_to_frd_py)
# The fallback must call the fallback derivative, the compiled one the compiled derivative; the
# global name ``rigid_body_derivatives`` inside ``constant_force_rhs_py`` resolves to the compiled one
# when numba is on, which is what the compiled rhs wants.  The pure-Python reference is built below.
constant_force_rhs = _jit(constant_force_rhs_py)


def _constant_force_rhs_reference(t, x, u, params, out):
    """Pure-Python twin of :func:`constant_force_rhs` (calls ``rigid_body_derivatives_py``)."""
    force_frd, moment_frd, mass_kg, inertia, inertia_inv, g = params
    return rigid_body_derivatives_py(x, force_frd, moment_frd, mass_kg, inertia, inertia_inv, g, out)


# ----------------------------------------------------------------------------------------------
# RK4 factory.


def _rk4_source(rhs, normalize):
    """Build (uncompiled) RK4 ``step`` and ``run`` functions over the kernel ``rhs``."""

    def step(t, x, u, params, dt, work):
        """One RK4 step of ``x`` in place from t to t + dt [s] (u held over the step); returns x.

        ``work`` is a float64 scratch array of shape (5, len(x)); nothing is allocated.
        The attitude quaternion ``x[3:7]`` is renormalized after the step.
        """
        n = x.shape[0]
        k1 = work[0]
        k2 = work[1]
        k3 = work[2]
        k4 = work[3]
        xs = work[4]
        h2 = 0.5 * dt
        rhs(t, x, u, params, k1)
        for i in range(n):
            xs[i] = x[i] + h2 * k1[i]
        rhs(t + h2, xs, u, params, k2)
        for i in range(n):
            xs[i] = x[i] + h2 * k2[i]
        rhs(t + h2, xs, u, params, k3)
        for i in range(n):
            xs[i] = x[i] + dt * k3[i]
        rhs(t + dt, xs, u, params, k4)
        c = dt / 6.0
        for i in range(n):
            x[i] += c * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])
        normalize(x)
        return x

    return step


def make_rk4_step(rhs, compiled=None):
    """RK4 step function ``step(t, x, u, params, dt, work) -> x`` over a kernel right-hand side.

    Parameters
    ----------
    rhs : callable
        ``rhs(t, x, u, params, out)`` writing ẋ into ``out``; a numba dispatcher for a compiled step.
    compiled : bool, optional
        Compile the step (default: when numba is available).  A pure-Python ``rhs`` needs ``False``.

    Returns
    -------
    callable
        The step; ``work`` must be a float64 array (5, len(x)) (see :func:`rk4_work`).
    """
    if compiled is None:
        compiled = HAVE_NUMBA
    if compiled and not HAVE_NUMBA:
        raise ValueError("compiled=True needs numba (not installed or FLIGHT_SIM_JIT=0)")
    normalize = normalize_quaternion if compiled else normalize_quaternion_py
    step = _rk4_source(rhs, normalize)
    if compiled:
        # No cache=True here: closures over a caller's rhs are not cacheable; compiles once per process.
        return numba.njit(fastmath=False, error_model="numpy")(step)
    return step


def rk4_work(n_states):
    """Scratch array (5, n_states) for a step made by :func:`make_rk4_step`."""
    return np.zeros((5, int(n_states)))


def _rk4_constant_force_step_src(t, x, u, params, dt, work):
    """RK4 step of the constant-force rigid body (same algorithm as :func:`make_rk4_step`)."""
    n = x.shape[0]
    k1 = work[0]
    k2 = work[1]
    k3 = work[2]
    k4 = work[3]
    xs = work[4]
    h2 = 0.5 * dt
    constant_force_rhs(t, x, u, params, k1)
    for i in range(n):
        xs[i] = x[i] + h2 * k1[i]
    constant_force_rhs(t + h2, xs, u, params, k2)
    for i in range(n):
        xs[i] = x[i] + h2 * k2[i]
    constant_force_rhs(t + h2, xs, u, params, k3)
    for i in range(n):
        xs[i] = x[i] + dt * k3[i]
    constant_force_rhs(t + dt, xs, u, params, k4)
    c = dt / 6.0
    for i in range(n):
        x[i] += c * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])
    normalize_quaternion(x)
    return x


def _rk4_constant_force_run_src(t0, x, u, params, dt, n_steps, work):
    """``n_steps`` RK4 steps of the constant-force rigid body from t0 [s]; x in place; returns x."""
    t = t0
    for _ in range(n_steps):
        rk4_constant_force_step(t, x, u, params, dt, work)
        t += dt
    return x


#: Compiled (cached) RK4 step and multi-step run of the constant-force rigid body.
rk4_constant_force_step = _jit(_rk4_constant_force_step_src)
rk4_constant_force_run = _jit(_rk4_constant_force_run_src)

#: Pure-Python reference RK4 step of the constant-force rigid body.
rk4_constant_force_step_py = make_rk4_step(_constant_force_rhs_reference, compiled=False)


def rk4_constant_force_run_py(t0, x, u, params, dt, n_steps, work):
    """Pure-Python twin of :func:`rk4_constant_force_run`."""
    t = t0
    for _ in range(n_steps):
        rk4_constant_force_step_py(t, x, u, params, dt, work)
        t += dt
    return x
