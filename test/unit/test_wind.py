"""Wind shear, the discrete 1-cosine gust and their sum with turbulence
(flight_sim.environment.wind).

References
----------
[8785C]  MIL-F-8785C 3.7.2.3 (logarithmic profile, h_ref = 20 ft, z0 = 0.15 ft Category C,
         2.0 ft otherwise) and 3.7.3 (the discrete gust (V_m / 2)(1 - cos(pi x / d_m))).
The values below are hand evaluations of those formulas (digits given); tolerances are round-off.
"""

import math

import numpy as np
import pytest

from flight_sim.constants import FT_M
from flight_sim.environment.turbulence import TurbulenceField
from flight_sim.environment.turbulence_scales import KNOT_MPS
from flight_sim.environment.wind import (
    H_REF_20FT_M,
    Z0_CATEGORY_C_M,
    Z0_OTHER_M,
    OneMinusCosineGust,
    ShearProfile,
    WindModel,
    mean_wind_frame_dcm,
)


def test_log_shear_is_mil_f_8785c():
    shear = ShearProfile("log", H_REF_20FT_M, Z0_OTHER_M)
    # 30 kt at 20 ft, z0 = 2 ft: at 100 ft 30 ln(50) / ln(10) = 50.9691 kt.
    assert 30.0 * shear.factor(100 * FT_M) == pytest.approx(50.9691, abs=1e-4)
    assert shear.factor(H_REF_20FT_M) == pytest.approx(1.0, rel=1e-15)
    assert shear.factor(Z0_OTHER_M) == 0.0 and shear.factor(-1.0) == 0.0
    # Category C (z0 = 0.15 ft): at 200 ft ln(200 / 0.15) / ln(20 / 0.15)
    # = 7.19543 / 4.89285 = 1.47060.
    cat_c = ShearProfile("log", H_REF_20FT_M, Z0_CATEGORY_C_M)
    assert cat_c.factor(200 * FT_M) == pytest.approx(1.47060, abs=1e-5)
    for h in (1.0, 7.0, 50.0, 300.0):
        assert cat_c.factor(h) == pytest.approx(
            math.log(h / Z0_CATEGORY_C_M) / math.log(H_REF_20FT_M / Z0_CATEGORY_C_M), rel=1e-14
        )


def test_power_law_shear():
    shear = ShearProfile("power", h_ref_m=10.0, exponent=1.0 / 7.0)
    assert shear.factor(20.0) == pytest.approx(1.1040895, abs=1e-7)  # 2^(1/7)
    assert shear.factor(80.0) == pytest.approx(1.3459001, abs=1e-7)  # 8^(1/7)
    assert shear.factor(0.0) == 0.0
    assert ShearProfile().factor(123.0) == 1.0


def test_wind_model_scales_the_horizontal_steady_wind():
    w20 = 30 * KNOT_MPS
    model = WindModel((0.0, -w20, 0.5), ShearProfile("log"))
    got = model.wind_ned_mps(0.0, (0.0, 0.0, -100 * FT_M), 60.0)
    np.testing.assert_allclose(got, (0.0, -50.9691 * KNOT_MPS, 0.5), atol=1e-4 * KNOT_MPS)


@pytest.mark.parametrize("shape", ["full", "ramp"])
def test_one_minus_cosine_gust_shape_is_exact(shape):
    d = 120.0
    gust = OneMinusCosineGust((0.0, 3.0, -6.0), d, start_s=2.0, shape=shape)
    x = np.linspace(-50.0, 3 * d, 1001)
    got = np.array([gust.profile(xi) for xi in x])
    inside = (x > 0) & (x < (2 * d if shape == "full" else d))
    want = np.where(inside, 0.5 * (1 - np.cos(np.pi * x / d)), 0.0)
    if shape == "ramp":
        want = np.where(x >= d, 1.0, want)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)
    assert gust.profile(d) == 1.0 and gust.profile(d / 2) == pytest.approx(0.5, abs=1e-15)
    assert gust.profile(2 * d) == (0.0 if shape == "full" else 1.0)
    # Met at 60 m/s from t = 2 s: the peak (x = d) at t = 4 s.
    np.testing.assert_allclose(gust.wind_ned_mps(4.0, 60.0), (0.0, 3.0, -6.0), atol=1e-15)
    np.testing.assert_array_equal(gust.wind_ned_mps(1.9, 60.0), (0.0, 0.0, 0.0))


def test_turbulence_is_resolved_in_the_mean_wind_frame_or_the_body():
    def field():
        return TurbulenceField("dryden", 30.0, 0.01, seed=9, severity="moderate")

    ref = field()
    model = WindModel((0.0, 8.0, 0.0), turbulence=field())
    pos = (0.0, 0.0, -200.0)
    gust = ref.gust_velocity_mps(0.5, 200.0, 60.0)
    got = model.wind_ned_mps(0.5, pos, 60.0)
    # Mean wind to the east: u_g along east, v_g to its right (south), w_g down.
    np.testing.assert_allclose(got, (-gust[1], 8.0 + gust[0], gust[2]), atol=1e-12)
    np.testing.assert_allclose(
        mean_wind_frame_dcm(np.array([0.0, 8.0, 0.0])) @ (1.0, 0.0, 0.0), (0, 1, 0), atol=1e-15
    )
    dcm = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # pitched 90 deg up
    body = WindModel(turbulence=field())
    np.testing.assert_allclose(body.wind_ned_mps(0.5, pos, 60.0, dcm), dcm @ gust, atol=1e-12)
    np.testing.assert_array_equal(
        body.gust_rates_frd_radps(0.5, pos, 60.0), ref.gust_rates_frd_radps(0.5, 200.0, 60.0)
    )
    np.testing.assert_array_equal(WindModel().gust_rates_frd_radps(0.0, pos, 60.0), np.zeros(3))


@pytest.mark.parametrize(
    "make, text",
    [
        (lambda: ShearProfile("cubic"), "shear model 'cubic'"),
        (lambda: ShearProfile("log", h_ref_m=1.0, z0_m=2.0), "must be below h_ref_m"),
        (lambda: ShearProfile("power", exponent=1.5), "exponent must be in"),
        (lambda: OneMinusCosineGust((1.0, 2.0), 10.0), "3 finite numbers"),
        (lambda: OneMinusCosineGust((0.0, 0.0, 1.0), 0.0), "gust length_m must be finite"),
        (lambda: OneMinusCosineGust((0.0, 0.0, 1.0), 5.0, shape="sine"), "gust shape 'sine'"),
        (lambda: WindModel((1.0, math.nan, 0.0)), "steady wind must be 3 finite"),
    ],
)
def test_bad_wind_settings_are_named(make, text):
    with pytest.raises(ValueError, match=text):
        make()


def test_environment_settings_build_the_declared_wind_model():
    from flight_sim.environment.builder import EnvironmentSettings, build_wind_model
    from flight_sim.environment_declarations import ENVIRONMENT

    calm = build_wind_model(EnvironmentSettings(), (3.0, -4.0, 0.0))
    np.testing.assert_array_equal(calm.wind_ned_mps(7.0, (0, 0, -500.0), 80.0), (3.0, -4.0, 0.0))
    assert calm.gusts == () and calm.turbulence is None and calm.shear.model == "none"
    s = EnvironmentSettings.from_values(
        {
            "turbulence_model": "von_karman",
            "turbulence_seed": 4,
            "gust_amplitude_ned_mps": (0, 0, 2),
        }
    )
    model = build_wind_model(s, wingspan_m=20.0, dt_s=0.01)
    assert model.turbulence.model == "von_karman" and model.turbulence.seed == 4
    assert model.gusts[0].length_m == ENVIRONMENT["gust_length_m"].default
    with pytest.raises(ValueError, match="turbulence_wingspan_m is needed"):
        build_wind_model(s, dt_s=0.01)
    with pytest.raises(ValueError, match=r"environment.shear_z0_m = -1.0 out of range"):
        EnvironmentSettings(shear_z0_m=-1.0)
    with pytest.raises(ValueError, match="turbulence_severity 'extreme' is not one of"):
        EnvironmentSettings(turbulence_severity="extreme")
    with pytest.raises(ValueError, match="unknown setting.s. gust_height_m"):
        EnvironmentSettings.from_values({"gust_height_m": 3.0})
