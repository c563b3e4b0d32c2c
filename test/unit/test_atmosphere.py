"""US Standard Atmosphere 1976 against the published standard and the seeds.

Sources
-------
[T1]  NOAA/NASA/USAF, "U.S. Standard Atmosphere, 1976" (NOAA-S/T 76-1562, NASA-TM-X-74335), Part 4,
      Table I, geometric-altitude pages (metric): T [K], p [mb], rho [kg/m^3] as printed (document
      page in the comment).  40,000 ft is from the English-unit pages of Table I (389.97 °R, 393.12
      lbf/ft², 5.8727e-4 slug/ft³), converted exactly.
[T4]  Same document, Part 1, Table 4: layer-base geopotential heights H_b, molecular-scale
      temperatures T_M,b and pressures P_b (the 47, 51 and 71 km' layer boundaries; density at them
      from the same tables, 4 figures).
[T3]  Speed of sound and viscosity, Table III of the same document: sea level 340.294 m/s and
      1.7894e-5 Pa s; isothermal layers 295.069 m/s (216.65 K) and 329.799 m/s (270.65 K); 86 km
      274.1 m/s and 12.53e-6 Pa s (4 figures).
[S0]  Seed 000 numerical application (Mach 0.8, z = 500 m, "US standard atmosphere 76"): rho =
1.170
      kg/m^3 and V_eq = 270.6795 m/s (the z-row entry of its A matrix), i.e. a = 270.6795 / 0.8.

Tolerance: 0.1 % relative (issue 2), except where the printed figure has fewer digits (stated).
"""

import math

import numpy as np
import pytest

from flight_sim import atmosphere
from flight_sim.atmosphere import us76, us76_scalar
from flight_sim.constants import FT_M, G0_MPS2, G0_SEED_MPS2

MB = 100.0  # Pa per millibar
SLUG_FT3 = 14.593902937206 / FT_M**3  # kg/m^3 per slug/ft^3
PSF = 4.4482216152605 / FT_M**2  # Pa per lbf/ft^2

# [T1] geometric altitude [m]: (T [K], p [Pa], rho [kg/m^3]); page of Table I.
TABLE_I = {
    0.0: (288.150, 1.01325e3 * MB, 1.2250),  # p. 53
    500.0: (284.900, 9.5461e2 * MB, 1.1673),  # p. 53
    11_000.0: (216.774, 2.2699e2 * MB, 3.6480e-1),  # p. 59
    20_000.0: (216.650, 5.5293e1 * MB, 8.8910e-2),  # p. 61
    32_000.0: (228.490, 8.8906e0 * MB, 1.3555e-2),  # p. 63
    47_400.0: (270.650, 1.1022e0 * MB, 1.4187e-3),  # p. 65 (first isothermal row above 47 km')
    50_000.0: (270.650, 7.9779e-1 * MB, 1.0269e-3),  # p. 65
    70_000.0: (219.585, 5.2209e-2 * MB, 8.2829e-5),  # p. 67
    80_000.0: (198.639, 1.0524e-2 * MB, 1.8458e-5),  # p. 67
    85_000.0: (188.893, 4.4568e-3 * MB, 8.2196e-6),  # p. 67 (T printed as T_M, see test below)
    86_000.0: (186.87, 3.7338e-3 * MB, 6.958e-6),  # p. 68
    40_000.0 * FT_M: ((389.97 - 0.0) / 1.8, 393.12 * PSF, 5.8727e-4 * SLUG_FT3),  # English pages
}

# [T4] geopotential layer base H_b [m']: (T_M,b [K], P_b [Pa], rho_b [kg/m^3] (4 figures)).
LAYER_BASES = {
    11_000.0: (216.65, 2.2632064e4, 3.6392e-1),
    20_000.0: (216.65, 5.4748887e3, 8.8035e-2),
    32_000.0: (228.65, 8.6801868e2, 1.3225e-2),
    47_000.0: (270.65, 1.1090631e2, 1.4275e-3),
    51_000.0: (270.65, 6.6938874e1, 8.6160e-4),
    71_000.0: (214.65, 3.9564205e0, 6.4211e-5),
}

REL = 1e-3


@pytest.mark.parametrize("h_m", sorted(TABLE_I))
def test_table_i_temperature_pressure_density(h_m):
    t_ref, p_ref, rho_ref = TABLE_I[h_m]
    s = us76(h_m)
    assert s.T == pytest.approx(t_ref, rel=REL)
    assert s.p == pytest.approx(p_ref, rel=REL)
    assert s.rho == pytest.approx(rho_ref, rel=REL)


@pytest.mark.parametrize("big_h_m", sorted(LAYER_BASES))
def test_layer_boundaries_47_51_71_km_geopotential(big_h_m):
    """The 11, 20, 32, 47, 51, 71 km' layer boundaries (Table 4), reached through eq. 18's
    inverse."""
    t_ref, p_ref, rho_ref = LAYER_BASES[big_h_m]
    h = atmosphere.geometric_altitude(big_h_m)
    s = us76(h)
    assert s.H_m == pytest.approx(big_h_m, abs=1e-6)
    assert s.T == pytest.approx(t_ref, rel=REL)
    assert s.p == pytest.approx(p_ref, rel=REL)
    assert s.rho == pytest.approx(rho_ref, rel=REL)


@pytest.mark.parametrize(
    "h_m, a_ref",
    [
        (0.0, 340.294),
        (11_000.0 * 1.003, 295.069),
        (20_000.0, 295.069),
        (40_000.0 * FT_M, 295.069),
        (atmosphere.geometric_altitude(47_000.0), 329.799),
        (atmosphere.geometric_altitude(51_000.0), 329.799),
        (86_000.0, 274.1),
    ],
)
def test_speed_of_sound_table_iii(h_m, a_ref):
    assert us76(h_m).a == pytest.approx(a_ref, rel=REL)


def test_viscosity_sutherland_table_iii():
    assert us76(0.0).mu == pytest.approx(1.7894e-5, rel=REL)
    assert us76(86_000.0).mu == pytest.approx(12.53e-6, rel=REL)


def test_seed_000_values_at_500_m():
    s = us76(500.0)
    # a: the seed's V_eq = 270.6795 m/s at Mach 0.8; 1e-4 is the printed figure's own resolution.
    assert s.a == pytest.approx(270.6795 / 0.8, rel=1e-4)
    # rho: the seed prints 1.170 where Table I prints 1.1673 (0.23 % apart; docs/ARCHITECTURE.md,
    # "Seed discrepancies"): the seed's 3-figure value is matched to 0.3 %.
    assert s.rho == pytest.approx(1.170, rel=3e-3)


def test_kinetic_temperature_above_80_km_uses_table_8():
    """From 80 to 86 km T = T_M M/M0 (Table 8); at 85 km Table I prints T_M = 188.893 K."""
    s = us76(85_000.0)
    assert s.T_M == pytest.approx(188.893, abs=5e-4)
    assert s.T == pytest.approx(s.T_M * 0.999694, rel=1e-12)  # Table 8 row at 85.0 km
    assert us76(86_000.0).T == pytest.approx(186.87, abs=5e-3)  # Table I, p. 68 (T7 = 186.8673 K)
    assert us76(79_000.0).T == us76(79_000.0).T_M


def test_vectorized_equals_scalar_paths():
    h = np.array(
        [
            -4000.0,
            0.0,
            250.0,
            10_999.0,
            11_019.0676,
            30_000.0,
            47_350.0,
            60_000.0,
            80_250.0,
            85_999.9,
            86_000.0,
        ]
    )
    s = us76(h)
    assert s.T.shape == h.shape
    for i, hi in enumerate(h):
        t, p, rho, a = us76_scalar(hi)
        assert (t, p, rho, a) == pytest.approx((s.T[i], s.p[i], s.rho[i], s.a[i]), rel=1e-12)
        one = us76(float(hi))
        assert isinstance(one.T, float)
        assert one.rho == pytest.approx(s.rho[i], rel=1e-14)


def test_continuity_at_layer_boundaries():
    for big_h in (11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0):
        h = atmosphere.geometric_altitude(big_h)
        lo, hi = us76(h - 1e-6), us76(h + 1e-6)
        assert lo.p == pytest.approx(hi.p, rel=1e-9)
        assert lo.T == pytest.approx(hi.T, rel=1e-9)


def test_gravity_inverse_square_and_constant():
    # g0 (r0/(r0+h))^2: exactly g0/4 at h = r0 (US76 eq. 17); constant option returns g0 anywhere.
    r0 = 6_356_766.0
    assert atmosphere.gravity(r0) == pytest.approx(G0_MPS2 / 4.0, rel=1e-15)
    assert atmosphere.gravity(0.0) == G0_MPS2
    assert atmosphere.gravity(10_000.0, model="constant", g0=G0_SEED_MPS2) == G0_SEED_MPS2
    g = atmosphere.gravity(np.array([0.0, 86_000.0]))
    assert g[1] == pytest.approx(9.80665 * (r0 / (r0 + 86_000.0)) ** 2, rel=1e-15)
    assert us76(86_000.0).g == pytest.approx(g[1], rel=1e-15)
    with pytest.raises(ValueError, match="model"):
        atmosphere.gravity(0.0, model="flat")


@pytest.mark.parametrize("bad", [float("nan"), -5_000.1, 86_000.1, 1e6])
def test_out_of_range_or_nan_raises(bad):
    with pytest.raises(ValueError, match="us76"):
        us76(bad)
    with pytest.raises(ValueError, match="us76"):
        us76_scalar(bad)
    with pytest.raises(ValueError, match="us76"):
        us76(np.array([0.0, bad]))


def test_ratios_and_kinematic_viscosity():
    s = us76(0.0)
    assert (s.theta, s.delta) == (1.0, 1.0)
    assert s.sigma == pytest.approx(1.0, rel=1e-5)
    assert s.nu == pytest.approx(1.4607e-5, rel=REL)  # Table III sea-level kinematic viscosity
    assert math.isclose(s.H_m, 0.0)


# ------------------------------------------------------------------ the plant's compiled table
# flight_sim.atmosphere_kernel: what every fixed-wing plant flies in (issue 13, deliverable 5).


def test_plant_table_meets_1e_6_against_us76_over_the_whole_range():
    """The documented accuracy: relative error <= 1e-6 in rho, a and p against us76 from -5 to
    86 km (dense grid, every 2.5 m; 11,019 m is where the former 10 m linear table missed by
    2.5e-5)."""
    from flight_sim.atmosphere_kernel import shared_table, us76_table_eval

    tab = shared_table()
    h = np.concatenate([np.linspace(-5000.0, 86000.0, 36401), [11_019.0, 11_019.0676]])
    ref = us76(h)
    got = np.array([us76_table_eval(float(x), tab) for x in h])
    for j, want in enumerate((ref.rho, ref.a, ref.p)):
        rel = np.max(np.abs(got[:, j] / want - 1.0))
        assert rel <= 1e-6, (("rho", "a", "p")[j], rel)


@pytest.mark.parametrize(
    "big_h_m", [0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0]
)
def test_plant_table_is_exact_at_layer_boundaries(big_h_m):
    """Every layer base is a table node: the value there and one ulp either side is exact
    (1e-12), so the kink of rho(h) is not smoothed (linear interpolation across 11,019 m was)."""
    from flight_sim.atmosphere_kernel import shared_table, us76_table_eval

    tab = shared_table()
    h = atmosphere.geometric_altitude(big_h_m)
    for x in (np.nextafter(h, -1e9), h, np.nextafter(h, 1e9)):
        rho, a, p = us76_table_eval(float(x), tab)
        s = us76(float(x))
        assert (rho, a, p) == pytest.approx((s.rho, s.a, s.p), rel=1e-12)


@pytest.mark.parametrize("h_m", sorted(TABLE_I))
def test_plant_table_against_the_published_table_i(h_m):
    """The plant's atmosphere against NOAA-S/T 76-1562 Table I [T1]: the printed figures have 5
    significant digits (half a unit of the last digit is up to 5e-5 relative); 1e-4 allows that
    and the standard's own rounding of its constants."""
    from flight_sim.atmosphere_kernel import shared_table, us76_table_eval

    _, p_ref, rho_ref = TABLE_I[h_m]
    rho, _, p = us76_table_eval(h_m, shared_table())
    assert rho == pytest.approx(rho_ref, rel=1e-4)
    assert p == pytest.approx(p_ref, rel=1e-4)


def test_plant_atmosphere_and_validity_cover_86_km():
    """A fixed-wing plant reads US76 up to 86 km (the former table stopped at 32 km) and reports an
    altitude outside -5 .. 86 km through check_validity."""
    from flight_sim.vehicle import load_vehicle

    plant = load_vehicle("b747_cruise").with_density_override(None)
    for h in (11_019.0, 40_000.0, 60_000.0, 85_999.0):  # 11,019 m: the former table's 2.5e-5
        rho, a, p = plant.atmosphere(h)
        s = us76(h)
        assert (rho, a, p) == pytest.approx((s.rho, s.a, s.p), rel=1e-6)
    x = np.zeros(13)
    x[3] = 1.0
    x[7] = 250.0
    for h, ok in ((60_000.0, True), (86_500.0, False), (-5_500.0, False)):
        x[2] = -h
        reasons = plant.check_validity(x).reasons
        assert any("altitude" in r for r in reasons) != ok, (h, reasons)
