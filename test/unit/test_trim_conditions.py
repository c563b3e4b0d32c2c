"""General trim conditions (issue 13, deliverable 3): glide and fixed throttle, pull-up, turns and
sideslip for every aero model, the seed's linear estimate, and the options of the initial
condition, the scenario files and flight-analyze.

References
----------
* physics identities (hand derivations, exact up to the trim's 1e-8 residual): a glide at zero
  thrust flies γ = −atan(D/L); a wings-level pull-up has q = (n − cos γ) g/V and wind-axis load
  factor n; a steady level coordinated turn has |F_non-gravity| / (m g) = sqrt(1 + (V ω / g)²)
  (= 1/cos φ of the seed's small-angle form) and a centred ball (Y = 0); a steady sideslip
  balances the moments (L = M = N = 0);
* seed 001 "Linear Trim Estimation" (Cramer's rule), evaluated by hand on the 747 file's
  coefficients;
* seed 000 numerical application (missile at Mach 0.8, 500 m): α_eq = 3.4°, δm_eq = −3.3°
  (printed to 0.1°).
"""

import io
import json
import math

import numpy as np
import pytest

from flight_sim.initial_condition import InitialCondition
from flight_sim.simulator_declarations import INITIAL
from flight_sim.trim import TrimSpec, solve_trim, trim
from flight_sim.trim_linear import cramer_2x2, linear_trim
from flight_sim.vehicle import load_vehicle

V0, H0 = 235.9, 12192.0


@pytest.fixture(scope="module")
def b747():
    return load_vehicle("b747_cruise")


@pytest.fixture(scope="module")
def missile():
    return load_vehicle("missile_m08")


def _spec_for(plant, **kw):
    """The vehicle's seed condition: the 747 at Etkin's cruise, the missile at seed 000's."""
    if plant.name.startswith("missile"):
        return TrimSpec(airspeed_mps=0.8 * plant.atmosphere(500.0)[1], altitude_m=500.0, **kw)
    return TrimSpec(airspeed_mps=V0, altitude_m=H0, **kw)


def _wind_axis(plant, point):
    """(L, D) [N]: the non-gravity force in wind axes at β = 0 (lift up, drag back), thrust in."""
    force, _, _ = plant.forces_moments(np.array(point.state), point.controls)
    ca, sa = math.cos(point.alpha_rad), math.sin(point.alpha_rad)
    return force[0] * sa - force[2] * ca, -(force[0] * ca + force[2] * sa)


def _accelerations(plant, point):
    return plant.rhs(0.0, np.array(point.state), point.controls, np.empty(13))[7:13]


@pytest.fixture(params=["b747", "missile"])
def vehicle(request, b747, missile):
    return {"b747": b747, "missile": missile}[request.param]


# ---------------------------------------------------------------- glide and a fixed throttle
def test_idle_glide_flies_minus_atan_drag_over_lift(vehicle):
    """throttle = 0 frees γ: γ = −atan(D/L) at zero thrust (the missile's nozzle pressure thrust
    at zero throttle is in D here: the identity is for the total non-gravity force)."""
    point = trim(vehicle, _spec_for(vehicle, throttle=0.0))
    assert point.spec.solve_for == "gamma"
    assert point.controls[3] == 0.0
    lift, drag = _wind_axis(vehicle, point)
    assert point.gamma_rad == pytest.approx(-math.atan(drag / lift), abs=1e-9)
    assert point.gamma_rad < 0.0
    assert np.max(np.abs(_accelerations(vehicle, point))) < 1e-8


def test_747_idle_glide_against_its_polar(b747):
    """The 747 file's polar: C_L = W cos γ/(q̄ S), C_D = C_Dmin + K C_L² (α ≈ 0, δe ≈ 0 at this
    speed: the elevator's lift is 1e-4 of C_L), γ = −atan(C_D/C_L); 1e-3."""
    point = trim(b747, TrimSpec(airspeed_mps=V0, altitude_m=H0, throttle=0.0))
    qs = point.qbar_pa * 511.0
    gamma = point.gamma_rad
    for _ in range(5):
        cl = 2.83176e6 * math.cos(gamma) / qs
        gamma = -math.atan((0.0138461 + 0.0681478 * cl**2) / cl)
    assert point.gamma_rad == pytest.approx(gamma, rel=1e-3)


def test_steep_glide_names_the_throttle_limit_and_the_idle_glide(b747):
    """The issue's case: a −10° glide at cruise speed needs negative thrust; the reason names the
    limit and the γ the aircraft flies with the throttle held there."""
    idle = trim(b747, TrimSpec(airspeed_mps=V0, altitude_m=H0, throttle=0.0))
    r = solve_trim(b747, TrimSpec(airspeed_mps=V0, altitude_m=H0, gamma_rad=math.radians(-10.0)))
    assert not r.ok and r.point is None
    assert "throttle saturates at 0 (lower limit)" in r.reason
    assert f"gamma = {math.degrees(idle.gamma_rad):.2f} deg" in r.reason
    assert "--throttle 0" in r.reason


def test_fixed_throttle_frees_the_airspeed(b747):
    """throttle = 0, solve_for = airspeed: the speed of a −5° idle glide; trimming that speed with
    γ free gives −5° back, and D/L = tan 5°."""
    point = trim(
        b747,
        TrimSpec(
            airspeed_mps=V0,
            altitude_m=H0,
            gamma_rad=math.radians(-5.0),
            throttle=0.0,
            solve_for="airspeed",
        ),
    )
    assert point.gamma_rad == pytest.approx(math.radians(-5.0), abs=1e-9)
    assert point.airspeed_mps < V0  # slower than cruise: the polar's L/D rises
    lift, drag = _wind_axis(b747, point)
    assert drag / lift == pytest.approx(math.tan(math.radians(5.0)), rel=1e-8)
    back = trim(b747, TrimSpec(airspeed_mps=point.airspeed_mps, altitude_m=H0, throttle=0.0))
    assert back.gamma_rad == pytest.approx(math.radians(-5.0), abs=1e-7)


def test_unreachable_glide_angle_is_reported(b747):
    """No speed glides at −2° at idle (the 747's best L/D is 1/(2 sqrt(K C_Dmin)) = 16.3, 3.5°)."""
    r = solve_trim(
        b747,
        TrimSpec(
            airspeed_mps=V0,
            altitude_m=H0,
            gamma_rad=math.radians(-2.0),
            throttle=0.0,
            solve_for="airspeed",
        ),
    )
    assert not r.ok and "solving for airspeed" in r.reason


# ---------------------------------------------------------------- pull-up, turn, sideslip
@pytest.mark.parametrize("n, gamma_deg", [(1.5, 0.0), (2.0, 3.0), (0.5, 0.0)])
def test_pull_up_has_its_load_factor_and_pitch_rate(vehicle, n, gamma_deg):
    """(The 747 reaches n = 2 at γ = 10° only beyond full throttle: γ = 5.5° at full throttle.)"""
    gamma = math.radians(gamma_deg)
    point = trim(vehicle, _spec_for(vehicle, load_factor=n, gamma_rad=gamma))
    g = vehicle.g_mps2
    q = point.euler_state[10]
    assert q == pytest.approx((n - math.cos(gamma)) * g / point.airspeed_mps, rel=1e-12)
    assert point.phi_rad == pytest.approx(0.0, abs=1e-9)
    lift, _ = _wind_axis(vehicle, point)
    assert lift / (vehicle.mass_props.mass_kg * g) == pytest.approx(n, rel=1e-7)
    assert np.max(np.abs(_accelerations(vehicle, point))) < 1e-8


@pytest.mark.parametrize("bank_deg", [20.0, 40.0])
def test_coordinated_turn_identities_for_every_model(vehicle, bank_deg):
    """|F|/(m g) = sqrt(1 + (V ω/g)²) exactly for a level steady turn; the seed's ω = g tan φ / V
    and n = 1/cos φ to its small-angle accuracy (5e-3, as test_trim.py); the ball centred."""
    phi = math.radians(bank_deg)
    point = trim(vehicle, _spec_for(vehicle, bank_rad=phi))
    g, v, w = vehicle.g_mps2, point.airspeed_mps, point.turn_rate_radps
    force, _, _ = vehicle.forces_moments(np.array(point.state), point.controls)
    weight = vehicle.mass_props.mass_kg * g
    assert np.linalg.norm(force) / weight == pytest.approx(math.hypot(1.0, v * w / g), rel=1e-7)
    assert abs(force[1]) < 1e-6 * weight
    assert w == pytest.approx(g * math.tan(phi) / v, rel=5e-3)
    assert np.linalg.norm(force) / weight == pytest.approx(1.0 / math.cos(phi), rel=5e-3)


def test_steady_sideslip_balances_the_moments(vehicle):
    beta = math.radians(0.5)
    point = trim(vehicle, _spec_for(vehicle, sideslip_rad=beta))
    assert point.beta_rad == pytest.approx(beta, abs=1e-12)
    _, moment, _ = vehicle.forces_moments(np.array(point.state), point.controls)
    force, _, _ = vehicle.forces_moments(np.array(point.state), point.controls)
    scale = point.qbar_pa * 100.0  # any moment scale of the vehicle's size: q̄ · 100 m³
    assert np.max(np.abs(moment)) < 1e-7 * scale
    # Y + m g cos θ sin φ = 0 (seed 001, steady sideslip, the side-force balance).
    g_y = vehicle.g_mps2 * math.cos(point.theta_rad) * math.sin(point.phi_rad)
    assert force[1] / vehicle.mass_props.mass_kg == pytest.approx(-g_y, rel=1e-7)


def test_bad_trim_specs_are_refused(b747):
    with pytest.raises(ValueError, match="frees gamma or the airspeed"):
        TrimSpec(airspeed_mps=V0, altitude_m=H0, throttle=0.0, solve_for="throttle")
    with pytest.raises(ValueError, match="needs a fixed throttle"):
        TrimSpec(airspeed_mps=V0, altitude_m=H0, solve_for="gamma")
    with pytest.raises(ValueError, match="pull-up"):
        TrimSpec(airspeed_mps=V0, altitude_m=H0, load_factor=2.0, bank_rad=0.3)
    with pytest.raises(ValueError, match="load_factor"):
        TrimSpec(airspeed_mps=V0, altitude_m=H0, load_factor=-1.0)
    with pytest.raises(ValueError, match="throttle"):
        TrimSpec(airspeed_mps=V0, altitude_m=H0, throttle=1.5)
    with pytest.raises(ValueError, match="altitude_m"):
        TrimSpec(airspeed_mps=V0, altitude_m=90_000.0)  # above US76


# ---------------------------------------------------------------- the linear estimate
def test_linear_trim_is_the_seed_formula_on_the_747_file(b747):
    """Seed 001's Cramer's rule on the file's coefficients at 200 m/s: C_L,trim = W/(q̄ S),
    α = (C_m0 C_Lδe + C_mδe (C_L,trim − C_L0)) / Δ, δe = −(C_m0 C_Lα + C_mα (C_L,trim − C_L0)) / Δ
    (C_L0 and C_m0 with the Mach terms at this Mach); 1e-7 (central differences of a linear
    model)."""
    spec = TrimSpec(airspeed_mps=200.0, altitude_m=H0)
    est = linear_trim(b747, spec)
    rho, a, _ = b747.atmosphere(H0)
    dm = 200.0 / a - 0.7994724
    cl0 = 0.65406718 + 0.132588 * dm
    cm0 = 0.0 + 0.130461 * dm
    cl_a, cl_de, cm_a, cm_de = 4.877, 0.3648, -1.023, -1.444
    cl_trim = 2.83176e6 / (0.5 * rho * 200.0**2 * 511.0)
    delta = cl_a * cm_de - cl_de * cm_a
    alpha = (cm0 * cl_de + cm_de * (cl_trim - cl0)) / delta
    de = -(cm0 * cl_a + cm_a * (cl_trim - cl0)) / delta
    assert est.alpha_rad == pytest.approx(alpha, rel=1e-7)
    assert est.elevator_rad == pytest.approx(de, rel=1e-7)
    assert cramer_2x2(cl_a, cl_de, cm_a, cm_de, cl_trim - cl0, -cm0)[:2] == pytest.approx(
        (alpha, de), rel=1e-14
    )


def test_linear_trim_of_the_missile_matches_seed_000(missile):
    """Seed 000: α_eq = 3.4°, δm_eq = −3.3° (printed to 0.1°: tolerance 0.05° plus the linear
    estimate's neglect of the polar in C_N, measured 0.04°: 0.1°)."""
    est = linear_trim(missile, _spec_for(missile))
    assert math.degrees(est.alpha_rad) == pytest.approx(3.4, abs=0.1)
    assert math.degrees(est.elevator_rad) == pytest.approx(-3.3, abs=0.1)


@pytest.mark.parametrize(
    "kw",
    [
        {"bank_rad": math.radians(30.0)},
        {"load_factor": 1.5},
        {"gamma_rad": math.radians(3.0)},
        {"throttle": 0.0},
    ],
)
def test_linear_estimate_is_near_the_nonlinear_trim(vehicle, kw):
    """The estimate is a first answer: within 0.15° of the nonlinear α, δe, γ and 0.01 of its
    throttle at these conditions (measured: 0.07°, 0.05°)."""
    spec = _spec_for(vehicle, **kw)
    est, point = linear_trim(vehicle, spec), trim(vehicle, spec)
    tol = math.radians(0.15)
    assert est.alpha_rad == pytest.approx(point.alpha_rad, abs=tol)
    assert est.elevator_rad == pytest.approx(point.controls[0], abs=tol)
    assert est.gamma_rad == pytest.approx(point.gamma_rad, abs=tol)
    assert est.throttle == pytest.approx(point.controls[3], abs=0.01)


# ---------------------------------------------------------------- initial condition, scenario, CLI
def test_initial_condition_from_the_declared_parameters(b747):
    """The simulator node's parameter values (declared defaults, then a glide and a turn by rate)
    make the InitialCondition the plant trims."""
    defaults = {s.param: s.param_default() for s in INITIAL}
    assert repr(InitialCondition.from_parameters(defaults)) == repr(InitialCondition())
    glide = dict(defaults, **{"initial.throttle": 0.0})
    ic = InitialCondition.from_parameters(glide)
    x0, u0 = b747.initial_state_and_inputs(ic)
    idle = trim(b747, TrimSpec(airspeed_mps=V0, altitude_m=H0, throttle=0.0))
    assert u0[3] == 0.0
    assert np.allclose(x0[3:], idle.state[3:], atol=1e-9)
    turn = dict(defaults, **{"initial.turn_rate_degps": 1.0})
    x0, _ = b747.initial_state_and_inputs(InitialCondition.from_parameters(turn))
    assert x0[12] > 0.0  # r of a right turn
    with pytest.raises(ValueError, match="not both"):
        InitialCondition(bank_rad=0.2, turn_rate_radps=0.01)
    with pytest.raises(ValueError, match="solve_for"):
        InitialCondition(solve_for="speed")


def test_scenario_initial_section_takes_the_trim_keys(tmp_path):
    from flight_sim.scenario.loading import load_scenario

    path = tmp_path / "glide.yaml"
    path.write_text(
        "name: glide\nvehicle: b747_cruise\nduration_s: 1.0\n"
        "simulator:\n  initial: {kind: trim, throttle: 0.0, solve_for: gamma, "
        "turn_rate_degps: 0.5, sideslip_deg: 0.0, load_factor: 1.0}\n"
    )
    params = dict(load_scenario(str(path)).simulator_parameters)
    assert params["initial.throttle"] == 0.0
    assert params["initial.solve_for"] == "gamma"
    assert params["initial.turn_rate_degps"] == 0.5
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "name: bad\nvehicle: b747_cruise\nduration_s: 1.0\n"
        "simulator:\n  initial: {kind: trim, load_factor: 20.0}\n"
    )
    from flight_sim.config import ConfigError

    with pytest.raises(ConfigError, match="load_factor"):
        load_scenario(str(bad))


def _cli(*argv):
    from flight_apps import analyze

    out = io.StringIO()
    return analyze.main(list(argv), out=out), out.getvalue()


def test_cli_trim_options_and_linear_estimate(capsys):
    rc, text = _cli("trim", "--vehicle", "b747_cruise", "--throttle", "0", "--json")
    assert rc == 0
    doc = json.loads(text)
    lift_over_drag_glide = doc["gamma_deg"]
    assert -4.0 < lift_over_drag_glide < -3.5
    assert doc["solve_for"] == "gamma" and doc["controls"]["throttle"] == 0.0
    assert doc["linear_estimate"]["gamma_deg"] == pytest.approx(doc["gamma_deg"], abs=0.15)
    rc_deg, deg = _cli("trim", "--vehicle", "b747_cruise", "--gamma-deg", "2", "--json")
    rc_rad, rad = _cli(
        "trim", "--vehicle", "b747_cruise", "--gamma-rad", str(math.radians(2.0)), "--json"
    )
    assert rc_deg == rc_rad == 0
    assert json.loads(deg)["controls"] == pytest.approx(json.loads(rad)["controls"], rel=1e-9)
    rc, _ = _cli("trim", "--vehicle", "b747_cruise", "--gamma-deg", "70")
    assert rc == 2
    assert "--gamma-deg must be >= -60 and <= 60 deg" in capsys.readouterr().err
    rc, text = _cli("trim", "--vehicle", "b747_cruise", "--bank-deg", "30", "--method", "linear")
    assert rc == 0 and "Cramer" in text
    rc, text = _cli(
        "modes", "--vehicle", "b747_cruise", "--airspeed", "230", "--load-factor", "1.2"
    )
    assert rc == 0 and "pull-up n = 1.200" in text


def _vehicle_file(tmp_path, nominal_extra):
    import yaml

    from flight_sim.vehicle import vehicle_path

    data = yaml.safe_load(open(vehicle_path("b747_cruise")).read())
    data["nominal"].update(nominal_extra)
    path = tmp_path / "b747_variant.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


def test_vehicle_file_nominal_flight_path_is_the_default_trim(tmp_path, b747):
    """A vehicle file's ``nominal`` section may give the flight-path group (an idle glide here):
    trim(plant), the simulator's default initial condition and flight-analyze use it; an option
    or an initial-condition value of the group replaces it."""
    path = _vehicle_file(tmp_path, {"throttle": 0.0})
    plant = load_vehicle(path)
    idle = trim(b747, TrimSpec(airspeed_mps=V0, altitude_m=H0, throttle=0.0))
    assert trim(plant).gamma_rad == pytest.approx(idle.gamma_rad, abs=1e-9)
    x0, u0 = plant.initial_state_and_inputs(InitialCondition())
    assert u0[3] == 0.0 and np.allclose(x0[3:], idle.state[3:], atol=1e-9)
    _, u_level = plant.initial_state_and_inputs(InitialCondition(flight_path_rad=0.01))
    assert u_level[3] > 0.2  # γ given: the throttle is solved for again
    rc, text = _cli("trim", "--vehicle", path, "--json")
    assert rc == 0 and json.loads(text)["gamma_deg"] == pytest.approx(
        math.degrees(idle.gamma_rad), abs=1e-6
    )
    rc, text = _cli("trim", "--vehicle", path, "--gamma-deg", "0", "--json")
    assert rc == 0 and json.loads(text)["gamma_deg"] == pytest.approx(0.0, abs=1e-9)


def test_vehicle_file_nominal_flight_path_is_checked(tmp_path):
    from flight_sim.config import ConfigError

    with pytest.raises(ConfigError) as info:
        load_vehicle(_vehicle_file(tmp_path, {"solve_for": "airspeed"}))
    assert info.value.key == "nominal" and "needs a fixed throttle" in str(info.value)
    with pytest.raises(ConfigError) as info:
        load_vehicle(_vehicle_file(tmp_path, {"gamma_deg": 75.0}))
    assert info.value.key == "nominal.gamma_deg" and "out of range" in str(info.value)
