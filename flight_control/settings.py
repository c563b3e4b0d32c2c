"""The control core's own settings: the controller nodes' parameters besides their gains (declared
with :mod:`flight_sim.settings`; no ROS import).

The gains are declared next to their dataclasses
(:data:`flight_control.autopilot.gains.GAIN_GROUPS`,
:data:`flight_control.quadrotor.design.TUNING`); the ROS descriptors are made from these
declarations by ``flight_ros.parameters.descriptor_from_setting``.
"""

from flight_sim.settings import Setting, SettingGroup

#: Controller loop rate on the sim clock: [1, 1000] Hz, the gains files' range.  The node allowed
#: 0.1-10,000 Hz, rates no gains file could hold; discrete gains are designed at the file's rate.
RATE_HZ = Setting(
    "rate_hz",
    "Hz",
    "controller loop rate on the sim clock (default: the gains file's)",
    100.0,
    min=1.0,
    max=1000.0,
    read_only=True,
)

CONTROLLER = SettingGroup(
    "controller nodes",
    "Parameters every controller node has (besides its gains `<section>.<field>`, SI units).",
    (
        Setting(
            "gains_file",
            "-",
            "gains file stem under config/gains or a path (initial gain values)",
            "b747_autopilot",
            kind="str",
            read_only=True,
        ),
        RATE_HZ,
        Setting(
            "participant_name",
            "-",
            "JointState header.frame_id of the answers (lockstep participant name; "
            "default: the node name)",
            None,
            kind="str",
            read_only=True,
        ),
        Setting("engaged", "-", "engaged at start", True, kind="bool", read_only=True),
        Setting(
            "wait_for_setpoint",
            "-",
            "answer only after every setpoint topic delivered a value",
            False,
            kind="bool",
            read_only=True,
        ),
        Setting(
            "state_timeout_s",
            "s",
            "wall time without a complete state sample after which the state is reported stale",
            1.0,
            min=0.01,
            max=3600.0,
            read_only=True,
        ),
    ),
)
