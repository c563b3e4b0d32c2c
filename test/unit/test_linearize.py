"""Fixed-wing linearization (flight_sim.linearize): full 12-state Jacobians, C/D outputs, Etkin and
seed-000 forms.

References: seed 001 linearization ("Δu̇ = −g cos θ0 Δθ + ΔX/m", "Δv̇ = −u0 Δr + g cos θ0 Δφ +
ΔY/m", "Δẇ = u0 Δq − g sin θ0 Δθ + ΔZ/m", "Δθ̇ = Δq", "Δφ̇ = Δp + Δr tan θ0", Etkin's A_lon with
m − Z_ẇ, the output "Δγ = Δθ − Δw/u0" with C = [0, −1/u0, 0, 1]); Etkin's SI Table 6.2 derivatives
(reference file ``longitudinal_dim_SI``); seed 000 analytic derivative formulas
(flight_sim.seed000).
"""

import math

import numpy as np
import pytest

from flight_sim import seed000
from flight_sim.linear_model import LinearModel
from flight_sim.linearize import (
    etkin_longitudinal,
    linearize,
    seed000_coefficients,
    seed000_longitudinal,
)
from flight_sim.trim import trim
from flight_sim.vehicle import load_vehicle

V0, H0 = 235.9, 12192.0
Z_WDOT = 1.909e3  # N/(m/s^2), Etkin Table 6.2 (reference file)


@pytest.fixture(scope="module")
def b747():
    return load_vehicle("b747_cruise")


@pytest.fixture(scope="module")
def climb(b747):
    point = trim(b747, airspeed_mps=V0, altitude_m=H0, gamma_rad=math.radians(4.0))
    return point, linearize(
        b747, point, outputs=("gamma_rad", "alpha_rad", "gamma_z_mps2", "n_z", "airspeed_mps")
    )


def test_model_is_named_and_accurate(climb):
    point, model = climb
    assert isinstance(model, LinearModel)
    assert model.x_names == (
        "x_n_m",
        "y_e_m",
        "z_d_m",
        "phi_rad",
        "theta_rad",
        "psi_rad",
        "u_mps",
        "v_mps",
        "w_mps",
        "p_radps",
        "q_radps",
        "r_radps",
    )
    assert model.x_units[6] == "m/s" and model.u_names == (
        "elevator",
        "aileron",
        "rudder",
        "throttle",
    )
    assert model.a.shape == (12, 12) and model.b.shape == (12, 4) and model.c.shape == (5, 12)
    assert model.step_error < 1e-6  # h vs 4h
    assert np.allclose(model.x0, point.euler_state)


def test_kinematic_rows_match_seed_linearization(b747, climb):
    """At θ0 = 4° (γ = 4°, α ≈ 0) the kinematic entries of the seed's small-perturbation
    equations."""
    point, model = climb
    i = {n: k for k, n in enumerate(model.x_names)}
    a = model.a
    th0 = point.theta_rad
    u0 = point.euler_state[6]
    g = 9.81
    m = b747.mass_props.mass_kg
    assert a[i["theta_rad"], i["q_radps"]] == pytest.approx(1.0, abs=1e-9)
    assert a[i["phi_rad"], i["p_radps"]] == pytest.approx(1.0, abs=1e-9)
    assert a[i["phi_rad"], i["r_radps"]] == pytest.approx(math.tan(th0), rel=1e-6)
    assert a[i["psi_rad"], i["r_radps"]] == pytest.approx(1.0 / math.cos(th0), rel=1e-6)
    assert a[i["u_mps"], i["theta_rad"]] == pytest.approx(-g * math.cos(th0), rel=1e-6)
    assert a[i["v_mps"], i["phi_rad"]] == pytest.approx(g * math.cos(th0), rel=1e-6)
    assert a[i["v_mps"], i["r_radps"]] == pytest.approx(-u0, rel=1e-6)
    # Etkin eq. (4.9,18): ẇ row divided by (m − Z_ẇ): −m g sin θ0/(m − Z_ẇ) and (Z_q + m u0)/(m −
    # Z_ẇ) with Z_q = −4.524e5 N s (Table 6.2, evaluated at u0 = 235.9 m/s, the same here).
    assert a[i["w_mps"], i["theta_rad"]] == pytest.approx(
        -m * g * math.sin(th0) / (m - Z_WDOT), rel=2e-3
    )
    assert a[i["w_mps"], i["q_radps"]] == pytest.approx(
        (-4.524e5 + m * u0) / (m - Z_WDOT), rel=2e-3
    )
    # Altitude rate: ż_ned = −u sin θ + w cos θ (level wings).
    assert a[i["z_d_m"], i["u_mps"]] == pytest.approx(-math.sin(th0), rel=1e-6)


def test_output_matrices(climb):
    """Seed 001: Δγ = Δθ − Δw/u0 → C_γ = [0, −1/u0, 0, 1] on (u, w, q, θ); α row = 1/u0 on w."""
    point, model = climb
    i = {n: k for k, n in enumerate(model.x_names)}
    cg = model.c[model.y_names.index("gamma_rad")]
    ca = model.c[model.y_names.index("alpha_rad")]
    # Body axes at γ = 4°: V ≈ u0 (α ≈ 0): C_γ,w = −1/V, C_γ,θ = 1.
    assert cg[i["theta_rad"]] == pytest.approx(1.0, rel=1e-6)
    assert cg[i["w_mps"]] == pytest.approx(-1.0 / V0, rel=1e-4)
    assert ca[i["w_mps"]] == pytest.approx(1.0 / V0, rel=1e-4)
    assert np.allclose(model.d[model.y_names.index("gamma_rad")], 0.0)
    # Γ_z: non-gravity specific force along wind z; its elevator feedthrough is the instantaneous ẇ
    # response (same physics as B[w, δe]), Z_δe/(m − Z_ẇ) from Etkin's Cz_de = −0.3648.
    dz = model.d[model.y_names.index("gamma_z_mps2"), 0]
    assert dz == pytest.approx(model.b[i["w_mps"], 0], rel=1e-4)
    qs = point.qbar_pa * 511.0
    m = 288660.55
    assert dz == pytest.approx(-0.3648 * qs / (m - Z_WDOT), rel=1e-3)
    # Load factor output at trim: n = cos γ for a steady climb (lift balances W cos γ).
    assert model.y0[model.y_names.index("n_z")] == pytest.approx(
        math.cos(math.radians(4.0)), rel=1e-3
    )


def test_unknown_output_refused(b747, climb):
    point, _ = climb
    with pytest.raises(ValueError, match="unknown output"):
        linearize(b747, point, outputs=("load",))


def test_etkin_and_seed000_forms_have_the_same_dynamics(b747):
    """Two coordinate choices of the same longitudinal dynamics (u, w, q, θ) vs (V, γ, α, q, θ, z)
    must give the same short-period and phugoid eigenvalues (z and the seed's redundant θ add
    zero/height modes); both 4-state subsets leave out the altitude coupling."""
    plant = b747
    point = trim(plant)
    etkin = np.linalg.eigvals(etkin_longitudinal(linearize(plant, point)).a)
    s = seed000_longitudinal(plant, point)
    assert s.x_names == ("V_mps", "gamma_rad", "alpha_rad", "q_radps", "theta_rad", "z_m")
    assert np.allclose(s.a[:, s.x_names.index("theta_rad")], 0.0)
    ev = np.linalg.eigvals(s.subsystem(("V_mps", "gamma_rad", "alpha_rad", "q_radps")).a)
    for e in etkin:
        assert min(abs(ev - e)) < 1e-6 * max(1.0, abs(e)) + 1e-7


def test_missile_seed000_numeric_matches_analytic():
    """Seed 000: the numerical Jacobian of the full 6-DOF missile model vs the seed's analytic
    formulas (flight_sim.seed000.analytic_derivatives with the complete ∂C_m/∂α), 0.5 % (issue
    3)."""
    plant = load_vehicle("missile_m08")
    veh = seed000.Seed000Vehicle.from_plant(plant, mach=0.8)
    strim = veh.trim(0.8, 500.0)
    d = veh.derivatives(strim, complete=True)
    _, a, _ = plant.atmosphere(500.0)
    point = trim(plant, airspeed_mps=0.8 * a, altitude_m=500.0)
    num = seed000_coefficients(seed000_longitudinal(plant, point))
    v = point.airspeed_mps
    # flight_sim.seed000 uses the relative speed ΔV/V_eq as state: its V̇ row is ours divided by V
    # and its V column ours times V (X_V and the other rows unchanged).
    pairs = {
        "X_V": (num["X_V"], d.x_v),
        "X_alpha": (num["X_alpha"] / v, d.x_alpha),
        "X_gamma": (num["X_gamma"] / v, d.x_gamma),
        "Z_V": (num["Z_V"] * v, d.z_v),
        "Z_alpha": (num["Z_alpha"], d.z_alpha),
        "Z_deltam": (num["Z_deltam"], d.z_deltam),
        "m_alpha": (num["m_alpha"], d.m_alpha),
        "m_q": (num["m_q"], d.m_q),
        "m_deltam": (num["m_deltam"], d.m_deltam),
    }
    for name, (ours, theirs) in pairs.items():
        assert ours == pytest.approx(theirs, rel=0.005), name
    # The consequence of the seed's table: m_alpha ≈ −32.3 and a short period near 5.7
    # rad/s.
    assert num["m_alpha"] == pytest.approx(-32.3, rel=0.02)
    sp = np.linalg.eigvals(np.array([[-num["Z_alpha"], 1.0], [num["m_alpha"], num["m_q"]]]))
    assert abs(sp[0]) == pytest.approx(5.7, abs=0.1)


def test_reduced_seed000_models_keep_the_seed_structure():
    """Seed 000 short-period block: A = [[−Z_α, 1], [m_α, m_q]], B = [−Z_δm, m_δm] (missile)."""
    from flight_sim.linearize import seed000_reduced, seed000_short_period

    plant = load_vehicle("missile_m08")
    _, a, _ = plant.atmosphere(500.0)
    point = trim(plant, airspeed_mps=0.8 * a, altitude_m=500.0)
    full = seed000_longitudinal(plant, point)
    coeff = seed000_coefficients(full)
    red = seed000_reduced(full)
    assert red.x_names == ("V_mps", "gamma_rad", "alpha_rad", "q_radps") and red.a.shape == (4, 4)
    sp = seed000_short_period(full)
    assert sp.x_names == ("alpha_rad", "q_radps") and sp.u_names == ("elevator",)
    assert sp.a[0, 0] == pytest.approx(-coeff["Z_alpha"], rel=1e-12)
    assert sp.a[0, 1] == pytest.approx(1.0, abs=1e-6)
    assert sp.a[1, 0] == pytest.approx(coeff["m_alpha"], rel=1e-12)
    assert sp.b[0, 0] == pytest.approx(-coeff["Z_deltam"], rel=1e-12)


def test_stability_axes_rotation_off_reference(b747):
    """Level flight at 200 m/s (α0 ≈ 1.9°): in stability axes Etkin's A_lon has θ0 = γ0 = 0, so the
    ẇ-row θ entry −m g sin θ0/(m − Z_ẇ) vanishes and the u̇-row θ entry is −g (eq. 4.9,18); in body
    axes the θ entries are −g cos α0 and −g sin α0 (no 1/(m − Z_ẇ) factor here: in level flight a
    pitch-attitude change tilts gravity along the velocity, u ∂ẇ/∂θ − w ∂u̇/∂θ = g(−u sin θ0 + w
    cos θ0) = 0, so it causes no α̇).  The eigenvalues do not depend on the axes."""
    point = trim(b747, airspeed_mps=200.0, altitude_m=H0)
    assert point.alpha_rad > math.radians(1.0)
    model = linearize(b747, point)
    body = etkin_longitudinal(model, stability_axes=False)
    stab = etkin_longitudinal(model)
    assert stab.a[1, 3] == pytest.approx(0.0, abs=1e-9)
    assert stab.a[0, 3] == pytest.approx(-9.81, rel=1e-6)
    assert body.a[0, 3] == pytest.approx(-9.81 * math.cos(point.alpha_rad), rel=1e-6)
    assert body.a[1, 3] == pytest.approx(-9.81 * math.sin(point.alpha_rad), rel=1e-6)
    assert np.allclose(
        np.sort_complex(np.linalg.eigvals(stab.a)),
        np.sort_complex(np.linalg.eigvals(body.a)),
        rtol=1e-9,
    )
