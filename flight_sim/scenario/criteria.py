"""Acceptance criteria of a scenario, evaluated on the launcher's recording (see
:mod:`flight_sim.scenario`).

Criteria
--------
* ``step``: a step of a setpoint component seen in a signal.  y0 = the signal at ``at_s``; the
  target = the setpoint in force just before ``until_s``.  Overshoot [%] = 100·max(0, max((y −
  y0)/(target − y0)) − 1) over [at_s, until_s]; settling time [s after at_s] = the end of the last
  excursion outside the band (``band`` absolute, or ``band_pct`` of |target − y0|, default 5 %);
  steady-state error = max |y − target| over the last ``final_window_s`` before ``until_s``.  The
  same definitions as MATLAB ``stepinfo`` (SettlingTimeThreshold) and
  :func:`flight_control.offline.step_metrics`.
* ``max_abs``: max |y| (or max |y − y(t=0)| with ``relative: true``) over [from_s, until_s].
* ``track``: RMS and max of |y − setpoint| over [from_s, until_s].

A criterion whose window ends after the run (``--duration`` shortened it) is reported as *not
evaluated* and neither passes nor fails.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
import numpy.typing as npt

from flight_sim.scenario.schedules import SIGNAL_INDEX, SIGNAL_NAMES, SIGNAL_UNITS, SetpointSpec

CRITERION_KINDS = ("step", "max_abs", "track")


@dataclass(frozen=True)
class Criterion:
    """One acceptance criterion (see the module docstring).  Limits are ``None`` when not checked;
    all in the signal's SI unit (radians for angles)."""

    name: str
    kind: str
    signal: str
    setpoint: str = ""
    component: int = 0
    at_s: float = 0.0  # step time (step); window start (max_abs, track)
    until_s: float = math.inf  # window end; inf = end of the run
    band: float | None = None  # absolute settling band (step)
    band_pct: float = 5.0  # settling band in % of the step (step; used when band is None)
    final_window_s: float = 5.0  # steady-state window before until_s (step)
    relative: bool = False  # max_abs: relative to the value at t = 0
    overshoot_pct_max: float | None = None
    settling_time_s_max: float | None = None
    steady_state_error_max: float | None = None
    max_abs: float | None = None
    rms_error_max: float | None = None
    max_error_max: float | None = None

    def __post_init__(self) -> None:
        if self.kind not in CRITERION_KINDS:
            raise ValueError(
                f"criterion {self.name}: kind {self.kind!r} is not one of "
                f"{', '.join(CRITERION_KINDS)}"
            )
        if self.signal not in SIGNAL_INDEX:
            raise ValueError(
                f"criterion {self.name}: signal {self.signal!r} is not one of "
                f"{', '.join(SIGNAL_NAMES)}"
            )
        if self.kind in ("step", "track") and not self.setpoint:
            raise ValueError(f"criterion {self.name}: a {self.kind} criterion needs a setpoint")
        if not self.until_s > self.at_s:
            raise ValueError(
                f"criterion {self.name}: until_s {self.until_s} must be > at_s {self.at_s}"
            )
        limits = {
            "step": ("overshoot_pct_max", "settling_time_s_max", "steady_state_error_max"),
            "max_abs": ("max_abs",),
            "track": ("rms_error_max", "max_error_max"),
        }[self.kind]
        if all(getattr(self, k) is None for k in limits):
            raise ValueError(f"criterion {self.name}: give at least one of {', '.join(limits)}")


@dataclass(frozen=True)
class Metric:
    """One evaluated figure of a criterion: ``value`` against ``limit`` (both in ``unit``; angles
    in degrees here, for the table).  ``passed`` is None when the criterion was not evaluated."""

    criterion: str
    metric: str
    value: float | None
    limit: float | None
    unit: str
    passed: bool | None
    note: str = ""


@dataclass
class Recording:
    """Samples recorded by the launcher: ``t_s`` (N,) and ``data`` (N, len(SIGNAL_NAMES)), plus the
    raw 13-entry rigid-body states ``x`` (N, 13) (NED/FRD, :mod:`flight_sim.rigid_body` layout) and
    the commands the plant applied, ``inputs`` (N, len(input_names)) in the plant's input units
    (radians for surfaces, throttle fraction, rotor speed [rad/s]), named ``input_names``."""

    t_s: npt.NDArray[np.float64]
    data: npt.NDArray[np.float64]
    x: npt.NDArray[np.float64] | None = field(default=None)
    inputs: npt.NDArray[np.float64] | None = field(default=None)
    input_names: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        self.t_s = np.asarray(self.t_s, dtype=float)
        self.data = np.asarray(self.data, dtype=float).reshape(-1, len(SIGNAL_NAMES))
        if self.data.shape[0] != self.t_s.size:
            raise ValueError(f"Recording: {self.t_s.size} times but {self.data.shape[0]} rows")
        if self.inputs is not None:
            self.inputs = np.asarray(self.inputs, dtype=float).reshape(
                self.t_s.size, len(self.input_names)
            )

    def signal(self, name: str) -> npt.NDArray[np.float64]:
        return self.data[:, SIGNAL_INDEX[name]]

    @property
    def end_s(self) -> float:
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


def step_metrics(
    t_s: npt.ArrayLike, y: npt.ArrayLike, y0: float, target: float, band: float
) -> tuple[float, float]:
    """Overshoot [%], settling time [s from t_s[0]] of a step from ``y0`` to ``target``.

    Settling time: end of the last sample outside ``|y − target| <= band`` (0 if always inside, inf
    if outside at the last sample).  Overshoot: 100·max(0, max((y − y0)/(target − y0)) − 1).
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


class ScenarioLike(Protocol):
    """What :func:`evaluate` reads of a :class:`flight_sim.scenario.spec.Scenario` (not imported:
    ``spec`` holds criteria, so importing it here would make a cycle)."""

    @property
    def duration_s(self) -> float: ...

    @property
    def setpoints(self) -> Sequence[SetpointSpec]: ...

    @property
    def criteria(self) -> Sequence[Criterion]: ...


def step_reference(
    c: Criterion,
    setpoint: SetpointSpec,
    offsets: npt.NDArray[np.float64],
    y0: float,
    until_s: float,
) -> tuple[float, float, float]:
    """``(y0, target, band)`` of a step criterion (the module docstring's definitions): the
    target is the setpoint component in force just before ``until_s`` (a next step may start
    exactly there), the band ``c.band`` or ``band_pct`` of |target − y0|; signal units."""
    target = float(setpoint.schedule.value_at(until_s - 1e-6)[c.component] + offsets[c.component])
    band = c.band if c.band is not None else 0.01 * c.band_pct * abs(target - y0)
    return y0, target, band


def window_end(scenario: ScenarioLike, c: Criterion) -> float:
    """End of a criterion's window [s]: ``until_s``, or the scenario's duration when open."""
    return scenario.duration_s if math.isinf(c.until_s) else c.until_s


def evaluate(
    scenario: ScenarioLike,
    rec: Recording,
    offsets: Mapping[str, npt.NDArray[np.float64]] | None = None,
) -> list[Metric]:
    """Evaluate every criterion of ``scenario`` on ``rec``; returns a list of :class:`Metric`.

    ``offsets``: setpoint name -> offsets array (default: computed from the first recorded sample).
    """
    by_name = {s.name: s for s in scenario.setpoints}
    if offsets is None:
        offsets = {
            s.name: s.offsets(rec.data[0]) if rec.t_s.size else np.zeros(s.schedule.size)
            for s in scenario.setpoints
        }
    eps = 1e-9
    out = []
    for c in scenario.criteria:
        until = window_end(scenario, c)
        y_all = rec.signal(c.signal)

        def metric(label, value, limit, unit_signal=c.signal, skipped=False, note="", crit=c):
            if unit_signal in ("pct", "s"):
                dv, dl, unit = value, limit, {"pct": "%", "s": "s"}[unit_signal]
            else:
                dv, unit = _display(unit_signal, value)
                dl, _ = _display(unit_signal, limit)
            passed = None if skipped else bool(value <= limit)
            out.append(Metric(crit.name, label, dv, dl, unit, passed, note))

        limits_of = {
            "step": (
                ("overshoot", c.overshoot_pct_max, "pct"),
                ("settling_time", c.settling_time_s_max, "s"),
                ("steady_state_error", c.steady_state_error_max, c.signal),
            ),
            "max_abs": (("max_abs", c.max_abs, c.signal),),
            "track": (
                ("rms_error", c.rms_error_max, c.signal),
                ("max_error", c.max_error_max, c.signal),
            ),
        }[c.kind]
        if rec.t_s.size == 0 or rec.end_s + eps < until:
            for label, limit, unit_signal in limits_of:
                if limit is not None:
                    metric(
                        label,
                        math.nan,
                        limit,
                        unit_signal,
                        skipped=True,
                        note="not evaluated: run ended at "
                        f"{rec.end_s:.2f} s before the window end {until:.2f} s",
                    )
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
        y0, target, band = step_reference(c, sp, offsets[sp.name], float(y[0]), until)
        over, settle = step_metrics(t, y, y0, target, band)
        if c.overshoot_pct_max is not None:
            metric("overshoot", over, c.overshoot_pct_max, "pct")
        if c.settling_time_s_max is not None:
            dband, bunit = _display(c.signal, band)
            metric(
                "settling_time",
                settle,
                c.settling_time_s_max,
                "s",
                note=f"band ±{dband:.3g} {bunit}",
            )
        if c.steady_state_error_max is not None:
            tail = t >= until - c.final_window_s - eps
            metric(
                "steady_state_error",
                float(np.max(np.abs(y[tail] - target))),
                c.steady_state_error_max,
                note=f"last {c.final_window_s:g} s",
            )
    return out


def all_passed(metrics: Iterable[Metric]) -> bool:
    """True when no evaluated metric failed (not-evaluated metrics do not count)."""
    return all(m.passed is not False for m in metrics)


def format_table(metrics: Iterable[Metric], title: str = "") -> str:
    """The tracking-metrics table (text), one row per metric."""
    head = ("criterion", "metric", "value", "limit", "unit", "result")
    rows = []
    for m in metrics:
        val = (
            "n/a"
            if m.value is None or (isinstance(m.value, float) and math.isnan(m.value))
            else f"{m.value:.4g}"
        )
        lim = "" if m.limit is None else f"<= {m.limit:.4g}"
        res = {True: "PASS", False: "FAIL", None: "SKIP"}[m.passed]
        rows.append(
            (m.criterion, m.metric + (f" ({m.note})" if m.note else ""), val, lim, m.unit, res)
        )
    widths = [
        max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(head)
    ]
    lines = [title] if title else []
    lines.append("  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True)))
    lines.append("  ".join("-" * w for w in widths))
    lines += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
    if not rows:
        lines.append("(no acceptance criteria)")
    return "\n".join(lines)
