"""WGS-84 geometry (flight_sim.earth) against published values and round trips.

References: NIMA TR8350.2 (3rd ed., amendment 2), Table 3.3 (derived constants b, e²); IOGP/EPSG
Guidance Note 7-2, the worked example of method 9602 "geographic/geocentric conversions" (WGS 84
point in the North Sea: 53°48'33.820" N, 2°07'46.380" E, h = 73.0 m ↔ X = 3 771 793.968 m, Y = 140
253.342 m, Z = 5 124 304.349 m, printed to the millimetre and 0.001"); the NESC check cases'
initial position (NASA/TM-2015-218675, case 1: latitude 0, longitude 0, 30 000 ft;
nasa/simupy-flight NESC_data/Atmospheric_checkcases/Atmos_01_DroppedSphere/Atmos_01_sim_01.csv, t =
0: gePosition_ft_X = 2.09556463253E7 ft, printed to 1e-4 ft).
"""

import math

import numpy as np
import pytest

from flight_sim import earth

ARCSEC_RAD = math.pi / (180.0 * 3600.0)

EPSG_LAT_RAD = math.radians(53.0 + 48.0 / 60.0 + 33.820 / 3600.0)
EPSG_LON_RAD = math.radians(2.0 + 7.0 / 60.0 + 46.380 / 3600.0)
EPSG_H_M = 73.0
EPSG_ECEF_M = np.array([3_771_793.968, 140_253.342, 5_124_304.349])


def test_derived_constants_match_tr8350():
    # Table 3.3: b = 6356752.3142 m, e² = 6.69437999014e-3, e'² = 6.73949674228e-3.
    assert earth.WGS84.b_m == pytest.approx(6_356_752.3142, abs=1e-4)
    assert earth.WGS84.e2_nd == pytest.approx(6.69437999014e-3, abs=1e-14)
    assert earth.WGS84.ep2_nd == pytest.approx(6.73949674228e-3, abs=1e-14)


def test_forward_conversion_matches_epsg_example():
    r = earth.ecef_from_geodetic(EPSG_LAT_RAD, EPSG_LON_RAD, EPSG_H_M)
    # Printed to the millimetre: half a unit of the last digit.
    np.testing.assert_allclose(r, EPSG_ECEF_M, rtol=0.0, atol=0.5e-3)


def test_inverse_conversion_matches_epsg_example():
    lat, lon, h = earth.geodetic_from_ecef(EPSG_ECEF_M)
    # 0.0005" of latitude is 15 mm on the ground: the rounding of the printed coordinates.
    assert abs(lat - EPSG_LAT_RAD) < 0.0005 * ARCSEC_RAD
    assert abs(lon - EPSG_LON_RAD) < 0.0005 * ARCSEC_RAD
    assert h == pytest.approx(EPSG_H_M, abs=0.5e-3 * 3)


def test_nesc_initial_position():
    r = earth.ecef_from_geodetic(0.0, 0.0, 30_000.0 * 0.3048)
    # The participants' value is 1.6e-4 ft (8e-12 relative) below 6378137 m / 0.3048 + 30000 ft:
    # their own conversion of a to feet; 1e-11 relative covers it and nothing coarser.
    np.testing.assert_allclose(r / 0.3048, [2.09556463253e7, 0.0, 0.0], rtol=1e-11, atol=1e-9)


def test_poles_and_equator():
    np.testing.assert_allclose(
        earth.ecef_from_geodetic(math.pi / 2, 1.0, 0.0), [0, 0, earth.WGS84.b_m], atol=1e-9
    )
    np.testing.assert_allclose(
        earth.ecef_from_geodetic(0.0, math.pi / 2, 100.0),
        [0, earth.WGS84_A_M + 100.0, 0],
        atol=1e-9,
    )
    lat, lon, h = earth.geodetic_from_ecef([0.0, 0.0, -earth.WGS84.b_m - 5.0])
    assert (lat, lon) == (-math.pi / 2, 0.0)
    assert h == pytest.approx(5.0, abs=1e-8)


def test_round_trip_over_latitude_longitude_and_height():
    # Heikkinen's form is exact: what is left is round-off of terms of order a (1e-16 · 6.4e6 m
    # ≈ 1e-9 m, a few ulps); 1e-8 m and 1e-14 rad (0.06 mm) leave a factor of ten.
    rng = np.random.default_rng(14)
    lats = np.concatenate([rng.uniform(-math.pi / 2, math.pi / 2, 400), [0.0, 1e-9, math.pi / 2]])
    for lat in lats:
        for h in (-10_000.0, 0.0, 9_144.0, 400_000.0, 1.0e7):
            lon = float(rng.uniform(-math.pi, math.pi))
            r = earth.ecef_from_geodetic(float(lat), lon, h)
            lat2, lon2, h2 = earth.geodetic_from_ecef(r)
            assert abs(lat2 - lat) < 1e-14, (lat, h)
            assert abs(h2 - h) < 1e-8 * max(1.0, abs(h) / 1e6), (lat, h)
            if abs(lat) < math.pi / 2 - 1e-9:
                assert abs(math.remainder(lon2 - lon, 2 * math.pi)) < 1e-14


def test_inverse_against_independent_fixed_point_iteration():
    # The textbook iteration (Stevens, Lewis & Johnson, 3rd ed., §1.6: h = p / cos φ - N,
    # φ = atan(z / (p (1 - e² N / (N + h))))), converged far past its own round-off.
    e2 = earth.WGS84.e2_nd
    for r in ([-2_694_045.0, -4_293_642.0, 3_857_878.0], [1_000.0, 0.0, 6_400_000.0]):
        p = math.hypot(r[0], r[1])
        lat, h = math.atan2(r[2], p * (1 - e2)), 0.0
        for _ in range(50):
            n = earth.WGS84.prime_vertical_radius_m(lat)
            h = p / math.cos(lat) - n
            lat = math.atan2(r[2], p * (1 - e2 * n / (n + h)))
        lat2, _, h2 = earth.geodetic_from_ecef(r)
        assert lat2 == pytest.approx(lat, abs=1e-13)
        # p / cos φ loses digits near the pole: 1e-6 m.
        assert h2 == pytest.approx(h, abs=1e-6)


def test_sphere_gives_geocentric_latitude_and_radial_height():
    s = earth.sphere(6_371_000.0)
    r = np.array([3.0e6, -4.0e6, 5.0e6])
    lat, lon, h = earth.geodetic_from_ecef(r, s)
    assert lat == pytest.approx(math.atan2(5.0e6, 5.0e6), abs=1e-15)
    assert lon == pytest.approx(math.atan2(-4.0, 3.0), abs=1e-15)
    assert h == pytest.approx(float(np.linalg.norm(r)) - 6_371_000.0, abs=1e-8)


def test_bad_input_is_refused():
    with pytest.raises(ValueError, match="within 45000.0 m"):
        earth.geodetic_from_ecef([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="not finite"):
        earth.geodetic_from_ecef([math.nan, 0.0, 7.0e6])
    with pytest.raises(ValueError, match="flattening_nd"):
        earth.Ellipsoid(6.4e6, 1.5)
    with pytest.raises(ValueError, match="a_m"):
        earth.Ellipsoid(-1.0, 0.0)


def test_dcm_ned_from_ecef():
    lat, lon = 0.6, -1.9
    c = earth.dcm_ned_from_ecef(lat, lon)
    sl, cl, so, co = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
    # Stevens, Lewis & Johnson, 3rd ed., ch. 1, written out.
    expected = np.array([[-sl * co, -sl * so, cl], [-so, co, 0.0], [-cl * co, -cl * so, -sl]])
    np.testing.assert_allclose(c, expected, atol=1e-15)
    np.testing.assert_allclose(c @ c.T, np.eye(3), atol=1e-15)
    assert np.linalg.det(c) == pytest.approx(1.0, abs=1e-15)
    # Down is the inward ellipsoid normal: the height gradient is -down.
    dr = earth.ecef_from_geodetic(lat, lon, 1.0) - earth.ecef_from_geodetic(lat, lon, 0.0)
    np.testing.assert_allclose(c @ dr, [0.0, 0.0, -1.0], atol=1e-9)
    # North: increasing latitude; east: increasing longitude.
    dn = earth.ecef_from_geodetic(lat + 1e-7, lon, 0.0) - earth.ecef_from_geodetic(lat, lon, 0.0)
    de = earth.ecef_from_geodetic(lat, lon + 1e-7, 0.0) - earth.ecef_from_geodetic(lat, lon, 0.0)
    # A finite step is a chord: it leaves the tangent plane by half its angle (5e-8 rad).
    assert (c @ dn)[0] > 0 and abs((c @ dn)[1]) < 1e-7 * float(np.linalg.norm(dn))
    assert (c @ de)[1] > 0 and abs((c @ de)[0]) < 1e-7 * float(np.linalg.norm(de))
    # The radii of curvature are the lengths of those steps.
    assert np.linalg.norm(dn) == pytest.approx(earth.WGS84.meridian_radius_m(lat) * 1e-7, rel=1e-6)
    assert np.linalg.norm(de) == pytest.approx(
        earth.WGS84.prime_vertical_radius_m(lat) * math.cos(lat) * 1e-7, rel=1e-6
    )


def test_dcm_ecef_from_eci_rotates_with_the_earth():
    # After one sidereal day (2π/ω) ECEF and ECI coincide again; after a quarter the ECEF x axis
    # has turned to ECI +y.
    c = earth.dcm_ecef_from_eci(0.5 * math.pi / earth.WGS84_OMEGA_RADPS)
    np.testing.assert_allclose(c.T @ [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], atol=1e-15)
