"""Quadrotor plant: rigid body + four rotors with first-order motor lag (seed 001, "Quadrotors").

State (flat ``np.ndarray``, 17 entries): the 13 rigid-body entries of :mod:`flight_sim.rigid_body`
(NED position, quaternion [w, x, y, z] of FRD from NED, FRD velocity, FRD body rates) followed by the
four rotor speeds ``omega_rotor_<i>_radps`` (i = 0..3) [rad/s].

Inputs ``rotor_0..rotor_3``: **commanded rotor speeds** [rad/s].  Each command is clipped to
[``omega_min_radps``, ``omega_max_radps``] and the rotor follows it with the first-order lag
``ω̇_i = (sat(ω_cmd,i) − ω_i) / τ_m``; the rotor state therefore never leaves the limits.

Rotor numbering (index i = the seed's rotor i + 1), X configuration, arm ``d`` from the CG::

            x_frd (forward)
                 ^
      rotor 3    |    rotor 0
      (FL, CCW)  |   (FR, CW)
           \\    |    /
             \\  |  /
               [CG] ------> y_frd (right)
             /      \\
           /          \\
      rotor 2        rotor 1
      (RL, CW)       (RR, CCW)

(viewed from above; CW/CCW = spin direction seen from above).  Rotor i sits at
``(x_i, y_i) = d/√2 · (±1, ±1)``: 0 = (+, +), 1 = (−, +), 2 = (−, −), 3 = (+, −).

Forces and moments (seed 001, "Control forces and moments", "Drag forces", "Drag moments"):

* rotor thrust ``f_i = k_f ω_i²`` [N] along −z_frd; reaction torque ``τ_i = k_m f_i`` [N m].
* control wrench ``[Z_c, L_c, M_c, N_c] = M · [f_0, f_1, f_2, f_3]`` with the X mixer

  ``M = [[−1, −1, −1, −1], [−a, −a, a, a], [a, −a, −a, a], [−k_m, k_m, −k_m, k_m]]``, ``a = d/√2``.

  The seed prints the moment-arm entries as ``d/(N√2)``; the "N" is an extraction artefact: the moment
  of a thrust −f along z at (x, y) is ``(−y f, x f)``, which gives ``a = d/√2`` exactly.  The yaw row
  is the reaction torque on the airframe, ``−s_i τ_i`` with ``s_i = +1`` for a rotor spinning
  clockwise seen from above (spin vector along +z_frd), so rotors 0 and 2 spin CW, 1 and 3 CCW.
* drag force ``−ν V_a v_a`` [N] (``D = ½ρ V_a² C_D A = ν V_a²`` along −v_a), ``v_a`` the FRD
  air-relative velocity ``v − R_E^B w_ned``.
* drag moment ``−μ |ω| ω`` [N m].

Rotor gyroscopic and inflow effects are neglected, as in the seed.  The inertia is diagonal
(the seed: symmetric about the x-z and y-z planes, so I_xy = I_yz = I_xz = 0).

Speed: the right-hand side :func:`quad_rhs` and the RK4 step :func:`quad_rk4_step` are written once as
plain Python on float64 arrays and compiled by numba when it is installed (``FLIGHT_SIM_JIT=0``
disables it); ``*_py`` are the interpreted twins the tests compare against.  Rotor numbering, the mixer
and the seed corrections are also in docs/quadrotor.md.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

import numpy as np
import numpy.typing as npt

from flight_sim import frames, kernels, rigid_body
from flight_sim.config import ConfigError, ConfigReader, resolve
from flight_sim.constants import G0_MPS2
from flight_sim.initial_condition import InitialCondition, checked_state
from flight_sim.integrate import RK4
from flight_sim.jit import jit  # also the compiler flight_control.quadrotor imports from here
from flight_sim.kernels import (
    normalize_quaternion,
    quat_dcm_frd_from_ned,
    quat_kinematics,
    rk4_step,
    rotate_frd_from_ned,
    rotate_ned_from_frd,
)
from flight_sim.limits import ChannelLimits, box_limits
from flight_sim.outputs import FlightOutputs, flight_outputs, us76_rho_a, us76_rho_a_p
from flight_sim.plant import ALWAYS_VALID, ValidityReport, specific_force_from_rhs

#: True when the kernels below are numba-compiled (one switch for the project: :mod:`flight_sim.jit`).
HAVE_NUMBA = kernels.HAVE_NUMBA

N_ROTORS = 4
STATE_NAMES = rigid_body.STATE_NAMES + tuple(f"omega_rotor_{i}_radps" for i in range(N_ROTORS))
STATE_UNITS = rigid_body.STATE_UNITS + ("rad/s",) * N_ROTORS
N_STATES = len(STATE_NAMES)
ROTOR_SPEED = slice(13, 13 + N_ROTORS)
INPUT_NAMES = tuple(f"rotor_{i}" for i in range(N_ROTORS))
INPUT_UNITS = ("rad/s",) * N_ROTORS
#: Wrench layout of the mixer, the seed's control vector.
WRENCH_NAMES = ("Z_c", "L_c", "M_c", "N_c")
WRENCH_UNITS = ("N", "N m", "N m", "N m")

#: Spin direction of each rotor seen from above: +1 clockwise (spin vector +z_frd), −1 counter-clockwise.
X_SPIN = (1, -1, 1, -1)
#: Unit-arm X positions (x_frd, y_frd) of rotors 0..3, multiplied by d/√2.
X_SIGNS = ((1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0))

#: Largest acceptable condition number of the mixer; beyond it the allocation is treated as singular.
MIXER_MAX_COND = 1e8


#: A float64 array (state, inputs, parameters); the shapes are in each docstring.
_F64 = npt.NDArray[np.float64]
#: What :meth:`QuadrotorPlant.set_wind_ned_mps` takes: None (calm), a NED vector [m/s] or wind(t).
WindInput = npt.ArrayLike | Callable[[float], npt.ArrayLike] | None


def x_layout(arm_m: float) -> tuple[tuple[float, float], ...]:
    """Rotor positions ((x, y) FRD [m], ...) of the seed's X configuration with arm ``arm_m`` [m]."""
    a = arm_m / math.sqrt(2.0)
    return tuple((sx * a, sy * a) for sx, sy in X_SIGNS)


def mixer_matrix(
    rotor_xy_frd_m: Sequence[Sequence[float]], spin: Sequence[float], k_m_m: float
) -> _F64:
    """Control allocation M (4×4): ``[Z_c, L_c, M_c, N_c] = M · f`` (seed 001).

    Parameters
    ----------
    rotor_xy_frd_m : sequence of 4 (x, y) [m]
        Rotor hub positions in FRD relative to the CG (rotor plane through the CG).
    spin : sequence of 4 of ±1
        +1 clockwise seen from above (reaction yaw torque −k_m f), −1 counter-clockwise.
    k_m_m : float
        Torque-to-thrust ratio k_m = τ/f [m].

    Returns
    -------
    ndarray (4, 4); rows Z_c [N], L_c, M_c, N_c [N m] per newton of rotor thrust.
    """
    m = np.empty((4, N_ROTORS))
    for i, ((x, y), s) in enumerate(zip(rotor_xy_frd_m, spin)):
        m[0, i] = -1.0
        m[1, i] = -y
        m[2, i] = x
        m[3, i] = -s * k_m_m
    return m


def mixer_inverse_x(arm_m: float, k_m_m: float) -> _F64:
    """Analytic inverse of the X mixer: ``f = M⁻¹ [Z_c, L_c, M_c, N_c]`` (the seed's "invert" step).

    The rows of the sign pattern are orthogonal, so ``M⁻¹ = ¼ · Mᵀ`` with each row of M divided by its
    squared scale: ``f_i = ¼ (−Z_c − y_i/a² L_c + x_i/a² M_c − s_i N_c / k_m)`` with a = d/√2.
    """
    a = arm_m / math.sqrt(2.0)
    inv = np.empty((N_ROTORS, 4))
    for i, ((sx, sy), s) in enumerate(zip(X_SIGNS, X_SPIN)):
        inv[i] = 0.25 * np.array([-1.0, -sy / a, sx / a, -s / k_m_m])
    return inv


@dataclass(frozen=True)
class QuadrotorParams:
    """Physical parameters of a quadrotor; validated on construction.

    Attributes
    ----------
    name : str
    mass_kg : float
        Mass [kg], > 0.
    inertia_diag_kgm2 : tuple (I_x, I_y, I_z)
        Principal moments of inertia about the CG in FRD [kg m²], each > 0 (products are zero).
    arm_m : float
        Distance CG → rotor hub d [m], > 0 (X layout: rotors at d/√2 (±1, ±1)).
    k_f : float
        Thrust coefficient [N/(rad/s)²], f = k_f ω², > 0.
    k_m_m : float
        Torque-to-thrust ratio [m], τ = k_m f, > 0.
    motor_time_constant_s : float
        First-order motor lag τ_m [s], > 0.
    omega_min_radps, omega_max_radps : float
        Rotor speed limits [rad/s], 0 ≤ min < max.
    drag_nu_kgpm : float
        Translational drag ν [kg/m] (force −ν V_a v_a), ≥ 0.
    drag_mu_kgm2 : float
        Rotational drag μ [N m/(rad/s)² = kg m²] (moment −μ|ω|ω), ≥ 0.
    rotor_xy_frd_m : tuple of 4 (x, y), optional
        Rotor positions [m]; default the X layout from ``arm_m``.
    spin : tuple of 4 of ±1, optional
        Spin directions (see :data:`X_SPIN`); default X_SPIN.
    g_mps2 : float
        Gravity [m/s²].
    """

    name: str
    mass_kg: float
    inertia_diag_kgm2: tuple[float, float, float]
    arm_m: float
    k_f: float
    k_m_m: float
    motor_time_constant_s: float
    omega_min_radps: float
    omega_max_radps: float
    drag_nu_kgpm: float = 0.0
    drag_mu_kgm2: float = 0.0
    #: None: the X layout of ``arm_m`` (:func:`x_layout`), filled in by ``__post_init__``.
    rotor_xy_frd_m: tuple[tuple[float, float], ...] | None = None
    spin: tuple[float, ...] = X_SPIN
    g_mps2: float = G0_MPS2
    mixer: _F64 = field(init=False, repr=False, compare=False)
    mixer_inv: _F64 = field(init=False, repr=False, compare=False)
    mass_props: rigid_body.MassProperties = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        def positive(name: str, value: float, allow_zero: bool = False) -> None:
            ok = np.isfinite(value) and (value >= 0.0 if allow_zero else value > 0.0)
            if not ok:
                rng = "[0, inf)" if allow_zero else "(0, inf)"
                raise ValueError(f"{name} must be finite and in {rng}, got {value!r}")

        positive("mass_kg", self.mass_kg)
        inertia = tuple(float(v) for v in self.inertia_diag_kgm2)
        if len(inertia) != 3:
            raise ValueError("inertia_diag_kgm2 must have 3 entries (I_x, I_y, I_z)")
        for axis, value in zip("xyz", inertia):
            positive(f"I_{axis}", value)
        object.__setattr__(self, "inertia_diag_kgm2", inertia)
        positive("arm_m", self.arm_m)
        positive("k_f", self.k_f)
        positive("k_m_m", self.k_m_m)
        positive("motor_time_constant_s", self.motor_time_constant_s)
        positive("omega_min_radps", self.omega_min_radps, allow_zero=True)
        positive("omega_max_radps", self.omega_max_radps)
        if not self.omega_max_radps > self.omega_min_radps:
            raise ValueError(
                f"omega_max_radps ({self.omega_max_radps}) must exceed omega_min_radps ({self.omega_min_radps})"
            )
        positive("drag_nu_kgpm", self.drag_nu_kgpm, allow_zero=True)
        positive("drag_mu_kgm2", self.drag_mu_kgm2, allow_zero=True)
        positive("g_mps2", self.g_mps2)
        xy = x_layout(self.arm_m) if self.rotor_xy_frd_m is None else self.rotor_xy_frd_m
        xy = tuple((float(p[0]), float(p[1])) for p in xy)
        if len(xy) != N_ROTORS or not np.all(np.isfinite(xy)):
            raise ValueError("rotor_xy_frd_m must hold 4 finite (x, y) pairs")
        spin = tuple(int(s) for s in self.spin)
        if len(spin) != N_ROTORS or any(s not in (-1, 1) for s in spin):
            raise ValueError(f"spin must be 4 entries of +1 (CW) or -1 (CCW), got {self.spin!r}")
        object.__setattr__(self, "rotor_xy_frd_m", xy)
        object.__setattr__(self, "spin", spin)
        mixer = mixer_matrix(xy, spin, self.k_m_m)
        cond = np.linalg.cond(mixer)
        if not np.isfinite(cond) or cond > MIXER_MAX_COND:
            raise ValueError(
                f"mixer is not invertible (condition number {cond:.3g} > {MIXER_MAX_COND:g}): "
                "rotor positions and spin directions must give independent Z, L, M, N"
            )
        object.__setattr__(self, "mixer", mixer)
        object.__setattr__(self, "mixer_inv", np.linalg.inv(mixer))
        object.__setattr__(
            self,
            "mass_props",
            rigid_body.MassProperties(self.mass_kg, rigid_body.inertia_tensor(*inertia)),
        )
        if self.hover_omega_radps >= self.omega_max_radps:
            raise ValueError(
                f"cannot hover: hover rotor speed {self.hover_omega_radps:.1f} rad/s reaches "
                f"omega_max_radps {self.omega_max_radps}"
            )

    @property
    def thrust_min_n(self) -> float:
        """Smallest thrust of one rotor [N] (at omega_min)."""
        return self.k_f * self.omega_min_radps**2

    @property
    def thrust_max_n(self) -> float:
        """Largest thrust of one rotor [N] (at omega_max)."""
        return self.k_f * self.omega_max_radps**2

    @property
    def hover_thrust_n(self) -> float:
        """Thrust per rotor at hover [N], m g / 4."""
        return self.mass_kg * self.g_mps2 / N_ROTORS

    @property
    def hover_omega_radps(self) -> float:
        """Rotor speed at hover [rad/s], sqrt(m g / (4 k_f))."""
        return math.sqrt(self.hover_thrust_n / self.k_f)


# ----------------------------------------------------------------------------------------------
# Kernels: the right-hand side and an RK4 step as plain Python on float64 arrays, compiled by numba
# when available (``*_py`` are the uncompiled reference versions).

#: Layout of the parameter vector the kernels read (:meth:`QuadrotorPlant.kernel_params`).
P_MASS, P_IX, P_IY, P_IZ, P_G, P_KF, P_INV_TAU, P_WMIN, P_WMAX, P_NU, P_MU = range(11)
P_MIX = 11  # 16 entries: the mixer M row-major (rows Z_c, L_c, M_c, N_c)
P_WIND = 27  # 3 entries: wind NED [m/s]
N_PARAMS = 30


def quad_rhs_py(t: float, x: _F64, u: _F64, prm: _F64, out: _F64) -> _F64:
    """ẋ of the 17-entry quadrotor state (module docstring) for rotor commands ``u`` [rad/s].

    Parameters
    ----------
    t : float [s];  x : float64 (17,);  u : float64 (4,) commanded rotor speeds [rad/s]
    prm : float64 (N_PARAMS,) parameter vector (P_* layout; wind NED in prm[P_WIND:P_WIND+3])
    out : float64 (17,) receives ẋ

    The equations of :mod:`flight_sim.rigid_body` specialised to a diagonal inertia, with the rotor
    forces f_i = k_f ω_i|ω_i| through the mixer, drag −ν V_a v_a and −μ|ω|ω, and the motor lag.

    Why not :func:`flight_sim.kernels.rigid_body_derivatives`: calling it (with the inertia as views
    of ``prm`` and a force/moment scratch) was measured 2.5× slower for the whole fused closed-loop
    step (1.0 µs against 0.41 µs on the bench machine; the kernel itself 200 ns against 30 ns): each
    array view and argument costs reference counting in the compiled call, which the specialised
    scalar form avoids.  ``test_quadrotor.py`` checks this kernel against
    :func:`flight_sim.rigid_body.derivatives` (the general form), so the two cannot drift apart.
    """
    qw = x[3]
    qx = x[4]
    qy = x[5]
    qz = x[6]
    uu = x[7]
    vv = x[8]
    ww = x[9]
    p = x[10]
    q = x[11]
    r = x[12]
    kf = prm[P_KF]
    zc = 0.0
    lc = 0.0
    mc = 0.0
    nc = 0.0
    inv_tau = prm[P_INV_TAU]
    wmin = prm[P_WMIN]
    wmax = prm[P_WMAX]
    for i in range(4):
        wi = x[13 + i]
        fi = kf * wi * abs(wi)
        zc += prm[P_MIX + i] * fi
        lc += prm[P_MIX + 4 + i] * fi
        mc += prm[P_MIX + 8 + i] * fi
        nc += prm[P_MIX + 12 + i] * fi
        ci = u[i]
        if ci < wmin:
            ci = wmin
        elif ci > wmax:
            ci = wmax
        out[13 + i] = (ci - wi) * inv_tau
    # R_E^B (NED -> FRD) entries; air-relative velocity v_a = v − R_E^B wind_ned.
    dcm = quat_dcm_frd_from_ned(qw, qx, qy, qz)
    wind_x, wind_y, wind_z = rotate_frd_from_ned(
        dcm, prm[P_WIND], prm[P_WIND + 1], prm[P_WIND + 2]
    )
    ua = uu - wind_x
    va = vv - wind_y
    wa = ww - wind_z
    # Drag (seed: −ν V_a v_a, −μ |ω| ω).
    nu_v = prm[P_NU] * math.sqrt(ua * ua + va * va + wa * wa)
    mu_w = prm[P_MU] * math.sqrt(p * p + q * q + r * r)
    inv_m = 1.0 / prm[P_MASS]
    g = prm[P_G]
    ix = prm[P_IX]
    iy = prm[P_IY]
    iz = prm[P_IZ]
    out[0], out[1], out[2] = rotate_ned_from_frd(dcm, uu, vv, ww)
    out[3], out[4], out[5], out[6] = quat_kinematics(qw, qx, qy, qz, p, q, r)
    out[7] = -nu_v * ua * inv_m + g * dcm[2] - (q * ww - r * vv)
    out[8] = -nu_v * va * inv_m + g * dcm[5] - (r * uu - p * ww)
    out[9] = (zc - nu_v * wa) * inv_m + g * dcm[8] - (p * vv - q * uu)
    out[10] = (lc - mu_w * p - (iz - iy) * q * r) / ix
    out[11] = (mc - mu_w * q - (ix - iz) * r * p) / iy
    out[12] = (nc - mu_w * r - (iy - ix) * p * q) / iz
    return out


quad_rhs = jit(quad_rhs_py)


def _quad_rk4_step_src(t: float, x: _F64, u: _F64, prm: _F64, dt: float, work: _F64) -> _F64:
    """One RK4 step (:func:`flight_sim.kernels.rk4_step`) of ``x`` (17,) in place, u held, then
    quaternion renormalization; ``work`` float64 (5, 17).  numba specialises the shared step to
    :func:`quad_rhs` and caches it here (``kernels`` docstring)."""
    rk4_step(quad_rhs, t, x, u, prm, dt, work)
    normalize_quaternion(x)
    return x


#: RK4 step ``(t, x, u, prm, dt, work) -> x`` over :func:`quad_rhs` (compiled when numba is available);
#: the same algorithm as :class:`flight_sim.integrate.RK4` followed by ``post_step``.
quad_rk4_step = jit(_quad_rk4_step_src)
#: Pure-Python twin of :func:`quad_rk4_step` (``kernels.python_twin``; the reference of the tests).
quad_rk4_step_py = kernels.python_twin(quad_rk4_step)


class QuadrotorPlant:
    """The quadrotor as a :mod:`flight_sim.plant` plant: 17 states, inputs = rotor speed commands [rad/s].

    Parameters
    ----------
    params : QuadrotorParams
    wind_ned_mps : None, array (3,) or callable ``wind(t) -> array (3,)``
        Wind velocity in NED [m/s] (air mass velocity over ground); None = calm.

    Air data for the published outputs (Mach, q̄) come from US76 at h = −z_ned (NaN outside −5 km .. 86 km);
    the drag model itself needs no density (ν, μ are dimensional).
    """

    STATE_NAMES: ClassVar[tuple[str, ...]] = STATE_NAMES
    STATE_UNITS: ClassVar[tuple[str, ...]] = STATE_UNITS
    INPUT_NAMES: ClassVar[tuple[str, ...]] = INPUT_NAMES
    INPUT_UNITS: ClassVar[tuple[str, ...]] = INPUT_UNITS
    N_STATES: ClassVar[int] = N_STATES

    def __init__(self, params: QuadrotorParams, wind_ned_mps: WindInput = None) -> None:
        self.params = params
        self._prm = self.kernel_params()
        self._work = np.zeros((5, N_STATES))
        self._rk4 = RK4(self.rhs, N_STATES, self.post_step)
        self._xdot = np.empty(N_STATES)
        self.set_wind_ned_mps(wind_ned_mps)

    def kernel_params(self) -> _F64:
        """The parameter vector (N_PARAMS,) of :func:`quad_rhs` / :func:`quad_rk4_step` (P_* layout), calm air."""
        p = self.params
        prm = np.zeros(N_PARAMS)
        prm[P_MASS] = p.mass_kg
        prm[P_IX], prm[P_IY], prm[P_IZ] = p.inertia_diag_kgm2
        prm[P_G] = p.g_mps2
        prm[P_KF] = p.k_f
        prm[P_INV_TAU] = 1.0 / p.motor_time_constant_s
        prm[P_WMIN] = p.omega_min_radps
        prm[P_WMAX] = p.omega_max_radps
        prm[P_NU] = p.drag_nu_kgpm
        prm[P_MU] = p.drag_mu_kgm2
        prm[P_MIX : P_MIX + 16] = p.mixer.ravel()
        return prm

    def set_wind_ned_mps(self, wind: WindInput) -> None:
        """Set the wind: None (calm), a constant NED vector [m/s], or ``wind(t) -> (3,)`` [m/s]."""
        self._wind_fn: Callable[[float], npt.ArrayLike] | None
        if wind is None:
            self._wind_fn = None
            self._prm[P_WIND : P_WIND + 3] = 0.0
        elif callable(wind):
            self._wind_fn = wind
        else:
            w = np.asarray(wind, dtype=float)
            if w.shape != (3,) or not np.all(np.isfinite(w)):
                raise ValueError(
                    f"wind must be a finite NED 3-vector [m/s] or a callable, got {wind!r}"
                )
            self._wind_fn = None
            self._prm[P_WIND : P_WIND + 3] = w

    def wind_ned_mps(self, t: float) -> _F64:
        """Wind velocity in NED [m/s] at time t [s] (a copy)."""
        if self._wind_fn is not None:
            return np.asarray(self._wind_fn(t), dtype=float)
        return self._prm[P_WIND : P_WIND + 3].copy()

    @property
    def wind_is_steady(self) -> bool:
        """True when the wind is calm or constant (held in the kernel parameters), False for wind(t)."""
        return self._wind_fn is None

    def compiled_arrays(self) -> tuple[_F64, _F64]:
        """``(params, work)``: the kernel parameter vector (N_PARAMS,), with the steady wind in it, and
        the RK4 scratch (5, N_STATES) that :meth:`step` uses, for a caller that fuses its own compiled
        loop around :func:`quad_rk4_step` (the quadrotor controller's ``closed_loop_run``). Shared, not
        copies: the caller must not change ``params``.
        """
        return self._prm, self._work

    # ------------------------------------------------------------------------------------------
    def initial_state(
        self,
        pos_ned_m: Sequence[float] = (0.0, 0.0, 0.0),
        euler_rad: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> _F64:
        """Hover-ready state: at rest, given attitude (φ, θ, ψ) [rad], rotors at the hover speed."""
        x = np.zeros(N_STATES)
        x[rigid_body.POS_NED] = pos_ned_m
        x[rigid_body.QUAT] = frames.quat_from_euler(*euler_rad)
        x[ROTOR_SPEED] = self.params.hover_omega_radps
        return x

    def hover_input(self) -> _F64:
        """Rotor speed command that holds hover [rad/s] (4,)."""
        return np.full(N_ROTORS, self.params.hover_omega_radps)

    def rotor_thrusts(self, x: _F64) -> _F64:
        """Rotor thrusts f_i = k_f ω_i |ω_i| [N] of state ``x`` (4,)."""
        w = np.asarray(x[ROTOR_SPEED], dtype=float)
        return self.params.k_f * w * np.abs(w)

    def control_wrench(self, x: _F64) -> _F64:
        """[Z_c, L_c, M_c, N_c] [N, N m] produced by the rotors of state ``x`` (4,)."""
        return self.params.mixer @ self.rotor_thrusts(x)

    def forces_moments(self, t: float, x: _F64, wrench: _F64) -> tuple[_F64, _F64]:
        """FRD force [N] and moment [N m] (control + drag) for a given control wrench; for linearization.

        Parameters
        ----------
        t : float [s]
        x : array (≥13,)  rigid-body state
        wrench : array (4,)  [Z_c, L_c, M_c, N_c]
        """
        va = np.asarray(x[7:10], dtype=float) - frames.dcm_frd_from_ned(
            x[3:7]
        ) @ self.wind_ned_mps(t)
        omega = np.asarray(x[10:13], dtype=float)
        nu, mu = self.params.drag_nu_kgpm, self.params.drag_mu_kgm2
        force = -nu * np.linalg.norm(va) * va
        force[2] += wrench[0]
        moment = np.asarray(wrench[1:4], dtype=float) - mu * np.linalg.norm(omega) * omega
        return force, moment

    # ------------------------------------------------------------------------------------------
    def rhs(self, t: float, x: _F64, u: _F64, out: _F64) -> _F64:
        """ẋ of the 17-entry state for rotor speed commands ``u`` [rad/s] (4,); written into ``out``.

        Evaluates :func:`quad_rhs` (compiled when numba is available) with the current wind.
        """
        if self._wind_fn is not None:
            self._prm[P_WIND : P_WIND + 3] = self._wind_fn(t)
        return quad_rhs(float(t), x, np.asarray(u, dtype=float), self._prm, out)

    def step(self, t: float, x: _F64, u: _F64, dt: float) -> _F64:
        """Advance ``x`` (17,) in place by one RK4 step of dt [s] with ``u`` held; returns ``x``.

        Equal to ``flight_sim.integrate.RK4(plant.rhs, 17, plant.post_step).step``; one compiled call
        when the wind is calm or constant (a wind function is evaluated at every stage in Python).
        """
        if self._wind_fn is not None:
            return self._rk4.step(t, x, u, dt)
        return quad_rk4_step(
            float(t), x, np.asarray(u, dtype=float), self._prm, float(dt), self._work
        )

    def post_step(self, x: _F64) -> None:
        """Renormalize the quaternion in place after an integration step."""
        rigid_body.normalize_quaternion(x)

    # ------------------------------------------------------------------------------------------
    # Plant protocol: environment, outputs, limits, initial condition.
    @property
    def g_mps2(self) -> float:
        """Gravity [m/s²] along +z_ned."""
        return self.params.g_mps2

    @property
    def mass_props(self) -> rigid_body.MassProperties:
        """:class:`flight_sim.rigid_body.MassProperties` (mass [kg], diagonal inertia FRD [kg m²])."""
        return self.params.mass_props

    def free_body(self) -> tuple[QuadrotorPlant, _F64, _F64]:
        """Contract-test hook (:class:`flight_sim.plant.Plant`): a copy without drag and with the rotors
        stopped (ω_min = 0, commands 0), moving and spinning in calm air; ``(plant, x, u)``."""
        params = dataclasses.replace(
            self.params, omega_min_radps=0.0, drag_nu_kgpm=0.0, drag_mu_kgm2=0.0
        )
        x = self.initial_state(pos_ned_m=(1.0, -2.0, -50.0), euler_rad=(0.2, -0.1, 0.5))
        x[rigid_body.VEL_FRD] = (3.0, -2.0, 1.0)
        x[rigid_body.OMEGA_FRD] = (0.5, -0.3, 0.8)
        x[ROTOR_SPEED] = 0.0
        return QuadrotorPlant(params), x, np.zeros(N_ROTORS)

    def atmosphere(self, altitude_m: float) -> tuple[float, float, float]:
        """(ρ [kg/m³], a [m/s], p [Pa]) of US76 at ``altitude_m`` [m] (NaN outside −5 km .. 86 km)."""
        return us76_rho_a_p(altitude_m)

    def flight_outputs(self, t: float, x: _F64) -> FlightOutputs:
        """:class:`flight_sim.outputs.FlightOutputs` of ``x`` with the wind at ``t`` [s] and US76 air data."""
        return flight_outputs(x, self.wind_ned_mps(t), us76_rho_a)

    def specific_force_frd_mps2(self, t: float, x: _F64, u: _F64) -> _F64:
        """Specific force in FRD [m/s²] at (t, x, u) (from :meth:`rhs`): rotor thrust and drag over m."""
        return specific_force_from_rhs(self, t, x, u, self._xdot)

    def check_validity(self, x: _F64) -> ValidityReport:
        """The quadrotor model has no data range: always valid (ground contact is the simulator's rule)."""
        return ALWAYS_VALID

    def channel_limits(self, neutral: Sequence[float] | _F64) -> tuple[ChannelLimits, ...]:
        """Rotor speed commands limited to [omega_min_radps, omega_max_radps] [rad/s], neutral ``neutral``."""
        p = self.params
        return box_limits(
            INPUT_NAMES, (p.omega_min_radps,) * N_ROTORS, (p.omega_max_radps,) * N_ROTORS, neutral
        )

    def initial_state_and_inputs(self, ic: InitialCondition) -> tuple[_F64, _F64]:
        """``(x0 (17,), u0 (4,))``: hover at ``ic.altitude_m`` (default 0) and heading, rotors at the hover
        speed (``kind == "trim"``), or ``ic.state`` as given; u0 = :meth:`hover_input` in both."""
        u0 = self.hover_input()
        if ic.kind == "state":
            return checked_state(self.STATE_NAMES, ic.state), u0
        h = 0.0 if math.isnan(ic.altitude_m) else ic.altitude_m
        return self.initial_state(
            pos_ned_m=(0.0, 0.0, -h), euler_rad=(0.0, 0.0, ic.heading_rad)
        ), u0


# ----------------------------------------------------------------------------------------------
# Vehicle file loader (YAML ``type: quadrotor``).


def load(reader: ConfigReader) -> QuadrotorPlant:
    """Build a :class:`QuadrotorPlant` from a vehicle file (``type: quadrotor``); see docs/quadrotor.md.

    Every key is range-checked and unknown keys are refused; a failure raises one
    :class:`flight_sim.config.ConfigError` naming the file and the key.

    Keys: ``name``, ``mass_kg``, ``inertia_kgm2: {ixx, iyy, izz}``, ``arm_m``, ``k_f``
    [N/(rad/s)²], ``k_m_m`` [m], ``motor_time_constant_s``, ``omega_min_radps``,
    ``omega_max_radps``, optional ``drag_nu_kgpm``, ``drag_mu_kgm2``, ``spin`` (list of 4 ±1) and
    ``rotor_xy_frd_m`` (list of 4 [x, y] pairs, default the X layout), optional ``description``,
    ``sources`` (free text, not interpreted).
    """
    name = reader.string("name")
    reader.raw("description", None)
    reader.raw("sources", None)
    mass = reader.number("mass_kg", min=0.0, min_exclusive=True)
    inertia_reader = reader.section("inertia_kgm2")
    inertia = tuple(
        inertia_reader.number(k, min=0.0, min_exclusive=True) for k in ("ixx", "iyy", "izz")
    )
    inertia_reader.finish()
    ixx, iyy, izz = inertia
    if ixx + iyy < izz or iyy + izz < ixx or izz + ixx < iyy:
        raise reader.error(
            "inertia_kgm2",
            f"({ixx:g}, {iyy:g}, {izz:g}) violates the triangle inequality "
            "I_x + I_y >= I_z (and cyclic) of a real body",
        )
    arm = reader.number("arm_m", min=0.0, min_exclusive=True)
    k_f = reader.number("k_f", min=0.0, min_exclusive=True)
    k_m = reader.number("k_m_m", min=0.0, min_exclusive=True)
    tau = reader.number("motor_time_constant_s", min=0.0, min_exclusive=True)
    wmin = reader.number("omega_min_radps", min=0.0)
    wmax = reader.number("omega_max_radps", min=0.0, min_exclusive=True)
    if wmax <= wmin:
        raise reader.error("omega_max_radps", f"{wmax!r} must exceed omega_min_radps {wmin!r}")
    nu = reader.number("drag_nu_kgpm", 0.0, min=0.0)
    mu = reader.number("drag_mu_kgm2", 0.0, min=0.0)
    spin: tuple[float, ...] = X_SPIN
    if reader.has("spin"):
        raw = reader.vector("spin", N_ROTORS)
        if any(s not in (-1.0, 1.0) for s in raw):
            raise reader.error(
                "spin", f"entries must be +1 (CW seen from above) or -1 (CCW), got {raw!r}"
            )
        spin = tuple(int(s) for s in raw)
    xy: tuple[tuple[float, float], ...] | None = None
    if reader.has("rotor_xy_frd_m"):
        raw = reader.raw("rotor_xy_frd_m")
        if not isinstance(raw, list) or len(raw) != N_ROTORS:
            raise reader.error(
                "rotor_xy_frd_m", f"must be a list of {N_ROTORS} [x, y] pairs [m], got {raw!r}"
            )
        sub = {f"rotor_{i}": v for i, v in enumerate(raw)}
        rr = type(reader)(sub, reader.file, reader.key("rotor_xy_frd_m"))
        pairs = [rr.vector(f"rotor_{i}", 2) for i in range(N_ROTORS)]
        xy = tuple((p[0], p[1]) for p in pairs)
    reader.finish()
    # Physical consistency checks that span several keys, each reported on the key that fixes it.
    mixer = mixer_matrix(xy if xy is not None else x_layout(arm), spin, k_m)
    cond = np.linalg.cond(mixer)
    if not np.isfinite(cond) or cond > MIXER_MAX_COND:
        key = "spin" if reader.has("spin") else ("rotor_xy_frd_m" if xy is not None else "arm_m")
        raise reader.error(
            key,
            f"mixer is not invertible (condition number {cond:.3g}): the rotors cannot "
            "produce independent Z_c, L_c, M_c, N_c",
        )
    hover_omega = math.sqrt(mass * G0_MPS2 / (N_ROTORS * k_f))
    if hover_omega >= wmax:
        raise reader.error(
            "omega_max_radps",
            f"{wmax!r} is below the hover rotor speed {hover_omega:.1f} rad/s "
            "(m g / (4 k_f)): the vehicle cannot hover",
        )
    try:
        params = QuadrotorParams(
            name=name,
            mass_kg=mass,
            inertia_diag_kgm2=inertia,
            arm_m=arm,
            k_f=k_f,
            k_m_m=k_m,
            motor_time_constant_s=tau,
            omega_min_radps=wmin,
            omega_max_radps=wmax,
            drag_nu_kgpm=nu,
            drag_mu_kgm2=mu,
            rotor_xy_frd_m=xy,
            spin=spin,
        )
    except ValueError as exc:  # every case is caught above; keep the file name on anything left
        raise ConfigError(reader.file, None, str(exc)) from None
    return QuadrotorPlant(params)


def load_params(name_or_path: str | Path) -> QuadrotorParams:
    """:class:`QuadrotorParams` of a quadrotor vehicle file (stem under config/vehicles or a path)."""
    reader = ConfigReader.from_file(resolve(name_or_path, "vehicles"))
    if reader.string("type", choices=("fixed_wing", "quadrotor")) != "quadrotor":
        raise ConfigError(name_or_path, "type", "is not a quadrotor vehicle file")
    return load(reader).params
