"""Low speed and rest (issue 13, deliverable 4): a fixed-wing plant is defined at V_a = 0.

References: free fall from rest (a hand derivation: with no airflow the only force is gravity, so
v_d = g t and z_d = z0 + g t²/2 until the aerodynamic forces, ∝ V², build up), and the V = 0
convention of flight_sim.kernels.airspeed_alpha_beta (α = β = 0).
"""

import math

import numpy as np
import pytest

from flight_sim import fixed_wing_kernels, frames, kernels, rigid_body
from flight_sim.vehicle import load_vehicle


@pytest.fixture(scope="module", params=["b747_cruise", "missile_m08"])
def plant(request):
    return load_vehicle(request.param)


def _at_rest(h_m=1000.0, euler=(0.0, 0.0, 0.0)):
    x = np.zeros(13)
    x[rigid_body.POS_NED] = (0.0, 0.0, -h_m)
    x[rigid_body.QUAT] = frames.quat_from_euler(*euler)
    return x


def test_rhs_at_rest_is_finite_and_only_gravity(plant):
    """Before the fix the 747's rhs was NaN here (0 · ∞ in the rate terms, 0/0 in the α̇
    solve)."""
    x = _at_rest()
    u = np.array([0.05, 0.02, -0.03, 0.0])
    xdot = plant.rhs(0.0, x, u, np.empty(13))
    assert np.all(np.isfinite(xdot))
    assert xdot[9] == pytest.approx(plant.g_mps2, rel=1e-12)  # ẇ = g, wings level
    assert xdot[10:13] == pytest.approx(np.zeros(3), abs=1e-12)  # no aerodynamic moment
    air = plant.air_data(x)
    assert (air.airspeed_mps, air.alpha_rad, air.beta_rad, air.qbar_pa) == (0.0, 0.0, 0.0, 0.0)


def test_interpreted_kernel_at_rest_is_finite():
    """The pure-Python twin (FLIGHT_SIM_JIT=0) divided by zero (ZeroDivisionError) before."""
    b747 = load_vehicle("b747_cruise")
    rhs_py = kernels.python_twin(fixed_wing_kernels.sd_plant_rhs)
    x = _at_rest()
    xdot = rhs_py(0.0, x, np.zeros(4), b747.kernel_params(), np.empty(13))
    assert np.all(np.isfinite(xdot))
    assert xdot[9] == pytest.approx(b747.g_mps2, rel=1e-12)


@pytest.mark.parametrize(
    "name, pitch_deg", [("b747_cruise", 0.0), ("b747_cruise", 30.0), ("missile_m08", 0.0)]
)
def test_released_from_rest_falls_with_g(name, pitch_deg):
    """0.3 s from rest (RK4, 10 ms): no NaN, v_d = g t and Δz = g t²/2 to 1e-3.  Over 0.3 s the
    speed reaches 2.9 m/s: drag and lift are below 1e-3 of the weight for both vehicles
    (747: q̄ S C ≈ ½ 0.30 · 2.9² · 511 · 5 ≈ 3 kN against 2.8 MN).  The missile's nozzle pressure
    thrust at zero throttle acts along body x, horizontal here."""
    plant = load_vehicle(name)
    x = _at_rest(euler=(0.0, math.radians(pitch_deg), 0.0))
    u = np.zeros(4)
    dt, n = 0.01, 30
    z0 = x[2]
    for k in range(n):
        plant.step(k * dt, x, u, dt)
        assert np.all(np.isfinite(x)), k
    t = n * dt
    g = plant.g_mps2
    v_ned = frames.dcm_ned_from_frd(x[rigid_body.QUAT]) @ x[rigid_body.VEL_FRD]
    assert v_ned[2] == pytest.approx(g * t, rel=1e-3)
    assert x[2] - z0 == pytest.approx(0.5 * g * t * t, rel=1e-3)


def test_alpha_dot_is_continuous_through_rest():
    """α̇ (and so ẋ) goes continuously to its V = 0 value.  Above 0.01 m/s the α̇ term acts as
    Etkin's added mass Z_ẇ, independent of V (|Z_ẇ|/m ≈ 6.6e-3 for the 747, so ~0.065 m/s² in a
    fall); below it (α̇ held finite) it fades ∝ V² to 0: at 1e-6 m/s the accelerations are within
    1e-8 m/s² of those at rest."""
    b747 = load_vehicle("b747_cruise")
    u = np.array([0.0, 0.0, 0.0, 0.0])
    rest = b747.rhs(0.0, _at_rest(), u, np.empty(13)).copy()
    for v, tol in ((1e-6, 1e-8), (1e-4, 1e-5), (1e-3, 1e-3), (0.1, 0.1)):
        x = _at_rest()
        x[7], x[9] = v, 0.5 * v
        xdot = b747.rhs(0.0, x, u, np.empty(13))
        assert np.all(np.isfinite(xdot))
        # Accelerations only (ẋ[0:3] is the velocity itself).
        assert np.max(np.abs(xdot[7:13] - rest[7:13])) < tol, (v, xdot - rest)


def test_validity_says_no_airflow(plant):
    status = plant.check_validity(_at_rest())
    assert not status.ok
    assert status.reasons[0].startswith("no airflow")
    assert any(r.startswith("Mach") for r in status.reasons)  # below the data's Mach range


def test_quadrotor_at_rest_is_unaffected():
    """The quadrotor hovers and rests as before: a grounded, unpowered state has ẋ = g down only
    and its outputs are finite."""
    quad = load_vehicle("x500")
    x = np.zeros(quad.N_STATES)
    x[3] = 1.0
    xdot = quad.rhs(0.0, x, np.zeros(len(quad.INPUT_NAMES)), np.empty(quad.N_STATES))
    assert np.all(np.isfinite(xdot))
    assert xdot[9] == pytest.approx(quad.g_mps2, rel=1e-9)
