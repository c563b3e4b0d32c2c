"""Fixed-step RK4: convergence order against scipy's solve_ivp, the exact one-step property on
linear systems, no allocation in the step, and the compiled-step factory.

References: classical RK4 has global error O(dt⁴) (Hairer, Nørsett & Wanner, "Solving ODEs I",
§II.1); on ẋ = A x one step is exactly the degree-4 Taylor polynomial of exp(A dt).
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from flight_sim import frames, kernels, rigid_body
from flight_sim.integrate import RK4, make_kernel_step, rk4_work

MP = rigid_body.MassProperties(8.0, rigid_body.inertia_tensor(1.2, 2.1, 2.9, ixz=0.25, ixy=-0.05))
FORCE = np.array([15.0, -3.0, -60.0])
MOMENT = np.array([0.4, -0.3, 0.2])
G = 9.80665


def _rhs(t, x, u, out):
    return kernels.rigid_body_derivatives_py(
        x, FORCE, MOMENT, MP.mass_kg, MP.inertia_frd_kgm2, MP.inertia_inv, G, out
    )


def _x0():
    x = np.zeros(13)
    x[3:7] = frames.quat_from_euler(0.3, 0.1, -0.5)
    x[7:10] = (25.0, 1.0, -2.0)
    x[10:13] = (1.2, -0.8, 0.9)
    return x


def _rk4_solution(dt, t_end):
    x = _x0()
    stepper = RK4(_rhs, 13, rigid_body.normalize_quaternion)
    n = int(round(t_end / dt))
    u = np.zeros(0)
    for k in range(n):
        stepper.step(k * dt, x, u, dt)
    return x


def test_rk4_global_error_is_fourth_order_against_solve_ivp():
    """Tumbling rigid body with force, moment and gravity over 2 s: halving dt divides the error by
    2⁴ = 16 (observed order in [3.7, 4.3]); reference DOP853 at rtol = atol = 1e-13."""
    t_end = 2.0
    ref = solve_ivp(
        lambda t, x: _rhs(t, x, None, np.empty(13)),
        (0.0, t_end),
        _x0(),
        method="DOP853",
        rtol=1e-13,
        atol=1e-13,
    ).y[:, -1]
    dts = (0.04, 0.02, 0.01, 0.005)
    errors = [float(np.max(np.abs(_rk4_solution(dt, t_end) - ref))) for dt in dts]
    orders = [math.log2(errors[i] / errors[i + 1]) for i in range(len(dts) - 1)]
    for order in orders:
        assert 3.7 < order < 4.3, (errors, orders)
    assert errors[-1] < 1e-7


def test_one_step_on_linear_system_is_fourth_order_taylor_polynomial():
    rng = np.random.default_rng(3)
    a = rng.normal(0.0, 1.0, (5, 5))
    dt = 0.1
    x0 = rng.normal(0.0, 1.0, 5)
    stepper = RK4(lambda t, x, u, out: np.matmul(a, x, out=out), 5)
    x = x0.copy()
    stepper.step(0.0, x, None, dt)
    ad = a * dt
    taylor = np.eye(5) + ad + ad @ ad / 2 + ad @ ad @ ad / 6 + ad @ ad @ ad @ ad / 24
    assert np.allclose(x, taylor @ x0, rtol=1e-14, atol=1e-14)
    # and differs from the exact exp(A dt) by the O(dt^5) remainder, not by more
    assert (
        np.max(np.abs(x - expm(ad) @ x0)) < np.max(np.abs(ad @ ad @ ad @ ad @ ad @ x0)) / 120 * 2
    )


def test_step_allocates_no_array():
    """RK4.step evaluates the right-hand side only on its own preallocated buffers: over 1 000
    steps the rhs sees exactly two state arrays (the caller's x and one stage buffer) and four
    output buffers.  A step that built arrays (``x + h k``) would hand the rhs a new array at every
    stage."""
    seen_x, seen_out = {}, {}  # id -> array: holding a reference stops ids from being recycled
    a = np.eye(13) * -0.1

    def rhs(t, x, u, out):
        seen_x[id(x)] = x
        seen_out[id(out)] = out
        np.matmul(a, x, out=out)
        return out

    stepper = RK4(rhs, 13)
    x = np.ones(13)
    u = np.zeros(0)
    for _ in range(1000):
        assert stepper.step(0.0, x, u, 0.01) is x
    assert len(seen_x) == 2 and id(x) in seen_x
    assert len(seen_out) == 4 and id(x) not in seen_out
    assert np.allclose(x, np.exp(-0.1 * 10.0), rtol=1e-12)  # x(10 s) of ẋ = −0.1 x


def test_kernel_step_factory_matches_rk4_class():
    params = (FORCE, MOMENT, MP.mass_kg, MP.inertia_frd_kgm2, MP.inertia_inv, G)

    def kernel_rhs(t, x, u, p, out):
        return kernels.rigid_body_derivatives_py(x, p[0], p[1], p[2], p[3], p[4], p[5], out)

    step = make_kernel_step(kernel_rhs, compiled=False)
    xa = _x0()
    work = rk4_work(13)
    u = np.zeros(0)
    for k in range(100):
        step(k * 0.01, xa, u, params, 0.01, work)
    xb = _rk4_solution(0.01, 1.0)
    assert np.allclose(xa, xb, rtol=1e-12, atol=1e-12)


def test_compiled_kernel_step_factory_matches_reference():
    if not kernels.HAVE_NUMBA:
        pytest.skip("numba not installed (or FLIGHT_SIM_JIT=0): no compiled step to compare")
    step = make_kernel_step(kernels.constant_force_rhs)
    params = (FORCE, MOMENT, MP.mass_kg, MP.inertia_frd_kgm2, MP.inertia_inv, G)
    xa = _x0()
    work = rk4_work(13)
    u = np.zeros(0)
    for k in range(100):
        step(k * 0.01, xa, u, params, 0.01, work)
    assert np.allclose(xa, _rk4_solution(0.01, 1.0), rtol=1e-12, atol=1e-12)


def test_bad_arguments_are_refused():
    stepper = RK4(_rhs, 13)
    x = _x0()
    before = x.copy()
    with pytest.raises(ValueError, match="dt"):
        stepper.step(0.0, x, None, 0.0)
    with pytest.raises(ValueError, match="dt"):
        stepper.step(0.0, x, None, float("nan"))
    assert np.array_equal(x, before)
    with pytest.raises(TypeError, match="rhs"):
        RK4(None, 13)
    with pytest.raises(ValueError, match="n_states"):
        RK4(_rhs, 0)


def test_compiled_stage_helpers_equal_python_path():
    """RK4 with its compiled stage updates against the all-Python twin of the same step."""
    if not kernels.HAVE_NUMBA:
        pytest.skip("numba not installed (or FLIGHT_SIM_JIT=0): only the Python path exists")
    a, b = (
        RK4(_rhs, 13, rigid_body.normalize_quaternion),
        RK4(_rhs, 13, rigid_body.normalize_quaternion),
    )
    b._step = kernels.python_twin(kernels.rk4_step_interpreted)
    assert b._step.__globals__["rk4_stage"].__code__ is kernels.rk4_stage_py.__code__
    xa, xb = _x0(), _x0()
    for k in range(50):
        a.step(k * 0.02, xa, None, 0.02)
        b.step(k * 0.02, xb, None, 0.02)
    assert np.allclose(xa, xb, rtol=1e-14, atol=1e-15)
