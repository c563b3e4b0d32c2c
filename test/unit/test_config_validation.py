"""Every vehicle, gain and scenario file is validated before anything starts (issue 8, "Config").

One test per class of error (missing key, unknown key, wrong type, out of range with the allowed
range in the message, NaN / infinite value, cross-file reference) for each family of file:
fixed-wing vehicles of both aerodynamic models, quadrotor vehicles, autopilot gains, quadrotor
gains, scenarios.  Each bad file is a copy of a shipped file with exactly one defect; the message
must name the file, the key path and (for ranges) the allowed interval as the loader declares it.
The shipped files themselves must all be valid.
"""

import copy
import math
import subprocess
import sys

import pytest
import yaml

from flight_apps.validate import FileResult, kind_of, validate_all, validate_file
from flight_sim.config import config_dir

CONFIG = config_dir()

# (family, shipped stem, key path of a required number, its allowed range as the loader prints it)
NUMBER_KEYS = [
    ("vehicle-stability-derivative", "vehicles/b747_cruise", ("mass_kg",), "(0, inf]"),
    ("vehicle-stability-derivative", "vehicles/b747_cruise", ("inertia", "ixx_kgm2"), "(0, inf]"),
    (
        "vehicle-stability-derivative",
        "vehicles/b747_cruise",
        ("validity", "alpha_max_deg"),
        "[-90, 90]",
    ),
    ("vehicle-coefficient", "vehicles/missile_m08", ("propulsion", "isp_s"), "(0, inf]"),
    ("vehicle-quadrotor", "vehicles/x500", ("arm_m",), "(0, inf]"),
    ("vehicle-quadrotor", "vehicles/crazyflie", ("inertia_kgm2", "izz"), "(0, inf]"),
    ("gains-autopilot", "gains/b747_autopilot", ("rate_hz",), "[1, 1000]"),
    ("gains-autopilot", "gains/b747_autopilot", ("pitch_hold", "k"), "[-100, 0)"),
    ("gains-autopilot", "gains/missile_m08", ("altitude_hold", "k_h_radpm"), "(0, 1]"),
    ("gains-quadrotor", "gains/quad_x500", ("pole_placement", "attitude", "zeta"), "(0, 2]"),
    ("gains-quadrotor", "gains/quad_minidrone", ("limits", "max_speed_mps"), "(0, inf]"),
]
# Keys whose absence is an error (optional gains are not in this list: they have documented
# defaults).
REQUIRED_KEYS = [
    ("vehicles/b747_cruise", ("aero", "Cm_alpha")),
    ("vehicles/missile_m08", ("mass_kg",)),
    ("vehicles/x500", ("k_f",)),
    ("gains/b747_autopilot", ("rate_hz",)),
    ("gains/b747_autopilot", ("pitch_hold",)),
    ("gains/quad_x500", ("method",)),
    ("gains/quad_crazyflie", ("lqr", "vertical", "max_input")),
]
FILES = sorted({stem for _, stem, _, _ in NUMBER_KEYS} | {stem for stem, _ in REQUIRED_KEYS})


def _load(stem):
    return yaml.safe_load((CONFIG / f"{stem}.yaml").read_text())


def _write(tmp_path, stem, data):
    """Write ``data`` as ``<tmp>/<kind dir>/<name>.yaml`` (the directory tells the validator the
    kind)."""
    path = tmp_path / f"{stem}.yaml"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _set(data, keys, value=None, delete=False):
    d = copy.deepcopy(data)
    node = d
    for k in keys[:-1]:
        node = node[k]
    if delete:
        del node[keys[-1]]
    else:
        node[keys[-1]] = value
    return d


def _error(tmp_path, stem, data):
    path = _write(tmp_path, stem, data)
    result = validate_file(path)
    assert not result.ok, f"{stem}: defect not detected"
    assert str(path) in result.error, result.error  # names the file
    return result.error


def test_every_shipped_file_is_valid():
    results = validate_all()
    assert results, "no configuration files found"
    bad = [r.line() for r in results if not r.ok]
    assert not bad, "\n".join(bad)
    kinds = {r.kind for r in results}
    assert {"vehicle", "gains", "model"} <= kinds


@pytest.mark.parametrize(
    "stem,keys", REQUIRED_KEYS, ids=lambda v: ".".join(v) if isinstance(v, tuple) else v
)
def test_missing_key_is_named(tmp_path, stem, keys):
    msg = _error(tmp_path, stem, _set(_load(stem), keys, delete=True))
    assert ".".join(keys) in msg and "missing" in msg, msg


@pytest.mark.parametrize("stem", FILES)
def test_unknown_key_is_refused_at_top_level(tmp_path, stem):
    data = _load(stem)
    data["mass_kgg"] = 1.0  # a typo of a real key
    msg = _error(tmp_path, stem, data)
    assert "mass_kgg" in msg and "unknown key" in msg, msg


@pytest.mark.parametrize(
    "stem,section",
    [
        ("vehicles/b747_cruise", "aero"),
        ("vehicles/x500", "inertia_kgm2"),
        ("gains/b747_autopilot", "roll"),
        ("gains/quad_x500", "limits"),
    ],
)
def test_unknown_key_is_refused_in_a_section(tmp_path, stem, section):
    data = _load(stem)
    data[section]["zeta_typo"] = 0.5
    msg = _error(tmp_path, stem, data)
    assert f"{section}.zeta_typo" in msg and "unknown key" in msg, msg


@pytest.mark.parametrize(
    "family,stem,keys,allowed",
    NUMBER_KEYS,
    ids=lambda v: ".".join(v) if isinstance(v, tuple) else v,
)
def test_wrong_type_is_named(tmp_path, family, stem, keys, allowed):
    msg = _error(tmp_path, stem, _set(_load(stem), keys, "twelve"))
    assert ".".join(keys) in msg and "must be a number" in msg and "'twelve'" in msg, msg


def test_section_of_wrong_type_is_named(tmp_path):
    msg = _error(
        tmp_path, "vehicles/b747_cruise", _set(_load("vehicles/b747_cruise"), ("inertia",), 5.0)
    )
    assert "inertia" in msg and "mapping" in msg, msg


@pytest.mark.parametrize(
    "family,stem,keys,allowed",
    NUMBER_KEYS,
    ids=lambda v: ".".join(v) if isinstance(v, tuple) else v,
)
def test_out_of_range_gives_allowed_range(tmp_path, family, stem, keys, allowed):
    msg = _error(tmp_path, stem, _set(_load(stem), keys, -1.0e9))
    assert ".".join(keys) in msg and "out of range" in msg, msg
    assert f"(allowed: {allowed})" in msg, msg


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf], ids=["nan", "+inf", "-inf"])
@pytest.mark.parametrize(
    "family,stem,keys,allowed",
    NUMBER_KEYS,
    ids=lambda v: ".".join(v) if isinstance(v, tuple) else v,
)
def test_non_finite_is_refused(tmp_path, family, stem, keys, allowed, value):
    msg = _error(tmp_path, stem, _set(_load(stem), keys, value))
    assert ".".join(keys) in msg and "must be finite" in msg, msg


def test_nan_inside_a_vector_names_the_element(tmp_path):
    msg = _error(
        tmp_path,
        "gains/quad_x500",
        _set(
            _load("gains/quad_x500"),
            ("lqr", "longitudinal", "max_state"),
            [0.5, math.nan, 0.3, 2.0],
        ),
    )
    assert "lqr.longitudinal.max_state[1]" in msg and "finite" in msg, msg


def test_vector_of_wrong_length_is_named(tmp_path):
    msg = _error(
        tmp_path,
        "gains/quad_x500",
        _set(_load("gains/quad_x500"), ("lqr", "longitudinal", "max_state"), [0.5, 0.3]),
    )
    assert "lqr.longitudinal.max_state" in msg and "list of 4" in msg, msg


def test_choice_out_of_set_lists_the_choices(tmp_path):
    msg = _error(tmp_path, "vehicles/x500", _set(_load("vehicles/x500"), ("type",), "helicopter"))
    assert "type" in msg and "fixed_wing" in msg and "quadrotor" in msg, msg


def test_gains_for_a_missing_vehicle_are_refused(tmp_path):
    msg = _error(
        tmp_path,
        "gains/b747_autopilot",
        _set(_load("gains/b747_autopilot"), ("vehicle",), "b474_cruise"),
    )
    assert "vehicle" in msg and "b474_cruise" in msg, msg


def test_vehicle_name_the_os_refuses_is_a_config_error(tmp_path):
    msg = _error(
        tmp_path,
        "gains/b747_autopilot",
        _set(_load("gains/b747_autopilot"), ("vehicle",), "x" * 5000),
    )
    assert "vehicle" in msg and "names no vehicle file" in msg, msg[:300]


def test_gains_for_a_vehicle_of_the_other_type_are_refused(tmp_path):
    msg = _error(
        tmp_path, "gains/quad_x500", _set(_load("gains/quad_x500"), ("vehicle",), "b747_cruise")
    )
    assert "vehicle" in msg and "quadrotor" in msg, msg


def test_unreadable_and_non_mapping_files(tmp_path):
    p = tmp_path / "vehicles" / "broken.yaml"
    p.parent.mkdir()
    p.write_text("type: [fixed_wing\n")
    r = validate_file(p)
    assert not r.ok and str(p) in r.error and "invalid YAML" in r.error
    p.write_text("- just\n- a list\n")
    r = validate_file(p)
    assert not r.ok and "mapping" in r.error
    r = validate_file(tmp_path / "vehicles" / "absent.yaml")
    assert not r.ok and "absent.yaml" in r.error


def test_kind_from_content_outside_config_tree(tmp_path):
    p = tmp_path / "my_plane.yaml"
    p.write_text(yaml.safe_dump(_load("vehicles/b747_cruise")))
    assert kind_of(p) == "vehicle"
    assert validate_file(p).ok
    p.write_text(yaml.safe_dump(_load("gains/quad_x500")))
    assert kind_of(p) == "gains"


# ---------------------------------------------------------------- scenarios (flight_sim/scenario/)
def _scenario_files():
    d = CONFIG / "scenarios"
    return sorted(d.glob("*.yaml")) if d.is_dir() else []


needs_scenarios = pytest.mark.skipif(
    not _scenario_files(), reason="no config/scenarios/*.yaml (scenario files come with issue 6)"
)
SCEN = "scenarios/b747_pitch_step"


@needs_scenarios
def test_shipped_scenarios_are_valid():
    for src in _scenario_files():
        r = validate_file(src)
        assert r.ok and r.kind == "scenario", r.error


@needs_scenarios
def test_scenario_missing_vehicle(tmp_path):
    msg = _error(tmp_path, SCEN, _set(_load(SCEN), ("vehicle",), delete=True))
    assert "vehicle" in msg and "missing" in msg, msg


@needs_scenarios
def test_scenario_unknown_key_top_and_in_a_criterion(tmp_path):
    msg = _error(tmp_path, SCEN, dict(_load(SCEN), duration_ss=30.0))
    assert "duration_ss" in msg and "unknown key" in msg, msg
    data = _load(SCEN)
    data["criteria"][0]["overshoot_pct_maxx"] = 10.0
    msg = _error(tmp_path, SCEN, data)
    assert "criteria[0].overshoot_pct_maxx" in msg and "unknown key" in msg, msg


@needs_scenarios
def test_scenario_wrong_type(tmp_path):
    msg = _error(tmp_path, SCEN, _set(_load(SCEN), ("duration_s",), "long"))
    assert "duration_s" in msg and "must be a number" in msg, msg


@needs_scenarios
def test_scenario_out_of_range_gives_allowed_range(tmp_path):
    msg = _error(tmp_path, SCEN, _set(_load(SCEN), ("duration_s",), -1.0))
    assert "duration_s" in msg and "(allowed: (0, 86400])" in msg, (
        msg
    )  # flight_sim.scenario.MAX_DURATION_S


@needs_scenarios
@pytest.mark.parametrize("value", [math.nan, math.inf])
def test_scenario_non_finite(tmp_path, value):
    msg = _error(tmp_path, SCEN, _set(_load(SCEN), ("duration_s",), value))
    assert "duration_s" in msg and "finite" in msg, msg
    data = _load(SCEN)
    data["criteria"][0]["overshoot_pct_max"] = value
    msg = _error(tmp_path, SCEN, data)
    assert "criteria[0].overshoot_pct_max" in msg and "finite" in msg, msg


@needs_scenarios
def test_scenario_names_a_missing_vehicle(tmp_path):
    msg = _error(tmp_path, SCEN, _set(_load(SCEN), ("vehicle",), "b474_cruise"))
    assert "vehicle" in msg and "b474_cruise" in msg, msg


@needs_scenarios
def test_scenario_names_an_invalid_gains_file(tmp_path):
    """Cross-file: the gains file a controller names is validated too (before any process
    starts)."""
    bad_gains = _write(
        tmp_path, "gains/broken_gains", _set(_load("gains/b747_autopilot"), ("rate_hz",), math.nan)
    )
    data = _load(SCEN)
    data["controllers"][0]["parameters"]["gains_file"] = str(bad_gains)
    msg = _error(tmp_path, SCEN, data)
    assert (
        "controllers[0].parameters.gains_file" in msg and "rate_hz" in msg and "finite" in msg
    ), msg
    data["controllers"][0]["parameters"]["gains_file"] = "no_such_gains"
    msg = _error(tmp_path, SCEN, data)
    assert "controllers[0].parameters.gains_file" in msg and "no_such_gains" in msg, msg


# ------------------------------------------------------------------ command line
def test_cli_exit_codes_and_lines(tmp_path):
    good = CONFIG / "vehicles" / "x500.yaml"
    bad = _write(tmp_path, "vehicles/x500", _set(_load("vehicles/x500"), ("mass_kg",), -2.0))
    run = [sys.executable, "-m", "flight_apps.validate"]
    ok = subprocess.run(run + [str(good)], capture_output=True, text=True, timeout=120)
    assert ok.returncode == 0, ok.stderr
    assert f"ok vehicle {good}" in ok.stdout
    ko = subprocess.run(run + [str(good), str(bad)], capture_output=True, text=True, timeout=120)
    assert ko.returncode == 1
    assert f"{bad}: mass_kg: -2.0 out of range (allowed: (0, inf])" in ko.stderr
    assert "Traceback" not in ko.stderr
    assert "1 valid, 1 invalid" in ko.stdout


def test_file_result_line_format():
    assert FileResult("a.yaml", "vehicle").line() == "ok vehicle a.yaml"
    assert FileResult("a.yaml", "gains", "a.yaml: k: bad").line() == "error gains a.yaml: k: bad"
