"""``flight-analyze``: the seed workflows added for issue 15 and the CLI defects of issues 15 and
18 (item 12), each against a number the seeds print or an independent reference.

Seed 000 (J.-P. Nouaille, "Control of aircraft", numerical application, printed model
``config/models/seed000_printed.yaml``):
* eigenvectors of A_r (``[vectorsp, valuesp] = eig(Ar)``), short period column
  (−0.0001−0.0005i, −0.0549+0.0118i, 0.0003−0.2647i, 0.9627) and phugoid column
  (−0.0872+0.5813i, 0.8080, 0.0005−0.0023i, −0.0058+0.0399i); the seed's A has m_α = −13.226 where
  the printed 6×6 has −13.2258, hence 1e-3.
* settling estimates ln(50)/(ξ ω): short period 4.99 s (ω_af 3.7204, ξ_af 0.2109), phugoid 534 s
  (2×2 (V, γ) block, ω_op 0.0509, ξ_op 0.1438; our ξ from the same block is 0.1434: 0.5 %).
* Γz/δm = K1(−s²/ω_z² + τ_z s + 1)/(s²/ω_af² + 2ξ s/ω_af + 1): K1 = −165.275 m/s²/rad,
  ω_z = 6.856 rad/s, τ_z = 0.017 s.  The seed's own formulas with its derivatives give +165.26 and
  −0.0166 (docs/seed000_findings.md, "Signs of K1 and τ_z"): magnitudes against the print, signs
  against the formulas, as test_transfer.py does.
"""

import io
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from flight_apps import analyze as cli

EXE = str(Path(sys.executable).with_name("flight-analyze"))


def run(*argv):
    out = io.StringIO()
    rc = cli.main(list(argv), out=out)
    return rc, out.getvalue()


def test_help_lists_bag():
    # regression: the top-level --help did not list `bag` (it is dispatched before parsing)
    r = subprocess.run([EXE, "--help"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0
    assert "bag" in r.stdout and "bag tools" in r.stdout


def test_modes_plot_of_a_model_without_theta_or_phi(tmp_path):
    # regression: "no state 'phi'" after writing poles.png (phasors normalized by θ, else φ)
    rc, _ = run(
        "modes", "--model", "seed000_printed", "--states", "V,gamma,alpha,q", "--plot",
        str(tmp_path),
    )
    assert rc == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "phasor_phugoid.png",
        "phasor_short_period.png",
        "poles.png",
    ]


def test_eigenvectors_match_the_seed():
    rc, text = run("modes", "--model", "seed000_printed", "--states", "V,gamma,alpha,q", "--json")
    assert rc == 0
    doc = json.loads(text)
    vec = {m["name"]: [complex(*z) for z in m["eigenvector"]] for m in doc["modes"]}
    assert doc["modes"][0]["eigenvector_states"] == ["V_rel", "gamma_rad", "alpha_rad", "q_radps"]
    seed = {
        "short period": [-0.0001 - 0.0005j, -0.0549 + 0.0118j, 0.0003 - 0.2647j, 0.9627],
        "phugoid": [-0.0872 + 0.5813j, 0.8080, 0.0005 - 0.0023j, -0.0058 + 0.0399j],
    }
    for name, want in seed.items():
        for got, w in zip(vec[name], want, strict=True):
            assert abs(got - w) < 1e-3, (name, got, w)
    rc, text = run(
        "modes", "--model", "seed000_printed", "--states", "V,gamma,alpha,q", "--eigenvectors"
    )
    assert rc == 0 and "0.9627+0.0000i" in text and "-0.0549+0.0118i" in text


@pytest.mark.parametrize(
    "states, mode, seed_s, rel",
    [("alpha,q", "short period", 4.99, 2e-3), ("V,gamma", "phugoid", 534.0, 5e-3)],
)
def test_settling_estimate_matches_the_seed(states, mode, seed_s, rel):
    rc, text = run("modes", "--model", "seed000_printed", "--states", states, "--json")
    assert rc == 0
    m = {m["name"]: m for m in json.loads(text)["modes"]}[mode]
    assert m["settling_estimate"] == pytest.approx(seed_s, rel=rel)
    assert m["settling_estimate"] == pytest.approx(math.log(50) / (m["zeta"] * m["wn"]), rel=1e-9)
    rc, text = run("modes", "--model", "seed000_printed", "--states", states)
    assert "ln50/zwn [s]" in text


def test_gamma_z_seed_form_on_the_short_period_block():
    # regression: `tf --states alpha,q --output gamma_z` answered "no state 'gamma_z'"
    rc, text = run(
        "tf", "--model", "seed000_printed", "--states", "alpha,q", "--output", "gamma_z", "--json"
    )
    assert rc == 0, text
    form = json.loads(text)["seed_form"]
    assert abs(form["gain"]) == pytest.approx(165.275, rel=1e-3) and form["gain"] > 0
    assert form["omega_z"] == pytest.approx(6.856, rel=1e-3)
    assert abs(form["tau_z"]) == pytest.approx(0.017, abs=5e-4) and form["tau_z"] < 0
    assert form["wn"] == pytest.approx(3.7204, abs=1e-4)


def test_gamma_output_on_etkin_lon():
    # γ = θ − α: its static gain to the elevator equals θ's minus α's (hand derivation)
    docs = {}
    for out in ("gamma", "theta", "alpha"):
        rc, text = run(
            "tf", "--vehicle", "b747_cruise", "--form", "etkin-lon", "--output", out, "--json"
        )
        assert rc == 0, text
        docs[out] = json.loads(text)
    assert docs["gamma"]["output"] == "gamma_rad"
    g = {k: d["static_gain"] for k, d in docs.items()}
    assert g["gamma"] == pytest.approx(g["theta"] - g["alpha"], rel=1e-6, abs=1e-9)


def test_two_outputs_overlay(tmp_path):
    rc, text = run(
        "tf", "--model", "seed000_printed", "--states", "alpha,q", "--output", "alpha,q",
        "--t-final", "20", "--json", "--plot", str(tmp_path),
    )
    assert rc == 0
    doc = json.loads(text)
    gains = [d["static_gain"] for d in doc["transfer_functions"]]
    # seed: static gains of α/δm −1.002661 and q/δm −0.610736
    assert gains == pytest.approx([-1.002661, -0.610736], rel=2e-3)
    assert (tmp_path / "step_alpha_q_elevator.png").stat().st_size > 5000


def test_quadrotor_hover_modes_are_not_aircraft_modes():
    # regression: integrator poles at 0 were named "short period (real)", "phugoid (real)"
    rc, text = run("modes", "--vehicle", "x500", "--json")
    assert rc == 0, text
    names = {m["name"] for m in json.loads(text)["modes"]}
    aircraft = {"short period", "phugoid", "dutch roll", "spiral", "roll subsidence"}
    assert not any(n.startswith(tuple(aircraft)) for n in names), names
    assert {"position", "altitude", "heading", "velocity"} <= names
    assert all(m["wn"] == 0.0 for m in json.loads(text)["modes"])


def test_quadrotor_linearize_json():
    rc, text = run("linearize", "--vehicle", "x500", "--form", "lateral", "--json")
    assert rc == 0, text
    doc = json.loads(text)
    assert [s["name"] for s in doc["states"]] == ["y_e_m", "v_mps", "phi_rad", "p_radps"]
    # hover: φ̇ = p and v̇ = g φ (seed 001 lateral hover model, g = 9.81 m/s² in the x500 file or
    # standard gravity)
    a = doc["A"]
    assert a[2][3] == pytest.approx(1.0, abs=1e-6)
    assert a[1][2] == pytest.approx(9.81, rel=1e-3)


def test_closed_stdout_ends_quietly():
    # regression (issue 18 item 12): `modes --json | head -c 10` ended in a BrokenPipe
    # traceback.  The reader is closed before the command writes anything, so the first write
    # meets EPIPE on every run.
    for argv in (["modes", "--model", "seed000_printed", "--json"], ["atmosphere"]):
        p = subprocess.Popen(
            [EXE, *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE
        )
        p.stdout.close()
        err = p.stderr.read().decode()
        assert p.wait(timeout=120) == 0
        assert "Traceback" not in err and "BrokenPipe" not in err, err


def test_unwritable_plot_directory_is_one_line_exit_2(tmp_path, capsys):
    # regression (issue 18 item 12): `tf --plot` into a directory that cannot be written gave a
    # traceback.  A path below a regular file cannot be created even by root (the tests may run
    # as root, for whom a chmod 0o555 directory is writable).
    blocker = tmp_path / "file"
    blocker.write_text("x")
    for argv in (
        ("tf", "--model", "seed000_printed", "--output", "q", "--plot", str(blocker / "d")),
        ("modes", "--model", "seed000_printed", "--plot", str(blocker / "d")),
    ):
        rc, out = run(*argv)
        err = capsys.readouterr().err
        assert rc == 2 and out == ""
        assert err.count("\n") == 1 and "--plot" in err and "cannot write" in err, err


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write into a read-only directory")
def test_read_only_plot_directory(tmp_path, capsys):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        rc, _ = run("tf", "--model", "seed000_printed", "--output", "q", "--plot", str(ro))
    finally:
        ro.chmod(0o755)
    assert rc == 2 and "--plot" in capsys.readouterr().err


def test_trim_failure_is_exit_1(capsys):
    # exit-code table (docs/analyze.md): valid input on which the analysis fails -> 1
    rc, _ = run("trim", "--vehicle", "b747_cruise", "--speed", "60")
    err = capsys.readouterr().err
    assert rc == 1 and "trim failed" in err and err.count("\n") == 1


def test_usage_error_is_exit_2():
    r = subprocess.run(
        [EXE, "modes", "--model", "seed000_printed", "--bogus"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 2 and "--bogus" in r.stderr and "Traceback" not in r.stderr
