"""The simulator flies the 747 over the rotating WGS-84 Earth (issue 14, deliverable 1), over DDS
with the simulator as a subprocess and this test process as the lockstep participant
(``test_nodes.Probe``; own ROS domain, localhost discovery).

* ``truth/navsat`` (sensor_msgs/NavSatFix) carries the geodetic position: at t = 0 the origin's
  latitude and longitude (given as parameters) and the trim altitude above the ellipsoid; it is
  stamped like ``odom`` and its altitude is ``odom``'s ENU up (REP-105: odom is the local ENU
  frame at the origin, ``z_d_m = −h``).
* After 5 s of straight flight north the latitude has grown by the northward ``odom`` distance
  over the WGS-84 meridian radius (M + h; the independent reference: TR8350.2's M(φ), 1e-3
  relative for the curvature across 1.2 km) and the longitude has moved by the Coriolis drift
  only (below 1e-4 deg).
* Negative case: ``earth.model:=mars`` exits 2 with one line naming the parameter and the
  choices, no traceback.
"""

import math
import time

import pytest
from sensor_msgs.msg import NavSatFix

from flight_sim.earth import WGS84
from node_harness import (  # noqa: F401 (pytest fixture)
    FRAME_NS,
    START_TIMEOUT_S,
    fly_frames_with_probe,
    log_text,
    probe_env,
    start,
    stop,
)

LAT0_DEG, LON0_DEG = 36.019167, -75.674444  # the NESC F-16 cases' KFFA


def test_747_over_wgs84_publishes_truth_navsat_and_enu_odom(probe_env, tmp_path):
    args = [
        "-p", "vehicle:=b747_cruise",
        "-p", "earth.model:=wgs84",
        "-p", f"earth.origin_lat_rad:={math.radians(LAT0_DEG)!r}",
        "-p", f"earth.origin_lon_rad:={math.radians(LON0_DEG)!r}",
    ]  # fmt: skip
    n_frames = 500
    got, odom = fly_frames_with_probe(
        probe_env, tmp_path, args, {"truth/navsat": (NavSatFix, lambda m: m)}, n_frames
    )
    last = n_frames - 1
    fixes = got["truth/navsat"]
    f0, f1 = fixes[0], fixes[last * FRAME_NS]
    o0, o1 = odom[0], odom[last * FRAME_NS]
    assert f0.header.frame_id == "base_link"
    assert f0.status.status == 0  # STATUS_FIX
    assert f0.latitude == pytest.approx(LAT0_DEG, abs=1e-9)
    assert f0.longitude == pytest.approx(LON0_DEG, abs=1e-9)
    assert f0.altitude == pytest.approx(12192.0, abs=0.01)  # the 747 file's 40,000 ft
    for f, o in ((f0, o0), (f1, o1)):
        assert f.altitude == pytest.approx(o.pose.pose.position.z, abs=1e-6)
    north_m = o1.pose.pose.position.y - o0.pose.pose.position.y  # ENU: y north
    assert north_m == pytest.approx(235.9 * last * FRAME_NS * 1e-9, rel=0.01)
    lat_rad = math.radians(LAT0_DEG)
    m_h = WGS84.meridian_radius_m(lat_rad) + f0.altitude
    dlat_deg = math.degrees(north_m / m_h)
    assert f1.latitude - f0.latitude == pytest.approx(dlat_deg, rel=1e-3)
    assert abs(f1.longitude - f0.longitude) < 1e-4


def test_unknown_earth_model_exits_2_with_a_reason(probe_env, tmp_path):
    bad = start("simulator", ["-p", "earth.model:=mars"], probe_env, tmp_path)
    deadline = time.monotonic() + START_TIMEOUT_S
    while time.monotonic() < deadline and bad.poll() is None:
        time.sleep(0.05)
    codes = stop([bad])
    text = log_text(bad)
    assert codes == [2], text
    assert "earth.model" in text and "mars" in text and "wgs84" in text, text
    assert "Traceback" not in text, text
