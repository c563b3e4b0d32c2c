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
                                [--inputs elevator] [--t-start S] [--t-end S] [--json]

Messages are decoded from the schemas stored in the bag (``mcap_ros2``), so a bag from any ROS 2
machine works.  Times are log times (receive time on the recorder's clock, the sim clock in a
scenario) in seconds from the first message of the bag.

Field paths
-----------
Dotted attribute paths with indices: ``pose.pose.position.x``, ``vector.z``, ``position[2]``; an
index that is not a number looks the name up in the message's ``name`` list, so
``position[elevator]`` is the elevator entry of a sensor_msgs/JointState.

Step metrics (``step``)
-----------------------
The response y(t) after the step time t_s (``--t-step``, default: the largest jump of the command
field, else the first sample) is shifted to start at 0 and passed to python-control's
``step_info`` (data form) with the command step size (or the final value) as ``yfinal``: rise
time 10→90 %, settling time (2 % band), overshoot [%], peak, peak time; plus the steady-state error
``command − y`` at the end.

Identification (``identify``)
-----------------------------
From nav_msgs/Odometry (REP-103 ENU/FLU, converted to the seeds' NED/FRD Euler 12-state) and the
actuator positions (sensor_msgs/JointState, zero-order hold onto the state times), fit by linear
least squares ``ẋ_S = A_S x_S + B_S u_I + c`` over the chosen states S and inputs I, with an
intercept ``c`` (absorbs the trim offset).  Midpoint scheme: over each sample interval
[t_k, t_k+1] ẋ ≈ (x_k+1 − x_k)/Δt, x ≈ (x_k + x_k+1)/2 and u = the actuator sample in effect at
the interval's midpoint (the inputs are held between frames), which keeps input steps from
smearing into the derivative.  The result is
compared with the analytic linearization of the same vehicle (the ``~/linearize`` document,
:func:`flight_control.analysis.linear_report.linearize_request`) restricted to S and I: relative error
‖ΔA‖_F / ‖A‖_F, ‖ΔB‖_F / ‖B‖_F and both eigenvalue sets.  The fit needs excitation (a doublet)
and small perturbations (the analytic model is linear about trim).
"""
import argparse
import csv
import json
import math
import re
import sys
from pathlib import Path

import numpy as np

from flight_control.analysis import linear_report
from flight_sim import frames
from flight_sim.bag.reader import BagReadError, BagReader

_INDEX = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)(?:\[([^\]]+)\])?$")


class BagToolError(ValueError):
    """A user error with its reason (exit status 2)."""


# --------------------------------------------------------------------------------------- fields
def field_value(msg, path):
    """Value of dotted ``path`` in a decoded message (see module docstring); float."""
    obj = msg
    for part in path.split("."):
        m = _INDEX.match(part)
        if not m:
            raise BagToolError(f"field path {path!r}: {part!r} is not name or name[index]")
        name, index = m.groups()
        if not hasattr(obj, name):
            fields = [f for f in dir(obj) if not f.startswith("_")]
            raise BagToolError(f"field path {path!r}: no field {name!r} (has: {', '.join(fields)})")
        parent, obj = obj, getattr(obj, name)
        if index is not None:
            if re.fullmatch(r"-?\d+", index):
                i = int(index)
            else:
                names = list(getattr(parent, "name", []) or [])
                if index not in names:
                    raise BagToolError(f"field path {path!r}: {index!r} not in name list {names}")
                i = names.index(index)
            try:
                obj = obj[i]
            except (IndexError, TypeError):
                raise BagToolError(f"field path {path!r}: index {i} out of range") from None
    if isinstance(obj, bool):
        return float(obj)
    try:
        return float(obj)
    except (TypeError, ValueError):
        raise BagToolError(f"field path {path!r} is not a number (got {type(obj).__name__})") from None


def _open(path):
    try:
        r = BagReader(path)
        r.topics()
        return r
    except BagReadError as exc:
        raise BagToolError(str(exc)) from None


def _t0(reader):
    t0 = min((m.log_time_ns for m in reader.messages()), default=None)
    if t0 is None:
        raise BagToolError(f"{reader.path}: the bag has no messages")
    return t0


def series(reader, topic, fields, t0_ns=None):
    """``(t [s], values (N, len(fields)))`` of ``fields`` on ``topic``."""
    if topic not in reader.topics():
        raise BagToolError(f"topic {topic} not in the bag (has: {', '.join(sorted(reader.topics()))})")
    t0_ns = _t0(reader) if t0_ns is None else t0_ns
    ts, rows = [], []
    for m in reader.messages([topic], log_time_order=True):
        msg = reader.decoder(m.type_name)(m.data)
        ts.append((m.log_time_ns - t0_ns) / 1e9)
        rows.append([field_value(msg, f) for f in fields])
    if not ts:
        raise BagToolError(f"topic {topic} has no readable message")
    return np.asarray(ts), np.asarray(rows, dtype=float).reshape(len(ts), len(fields))


# --------------------------------------------------------------------------------------- info / csv
def info(reader):
    """Topics, types, counts, time span and problems of a bag (mapping)."""
    topics = reader.topics()
    first = last = None
    for m in reader.messages():
        first = m.log_time_ns if first is None else min(first, m.log_time_ns)
        last = m.log_time_ns if last is None else max(last, m.log_time_ns)
    return {"bag": str(reader.path), "files": [f.name for f in reader.files],
            "duration_s": (last - first) / 1e9 if first is not None else 0.0,
            "start_ns": first, "message_count": sum(t.count for t in topics.values()),
            "topics": [{"name": t.name, "type": t.type_name, "count": t.count} for t in sorted(topics.values(), key=lambda t: t.name)],
            "problems": list(reader.problems)}


def write_csv(reader, topic, fields, out):
    t, v = series(reader, topic, fields)
    w = csv.writer(out)
    w.writerow(["t_s", *fields])
    for ti, row in zip(t, v):
        w.writerow([f"{ti:.9f}", *[repr(float(x)) for x in row]])
    return len(t)


# --------------------------------------------------------------------------------------- step
def step_metrics(t, y, t_step=None, command=None, t_end=None):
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
    return {"t_step_s": t_step, "initial_value": y0, "step_size": step,
            "rise_time_s": float(info5["RiseTime"]), "settling_time_s": float(info5["SettlingTime"]),
            "overshoot_pct": float(info5["Overshoot"]), "peak": float(info5["Peak"]) + y0,
            "peak_time_s": float(info5["PeakTime"]), "final_value": float(y[sel][-1]),
            "steady_state_error": final_error}


# --------------------------------------------------------------------------------------- plots
def plot(reader, topic, fields, out_dir, command=None):
    """Time-history PNG of ``fields`` (and the tracking error against ``command`` = (topic, field, response field))."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    t0 = _t0(reader)
    t, v = series(reader, topic, fields, t0)
    written = []
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for i, f in enumerate(fields):
        ax.plot(t, v[:, i], label=f"{topic} {f}")
    if command is not None:
        ctopic, cfield, _ = command
        tc, vc = series(reader, ctopic, [cfield], t0)
        ax.step(tc, vc[:, 0], where="post", ls="--", label=f"{ctopic} {cfield} (command)")
    ax.set_xlabel("t [s]")
    ax.grid(True)
    ax.legend(fontsize=8)
    ax.set_title(f"{reader.path.name}: {topic}")
    name = re.sub(r"[^A-Za-z0-9_.-]+", "_", topic.strip("/")) or "topic"
    path = out_dir / f"{name}_history.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    written.append(path)
    if command is not None:
        _, _, rfield = command
        k = fields.index(rfield) if rfield in fields else 0
        held = vc[np.clip(np.searchsorted(tc, t, side="right") - 1, 0, len(tc) - 1), 0]
        fig, ax = plt.subplots(figsize=(8, 3.5))
        ax.plot(t, held - v[:, k])
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"{cfield} − {fields[k]}")
        ax.set_title("tracking error")
        ax.grid(True)
        path = out_dir / f"{name}_tracking_error.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        written.append(path)
    return written


# --------------------------------------------------------------------------------------- identify
_Q_P_CONJ = np.array([0.0, -math.sqrt(0.5), -math.sqrt(0.5), 0.0])
_Q_S_CONJ = np.array([0.0, -1.0, 0.0, 0.0])


def odometry_to_euler_state(msg):
    """nav_msgs/Odometry (REP-103 ENU ``odom`` / FLU ``base_link``) → seeds' NED/FRD Euler 12-state.

    Position ENU → NED (x_n = y_e... swap, z down), attitude q_ned_frd = q_P* ⊗ q_enu_flu ⊗ q_S*
    (q_P, q_S the 180° rotations of :mod:`flight_ros.ros_convert`), body velocity and rates
    FLU → FRD (y, z negated).
    """
    p = msg.pose.pose.position
    o = msg.pose.pose.orientation
    quat = frames.quat_multiply(frames.quat_multiply(_Q_P_CONJ, np.array([o.w, o.x, o.y, o.z])), _Q_S_CONJ)
    phi, theta, psi = frames.euler_from_quat(quat if quat[0] >= 0 else -quat)
    lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
    return np.array([p.y, p.x, -p.z, phi, theta, psi, lin.x, -lin.y, -lin.z, ang.x, -ang.y, -ang.z])


def identify(reader, vehicle, *, trim="nominal", state_topic="odom", actuators_topic="actuators",
             states=("u_mps", "w_mps", "q_radps", "theta_rad"), inputs=("elevator",), t_start=None, t_end=None):
    """Least-squares linear model from the logged flight vs the analytic linearization (mapping)."""
    # here, not at the top: rigid_body loads the numba kernels (0.5 s, ~120 MB RSS), which `flight-analyze
    # bag summary|plot|metrics` do not need
    from flight_sim import rigid_body
    from flight_control.analysis.linear_model import resolve_name

    topics = reader.topics()
    for t in (state_topic, actuators_topic):
        if t not in topics:
            raise BagToolError(f"topic {t} not in the bag (has: {', '.join(sorted(topics))})")
    names = list(rigid_body.EULER_STATE_NAMES)
    try:
        states = tuple(resolve_name(s, names) for s in states)
    except KeyError as exc:
        raise BagToolError(exc.args[0]) from None
    t0 = _t0(reader)
    tx, xs = [], []
    for m in reader.messages([state_topic], log_time_order=True):
        tx.append((m.log_time_ns - t0) / 1e9)
        xs.append(odometry_to_euler_state(reader.decoder(m.type_name)(m.data)))
    tu, us = [], []
    for m in reader.messages([actuators_topic], log_time_order=True):
        js = reader.decoder(m.type_name)(m.data)
        row = []
        for name in inputs:
            if name not in list(js.name):
                raise BagToolError(f"input {name!r} not in the {actuators_topic} names {list(js.name)}")
            row.append(float(js.position[list(js.name).index(name)]))
        tu.append((m.log_time_ns - t0) / 1e9)
        us.append(row)
    tx, xs, tu, us = np.asarray(tx), np.asarray(xs), np.asarray(tu), np.asarray(us)
    xs[:, 5] = np.unwrap(xs[:, 5])
    sel = (tx >= (t_start if t_start is not None else -np.inf)) & (tx <= (t_end if t_end is not None else np.inf))
    if sel.sum() < 20 or len(tu) == 0:
        raise BagToolError(f"too few samples to identify ({int(sel.sum())} states, {len(tu)} actuator messages)")
    ix = [names.index(s) for s in states]
    # midpoint scheme: over [t_k, t_k+1] the held input is the last actuator sample before the
    # midpoint; ẋ ≈ (x_k+1 − x_k)/Δt pairs with x ≈ (x_k + x_k+1)/2 (second-order accurate)
    t_mid = 0.5 * (tx[1:] + tx[:-1])
    xdot = np.diff(xs[:, ix], axis=0) / np.diff(tx)[:, None]
    x_mid = 0.5 * (xs[1:, ix] + xs[:-1, ix])
    u_held = us[np.clip(np.searchsorted(tu, t_mid, side="right") - 1, 0, len(tu) - 1)]
    keep = sel[1:] & sel[:-1] & (t_mid >= tu[0])
    reg = np.hstack([x_mid[keep], u_held[keep], np.ones((keep.sum(), 1))])
    theta, *_ = np.linalg.lstsq(reg, xdot[keep], rcond=None)
    a_id = theta[:len(ix)].T
    b_id = theta[len(ix):len(ix) + len(inputs)].T
    resid = xdot[keep] - reg @ theta
    r2 = 1.0 - resid.var(axis=0) / np.maximum(xdot[keep].var(axis=0), 1e-300)
    try:
        doc = linear_report.linearize_request(vehicle, trim)
    except linear_report.LinearizeRequestError as exc:
        raise BagToolError(f"analytic linearization failed: {exc}") from None
    a_full, b_full, _, _ = linear_report.matrices(doc)
    iu = [doc["input_names"].index(u) for u in inputs]
    a_an = a_full[np.ix_(ix, ix)]
    b_an = b_full[np.ix_(ix, iu)]

    def eig(a):
        e = np.linalg.eigvals(a)
        e = e[np.lexsort((e.imag, e.real))]
        return [{"re": float(z.real), "im": float(z.imag)} for z in e]

    return {"vehicle": vehicle, "trim": trim, "states": list(states), "inputs": list(inputs),
            "samples": int(keep.sum()),
            "A_identified": a_id.tolist(), "B_identified": b_id.tolist(),
            "A_analytic": a_an.tolist(), "B_analytic": b_an.tolist(),
            "A_rel_error": float(np.linalg.norm(a_id - a_an) / np.linalg.norm(a_an)),
            "B_rel_error": float(np.linalg.norm(b_id - b_an) / max(np.linalg.norm(b_an), 1e-300)),
            "eigenvalues_identified": eig(a_id), "eigenvalues_analytic": eig(a_an),
            "fit_r2": dict(zip(states, map(float, r2)))}


# --------------------------------------------------------------------------------------- CLI
def _parser():
    p = argparse.ArgumentParser(prog="flight-analyze bag", description="Analyse a recorded flight (bag directory).")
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


def main(argv=None, out=None):
    """``flight-analyze bag ...``; returns the exit status (0 ok, 2 error with a reason on stderr)."""
    out = out or sys.stdout
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] not in ("info", "csv", "step", "plot", "identify", "-h", "--help"):
        argv = ["info", *argv]
    args = _parser().parse_args(argv)
    try:
        reader = _open(args.bag)
        if args.cmd == "info":
            doc = info(reader)
            if args.json:
                json.dump(doc, out, indent=2)
                out.write("\n")
            else:
                out.write(f"{doc['bag']}: {doc['message_count']} messages, {doc['duration_s']:.3f} s, "
                          f"files {', '.join(doc['files'])}\n")
                for t in doc["topics"]:
                    out.write(f"  {t['name']:40s} {t['type']:40s} {t['count']:8d}\n")
                for pr in doc["problems"]:
                    out.write(f"  problem: {pr}\n")
        elif args.cmd == "csv":
            topic = _resolve_topic(reader, args.topic)
            if args.out:
                with open(args.out, "w", newline="") as f:
                    write_csv(reader, topic, _split(args.fields), f)
            else:
                write_csv(reader, topic, _split(args.fields), out)
        elif args.cmd == "step":
            t, y = series(reader, _resolve_topic(reader, args.topic), [args.field])
            command = None
            if args.command_topic:
                if not args.command_field:
                    raise BagToolError("--command-topic needs --command-field")
                tc, yc = series(reader, _resolve_topic(reader, args.command_topic), [args.command_field])
                command = (tc, yc[:, 0])
            doc = step_metrics(t, y[:, 0], args.t_step, command, args.t_end)
            if args.json:
                json.dump(doc, out, indent=2)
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
                command = (_resolve_topic(reader, args.command_topic), args.command_field, fields[0])
            for path in plot(reader, _resolve_topic(reader, args.topic), fields, args.out, command):
                out.write(f"{path}\n")
        elif args.cmd == "identify":
            doc = identify(reader, args.vehicle, trim=args.trim,
                           state_topic=_resolve_topic(reader, args.state_topic),
                           actuators_topic=_resolve_topic(reader, args.actuators_topic),
                           states=tuple(_split(args.states)), inputs=tuple(_split(args.inputs)),
                           t_start=args.t_start, t_end=args.t_end)
            if args.json:
                json.dump(doc, out, indent=2)
                out.write("\n")
            else:
                out.write(f"identified from {doc['samples']} samples; states {doc['states']}, inputs {doc['inputs']}\n")
                out.write(f"  |dA|/|A| = {doc['A_rel_error']:.3g}   |dB|/|B| = {doc['B_rel_error']:.3g}\n")
                for a, b in zip(doc["eigenvalues_identified"], doc["eigenvalues_analytic"]):
                    out.write(f"  eig identified {a['re']:+.5f}{a['im']:+.5f}j   analytic {b['re']:+.5f}{b['im']:+.5f}j\n")
                out.write("  fit R^2: " + ", ".join(f"{k} {v:.4f}" for k, v in doc["fit_r2"].items()) + "\n")
        for pr in reader.problems:
            sys.stderr.write(f"flight-analyze bag: warning: {pr}\n")
        return 0
    except BagToolError as exc:
        sys.stderr.write(f"flight-analyze bag {args.cmd}: error: {exc}\n")
        return 2
