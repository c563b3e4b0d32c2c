"""The sensor topics of the simulator and a scenario flown on them (docs/sensors.md), over DDS.

* the simulator publishes ``sensors/*`` on the standard messages with REP-103 frames, at each
  sensor's rate, the GNSS fix ``latency_s`` late and stamped with its measurement time;
* ``fly`` flies config/scenarios/b747_bank_turn_sensors.yaml (every controller on
  ``state_source: sensors``) to a PASS, and a second, shorter run flown at the same time gives a
  bit-identical prefix of the state (lockstep stays deterministic with the sensors and the
  frame-by-frame wait).

Tolerances: the readings are checked against the truth of the trimmed 747 (40,000 ft, M 0.8,
wings level, heading north) within 5σ of the part's declared errors (offset and noise).
"""

import math
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

rclpy = pytest.importorskip("rclpy")
from geometry_msgs.msg import TwistWithCovarianceStamped  # noqa: E402 (after importorskip)
from nav_msgs.msg import Odometry  # noqa: E402 (after importorskip)
from rclpy.qos import QoSProfile, ReliabilityPolicy  # noqa: E402 (after importorskip)
from sensor_msgs.msg import (  # noqa: E402 (after importorskip)
    FluidPressure,
    Imu,
    JointState,
    MagneticField,
    NavSatFix,
)

from conftest import die_with_parent, kill_hung  # noqa: E402 (after importorskip)
from flight_sim.atmosphere import us76_scalar  # noqa: E402 (after importorskip)
from flight_sim.earth_declarations import EARTH  # noqa: E402 (after importorskip)
from flight_sim.sensors import models  # noqa: E402 (after importorskip)
from flight_sim.sensors.suite import load_suite_spec  # noqa: E402 (after importorskip)

VENV_BIN = Path(sys.executable).parent
REPO = Path(__file__).resolve().parents[2]
START_TIMEOUT_S = 90.0
FRAMES = 31  # 0 .. 0.3 s at 100 Hz: three GNSS fixes


def _ns(stamp):
    return stamp.sec * 1_000_000_000 + stamp.nanosec


@pytest.fixture
def probe_env(ros_env, monkeypatch):
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return dict(ros_env)


SENSOR_TOPICS = {
    "sensors/imu": Imu,
    "sensors/gnss/fix": NavSatFix,
    "sensors/gnss/vel": TwistWithCovarianceStamped,
    "sensors/baro": FluidPressure,
    "sensors/pitot": FluidPressure,
    "sensors/mag": MagneticField,
    "sensors/vanes": JointState,
}


def _fly_probe(probe_env, tmp_path, params, topics):
    """Run the simulator (the 747, lockstep with a probe answering every frame, extra
    ``params`` ``name:=value``) for FRAMES frames; returns ({topic: [messages]}, [odom stamps])."""
    log = open(tmp_path / "simulator.log", "w")
    args = [str(VENV_BIN / "simulator"), "--ros-args"]
    for p in (
        "vehicle:=b747_cruise",
        "lockstep_controllers:=[probe]",
        "startup_timeout_s:=60.0",
        *params,
    ):
        args += ["-p", p]
    sim = subprocess.Popen(
        args,
        env=probe_env,
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
        preexec_fn=die_with_parent,
    )
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(probe_env["ROS_DOMAIN_ID"]))
    node = rclpy.create_node("probe", context=ctx)
    ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    got = {}
    for topic, mtype in topics.items():
        got[topic] = []
        node.create_subscription(mtype, topic, got[topic].append, qos)
    frames = []
    node.create_subscription(Odometry, "odom", lambda m: frames.append(_ns(m.header.stamp)), qos)
    pub = node.create_publisher(JointState, "actuator_cmd", qos)
    try:
        answered = -1
        end = time.monotonic() + START_TIMEOUT_S
        # wait until every topic is matched (a frame published before would be lost)
        while time.monotonic() < end and not all(node.count_publishers(t) for t in topics):
            ex.spin_once(timeout_sec=0.05)
        while time.monotonic() < end and answered < (FRAMES - 1) * 10_000_000:
            ex.spin_once(timeout_sec=0.05)
            for t in sorted(set(frames)):
                if t > answered:
                    m = JointState()
                    m.header.stamp.sec, m.header.stamp.nanosec = divmod(t, 1_000_000_000)
                    m.header.frame_id = "probe"
                    pub.publish(m)
                    answered = t
        end = time.monotonic() + 5.0
        while time.monotonic() < end and len(got["sensors/gnss/fix"]) < 3:
            ex.spin_once(timeout_sec=0.05)
    finally:
        node.destroy_node()
        ex.shutdown()
        rclpy.shutdown(context=ctx)
        sim.send_signal(2)
        try:
            code = sim.wait(timeout=30)
        except subprocess.TimeoutExpired:
            kill_hung(sim)
            code = "hung"
    assert code == 0, (tmp_path / "simulator.log").read_text()[-3000:]
    return got, frames


def test_the_simulator_publishes_the_sensor_topics(probe_env, tmp_path):
    got, frames = _fly_probe(probe_env, tmp_path, (), SENSOR_TOPICS)
    first = min(frames)  # the frames offered before the probe matched are not in our lists
    spec = load_suite_spec("b747_cruise").parts
    # --- IMU: every frame, FLU, no orientation; level flight reads +g up
    imu = got["sensors/imu"]
    stamps = sorted({_ns(m.header.stamp) for m in imu})
    assert stamps == list(range(first, (FRAMES - 1) * 10_000_000 + 1, 10_000_000))
    m = imu[-1]
    assert m.header.frame_id == "base_link" and m.orientation_covariance[0] == -1.0
    sa = models.white_sigma(spec["imu"]["accel_noise_density_mps2_rthz"], 100.0)
    tol_a = (
        5 * (spec["imu"]["accel_bias_sigma_mps2"] + sa)
        + 9.81 * 5 * spec["imu"]["accel_scale_sigma_nd"]
    )
    assert m.linear_acceleration.z == pytest.approx(9.81, abs=tol_a)
    assert (
        abs(m.linear_acceleration.x) < tol_a + 9.81 * 5 * spec["imu"]["accel_misalign_sigma_rad"]
    )
    assert math.isclose(
        m.angular_velocity_covariance[0],
        models.white_sigma(spec["imu"]["gyro_noise_density_radps_rthz"], 100.0) ** 2,
    )
    # --- GNSS: published 0.1 s after its stamp; fixes stamped 0, 0.1, 0.2 s
    fixes = got["sensors/gnss/fix"]
    assert [_ns(f.header.stamp) for f in fixes][-3:] == [0, 100_000_000, 200_000_000][
        -len(fixes[-3:]) :
    ]
    f = fixes[-1]
    # the one origin: the simulator's earth.origin_* (defaults here)
    lat0, lon0 = (
        math.degrees(EARTH["origin_lat_rad"].default),
        math.degrees(EARTH["origin_lon_rad"].default),
    )
    sh, sv = spec["gnss"]["horizontal_sigma_m"], spec["gnss"]["vertical_sigma_m"]
    assert (
        f.status.status == 0
        and f.position_covariance_type == NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
    )
    assert (f.latitude - lat0) * 111_200 == pytest.approx(
        235.9 * 0.2, abs=5 * sh + 1.0
    )  # 0.2 s north
    assert abs(f.longitude - lon0) * 111_200 * math.cos(math.radians(lat0)) < 5 * sh + 1.0
    assert f.altitude == pytest.approx(12192.0, abs=5 * sv)
    vel = got["sensors/gnss/vel"][-1]
    assert vel.header.frame_id == "enu"
    sv_ = 5 * spec["gnss"]["velocity_sigma_mps"]
    assert vel.twist.twist.linear.y == pytest.approx(235.9, abs=sv_)  # north = ENU y
    assert abs(vel.twist.twist.linear.x) < sv_ and abs(vel.twist.twist.linear.z) < sv_
    # --- air data at 50 Hz: static pressure, impact pressure, vanes
    p = us76_scalar(12192.0)[1]
    baro = got["sensors/baro"]
    assert {_ns(b.header.stamp) % 20_000_000 for b in baro} == {0}
    assert baro[-1].fluid_pressure == pytest.approx(
        p, abs=5 * (spec["baro"]["offset_sigma_pa"] + 1.2) + 1.0
    )
    qc = models.impact_pressure_pa(p, 235.9 / us76_scalar(12192.0)[3])
    assert got["sensors/pitot"][-1].fluid_pressure == pytest.approx(
        qc, abs=5 * (spec["pitot"]["offset_sigma_pa"] + 5.0) + 6.0
    )
    v = got["sensors/vanes"][-1]
    assert list(v.name) == ["alpha_vane", "beta_vane"] and max(
        abs(a) for a in v.position
    ) < math.radians(1.0)
    # --- magnetometer: the dipole field at the origin, 12 km up, in FLU (heading north: x = north)
    b_ned = models.dipole_field_ned_t(math.radians(lat0), math.radians(lon0), 12192.0)
    b = got["sensors/mag"][-1].magnetic_field
    tol_b = 5 * (spec["mag"]["offset_sigma_t"] + spec["mag"]["noise_sigma_t"]) + 5 * 1e-3 * 5e-5
    np.testing.assert_allclose([b.x, -b.y, -b.z], b_ned, atol=tol_b)


def test_gnss_over_the_wgs84_earth_reads_the_truth_navsat_position(probe_env, tmp_path):
    # over a round Earth the GNSS takes the simulation's geodetic truth (truth/navsat), not a flat
    # mapping of its own: each fix lies within 5 sigma of truth/navsat at the fix's stamp
    lat0, lon0 = 0.6283185, -1.3207963  # 36 deg N, 75.67 deg W (KFFA), far from the default 0, 0
    params = (
        "earth.model:=wgs84",
        f"earth.origin_lat_rad:={lat0}",
        f"earth.origin_lon_rad:={lon0}",
    )
    topics = {"sensors/gnss/fix": NavSatFix, "truth/navsat": NavSatFix}
    got, _ = _fly_probe(probe_env, tmp_path, params, topics)
    spec = load_suite_spec("b747_cruise").parts["gnss"]
    sh, sv = spec["horizontal_sigma_m"], spec["vertical_sigma_m"]
    truth = {_ns(m.header.stamp): m for m in got["truth/navsat"]}
    fixes = [f for f in got["sensors/gnss/fix"] if _ns(f.header.stamp) in truth]
    assert len(fixes) >= 2, f"{len(got['sensors/gnss/fix'])} fixes, {len(truth)} truth samples"
    for f in fixes:
        t = truth[_ns(f.header.stamp)]
        assert t.latitude == pytest.approx(math.degrees(lat0), abs=0.1)  # the origin is used
        north_m = math.radians(f.latitude - t.latitude) * 6_356_000.0
        east_m = math.radians(f.longitude - t.longitude) * 6_378_000.0 * math.cos(lat0)
        assert abs(north_m) < 5 * sh + 0.5 and abs(east_m) < 5 * sh + 0.5, (north_m, east_m)
        assert f.altitude == pytest.approx(t.altitude, abs=5 * sv)


#: The second run's length [s]: the bank step at 1 s and 3 s of the roll-in on the sensors, enough
#: to show that the runs agree bit for bit (noise draws, GNSS latency, the frame-by-frame wait)
SHORT_RUN_S = 4.0


def test_the_747_bank_turn_flies_on_the_sensors_deterministically(ros_env, tmp_path):
    # the two runs fly at the same time (fly gives each a private domain): each is the other's
    # load, which lockstep must not see
    path = REPO / "config" / "scenarios" / "b747_bank_turn_sensors.yaml"
    procs = []
    for k, duration in enumerate((None, SHORT_RUN_S)):
        npz = tmp_path / f"run{k}.npz"
        args = [str(VENV_BIN / "fly"), str(path), "--record", str(npz), "--no-plots"]
        log = open(tmp_path / f"fly{k}.log", "w+")
        p = subprocess.Popen(
            args + (["--duration", str(duration)] if duration else []),
            env=ros_env,
            stdout=log,
            stderr=subprocess.STDOUT,
            text=True,
            preexec_fn=die_with_parent,
        )
        procs.append((p, log, npz))
    runs = []
    for p, log, npz in procs:
        try:
            code = p.wait(timeout=400.0)
        except subprocess.TimeoutExpired:
            kill_hung(p)
            code = "hung"
        log.seek(0)
        out = log.read()
        log.close()
        assert code == 0, out
        runs.append((np.load(npz), out))
    (a, out_a), (b, _) = runs
    rows = [
        ln.split()
        for ln in out_a.splitlines()
        if ln.startswith(("bank_in", "roll_out", "sideslip"))
    ]
    assert len(rows) == 5 and all(row[-1] == "PASS" for row in rows), out_a
    n_short = round(SHORT_RUN_S * 100) + 1
    assert a["t_s"].size == 4101 and b["t_s"].size == n_short
    np.testing.assert_array_equal(a["x"][:n_short], b["x"])
