"""The analysis node's settings (recorder and ``~/linearize``), declared once with
:mod:`flight_sim.settings`; no ROS import (the descriptors are made by
``flight_ros.parameters.descriptor_from_setting``).

The bag options are those of :class:`flight_sim.bag.writer.WriterOptions`: the compression choices
are its own (:data:`flight_sim.bag.mcap_file.COMPRESSION`), the defaults its defaults.
"""

from flight_sim.bag.mcap_file import COMPRESSION
from flight_sim.bag.writer import WriterOptions
from flight_sim.settings import Setting, SettingGroup

_WRITER = WriterOptions()

#: Timer periods: 10 ms is the shortest the literal checks allowed (a shorter discovery pass or
#: flush costs more CPU than it saves); an hour is far beyond any useful period.
ANALYSIS = SettingGroup(
    "analysis node",
    "The analysis node's parameters: recording (read at start) and the `~/linearize` request "
    "(read at each request).",
    (
        Setting("record", "-", "record a bag", True, kind="bool", read_only=True),
        Setting(
            "bag",
            "-",
            "bag directory (not given: flight_<YYYYmmdd_HHMMSS> in the working directory)",
            None,
            kind="str",
            read_only=True,
            unset="",
        ),
        Setting(
            "topics",
            "-",
            "topics to record (not given: every topic with a publisher, minus exclude_topics)",
            (),
            kind="str_array",
            read_only=True,
            unset=[""],
        ),
        Setting(
            "exclude_topics",
            "-",
            "topics never recorded (besides /parameter_events and /rosout)",
            (),
            kind="str_array",
            read_only=True,
            unset=[""],
        ),
        Setting(
            "discovery_period_s",
            "s",
            "wall time between two passes looking for new topics",
            0.5,
            min=0.01,
            max=3600.0,
            read_only=True,
        ),
        Setting(
            "flush_period_s",
            "s",
            "wall time between two flushes of the bag (what a SIGKILL may lose)",
            0.5,
            min=0.01,
            max=3600.0,
            read_only=True,
        ),
        Setting(
            "queue_depth",
            "-",
            "depth of each recording subscription's queue",
            1000,
            kind="int",
            min=1,
            max=1_000_000,
            read_only=True,
        ),
        Setting(
            "compression",
            "-",
            "per-chunk compression: " + " | ".join(COMPRESSION),
            _WRITER.compression,
            kind="str",
            choices=tuple(COMPRESSION),
            read_only=True,
        ),
        Setting(
            "max_file_mb",
            "MB",
            "split to a new file at this size; 0 = no size split (else at least 0.004096 MB)",
            _WRITER.max_file_bytes / 1e6,
            min=0.0,
            max=1.0e6,
            read_only=True,
        ),
        Setting(
            "max_file_duration_s",
            "s",
            "split to a new file once it spans this much log time; 0 = no duration split",
            _WRITER.max_file_duration_ns / 1e9,
            min=0.0,
            max=1.0e7,
            read_only=True,
        ),
        Setting(
            "deterministic",
            "-",
            "byte-identical bags from identical lockstep runs (requires use_sim_time)",
            _WRITER.deterministic,
            kind="bool",
            read_only=True,
        ),
        Setting(
            "vehicle",
            "-",
            "~/linearize: vehicle file stem under config/vehicles or a path",
            None,
            kind="str",
            unset="",
        ),
        Setting(
            "trim",
            "-",
            "~/linearize: nominal | current | a spec such as speed=230,altitude=12000,bank_deg=20",
            None,
            kind="str",
            unset="",
        ),
        # the forms are the control core's (flight_control.analysis.linear_report.FORMS), which
        # checks them per request: the plant core cannot import it
        Setting("form", "-", "~/linearize: full | etkin-lon | etkin-lat", "full", kind="str"),
        Setting(
            "state_topic",
            "-",
            "nav_msgs/Odometry topic of trim = current",
            "odom",
            kind="str",
            read_only=True,
        ),
        Setting(
            "actuators_topic",
            "-",
            "sensor_msgs/JointState actuator positions of trim = current",
            "actuators",
            kind="str",
            read_only=True,
        ),
    ),
)
