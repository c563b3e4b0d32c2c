"""Tests of the discrete PID building block (flight_control.pid) against analytic responses."""

import math

import control
import numpy as np
import pytest

from flight_control.pid import PID, PIDGains

DT = 0.01


def test_pi_on_constant_error_is_ramp():
    """Analytic: u(t) = k_p e + k_i e t for constant e (forward-rectangle integral: t = k·T
    exactly)."""
    pid = PID(PIDGains(kp=2.0, ki_per_s=0.5), DT)
    u = [pid.update(0.0, 1.0) for _ in range(101)]
    np.testing.assert_allclose(u, 2.0 + 0.5 * np.arange(101) * DT, rtol=1e-12)


def test_filtered_derivative_of_ramp():
    """Analytic: k_d s/(τ s + 1) on a ramp of slope a gives k_d a (1 − e^(−t/τ)); Tustin at T/τ =
    0.1, tolerance 1 % of the final value."""
    g = PIDGains(kp=0.0, kd_s=3.0, derivative_filter_s=0.1, derivative_on="error")
    pid = PID(g, DT)
    a = 2.0
    t = np.arange(0, 201) * DT
    u = np.array([pid.update(-a * tk, 0.0) for tk in t])  # e = a t
    np.testing.assert_allclose(u[1:], 3.0 * a * (1 - np.exp(-t[1:] / 0.1)), atol=0.01 * 3.0 * a)


def test_closed_loop_matches_continuous_pi():
    """Reference: python-control step response of the continuous loop PI·1/(s+1), unity feedback.
    The 100 Hz discrete PI with the plant advanced exactly (ZOH) agrees within 1 % of the step."""
    kp, ki = 1.0, 2.0
    plant = control.tf([1.0], [1.0, 1.0])
    cl = control.feedback(control.tf([kp, ki], [1.0, 0.0]) * plant, 1)
    t = np.arange(0, 801) * DT
    _, y_ref = control.step_response(cl, t)
    ad, bd = math.exp(-DT), 1 - math.exp(-DT)
    pid = PID(PIDGains(kp=kp, ki_per_s=ki), DT)
    y, ys = 0.0, []
    for _ in t:
        ys.append(y)
        u = pid.update(y, 1.0)
        y = ad * y + bd * u
    np.testing.assert_allclose(ys, y_ref, atol=0.01)


def test_measured_rate_derivative():
    """D = −k_d · rate when the rate is measured (θ loop with q): no numerical differentiation."""
    pid = PID(PIDGains(kp=0.0, kd_s=-0.5), DT)
    assert pid.update(0.3, 0.3, measurement_rate=0.2) == pytest.approx(0.1)


def test_derivative_on_measurement_has_no_setpoint_kick():
    pid = PID(PIDGains(kp=1.0, kd_s=1.0, derivative_filter_s=0.05), DT)
    pid.update(0.0, 0.0)
    assert pid.update(0.0, 1.0) == pytest.approx(1.0)  # only k_p·e, no derivative spike


def test_output_limit_and_rate_limit():
    pid = PID(PIDGains(kp=10.0, output_min=-0.3, output_max=0.2, rate_limit_per_s=1.0), DT)
    u = [pid.update(0.0, 1.0) for _ in range(40)]
    np.testing.assert_allclose(np.diff(u[:15]), 0.01, rtol=1e-9)  # 1 /s at 100 Hz
    assert max(u) == pytest.approx(0.2)
    assert pid.saturated


@pytest.mark.parametrize("mode", ["clamp", "back_calculation"])
def test_anti_windup_releases_promptly(mode):
    """A saturated PI held 20 s at a large error: an unprotected integrator would reach k_i·e·20 =
    20 and take ~20 s to unwind.  With anti-windup the output leaves the limit within 0.5 s of the
    error reversing (back-calculation with T_t = 0.1 s; clamping within one sample)."""
    g = PIDGains(
        kp=1.0,
        ki_per_s=1.0,
        output_min=-1.0,
        output_max=1.0,
        anti_windup=mode,
        tracking_time_s=0.1,
    )
    pid = PID(g, DT)
    for _ in range(2000):
        pid.update(0.0, 1.0)
    assert pid.integral < 1.0 + 1e-9
    u = [pid.update(0.0, -0.5) for _ in range(50)]
    assert u[-1] < 1.0 - 0.1
    naive = PID(PIDGains(kp=1.0, ki_per_s=1.0), DT)  # same gains, no limits: the wound-up integral
    for _ in range(2000):
        naive.update(0.0, 1.0)
    assert naive.integral == pytest.approx(20.0, rel=1e-3)


def test_bumpless_engage_and_disengage():
    pid = PID(PIDGains(kp=-0.5, ki_per_s=-0.5, kd_s=-0.5), DT, engaged=False)
    pid.hold(-0.04)
    assert pid.update(0.01, 0.03) == -0.04  # manual: held output
    pid.engage(0.01, 0.03)
    assert pid.update(0.01, 0.03) == pytest.approx(-0.04, abs=1e-12)  # no jump at engage
    pid.disengage()
    assert pid.update(0.2, 0.03) == pytest.approx(pid.output)


def test_set_gains_validates_and_is_bumpless():
    pid = PID(PIDGains(kp=1.0), DT)
    u0 = pid.update(0.0, 0.5)
    res = pid.set_gains(kp=-3.0, output_min=2.0, output_max=1.0)
    assert not res and "output_min" in res.reason
    assert pid.gains.kp == 1.0  # refused: unchanged
    res = pid.set_gains(kq=2.0)
    assert not res and "unknown gain 'kq'" in res.reason
    res = pid.set_gains(ki_per_s=float("nan"))
    assert not res and "ki_per_s" in res.reason
    assert pid.set_gains(kp=2.0)
    assert pid.update(0.0, 0.5) == pytest.approx(
        u0
    )  # same error: output continuous across the change


def test_constructor_refuses_bad_values():
    with pytest.raises(ValueError, match="anti_windup"):
        PIDGains(kp=1.0, anti_windup="none")
    with pytest.raises(ValueError, match="dt_s"):
        PID(PIDGains(kp=1.0), 0.0)
    with pytest.raises(ValueError, match="finite"):
        PID(PIDGains(kp=1.0), DT).update(float("nan"), 0.0)
