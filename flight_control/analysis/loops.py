"""The autopilot's loops as single-gain state-feedback loops, for root loci and Bode plots.

Every loop is written as ``u = −(k_fixed + g · k_unit) x`` on a plant (A, b) whose other loops are
already closed, with controller states (integrator, washout) appended to x.  Then

* the closed-loop poles at gain g are eig(A − b (k_fixed + g k_unit));
* the root locus in g is that of 1 + g L_g(s) = 0 with L_g(s) = k_unit (sI − A + b k_fixed)⁻¹ b
  (python-control ``root_locus_map``);
* the loop broken at the actuator (negative-feedback convention, Bode and margins) is
  L(s) = (k_fixed + g k_unit)(sI − A)⁻¹ b (python-control ``margin``).

Loops (seed 001's Boeing 747 at 40,000 ft, M 0.8: :func:`flight_control.design.seed001_b747_lon`,
``..._lat``; the seed's design gains, :func:`flight_control.design.design_b747_seed`):

=======================  =======================================  ==========  =============
name                     law                                       gain g      design g
=======================  =======================================  ==========  =============
pitch-hold-p             δe = K (θ_r − θ)                          K           −0.5
pitch-hold-pi            δe = K (1 + 1/s)(θ_r − θ)                 K           −0.5
pitch-hold-pid           δe = K (1 + 1/s + s)(θ_r − θ)             K           −0.5
pitch-sas                δe = −k_θ (θ − θ_r) − k_q q, k_θ = −0.5   k_q         −1
yaw-damper               δr = −k_r s/(s + 0.1) r                   k_r         −1.9
yaw-damper-no-washout    δr = −k_r r                               k_r         −1.9
roll-inner-pure          δa = k_p (p_r − p) on L_δa/(s − L_p)      k_p         −1
roll-inner               δa = k_p (p_r − p), yaw damper closed     k_p         −1
roll-outer               p_r = k_φ (φ_r − φ), k_p = −1, damper     k_φ         1.5
missile-q-damper         δm = −k_q q (seed 000 printed model)      k_q         −0.3
quad-roll, quad-pitch    L_c = −k1 p − k2 φ (hover, seed 001)      k2          ω_n² I
quad-altitude            Z_c = −k_z z − k_w w                      k_z         m ω_n²
quad-yaw                 N_c = −k_ψ ψ − k_r r                      k_ψ         I_z ω_n²
quad-position-x, -y      M_c (L_c) = −K (x, u, θ, q), vary k_x     k_x, k_y    −k3 k4, k3 k4
=======================  =======================================  ==========  =============

The quadrotor loops take their gains from the vehicle's gains file (pole placement).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

_B747 = ("pitch-hold-p", "pitch-hold-pi", "pitch-hold-pid", "pitch-sas")
_B747_LAT = ("yaw-damper", "yaw-damper-no-washout", "roll-inner-pure", "roll-inner", "roll-outer")
_QUAD = (
    "quad-roll",
    "quad-pitch",
    "quad-altitude",
    "quad-yaw",
    "quad-position-x",
    "quad-position-y",
)
LOOPS: tuple[str, ...] = (*_B747, *_B747_LAT, "missile-q-damper", *_QUAD)


@dataclass(frozen=True)
class Loop:
    """One single-gain loop (module docstring).

    name, law : the loop and its control law in words
    gain_name : the gain varied (``K``, ``k_q``, ...); design_gain : the design value
    a, b : plant with the other loops closed, controller states appended (n×n, n×1)
    k_fixed, k_unit : feedback rows (n,) with u = −(k_fixed + g k_unit) x
    state_names : names of x; model : where the plant comes from
    """

    name: str
    law: str
    gain_name: str
    design_gain: float
    a: npt.NDArray[np.float64]
    b: npt.NDArray[np.float64]
    k_fixed: npt.NDArray[np.float64]
    k_unit: npt.NDArray[np.float64]
    state_names: tuple[str, ...]
    model: str

    def closed_loop_poles(self, gain: float | None = None) -> npt.NDArray[np.complex128]:
        """Eigenvalues of A − b (k_fixed + g k_unit) [1/s], sorted by real then imaginary part."""
        g = self.design_gain if gain is None else gain
        k = (self.k_fixed + g * self.k_unit)[None, :]
        p = np.asarray(np.linalg.eigvals(self.a - self.b @ k), dtype=complex)
        return p[np.lexsort((p.imag, p.real))]

    def gain_tf(self) -> Any:
        """L_g(s) = k_unit (sI − A + b k_fixed)⁻¹ b: 1 + g L_g = 0 is the closed loop."""
        import control

        from flight_control.statespace import clean_tf as clean

        sys = control.ss(self.a - self.b @ self.k_fixed[None, :], self.b, self.k_unit[None, :], 0)
        return clean(control.ss2tf(sys))

    def loop_tf(self, gain: float | None = None) -> Any:
        """L(s) broken at the actuator, (k_fixed + g k_unit)(sI − A)⁻¹ b (negative feedback)."""
        import control

        from flight_control.statespace import clean_tf as clean

        g = self.design_gain if gain is None else gain
        k = (self.k_fixed + g * self.k_unit)[None, :]
        return clean(control.ss2tf(control.ss(self.a, self.b, k, 0)))

    def locus(self, gains: npt.ArrayLike) -> npt.NDArray[np.complex128]:
        """Closed-loop poles for each gain: array (len(gains), n)."""
        return np.array([self.closed_loop_poles(float(g)) for g in np.atleast_1d(gains)])

    def default_gains(self, n: int = 600) -> npt.NDArray[np.float64]:
        """0 … 4 × the design gain (same sign), denser near 0 (log spacing)."""
        g = self.design_gain if self.design_gain != 0.0 else 1.0
        return np.concatenate([[0.0], g * np.logspace(-3, math.log10(4.0), n)])

    def margins(self, gain: float | None = None) -> dict[str, float]:
        """python-control ``margin`` of :meth:`loop_tf`: gain margin [-] (inf if none), phase
        margin [deg], phase- and gain-crossover frequencies [rad/s]."""
        import control

        gm, pm, wpc, wgc = control.margin(self.loop_tf(gain))
        return {
            "gain_margin": float(gm),
            "gain_margin_db": 20.0 * math.log10(gm) if gm > 0 and math.isfinite(gm) else math.inf,
            "phase_margin_deg": float(pm),
            "phase_crossover_radps": float(wpc),
            "gain_crossover_radps": float(wgc),
        }


def _e(n: int, i: int) -> npt.NDArray[np.float64]:
    v = np.zeros(n)
    v[i] = 1.0
    return v


def _b747_lon(name: str) -> Loop:
    from flight_control import design

    lon = design.seed001_b747_lon()
    a0, b0 = np.asarray(lon.A), np.asarray(lon.B)[:, [0]]
    names = ("u_mps", "w_mps", "q_radps", "theta_rad")
    ith, iq = 3, 2
    if name == "pitch-sas":
        return Loop(
            name,
            "δe = −k_θ (θ − θ_r) − k_q q, k_θ = −0.5 (seed 001)",
            "k_q",
            -1.0,
            a0,
            b0,
            -0.5 * _e(4, ith),
            _e(4, iq),
            names,
            "seed 001 747 longitudinal",
        )
    if name == "pitch-hold-p":
        return Loop(
            name,
            "δe = K (θ_r − θ) (seed 001)",
            "K",
            -0.5,
            a0,
            b0,
            np.zeros(4),
            _e(4, ith),
            names,
            "seed 001 747 longitudinal",
        )
    # PI / PID: integrator state x_i, ẋ_i = θ_r − θ; δe = K (θ_r − θ + x_i [− θ̇]), θ̇ = q
    a = np.zeros((5, 5))
    a[:4, :4] = a0
    a[4, ith] = -1.0
    b = np.vstack([b0, [[0.0]]])
    unit = _e(5, ith) - _e(5, 4)
    law = "δe = K (1 + 1/s)(θ_r − θ)"
    if name == "pitch-hold-pid":
        unit = unit + _e(5, iq)  # the derivative of the error is −θ̇ = −q
        law = "δe = K (1 + 1/s + s)(θ_r − θ)"
    return Loop(
        name,
        law + " (seed 001)",
        "K",
        -0.5,
        a,
        b,
        np.zeros(5),
        unit,
        (*names, "x_pitch_integral"),
        "seed 001 747 longitudinal",
    )


def _b747_lat(name: str) -> Loop:
    from flight_control import design

    lat = design.seed001_b747_lat()
    a0, bb = np.asarray(lat.A), np.asarray(lat.B)
    b_a, b_r = bb[:, [0]], bb[:, [1]]
    names = ("v_mps", "p_radps", "r_radps", "phi_rad")
    ip, ir, iphi = 1, 2, 3
    model = "seed 001 747 lateral"
    if name == "roll-inner-pure":
        l_p, l_da = a0[ip, ip], b_a[ip, 0]
        return Loop(
            name,
            "δa = k_p (p_r − p) on G = L_δa/(s − L_p) (seed 001 pure roll)",
            "k_p",
            -1.0,
            np.array([[l_p]]),
            np.array([[l_da]]),
            np.zeros(1),
            np.ones(1),
            ("p_radps",),
            model + ", pure-roll approximation",
        )
    # yaw damper with washout: x_w' = −ω0 x_w + r, δr = −k_r (r − ω0 x_w)
    w0 = 0.1
    if name == "yaw-damper-no-washout":
        return Loop(
            name,
            "δr = −k_r r (seed 001, no washout)",
            "k_r",
            -1.9,
            a0,
            b_r,
            np.zeros(4),
            _e(4, ir),
            names,
            model,
        )
    a = np.zeros((5, 5))
    a[:4, :4] = a0
    a[4, ir], a[4, 4] = 1.0, -w0
    b_r5, b_a5 = np.vstack([b_r, [[0.0]]]), np.vstack([b_a, [[0.0]]])
    yaw_unit = _e(5, ir) - w0 * _e(5, 4)
    names5 = (*names, "x_washout")
    if name == "yaw-damper":
        return Loop(
            name,
            "δr = −k_r s/(s + 0.1) r (seed 001 washout)",
            "k_r",
            -1.9,
            a,
            b_r5,
            np.zeros(5),
            yaw_unit,
            names5,
            model,
        )
    a_yd = a - b_r5 @ (-1.9 * yaw_unit)[None, :]  # the damper closed at k_r = −1.9
    if name == "roll-inner":
        return Loop(
            name,
            "δa = k_p (p_r − p), yaw damper k_r = −1.9 closed (seed 001)",
            "k_p",
            -1.0,
            a_yd,
            b_a5,
            np.zeros(5),
            _e(5, ip),
            names5,
            model,
        )
    # roll-outer: δa = k_p (k_φ (φ_r − φ) − p) → u = −(k_p p + k_p k_φ φ)
    return Loop(
        name,
        "p_r = k_φ (φ_r − φ), δa = k_p (p_r − p), k_p = −1, yaw damper closed (seed 001)",
        "k_phi",
        1.5,
        a_yd,
        b_a5,
        -1.0 * _e(5, ip),
        -1.0 * _e(5, iphi),
        names5,
        model,
    )


def _missile() -> Loop:
    from flight_control.analysis.linear_model import load_model

    m = load_model("seed000_printed").submodel(["V_rel", "gamma_rad", "alpha_rad", "q_radps"])
    return Loop(
        "missile-q-damper",
        "δm = −k_q q (seed 000 printed model, docs/autopilot.md)",
        "k_q",
        -0.3,
        np.asarray(m.A),
        np.asarray(m.B),
        np.zeros(4),
        _e(4, 3),
        tuple(m.x_names),
        "seed 000 printed (V, γ, α, q)",
    )


def _quad(name: str, vehicle: str, gains_file: str | None) -> Loop:
    from flight_control.quadrotor.design import pole_placement_gains
    from flight_control.quadrotor.gains_file import load_gains
    from flight_sim.quadrotor import QuadrotorPlant
    from flight_sim.quadrotor_linear import hover_models
    from flight_sim.vehicle import load_vehicle_file

    plant = load_vehicle_file(vehicle).plant
    if not isinstance(plant, QuadrotorPlant):
        raise ValueError(f"--vehicle {vehicle}: loop {name} needs a quadrotor vehicle")
    gf = load_gains(gains_file or f"quad_{plant.params.name}")
    k = pole_placement_gains(plant.params, gf.pole_placement)
    hm = hover_models(plant)
    if name in ("quad-position-x", "quad-position-y"):
        sub, rows = (hm.longitudinal, k.k_lon) if name.endswith("x") else (hm.lateral, k.k_lat)
        a = np.where(np.abs(np.asarray(sub.A)) < 1e-6, 0.0, np.asarray(sub.A))
        kk = np.array(rows, dtype=float)
        axis = name[-1]
        return Loop(
            name,
            f"outer position loop on {axis} with the velocity and attitude loops closed "
            f"(seed 001 k4 = 1/T, {os.path.basename(gf.file or '')})",
            f"k_{axis}",
            float(kk[0]),
            a,
            np.asarray(sub.B),
            np.concatenate([[0.0], kk[1:]]),
            np.array([1.0, 0.0, 0.0, 0.0]),
            tuple(sub.x_names),
            f"{plant.params.name} at hover",
        )
    sub, rows, idx, law, gname = {
        "quad-roll": (hm.lateral, k.k_lat, (2, 3), "L_c = −k1 p − k2 φ", "k2"),
        "quad-pitch": (hm.longitudinal, k.k_lon, (2, 3), "M_c = −k1 q − k2 θ", "k2"),
        "quad-altitude": (hm.vertical, k.k_vert, (0, 1), "Z_c = −k_z z − k_w w", "k_z"),
        "quad-yaw": (hm.spin, k.k_spin, (0, 1), "N_c = −k_ψ ψ − k_r r", "k_psi"),
    }[name]
    a = np.asarray(sub.A)[np.ix_(idx, idx)]
    b = np.asarray(sub.B)[list(idx), :]
    kk = np.array([rows[i] for i in idx])
    a = np.where(np.abs(a) < 1e-6, 0.0, a)  # hover drag residue of the finite differences
    return Loop(
        name,
        f"{law} (seed 001 pole placement, {os.path.basename(gf.file or '')})",
        gname,
        float(kk[0]),
        a,
        b,
        np.array([0.0, kk[1]]),
        np.array([1.0, 0.0]),
        tuple(sub.x_names[i] for i in idx),
        f"{plant.params.name} at hover",
    )


def loop(name: str, vehicle: str | None = None, gains_file: str | None = None) -> Loop:
    """The :class:`Loop` called ``name`` (:data:`LOOPS`); quadrotor loops need ``vehicle``."""
    if name in _B747:
        return _b747_lon(name)
    if name in _B747_LAT:
        return _b747_lat(name)
    if name == "missile-q-damper":
        return _missile()
    if name in _QUAD:
        if not vehicle:
            raise ValueError(f"--loop {name} needs --vehicle (a quadrotor, e.g. x500)")
        return _quad(name, vehicle, gains_file)
    raise KeyError(f"no loop {name!r} (valid loops: {', '.join(LOOPS)})")
