"""``flight-analyze bag identify``: a linear model fitted to a recorded flight, compared with the
analytic linearization (:mod:`flight_control.analysis.bag_tools` is the CLI).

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
:func:`flight_control.analysis.linear_report.linearize_request`) restricted to S and I: relative
error ‖ΔA‖_F / ‖A‖_F, ‖ΔB‖_F / ‖B‖_F and both eigenvalue sets.  The fit needs excitation (a
doublet) and small perturbations (the analytic model is linear about trim).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from flight_control.analysis import linear_report
from flight_control.analysis.bag_series import BagToolError, first_log_time_ns
from flight_sim import frames

_Q_P_CONJ = np.array([0.0, -math.sqrt(0.5), -math.sqrt(0.5), 0.0])
_Q_S_CONJ = np.array([0.0, -1.0, 0.0, 0.0])


def odometry_to_euler_state(msg: Any) -> npt.NDArray[np.float64]:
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
) -> dict[str, Any]:
    """Least-squares linear model from the logged flight vs the analytic linearization
    (mapping)."""
    # here, not at the top: rigid_body loads the numba kernels (0.5 s, ~120 MB RSS), which
    # `flight-analyze bag summary|plot|metrics` do not need
    from flight_control.analysis.linear_model import resolve_name
    from flight_sim import rigid_body

    topics = reader.topics()
    for t in (state_topic, actuators_topic):
        if t not in topics:
            raise BagToolError(f"topic {t} not in the bag (has: {', '.join(sorted(topics))})")
    names = list(rigid_body.EULER_STATE_NAMES)
    try:
        states = tuple(resolve_name(s, names) for s in states)
    except KeyError as exc:
        raise BagToolError(exc.args[0]) from None
    t0 = first_log_time_ns(reader)
    tx_list: list[float] = []
    xs_list: list[npt.NDArray[np.float64]] = []
    for m in reader.messages([state_topic], log_time_order=True):
        tx_list.append((m.log_time_ns - t0) / 1e9)
        xs_list.append(odometry_to_euler_state(reader.decoder(m.type_name)(m.data)))
    tu_list: list[float] = []
    us_list: list[list[float]] = []
    for m in reader.messages([actuators_topic], log_time_order=True):
        js = reader.decoder(m.type_name)(m.data)
        row: list[float] = []
        for name in inputs:
            if name not in list(js.name):
                raise BagToolError(
                    f"input {name!r} not in the {actuators_topic} names {list(js.name)}"
                )
            row.append(float(js.position[list(js.name).index(name)]))
        tu_list.append((m.log_time_ns - t0) / 1e9)
        us_list.append(row)
    tx, xs = np.asarray(tx_list), np.asarray(xs_list)
    tu, us = np.asarray(tu_list), np.asarray(us_list)
    xs[:, 5] = np.unwrap(xs[:, 5])
    sel = (tx >= (t_start if t_start is not None else -np.inf)) & (
        tx <= (t_end if t_end is not None else np.inf)
    )
    if sel.sum() < 20 or len(tu) == 0:
        raise BagToolError(
            f"too few samples to identify ({int(sel.sum())} states, {len(tu)} actuator messages)"
        )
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
    a_id = theta[: len(ix)].T
    b_id = theta[len(ix) : len(ix) + len(inputs)].T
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

    return {
        "vehicle": vehicle,
        "trim": trim,
        "states": list(states),
        "inputs": list(inputs),
        "samples": int(keep.sum()),
        "A_identified": a_id.tolist(),
        "B_identified": b_id.tolist(),
        "A_analytic": a_an.tolist(),
        "B_analytic": b_an.tolist(),
        "A_rel_error": float(np.linalg.norm(a_id - a_an) / np.linalg.norm(a_an)),
        "B_rel_error": float(
            np.linalg.norm(b_id - b_an) / max(float(np.linalg.norm(b_an)), 1e-300)
        ),
        "eigenvalues_identified": eig(a_id),
        "eigenvalues_analytic": eig(a_an),
        "fit_r2": dict(zip(states, map(float, r2), strict=True)),
    }
