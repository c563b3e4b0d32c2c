"""Rigid-body equations of motion (seed 001, "General equations of motion") against analytic
results.

The physics tests integrate the pure-Python reference kernels (``kernels.*_py``); one test checks
that the compiled kernels give the same numbers (1e-12 relative).

References: conservation of kinetic energy and of inertial angular momentum for a torque-free rigid
body, and the intermediate-axis theorem with the small-perturbation growth rate
λ = Ω sqrt((I2 − I1)(I3 − I2) / (I1 I3)) (Euler's equations linearized about a spin Ω about the
axis of intermediate inertia I2; e.g. Goldstein, "Classical Mechanics", §5.6); free fall z = g
t²/2; the seed's Γ1..Γ8 moment equations (with the r-row coefficient of qr re-derived as −Γ1, see
rigid_body docstring).
"""

import math

import numpy as np
import pytest

from flight_sim import frames, kernels, rigid_body
from flight_sim.constants import G0_MPS2
from flight_sim.integrate import RK4

RNG_SEED = 7


def _state(
    quat=(1.0, 0.0, 0.0, 0.0), vel=(0.0, 0.0, 0.0), omega=(0.0, 0.0, 0.0), pos=(0.0, 0.0, 0.0)
):
    x = np.zeros(rigid_body.N_STATES)
    x[rigid_body.POS_NED] = pos
    x[rigid_body.QUAT] = quat
    x[rigid_body.VEL_FRD] = vel
    x[rigid_body.OMEGA_FRD] = omega
    return x


def _params(mp, force=(0.0, 0.0, 0.0), moment=(0.0, 0.0, 0.0), g=0.0):
    return (
        np.array(force, dtype=float),
        np.array(moment, dtype=float),
        mp.mass_kg,
        mp.inertia_frd_kgm2,
        mp.inertia_inv,
        float(g),
    )


ASYMMETRIC = rigid_body.MassProperties(
    12.0, rigid_body.inertia_tensor(1.5, 2.5, 3.2, ixz=0.3, ixy=0.1, iyz=-0.05)
)


def test_torque_free_body_conserves_energy_and_inertial_angular_momentum():
    """100 s at dt = 1 ms (100 000 RK4 steps): |ΔT|/T and |ΔH|/|H| < 1e-9.

    Integrated with the simulator's kernel (compiled when numba is installed; it equals the
    pure-Python reference to 1e-12 per step, test_compiled_kernels_agree_with_reference): the same
    check, ~14 s faster than stepping the interpreted reference 100 000 times.
    """
    mp = ASYMMETRIC
    x = _state(
        quat=frames.quat_from_euler(0.2, -0.4, 1.0), vel=(3.0, -1.0, 0.5), omega=(0.9, -0.6, 1.3)
    )
    e0 = rigid_body.kinetic_energy(x, mp)
    h0 = rigid_body.angular_momentum_ned(x, mp)
    work = kernels.rk4_work(13)
    params = _params(mp)
    dt = 1e-3
    u = np.zeros(0)
    t = 0.0
    worst_e = worst_h = 0.0
    for _ in range(100):  # check every second of the 100 s
        kernels.rk4_constant_force_run(t, x, u, params, dt, 1000, work)
        t += 1.0
        worst_e = max(worst_e, abs(rigid_body.kinetic_energy(x, mp) - e0) / e0)
        worst_h = max(
            worst_h,
            float(
                np.linalg.norm(rigid_body.angular_momentum_ned(x, mp) - h0) / np.linalg.norm(h0)
            ),
        )
    assert worst_e < 1e-9
    assert worst_h < 1e-9
    # The body really tumbled: its body-axis rates changed by O(1), not a trivial steady spin.
    assert np.linalg.norm(x[rigid_body.OMEGA_FRD] - (0.9, -0.6, 1.3)) > 0.1


def test_intermediate_axis_is_unstable_and_extreme_axes_are_stable():
    """Spin Ω = 2 rad/s about each principal axis of diag(1, 2, 3) with a 1e-6 rad/s perturbation.

    Intermediate axis: the perturbation grows as exp(λ t), λ = Ω sqrt((2−1)(3−2)/(1·3)) = 1.1547
    1/s (fitted between 4 s and 8 s, 2 % tolerance), then the body flips (ω_y changes sign).
    Minimum and maximum axes: the perturbation stays below 1e-5 over the same 20 s.
    """
    mp = rigid_body.MassProperties(1.0, rigid_body.inertia_tensor(1.0, 2.0, 3.0))
    spin = 2.0
    eps = 1e-6
    dt = 2e-3
    params = _params(mp)
    u = np.zeros(0)

    def run(axis, seconds_list):
        omega = np.full(3, eps)
        omega[axis] = spin
        x = _state(omega=omega)
        work = kernels.rk4_work(13)
        out, t = [], 0.0
        for t_target in seconds_list:
            n = int(round((t_target - t) / dt))
            kernels.rk4_constant_force_run(
                t, x, u, params, dt, n, work
            )  # compiled kernel (see above)
            t = t_target
            out.append(x[rigid_body.OMEGA_FRD].copy())
        return out

    w4, w8, w20 = run(1, [4.0, 8.0, 20.0])
    perp = [math.hypot(w[0], w[2]) for w in (w4, w8)]
    lam = math.log(perp[1] / perp[0]) / 4.0
    assert lam == pytest.approx(spin * math.sqrt(1.0 / 3.0), rel=0.02)
    flipped = run(1, [k * 0.5 for k in range(1, 41)])
    assert min(w[1] for w in flipped) < -0.9 * spin
    for axis in (0, 2):
        for w in run(axis, [5.0, 10.0, 15.0, 20.0]):
            others = [w[i] for i in range(3) if i != axis]
            assert max(abs(v) for v in others) < 1e-5
            assert w[axis] == pytest.approx(spin, rel=1e-9)


def test_vacuum_drop_matches_closed_form():
    """No force but gravity: z = z0 + g t²/2, x = v0 t, whatever the (fixed) attitude; RK4
    integrates the quadratic exactly (tolerance 1e-9 m after 10 s)."""
    mp = rigid_body.MassProperties(5.0, rigid_body.inertia_tensor(1.0, 1.0, 1.0))
    quat = frames.quat_from_euler(0.5, 0.3, -1.2)
    v0_ned = np.array([20.0, -3.0, 0.0])
    x = _state(quat=quat, vel=frames.dcm_frd_from_ned(quat) @ v0_ned, pos=(0.0, 0.0, -1000.0))
    work = kernels.rk4_work(13)
    kernels.rk4_constant_force_run_py(
        0.0, x, np.zeros(0), _params(mp, g=G0_MPS2), 0.01, 1000, work
    )
    t = 10.0
    assert np.allclose(
        x[rigid_body.POS_NED], [20.0 * t, -3.0 * t, -1000.0 + 0.5 * G0_MPS2 * t * t], atol=1e-9
    )
    v_ned = frames.dcm_ned_from_frd(x[rigid_body.QUAT]) @ x[rigid_body.VEL_FRD]
    assert np.allclose(v_ned, [20.0, -3.0, G0_MPS2 * t], atol=1e-10)
    assert np.allclose(x[rigid_body.QUAT], quat, atol=1e-14)


def test_constant_thrust_along_body_x_closed_form():
    """F = m a along x_frd, no gravity, no rotation: u = a t, x = a t²/2 (exact for RK4)."""
    mp = rigid_body.MassProperties(2.0, rigid_body.inertia_tensor(1.0, 2.0, 3.0))
    x = _state()
    kernels.rk4_constant_force_run_py(
        0.0, x, np.zeros(0), _params(mp, force=(6.0, 0.0, 0.0)), 0.05, 100, kernels.rk4_work(13)
    )
    assert x[7] == pytest.approx(3.0 * 5.0, rel=1e-14)
    assert x[0] == pytest.approx(0.5 * 3.0 * 25.0, rel=1e-13)


def test_gamma_form_equals_matrix_form():
    """Seed 001's Γ1..Γ8 moment equations = J⁻¹ (M − ω × J ω) for a body with only I_xz."""
    rng = np.random.default_rng(RNG_SEED)
    ix, iy, iz, ixz = 0.247e8, 0.449e8, 0.673e8, -0.212e7  # 747 magnitudes (Etkin), FRD products
    mp = rigid_body.MassProperties(2.8e5, rigid_body.inertia_tensor(ix, iy, iz, ixz=ixz))
    g1, g2, g3, g4, g5, g6, g7, g8 = rigid_body.gamma_coefficients(ix, iy, iz, ixz)
    for _ in range(20):
        p, q, r = rng.normal(0.0, 0.5, 3)
        l_m, m_m, n_m = rng.normal(0.0, 1e6, 3)
        x = _state(omega=(p, q, r))
        xd = rigid_body.derivatives_reference(x, (0.0, 0.0, 0.0), (l_m, m_m, n_m), mp, 0.0)
        expected = (
            g1 * p * q - g2 * q * r + g3 * l_m + g4 * n_m,
            g5 * p * r - g6 * (p * p - r * r) + m_m / iy,
            g7 * p * q - g1 * q * r + g4 * l_m + g8 * n_m,
        )
        assert np.allclose(xd[rigid_body.OMEGA_FRD], expected, rtol=1e-12, atol=1e-18)


def test_translational_and_kinematic_equations():
    """ṗ = R_B^E v, v̇ = F/m + R_E^B g − ω × v, d(quat)/dt = ½ quat ⊗ [0, ω] at a random state
    (matrix forms)."""
    rng = np.random.default_rng(RNG_SEED + 1)
    mp = ASYMMETRIC
    quat = frames.quat_from_euler(*rng.uniform(-1.0, 1.0, 3))
    v = rng.normal(0.0, 20.0, 3)
    w = rng.normal(0.0, 1.0, 3)
    f = rng.normal(0.0, 50.0, 3)
    xd = rigid_body.derivatives_reference(
        _state(quat=quat, vel=v, omega=w), f, (0.0, 0.0, 0.0), mp, G0_MPS2
    )
    assert np.allclose(xd[rigid_body.POS_NED], frames.dcm_ned_from_frd(quat) @ v, rtol=1e-13)
    g_frd = frames.dcm_frd_from_ned(quat) @ [0.0, 0.0, G0_MPS2]
    assert np.allclose(xd[rigid_body.VEL_FRD], f / mp.mass_kg + g_frd - np.cross(w, v), rtol=1e-13)
    assert np.allclose(rigid_body.gravity_frd(quat, G0_MPS2), g_frd, rtol=1e-14)
    assert np.allclose(
        xd[rigid_body.QUAT],
        0.5 * frames.quat_multiply(quat, np.concatenate([[0.0], w])),
        atol=1e-15,
    )


def test_compiled_kernels_agree_with_reference():
    if not kernels.HAVE_NUMBA:
        pytest.skip("numba not installed (or FLIGHT_SIM_JIT=0): only the reference kernels exist")
    rng = np.random.default_rng(RNG_SEED + 2)
    mp = ASYMMETRIC
    params = _params(mp, force=(10.0, -2.0, 30.0), moment=(0.5, -0.2, 0.1), g=G0_MPS2)
    x0 = _state(
        quat=frames.quat_from_euler(0.3, 0.2, -0.7), vel=(40.0, 2.0, -1.0), omega=(0.3, -0.2, 0.5)
    )
    out_ref, out_jit = np.empty(13), np.empty(13)
    for _ in range(10):
        x = x0 + np.concatenate([rng.normal(0, 1, 3), np.zeros(4), rng.normal(0, 1, 6)])
        kernels.rigid_body_derivatives_py(x, *params[:2], *params[2:], out_ref)
        kernels.rigid_body_derivatives(x, *params[:2], *params[2:], out_jit)
        assert np.allclose(out_jit, out_ref, rtol=1e-12, atol=1e-12)
    xa, xb = x0.copy(), x0.copy()
    u = np.zeros(0)
    kernels.rk4_constant_force_run_py(0.0, xa, u, params, 0.01, 500, kernels.rk4_work(13))
    kernels.rk4_constant_force_run(0.0, xb, u, params, 0.01, 500, kernels.rk4_work(13))
    assert np.allclose(xb, xa, rtol=1e-12, atol=1e-12)
    assert np.allclose(
        rigid_body.derivatives(x0, params[0], params[1], mp, G0_MPS2),
        rigid_body.derivatives_reference(x0, params[0], params[1], mp, G0_MPS2),
        rtol=1e-12,
    )


def test_constant_force_plant_step_matches_generic_rk4():
    from flight_sim.plant import ConstantForcePlant

    plant = ConstantForcePlant(
        ASYMMETRIC, force_frd=(5.0, 0.0, -50.0), moment_frd=(0.1, 0.2, -0.3)
    )
    x0 = _state(
        quat=frames.quat_from_euler(0.1, 0.2, 0.3), vel=(30.0, 0.0, 1.0), omega=(0.1, 0.0, -0.2)
    )
    xa, xb = x0.copy(), x0.copy()
    stepper = RK4(plant.rhs, 13, plant.post_step)
    for k in range(200):
        stepper.step(k * 0.01, xa, np.zeros(0), 0.01)
        plant.step(k * 0.01, xb, np.zeros(0), 0.01)
    assert np.allclose(xa, xb, rtol=1e-12, atol=1e-12)
    xc = x0.copy()
    plant.run(0.0, xc, np.zeros(0), 0.01, 200)
    assert np.allclose(xc, xb, rtol=1e-12, atol=1e-12)
    with pytest.raises(ValueError, match="force_frd"):
        ConstantForcePlant(ASYMMETRIC, force_frd=(1.0, 2.0))


def test_mass_properties_validation():
    with pytest.raises(ValueError, match="mass_kg"):
        rigid_body.MassProperties(0.0, np.eye(3))
    with pytest.raises(ValueError, match="symmetric"):
        rigid_body.MassProperties(1.0, [[1.0, 0.1, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    with pytest.raises(ValueError, match="positive definite"):
        rigid_body.MassProperties(1.0, np.diag([1.0, -1.0, 1.0]))
    with pytest.raises(ValueError, match="triangle"):
        rigid_body.MassProperties(1.0, np.diag([1.0, 1.0, 3.0]))
    mp = rigid_body.MassProperties(1.0, rigid_body.inertia_tensor(1.0, 2.0, 2.5, ixz=0.2))
    assert np.allclose(mp.inertia_inv @ mp.inertia_frd_kgm2, np.eye(3), atol=1e-15)
    assert mp.inertia_frd_kgm2[0, 2] == -0.2  # J_xz entry is −I_xz


def test_state_views_and_euler_layout_round_trip():
    x = _state(
        quat=frames.quat_from_euler(0.1, -0.2, 0.3),
        vel=(1.0, 2.0, 3.0),
        omega=(0.4, 0.5, 0.6),
        pos=(7.0, 8.0, -9.0),
    )
    s = rigid_body.RigidBodyState.from_array(x)
    assert np.array_equal(s.to_array(), x)
    assert np.allclose(s.euler_rad, (0.1, -0.2, 0.3), atol=1e-14)
    xe = rigid_body.euler_state_from_state(x)
    assert len(xe) == len(rigid_body.EULER_STATE_NAMES) == 12
    assert np.allclose(rigid_body.state_from_euler_state(xe), x, atol=1e-15)
    with pytest.raises(ValueError, match="unit quaternion"):
        rigid_body.RigidBodyState(
            np.zeros(3), np.array([2.0, 0.0, 0.0, 0.0]), np.zeros(3), np.zeros(3)
        )
    with pytest.raises(ValueError, match="at least 13"):
        rigid_body.RigidBodyState.from_array(np.zeros(5))
    assert len(rigid_body.STATE_NAMES) == len(rigid_body.STATE_UNITS) == rigid_body.N_STATES
