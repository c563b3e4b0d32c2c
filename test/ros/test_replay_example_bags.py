"""The shipped example bags (``bags/``, made by ``tools/make_example_bags.py`` from the project's
scenarios): readable by both independent readers, and a controller regression check by replay.

* Every message of every bag decodes with ``rosbags`` 0.11.9 (Jazzy type store) and with the
  ``mcap`` 1.6.0 reader + ``mcap_ros2`` (from the schemas in the bag).
* What a scenario bag must satisfy (``test/bag_checks.py``, measured with the ``mcap`` reader):
  every metadata topic with its channel and schema, log times in file order never going back, one
  message per frame on every simulator topic, frame 0 once per topic and sender, no stamp twice,
  log time = stamp (setpoints: published one frame ahead of their stamp); ``rosbags-convert`` to
  sqlite3 and to ROS 1 succeeds; docs/bags.md's figures are the bags' own.
  (``mcap doctor``, the Rust CLI, is not installed here; the file-order check is its log-time
  check.)
* Compare mode: the recorded 747 states are replayed to a live ``yaw_damper`` node (same gains file
  as the scenario); a deterministic controller fed the same samples must answer the same commands
  (tolerance 1e-9 rad), which is what makes replay a regression test of a controller change.
"""

import json
import re
import subprocess
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.rosbag2 import Reader as RosbagsReader
from rosbags.typesys import Stores, get_typestore

from bag_checks import convert, facts, problems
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


FRAME_NS = 10_000_000  # both scenarios run at 100 Hz (config/scenarios/*.yaml)


@pytest.mark.parametrize("bag", EXAMPLES or [None], ids=[p.name for p in EXAMPLES] or ["none"])
def test_example_bag_is_a_clean_scenario_recording(bag):
    """Before (issue 17): frame 0 written 13-16 times, frames logged up to 330 ms before their own
    stamps, 110 duplicate /odom log times, 14,893 out-of-order log times."""
    if bag is None:
        pytest.skip(NO_BAGS)
    f = facts(bag)
    assert problems(f, FRAME_NS) == []
    # every controller answers every frame; fly the frames it is due for, at least every 8th
    # (flight_apps.fly.participant.ANSWER_EVERY_FRAMES; bags made before that: every frame)
    controllers = {s: n for s, n in f.senders.items() if s != "fly"}
    assert "fly" in f.senders and controllers and len(set(controllers.values())) == 1, f.senders
    frames = next(iter(controllers.values()))
    assert frames / 8 <= f.senders["fly"] <= frames, f.senders


@pytest.mark.parametrize("bag", EXAMPLES or [None], ids=[p.name for p in EXAMPLES] or ["none"])
def test_example_bag_converts_to_sqlite3_and_ros1(bag, tmp_path):
    if bag is None:
        pytest.skip(NO_BAGS)
    rc, out = convert(bag, tmp_path / "db", "--dst-storage", "sqlite3")
    assert rc == 0, out
    with RosbagsReader(tmp_path / "db") as r, RosbagsReader(bag) as src:
        assert r.message_count == src.message_count
    rc, out = convert(bag, tmp_path / "ros1.bag")
    assert rc == 0, out


def test_docs_figures_are_the_example_bags():
    """docs/bags.md's "Example bags" and canonical-close figures: duration, rate, size, message
    count."""
    if not EXAMPLES:
        pytest.skip(NO_BAGS)
    doc = (BAGS.parent / "docs" / "bags.md").read_text()
    section = doc.split("## Example bags", 1)[1].split("\n## ", 1)[0]
    for name in ("b747_bank_turn", "quad_hover_step"):
        pattern = rf"`bags/{name}` \([^)]*?(\d+) s at (\d+) Hz,\s+([\d.]+) MB,\s+([\d,]+) messages"
        m = re.search(pattern, section)
        assert m, f"docs/bags.md: no figures for {name}"
        f = facts(BAGS / name)
        assert f.duration_ns == int(m[1]) * 10**9, name
        assert 10**9 // FRAME_NS == int(m[2]), name
        assert abs(f.size_bytes / 1e6 - float(m[3])) <= 0.05, (name, f.size_bytes)
        assert f.message_count == int(m[4].replace(",", "")), (name, f.message_count)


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
