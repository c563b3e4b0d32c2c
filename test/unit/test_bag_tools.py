"""``flight-analyze bag``: info, CSV export, step metrics, plots and identification.

References
----------
* Step metrics: the analytic second-order step response y = 1 − e^{−ζω t}(cos ω_d t + ζ/√(1−ζ²)
  sin ω_d t), ζ = 0.5, ω_n = 2 rad/s: overshoot 100 e^{−πζ/√(1−ζ²)} = 16.303 %, peak time
  π/ω_d = 1.8138 s, final value 1 (textbook results; python-control's ``step_info`` definitions).
  Tolerances: times ± one sample (10 ms), overshoot ± 0.1 %.
* Identification: data from the full nonlinear 747 model (flight_sim.fixed_wing, RK4 at 50 Hz)
  after a ±0.1° elevator doublet from trim, fitted by least squares; compared with the numerical
  Jacobian linearization at the same trim (an independent method).  The fit sees the nonlinear
  terms (q·w in u̇ and the like), which scale with the doublet amplitude: at 0.1° they move the
  small X-row entries by a few percent (18 % at 0.5°), so the tolerances are 0.5 % on A
  (Frobenius), 1 % on the significant B entries (Z_δe, M_δe), 0.5 % on the short-period eigenvalue
  and 2 % / 10 % on the phugoid ω_n / ζ.
"""

import csv
import io
import json
import math

import numpy as np
import pytest

from flight_control.analysis import bag_tools
from flight_sim.bag.schema import QosProfile
from flight_sim.bag.writer import BagWriter

DT = 0.02
DOUBLET_RAD = math.radians(0.1)


def _serialize():
    from rclpy.serialization import serialize_message

    return serialize_message


@pytest.fixture(scope="module")
def flight_bag(tmp_path_factory):
    """120 s of the 747 after an elevator doublet: /odom (Odometry) and /actuators (JointState)."""
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import JointState

    from flight_ros import ros_convert
    from flight_sim import trim
    from flight_sim.vehicle import load_vehicle

    ser = _serialize()
    plant = load_vehicle("b747_cruise")
    point = trim.trim(plant, airspeed_mps=235.9, altitude_m=12192.0)
    x, u0 = np.array(point.state), np.array(point.controls)
    path = tmp_path_factory.mktemp("bags") / "doublet"
    w = BagWriter(path)
    w.add_topic("/odom", "nav_msgs/msg/Odometry", [QosProfile()])
    w.add_topic("/actuators", "sensor_msgs/msg/JointState", [QosProfile()])
    odo, js = Odometry(), JointState()
    js.name = list(plant.INPUT_NAMES)
    for k in range(6000):
        t = k * DT
        u = u0.copy()
        if 2 <= t < 4:
            u[0] += DOUBLET_RAD
        elif 4 <= t < 6:
            u[0] -= DOUBLET_RAD
        t_ns = round(t * 1e9)
        w.write("/odom", ser(ros_convert.state_to_odometry(x, t_ns, odo)), t_ns)
        x = plant.step(t, x, u, DT)
        # as the simulator: the frame at t + DT reports the inputs applied over [t, t + DT]
        js.position = [float(v) for v in u]
        w.write("/actuators", ser(js), round((t + DT) * 1e9) + 1000)
    w.close()
    return path, u0


def run(argv):
    out = io.StringIO()
    rc = bag_tools.main(argv, out=out)
    return rc, out.getvalue()


def test_info_and_dispatch_from_flight_analyze(flight_bag, capsys):
    path, _ = flight_bag
    rc, out = run(["info", str(path), "--json"])
    assert rc == 0
    doc = json.loads(out)
    assert {t["name"]: t["count"] for t in doc["topics"]} == {"/odom": 6000, "/actuators": 6000}
    # states at 0 .. 5999 DT, actuators at DT .. 6000 DT (+1 µs), as the simulator publishes them
    assert doc["duration_s"] == pytest.approx(6000 * DT, abs=1e-5)
    from flight_apps import analyze as cli

    assert cli.main(["bag", str(path)]) == 0
    assert "/odom" in capsys.readouterr().out


def test_csv_export(flight_bag, tmp_path):
    path, u0 = flight_bag
    out = tmp_path / "x.csv"
    rc, _ = run(
        [
            "csv",
            str(path),
            "--topic",
            "actuators",
            "--fields",
            "position[elevator],position[3]",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    rows = list(csv.reader(out.open()))
    assert rows[0] == ["t_s", "position[elevator]", "position[3]"]
    assert len(rows) == 6001
    t = np.array([float(r[0]) for r in rows[1:]])
    de = np.array([float(r[1]) for r in rows[1:]])
    np.testing.assert_allclose(de[(t > 2.1) & (t < 3.9)], u0[0] + DOUBLET_RAD, rtol=0, atol=1e-15)
    np.testing.assert_allclose(de[(t > 4.1) & (t < 5.9)], u0[0] - DOUBLET_RAD, rtol=0, atol=1e-15)
    assert float(rows[1][2]) == u0[3]
    rc, out = run(["csv", str(path), "--topic", "/odom", "--fields", "pose.pose.position.z"])
    assert rc == 0 and float(out.splitlines()[1].split(",")[1]) == pytest.approx(
        12192.0
    )  # ENU up = altitude


def test_identification_matches_analytic_linearization(flight_bag):
    path, _ = flight_bag
    rc, out = run(["identify", str(path), "--vehicle", "b747_cruise", "--json"])
    assert rc == 0, out
    doc = json.loads(out)
    assert doc["states"] == ["u_mps", "w_mps", "q_radps", "theta_rad"] and doc["inputs"] == [
        "elevator"
    ]
    assert doc["A_rel_error"] < 0.005
    b_id, b_an = np.array(doc["B_identified"]), np.array(doc["B_analytic"])
    np.testing.assert_allclose(b_id[1:3], b_an[1:3], rtol=0.01)  # Z_de (w row), M_de (q row)
    ei = [complex(e["re"], e["im"]) for e in doc["eigenvalues_identified"]]
    ea = [complex(e["re"], e["im"]) for e in doc["eigenvalues_analytic"]]
    sp_i, sp_a = min(ei, key=lambda z: z.real), min(ea, key=lambda z: z.real)
    assert abs(sp_i - sp_a) / abs(sp_a) < 0.005
    ph_i, ph_a = max(ei, key=lambda z: (z.real, z.imag)), max(ea, key=lambda z: (z.real, z.imag))
    assert abs(ph_i) == pytest.approx(abs(ph_a), rel=0.02)
    assert -ph_i.real / abs(ph_i) == pytest.approx(-ph_a.real / abs(ph_a), rel=0.10)
    assert min(doc["fit_r2"].values()) > 0.95


@pytest.fixture(scope="module")
def step_bag(tmp_path_factory):
    """Analytic 2nd-order step (zeta 0.5, wn 2) starting at t = 1 s on /y (Vector3Stamped
    vector.x), command on /cmd (Float64)."""
    from geometry_msgs.msg import Vector3Stamped
    from std_msgs.msg import Float64

    ser = _serialize()
    zeta, wn = 0.5, 2.0
    wd = wn * math.sqrt(1 - zeta**2)
    path = tmp_path_factory.mktemp("bags") / "step"
    w = BagWriter(path)
    w.add_topic("/y", "geometry_msgs/msg/Vector3Stamped", [QosProfile()])
    w.add_topic("/cmd", "std_msgs/msg/Float64", [QosProfile()])
    msg = Vector3Stamped()
    for k in range(1001):
        t = k * 0.01
        s = t - 1.0
        y = (
            0.0
            if s < 0
            else 1
            - math.exp(-zeta * wn * s)
            * (math.cos(wd * s) + zeta / math.sqrt(1 - zeta**2) * math.sin(wd * s))
        )
        msg.vector.x = 3.0 + 2.0 * y  # from 3 to 5: a step of 2 about a non-zero trim
        w.write("/y", ser(msg), round(t * 1e9))
        w.write("/cmd", ser(Float64(data=3.0 if s < 0 else 5.0)), round(t * 1e9) + 1)
    w.close()
    return path


def test_step_metrics_match_second_order_theory(step_bag):
    rc, out = run(
        [
            "step",
            str(step_bag),
            "--topic",
            "/y",
            "--field",
            "vector.x",
            "--command-topic",
            "/cmd",
            "--command-field",
            "data",
            "--json",
        ]
    )
    assert rc == 0, out
    m = json.loads(out)
    assert m["t_step_s"] == pytest.approx(1.0, abs=0.011)
    assert m["step_size"] == pytest.approx(2.0)
    assert m["overshoot_pct"] == pytest.approx(
        100 * math.exp(-math.pi * 0.5 / math.sqrt(0.75)), abs=0.1
    )
    assert m["peak_time_s"] == pytest.approx(math.pi / (2 * math.sqrt(0.75)), abs=0.011)
    assert m["peak"] == pytest.approx(3 + 2 * (1 + 0.16303), abs=1e-3)
    assert m["steady_state_error"] == pytest.approx(0.0, abs=1e-3)
    assert 0 < m["rise_time_s"] < m["peak_time_s"] < m["settling_time_s"] < 9


def test_plots_are_png(step_bag, tmp_path):
    rc, out = run(
        [
            "plot",
            str(step_bag),
            "--topic",
            "/y",
            "--fields",
            "vector.x",
            "--command-topic",
            "/cmd",
            "--command-field",
            "data",
            "--out",
            str(tmp_path / "png"),
        ]
    )
    assert rc == 0
    files = out.split()
    assert len(files) == 2 and any("tracking_error" in f for f in files)
    for f in files:
        data = open(f, "rb").read()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000


def test_errors_name_the_problem(step_bag, tmp_path, capsys):
    assert run(["info", str(tmp_path / "nothing")])[0] == 2
    assert "no such bag" in capsys.readouterr().err
    assert run(["csv", str(step_bag), "--topic", "/nope", "--fields", "data"])[0] == 2
    assert "/cmd, /y" in capsys.readouterr().err
    assert run(["csv", str(step_bag), "--topic", "/y", "--fields", "vector.w"])[0] == 2
    assert "no field 'w'" in capsys.readouterr().err


def test_step_ends_at_the_next_command_change(tmp_path):
    """Regression (issue 15): a command that steps and steps back (the bank turn's roll setpoint
    0 → 30° → 0) gave "zero step size" unless --t-end was given."""
    from geometry_msgs.msg import Vector3Stamped
    from std_msgs.msg import Float64

    ser = _serialize()
    w = BagWriter(tmp_path / "b")
    w.add_topic("/y", "geometry_msgs/msg/Vector3Stamped", [QosProfile()])
    w.add_topic("/cmd", "std_msgs/msg/Float64", [QosProfile()])
    msg = Vector3Stamped()
    for k, (t, c) in enumerate([(0.0, 0.0), (1.0, 2.0), (6.0, 0.0)]):
        w.write("/cmd", ser(Float64(data=c)), round(t * 1e9) + k)
    for k in range(1001):
        t = k * 0.01
        msg.vector.x = 2.0 * (1 - math.exp(-(t - 1.0) / 0.5)) if 1.0 <= t <= 6.0 else 0.0
        w.write("/y", ser(msg), round(t * 1e9))
    w.close()
    rc, out = run(
        ["step", str(tmp_path / "b"), "--topic", "/y", "--field", "vector.x"]
        + ["--command-topic", "/cmd", "--command-field", "data", "--json"]
    )
    assert rc == 0, out
    m = json.loads(out)
    assert m["step_size"] == pytest.approx(2.0)
    # first-order lag τ = 0.5 s: rise time 10→90 % = τ ln 9 = 1.0986 s (± one sample)
    assert m["rise_time_s"] == pytest.approx(0.5 * math.log(9), abs=0.011)
    # settled within 2 % after τ ln 50 = 1.956 s; the window ends before the step back at 6 s
    assert m["settling_time_s"] == pytest.approx(0.5 * math.log(50), abs=0.011)
    assert m["steady_state_error"] == pytest.approx(2.0 * math.exp(-5.0 / 0.5), abs=1e-4)


def test_csv_errors_are_one_line_and_broken_pipe_is_quiet(step_bag, flight_bag, tmp_path, capsys):
    import subprocess
    import sys

    rc, _ = run(
        [
            "csv",
            str(step_bag),
            "--topic",
            "/y",
            "--fields",
            "vector.x",
            "--out",
            "/nonexistent/x.csv",
        ]
    )
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "--out /nonexistent/x.csv" in err
    # undecodable payloads: counted and skipped, one warning line; none decodable: one error line
    from std_msgs.msg import Float64

    w = BagWriter(tmp_path / "bad")
    w.add_topic("/s", "std_msgs/msg/Float64", [QosProfile()])
    w.add_topic("/f", "std_msgs/msg/Float64", [QosProfile()])
    w.write("/s", _serialize()(Float64(data=1.5)), 1)
    w.write("/s", b"\x00\x01\x00\x00\xff", 2)  # truncated float64
    w.write("/f", b"\x00\x01\x00\x00\x01", 3)
    w.close()
    rc, out = run(["csv", str(tmp_path / "bad"), "--topic", "/s", "--fields", "data"])
    err = capsys.readouterr().err
    assert rc == 0 and out.splitlines()[1:] == ["0.000000000,1.5"]
    assert err.count("\n") == 1 and "topic /s: 1 of 2 messages do not decode" in err
    rc, _ = run(["csv", str(tmp_path / "bad"), "--topic", "/f", "--fields", "data"])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "topic /f: none of its 1 messages decodes" in err
    cmd = [
        sys.executable,
        "-c",
        "import sys; from flight_control.analysis import bag_tools; "
        "sys.exit(bag_tools.main(sys.argv[1:]))",
        "csv",
        str(flight_bag[0]),
        "--topic",
        "/odom",
        "--fields",
        "pose.pose.position.x,pose.pose.position.y,pose.pose.position.z,twist.twist.linear.x",
    ]  # 6000 rows, ~0.5 MB: more than a pipe holds, so the writer meets the closed pipe
    p = subprocess.run(
        f"{' '.join(map(repr, cmd))} | head -n 2",
        shell=True,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert p.stdout.count("\n") == 2 and "Traceback" not in p.stderr and "Broken" not in p.stderr


def test_plot_axes_carry_quantity_and_unit_and_nothing_is_clipped(step_bag, tmp_path, monkeypatch):
    """Regression (issue 15): the y axis said nothing (legend `vector.x`), the x label was cut off
    at the bottom edge.  Units as docs/topics.md gives them."""
    from matplotlib.figure import Figure

    from flight_control.analysis import bag_units

    assert bag_units.quantity("/aero/euler_ned", "vector.x") == ("roll angle φ", "rad")
    assert bag_units.quantity("aero/rates_frd", "vector.y") == ("pitch rate q", "rad/s")
    assert bag_units.quantity("/setpoint/roll", "data") == ("roll setpoint φ_r", "rad")
    assert bag_units.quantity("/actuators", "position[elevator]") == ("elevator δe", "rad")
    assert bag_units.quantity("/aero/air_data", "position[qbar_pa]")[1] == "Pa"
    assert bag_units.quantity("/odom", "twist.twist.angular.x") == ("body rate x (FLU)", "rad/s")
    assert bag_units.quantity("/imu", "linear_acceleration.z")[1] == "m/s²"
    assert bag_units.quantity("/y", "vector.x") == ("vector.x", "")  # unknown: no guessed unit
    seen = []
    original = Figure.savefig

    def spy(self, path, **kw):
        renderer = self.canvas.get_renderer()
        self.draw(renderer)
        box, fig_box = self.get_tightbbox(renderer), self.bbox_inches
        ax = self.axes[0]
        seen.append((ax.get_xlabel(), ax.get_ylabel(), box, fig_box))
        return original(self, path, **kw)

    monkeypatch.setattr(Figure, "savefig", spy)
    w = BagWriter(tmp_path / "roll")
    from geometry_msgs.msg import Vector3Stamped
    from std_msgs.msg import Float64

    ser = _serialize()
    w.add_topic("/aero/euler_ned", "geometry_msgs/msg/Vector3Stamped", [QosProfile()])
    w.add_topic("/setpoint/roll", "std_msgs/msg/Float64", [QosProfile()])
    w.write("/setpoint/roll", ser(Float64(data=0.5)), 0)
    msg = Vector3Stamped()
    for k in range(200):
        msg.vector.x = 0.5 * (1 - math.exp(-k / 50))
        w.write("/aero/euler_ned", ser(msg), k * 10_000_000 + 1)
    w.close()
    rc, _ = run(
        ["plot", str(tmp_path / "roll"), "--topic", "/aero/euler_ned", "--fields", "vector.x"]
        + ["--command-topic", "/setpoint/roll", "--command-field", "data", "--out", str(tmp_path)]
    )
    assert rc == 0 and len(seen) == 2
    (x1, y1, b1, f1), (x2, y2, b2, f2) = seen
    assert x1 == x2 == "time t [s] from the first message of the bag"
    assert y1 == "roll angle φ, roll setpoint φ_r [rad]"
    assert y2 == "roll setpoint φ_r − roll angle φ [rad]"
    for box, fig_box in ((b1, f1), (b2, f2)):  # every label inside the figure
        assert box.x0 >= fig_box.x0 - 1e-6 and box.y0 >= fig_box.y0 - 1e-6
        assert box.x1 <= fig_box.x1 + 1e-6 and box.y1 <= fig_box.y1 + 1e-6
    rc, _ = run(
        ["plot", str(tmp_path / "roll"), "--topic", "/aero/euler_ned", "--fields", "vector.x"]
        + ["--out", "/proc/version/x"]
    )
    assert rc == 2


def test_unusable_schema_is_one_line(tmp_path, capsys):
    """Regression (issue 18): a schema from the file that the ros2msg parser refuses ended in an
    InvalidResourceName/NameError traceback."""
    from mcap.writer import Writer

    (tmp_path / "b").mkdir()
    with open(tmp_path / "b" / "b_0.mcap", "wb") as f:
        w = Writer(f)
        w.start(profile="ros2", library="test")
        sid = w.register_schema(name="bad/msg/Thing", encoding="ros2msg", data=b"float64 1x\n")
        cid = w.register_channel(topic="/t", message_encoding="cdr", schema_id=sid)
        w.add_message(
            channel_id=cid, log_time=1, data=b"\x00\x01\x00\x00" + bytes(8), publish_time=1
        )
        w.finish()
    rc, out = run(["csv", str(tmp_path / "b"), "--topic", "/t", "--fields", "x"])
    err = capsys.readouterr().err
    assert rc == 2 and out == "" and err.count("\n") == 1
    assert "topic /t: the bag's schema of bad/msg/Thing cannot be used" in err
