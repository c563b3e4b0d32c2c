"""The seed-000 vehicle ``missile_m08`` in the full 6-DOF plant: its Jacobian against the seed's
derivative formulas evaluated on the seed's table, its short period, a nonlinear elevator step
against the linear model, the rocket thrust law, and vehicle-file validation.

References: seed 000 numerical application (table: m = 1000 kg, C_zα = 37.34, C_zδm = 8.60,
C_mq = −1011, k = 0.00024976, C_x0 = 0.35, ℓ_ref = 0.41 m, S = 0.132 m², I_yy = 4552 kg m²,
X = −0.696 m, Y = −3.139 m) and its formulas ("Simplified longitudinal model"); issue 3 §3 asks the
vehicle's numerical Jacobian to match those formulas within 0.5 % (m_α ≈ −32.3, short period near
5.7 rad/s, ξ ≈ 0.14).
"""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy.linalg import expm

from flight_sim import seed000
from flight_sim.config import ConfigError
from flight_sim.integrate import RK4
from flight_sim.vehicle import load_vehicle, vehicle_path

SEED_RHO = 1.170


@pytest.fixture(scope="module")
def setup():
    plant = load_vehicle("missile_m08").with_density_override(SEED_RHO)
    sv = seed000.Seed000Vehicle.from_plant(plant, mach=0.8)
    trim = sv.trim(0.8, 500.0, rho_override_kgpm3=SEED_RHO)
    tau = plant.propulsion.throttle_for_thrust(trim.thrust_n, trim.pressure_pa)
    a, b = seed000.plant_seed_form(plant, trim, tau)
    return plant, sv, trim, tau, a, b


def _table_formulas(trim):
    """The seed's derivative formulas with the seed's table typed in here (not read from our
    files)."""
    m, g0, s, l_ref, iyy = 1000.0, 9.81, 0.132, 0.41, 4552.0
    cza, czdm, cmq, k, cx0, x, y = 37.34, 8.60, -1011.0, 0.00024976, 0.35, -0.696, -3.139
    v, q, a, f = trim.airspeed_mps, trim.qbar_pa, trim.alpha_rad, trim.thrust_n
    cz = (m * g0 - f * math.sin(a)) / (q * s)
    cx = cx0 + k * cz * cz
    cxa, cxdm = 2 * k * cz * cza, 2 * k * cz * czdm
    cna = cxa * math.sin(a) + cza * math.cos(a)
    cndm = cxdm * math.sin(a) + czdm * math.cos(a)
    return {
        "X_V": 2 * q * s * cx / (m * v),
        "X_gamma": g0 / v,
        "X_alpha": f * math.sin(a) / (m * v) + q * s * cxa / (m * v),
        "Z_V": 2 * q * s * cz / (m * v),
        "Z_alpha": f * math.cos(a) / (m * v) + q * s * cza / (m * v),
        "Z_deltam": q * s * czdm / (m * v),
        "m_alpha": q * s * l_ref * (x / l_ref * cna) / iyy,
        "m_q": q * s * l_ref * l_ref * cmq / (iyy * v),
        "m_deltam": q * s * l_ref * (y / l_ref * cndm) / iyy,
    }


def _from_matrix(a, b):
    return {
        "X_V": -a[0, 0],
        "X_gamma": -a[0, 1],
        "X_alpha": -a[0, 2],
        "Z_V": a[1, 0],
        "Z_alpha": a[1, 2],
        "Z_deltam": b[1, 0],
        "m_alpha": a[3, 2],
        "m_q": a[3, 3],
        "m_deltam": b[3, 0],
    }


def test_plant_jacobian_matches_seed_formulas_on_the_table(setup):
    _, _, trim, _, a, b = setup
    ref = _table_formulas(trim)
    got = _from_matrix(a, b)
    for key, value in ref.items():
        # 0.5 % (issue 3 §3); m_alpha 1.2 %: the seed's C_Nα holds the α rotation fixed, the model
        # differentiates it completely (+0.9 %, derived in flight_sim/seed000.py and
        # docs/seed000_findings.md)
        tol = 1.2e-2 if key == "m_alpha" else 5e-3
        assert got[key] == pytest.approx(value, rel=tol), key
    assert got["m_alpha"] == pytest.approx(-32.3, rel=1.2e-2)
    # structure of the seed's model: theta column zero; the z column only holds the rocket's
    # (P_e - P_a) A_e pressure term, dF/dz = A_e * rho g = 0.01 * 11.5 N/m (density overridden)
    assert np.max(np.abs(a[:, 4])) < 1e-12
    assert a[0, 5] == pytest.approx(0.01 * 1.1673 * 9.81 / (1000.0 * trim.airspeed_mps), rel=0.02)
    assert np.max(np.abs(a[1:4, 5])) < 1e-7
    assert a[5, 1] == pytest.approx(trim.airspeed_mps, rel=1e-7) and a[4, 3] == pytest.approx(
        1.0, rel=1e-9
    )


def test_plant_jacobian_matches_complete_analytic_derivative(setup):
    plant, sv, trim, _, a, b = setup
    d = sv.derivatives(trim, complete=True)
    a_an, b_an = seed000.state_space(d, with_throttle=True)
    mask = np.abs(a_an) > 1e-6
    assert np.allclose(a[mask], a_an[mask], rtol=5e-5)
    assert np.allclose(b[np.abs(b_an) > 1e-6], b_an[np.abs(b_an) > 1e-6], rtol=5e-5)


def test_point_model_and_6dof_plant_give_the_same_jacobian(setup):
    _, sv, trim, _, a, b = setup
    a_p, b_p = sv.point_model(trim).linearize(trim)
    assert np.allclose(a, a_p, rtol=1e-4, atol=1e-7)
    assert np.allclose(b, b_p, rtol=1e-4, atol=1e-7)


def test_vehicle_short_period_follows_the_table(setup):
    _, _, trim, _, a, _ = setup
    ref = _table_formulas(trim)
    wn_ref = math.sqrt(-ref["Z_alpha"] * ref["m_q"] - ref["m_alpha"])
    zeta_ref = (ref["Z_alpha"] - ref["m_q"]) / (2 * wn_ref)
    lam = np.linalg.eigvals(a[2:4, 2:4])
    wn = abs(lam[0])
    zeta = -lam[0].real / wn
    assert wn == pytest.approx(wn_ref, rel=6e-3)
    assert zeta == pytest.approx(zeta_ref, rel=6e-3)
    assert wn == pytest.approx(5.7, abs=0.1) and zeta == pytest.approx(0.14, abs=0.01)


def test_rocket_thrust_law(setup):
    plant, _, trim, tau, _, _ = setup
    r = plant.propulsion
    # F = q_e g0 ISP + (P_e - P_a) A_e (seed 000), by hand with the file's numbers
    q_e = 0.0 + tau * (2.0 - 0.0)
    assert r.thrust_n(tau, trim.pressure_pa) == pytest.approx(
        q_e * 9.81 * 250.0 + (95000.0 - trim.pressure_pa) * 0.01, rel=1e-12
    )
    assert r.thrust_n(tau, trim.pressure_pa) == pytest.approx(trim.thrust_n, rel=1e-12)
    with pytest.raises(ValueError, match="not reachable"):
        r.throttle_for_thrust(1e5, trim.pressure_pa)


def test_elevator_step_nonlinear_agrees_with_linear(setup):
    """0.5° elevator step from trim: α and q of the 6-DOF RK4 simulation within 5 % of the linear
    model's response over 5 s (issue 3 §8)."""
    plant, _, trim, tau, a, b = setup
    x, u = seed000.trim_state_13(trim, tau)
    du = math.radians(0.5)
    u = u.copy()
    u[0] += du
    dt, n = 0.005, 1000
    rk = RK4(plant.rhs, 13, plant.post_step)
    alpha_nl, q_nl = [], []
    for i in range(n):
        rk.step(i * dt, x, u, dt)
        air = plant.air_data(x)
        alpha_nl.append(air.alpha_rad - trim.alpha_rad)
        q_nl.append(x[11])
    # exact discretization of the linear model for a step input
    m = np.zeros((7, 7))
    m[:6, :6], m[:6, 6] = a, b[:, 0] * du
    phi = expm(m * dt)
    z = np.zeros(7)
    z[6] = 1.0
    alpha_l, q_l = [], []
    for _ in range(n):
        z = phi @ z
        alpha_l.append(z[2])
        q_l.append(z[3])
    for nl, lin in ((alpha_nl, alpha_l), (q_nl, q_l)):
        nl, lin = np.array(nl), np.array(lin)
        assert np.max(np.abs(nl - lin)) <= 0.05 * np.max(np.abs(lin))


def _write(tmp_path, mutate):
    data = yaml.safe_load(Path(vehicle_path("missile_m08")).read_text())
    mutate(data)
    p = tmp_path / "bad_missile.yaml"
    p.write_text(yaml.safe_dump(data))
    return p


@pytest.mark.parametrize(
    "mutate, key",
    [
        (lambda d: d["aero"].update(cz_alpah=37.34), "aero.cz_alpah"),
        (lambda d: d["aero"].pop("cz_alpha"), "aero.cz_alpha"),
        (lambda d: d.update(mass_kg=-1000.0), "mass_kg"),
        (lambda d: d["aero"].update(l_ref_m=float("nan")), "aero.l_ref_m"),
        (lambda d: d["aero"].update(k_polar=-1.0), "aero.k_polar"),
        (lambda d: d["propulsion"].update(isp_s=0.0), "propulsion.isp_s"),
        (
            lambda d: d["propulsion"].update(mass_flow_max_kgps=-2.0),
            "propulsion.mass_flow_max_kgps",
        ),
        (lambda d: d["aero"].update(y_m=-0.696), "aero.y_m"),
    ],
)
def test_bad_vehicle_file_names_file_and_key(tmp_path, mutate, key):
    path = _write(tmp_path, mutate)
    with pytest.raises(ConfigError) as exc:
        load_vehicle(str(path))
    assert exc.value.key == key
    assert str(path) in str(exc.value)


def test_cg_correction_is_the_moment_transfer_of_the_aerodynamic_force():
    """Seed: C_m(t) = C_m,ref + (x_ref − x_G)/ℓ_ref C_N, C_n(t) = C_n,ref + (x_ref − x_G)/ℓ_ref
    C_Y.  Checked against rigid-body statics M_G = M_ref + d × F with d = (x_ref − x_G, 0, 0) (at
    zero rates, where the C_mq/C_nr scaling does not enter)."""
    from flight_sim.aero.base import AirData

    aero = load_vehicle("missile_m08").aero
    shifted = aero.with_cg(-4.30)  # CG 0.2 m aft of the reference
    v, a, b = 270.0, math.radians(4.0), math.radians(2.0)
    vel = np.array([v * math.cos(a) * math.cos(b), v * math.sin(b), v * math.sin(a) * math.cos(b)])
    air = AirData(vel, v, a, b, 0.8, 0.5 * 1.17 * v * v, 1.17, 95461.0, 338.37, 500.0)
    u = np.array([math.radians(-3.0), math.radians(1.0), math.radians(2.0), 0.4])
    f_ref, m_ref = aero.forces_moments_frd(air, np.zeros(3), u)
    f_cg, m_cg = shifted.forces_moments_frd(air, np.zeros(3), u)
    d = np.array([-4.10 - (-4.30), 0.0, 0.0])
    assert np.allclose(f_cg, f_ref, rtol=1e-12)
    assert np.allclose(m_cg, m_ref + np.cross(d, f_ref), rtol=1e-10, atol=1e-6)
    # damping scales as ((x_G - x_Fdm)/(x_ref - x_Fdm))^2 (seed), x_Fdm = x_ref + Y
    x_fdm = -4.10 - 3.139
    assert shifted.cm_q_cg == pytest.approx(
        -1011.0 * ((-4.30 - x_fdm) / (-4.10 - x_fdm)) ** 2, rel=1e-12
    )


def test_aero_sign_conventions():
    """flight_sim.aero.base conventions: +elevator nose-down moment, +aileron negative roll,
    +rudder positive side force and negative yaw; positive sideslip (air from the right) gives a
    restoring positive yaw moment and a negative side force."""
    from flight_sim.aero.base import AirData

    aero = load_vehicle("missile_m08").aero
    v = 270.0

    def fm(alpha=0.0, beta=0.0, u=(0.0, 0.0, 0.0, 0.0)):
        vel = np.array(
            [
                v * math.cos(alpha) * math.cos(beta),
                v * math.sin(beta),
                v * math.sin(alpha) * math.cos(beta),
            ]
        )
        air = AirData(vel, v, alpha, beta, 0.8, 0.5 * 1.17 * v * v, 1.17, 95461.0, 338.37, 500.0)
        return aero.forces_moments_frd(air, np.zeros(3), np.array(u))

    f0, m0 = fm()
    d = math.radians(1.0)
    assert fm(u=(d, 0, 0, 0))[1][1] < m0[1]
    assert fm(u=(0, d, 0, 0))[1][0] < m0[0]
    f, m = fm(u=(0, 0, d, 0))
    assert f[1] > f0[1] and m[2] < m0[2]
    f, m = fm(beta=d)
    assert f[1] < 0 and m[2] > 0
    f, m = fm(alpha=d)
    assert (
        f[2] < f0[2] and m[1] < m0[1]
    )  # more lift (force up = -z) and a nose-down (stable) moment


def test_propulsion_models_and_validation():
    from flight_sim.propulsion import RocketThrust, ThrottleThrust

    jet = ThrottleThrust(
        max_thrust_n=1000.0, rho_ref_kgpm3=1.225, density_exponent=0.7, offset_z_m=0.5
    )
    assert jet.thrust_n(0.5, 1.225 / 2) == pytest.approx(500.0 * 0.5**0.7, rel=1e-12)
    assert jet.thrust_n(1.5, 1.225) == pytest.approx(1000.0)  # clipped to throttle_max
    assert jet.throttle_for_thrust(250.0, 1.225) == pytest.approx(0.25)
    with pytest.raises(ValueError, match="not reachable"):
        jet.throttle_for_thrust(2000.0, 1.225)
    for bad in (
        dict(max_thrust_n=-1.0),
        dict(max_thrust_n=1.0, density_exponent=3.0),
        dict(max_thrust_n=float("nan")),
        dict(max_thrust_n=1.0, throttle_min=0.8, throttle_max=0.2),
    ):
        with pytest.raises(ValueError):
            ThrottleThrust(**bad)
    with pytest.raises(ValueError, match="mass_flow"):
        RocketThrust(
            isp_s=250.0,
            mass_flow_min_kgps=2.0,
            mass_flow_max_kgps=1.0,
            exit_pressure_pa=1e5,
            exit_area_m2=0.01,
        )
    r = RocketThrust(
        isp_s=250.0,
        mass_flow_min_kgps=0.0,
        mass_flow_max_kgps=2.0,
        exit_pressure_pa=9.5e4,
        exit_area_m2=0.01,
        offset_z_m=0.1,
    )
    assert r.mass_flow_kgps(0.5) == pytest.approx(1.0)
    # vacuum (P_a = 0): F = q_e g0 ISP + P_e A_e
    assert r.thrust_n(1.0, 0.0) == pytest.approx(2.0 * 9.81 * 250.0 + 950.0)
