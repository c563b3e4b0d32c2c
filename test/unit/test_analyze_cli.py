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
        "modes",
        "--model",
        "seed000_printed",
        "--states",
        "V,gamma,alpha,q",
        "--plot",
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
        "tf",
        "--model",
        "seed000_printed",
        "--states",
        "alpha,q",
        "--output",
        "alpha,q",
        "--t-final",
        "20",
        "--json",
        "--plot",
        str(tmp_path),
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
        p = subprocess.Popen([EXE, *argv], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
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


# ------------------------------------------------------------------ root locus, Bode (seed 001)
def _cx(pairs):
    return sorted((complex(*p) for p in pairs), key=lambda z: (z.real, z.imag))


def test_pitch_hold_locus_starts_and_ends_where_the_seed_says(tmp_path):
    # seed 001 "TFs and root loci": O.L. poles −0.372 ± 0.888i, −0.0033 ± 0.067i (printed to 3
    # digits), O.L. zeros −0.0113, −0.2948
    rc, text = run("locus", "--loop", "pitch-hold-p", "--json", "--plot", str(tmp_path))
    assert rc == 0, text
    doc = json.loads(text)
    want = [-0.372 - 0.888j, -0.372 + 0.888j, -0.0033 - 0.067j, -0.0033 + 0.067j]
    for got, w in zip(
        _cx(doc["open_loop_poles"]), sorted(want, key=lambda z: (z.real, z.imag)), strict=True
    ):
        assert abs(got - w) < 1.5e-3
    assert [z.real for z in _cx(doc["zeros"])] == pytest.approx([-0.2948, -0.0113], abs=1e-4)
    assert doc["gain"] == -0.5 and doc["stable"]
    assert (tmp_path / "locus_pitch-hold-p.png").stat().st_size > 5000


def test_locus_closed_loop_poles_agree_with_python_control_feedback():
    # independent reference: control.feedback(K (1 + 1/s) G_θδe, 1) on the seed's 747 matrices
    import control
    import numpy as np

    from flight_control import design

    lon = design.seed001_b747_lon()
    g = control.ss2tf(control.ss(lon.A, lon.B[:, [0]], [[0, 0, 0, 1]], 0))
    s = control.tf("s")
    ref = np.sort_complex(control.poles(control.feedback(-0.5 * (1 + 1 / s) * g, 1)))
    rc, text = run("locus", "--loop", "pitch-hold-pi", "--json")
    got = [complex(*p["pole"]) for p in json.loads(text)["closed_loop_poles"]]
    got = np.sort_complex(got + [z.conjugate() for z in got if abs(z.imag) > 1e-12])
    assert np.allclose(got, ref, atol=1e-8)


def test_yaw_damper_locus_from_the_seeds_dutch_roll():
    # seed 001: λ_dr = −0.033 ± 0.947i for the 747; washout W = s/(s + 0.1)
    rc, text = run("locus", "--loop", "yaw-damper", "--json")
    assert rc == 0
    doc = json.loads(text)
    dr = [z for z in _cx(doc["open_loop_poles"]) if z.imag > 0.5]
    assert len(dr) == 1 and abs(dr[0] - (-0.033 + 0.947j)) < 1e-3
    assert any(abs(z + 0.1) < 1e-12 for z in _cx(doc["open_loop_poles"]))  # the washout pole
    assert min(p["zeta"] for p in doc["closed_loop_poles"]) > 0.3  # the damper's purpose


def test_pure_roll_time_constant_matches_the_seed():
    # seed 001: τ = |1/(L_p − k_p L_δa)| ≈ 1.75 s with k_p = −1
    rc, text = run("locus", "--loop", "roll-inner-pure", "--json")
    (p,) = json.loads(text)["closed_loop_poles"]
    assert 1.0 / -p["pole"][0] == pytest.approx(1.75, abs=0.03)


def test_bode_margins_agree_with_python_control(tmp_path):
    import control

    from flight_control import design

    lon = design.seed001_b747_lon()
    g = control.ss2tf(control.ss(lon.A, lon.B[:, [0]], [[0, 0, 0, 1]], 0))
    s = control.tf("s")
    gm, pm, _, _ = control.margin(-0.5 * (1 + 1 / s) * g)
    rc, text = run("bode", "--loop", "pitch-hold-pi", "--json", "--plot", str(tmp_path))
    assert rc == 0
    doc = json.loads(text)
    assert doc["phase_margin_deg"] == pytest.approx(pm, rel=1e-6)
    assert doc["gain_margin"] == pytest.approx(gm, rel=1e-6)
    assert (tmp_path / "bode_pitch-hold-pi.png").stat().st_size > 5000


def test_quadrotor_attitude_locus_meets_the_pole_placement_spec():
    # seed 001: k1 = 2ζω_n I_x, k2 = ω_n² I_x give λ² + 2ζω_n λ + ω_n² = 0; x500: ζ 0.7, ω_n 8
    import numpy as np

    rc, text = run("locus", "--loop", "quad-roll", "--vehicle", "x500", "--json")
    assert rc == 0, text
    (p,) = json.loads(text)["closed_loop_poles"]
    assert p["wn"] == pytest.approx(8.0, rel=1e-9) and p["zeta"] == pytest.approx(0.7, rel=1e-9)
    rc, text = run("design", "--vehicle", "x500", "--method", "pole-placement", "--json")
    doc = json.loads(text)
    want = np.roots([1.0, 2 * 0.7 * 8.0, 64.0])
    got = np.array([complex(*z) for z in doc["attitude_poles_roll"]])
    assert np.allclose(np.sort_complex(got), np.sort_complex(want), atol=1e-9)
    assert doc["inner_settling_time_s"] == pytest.approx(4.6 / (0.7 * 8.0))
    # the outer loop's closed loop is the design's A − BK of the longitudinal hover model
    rc, text = run("locus", "--loop", "quad-position-x", "--vehicle", "x500", "--json")
    got = [complex(*p["pole"]) for p in json.loads(text)["closed_loop_poles"]]
    got = np.sort_complex(got + [z.conjugate() for z in got if abs(z.imag) > 1e-12])
    (lon,) = [lp for lp in doc["loops"] if lp["name"] == "longitudinal"]
    want = np.sort_complex([complex(*z) for z in lon["closed_loop_poles"]])
    assert np.allclose(got, want, atol=1e-6)
    rc, text = run("design", "--vehicle", "x500", "--method", "lqr", "--json")
    assert rc == 0 and json.loads(text)["method"] == "lqr"
    assert all(z[0] < 0 for lp in json.loads(text)["loops"] for z in lp["closed_loop_poles"])


def test_locus_of_a_quad_loop_without_vehicle_is_exit_2(capsys):
    rc, _ = run("locus", "--loop", "quad-roll")
    assert rc == 2 and "--vehicle" in capsys.readouterr().err


# --------------------------------------------------------------- modal response, stability, US76
def test_modal_response_is_the_eigenvector_times_exp_lambda_t(tmp_path):
    # analytic: x(t) = Re(v e^{λt}) from x(0) = Re(v)
    import numpy as np

    rc, text = run(
        "response",
        "--model",
        "seed000_printed",
        "--states",
        "alpha,q",
        "--mode",
        "short period",
        "--json",
        "--plot",
        str(tmp_path),
    )
    assert rc == 0, text
    doc = json.loads(text)
    rc, mtext = run("modes", "--model", "seed000_printed", "--states", "alpha,q", "--json")
    m = json.loads(mtext)["modes"][0]
    lam = complex(*m["eigenvalue"])
    v = np.array([complex(*z) for z in m["eigenvector"]])
    t_end = doc["t_final_s"]
    assert t_end == pytest.approx(3 * math.log(50) / 0.7846, rel=1e-3)
    final = np.real(v * np.exp(lam * t_end))
    assert [doc["final"]["alpha_rad"], doc["final"]["q_radps"]] == pytest.approx(final, abs=1e-6)
    assert doc["time_to_half_s"] == pytest.approx(math.log(2) / 0.7846, rel=1e-3)
    assert (tmp_path / "response_short_period.png").stat().st_size > 5000


def test_helmbold_and_tail_volume_neutral_point(tmp_path):
    # hand derivation: AR 7 -> π·7/(1 + √(1 + 3.5²)) = 21.9911/4.6401 = 4.7394 /rad; tail data:
    # V_H = 20·60/(8·500) = 0.3, a = 4.5 (1 + 4·60/(4.5·500)·0.6) = 4.788,
    # h_n = 0.25 + 4/4.788 · 0.3 · 0.6 = 0.40038
    tail = tmp_path / "tail.yaml"
    tail.write_text(
        "static_stability:\n  h_cg: 0.3\n  h_nwb: 0.25\n  a_wb: 4.5\n  a_t: 4.0\n"
        "  s_ref_m2: 500.0\n  s_t_m2: 60.0\n  cbar_m: 8.0\n  l_t_m: 20.0\n  deps_dalpha: 0.4\n"
    )
    rc, text = run(
        "stability",
        "--vehicle",
        "b747_cruise",
        "--aspect-ratio",
        "7",
        "--tail",
        str(tail),
        "--json",
    )
    assert rc == 0, text
    doc = json.loads(text)
    assert doc["helmbold"]["cl_alpha_per_rad"] == pytest.approx(
        math.pi * 7 / (1 + math.sqrt(1 + 3.5**2)), rel=1e-12
    )
    assert doc["helmbold"]["cl_alpha_per_rad"] == pytest.approx(4.7394, abs=1e-4)
    assert doc["tail"]["tail_volume"] == pytest.approx(0.3)
    assert doc["tail"]["neutral_point"] == pytest.approx(0.25 + 4 / 4.788 * 0.3 * 0.6, rel=1e-4)
    assert doc["static_margin"] == pytest.approx(doc["tail"]["neutral_point"] - 0.3, rel=1e-6)
    rc, _ = run("stability", "--vehicle", "b747_cruise", "--aspect-ratio", "-1")
    assert rc == 2


def test_atmosphere_table_matches_us76(tmp_path):
    # U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table I: sea level 288.15 K, 101325 Pa,
    # 1.2250 kg/m³, 340.29 m/s; 11 km geometric: 216.77 K, 22700 Pa, 0.36480 kg/m³ (published to
    # 5 digits)
    rc, text = run("atmosphere", "--altitudes", "0,11000", "--json", "--plot", str(tmp_path))
    assert rc == 0
    doc = json.loads(text)
    assert doc["temperature_k"] == pytest.approx([288.15, 216.77], abs=0.01)
    assert doc["pressure_pa"] == pytest.approx([101325.0, 22700.0], rel=1e-3)
    assert doc["density_kgpm3"] == pytest.approx([1.2250, 0.36480], rel=1e-3)
    assert doc["speed_of_sound_mps"][0] == pytest.approx(340.29, abs=0.01)
    assert (tmp_path / "atmosphere_us76.png").stat().st_size > 5000
    rc, _ = run("atmosphere", "--altitudes", "0:-5:1")
    assert rc == 2


def test_decoupled_model_matches_the_seeds_phugoid_block(tmp_path):
    # seed 000 "phugoid oscillation", 2×2 (V, γ) block: damp(Ap) −7.33e-03 ± 5.04e-02i,
    # ξ 0.144; static gains V/δm −2.510536, γ/δm 1.014866 (its den 0.01465 s + 0.002596 carries
    # one more digit than the printed A: 0.3 %)
    rc, text = run(
        "modes",
        "--model",
        "seed000_printed",
        "--states",
        "V,gamma,alpha,q",
        "--decouple",
        "--json",
    )
    assert rc == 0, text
    m = {m["name"]: m for m in json.loads(text)["modes"]}
    assert complex(*m["phugoid"]["eigenvalue"]) == pytest.approx(-7.33e-3 + 5.04e-2j, abs=1e-4)
    assert m["phugoid"]["zeta"] == pytest.approx(0.144, abs=1e-3)
    rc, text = run(
        "tf",
        "--model",
        "seed000_printed",
        "--states",
        "V,gamma,alpha,q",
        "--decouple",
        "--output",
        "V,gamma,alpha,q",
        "--json",
        "--plot",
        str(tmp_path),
    )
    assert rc == 0, text
    gains = [d["static_gain"] for d in json.loads(text)["transfer_functions"]]
    assert gains[:2] == pytest.approx([-2.510536, 1.014866], rel=3e-3)
    assert gains[2:] == pytest.approx([-1.002661, -0.610736], rel=2e-3)
    assert (tmp_path / "step_V_gamma_alpha_q_elevator.png").stat().st_size > 5000
    rc, _ = run("modes", "--vehicle", "b747_cruise", "--form", "etkin-lat", "--decouple")
    assert rc == 2


@pytest.mark.parametrize("t_final", ["-1", "nan", "0"])
def test_tf_t_final_must_be_positive(capsys, t_final):
    # regression: --t-final -1 ended in an IndexError traceback inside python-control
    rc, _ = run(
        "tf",
        "--model",
        "seed000_printed",
        "--states",
        "alpha,q",
        "--output",
        "q",
        "--t-final",
        t_final,
    )
    err = capsys.readouterr().err
    assert rc == 2 and "--t-final" in err and err.count("\n") == 1


def test_an_unexpected_exception_is_one_line(monkeypatch, capsys):
    from flight_apps import analyze_commands

    def boom(args, out):
        raise IndexError("index -1 is out of bounds")

    monkeypatch.setitem(analyze_commands.COMMANDS, "trim", boom)
    monkeypatch.delenv("FLIGHT_ANALYZE_TRACEBACK", raising=False)
    rc, _ = run("trim", "--vehicle", "b747_cruise")
    err = capsys.readouterr().err
    assert rc == 1 and err.count("\n") == 1 and "internal error IndexError" in err
