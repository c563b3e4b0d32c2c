"""Pure tests of flight_sim.scenario: schedules, step metrics, criteria, validation errors (no
ROS).

References: the MATLAB ``stepinfo`` help example (also python-control's ``step_info`` test):
G(s) = (s² + 5 s + 5)/(s⁴ + 1.65 s³ + 5 s² + 6.5 s + 2), settling time 27.9762 s (2 % band of the
final value 2.5), overshoot 7.4915 %; the closed-form second-order step overshoot exp(−πζ/√(1−ζ²)).
"""

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy import signal

from flight_sim import scenario as sc
from flight_sim.config import ConfigError, config_dir


def _schedule(initial, *segs):
    return sc.Schedule(tuple(initial), tuple(segs))


# --------------------------------------------------------------------------------------- schedules
def test_step_hold_ramp_doublet_sequence():
    s = _schedule(
        (1.0,),
        sc.Segment("hold", 1.0),
        sc.Segment("step", 2.0, (3.0,)),
        sc.Segment("ramp", 4.0, (7.0,)),
        sc.Segment("doublet", 2.0, amplitude=(0.5,)),
        sc.Segment("hold", math.inf),
    )

    def v(t):
        return float(s.value_at(t)[0])

    assert v(-1.0) == 1.0 and v(0.0) == 1.0 and v(0.999) == 1.0  # hold the initial value
    assert v(1.0) == 3.0 and v(2.999) == 3.0  # step at 1 s
    assert (
        v(3.0) == 3.0 and v(5.0) == pytest.approx(5.0) and v(6.5) == pytest.approx(6.5)
    )  # ramp 3 -> 7 over 3..7 s
    assert v(7.0) == 7.5 and v(7.999) == 7.5 and v(8.0) == 6.5 and v(8.999) == 6.5  # doublet ±0.5
    assert v(9.0) == 7.0 and v(1e6) == 7.0  # back to the value before the doublet
    assert s.end_s == math.inf


def test_vector_schedule_and_offsets():
    sched = _schedule(
        (0.0, 0.0, 0.0),
        sc.Segment("hold", 1.0),
        sc.Segment("step", 30.0, (2.0, 0.0, 0.0)),
        sc.Segment("ramp", 10.0, (2.0, 2.0, -1.0)),
    )
    sp = sc.SetpointSpec(
        "pos", "/setpoint/position", "point", sched, "ned", ("north_m", "", "down_m")
    )
    first = np.zeros(len(sc.SIGNAL_NAMES))
    first[sc.SIGNAL_INDEX["north_m"]] = 5.0
    first[sc.SIGNAL_INDEX["east_m"]] = 99.0  # no offset on east
    first[sc.SIGNAL_INDEX["down_m"]] = -10.0
    off = sp.offsets(first)
    np.testing.assert_array_equal(off, [5.0, 0.0, -10.0])
    np.testing.assert_allclose(sp.value_at(36.0, off), [7.0, 1.0, -10.5])
    np.testing.assert_allclose(sp.value_at(100.0, off), [7.0, 2.0, -11.0])


@pytest.mark.parametrize(
    "kwargs,message",
    [
        (dict(kind="spline", duration_s=1.0), "not one of"),
        (dict(kind="step", duration_s=1.0), "needs a value"),
        (dict(kind="ramp", duration_s=math.inf, value=(1.0,)), "finite duration"),
        (dict(kind="doublet", duration_s=1.0), "amplitude"),
        (dict(kind="hold", duration_s=0.0), "> 0"),
    ],
)
def test_bad_segments_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        sc.Segment(**kwargs)


def test_open_segment_must_be_last():
    with pytest.raises(ValueError, match="only the last"):
        _schedule((0.0,), sc.Segment("hold", math.inf), sc.Segment("step", 1.0, (1.0,)))


# ------------------------------------------------------------------------------------ step metrics
def test_step_metrics_match_matlab_stepinfo_example():
    """MATLAB stepinfo help: SettlingTime 27.9762 s, Overshoot 7.4915 % (2 % of the final value
    2.5).

    MATLAB evaluates the response on its own coarse grid (printed Peak 2.6873 at 8.0530 s); the
    peak of the continuous response is 2.68782 at 8.084 s (7.513 %), hence the 0.03 % tolerance on
    overshoot and 10 ms on the settling time."""
    sys_ = signal.lti([1.0, 5.0, 5.0], [1.0, 1.65, 5.0, 6.5, 2.0])
    dt = 0.001
    t = np.arange(0.0, 60.0 + dt / 2, dt)
    _, y = signal.step(sys_, T=t)
    over, settle = sc.step_metrics(t, y, 0.0, 2.5, 0.02 * 2.5)
    assert over == pytest.approx(7.4915, abs=0.03)
    assert settle == pytest.approx(
        27.9762, abs=0.01
    )  # 27.981 on a 1 ms grid; MATLAB grid as above


@pytest.mark.parametrize("zeta", [0.3, 0.5, 0.7])
def test_overshoot_of_second_order_step_matches_closed_form(zeta):
    wn = 2.0
    sys_ = signal.lti([wn * wn], [1.0, 2 * zeta * wn, wn * wn])
    t = np.linspace(0.0, 20.0, 40001)
    _, y = signal.step(sys_, T=t)
    over, _ = sc.step_metrics(t, y, 0.0, 1.0, 0.02)
    assert over == pytest.approx(
        100.0 * math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), rel=1e-4
    )


def test_settling_time_edge_cases():
    t = np.arange(5) * 1.0
    assert sc.step_metrics(t, np.ones(5), 0.0, 1.0, 0.1) == (0.0, 0.0)  # always inside
    assert sc.step_metrics(t, np.zeros(5), 0.0, 1.0, 0.1)[1] == math.inf  # never settles
    over, settle = sc.step_metrics(t + 10.0, np.array([0.0, 1.5, 0.95, 1.0, 1.0]), 0.0, 1.0, 0.1)
    assert over == pytest.approx(50.0) and settle == 2.0  # from the window start


# ---------------------------------------------------------------------------------------- criteria
def _first_order_recording(tau=1.0, t_step=1.0, amp_rad=math.radians(30.0), end=20.0, dt=0.01):
    t = np.arange(0.0, end + dt / 2, dt)
    data = np.zeros((t.size, len(sc.SIGNAL_NAMES)))
    after = t >= t_step
    data[after, sc.SIGNAL_INDEX["phi_rad"]] = amp_rad * (1 - np.exp(-(t[after] - t_step) / tau))
    data[:, sc.SIGNAL_INDEX["beta_rad"]] = math.radians(0.5) * np.sin(t)
    data[:, sc.SIGNAL_INDEX["altitude_m"]] = 1000.0 + 0.1 * t
    return sc.Recording(t, data)


def _scenario(criteria, duration_s=20.0, sched=None):
    sched = sched or _schedule(
        (0.0,), sc.Segment("hold", 1.0), sc.Segment("step", math.inf, (math.radians(30.0),))
    )
    sp = sc.SetpointSpec("bank", "/setpoint/roll", "float64", sched)
    return sc.Scenario(
        name="t",
        vehicle="b747_cruise",
        mode="lockstep",
        duration_s=duration_s,
        simulator_parameters=(),
        controllers=(),
        setpoints=(sp,),
        criteria=tuple(criteria),
    )


def test_step_criterion_on_a_first_order_response():
    """y = A(1 − e^(−t/τ)), τ = 1 s: settling into ±5 % at −τ ln 0.05 = 2.996 s, no overshoot,
    final error A e^(−19/τ) ≈ 0."""
    c = sc.Criterion(
        "bank",
        "step",
        "phi_rad",
        "bank",
        at_s=1.0,
        until_s=20.0,
        overshoot_pct_max=10.0,
        settling_time_s_max=3.0,
        steady_state_error_max=math.radians(0.01),
    )
    m = {x.metric: x for x in sc.evaluate(_scenario([c]), _first_order_recording())}
    assert m["overshoot"].value == pytest.approx(0.0, abs=1e-9) and m["overshoot"].passed
    assert (
        m["settling_time"].value == pytest.approx(-math.log(0.05), abs=0.01)
        and m["settling_time"].passed
    )
    assert m["steady_state_error"].unit == "deg" and m["steady_state_error"].passed
    tight = sc.Criterion(
        "bank", "step", "phi_rad", "bank", at_s=1.0, until_s=20.0, settling_time_s_max=2.9
    )
    (res,) = sc.evaluate(_scenario([tight]), _first_order_recording())
    assert res.passed is False
    assert not sc.all_passed([res])


def test_max_abs_and_track_criteria():
    rec = _first_order_recording()
    beta = sc.Criterion("beta", "max_abs", "beta_rad", max_abs=math.radians(2.0))
    alt = sc.Criterion("alt", "max_abs", "altitude_m", relative=True, max_abs=1.9)
    trk = sc.Criterion(
        "trk",
        "track",
        "phi_rad",
        "bank",
        at_s=10.0,
        until_s=20.0,
        rms_error_max=math.radians(0.01),
    )
    ms = sc.evaluate(_scenario([beta, alt, trk]), rec)
    by = {(m.criterion, m.metric): m for m in ms}
    assert (
        by[("beta", "max_abs")].value == pytest.approx(0.5, abs=1e-3)
        and by[("beta", "max_abs")].passed
    )
    assert (
        by[("alt", "max_abs")].value == pytest.approx(2.0)
        and by[("alt", "max_abs")].passed is False
    )
    # e^(−9) · 30° = 3.7e-3°: the tracking RMS over 10..20 s is below 0.01°
    assert by[("trk", "rms_error")].passed
    text = sc.format_table(ms, "title")
    assert "FAIL" in text and "PASS" in text and text.splitlines()[0] == "title"


def test_window_beyond_the_run_is_skipped_not_failed():
    c = sc.Criterion(
        "late", "step", "phi_rad", "bank", at_s=1.0, until_s=30.0, overshoot_pct_max=10.0
    )
    (m,) = sc.evaluate(_scenario([c], duration_s=30.0), _first_order_recording(end=20.0))
    assert m.passed is None and "not evaluated" in m.note
    assert sc.all_passed([m])
    assert "SKIP" in sc.format_table([m])


def test_target_is_the_value_before_the_next_step():
    sched = _schedule(
        (0.0,),
        sc.Segment("hold", 1.0),
        sc.Segment("step", 19.0, (math.radians(30.0),)),
        sc.Segment("step", math.inf, (0.0,)),
    )
    c = sc.Criterion(
        "in", "step", "phi_rad", "bank", at_s=1.0, until_s=20.0, settling_time_s_max=3.0
    )
    (m,) = sc.evaluate(_scenario([c], sched=sched), _first_order_recording())
    assert m.passed and "±1.5 deg" in m.note


# ----------------------------------------------------------------------------------------- loading
def test_every_scenario_file_loads():
    files = sorted((config_dir() / "scenarios").glob("*.yaml"))
    names = {f.stem for f in files}
    assert {
        "b747_pitch_step",
        "b747_bank_turn",
        "b747_altitude_heading",
        "missile_pitch_step",
        "quad_hover_step",
        "quad_square",
    } <= names
    for f in files:
        s = sc.load_scenario(f)
        assert s.criteria, f"{f.name} has no acceptance criteria"


def test_bank_turn_file_carries_the_issue_values():
    s = sc.load_scenario("b747_bank_turn")
    by = {c.name: c for c in s.criteria}
    assert by["bank_in"].overshoot_pct_max == 10.0 and by["bank_in"].settling_time_s_max == 10.0
    assert by["sideslip"].max_abs == pytest.approx(math.radians(2.0))
    assert {c.executable for c in s.controllers} == {"roll_autopilot", "yaw_damper", "pitch_hold"}
    bank = next(p for p in s.setpoints if p.name == "bank")
    assert bank.schedule.value_at(5.0)[0] == pytest.approx(math.radians(30.0))


BASE = {
    "vehicle": "b747_cruise",
    "duration_s": 10.0,
    "setpoints": [
        {
            "name": "bank",
            "topic": "/setpoint/roll",
            "schedule": [{"kind": "step", "value_deg": 30}],
        }
    ],
    "criteria": [
        {
            "name": "c",
            "kind": "step",
            "signal": "phi_rad",
            "setpoint": "bank",
            "overshoot_pct_max": 10,
        }
    ],
}


def _bad(tmp_path, patch):
    doc = yaml.safe_load(yaml.safe_dump(BASE))
    patch(doc)
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError) as exc:
        sc.load_scenario(path)
    assert str(path) in str(exc.value)
    return exc.value


def test_base_document_is_valid(tmp_path):
    path = tmp_path / "ok.yaml"
    path.write_text(yaml.safe_dump(BASE))
    s = sc.load_scenario(path)
    assert s.mode == "lockstep" and s.name == "ok" and not s.logging


@pytest.mark.parametrize(
    "patch,key,text",
    [
        (lambda d: d.update(duraton_s=3), "duraton_s", "unknown key"),
        (lambda d: d.update(mode="fast"), "mode", "not one of lockstep, realtime"),
        (lambda d: d.update(duration_s=-1), "duration_s", "allowed: (0, 86400]"),
        (lambda d: d.update(vehicle="concorde"), "vehicle", "no vehicle named"),
        (lambda d: d["criteria"][0].update(signal="bank"), "criteria[0].signal", "not one of"),
        (
            lambda d: d["criteria"][0].update(setpoint="pitch"),
            "criteria[0].setpoint",
            "unknown setpoint",
        ),
        (
            lambda d: d["criteria"][0].update(overshoot_pct_max=-3),
            "criteria[0].overshoot_pct_max",
            "allowed: [0, inf]",
        ),
        (
            lambda d: d["criteria"][0].update(component=1),
            "criteria[0].component",
            "allowed: integers 0..0",
        ),
        (
            lambda d: d["criteria"].append(
                {"name": "b", "kind": "max_abs", "signal": "beta_rad", "max_abs": 0.1}
            ),
            "criteria[1].max_abs",
            "write max_abs_deg",
        ),
        (
            lambda d: d["setpoints"][0]["schedule"].insert(0, {"kind": "hold"}),
            "setpoints[0].schedule[0].duration_s",
            "only the last segment",
        ),
        (
            lambda d: d["setpoints"][0].update(type="pose"),
            "setpoints[0].type",
            "not one of float64, point, vector3",
        ),
        (
            lambda d: d["setpoints"][0].update(offset_from="roll"),
            "setpoints[0].offset_from",
            "signal name",
        ),
        (
            lambda d: d.update(controllers=[{"executable": "roll_autopilot", "command": ["x"]}]),
            "controllers[0].executable",
            "exactly one of",
        ),
        (
            lambda d: d.update(
                controllers=[{"executable": "pitch_hold"}, {"executable": "pitch_hold"}]
            ),
            "controllers[1].name",
            "used twice",
        ),
        (
            lambda d: d.update(simulator={"rate_hz": 0.5}),
            "simulator.rate_hz",
            "allowed: [1, 10000]",
        ),
        (
            lambda d: d.update(simulator={"initial": {"bank_deg": 95}}),
            "simulator.initial.bank_deg",
            "allowed: [-80, 80]",
        ),
    ],
)
def test_validation_errors_name_file_key_and_range(tmp_path, patch, key, text):
    err = _bad(tmp_path, patch)
    assert err.key == key, str(err)
    assert text in str(err)


def test_with_duration_replaces_only_the_duration():
    s = sc.load_scenario("b747_bank_turn")
    short = s.with_duration(5.0)
    assert short.duration_s == 5.0 and short.criteria == s.criteria and s.duration_s == 41.0


def test_demo_flies_the_bank_turn_into_the_gitignored_out_dir():
    """make demo = flight-demo: b747_bank_turn (issue 6), bag under <repo>/out (gitignored, not
    bags/)."""
    from flight_apps import demo
    from flight_apps.fly.run import default_log_dir
    from flight_sim.config import REPO_ROOT

    assert demo.SCENARIO == "b747_bank_turn" and sc.load_scenario(demo.SCENARIO).mode == "lockstep"
    out = default_log_dir()
    assert out.name == "out" and out.parent in (REPO_ROOT, Path.cwd())
    if out.parent == REPO_ROOT:
        assert "/out/" in (REPO_ROOT / ".gitignore").read_text().split()
