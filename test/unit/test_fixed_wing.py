"""Fixed-wing plant: α̇ solve, air data and wind, sign conventions, validity reporting, actuator
limits, and vehicle-file errors (flight_sim.fixed_wing,
flight_sim.aero.stability_derivative_model)."""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from flight_sim import rigid_body
from flight_sim.aero.base import AirData
from flight_sim.aero.stability_derivative_model import from_etkin_derivatives
from flight_sim.config import ConfigError
from flight_sim.fixed_wing_data import ActuatorLimits
from flight_sim.trim import trim
from flight_sim.vehicle import load_vehicle, vehicle_path

V0, H0 = 235.9, 12192.0


@pytest.fixture(scope="module")
def b747():
    return load_vehicle("b747_cruise")


@pytest.fixture(scope="module")
def level(b747):
    return trim(b747)


def _state(v_air_frd, h=H0, euler=(0.0, 0.0, 0.0), omega=(0.0, 0.0, 0.0)):
    xe = np.zeros(12)
    xe[2] = -h
    xe[3:6] = euler
    xe[6:9] = v_air_frd
    xe[9:12] = omega
    return rigid_body.state_from_euler_state(xe)


def test_vehicle_file_matches_etkin_conversion(b747):
    """The file's model-form coefficients are the conversion of Etkin's Table 6.1/6.5 values
    (reference file) by seed 001 Table 5.1 (constant thrust, α0 = θ0 = 0) — rounding of the file's
    6 digits only."""
    lat = dict(
        cy_beta=-0.8771,
        cy_p=0.0,
        cy_r=0.0,
        cy_da=0.0,
        cy_dr=0.1146,
        cl_beta=-0.2797,
        cl_p=-0.3295,
        cl_r=0.3040,
        cl_da=-1.368e-2,
        cl_dr=6.976e-3,
        cn_beta=0.1946,
        cn_p=-0.04073,
        cn_r=-0.2737,
        cn_da=-1.973e-4,
        cn_dr=-0.1257,
    )
    ref = from_etkin_derivatives(
        s_ref_m2=511.0,
        cbar_m=8.324,
        span_m=59.64,
        mach_ref=b747.aero.mach_ref,
        cl0=2.83176e6 / (0.5 * 0.3045 * V0**2 * 511.0),
        cd0=0.043,
        cx_u=-0.1080,
        cx_alpha=0.2193,
        cz_u=-0.1060,
        cz_alpha=-4.920,
        cz_q=-5.921,
        cz_alphadot=5.896,
        cm_u=0.1043,
        cm_alpha=-1.023,
        cm_q=-23.92,
        cm_alphadot=-6.314,
        cx_de=-3.818e-6,
        cz_de=-0.3648,
        cm_de=-1.444,
        lateral=lat,
    )
    assert np.allclose(
        b747.aero.to_array(), ref.to_array(), rtol=5e-6, atol=1e-12
    )  # 6 significant digits


def test_fast_kernel_equals_generic_path(b747):
    """The scalar kernel and the protocol path (AirData + forces_moments_frd +
    rigid_body.derivatives) are two implementations of one model: they must agree to round-off."""
    rng = np.random.default_rng(7)
    b747.set_wind_ned_mps([3.0, -4.0, 0.5])
    try:
        for _ in range(20):
            x = _state(
                V0 * np.array([1.0, 0.0, 0.0]) + rng.normal(0, 10, 3),
                h=H0 + rng.normal(0, 300),
                euler=rng.normal(0, 0.3, 3),
                omega=rng.normal(0, 0.1, 3),
            )
            u = np.array([*rng.normal(0, 0.05, 3), rng.uniform(0.1, 0.9)])
            fast = b747.rhs(0.0, x, u, np.empty(13))
            slow = b747._rhs_generic(x, u, np.empty(13))
            assert np.allclose(fast, slow, rtol=1e-11, atol=1e-11)
    finally:
        b747.set_wind_ned_mps([0.0, 0.0, 0.0])


def test_alpha_dot_is_solved_exactly(b747):
    """The rhs' α̇ is a fixed point: forces evaluated *with* that α̇ reproduce the same ẋ, and α̇
    equals (u ẇ − w u̇)/(u² + w²) of the returned derivative (module docstring derivation)."""
    x = _state([V0 * math.cos(0.03), 1.0, V0 * math.sin(0.03)], omega=(0.01, 0.02, -0.01))
    u = np.array([0.02, 0.01, -0.01, 0.3])
    xdot = b747.rhs(0.0, x, u, np.empty(13))
    uu, ww = x[7], x[9]
    alpha_dot = (uu * xdot[9] - ww * xdot[7]) / (uu * uu + ww * ww)
    air = b747.air_data(x)
    air.alpha_dot_radps = alpha_dot
    f_a, m_a = b747.aero.forces_moments_frd(air, x[10:13], u)
    f_p, m_p = b747.propulsion.forces_moments_frd(air, u[3])
    again = rigid_body.derivatives(
        x, f_a + f_p, m_a + m_p, b747.mass_props, b747.g_mps2, np.empty(13)
    )
    assert np.allclose(again, xdot, rtol=1e-10, atol=1e-12)
    assert abs(alpha_dot) > 1e-3  # the test point really exercises the term


def test_alpha_dot_gives_etkin_z_wdot(b747, level):
    """Linearized, the implicit solve is Etkin's (m − Z_ẇ) ẇ = Z_w w (eq. 4.9,18): with Etkin's SI
    Table 6.2 derivatives Z_w = −9.030e4 N s/m, Z_ẇ = 1.909e3 kg, A[w, w] = Z_w/(m − Z_ẇ)."""
    x = np.array(level.state)
    h = 1e-3
    xp, xm = x.copy(), x.copy()
    xp[9] += h
    xm[9] -= h
    dwdot_dw = (
        b747.rhs(0, xp, level.controls, np.empty(13))[9]
        - b747.rhs(0, xm, level.controls, np.empty(13))[9]
    ) / (2 * h)
    m = b747.mass_props.mass_kg
    assert dwdot_dw == pytest.approx(-9.030e4 / (m - 1.909e3), rel=0.005)


def test_air_data_with_steady_wind_is_galilean(b747, level):
    """Flying the same air-relative velocity in a steady wind gives the same accelerations (ω =
    0)."""
    x = np.array(level.state)
    still = b747.rhs(0.0, x, level.controls, np.empty(13))
    wind = np.array([20.0, -15.0, 2.0])
    b747.set_wind_ned_mps(wind)
    try:
        xw = x.copy()
        xw[7:10] += rigid_body.frames.dcm_frd_from_ned(x[3:7]) @ wind
        windy = b747.rhs(0.0, xw, level.controls, np.empty(13))
        air = b747.air_data(xw)
    finally:
        b747.set_wind_ned_mps([0.0, 0.0, 0.0])
    assert np.allclose(windy[7:13], still[7:13], atol=1e-9)
    assert air.airspeed_mps == pytest.approx(V0, rel=1e-12)
    assert windy[0:3] == pytest.approx(still[0:3] + wind)


def test_sign_conventions(b747, level):
    """flight_sim.aero.base: +δe → nose-down moment, +δa → negative roll, +δr → negative yaw and
    positive side force; +β (air from the right) → positive yaw moment (C_nβ > 0) and negative roll
    (C_lβ < 0)."""
    x = np.array(level.state)
    u0 = level.controls
    base = b747.forces_moments(x, u0)
    for idx, axis, sign in ((0, 1, -1), (1, 0, -1), (2, 2, -1)):
        u = u0.copy()
        u[idx] += 0.01
        _, m, _ = b747.forces_moments(x, u)
        assert np.sign(m[axis] - base[1][axis]) == sign
    u = u0.copy()
    u[2] += 0.01
    f, _, _ = b747.forces_moments(x, u)
    assert f[1] > base[0][1]
    xb = x.copy()
    xb[8] = V0 * math.sin(0.02)
    f, m, _ = b747.forces_moments(xb, u0)
    assert b747.air_data(xb).beta_rad > 0 and m[2] > 0 and m[0] < 0 and f[1] < 0


def test_validity_range_is_reported_not_silent(b747, level):
    ok = b747.check_validity(np.array(level.state))
    assert ok.ok and ok.reasons == ()
    high_alpha = _state([V0 * math.cos(0.3), 0.0, V0 * math.sin(0.3)])
    status = b747.check_validity(high_alpha)
    assert not status.ok and any(
        "alpha 17.19 deg outside [-5.0, 12.0] deg" in r for r in status.reasons
    )
    fast = _state([300.0, 0.0, 0.0])
    assert any(r.startswith("Mach") for r in b747.check_validity(fast).reasons)
    skid = _state([V0, V0 * math.tan(math.radians(15.0)), 0.0])
    assert any(r.startswith("beta") for r in b747.check_validity(skid).reasons)
    space = _state([V0, 0.0, 0.0], h=90000.0)  # above the US76 range (86 km)
    assert any("altitude" in r for r in b747.check_validity(space).reasons)


def test_actuator_limits_rate_then_position(b747):
    act = b747.actuators
    assert act.lower[0] == pytest.approx(math.radians(-22.0)) and act.rate[3] == 0.5
    prev = np.array([0.0, 0.0, 0.0, 0.5])
    cmd = np.array([math.radians(30.0), math.radians(-1.0), 0.0, 0.0])
    out = act.apply(cmd, prev, 0.1)
    assert out[0] == pytest.approx(math.radians(3.7))  # 37 deg/s for 0.1 s
    assert out[1] == pytest.approx(math.radians(-1.0))  # within the rate limit
    assert out[3] == pytest.approx(0.45)  # 0.5 /s
    for _ in range(100):
        out = act.apply(cmd, out, 0.1)
    assert out[0] == pytest.approx(math.radians(17.0)) and out[3] == 0.0
    assert act.violations(np.array([0.5, 0.0, 0.0, 0.5])) == [
        "elevator 28.65 deg outside [-22.0, 17.0] deg"
    ]
    limits = b747.channel_limits(np.zeros(4))
    assert [c.name for c in limits] == ["elevator", "aileron", "rudder", "throttle"]
    with pytest.raises(ValueError, match="rate"):
        ActuatorLimits((0, 0, 0, 0), (1, 1, 1, 1), (1, 1, 0, 1))


def test_throttle_limits_clip_thrust(b747, level):
    x = np.array(level.state)
    air = b747.air_data(x)
    full = b747.propulsion.thrust_n(1.0, air.rho_kgpm3)
    assert b747.propulsion.thrust_n(1.7, air.rho_kgpm3) == full == pytest.approx(849528.0)
    a = b747.rhs(0.0, x, np.array([0, 0, 0, 1.7]), np.empty(13))
    b = b747.rhs(0.0, x, np.array([0, 0, 0, 1.0]), np.empty(13))
    assert np.array_equal(a, b)


# --------------------------------------------------------------------------------------- bad input


def _write(tmp_path, mutate):
    data = yaml.safe_load(Path(vehicle_path("b747_cruise")).read_text())
    mutate(data)
    path = tmp_path / "bad_747.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(
    "mutate, key, text",
    [
        (lambda d: d["aero"].__setitem__("CL_alfa", 4.9), "aero.CL_alfa", "unknown key"),
        (lambda d: d.__setitem__("wingspan", 60.0), "wingspan", "unknown key"),
        (lambda d: d["aero"].pop("Cm_q"), "aero.Cm_q", "missing required key"),
        (lambda d: d.pop("mass_kg"), "mass_kg", "missing required key"),
        (lambda d: d.__setitem__("mass_kg", -5.0), "mass_kg", "out of range"),
        (
            lambda d: d["inertia"].__setitem__("ixz_kgm2", 5.0e7),
            "inertia",
            "not positive definite",
        ),
        (lambda d: d["inertia"].__setitem__("izz_kgm2", 9.0e7), "inertia", "triangle inequality"),
        (lambda d: d["aero"].__setitem__("Cl_p", float("nan")), "aero.Cl_p", "finite"),
        (lambda d: d["aero"].__setitem__("span_m", 0.0), "aero.span_m", "out of range"),
        (
            lambda d: d["actuators"]["elevator"].__setitem__("max_deg", -30.0),
            "actuators.elevator.max_deg",
            "greater than min",
        ),
        (
            lambda d: d["validity"].__setitem__("mach_max", 0.1),
            "validity.mach_max",
            "greater than mach_min",
        ),
        (lambda d: d["aero"].__setitem__("model", "vortex_lattice"), "aero.model", "not one of"),
        (
            lambda d: d["propulsion"].__setitem__("max_thrust_n", "lots"),
            "propulsion.max_thrust_n",
            "must be a number",
        ),
        (
            lambda d: d["atmosphere"].__setitem__("density_override_kgpm3", -0.3),
            "atmosphere.density_override_kgpm3",
            "out of range",
        ),
    ],
)
def test_bad_vehicle_file_names_file_and_key(tmp_path, mutate, key, text):
    path = _write(tmp_path, mutate)
    with pytest.raises(ConfigError) as info:
        load_vehicle(str(path))
    err = info.value
    assert err.file == str(path)
    assert err.key == key
    assert text in str(err)


def test_alpha_dot_bracket_is_guarded(tmp_path):
    """A C_Lα̇ so large that 1 − Z_ẇ/m approaches 0 is refused with the reason."""
    path = _write(tmp_path, lambda d: d["aero"].__setitem__("CL_alphadot", -5000.0))
    with pytest.raises(ConfigError, match="alpha-dot"):
        load_vehicle(str(path))


def test_airdata_contract_fields(b747, level):
    air = b747.air_data(np.array(level.state))
    assert isinstance(air, AirData)
    assert air.rho_kgpm3 == 0.3045 and air.mach == pytest.approx(V0 / 295.07, rel=1e-4)
    assert air.qbar_pa == pytest.approx(0.5 * 0.3045 * V0**2, rel=1e-9)
    assert air.altitude_m == pytest.approx(H0)


def test_whole_step_kernel_equals_python_rk4(b747, level):
    """plant.step (one compiled call) is the same RK4 as flight_sim.integrate.RK4 over
    plant.rhs."""
    from flight_sim.integrate import RK4

    x1 = np.array(level.state)
    x1[11] = 0.02
    x2 = x1.copy()
    u = level.controls + np.array([0.01, 0.005, -0.005, 0.05])
    stepper = RK4(b747.rhs, 13, b747.post_step)
    for k in range(50):
        b747.step(k * 0.01, x1, u, 0.01)
        stepper.step(k * 0.01, x2, u, 0.01)
    assert np.allclose(x1, x2, rtol=1e-12, atol=1e-9)
    x3 = np.array(level.state)
    x3[11] = 0.02
    b747.run(0.0, x3, u, 0.01, 50)
    assert np.allclose(x3, x1, rtol=1e-12, atol=1e-9)


def test_tabulated_atmosphere_matches_us76(b747):
    """The plant's 10 m table vs flight_sim.atmosphere.us76 between grid points (relative 2e-6),
    and the US Standard Atmosphere 1976 tables (NOAA-S/T 76-1562) at 5 km and 10 km (5 significant
    figures)."""
    from flight_sim.atmosphere import us76

    us = b747.with_density_override(None)
    for h in (3.0, 1234.5, 11003.7, 20017.0, 31555.5):
        rho, a, p = us.atmosphere(h)
        s = us76(h)
        assert (rho, a, p) == pytest.approx((float(s.rho), float(s.a), float(s.p)), rel=2e-6)
    assert us.atmosphere(5000.0)[0] == pytest.approx(0.73643, rel=1e-4)
    assert us.atmosphere(10000.0)[0] == pytest.approx(0.41351, rel=1e-4)
    assert us.atmosphere(10000.0)[1] == pytest.approx(299.53, rel=1e-4)
    assert b747.atmosphere(5000.0)[0] == 0.3045  # the override replaces rho only


def _modes_full_and_4_state(plant, v, h):
    from flight_control.analysis import modes as modes_lib
    from flight_control.analysis.linear_model import as_linear_model
    from flight_sim import linearize

    point = trim(plant, airspeed_mps=v, altitude_m=h)
    full = linearize.linearize(plant, point)
    out = {}
    for form, sub in (("full", full), ("lon", linearize.etkin_longitudinal(full))):
        model = as_linear_model(sub, airspeed_mps=v, g_mps2=plant.g_mps2)
        out[form] = {m.name: m for m in modes_lib.modes(model)}
    return out


def test_density_override_freezes_the_speed_of_sound(tmp_path):
    """Issue 13, deliverable 5: data given at one flight condition (the 747's file moved to 6 km,
    where a varies with altitude, with its density override) load as a frozen atmosphere: a is
    US76 a at the nominal altitude, the plant says so, and the full 12-state modes equal the
    4-state Etkin forms (1e-9).  With a left to vary (``sound_speed_mps=None``) the Mach terms
    couple the altitude mode into the phugoid: its damping moves by about 0.9 %."""
    from flight_sim.atmosphere import us76

    h = 6000.0
    path = _write(tmp_path, lambda d: d["nominal"].__setitem__("altitude_m", h))
    plant = load_vehicle(str(path))
    assert plant.sound_speed_override_mps == pytest.approx(float(us76(h).a), rel=1e-12)
    assert plant.atmosphere(h + 3000.0)[1] == plant.sound_speed_override_mps
    assert "speed of sound frozen" in plant.atmosphere_note()
    frozen = _modes_full_and_4_state(plant, V0, h)
    for mode in ("phugoid", "short period"):
        assert frozen["full"][mode].zeta == pytest.approx(frozen["lon"][mode].zeta, rel=1e-9)
        assert frozen["full"][mode].eigenvalue == pytest.approx(
            frozen["lon"][mode].eigenvalue, rel=1e-9
        )
    varying = plant.with_density_override(0.3045, sound_speed_mps=None)
    assert "varies with altitude" in varying.atmosphere_note()
    loose = _modes_full_and_4_state(varying, V0, h)
    assert abs(loose["full"]["phugoid"].zeta / loose["lon"]["phugoid"].zeta - 1.0) > 5e-3
    # Back to US76: both overrides go.
    us = plant.with_density_override(None)
    assert us.sound_speed_override_mps is None
    assert us.atmosphere(h)[1] == pytest.approx(float(us76(h).a), rel=1e-12)


def test_sound_speed_override_in_the_vehicle_file(tmp_path):
    """An explicit ``atmosphere.sound_speed_override_mps`` is used as written; a bad one names the
    key."""
    path = _write(
        tmp_path, lambda d: d["atmosphere"].__setitem__("sound_speed_override_mps", 300.0)
    )
    assert load_vehicle(str(path)).atmosphere(0.0)[1] == 300.0
    path = _write(
        tmp_path, lambda d: d["atmosphere"].__setitem__("sound_speed_override_mps", -1.0)
    )
    with pytest.raises(ConfigError) as info:
        load_vehicle(str(path))
    assert info.value.key == "atmosphere.sound_speed_override_mps"
