"""Loading and validating a scenario file (``config/scenarios/<name>.yaml``):
:func:`load_scenario`.

Every error is a :class:`flight_sim.config.ConfigError` naming the file, the key path and the
allowed range.
"""

import math
from pathlib import Path

from flight_sim.config import ConfigError, ConfigReader, config_dir, resolve
from flight_sim.earth_declarations import EARTH, EarthSettings
from flight_sim.environment.builder import EnvironmentSettings
from flight_sim.environment_declarations import ENVIRONMENT
from flight_sim.scenario.criteria import CRITERION_KINDS, Criterion
from flight_sim.scenario.schedules import (
    SEGMENT_KINDS,
    SETPOINT_TYPES,
    SIGNAL_INDEX,
    SIGNAL_NAMES,
    Schedule,
    Segment,
    SetpointSpec,
    is_angular,
)
from flight_sim.scenario.spec import MODES, SCENARIO, ControllerSpec, Scenario, check_name
from flight_sim.sensors.declarations import RUN as SENSOR_RUN
from flight_sim.simulator_declarations import INITIAL, RATE_HZ, SIMULATOR

#: simulator-section keys (node parameter names; declared in
#: :mod:`flight_sim.simulator_declarations`).
_SIM_KEYS = ("rate_hz", "command_timeout_s", "startup_timeout_s", "publish_every", "wind_ned_mps")
_IC_KEYS = (
    "airspeed_mps",
    "mach",
    "altitude_m",
    "bank_rad",
    "flight_path_rad",
    "heading_rad",
    "turn_rate_radps",
    "sideslip_rad",
    "load_factor",
    "throttle",
    "solve_for",
)


def _read_simulator(r):
    """The ``simulator`` section -> ((parameter, value), …) for the simulator node (values in the
    node parameters' units: degrees for the ``initial.*_deg`` angles)."""
    out = []
    for key in _SIM_KEYS:
        s = SIMULATOR[key]
        if s.present(r):
            v = s.read(r)
            out.append(
                (s.param, list(v) if isinstance(v, tuple) else v)
            )  # lists: the params file is YAML
    if r.has("initial"):
        ic = r.section("initial")
        kind = INITIAL["kind"]
        out.append((kind.param, kind.read(ic, kind.default)))
        for key in _IC_KEYS:
            s = INITIAL[key]
            if s.present(ic):
                out.append((s.param, s.read(ic, si=not s.param_in_file_units)))
        if ic.has("state"):
            v = ic.raw("state")
            if not isinstance(v, list) or not all(
                isinstance(e, (int, float)) and not isinstance(e, bool) for e in v
            ):
                raise ic.error("state", "must be a list of numbers (the plant state)")
            out.append(("initial.state", [float(e) for e in v]))
        ic.finish()
    return tuple(out)


def _read_earth(r):
    """The optional ``earth`` section -> ((``earth.<name>``, SI value), …) for the simulator node
    (:data:`flight_sim.earth_declarations.EARTH`; docs/earth.md)."""
    if not r.has("earth"):
        return ()
    sec = r.section("earth")
    values = EARTH.read(sec)
    sec.finish()
    try:
        EarthSettings(**values)
    except ValueError as exc:
        raise sec.error("gravity", str(exc)) from None
    return tuple((EARTH[name].param, value) for name, value in values.items())


def _read_environment(r):
    """The optional ``environment`` section -> ((``environment.<name>``, parameter value), …) for
    the simulator node (:data:`flight_sim.environment_declarations.ENVIRONMENT`;
    docs/environment.md)."""
    if not r.has("environment"):
        return ()
    sec = r.section("environment")
    values = ENVIRONMENT.read(sec)
    sec.finish()
    try:
        EnvironmentSettings.from_values(values)
    except ValueError as exc:
        raise sec.error("turbulence_model", str(exc)) from None
    return tuple(
        (ENVIRONMENT[name].param, list(v) if isinstance(v, tuple) else v)
        for name, v in values.items()
    )


def _read_sensors(r):
    """The optional ``sensors`` section -> ((``sensors.seed``, value),) for the simulator node
    (:data:`flight_sim.sensors.declarations.RUN`; docs/sensors.md)."""
    if not r.has("sensors"):
        return ()
    sec = r.section("sensors")
    values = SENSOR_RUN.read(sec)
    sec.finish()
    return tuple((SENSOR_RUN[name].param, v) for name, v in values.items())


def _param_value(r, key, value):
    ok = (bool, int, float, str)
    if isinstance(value, ok):
        return value
    if (
        isinstance(value, list)
        and value
        and all(isinstance(v, type(value[0])) for v in value)
        and isinstance(value[0], ok)
    ):
        return value
    raise r.error(
        key, f"must be a bool, number, string or a non-empty list of one of those, got {value!r}"
    )


def _read_controller(r):
    name = r.string("name", None) if r.has("name") else None
    exe = r.string("executable", "")
    cmd = r.raw("command", [])
    if not isinstance(cmd, list) or not all(isinstance(c, str) and c for c in cmd):
        raise r.error("command", "must be a list of non-empty strings (argv)")
    if bool(exe) == bool(cmd):
        raise r.error(
            "executable",
            "give exactly one of executable (a flight_stack executable) or command (argv)",
        )
    if exe and not all(ch.isalnum() or ch in "_-" for ch in exe):
        raise r.error(
            "executable", f"{exe!r} is not an executable name (letters, digits, '_', '-')"
        )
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
    rate = r.number(
        "lockstep_rate_hz", 0.0, min=0.0, max=RATE_HZ.max
    )  # at most the simulator's rate
    remap = r.section("remap", {})
    remaps = tuple((k, remap.string(k)) for k in sorted(remap.data))
    remap.finish()
    r.finish()
    try:
        return ControllerSpec(name, exe, tuple(cmd), pvals, pfile, lockstep, rate, remaps)
    except ValueError as exc:
        raise r.error("name", str(exc)) from None


def _read_components(r, key, n, angular_ok=True):
    """A value: a number (n == 1) or a list of n numbers; ``<key>_deg`` for angles (scalar
    only)."""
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
        if len(offsets) != n or not all(
            o is None or (isinstance(o, str) and o in SIGNAL_INDEX) for o in offsets
        ):
            raise r.error(
                "offset_from",
                f"must be {n} signal name(s) or null (signals: {', '.join(SIGNAL_NAMES)})",
            )
        offsets = tuple(o or "" for o in offsets)
    sched = _read_schedule(r, n)
    r.finish()
    return SetpointSpec(name, topic, mtype, sched, frame_id, offsets)


def _limit(r, key, signal):
    """A threshold in the signal's unit; for angular signals written ``<key>_deg``."""
    if is_angular(signal):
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
        raise r.error(
            "setpoint",
            f"unknown setpoint {setpoint!r} (known: {', '.join(sorted(setpoints)) or 'none'})",
        )
    n = setpoints[setpoint].schedule.size if setpoint else 1
    comp = r.raw("component", 0)
    if isinstance(comp, bool) or not isinstance(comp, int) or not 0 <= comp < n:
        raise r.error("component", f"{comp!r} out of range (allowed: integers 0..{n - 1})")
    at = r.number("at_s" if kind == "step" else "from_s", 0.0, min=0.0)
    until = r.number("until_s", min=0.0) if r.has("until_s") else math.inf
    kw = dict(
        name=name,
        kind=kind,
        signal=signal,
        setpoint=setpoint,
        component=comp,
        at_s=at,
        until_s=until,
    )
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


def load_scenario(name_or_path: str | Path) -> Scenario:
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
    try:
        check_name(name)
    except ValueError as exc:
        raise r.error("name", str(exc)) from None
    description = r.string("description", "")
    source = r.string("source", "")
    vehicle = r.string("vehicle")
    try:
        resolve(vehicle, "vehicles")
    except ConfigError as exc:
        raise r.error("vehicle", f"{vehicle!r}: {exc.reason}") from None
    mode = r.string("mode", "lockstep", choices=MODES)
    duration = SCENARIO["duration_s"].read(r)
    logging = r.boolean("logging", False)
    timeout = SCENARIO["lockstep_timeout_s"].read(r, Scenario.lockstep_timeout_s)
    sec = r.section("simulator", {})
    sim = _read_simulator(sec)
    sec.finish()
    sim += _read_earth(r)
    sim += _read_environment(r)
    sim += _read_sensors(r)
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
            raise ConfigError(
                path,
                f"controllers[{k}].name",
                f"{c.name!r} is used twice or reserved (simulator, fly, analysis)",
            )
        seen.add(c.name)
    r.finish()
    return Scenario(
        name=name,
        vehicle=vehicle,
        mode=mode,
        duration_s=duration,
        simulator_parameters=sim,
        controllers=tuple(controllers),
        setpoints=tuple(setpoints),
        criteria=tuple(criteria),
        logging=logging,
        description=description,
        lockstep_timeout_s=timeout,
        source=source,
    )


load = load_scenario
