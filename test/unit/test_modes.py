"""Modal analysis against the seeds' printed modes.

Sources:
* seed 000 (reduced 4-state model of the printed matrix; ``damp(Ar)``): short period
  −0.785 ± 3.64i, ξ 0.211, 3.72 rad/s; phugoid −7.26e−3 ± 4.93e−2i, ξ 0.146, 0.0498 rad/s; 2×2
  phugoid ω_op = 0.0509 rad/s, ξ_op = 0.1438; 2×2 short period ω_af = 3.7204, ξ_af = 0.2109;
  ``rank(ctrb) = 4``.
* seed 001 (Boeing 747, Etkin & Reid): A_lon, A_lat as printed; λ_sp = −0.372 ± 0.888i (ζ 0.387,
  ω 0.962), λ_ph = −3.29e−3 ± 6.72e−2i (ζ 0.0489, ω 0.0673); S.P. approx −0.371 ± 0.889i;
  2×2 phugoid −3.43e−3 ± 6.11e−2i (ζ 0.0561, ω 0.0612); Lanchester T = 107 s vs full 93 s;
  lateral −0.0073, −0.562, −0.033 ± 0.947i; roll approx L_p = −0.434; spiral 2×2 −0.0296, −E/D
  −0.00725; dutch roll 2×2 −0.1008 ± 0.9157i; spiral τ = 137 s; phasors (Δθ = 1): short period
  û = 0.016 ± 0.024i, ŵ = 1.02 ± 0.36i; phugoid |û| 0.62 ∠92°, |ŵ| 0.036 ∠83°, |q| 0.067 ∠93°;
  roll mode (Δφ = 1) v̂ = −0.0198, r = 0.0316, ψ = −0.0562.
"""

import math

import numpy as np
import pytest

from flight_control.analysis import modes as M
from flight_control.analysis.linear_model import LinearModel, as_linear_model, load_model

A_LON_747 = [
    [-0.006868, 0.01395, 0.0, -32.2],
    [-0.09055, -0.3151, 773.98, 0.0],
    [0.0001187, -0.001026, -0.4285, 0.0],
    [0.0, 0.0, 1.0, 0.0],
]
A_LAT_747 = [
    [-0.0558, 0.0, -774.0, 32.2],
    [-0.003865, -0.4342, 0.4136, 0.0],
    [0.001086, -0.006112, -0.1458, 0.0],
    [0.0, 1.0, 0.0, 0.0],
]
FT = 0.3048


@pytest.fixture(scope="module")
def seed4():
    return load_model("seed000_printed").submodel(["V_rel", "gamma_rad", "alpha_rad", "q_radps"])


@pytest.fixture(scope="module")
def lon747():
    return LinearModel(
        np.array(A_LON_747),
        np.zeros((4, 1)),
        None,
        None,
        ("u_mps", "w_mps", "q_radps", "theta_rad"),
        ("ft/s", "ft/s", "rad/s", "rad"),
        ("elevator",),
        airspeed_mps=774.0,
        g_mps2=32.2,
        name="747 lon (seed 001, English units)",
    )


@pytest.fixture(scope="module")
def lat747():
    # augmented with psi_dot = r (seed 001 "Augmented state space", theta0 = 0)
    a = np.zeros((5, 5))
    a[:4, :4] = A_LAT_747
    a[4, 2] = 1.0
    return LinearModel(
        a,
        np.zeros((5, 1)),
        None,
        None,
        ("v_mps", "p_radps", "r_radps", "phi_rad", "psi_rad"),
        ("ft/s", "rad/s", "rad/s", "rad", "rad"),
        ("aileron",),
        airspeed_mps=774.0,
        g_mps2=32.2,
    )


def test_seed000_printed_modes(seed4):
    ms = M.modes(seed4)
    assert [m.name for m in ms] == ["short period", "phugoid"]
    sp, ph = ms
    assert sp.wn_radps == pytest.approx(3.72, abs=0.005) and sp.zeta == pytest.approx(
        0.211, abs=5e-4
    )
    assert sp.eigenvalue == pytest.approx(complex(-0.785, 3.64), abs=6e-3)
    assert ph.wn_radps == pytest.approx(0.0498, abs=5e-5) and ph.zeta == pytest.approx(
        0.146, abs=1e-3
    )
    assert ph.period_s == pytest.approx(2 * math.pi / ph.eigenvalue.imag)
    assert ph.time_to_half_s == pytest.approx(math.log(2) / -ph.eigenvalue.real)
    assert math.isinf(ph.time_to_double_s)
    assert M.controllability_rank(seed4) == 4


def test_seed000_6state_model_adds_two_integrators():
    ms = M.modes(load_model("seed000_printed"))
    names = [m.name for m in ms]
    assert names[:2] == ["short period", "phugoid"] and sorted(names[2:]) == [
        "altitude",
        "pitch attitude",
    ]


def test_seed000_approximations(seed4):
    sp, sub = M.short_period_2x2(seed4)
    assert sub.x_names == ("alpha_rad", "q_radps")
    assert sp.wn_radps == pytest.approx(3.7204, abs=1e-4) and sp.zeta == pytest.approx(
        0.2109, abs=1e-4
    )
    ph, sub = M.phugoid_2x2(seed4)
    assert sub.x_names == ("V_rel", "gamma_rad")
    assert ph.wn_radps == pytest.approx(0.0509, abs=5e-5)
    # printed 0.1438 used X_V = 0.01465 (seed's python TF listing); the printed matrix has 0.0146:
    # 0.3 %
    assert ph.zeta == pytest.approx(0.1438, rel=5e-3)
    assert ph.wn_error == pytest.approx((0.0509 - 0.0498) / 0.0498, abs=2e-3)


def test_747_longitudinal_modes_and_approximations(lon747):
    sp = M.find_mode(lon747, "short period")
    ph = M.find_mode(lon747, "phugoid")
    assert sp.eigenvalue == pytest.approx(complex(-0.372, 0.888), abs=1e-3)
    assert sp.zeta == pytest.approx(0.387, abs=1e-3) and sp.wn_radps == pytest.approx(
        0.962, abs=1e-3
    )
    assert ph.eigenvalue == pytest.approx(complex(-0.00329, 0.0672), abs=1e-4)
    assert ph.zeta == pytest.approx(0.0489, abs=2e-4) and ph.period_s == pytest.approx(
        93.0, abs=1.0
    )
    spa, _ = M.short_period_2x2(lon747)
    assert spa.eigenvalues[0] == pytest.approx(complex(-0.371, 0.889), abs=1.5e-3)
    assert spa.zeta == pytest.approx(0.385, abs=1.5e-3) and spa.wn_radps == pytest.approx(
        0.963, abs=1.5e-3
    )
    pha, _ = M.phugoid_2x2(lon747)
    assert pha.eigenvalues[0] == pytest.approx(complex(-3.43e-3, 6.11e-2), abs=3e-4)
    assert pha.zeta == pytest.approx(0.0561, abs=5e-4) and pha.wn_radps == pytest.approx(
        0.0612, abs=2e-4
    )
    lan = M.lanchester_phugoid(lon747)
    assert lan.period_s == pytest.approx(107.0, abs=0.5)  # pi sqrt(2) 774 / 32.2
    assert lan.period_error == pytest.approx((107.0 - 93.0) / 93.0, abs=0.01)


def test_747_phasors(lon747):
    names, v = M.phasor(lon747, M.find_mode(lon747, "short period"))
    assert names == ("u_hat", "w_hat", "q_radps", "theta_rad")
    assert v[3] == pytest.approx(1.0)
    assert v[0] == pytest.approx(complex(0.016, 0.024), abs=1e-3)
    assert v[1] == pytest.approx(complex(1.02, 0.36), abs=6e-3)
    ph = M.find_mode(lon747, "phugoid")
    _, v = M.phasor(lon747, ph)
    for value, (mag, deg) in zip(v[:3], ((0.62, 92.0), (0.036, 83.0), (0.067, 93.0)), strict=True):
        assert abs(value) == pytest.approx(mag, rel=0.02)
        assert math.degrees(np.angle(value)) == pytest.approx(deg, abs=1.0)


def test_747_lateral_modes_and_approximations(lat747):
    ms = M.modes(lat747)
    names = [m.name for m in ms]
    assert sorted(names) == ["dutch roll", "heading", "roll subsidence", "spiral"]
    dr = M.find_mode(ms, "dutch roll")
    assert dr.eigenvalue == pytest.approx(complex(-0.033, 0.947), abs=1e-3)
    assert M.find_mode(ms, "roll subsidence").eigenvalue.real == pytest.approx(-0.562, abs=1e-3)
    spiral = M.find_mode(ms, "spiral")
    assert spiral.eigenvalue.real == pytest.approx(-0.0073, abs=5e-5)
    assert 1.0 / -spiral.eigenvalue.real == pytest.approx(137.0, rel=0.01)  # tau = 137 s
    assert spiral.time_to_half_s == pytest.approx(math.log(2) * 137.0, rel=0.01)
    roll = M.roll_1x1(lat747)
    assert roll.eigenvalues[0].real == pytest.approx(-0.434, abs=5e-4)
    assert roll.eigenvalue_error == pytest.approx(0.23, abs=0.01)  # "23 % difference"
    assert M.spiral_2x2(lat747).eigenvalues[0].real == pytest.approx(-0.0296, abs=1e-4)
    # seed: -E/D = -0.00725 from Etkin's closed-form E, D; the exact polynomial of the printed
    # 4-digit A_lat gives -0.00720 (0.7 %)
    assert M.spiral_char_eqn(lat747).eigenvalues[0].real == pytest.approx(-0.00725, rel=0.01)
    dra, _ = M.dutch_roll_2x2(lat747)
    assert dra.eigenvalues[0] == pytest.approx(complex(-0.1008, 0.9157), abs=1e-4)
    names, v = M.phasor(lat747, M.find_mode(ms, "roll subsidence"))
    assert names[0] == "v_hat" and v[3] == pytest.approx(1.0)
    assert v[0].real == pytest.approx(-0.0198, abs=5e-4)
    assert v[2].real == pytest.approx(0.0316, abs=5e-4)
    assert v[4].real == pytest.approx(-0.0562, abs=5e-4)


def test_mode_json_document(seed4):
    doc = M.modes(seed4)[0].to_dict()
    assert set(doc) >= {"name", "eigenvalue", "wn", "zeta", "period"}
    assert doc["eigenvalue"][1] > 0 and doc["name"] == "short period"


def test_unrecognized_states_get_generic_names():
    a = np.array([[0.0, 1.0, 0.0], [-4.0, -0.4, 0.0], [0.0, 0.0, -2.0]])
    m = LinearModel(a, np.zeros((3, 1)), None, None, ("x1", "x2", "x3"), ("-", "-", "-"), ("u",))
    assert sorted(md.name for md in M.modes(m)) == ["oscillatory mode", "real mode"]
    with pytest.raises(KeyError, match="no 'short period' mode"):
        M.find_mode(m, "short period")


def test_full_747_model_from_vehicle_file_names_all_modes():
    """b747_cruise → trim → 12-state Jacobian (flight_sim.trim / flight_sim.linearize): the naming
    finds every mode; eigenvalues as in seed 001 (tolerances of issue 3: the 747 model's own test
    is with the fixed-wing tests; here these tolerances are enough to show which mode is which)."""
    from flight_sim import linearize, trim
    from flight_sim.vehicle import load_vehicle

    plant = load_vehicle("b747_cruise").with_density_override(0.3045)
    model = as_linear_model(linearize.linearize(plant, trim.trim(plant)))
    ms = M.modes(model)
    got = {m.name: m.eigenvalue for m in ms}
    assert got["short period"] == pytest.approx(complex(-0.372, 0.888), abs=2e-3)
    assert got["phugoid"] == pytest.approx(complex(-0.00329, 0.0672), abs=2e-4)
    assert got["dutch roll"] == pytest.approx(complex(-0.033, 0.947), abs=2e-3)
    assert got["roll subsidence"] == pytest.approx(-0.562, abs=2e-3)
    assert got["spiral"] == pytest.approx(-0.0073, abs=1e-4)
    assert {"heading", "altitude", "position"} <= set(got)
