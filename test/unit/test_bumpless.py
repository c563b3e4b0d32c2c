"""Bumpless engagement of every loop with a large setpoint error (issue 17, deliverable 2).

Each loop is engaged with the measurement far from its setpoint and the actuator at its trim (or
deflected), the measurement then held frozen: the first output must equal the actuator position
(bumpless), every later output must move toward the setpoint (the sign the model's conventions
demand: docs/autopilot.md, "Sign conventions") and stay within the loop's limits, and once the
transfer time has passed the output must be the plain law's value, i.e. no part of the
engagement error stays as an offset.  The expected values are hand derivations from the laws of
docs/autopilot.md (δa = k_p (p_r − p) with p_r = sat(k_φ (φ_r − φ)), …), not earlier output.

Regression (issue 17, item 2): ``RollAutopilot(gains.roll, 0.01).engage(0, 0, 0.5236, 0)`` gave an
inner bias of +2.356 and a first output of +0.349 rad: full *left* aileron for a right bank.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from flight_control import offline
from flight_control import quadrotor as fq
from flight_control.autopilot import (
    AirspeedHold,
    AltitudeHold,
    HeadingHold,
    PitchHold,
    RollAutopilot,
    RollRateLoop,
    YawDamper,
    load_gains,
)
from flight_control.pid import PID, PIDGains
from flight_sim import frames
from flight_sim.trim import trim
from flight_sim.vehicle import load_vehicle

DT = 0.01
GAINS = load_gains("b747_autopilot")
#: Samples to look at: twice the transfer time (1 s) at 100 Hz.
N = 200


def _transfer_samples(pid):
    return int(round(pid.gains.transfer_time_s / pid.dt_s))


def _check_monotone_toward(u, u0, sign, lo, hi):
    """u[0] == u0; then every step moves in ``sign`` (or stays on a limit); all within [lo, hi]."""
    assert u[0] == pytest.approx(u0, abs=1e-12), "not bumpless: first output differs"
    du = np.diff(u)
    assert np.all(sign * du >= -1e-12), f"output moved away from the setpoint: {du[sign * du < 0]}"
    assert sign * (u[5] - u0) > 0.0, "output does not move toward the setpoint"
    assert np.all(u >= lo - 1e-12) and np.all(u <= hi + 1e-12), "output outside its limits"


def test_roll_engage_regression_of_issue_17():
    """The reported case: engaged at φ = 0, p = 0 with φ_r = 30°, aileron at trim 0."""
    g = GAINS.roll
    ra = RollAutopilot(g, DT)
    ra.engage(0.0, 0.0, 0.5236, 0.0)
    lim = g.aileron_limit_rad
    assert abs(ra.p_ref_radps) <= g.p_ref_limit_radps + 1e-15  # the limited p_r feeds the inner
    u = np.array([ra.update(0.0, 0.0, 0.5236) for _ in range(N)])
    # δa < 0 rolls right (L_δa < 0): the first commands go negative, never to +0.349
    _check_monotone_toward(u, 0.0, -1.0, -lim, lim)
    assert u.max() <= 1e-12
    # hand derivation: the transfer ramps k_p p_r,lim in over 100 samples: δa_k = k_p p_lim k/100
    k_p, p_lim = g.k_p, g.p_ref_limit_radps
    np.testing.assert_allclose(u[1:6], [k_p * p_lim * k / 100 for k in range(1, 6)], rtol=1e-9)
    assert u[-1] == pytest.approx(max(k_p * p_lim, -lim), abs=1e-12)  # the law (limited)


@pytest.mark.parametrize("phi0,phi_ref", [(0.0, 0.5236), (0.49, 0.0), (-0.4, 0.6), (0.3, -1.2)])
@pytest.mark.parametrize("aileron0_deg", [0.0, 5.0, -5.0])
def test_roll_autopilot_engages_toward_the_setpoint(phi0, phi_ref, aileron0_deg):
    """Both signs, a held φ_r beyond the φ_r limit, the aileron away from trim (trim 0.01 rad)."""
    g = GAINS.roll
    trim_rad = 0.01
    ra = RollAutopilot(g, DT)
    ra.set_trim(trim_rad)
    u0 = trim_rad + math.radians(aileron0_deg)
    ra.engage(phi0, 0.0, phi_ref, u0)
    u = np.array([ra.update(phi0, 0.0, phi_ref) for _ in range(N)])
    sign = -1.0 if phi_ref > phi0 else 1.0
    lim = g.aileron_limit_rad
    _check_monotone_toward(u, u0, sign, trim_rad - lim, trim_rad + lim)
    phi_lim = min(max(phi_ref, -g.phi_ref_limit_rad), g.phi_ref_limit_rad)
    p_ref = min(max(g.k_phi * (phi_lim - phi0), -g.p_ref_limit_radps), g.p_ref_limit_radps)
    # after the transfer: neutral (the aileron taken over) + k_p p_r, limited; the outer integral
    # (k_iφ) has added k_p k_iφ ∫e over the 2 s, bounded here by its clamp
    law = min(max(u0 + g.k_p * p_ref, trim_rad - lim), trim_rad + lim)
    assert sign * (u[-1] - law) >= -1e-9


@pytest.mark.parametrize("variant", ["P", "PI", "PID"])
@pytest.mark.parametrize("error_rad", [math.radians(10.0), -math.radians(10.0)])
def test_pitch_hold_engages_toward_the_setpoint(variant, error_rad):
    g = replace(GAINS.pitch_hold, variant=variant)
    trim_rad = -0.01
    loop = PitchHold(g, DT)
    loop.set_trim(trim_rad)
    theta0 = 0.02
    loop.engage(theta0, theta0 + error_rad, trim_rad, 0.0)
    u = np.array([loop.update(theta0, theta0 + error_rad, 0.0) for _ in range(N)])
    # K < 0: θ_r > θ gives δe < trim (nose up)
    sign = -1.0 if error_rad > 0 else 1.0
    lim = g.elevator_limit_rad
    _check_monotone_toward(u, trim_rad, sign, trim_rad - lim, trim_rad + lim)
    if variant == "P":  # no integrator: exactly the law after the transfer
        assert u[-1] == pytest.approx(trim_rad + g.k * error_rad, abs=1e-12)


def test_p_loop_engaged_with_an_error_keeps_no_offset():
    """Regression: a P loop used to hold −k_p e₀ in its bias and never move (docs/autopilot.md
    said so); now it reaches the law k_p e after the transfer time."""
    pid = PID(PIDGains(kp=-0.5), DT)
    pid.engage(0.0, 0.2, output=0.0)
    n = _transfer_samples(pid)
    u = [pid.update(0.0, 0.2) for _ in range(n + 2)]
    assert u[0] == 0.0
    assert u[-1] == pytest.approx(-0.1, abs=1e-12)


def test_heading_hold_engages_from_the_present_bank_toward_the_turn():
    """ψ_r 90° right of ψ, engaged in a 10° left bank: φ_r starts at −10° and moves right to the
    bank limit; the law's neutral is wings level (no bank kept as a bias)."""
    g = GAINS.heading_hold
    loop = HeadingHold(g, DT)
    phi0 = math.radians(-10.0)
    loop.engage(0.0, math.pi / 2, phi0)
    u = np.array([loop.update(0.0, math.pi / 2) for _ in range(N)])
    _check_monotone_toward(u, phi0, 1.0, -g.phi_ref_limit_rad, g.phi_ref_limit_rad)
    assert u[-1] == pytest.approx(g.phi_ref_limit_rad, abs=1e-12)
    # at the heading, after the transfer, φ_r is wings level (the old bias kept −10° for ever)
    loop.engage(0.3, 0.3, phi0)
    u = [loop.update(0.3, 0.3) for _ in range(N)]
    assert u[0] == pytest.approx(phi0) and u[-1] == pytest.approx(0.0, abs=1e-12)


def test_altitude_hold_engages_from_the_present_pitch():
    g = GAINS.altitude_hold
    loop = AltitudeHold(g, DT)
    theta0 = 0.03
    loop.engage(12000.0, 12500.0, 0.0, theta0)
    u = np.array([loop.update(12000.0, 12500.0, 0.0) for _ in range(N)])
    _check_monotone_toward(u, theta0, 1.0, g.theta_ref_min_rad, g.theta_ref_max_rad)


def test_airspeed_hold_engages_from_the_present_throttle():
    loop = AirspeedHold(GAINS.airspeed_hold, DT)
    loop.engage(230.0, 240.0, 0.4)
    u = np.array([loop.update(230.0, 240.0) for _ in range(N)])
    _check_monotone_toward(u, 0.4, 1.0, 0.0, 1.0)


def test_yaw_damper_engages_with_sideslip():
    """Positive β (air from the right) needs δr < trim (nose right) with k_β > 0."""
    g = replace(GAINS.yaw_damper, k_beta=2.0)
    loop = YawDamper(g, DT)
    trim_rad = 0.002
    loop.set_trim(trim_rad)
    loop.engage(0.01, trim_rad, 0.05)
    u = np.array([loop.update(0.01, 0.05) for _ in range(N)])
    lim = g.rudder_limit_rad
    _check_monotone_toward(u, trim_rad, -1.0, trim_rad - lim, trim_rad + lim)


def test_roll_rate_loop_engages_toward_its_reference():
    g = GAINS.roll
    loop = RollRateLoop(g, DT)
    loop.engage(0.0, 0.1, 0.0)
    u = np.array([loop.update(0.0, 0.1) for _ in range(N)])
    _check_monotone_toward(u, 0.0, -1.0, -g.aileron_limit_rad, g.aileron_limit_rad)
    assert u[-1] == pytest.approx(g.k_p * 0.1)


@pytest.mark.parametrize("field,value", [("k_p", -1.0), ("k_phi", 3.0)])
def test_roll_gain_change_is_continuous_and_leaves_no_offset(field, value):
    """A gain change with an error present: the output is continuous, and after the transfer time
    it is the new law's value (the old bias kept (k_old − k_new) e for ever)."""
    g = replace(GAINS.roll, ki_phi_per_s2=0.0, aileron_rate_radps=0.0)  # 0: no rate limit
    ra = RollAutopilot(g, DT)
    ra.engage(0.0, 0.0, 0.0, 0.0)
    phi = math.radians(2.0)  # small error: no limit active
    for _ in range(N):
        before = ra.update(phi, 0.0, 0.0)
    assert ra.set_gains(**{field: value})
    after = [ra.update(phi, 0.0, 0.0) for _ in range(N)]
    assert after[0] == pytest.approx(before, abs=1e-12)
    new = replace(g, **{field: value})
    assert after[-1] == pytest.approx(new.k_p * new.k_phi * (0.0 - phi), abs=1e-12)


def test_pitch_derivative_gain_change_is_continuous():
    pid = PID(PIDGains(kp=-0.5, kd_s=-0.5), DT)
    pid.engage(0.0, 0.0, 0.0, 0.0)
    before = pid.update(0.0, 0.0, 0.3)  # a measured rate: D = −k_d q
    assert pid.set_gains(kd_s=-1.5)
    assert pid.update(0.0, 0.0, 0.3) == pytest.approx(before, abs=1e-12)
    for _ in range(_transfer_samples(pid) + 1):
        u = pid.update(0.0, 0.0, 0.3)
    assert u == pytest.approx(1.5 * 0.3, abs=1e-12)


# ------------------------------------------------------------------ closed loop, 6-DOF 747
@pytest.fixture(scope="module")
def b747():
    plant = load_vehicle("b747_cruise")
    return plant, trim(plant)


@pytest.mark.parametrize("phi0_rad,phi_ref_rad", [(0.0, 0.5236), (0.49, 0.0)])
def test_roll_autopilot_engaged_with_an_error_flies_to_the_setpoint(b747, phi0_rad, phi_ref_rad):
    """The issue's flights, offline on the 6-DOF 747: engaged at φ = 0 with φ_r = 30° (it went to
    φ = −1.69 rad) and at φ = 0.49 with φ_r = 0 (it rolled on to 1.35 rad).  The bank must go
    toward φ_r from the start and be within 2° of it after 25 s (docs/autopilot.md: a 30° step
    settles within ±1.5° in 9.1 s once engaged at rest)."""
    plant, tp = b747
    g = GAINS
    x0 = tp.state.copy()
    # bank the trimmed state by φ0 about the body x axis (rates zero): q ⊗ q_x(φ0)
    q_roll = np.array([math.cos(phi0_rad / 2), math.sin(phi0_rad / 2), 0.0, 0.0])
    x0[3:7] = frames.quat_multiply(x0[3:7], q_roll)
    ra = RollAutopilot(g.roll, g.dt_s)
    ra.set_trim(tp.controls[1])
    yd = YawDamper(g.yaw_damper, g.dt_s)
    yd.set_trim(tp.controls[2])
    pitch = PitchHold(g.pitch_hold, g.dt_s)
    pitch.set_trim(tp.controls[0])
    theta_hold = []

    def controller(t, m, x):
        if not theta_hold:  # the node's first engaged sample: every loop from its actuator
            theta_hold.append(m.theta_rad)
            ra.engage(m.phi_rad, m.p_radps, phi_ref_rad, tp.controls[1])
            yd.engage(m.r_radps, tp.controls[2], m.beta_rad)
            pitch.engage(m.theta_rad, m.theta_rad, tp.controls[0], m.theta_rate_radps)
        return np.array(
            [
                pitch.update(m.theta_rad, theta_hold[0], m.theta_rate_radps),
                ra.update(m.phi_rad, m.p_radps, phi_ref_rad),
                yd.update(m.r_radps, m.beta_rad),
                tp.controls[3],
            ]
        )

    res = offline.run(plant, controller, x0, tp.controls, 25.0, g.dt_s)
    phi = res.phi_rad
    da = res.commands[:, 1] - tp.controls[1]
    lim = g.roll.aileron_limit_rad
    assert np.all(np.abs(da) <= lim + 1e-12)
    sign = -1.0 if phi_ref_rad > phi0_rad else 1.0  # δa < 0 rolls right
    assert np.all(sign * da[: int(1.0 / g.dt_s)] >= -1e-12)  # first second: toward φ_r only
    between = (min(phi0_rad, phi_ref_rad) - math.radians(3.0), max(phi0_rad, phi_ref_rad) + 0.1)
    assert np.all((phi >= between[0]) & (phi <= between[1])), (phi.min(), phi.max())
    assert abs(phi[-1] - phi_ref_rad) < math.radians(2.0)


# ------------------------------------------------------------------ quadrotor
@pytest.mark.parametrize("vehicle", ["minidrone", "x500"])
def test_quad_engaged_far_from_its_setpoint_moves_toward_it_within_limits(vehicle):
    """Hover at the origin, setpoint 20 m north, 15 m east, 10 m up, yaw 90° right: the memoryless
    law starts at once; the rotor commands stay in the rotor range, the attitude within the tilt
    command limit + 20 % and the horizontal speed within √2 × the per-axis speed command limit +
    20 % (the attitude and velocity loops overshoot their limited commands: measured 0.600 rad
    against 0.524 and 3.10 m/s against 2.83 on the minidrone), the climb rate within its limit +
    10 % (measured 1.47 against 1.5), and the vehicle moves toward the setpoint on every axis."""
    plant, ctl, _ = fq.controller_from_files(vehicle)
    sp = fq.QuadSetpoint((20.0, 15.0, -10.0), math.pi / 2)
    x = plant.initial_state()
    p = plant.params
    lim = ctl.limits
    dt = 0.005
    t = 0.0
    psi_start = 0.0
    for k in range(int(6.0 / dt)):
        u = ctl.step(t, x, sp)
        assert np.all(u >= p.omega_min_radps - 1e-9) and np.all(u <= p.omega_max_radps + 1e-9)
        x = plant.step(t, x, u, dt)
        t += dt
        phi, theta, psi, vn, ve, vd, _, _ = fq.attitude_and_ned_velocity_scalar(*x[3:10])
        assert abs(phi) <= 1.2 * lim.max_tilt_rad and abs(theta) <= 1.2 * lim.max_tilt_rad
        assert abs(vd) <= 1.1 * lim.max_vertical_speed_mps
        assert math.hypot(vn, ve) <= 1.2 * math.sqrt(2.0) * lim.max_speed_mps
        if k == int(0.5 / dt):
            # toward the setpoint: north and east speed, climbing (vd < 0), yawing right
            assert vn > 0.0 and ve > 0.0 and vd < 0.0
            assert psi > psi_start
    assert x[0] > 2.0 and x[1] > 2.0 and -x[2] > 2.0
