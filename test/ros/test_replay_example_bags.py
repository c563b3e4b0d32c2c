"""The shipped example bags (``bags/``, made by ``tools/make_example_bags.py`` from the project's
scenarios): readable by both independent readers, and a controller regression check by replay.

* Every message of every bag decodes with ``rosbags`` 0.11.9 (Jazzy type store) and with the
  ``mcap`` 1.6.0 reader + ``mcap_ros2`` (from the schemas in the bag).
* Compare mode: the recorded 747 states are replayed to a live ``yaw_damper`` node (same gains file
  as the scenario); a deterministic controller fed the same samples must answer the same commands
  (tolerance 1e-9 rad), which is what makes replay a regression test of a controller change.
"""

import json
import subprocess
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader as RosbagsReader
from rosbags.typesys import Stores, get_typestore

from flight_sim.bag.reader import BagReader
from test_bag_logger import stop

BAGS = Path(__file__).resolve().parents[2] / "bags"
EXAMPLES = (
    sorted(p for p in BAGS.glob("*") if (p / "metadata.yaml").is_file()) if BAGS.is_dir() else []
)
NO_BAGS = "no example bags in bags/ yet: run tools/make_example_bags.py (needs the fly scenarios)"


def test_example_bags_exist_and_are_small():
    if not EXAMPLES:
        pytest.skip(NO_BAGS)
    assert {p.name for p in EXAMPLES} >= {"b747_bank_turn", "quad_hover_step"}
    assert sum(f.stat().st_size for p in EXAMPLES for f in p.iterdir()) < 5e6


@pytest.mark.parametrize("bag", EXAMPLES or [None], ids=[p.name for p in EXAMPLES] or ["none"])
def test_example_bag_decodes_in_both_readers(bag):
    if bag is None:
        pytest.skip(NO_BAGS)
    ts = get_typestore(Stores.ROS2_JAZZY)
    with RosbagsReader(bag) as r:
        n_rb = sum(
            1 for c, _, raw in r.messages() if ts.deserialize_cdr(raw, c.msgtype) is not None
        )
        expected = r.message_count
    n_mc = 0
    for f in sorted(bag.glob("*.mcap")):
        with open(f, "rb") as fh:
            n_mc += sum(
                1
                for _ in make_reader(
                    fh, decoder_factories=[DecoderFactory()]
                ).iter_decoded_messages()
            )
    assert n_rb == n_mc == expected > 100


def test_yaw_damper_regression_by_replay(ros_env, tmp_path):
    bag = BAGS / "b747_bank_turn"
    if not (bag / "metadata.yaml").is_file():
        pytest.skip(NO_BAGS)
    ctrl = subprocess.Popen(
        [
            "yaw_damper",
            "--ros-args",
            "-p",
            "gains_file:=b747_autopilot",
            "-p",
            "use_sim_time:=true",
        ],
        env=ros_env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        report = tmp_path / "report.json"
        # lockstep compare: after each frame's /odom (the simulator's trigger, published last) the
        # replay waits for the live answer, so the result does not depend on the machine's load
        played = BagReader(bag).topics()
        # the controllers take their sample from aero/state (one message per frame) when the
        # simulator publishes it, else from odom + aero/air_data + actuators
        wait_for = (
            ["/aero/state"]
            if "/aero/state" in played
            else ["/odom", "/aero/air_data", "/actuators"]
        )
        p = subprocess.run(
            [
                "replay",
                str(bag),
                "--compare-command",
                "/actuator_cmd",
                "--tolerance",
                "1e-9",
                "--wait-for-subscribers",
                "30",
                "--wait-for",
                *wait_for,
                "--lockstep",
                "/odom",
                "--lockstep-timeout",
                "10",
                "--rate",
                "4",
                "--duration",
                "6",
                "--report",
                str(report),
            ],
            env=ros_env,
            capture_output=True,
            text=True,
            timeout=180,
        )
    finally:
        rc_ctrl, out = stop(ctrl)
    assert rc_ctrl == 0, out
    doc = json.loads(report.read_text())
    assert p.returncode == 0, p.stderr + json.dumps(
        {k: doc[k] for k in ("paired", "max_abs_difference")}
    )
    reader = BagReader(bag)
    stamps = set()
    for m in reader.messages(["/actuator_cmd"], stop_ns=6_000_000_000):
        cmd = reader.decoder(m.type_name)(m.data)
        if cmd.header.frame_id == "yaw_damper":
            stamps.add((cmd.header.stamp.sec, cmd.header.stamp.nanosec))
    assert doc["lockstep_timeouts"] == 0
    # the first 6 s (the bank step at 1 s included) at 100 Hz: every frame answered, identically
    assert doc["paired"] == len(stamps) >= 600
    assert doc["max_abs_difference"] <= 1e-9 and doc["only_live"] == 0
