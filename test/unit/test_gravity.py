"""Gravitation models (flight_sim.gravity) against published values and an independent derivation.

References: NIMA TR8350.2 (3rd ed., amendment 2), Table 3.4: normal gravity γ_e = 9.7803253359 and
γ_p = 9.8321849378 m/s², m = ω² a² b / GM = 0.00344978650684; eq. 4-1 (Somigliana), 4-3 (height
correction); the free-air gradient of normal gravity, ∂γ/∂h ≈ -0.3086 mGal/m = -3.086e-6 s⁻²
(Heiskanen & Moritz, "Physical Geodesy", 1967, ch. 2); the NESC check case 1 data
(nasa/simupy-flight at 70754e6, NESC_data/Atmospheric_checkcases/Atmos_01_DroppedSphere/
Atmos_01_sim_01.csv, t = 0: localGravity_ft_s2 = 32.1065364063 at latitude 0, 30 000 ft).
"""

import math

import numpy as np
import pytest

from flight_sim import earth, gravity
from flight_sim.constants import G0_MPS2

FT_M = 0.3048

#: The J2 field is the normal field truncated after J2: the normal field's J4 = -2.37091e-6
#: (of the WGS-84 ellipsoid, TR8350.2 ch. 3) contributes of order 5 · |J4| · GM/a²
#: ≈ 1.2e-4 m/s² at the surface.  The J2 term itself is 1.6e-2 m/s² and the centrifugal term
#: 3.4e-2 m/s² at the equator, so a tolerance of 2e-4 m/s² still fails without either.
J4_TRUNCATION_MPS2 = 2e-4


def j2_potential(r):
    """U = -GM/r [1 - J2 (a/r)² P2(sin ψ)] (Vallado, 4th ed., ch. 8), ψ geocentric latitude."""
    rn = float(np.linalg.norm(r))
    s = r[2] / rn
    p2 = 0.5 * (3.0 * s * s - 1.0)
    return (
        -earth.WGS84_GM_M3PS2 / rn * (1.0 - earth.WGS84_J2_ND * (earth.WGS84_A_M / rn) ** 2 * p2)
    )


@pytest.mark.parametrize("lat_deg", [0.0, 23.0, 45.0, -67.0, 89.0])
@pytest.mark.parametrize("h_m", [0.0, 10_000.0, 500_000.0])
def test_j2_gravitation_is_minus_the_gradient_of_its_potential(lat_deg, h_m):
    r = earth.ecef_from_geodetic(math.radians(lat_deg), 0.7, h_m)
    step = 1.0  # central differences: error ~ step² |∂³U| ≈ 1 · 3 g / r² ≈ 1e-12 m/s²
    grad = np.array(
        [(j2_potential(r + step * e) - j2_potential(r - step * e)) / (2 * step) for e in np.eye(3)]
    )
    # U differences of 1e1 out of 6e7: round-off 6e7 · 1e-16 / 2 m ≈ 3e-9 m/s².
    np.testing.assert_allclose(
        gravity.J2Gravitation().gravitation_ecef_mps2(r), -grad, rtol=0.0, atol=1e-7
    )


def test_j2_with_centrifugal_matches_normal_gravity_at_equator_and_pole():
    j2 = gravity.J2Gravitation()
    for lat, gamma in (
        (0.0, gravity.WGS84_GAMMA_EQUATOR_MPS2),
        (math.pi / 2, gravity.WGS84_GAMMA_POLE_MPS2),
    ):
        r = earth.ecef_from_geodetic(lat, 0.3, 0.0)
        g = gravity.gravity_ecef_mps2(j2, r)
        assert float(np.linalg.norm(g)) == pytest.approx(gamma, abs=J4_TRUNCATION_MPS2)
    # Without the centrifugal term the equator is 0.034 m/s² off: the tolerance can tell.
    r = earth.ecef_from_geodetic(0.0, 0.0, 0.0)
    off = float(np.linalg.norm(j2.gravitation_ecef_mps2(r))) - gravity.WGS84_GAMMA_EQUATOR_MPS2
    assert off > 100 * J4_TRUNCATION_MPS2


@pytest.mark.parametrize("lat_deg", [10.0, 30.0, 45.0, 60.0, 80.0])
def test_j2_with_centrifugal_is_normal_to_the_ellipsoid_and_matches_somigliana(lat_deg):
    lat = math.radians(lat_deg)
    r = earth.ecef_from_geodetic(lat, -1.1, 0.0)
    g_ned = earth.dcm_ned_from_ecef(lat, -1.1) @ gravity.gravity_ecef_mps2(
        gravity.J2Gravitation(), r
    )
    assert g_ned[2] == pytest.approx(gravity.normal_gravity_mps2(lat), abs=J4_TRUNCATION_MPS2)
    # The ellipsoid is an equipotential of the normal field; the J2 truncation tilts the field by
    # about J4_TRUNCATION / g ≈ 2e-5 rad at most.  The tilt between geodetic and geocentric
    # vertical is up to 3.4e-3 rad: a field pointing at the centre would fail.
    assert math.hypot(g_ned[0], g_ned[1]) / g_ned[2] < 2e-5
    assert abs(g_ned[1]) < 1e-12


def test_normal_gravity_formula():
    assert gravity.normal_gravity_mps2(0.0) == pytest.approx(gravity.WGS84_GAMMA_EQUATOR_MPS2)
    assert gravity.normal_gravity_mps2(math.pi / 2) == pytest.approx(gravity.WGS84_GAMMA_POLE_MPS2)
    # Free-air gradient: -3.086e-6 s⁻² (Heiskanen & Moritz), printed to 4 digits, varying by
    # ±0.1 % with latitude.
    lat = math.radians(45.0)
    grad = (
        gravity.normal_gravity_mps2(lat, 100.0) - gravity.normal_gravity_mps2(lat, 0.0)
    ) / 100.0
    assert grad == pytest.approx(-3.086e-6, rel=2e-3)


def test_wgs84_m_from_the_defining_constants():
    # m = ω² a² b / GM: Table 3.4 prints 0.00344978650684 from the defining constants.
    a, b = earth.WGS84_A_M, earth.WGS84.b_m
    m = earth.WGS84_OMEGA_RADPS**2 * a * a * b / earth.WGS84_GM_M3PS2
    assert m == pytest.approx(gravity.WGS84_M_ND, rel=1e-11)


def test_j2_gravitation_matches_nesc_case1_local_gravity():
    r = earth.ecef_from_geodetic(0.0, 0.0, 30_000.0 * FT_M)
    g = float(np.linalg.norm(gravity.J2Gravitation().gravitation_ecef_mps2(r))) / FT_M
    # Printed to 12 digits; the participants' GM in ft³/s² and the ft ↔ m factor agree with
    # TR8350.2's to about 1e-7: 1e-7 relative.
    assert g == pytest.approx(32.1065364063, rel=1e-7)


def test_inverse_square_and_constant_models():
    r = np.array([0.0, -7.0e6, 0.0])
    g = gravity.InverseSquareGravitation().gravitation_ecef_mps2(r)
    np.testing.assert_allclose(g, [0.0, 3.986004418e14 / 7.0e6**2, 0.0], rtol=1e-15)
    c = gravity.ConstantGravitation().gravitation_ecef_mps2(np.array([3.0e6, 0.0, 4.0e6]))
    np.testing.assert_allclose(c, [-0.6 * G0_MPS2, 0.0, -0.8 * G0_MPS2], rtol=1e-15)
    # J2 off: the point mass.
    r2 = np.array([1.0e6, 2.0e6, 6.0e6])
    np.testing.assert_allclose(
        gravity.J2Gravitation(j2_nd=0.0).gravitation_ecef_mps2(r2),
        gravity.InverseSquareGravitation().gravitation_ecef_mps2(r2),
        rtol=1e-15,
    )


def test_centrifugal_term():
    r = np.array([earth.WGS84_A_M, 0.0, 1.0e5])
    np.testing.assert_allclose(
        gravity.centrifugal_ecef_mps2(r), [earth.WGS84_OMEGA_RADPS**2 * earth.WGS84_A_M, 0, 0]
    )
    # -ω × (ω × r), computed with numpy's cross product.
    w = np.array([0.0, 0.0, earth.WGS84_OMEGA_RADPS])
    r3 = np.array([1.0e6, -3.0e6, 5.0e6])
    np.testing.assert_allclose(
        gravity.centrifugal_ecef_mps2(r3), -np.cross(w, np.cross(w, r3)), rtol=1e-15
    )


def test_bad_parameters_are_refused():
    with pytest.raises(ValueError, match="gm_m3ps2"):
        gravity.InverseSquareGravitation(-1.0)
    with pytest.raises(ValueError, match="a_m"):
        gravity.J2Gravitation(a_m=0.0)
    with pytest.raises(ValueError, match="g_mps2"):
        gravity.ConstantGravitation(math.inf)
    with pytest.raises(ValueError, match="off the centre"):
        gravity.InverseSquareGravitation().gravitation_ecef_mps2(np.zeros(3))
