"""Quadrotor plant, vehicle files and hover linearization (issue 4; seed 001 "Quadrotors").

References: seed 001's mixer, rotor force/torque and drag formulas and its analytic hover model;
the moment of a force r × F (independent of the seed's printed matrix); the first-order lag's
1 − e⁻¹ at t = τ; published vehicle data (rotorpy / Förster 2015, PX4 gz x500).
"""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from flight_sim import frames, quadrotor, quadrotor_params, rigid_body
from flight_sim import quadrotor_linear as ql
from flight_sim.config import ConfigError
from flight_sim.constants import G0_MPS2
from flight_sim.integrate import RK4
from flight_sim.vehicle import load_vehicle

VEHICLES = ("minidrone", "crazyflie", "x500")
VEHICLE_DIR = Path(__file__).resolve().parents[2] / "config" / "vehicles"


@pytest.fixture(scope="module", params=VEHICLES)
def plant(request):
    return load_vehicle(request.param)


# ------------------------------------------------------------------------------------------- mixer
def test_mixer_times_inverse_is_identity(plant):
    p = plant.params
    np.testing.assert_allclose(p.mixer @ p.mixer_inv, np.eye(4), atol=1e-12)
    np.testing.assert_allclose(p.mixer_inv @ p.mixer, np.eye(4), atol=1e-12)
    # The analytic inverse (¼ Mᵀ with scaled rows) equals the numerical one.
    np.testing.assert_allclose(
        quadrotor_params.mixer_inverse_x(p.arm_m, p.k_m_m), p.mixer_inv, rtol=1e-12
    )


def test_mixer_matches_seed_matrix_and_r_cross_f():
    d, km = 0.0625, 0.02
    a = d / math.sqrt(2.0)
    seed = np.array(
        [[-1, -1, -1, -1], [-a, -a, a, a], [a, -a, -a, a], [-km, km, -km, km]], dtype=float
    )
    m = quadrotor_params.mixer_matrix(quadrotor_params.x_layout(d), quadrotor_params.X_SPIN, km)
    np.testing.assert_allclose(m, seed, rtol=1e-15)
    # Independent of the seed's print: moment of thrust (0, 0, −1) N at each hub is r × F.
    for i, (x, y) in enumerate(quadrotor_params.x_layout(d)):
        moment = np.cross([x, y, 0.0], [0.0, 0.0, -1.0])
        np.testing.assert_allclose(m[1:3, i], moment[0:2], atol=1e-15)


def test_rotor_forces_and_torques_from_rotor_speeds(plant):
    p = plant.params
    x = plant.initial_state()
    w = np.array([0.9, 1.0, 1.1, 1.05]) * p.hover_omega_radps
    x[quadrotor_params.ROTOR_SPEED] = w
    f = p.k_f * w**2  # seed: f = k_f ω²
    np.testing.assert_allclose(plant.rotor_thrusts(x), f, rtol=1e-14)
    wrench = plant.control_wrench(x)
    assert wrench[0] == pytest.approx(-f.sum(), rel=1e-14)
    # Seed: N_c = −τ1 + τ2 − τ3 + τ4 with τ = k_m f.
    assert wrench[3] == pytest.approx(p.k_m_m * (-f[0] + f[1] - f[2] + f[3]), rel=1e-12)


# ------------------------------------------------------------------------------------------- plant
def test_hover_is_an_equilibrium(plant):
    p = plant.params
    assert p.hover_omega_radps == pytest.approx(
        math.sqrt(p.mass_kg * G0_MPS2 / (4 * p.k_f)), rel=1e-14
    )
    x = plant.initial_state(pos_ned_m=(3.0, -2.0, -10.0), euler_rad=(0.0, 0.0, 0.7))
    xdot = plant.rhs(0.0, x, plant.hover_input(), np.empty(x.size))
    np.testing.assert_allclose(xdot, 0.0, atol=1e-12)


def test_rhs_agrees_with_rigid_body_core(plant):
    """The scalar hot path equals rigid_body.derivatives fed with the documented forces/moments."""
    p = plant.params
    rng = np.random.default_rng(4)
    x = plant.initial_state(euler_rad=(0.3, -0.2, 1.0))
    x[7:10] = rng.normal(0.0, 2.0, 3)
    x[10:13] = rng.normal(0.0, 1.0, 3)
    x[quadrotor_params.ROTOR_SPEED] = p.hover_omega_radps * rng.uniform(0.8, 1.2, 4)
    u = p.hover_omega_radps * rng.uniform(0.5, 1.5, 4)
    xdot = plant.rhs(0.0, x, u, np.empty(17))
    f, m = plant.forces_moments(0.0, x, plant.control_wrench(x))
    ref = rigid_body.derivatives(x, f, m, p.mass_props, p.g_mps2)
    np.testing.assert_allclose(xdot[:13], ref, rtol=1e-12, atol=1e-12)
    lag = (np.clip(u, p.omega_min_radps, p.omega_max_radps) - x[13:17]) / p.motor_time_constant_s
    np.testing.assert_allclose(xdot[13:17], lag, rtol=1e-12)


def test_drag_force_and_moment_formulas():
    """Seed: drag force −ν V_a v, drag moment −μ |ω| ω; wind enters through the air-relative
    velocity."""
    plant = load_vehicle("x500")
    p = plant.params
    x = plant.initial_state()
    x[7:10] = (3.0, -4.0, 0.0)  # V_a = 5 m/s
    x[10:13] = (0.0, 2.0, 0.0)
    force, moment = plant.forces_moments(0.0, x, np.zeros(4))
    np.testing.assert_allclose(
        force, -p.drag_nu_kgpm * 5.0 * np.array([3.0, -4.0, 0.0]), rtol=1e-14
    )
    np.testing.assert_allclose(
        moment, -p.drag_mu_kgm2 * 2.0 * np.array([0.0, 2.0, 0.0]), rtol=1e-14
    )
    # Moving with the air mass: no drag.
    plant_w = quadrotor.QuadrotorPlant(p, wind_ned_mps=(3.0, -4.0, 0.0))
    force_w, _ = plant_w.forces_moments(0.0, x, np.zeros(4))
    np.testing.assert_allclose(force_w, 0.0, atol=1e-15)
    xdot = plant_w.rhs(0.0, x, plant_w.hover_input(), np.empty(17))
    assert xdot[7] == pytest.approx(
        -x[11] * x[9], abs=1e-12
    )  # only −(ω × v)_x = −(q w − r v) remains


def test_free_fall_with_stopped_rotors():
    plant = load_vehicle("crazyflie")
    x = plant.initial_state()
    x[quadrotor_params.ROTOR_SPEED] = 0.0
    xdot = plant.rhs(0.0, x, np.zeros(4), np.empty(17))
    assert xdot[9] == pytest.approx(G0_MPS2, rel=1e-14)  # ẇ = g at rest, nothing else moves


def test_motor_lag_and_speed_limits():
    """First-order lag: ω(τ) = ω0 + (ω_c − ω0)(1 − e⁻¹); commands beyond the limits are clipped."""
    plant = load_vehicle("minidrone")
    p = plant.params
    tau = p.motor_time_constant_s
    x = plant.initial_state()
    w0 = p.hover_omega_radps
    cmd = np.array([w0 + 200.0, w0 - 200.0, 1e6, -1e6])
    rk = RK4(plant.rhs, 17, plant.post_step)
    n = 200
    for k in range(n):
        rk.step(k * tau / n, x, cmd, tau / n)
    target = np.array([w0 + 200.0, w0 - 200.0, p.omega_max_radps, p.omega_min_radps])
    np.testing.assert_allclose(x[13:17], w0 + (target - w0) * (1.0 - math.exp(-1.0)), rtol=1e-9)
    for _ in range(20 * n):
        rk.step(0.0, x, cmd, tau / n)
    assert np.all(x[13:17] <= p.omega_max_radps + 1e-9) and np.all(
        x[13:17] >= p.omega_min_radps - 1e-9
    )


def test_state_and_input_names():
    assert quadrotor.QuadrotorPlant.INPUT_NAMES == ("rotor_0", "rotor_1", "rotor_2", "rotor_3")
    assert quadrotor.QuadrotorPlant.INPUT_UNITS == ("rad/s",) * 4
    assert (
        quadrotor_params.STATE_NAMES[:13] == rigid_body.STATE_NAMES
        and len(quadrotor_params.STATE_NAMES) == 17
    )


# ------------------------------------------------------------------------------------ vehicle data
def test_vehicle_files_hold_the_published_values():
    cf = load_vehicle(
        "crazyflie"
    ).params  # rotorpy crazyflie_params (Förster 2015), Förster inertia
    assert cf.k_f == 2.3e-8 and cf.k_m_m * cf.k_f == pytest.approx(7.8e-10, rel=1e-4)
    assert cf.arm_m == 0.043 and cf.omega_max_radps == 2500.0
    assert cf.inertia_diag_kgm2 == (1.395e-5, 1.436e-5, 2.173e-5)
    x5 = load_vehicle("x500").params  # PX4 gz x500
    assert (x5.mass_kg, x5.k_f, x5.k_m_m, x5.omega_max_radps) == (2.0, 8.54858e-6, 0.016, 1000.0)
    assert x5.rotor_xy_frd_m[0] == pytest.approx((0.174, 0.174), rel=1e-6)
    md = load_vehicle("minidrone").params  # seed 001: I_x = 7e-5 kg m²
    assert md.inertia_diag_kgm2[0] == 7e-5
    # Each vehicle hovers with thrust margin (T/W in 1.5..2.5).
    for p in (cf, x5, md):
        assert 1.5 < 4 * p.thrust_max_n / (p.mass_kg * G0_MPS2) < 2.5


# --------------------------------------------------------------------------------------- bad files
GOOD = (VEHICLE_DIR / "minidrone.yaml").read_text()


def _write(tmp_path, text, name="bad.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    "edit, key, words",
    [
        (("k_f: 3.7e-8", "k_f: -3.7e-8"), "k_f", "out of range"),
        (("ixx: 7.0e-5", "ixx: -7.0e-5"), "inertia_kgm2.ixx", "out of range"),
        (("arm_m: 0.0625", "arm_m: 0.0"), "arm_m", "out of range"),
        (("k_m_m: 0.02  ", "k_m_m: 0.0  "), "k_m_m", "out of range"),
        (
            ("mass_kg: 0.068", "mass_kg: 0.068\nspin: [1, 1, 1, 1]"),
            "spin",
            "mixer is not invertible",
        ),
        (("k_f: 3.7e-8 ", "# k_f removed "), "k_f", "missing required key"),
        (
            ("omega_max_radps: 3000.0", "omega_max_radps: 1000.0"),
            "omega_max_radps",
            "cannot hover",
        ),
        (("mass_kg: 0.068", "mass_kg: 0.068\nmas_kg: 1.0"), "mas_kg", "unknown key"),
        (("izz: 1.2e-4", "izz: 1.2e-3"), "inertia_kgm2", "triangle"),
    ],
)
def test_bad_vehicle_file_is_refused_naming_file_and_key(tmp_path, edit, key, words):
    old, new = edit
    assert old in GOOD, old
    path = _write(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(ConfigError) as err:
        load_vehicle(str(path))
    assert err.value.file == str(path)
    assert str(path) in str(err.value)
    if key:
        assert key in str(err.value)
    assert words in str(err.value)


def test_collinear_rotors_make_a_singular_mixer(tmp_path):
    text = GOOD + "rotor_xy_frd_m: [[0.05, 0.0], [-0.05, 0.0], [0.1, 0.0], [-0.1, 0.0]]\n"
    with pytest.raises(ConfigError, match="rotor_xy_frd_m: mixer is not invertible"):
        load_vehicle(str(_write(tmp_path, text)))


def test_params_validation_refuses_bad_values_directly():
    base = dict(
        name="t",
        mass_kg=1.0,
        inertia_diag_kgm2=(0.01, 0.01, 0.018),
        arm_m=0.2,
        k_f=1e-5,
        k_m_m=0.02,
        motor_time_constant_s=0.02,
        omega_min_radps=0.0,
        omega_max_radps=1000.0,
    )
    quadrotor_params.QuadrotorParams(**base)
    for key, value in (
        ("k_f", -1e-5),
        ("mass_kg", 0.0),
        ("inertia_diag_kgm2", (0.01, -0.01, 0.018)),
        ("spin", (1, 1, 1, 1)),
        ("omega_max_radps", 100.0),
        ("motor_time_constant_s", 0.0),
    ):
        with pytest.raises(ValueError):
            quadrotor_params.QuadrotorParams(**{**base, key: value})


# ----------------------------------------------------------------------------------- linearization
def test_hover_linearization_equals_seed_analytic_model(plant):
    p = plant.params
    lm = ql.linearize_hover(plant)
    a, b = ql.seed_hover_matrices(p.mass_kg, p.inertia_diag_kgm2, p.g_mps2)
    # Central differences with h = 1e-6: truncation-free for this model except the drag terms,
    # whose derivative at 0 is ν h ~ 1e-7 (the seed: drag drops out at hover).
    np.testing.assert_allclose(lm.A, a, atol=1e-6)
    np.testing.assert_allclose(lm.B, b, rtol=1e-8, atol=1e-9)
    assert lm.x_names == rigid_body.EULER_STATE_NAMES and lm.u_names == (
        "Z_c",
        "L_c",
        "M_c",
        "N_c",
    )


def test_drag_drops_out_of_the_hover_model():
    """Seed: ∂Z_d/∂w = 0 at hover; holds however large ν and μ are."""
    p = load_vehicle("x500").params
    heavy = dataclasses.replace(p, drag_nu_kgpm=50.0, drag_mu_kgm2=5.0)
    coarse = ql.linearize_hover(quadrotor.QuadrotorPlant(heavy), abs_step=1e-4).A[6:12, 6:12]
    fine = ql.linearize_hover(quadrotor.QuadrotorPlant(heavy), abs_step=1e-6).A[6:12, 6:12]
    # Central differences of −c x|x| give −c h: the residue shrinks with the step (a true
    # derivative would not), so the limit is 0.  At h = 1e-6 the residue is below 1e-3 against g ≈
    # 9.8 in the same matrix.
    assert np.max(np.abs(coarse)) > 1e-3
    np.testing.assert_allclose(
        fine, coarse * 1e-2, rtol=1e-6, atol=1e-8
    )  # ẇ carries g: round-off 1e-10
    assert np.max(np.abs(fine)) < 1e-3


def test_decoupled_subsystems_are_the_seeds():
    plant = load_vehicle("minidrone")
    p = plant.params
    hm = ql.hover_models(plant)
    g = p.g_mps2
    ix, iy, iz = p.inertia_diag_kgm2
    # Seed: lateral A = [[0,1,0,0],[0,0,g,0],[0,0,0,1],[0,0,0,0]], B = [0,0,0,1/I_x].
    np.testing.assert_allclose(
        hm.lateral.A, [[0, 1, 0, 0], [0, 0, g, 0], [0, 0, 0, 1], [0, 0, 0, 0]], atol=1e-6
    )
    np.testing.assert_allclose(hm.lateral.B.ravel(), [0, 0, 0, 1 / ix], rtol=1e-8, atol=1e-9)
    np.testing.assert_allclose(
        hm.longitudinal.A, [[0, 1, 0, 0], [0, 0, -g, 0], [0, 0, 0, 1], [0, 0, 0, 0]], atol=1e-6
    )
    np.testing.assert_allclose(hm.longitudinal.B.ravel(), [0, 0, 0, 1 / iy], rtol=1e-8, atol=1e-9)
    np.testing.assert_allclose(hm.vertical.A, [[0, 1], [0, 0]], atol=1e-6)
    np.testing.assert_allclose(hm.vertical.B.ravel(), [0, 1 / p.mass_kg], rtol=1e-8, atol=1e-9)
    np.testing.assert_allclose(hm.spin.A, [[0, 1], [0, 0]], atol=1e-6)
    np.testing.assert_allclose(hm.spin.B.ravel(), [0, 1 / iz], rtol=1e-8, atol=1e-9)
    assert hm.lateral.x_names == ("y_e_m", "v_mps", "phi_rad", "p_radps")
    assert hm.longitudinal.x_names == ("x_n_m", "u_mps", "theta_rad", "q_radps")


def test_decouple_refuses_a_non_hover_point():
    plant = load_vehicle("minidrone")
    from flight_sim.linearize import jacobians

    x0 = np.zeros(12)
    x0[3] = 0.5  # banked 0.5 rad: lateral/vertical couple
    _, u0 = ql.hover_trim(plant.params)
    a, b = jacobians(lambda x, u: ql.euler_rhs(plant, x, u), x0, u0)
    model = ql.LinearModel(
        a,
        b,
        None,
        None,
        ql.EULER_STATE_NAMES,
        ql.EULER_STATE_UNITS,
        ql.WRENCH_NAMES,
        u_units=ql.WRENCH_UNITS,
    )
    with pytest.raises(ValueError, match="not decoupled"):
        ql.decouple(model)


def test_attitude_kinematics_use_the_quaternion_beyond_90_deg_pitch():
    """Integration is singularity-free: a constant q = 1 rad/s pitch rate passes θ = 90°
    smoothly."""
    plant = quadrotor.QuadrotorPlant(
        dataclasses.replace(load_vehicle("x500").params, drag_mu_kgm2=0.0)
    )
    x = plant.initial_state()
    x[quadrotor_params.ROTOR_SPEED] = 0.0
    x[11] = 1.0
    rk = RK4(plant.rhs, 17, plant.post_step)
    dt = 0.001
    for k in range(2000):
        rk.step(k * dt, x, np.zeros(4), dt)
    # Rotation by 2 rad about y: R_E^B of the pitch angle 2 rad (θ beyond 90°).
    np.testing.assert_allclose(frames.dcm_frd_from_ned(x[3:7]), frames.rot2(2.0), atol=1e-9)


def test_compiled_whole_step_equals_generic_rk4_over_the_plant_rhs():
    """The simulator integrates with ``QuadrotorPlant.step`` (compiled RK4) when it exists; it must
    be the same RK4 as ``integrate.RK4`` over ``plant.rhs`` (round-off only: 1e-9 relative over 200
    steps)."""
    import numpy as np

    from flight_sim.integrate import RK4
    from flight_sim.vehicle import load_vehicle

    plant = load_vehicle("x500")
    x_fast = plant.initial_state(pos_ned_m=(0.0, 0.0, -10.0), euler_rad=(0.2, -0.1, 0.5))
    x_fast[10:13] = (0.3, -0.2, 0.1)
    x_ref = x_fast.copy()
    x_start = x_fast.copy()
    u = plant.hover_input() * np.array([1.05, 0.97, 1.02, 0.99])
    ref = RK4(plant.rhs, x_ref.size, plant.post_step)
    dt = 0.005
    for k in range(200):
        plant.step(k * dt, x_fast, u, dt)
        ref.step(k * dt, x_ref, u, dt)
    assert np.all(np.isfinite(x_fast))
    assert np.max(np.abs(x_fast - x_start)) > 0.1  # the vehicle really moved (1 s of flight)
    assert np.allclose(x_fast, x_ref, rtol=1e-9, atol=1e-9), np.max(np.abs(x_fast - x_ref))
