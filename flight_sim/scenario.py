"""Scenarios: what ``fly SCENARIO.yaml`` runs, the setpoint schedules it drives and the acceptance
criteria it checks.  Pure (no ROS import); the launcher is :mod:`flight_apps.fly`.

A scenario file (``config/scenarios/<name>.yaml``, loaded by :func:`load_scenario`) names

* the vehicle, the mode (``lockstep`` | ``realtime``), the duration [s] of sim time and the simulator's
  rate / initial condition (``simulator`` section; keys map onto the simulator node's parameters);
* the controller nodes to start (``controllers``): an executable of this package (``roll_autopilot`` …)
  or a full command (a user's own controller), its node name, ROS parameters, an optional params file,
  and whether the simulator waits for it in lockstep (``lockstep_rate_hz``);
* logging on/off (the ``analysis`` node records an MCAP bag; ``fly --log-dir`` also turns it on);
* the setpoint schedules (``setpoints``), one per setpoint topic;
* the acceptance criteria (``criteria``), evaluated on the samples the launcher records.

Signals
-------
The launcher records, per published frame (stamp t_k), the signals of :data:`SIGNAL_NAMES`: Euler angles
φ, θ, ψ of FRD w.r.t. NED [rad] and body rates p, q, r in FRD [rad/s] (from ``odom``: the values
``aero/euler_ned`` / ``aero/rates_frd`` carry), air data (``aero/air_data``: V_a [m/s], α, β [rad], Mach [-], q̄ [Pa], altitude [m],
γ, χ [rad]) and the NED position of the CG [m] (from ``odom``, ENU converted back to NED).  Names end in
their unit; thresholds of signals in radians are written in degrees in YAML (keys ending ``_deg``).

Schedules
---------
A schedule is a sequence of segments flown one after the other from t = 0, starting at ``initial``
(default 0).  Each segment lasts ``duration_s`` (the last one may omit it: it lasts to the end):

* ``hold``: keep the present value;
* ``step``: jump to ``value`` at the segment start and keep it;
* ``ramp``: go linearly from the present value to ``value`` over the segment;
* ``doublet``: ``+amplitude`` for the first half of the segment, ``−amplitude`` for the second half, then
  back to the value before the doublet (a zero-mean pulse pair, the classic identification input).

``offset_from`` (a signal name, or one per component for vector setpoints; ``null`` entries = none) makes
every value relative to that signal's value in the first recorded frame (t = 0), e.g. a pitch step of +2°
from the trim attitude or an altitude step of +100 m from the initial altitude.

Criteria
--------
* ``step``: a step of a setpoint component seen in a signal.  y0 = the signal at ``at_s``; the target =
  the setpoint in force just before ``until_s``.  Overshoot [%] = 100·max(0, max((y − y0)/(target − y0)) − 1) over
  [at_s, until_s]; settling time [s after at_s] = the end of the last excursion outside the band
  (``band`` absolute, or ``band_pct`` of |target − y0|, default 5 %); steady-state error = max |y − target|
  over the last ``final_window_s`` before ``until_s``.  The same definitions as MATLAB ``stepinfo``
  (SettlingTimeThreshold) and :func:`flight_control.offline.step_metrics`.
* ``max_abs``: max |y| (or max |y − y(t=0)| with ``relative: true``) over [from_s, until_s].
* ``track``: RMS and max of |y − setpoint| over [from_s, until_s].

A criterion whose window ends after the run (``--duration`` shortened it) is reported as *not evaluated*
and neither passes nor fails.
"""
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from flight_sim.config import ConfigError, ConfigReader, config_dir, resolve

MODES = ("lockstep", "realtime")

#: Recorded signals (columns of :class:`Recording`), with units.
SIGNAL_NAMES = ("phi_rad", "theta_rad", "psi_rad", "p_radps", "q_radps", "r_radps", "airspeed_mps",
                "alpha_rad", "beta_rad", "mach", "qbar_pa", "altitude_m", "gamma_rad", "chi_rad",
                "north_m", "east_m", "down_m")
SIGNAL_UNITS = ("rad", "rad", "rad", "rad/s", "rad/s", "rad/s", "m/s", "rad", "rad", "-", "Pa", "m", "rad",
                "rad", "m", "m", "m")
SIGNAL_INDEX = {name: i for i, name in enumerate(SIGNAL_NAMES)}

#: Setpoint message types the launcher can publish: name -> number of components.
SETPOINT_TYPES = {"float64": 1, "point": 3, "vector3": 3}
SEGMENT_KINDS = ("hold", "step", "ramp", "doublet")
CRITERION_KINDS = ("step", "max_abs", "track")

#: Upper bound of a scenario's duration [s] (a day of sim time).
MAX_DURATION_S = 86400.0


def _is_angular(signal):
    return signal.endswith("_rad") or signal.endswith("_radps")


# ----------------------------------------------------------------------------------------- schedules
@dataclass(frozen=True)
class Segment:
    """One schedule segment (see the module docstring).

    Attributes
    ----------
    kind : "hold" | "step" | "ramp" | "doublet"
    duration_s : float     length [s]; ``inf`` for an open last segment
    value : tuple          target of step/ramp (one entry per component, SI/radians)
    amplitude : tuple      doublet amplitude (one entry per component)
    """

    kind: str
    duration_s: float
    value: tuple = ()
    amplitude: tuple = ()

    def __post_init__(self):
        if self.kind not in SEGMENT_KINDS:
            raise ValueError(f"segment kind {self.kind!r} is not one of {', '.join(SEGMENT_KINDS)}")
        if not self.duration_s > 0.0:
            raise ValueError(f"segment duration_s must be > 0, got {self.duration_s!r}")
        if self.kind in ("step", "ramp") and not self.value:
            raise ValueError(f"a {self.kind} segment needs a value")
        if self.kind == "ramp" and math.isinf(self.duration_s):
            raise ValueError("a ramp segment needs a finite duration_s")
        if self.kind == "doublet" and (not self.amplitude or math.isinf(self.duration_s)):
            raise ValueError("a doublet segment needs an amplitude and a finite duration_s")


@dataclass(frozen=True)
class Schedule:
    """A piecewise setpoint history: ``initial`` then ``segments`` one after the other from t = 0.

    ``value_at(t_s)`` returns an array (n,) in SI/radians (without the run's offsets).
    """

    initial: tuple
    segments: tuple

    def __post_init__(self):
        n = len(self.initial)
        if n < 1:
            raise ValueError("schedule initial value must have at least one component")
        for k, seg in enumerate(self.segments):
            for name in ("value", "amplitude"):
                v = getattr(seg, name)
                if v and len(v) != n:
                    raise ValueError(f"segment {k}: {name} has {len(v)} components, the setpoint has {n}")
            if math.isinf(seg.duration_s) and k != len(self.segments) - 1:
                raise ValueError(f"segment {k}: only the last segment may omit duration_s")

    @property
    def size(self):
        return len(self.initial)

    @property
    def end_s(self):
        """End of the last finite segment [s] (``inf`` if the last is open)."""
        return float(sum(s.duration_s for s in self.segments))

    def value_at(self, t_s):
        """Setpoint at sim time ``t_s`` [s] (before t = 0: the initial value)."""
        v = np.array(self.initial, dtype=float)
        start = 0.0
        for seg in self.segments:
            end = start + seg.duration_s
            if t_s < start:
                break
            inside = t_s < end
            if seg.kind == "step":
                v = np.array(seg.value, dtype=float)
            elif seg.kind == "ramp":
                target = np.array(seg.value, dtype=float)
                if inside:
                    return v + (target - v) * ((t_s - start) / seg.duration_s)
                v = target
            elif seg.kind == "doublet" and inside:
                a = np.array(seg.amplitude, dtype=float)
                return v + a if t_s < start + 0.5 * seg.duration_s else v - a
            if inside:
                break
            start = end
        return v

    def values(self, t_s):
        """``value_at`` over an array of times: array (N, n)."""
        return np.array([self.value_at(t) for t in np.asarray(t_s, dtype=float)]).reshape(-1, self.size)


@dataclass(frozen=True)
class SetpointSpec:
    """A setpoint topic driven by the launcher.

    Attributes
    ----------
    name : str          id used by criteria
    topic : str         ROS topic (relative names resolve in the launcher's namespace)
    msg_type : str      "float64" (std_msgs/Float64) | "point" (geometry_msgs/PointStamped) |
                        "vector3" (geometry_msgs/Vector3Stamped)
    frame_id : str      header.frame_id of the stamped types (which frame the vector is in)
    schedule : Schedule values in SI/radians
    offset_from : tuple one signal name (or "") per component; see the module docstring
    """

    name: str
    topic: str
    msg_type: str
    schedule: Schedule
    frame_id: str = ""
    offset_from: tuple = ()

    def __post_init__(self):
        if self.msg_type not in SETPOINT_TYPES:
            raise ValueError(f"setpoint {self.name}: type {self.msg_type!r} is not one of {', '.join(SETPOINT_TYPES)}")
        n = SETPOINT_TYPES[self.msg_type]
        if self.schedule.size != n:
            raise ValueError(f"setpoint {self.name}: a {self.msg_type} setpoint has {n} components, "
                             f"the schedule has {self.schedule.size}")
        if self.offset_from and len(self.offset_from) != n:
            raise ValueError(f"setpoint {self.name}: offset_from needs {n} entries")
        for s in self.offset_from:
            if s and s not in SIGNAL_INDEX:
                raise ValueError(f"setpoint {self.name}: offset_from {s!r} is not a signal ({', '.join(SIGNAL_NAMES)})")

    def offsets(self, first_sample):
        """Offsets (n,) from the first recorded frame ``first_sample`` (array (len(SIGNAL_NAMES),))."""
        out = np.zeros(self.schedule.size)
        for i, s in enumerate(self.offset_from):
            if s:
                out[i] = first_sample[SIGNAL_INDEX[s]]
        return out

    def value_at(self, t_s, offsets):
        return self.schedule.value_at(t_s) + offsets


# ----------------------------------------------------------------------------------------- criteria
@dataclass(frozen=True)
class Criterion:
    """One acceptance criterion (see the module docstring).  Limits are ``None`` when not checked; all in
    the signal's SI unit (radians for angles)."""

    name: str
    kind: str
    signal: str
    setpoint: str = ""
    component: int = 0
    at_s: float = 0.0            # step time (step); window start (max_abs, track)
    until_s: float = math.inf    # window end; inf = end of the run
    band: float = None           # absolute settling band (step)
    band_pct: float = 5.0        # settling band in % of the step (step; used when band is None)
    final_window_s: float = 5.0  # steady-state window before until_s (step)
    relative: bool = False       # max_abs: relative to the value at t = 0
    overshoot_pct_max: float = None
    settling_time_s_max: float = None
    steady_state_error_max: float = None
    max_abs: float = None
    rms_error_max: float = None
    max_error_max: float = None

    def __post_init__(self):
        if self.kind not in CRITERION_KINDS:
            raise ValueError(f"criterion {self.name}: kind {self.kind!r} is not one of {', '.join(CRITERION_KINDS)}")
        if self.signal not in SIGNAL_INDEX:
            raise ValueError(f"criterion {self.name}: signal {self.signal!r} is not one of {', '.join(SIGNAL_NAMES)}")
        if self.kind in ("step", "track") and not self.setpoint:
            raise ValueError(f"criterion {self.name}: a {self.kind} criterion needs a setpoint")
        if not self.until_s > self.at_s:
            raise ValueError(f"criterion {self.name}: until_s {self.until_s} must be > at_s {self.at_s}")
        limits = {"step": ("overshoot_pct_max", "settling_time_s_max", "steady_state_error_max"),
                  "max_abs": ("max_abs",), "track": ("rms_error_max", "max_error_max")}[self.kind]
        if all(getattr(self, k) is None for k in limits):
            raise ValueError(f"criterion {self.name}: give at least one of {', '.join(limits)}")


@dataclass(frozen=True)
class Metric:
    """One evaluated figure of a criterion: ``value`` against ``limit`` (both in ``unit``; angles in
    degrees here, for the table).  ``passed`` is None when the criterion was not evaluated."""

    criterion: str
    metric: str
    value: float
    limit: float
    unit: str
    passed: object
    note: str = ""


@dataclass
class Recording:
    """Samples recorded by the launcher: ``t_s`` (N,) and ``data`` (N, len(SIGNAL_NAMES)), plus the raw
    13-entry rigid-body states ``x`` (N, 13) (NED/FRD, :mod:`flight_sim.rigid_body` layout)."""

    t_s: np.ndarray
    data: np.ndarray
    x: np.ndarray = field(default=None)

    def __post_init__(self):
        self.t_s = np.asarray(self.t_s, dtype=float)
        self.data = np.asarray(self.data, dtype=float).reshape(-1, len(SIGNAL_NAMES))
        if self.data.shape[0] != self.t_s.size:
            raise ValueError(f"Recording: {self.t_s.size} times but {self.data.shape[0]} rows")

    def signal(self, name):
        return self.data[:, SIGNAL_INDEX[name]]

    @property
    def end_s(self):
        return float(self.t_s[-1]) if self.t_s.size else 0.0


def _display(signal, value):
    """(value, unit) for the table: radians shown in degrees."""
    if value is None:
        return None, ""
    if signal.endswith("_radps"):
        return math.degrees(value), "deg/s"
    if signal.endswith("_rad"):
        return math.degrees(value), "deg"
    return value, SIGNAL_UNITS[SIGNAL_INDEX[signal]]


def step_metrics(t_s, y, y0, target, band):
    """Overshoot [%], settling time [s from t_s[0]] of a step from ``y0`` to ``target``.

    Settling time: end of the last sample outside ``|y − target| <= band`` (0 if always inside, inf if
    outside at the last sample).  Overshoot: 100·max(0, max((y − y0)/(target − y0)) − 1).
    """
    t = np.asarray(t_s, dtype=float)
    y = np.asarray(y, dtype=float)
    amp = target - y0
    overshoot = 0.0 if amp == 0.0 else max(0.0, 100.0 * (float(np.max((y - y0) / amp)) - 1.0))
    outside = np.nonzero(np.abs(y - target) > band)[0]
    if outside.size == 0:
        settle = 0.0
    elif outside[-1] == y.size - 1:
        settle = math.inf
    else:
        settle = float(t[outside[-1] + 1] - t[0])
    return overshoot, settle


def evaluate(scenario, rec, offsets=None):
    """Evaluate every criterion of ``scenario`` on ``rec``; returns a list of :class:`Metric`.

    ``offsets``: setpoint name -> offsets array (default: computed from the first recorded sample).
    """
    by_name = {s.name: s for s in scenario.setpoints}
    if offsets is None:
        offsets = {s.name: s.offsets(rec.data[0]) if rec.t_s.size else np.zeros(s.schedule.size)
                   for s in scenario.setpoints}
    eps = 1e-9
    out = []
    for c in scenario.criteria:
        until = scenario.duration_s if math.isinf(c.until_s) else c.until_s
        y_all = rec.signal(c.signal)

        def metric(label, value, limit, unit_signal=c.signal, skipped=False, note=""):
            if unit_signal in ("pct", "s"):
                dv, dl, unit = value, limit, {"pct": "%", "s": "s"}[unit_signal]
            else:
                dv, unit = _display(unit_signal, value)
                dl, _ = _display(unit_signal, limit)
            passed = None if skipped else bool(value <= limit)
            out.append(Metric(c.name, label, dv, dl, unit, passed, note))

        limits_of = {"step": (("overshoot", c.overshoot_pct_max, "pct"), ("settling_time", c.settling_time_s_max, "s"),
                              ("steady_state_error", c.steady_state_error_max, c.signal)),
                     "max_abs": (("max_abs", c.max_abs, c.signal),),
                     "track": (("rms_error", c.rms_error_max, c.signal), ("max_error", c.max_error_max, c.signal))}[c.kind]
        if rec.t_s.size == 0 or rec.end_s + eps < until:
            for label, limit, unit_signal in limits_of:
                if limit is not None:
                    metric(label, math.nan, limit, unit_signal, skipped=True, note="not evaluated: run ended at "
                           f"{rec.end_s:.2f} s before the window end {until:.2f} s")
            continue
        win = (rec.t_s >= c.at_s - eps) & (rec.t_s <= until + eps)
        t, y = rec.t_s[win], y_all[win]
        if c.kind == "max_abs":
            ref = y_all[0] if c.relative else 0.0
            metric("max_abs", float(np.max(np.abs(y - ref))), c.max_abs)
            continue
        sp = by_name[c.setpoint]
        r = sp.schedule.values(t)[:, c.component] + offsets[sp.name][c.component]
        if c.kind == "track":
            e = np.abs(y - r)
            if c.rms_error_max is not None:
                metric("rms_error", float(np.sqrt(np.mean(e * e))), c.rms_error_max)
            if c.max_error_max is not None:
                metric("max_error", float(np.max(e)), c.max_error_max)
            continue
        y0 = float(y[0])
        # the value in force just before the window end (a next step may start exactly at until_s)
        target = float(sp.schedule.value_at(until - 1e-6)[c.component] + offsets[sp.name][c.component])
        amp = abs(target - y0)
        band = c.band if c.band is not None else 0.01 * c.band_pct * amp
        over, settle = step_metrics(t, y, y0, target, band)
        if c.overshoot_pct_max is not None:
            metric("overshoot", over, c.overshoot_pct_max, "pct")
        if c.settling_time_s_max is not None:
            dband, bunit = _display(c.signal, band)
            metric("settling_time", settle, c.settling_time_s_max, "s", note=f"band ±{dband:.3g} {bunit}")
        if c.steady_state_error_max is not None:
            tail = t >= until - c.final_window_s - eps
            metric("steady_state_error", float(np.max(np.abs(y[tail] - target))), c.steady_state_error_max,
                   note=f"last {c.final_window_s:g} s")
    return out


def all_passed(metrics):
    """True when no evaluated metric failed (not-evaluated metrics do not count)."""
    return all(m.passed is not False for m in metrics)


def format_table(metrics, title=""):
    """The tracking-metrics table (text), one row per metric."""
    head = ("criterion", "metric", "value", "limit", "unit", "result")
    rows = []
    for m in metrics:
        val = "n/a" if m.value is None or (isinstance(m.value, float) and math.isnan(m.value)) else f"{m.value:.4g}"
        lim = "" if m.limit is None else f"<= {m.limit:.4g}"
        res = {True: "PASS", False: "FAIL", None: "SKIP"}[m.passed]
        rows.append((m.criterion, m.metric + (f" ({m.note})" if m.note else ""), val, lim, m.unit, res))
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(head)]
    lines = [title] if title else []
    lines.append("  ".join(h.ljust(w) for h, w in zip(head, widths)))
    lines.append("  ".join("-" * w for w in widths))
    lines += ["  ".join(c.ljust(w) for c, w in zip(r, widths)) for r in rows]
    if not rows:
        lines.append("(no acceptance criteria)")
    return "\n".join(lines)


# ----------------------------------------------------------------------------------------- scenario
@dataclass(frozen=True)
class ControllerSpec:
    """A controller process of a scenario.

    Attributes
    ----------
    name : str             ROS node name (``__node:=``) and lockstep participant name
    executable : str       console script of this package (``roll_autopilot``); empty if ``command``
    command : tuple        full argv of a user's controller (``--ros-args`` … is appended)
    parameters : tuple     ((name, value), …) ROS parameters (written to a params file)
    params_file : str      an extra ``--params-file`` (path; relative paths resolve under config/)
    lockstep : bool        the simulator waits for its answer each due frame (lockstep mode)
    lockstep_rate_hz : float  its answer rate (0 = every frame)
    remap : tuple          ((from, to), …) topic remappings
    """

    name: str
    executable: str = ""
    command: tuple = ()
    parameters: tuple = ()
    params_file: str = ""
    lockstep: bool = True
    lockstep_rate_hz: float = 0.0
    remap: tuple = ()

    def __post_init__(self):
        if not self.name or not all(ch.isalnum() or ch == "_" for ch in self.name):
            raise ValueError(f"controller name {self.name!r} must be letters, digits and '_'")
        if bool(self.executable) == bool(self.command):
            raise ValueError(f"controller {self.name}: give exactly one of executable or command")

    @property
    def participant(self):
        """The simulator's ``lockstep_controllers`` entry."""
        return f"{self.name}@{self.lockstep_rate_hz:g}" if self.lockstep_rate_hz > 0 else self.name


@dataclass(frozen=True)
class Scenario:
    """A validated scenario file (see the module docstring and :func:`load_scenario`)."""

    name: str
    vehicle: str
    mode: str
    duration_s: float
    simulator_parameters: tuple
    controllers: tuple
    setpoints: tuple
    criteria: tuple
    logging: bool = False
    description: str = ""
    lockstep_timeout_s: float = 30.0   # generous: a dead node is seen by fly at once (process poll)
    source: str = ""

    def __post_init__(self):
        if self.mode not in MODES:
            raise ValueError(f"mode {self.mode!r} is not one of {', '.join(MODES)}")
        if not 0.0 < self.duration_s <= MAX_DURATION_S:
            raise ValueError(f"duration_s {self.duration_s!r} out of range (allowed: (0, {MAX_DURATION_S:g}])")
        names = [c.name for c in self.controllers]
        if len(set(names)) != len(names) or "simulator" in names or "fly" in names:
            raise ValueError(f"controller names must be unique and not 'simulator'/'fly': {names}")
        sp = {s.name for s in self.setpoints}
        if len(sp) != len(self.setpoints):
            raise ValueError("setpoint names must be unique")
        for c in self.criteria:
            if c.setpoint and c.setpoint not in sp:
                raise ValueError(f"criterion {c.name}: unknown setpoint {c.setpoint!r} (known: {', '.join(sorted(sp))})")
            if c.setpoint:
                s = next(s for s in self.setpoints if s.name == c.setpoint)
                if not 0 <= c.component < s.schedule.size:
                    raise ValueError(f"criterion {c.name}: component {c.component} out of range "
                                     f"(allowed: [0, {s.schedule.size - 1}])")

    def with_duration(self, duration_s):
        """A copy with another duration (``fly --duration``)."""
        from dataclasses import replace
        return replace(self, duration_s=float(duration_s))

    def simulator_parameter(self, name, default=None):
        return dict(self.simulator_parameters).get(name, default)


#: simulator-section keys -> simulator node parameters (the node's names).
_SIM_NUMBER_KEYS = {"rate_hz": (1.0, 10000.0), "command_timeout_s": (0.001, 3600.0),
                    "startup_timeout_s": (0.001, 3600.0)}
_IC_KEYS = ("airspeed_mps", "mach", "altitude_m")
_IC_ANGLES = {"bank": (-80.0, 80.0), "flight_path": (-30.0, 30.0), "heading": (-360.0, 360.0)}


def _read_simulator(r):
    """The ``simulator`` section -> ((parameter, value), …) for the simulator node."""
    out = []
    for key, (lo, hi) in _SIM_NUMBER_KEYS.items():
        if r.has(key):
            out.append((key, r.number(key, min=lo, max=hi)))
    if r.has("publish_every"):
        v = r.raw("publish_every")
        if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= 1000:
            raise r.error("publish_every", f"must be an integer, got {v!r} (allowed: [1, 1000])")
        out.append(("publish_every", v))
    if r.has("wind_ned_mps"):
        out.append(("wind_ned_mps", r.vector("wind_ned_mps", 3)))
    if r.has("initial"):
        ic = r.section("initial")
        kind = ic.string("kind", "trim", choices=("trim", "state"))
        out.append(("initial.kind", kind))
        for key in _IC_KEYS:
            if ic.has(key):
                out.append((f"initial.{key}", ic.number(key, min=0.0, min_exclusive=key != "altitude_m",
                                                        max=30000.0 if key == "altitude_m" else 5000.0)))
        for key, (lo, hi) in _IC_ANGLES.items():
            if ic.has(f"{key}_deg"):
                out.append((f"initial.{key}_deg", ic.number(f"{key}_deg", min=lo, max=hi)))
        if ic.has("state"):
            v = ic.raw("state")
            if not isinstance(v, list) or not all(isinstance(e, (int, float)) and not isinstance(e, bool) for e in v):
                raise ic.error("state", "must be a list of numbers (the plant state)")
            out.append(("initial.state", [float(e) for e in v]))
        ic.finish()
    return tuple(out)


def _param_value(r, key, value):
    ok = (bool, int, float, str)
    if isinstance(value, ok):
        return value
    if isinstance(value, list) and value and all(isinstance(v, type(value[0])) for v in value) \
            and isinstance(value[0], ok):
        return value
    raise r.error(key, f"must be a bool, number, string or a non-empty list of one of those, got {value!r}")


def _read_controller(r):
    name = r.string("name", None) if r.has("name") else None
    exe = r.string("executable", "")
    cmd = r.raw("command", [])
    if not isinstance(cmd, list) or not all(isinstance(c, str) and c for c in cmd):
        raise r.error("command", "must be a list of non-empty strings (argv)")
    if bool(exe) == bool(cmd):
        raise r.error("executable", "give exactly one of executable (a flight_stack executable) or command (argv)")
    if exe and not all(ch.isalnum() or ch in "_-" for ch in exe):
        raise r.error("executable", f"{exe!r} is not an executable name (letters, digits, '_', '-')")
    name = name or exe or Path(cmd[0]).stem
    params = r.section("parameters", {})
    pvals = tuple((k, _param_value(params, k, params.raw(k))) for k in sorted(params.data))
    params.finish()
    pfile = r.string("params_file", "")
    if pfile:
        p = Path(pfile)
        if not p.is_absolute():
            p = config_dir() / p
        if not p.exists():
            raise r.error("params_file", f"file not found: {p}")
        pfile = str(p)
    lockstep = r.boolean("lockstep", True)
    rate = r.number("lockstep_rate_hz", 0.0, min=0.0, max=10000.0)
    remap = r.section("remap", {})
    remaps = tuple((k, remap.string(k)) for k in sorted(remap.data))
    remap.finish()
    r.finish()
    try:
        return ControllerSpec(name, exe, tuple(cmd), pvals, pfile, lockstep, rate, remaps)
    except ValueError as exc:
        raise r.error("name", str(exc)) from None


def _read_components(r, key, n, angular_ok=True):
    """A value: a number (n == 1) or a list of n numbers; ``<key>_deg`` for angles (scalar only)."""
    if n == 1:
        if angular_ok and (r.has(f"{key}_deg") or r.has(f"{key}_rad")):
            return (r.angle(key),)
        return (r.number(key),)
    return tuple(r.vector(key, n))


def _read_schedule(r, n):
    initial = (0.0,) * n
    if r.has("initial") or r.has("initial_deg") or r.has("initial_rad"):
        initial = _read_components(r, "initial", n)
    raw = r.raw("schedule")
    if not isinstance(raw, list) or not raw:
        raise r.error("schedule", "must be a non-empty list of segments")
    segs = []
    for k, item in enumerate(raw):
        s = ConfigReader(item, r.file, r.key(f"schedule[{k}]"))
        kind = s.string("kind", choices=SEGMENT_KINDS)
        last = k == len(raw) - 1
        if s.has("duration_s"):
            dur = s.number("duration_s", min=0.0, min_exclusive=True)
        elif last:
            dur = math.inf
        else:
            raise s.error("duration_s", "missing required key (only the last segment may omit it)")
        value = amplitude = ()
        if kind in ("step", "ramp"):
            value = _read_components(s, "value", n)
        if kind == "doublet":
            amplitude = _read_components(s, "amplitude", n)
        s.finish()
        try:
            segs.append(Segment(kind, dur, value, amplitude))
        except ValueError as exc:
            raise s.error("kind", str(exc)) from None
    return Schedule(initial, tuple(segs))


def _read_setpoint(r):
    name = r.string("name")
    topic = r.string("topic")
    if not topic or any(ch.isspace() for ch in topic):
        raise r.error("topic", f"{topic!r} is not a topic name")
    mtype = r.string("type", "float64", choices=tuple(SETPOINT_TYPES))
    n = SETPOINT_TYPES[mtype]
    frame_id = r.string("frame_id", "")
    off = r.raw("offset_from", None)
    if off is None:
        offsets = ()
    else:
        offsets = (off,) if isinstance(off, str) else tuple(off)
        if len(offsets) != n or not all(o is None or (isinstance(o, str) and o in SIGNAL_INDEX) for o in offsets):
            raise r.error("offset_from", f"must be {n} signal name(s) or null (signals: {', '.join(SIGNAL_NAMES)})")
        offsets = tuple(o or "" for o in offsets)
    sched = _read_schedule(r, n)
    r.finish()
    return SetpointSpec(name, topic, mtype, sched, frame_id, offsets)


def _limit(r, key, signal):
    """A threshold in the signal's unit; for angular signals written ``<key>_deg``."""
    if _is_angular(signal):
        if r.has(f"{key}_deg") or r.has(f"{key}_rad"):
            return r.angle(key, min_deg=0.0)
        if r.has(key):
            raise r.error(key, f"signal {signal} is an angle: write {key}_deg")
        return None
    return r.number(key, None, min=0.0)


def _read_criterion(r, setpoints):
    name = r.string("name")
    kind = r.string("kind", choices=CRITERION_KINDS)
    signal = r.string("signal", choices=SIGNAL_NAMES)
    setpoint = r.string("setpoint", "")
    if setpoint and setpoint not in setpoints:
        raise r.error("setpoint", f"unknown setpoint {setpoint!r} (known: {', '.join(sorted(setpoints)) or 'none'})")
    n = setpoints[setpoint].schedule.size if setpoint else 1
    comp = r.raw("component", 0)
    if isinstance(comp, bool) or not isinstance(comp, int) or not 0 <= comp < n:
        raise r.error("component", f"{comp!r} out of range (allowed: integers 0..{n - 1})")
    at = r.number("at_s" if kind == "step" else "from_s", 0.0, min=0.0)
    until = r.number("until_s", min=0.0) if r.has("until_s") else math.inf
    kw = dict(name=name, kind=kind, signal=signal, setpoint=setpoint, component=comp, at_s=at, until_s=until)
    if kind == "step":
        kw["band"] = _limit(r, "band", signal)
        kw["band_pct"] = r.number("band_pct", 5.0, min=0.0, max=100.0, min_exclusive=True)
        kw["final_window_s"] = r.number("final_window_s", 5.0, min=0.0, min_exclusive=True)
        kw["overshoot_pct_max"] = r.number("overshoot_pct_max", None, min=0.0)
        kw["settling_time_s_max"] = r.number("settling_time_s_max", None, min=0.0)
        kw["steady_state_error_max"] = _limit(r, "steady_state_error_max", signal)
    elif kind == "max_abs":
        kw["relative"] = r.boolean("relative", False)
        kw["max_abs"] = _limit(r, "max_abs", signal)
    else:
        kw["rms_error_max"] = _limit(r, "rms_error_max", signal)
        kw["max_error_max"] = _limit(r, "max_error_max", signal)
    r.finish()
    try:
        return Criterion(**kw)
    except ValueError as exc:
        raise r.error("kind", str(exc)) from None


def _list(r, key):
    """An optional list (missing or null = empty)."""
    raw = r.raw(key, None)
    if raw is None:
        return []
    if not isinstance(raw, list):
        raise r.error(key, "must be a list")
    return raw


def load_scenario(name_or_path):
    """Load and validate a scenario file (stem under ``config/scenarios/`` or a path).

    Returns
    -------
    Scenario

    Raises
    ------
    ConfigError
        naming the file, the key path (``criteria[1].overshoot_pct_max``) and the allowed range.
    """
    path = resolve(name_or_path, "scenarios")
    r = ConfigReader.from_file(path)
    name = r.string("name", Path(path).stem)
    description = r.string("description", "")
    source = r.string("source", "")
    vehicle = r.string("vehicle")
    try:
        resolve(vehicle, "vehicles")
    except ConfigError as exc:
        raise r.error("vehicle", f"{vehicle!r}: {exc.reason}") from None
    mode = r.string("mode", "lockstep", choices=MODES)
    duration = r.number("duration_s", min=0.0, max=MAX_DURATION_S, min_exclusive=True)
    logging = r.boolean("logging", False)
    timeout = r.number("lockstep_timeout_s", Scenario.lockstep_timeout_s, min=0.001, max=600.0)
    sec = r.section("simulator", {})
    sim = _read_simulator(sec)
    sec.finish()
    controllers = []
    for k, item in enumerate(_list(r, "controllers")):
        controllers.append(_read_controller(ConfigReader(item, path, f"controllers[{k}]")))
    setpoints = []
    for k, item in enumerate(_list(r, "setpoints")):
        setpoints.append(_read_setpoint(ConfigReader(item, path, f"setpoints[{k}]")))
    by_name = {}
    for k, s in enumerate(setpoints):
        if s.name in by_name:
            raise ConfigError(path, f"setpoints[{k}].name", f"duplicate setpoint name {s.name!r}")
        by_name[s.name] = s
    criteria = []
    for k, item in enumerate(_list(r, "criteria")):
        criteria.append(_read_criterion(ConfigReader(item, path, f"criteria[{k}]"), by_name))
    seen = set()
    for k, c in enumerate(controllers):
        if c.name in seen or c.name in ("simulator", "fly", "analysis"):
            raise ConfigError(path, f"controllers[{k}].name", f"{c.name!r} is used twice or reserved "
                              "(simulator, fly, analysis)")
        seen.add(c.name)
    r.finish()
    return Scenario(name=name, vehicle=vehicle, mode=mode, duration_s=duration, simulator_parameters=sim,
                    controllers=tuple(controllers), setpoints=tuple(setpoints), criteria=tuple(criteria),
                    logging=logging, description=description, lockstep_timeout_s=timeout, source=source)


load = load_scenario

__all__ = ["load_scenario", "Scenario", "ControllerSpec", "SetpointSpec", "Schedule", "Segment", "Criterion",
           "Metric", "Recording", "evaluate", "all_passed", "format_table", "step_metrics", "SIGNAL_NAMES",
           "SIGNAL_UNITS", "SETPOINT_TYPES"]
