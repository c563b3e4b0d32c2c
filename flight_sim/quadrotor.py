"""Quadrotor plant: rigid body + four rotors with first-order motor lag (seed 001, "Quadrotors").

State (flat ``np.ndarray``, 17 entries): the 13 rigid-body entries of :mod:`flight_sim.rigid_body`
(NED position, quaternion [w, x, y, z] of FRD from NED, FRD velocity, FRD body rates) followed by
the four rotor speeds ``omega_rotor_<i>_radps`` (i = 0..3) [rad/s].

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

  The seed prints the moment-arm entries as ``d/(N√2)``; the "N" is an extraction artefact: the
  moment of a thrust −f along z at (x, y) is ``(−y f, x f)``, which gives ``a = d/√2`` exactly.
  The yaw row is the reaction torque on the airframe, ``−s_i τ_i`` with ``s_i = +1`` for a rotor
  spinning clockwise seen from above (spin vector along +z_frd), so rotors 0 and 2 spin CW, 1 and 3
  CCW.
* drag force ``−ν V_a v_a`` [N] (``D = ½ρ V_a² C_D A = ν V_a²`` along −v_a), ``v_a`` the FRD
  air-relative velocity ``v − R_E^B w_ned``.
* drag moment ``−μ |ω| ω`` [N m].

Rotor gyroscopic and inflow effects are neglected, as in the seed.  The inertia is diagonal
(the seed: symmetric about the x-z and y-z planes, so I_xy = I_yz = I_xz = 0).

Speed: the right-hand side :func:`quad_rhs` and the RK4 step :func:`quad_rk4_step` are written once
as plain Python on float64 arrays and compiled by numba when it is installed (``FLIGHT_SIM_JIT=0``
disables it); ``*_py`` are the interpreted twins the tests compare against.  Rotor numbering, the
mixer and the seed corrections are also in docs/quadrotor.md.

Module layout: the plant class :class:`QuadrotorPlant` is here; the state and input layout, the
mixer and :class:`~flight_sim.quadrotor_params.QuadrotorParams` are in
:mod:`flight_sim.quadrotor_params`, the compiled kernels (:func:`quad_rhs`, :func:`quad_rk4_step`)
in :mod:`flight_sim.quadrotor_kernels` and the vehicle-file loader in
:mod:`flight_sim.quadrotor_file`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from typing import ClassVar

import numpy as np
import numpy.typing as npt

from flight_sim import frames, kernels, rigid_body
from flight_sim.initial_condition import InitialCondition, checked_state
from flight_sim.integrate import RK4
from flight_sim.limits import ChannelLimits, box_limits
from flight_sim.outputs import FlightOutputs, flight_outputs, us76_rho_a, us76_rho_a_p
from flight_sim.plant import ALWAYS_VALID, ValidityReport, specific_force_from_rhs
from flight_sim.quadrotor_kernels import (
    N_PARAMS,
    P_G,
    P_INV_TAU,
    P_IX,
    P_IY,
    P_IZ,
    P_KF,
    P_MASS,
    P_MIX,
    P_MU,
    P_NU,
    P_WIND,
    P_WMAX,
    P_WMIN,
    quad_rhs,
    quad_rk4_step,
)
from flight_sim.quadrotor_params import (
    INPUT_NAMES,
    INPUT_UNITS,
    N_ROTORS,
    N_STATES,
    ROTOR_SPEED,
    STATE_NAMES,
    STATE_UNITS,
    QuadrotorParams,
)

#: True when the kernels below are numba-compiled (one switch for the project:
#: :mod:`flight_sim.jit`).
HAVE_NUMBA = kernels.HAVE_NUMBA


#: A float64 array (state, inputs, parameters); the shapes are in each docstring.
_F64 = npt.NDArray[np.float64]
#: What :meth:`QuadrotorPlant.set_wind_ned_mps` takes: None (calm), a NED vector [m/s] or wind(t).
WindInput = npt.ArrayLike | Callable[[float], npt.ArrayLike] | None


class QuadrotorPlant:
    """The quadrotor as a :mod:`flight_sim.plant` plant: 17 states, inputs = rotor speed commands
    [rad/s].

    Parameters
    ----------
    params : QuadrotorParams
    wind_ned_mps : None, array (3,) or callable ``wind(t) -> array (3,)``
        Wind velocity in NED [m/s] (air mass velocity over ground); None = calm.

    Air data for the published outputs (Mach, q̄) come from US76 at h = −z_ned (NaN outside −5 km
    .. 86 km); the drag model itself needs no density (ν, μ are dimensional).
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
        """The parameter vector (N_PARAMS,) of :func:`quad_rhs` / :func:`quad_rk4_step` (P_*
        layout), calm air."""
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
        """True when the wind is calm or constant (held in the kernel parameters), False for
        wind(t)."""
        return self._wind_fn is None

    def compiled_arrays(self) -> tuple[_F64, _F64]:
        """``(params, work)``: the kernel parameter vector (N_PARAMS,), with the steady wind in it,
        and the RK4 scratch (5, N_STATES) that :meth:`step` uses, for a caller that fuses its own
        compiled loop around :func:`quad_rk4_step` (the quadrotor controller's
        ``closed_loop_run``). Shared, not copies: the caller must not change ``params``.
        """
        return self._prm, self._work

    # ------------------------------------------------------------------------------------------
    def initial_state(
        self,
        pos_ned_m: Sequence[float] = (0.0, 0.0, 0.0),
        euler_rad: Sequence[float] = (0.0, 0.0, 0.0),
    ) -> _F64:
        """Hover-ready state: at rest, given attitude (φ, θ, ψ) [rad], rotors at the hover
        speed."""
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
        """FRD force [N] and moment [N m] (control + drag) for a given control wrench; for
        linearization.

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
        """ẋ of the 17-entry state for rotor speed commands ``u`` [rad/s] (4,); written into
        ``out``.

        Evaluates :func:`quad_rhs` (compiled when numba is available) with the current wind.
        """
        if self._wind_fn is not None:
            self._prm[P_WIND : P_WIND + 3] = self._wind_fn(t)
        return quad_rhs(float(t), x, np.asarray(u, dtype=float), self._prm, out)

    def step(self, t: float, x: _F64, u: _F64, dt: float) -> _F64:
        """Advance ``x`` (17,) in place by one RK4 step of dt [s] with ``u`` held; returns ``x``.

        Equal to ``flight_sim.integrate.RK4(plant.rhs, 17, plant.post_step).step``; one compiled
        call when the wind is calm or constant (a wind function is evaluated at every stage in
        Python).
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
        """:class:`flight_sim.rigid_body.MassProperties` (mass [kg], diagonal inertia FRD [kg
        m²])."""
        return self.params.mass_props

    def free_body(self) -> tuple[QuadrotorPlant, _F64, _F64]:
        """Contract-test hook (:class:`flight_sim.plant.Plant`): a copy without drag and with the
        rotors stopped (ω_min = 0, commands 0), moving and spinning in calm air; ``(plant, x,
        u)``."""
        params = dataclasses.replace(
            self.params, omega_min_radps=0.0, drag_nu_kgpm=0.0, drag_mu_kgm2=0.0
        )
        x = self.initial_state(pos_ned_m=(1.0, -2.0, -50.0), euler_rad=(0.2, -0.1, 0.5))
        x[rigid_body.VEL_FRD] = (3.0, -2.0, 1.0)
        x[rigid_body.OMEGA_FRD] = (0.5, -0.3, 0.8)
        x[ROTOR_SPEED] = 0.0
        return QuadrotorPlant(params), x, np.zeros(N_ROTORS)

    def atmosphere(self, altitude_m: float) -> tuple[float, float, float]:
        """(ρ [kg/m³], a [m/s], p [Pa]) of US76 at ``altitude_m`` [m] (NaN outside −5 km .. 86
        km)."""
        return us76_rho_a_p(altitude_m)

    def flight_outputs(self, t: float, x: _F64) -> FlightOutputs:
        """:class:`flight_sim.outputs.FlightOutputs` of ``x`` with the wind at ``t`` [s] and US76
        air data."""
        return flight_outputs(x, self.wind_ned_mps(t), us76_rho_a)

    def specific_force_frd_mps2(self, t: float, x: _F64, u: _F64) -> _F64:
        """Specific force in FRD [m/s²] at (t, x, u) (from :meth:`rhs`): rotor thrust and drag over
        m."""
        return specific_force_from_rhs(self, t, x, u, self._xdot)

    def check_validity(self, x: _F64) -> ValidityReport:
        """The quadrotor model has no data range: always valid (ground contact is the simulator's
        rule)."""
        return ALWAYS_VALID

    def channel_limits(self, neutral: Sequence[float] | _F64) -> tuple[ChannelLimits, ...]:
        """Rotor speed commands limited to [omega_min_radps, omega_max_radps] [rad/s], neutral
        ``neutral``."""
        p = self.params
        return box_limits(
            INPUT_NAMES, (p.omega_min_radps,) * N_ROTORS, (p.omega_max_radps,) * N_ROTORS, neutral
        )

    def initial_state_and_inputs(self, ic: InitialCondition) -> tuple[_F64, _F64]:
        """``(x0 (17,), u0 (4,))``: hover at ``ic.altitude_m`` (default 0) and heading, rotors at
        the hover speed (``kind == "trim"``), or ``ic.state`` as given; u0 = :meth:`hover_input` in
        both."""
        u0 = self.hover_input()
        if ic.kind == "state":
            return checked_state(self.STATE_NAMES, ic.state), u0
        h = 0.0 if math.isnan(ic.altitude_m) else ic.altitude_m
        return self.initial_state(
            pos_ned_m=(0.0, 0.0, -h), euler_rad=(0.0, 0.0, ic.heading_rad)
        ), u0
