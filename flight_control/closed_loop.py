"""Closed-loop linear analysis of the autopilot loops with python-control.

Each function combines a plant linear model (a ``control.StateSpace`` whose states and inputs carry the
names used below, see :func:`flight_control.design.seed001_b747_lon` / ``..._lat``, or any object with
``A``, ``B`` and state/input names, see :func:`as_statespace`) with one loop of
:mod:`flight_control.autopilot`, and returns a :class:`LoopAnalysis`: the closed-loop system from the
reference to the controlled output, its poles, the loop transfer function broken at the actuator and
its gain/phase margins, and step metrics (``control.step_info``).

The controllers are analysed in continuous time: at 100 Hz the zero-order hold adds a phase lag of
ωT/2 = 0.3° at 1 rad/s, negligible against the margins reported.

Named states (SI): longitudinal ``u`` [m/s], ``w`` [m/s], ``q`` [rad/s], ``theta`` [rad] (+ ``h`` [m] when
augmented); lateral ``v`` [m/s], ``p`` [rad/s], ``r`` [rad/s], ``phi`` [rad] (+ ``psi`` [rad]); inputs
``elevator``, ``throttle``, ``aileron``, ``rudder`` (rad, fraction).  Signs: :mod:`flight_sim.aero.base`.
"""
from dataclasses import dataclass

import control
import numpy as np

from flight_control.analysis.linear_model import LinearModel
from flight_control.analysis.modes import modes as analysis_modes

# ------------------------------------------------------------------------------- model access


def as_statespace(model):
    """A ``control.StateSpace`` from a StateSpace, or from an object with ``A``, ``B`` (optional ``C``,
    ``D``) and state/input names in ``x_names``/``state_names`` and ``u_names``/``input_names``."""
    if isinstance(model, control.StateSpace):
        return model
    a = np.asarray(model.A, dtype=float)
    b = np.asarray(model.B, dtype=float)
    xs = next((getattr(model, k) for k in ("x_names", "state_names", "states") if hasattr(model, k)), None)
    us = next((getattr(model, k) for k in ("u_names", "input_names", "inputs") if hasattr(model, k)), None)
    if xs is None or us is None:
        raise TypeError("linear model needs state and input names (x_names/state_names, u_names/input_names)")
    # Analyses here read states, not outputs: the state-space form always has outputs = states.
    return control.ss(a, b, np.eye(a.shape[0]), np.zeros((a.shape[0], b.shape[1])), states=list(xs),
                      inputs=list(us), outputs=list(xs))


def drop_states(sys, names):
    """The model without the named states (rows and columns removed; for states nothing else depends on,
    such as the altitude z of seed 000, whose pole at 0 would otherwise stay in every closed loop)."""
    sys = as_statespace(sys)
    keep = [i for i, s in enumerate(sys.state_labels) if s not in names]
    xs = [sys.state_labels[i] for i in keep]
    return control.ss(sys.A[np.ix_(keep, keep)], sys.B[keep, :], np.eye(len(keep)), 0.0, states=xs,
                      inputs=list(sys.input_labels), outputs=xs)


def _idx(labels, name, what):
    try:
        return list(labels).index(name)
    except ValueError:
        raise KeyError(f"{what} {name!r} not in model (has: {', '.join(labels)})") from None


def state_index(sys, name):
    return _idx(sys.state_labels, name, "state")


def input_index(sys, name):
    return _idx(sys.input_labels, name, "input")


def clean_tf(tf, rel_tol=1e-9):
    """Drop numerically-zero leading numerator coefficients (a 1e-16 s³ term from ss2tf would add a
    spurious zero at ~1e15 rad/s)."""
    num = np.atleast_1d(np.squeeze(tf.num[0][0])).astype(float)
    den = np.atleast_1d(np.squeeze(tf.den[0][0])).astype(float)
    scale = max(np.max(np.abs(num)), 1e-300)
    while num.size > 1 and abs(num[0]) < rel_tol * scale:
        num = num[1:]
    return control.tf(num, den)


def siso_tf(sys, input_name, state_name):
    """Transfer function from a named input to a named state (output = that state)."""
    sys = as_statespace(sys)
    i, j = input_index(sys, input_name), state_index(sys, state_name)
    c = np.zeros((1, sys.nstates))
    c[0, j] = 1.0
    return clean_tf(control.ss2tf(control.ss(sys.A, sys.B[:, [i]], c, 0.0)))


def augment_lon_altitude(lon, u0_mps):
    """Add ``altitude_m`` h [m]: ḣ = u0 sin θ − w cos θ ≈ u0 θ − w at θ0 = 0 (level trim, stability axes)."""
    lon = as_statespace(lon)
    n = lon.nstates
    a = np.zeros((n + 1, n + 1))
    a[:n, :n] = lon.A
    a[n, state_index(lon, "theta_rad")] = u0_mps
    a[n, state_index(lon, "w_mps")] = -1.0
    b = np.vstack([lon.B, np.zeros((1, lon.ninputs))])
    names = list(lon.state_labels) + ["altitude_m"]
    return control.ss(a, b, np.eye(n + 1), 0.0, states=names, inputs=list(lon.input_labels), outputs=names)


def augment_lat_heading(lat, theta0_rad=0.0):
    """Add ``psi`` [rad]: ψ̇ = r sec θ0 (seed 001 "Augmented State Space Dynamics Matrix")."""
    lat = as_statespace(lat)
    n = lat.nstates
    a = np.zeros((n + 1, n + 1))
    a[:n, :n] = lat.A
    a[n, state_index(lat, "r_radps")] = 1.0 / np.cos(theta0_rad)
    b = np.vstack([lat.B, np.zeros((1, lat.ninputs))])
    names = list(lat.state_labels) + ["psi_rad"]
    return control.ss(a, b, np.eye(n + 1), 0.0, states=names, inputs=list(lat.input_labels), outputs=names)


# ------------------------------------------------------------------------------- metrics


def named_modes(sys):
    """Modes of a (closed-loop) state-space system named by participation factors with the analysis
    tools (:func:`flight_control.analysis.modes.modes`): "short period", "phugoid", "dutch roll",
    "roll subsidence", "spiral", ...; controller states (washout, integrators) count as unknown kinds."""
    sys = as_statespace(sys)
    n = sys.nstates
    lm = LinearModel(sys.A, sys.B, None, None, tuple(sys.state_labels), ("",) * n, tuple(sys.input_labels))
    return analysis_modes(lm)


def find_named_mode(sys, name):
    """The first mode of ``sys`` called ``name`` (KeyError listing the names found)."""
    ms = named_modes(sys)
    for m in ms:
        if m.name == name:
            return m
    raise KeyError(f"no mode named {name!r} (found: {', '.join(m.name for m in ms)})")


def modes(a):
    """Eigenvalues of ``a`` with damping ζ and natural frequency ω_n [rad/s], sorted by ω_n.

    Returns a list of ``(eigenvalue, zeta, omega_n)``; one entry per complex pair (positive imaginary
    part) and per real eigenvalue.
    """
    ev = np.linalg.eigvals(np.asarray(a, dtype=float))
    out = []
    for e in ev:
        if e.imag < -1e-12:
            continue
        wn = abs(e)
        out.append((complex(e), -e.real / wn if wn > 0 else 1.0, wn))
    return sorted(out, key=lambda m: m[2])


def oscillatory_modes(a):
    """Only the complex pairs of :func:`modes`."""
    return [m for m in modes(a) if abs(m[0].imag) > 1e-9]


@dataclass(frozen=True)
class LoopAnalysis:
    """Result of one closed-loop analysis.

    Attributes
    ----------
    name : str
    closed_loop : control.StateSpace or TransferFunction   reference → controlled output
    loop_tf : control.TransferFunction   L(s) broken at the actuator (negative feedback convention)
    poles : ndarray                      closed-loop poles [rad/s]
    gain_margin : float                  [-] (inf when the phase never crosses −180°)
    phase_margin_deg : float             [deg]
    gain_crossover_radps, phase_crossover_radps : float
    dc_gain : float                      closed-loop steady-state gain output/reference
    """

    name: str
    closed_loop: object
    loop_tf: object
    poles: np.ndarray
    gain_margin: float
    phase_margin_deg: float
    phase_crossover_radps: float
    gain_crossover_radps: float
    dc_gain: float

    def step_info(self, t_final_s, settling_threshold=0.02, n=4001):
        """``control.step_info`` of the closed loop over [0, t_final_s] (2 % settling by default)."""
        t = np.linspace(0.0, t_final_s, n)
        return control.step_info(self.closed_loop, T=t, SettlingTimeThreshold=settling_threshold)

    def step_response(self, t_final_s, n=4001):
        t = np.linspace(0.0, t_final_s, n)
        resp = control.step_response(self.closed_loop, T=t)
        return np.asarray(resp.time), np.asarray(np.squeeze(resp.outputs))

    @property
    def min_damping(self):
        """Smallest damping ratio among the closed-loop oscillatory poles (1 if none)."""
        z = [-p.real / abs(p) for p in self.poles if abs(p.imag) > 1e-9]
        return min(z) if z else 1.0


def _margins(loop_tf):
    gm, pm, wpc, wgc = control.margin(loop_tf)
    return float(gm), float(pm), float(wpc), float(wgc)


def _analysis(name, cl, loop_tf):
    poles = np.sort_complex(control.poles(cl))
    gm, pm, wpc, wgc = _margins(loop_tf)
    return LoopAnalysis(name, cl, loop_tf, poles, gm, pm, wpc, wgc, float(np.squeeze(control.dcgain(cl))))


def root_locus(open_loop_tf, gains):
    """Closed-loop poles of 1 + k G(s) = 0 for each k in ``gains`` (seed 001 "TFs and Root Loci").

    Returns an array (len(gains), n) of roots of den(s) + k num(s), each row sorted.
    """
    g = clean_tf(open_loop_tf)
    num = np.atleast_1d(np.squeeze(g.num[0][0])).astype(float)
    den = np.atleast_1d(np.squeeze(g.den[0][0])).astype(float)
    num = np.concatenate([np.zeros(den.size - num.size), num])
    return np.array([np.sort_complex(np.roots(den + k * num)) for k in np.atleast_1d(gains)])


# ------------------------------------------------------------------------------- loops


def pid_tf(kp, ki=0.0, kd=0.0, tau_d=0.0):
    """C(s) = k_p + k_i/s + k_d s/(τ_d s + 1) (improper when k_d ≠ 0 and τ_d = 0; fine inside L(s))."""
    s = control.tf("s")
    c = control.tf([kp], [1.0])
    if ki:
        c = c + ki / s
    if kd:
        c = c + kd * s / (tau_d * s + 1.0)
    return c


def pitch_hold(lon, gains):
    """Pitch hold J(s)(θ_r − θ) on the longitudinal model (seed 001): θ/θ_r.

    ``gains`` a :class:`flight_control.autopilot.PitchHoldGains`; J acts on the error as in the seed.
    """
    g = gains.pid_gains()
    j = pid_tf(g.kp, g.ki_per_s, g.kd_s, g.derivative_filter_s)
    loop = clean_tf(j * siso_tf(lon, "elevator", "theta_rad"))
    return _analysis(f"pitch hold {gains.variant}", control.feedback(loop, 1), loop)


def pitch_sas(lon, gains):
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
    cl = control.ss(lon.A - b @ k, b * gains.k_theta, c, 0.0, states=list(lon.state_labels),
                    inputs=["theta_ref"], outputs=["theta_rad" if "theta_rad" in lon.state_labels else "q_radps"])
    loop = clean_tf(control.ss2tf(control.ss(lon.A, b, k, 0.0)))
    return _analysis("pitch SAS", cl, loop)


class _Builder:
    """Plant + controller states, with every signal written as (row over the states, gain on the reference)."""

    def __init__(self, plant):
        self.plant = plant
        self.names = list(plant.state_labels)
        n = plant.nstates
        self.a = plant.A.copy()
        self.b = plant.B.copy()
        self.ref_rows = np.zeros(n)      # direct effect of the reference on controller-state derivatives
        self.u_rows = {}                 # input name -> (row, ref gain)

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
        n = self.a.shape[0]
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
        cl_sys = control.ss(a_cl, b_ref[:, None], c, 0.0, states=list(self.names), inputs=["reference"],
                            outputs=[output])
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


def lateral_loops(lat, loop, roll_gains=None, yaw_gains=None, heading_gains=None, airspeed_mps=None):
    """Lateral model with the selected loops closed.

    ``loop``: ``"yaw"`` (yaw damper only; reference = aileron, output φ), ``"inner"`` (p/p_r),
    ``"outer"`` (φ/φ_r) or ``"heading"`` (ψ/ψ_r).  The yaw damper is closed when ``yaw_gains`` is given.
    Loop transfer broken at the rudder for ``"yaw"``, else at the aileron.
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
        return _analysis("yaw damper", cl_sys, loop_tf)
    g = roll_gains
    if loop == "inner":
        p_r = (np.zeros(bld.a.shape[0]), 1.0)
        out = "p_radps"
    else:
        if loop == "heading":
            phi_r = (-bld.e("psi_rad", heading_gains.k_psi), heading_gains.k_psi)
            out = "psi_rad"
        elif loop == "outer":
            phi_r = (np.zeros(bld.a.shape[0]), 1.0)
            out = "phi_rad"
        else:
            raise ValueError(f"loop must be yaw, inner, outer or heading, got {loop!r}")
        err = (phi_r[0] - bld.e("phi_rad"), phi_r[1])                     # φ_r − φ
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
    return _analysis({"inner": "roll rate", "outer": "roll attitude", "heading": "heading hold"}[loop], cl_sys, loop_tf)


def yaw_damper(lat, gains, airspeed_mps=None):
    """Yaw damper δr = −k_r W(s) r (− k_β β) on the lateral model: closed loop aileron → φ, its poles,
    and the loop broken at the rudder."""
    return lateral_loops(lat, "yaw", yaw_gains=gains, airspeed_mps=airspeed_mps)


def roll_inner_pure_roll(l_p, l_da, k_p):
    """Seed 001 pure-roll approximation: G_pδa = L_δa/(s − L_p), closed loop k_p L_δa/(s − L_p + k_p L_δa).

    Returns (LoopAnalysis, steady_state_gain, time_constant_s) with
    gain = −k_p L_δa/(L_p − k_p L_δa), τ = |1/(L_p − k_p L_δa)|.
    """
    g = control.tf([l_da], [1.0, -l_p])
    loop = k_p * g
    res = _analysis("roll rate (pure roll)", control.feedback(loop, 1), loop)
    lam = l_p - k_p * l_da
    return res, -k_p * l_da / lam, abs(1.0 / lam)


def roll_inner(lat, roll_gains, yaw_gains=None, airspeed_mps=None):
    """Inner roll loop on the full lateral model (optionally with the yaw damper closed): p/p_r."""
    return lateral_loops(lat, "inner", roll_gains, yaw_gains, airspeed_mps=airspeed_mps)


def roll_outer(lat, roll_gains, yaw_gains=None, airspeed_mps=None):
    """Outer φ loop on the inner p loop on the full lateral model: φ/φ_r (loop broken at the aileron)."""
    return lateral_loops(lat, "outer", roll_gains, yaw_gains, airspeed_mps=airspeed_mps)


def heading_hold(lat, roll_gains, heading_gains, yaw_gains=None, airspeed_mps=None):
    """ψ/ψ_r with φ_r = k_ψ (ψ_r − ψ) on the roll loops (+ yaw damper); lateral model augmented with ψ."""
    return lateral_loops(lat, "heading", roll_gains, yaw_gains, heading_gains, airspeed_mps)


def longitudinal_loops(lon, pitch_gains, alt_gains=None, speed_gains=None, u0_mps=None):
    """Pitch hold (derivative on θ̇ = q, as flown) [+ altitude hold] [+ auto-throttle] closed on the
    longitudinal model.  Reference θ_r (output θ), or h_r (output h) when ``alt_gains`` is given.
    Loop broken at the elevator.

    Auto-throttle: δt = k_v (0 − u) + k_iv ∫(0 − u) (speed perturbation held at zero).
    """
    lon = as_statespace(lon)
    h_name = "altitude_m"
    if alt_gains is not None:
        if "z_m" in lon.state_labels and "w_mps" not in lon.state_labels:
            h_name = "z_m"                 # seed-000 form: z is the altitude (positive up), ż = V γ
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
    return _analysis("altitude hold" if alt_gains is not None else "pitch hold (flown form)", cl_sys, loop_tf)


def altitude_hold(lon, pitch_gains, alt_gains, u0_mps, speed_gains=None):
    """h/h_r: θ_r = k_h (h_r − h) − k_ḣ ḣ (+ k_ih ∫) on the pitch hold (+ auto-throttle)."""
    return longitudinal_loops(lon, pitch_gains, alt_gains, speed_gains, u0_mps)
