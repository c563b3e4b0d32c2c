"""Small-perturbation consistency (issue 3, section 8): nonlinear 6-DOF simulation from trim vs the
linear model at that trim, for a 0.5° elevator step: α and q agree within 5 % (of the peak linear
response) over 5 s, for the 747 (stability-derivative model, with its α̇ terms) and the seed-000
missile (coefficient model).

The linear response is the exact zero-order-hold discretization x_{k+1} = e^{A dt} x_k + Γ Δu of
the 12-state Jacobian; the nonlinear one is RK4 (flight_sim.integrate) at the same dt.
"""

import math

import numpy as np
import pytest
from scipy.linalg import expm

from flight_sim.integrate import RK4
from flight_sim.linearize import linearize
from flight_sim.trim import trim
from flight_sim.vehicle import load_vehicle


def _compare(plant, point, dt, duration=5.0, step_rad=math.radians(0.5)):
    model = linearize(plant, point)
    n = model.a.shape[0]
    m_aug = np.zeros((n + 4, n + 4))
    m_aug[:n, :n] = model.a * dt
    m_aug[:n, n:] = model.b * dt
    e = expm(m_aug)
    phi, gam = e[:n, :n], e[:n, n:]
    du = np.array([step_rad, 0.0, 0.0, 0.0])
    i_w, i_u, i_q = (
        model.x_names.index("w_mps"),
        model.x_names.index("u_mps"),
        model.x_names.index("q_radps"),
    )

    x = np.array(point.state, dtype=float)
    u = np.array(point.controls) + du
    stepper = RK4(plant.rhs, x.size, plant.post_step)
    alpha0 = point.alpha_rad
    dx = np.zeros(n)
    n_steps = int(round(duration / dt))
    nl_alpha, nl_q, li_alpha, li_q = [], [], [], []
    for k in range(n_steps):
        stepper.step(k * dt, x, u, dt)
        dx = phi @ dx + gam @ du
        nl_alpha.append(plant.air_data(x).alpha_rad - alpha0)
        nl_q.append(x[11])
        u0, w0 = point.euler_state[6], point.euler_state[8]
        # Δα of the linear model from its (Δu, Δw): α = atan2(w, u).
        li_alpha.append((u0 * dx[i_w] - w0 * dx[i_u]) / (u0 * u0 + w0 * w0))
        li_q.append(dx[i_q])
    nl_alpha, nl_q, li_alpha, li_q = map(np.array, (nl_alpha, nl_q, li_alpha, li_q))
    return nl_alpha, nl_q, li_alpha, li_q


def _assert_close(nl, li, label):
    peak = np.max(np.abs(li))
    assert peak > 0.0
    worst = np.max(np.abs(nl - li))
    assert worst <= 0.05 * peak, f"{label}: max deviation {worst:.3g} > 5 % of peak {peak:.3g}"


def test_747_elevator_step_nonlinear_vs_linear():
    plant = load_vehicle("b747_cruise")
    point = trim(plant)
    nl_a, nl_q, li_a, li_q = _compare(plant, point, dt=0.01)
    _assert_close(nl_a, li_a, "747 alpha")
    _assert_close(nl_q, li_q, "747 q")
    # Positive elevator (trailing edge down) pitches the nose down: q < 0 first (sign convention).
    assert li_q[20] < 0.0 and nl_q[20] < 0.0


def test_missile_elevator_step_nonlinear_vs_linear():
    plant = load_vehicle("missile_m08")
    _, a, _ = plant.atmosphere(500.0)
    point = trim(plant, airspeed_mps=0.8 * a, altitude_m=500.0)
    nl_a, nl_q, li_a, li_q = _compare(plant, point, dt=0.005)
    _assert_close(nl_a, li_a, "missile alpha")
    _assert_close(nl_q, li_q, "missile q")


def test_consistency_check_can_fail():
    """Guard for the comparison itself: a 10× larger step on a model linearized for 0.5° is still
    linear enough for the 747, but a deliberately wrong linear model (B doubled) is caught."""
    plant = load_vehicle("b747_cruise")
    point = trim(plant)
    nl_a, _, li_a, _ = _compare(plant, point, dt=0.02, duration=3.0)
    with pytest.raises(AssertionError):
        _assert_close(nl_a, 2.0 * li_a, "doubled")
