"""Pure tests of flight_sim.scenario: schedules, step metrics, criteria, validation errors (no
ROS), and of the parts of ``fly`` that need no node: bad-input exits, the private domain, the
progress line, the bag check, the report's figures, the reading of ``aero/state``.
Size: one file for the scenario package and fly's in-process parts, which share its fixtures.

References: the MATLAB ``stepinfo`` help example (also python-control's ``step_info`` test):
G(s) = (s² + 5 s + 5)/(s⁴ + 1.65 s³ + 5 s² + 6.5 s + 2), settling time 27.9762 s (2 % band of the
final value 2.5), overshoot 7.4915 %; the closed-form second-order step overshoot exp(−πζ/√(1−ζ²)).
"""

import dataclasses
import math
import os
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


# ------------------------------------------------------------------- names, fly's bad-input exits
@pytest.mark.parametrize(
    "name", ["../../../../tmp/escaped", "a/b", "..", ".hidden", "-rf", "x" * 101, "bank turn"]
)
def test_scenario_name_that_is_not_one_path_component_is_refused(tmp_path, name):
    """Issue 18 item 7: the name becomes the run directory under --log-dir; refused on load with
    the file and key named."""
    doc = yaml.safe_load((config_dir() / "scenarios" / "quad_hover_step.yaml").read_text())
    doc["name"] = name
    path = tmp_path / "escape.yaml"
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(ConfigError) as err:
        sc.load_scenario(path)
    assert str(path) in str(err.value) and "name" in str(err.value)
    with pytest.raises(ValueError, match="scenario name"):
        dataclasses.replace(sc.load_scenario("quad_hover_step"), name=name)


def test_run_directory_stays_inside_the_log_dir(tmp_path):
    from flight_apps.fly.run import make_run_dir

    inside = make_run_dir(tmp_path / "logs", "quad_hover_step.v2")
    assert inside.parent == tmp_path / "logs" and inside.is_dir()
    with pytest.raises(OSError, match="outside"):
        make_run_dir(tmp_path / "logs", "../escaped")
    assert not list(tmp_path.glob("escaped*"))


def _fly_main(argv, monkeypatch=None):
    from flight_apps.fly import cli

    return cli.main(argv)


def test_fly_refuses_an_unwritable_record_path_before_starting(tmp_path, capsys):
    """Issue 18 item 11: ``--record /bad/x.npz`` failed only after the whole run; now exit 2
    before anything is started (this returns without ROS: no node could run here)."""
    missing_dir = tmp_path / "no_such_dir" / "x.npz"
    assert _fly_main(["quad_hover_step", "--record", str(missing_dir)]) == 2
    err = capsys.readouterr().err
    assert "--record" in err and "does not exist" in err
    assert _fly_main(["quad_hover_step", "--record", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err


def test_fly_refuses_an_unusable_log_dir_with_exit_2(tmp_path, capsys):
    """Issue 18 item 11: an unusable --log-dir exited 3 (node/run error); it is bad input: 2."""
    a_file = tmp_path / "file"
    a_file.write_text("")
    assert _fly_main(["quad_hover_step", "--log-dir", str(a_file / "logs")]) == 2
    assert "--log-dir" in capsys.readouterr().err
    if os.geteuid() != 0:  # root writes into a mode-555 directory: only the case above holds then
        ro = tmp_path / "ro"
        ro.mkdir(mode=0o555)
        assert _fly_main(["quad_hover_step", "--log-dir", str(ro)]) == 2
        assert "not writable" in capsys.readouterr().err


def test_fly_maps_a_loader_running_out_of_memory_to_exit_2(monkeypatch, capsys):
    """Issue 18 item 6: a YAML alias bomb ended in a MemoryError traceback (exit 1, "criteria
    failed"); whatever the loader raises for a file too large to load is bad input: exit 2.  (The
    loaders refusing aliases outright, flight_sim/config.py, give a ConfigError: exit 2 as every
    ConfigError, test_fly.py::test_bad_scenario_exits_2_naming_file_and_key.)"""

    def bomb(_name):
        raise MemoryError

    monkeypatch.setattr(sc, "load_scenario", bomb)
    assert _fly_main(["quad_hover_step"]) == 2
    assert "too large" in capsys.readouterr().err


@pytest.mark.parametrize("bad", ["233", "-1", "x", "1.5"])
def test_fly_domain_option_is_checked(bad, capsys):
    assert _fly_main(["quad_hover_step", "--domain", bad]) == 2
    assert "--domain" in capsys.readouterr().err


# ------------------------------------------------------------------------------ fly's own domain
def test_private_domains_are_exclusive_per_lock_and_skip_domains_in_use(tmp_path):
    """Issue 18 item 1: two fly runs never share a domain (flock per domain), and a domain whose
    RTPS ports (7400 + 250 d ...) are bound on this host is not chosen."""
    from flight_apps.fly import domain as dm

    cands = range(215, 219)
    a = dm.acquire_private_domain(cands, lock_dir=tmp_path, ports=set())
    b = dm.acquire_private_domain(cands, lock_dir=tmp_path, ports=set())
    assert (a.domain_id, b.domain_id) == (215, 216)
    # 217's metatraffic unicast port of participant 0 (RTPS 2.2 §9.6.1.1: 7400 + 250·217 + 10)
    c = dm.acquire_private_domain(cands, lock_dir=tmp_path, ports={7400 + 250 * 217 + 10})
    assert c.domain_id == 218
    d = dm.acquire_private_domain(cands, lock_dir=tmp_path, ports=set())
    assert d.domain_id == 217
    with pytest.raises(OSError, match="no free ROS domain"):
        dm.acquire_private_domain(cands, lock_dir=tmp_path, ports=set())
    a.close()
    again = dm.acquire_private_domain(cands, lock_dir=tmp_path, ports=set())
    assert again.domain_id == 215
    for lease in (b, c, d, again):
        lease.close()
    assert dm.domain_in_use(0, {7400}) and not dm.domain_in_use(0, {7650})
    assert 7410 in dm.bound_udp_ports(paths=[_udp_table(tmp_path, 7410)])


def test_domain_locks_are_shared_whatever_the_tmpdir(tmp_path):
    """Two fly processes with different TMPDIRs (test_fly gives each run its own) both took domain
    215 in a clean-clone run, and the simulator's guard refused the second: the lock directory was
    under TMPDIR.  A process holding a lease with one TMPDIR must keep another process, with
    another TMPDIR, out of that domain."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from flight_apps.fly import domain as dm\n"
        "lease = dm.acquire_private_domain(range(225, 227), ports=set())\n"
        "print(lease.domain_id, flush=True)\n"
        "sys.stdin.readline()\n"
    )
    envs = [dict(os.environ, TMPDIR=str(tmp_path / d)) for d in ("a", "b")]
    for d in ("a", "b"):
        (tmp_path / d).mkdir()
    holder = subprocess.Popen(
        [sys.executable, "-c", code],
        env=envs[0],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        first = holder.stdout.readline().strip()
        second = subprocess.run(
            [sys.executable, "-c", code],
            env=envs[1],
            input="\n",
            capture_output=True,
            text=True,
            timeout=60,
        ).stdout.strip()
        assert first and second and first != second, (first, second)
    finally:
        holder.communicate("\n", timeout=60)


def _udp_table(tmp_path, port):
    path = tmp_path / "udp"
    path.write_text(
        f"  sl  local_address rem_address   st\n   0: 00000000:{port:04X} 00000000:0000 07\n"
    )
    return path


def test_auto_domain_avoids_the_callers_own(tmp_path, monkeypatch):
    from flight_apps.fly import domain as dm

    monkeypatch.setattr(dm, "LOCK_DIR", tmp_path)
    monkeypatch.setattr(dm, "bound_udp_ports", lambda: set())
    lease = dm.choose_domain("auto", {"ROS_DOMAIN_ID": "215"})
    assert lease.domain_id == 216
    lease.close()
    assert dm.choose_domain("inherit", {"ROS_DOMAIN_ID": "45"}).domain_id == 45
    assert dm.choose_domain(7, {}).domain_id == 7


# ------------------------------------------------------------------------ progress and bag check
class _Clock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


def test_progress_line_every_few_seconds_off_a_terminal_and_in_place_on_one():
    import io

    from flight_apps.fly.progress import LINE_PERIOD_S, Phases, Progress

    clock = _Clock()
    phases = Phases(clock)
    out = io.StringIO()
    p = Progress(out, 41.0, phases, tty=False, clock=clock)
    p.update(0.0, ["simulator"])
    assert out.getvalue() == ""  # nothing before the first period
    clock.t += LINE_PERIOD_S
    p.update(0.0, ["simulator"])
    assert out.getvalue() == f"fly: starting ({LINE_PERIOD_S:.1f} s): waiting for simulator\n"
    phases.mark("ready")
    clock.t += LINE_PERIOD_S
    p.update(20.5, [])
    # 20.5 s of sim time in 5 s of flight: 4.1x real time
    assert out.getvalue().splitlines()[-1] == (
        "fly: sim 20.50 of 41.00 s (50 %), wall 10.0 s, real-time factor 4.1x"
    )
    tty = io.StringIO()
    q = Progress(tty, 41.0, phases, tty=True, clock=clock)
    clock.t += 1.0
    q.update(41.0)
    q.done()
    assert tty.getvalue().startswith("\rfly: sim 41.00 of 41.00 s (100 %)")
    assert "\n" not in tty.getvalue()
    phases.mark("finished")
    clock.t += 0.5
    phases.mark("stopped")
    assert phases.summary(41.0) == (
        "wall 11.5 s: start-up 5.0 s, flight 6.0 s (41.00 s of sim time, 6.8x real time), "
        "stop 0.5 s"
    )


def test_bag_check_names_the_topics_short_of_frames(tmp_path):
    from flight_apps.fly import bagcheck

    topics = [(t, 4101) for t in bagcheck.FRAME_TOPICS] + [("/actuator_cmd", 16404)]
    topics[-2] = ("/odom", 4090)
    doc = {
        "rosbag2_bagfile_information": {
            "topics_with_message_count": [
                {"topic_metadata": {"name": t}, "message_count": n} for t, n in topics
            ]
        }
    }
    (tmp_path / "metadata.yaml").write_text(yaml.safe_dump(doc))
    counts = bagcheck.topic_counts(tmp_path)
    assert bagcheck.missing_frames(counts, 4101) == ["/odom 4090 of 4101"]
    assert bagcheck.missing_frames(counts, 4090) == []
    with pytest.raises(OSError):
        bagcheck.topic_counts(tmp_path / "none")


# ----------------------------------------------------------------------------------- the report
def _bank_turn_recording():
    """b747_bank_turn as a first-order roll response (τ 2 s) to its bank schedule, β a small
    sinusoid, the aileron a made-up history: only the geometry of the report is under test."""
    scen = sc.load_scenario("b747_bank_turn")
    t = np.arange(0, 4101) * 0.01
    bank = next(s for s in scen.setpoints if s.name == "bank")
    ref = bank.schedule.values(t)[:, 0]
    phi = np.zeros_like(t)
    for k in range(1, t.size):
        phi[k] = phi[k - 1] + 0.01 / 2.0 * (ref[k - 1] - phi[k - 1])
    data = np.zeros((t.size, len(sc.SIGNAL_NAMES)))
    data[:, sc.SIGNAL_INDEX["phi_rad"]] = phi
    data[:, sc.SIGNAL_INDEX["beta_rad"]] = np.radians(0.5) * np.sin(t)
    inputs = np.column_stack([0.01 * np.sin(t), -0.1 * np.cos(t), 0 * t, 0.22 + 0 * t])
    rec = sc.Recording(
        t, data, np.zeros((t.size, 13)), inputs, ("elevator", "aileron", "rudder", "throttle")
    )
    return scen, rec


def test_report_draws_each_criterion_with_its_band_limit_and_units(tmp_path):
    """Issue 15 deliverable 3: setpoints, responses and commands with the criteria drawn on them,
    every axis labelled with quantity and unit, report.md linking the PNGs."""
    from flight_apps.fly import report

    scen, rec = _bank_turn_recording()
    metrics = sc.evaluate(scen, rec)
    figures = dict(report.build_figures(scen, rec, metrics))
    assert set(figures) == {
        "setpoint_bank.png",
        "setpoint_pitch.png",
        "limits.png",
        "commands.png",
    }
    ax = figures["setpoint_bank.png"].axes[0]
    gids = {a.get_gid() for a in ax.get_children() if a.get_gid()}
    for part in ("window", "band", "overshoot", "settling"):
        assert f"criterion:bank_in:{part}" in gids and f"criterion:roll_out:{part}" in gids
    # the settling band of bank_in: ±5 % of the 30° step around 30° (the scenario's band_pct)
    band = next(a for a in ax.get_children() if a.get_gid() == "criterion:bank_in:band")
    ys = band.get_paths()[0].vertices[:, 1]
    assert min(ys) == pytest.approx(28.5) and max(ys) == pytest.approx(31.5)
    # overshoot limit 10 % above the 30° target: 33°
    over = next(a for a in ax.get_children() if a.get_gid() == "criterion:bank_in:overshoot")
    assert over.get_segments()[0][:, 1] == pytest.approx([33.0, 33.0], abs=1e-9)
    settle = next(a for a in ax.get_children() if a.get_gid() == "criterion:bank_in:settling")
    assert settle.get_xdata()[0] == pytest.approx(11.0)  # at_s 1 + settling_time_s_max 10
    lim_ax = figures["limits.png"].axes[0]
    limit = next(a for a in lim_ax.get_children() if a.get_gid() == "criterion:sideslip:limit")
    assert sorted(s[0][1] for s in limit.get_segments()) == pytest.approx([-2.0, 2.0])
    for name, fig in figures.items():
        for a in fig.axes:
            assert "[" in a.get_ylabel() and a.get_ylabel().endswith("]"), (name, a.get_ylabel())
        assert fig.axes[-1].get_xlabel() == "time t [s]"
    path = report.write_report(tmp_path, scen, rec, metrics, verdict="PASS")
    text = path.read_text()
    for name in figures:
        assert (tmp_path / name).stat().st_size > 10_000 and f"]({name})" in text
    assert "| bank_in | overshoot |" in text and "**PASS**" in text


def test_fly_reads_its_samples_from_the_simulators_aero_state_bytes():
    """fly's recorder reads aero/state (the simulator's layout, ros_convert.aero_state_names) from
    its serialized bytes: each signal from the entry of its name, the NED position from the
    state's first three entries, the inputs from ``applied_*``; a message of another layout is
    counted, not raised."""
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState

    from flight_apps.fly.recorder import SampleRecorder
    from flight_ros import cdr_joint_state as cj
    from flight_ros import ros_convert as rc

    names = rc.aero_state_names(("elevator", "aileron", "rudder", "throttle"))
    values = [float(k) for k in range(len(names))]
    template = cj.Template(JointState(name=names, position=[0.0] * len(names)))
    seen = []
    rec = SampleRecorder(lambda t_ns, signals: seen.append((t_ns, signals.copy())))
    rec.on_state(template.serialize(10_000_000, values))
    rec.on_state(template.serialize(10_000_000, values))  # a re-offered frame: answered again
    rec.on_state(serialize_message(JointState(name=["x"], position=[1.0])))
    assert rec.unreadable == 1 and [t for t, _ in seen] == [10_000_000, 10_000_000]
    r = rec.recording(10_000_000)
    by_name = dict(zip(names, values, strict=True))
    for sig in sc.SIGNAL_NAMES:
        src = {"north_m": "x_n_m", "east_m": "y_e_m", "down_m": "z_d_m"}.get(sig, sig)
        assert r.signal(sig)[0] == by_name[src], sig
    np.testing.assert_array_equal(r.x[0], values[:13])
    assert r.input_names == ("elevator", "aileron", "rudder", "throttle")
    np.testing.assert_array_equal(r.inputs[0], [by_name[f"applied_{n}"] for n in r.input_names])
