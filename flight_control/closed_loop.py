"""Closed-loop linear analysis of the autopilot loops with python-control.

Each function combines a plant linear model (a ``control.StateSpace`` whose states and inputs carry
the names used below, see :func:`flight_control.design.seed001_b747_lon` / ``..._lat``, or a
:class:`flight_sim.linear_model.LinearModel`, see :func:`flight_control.statespace.as_statespace`)
with one loop of :mod:`flight_control.autopilot`, and returns a
:class:`flight_control.loop_metrics.LoopAnalysis`: the closed-loop system from the reference to the
controlled output, its poles, the loop transfer function broken at the actuator and its gain/phase
margins, and step metrics (``control.step_info``).

The controllers are analysed in continuous time: at 100 Hz the zero-order hold adds a phase lag of
ωT/2 = 0.3° at 1 rad/s, negligible against the margins reported.

Named states (SI): longitudinal ``u`` [m/s], ``w`` [m/s], ``q`` [rad/s], ``theta`` [rad] (+ ``h``
[m] when augmented); lateral ``v`` [m/s], ``p`` [rad/s], ``r`` [rad/s], ``phi`` [rad] (+ ``psi``
[rad]); inputs ``elevator``, ``throttle``, ``aileron``, ``rudder`` (rad, fraction).  Signs:
:mod:`flight_sim.aero.base`.
"""

# ------------------------------------------------------------------------------- loops
# (typing names here, not with the imports at the top: the model-access and metrics code above
# moves to its own modules; python-control ships no type information, so its systems are Any)
from typing import TYPE_CHECKING, Any

import control
import numpy as np

from flight_control.loop_metrics import analyse_loop
from flight_control.statespace import (
    as_statespace,
    augment_lat_heading,
    augment_lon_altitude,
    clean_tf,
    input_index,
    siso_tf,
    state_index,
)

if TYPE_CHECKING:
    from flight_control.autopilot import (
        AirspeedHoldGains,
        AltitudeHoldGains,
        HeadingHoldGains,
        PitchHoldGains,
        PitchSASGains,
        RollGains,
        YawDamperGains,
    )
    from flight_control.loop_metrics import LoopAnalysis


def pid_tf(kp: float, ki: float = 0.0, kd: float = 0.0, tau_d: float = 0.0) -> Any:
    """C(s) = k_p + k_i/s + k_d s/(τ_d s + 1) (improper when k_d ≠ 0 and τ_d = 0; fine inside
    L(s))."""
    s = control.tf("s")
    c = control.tf([kp], [1.0])
    if ki:
        c = c + ki / s
    if kd:
        c = c + kd * s / (tau_d * s + 1.0)
    return c


def pitch_hold(lon: Any, gains: "PitchHoldGains") -> "LoopAnalysis":
    """Pitch hold J(s)(θ_r − θ) on the longitudinal model (seed 001): θ/θ_r.

    ``gains`` a :class:`flight_control.autopilot.PitchHoldGains`; J acts on the error as in the
    seed.
    """
    g = gains.pid_gains()
    j = pid_tf(g.kp, g.ki_per_s, g.kd_s, g.derivative_filter_s)
    loop = clean_tf(j * siso_tf(lon, "elevator", "theta_rad"))
    return analyse_loop(f"pitch hold {gains.variant}", control.feedback(loop, 1), loop)


def pitch_sas(lon: Any, gains: "PitchSASGains") -> "LoopAnalysis":
    """θ/q SAS δe = −k_θ (θ − θ_r) − k_q q: closed loop θ/θ_r; loop broken at the elevator."""
    lon = as_statespace(lon)
    k = np.zeros((1, lon.nstates))
    if gains.k_theta != 0.0 or "theta_rad" in lon.state_labels:
        k[0, state_index(lon, "theta_rad")] = gains.k_theta
    k[0, state_index(lon, "q_radps")] = gains.k_q
    b = lon.B[:, [input_index(lon, "elevator")]]
    c = np.zeros((1, lon.nstates))
    # output θ (or q for a pure rate damper on a model without θ)
    c[0, state_index(lon, "theta_rad" if "theta_rad" in lon.state_labels else "q_radps")] = 1.0
    cl = control.ss(
        lon.A - b @ k,
        b * gains.k_theta,
        c,
        0.0,
        states=list(lon.state_labels),
        inputs=["theta_ref"],
        outputs=["theta_rad" if "theta_rad" in lon.state_labels else "q_radps"],
    )
    loop = clean_tf(control.ss2tf(control.ss(lon.A, b, k, 0.0)))
    return analyse_loop("pitch SAS", cl, loop)


class _Builder:
    """Plant + controller states, with every signal written as (row over the states, gain on the
    reference)."""

    def __init__(self, plant: Any) -> None:
        self.plant = plant
        self.names = list(plant.state_labels)
        n = plant.nstates
        self.a = plant.A.copy()
        self.b = plant.B.copy()
        self.ref_rows = np.zeros(
            n
        )  # direct effect of the reference on controller-state derivatives
        self.u_rows: dict[str, tuple[Any, float]] = {}  # input name -> (row, ref gain)

    def add_state(self, name):
        n = self.a.shape[0]
        self.a = np.pad(self.a, ((0, 1), (0, 1)))
        self.b = np.pad(self.b, ((0, 1), (0, 0)))
        self.ref_rows = np.append(self.ref_rows, 0.0)
        self.u_rows = {k: (np.append(r, 0.0), g) for k, (r, g) in self.u_rows.items()}
        self.names.append(name)
        return n

    def e(self, name, gain=1.0):
        row = np.zeros(self.a.shape[0])
        row[self.names.index(name)] = gain
        return row

    def pad(self, row):
        return np.pad(row, (0, self.a.shape[0] - row.size))

    def system(self, output, broken_at):
        """(closed loop ref → output, loop transfer broken at input ``broken_at``)."""
        a_cl = self.a.copy()
        b_ref = self.ref_rows.copy()
        a_open = self.a.copy()
        for name, (row, g) in self.u_rows.items():
            bi = self.b[:, input_index(self.plant, name)]
            row = self.pad(row)
            a_cl += np.outer(bi, row)
            b_ref = b_ref + bi * g
            if name != broken_at:
                a_open += np.outer(bi, row)
        c = self.e(output)[None, :]
        cl_sys = control.ss(
            a_cl,
            b_ref[:, None],
            c,
            0.0,
            states=list(self.names),
            inputs=["reference"],
            outputs=[output],
        )
        k_row, _ = self.u_rows[broken_at]
        bb = self.b[:, [input_index(self.plant, broken_at)]]
        loop = clean_tf(control.ss2tf(control.ss(a_open, bb, -self.pad(k_row)[None, :], 0.0)))
        return cl_sys, loop


def _add_yaw_damper(bld, gains, airspeed_mps):
    """δr = −k_r (r − ω0 x_w) − k_β v/V with ẋ_w = −ω0 x_w + r (W(s) r = r − ω0 x_w)."""
    row = -bld.e("r_radps", gains.k_r)
    if gains.washout_omega0_radps > 0.0:
        j = bld.add_state("x_washout")
        row = bld.pad(row)
        bld.a[j, bld.names.index("r_radps")] = 1.0
        bld.a[j, j] = -gains.washout_omega0_radps
        row[j] = gains.k_r * gains.washout_omega0_radps
    if gains.k_beta:
        if airspeed_mps is None:
            raise ValueError("yaw damper with k_beta needs airspeed_mps (beta = v / V)")
        row = bld.pad(row) - bld.e("v_mps", gains.k_beta / airspeed_mps)
    bld.u_rows["rudder"] = (row, 0.0)


def lateral_loops(
    lat: Any,
    loop: str,
    roll_gains: "RollGains | None" = None,
    yaw_gains: "YawDamperGains | None" = None,
    heading_gains: "HeadingHoldGains | None" = None,
    airspeed_mps: float | None = None,
) -> "LoopAnalysis":
    """Lateral model with the selected loops closed.

    ``loop``: ``"yaw"`` (yaw damper only; reference = aileron, output φ), ``"inner"`` (p/p_r),
    ``"outer"`` (φ/φ_r) or ``"heading"`` (ψ/ψ_r).  The yaw damper is closed when ``yaw_gains`` is
    given.  Loop transfer broken at the rudder for ``"yaw"``, else at the aileron.
    """
    lat = as_statespace(lat)
    if loop == "heading":
        lat = augment_lat_heading(lat)
    bld = _Builder(lat)
    if yaw_gains is not None:
        _add_yaw_damper(bld, yaw_gains, airspeed_mps)
    if loop == "yaw":
        if yaw_gains is None:
            raise ValueError("loop 'yaw' needs yaw_gains")
        bld.u_rows["aileron"] = (np.zeros(bld.a.shape[0]), 1.0)
        cl_sys, _ = bld.system("phi_rad", "aileron")
        _, loop_tf = bld.system("phi_rad", "rudder")
        return analyse_loop("yaw damper", cl_sys, loop_tf)
    g = roll_gains
    if g is None:
        raise ValueError(f"loop {loop!r} needs roll_gains")
    if loop == "inner":
        p_r = (np.zeros(bld.a.shape[0]), 1.0)
        out = "p_radps"
    else:
        if loop == "heading":
            if heading_gains is None:
                raise ValueError("loop 'heading' needs heading_gains")
            phi_r = (-bld.e("psi_rad", heading_gains.k_psi), heading_gains.k_psi)
            out = "psi_rad"
        elif loop == "outer":
            phi_r = (np.zeros(bld.a.shape[0]), 1.0)
            out = "phi_rad"
        else:
            raise ValueError(f"loop must be yaw, inner, outer or heading, got {loop!r}")
        err = (phi_r[0] - bld.e("phi_rad"), phi_r[1])  # φ_r − φ
        p_row, p_ref = g.k_phi * err[0], g.k_phi * err[1]
        if g.ki_phi_per_s2 > 0.0:
            j = bld.add_state("x_roll_integral")
            bld.a[j, :] = bld.pad(err[0])
            bld.ref_rows[j] = err[1]
            p_row = bld.pad(p_row)
            p_row[j] = g.ki_phi_per_s2
        p_r = (p_row, p_ref)
    da_row = g.k_p * (bld.pad(p_r[0]) - bld.e("p_radps"))
    bld.u_rows["aileron"] = (da_row, g.k_p * p_r[1])
    bld.u_rows = {k: (bld.pad(r), gg) for k, (r, gg) in bld.u_rows.items()}
    cl_sys, loop_tf = bld.system(out, "aileron")
    return analyse_loop(
        {"inner": "roll rate", "outer": "roll attitude", "heading": "heading hold"}[loop],
        cl_sys,
        loop_tf,
    )


def yaw_damper(
    lat: Any, gains: "YawDamperGains", airspeed_mps: float | None = None
) -> "LoopAnalysis":
    """Yaw damper δr = −k_r W(s) r (− k_β β) on the lateral model: closed loop aileron → φ, its
    poles, and the loop broken at the rudder."""
    return lateral_loops(lat, "yaw", yaw_gains=gains, airspeed_mps=airspeed_mps)


def roll_inner_pure_roll(
    l_p: float, l_da: float, k_p: float
) -> "tuple[LoopAnalysis, float, float]":
    """Seed 001 pure-roll approximation: G_pδa = L_δa/(s − L_p), closed loop k_p L_δa/(s − L_p +
    k_p L_δa).

    Returns (LoopAnalysis, steady_state_gain, time_constant_s) with
    gain = −k_p L_δa/(L_p − k_p L_δa), τ = |1/(L_p − k_p L_δa)|.
    """
    g = control.tf([l_da], [1.0, -l_p])
    loop = k_p * g
    res = analyse_loop("roll rate (pure roll)", control.feedback(loop, 1), loop)
    lam = l_p - k_p * l_da
    return res, -k_p * l_da / lam, abs(1.0 / lam)


def roll_inner(
    lat: Any,
    roll_gains: "RollGains",
    yaw_gains: "YawDamperGains | None" = None,
    airspeed_mps: float | None = None,
) -> "LoopAnalysis":
    """Inner roll loop on the full lateral model (optionally with the yaw damper closed): p/p_r."""
    return lateral_loops(lat, "inner", roll_gains, yaw_gains, airspeed_mps=airspeed_mps)


def roll_outer(
    lat: Any,
    roll_gains: "RollGains",
    yaw_gains: "YawDamperGains | None" = None,
    airspeed_mps: float | None = None,
) -> "LoopAnalysis":
    """Outer φ loop on the inner p loop on the full lateral model: φ/φ_r (loop broken at the
    aileron)."""
    return lateral_loops(lat, "outer", roll_gains, yaw_gains, airspeed_mps=airspeed_mps)


def heading_hold(
    lat: Any,
    roll_gains: "RollGains",
    heading_gains: "HeadingHoldGains",
    yaw_gains: "YawDamperGains | None" = None,
    airspeed_mps: float | None = None,
) -> "LoopAnalysis":
    """ψ/ψ_r with φ_r = k_ψ (ψ_r − ψ) on the roll loops (+ yaw damper); lateral model augmented
    with ψ."""
    return lateral_loops(lat, "heading", roll_gains, yaw_gains, heading_gains, airspeed_mps)


def longitudinal_loops(
    lon: Any,
    pitch_gains: "PitchHoldGains",
    alt_gains: "AltitudeHoldGains | None" = None,
    speed_gains: "AirspeedHoldGains | None" = None,
    u0_mps: float | None = None,
) -> "LoopAnalysis":
    """Pitch hold (derivative on θ̇ = q, as flown) [+ altitude hold] [+ auto-throttle] closed on
    the longitudinal model.  Reference θ_r (output θ), or h_r (output h) when ``alt_gains`` is
    given.  Loop broken at the elevator.

    Auto-throttle: δt = k_v (0 − u) + k_iv ∫(0 − u) (speed perturbation held at zero).
    """
    lon = as_statespace(lon)
    h_name = "altitude_m"
    if alt_gains is not None:
        if "z_m" in lon.state_labels and "w_mps" not in lon.state_labels:
            h_name = "z_m"  # seed-000 form: z is the altitude (positive up), ż = V γ
        else:
            if u0_mps is None:
                raise ValueError("altitude hold needs u0_mps (h-dot = u0 theta - w)")
            lon = augment_lon_altitude(lon, u0_mps)
    bld = _Builder(lon)
    n0 = bld.a.shape[0]
    zero = np.zeros(n0)
    if alt_gains is not None:
        hdot_row = lon.A[state_index(lon, h_name)]
        th_row = -alt_gains.k_h_radpm * bld.e(h_name) - alt_gains.k_hdot_radpmps * hdot_row
        th_ref = alt_gains.k_h_radpm
        if alt_gains.ki_h_radpm_s > 0.0:
            j = bld.add_state("x_alt_integral")
            bld.a[j, :] = -bld.e(h_name)
            bld.ref_rows[j] = 1.0
            th_row = bld.pad(th_row)
            th_row[j] = alt_gains.ki_h_radpm_s
        out = h_name
    else:
        th_row, th_ref, out = zero, 1.0, "theta_rad"
    g = pitch_gains.pid_gains()
    err_row = bld.pad(th_row) - bld.e("theta_rad")
    de_row = g.kp * err_row - g.kd_s * bld.e("q_radps")
    de_ref = g.kp * th_ref
    if g.ki_per_s != 0.0:
        j = bld.add_state("x_pitch_integral")
        err_row = bld.pad(err_row)
        bld.a[j, :] = err_row
        bld.ref_rows[j] = th_ref
        de_row = bld.pad(de_row)
        de_row[j] = g.ki_per_s
    if speed_gains is not None:
        dt_row = -speed_gains.k_v_per_mps * bld.e("u_mps")
        if speed_gains.ki_v_per_m > 0.0:
            j = bld.add_state("x_speed_integral")
            bld.a[j, :] = -bld.e("u_mps")
            dt_row = bld.pad(dt_row)
            dt_row[j] = speed_gains.ki_v_per_m
        bld.u_rows["throttle"] = (dt_row, 0.0)
    bld.u_rows["elevator"] = (de_row, de_ref)
    bld.u_rows = {k: (bld.pad(r), gg) for k, (r, gg) in bld.u_rows.items()}
    cl_sys, loop_tf = bld.system(out, "elevator")
    return analyse_loop(
        "altitude hold" if alt_gains is not None else "pitch hold (flown form)", cl_sys, loop_tf
    )


def altitude_hold(
    lon: Any,
    pitch_gains: "PitchHoldGains",
    alt_gains: "AltitudeHoldGains",
    u0_mps: float | None,
    speed_gains: "AirspeedHoldGains | None" = None,
) -> "LoopAnalysis":
    """h/h_r: θ_r = k_h (h_r − h) − k_ḣ ḣ (+ k_ih ∫) on the pitch hold (+ auto-throttle)."""
    return longitudinal_loops(lon, pitch_gains, alt_gains, speed_gains, u0_mps)
