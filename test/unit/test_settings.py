"""Every setting declared once (issue 12, deliverable 4): the declarations of
:mod:`flight_sim.settings` and the control core, the documentation generated from them, the file
validation and the node parameter descriptors made from them.

The file tests write one value just outside each declared bound into a shipped file and load it
with the project's loader: the error must name the file key and print the declared range.  The node
descriptors are compared with the declarations in ``test_settings_descriptors.py`` (it needs ROS).
"""

import copy
import importlib.util
import math
from pathlib import Path

import pytest
import yaml

from flight_control import autopilot, quadrotor
from flight_control.settings import CONTROLLER
from flight_sim import settings, simulator_declarations
from flight_sim.config import ConfigError, ConfigReader, config_dir
from flight_sim.scenario import SCENARIO, load_scenario

REPO = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("settings_doc", REPO / "tools" / "settings_doc.py")
settings_doc = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(settings_doc)

GROUPS = settings_doc.groups()


def _numeric(group):
    return [s for s in group if s.kind in ("float", "int")]


def _outside(s):
    """Values (in the file key's units) just outside the declared range: below min and above
    max."""
    lo, hi = s.bounds(s.scale)
    out = []
    for bound, sign, exclusive in ((lo, -1.0, s.min_exclusive), (hi, 1.0, s.max_exclusive)):
        if bound is None:
            continue
        if s.kind == "int":
            out.append(int(bound) + (0 if exclusive else int(sign)))
        else:
            out.append(bound if exclusive else bound + sign * max(abs(bound) * 1e-6, 1e-9))
    return out


# ------------------------------------------------------------------------------- the declarations
def test_committed_settings_doc_is_the_generated_one():
    """docs/settings.md is produced by tools/settings_doc.py; regenerate it when a declaration
    changes."""
    assert (REPO / "docs" / "settings.md").read_text() == settings_doc.text()


def test_every_group_is_documented_once_and_names_are_unique():
    titles = [g.name for g in GROUPS]
    assert len(set(titles)) == len(titles)
    for g in GROUPS:
        params = [s.param for s in g]
        assert len(set(params)) == len(params), g.name
        for s in g:
            assert s.doc and s.unit, (g.name, s.name)
            if (
                s.kind in ("float", "int")
                and s.default is not None
                and not (isinstance(s.default, float) and math.isnan(s.default))
            ):
                s.check(s.default)  # every default lies in its own range


def test_the_limits_that_disagreed_are_one_number_each():
    """Issue 12: bank 80/80/85 deg, rate_hz 1e4/1e4/1e5, airspeed 2000/5000/none, elevator 60/90
    deg."""
    bank = simulator_declarations.INITIAL["bank_rad"]
    assert (bank.min, bank.max) == (-math.radians(80.0), math.radians(80.0))
    assert simulator_declarations.SIMULATOR["rate_hz"].max == 1.0e4
    assert simulator_declarations.INITIAL["airspeed_mps"].max == 2000.0
    assert autopilot.PITCH_HOLD["elevator_limit_rad"].max == math.radians(60.0)
    assert autopilot.PITCH_SAS["elevator_limit_rad"].max == math.radians(60.0)
    from flight_sim.initial_condition import InitialCondition
    from flight_sim.simulator_settings import SimulatorSettings

    with pytest.raises(ValueError, match="bank_rad"):
        InitialCondition(bank_rad=math.radians(82.0))  # the core said 85 deg
    with pytest.raises(ValueError, match="rate_hz"):
        SimulatorSettings(rate_hz=2.0e4)
    with pytest.raises(ValueError, match="elevator_limit_rad"):
        autopilot.PitchHoldGains(
            elevator_limit_rad=math.radians(70.0)
        )  # the dataclass said 90 deg


@pytest.mark.parametrize(
    "setting", [s for g in GROUPS for s in _numeric(g)], ids=lambda s: s.param
)
def test_check_refuses_just_outside_and_names_setting_value_and_range(setting):
    for v in _outside(setting):
        v_si = setting.to_si(v) if setting.kind == "float" else v
        with pytest.raises(settings.SettingError) as err:
            setting.check(v_si, "Owner")
        msg = str(err.value)
        assert f"Owner.{setting.name}" in msg and setting.range_text() in msg, msg
    reader = ConfigReader({setting.key: "twelve"}, "f.yaml")
    with pytest.raises(ConfigError, match=setting.key):
        setting.read(reader)


# ------------------------------------------------------------------------------- file validation
def _load_yaml(rel):
    return yaml.safe_load((config_dir() / rel).read_text())


def _file_cases():
    """(setting, shipped file, key path of its section, loader) for every declaration a file
    holds."""
    cases = []
    for section, group in autopilot.GAIN_GROUPS.items():
        stem = "gains/b747_autopilot.yaml"
        cases += [(s, stem, (section,), autopilot.load_gains) for s in _numeric(group)]
    cases.append((CONTROLLER["rate_hz"], "gains/b747_autopilot.yaml", (), autopilot.load_gains))
    for loop in ("attitude", "altitude", "yaw"):
        cases += [
            (s, "gains/quad_x500.yaml", ("pole_placement", loop), quadrotor.load_gains)
            for s in quadrotor.LOOP
        ]
    cases += [
        (s, "gains/quad_x500.yaml", ("pole_placement",), quadrotor.load_gains)
        for s in quadrotor.POLE_PLACEMENT
    ]
    cases += [
        (s, "gains/quad_x500.yaml", ("limits",), quadrotor.load_gains) for s in quadrotor.LIMITS
    ]
    scen = "scenarios/b747_bank_turn.yaml"
    for name in ("rate_hz", "command_timeout_s", "startup_timeout_s", "publish_every"):
        cases.append((simulator_declarations.SIMULATOR[name], scen, ("simulator",), load_scenario))
    cases += [
        (s, scen, ("simulator", "initial"), load_scenario)
        for s in _numeric(simulator_declarations.INITIAL)
    ]
    cases += [(s, scen, (), load_scenario) for s in SCENARIO]
    return cases


FILE_CASES = _file_cases()


@pytest.mark.parametrize(
    "setting,rel,path,loader",
    FILE_CASES,
    ids=[f"{c[1].split('/')[-1]}:{'.'.join(c[2] + (c[0].key,))}" for c in FILE_CASES],
)
def test_file_validation_rejects_just_outside_the_declared_range(
    tmp_path, setting, rel, path, loader
):
    values = _outside(setting)
    assert values or setting.max is None, setting.name
    for v in values:
        doc = copy.deepcopy(_load_yaml(rel))
        sec = doc
        for k in path:
            sec = sec.setdefault(k, {})
        if setting.key != setting.name:
            sec.pop(setting.name, None)
        if setting.name == "airspeed_mps":
            sec.pop("mach", None)
        if setting.name == "mach":
            sec.pop("airspeed_mps", None)
        sec[setting.key] = v
        f = tmp_path / Path(rel).name
        f.write_text(yaml.safe_dump(doc))
        with pytest.raises(ConfigError) as err:
            loader(str(f))
        msg = str(err.value)
        key = ".".join(path + (setting.key,))
        allowed = setting.range_text(setting.scale).replace(
            " or inf (none)", ""
        )  # a file holds finite numbers
        assert key in msg and f"(allowed: {allowed})" in msg, msg
