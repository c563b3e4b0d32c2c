"""``flight-analyze`` end to end: documents, tables, plots, errors and the ``bag`` dispatch.

Reference numbers as in test_modes / test_transfer (seed 000 printed model: short period 3.72
rad/s, ξ 0.211; phugoid 0.0498 rad/s, ξ 0.146; α/δm static gain −1.003 and 5 % settling 3.63 s,
3.647 s with python-control on a 1 ms grid; trim α_eq 3.4°, δm,eq −3.3°).
"""

import io
import json
import subprocess
import sys
import types
from pathlib import Path

import pytest

from flight_apps import analyze as cli


def run(*argv):
    out = io.StringIO()
    rc = cli.main(list(argv), out=out)
    return rc, out.getvalue()


def test_modes_json_of_the_printed_model():
    rc, text = run("modes", "--model", "seed000_printed", "--states", "V,gamma,alpha,q", "--json")
    assert rc == 0
    doc = json.loads(text)
    modes = {m["name"]: m for m in doc["modes"]}
    assert set(modes) == {"short period", "phugoid"}
    for m in doc["modes"]:
        assert (
            set(m) >= {"name", "eigenvalue", "wn", "zeta", "period"} and len(m["eigenvalue"]) == 2
        )
    assert modes["short period"]["wn"] == pytest.approx(3.72, abs=5e-3)
    assert modes["short period"]["zeta"] == pytest.approx(0.211, abs=5e-4)
    assert modes["phugoid"]["wn"] == pytest.approx(0.0498, abs=5e-5)
    assert modes["phugoid"]["zeta"] == pytest.approx(0.146, abs=1e-3)
    assert doc["controllability_rank"] == 4


def test_tf_json_short_period_alpha():
    rc, text = run(
        "tf",
        "--model",
        "seed000_printed",
        "--states",
        "alpha,q",
        "--output",
        "alpha",
        "--t-final",
        "20",
        "--json",
    )
    assert rc == 0
    doc = json.loads(text)
    assert doc["static_gain"] == pytest.approx(-1.003, rel=1e-3)
    assert doc["seed_form"]["wn"] == pytest.approx(3.7204, abs=1e-4)
    assert doc["step_info"]["settling_5pct_s"] == pytest.approx(3.63, rel=0.02)
    assert doc["step_info"]["dt_s"] == pytest.approx(1e-3)


def test_names_without_their_unit_suffix_resolve_to_one_state():
    from flight_control.analysis.linear_model import resolve_name

    names = ("V_mps", "gamma_rad", "alpha_rad", "q_radps", "theta_rad", "z_m")
    assert resolve_name("alpha", names) == "alpha_rad" and resolve_name("q", names) == "q_radps"
    assert resolve_name("q_radps", names) == "q_radps" and resolve_name("z", names) == "z_m"
    with pytest.raises(KeyError, match="ambiguous: it may mean V_mps, V_rel"):
        resolve_name("V", ("V_mps", "V_rel"))
    with pytest.raises(KeyError, match=r"no state 'w' \(valid states: V_mps, gamma_rad"):
        resolve_name("w", names)
    # the full name and the short one give the same document, which names the state in full
    rc, short = run(
        "tf", "--model", "seed000_printed", "--states", "alpha,q", "--output", "q", "--json"
    )
    rc_full, full = run(
        "tf",
        "--model",
        "seed000_printed",
        "--states",
        "alpha_rad,q_radps",
        "--output",
        "q_radps",
        "--json",
    )
    assert rc == rc_full == 0 and json.loads(short) == json.loads(full)
    assert json.loads(short)["output"] == "q_radps"


def test_trim_seed_method_and_numerical_trim_agree():
    rc, text = run(
        "trim", "--vehicle", "missile_m08", "--method", "seed", "--density", "1.170", "--json"
    )
    assert rc == 0
    seed = json.loads(text)
    assert seed["alpha_deg"] == pytest.approx(3.4, abs=0.05) and seed[
        "elevator_deg"
    ] == pytest.approx(-3.3, abs=0.05)
    assert seed["density_source"] == "override"
    rc, text = run(
        "trim",
        "--vehicle",
        "missile_m08",
        "--mach",
        "0.8",
        "--altitude",
        "500",
        "--density",
        "1.170",
        "--json",
    )
    assert rc == 0
    num = json.loads(text)
    # the general numerical trim (flight_sim.trim) finds the same point as the seed's algorithm
    assert num["alpha_deg"] == pytest.approx(seed["alpha_deg"], abs=1e-4)
    assert num["controls"]["elevator"] == pytest.approx(seed["elevator_deg"], abs=1e-4)
    assert num["controls"]["throttle"] == pytest.approx(seed["throttle"], abs=1e-5)
    assert num["mach"] == pytest.approx(0.8, rel=1e-6)


def test_tables_are_readable():
    rc, text = run("modes", "--model", "seed000_printed")
    assert (
        rc == 0 and "short period" in text and "phugoid" in text and "controllability rank" in text
    )
    rc, text = run("stability", "--vehicle", "missile_m08")
    assert rc == 0 and text.splitlines()[0] == "missile_m08: statically stable"
    assert "x_G > -4.796" in text
    rc, text = run(
        "linearize", "--vehicle", "missile_m08", "--form", "seed000", "--density", "1.17"
    )
    assert (
        rc == 0 and "dalpha" in text and "-32.5" in text
    )  # m_alpha from the table (docs/seed000_findings.md)


def test_stability_json():
    rc, text = run("stability", "--vehicle", "b747_cruise", "--json")
    doc = json.loads(text)
    assert rc == 0 and doc["verdict"] == "statically stable"
    assert doc["static_margin"] == pytest.approx(1.023 / 4.877, rel=1e-3)


def test_plots_are_written(tmp_path):
    rc, _ = run(
        "tf",
        "--model",
        "seed000_printed",
        "--states",
        "alpha,q",
        "--output",
        "q",
        "--plot",
        str(tmp_path),
    )
    assert rc == 0
    rc, _ = run("modes", "--model", "seed000_printed", "--plot", str(tmp_path))
    assert rc == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == [
        "phasor_phugoid.png",
        "phasor_short_period.png",
        "poles.png",
        "pzmap_q_elevator.png",
        "step_q_elevator.png",
    ]
    for p in tmp_path.iterdir():
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 5000


@pytest.mark.parametrize(
    "argv, message",
    [
        (("modes", "--vehicle", "no_such_plane"), "no vehicle named 'no_such_plane'"),
        (("modes", "--model", "seed000_printed", "--mach", "0.8"), "apply to --vehicle"),
        (("tf", "--model", "seed000_printed", "--output", "beta"), "no state 'beta'"),
        (("trim", "--vehicle", "missile_m08", "--speed", "-5"), "--speed must be > 0"),
        (
            ("trim", "--vehicle", "missile_m08", "--mach", "0.3", "--method", "seed"),
            "validity range",
        ),
        # A quadrotor file used to fail with a misleading "no altitude" (it has no nominal
        # fixed-wing condition).  `modes` and `linearize` now take a quadrotor (about hover,
        # test_analyze_cli.py); `tf` does not.
        (
            ("tf", "--vehicle", "minidrone", "--output", "q"),
            "minidrone is a QuadrotorPlant: flight-analyze tf works on fixed-wing",
        ),
        (("trim", "--vehicle", "crazyflie", "--density", "1.0"), "works on fixed-wing vehicles"),
    ],
)
def test_errors_exit_2_with_a_reason(capsys, argv, message):
    rc, out = run(*argv)
    assert rc == 2 and out == ""
    assert message in capsys.readouterr().err


def test_bag_dispatch(monkeypatch):
    seen = []
    fake = types.ModuleType("flight_control.analysis.bag_tools")
    fake.main = lambda argv: seen.append(argv) or 7
    monkeypatch.setitem(sys.modules, "flight_control.analysis.bag_tools", fake)
    assert cli.main(["bag", "summary", "x.mcap"]) == 7
    assert seen == [["summary", "x.mcap"]]


def test_console_script_runs():
    exe = Path(sys.executable).with_name("flight-analyze")
    r = subprocess.run(
        [str(exe), "modes", "--model", "seed000_printed", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    assert {m["name"] for m in json.loads(r.stdout)["modes"]} >= {"short period", "phugoid"}
    bad = subprocess.run(
        [str(exe), "stability", "--vehicle", "missing_vehicle"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert bad.returncode == 2 and "missing_vehicle" in bad.stderr
