"""Sensor models (flight_sim.sensors) shown correct by statistics and against published values.
Size: one test per error term of six models, each with its tolerance derivation; they share the
helpers at the top.

References
----------
[US76]   U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table I: pressure at geometric
         altitude 1 000 m = 8.9876E+04 Pa, 11 000 m = 2.2700E+04 Pa, 20 000 m = 5.5293E+03 Pa.
[1135]   NACA Report 1135 (1953), Table I (isentropic flow, γ = 1.4): p/p_t = 0.84302 at M = 0.5,
         0.65602 at M = 0.8; Table II (normal shock): p_t2/p_1 = 5.6404 at M_1 = 2.0.
[IGRF]   IGRF-13, 2020.0 (Alken et al., Earth Planets Space 73:49, 2021), degree-1 coefficients
         g10, g11, h11; their dipole axis (geomagnetic north pole) is at 80.59° N, 72.68° W.

How the tolerances are set (no test passes by luck): each statistical check is a two-sided
(1 − ALPHA) interval of its estimator's sampling distribution, ALPHA = 1e-6 per check, so any
seed fails a check with probability 1e-6 (the seeds are fixed; the tolerance is what any seed
would meet):

* variance of N iid Gaussian samples: (N − 1) s² / σ² ~ χ²(N − 1), the interval from its
  quantiles; mean: |x̄| ≤ z σ / √N, z = Φ⁻¹(1 − ALPHA/2) = 4.89;
* lag-1 autocorrelation of white noise: ≈ N(0, 1/N), |r1| ≤ z / √N;
* quantization error of inputs spread over many steps: uniform on [−q/2, q/2], mean of e² has
  variance (q⁴/80 − q⁴/144) / N (the uniform's fourth moment), normal interval (N = 20 000).
"""

import math

import numpy as np
import pytest
from scipy import stats

from flight_sim import earth
from flight_sim.atmosphere import us76_scalar
from flight_sim.config import ConfigError, ConfigReader
from flight_sim.earth_declarations import EarthSettings
from flight_sim.sensors import models
from flight_sim.sensors.declarations import GROUPS, PART_GROUPS
from flight_sim.sensors.draws import BLOCK, Draws
from flight_sim.sensors.suite import (
    MODELS,
    SensorSuite,
    SuiteSpec,
    Truth,
    load_suite_spec,
    read_sensors_section,
    truth_from_state,
)
from flight_sim.sim_builder import build_simulation
from flight_sim.simulator_settings import SimulatorSettings

ALPHA = 1e-6
Z = stats.norm.ppf(1.0 - ALPHA / 2.0)
N = 20_000


def _flat(reading):
    """A reading (float, tuple of floats and arrays) as one float array."""
    out = []
    for part in reading if isinstance(reading, tuple) else (reading,):
        out.extend(np.atleast_1d(np.asarray(part, dtype=float)).tolist())
    return np.array(out)


def _var_ok(samples, sigma):
    """(N − 1) s²/σ² inside the (1 − ALPHA) interval of χ²(N − 1)."""
    x = np.asarray(samples)
    n = x.size
    q = (n - 1) * np.var(x, ddof=1) / sigma**2
    lo, hi = stats.chi2.ppf([ALPHA / 2, 1 - ALPHA / 2], n - 1)
    return lo <= q <= hi, (q / (n - 1), lo / (n - 1), hi / (n - 1))


def _mean_ok(samples, sigma):
    x = np.asarray(samples)
    return abs(x.mean()) <= Z * sigma / math.sqrt(x.size), x.mean()


def _lag1_ok(samples):
    x = np.asarray(samples) - np.mean(samples)
    r1 = float(x[1:] @ x[:-1] / (x @ x))
    return abs(r1) <= Z / math.sqrt(x.size), r1


def _parts(name, **changes):
    """The declared defaults of one sensor (the vehicle file's part), every error term off
    unless given."""
    p = {s.name: s.default for s in PART_GROUPS[name]}
    for k in p:
        if k.endswith(
            ("sigma_radps", "sigma_mps2", "sigma_nd", "sigma_rad", "sigma_m", "sigma_mps")
        ):
            p[k] = 0.0
        if (
            k.endswith(("_sigma_pa", "_sigma_t", "_rts", "_rthz"))
            or k.startswith("lsb")
            or "_lsb_" in k
        ):
            p[k] = 0.0
    p.update(changes)
    return p


# ---------------------------------------------------------------------------------- draws
def test_draws_depend_only_on_seed_stream_and_index():
    a = Draws(7, 3, 4)
    forward = np.array([a.row(n).copy() for n in range(3 * BLOCK + 5)])
    b = Draws(7, 3, 4)
    backward = np.array([b.row(n).copy() for n in reversed(range(3 * BLOCK + 5))])[::-1]
    np.testing.assert_array_equal(forward, backward)
    assert not np.array_equal(Draws(8, 3, 4).row(0), forward[0])  # another seed
    assert not np.array_equal(Draws(7, 4, 4).row(0), forward[0])  # another stream
    # the random walk's sum: the same bits whatever was drawn before
    c = Draws(7, 3, 4)
    for n in range(0, 200, 3):
        c.prefix_sum(n)
    np.testing.assert_array_equal(c.prefix_sum(200), Draws(7, 3, 4).prefix_sum(200))
    # Σ of the rows it sums (block totals and a cumulative sum: equal to ~1e-12, not bit for bit)
    np.testing.assert_allclose(
        Draws(7, 3, 4).prefix_sum(190), forward[:190].sum(axis=0), rtol=1e-12
    )
    with pytest.raises(ValueError, match="seed"):
        Draws(-1, 0, 1)


# ------------------------------------------------------------------------------------ IMU
def test_imu_white_noise_has_the_datasheet_density():
    # ADIS16470: 0.008 °/s/√Hz rate noise density; σ = density sqrt(rate/2) at 100 Hz
    density = math.radians(0.008)
    p = _parts("imu", gyro_noise_density_radps_rthz=density, accel_noise_density_mps2_rthz=8.7e-4)
    imu = models.ImuModel(p, seed=11)
    y = np.array([np.concatenate(imu.measure(n, np.zeros(3), np.zeros(3))) for n in range(N)])
    sg = density * math.sqrt(100.0 / 2.0)
    sa = 8.7e-4 * math.sqrt(50.0)
    for axis in range(6):
        sigma = sg if axis < 3 else sa
        ok, info = _var_ok(y[:, axis], sigma)
        assert ok, (axis, info)
        ok, m = _mean_ok(y[:, axis], sigma)
        assert ok, (axis, m)
        ok, r1 = _lag1_ok(y[:, axis])
        assert ok, (axis, r1)


def test_imu_bias_random_walk_increments():
    k = 1.0e-4  # rad/s/√s
    imu = models.ImuModel(
        _parts("imu", gyro_bias_walk_radps_rts=k, accel_bias_walk_mps2_rts=2 * k), 5
    )
    y = np.array([np.concatenate(imu.measure(n, np.zeros(3), np.zeros(3))) for n in range(N + 1)])
    d = np.diff(y, axis=0)  # output increments = walk increments, iid N(0, K² dt)
    for axis in range(6):
        ok, info = _var_ok(d[:, axis], (k if axis < 3 else 2 * k) * math.sqrt(0.01))
        assert ok, (axis, info)
    # skipping samples changes no bit of the bias at a later index (subscribers come and go)
    late = models.ImuModel(
        _parts("imu", gyro_bias_walk_radps_rts=k, accel_bias_walk_mps2_rts=2 * k), 5
    )
    np.testing.assert_array_equal(np.concatenate(late.measure(N, np.zeros(3), np.zeros(3))), y[N])


def test_imu_scale_factor_and_misalignment_spread_across_seeds():
    s_scale, s_mis = 1.0e-3, 2.0e-3
    p = _parts("imu", gyro_scale_sigma_nd=s_scale, gyro_misalign_sigma_rad=s_mis)
    scale, mis = [], []
    for seed in range(1000):  # one error matrix per seed (constants of the run)
        imu = models.ImuModel(p, seed)
        m = np.column_stack([imu.measure(0, e, np.zeros(3))[0] for e in np.eye(3)])
        scale.extend(np.diag(m) - 1.0)
        mis.extend(m[~np.eye(3, dtype=bool)])
    for values, sigma in ((scale, s_scale), (mis, s_mis)):
        ok, info = _var_ok(values, sigma)
        assert ok, info
        ok, mean = _mean_ok(values, sigma)
        assert ok, mean


def test_imu_saturates_at_its_range_and_quantizes_to_its_step():
    lsb = math.radians(0.1)  # the 16-bit output's 0.1 °/s
    p = _parts("imu", gyro_lsb_radps=lsb, accel_lsb_mps2=1.25e-3 * 9.80665)
    imu = models.ImuModel(p, 1)
    g, _ = imu.measure(0, np.array([100.0, -100.0, 0.0]), np.zeros(3))
    rng = p["gyro_range_radps"]
    assert abs(g[0] - rng) <= lsb / 2 and abs(g[1] + rng) <= lsb / 2  # ±2000 °/s
    x = np.random.default_rng(3).uniform(-1.0, 1.0, (N, 3))
    e = np.array([imu.measure(1, xi, np.zeros(3))[0] for xi in x]) - x
    counts = (e + x) / lsb
    np.testing.assert_allclose(counts, np.round(counts), atol=1e-9)  # whole steps
    ms = float(np.mean(e[:, 0] ** 2))
    se = lsb**2 * math.sqrt((1 / 80 - 1 / 144) / N)
    assert abs(ms - lsb**2 / 12) <= Z * se, (ms, lsb**2 / 12)


# ----------------------------------------------------------------------------------- GNSS
def test_gnss_errors_in_metres_and_the_flat_earth_mapping():
    p = _parts("gnss", horizontal_sigma_m=2.12, vertical_sigma_m=4.25, velocity_sigma_mps=0.0425)
    gnss = models.GnssModel(p, 9)
    lat0, lon0, h0 = math.radians(47.0), math.radians(-122.0), 10_000.0
    y = np.array([(*gnss.measure(n, lat0, lon0, h0, np.zeros(3))[:3],) for n in range(N)])
    v = np.array([gnss.measure(n, lat0, lon0, h0, np.zeros(3))[3] for n in range(N)])
    w = earth.WGS84
    north = (y[:, 0] - lat0) * (w.meridian_radius_m(lat0) + h0)
    east = (y[:, 1] - lon0) * (w.prime_vertical_radius_m(lat0) + h0) * math.cos(lat0)
    for values, sigma in ((north, 2.12), (east, 2.12), (y[:, 2] - h0, 4.25)):
        # the metres-per-radian factor at the true point vs the noisy one: < 1e-9 relative
        assert _var_ok(values, sigma)[0], _var_ok(values, sigma)[1]
    for axis in range(3):
        assert _var_ok(v[:, axis], 0.0425)[0]
    # flat-Earth mapping: 1 km north = 1 km / M(lat0) of latitude, altitude = -z, and back
    lat, lon, h = earth.geodetic_from_flat_ned(lat0, lon0, np.array([1000.0, -500.0, -12192.0]))
    assert (lat - lat0) * w.meridian_radius_m(lat0) == pytest.approx(1000.0, rel=1e-12)
    assert h == 12192.0
    np.testing.assert_allclose(
        earth.flat_ned_from_geodetic(lat0, lon0, lat, lon, h),
        (1000.0, -500.0, -12192.0),
        atol=1e-8,
    )


def test_gnss_latency_publishes_the_measurement_of_its_stamp():
    spec = load_suite_spec("b747_cruise")
    parts = {"gnss": _parts("gnss", rate_hz=10.0, latency_s=0.1)}
    suite = SensorSuite(SuiteSpec(parts, "test"), 1)
    x = np.zeros(13)
    x[3] = 1.0
    seen = {}
    for k in range(0, 31):  # 10 ms frames, altitude = frame index
        t_ns = k * 10_000_000
        truth = Truth(x, None, 0.8, -2.1, float(k), 200.0, 0.0, 0.0, 0.6)
        for _name, (stamp, r) in suite.measure(t_ns, truth).items():
            seen[t_ns] = (stamp, r[2])
    # published at 0.1, 0.2, 0.3 s, stamped 0, 0.1, 0.2 s, carrying the height of the stamp
    assert seen == {1e8: (0, 0.0), 2e8: (100_000_000, 10.0), 3e8: (200_000_000, 20.0)}
    assert spec is not None and spec.parts["gnss"]["latency_s"] == pytest.approx(0.1)


# ------------------------------------------------------------------- air data, magnetometer
def test_baro_noise_offset_and_pressure_altitude():
    baro = models.BaroModel(_parts("baro", noise_sigma_pa=1.2), 2)
    y = np.array([baro.measure(n, 20_000.0) for n in range(N)]) - 20_000.0
    assert _var_ok(y, 1.2)[0] and _mean_ok(y, 1.2)[0]
    offsets = [
        models.BaroModel(_parts("baro", offset_sigma_pa=50.0), s).offset_pa for s in range(2000)
    ]
    assert _var_ok(offsets, 50.0)[0] and _mean_ok(offsets, 50.0)[0]
    q = models.BaroModel(_parts("baro", lsb_pa=1.0), 2).measure(0, 20_000.4)
    assert q == 20_000.0
    # [US76] Table I to its 5 digits: ±0.5 in the last digit / (ρ g) < 0.07 m
    for h, p in ((1000.0, 8.9876e4), (11000.0, 2.2700e4), (20000.0, 5.5293e3)):
        assert models.pressure_altitude_m(p) == pytest.approx(
            h, abs=0.5 * 10 ** (math.floor(math.log10(p)) - 4) / (us76_scalar(h)[2] * 9.7) + 1e-6
        )
        assert models.pressure_altitude_m(us76_scalar(h)[1]) == pytest.approx(h, abs=1e-6)


def test_pitot_impact_pressure_against_naca_1135():
    for mach, p_over_pt in ((0.5, 0.84302), (0.8, 0.65602)):
        assert models.impact_pressure_pa(1.0, mach) + 1.0 == pytest.approx(
            1.0 / p_over_pt, rel=1e-5
        )
        assert models.mach_from_impact_pressure(
            models.impact_pressure_pa(1.0, mach), 1.0
        ) == pytest.approx(mach, rel=1e-12)
    assert models.impact_pressure_pa(1.0, 2.0) + 1.0 == pytest.approx(5.6404, rel=1e-4)
    pitot = models.PitotModel(_parts("pitot", noise_sigma_pa=5.0), 4)
    y = np.array([pitot.measure(n, 9800.0) for n in range(N)]) - 9800.0
    assert _var_ok(y, 5.0)[0] and _mean_ok(y, 5.0)[0]
    assert models.PitotModel(_parts("pitot"), 4).measure(0, 1e6) == pytest.approx(5 * 6894.757)


def test_dipole_field_against_the_textbook_dipole_in_geomagnetic_coordinates():
    # A centred dipole of strength B0 = |g| (IGRF n = 1 terms): in geomagnetic colatitude θm,
    # B_r = −2 B0 (a/r)³ cos θm, B_θ = −B0 (a/r)³ sin θm (e.g. Merrill, McElhinny & McFadden,
    # "The Magnetic Field of the Earth" (1996), eq. 2.3.6); the geomagnetic north pole (field
    # down) lies along −g.
    g = models.IGRF13_DIPOLE_T
    b0 = float(np.linalg.norm(g))
    pole = -g / b0
    rng = np.random.default_rng(0)
    for _ in range(50):
        u = rng.normal(size=3)
        u /= np.linalg.norm(u)
        r = rng.uniform(6.3e6, 7.0e6)
        b = models.dipole_field_ecef_t(r * u)
        cos_t = float(u @ pole)
        k = (models.IGRF_RADIUS_M / r) ** 3
        # unit vector of increasing colatitude: away from the pole, tangent to the sphere
        e_t = cos_t * u - pole
        e_t = e_t / np.linalg.norm(e_t)
        np.testing.assert_allclose(float(b @ u), -2.0 * b0 * k * cos_t, rtol=1e-10, atol=1e-18)
        np.testing.assert_allclose(
            float(b @ e_t), -b0 * k * math.sqrt(1 - cos_t**2), rtol=1e-10, atol=1e-18
        )
    lat = math.degrees(math.asin(pole[2]))
    lon = math.degrees(math.atan2(pole[1], pole[0]))
    assert lat == pytest.approx(80.59, abs=0.01) and lon == pytest.approx(-72.68, abs=0.01)
    ned = models.dipole_field_ned_t(math.radians(47.46), math.radians(-122.31), 0.0)
    ref = earth.dcm_ned_from_ecef(
        math.radians(47.46), math.radians(-122.31)
    ) @ models.dipole_field_ecef_t(
        earth.ecef_from_geodetic(math.radians(47.46), math.radians(-122.31), 0.0)
    )
    np.testing.assert_allclose(ned, ref, rtol=1e-12, atol=1e-18)
    assert ned[2] > 0.0 and ned[0] > 0.0  # northern hemisphere: pointing north and down


def test_magnetometer_and_vanes_noise():
    mag = models.MagModel(_parts("mag", noise_sigma_t=2.0e-7), 6)
    y = np.array([mag.measure(n, np.array([2e-5, 0.0, 4e-5])) for n in range(N)]) - [
        2e-5,
        0.0,
        4e-5,
    ]
    for axis in range(3):
        assert _var_ok(y[:, axis], 2.0e-7)[0]
    vanes = models.VanesModel(_parts("vanes", noise_sigma_rad=math.radians(0.05)), 8)
    a = np.array([vanes.measure(n, 0.02, -0.01) for n in range(N)]) - [0.02, -0.01]
    for axis in range(2):
        assert _var_ok(a[:, axis], math.radians(0.05))[0]
    assert models.VanesModel(_parts("vanes"), 8).measure(0, 2.0, -2.0) == pytest.approx(
        (math.radians(45), -math.radians(45))
    )


# ------------------------------------------------------------------------ suite and files
def test_the_747_sensor_section_names_its_parts_and_schedule():
    spec = load_suite_spec("b747_cruise")
    assert {k: v["part"] for k, v in spec.parts.items()} == {
        "imu": "Analog Devices ADIS16470",
        "gnss": "u-blox NEO-M8N",
        "baro": "TE Connectivity MS5611-01BA03",
        "pitot": "TE Connectivity MS4525DO-DS5AI005DP",
        "mag": "Honeywell HMC5883L",
        "vanes": "SpaceAge Control 100386 air data boom (vanes)",
    }
    # the file's figures are the declarations' defaults (one source of the part numbers)
    for name, group in PART_GROUPS.items():
        for s in group:
            if s.kind == "float":
                assert spec.parts[name][s.name] == pytest.approx(s.default, rel=1e-6), (
                    name,
                    s.name,
                )
    spec.check_frame(10_000_000)
    with pytest.raises(ValueError, match="sensors.imu.rate_hz"):
        spec.check_frame(30_000_000)
    assert dict(spec.due(0)) == {"imu": 0, "baro": 0, "pitot": 0, "mag": 0, "vanes": 0}
    assert dict(spec.due(100_000_000)) == {
        "imu": 10,
        "gnss": 0,
        "baro": 5,
        "pitot": 5,
        "mag": 5,
        "vanes": 5,
    }
    assert load_suite_spec("x500") is None
    assert len(GROUPS) == 7


@pytest.mark.parametrize(
    "section, key",
    [
        ({"imu": {"rate_hz": -1.0}}, "sensors.imu.rate_hz"),
        ({"imu": {"gyro_range": 1.0}}, "sensors.imu"),
        ({"sonar": {}}, "sensors"),
    ],
)
def test_a_bad_sensor_section_is_refused_naming_file_and_key(section, key):
    with pytest.raises(ConfigError) as e:
        read_sensors_section(ConfigReader(section, "v.yaml", "sensors"), "v.yaml")
    assert "v.yaml" in str(e.value) and key in str(e.value)


def test_a_suite_gives_the_same_bits_whoever_listens():
    spec = load_suite_spec("b747_cruise")
    x = np.zeros(13)
    x[3], x[7] = 1.0, 235.9

    def truth(k):
        return Truth(
            x, np.array([0.01, 0.0, -9.81]), 0.8, -2.1, 12192.0 + k, 235.9, 0.0, 0.001 * k, 0.8
        )

    every = SensorSuite(spec, 3)
    some = SensorSuite(spec, 3)
    for k in range(300):
        t = k * 10_000_000
        a = every.measure(t, truth(k))
        b = some.measure(t, truth(k), wanted=("gnss",) if k < 250 else tuple(a))
        if k >= 250:
            for name in a:
                np.testing.assert_array_equal(_flat(a[name][1]), _flat(b[name][1]), err_msg=name)


def test_config_validation_reads_the_sensors_section(tmp_path):
    from flight_apps.validate import validate_file
    from flight_sim.config import config_dir

    text = (config_dir() / "vehicles" / "b747_cruise.yaml").read_text()
    bad = tmp_path / "b747_bad_sensors.yaml"
    bad.write_text(text.replace("    latency_s: 0.1", "    latency_s: -0.1"))
    result = validate_file(bad, "vehicle")
    assert result.error and "sensors.gnss.latency_s" in result.error and str(bad) in result.error
    assert validate_file(config_dir() / "vehicles" / "b747_cruise.yaml", "vehicle").error in (
        "",
        None,
    )


#: one truth per sensor (the arguments of its measure after n), SI
_TRUTH = {
    "imu": (np.array([0.01, -0.02, 0.03]), np.array([0.1, 0.2, -9.8])),
    "gnss": (0.8, -2.1, 12192.0, np.array([235.9, 1.0, -0.5])),
    "baro": (18_750.0,),
    "pitot": (9_800.0,),
    "mag": (np.array([1.8e-5, 3.6e-6, 4.6e-5]),),
    "vanes": (0.02, -0.01),
}


@pytest.mark.parametrize("name", sorted(MODELS))
def test_every_sensor_model_keeps_the_contract(name):
    """Every model of the suite (suite.MODELS, the SensorModel implementations): built from its
    group's defaults; a pure function of (seed, n, truth) whatever was measured before; the truth
    itself with every error term off; its parts declared in the vehicle file's group."""
    cls = MODELS[name]
    p = {s.name: s.default for s in PART_GROUPS[name]}
    a, b = cls(p, 4), cls(p, 4)
    first = _flat(a.measure(700, *_TRUTH[name]))
    for n in (3, 999, 12):
        a.measure(n, *_TRUTH[name])
    np.testing.assert_array_equal(_flat(a.measure(700, *_TRUTH[name])), first)
    np.testing.assert_array_equal(_flat(b.measure(700, *_TRUTH[name])), first)
    assert not np.array_equal(_flat(cls(p, 5).measure(700, *_TRUTH[name])), first)
    ideal = cls(_parts(name), 4)
    np.testing.assert_allclose(
        _flat(ideal.measure(9, *_TRUTH[name])), _flat(_TRUTH[name]), rtol=1e-12
    )
    assert set(MODELS) == set(PART_GROUPS)


def test_gnss_over_the_wgs84_earth_reads_the_simulations_geodetic_truth():
    # the simulator feeds the suite BuiltSimulation.geodetic (truth/navsat's position), so over
    # a round Earth each fix is the ECEF truth (Heikkinen) plus the part's noise: every error
    # within 5 sigma, the mean north/east error within 5 sigma / sqrt(n); the origin far from 0, 0
    # (KFFA) so that a fix mapped about another origin would be thousands of km off
    lat0, lon0 = math.radians(36.01916667), math.radians(-75.67444444)
    wgs84 = EarthSettings(model="wgs84", origin_lat_rad=lat0, origin_lon_rad=lon0)
    built = build_simulation(SimulatorSettings(vehicle="b747_cruise", earth=wgs84))
    spec = load_suite_spec("b747_cruise")
    g = spec.parts["gnss"]
    suite = SensorSuite(SuiteSpec({"gnss": g}, "test"), 1)
    sim = built.sim
    m_n = earth.WGS84.meridian_radius_m(lat0)
    n_e = earth.WGS84.prime_vertical_radius_m(lat0) * math.cos(lat0)
    truth_at, errors = {}, []
    for _ in range(500):  # 5 s at 100 Hz: 50 fixes
        geo = built.geodetic(sim.x)
        truth_at[sim.t_ns] = geo
        out = built.outputs()
        got = suite.measure(sim.t_ns, truth_from_state(sim.x, None, out, geo))
        if "gnss" in got:
            stamp, (lat, lon, h, _v) = got["gnss"]
            tl, tn, th = truth_at[stamp]
            errors.append(((lat - tl) * m_n, (lon - tn) * n_e, h - th))
        sim.advance_frame(0.0)
    e = np.array(errors)
    assert len(e) >= 45
    assert abs(built.geodetic(sim.x)[0] - lat0) < 0.01  # flying about the earth.origin_* point
    sh, sv = g["horizontal_sigma_m"], g["vertical_sigma_m"]
    assert np.all(np.abs(e[:, :2]) < 5 * sh) and np.all(np.abs(e[:, 2]) < 5 * sv)
    assert np.all(np.abs(e[:, :2].mean(axis=0)) < 5 * sh / math.sqrt(len(e)))
