"""The recorder's pure parts (no node, no DDS): gap counting, stamps before the first clock, the
type chosen on a clash, the ``trim = current`` summary, live-parameter validation.

References are hand derivations stated in each test.
"""

import math
import struct

import pytest
from rclpy.parameter import Parameter

from flight_sim.bag.gaps import UNSUPPORTED, GapCounter
from flight_sim.bag.simclock import SimClockStamper, header_stamp_ns, starts_with_header
from flight_sim.nodes.analysis_params import on_set_parameters
from flight_sim.nodes.linearize_service import describe_current_point
from flight_sim.nodes.recorder_types import choose_type

S = 1_000_000_000


def joint_state_cdr(sec, nanosec):
    """A sensor_msgs/JointState in CDR whose header stamp is (sec, nanosec): encapsulation, stamp,
    empty frame_id, four empty sequences."""
    frame = struct.pack("<I", 1) + b"\0"
    body = struct.pack("<iI", sec, nanosec) + frame
    body += b"\0" * (-len(body) % 4) + struct.pack("<IIII", 0, 0, 0, 0)
    return b"\x00\x01\x00\x00" + body


def test_gaps_one_publisher_exact():
    g = GapCounter()
    for seq in (5, 6, 7, 10, 11, 15):  # the first seen is 5: 1-4 predate the recorder
        g.observe("/odom", seq, publishers=1)
    assert g.summary()["/odom"].gaps == 2 and g.summary()["/odom"].lost == 2 + 3


def test_gaps_two_publishers_at_equal_rates():
    """Four controllers answer each frame on /actuator_cmd with equal sequence numbers: no hole is
    invented; one dropped sample of one of them is one hole of one sample."""
    g = GapCounter()
    for seq in range(1, 50):
        for _pub in range(4):
            if not (seq == 30 and _pub == 2):
                g.observe("/cmd", seq, publishers=4)
    assert {k: (v.gaps, v.lost) for k, v in g.summary().items()} == {"/cmd": (1, 1)}


def test_gaps_ignore_unsupported_numbers_and_new_publishers():
    g = GapCounter()
    for seq in (None, 0, UNSUPPORTED):
        assert g.observe("/x", seq, 1) == 0
    g.observe("/x", 100, publishers=2)
    g.observe("/x", 1, publishers=2)  # a second publisher starts: not a hole
    g.observe("/x", 101, publishers=2)
    g.observe("/x", 2, publishers=2)
    assert g.summary() == {}


def test_header_stamp_read_from_cdr():
    assert starts_with_header("sensor_msgs/msg/JointState")
    assert not starts_with_header("std_msgs/msg/String")
    assert not starts_with_header("no_such/msg/Type")
    assert header_stamp_ns("sensor_msgs/msg/JointState", joint_state_cdr(12, 340)) == 12 * S + 340
    assert header_stamp_ns("std_msgs/msg/String", joint_state_cdr(12, 340)) is None
    assert header_stamp_ns("sensor_msgs/msg/JointState", b"\x00\x00\x00\x00" + bytes(20)) is None


def test_stamps_before_the_first_clock():
    """Sent before the first clock sample (src 1..4 < 10): a plausible header stamp is kept, one
    after the first clock value or no header takes the first clock value; after it, the clock in
    effect as before."""
    st = SimClockStamper()
    held = [
        st.on_message(1, 0, "a", b"a", header_ns=12 * S),
        st.on_message(2, 0, "b", b"b", header_ns=None),
        st.on_message(3, 0, "c", b"c", header_ns=99 * S),  # later than the clock: not plausible
    ]
    assert held == [[], [], []] and st.before_first_clock(3)
    out = st.on_clock(10, 15 * S)
    assert out == [("a", b"a", 12 * S), ("b", b"b", 15 * S), ("c", b"c", 15 * S)]
    assert not st.before_first_clock(11)
    st.on_message(11, 0, "d", b"d", header_ns=1 * S)
    assert st.on_clock(20, 15 * S + 10_000_000) == [("d", b"d", 15 * S)]


def test_stamp_where_clock_samples_were_lost_is_the_header_stamp():
    """Clock samples of frames 1-6 lost (a depth-1 clock writer overwritten in a burst of
    frames): frame k's data, stamped k, keep their stamp, not frame 0's clock; an answer stamped
    with an older frame keeps the clock in effect when it was sent; unstamped data get the clock
    before them."""
    frame = 10_000_000
    st = SimClockStamper()
    st.on_clock(100, 0)
    for k in range(1, 7):
        assert st.on_message(100 + 10 * k + 1, 0, "/aero/state", b"s", header_ns=k * frame) == []
    st.on_message(165, 0, "/actuator_cmd", b"c", header_ns=0)
    st.on_message(166, 0, "/setpoint/roll", b"p", header_ns=None)
    out = st.on_clock(170, 7 * frame)
    assert [o[2] for o in out] == [k * frame for k in range(1, 7)] + [0, 0]
    # no loss: the clock in effect, whatever the header says
    assert st.on_message(171, 0, "/aero/state", b"s", header_ns=7 * frame) == []
    assert st.on_clock(180, 8 * frame) == [("/aero/state", b"s", 7 * frame)]


def test_type_chosen_on_a_clash():
    string, clock = "std_msgs/msg/String", "rosgraph_msgs/msg/Clock"
    assert choose_type("/clock", {string: 3, clock: 1}) == clock
    js = "sensor_msgs/msg/JointState"
    assert choose_type("/actuator_cmd", {string: 1, js: 2}) == js
    # a tie keeps what is recorded, else the first name
    assert choose_type("/x", {string: 1, js: 1}, current=string) == string
    assert choose_type("/x", {string: 1, js: 1}) == js


def test_current_point_summary_matches_the_state():
    """φ 0.53 rad, θ 0.05 rad, body velocity (230, 0, 10) m/s.  By hand: α = atan2(10, 230) =
    0.04345 rad, V = √(230² + 10²) = 230.217 m/s, v_d = −230 sin θ + 10 cos φ cos θ = −2.8779 m/s,
    γ = asin(2.8779 / 230.217) = 0.012501 rad; the summary said φ ≈ 0 before."""
    doc = {
        "trim": {
            "state": {
                "phi_rad": 0.53,
                "theta_rad": 0.05,
                "u_mps": 230.0,
                "v_mps": 0.0,
                "w_mps": 10.0,
            },
            "phi_rad": 0.0,
            "theta_rad": 0.04,
            "alpha_rad": 0.04,
            "beta_rad": 0.0,
            "gamma_rad": 0.0,
            "airspeed_mps": 230.0,
        }
    }
    t = describe_current_point(doc)["trim"]
    assert t["phi_rad"] == 0.53 and t["theta_rad"] == 0.05
    assert t["alpha_rad"] == pytest.approx(0.043451, abs=1e-6)
    assert t["airspeed_mps"] == pytest.approx(230.2173, abs=1e-4)
    assert t["gamma_rad"] == pytest.approx(0.012501, abs=1e-6)
    assert t["beta_rad"] == 0.0
    assert t["level_trim"]["phi_rad"] == 0.0
    assert math.isclose(t["gamma_rad"], t["theta_rad"] - t["alpha_rad"], abs_tol=0.006)


@pytest.mark.parametrize(
    ("name", "value", "word"),
    [
        ("use_sim_time", True, "start"),
        ("form", "bogus", "etkin-lon"),
        ("trim", "speed=fast", "number"),
        ("trim", "warp=9", "key=value"),
        ("vehicle", "/etc/evil.yaml", "not found"),
        ("vehicle", "no_such_vehicle", "known"),
        ("vehicle", 3, "string"),
    ],
)
def test_live_parameter_refused_with_reason(name, value, word):
    res = on_set_parameters([Parameter(name, value=value)])
    assert not res.successful and word in res.reason, res.reason


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("form", "etkin-lat"),
        ("trim", "current"),
        ("trim", "speed=230,altitude=12000,bank_deg=20"),
        ("vehicle", "b747_cruise"),
        ("vehicle", ""),
    ],
)
def test_live_parameter_accepted(name, value):
    assert on_set_parameters([Parameter(name, value=value)]).successful


def test_trim_current_answer_summary_agrees_with_its_state():
    """The whole ``~/linearize`` answer path (the worker's function, fed the Odometry CDR bytes the
    recorder keeps): about the 747 trim rolled to φ = 0.53 rad, the summary's φ is the state's
    (before: φ ≈ 0 from the level trim beside 0.53 rad in the state)."""
    import json

    import numpy as np
    from nav_msgs.msg import Odometry
    from rclpy.serialization import serialize_message

    from flight_control.analysis import linear_report as L
    from flight_ros import ros_convert
    from flight_sim import rigid_body
    from flight_sim.nodes.linearize_service import linearize_answer

    trim = L.linearize_request("b747_cruise", "nominal")
    xe = np.array([trim["trim"]["state"][n] for n in trim["state_names"]])
    xe[trim["state_names"].index("phi_rad")] = 0.53
    odom = Odometry()
    ros_convert.state_to_odometry(rigid_body.state_from_euler_state(xe), 0, odom)
    answer = linearize_answer(
        "b747_cruise", "current", "full", serialize_message(odom), trim["trim"]["input"]
    )
    assert answer.ok, answer.text
    t = json.loads(answer.text)["trim"]
    assert t["state"]["phi_rad"] == pytest.approx(0.53, abs=1e-9)
    assert t["phi_rad"] == pytest.approx(0.53, abs=1e-9)
    assert t["theta_rad"] == pytest.approx(t["state"]["theta_rad"], abs=1e-12)
    assert abs(t["level_trim"]["phi_rad"]) < 1e-6


def test_linearize_about_the_current_state_says_when_it_is_no_equilibrium_or_outside_the_data():
    """Issue 18 item 11: a halted, far-off-trim state was linearized with no note.  The level trim
    itself gets none (its accelerations are the trim residual, far below the limits); the same
    state pitched up 60 deg at 0.5 rad/s with alpha 46 deg at the trim airspeed (outside the
    747 data's alpha range) gets the 'not an equilibrium' note with its accelerations, and the
    plant's own validity reasons when it leaves the data."""
    import numpy as np

    from flight_control.analysis import linear_report as L
    from flight_sim import rigid_body

    trim = L.linearize_request("b747_cruise", "nominal")
    names = trim["state_names"]
    xe = np.array([trim["trim"]["state"][n] for n in names])
    quiet = L.linearize_request(
        "b747_cruise",
        "current",
        current_state=rigid_body.state_from_euler_state(xe),
        current_controls=trim["trim"]["input"],
    )
    assert quiet["trim"]["validity_notes"] == []
    off = xe.copy()
    off[names.index("theta_rad")] = 1.05
    off[names.index("q_radps")] = 0.5
    speed = float(np.hypot(xe[names.index("u_mps")], xe[names.index("w_mps")]))
    off[names.index("u_mps")] = speed * np.cos(0.8)  # alpha 46 deg at the trim airspeed
    off[names.index("w_mps")] = speed * np.sin(0.8)
    doc = L.linearize_request(
        "b747_cruise",
        "current",
        current_state=rigid_body.state_from_euler_state(off),
        current_controls=trim["trim"]["input"],
    )
    notes = doc["trim"]["validity_notes"]
    assert any(n.startswith("not an equilibrium: |d(u,v,w)/dt| = ") for n in notes), notes
    assert any(n.startswith("outside the model's data: ") for n in notes), notes
