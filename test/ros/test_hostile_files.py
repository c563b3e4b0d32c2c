"""Hostile YAML through the nodes (issue 18, item 6): the alias bomb as a node's ``vehicle``
parameter.  Before the fix the simulator and ``~/linearize`` spent ~51 s and 2.9 GB expanding it
into an error message (then a MemoryError traceback); now the simulator refuses to start with one
line (exit 2) and ``~/linearize`` answers ``success=false`` with the reason, both within seconds.
The loaders themselves are tested in test/unit/test_safe_yaml.py (the 9-level bomb of the issue);
here the 6-level one, whose pre-fix echo was ~7 MB, keeps a failure cheap."""

import subprocess
import time

from flight_sim.config import config_dir
from test_analysis_node import call_linearize
from test_bag_logger import start_logger, stop

LEVELS, WIDTH = 6, 10


def bomb_vehicle(tmp_path):
    lines = [f"l0: &l0 [{', '.join(['lol'] * WIDTH)}]"]
    lines += [f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * WIDTH)}]" for i in range(1, LEVELS)]
    shipped = (config_dir() / "vehicles" / "b747_cruise.yaml").read_text().splitlines()
    body = [ln for ln in shipped if not ln.startswith("type:")]
    path = tmp_path / "bomb_vehicle.yaml"
    path.write_text("\n".join([*lines, f"type: *l{LEVELS - 1}", *body]) + "\n")
    return path


def test_simulator_refuses_a_bombed_vehicle_in_one_line(ros_env, tmp_path):
    path = bomb_vehicle(tmp_path)
    t0 = time.monotonic()
    p = subprocess.run(
        ["simulator", "--ros-args", "-p", f"vehicle:={path}"],
        env=ros_env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    elapsed = time.monotonic() - t0
    assert p.returncode == 2, p.stderr[-2000:]
    lines = [ln for ln in p.stderr.splitlines() if "cannot start" in ln]
    assert lines == [
        f"simulator: cannot start: {path}: refused: line 1: YAML anchors (&l0) are not accepted"
    ], p.stderr[-2000:]
    assert len(p.stderr) < 2000
    assert elapsed < 60  # start-up of rclpy and the kernels on a loaded machine; the bomb: ms


def test_linearize_refuses_a_bombed_vehicle(ros_env, tmp_path):
    path = bomb_vehicle(tmp_path)
    node = start_logger(ros_env, tmp_path / "bag", "record:=false", f"vehicle:={path}")
    try:
        t0 = time.monotonic()
        res = call_linearize(ros_env)
        elapsed = time.monotonic() - t0
    finally:
        rc, out = stop(node)
    assert rc == 0, out
    assert res["success"] is False
    assert "YAML anchors (&l0) are not accepted" in res["message"], res["message"][:500]
    assert len(res["message"]) < 400
    assert elapsed < 60, elapsed
