"""Quantity and unit of a recorded field, for axis labels of ``flight-analyze bag plot``.

The vocabulary is the one of docs/topics.md (the simulator's published topics, the controllers'
setpoint topics): a field is looked up by the topic's last name parts and the field path, then
by the entry name of a JointState (``position[alpha_rad]``: the unit suffix of the name), then by
the message type's standard fields (REP-103 units of nav_msgs/Odometry, sensor_msgs/Imu).
Unknown fields get their path and no unit, never a guessed one.
"""

from __future__ import annotations

import re

_XYZ = ("x", "y", "z")

# (topic without leading namespace, field path) -> (quantity, unit)
_TOPIC_FIELDS: dict[tuple[str, str], tuple[str, str]] = {
    **{
        ("aero/euler_ned", f"vector.{c}"): (q, "rad")
        for c, q in zip(_XYZ, ("roll angle φ", "pitch angle θ", "yaw angle ψ"), strict=True)
    },
    **{
        ("aero/rates_frd", f"vector.{c}"): (q, "rad/s")
        for c, q in zip(_XYZ, ("roll rate p", "pitch rate q", "yaw rate r"), strict=True)
    },
    ("setpoint/pitch", "data"): ("pitch setpoint θ_r", "rad"),
    ("setpoint/roll", "data"): ("roll setpoint φ_r", "rad"),
    ("setpoint/heading", "data"): ("heading setpoint ψ_r", "rad"),
    ("setpoint/yaw", "data"): ("yaw setpoint ψ_r", "rad"),
    ("setpoint/altitude", "data"): ("altitude setpoint h_r", "m"),
    ("setpoint/airspeed", "data"): ("airspeed setpoint V_r", "m/s"),
    **{
        ("setpoint/position", f"point.{c}"): (f"position setpoint {c} (frame: its frame_id)", "m")
        for c in _XYZ
    },
    ("clock", "clock.sec"): ("sim time", "s"),
}

# JointState entry names (aero/air_data, aero/state, actuators, rotors) -> (quantity, unit)
_NAMES: dict[str, tuple[str, str]] = {
    "elevator": ("elevator δe", "rad"),
    "aileron": ("aileron δa", "rad"),
    "rudder": ("rudder δr", "rad"),
    "throttle": ("throttle", "0..1"),
    "airspeed_mps": ("airspeed V", "m/s"),
    "alpha_rad": ("angle of attack α", "rad"),
    "beta_rad": ("sideslip β", "rad"),
    "mach": ("Mach number", "–"),
    "qbar_pa": ("dynamic pressure q̄", "Pa"),
    "altitude_m": ("altitude h", "m"),
    "gamma_rad": ("flight-path angle γ", "rad"),
    "chi_rad": ("course χ", "rad"),
}
_SUFFIX_UNITS = (
    ("_radps", "rad/s"),
    ("_mps2", "m/s²"),
    ("_mps", "m/s"),
    ("_rad", "rad"),
    ("_pa", "Pa"),
    ("_m", "m"),
)

# standard fields of message types, by path pattern -> (quantity template, unit)
_TYPE_FIELDS: tuple[tuple[str, str, str], ...] = (
    (r"pose\.pose\.position\.([xyz])", "position {0} (ENU)", "m"),
    (r"pose\.pose\.orientation\.([wxyz])", "quaternion {0} (ENU←FLU)", "–"),
    (r"twist\.twist\.linear\.([xyz])", "velocity {0} (FLU)", "m/s"),
    (r"twist\.twist\.angular\.([xyz])", "body rate {0} (FLU)", "rad/s"),
    (r"angular_velocity\.([xyz])", "angular rate {0} (FLU)", "rad/s"),
    (r"linear_acceleration\.([xyz])", "specific force {0} (FLU)", "m/s²"),
    (r"orientation\.([wxyz])", "quaternion {0}", "–"),
)


def quantity(topic: str, field: str) -> tuple[str, str]:
    """``(quantity, unit)`` of ``field`` on ``topic``; ``(field, "")`` when not known."""
    short = topic.strip("/")
    for (t, f), qu in _TOPIC_FIELDS.items():
        if f == field and (short == t or short.endswith("/" + t)):
            return qu
    m = re.fullmatch(r"(position|velocity|effort)\[([^\]]+)\]", field)
    if m:
        name = m.group(2)
        if name.startswith("rotor_") or name.startswith("omega_rotor"):
            return (f"rotor speed {name}", "rad/s")
        if name in _NAMES:
            return _NAMES[name]
        if name.startswith("applied_") and name[8:] in _NAMES:
            return _NAMES[name[8:]]
        for suffix, unit in _SUFFIX_UNITS:
            if name.endswith(suffix):
                return (name[: -len(suffix)], unit)
    for pattern, template, unit in _TYPE_FIELDS:
        m = re.fullmatch(pattern, field)
        if m:
            return (template.format(*m.groups()), unit)
    return (field, "")


def axis_label(pairs: list[tuple[str, str]]) -> str:
    """One y-axis label for several (quantity, unit): ``"roll angle φ [rad]"`` for one,
    ``"[rad]"``-joined quantities when they share a unit, else the units listed."""
    units = sorted({u for _, u in pairs if u})
    if len(pairs) == 1:
        q, u = pairs[0]
        return f"{q} [{u}]" if u else q
    if len(units) == 1 and all(u for _, u in pairs):
        names = ", ".join(q for q, _ in pairs)
        return f"{names} [{units[0]}]" if len(names) <= 40 else f"value [{units[0]}] (legend)"
    return "value [" + ", ".join(units) + "]" if units else "value"
