"""The analysis node's linear models: the ``~/linearize`` document, the service, the latched topic
and the copy in the bag.

References
----------
* Boeing 747 at 40,000 ft, Mach 0.8 (Etkin & Reid, *Dynamics of Flight*, 3rd ed., §6.4 and §6.8;
  seed 001 "Boeing 747 ... modes"): short period λ = −0.3719 ± 0.8875j, phugoid
  λ = −0.0033 ± 0.0672j, dutch roll λ = −0.0330 ± 0.9465j, roll subsidence λ = −0.5625, spiral
  λ = −0.0073 [1/s].  Tolerance 2 % on ω_n and 3 % on ζ: our model is the full nonlinear one
  linearized numerically (the seed's matrices are the stability-axis linear model).
* ``flight-analyze linearize --json`` (engineer B's CLI): the service must answer the same A, B, C,
  D.
"""

import io
import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from flight_control.analysis import linear_report as L
from flight_sim.bag.reader import BagReader
from test_bag_logger import start_logger, stop

ETKIN_747 = {  # name: (omega_n [rad/s], zeta [-]) from the eigenvalues quoted above
    "short period": (abs(complex(-0.3719, 0.8875)), 0.3719 / abs(complex(-0.3719, 0.8875))),
    "phugoid": (abs(complex(-0.0033, 0.0672)), 0.0033 / abs(complex(-0.0033, 0.0672))),
    "dutch roll": (abs(complex(-0.0330, 0.9465)), 0.0330 / abs(complex(-0.0330, 0.9465))),
    "roll subsidence": (0.5625, 1.0),
    "spiral": (0.0073, 1.0),
}


@pytest.fixture(scope="module")
def doc_747():
    return L.linearize_request("b747_cruise", "nominal")


def test_747_document_modes_match_etkin(doc_747):
    modes = {m["name"]: m for m in doc_747["modes"]}
    for name, (wn, zeta) in ETKIN_747.items():
        assert modes[name]["natural_frequency_radps"] == pytest.approx(wn, rel=0.02), name
        assert modes[name]["damping"] == pytest.approx(zeta, rel=0.03), name
    sp = modes["short period"]
    assert sp["period_s"] == pytest.approx(2 * np.pi / 0.8875, rel=0.02)
    assert sp["time_to_half_s"] == pytest.approx(np.log(2) / 0.3719, rel=0.03)
    assert set(sp["dominant_states"]) & {"w_mps", "q_radps", "theta_rad"}
    a, b, c, d = L.matrices(doc_747)
    assert (
        a.shape == (12, 12)
        and b.shape == (12, 4)
        and c.shape == (len(doc_747["output_names"]), 12)
    )
    assert doc_747["state_names"][:6] == [
        "x_n_m",
        "y_e_m",
        "z_d_m",
        "phi_rad",
        "theta_rad",
        "psi_rad",
    ]
    assert doc_747["input_names"] == ["elevator", "aileron", "rudder", "throttle"]
    lam = sorted(np.linalg.eigvals(a), key=lambda z: (z.real, z.imag))
    assert np.allclose([complex(e["re"], e["im"]) for e in doc_747["eigenvalues"]], lam)
    assert doc_747["trim"]["state"]["u_mps"] == pytest.approx(
        235.9, rel=1e-6
    )  # 774 ft/s, the file's nominal
    json.loads(L.to_json(doc_747))


def test_same_matrices_as_flight_analyze_linearize(doc_747):
    from flight_apps import analyze as cli

    out = io.StringIO()
    assert cli.main(["linearize", "--vehicle", "b747_cruise", "--json"], out=out) == 0
    ref = json.loads(out.getvalue())
    assert [s["name"] for s in ref["states"]] == doc_747["state_names"]
    assert [s["name"] for s in ref["outputs"]] == doc_747["output_names"]
    for k in "ABCD":
        np.testing.assert_allclose(
            np.asarray(doc_747[k]), np.asarray(ref[k]), rtol=1e-12, atol=1e-12, err_msg=k
        )


def test_bad_requests_give_reasons():
    with pytest.raises(L.LinearizeRequestError, match="no vehicle"):
        L.linearize_request("", "")
    with pytest.raises(L.LinearizeRequestError, match="known: .*b747_cruise"):
        L.linearize_request("no_such_plane", "")
    with pytest.raises(L.LinearizeRequestError, match="trim failed: .*saturates"):
        L.linearize_request("b747_cruise", "speed=30")
    with pytest.raises(L.LinearizeRequestError, match="not key=value"):
        L.linearize_request("b747_cruise", "fast please")
    with pytest.raises(L.LinearizeRequestError, match="no state received"):
        L.linearize_request("b747_cruise", "current", current_state=L.NO_STATE)
    with pytest.raises(L.LinearizeRequestError, match="form"):
        L.linearize_request("b747_cruise", "", form="sideways")


def test_current_state_linearization_equals_trim_at_trim(doc_747):
    """About the trim state with the trim controls, 'current' must give the trim model back."""
    from flight_sim import rigid_body

    x13 = rigid_body.state_from_euler_state(
        np.array([doc_747["trim"]["state"][n] for n in doc_747["state_names"]])
    )
    doc = L.linearize_request(
        "b747_cruise", "current", current_state=x13, current_controls=doc_747["trim"]["input"]
    )
    assert doc["trim"]["inputs_from_trim"] == []
    np.testing.assert_allclose(doc["A"], doc_747["A"], rtol=1e-6, atol=1e-8)


CLIENT = textwrap.dedent("""
    import json, sys, time, rclpy
    from std_srvs.srv import Trigger
    from std_msgs.msg import String
    from rclpy.qos import QoSProfile, DurabilityPolicy, ReliabilityPolicy
    rclpy.init()
    n = rclpy.create_node('linearize_client')
    cli = n.create_client(Trigger, '/analysis/linearize')
    if not cli.wait_for_service(timeout_sec=30):
        print(json.dumps({'error': 'no service'})); sys.exit(1)
    fut = cli.call_async(Trigger.Request())
    rclpy.spin_until_future_complete(n, fut, timeout_sec=60)
    res = fut.result()
    out = {'success': res.success, 'message': res.message}
    if res.success:   # a late subscriber still gets the document: transient local
        got = []
        n.create_subscription(String, '/analysis/linear_model', lambda m: got.append(m.data),
                              QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL,
                                         reliability=ReliabilityPolicy.RELIABLE))
        t0 = time.monotonic()
        while not got and time.monotonic() - t0 < 20:
            rclpy.spin_once(n, timeout_sec=0.1)
        out['latched'] = got[0] if got else None
    print(json.dumps(out), flush=True)
    rclpy.shutdown()
""")


def call_linearize(env):
    p = subprocess.run(
        [sys.executable, "-c", CLIENT], env=env, capture_output=True, text=True, timeout=120
    )
    assert p.returncode == 0, p.stderr + p.stdout
    return json.loads(p.stdout.strip().splitlines()[-1])


def test_linearize_service_topic_and_bag(ros_env, tmp_path, doc_747):
    bag = tmp_path / "lin"
    node = start_logger(ros_env, bag, "vehicle:=b747_cruise", "trim:=nominal")
    try:
        res = call_linearize(ros_env)
    finally:
        rc, out = stop(node)
    assert rc == 0, out
    assert res["success"], res["message"]
    doc = json.loads(res["message"])
    assert res["latched"] == res["message"]
    for k in "ABCD":
        np.testing.assert_allclose(doc[k], doc_747[k], rtol=1e-12, atol=1e-12)
    recorded = list(BagReader(bag).messages(["/analysis/linear_model"]))
    assert len(recorded) == 1
    # std_msgs/String CDR: 4-byte encapsulation, uint32 length (incl. NUL), text, NUL
    text = recorded[0].data[8 : 8 + int.from_bytes(recorded[0].data[4:8], "little") - 1].decode()
    assert text == res["message"]


def test_linearize_service_refuses_without_vehicle(ros_env, tmp_path):
    node = start_logger(ros_env, tmp_path / "novehicle", "record:=false")
    try:
        res = call_linearize(ros_env)
    finally:
        rc, out = stop(node)
    assert rc == 0, out
    assert res["success"] is False and "no vehicle" in res["message"]
