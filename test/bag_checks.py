"""What a recorded scenario bag must satisfy, measured with the ``mcap`` 1.6.0 reader and
``mcap_ros2``'s decoder (independent of our reader), for the shipped example bags
(test/ros/test_replay_example_bags.py) and a fresh run of tools/make_example_bags.py
(test/slow/test_example_bags_current.py).
"""

import collections
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory

CONVERT = Path(sys.executable).parent / "rosbags-convert"
#: Topics the scenario launcher (fly) publishes ahead of the frame they take effect at.
SETPOINT_PREFIX = "/setpoint/"


@dataclass
class BagFacts:
    """Per-topic facts of one bag (stamps [ns]: ``header.stamp``; ``/clock``: its ``clock``)."""

    topics: dict = field(default_factory=dict)  # topic -> type (metadata.yaml)
    channels: dict = field(default_factory=dict)  # topic -> set of schema names (.mcap summaries)
    counts: collections.Counter = field(default_factory=collections.Counter)
    senders: collections.Counter = field(default_factory=collections.Counter)  # actuator_cmd ids
    frame0: collections.Counter = field(default_factory=collections.Counter)  # (topic, sender)
    duplicates: collections.Counter = field(default_factory=collections.Counter)  # (topic, sender)
    offset_ns: dict = field(default_factory=dict)  # topic -> (min, max) of log time - stamp
    out_of_order: int = 0  # log time smaller than the one before, in file order
    message_count: int = 0
    duration_ns: int = 0
    size_bytes: int = 0


def facts(bag):
    bag = Path(bag)
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    f = BagFacts(
        topics={
            t["topic_metadata"]["name"]: t["topic_metadata"]["type"]
            for t in meta["topics_with_message_count"]
        },
        message_count=meta["message_count"],
        duration_ns=meta["duration"]["nanoseconds"],
        size_bytes=sum(p.stat().st_size for p in bag.iterdir()),
    )
    seen = set()
    prev = None
    for path in sorted(bag.glob("*.mcap")):
        with open(path, "rb") as fh:
            rd = make_reader(fh, decoder_factories=[DecoderFactory()])
            summary = rd.get_summary()
            for ch in summary.channels.values():
                f.channels.setdefault(ch.topic, set()).add(summary.schemas[ch.schema_id].name)
            for _s, ch, m, msg in rd.iter_decoded_messages(log_time_order=False):
                topic = ch.topic
                f.counts[topic] += 1
                if prev is not None and m.log_time < prev:
                    f.out_of_order += 1
                prev = m.log_time
                if topic == "/clock":
                    stamp, sender = msg.clock.sec * 10**9 + msg.clock.nanosec, ""
                elif hasattr(msg, "header"):
                    stamp = msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec
                    sender = msg.header.frame_id if topic == "/actuator_cmd" else ""
                else:
                    continue
                if topic == "/actuator_cmd":
                    f.senders[sender] += 1
                key = (topic, sender)
                if stamp == 0:
                    f.frame0[key] += 1
                if (topic, sender, stamp) in seen:
                    f.duplicates[key] += 1
                seen.add((topic, sender, stamp))
                d = m.log_time - stamp
                lo, hi = f.offset_ns.get(topic, (d, d))
                f.offset_ns[topic] = (min(lo, d), max(hi, d))
    return f


def convert(src, dst, *extra):
    """``rosbags-convert`` as a user runs it; (exit status, output)."""
    p = subprocess.run(
        [str(CONVERT), "--src", str(src), "--dst", str(dst), *extra],
        capture_output=True,
        text=True,
        timeout=300,
    )
    return p.returncode, p.stdout + p.stderr


def problems(f, frame_ns):
    """What is wrong with a scenario bag of frame period ``frame_ns``: [] when nothing."""
    out = []
    for topic, type_name in f.topics.items():
        if type_name not in f.channels.get(topic, set()):
            out.append(f"{topic}: in metadata.yaml without its channel/schema in the .mcap")
    if f.out_of_order:
        out.append(f"{f.out_of_order} log times out of order in file order")
    frames = f.duration_ns // frame_ns + 1
    for topic, n in f.counts.items():
        if topic.startswith(SETPOINT_PREFIX) or topic == "/actuator_cmd" or "/analysis/" in topic:
            continue
        if n != frames:
            out.append(f"{topic}: {n} messages, not one per frame ({frames})")
    for key, n in f.frame0.items():
        if n != 1 and not key[0].startswith(SETPOINT_PREFIX):
            out.append(f"{key}: frame 0 written {n} times")
    for key, n in f.duplicates.items():
        out.append(f"{key}: {n} duplicate stamps")
    for topic, (lo, hi) in f.offset_ns.items():
        if topic.startswith(SETPOINT_PREFIX):
            # published ahead of the frame it takes effect at, so the controllers have it first:
            # logged at the clock in effect then, at most one frame before its stamp
            if not (-frame_ns <= lo and hi <= 0):
                out.append(f"{topic}: log time - stamp in [{lo}, {hi}] ns (allowed -1 frame..0)")
        elif lo != 0 or hi != 0:
            out.append(f"{topic}: log time - stamp in [{lo}, {hi}] ns, not 0")
    return out
