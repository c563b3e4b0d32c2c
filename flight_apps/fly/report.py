"""The end-of-run report of ``fly`` (issue 15): PNG time histories of the scenario's setpoints, the
responses and the commands, with the acceptance criteria drawn on them, and ``report.md`` that
shows them beside the metrics table; written into the run directory (``fly --no-plots`` skips it).

Figures (matplotlib's object API on the Agg canvas: no pyplot state, no display needed)

* ``setpoint_<name>.png``: per setpoint, one panel per component: the setpoint (offset applied, as
  the controllers received it), the response signal(s) (the signals of the criteria on that
  component, else the ``offset_from`` signal), and per criterion on it:

  - ``step``: its window [at_s, until_s] shaded; the settling band target ± band over the window;
    the overshoot limit y0 + (1 + overshoot_pct_max/100)(target − y0); the settling deadline
    at_s + settling_time_s_max (vertical); the steady-state band ± steady_state_error_max over the
    last final_window_s; the same y0, target and band as the evaluation
    (:func:`flight_sim.scenario.criteria.step_reference`);
  - ``track``: the band setpoint ± max_error_max over [from_s, until_s];

* ``limits.png``: per ``max_abs`` criterion the signal (minus its t = 0 value with
  ``relative: true``) with ±max_abs over its window;
* ``commands.png``: the commands the plant applied (``applied_<channel>`` of ``aero/state``),
  grouped by unit.

Each criterion's drawings carry the artist gid ``criterion:<name>:<part>`` (tests inspect the
figures before saving) and are green when it passed, red when it failed, grey when not evaluated.
Angles are shown in degrees, angular rates in deg/s; every axis says quantity and unit.
"""

import math
import re
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from flight_sim.scenario.criteria import step_reference, window_end

#: Signal -> (quantity for the axis label, display unit, factor from the SI value).
_DEG = 180.0 / math.pi
SIGNAL_LABELS = {
    "phi_rad": ("roll angle φ", "deg", _DEG),
    "theta_rad": ("pitch angle θ", "deg", _DEG),
    "psi_rad": ("heading ψ", "deg", _DEG),
    "p_radps": ("roll rate p", "deg/s", _DEG),
    "q_radps": ("pitch rate q", "deg/s", _DEG),
    "r_radps": ("yaw rate r", "deg/s", _DEG),
    "airspeed_mps": ("airspeed V", "m/s", 1.0),
    "alpha_rad": ("angle of attack α", "deg", _DEG),
    "beta_rad": ("sideslip β", "deg", _DEG),
    "mach": ("Mach number M", "-", 1.0),
    "qbar_pa": ("dynamic pressure q̄", "Pa", 1.0),
    "altitude_m": ("altitude h", "m", 1.0),
    "gamma_rad": ("flight-path angle γ", "deg", _DEG),
    "chi_rad": ("course χ", "deg", _DEG),
    "north_m": ("north position", "m", 1.0),
    "east_m": ("east position", "m", 1.0),
    "down_m": ("down position", "m", 1.0),
}
#: Plant input -> (quantity, display unit, factor from the plant's unit) (aero.base, quadrotor).
INPUT_LABELS = {
    "elevator": ("elevator δe", "deg", _DEG),
    "aileron": ("aileron δa", "deg", _DEG),
    "rudder": ("rudder δr", "deg", _DEG),
    "throttle": ("throttle δt", "-", 1.0),
}
_COLOURS = {True: "tab:green", False: "tab:red", None: "tab:gray"}
_DPI = 110
_WIDTH_IN = 11.0
_PANEL_IN = 2.8


def _signal_label(signal):
    quantity, unit, factor = SIGNAL_LABELS.get(signal, (signal, "", 1.0))
    return quantity, unit, factor


def _input_label(name):
    if name in INPUT_LABELS:
        return INPUT_LABELS[name]
    if name.startswith("rotor_"):
        return ("rotor speed ω", "rad/s", 1.0)
    return (name, "plant unit", 1.0)


def safe_file_stem(name):
    """``name`` reduced to ``[A-Za-z0-9_-]`` (a file name inside the run directory)."""
    stem = re.sub(r"[^A-Za-z0-9_-]+", "_", name).strip("_")
    return stem or "unnamed"


def _passed(metrics, criterion):
    """True / False / None (not evaluated) of one criterion from its metrics."""
    mine = [m.passed for m in metrics if m.criterion == criterion]
    if any(p is False for p in mine):
        return False
    if mine and all(p is True for p in mine):
        return True
    return None


def _response_signals(scenario, setpoint, component):
    signals = [
        c.signal
        for c in scenario.criteria
        if c.setpoint == setpoint.name and c.component == component and c.kind != "max_abs"
    ]
    if not signals and setpoint.offset_from and setpoint.offset_from[component]:
        signals = [setpoint.offset_from[component]]
    return list(dict.fromkeys(signals))


def _new_figure(n_panels, title):
    fig = Figure(figsize=(_WIDTH_IN, 1.2 + _PANEL_IN * n_panels), dpi=_DPI, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(n_panels, 1, sharex=True, squeeze=False)[:, 0]
    fig.suptitle(title)
    for ax in axes:
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("time t [s]")
    return fig, axes


def _draw_step(ax, c, scenario, rec, setpoint, offsets, factor, unit, ok):
    colour = _COLOURS[ok]
    until = window_end(scenario, c)
    win = (rec.t_s >= c.at_s - 1e-9) & (rec.t_s <= until + 1e-9)
    if not np.any(win):
        return
    y = rec.signal(c.signal)[win]
    y0, target, band = step_reference(c, setpoint, offsets, float(y[0]), until)
    t1 = min(until, rec.end_s)
    ax.axvspan(c.at_s, t1, color=colour, alpha=0.05, gid=f"criterion:{c.name}:window")
    ax.fill_between(
        [c.at_s, t1],
        [(target - band) * factor] * 2,
        [(target + band) * factor] * 2,
        color=colour,
        alpha=0.18,
        gid=f"criterion:{c.name}:band",
        label=f"{c.name}: settling band ±{band * factor:.3g} {unit}",
    )
    if c.overshoot_pct_max is not None and target != y0:
        limit = y0 + (1.0 + c.overshoot_pct_max / 100.0) * (target - y0)
        ax.hlines(
            limit * factor,
            c.at_s,
            t1,
            colors=colour,
            linestyles="--",
            linewidth=1.0,
            gid=f"criterion:{c.name}:overshoot",
            label=f"{c.name}: overshoot limit {c.overshoot_pct_max:g} %",
        )
    if c.settling_time_s_max is not None and c.at_s + c.settling_time_s_max <= t1:
        ax.axvline(
            c.at_s + c.settling_time_s_max,
            color=colour,
            linestyle=":",
            linewidth=1.2,
            gid=f"criterion:{c.name}:settling",
            label=f"{c.name}: settle by {c.settling_time_s_max:g} s",
        )
    if c.steady_state_error_max is not None:
        t0 = max(c.at_s, until - c.final_window_s)
        e = c.steady_state_error_max
        ax.fill_between(
            [t0, t1],
            [(target - e) * factor] * 2,
            [(target + e) * factor] * 2,
            facecolor="none",
            edgecolor=colour,
            hatch="///",
            linewidth=0.0,
            gid=f"criterion:{c.name}:steady_state",
            label=f"{c.name}: steady-state error ±{e * factor:.3g} {unit}",
        )


def _draw_track(ax, c, scenario, rec, setpoint, offsets, factor, unit, ok):
    if c.max_error_max is None:
        return
    until = min(window_end(scenario, c), rec.end_s)
    win = (rec.t_s >= c.at_s - 1e-9) & (rec.t_s <= until + 1e-9)
    t = rec.t_s[win]
    r = setpoint.schedule.values(t)[:, c.component] + offsets[c.component]
    e = c.max_error_max
    ax.fill_between(
        t,
        (r - e) * factor,
        (r + e) * factor,
        color=_COLOURS[ok],
        alpha=0.18,
        gid=f"criterion:{c.name}:band",
        label=f"{c.name}: |error| ≤ {e * factor:.3g} {unit}",
    )


def setpoint_figure(scenario, rec, metrics, setpoint, offsets):
    """The figure of one setpoint (module docstring)."""
    n = setpoint.schedule.size
    fig, axes = _new_figure(n, f"{scenario.name}: setpoint {setpoint.name} ({setpoint.topic})")
    t = rec.t_s
    ref = setpoint.schedule.values(t) + offsets
    for k, ax in enumerate(axes):
        signals = _response_signals(scenario, setpoint, k)
        sig0 = signals[0] if signals else None
        quantity, unit, factor = (
            _signal_label(sig0) if sig0 else (f"{setpoint.name}[{k}]", "setpoint unit", 1.0)
        )
        ax.plot(t, ref[:, k] * factor, "k--", linewidth=1.2, label=f"setpoint {setpoint.name}")
        for s in signals:
            q, _u, f = _signal_label(s)
            ax.plot(t, rec.signal(s) * f, linewidth=1.6, label=f"response {q}")
        results = []
        for c in scenario.criteria:
            if c.setpoint != setpoint.name or c.component != k:
                continue
            ok = _passed(metrics, c.name)
            _q, u, f = _signal_label(c.signal)
            if c.kind == "step":
                _draw_step(ax, c, scenario, rec, setpoint, offsets, f, u, ok)
            elif c.kind == "track":
                _draw_track(ax, c, scenario, rec, setpoint, offsets, f, u, ok)
            results.append(_result_text(metrics, c.name, ok))
        if results:
            ax.set_title("; ".join(results), fontsize="small", loc="left")
        _finish_axis(ax, f"{quantity} [{unit}]")
    return fig


def _result_text(metrics, name, ok):
    """``bank_in PASS: overshoot 0 %, settling_time 8.88 s`` (the table's values)."""
    verdict = {True: "PASS", False: "FAIL", None: "not evaluated"}[ok]
    parts = [
        f"{m.metric} {m.value:.3g} {m.unit}".rstrip()
        for m in metrics
        if m.criterion == name and m.value is not None and not math.isnan(m.value)
    ]
    return f"{name} {verdict}" + (": " + ", ".join(parts) if parts else "")


def _finish_axis(ax, ylabel):
    ax.set_ylabel(ylabel)
    ax.ticklabel_format(axis="y", useOffset=False)
    # outside the axes, right: the legend never hides the data
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small", borderaxespad=0.0)


def limits_figure(scenario, rec, metrics):
    """``max_abs`` criteria (module docstring); None when the scenario has none."""
    crits = [c for c in scenario.criteria if c.kind == "max_abs"]
    if not crits:
        return None
    fig, axes = _new_figure(len(crits), f"{scenario.name}: limits")
    t = rec.t_s
    for c, ax in zip(crits, axes, strict=True):
        quantity, unit, factor = _signal_label(c.signal)
        y = rec.signal(c.signal)
        if c.relative and y.size:
            y = y - y[0]
            quantity = f"change of {quantity} from t = 0"
        ok = _passed(metrics, c.name)
        colour = _COLOURS[ok]
        ax.plot(t, y * factor, linewidth=1.6, label=quantity)
        t0, t1 = c.at_s, min(window_end(scenario, c), rec.end_s)
        limit = c.max_abs * factor
        ax.hlines(
            [limit, -limit],
            t0,
            t1,
            colors=colour,
            linestyles="--",
            gid=f"criterion:{c.name}:limit",
            label=f"{c.name}: |value| ≤ {limit:.3g} {unit}",
        )
        ax.axvspan(t0, t1, color=colour, alpha=0.05, gid=f"criterion:{c.name}:window")
        peak = np.max(np.abs(y)) * factor if y.size else 0.0
        ax.set_ylim(-1.25 * max(limit, peak), 1.25 * max(limit, peak))
        ax.set_title(_result_text(metrics, c.name, ok), fontsize="small", loc="left")
        _finish_axis(ax, f"{quantity} [{unit}]")
    return fig


def commands_figure(scenario, rec):
    """The applied commands grouped by display unit; None without recorded inputs."""
    if rec.inputs is None or not rec.input_names:
        return None
    groups = {}
    for k, name in enumerate(rec.input_names):
        quantity, unit, factor = _input_label(name)
        groups.setdefault(unit, []).append((k, name, quantity, factor))
    fig, axes = _new_figure(len(groups), f"{scenario.name}: commands applied by the plant")
    for ax, (unit, members) in zip(axes, groups.items(), strict=True):
        for k, name, quantity, factor in members:
            label = quantity if len(members) == 1 or not name.startswith("rotor_") else name
            ax.plot(rec.t_s, rec.inputs[:, k] * factor, linewidth=1.4, label=label)
        names = list(dict.fromkeys(q for _k, _n, q, _f in members))
        _finish_axis(ax, f"{', '.join(names)} [{unit}]")
    return fig


def build_figures(scenario, rec, metrics, offsets=None):
    """[(file name, Figure)] of the report (not saved)."""
    offsets = offsets or {
        s.name: s.offsets(rec.data[0]) if rec.t_s.size else np.zeros(s.schedule.size)
        for s in scenario.setpoints
    }
    figures = []
    for s in scenario.setpoints:
        fig = setpoint_figure(scenario, rec, metrics, s, np.asarray(offsets[s.name]))
        figures.append((f"setpoint_{safe_file_stem(s.name)}.png", fig))
    fig = limits_figure(scenario, rec, metrics)
    if fig is not None:
        figures.append(("limits.png", fig))
    fig = commands_figure(scenario, rec)
    if fig is not None:
        figures.append(("commands.png", fig))
    return figures


def markdown(scenario, rec, metrics, files, verdict="", bag_path=None):
    """The text of ``report.md``."""
    lines = [f"# fly: {scenario.name}", ""]
    if scenario.description:
        lines += [scenario.description, ""]
    lines += [
        f"- vehicle `{scenario.vehicle}`, mode `{scenario.mode}`, "
        f"{rec.end_s:.2f} s of sim time, {rec.t_s.size} samples",
    ]
    if verdict:
        lines.append(f"- verdict: **{verdict}**")
    if bag_path is not None:
        lines.append(f"- bag: `{bag_path}`")
    if scenario.source:
        lines.append(f"- criteria source: {scenario.source}")
    lines += ["", "## Acceptance criteria", ""]
    if metrics:
        lines += [
            "| criterion | metric | value | limit | unit | result |",
            "| --- | --- | --- | --- | --- | --- |",
        ]
        for m in metrics:
            value = "n/a" if m.value is None or math.isnan(m.value) else f"{m.value:.4g}"
            limit = "" if m.limit is None else f"≤ {m.limit:.4g}"
            result = {True: "PASS", False: "FAIL", None: "SKIP"}[m.passed]
            metric = m.metric + (f" ({m.note})" if m.note else "")
            lines.append(f"| {m.criterion} | {metric} | {value} | {limit} | {m.unit} | {result} |")
    else:
        lines.append("(no acceptance criteria)")
    lines += ["", "## Time histories", ""]
    for name in files:
        lines += [f"[{name}]({name})", "", f"![{name}]({name})", ""]
    return "\n".join(lines)


def write_report(run_dir, scenario, rec, metrics, offsets=None, bag_path=None, verdict=""):
    """Save the figures and ``report.md`` into ``run_dir``; returns the path of ``report.md``."""
    run_dir = Path(run_dir)
    files = []
    for name, fig in build_figures(scenario, rec, metrics, offsets):
        fig.savefig(run_dir / name)
        files.append(name)
    path = run_dir / "report.md"
    path.write_text(markdown(scenario, rec, metrics, files, verdict, bag_path) + "\n")
    return path
