"""Nonlinear flight tests of the autopilot: full 6-DOF b747_cruise plant at 100 Hz, offline (no
ROS).

The plant is flight_sim.fixed_wing (stability-derivative model of seed 001 / Etkin, Etkin's
density), the start is its trim at the nominal condition (40,000 ft, 235.9 m/s), the controllers
are exactly those the nodes run (flight_control.autopilot) with config/gains/b747_autopilot.yaml.
Each run lasts only as long as its criterion needs.  Step metrics are printed (pytest -s) for the
report.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from flight_control import offline
from flight_control.autopilot import AutopilotReference, ControlCommand, load_gains
from flight_control.pid import PID, PIDGains
from flight_sim.trim import trim
from flight_sim.vehicle import load_vehicle


@pytest.fixture(scope="module")
def plant():
    return load_vehicle("b747_cruise")


@pytest.fixture(scope="module")
def trim_point(plant):
    return trim(plant)


@pytest.fixture(scope="module")
def gains():
    return load_gains("b747_autopilot")


def _report(name, **figures):
    print(f"\n[{name}] " + ", ".join(f"{k} = {v:.4g}" for k, v in figures.items()))


@pytest.mark.parametrize("variant,duration_s", [("PI", 80.0), ("PID", 60.0)])
def test_pitch_step_steady_state_error(plant, trim_point, gains, variant, duration_s):
    """Issue 5: a 2° pitch-attitude step with PI/PID leaves a steady-state error < 0.05°.

    The linear seed model predicts for the same gains (flown form, derivative on θ̇): overshoot ≈
    53 % (PI) and the slow closed-loop pole −0.011 1/s of the speed mode, whose residue is small;
    the run is long enough for the error to be inside 0.05° for the last 10 s."""
    g = replace(gains, pitch_hold=replace(gains.pitch_hold, variant=variant))
    th0 = trim_point.theta_rad
    step = math.radians(2.0)

    def ref(t):
        return AutopilotReference(theta_rad=th0 + (step if t >= 1.0 else 0.0))

    res, _ = offline.fly_autopilot(plant, g, trim_point, ref, duration_s)
    th = np.degrees(res.theta_rad - th0)
    m = offline.step_metrics(res.t_s, th, 0.0, 2.0, 0.05, 1.0)
    tail = res.t_s >= duration_s - 10.0
    _report(
        f"pitch 2 deg {variant}",
        overshoot_pct=m["overshoot_pct"],
        settling_005deg_s=m["settling_time_s"],
        final_error_deg=m["final_error"],
    )
    assert np.max(np.abs(th[tail] - 2.0)) < 0.05
    assert m["overshoot_pct"] < 60.0  # seed PI: 53 % on the linear model; PID lower


def _bank_run(plant, trim_point, gains, washout_omega0=None, hold_s=20.0):
    g = gains
    if washout_omega0 is not None:
        g = replace(g, yaw_damper=replace(g.yaw_damper, washout_omega0_radps=washout_omega0))
    th0 = trim_point.theta_rad

    def ref(t):
        return AutopilotReference(
            theta_rad=th0, phi_rad=math.radians(30.0) if 1.0 <= t < 1.0 + hold_s else 0.0
        )

    res, _ = offline.fly_autopilot(plant, g, trim_point, ref, 1.0 + 2 * hold_s)
    return res


def test_bank_step_and_roll_out(plant, trim_point, gains):
    """Issue 5: 30° bank step and roll-out settle within 10 s (band ±5 % of the step = ±1.5°),
    overshoot
    < 10 %, |β| < 2° with the yaw damper on; with the washout the rudder returns to trim in the
    turn."""
    res = _bank_run(plant, trim_point, gains)
    phi = np.degrees(res.phi_rad)
    i_out = res.at(21.0)
    m_in = offline.step_metrics(res.t_s[:i_out], phi[:i_out], 0.0, 30.0, 1.5, 1.0)
    m_out = offline.step_metrics(res.t_s[i_out:], phi[i_out:], 30.0, 0.0, 1.5, 21.0)
    beta_max = float(np.degrees(np.max(np.abs(res.beta_rad))))
    dr_turn = float(np.degrees(res.controls[i_out - 1, 2] - trim_point.controls[2]))
    _report(
        "bank 30 deg",
        in_overshoot_pct=m_in["overshoot_pct"],
        in_settling_s=m_in["settling_time_s"],
        out_overshoot_pct=m_out["overshoot_pct"],
        out_settling_s=m_out["settling_time_s"],
        beta_max_deg=beta_max,
        rudder_after_20s_turn_deg=dr_turn,
    )
    assert m_in["settling_time_s"] < 10.0 and m_out["settling_time_s"] < 10.0
    assert m_in["overshoot_pct"] < 10.0 and m_out["overshoot_pct"] < 10.0
    assert beta_max < 2.0
    assert abs(dr_turn) < 0.15  # washed out: e^(−0.1·20 s) of the entry transient is left
    # the rudder did work during the entry (the damper is active, not idle)
    assert np.max(np.abs(np.degrees(res.controls[:i_out, 2] - trim_point.controls[2]))) > 0.3


def test_without_washout_the_rudder_fights_the_turn(plant, trim_point, gains):
    """Seed 001: with δr = −k_r r (no washout) a steady turn holds δr = 1.9 r > 0, against the
    turn, and the bank is not reached in 10 s; with the washout δr → 0 (previous test)."""
    res = _bank_run(plant, trim_point, gains, washout_omega0=0.0)
    i_turn = res.at(20.9)
    r = res.x[i_turn, 12]
    dr = res.controls[i_turn, 2] - trim_point.controls[2]
    phi = np.degrees(res.phi_rad)
    m_in = offline.step_metrics(res.t_s[: res.at(21.0)], phi[: res.at(21.0)], 0.0, 30.0, 1.5, 1.0)
    _report(
        "bank 30 deg, no washout",
        rudder_in_turn_deg=math.degrees(dr),
        r_degps=math.degrees(r),
        in_settling_s=m_in["settling_time_s"],
    )
    assert r > 0.0 and dr > 0.0  # right turn, rudder trailing edge left (nose-left moment)
    # δr = 1.9 r + k_β β: the r part dominates
    assert dr == pytest.approx(
        1.9 * r + (-gains.yaw_damper.k_beta) * res.beta_rad[i_turn], rel=0.02
    )
    assert math.degrees(dr) > 0.5
    assert m_in["settling_time_s"] > 10.0


def test_altitude_hold_through_300_m_climb(plant, trim_point, gains):
    """Issue 5: altitude hold (with the auto-throttle holding the trim airspeed) climbs 300 m and
    holds it: overshoot < 5 %, within 1 m after 90 s, airspeed within 5 m/s, commanded θ within its
    limits."""
    h0 = -trim_point.state[2]
    v0 = trim_point.airspeed_mps
    ref = AutopilotReference(altitude_m=h0 + 300.0, airspeed_mps=v0)
    res, ap = offline.fly_autopilot(plant, gains, trim_point, ref, 100.0, airspeed_hold=True)
    dh = res.altitude_m - h0
    m = offline.step_metrics(res.t_s, dh, 0.0, 300.0, 15.0)
    _report(
        "climb 300 m",
        overshoot_pct=m["overshoot_pct"],
        settling_15m_s=m["settling_time_s"],
        final_error_m=m["final_error"],
        airspeed_min_dev_mps=float(np.min(res.airspeed_mps) - v0),
        theta_max_deg=float(np.degrees(np.max(res.theta_rad))),
    )
    assert m["overshoot_pct"] < 5.0
    assert np.max(np.abs(dh[res.t_s >= 90.0] - 300.0)) < 1.0
    assert np.max(np.abs(res.airspeed_mps - v0)) < 5.0
    assert (
        gains.altitude_hold.theta_ref_min_rad
        <= ap.altitude.output
        <= gains.altitude_hold.theta_ref_max_rad
    )


def test_heading_hold_through_90_deg_turn(plant, trim_point, gains):
    """Issue 5: heading hold turns 90° (right, the short way) and holds it within 1° after 110 s,
    with
    the bank inside its 30° command limit (+1° transient), |β| < 2°, altitude held within 50 m."""
    h0 = -trim_point.state[2]
    ref = AutopilotReference(
        altitude_m=h0, airspeed_mps=trim_point.airspeed_mps, psi_rad=math.radians(90.0)
    )
    res, _ = offline.fly_autopilot(plant, gains, trim_point, ref, 120.0, airspeed_hold=True)
    psi = np.degrees(res.psi_rad)
    m = offline.step_metrics(res.t_s, psi, 0.0, 90.0, 1.0)
    _report(
        "heading 90 deg",
        overshoot_pct=m["overshoot_pct"],
        settling_1deg_s=m["settling_time_s"],
        bank_max_deg=float(np.degrees(np.max(res.phi_rad))),
        altitude_dev_m=float(np.min(res.altitude_m) - h0),
    )
    assert np.max(np.abs(psi[res.t_s >= 110.0] - 90.0)) < 1.0
    assert np.max(np.degrees(res.phi_rad)) < 31.0 and np.min(np.degrees(res.phi_rad)) > -1.0
    assert np.max(np.abs(np.degrees(res.beta_rad))) < 2.0
    assert np.max(np.abs(res.altitude_m - h0)) < 50.0


def test_actuator_saturation_does_not_wind_up(plant, trim_point, gains):
    """A 6° pitch command with only ±1° of elevator authority saturates the PID for 15 s; then the
    command returns to trim.  With anti-windup (clamping, as flown) the elevator leaves the limit
    within 0.5 s of the reversal and θ comes back undershooting trim by less than 1° (the
    unsaturated PID itself overshoots ≈ 37 %, previous test).  The same PID without anti-windup
    (back-calculation with an infinite tracking time) winds up: it stays on the limit for more than
    3 s after the reversal and undershoots by at least 1.5° more."""
    th0 = trim_point.theta_rad
    de0 = trim_point.controls[0]
    lim = math.radians(1.0)

    def ref_theta(t):
        return th0 + (math.radians(6.0) if t < 15.0 else 0.0)

    base = PIDGains(kp=-0.5, ki_per_s=-0.5, kd_s=-0.5, output_min=de0 - lim, output_max=de0 + lim)

    def fly(pid_gains):
        pid = PID(pid_gains, 0.01)
        pid.engage(th0, th0, de0, 0.0)
        u_trim = trim_point.controls

        def controller(t, m, x):
            de = pid.update(m.theta_rad, ref_theta(t), m.theta_rate_radps)
            return ControlCommand(de, u_trim[1], u_trim[2], u_trim[3])

        res = offline.run(plant, controller, trim_point.state, trim_point.controls, 40.0)
        return res, pid

    res, pid = fly(base)
    de = res.commands[:, 0]
    i_rev = res.at(15.0)
    assert np.all(de <= de0 + lim + 1e-12) and np.all(de >= de0 - lim - 1e-12)
    assert np.isclose(de[i_rev - 1], de0 - lim)  # saturated (nose-up limit) before the reversal
    off = np.where(de[i_rev:] > de0 - lim + 1e-9)[0]
    release_s = res.t_s[i_rev + off[0]] - 15.0
    under = float(np.degrees(np.min(res.theta_rad[i_rev:]) - th0))

    naive, npid = fly(replace(base, anti_windup="back_calculation", tracking_time_s=1e12))
    den = naive.commands[:, 0]
    off_n = np.where(den[i_rev:] > de0 - lim + 1e-9)[0]
    release_naive_s = naive.t_s[i_rev + off_n[0]] - 15.0 if off_n.size else math.inf
    under_naive = float(np.degrees(np.min(naive.theta_rad[i_rev:]) - th0))
    _report(
        "saturation",
        release_s=release_s,
        undershoot_deg=under,
        release_no_antiwindup_s=release_naive_s,
        undershoot_no_antiwindup_deg=under_naive,
    )
    assert release_s < 0.5
    assert under > -1.0
    assert release_naive_s > 3.0
    assert under_naive < under - 1.5


def test_missile_pitch_and_altitude_hold_6dof():
    """missile_m08 (seed 000 vehicle, 6-DOF, US76) flown with the gains designed on seed 000's
    printed linear model (config/gains/missile_m08.yaml): a 2° pitch step settles to < 0.05° error
    within 12 s with overshoot < 10 % (linear design: ζ_min 0.36), a 100 m altitude step overshoots
    < 10 % and is within 1.5 m for the last 5 s of 40 s (no throttle loop; the speed drifts)."""
    plant = load_vehicle("missile_m08")
    tp = trim(plant)
    g = load_gains("missile_m08")

    def ref(t):
        return AutopilotReference(
            theta_rad=tp.theta_rad + (math.radians(2.0) if t >= 0.5 else 0.0)
        )

    res, _ = offline.fly_autopilot(plant, g, tp, ref, 16.0)
    th = np.degrees(res.theta_rad - tp.theta_rad)
    m = offline.step_metrics(res.t_s, th, 0.0, 2.0, 0.05, 0.5)
    h0 = -tp.state[2]
    res_h, _ = offline.fly_autopilot(plant, g, tp, AutopilotReference(altitude_m=h0 + 100.0), 40.0)
    dh = res_h.altitude_m - h0
    mh = offline.step_metrics(res_h.t_s, dh, 0.0, 100.0, 5.0)
    _report(
        "missile",
        pitch_overshoot_pct=m["overshoot_pct"],
        pitch_settling_005deg_s=m["settling_time_s"],
        alt_overshoot_pct=mh["overshoot_pct"],
        alt_settling_5m_s=mh["settling_time_s"],
        alt_final_error_m=mh["final_error"],
    )
    assert np.max(np.abs(th[res.t_s >= 12.5] - 2.0)) < 0.05
    assert m["overshoot_pct"] < 10.0
    assert mh["overshoot_pct"] < 10.0
    assert np.max(np.abs(dh[res_h.t_s >= 35.0] - 100.0)) < 1.5
