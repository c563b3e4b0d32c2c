"""The round-Earth rigid body (flight_sim.round_earth) against invariants and independent forms.

References: the rotating-frame equations are checked against the same motion integrated in the
inertial frame (ω_E = 0, where ECEF is ECI) and rotated by R3(ω_E t) (the J2 field is symmetric
about z, so both see the same field); the Jacobi integral ½|v|² + U(r) − ½ ω_E² (x² + y²) of
motion in a uniformly rotating frame under a time-independent potential (Goldstein, "Classical
Mechanics", 3rd ed., §3.12), with the J2 potential (Vallado, 4th ed., ch. 8); the torque-free
invariants ½ ωᵀJω and |Jω| (Stevens, Lewis & Johnson, 3rd ed., ch. 1) with ω the inertial
body rate. Tolerances: RK4 at dt = 0.01 s has a local error of order (dt/T)⁵ of the orbital
period T ≈ 5000 s and of the tumbling period ≈ 5 s; the bounds below leave a factor ≥ 10 over
what was measured (in the comments).
"""

import math

import numpy as np
import pytest

from flight_sim import earth, frames, gravity, rigid_body, round_earth
from flight_sim.constants import P0_SL_PA, R_AIR_JPKGK, T0_SL_K

DT = 0.01
BRICK = rigid_body.MassProperties(2.268, np.diag([0.00256, 0.00842, 0.00975]))


def j2_potential(r):
    rn = float(np.linalg.norm(r))
    s = r[2] / rn
    return (
        -earth.WGS84_GM_M3PS2
        / rn
        * (1.0 - earth.WGS84_J2_ND * (earth.WGS84_A_M / rn) ** 2 * 0.5 * (3.0 * s * s - 1.0))
    )


def fly(body, x, seconds):
    u = np.zeros(0)
    for i in range(round(seconds / DT)):
        body.step(i * DT, x, u, DT)
    return x


def vacuum(omega_radps, mass=BRICK):
    # No air: the loads model is NoLoads and the atmosphere is never needed for a force.
    return round_earth.RoundEarthBody(mass, omega_radps=omega_radps)


def test_rotating_frame_equals_the_inertial_integration_rotated():
    w = earth.WGS84_OMEGA_RADPS
    x_rot = round_earth.state_from_geodetic(
        math.radians(35.0),
        math.radians(-100.0),
        3_000.0,
        v_ned_mps=(120.0, -40.0, -30.0),
        euler_rad=(0.3, -0.2, 1.0),
        omega_frd_radps=(0.5, -1.0, 2.0),
    )
    # The same state seen from the inertial frame that coincides with ECEF at t = 0.
    x_in = x_rot.copy()
    x_in[round_earth.VEL_ECEF] = round_earth.inertial_velocity_ecef_mps(x_rot, w)
    fly(vacuum(w), x_rot, 20.0)
    fly(vacuum(0.0), x_in, 20.0)
    c = earth.dcm_ecef_from_eci(20.0, w)
    r_in = x_in[round_earth.POS_ECEF]
    # Measured 1.3e-8 m (round-off of 6.4e6 m over 2000 steps), 2.8e-12 m/s, 1.8e-13, 0.
    np.testing.assert_allclose(x_rot[round_earth.POS_ECEF], c @ r_in, rtol=0.0, atol=1e-6)
    v_expected = c @ (x_in[round_earth.VEL_ECEF] - np.cross([0.0, 0.0, w], r_in))
    np.testing.assert_allclose(x_rot[round_earth.VEL_ECEF], v_expected, rtol=0.0, atol=1e-10)
    # Attitude: C_ecef_frd = C_ecef_eci C_eci_frd; inertial rates identical.
    c_rot = frames.dcm_ned_from_frd(x_rot[round_earth.QUAT_ECEF])
    c_in = frames.dcm_ned_from_frd(x_in[round_earth.QUAT_ECEF])
    np.testing.assert_allclose(c_rot, c @ c_in, rtol=0.0, atol=1e-11)
    np.testing.assert_allclose(
        x_rot[round_earth.OMEGA_FRD], x_in[round_earth.OMEGA_FRD], rtol=0.0, atol=1e-12
    )


def test_jacobi_integral_and_torque_free_invariants():
    w = earth.WGS84_OMEGA_RADPS
    x = round_earth.state_from_geodetic(
        math.radians(-20.0),
        2.0,
        50_000.0,
        v_ned_mps=(800.0, 1500.0, -200.0),
        omega_frd_radps=(1.0, -0.5, 0.3),
    )
    body = vacuum(w)

    def jacobi(s):
        r, v = s[round_earth.POS_ECEF], s[round_earth.VEL_ECEF]
        return 0.5 * float(v @ v) + j2_potential(r) - 0.5 * w * w * (r[0] ** 2 + r[1] ** 2)

    def rotation_invariants(s):
        om = s[round_earth.OMEGA_FRD]
        h = BRICK.inertia_frd_kgm2 @ om
        return 0.5 * float(om @ h), float(np.linalg.norm(h))

    e0, (t0, h0) = jacobi(x), rotation_invariants(x)
    fly(body, x, 30.0)
    # Measured: 4e-15 relative (Jacobi), 4e-12 and 3e-12 (energy, |Jω|).
    assert jacobi(x) == pytest.approx(e0, rel=1e-13)
    t1, h1 = rotation_invariants(x)
    assert t1 == pytest.approx(t0, rel=1e-10)
    assert h1 == pytest.approx(h0, rel=1e-10)


def test_at_rest_on_the_ellipsoid_it_feels_normal_gravity():
    lat, lon = math.radians(50.0), math.radians(8.0)
    body = round_earth.RoundEarthBody(BRICK)
    x = round_earth.state_from_geodetic(lat, lon, 0.0)
    xdot = body.rhs(0.0, x, np.zeros(0), np.empty(round_earth.N_STATES))
    a_ned = earth.dcm_ned_from_ecef(lat, lon) @ xdot[round_earth.VEL_ECEF]
    # Same tolerance and reason as test_gravity (the J2 field against the full normal field).
    assert a_ned[2] == pytest.approx(gravity.normal_gravity_mps2(lat), abs=2e-4)
    assert math.hypot(a_ned[0], a_ned[1]) < 2e-4
    # At rest relative to the Earth the body turns with it: the attitude rate relative to ECEF
    # is zero when the inertial body rate is the Earth's rate.
    w_e_frd = frames.dcm_frd_from_ned(x[round_earth.QUAT_ECEF]) @ [0, 0, earth.WGS84_OMEGA_RADPS]
    x[round_earth.OMEGA_FRD] = w_e_frd
    xdot = body.rhs(0.0, x, np.zeros(0), np.empty(round_earth.N_STATES))
    # Round-off and the norm-restoring term (|q|² − 1 ~ 1e-16) only; without the Earth's rate
    # subtracted the rate would be ½ ω_E = 3.6e-5 1/s.
    np.testing.assert_allclose(xdot[round_earth.QUAT_ECEF], 0.0, atol=1e-14)


def test_initial_state_and_outputs_round_trip():
    args = dict(
        v_ned_mps=(10.0, -20.0, 3.0),
        euler_rad=(0.4, -0.3, 2.5),
        omega_frd_radps=(0.1, 0.2, -0.3),
    )
    for ellipsoid in (earth.WGS84, earth.sphere()):
        x = round_earth.state_from_geodetic(0.9, -2.2, 1234.0, ellipsoid=ellipsoid, **args)
        out = round_earth.outputs(x, ellipsoid)
        assert (out.lat_rad, out.lon_rad) == pytest.approx((0.9, -2.2), abs=1e-14)
        assert out.h_m == pytest.approx(1234.0, abs=1e-8)
        np.testing.assert_allclose(out.v_ned_mps, args["v_ned_mps"], atol=1e-12)
        np.testing.assert_allclose(out.euler_rad, args["euler_rad"], atol=1e-12)
        np.testing.assert_allclose(out.omega_frd_radps, args["omega_frd_radps"], atol=0.0)
        assert len(round_earth.STATE_NAMES) == len(round_earth.STATE_UNITS) == x.size


def test_drag_opposes_the_air_relative_velocity_and_wind_counts():
    sphere = round_earth.DragAndDamping(cd_nd=0.5, area_m2=0.1)
    body = round_earth.RoundEarthBody(
        BRICK, sphere, wind_ned_mps=lambda h: np.array([0.0, 5.0, 0.0])
    )
    x = round_earth.state_from_geodetic(0.0, 0.0, 0.0, v_ned_mps=(0.0, 5.0, 0.0))
    air = body.air_data(x)
    # Moving with the wind: no airspeed, no drag (the NED east axis is ECEF y at 0°, 0°).
    np.testing.assert_allclose(air.v_air_frd_mps, 0.0, atol=1e-12)
    force, _ = sphere.forces_moments_frd(air)
    np.testing.assert_allclose(force, 0.0, atol=1e-12)
    x = round_earth.state_from_geodetic(0.0, 0.0, 0.0, v_ned_mps=(30.0, 5.0, 0.0))
    force, _ = sphere.forces_moments_frd(body.air_data(x))
    # D = ½ ρ V² S C_D along -x (north = body x at zero attitude); US76 sea level ρ = P0 / (R T0)
    # (1.2249991 kg/m³; its Table I prints the rounded 1.2250).
    rho = P0_SL_PA / (R_AIR_JPKGK * T0_SL_K)
    np.testing.assert_allclose(
        force, [-0.5 * rho * 900.0 * 0.1 * 0.5, 0.0, 0.0], rtol=1e-9, atol=1e-12
    )


def test_bad_parameters_are_refused():
    with pytest.raises(ValueError, match="omega_radps"):
        round_earth.RoundEarthBody(BRICK, omega_radps=math.nan)
    with pytest.raises(ValueError, match="area_m2 must be >= 0"):
        round_earth.DragAndDamping(area_m2=-1.0)
    with pytest.raises(ValueError, match="span_m must be > 0"):
        round_earth.DragAndDamping(span_m=0.0)
    with pytest.raises(ValueError, match="clp_nd must be finite"):
        round_earth.DragAndDamping(clp_nd=math.inf)
