"""Vehicle files are validated through their declarations (:mod:`flight_sim.vehicle_declarations`,
issue 12 deliverable 4): one value just outside each declared bound, written into a shipped vehicle
file, is refused by the project's vehicle loader with an error naming the key and printing the
declared range.  (``test_settings.py`` does the same for the gains and scenario files.)"""

import copy
from pathlib import Path

import pytest
import yaml

from flight_control.analysis.stability import tail_data_from_file
from flight_sim import vehicle_declarations as vd
from flight_sim.config import ConfigError, config_dir
from flight_sim.vehicle import load_vehicle


def _outside(s):
    """Values (in the file key's units) just outside the declared range."""
    lo, hi = s.bounds(s.scale)
    out = []
    for bound, sign, exclusive in ((lo, -1.0, s.min_exclusive), (hi, 1.0, s.max_exclusive)):
        if bound is not None:
            out.append(bound if exclusive else bound + sign * max(abs(bound) * 1e-6, 1e-9))
    return out


#: A ``static_stability`` section (test values) added to the 747 for its declarations' cases.
TAIL = dict(
    h_cg=0.30,
    h_nwb=0.25,
    a_wb=4.5,
    a_t=3.5,
    s_ref_m2=16.0,
    s_t_m2=3.0,
    cbar_m=1.6,
    l_t_m=4.8,
    deps_dalpha=0.4,
    dcmp_dalpha=0.02,
)


def _cases():
    """(setting, shipped vehicle file, key path of its section) for every bounded declaration."""
    sections = [
        (vd.FIXED_WING, "b747_cruise", ()),
        (vd.FIXED_WING_INERTIA, "b747_cruise", ("inertia",)),
        (vd.ATMOSPHERE, "b747_cruise", ("atmosphere",)),
        (vd.SD_AERO, "b747_cruise", ("aero",)),
        (vd.PROPULSION, "b747_cruise", ("propulsion",)),
        (vd.PROPULSION_THROTTLE, "b747_cruise", ("propulsion",)),
        (vd.VALIDITY, "b747_cruise", ("validity",)),
        (vd.NOMINAL, "b747_cruise", ("nominal",)),
        (vd.STATIC_STABILITY, "b747_cruise", ("static_stability",)),
        (vd.COEFFICIENT_AERO, "missile_m08", ("aero",)),
        (vd.PROPULSION_ROCKET, "missile_m08", ("propulsion",)),
        (vd.QUADROTOR, "x500", ()),
        (vd.QUADROTOR_INERTIA, "x500", ("inertia_kgm2",)),
        (vd.TABLE_AERO, "f16", ("aero",)),
        (vd.POWER_LAG_ENGINE, "f16", ("propulsion",)),
    ]
    sections += [
        (vd.ACTUATOR_SURFACE, "b747_cruise", ("actuators", ch))
        for ch in ("elevator", "aileron", "rudder")
    ]
    sections.append((vd.ACTUATOR_THROTTLE, "b747_cruise", ("actuators", "throttle")))
    return [(s, stem, path) for group, stem, path in sections for s in group if _outside(s)]


CASES = _cases()


def test_every_declared_vehicle_group_is_exercised():
    exercised = {id(g) for g in vd.GROUPS for s in g if any(s is c[0] for c in CASES)}
    bounded = {id(g) for g in vd.GROUPS if any(_outside(s) for s in g)}
    assert exercised == bounded


@pytest.mark.parametrize(
    "setting,stem,path", CASES, ids=[f"{c[1]}:{'.'.join(c[2] + (c[0].key,))}" for c in CASES]
)
def test_vehicle_file_rejects_just_outside_the_declared_range(tmp_path, setting, stem, path):
    src = yaml.safe_load((config_dir() / "vehicles" / f"{stem}.yaml").read_text())
    src["static_stability"] = dict(TAIL)
    # the tail section is read by the analysis (flight_control), not by the plant's loader
    load = tail_data_from_file if path == ("static_stability",) else load_vehicle
    for v in _outside(setting):
        doc = copy.deepcopy(src)
        sec = doc
        for k in path:
            sec = sec.setdefault(k, {})
        if setting.key != setting.name:
            sec.pop(setting.name, None)
        sec[setting.key] = v
        f = tmp_path / f"{stem}.yaml"
        f.write_text(yaml.safe_dump(doc))
        with pytest.raises(ConfigError) as err:
            load(str(f))
        msg = str(err.value)
        key = ".".join(path + (setting.key,))
        assert key in msg and f"(allowed: {setting.range_text(setting.scale)})" in msg, msg


def test_a_declared_default_is_what_the_loader_uses(tmp_path):
    """Optional keys left out load with the declared default."""
    doc = yaml.safe_load((config_dir() / "vehicles" / "x500.yaml").read_text())
    doc.pop("drag_nu_kgpm", None)
    f = Path(tmp_path) / "x500.yaml"
    f.write_text(yaml.safe_dump(doc))
    assert load_vehicle(str(f)).params.drag_nu_kgpm == vd.QUADROTOR["drag_nu_kgpm"].default
