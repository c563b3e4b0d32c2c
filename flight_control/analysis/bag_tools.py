"""``flight-analyze bag``: offline analysis of recorded flights (no ROS needed).

Usage::

    flight-analyze bag DIR                                   (= info)
    flight-analyze bag info DIR [--json]
    flight-analyze bag csv DIR --topic T --fields F1,F2,... [--out FILE]
    flight-analyze bag step DIR --topic T --field F [--command-topic TC --command-field FC]
                                [--t-step S] [--t-end S] [--json]
    flight-analyze bag plot DIR --topic T --fields F1,... [--command-topic TC --command-field FC]
                                --out DIRECTORY
    flight-analyze bag identify DIR --vehicle V [--trim SPEC] [--state-topic odom]
                                [--actuators-topic actuators] [--states u,w,q,theta]
                                [--inputs elevator] [--t-start S] [--t-end S]
                                [--method auto|ls|iv] [--instruments TOPIC:FIELD,...]
                                [--input-sample end|start] [--json]

Exit status: 0 ok (also when the reader of stdout stops early, ``| head``), 1 the analysis
refused the data with the reason (``identify``: closed loop without usable instruments, a
constant column), 2 bad input or usage (one line naming the argument, topic or field).

Messages are decoded from the schemas stored in the bag (``mcap_ros2``), so a bag from any ROS 2
machine works.  Times are log times (receive time on the recorder's clock, the sim clock in a
scenario) in seconds from the first message of the bag.

Field paths (:mod:`flight_control.analysis.bag_series`) and the identification
(:mod:`flight_control.analysis.bag_identify`) are described in their modules.

Step metrics (``step``)
-----------------------
The response y(t) after the step time t_s (``--t-step``, default: the largest jump of the command
field, else the first sample) is shifted to start at 0 and passed to python-control's
``step_info`` (data form) with the command step size (or the final value) as ``yfinal``: rise
time 10→90 %, settling time (2 % band), overshoot [%], peak, peak time; plus the steady-state error
``command − y`` at the end.  Without ``--t-end`` the window ends at the last response sample
before the command changes again.

Plots (``plot``)
----------------
Axes carry quantity and unit from the topic vocabulary of docs/topics.md
(:mod:`flight_control.analysis.bag_units`; unknown fields keep their path and get no unit);
the legend names topic and field path; constrained layout keeps every label inside the figure.
"""

import argparse
import contextlib
import csv
import json
import os
import sys
from collections.abc import Sequence
from typing import IO, TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from flight_control.analysis import bag_plot, bag_report
from flight_control.analysis.bag_identify import identify
from flight_control.analysis.bag_series import (
    BagAnalysisError,
    BagToolError,
    open_bag,
    series,
)

if TYPE_CHECKING:
    import os

    from flight_sim.bag.reader import BagReader


# -------------------------------------------------------------------------------------- info / csv
def info(reader: "BagReader") -> dict[str, Any]:
    """Topics, types, counts, time span and problems of a bag (mapping)."""
    topics = reader.topics()
    first: int | None = None
    last: int | None = None
    for m in reader.messages():
        first = m.log_time_ns if first is None else min(first, m.log_time_ns)
        last = m.log_time_ns if last is None else max(last, m.log_time_ns)
    return {
        "bag": str(reader.path),
        "files": [f.name for f in reader.files],
        "duration_s": (last - first) / 1e9 if first is not None and last is not None else 0.0,
        "start_ns": first,
        "message_count": sum(t.count for t in topics.values()),
        "topics": [
            {"name": t.name, "type": t.type_name, "count": t.count}
            for t in sorted(topics.values(), key=lambda t: t.name)
        ],
        "problems": list(reader.problems),
    }


def write_csv(reader: "BagReader", topic: str, fields: Sequence[str], out: IO[str]) -> int:
    """Write ``t_s`` and ``fields`` of ``topic`` as CSV rows to ``out``; returns the number of
    rows."""
    t, v = series(reader, topic, fields)
    w = csv.writer(out)
    w.writerow(["t_s", *fields])
    for ti, row in zip(t, v, strict=True):
        w.writerow([f"{ti:.9f}", *[repr(float(x)) for x in row]])
    return len(t)


# --------------------------------------------------------------------------------------- step
def step_metrics(
    t: npt.ArrayLike,
    y: npt.ArrayLike,
    t_step: float | None = None,
    command: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
    t_end: float | None = None,
) -> dict[str, Any]:
    """Step-response figures of recorded data (see module docstring).

    Parameters
    ----------
    t, y : arrays (N,)          time [s] and response
    t_step : float, optional    step time [s]
    command : (t_c, y_c), optional  the command history (for the step size and the tracking error)
    t_end : float, optional     last time considered [s]
    """
    import control

    t, y = np.asarray(t, float), np.asarray(y, float)
    if command is not None:
        tc, yc = (np.asarray(a, float) for a in command)
        if t_step is None:
            jumps = np.abs(np.diff(yc))
            if jumps.size == 0 or jumps.max() == 0:
                raise BagToolError("the command field never changes: give --t-step")
            t_step = float(tc[int(np.argmax(jumps)) + 1])
        if t_end is None:
            # the response to this step ends where the command changes again (the bank turn's
            # roll setpoint goes 0 → 30° → 0: over the whole record the "step" was zero)
            later = np.flatnonzero((tc > t_step) & (np.abs(np.diff(yc, prepend=yc[0])) > 0))
            before = t[t < tc[later[0]]] if later.size else t[:0]
            if before.size:
                t_end = float(before[-1])
    if t_step is None:
        t_step = float(t[0])
    sel = (t >= t_step) & (t <= (t_end if t_end is not None else np.inf))
    if sel.sum() < 5:
        raise BagToolError(f"fewer than 5 samples after the step at t = {t_step:.3f} s")
    before = y[t < t_step]
    y0 = float(before[-1]) if before.size else float(y[sel][0])
    ts, ys = t[sel] - t_step, y[sel] - y0
    if command is not None:
        c_before = yc[tc < t_step]
        c0 = float(c_before[-1]) if c_before.size else float(yc[0])
        c1 = float(yc[tc <= t[sel][-1]][-1])
        step = c1 - c0
        final_error = c1 - float(y[sel][-1])
    else:
        step = float(ys[-1])
        final_error = None
    if step == 0:
        raise BagToolError("zero step size")
    info5 = control.step_info(ys, timepts=ts, yfinal=step, SettlingTimeThreshold=0.02)
    return {
        "t_step_s": t_step,
        "initial_value": y0,
        "step_size": step,
        "rise_time_s": float(info5["RiseTime"]),
        "settling_time_s": float(info5["SettlingTime"]),
        "overshoot_pct": float(info5["Overshoot"]),
        "peak": float(info5["Peak"]) + y0,
        "peak_time_s": float(info5["PeakTime"]),
        "final_value": float(y[sel][-1]),
        "steady_state_error": final_error,
    }


# --------------------------------------------------------------------------------------- CLI
def _parser():
    p = argparse.ArgumentParser(
        prog="flight-analyze bag", description="Analyse a recorded flight (bag directory)."
    )
    sub = p.add_subparsers(dest="cmd", required=True)
    i = sub.add_parser("info", help="topics, types, counts")
    i.add_argument("bag")
    i.add_argument("--json", action="store_true")
    c = sub.add_parser("csv", help="export fields of one topic to CSV")
    c.add_argument("bag")
    c.add_argument("--topic", required=True)
    c.add_argument("--fields", required=True, help="comma-separated field paths")
    c.add_argument("--out", help="CSV file (default: stdout)")
    s = sub.add_parser("step", help="step-response metrics of a recorded maneuver")
    s.add_argument("bag")
    s.add_argument("--topic", required=True)
    s.add_argument("--field", required=True)
    s.add_argument("--command-topic")
    s.add_argument("--command-field")
    s.add_argument("--t-step", type=float)
    s.add_argument("--t-end", type=float)
    s.add_argument("--json", action="store_true")
    pl = sub.add_parser("plot", help="PNG time histories (and tracking error)")
    pl.add_argument("bag")
    pl.add_argument("--topic", required=True)
    pl.add_argument("--fields", required=True)
    pl.add_argument("--command-topic")
    pl.add_argument("--command-field")
    pl.add_argument("--out", required=True, help="output directory")
    d = sub.add_parser("identify", help="least-squares linear model vs the analytic linearization")
    d.add_argument("bag")
    d.add_argument("--vehicle", required=True)
    d.add_argument("--trim", default="nominal")
    d.add_argument("--state-topic", default="odom")
    d.add_argument("--actuators-topic", default="actuators")
    d.add_argument("--states", default="u,w,q,theta")
    d.add_argument("--inputs", default="elevator")
    d.add_argument("--t-start", type=float)
    d.add_argument("--t-end", type=float)
    d.add_argument(
        "--method",
        choices=("auto", "ls", "iv"),
        default="auto",
        help="auto: least squares in open loop, instrumental variables in closed loop",
    )
    d.add_argument(
        "--instruments",
        default="",
        help="exogenous signals TOPIC:FIELD,... (default: every setpoint/* field that changes)",
    )
    d.add_argument(
        "--input-sample",
        choices=("end", "start"),
        default="end",
        help="which actuator sample holds over an interval: the one stamped at its end "
        "(the simulator's) or at its start",
    )
    d.add_argument("--json", action="store_true")
    return p


def _split(text):
    return [f.strip() for f in text.split(",") if f.strip()]


def _resolve_topic(reader, topic):
    """Accept ``odom`` for ``/odom`` (names as the nodes declare them, relative)."""
    if topic in reader.topics() or topic.startswith("/"):
        return topic
    matches = [t for t in reader.topics() if t == "/" + topic or t.endswith("/" + topic)]
    return matches[0] if len(matches) == 1 else topic


def main(argv: Sequence[str] | None = None, out: IO[str] | None = None) -> int:
    """``flight-analyze bag ...``; returns the exit status: 0 ok (also when the reader of stdout
    closed it early, ``| head``), 1 the analysis refused the data (``identify`` in closed loop
    without instruments, with the reason), 2 bad input or usage (one line on stderr naming the
    argument, topic or field)."""
    out = out or sys.stdout
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] not in ("info", "csv", "step", "plot", "identify", "-h", "--help"):
        argv = ["info", *argv]
    args = _parser().parse_args(argv)
    try:
        reader = open_bag(args.bag)
        if args.cmd == "info":
            doc = info(reader)
            if args.json:
                json.dump(bag_report.json_safe(doc), out, indent=2, allow_nan=False)
                out.write("\n")
            else:
                out.write(
                    f"{doc['bag']}: {doc['message_count']} messages, {doc['duration_s']:.3f} s, "
                    f"files {', '.join(doc['files'])}\n"
                )
                for t in doc["topics"]:
                    out.write(f"  {t['name']:40s} {t['type']:40s} {t['count']:8d}\n")
                for pr in doc["problems"]:
                    out.write(f"  problem: {pr}\n")
        elif args.cmd == "csv":
            topic = _resolve_topic(reader, args.topic)
            if args.out:
                try:
                    f = open(args.out, "w", newline="")  # noqa: SIM115 - closed below
                except OSError as exc:
                    raise BagToolError(
                        f"--out {args.out}: cannot write ({exc.strerror})"
                    ) from None
                with f:
                    write_csv(reader, topic, _split(args.fields), f)
            else:
                write_csv(reader, topic, _split(args.fields), out)
        elif args.cmd == "step":
            t, y = series(reader, _resolve_topic(reader, args.topic), [args.field])
            command: tuple[Any, ...] | None = (
                None  # (t, y) here, (topic, field, response field) for plot
            )
            if args.command_topic:
                if not args.command_field:
                    raise BagToolError("--command-topic needs --command-field")
                tc, yc = series(
                    reader, _resolve_topic(reader, args.command_topic), [args.command_field]
                )
                command = (tc, yc[:, 0])
            doc = step_metrics(t, y[:, 0], args.t_step, command, args.t_end)
            if args.json:
                json.dump(bag_report.json_safe(doc), out, indent=2, allow_nan=False)
                out.write("\n")
            else:
                for k, v in doc.items():
                    out.write(f"  {k:20s} {v if v is not None else '-'}\n")
        elif args.cmd == "plot":
            command = None
            fields = _split(args.fields)
            if args.command_topic:
                if not args.command_field:
                    raise BagToolError("--command-topic needs --command-field")
                command = (
                    _resolve_topic(reader, args.command_topic),
                    args.command_field,
                    fields[0],
                )
            for path in bag_plot.plot(
                reader, _resolve_topic(reader, args.topic), fields, args.out, command
            ):
                out.write(f"{path}\n")
        elif args.cmd == "identify":
            doc = identify(
                reader,
                args.vehicle,
                trim=args.trim,
                state_topic=_resolve_topic(reader, args.state_topic),
                actuators_topic=_resolve_topic(reader, args.actuators_topic),
                states=tuple(_split(args.states)),
                inputs=tuple(_split(args.inputs)),
                t_start=args.t_start,
                t_end=args.t_end,
                method=args.method,
                instruments=tuple(
                    _resolve_topic(reader, t.partition(":")[0]) + ":" + t.partition(":")[2]
                    for t in _split(args.instruments)
                ),
                input_sample=args.input_sample,
            )
            if args.json:
                json.dump(bag_report.json_safe(doc), out, indent=2, allow_nan=False)
                out.write("\n")
            else:
                bag_report.write_identify_table(doc, out)
        for pr in reader.problems:
            sys.stderr.write(f"flight-analyze bag: warning: {pr}\n")
        out.flush()  # here, so that a closed pipe is met inside the handler below
        return 0
    except BagToolError as exc:
        sys.stderr.write(f"flight-analyze bag {args.cmd}: error: {exc}\n")
        return 2
    except BrokenPipeError:
        # the reader of our output went away (`... | head`): nothing more to say, and the
        # interpreter's final flush of stdout must not raise again
        with contextlib.suppress(OSError):
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except OSError as exc:
        sys.stderr.write(f"flight-analyze bag {args.cmd}: error: {exc}\n")
        return 2
    except BagAnalysisError as exc:
        sys.stderr.write(f"flight-analyze bag {args.cmd}: refused: {exc}\n")
        return 1
