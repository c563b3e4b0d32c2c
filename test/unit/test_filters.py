"""Tests of flight_control.filters against scipy's bilinear transform and analytic responses."""

import math

import numpy as np
import pytest
from scipy import signal

from flight_control.filters import FirstOrderFilter, FirstOrderTF, LeadLag, LowPass, Washout

DT = 0.01  # 100 Hz, the controllers' rate


@pytest.mark.parametrize(
    "num,den",
    [
        ([1.0, 0.0], [1.0, 0.1]),  # washout, seed 001 (ω0 = 0.1 rad/s)
        ([0.0, 5.0], [1.0, 5.0]),  # low-pass
        ([2.0, 4.0], [1.0, 8.0]),
    ],
)  # lead 2(s+2)/(s+8)
def test_coefficients_match_scipy_bilinear(num, den):
    """Reference: scipy.signal.cont2discrete(method='bilinear') (Tustin); exact to round-off."""
    f = FirstOrderFilter(FirstOrderTF(num[0], num[1], den[0], den[1]), DT)
    bd, ad, _ = signal.cont2discrete((np.trim_zeros(num, "f"), den), DT, method="bilinear")
    bd = np.ravel(bd)[-2:] / ad[0]
    ad = np.asarray(ad) / ad[0]
    n, d = f.coefficients
    np.testing.assert_allclose(n, bd, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(d, ad, rtol=1e-12, atol=1e-14)


def test_washout_step_response_is_exponential():
    """Analytic: the step response of s/(s+ω0) is exp(−ω0 t).  Tustin error at ω0 T = 1e-3 is
    O((ω0T)²) per unit time, plus the half-sample initial value 2/(2+ω0T) ≈ 1 − 5e-4: tolerance
    1e-3."""
    w = Washout(0.1, DT)
    t = np.arange(1, 3001) * DT
    y = np.array([w.update(1.0) for _ in t])
    np.testing.assert_allclose(y, np.exp(-0.1 * (t - 0.5 * DT)), atol=1e-3)
    assert (
        abs(y[-1]) < 0.06
    )  # after 30 s = 3/ω0 the steady yaw rate is washed out to e^-3 = 0.0498


def test_washout_blocks_dc_and_passes_dutch_roll():
    """Seed 001: |W(jω0)| = 1/√2, W(0) = 0, |W| → 1 above ω0; 747 dutch roll ω_n = 0.947 rad/s."""
    w = Washout(0.1, DT)
    assert abs(w.tf.frequency_response(0.1)) == pytest.approx(1 / math.sqrt(2), rel=1e-12)
    assert w.tf.dc_gain == 0.0
    assert abs(w.tf.frequency_response(0.947)) == pytest.approx(
        0.947 / math.hypot(0.947, 0.1), rel=1e-12
    )
    # Discrete frequency response at the dutch-roll frequency: within 0.01 % of continuous
    # (warping).
    _, h = signal.freqz(*w.coefficients, worN=[0.947 * DT])
    assert abs(h[0]) == pytest.approx(abs(w.tf.frequency_response(0.947)), rel=1e-4)


def test_lowpass_dc_gain_and_reset_steady_state():
    f = LowPass(2.0, DT)
    f.reset(3.0)
    assert f.update(3.0) == pytest.approx(
        3.0, rel=1e-12
    )  # steady state kept: DC gain 1 exactly (Tustin)
    w = Washout(0.1, DT)
    w.reset(5.0)
    assert w.update(5.0) == pytest.approx(0.0, abs=1e-12)


def test_lead_phase_maximum():
    """Analytic: a lead (ω_z=1, ω_p=10) peaks at asin(9/11) = 54.9° at √10 rad/s."""
    f = LeadLag(1.0, 10.0, DT, gain=2.0)
    assert math.degrees(f.max_phase_rad) == pytest.approx(
        math.degrees(math.asin(9 / 11)), rel=1e-12
    )
    phase = np.angle(f.tf.frequency_response(math.sqrt(10.0)))
    assert phase == pytest.approx(f.max_phase_rad, rel=1e-9)
    assert f.tf.dc_gain == 2.0


def test_prewarp_exact_at_its_frequency():
    wp = 20.0
    f = FirstOrderFilter(FirstOrderTF(0.0, 20.0, 1.0, 20.0), 0.05, prewarp_radps=wp)
    _, h = signal.freqz(*f.coefficients, worN=[wp * 0.05])
    assert abs(h[0]) == pytest.approx(1 / math.sqrt(2), rel=1e-12)


@pytest.mark.parametrize(
    "kwargs,match",
    [
        (dict(omega0_radps=0.0, dt_s=DT), "omega0_radps"),
        (dict(omega0_radps=0.1, dt_s=-1.0), "dt_s"),
        (dict(omega0_radps=float("nan"), dt_s=DT), "omega0_radps"),
    ],
)
def test_bad_parameters_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Washout(**kwargs)


def test_bad_input_refused_and_state_unchanged():
    w = Washout(0.1, DT)
    y1 = w.update(1.0)
    with pytest.raises(ValueError, match="finite"):
        w.update(float("inf"))
    assert w.output == y1
    with pytest.raises(ValueError, match="denominator"):
        FirstOrderTF(1.0, 0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="Nyquist"):
        FirstOrderFilter(FirstOrderTF(0.0, 1.0, 1.0, 1.0), 0.1, prewarp_radps=40.0)
