"""General numerical trim of the full nonlinear model (flight_sim.trim).

References: seed 001 ("Coordinated Turn": tan φ = ω u0/g, n = sec φ; "Steady Sideslip": Etkin's
Piper Cherokee example δr/β = 0.303, δa/β = −2.96, φ/β = 0.104), seed 000 numerical application
(missile, V_eq = 271 m/s, α_eq = 3.4°, δm_eq = −3.3°, F_eq = 1986 N, Q = 42,879 Pa), Etkin's 747
data (../shared/reference/b747_etkin.yaml).
"""

import dataclasses
import math

import numpy as np
import pytest

from flight_sim import rigid_body
from flight_sim.fixed_wing import FixedWingPlant
from flight_sim.trim import (
    TrimError,
    TrimPoint,
    TrimSpec,
    solve_trim,
    steady_sideslip_ratios,
    trim,
)
from flight_sim.vehicle import load_vehicle

V0, H0 = 235.9, 12192.0  # 747 reference condition (Etkin)
W_747 = 2.83176e6  # N (reference file)


@pytest.fixture(scope="module")
def b747():
    return load_vehicle("b747_cruise")


def _rhs(plant, point):
    return plant.rhs(0.0, np.array(point.state), point.controls, np.empty(13))


def test_level_trim_is_an_equilibrium_with_the_analytic_throttle(b747):
    point = trim(b747, airspeed_mps=V0, altitude_m=H0)
    xdot = _rhs(b747, point)
    assert np.max(np.abs(xdot[7:13])) < 1e-8
    # Thrust = drag = C_D0 qbar S with C_D0 = 0.043 (Etkin) and T_max = 0.3 W (course files):
    # throttle = 0.043 / (0.3 C_W0) = 0.043 / (0.3 * 0.65407).
    assert point.controls[3] == pytest.approx(0.043 / (0.3 * 0.65407), rel=1e-4)
    assert point.load_factor == pytest.approx(1.0, abs=1e-6)
    assert isinstance(point, TrimPoint)
    with pytest.raises(dataclasses.FrozenInstanceError):
        point.alpha_rad = 1.0
    with pytest.raises(ValueError):
        point.controls[0] = 1.0  # arrays are read-only


def test_climb_and_descent(b747):
    """Steady climb: L = W cos γ, T = D + W sin γ (thrust along x, α ≈ 0)."""
    for gamma_deg in (3.0, -1.5):
        g = math.radians(gamma_deg)
        point = trim(b747, airspeed_mps=V0, altitude_m=H0, gamma_rad=g)
        assert point.gamma_rad == pytest.approx(g, abs=1e-9)
        assert point.theta_rad - point.alpha_rad == pytest.approx(g, abs=1e-9)
        qs = point.qbar_pa * 511.0
        cl = W_747 * math.cos(g) / qs
        # The model's own polar (vehicle file: C_Dmin, K) evaluated at that C_L, plus W sin γ.
        cd = 0.0138461 + 0.0681478 * cl**2
        thrust = qs * cd + W_747 * math.sin(g)
        assert point.controls[3] * 849528.0 == pytest.approx(thrust, rel=2e-3)
        ned_velocity_down = (
            rigid_body.frames.dcm_ned_from_frd(point.state[3:7]) @ point.state[7:10]
        )[2]
        assert -ned_velocity_down == pytest.approx(V0 * math.sin(g), rel=1e-8)


@pytest.mark.parametrize("bank_deg", [15.0, 30.0, 45.0])
def test_coordinated_turn_by_bank(b747, bank_deg):
    """Seed 001: tan φ = ω u0 / g and n = sec φ, derived with θ and α small (errors of order α² ≈
    0.3 % at 45°: tolerance 0.5 %); and the exact lateral balance of the body-axis EOM (v̇ = 0, Y =
    0): r u − p w = g cos θ sin φ with p = −ω sin θ, r = ω cos φ cos θ."""
    phi = math.radians(bank_deg)
    point = trim(b747, airspeed_mps=V0, altitude_m=H0, bank_rad=phi)
    assert point.phi_rad == pytest.approx(phi)
    u0 = point.euler_state[6]
    assert math.tan(phi) == pytest.approx(point.turn_rate_radps * u0 / 9.81, rel=5e-3)
    assert point.load_factor == pytest.approx(1.0 / math.cos(phi), rel=5e-3)
    # Coordinated: body rates are the turn rate projected, and no aerodynamic side force.
    p, q, r = point.euler_state[9:12]
    w = point.turn_rate_radps
    th = point.theta_rad
    assert (p, q, r) == pytest.approx(
        (-w * math.sin(th), w * math.sin(phi) * math.cos(th), w * math.cos(phi) * math.cos(th))
    )
    force, _, _ = b747.forces_moments(np.array(point.state), point.controls)
    assert abs(force[1]) < 1e-6 * W_747
    u, w = point.euler_state[6], point.euler_state[8]
    assert r * u - p * w == pytest.approx(9.81 * math.cos(th) * math.sin(phi), rel=1e-8)
    assert np.max(np.abs(_rhs(b747, point)[7:13])) < 1e-8


def test_coordinated_turn_by_rate_matches_bank(b747):
    by_bank = trim(b747, airspeed_mps=V0, altitude_m=H0, bank_rad=math.radians(20.0))
    by_rate = trim(b747, airspeed_mps=V0, altitude_m=H0, turn_rate_radps=by_bank.turn_rate_radps)
    assert by_rate.phi_rad == pytest.approx(math.radians(20.0), abs=1e-8)
    assert np.allclose(by_rate.controls, by_bank.controls, atol=1e-8)


def test_seed_steady_sideslip_example():
    """Seed 001 (Etkin eq. 7.8,4, Piper Cherokee, u0 = 112.3 ft/s): δr/β = .303, δa/β = −2.96, φ/β
    = .104.

    The seed prints the matrix [[280.7, 0, 2400], [755.7, −3821.9, 0], [−3663.5, 359, 0]] and the
    right-hand side [2.991, 102.93, −19.394] v = −[Y_v, L_v, N_v] v.  Solving that printed system
    gives 0.3040 for the printed .303 (the printed matrix is rounded): tolerance 0.5 %."""
    dr, da, phi = steady_sideslip_ratios(
        y_v=-2.991,
        l_v=-102.93,
        n_v=19.394,
        y_dr=280.7,
        l_dr=755.7,
        n_dr=-3663.5,
        l_da=-3821.9,
        n_da=359.0,
        mg=2400.0,
        u0=112.3,
    )
    assert dr == pytest.approx(0.303, rel=0.005)
    assert da == pytest.approx(-2.96, rel=0.005)
    assert phi == pytest.approx(0.104, rel=0.005)


def test_747_nonlinear_sideslip_tends_to_the_linear_solve(b747):
    """Nonlinear trim at β = 0.2° vs the seed's linear solve with Etkin's dimensional derivatives
    (SI, reference file lateral_dim_SI; control derivatives = q̄ S b C from the reference file's
    Etkin values)."""
    beta = math.radians(0.2)
    point = trim(b747, airspeed_mps=V0, altitude_m=H0, sideslip_rad=beta)
    qs = 0.5 * 0.3045 * V0**2 * 511.0
    b = 59.64
    dr, da, phi = steady_sideslip_ratios(
        y_v=-1.61e4,
        l_v=-3.062e5,
        n_v=2.131e5,
        y_dr=qs * 0.1146,
        l_dr=qs * b * 6.976e-3,
        n_dr=qs * b * -0.1257,
        l_da=qs * b * -1.368e-2,
        n_da=qs * b * -1.973e-4,
        mg=W_747,
        u0=V0,
    )
    assert point.controls[2] / beta == pytest.approx(dr, rel=0.01)
    assert point.controls[1] / beta == pytest.approx(da, rel=0.01)
    assert point.phi_rad / beta == pytest.approx(phi, rel=0.01)
    assert point.beta_rad == pytest.approx(beta, abs=1e-12)


def test_unreachable_trims_give_reasons_not_points(b747):
    r = solve_trim(b747, TrimSpec(airspeed_mps=V0, altitude_m=H0, gamma_rad=math.radians(-10.0)))
    assert not r.ok and r.point is None
    assert "throttle saturates at 0 (lower limit)" in r.reason
    r = solve_trim(b747, TrimSpec(airspeed_mps=150.0, altitude_m=H0))
    assert not r.ok and "alpha" in r.reason and "outside" in r.reason
    r = solve_trim(b747, TrimSpec(airspeed_mps=290.0, altitude_m=H0))
    assert not r.ok and "Mach" in r.reason
    # A 747 whose elevator can move only ±0.5°: a 30° banked turn needs about −1.1°.
    act = b747.actuators
    tight = dataclasses.replace(
        act,
        lower=(math.radians(-0.5),) + act.lower[1:],
        upper=(math.radians(0.5),) + act.upper[1:],
    )
    plant = FixedWingPlant(
        name="tight",
        mass_props=b747.mass_props,
        aero=b747.aero,
        propulsion=b747.propulsion,
        actuators=tight,
        validity=b747.validity,
        g_mps2=b747.g_mps2,
        density_override_kgpm3=b747.density_override_kgpm3,
    )
    r = solve_trim(plant, TrimSpec(airspeed_mps=V0, altitude_m=H0, bank_rad=math.radians(30.0)))
    assert not r.ok and "elevator saturates at -0.5 deg (lower limit)" in r.reason
    with pytest.raises(TrimError, match="elevator saturates"):
        trim(plant, airspeed_mps=V0, altitude_m=H0, bank_rad=math.radians(30.0))


def test_bad_specs_are_refused():
    with pytest.raises(ValueError, match="airspeed_mps"):
        TrimSpec(airspeed_mps=-1.0, altitude_m=0.0)
    with pytest.raises(ValueError, match="not both"):
        TrimSpec(airspeed_mps=100.0, altitude_m=0.0, bank_rad=0.1, turn_rate_radps=0.01)
    with pytest.raises(ValueError, match="sideslip"):
        TrimSpec(airspeed_mps=100.0, altitude_m=0.0, bank_rad=0.1, sideslip_rad=0.01)
    with pytest.raises(ValueError, match="finite"):
        TrimSpec(airspeed_mps=float("nan"), altitude_m=0.0)


def test_missile_trim_matches_seed_000():
    """Seed 000 numerical application with the general 6-DOF trim (US76: Q and F ≈ 0.3 % below the
    seed's, which used ρ = 1.170; tolerance 0.5 %, angles at the printed 0.1°)."""
    plant = load_vehicle("missile_m08")
    _, a, _ = plant.atmosphere(500.0)
    point = trim(plant, airspeed_mps=0.8 * a, altitude_m=500.0)
    assert point.airspeed_mps == pytest.approx(271.0, abs=0.5)
    assert point.qbar_pa == pytest.approx(42879.0, rel=0.005)
    assert math.degrees(point.alpha_rad) == pytest.approx(3.4, abs=0.05)
    assert math.degrees(point.controls[0]) == pytest.approx(-3.3, abs=0.05)
    thrust = plant.propulsion.thrust_n(
        point.controls[3], plant.air_data(np.array(point.state)).pressure_pa
    )
    assert thrust == pytest.approx(1986.0, rel=0.005)
    assert np.max(np.abs(_rhs(plant, point)[7:13])) < 1e-8


def test_spec_from_mach_and_reason_names_the_mach():
    """Seed 000: Mach 0.8 at 500 m is V_eq = 271 m/s (US76 a = 338.37 m/s); a failed trim says its
    Mach."""
    from flight_sim.trim import spec_from_mach

    plant = load_vehicle("missile_m08")
    spec = spec_from_mach(plant, 0.8, 500.0)
    assert spec.airspeed_mps == pytest.approx(271.0, abs=0.5)
    r = solve_trim(plant, spec_from_mach(plant, 0.3, 500.0))
    assert not r.ok and "(Mach 0.300)" in r.reason
