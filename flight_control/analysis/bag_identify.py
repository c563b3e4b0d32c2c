"""``flight-analyze bag identify``: a linear model fitted to a recorded flight, with its
uncertainty, compared with the analytic linearization (:mod:`flight_control.analysis.bag_tools`
is the CLI, :mod:`flight_control.analysis.ident_fit` the estimators).

Size: ~425 lines; reading the bag onto one time grid, the closed-loop decision and the report
belong together (each step's numbers are in the report), the numerics are in ident_fit.

Data
----
States from nav_msgs/Odometry (REP-103 ENU/FLU, converted to the seeds' NED/FRD Euler 12-state),
inputs from the applied actuator positions (sensor_msgs/JointState by name).  Time base: the
header stamps when both topics carry them (the simulator stamps every frame with its sim time,
which stays right when the recorder logs a frame late), else the log times.  Samples are sorted
by time; repeated times (re-offered frames) keep one sample (the first logged), and the count of
dropped repeats and of samples that were out of order is reported.  Intervals longer than 1.5
times the median step (a recorder that lost messages) are left out and counted.

Input timing: the simulator publishes with frame k+1 the inputs it applied over
[t_k, t_k+1] (commands answering frame k are held from t_k; docs/topics.md, lockstep protocol),
so interval k takes the latest actuator sample stamped at or before t_k+1 (``input_sample="end"``;
``"start"``: the latest at or before t_k, for recordings that publish the input at the start of
its interval).

Model
-----
ẋ_S = A x_S + B u_I + c over the chosen states S and inputs I, midpoint scheme: over each interval
ẋ ≈ (x_k+1 − x_k)/Δt with x ≈ (x_k + x_k+1)/2 (second-order accurate for smooth data), and the
input held over the interval.

Closed loop
-----------
:func:`~flight_control.analysis.ident_fit.feedback_test` on the applied inputs against all 12
states: partial R² above ``FEEDBACK_R2`` (0.5) on any input means the inputs follow the state.
Then least squares is not trusted (the bank-turn bag: B 2,790 % off, an unstable dutch roll),
and ``method="auto"`` uses instrumental variables with instruments from the exogenous signals
in the bag: every numeric field of the ``setpoint/*`` topics that changes in the window (or the
``instruments`` given).  Without such a signal, or when the instruments are weak (smallest
canonical correlation with the regressors below ``WEAK_INSTRUMENT``), identify refuses
(:class:`BagAnalysisError`, exit 1) with the reason.  ``method="ls"`` forces least squares and
says in the report that it is biased.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from flight_control.analysis import ident_fit, linear_report
from flight_control.analysis.bag_series import (
    BagAnalysisError,
    BagToolError,
    decoded,
    field_value,
    first_log_time_ns,
)
from flight_sim import frames

Array = npt.NDArray[np.float64]

_Q_P_CONJ = np.array([0.0, -math.sqrt(0.5), -math.sqrt(0.5), 0.0])
_Q_S_CONJ = np.array([0.0, -1.0, 0.0, 0.0])

FEEDBACK_R2 = 0.5
"""Partial R² of the state in the command regression above which the data count as closed loop
(measured: 0.000 on the open-loop doublet and random-step recordings of the tests, with and
without noise; 0.90 on the bank-turn bag's aileron, saturated for seconds after each step, and
1.000 on every other closed-loop input)."""
WEAK_INSTRUMENT = 0.05
"""Smallest canonical correlation of regressors and instruments below which IV refuses."""
WEAK_NOTE = 0.2
"""Below this smallest canonical correlation the report carries a weak-instrument note (the
bank turn's longitudinal fit, 0.11, was 148 % off with standard errors of the same size)."""
GAP_FACTOR = 1.5
METHODS = ("auto", "ls", "iv")


def odometry_to_euler_state(msg: Any) -> Array:
    """nav_msgs/Odometry (REP-103 ENU ``odom`` / FLU ``base_link``) → seeds' NED/FRD Euler
    12-state.

    Position ENU → NED (x_n = y_e... swap, z down), attitude q_ned_frd = q_P* ⊗ q_enu_flu ⊗ q_S*
    (q_P, q_S the 180° rotations of :mod:`flight_ros.ros_convert`), body velocity and rates
    FLU → FRD (y, z negated).
    """
    p = msg.pose.pose.position
    o = msg.pose.pose.orientation
    quat = frames.quat_multiply(
        frames.quat_multiply(_Q_P_CONJ, np.array([o.w, o.x, o.y, o.z])), _Q_S_CONJ
    )
    phi, theta, psi = frames.euler_from_quat(quat if quat[0] >= 0 else -quat)
    lin, ang = msg.twist.twist.linear, msg.twist.twist.angular
    return np.array(
        [p.y, p.x, -p.z, phi, theta, psi, lin.x, -lin.y, -lin.z, ang.x, -ang.y, -ang.z]
    )


def _stamp_ns(msg: Any) -> int | None:
    header = getattr(msg, "header", None)
    if header is None:
        return None
    return int(header.stamp.sec) * 1_000_000_000 + int(header.stamp.nanosec)


def _read(reader, topic, row_of):
    """(log times [ns], header stamps [ns] or None, rows) of ``topic`` in log-time order."""
    log, stamps, rows = [], [], []
    for m, msg in decoded(reader, [topic]):
        log.append(m.log_time_ns)
        stamps.append(_stamp_ns(msg))
        rows.append(row_of(msg))
    return np.asarray(log, np.int64), stamps, rows


def clean_times(
    t_ns: npt.NDArray[np.int64], rows: Array
) -> tuple[npt.NDArray[np.int64], Array, dict[str, int]]:
    """Sort by time (stable) and keep the first-logged sample of each repeated time.

    The first, because a recorder that falls behind stamps the samples it catches up on with the
    clock it last saw: the first sample at a repeated log time is the one logged when that time
    was current (issue 17: 34 frames of the 747 bag logged at 23.89 s, up to 330 ms early).

    Returns ``(t_ns, rows, counts)`` with counts ``out_of_order`` (samples logged after a later
    time) and ``duplicates`` (samples dropped because their time repeats).
    """
    out_of_order = int(np.sum(t_ns[1:] < np.maximum.accumulate(t_ns)[:-1])) if len(t_ns) else 0
    order = np.argsort(t_ns, kind="stable")
    t_s, r_s = t_ns[order], rows[order]
    first = np.ones(len(t_s), bool)
    first[1:] = t_s[1:] != t_s[:-1]
    return (
        t_s[first],
        r_s[first],
        {"out_of_order": out_of_order, "duplicates": int((~first).sum())},
    )


def _exogenous(reader, topics, t_grid_ns, t0, use_stamps, instruments):
    """Held values (N, r) on ``t_grid_ns`` of the exogenous signals and their names."""
    wanted: list[tuple[str, str | None]] = []
    if instruments:
        for spec in instruments:
            topic, _, fld = spec.partition(":")
            if topic not in topics:
                raise BagToolError(f"instrument {spec!r}: topic {topic} not in the bag")
            wanted.append((topic, fld or None))
    else:
        wanted = [(t, None) for t in sorted(topics) if t.strip("/").startswith("setpoint/")]
    cols, names = [], []
    for topic, fld in wanted:
        times, vals, fields = [], [], None
        for m, msg in decoded(reader, [topic]):
            if fields is None:
                fields = [fld] if fld else _numeric_fields(msg)
            st = _stamp_ns(msg)
            times.append((st if use_stamps and st else m.log_time_ns) - t0)
            vals.append([field_value(msg, f) for f in fields])
        if not times or not fields:
            continue
        tt, vv, _ = clean_times(np.asarray(times, np.int64), np.asarray(vals, float))
        idx = np.searchsorted(tt, t_grid_ns, side="right") - 1
        held = np.where(idx[:, None] >= 0, vv[np.clip(idx, 0, None)], vv[0])
        for j, f in enumerate(fields):
            if np.ptp(held[:, j]) > 0:
                cols.append(held[:, j])
                names.append(f"{topic}:{f}")
    return (np.column_stack(cols) if cols else np.zeros((len(t_grid_ns), 0))), names


def _numeric_fields(msg: Any) -> list[str]:
    """Float fields of a setpoint message: ``data`` (std_msgs), ``point.x/y/z``, ``vector.*``."""
    for path in (
        ("data",),
        ("point.x", "point.y", "point.z"),
        ("vector.x", "vector.y", "vector.z"),
    ):
        try:
            for p in path:
                field_value(msg, p)
            return list(path)
        except BagToolError:
            continue
    return []


def identify(
    reader: Any,
    vehicle: Any,
    *,
    trim: Any = "nominal",
    state_topic: str = "odom",
    actuators_topic: str = "actuators",
    states: Sequence[str] = ("u_mps", "w_mps", "q_radps", "theta_rad"),
    inputs: Sequence[str] = ("elevator",),
    t_start: float | None = None,
    t_end: float | None = None,
    method: str = "auto",
    instruments: Sequence[str] = (),
    input_sample: str = "end",
    seed: int = 0,
) -> dict[str, Any]:
    """Linear model from the logged flight, its uncertainty and the analytic linearization
    (mapping; see the module docstring).  Times ``t_start``/``t_end`` [s] from the bag's first
    message; ``seed`` seeds the draws of the modal intervals."""
    # here, not at the top: rigid_body loads the numba kernels (0.5 s, ~120 MB RSS), which
    # `flight-analyze bag summary|plot|metrics` do not need
    from flight_control.analysis.linear_model import resolve_name
    from flight_sim import rigid_body

    if method not in METHODS:
        raise BagToolError(f"--method {method!r}: use one of {', '.join(METHODS)}")
    if input_sample not in ("end", "start"):
        raise BagToolError(f"--input-sample {input_sample!r}: use end or start")
    topics = reader.topics()
    for t in (state_topic, actuators_topic):
        if t not in topics:
            raise BagToolError(f"topic {t} not in the bag (has: {', '.join(sorted(topics))})")
    names = list(rigid_body.EULER_STATE_NAMES)
    try:
        states = tuple(resolve_name(s, names) for s in states)
    except KeyError as exc:
        raise BagToolError(exc.args[0]) from None
    if not inputs:
        raise BagToolError("--inputs: name at least one input")
    t0 = first_log_time_ns(reader)

    def input_row(js):
        js_names = list(js.name)
        missing = [n for n in inputs if n not in js_names]
        if missing:
            raise BagToolError(
                f"input {missing[0]!r} not in the {actuators_topic} names {js_names}"
            )
        return [float(js.position[js_names.index(n)]) for n in inputs]

    lx, sx, xrows = _read(reader, state_topic, odometry_to_euler_state)
    lu, su, urows = _read(reader, actuators_topic, input_row)
    use_stamps = bool(sx and su) and all(v is not None for v in sx + su)
    use_stamps = use_stamps and any(sx) and any(su)
    tx_ns = (np.asarray(sx, np.int64) if use_stamps else lx) - t0
    tu_ns = (np.asarray(su, np.int64) if use_stamps else lu) - t0
    tx_ns, xs, cx = clean_times(tx_ns, np.asarray(xrows, float).reshape(-1, 12))
    tu_ns, us, cu = clean_times(tu_ns, np.asarray(urows, float).reshape(-1, len(inputs)))
    if len(xs) == 0 or not np.all(np.isfinite(xs)) or not np.all(np.isfinite(us)):
        bad = state_topic if len(xs) == 0 or not np.all(np.isfinite(xs)) else actuators_topic
        raise BagToolError(f"topic {bad}: missing or non-finite values")
    xs[:, 5] = np.unwrap(xs[:, 5])
    tx = tx_ns / 1e9
    lo = t_start if t_start is not None else -np.inf
    hi = t_end if t_end is not None else np.inf
    dt = np.diff(tx)
    dt_med = float(np.median(dt)) if len(dt) else 0.0
    gaps = dt > GAP_FACTOR * dt_med
    # interval k = [t_k, t_k+1]; its input: the latest actuator sample at or before its end
    # (simulator convention) or its start, with a quarter step of slack for log-time offsets
    edge_ns = tx_ns[1:] if input_sample == "end" else tx_ns[:-1]
    iu = np.searchsorted(tu_ns, edge_ns + dt_med * 0.25e9, side="right") - 1
    keep = (tx[:-1] >= lo) & (tx[1:] <= hi) & ~gaps & (iu >= 0)
    n_int = int(keep.sum())
    if n_int < 20:
        raise BagToolError(
            f"too few samples to identify: {n_int} usable intervals between {state_topic} "
            f"samples ({len(xs)} states, {len(us)} actuator samples"
            f"{_window(t_start, t_end)})"
        )
    ix = [names.index(s) for s in states]
    k = np.flatnonzero(keep)
    xdot = (xs[k + 1][:, ix] - xs[k][:, ix]) / dt[k, None]
    x_mid = 0.5 * (xs[k + 1][:, ix] + xs[k][:, ix])
    u_int = us[iu[k]]
    columns = zip([*states, *inputs], np.hstack([x_mid, u_int]).T, strict=True)
    flat = [n for n, c in columns if np.ptp(c) == 0]
    if flat:
        raise BagAnalysisError(
            f"constant in the window: {', '.join(flat)}; the data say nothing about their "
            "coefficients: leave them out of --states/--inputs"
        )
    phi = np.hstack([x_mid, u_int, np.ones((n_int, 1))])
    s_exo, s_names = _exogenous(reader, topics, tx_ns[k], t0, use_stamps, instruments)
    r2_feedback = ident_fit.feedback_test(u_int, xs[k], s_exo, lags=2)
    closed = bool(np.any(r2_feedback > FEEDBACK_R2))
    notes: list[str] = []
    chosen = method if method != "auto" else ("iv" if closed else "ls")
    iv_info: dict[str, Any] | None = None
    if chosen == "iv":
        if closed or instruments:
            z_exo, z_names, source = s_exo, s_names, "exogenous signals"
        else:
            z_exo, z_names, source = u_int, list(inputs), "inputs (open loop)"
        fb = ", ".join(f"{n} {v:.2f}" for n, v in zip(inputs, r2_feedback, strict=True))
        if z_exo.shape[1] == 0:
            raise BagAnalysisError(
                f"closed loop: the inputs follow the state (feedback partial R^2 {fb}), so least "
                "squares is biased, and the bag has no exogenous signal to use as instrument "
                "(no setpoint/* topic changes in the window); record an open-loop excitation or "
                "a setpoint manoeuvre, or name instruments with --instruments TOPIC:FIELD"
            )
        z = ident_fit.exogenous_instruments(z_exo, dt_med, float(tx[k[-1]] - tx[k[0]]))
        cc = ident_fit.canonical_correlations(phi[:, :-1], z[:, :-1])
        iv_info = {
            "instrument_source": source,
            "instrument_signals": z_names,
            "instruments": int(z.shape[1]),
            "min_canonical_correlation": float(cc.min()),
        }
        if cc.min() < WEAK_INSTRUMENT:
            raise BagAnalysisError(
                f"closed loop (feedback partial R^2 {fb}): the instruments from "
                f"{', '.join(z_names)} are too weak (smallest canonical correlation with the "
                f"regressors {cc.min():.3g} < {WEAK_INSTRUMENT}): the manoeuvre does not excite "
                f"the states {', '.join(states)} and inputs independently; add an excitation"
            )
        if cc.min() < WEAK_NOTE:
            notes.append(
                f"weak instruments (smallest canonical correlation {cc.min():.3g}): expect large "
                "standard errors; a manoeuvre that excites these states directly does better"
            )
        fit = ident_fit.instrumental_variables(phi, xdot, z)
    else:
        fit = ident_fit.least_squares(phi, xdot)
        if closed:
            notes.append(
                "closed loop detected and least squares forced: A and B are biased (the inputs "
                "follow the state); use --method iv with setpoints recorded"
            )
    n_s, n_u = len(ix), len(inputs)
    se = fit.standard_errors()
    a_id, b_id = fit.theta[:n_s].T, fit.theta[n_s : n_s + n_u].T
    a_se, b_se = se[:n_s].T, se[n_s : n_s + n_u].T
    resid = fit.residuals
    r2 = 1.0 - resid.var(axis=0) / np.maximum(xdot.var(axis=0), 1e-300)
    try:
        doc = linear_report.linearize_request(vehicle, trim)
    except linear_report.LinearizeRequestError as exc:
        raise BagToolError(f"analytic linearization failed: {exc}") from None
    a_full, b_full, _, _ = linear_report.matrices(doc)
    missing = [u for u in inputs if u not in doc["input_names"]]
    if missing:
        raise BagToolError(
            f"input {missing[0]!r} is not an input of {vehicle} ({', '.join(doc['input_names'])})"
        )
    iu_an = [doc["input_names"].index(u) for u in inputs]
    a_an = a_full[np.ix_(ix, ix)]
    b_an = b_full[np.ix_(ix, iu_an)]
    modes = ident_fit.modal_uncertainty(fit, n_s, np.random.default_rng(seed))
    eig_an = ident_fit.sorted_eigenvalues(a_an)
    rel = ident_fit.matched_relative_error([complex(m["re"], m["im"]) for m in modes], eig_an)
    undecided = [m for m in modes if m["re_95"][0] < 0 < m["re_95"][1]]
    if undecided:
        notes.append(
            f"{len(undecided)} identified eigenvalue(s) have a 95 % interval of the real part "
            "that contains 0: their stability is not determined by these data"
        )
    return _finite(
        {
            "vehicle": vehicle,
            "trim": trim,
            "states": list(states),
            "inputs": list(inputs),
            "samples": n_int,
            "method": chosen,
            "time_base": "header.stamp" if use_stamps else "log time",
            "data": {
                "state_samples": int(len(xs)),
                "actuator_samples": int(len(us)),
                "state_duplicates_dropped": cx["duplicates"],
                "state_out_of_order": cx["out_of_order"],
                "actuator_duplicates_dropped": cu["duplicates"],
                "actuator_out_of_order": cu["out_of_order"],
                "gaps_skipped": int(gaps.sum()),
                "dt_s": dt_med,
                "input_sample": input_sample,
            },
            "closed_loop": {
                "detected": closed,
                "feedback_partial_r2": dict(zip(inputs, map(float, r2_feedback), strict=True)),
                "threshold": FEEDBACK_R2,
            },
            "iv": iv_info,
            "notes": notes,
            "A_identified": a_id.tolist(),
            "A_standard_error": a_se.tolist(),
            "B_identified": b_id.tolist(),
            "B_standard_error": b_se.tolist(),
            "A_analytic": a_an.tolist(),
            "B_analytic": b_an.tolist(),
            "A_z_score": _nan_none(ident_fit.z_scores(a_id, a_an, a_se)),
            "B_z_score": _nan_none(ident_fit.z_scores(b_id, b_an, b_se)),
            "hac_bandwidth_samples": fit.bandwidth,
            "A_rel_error": float(np.linalg.norm(a_id - a_an) / np.linalg.norm(a_an)),
            "B_rel_error": float(
                np.linalg.norm(b_id - b_an) / max(float(np.linalg.norm(b_an)), 1e-300)
            ),
            "eigenvalues_identified": ident_fit.eigenvalues(a_id),
            "eigenvalues_analytic": ident_fit.eigenvalues(a_an),
            "modes_identified": modes,
            "eigenvalue_rel_error": rel,
            "fit_r2": dict(zip(states, map(float, r2), strict=True)),
        }
    )


def _window(t_start: float | None, t_end: float | None) -> str:
    if t_start is None and t_end is None:
        return ""
    lo = "start" if t_start is None else f"{t_start:g} s"
    hi = "end" if t_end is None else f"{t_end:g} s"
    return f"; window {lo} .. {hi}"


def _finite(obj: Any) -> Any:
    """``obj`` with every non-finite float replaced by None (the report is strict JSON)."""
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_finite(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def _nan_none(m: Array) -> list[list[float | None]]:
    return [[None if not np.isfinite(v) else float(v) for v in row] for row in m]
