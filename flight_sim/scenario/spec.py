"""What a scenario file describes once validated: :class:`Scenario` and its :class:`ControllerSpec`
entries (see :mod:`flight_sim.scenario`; loaded by
:func:`flight_sim.scenario.loading.load_scenario`)."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from flight_sim.scenario.criteria import Criterion
from flight_sim.scenario.schedules import SetpointSpec
from flight_sim.settings import Setting, SettingGroup
from flight_sim.simulator_declarations import MODES, SIMULATOR

#: Upper bound of a scenario's duration [s] (a day of sim time).
MAX_DURATION_S = 86400.0
#: Longest scenario name: it becomes part of a directory name (``<name>_<stamp>_<pid>``).
MAX_NAME_LENGTH = 100
_NAME_CHARS = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.")


def check_name(name: str) -> str:
    """``name`` if it can be one path component of the run directory; else ValueError saying why.

    Allowed: 1..:data:`MAX_NAME_LENGTH` ASCII letters, digits, ``_``, ``-`` and ``.``, not
    starting with ``.`` or ``-`` (no ``..``, no hidden directory, no option-like name).  Checked
    before the name is joined to ``--log-dir`` (issue 18: ``name: ../../../../tmp/escaped`` wrote
    the run directory and bag outside it)."""
    if not isinstance(name, str) or not name:
        raise ValueError("must be a non-empty string")
    if len(name) > MAX_NAME_LENGTH:
        raise ValueError(f"is {len(name)} characters long (allowed: at most {MAX_NAME_LENGTH})")
    bad = sorted(set(name) - _NAME_CHARS)
    if bad:
        raise ValueError(
            f"{name[:MAX_NAME_LENGTH]!r} contains {''.join(bad)!r} (allowed: letters, digits, "
            "'_', '-', '.'; it names the run directory)"
        )
    if name[0] in ".-":
        raise ValueError(f"{name!r} must not start with '.' or '-' (it names the run directory)")
    return name


#: The scenario file's own top-level numbers (``fly --duration`` is made from ``duration_s``).
SCENARIO = SettingGroup(
    "scenario",
    "Top level of a scenario file (`config/scenarios/*.yaml`).",
    (
        Setting(
            "duration_s",
            "s",
            "sim time the run lasts",
            None,
            min=0.0,
            min_exclusive=True,
            max=MAX_DURATION_S,
        ),
        # the simulator's setting with a generous default: a dead node is seen by fly at once
        # (process poll)
        replace(SIMULATOR["lockstep_timeout_s"], default=30.0),
    ),
)


@dataclass(frozen=True)
class ControllerSpec:
    """A controller process of a scenario.

    Attributes
    ----------
    name : str             ROS node name (``__node:=``) and lockstep participant name
    executable : str       console script of this package (``roll_autopilot``); empty if
                           ``command``
    command : tuple        full argv of a user's controller (``--ros-args`` … is appended)
    parameters : tuple     ((name, value), …) ROS parameters (written to a params file)
    params_file : str      an extra ``--params-file`` (path; relative paths resolve under config/)
    lockstep : bool        the simulator waits for its answer each due frame (lockstep mode)
    lockstep_rate_hz : float  its answer rate (0 = every frame)
    remap : tuple          ((from, to), …) topic remappings
    """

    name: str
    executable: str = ""
    command: tuple[str, ...] = ()
    parameters: tuple[tuple[str, Any], ...] = ()
    params_file: str = ""
    lockstep: bool = True
    lockstep_rate_hz: float = 0.0
    remap: tuple[tuple[str, str], ...] = ()

    def __post_init__(self) -> None:
        if not self.name or not all(ch.isalnum() or ch == "_" for ch in self.name):
            raise ValueError(f"controller name {self.name!r} must be letters, digits and '_'")
        if bool(self.executable) == bool(self.command):
            raise ValueError(f"controller {self.name}: give exactly one of executable or command")

    @property
    def participant(self) -> str:
        """The simulator's ``lockstep_controllers`` entry."""
        return f"{self.name}@{self.lockstep_rate_hz:g}" if self.lockstep_rate_hz > 0 else self.name


@dataclass(frozen=True)
class Scenario:
    """A validated scenario file (see the module docstring and :func:`load_scenario`)."""

    name: str
    vehicle: str
    mode: str
    duration_s: float
    simulator_parameters: tuple[tuple[str, Any], ...]
    controllers: tuple[ControllerSpec, ...]
    setpoints: tuple[SetpointSpec, ...]
    criteria: tuple[Criterion, ...]
    logging: bool = False
    description: str = ""
    lockstep_timeout_s: float = SCENARIO["lockstep_timeout_s"].default
    source: str = ""

    def __post_init__(self) -> None:
        try:
            check_name(self.name)
        except ValueError as exc:
            raise ValueError(f"scenario name {exc}") from None
        if self.mode not in MODES:
            raise ValueError(f"mode {self.mode!r} is not one of {', '.join(MODES)}")
        SCENARIO.check(self)
        names = [c.name for c in self.controllers]
        if len(set(names)) != len(names) or "simulator" in names or "fly" in names:
            raise ValueError(f"controller names must be unique and not 'simulator'/'fly': {names}")
        sp = {s.name for s in self.setpoints}
        if len(sp) != len(self.setpoints):
            raise ValueError("setpoint names must be unique")
        for c in self.criteria:
            if c.setpoint and c.setpoint not in sp:
                raise ValueError(
                    f"criterion {c.name}: unknown setpoint {c.setpoint!r} (known: "
                    f"{', '.join(sorted(sp))})"
                )
            if c.setpoint:
                s = next(s for s in self.setpoints if s.name == c.setpoint)
                if not 0 <= c.component < s.schedule.size:
                    raise ValueError(
                        f"criterion {c.name}: component {c.component} out of range "
                        f"(allowed: [0, {s.schedule.size - 1}])"
                    )

    def with_duration(self, duration_s: float) -> Scenario:
        """A copy with another duration (``fly --duration``)."""
        return replace(self, duration_s=float(duration_s))

    def simulator_parameter(self, name: str, default: Any = None) -> Any:
        return dict(self.simulator_parameters).get(name, default)
