"""Multi-process tests of the scenario launcher ``fly`` (topic level, HIL style).

Every test runs ``fly`` as a subprocess on its own ROS_DOMAIN_ID with localhost discovery (``ros_env``),
with an explicit wall-clock timeout, and checks its exit status; the nodes ``fly`` starts are separate
processes that only talk through topics.

Run as a script (``python test/test_fly.py fixed_wing``), this file is also the *user's controller* of
the tests: a node outside the package that subscribes to ``odom`` and the setpoint topics and publishes
``actuator_cmd`` — the same :class:`flight_control.autopilot.FixedWingAutopilot` loops the package's
controller nodes wrap, so the acceptance criteria of issues 5/6 apply to it unchanged.

Acceptance values (issue 5 / issue 6 text; the nonlinear offline tests in test_autopilot_nonlinear.py
meet the same ones): 30° bank step settles within 10 s (band ±5 % of the step), overshoot < 10 %,
|β| < 2° with the yaw damper.
"""
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
VENV_BIN = Path(sys.executable).parent
FLY = str(VENV_BIN / "fly")
SCENARIOS = sorted((REPO / "config" / "scenarios").glob("*.yaml"))
THIS = str(Path(__file__).resolve())


def _fly(args, env, timeout_s=180.0):
    """Run fly to completion; returns CompletedProcess (text)."""
    return subprocess.run([FLY, *args], env=env, capture_output=True, text=True, timeout=timeout_s)


def _write(tmp_path, name, doc):
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def _user_bank_scenario(duration_s=16.0, overshoot_pct_max=10.0):
    """b747_cruise, one user's controller process flying all four channels, 30° bank step at 1 s."""
    return {
        "name": "user_bank", "vehicle": "b747_cruise", "mode": "lockstep", "duration_s": duration_s,
        "lockstep_timeout_s": 20.0,
        "controllers": [{"name": "user_autopilot", "command": [sys.executable, THIS, "fixed_wing"]}],
        "setpoints": [
            {"name": "bank", "topic": "/setpoint/roll", "type": "float64", "offset_from": "phi_rad",
             "schedule": [{"kind": "hold", "duration_s": 1.0}, {"kind": "step", "value_deg": 30.0}]},
            {"name": "pitch", "topic": "/setpoint/pitch", "type": "float64", "offset_from": "theta_rad",
             "schedule": [{"kind": "hold"}]},
        ],
        "criteria": [
            {"name": "bank_30", "kind": "step", "signal": "phi_rad", "setpoint": "bank", "at_s": 1.0,
             "until_s": 15.0, "band_pct": 5.0, "overshoot_pct_max": overshoot_pct_max, "settling_time_s_max": 10.0},
            {"name": "sideslip", "kind": "max_abs", "signal": "beta_rad", "max_abs_deg": 2.0},
        ],
    }


# ------------------------------------------------------------------------------------------ tests
def test_bad_scenario_exits_2_naming_file_and_key(ros_env, tmp_path):
    doc = _user_bank_scenario()
    doc["criteria"][0]["overshoot_pct_max"] = -1.0
    path = _write(tmp_path, "bad", doc)
    r = _fly([str(path)], ros_env, 30.0)
    assert r.returncode == 2
    assert str(path) in r.stderr and "criteria[0].overshoot_pct_max" in r.stderr and "allowed" in r.stderr


def test_failing_criterion_exits_1(ros_env, tmp_path):
    """Simulator alone (no controller): the trimmed 747 stays at 12192 m (40,000 ft), so a criterion
    'altitude within 1 m of 0' must fail, and only that one."""
    doc = {"name": "must_fail", "vehicle": "b747_cruise", "duration_s": 0.5,
           "criteria": [{"name": "impossible_altitude", "kind": "max_abs", "signal": "altitude_m", "max_abs": 1.0},
                        {"name": "level", "kind": "max_abs", "signal": "phi_rad", "max_abs_deg": 1.0}]}
    r = _fly([str(_write(tmp_path, "must_fail", doc))], ros_env, 90.0)
    assert r.returncode == 1, r.stdout + r.stderr
    rows = {ln.split()[0]: ln.split()[-1] for ln in r.stdout.splitlines() if ln.startswith(("impossible", "level"))}
    assert rows == {"impossible_altitude": "FAIL", "level": "PASS"}


def test_node_that_dies_gives_exit_3(ros_env, tmp_path):
    doc = {"name": "dies", "vehicle": "b747_cruise", "duration_s": 5.0,
           "controllers": [{"name": "crasher", "command": [sys.executable, "-c", "import sys; sys.exit(4)"]}]}
    r = _fly([str(_write(tmp_path, "dies", doc))], ros_env, 90.0)
    assert r.returncode == 3, r.stdout + r.stderr
    assert "crasher died (exit 4)" in r.stderr


def test_user_controller_flies_the_bank_turn_and_lockstep_is_deterministic(ros_env, tmp_path):
    """The user's controller (this file run as a node) replaces the package's controllers with no other
    change; two lockstep runs give bit-identical state sequences."""
    path = _write(tmp_path, "user_bank", _user_bank_scenario())
    recs = []
    for k in range(2):
        npz = tmp_path / f"run{k}.npz"
        r = _fly([str(path), "--record", str(npz)], ros_env, 240.0)
        assert r.returncode == 0, r.stdout + r.stderr
        recs.append(np.load(npz))
    a, b = recs
    assert a["t_s"].size == b["t_s"].size == 1601           # 0..16 s at 100 Hz, no frame lost
    assert a["t_s"][0] == 0.0
    np.testing.assert_array_equal(a["x"], b["x"])
    phi = np.degrees(a["data"][:, 0])
    assert 28.5 < phi[-1] < 31.5                            # inside the ±5 % band at the end


def test_sigint_to_fly_stops_every_node_and_leaves_no_orphan(ros_env, tmp_path):
    doc = _user_bank_scenario(duration_s=600.0)
    path = _write(tmp_path, "long", doc)
    proc = subprocess.Popen([FLY, str(path)], env=ros_env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        children = _wait_for_children(proc.pid, 2, 60.0)
        _wait_for_progress(children, 60.0)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60.0)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == 130, out + err
    assert "SIGINT received" in err
    alive = [pid for pid in children if _alive(pid)]
    assert alive == [], f"orphans left: {alive}"


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.stem for p in SCENARIOS])
def test_every_scenario_meets_its_acceptance_criteria(ros_env, path):
    doc = yaml.safe_load(path.read_text())
    missing = [c.get("executable") for c in doc.get("controllers", [])
               if c.get("executable") and not (VENV_BIN / c["executable"]).exists()]
    module_missing = [m for m in missing if not _module_exists(m)]
    if module_missing:
        pytest.skip(f"controller node(s) {', '.join(module_missing)} not implemented yet (issue 6, engineer F)")
    duration = SHORT_DURATION.get(path.stem)
    args = [str(path)] + (["--duration", str(duration)] if duration else [])
    r = _fly(args, ros_env, 300.0)
    print(r.stdout)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "PASS" in r.stdout and "FAIL" not in r.stdout.replace("FAIL (", "")


#: Scenarios flown shorter in the suite (criteria whose window ends later are reported SKIP by fly).
SHORT_DURATION = {}


# ------------------------------------------------------------------------------------------ helpers
def _module_exists(executable):
    import importlib.util
    mods = {"pitch_hold": "flight_control.nodes.pitch_hold_node", "roll_autopilot": "flight_control.nodes.roll_autopilot_node",
            "yaw_damper": "flight_control.nodes.yaw_damper_node", "altitude_hold": "flight_control.nodes.altitude_hold_node",
            "heading_hold": "flight_control.nodes.heading_hold_node",
            "quad_controller": "flight_control.nodes.quad_controller_node"}
    name = mods.get(executable)
    return name is not None and importlib.util.find_spec(name) is not None


def _children_of(pid):
    out = []
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
            except (OSError, IndexError):
                continue
            if int(fields[1]) == pid:
                out.append(int(d.name))
    return out


def _alive(pid):
    try:
        state = (Path("/proc") / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state != "Z"


def _wait_for_children(pid, n, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        kids = _children_of(pid)
        if len(kids) >= n:
            return kids
        time.sleep(0.05)
    raise AssertionError(f"fly did not start {n} children within {timeout_s} s")


def _wait_for_progress(children, timeout_s):
    """Wait until the simulator child has used CPU time (it is up and stepping)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        ticks = 0
        for pid in children:
            try:
                f = (Path("/proc") / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()
                ticks = max(ticks, int(f[11]) + int(f[12]))
            except (OSError, IndexError):
                pass
        if ticks > 300:          # 3 s of CPU at 100 Hz ticks: imports done, spinning
            return
        time.sleep(0.1)
    raise AssertionError("the nodes did not start working")


# ------------------------------------------------------------------------------------------ user controller
def _user_controller(kind):
    """A controller outside the package (see the module docstring): subscribes to ``odom``,
    ``/setpoint/roll`` and ``/setpoint/pitch`` (std_msgs/Float64 [rad]) and ``actuators`` (for the trim),
    answers every state on ``actuator_cmd`` with the four fixed-wing channels, stamped with the state's
    stamp and ``frame_id`` = its node name."""
    import rclpy
    from nav_msgs.msg import Odometry
    from rclpy.executors import ExternalShutdownException
    from rclpy.qos import QoSProfile, ReliabilityPolicy
    from sensor_msgs.msg import JointState
    from std_msgs.msg import Float64

    from flight_control.autopilot import (AircraftMeasurement, AutopilotReference, ControlCommand,
                                          FixedWingAutopilot, load_gains)
    from flight_sim import frames
    from flight_sim.nodes import ros_convert as rc

    if kind != "fixed_wing":
        raise SystemExit(f"unknown controller kind {kind!r}")
    rclpy.init()
    node = rclpy.create_node("user_autopilot")
    gains = load_gains("b747_autopilot")
    qos = QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE)
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=rclpy.qos.DurabilityPolicy.TRANSIENT_LOCAL)
    st = {"trim": None, "ap": None, "phi": None, "theta": None, "last": -1}
    pub = node.create_publisher(JointState, "actuator_cmd", qos)
    cmd = JointState()
    cmd.header.frame_id = node.get_name()
    cmd.name = ["elevator", "aileron", "rudder", "throttle"]

    def on_act(msg):
        if st["trim"] is None:
            d = dict(zip(msg.name, msg.position))
            st["trim"] = ControlCommand(d["elevator"], d["aileron"], d["rudder"], d["throttle"])

    def on_odom(msg):
        t_ns = rc.stamp_to_ns(msg.header.stamp)
        if st["trim"] is None or t_ns <= st["last"]:
            return          # frame already answered (the simulator re-offers frame 0 while waiting)
        st["last"] = t_ns
        x = rc.odometry_to_state(msg)
        phi, theta, psi = frames.euler_from_quat(x[3:7])
        v_ned = frames.dcm_ned_from_frd(x[3:7]) @ x[7:10]
        va = float(np.linalg.norm(x[7:10]))
        m = AircraftMeasurement(theta_rad=theta, phi_rad=phi, psi_rad=psi, p_radps=x[10], q_radps=x[11],
                                r_radps=x[12], altitude_m=-x[2], hdot_mps=-v_ned[2], airspeed_mps=va,
                                beta_rad=math.asin(x[8] / va))
        if st["ap"] is None:
            st["ap"] = FixedWingAutopilot(gains, st["trim"], yaw_damper=True)
        ref = AutopilotReference(theta_rad=theta if st["theta"] is None else st["theta"],
                                 phi_rad=phi if st["phi"] is None else st["phi"])
        u = st["ap"].update(m, ref).to_array()
        rc.set_stamp(cmd.header.stamp, t_ns)
        cmd.position = [float(v) for v in u]
        pub.publish(cmd)

    # setpoints first: when a setpoint and a state are ready in one wake-up, the executor serves the
    # entities in creation order, so the setpoint for t_k is applied before the state t_k is answered
    node.create_subscription(Float64, "/setpoint/roll", lambda m: st.__setitem__("phi", m.data), latched)
    node.create_subscription(Float64, "/setpoint/pitch", lambda m: st.__setitem__("theta", m.data), latched)
    node.create_subscription(JointState, "actuators", on_act, qos)
    node.create_subscription(Odometry, "odom", on_odom, qos)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(_user_controller(sys.argv[1] if len(sys.argv) > 1 else "fixed_wing"))
