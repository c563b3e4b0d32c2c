"""Every node parameter descriptor is made from its declaration (issue 12, deliverable 4).

Builds the simulator, the five autopilot nodes, the quadrotor controller and the analysis node in
this process (no spinning, a private ROS domain from conftest) and compares each declared
parameter's descriptor (type, range, read-only, doc) with :mod:`flight_sim.simulator_declarations`
(including ``realtime_priority``), :mod:`flight_control.settings`, the gains declarations, the
quad_controller's own and :mod:`flight_sim.recorder_declarations`.
"""

import importlib
import os

import pytest

from flight_control import autopilot, quadrotor
from flight_control.quadrotor.gains_file import QUAD_CONTROLLER
from flight_control.settings import CONTROLLER
from flight_sim import recorder_declarations, simulator_declarations
from flight_sim.simulator_declarations import REALTIME_PRIORITY


@pytest.fixture(scope="module")
def ros_context():
    rclpy = pytest.importorskip("rclpy")
    from conftest import next_domain_id

    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=next_domain_id())
    yield ctx
    rclpy.shutdown(context=ctx)


def _node_cases():
    sim = [
        ("simulator", s)
        for s in (
            *simulator_declarations.SIMULATOR,
            *simulator_declarations.INITIAL,
            REALTIME_PRIORITY,
        )
    ]
    ctl = []
    for node, sections in (
        ("pitch_hold", ("pitch_hold",)),
        ("roll_autopilot", ("roll",)),
        ("yaw_damper", ("yaw_damper",)),
        ("heading_hold", ("heading_hold", "roll")),
        ("altitude_hold", ("altitude_hold", "pitch_hold")),
    ):
        ctl += [(node, s) for s in (*CONTROLLER, REALTIME_PRIORITY)]
        ctl += [(node, s) for sec in sections for s in autopilot.GAIN_GROUPS[sec]]
    ctl += [
        ("quad_controller", s)
        for s in (*CONTROLLER, REALTIME_PRIORITY, *QUAD_CONTROLLER, *quadrotor.TUNING)
    ]
    analysis = [("analysis", s) for s in recorder_declarations.ANALYSIS]
    return sim + ctl + analysis


NODE_CASES = _node_cases()
_NODES = {}


def _node(name, ctx):
    if name not in _NODES:
        mod = {
            "simulator": "flight_sim.nodes.simulator_node",
            "quad_controller": "flight_control.nodes.quad_controller_node",
            "analysis": "flight_sim.nodes.analysis_node",
        }
        cls = {
            "simulator": "SimulatorNode",
            "pitch_hold": "PitchHoldNode",
            "roll_autopilot": "RollAutopilotNode",
            "yaw_damper": "YawDamperNode",
            "heading_hold": "HeadingHoldNode",
            "altitude_hold": "AltitudeHoldNode",
            "quad_controller": "QuadControllerNode",
            "analysis": "AnalysisNode",
        }[name]
        from rclpy.parameter import Parameter

        module = importlib.import_module(mod.get(name, f"flight_control.nodes.{name}_node"))
        # the analysis node records nothing here (record:=false: no bag directory is created)
        kwargs = (
            {"parameter_overrides": [Parameter("record", value=False)]}
            if name == "analysis"
            else {}
        )
        _NODES[name] = getattr(module, cls)(context=ctx, **kwargs)
    return _NODES[name]


@pytest.mark.parametrize("node,setting", NODE_CASES, ids=[f"{n}:{s.param}" for n, s in NODE_CASES])
def test_node_parameter_descriptor_is_the_declaration(ros_context, node, setting):
    from rcl_interfaces.msg import ParameterType

    n = _node(node, ros_context)
    assert n.has_parameter(setting.param), f"{node} does not declare {setting.param}"
    d = n.describe_parameter(setting.param)
    types = {
        "float": ParameterType.PARAMETER_DOUBLE,
        "int": ParameterType.PARAMETER_INTEGER,
        "bool": ParameterType.PARAMETER_BOOL,
        "str": ParameterType.PARAMETER_STRING,
        "float_array": ParameterType.PARAMETER_DOUBLE_ARRAY,
        "str_array": ParameterType.PARAMETER_STRING_ARRAY,
    }
    assert d.type == types[setting.kind]
    rng = setting.param_range()
    got = d.floating_point_range or d.integer_range
    if rng is None:
        assert not got, (
            f"{setting.param}: descriptor range {got} but the declaration has none in ROS form"
        )
    else:
        assert len(got) == 1 and (got[0].from_value, got[0].to_value) == pytest.approx(
            rng, rel=1e-12
        ), setting.param
    assert d.read_only == setting.read_only
    assert setting.doc in d.description


def teardown_module():
    for n in _NODES.values():
        n.destroy_node()
