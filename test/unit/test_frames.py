"""Frames, rotations, wind axes and the ROS (REP-103) conversions.

References: seed 001 ("Orientation": R1, R2, R3 and the closed form of R_E^B = R1(φ) R2(θ) R3(ψ);
"Wind": the 60 m/s north + 8 m/s east example; "Wind Angles"), seed 000 (α, β with the u = 0
branch), REP-103 (ENU world, FLU body).  Tolerances are round-off (1e-12) unless stated.
"""

import math

import numpy as np
import pytest

from flight_sim import frames, rigid_body
from flight_sim.kernels import rigid_body_derivatives_py

RNG_SEED = 20260612


def _random_euler(rng, n, max_theta=math.radians(85.0)):
    phi = rng.uniform(-math.pi, math.pi, n)
    theta = rng.uniform(-max_theta, max_theta, n)
    psi = rng.uniform(-math.pi, math.pi, n)
    return zip(phi, theta, psi, strict=True)


def _seed_r_e_b(phi, theta, psi):
    """Seed 001's printed closed form of R_E^B."""
    cf, sf, ct, st, cp, sp = (
        math.cos(phi),
        math.sin(phi),
        math.cos(theta),
        math.sin(theta),
        math.cos(psi),
        math.sin(psi),
    )
    return np.array(
        [
            [ct * cp, ct * sp, -st],
            [sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct],
            [cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct],
        ]
    )


def test_elementary_rotations_match_seed():
    a = 0.7
    c, s = math.cos(a), math.sin(a)
    assert np.allclose(frames.rot1(a), [[1, 0, 0], [0, c, s], [0, -s, c]], atol=0, rtol=0)
    assert np.allclose(frames.rot2(a), [[c, 0, -s], [0, 1, 0], [s, 0, c]], atol=0, rtol=0)
    assert np.allclose(frames.rot3(a), [[c, s, 0], [-s, c, 0], [0, 0, 1]], atol=0, rtol=0)


def test_dcm_orthonormal_det_one_transpose_and_seed_closed_form():
    rng = np.random.default_rng(RNG_SEED)
    for phi, theta, psi in _random_euler(rng, 50, max_theta=math.pi / 2):
        r_eb = frames.dcm_frd_from_ned_euler(phi, theta, psi)
        assert np.allclose(r_eb, _seed_r_e_b(phi, theta, psi), atol=1e-15)
        assert np.allclose(r_eb @ r_eb.T, np.eye(3), atol=1e-14)
        assert np.linalg.det(r_eb) == pytest.approx(1.0, abs=1e-14)
        quat = frames.quat_from_euler(phi, theta, psi)
        assert np.allclose(frames.dcm_frd_from_ned(quat), r_eb, atol=1e-14)
        # R_B^E = (R_E^B)^T = (R_E^B)^-1
        r_be = frames.dcm_ned_from_frd(quat)
        assert np.array_equal(r_be, frames.dcm_frd_from_ned(quat).T)
        assert np.allclose(r_be, r_eb.T, atol=1e-14)
        assert np.allclose(r_be @ r_eb, np.eye(3), atol=1e-14)
        assert np.allclose(
            frames.quat_rotate(quat, [1.0, 2.0, 3.0]), r_be @ [1.0, 2.0, 3.0], atol=1e-14
        )


def test_seed_wind_example_ground_velocity():
    """Seed 001: nose north, 60 m/s north relative to the air, wind blowing east at 8 m/s -> [60,
    8, 0]."""
    q_north = frames.quat_from_euler(0.0, 0.0, 0.0)
    wind_ned = np.array([0.0, 8.0, 0.0])
    v_air_frd = np.array([60.0, 0.0, 0.0])
    v_e = frames.ground_velocity_ned(v_air_frd, wind_ned, q_north)
    assert np.allclose(v_e, [60.0, 8.0, 0.0], atol=1e-14)
    # Inverse: the state's earth-relative velocity and the wind give back the air-relative one.
    v_frd_earth = frames.dcm_frd_from_ned(q_north) @ v_e
    assert np.allclose(
        frames.air_velocity_frd(v_frd_earth, wind_ned, q_north), v_air_frd, atol=1e-14
    )
    va, alpha, beta = frames.wind_angles(v_air_frd)
    assert (va, alpha, beta) == (60.0, 0.0, 0.0)


def test_wind_with_attitude_round_trip():
    rng = np.random.default_rng(RNG_SEED + 1)
    for phi, theta, psi in _random_euler(rng, 20):
        quat = frames.quat_from_euler(phi, theta, psi)
        v_air = rng.normal(0.0, 30.0, 3)
        wind = rng.normal(0.0, 10.0, 3)
        v_e_ned = frames.ground_velocity_ned(v_air, wind, quat)
        v_e_frd = frames.dcm_frd_from_ned(quat) @ v_e_ned
        assert np.allclose(frames.air_velocity_frd(v_e_frd, wind, quat), v_air, atol=1e-12)


def test_wind_angles_definitions_and_u_zero_branch():
    # α = arctan(w/u), β = arcsin(v/V_a) for u > 0 (seed 000).
    u, v, w = 50.0, 3.0, 4.0
    va, alpha, beta = frames.wind_angles([u, v, w])
    assert va == pytest.approx(math.sqrt(u * u + v * v + w * w), rel=1e-15)
    assert alpha == pytest.approx(math.atan(w / u), rel=1e-15)
    assert beta == pytest.approx(math.asin(v / va), rel=1e-15)
    # u = 0 branch: α = sign(w) π/2 (seed 000).
    assert frames.wind_angles([0.0, 0.0, 5.0])[1] == pytest.approx(math.pi / 2, rel=1e-15)
    assert frames.wind_angles([0.0, 0.0, -5.0])[1] == pytest.approx(-math.pi / 2, rel=1e-15)
    assert frames.wind_angles([0.0, 0.0, 0.0]) == (0.0, 0.0, 0.0)
    # Positive β: air from the right (v > 0); positive α: air from below (w > 0).
    assert (
        frames.wind_angles([10.0, 1.0, 0.0])[2] > 0.0
        and frames.wind_angles([10.0, 0.0, 1.0])[1] > 0.0
    )


def test_wind_angles_reconstruct_velocity_including_tail_slide():
    rng = np.random.default_rng(RNG_SEED + 2)
    for v_air in rng.normal(0.0, 40.0, (50, 3)):
        va, alpha, beta = frames.wind_angles(v_air)
        assert np.allclose(
            frames.air_velocity_from_wind_angles(va, alpha, beta), v_air, atol=1e-12
        )
        assert np.allclose(
            frames.dcm_wind_from_frd(alpha, beta) @ v_air, [va, 0.0, 0.0], atol=1e-12
        )
        r = frames.dcm_wind_from_frd(alpha, beta)
        assert np.allclose(r @ r.T, np.eye(3), atol=1e-14)
    stab = frames.dcm_stab_from_frd(0.1) @ np.array([math.cos(0.1), 0.0, math.sin(0.1)])
    assert np.allclose(stab, [1.0, 0.0, 0.0], atol=1e-15)


def test_ned_enu_frd_flu_vector_round_trips():
    rng = np.random.default_rng(RNG_SEED + 3)
    for v in rng.normal(0.0, 100.0, (20, 3)):
        assert np.array_equal(frames.ned_from_enu(frames.enu_from_ned(v)), v)
        assert np.array_equal(frames.frd_from_flu(frames.flu_from_frd(v)), v)
        assert np.array_equal(frames.ned_rates_from_enu(frames.enu_rates_from_ned(v)), v)
        assert np.array_equal(frames.frd_rates_from_flu(frames.flu_rates_from_frd(v)), v)
    # REP-103 meaning: north is ENU +y, down is ENU -z; body right is FLU -y, body down FLU -z.
    assert np.array_equal(frames.enu_from_ned([1.0, 0.0, 0.0]), [0.0, 1.0, 0.0])
    assert np.array_equal(frames.enu_from_ned([0.0, 0.0, 1.0]), [0.0, 0.0, -1.0])
    assert np.array_equal(frames.flu_from_frd([0.0, 1.0, 0.0]), [0.0, -1.0, 0.0])


def test_ros_quaternion_meaning_and_round_trip():
    p = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    s = np.diag([1.0, -1.0, -1.0])
    # Level, nose north -> ROS yaw +90° about ENU z; nose east -> ROS identity.
    h = math.sqrt(0.5)
    assert np.allclose(
        frames.quat_enu_flu_from_ned_frd([1.0, 0.0, 0.0, 0.0]), [h, 0.0, 0.0, h], atol=1e-15
    )
    q_east = frames.quat_from_euler(0.0, 0.0, math.pi / 2)
    assert np.allclose(frames.quat_enu_flu_from_ned_frd(q_east), [1.0, 0.0, 0.0, 0.0], atol=1e-15)
    rng = np.random.default_rng(RNG_SEED + 4)
    for phi, theta, psi in _random_euler(rng, 30, max_theta=math.pi / 2):
        quat = frames.quat_from_euler(phi, theta, psi)
        q_ros = frames.quat_enu_flu_from_ned_frd(quat)
        # R(q_enu_flu) = P R_ned_frd S: the body axes land on the same physical directions.
        assert np.allclose(
            frames.dcm_ned_from_frd(q_ros), p @ frames.dcm_ned_from_frd(quat) @ s, atol=1e-14
        )
        back = frames.quat_ned_frd_from_enu_flu(q_ros)
        assert np.allclose(back, quat if quat[0] >= 0 else -quat, atol=1e-14)
        xyzw = frames.quat_xyzw_from_wxyz(q_ros)
        assert np.array_equal(xyzw, [q_ros[1], q_ros[2], q_ros[3], q_ros[0]])
        assert np.array_equal(frames.quat_wxyz_from_xyzw(xyzw), q_ros)
    # Nose up 10°, heading north: the FLU forward axis points north and up in ENU.
    q_up = frames.quat_enu_flu_from_ned_frd(frames.quat_from_euler(0.0, math.radians(10.0), 0.0))
    fwd = frames.dcm_ned_from_frd(q_up) @ [1.0, 0.0, 0.0]
    assert np.allclose(
        fwd, [0.0, math.cos(math.radians(10.0)), math.sin(math.radians(10.0))], atol=1e-15
    )


def test_quaternion_euler_round_trip_away_from_singularity():
    rng = np.random.default_rng(RNG_SEED + 5)
    for phi, theta, psi in _random_euler(rng, 200):
        quat = frames.quat_from_euler(phi, theta, psi)
        assert float(quat @ quat) == pytest.approx(1.0, abs=1e-15)
        assert np.allclose(frames.euler_from_quat(quat), (phi, theta, psi), atol=1e-12)
        assert np.allclose(
            frames.quat_from_dcm(frames.dcm_ned_from_frd(quat)),
            quat if quat[0] >= 0 else -quat,
            atol=1e-14,
        )


def test_quat_from_dcm_half_turns():
    for quat in (
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.0, math.sqrt(0.5), math.sqrt(0.5), 0.0],
    ):
        quat = np.array(quat)
        got = frames.quat_from_dcm(frames.dcm_ned_from_frd(quat))
        assert np.allclose(got, quat, atol=1e-15) or np.allclose(got, -quat, atol=1e-15)
    with pytest.raises(ValueError):
        frames.quat_from_dcm(np.diag([1.0, 1.0, -1.0]))


def test_full_loop_quaternion_integration_and_euler_outputs():
    """Pitch loop at q = 0.5 rad/s from level flight heading north, integrated as a quaternion (RK4
    of the reference derivative, dt = 10 ms, 4π/q s = two loops).  Closed form: q(t) = [cos(qt/2),
    0, sin(qt/2), 0].  Euler outputs: θ climbs to +90°, then φ = ψ = 180° and θ = 180° − qt while
    inverted; the quaternion → Euler → quaternion round trip holds all the way round."""
    mp = rigid_body.MassProperties(1.0, rigid_body.inertia_tensor(2.0, 2.0, 2.0))
    rate = 0.5
    x = np.zeros(13)
    x[3] = 1.0
    x[11] = rate
    zeros = np.zeros(3)

    def rhs(t, xx, u, out):
        return rigid_body_derivatives_py(
            xx, zeros, zeros, 1.0, mp.inertia_frd_kgm2, mp.inertia_inv, 0.0, out
        )

    from flight_sim.integrate import RK4

    stepper = RK4(rhs, 13, rigid_body.normalize_quaternion)
    dt = 0.01
    n = int(round(2 * 2 * math.pi / rate / dt))
    u = np.zeros(0)
    saw_vertical = saw_inverted = False
    for k in range(1, n + 1):
        stepper.step((k - 1) * dt, x, u, dt)
        ang = rate * k * dt
        exact = np.array([math.cos(ang / 2), 0.0, math.sin(ang / 2), 0.0])
        assert np.allclose(x[3:7], exact, atol=1e-9)
        phi, theta, psi = frames.euler_from_quat(x[3:7])
        back = frames.quat_from_euler(phi, theta, psi)
        assert np.allclose(back, x[3:7], atol=1e-7) or np.allclose(back, -x[3:7], atol=1e-7)
        wrapped = math.remainder(ang, 2 * math.pi)
        if abs(wrapped) < math.pi / 2 - 1e-3:
            assert (
                theta == pytest.approx(wrapped, abs=1e-8) and abs(phi) < 1e-8 and abs(psi) < 1e-8
            )
        elif abs(abs(wrapped) - math.pi / 2) < 2e-3:
            saw_vertical = True
            assert abs(theta) == pytest.approx(math.pi / 2, abs=3e-3)
        else:
            saw_inverted = True
            assert abs(phi) == pytest.approx(math.pi, abs=1e-8) and abs(psi) == pytest.approx(
                math.pi, abs=1e-8
            )
            assert theta == pytest.approx(math.copysign(math.pi, wrapped) - wrapped, abs=1e-8)
    assert saw_vertical and saw_inverted


def test_euler_rates_matrix_matches_quaternion_kinematics():
    """T(φ, θ) (seed 001): [φ̇, θ̇, ψ̇] = T [p, q, r], checked by central differences of the Euler
    angles of the exactly rotated quaternion quat ⊗ exp(ω h / 2).  Tolerance 1e-6 rad/s (h = 1e-5
    s)."""
    rng = np.random.default_rng(RNG_SEED + 6)
    h = 1e-5
    for phi, theta, psi in _random_euler(rng, 20, max_theta=math.radians(80.0)):
        quat = frames.quat_from_euler(phi, theta, psi)
        omega = rng.normal(0.0, 0.5, 3)
        wn = float(np.linalg.norm(omega))

        def rotated(dt, quat=quat, omega=omega, wn=wn):
            half = 0.5 * wn * dt
            dq = np.concatenate([[math.cos(half)], math.sin(half) * omega / wn])
            return frames.quat_multiply(quat, dq)

        e_plus = np.array(frames.euler_from_quat(rotated(h)))
        e_minus = np.array(frames.euler_from_quat(rotated(-h)))
        rates = (e_plus - e_minus) / (2 * h)
        assert np.allclose(frames.euler_rates_matrix(phi, theta) @ omega, rates, atol=1e-6)


@pytest.mark.parametrize("theta", [math.pi / 2, -math.pi / 2])
def test_euler_at_the_singularity_keeps_the_attitude(theta):
    """At θ = ±90° only ψ ∓ φ is defined: φ is reported as 0, ψ carries ψ − φ (θ = +90°) or ψ + φ
    (θ = −90°), and the Euler angles still rebuild the same attitude."""
    phi, psi = 0.3, 1.0
    quat = frames.quat_from_euler(phi, theta, psi)
    e = frames.euler_from_quat(quat)
    expected_psi = psi - phi if theta > 0 else psi + phi
    assert e == pytest.approx((0.0, theta, expected_psi), abs=1e-12)
    assert np.allclose(
        frames.dcm_frd_from_ned(frames.quat_from_euler(*e)),
        frames.dcm_frd_from_ned(quat),
        atol=1e-12,
    )
