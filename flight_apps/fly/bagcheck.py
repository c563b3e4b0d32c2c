"""Is the bag of a lockstep run complete?  Checked from the bag's own ``metadata.yaml`` after the
recorder closed it, instead of guessed beforehand from the recorder's CPU use (which on a loaded
machine gave "the recorder was still busy after 60 s" for complete bags, issue 17).

In a lockstep run with ``deterministic: true`` the recorder drops the exact duplicates of frames
the simulator re-offered, so every state topic the simulator published to it holds exactly one
message per frame: the launcher's own count of frames (frame 0 to the end) is the reference.
"""

from pathlib import Path

import yaml

#: The simulator's per-frame topics a fly recorder subscribes to (``/rotors`` only for a
#: quadrotor: it is checked when the bag has it).
FRAME_TOPICS = (
    "/clock",
    "/aero/state",
    "/aero/euler_ned",
    "/aero/rates_frd",
    "/aero/air_data",
    "/actuators",
    "/imu",
    "/odom",
)


def topic_counts(bag_dir):
    """{topic: message count} from ``<bag_dir>/metadata.yaml``; OSError / ValueError when it is
    missing or unreadable (the recorder did not close the bag)."""
    path = Path(bag_dir) / "metadata.yaml"
    doc = yaml.safe_load(path.read_text())
    try:
        entries = doc["rosbag2_bagfile_information"]["topics_with_message_count"]
        return {e["topic_metadata"]["name"]: int(e["message_count"]) for e in entries}
    except (KeyError, TypeError) as exc:
        raise ValueError(f"{path}: not a rosbag2 metadata file ({exc})") from None


def missing_frames(counts, n_frames):
    """["/odom 4090 of 4101", …]: the frame topics with fewer messages than ``n_frames``."""
    topics = list(FRAME_TOPICS) + (["/rotors"] if "/rotors" in counts else [])
    return [f"{t} {counts.get(t, 0)} of {n_frames}" for t in topics if counts.get(t, 0) < n_frames]
