"""Boeing 747 at 40,000 ft, M 0.8: vehicle data -> trim -> numerical Jacobian -> Etkin's forms and
modes.

Reference values: seed 001 (course notes, "Conventional A/C long. modes" and "Lateral dynamic
modes"), which print Etkin & Reid's 747 matrices in English units (ft, s, rad) — copied in
../shared/reference/b747_etkin.yaml ``targets``.  Tolerances (issue 3, section 3): 0.5 %
element-wise, N'_p 1.5 % (a difference of two nearly equal terms), ẇ/δe 1.5 % (the published Cz_δe
= −0.3648 gives −18.07 where the notes print −17.85: the notes' number does not follow from the
table, see docs/b747_model.md).  Entries the notes print as 0 must be below 1e-4 of the row's
largest entry.  A printed value is also accepted within half a unit of its last printed digit (3-4
significant figures are printed).
"""

import math

import numpy as np
import pytest

from flight_sim.constants import FT_M
from flight_sim.linearize import etkin_lateral, etkin_longitudinal, linearize
from flight_sim.trim import trim
from flight_sim.vehicle import load_vehicle

# Seed 001 / reference file targets, English units.
A_LON = np.array(
    [
        [-0.006868, 0.01395, 0.0, -32.2],
        [-0.09055, -0.3151, 773.98, 0.0],
        [0.0001187, -0.001026, -0.4285, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ]
)
B_LON = np.array([[-0.000187, 9.66], [-17.85, 0.0], [-1.158, 0.0], [0.0, 0.0]])
A_LAT = np.array(
    [
        [-0.0558, 0.0, -774.0, 32.2],
        [-0.003865, -0.4342, 0.4136, 0.0],
        [0.001086, -0.006112, -0.1458, 0.0],
        [0.0, 1.0, 0.0, 0.0],
    ]
)
#: Full B_lat of a public course-derived file (reference file, [CF]); the notes print only L'_δa =
#: −0.1431.
B_LAT_COURSEFILE = np.array([[0.0, 5.642], [-0.1431, 0.1144], [0.003741, -0.4859], [0.0, 0.0]])


def _half_ulp(x):
    """Half a unit in the last printed digit of a number printed with 4 significant figures or
    fewer."""
    if x == 0.0:
        return 0.0
    s = f"{abs(x):.6g}"
    digits = s.split("e")[0]
    decimals = len(digits.split(".")[1]) if "." in digits else 0
    exp = int(s.split("e")[1]) if "e" in s else 0
    return 0.5 * 10.0 ** (exp - decimals)


def _check_matrix(ours, target, rtol, label, special=None):
    special = special or {}
    for i in range(target.shape[0]):
        row_scale = np.max(np.abs(target[i]))
        for j in range(target.shape[1]):
            t, o = target[i, j], ours[i, j]
            if t == 0.0:
                assert abs(o) <= 1e-4 * row_scale, f"{label}[{i},{j}] = {o:.4g}, expected 0"
                continue
            tol = special.get((i, j), rtol)
            assert abs(o - t) <= max(tol * abs(t), _half_ulp(t)), (
                f"{label}[{i},{j}] = {o:.6g}, target {t:.6g} (rel err {abs(o - t) / abs(t):.3%} > "
                f"{tol:.1%})"
            )


@pytest.fixture(scope="module")
def b747():
    plant = load_vehicle("b747_cruise")
    point = trim(plant)
    model = linearize(plant, point)
    return plant, point, model


def _english(model, length_rows):
    """Similarity transform of a model whose listed rows are lengths [m] into feet."""
    s = np.diag([1.0 / FT_M if k in length_rows else 1.0 for k in range(len(model.x_names))])
    return s @ model.a @ np.linalg.inv(s), s @ model.b


def test_vehicle_uses_etkin_density_and_reference_condition(b747):
    plant, point, _ = b747
    assert (
        plant.density_override_kgpm3 == 0.3045
    )  # Etkin's value (reference file flight_condition)
    # Trim of the stability-axes data at the reference condition: alpha0 = theta0 = 0, delta_e0 =
    # 0.
    assert (
        abs(point.alpha_rad) < 1e-6
        and abs(point.theta_rad) < 1e-6
        and abs(point.controls[0]) < 1e-6
    )
    # C_W0 = W/(qbar S) = 0.654 (reference file, [C] 0.65407).
    assert point.qbar_pa * 511.0 == pytest.approx(2.83176e6 / 0.65407, rel=1e-4)


def test_a_lon_and_b_lon_match_seed(b747):
    _, _, model = b747
    lon = etkin_longitudinal(model)
    assert lon.x_names == ("u_mps", "w_mps", "q_radps", "theta_rad") and lon.u_names == (
        "elevator",
        "throttle",
    )
    a, b = _english(lon, (0, 1))
    _check_matrix(a, A_LON, 0.005, "A_lon")
    _check_matrix(b, B_LON, 0.005, "B_lon", special={(1, 0): 0.015})
    # The documented exception: the table's Cz_de = -0.3648 gives -18.07 (not the printed -17.85).
    assert b[1, 0] == pytest.approx(-18.07, abs=0.01)


def test_a_lat_matches_seed(b747):
    _, _, model = b747
    lat = etkin_lateral(model, with_heading_position=False)
    assert lat.x_names == ("v_mps", "p_radps", "r_radps", "phi_rad") and lat.u_names == (
        "aileron",
        "rudder",
    )
    a, b = _english(lat, (0,))
    _check_matrix(a, A_LAT, 0.005, "A_lat", special={(2, 1): 0.015})
    assert b[1, 0] == pytest.approx(-0.1431, rel=0.005)  # L'_da, seed 001
    _check_matrix(b, B_LAT_COURSEFILE, 0.005, "B_lat (course file)")


def test_lateral_augmented_rows(b747):
    """Seed 001 "Augmented state space": ψ̇ = r sec θ0, ẏ_E = u0 cos θ0 ψ + v (θ0 = 0)."""
    _, point, model = b747
    lat = etkin_lateral(model)
    i = {n: k for k, n in enumerate(lat.x_names)}
    assert lat.a[i["psi_rad"], i["r_radps"]] == pytest.approx(1.0, rel=1e-9)
    assert lat.a[i["y_e_m"], i["psi_rad"]] == pytest.approx(235.9, rel=1e-6)
    assert lat.a[i["y_e_m"], i["v_mps"]] == pytest.approx(1.0, rel=1e-9)


def _assert_modes(ev, targets, label):
    ev = list(ev)
    for t in targets:
        k = int(np.argmin([abs(e - t) for e in ev]))
        e = ev.pop(k)
        # Printed to 2-3 significant figures: accept 0.5 % of |λ| or half the last digit per part.
        tol_re = max(0.005 * abs(t), _half_ulp(t.real))
        tol_im = max(0.005 * abs(t), _half_ulp(t.imag))
        assert abs(e.real - t.real) <= tol_re and abs(e.imag - t.imag) <= tol_im, (
            f"{label}: {e:.5g} vs {t}"
        )


def test_longitudinal_modes(b747):
    """Seed 001: λ = −0.372 ± 0.888i (short period), −0.0033 ± 0.067i (phugoid)."""
    _, _, model = b747
    ev = np.linalg.eigvals(etkin_longitudinal(model).a)
    _assert_modes(
        ev,
        [
            complex(-0.372, 0.888),
            complex(-0.372, -0.888),
            complex(-0.0033, 0.067),
            complex(-0.0033, -0.067),
        ],
        "lon",
    )


def test_lateral_modes(b747):
    """Seed 001: spiral −0.0073, roll −0.562, dutch roll −0.033 ± 0.947i."""
    _, _, model = b747
    ev = np.linalg.eigvals(etkin_lateral(model, with_heading_position=False).a)
    _assert_modes(
        ev,
        [complex(-0.0073, 0), complex(-0.562, 0), complex(-0.033, 0.947), complex(-0.033, -0.947)],
        "lat",
    )


def test_us76_density_option_changes_the_result_and_says_so(b747):
    plant, _, _ = b747
    us = plant.with_density_override(None)
    assert us.density_override_kgpm3 is None
    point = trim(us)
    assert point.density_override_kgpm3 is None
    # Reference file: US Std Atm 1976 at 40,000 ft gives 0.3027 kg/m^3 (0.6 % below Etkin's
    # 0.3045).
    assert point.rho_kgpm3 == pytest.approx(0.3027, abs=0.00005)
    model = linearize(us, point)
    assert "US76" in model.description
    assert "0.3045" in linearize(plant, trim(plant)).description
    # Lower density: higher lift coefficient.  Seed 001 "Linear trim estimation" (Cramer's rule)
    # with the reference-file derivatives: [[CL_a, CL_de], [Cm_a, Cm_de]] [a, de] = [dCL, 0].
    d_cl = 0.65407 * (0.3045 / point.rho_kgpm3 - 1.0)
    cl_a, cl_de, cm_a, cm_de = 4.920 - 0.043, 0.3648, -1.023, -1.444
    det = cl_a * cm_de - cl_de * cm_a
    assert point.alpha_rad == pytest.approx(cm_de * d_cl / det, rel=0.01)
    assert point.controls[0] == pytest.approx(-cm_a * d_cl / det, rel=0.01)


def test_phugoid_lanchester_period_order(b747):
    """Seed 001: full-model phugoid period 93 s vs Lanchester π√2 u0/g = 107 s."""
    _, _, model = b747
    ev = np.linalg.eigvals(etkin_longitudinal(model).a)
    ph = min(ev, key=lambda e: abs(e))
    assert 2 * math.pi / abs(ph.imag) == pytest.approx(93.0, abs=1.0)
    assert math.pi * math.sqrt(2.0) * 235.9 / 9.81 == pytest.approx(107.0, abs=0.5)


def test_named_modes_through_the_analysis_tools(b747):
    """The chain the CLI uses: our Etkin forms -> flight_control.analysis (modes, names) -> the
    seed's values (seed 001: short period ω_n 0.962, ζ 0.387; phugoid ω_n 0.0673, ζ 0.0489; roll
    −0.562; spiral −0.0073 (τ = 137 s); dutch roll ω_n 0.947, ζ 0.0349).  Tolerance 0.5 % (printed
    to 3 figures)."""
    from flight_control.analysis.linear_model import as_linear_model
    from flight_control.analysis.modes import find_mode

    _, _, model = b747
    lon = as_linear_model(etkin_longitudinal(model))
    lat = as_linear_model(etkin_lateral(model, with_heading_position=False))
    sp, ph = find_mode(lon, "short period"), find_mode(lon, "phugoid")
    assert (sp.wn_radps, sp.zeta) == pytest.approx((0.962, 0.387), rel=0.005)
    assert ph.wn_radps == pytest.approx(0.0673, rel=0.005)
    assert ph.zeta == pytest.approx(0.0489, rel=0.01)  # 3 printed figures of a small number: 1 %
    assert find_mode(lat, "roll subsidence").eigenvalue.real == pytest.approx(-0.562, rel=0.005)
    spiral = find_mode(lat, "spiral")
    assert -1.0 / spiral.eigenvalue.real == pytest.approx(137.0, rel=0.01)
    dr = find_mode(lat, "dutch roll")
    assert (dr.wn_radps, dr.zeta) == pytest.approx((0.947, 0.0349), rel=0.005)
