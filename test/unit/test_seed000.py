"""Seed 000 equilibrium algorithm and analytic derivatives against the seed's numerical
application.

Reference values: seed 000 ("Control of aircraft", numerical application, 1000 kg, Mach 0.8, 500
m): V_eq = 271 m/s, Q = 42 879 Pa, C_z,eq = 1.71, δm,eq = −3.3°, α_eq = 3.4°, C_x,eq = 0.35, F_eq =
1986 N; X_V = 0.015 (A: 0.0146), X_α = 0.0011, X_γ = 0.036 (A: 0.0362), Z_V = 0.072 (A: 0.0716),
Z_α = 0.788 (A: 0.7884), Z_δm = 0.180 (B: 0.1798), m_q = −0.781 (A: −0.7808); printed m_α =
−13.226, m_δm = −13.736.
"""

import math

import numpy as np
import pytest

from flight_sim import seed000, seed000_trim
from flight_sim.atmosphere import us76_scalar
from flight_sim.vehicle import load_vehicle

SEED_RHO = 1.170  # seed 000 table, "Air density" at 500 m


@pytest.fixture(scope="module")
def vehicle():
    return seed000.load_seed000_vehicle("missile_m08", mach=0.8)


@pytest.fixture(scope="module")
def trim_seed_rho(vehicle):
    return vehicle.trim(0.8, 500.0, rho_override_kgpm3=SEED_RHO)


@pytest.fixture(scope="module")
def trim_us76(vehicle):
    return vehicle.trim(0.8, 500.0, rho_override_kgpm3=None)


def test_trim_with_seed_density_matches_printed_values(trim_seed_rho):
    t = trim_seed_rho
    assert t.density_source == "override" and t.rho_kgpm3 == SEED_RHO
    # Printed precision: 271 m/s, C_z 1.71, delta_m -3.3 deg, alpha 3.4 deg, C_x 0.35 (rounding
    # half-units).
    assert abs(t.airspeed_mps - 271.0) <= 0.5
    assert abs(t.cz - 1.71) <= 0.005
    assert abs(math.degrees(t.deltam_rad) - (-3.3)) <= 0.05
    assert abs(math.degrees(t.alpha_rad) - 3.4) <= 0.05
    assert abs(t.cx - 0.35) <= 0.005
    # Q and F: the seed's own Q = 42 879 Pa needs rho V^2 = 85 758 (rho = 1.1705 with its V =
    # 270.68 m/s), and its F = 1986 N is 0.13 % below Q S C_x / cos(alpha) evaluated with its own Q
    # (1988.6 N): docs/seed000_findings.md.  Tolerances 0.05 % (Q) and 0.2 % (F) cover these
    # printed-value slips.
    assert t.qbar_pa == pytest.approx(42879.0, rel=5e-4)
    assert t.thrust_n == pytest.approx(1986.0, rel=2e-3)


def test_trim_with_us76_is_about_0p3_percent_lower(trim_us76):
    t = trim_us76
    assert t.density_source == "US76"
    assert t.rho_kgpm3 == pytest.approx(1.1673, abs=1e-4)  # US76 Table I, 500 m: 1.1673 kg/m^3
    assert t.qbar_pa == pytest.approx(42879.0, rel=5e-3)
    assert t.thrust_n == pytest.approx(1986.0, rel=5e-3)
    assert t.qbar_pa < 42879.0  # lower density, lower Q (seed used 1.170 > 1.1673)
    assert abs(math.degrees(t.deltam_rad) - (-3.3)) <= 0.05
    assert abs(math.degrees(t.alpha_rad) - 3.4) <= 0.05
    assert t.airspeed_mps == pytest.approx(0.8 * us76_scalar(500.0)[3], rel=1e-12)


def test_trim_is_an_exact_equilibrium_of_the_6dof_plant(vehicle, trim_seed_rho):
    plant = load_vehicle("missile_m08").with_density_override(SEED_RHO)
    t = trim_seed_rho
    tau = plant.propulsion.throttle_for_thrust(t.thrust_n, t.pressure_pa)
    x, u = seed000.trim_state_13(t, tau)
    xdot = plant.rhs(0.0, x, u, np.empty(13))
    # accelerations (u, v, w dot) and angular accelerations vanish to round-off
    assert np.max(np.abs(xdot[7:13])) < 1e-9


def test_analytic_derivatives_match_printed_entries(vehicle, trim_seed_rho):
    d = vehicle.derivatives(trim_seed_rho)
    # Printed 4-digit matrix entries; tolerance: half a unit of the last printed digit plus 0.1 %.
    printed = {
        "x_v": 0.0146,
        "x_alpha": 0.0011,
        "x_gamma": 0.0362,
        "z_v": 0.0716,
        "z_alpha": 0.7884,
        "z_deltam": 0.1798,
        "m_q": -0.7808,
    }
    for key, ref in printed.items():
        assert getattr(d, key) == pytest.approx(
            ref, abs=0.5 * 10 ** (math.floor(math.log10(abs(ref))) - 2) + 1e-3 * abs(ref)
        ), key
    assert d.v_eq_mps == pytest.approx(270.6795, rel=2e-4)  # A[z, gamma] printed = V_eq


def test_printed_m_alpha_and_m_deltam_are_the_table_values_times_l_ref(vehicle, trim_seed_rho):
    """The finding of docs/seed000_findings.md: from the table, m_α ≈ −32.26 and m_δm ≈ −33.51;
    the seed prints −13.226 and −13.736, the same numbers times ℓ_ref = 0.41."""
    d = vehicle.derivatives(trim_seed_rho)
    l_ref = vehicle.aero.params.l_ref_m
    assert d.m_alpha == pytest.approx(-32.26, rel=2e-3)
    assert d.m_deltam == pytest.approx(-33.51, rel=2e-3)
    assert d.m_alpha * l_ref == pytest.approx(-13.226, rel=2e-3)
    assert d.m_deltam * l_ref == pytest.approx(-13.736, rel=2e-3)


def test_complete_derivative_differs_from_seed_formula_by_the_rotation_terms(
    vehicle, trim_seed_rho
):
    t = trim_seed_rho
    seed = vehicle.derivatives(t, complete=False)
    full = vehicle.derivatives(t, complete=True)
    p = vehicle.aero.params
    # Extra C_N_alpha term C_x cos a - C_z sin a and the fin term (Y - X)/l dC_Ndm/da dm
    # (derivation in seed000.py)
    extra_cn = t.cx * math.cos(t.alpha_rad) - t.cz * math.sin(t.alpha_rad)
    k = t.qbar_pa * p.s_ref_m2 * p.l_ref_m / vehicle.iyy_kgm2
    dcndm_da = (
        2 * p.k_polar * p.cz_alpha * p.cz_deltam * math.sin(t.alpha_rad)
        + t.cx_deltam * math.cos(t.alpha_rad)
        - p.cz_deltam * math.sin(t.alpha_rad)
    )
    expected = k * (
        p.x_m / p.l_ref_m * extra_cn + (p.y_m - p.x_m) / p.l_ref_m * dcndm_da * t.deltam_rad
    )
    assert full.m_alpha - seed.m_alpha == pytest.approx(expected, rel=1e-9)
    assert abs(full.m_alpha / seed.m_alpha - 1.0) < 0.012  # about 0.9 %, documented
    assert full.m_deltam == pytest.approx(seed.m_deltam, rel=1e-4)


def test_state_space_layout_matches_seed(vehicle, trim_seed_rho):
    d = vehicle.derivatives(trim_seed_rho)
    a, b = seed000.state_space(d)
    assert a.shape == (6, 6) and b.shape == (6, 1)
    assert a[0, 1] == -d.x_gamma and a[2, 3] == 1.0 and a[4, 3] == 1.0 and a[5, 1] == d.v_eq_mps
    assert a[2, 2] == -a[1, 2] and b[2, 0] == -b[1, 0]
    assert np.all(a[:, 4] == 0.0) and np.all(a[:, 5] == 0.0)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(mach=-0.8, altitude_m=500.0), "must be > 0"),
        (dict(mach=float("nan"), altitude_m=500.0), "must be finite"),
        (dict(mach=0.8, altitude_m=500.0, rho_override_kgpm3=-1.0), "rho_override"),
    ],
)
def test_bad_trim_inputs_raise_clear_errors(vehicle, kwargs, message):
    with pytest.raises(ValueError, match=message):
        seed000_trim.trim_level(vehicle.aero, vehicle.mass_kg, **kwargs)


def test_trim_outside_validity_range_is_reported():
    plant = load_vehicle("missile_m08")
    sv = seed000.Seed000Vehicle.from_plant(plant)
    # Mach 0.3 needs alpha ~ 38 deg: beyond the file's +-15 deg validity range
    with pytest.raises(ValueError, match="validity range"):
        seed000_trim.trim_level(sv.aero, sv.mass_kg, 0.3, 500.0, validity=plant.validity)
