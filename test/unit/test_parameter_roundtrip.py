"""Parameters as the ROS tools write and read them (issue 17, item 8; no DDS).

* ``ros2 param dump`` writes ``yaml.dump`` of the values (ros2param ``verb/dump.py``), ``ros2 param
  load`` reads the file with rclpy's ``parameter_dict_from_yaml_file``, which types each value by
  ``yaml.safe_load(str(value))``: a dumped ``.inf`` comes back as the *string* 'inf' and the load
  was refused.  Every declared controller parameter must come back with its declared type.
* ``ros2 param set /roll_autopilot roll.k_phi 2`` sends an integer (ros2param types '2' by YAML);
  :func:`flight_ros.parameters.accept_integers_for_doubles` makes it the double 2.0.
* Gains of the wrong sign (a positive roll k_p: positive feedback) are refused by the declaration,
  and a quadrotor design whose hover closed loop is unstable is refused by the designer.
"""

import math
from dataclasses import replace

import pytest
import yaml
from rcl_interfaces.msg import ParameterType
from rclpy.parameter import Parameter, parameter_dict_from_yaml_file

from flight_control import autopilot
from flight_control import quadrotor as qc
from flight_control.quadrotor.design import LoopSpec, design
from flight_control.settings import CONTROLLER
from flight_ros import parameters
from flight_sim import simulator_declarations
from flight_sim.settings import SettingError
from flight_sim.vehicle import load_vehicle

GROUPS = [CONTROLLER, *autopilot.GAIN_GROUPS.values(), qc.TUNING]


def _declared():
    """(name, default value, descriptor) of every controller parameter with a default."""
    out = []
    for group in GROUPS:
        for s in group:
            if s.param and s.param_default() is not None:
                out.append((s.param, s.param_default(), parameters.descriptor_from_setting(s)))
    return out


def test_dump_then_load_gives_every_parameter_its_declared_type(tmp_path):
    """A dump as ros2param writes it, read back as ``ros2 param load`` reads it."""
    declared = _declared()
    values = {name: value for name, value, _ in declared}
    f = tmp_path / "dump.yaml"
    f.write_text(yaml.dump({"/roll_autopilot": {"ros__parameters": values}}))
    loaded = parameter_dict_from_yaml_file(str(f))
    for name, value, desc in declared:
        msg = loaded[name].value
        assert msg.type == desc.type, (name, value, msg)
    rate = autopilot.ROLL["aileron_rate_radps"]
    assert rate.param_default() == 0.0  # 0 = no rate limit (inf could not be loaded back)


def test_zero_rate_limit_means_none_and_is_inside_the_ros_range():
    g = autopilot.RollGains()
    loop = autopilot.RollRateLoop(g, 0.01)
    assert math.isinf(loop.pid.gains.rate_limit_per_s)
    limited = autopilot.RollRateLoop(replace(g, aileron_rate_radps=math.radians(40.0)), 0.01)
    assert limited.pid.gains.rate_limit_per_s == pytest.approx(math.radians(40.0))
    d = parameters.descriptor_from_setting(autopilot.ROLL["aileron_rate_radps"])
    assert d.floating_point_range[0].from_value == 0.0  # a range rclpy can check
    with pytest.raises(ValueError, match="aileron_rate_radps"):
        autopilot.RollGains(aileron_rate_radps=math.inf)


def test_integer_for_a_double_becomes_the_double():
    p = parameters._as_double(
        Parameter("roll.k_phi", Parameter.Type.INTEGER, 2), ParameterType.PARAMETER_DOUBLE
    )
    assert p.type_ == Parameter.Type.DOUBLE and p.value == 2.0 and isinstance(p.value, float)
    arr = parameters._as_double(
        Parameter("w", Parameter.Type.INTEGER_ARRAY, [1, 0, -2]),
        ParameterType.PARAMETER_DOUBLE_ARRAY,
    )
    assert arr.type_ == Parameter.Type.DOUBLE_ARRAY and list(arr.value) == [1.0, 0.0, -2.0]
    # an integer parameter stays an integer, a string stays a string
    same = Parameter("n", Parameter.Type.INTEGER, 3)
    assert parameters._as_double(same, ParameterType.PARAMETER_INTEGER) is same
    s = Parameter("s", Parameter.Type.STRING, "2")
    assert parameters._as_double(s, ParameterType.PARAMETER_DOUBLE) is s


@pytest.mark.parametrize(
    "group,field,value",
    [
        ("roll", "k_p", 1.0),  # L_δa < 0: k_p > 0 is positive feedback on p
        ("roll", "k_phi", -1.5),
        ("pitch_hold", "k", 0.5),  # δe > 0 is nose down: K > 0 pitches away from θ_r
        ("yaw_damper", "k_r", 1.9),  # unstable dutch roll (test_autopilot_linear)
        ("yaw_damper", "k_r", -20.0),  # too much: unstable lateral closed loop (below)
        ("pitch_sas", "k_q", 1.0),
        ("heading_hold", "k_psi", 0.0),
        ("altitude_hold", "k_h_radpm", 0.0),
    ],
)
def test_gains_of_the_wrong_sign_are_refused_naming_gain_and_range(group, field, value):
    setting = autopilot.GAIN_GROUPS[group][field]
    with pytest.raises(SettingError, match=rf"{field}.*allowed: "):
        setting.check(value)


def test_quad_design_with_a_slow_attitude_loop_is_refused():
    """Issue 17: ``tuning.attitude_omega_n_radps 0.5`` on the x500 was accepted and the vehicle
    drifted 18 m into the ground; the hover model's A − BK has the pair 0.24 ± 0.75i there."""
    plant = load_vehicle("x500")
    gf = qc.load_gains("quad_x500")
    spec = replace(gf.pole_placement, attitude=LoopSpec(0.7, 0.5))
    with pytest.raises(ValueError, match="longitudinal closed loop .* not stable"):
        design(plant, "pole_placement", spec)
    design(plant, "pole_placement", gf.pole_placement)  # the shipped one is accepted


def test_read_only_parameters_say_so_in_their_description():
    wind = simulator_declarations.SIMULATOR["wind_ned_mps"]
    d = parameters.descriptor_from_setting(wind)
    assert d.read_only and "read-only" in d.description and "wind_ned_mps" in d.description
    live = parameters.descriptor_from_setting(autopilot.ROLL["k_p"], read_only=False)
    assert "read-only" not in live.description


def test_yaw_damper_gain_range_ends_inside_the_stable_region():
    """The k_r bound is a stability bound of the seed's 747 lateral model (hand scan: a pole
    crosses into the right half plane at k_r ≈ −6.1): −5 is stable, −6.5 and −20 (which the old
    range [−100, 100] accepted) are not."""
    from flight_control import closed_loop as cl
    from flight_control import design as fd
    from flight_control.autopilot import YawDamperGains

    lat = fd.seed001_b747_lat()
    lo = autopilot.YAW_DAMPER["k_r"].min
    assert max(cl.yaw_damper(lat, YawDamperGains(k_r=lo)).poles.real) < 0.0
    for k_r in (-6.5, -20.0):
        g = YawDamperGains()
        object.__setattr__(g, "k_r", k_r)  # refused by the declaration: built unchecked
        assert max(cl.yaw_damper(lat, g).poles.real) > 0.0
