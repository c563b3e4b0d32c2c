"""Closed-loop linear analysis of the autopilot loops against the figures printed in the seeds.
Size: every case checks a loop of flight_control.design against the same transcribed seed
models and gain files; the nonlinear checks are already in test_autopilot_nonlinear.py.

Reference models (transcribed in flight_control.design with provenance):
* seed 001, Boeing 747 at 40,000 ft / M 0.8: A_lon, B_lon, A_lat, L'_δa = −0.1431 (rest of B_lat
  from the course file quoted in shared/reference/b747_etkin.yaml);
* seed 000, missile at M 0.8 / 500 m: A, B of the numerical application
  (config/models/seed000_printed.yaml).
"""

import math
import warnings

import control
import numpy as np
import pytest

from flight_control import closed_loop as cl
from flight_control import design
from flight_control import loop_metrics as lm
from flight_control import statespace as lss
from flight_control.autopilot import (
    LOOP_CLASSES,
    AirspeedHoldGains,
    AltitudeHoldGains,
    HeadingHoldGains,
    PitchHoldGains,
    PitchSASGains,
    RollGains,
    YawDamperGains,
    load_gains,
)
from flight_sim.aero.base import CONTROL_NAMES
from flight_sim.config import ConfigError

warnings.filterwarnings("ignore", category=RuntimeWarning, module="control")

LON = design.seed001_b747_lon()
LAT = design.seed001_b747_lat()
U0 = design.U0_B747_MPS


# ------------------------------------------------------------------------- transcription checks
def test_seed_747_matrices_reproduce_the_seeds_printed_modes():
    """Seed 001 prints eig(A_lon) = −0.372 ± 0.888i, −0.0033 ± 0.067i and eig(A_lat) = −0.0073,
    −0.562, −0.033 ± 0.947i (ζ_dr = 0.0349).  The SI conversion is a similarity transform, so the
    modes must match to the printed 3 digits (tolerance: half a unit of the last printed digit, 2 %
    on 0.0033)."""
    ev = np.sort_complex(np.linalg.eigvals(LON.A))
    np.testing.assert_allclose(sorted(ev.real), [-0.372, -0.372, -0.0033, -0.0033], rtol=0.02)
    np.testing.assert_allclose(sorted(abs(ev.imag)), [0.067, 0.067, 0.888, 0.888], atol=6e-4)
    ev = np.linalg.eigvals(LAT.A)
    real = sorted(e.real for e in ev if abs(e.imag) < 1e-9)
    np.testing.assert_allclose(real, [-0.562, -0.0073], atol=6e-4)
    dr = lm.find_named_mode(LAT, "dutch roll")
    assert dr.eigenvalue.real == pytest.approx(-0.033, abs=6e-4)
    assert dr.eigenvalue.imag == pytest.approx(0.947, abs=6e-4)
    assert dr.zeta == pytest.approx(0.0349, abs=5e-4)


def test_pitch_root_locus_starts_at_open_loop_poles_and_ends_at_zeros():
    """Seed 001 "B747 long dynamics with Δδe = −KΔθ": O.L. poles −0.37 ± 0.89i, −0.0033 ± 0.067i;
    O.L. zeros −0.0113, −0.2948.  The locus of 1 + K G = 0 starts (K → 0) at the poles and two
    branches
    end (|K| → ∞) at the zeros."""
    g = lss.siso_tf(LON, "elevator", "theta_rad")
    z = np.sort(np.real(control.zeros(g)))
    np.testing.assert_allclose(z, [-0.2948, -0.0113], rtol=0.01)
    locus = lm.root_locus(g, [0.0, -1e6])
    np.testing.assert_allclose(
        np.sort_complex(locus[0]), np.sort_complex(np.linalg.eigvals(LON.A)), atol=1e-9
    )
    finite = sorted(r.real for r in locus[1] if abs(r) < 1.0)
    np.testing.assert_allclose(finite, [-0.2948, -0.0113], rtol=0.01)


# ------------------------------------------------------------------------- pitch hold
def test_pitch_hold_pi_removes_the_steady_state_error():
    """Seed 001 pitch hold, K = −0.5: the P loop keeps a steady-state error (closed-loop DC gain
    K G(0)/(1 + K G(0)) with G(0) = −0.003873/0.004196, i.e. 0.316: 68 % error); PI and PID
    (integral action) have DC gain exactly 1."""
    p = cl.pitch_hold(LON, PitchHoldGains(k=-0.5, variant="P"))
    g0 = float(np.squeeze(control.dcgain(lss.siso_tf(LON, "elevator", "theta_rad"))))
    assert p.dc_gain == pytest.approx(-0.5 * g0 / (1 - 0.5 * g0), rel=1e-9)
    assert 1.0 - p.dc_gain > 0.6
    for variant in ("PI", "PID"):
        res = cl.pitch_hold(LON, PitchHoldGains(k=-0.5, variant=variant))
        assert np.max(res.poles.real) < 0.0
        assert res.dc_gain == pytest.approx(1.0, abs=1e-9)
        t, y = res.step_response(400.0, 8001)
        assert (
            abs(y[-1] - 1.0) < 0.01
        )  # the step response itself reaches the target (no FVT shortcut)


def test_pitch_hold_margins_match_an_independent_frequency_sweep():
    """python-control ``margin`` on L = J G (PI) against a direct search of |L(jω)| = 1 on a fine
    grid."""
    res = cl.pitch_hold(LON, PitchHoldGains(k=-0.5, variant="PI"))
    w = np.logspace(-3, 1, 200001)
    resp = res.loop_tf(1j * w)
    mag = np.abs(resp)
    i = np.where(np.diff(np.sign(mag - 1.0)))[0]
    crossings = w[i]
    pm = [180.0 + math.degrees(np.angle(resp[k])) for k in i]
    pm = [((p + 180.0) % 360.0) - 180.0 for p in pm]
    assert res.gain_crossover_radps == pytest.approx(crossings[np.argmin(np.abs(pm))], rel=1e-3)
    assert res.phase_margin_deg == pytest.approx(min(pm, key=abs), abs=0.05)


def test_pitch_sas_damps_the_phugoid():
    """Seed 001 θ/q SAS (k_θ = −0.5, k_q = −1 "from root locus"): the open-loop phugoid has ζ =
    0.049 (eigenvalue −0.0033 ± 0.067i); the SAS brings it above 0.7 and the short period to ≈
    0.7."""
    assert lm.find_named_mode(LON, "phugoid").zeta == pytest.approx(0.049, abs=0.002)
    res = cl.pitch_sas(LON, PitchSASGains(k_theta=-0.5, k_q=-1.0))
    assert lm.find_named_mode(res.closed_loop, "phugoid").zeta > 0.7
    assert lm.find_named_mode(res.closed_loop, "short period").zeta == pytest.approx(0.7, abs=0.02)


# ------------------------------------------------------------------------- lateral
def test_roll_inner_loop_seed_figures():
    """Seed 001: with k_p = −1 the pure-roll closed loop has steady-state gain ≈ 0.25 and τ ≈ 1.75
    s (L_p = −0.4342, L_δa = −0.1431 read from the transcribed A_lat, B_lat)."""
    l_p = LAT.A[lss.state_index(LAT, "p_radps"), lss.state_index(LAT, "p_radps")]
    l_da = LAT.B[lss.state_index(LAT, "p_radps"), lss.input_index(LAT, "aileron")]
    res, gain, tau = cl.roll_inner_pure_roll(l_p, l_da, -1.0)
    assert gain == pytest.approx(0.25, abs=0.02)
    assert tau == pytest.approx(1.75, abs=0.1)
    assert res.dc_gain == pytest.approx(gain, rel=1e-9)
    # the step response's 63 % time is τ (independent of the closed-form expression)
    t, y = res.step_response(10.0, 10001)
    assert t[np.argmax(y >= (1 - math.exp(-1)) * gain)] == pytest.approx(tau, abs=0.01)
    # the design procedure inverts it: τ = 1.75 s asks for k_p ≈ −1 (seed's choice)
    assert design.roll_rate_gain_for_time_constant(l_p, l_da, 1.75) == pytest.approx(
        -1.0, abs=0.05
    )


def test_yaw_damper_raises_dutch_roll_damping():
    """Seed 001 yaw damper δr = −k_r W(s) r, k_r = −1.9, ω0 = 0.1 rad/s: the dutch roll (ζ ≈ 0.035
    open loop) becomes ≥ 0.3 damped.  Modes named by participation factors; with the washout the
    dutch roll couples with roll/spiral into two oscillatory lateral pairs: both must be ≥ 0.3."""
    assert lm.find_named_mode(LAT, "dutch roll").zeta == pytest.approx(0.035, abs=0.001)
    for w0 in (0.1, 0.0):
        res = cl.yaw_damper(LAT, YawDamperGains(k_r=-1.9, washout_omega0_radps=w0))
        assert np.max(res.poles.real) < 0.0
        dutch = [m for m in lm.named_modes(res.closed_loop) if m.name == "dutch roll"]
        assert dutch and min(m.zeta for m in dutch) >= 0.3


def test_yaw_damper_sign_matches_the_model_convention():
    """The seed's k_r = −1.9 is a damper in this model's convention (+δr = nose-left moment, N_δr <
    0): the opposite sign lowers the dutch-roll damping to an unstable oscillation."""
    assert LAT.B[lss.state_index(LAT, "r_radps"), lss.input_index(LAT, "rudder")] < 0.0
    wrong_gains = YawDamperGains(washout_omega0_radps=0.1)
    # the declaration refuses k_r > 0 (issue 17: sign constraints); this test is the reason
    object.__setattr__(wrong_gains, "k_r", +1.9)
    wrong = cl.yaw_damper(LAT, wrong_gains)
    assert np.max(wrong.poles.real) > 0.0


def test_washout_blocks_the_steady_turn_rudder():
    """Seed 001: "in a steady right turn r > 0 and with k_r = −1.9, δr > 0"; the washout makes δr →
    0 at low frequency.  DC gain r → δr of the feedback law: −k_r W(0) = 0 with washout, 1.9
    without."""
    for w0, dc in ((0.1, 0.0), (0.0, 1.9)):
        g = YawDamperGains(k_r=-1.9, washout_omega0_radps=w0)
        law = -g.k_r * (control.tf([1.0, 0.0], [1.0, w0]) if w0 else control.tf([1.0], [1.0]))
        assert float(np.squeeze(control.dcgain(law))) == pytest.approx(dc, abs=1e-12)


def test_flown_roll_set_on_the_full_lateral_model():
    """The flown roll gains (k_p = −3, k_φ = 1.5, k_iφ = 0.05, k_β = 2 with the washout yaw damper)
    on the full 4-state model: stable, zero steady bank error (integral), ζ ≥ 0.3 everywhere, and
    on the design scan's shortlist (overshoot ≤ 8 %).  The seed's P loop (k_p = −1, k_φ = 1.5)
    keeps a bank error: DC gain below 0.99 (documented in docs/autopilot.md)."""
    g = load_gains("b747_autopilot")
    res = cl.roll_outer(LAT, g.roll, g.yaw_damper, U0)
    assert np.max(res.poles.real) < 0.0 and res.min_damping >= 0.3
    assert res.dc_gain == pytest.approx(1.0, abs=1e-9)
    rows = design.roll_design_scan(
        LAT, U0, k_p=(-3.0,), k_phi=(1.5,), ki_phi=(0.05,), k_beta=(2.0,)
    )
    assert len(rows) == 1 and rows[0][1] <= 8.0
    seed = cl.roll_outer(LAT, RollGains(k_p=-1.0, k_phi=1.5), YawDamperGains(), U0)
    assert seed.dc_gain < 0.99


def test_heading_hold_linear():
    g = load_gains("b747_autopilot")
    res = cl.heading_hold(LAT, g.roll, g.heading_hold, g.yaw_damper, U0)
    assert np.max(res.poles.real) < 0.0 and res.min_damping >= 0.3
    assert res.dc_gain == pytest.approx(1.0, abs=1e-9)


# ------------------------------------------------------------------------- altitude hold
def test_altitude_hold_needs_the_auto_throttle():
    """Steady state of the seed's A_lon at fixed thrust with θ held: u̇ = ẇ = 0 give ḣ = u0 θ − w <
    0 for θ > 0 (the 747 here is on the back side: nose up at constant thrust ends in a descent),
    so an elevator-only altitude hold has a real pole in the right half-plane; with the
    auto-throttle it is stable with ζ ≥ 0.3 (the design rule of design_b747)."""
    a = LON.A
    # steady (u, w) for θ = 1 rad at δe such that q = 0: solve rows u̇, ẇ with q = 0
    uw = np.linalg.solve(a[:2, :2], -a[:2, 3])
    hdot_per_theta = U0 * 1.0 - uw[1]
    assert hdot_per_theta < 0.0
    g = load_gains("b747_autopilot")
    no_thr = cl.altitude_hold(LON, g.pitch_hold, g.altitude_hold, U0)
    assert np.max(no_thr.poles.real) > 0.0
    with_thr = cl.altitude_hold(LON, g.pitch_hold, g.altitude_hold, U0, g.airspeed_hold)
    assert np.max(with_thr.poles.real) < 0.0 and with_thr.min_damping >= 0.3
    assert with_thr.dc_gain == pytest.approx(1.0, abs=1e-9)


# ------------------------------------------------------------------------ the plant's own Jacobian
def test_designs_hold_on_the_plant_linearization():
    """The same figures from trim + Jacobian of the nonlinear b747_cruise plant (flight_sim.trim /
    flight_sim.linearize) instead of the printed matrices: roll gain 0.25 ± 0.02, τ 1.75 ± 0.1 s,
    dutch roll ζ ≈ 0.035 → ≥ 0.3, PI pitch hold DC gain 1."""
    lon, lat, _ = design.linear_models_from_plant()
    l_p = lat.A[lss.state_index(lat, "p_radps"), lss.state_index(lat, "p_radps")]
    l_da = lat.B[lss.state_index(lat, "p_radps"), lss.input_index(lat, "aileron")]
    _, gain, tau = cl.roll_inner_pure_roll(l_p, l_da, -1.0)
    assert gain == pytest.approx(0.25, abs=0.02) and tau == pytest.approx(1.75, abs=0.1)
    assert lm.find_named_mode(lat, "dutch roll").zeta == pytest.approx(0.035, abs=0.002)
    res = cl.yaw_damper(lat, YawDamperGains())
    assert min(m.zeta for m in lm.named_modes(res.closed_loop) if m.name == "dutch roll") >= 0.3
    assert cl.pitch_hold(lon, PitchHoldGains(variant="PI")).dc_gain == pytest.approx(1.0, abs=1e-9)


# ------------------------------------------------------------------------- missile
def test_missile_design_with_the_analysis_tools():
    """Seed 000: open-loop short period ω = 3.72 rad/s, ζ = 0.211 (damp(Ar) printout).  The design
    raises it to ζ = 0.70 ± 0.02 with the q damper; pitch hold and altitude hold are stable with DC
    gain 1, ζ ≥ 0.33 and phase margin ≥ 45° (the design rules), and match
    config/gains/missile_m08.yaml."""
    from flight_control.analysis.linear_model import load_model

    model = load_model("seed000_printed")
    sp = lm.find_named_mode(lss.drop_states(model, ["theta_rad", "z_m"]), "short period")
    assert sp.wn_radps == pytest.approx(3.72, abs=0.005) and sp.zeta == pytest.approx(
        0.211, abs=0.001
    )
    d = design.design_missile(model)
    assert lm.find_named_mode(
        d.analyses["q_damper"].closed_loop, "short period"
    ).zeta == pytest.approx(0.70, abs=0.02)
    for key in ("pitch_hold", "altitude_hold"):
        res = d.analyses[key]
        assert (
            np.max(res.poles.real) < 0.0
            and res.min_damping >= 0.33
            and res.phase_margin_deg >= 45.0
        )
        assert res.dc_gain == pytest.approx(1.0, abs=1e-9)
    g = load_gains("missile_m08")
    assert g.pitch_hold.k == pytest.approx(d.pitch_hold.k)
    assert g.pitch_sas.k_q == pytest.approx(d.pitch_sas.k_q)
    assert g.pitch_hold.derivative_s == pytest.approx(d.pitch_hold.derivative_s, rel=1e-6)
    assert g.altitude_hold.k_h_radpm == pytest.approx(d.altitude_hold.k_h_radpm)


def test_b747_gain_file_matches_the_design():
    d = design.design_b747()
    g = load_gains("b747_autopilot")
    assert (g.pitch_hold.k, g.pitch_hold.variant) == (-0.5, "PID")
    assert (g.pitch_sas.k_theta, g.pitch_sas.k_q) == (-0.5, -1.0)
    assert (g.yaw_damper.k_r, g.yaw_damper.washout_omega0_radps) == (-1.9, 0.1)
    assert g.yaw_damper.k_beta == d.yaw_damper.k_beta
    assert (g.roll.k_p, g.roll.k_phi, g.roll.ki_phi_per_s2) == (
        d.roll.k_p,
        d.roll.k_phi,
        d.roll.ki_phi_per_s2,
    )
    assert g.altitude_hold.k_h_radpm == pytest.approx(d.altitude_hold.k_h_radpm)
    assert g.altitude_hold.k_hdot_radpmps == pytest.approx(d.altitude_hold.k_hdot_radpmps)
    assert g.heading_hold.k_psi == pytest.approx(d.heading_hold.k_psi)
    assert (g.airspeed_hold.k_v_per_mps, g.airspeed_hold.ki_v_per_m) == (
        d.airspeed_hold.k_v_per_mps,
        d.airspeed_hold.ki_v_per_m,
    )


# ------------------------------------------------------------------------- contract + files
@pytest.mark.parametrize("cls", LOOP_CLASSES, ids=lambda c: c.__name__)
def test_loop_contract(cls):
    """Every loop: CHANNEL names an actuator, and the node-facing methods exist; set_gains refuses
    a bad value with a reason and changes nothing."""
    assert cls.CHANNEL in CONTROL_NAMES and cls.OUTPUT
    for name in ("update", "engage", "disengage", "reset", "set_gains", "hold"):
        assert callable(getattr(cls, name))
    loop = cls(cls.GAINS(), 0.01)
    before = loop.gains
    res = loop.set_gains(no_such_gain=1.0)
    assert not res and "unknown gain" in res.reason and loop.gains == before


def test_gain_file_errors_name_file_and_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "vehicle: x\nrate_hz: 100\npitch_hold: {k: -0.5, varient: PI}\npitch_sas: "
        "{}\naltitude_hold: {}\n"
    )
    with pytest.raises(ConfigError, match=r"bad.yaml: pitch_hold.varient: unknown key"):
        load_gains(str(bad))
    bad.write_text(
        "vehicle: x\nrate_hz: 100\npitch_hold: {elevator_limit_deg: 90}\npitch_sas: "
        "{}\naltitude_hold: {}\n"
    )
    with pytest.raises(ConfigError, match=r"pitch_hold.elevator_limit_deg: 90.0 out of range"):
        load_gains(str(bad))
    bad.write_text("vehicle: x\nrate_hz: 100\npitch_sas: {}\naltitude_hold: {}\n")
    with pytest.raises(ConfigError, match=r"pitch_hold: missing required section"):
        load_gains(str(bad))
    bad.write_text(
        "vehicle: x\nrate_hz: 100\npitch_hold: {}\npitch_sas: {}\n"
        "altitude_hold: {theta_ref_min_deg: 5, theta_ref_max_deg: 2}\n"
    )
    with pytest.raises(
        ConfigError, match=r"altitude_hold: .*theta_ref_min_rad must be < theta_ref_max_rad"
    ):
        load_gains(str(bad))


def test_gains_dataclasses_refuse_bad_values():
    with pytest.raises(ValueError, match="variant"):
        PitchHoldGains(variant="PD")
    with pytest.raises(ValueError, match="k_r must be nonzero"):
        YawDamperGains(k_r=0.0)
    with pytest.raises(ValueError, match="k_phi"):
        RollGains(k_phi=-1.0)
    with pytest.raises(ValueError, match="k_psi"):
        HeadingHoldGains(k_psi=float("nan"))
    with pytest.raises(ValueError, match="k_h_radpm"):
        AltitudeHoldGains(k_h_radpm=-1.0)
    with pytest.raises(ValueError, match="ki_v_per_m"):
        AirspeedHoldGains(ki_v_per_m=-0.1)


# ----------------------------------------------------------------------- loop behaviour (discrete)
def test_yaw_damper_output_washes_out_exponentially():
    """Analytic: a yaw-rate step r0 through δr = −k_r W(s) r gives δr(t) = −k_r r0 e^(−ω0 t)
    (k_r = −1.9, ω0 = 0.1 rad/s); Tustin at 100 Hz within 1e-3 of 1.9 r0."""
    from flight_control.autopilot import YawDamper

    yd = YawDamper(YawDamperGains(), 0.01)
    r0 = math.radians(1.0)
    out = np.array([yd.update(r0) for _ in range(3000)])
    t = np.arange(3000) * 0.01
    np.testing.assert_allclose(out, 1.9 * r0 * np.exp(-0.1 * t), atol=1e-3 * 1.9 * r0)


def test_yaw_damper_washout_change_is_bumpless():
    from flight_control.autopilot import YawDamper

    yd = YawDamper(YawDamperGains(), 0.01)
    for _ in range(200):
        u = yd.update(0.02)
    assert yd.set_gains(washout_omega0_radps=0.3)
    assert yd.update(0.02) == pytest.approx(u, abs=2e-4)  # only one sample of washout decay apart
    assert not yd.set_gains(k_r=0.0)  # refused: reason given, gains unchanged
    assert yd.gains.k_r == -1.9


def test_heading_hold_turns_the_short_way_and_limits_bank():
    from flight_control.autopilot import HeadingHold

    hh = HeadingHold(HeadingHoldGains(k_psi=2.0, phi_ref_limit_rad=math.radians(30.0)), 0.01)
    phi_r = hh.update(math.radians(170.0), math.radians(-170.0))  # 20° to the right through 180°
    assert phi_r == pytest.approx(math.radians(30.0))  # 2 × 20° = 40°, limited to 30°
    assert hh.update(math.radians(10.0), math.radians(5.0)) == pytest.approx(math.radians(-10.0))


def test_roll_autopilot_limits_the_commanded_bank_and_rate():
    from flight_control.autopilot import RollAutopilot

    g = RollGains(
        k_p=-1.0,
        k_phi=1.5,
        p_ref_limit_radps=math.radians(10.0),
        phi_ref_limit_rad=math.radians(35.0),
        aileron_limit_rad=math.radians(20.0),
    )
    ra = RollAutopilot(g, 0.01)
    da = ra.update(0.0, 0.0, math.radians(80.0))
    assert ra.p_ref_radps == pytest.approx(math.radians(10.0))  # 1.5 × 35° → limited to 10°/s
    assert da == pytest.approx(-math.radians(10.0))  # δa = k_p (p_r − p), roll right = δa < 0


def test_fixed_wing_autopilot_engages_at_trim():
    """Bumpless engagement: the first command equals the trim controls whatever the reference."""
    from flight_control.autopilot import (
        AircraftMeasurement,
        AutopilotReference,
        ControlCommand,
        FixedWingAutopilot,
    )

    g = load_gains("b747_autopilot")
    trim_cmd = ControlCommand(-0.01, 0.0, 0.0, 0.22)
    ap = FixedWingAutopilot(g, trim_cmd, airspeed_hold=True)
    m = AircraftMeasurement(0.02, 0.0, 0.0, 0.0, 0.0, 0.0, 12000.0, 0.0, 236.0)
    cmd = ap.update(m, AutopilotReference(theta_rad=0.02, phi_rad=0.0, airspeed_mps=236.0))
    np.testing.assert_allclose(cmd.to_array(), trim_cmd.to_array(), atol=1e-12)
    # then a step in the reference moves the elevator nose-up (δe < trim) at once: proportional
    # action
    cmd = ap.update(m, AutopilotReference(theta_rad=0.04, airspeed_mps=236.0))
    assert cmd.elevator_rad == pytest.approx(-0.01 - 0.5 * 0.02, abs=1e-12)
    with pytest.raises(ValueError, match="airspeed hold requested"):
        FixedWingAutopilot(load_gains("missile_m08"), trim_cmd, airspeed_hold=True)


def test_root_locus_scan_reproduces_the_seeds_k_q():
    """Seed 001 "from root locus choose k_q = −1" (k_θ = −0.5): scanning k_q for a short-period
    damping of 0.7 on the seed's A_lon lands on −1.0 (grid step 0.1)."""
    k, zeta = design.gain_for_damping(
        lambda kq: cl.pitch_sas(LON, PitchSASGains(k_theta=-0.5, k_q=kq)),
        np.round(np.arange(-0.1, -3.01, -0.1), 2),
        0.7,
        mode_filter=lambda p: abs(p) > 0.5,
    )
    assert k == pytest.approx(-1.0, abs=1e-9)
    assert zeta == pytest.approx(0.70, abs=0.01)
