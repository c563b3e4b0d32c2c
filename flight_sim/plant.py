"""The plant contract every vehicle model implements (:class:`Plant`), and the simplest plant,
:class:`ConstantForcePlant`.

Consumers: the simulator (:mod:`flight_sim.simulation`, :mod:`flight_sim.sim_builder`,
:mod:`flight_sim.run_control`), trim, linearization and the benchmarks.  They call the protocol and
nothing else: no attribute probing, no type names.  ``test/test_plant_contract.py`` discovers every
class of the plant core that has ``rhs`` and ``STATE_NAMES`` and checks it against this protocol
and the same physical invariants.

State layout: a flat float64 ``np.ndarray``; the first 13 entries are always the rigid-body state
of :mod:`flight_sim.rigid_body` (NED position [m], quaternion [w, x, y, z] of FRD from NED, FRD
velocity [m/s], FRD body rates [rad/s]); a vehicle may append its own states (e.g. rotor speeds
[rad/s]).

Frames and units of the hooks: wind is the velocity of the air mass over ground in NED [m/s] (the
direction the air moves *to*); gravity is a magnitude [m/s²] along +z_ned; time is sim time [s].

Integration: :meth:`Plant.step` is one classic RK4 step with zero-order hold on ``u`` followed by
:meth:`Plant.post_step`, the same algorithm as ``flight_sim.integrate.RK4(plant.rhs,
plant.N_STATES, plant.post_step).step`` and equal to it to round-off (the contract test checks it);
a plant with a compiled kernel makes it a single compiled call.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar, Protocol, runtime_checkable

import numpy as np
import numpy.typing as npt

from flight_sim import frames, kernels, rigid_body
from flight_sim.constants import G0_MPS2
from flight_sim.initial_condition import InitialCondition, checked_state
from flight_sim.limits import ChannelLimits, unbounded_limits
from flight_sim.outputs import FlightOutputs, flight_outputs, specific_force_frd_mps2

#: A float64 array (state, inputs, derivatives, 3-vectors); the shapes are in each docstring.
_F64 = npt.NDArray[np.float64]


@dataclass(frozen=True)
class ValidityReport:
    """Result of :meth:`Plant.check_validity`: ``ok`` and, when not, one text per limit left."""

    ok: bool = True
    reasons: tuple[str, ...] = ()


class Validity(Protocol):
    """What :meth:`Plant.check_validity` returns (a :class:`ValidityReport` or a richer record)."""

    @property
    def ok(self) -> bool: ...

    @property
    def reasons(self) -> tuple[str, ...]: ...


#: The report of a plant whose model has no validity range (always valid).
ALWAYS_VALID = ValidityReport()


@runtime_checkable
class Plant(Protocol):
    """What every plant provides (see the module docstring for frames and units).

    Attributes
    ----------
    STATE_NAMES, STATE_UNITS : tuple of str   names and units of the state vector, in order
    INPUT_NAMES, INPUT_UNITS : tuple of str   names and units of the input vector ``u``, in order
    N_STATES : int                            ``len(STATE_NAMES)``
    mass_props : flight_sim.rigid_body.MassProperties
        Mass [kg] and inertia about the CG, FRD [kg m²].

    Contract-test hook (not called by the simulator): ``free_body() -> (plant, x, u)``, a copy of
    the plant in which gravity is the only force (vacuum, engines or rotors off), a moving and
    spinning state and inputs that keep it so; the contract test checks free fall and torque-free
    rotation on it.
    """

    STATE_NAMES: ClassVar[tuple[str, ...]]
    STATE_UNITS: ClassVar[tuple[str, ...]]
    INPUT_NAMES: ClassVar[tuple[str, ...]]
    INPUT_UNITS: ClassVar[tuple[str, ...]]
    N_STATES: ClassVar[int]

    @property
    def mass_props(self) -> rigid_body.MassProperties:
        """Mass [kg] and inertia about the CG, FRD [kg m²] (an attribute or a property)."""

    # ---------------------------------------------------------------- dynamics
    def rhs(self, t: float, x: _F64, u: _F64, out: _F64) -> _F64:
        """Write ẋ (N_STATES,) into ``out`` for time ``t`` [s], state ``x`` and inputs ``u``;
        return ``out``.

        Pure in (t, x, u) given the plant's parameters, wind and environment."""

    def step(self, t: float, x: _F64, u: _F64, dt: float) -> _F64:
        """One RK4 step of ``x`` in place from ``t`` to ``t + dt`` [s] with ``u`` held, then
        :meth:`post_step`; returns ``x``."""

    def post_step(self, x: _F64) -> None:
        """In-place fix-up after an integration step (quaternion renormalization)."""

    # ---------------------------------------------------------------- environment
    @property
    def g_mps2(self) -> float:
        """Gravity [m/s²] along +z_ned that :meth:`rhs` uses."""

    def wind_ned_mps(self, t: float) -> _F64:
        """Wind (air mass velocity over ground) in NED [m/s] at sim time ``t`` [s], shape (3,) (a
        copy)."""

    def set_wind_ned_mps(self, wind_ned_mps: npt.ArrayLike) -> None:
        """Set a steady wind, NED [m/s] (3,).  A plant without a wind model raises ValueError for a
        non-zero wind."""

    def atmosphere(self, altitude_m: float) -> tuple[float, float, float]:
        """(ρ [kg/m³], a [m/s], p [Pa]) the plant uses at ``altitude_m`` [m]; NaN where it has no
        model."""

    # ---------------------------------------------------------------- outputs
    def flight_outputs(self, t: float, x: _F64) -> FlightOutputs:
        """:class:`flight_sim.outputs.FlightOutputs` of state ``x`` at ``t`` [s] (what the
        simulator publishes on ``aero/*``), with the plant's own wind and air data."""

    def specific_force_frd_mps2(self, t: float, x: _F64, u: _F64) -> _F64:
        """Specific force (non-gravity force / mass) in FRD [m/s²] (3,): what an IMU accelerometer
        at the CG measures."""

    def check_validity(self, x: _F64) -> Validity:
        """An object with ``ok`` (bool) and ``reasons`` (tuple of str): every limit of the model's
        data range that ``x`` leaves (:class:`ValidityReport`)."""

    # ---------------------------------------------------------------- limits and initial condition
    def channel_limits(self, neutral: Sequence[float] | _F64) -> tuple[ChannelLimits, ...]:
        """One :class:`flight_sim.limits.ChannelLimits` per input (INPUT_NAMES order): the position
        limits the simulator clips commands to, neutral value ``neutral[i]``."""

    def initial_state_and_inputs(self, ic: InitialCondition) -> tuple[_F64, _F64]:
        """``(x0 (N_STATES,), u0 (len(INPUT_NAMES),))`` for a
        :class:`flight_sim.initial_condition.InitialCondition`: the trim (fixed wing), hover
        (quadrotor) or given state, and the neutral inputs that hold it."""


def specific_force_from_rhs(
    plant: Plant, t: float, x: _F64, u: _F64, scratch: _F64 | None = None
) -> _F64:
    """Specific force in FRD [m/s²] from ``plant.rhs`` at (t, x, u) and ``plant.g_mps2``
    (:func:`flight_sim.outputs.specific_force_frd_mps2`); ``scratch`` (N_STATES,) receives ẋ."""
    if scratch is None:
        scratch = np.empty(plant.N_STATES)
    plant.rhs(t, x, u, scratch)
    return specific_force_frd_mps2(x, scratch, plant.g_mps2)


class ConstantForcePlant:
    """Rigid body with a constant FRD force [N] and moment [N m] plus gravity, in vacuum; no
    inputs.

    Used by the benchmark and by tests of the rigid-body core.  No atmosphere and no wind model:
    the airspeed it reports is the speed over ground; Mach and q̄ are NaN.

    Parameters
    ----------
    mass_props : rigid_body.MassProperties
    force_frd : array (3,)
        Non-gravity force at the CG [N], FRD, constant.
    moment_frd : array (3,)
        Moment about the CG [N m], FRD, constant.
    g : float
        Gravity [m/s²] along +z_ned (>= 0).
    """

    STATE_NAMES: ClassVar[tuple[str, ...]] = rigid_body.STATE_NAMES
    STATE_UNITS: ClassVar[tuple[str, ...]] = rigid_body.STATE_UNITS
    INPUT_NAMES: ClassVar[tuple[str, ...]] = ()
    INPUT_UNITS: ClassVar[tuple[str, ...]] = ()
    N_STATES: ClassVar[int] = rigid_body.N_STATES

    def __init__(
        self,
        mass_props: rigid_body.MassProperties,
        force_frd: npt.ArrayLike = (0.0, 0.0, 0.0),
        moment_frd: npt.ArrayLike = (0.0, 0.0, 0.0),
        g: float = G0_MPS2,
    ) -> None:
        force = np.array(force_frd, dtype=float)
        moment = np.array(moment_frd, dtype=float)
        if force.shape != (3,) or not np.all(np.isfinite(force)):
            raise ValueError(f"force_frd must be 3 finite numbers [N], got {force_frd!r}")
        if moment.shape != (3,) or not np.all(np.isfinite(moment)):
            raise ValueError(f"moment_frd must be 3 finite numbers [N m], got {moment_frd!r}")
        if not (np.isfinite(g) and g >= 0.0):
            raise ValueError(f"g must be a finite number >= 0 [m/s^2], got {g!r}")
        self.mass_props = mass_props
        # One packed parameter array for the per-step entry (kernels.CF_*); force_frd and
        # moment_frd are views of it, so an in-place change reaches both kernel paths.
        self._packed = np.zeros(kernels.CF_N)
        self._packed[kernels.CF_FORCE : kernels.CF_MOMENT] = force
        self._packed[kernels.CF_MOMENT : kernels.CF_MASS] = moment
        self._packed[kernels.CF_MASS] = mass_props.mass_kg
        self._packed[kernels.CF_J : kernels.CF_JI] = mass_props.inertia_frd_kgm2.ravel()
        self._packed[kernels.CF_JI : kernels.CF_G] = mass_props.inertia_inv.ravel()
        self._packed[kernels.CF_G] = float(g)
        force = self._packed[kernels.CF_FORCE : kernels.CF_MOMENT]
        moment = self._packed[kernels.CF_MOMENT : kernels.CF_MASS]
        self.force_frd = force
        self.moment_frd = moment
        self._g_mps2 = float(g)
        #: Parameter tuple of the kernels ``kernels.constant_force_rhs`` /
        #: ``rk4_constant_force_step``.
        self.kernel_params = (
            force,
            moment,
            float(mass_props.mass_kg),
            mass_props.inertia_frd_kgm2,
            mass_props.inertia_inv,
            self._g_mps2,
        )
        self._work = kernels.rk4_work(rigid_body.N_STATES)
        self._no_input = np.zeros(0)
        self._xdot = np.empty(rigid_body.N_STATES)

    @classmethod
    def examples(cls) -> tuple[ConstantForcePlant, ...]:
        """Instances for the plant contract test (this plant has no vehicle file): a body with the
        benchmark's asymmetric inertia under a force and moment, and one force-free."""
        mp = rigid_body.MassProperties(
            1000.0, rigid_body.inertia_tensor(1000.0, 3000.0, 3500.0, ixz=150.0)
        )
        return (cls(mp, force_frd=(2000.0, 0.0, -9806.65), moment_frd=(1.0, -2.0, 0.5)), cls(mp))

    def free_body(self) -> tuple[ConstantForcePlant, _F64, _F64]:
        """Contract-test hook: this body without its force and moment, moving and spinning;
        ``(plant, x, u)``."""
        x = np.zeros(self.N_STATES)
        x[rigid_body.POS_NED] = (10.0, -20.0, -500.0)
        x[rigid_body.QUAT] = frames.quat_from_euler(0.2, -0.1, 0.5)
        x[rigid_body.VEL_FRD] = (60.0, 2.0, -3.0)
        x[rigid_body.OMEGA_FRD] = (0.3, -0.2, 0.5)
        return (
            ConstantForcePlant(self.mass_props, g=self._g_mps2),
            x,
            np.zeros(len(self.INPUT_NAMES)),
        )

    # ---------------------------------------------------------------- dynamics
    def rhs(self, t: float, x: _F64, u: _F64, out: _F64) -> _F64:
        """ẋ of the 13-entry state into ``out`` (``t`` [s] and ``u`` unused)."""
        kernels.constant_force_rhs_into(t, x, self._packed, out)  # returns nothing: cheaper
        return out

    def post_step(self, x: _F64) -> None:
        """Renormalize the attitude quaternion in place."""
        rigid_body.normalize_quaternion(x)

    def step(self, t: float, x: _F64, u: _F64, dt: float) -> _F64:
        """One RK4 step of ``x`` (float64, (13,)) in place from t to t + dt [s], compiled; returns
        x.

        ``u`` is unused (no inputs).  Same algorithm and results as ``integrate.RK4(self.rhs, 13,
        self.post_step).step`` (to round-off), without per-stage Python overhead.
        """
        # the packed entry returns nothing (kernels: cheaper to call from Python)
        kernels.rk4_constant_force_step_packed(t, x, self._packed, dt)
        return x

    def run(self, t0: float, x: _F64, u: _F64, dt: float, n_steps: int) -> _F64:
        """``n_steps`` RK4 steps of ``x`` in place from t0 [s] (compiled loop; ``u`` unused);
        returns x."""
        return kernels.rk4_constant_force_run(
            t0, x, self._no_input, self.kernel_params, dt, int(n_steps), self._work
        )

    # ---------------------------------------------------------------- environment
    @property
    def g_mps2(self) -> float:
        """Gravity [m/s²] along +z_ned."""
        return self._g_mps2

    def wind_ned_mps(self, t: float) -> _F64:
        """Always calm: (0, 0, 0) [m/s] NED (no air)."""
        return np.zeros(3)

    def set_wind_ned_mps(self, wind_ned_mps: npt.ArrayLike) -> None:
        """Accepts only a calm wind: the body is in vacuum (ValueError otherwise)."""
        wind = np.asarray(wind_ned_mps, dtype=float)
        if wind.shape != (3,) or np.any(wind != 0.0):
            raise ValueError(
                f"{type(self).__name__} does not model wind; set wind_ned_mps to [0, 0, 0] "
                f"(got {wind_ned_mps!r})"
            )

    def atmosphere(self, altitude_m: float) -> tuple[float, float, float]:
        """Vacuum: ρ = 0, a = NaN, p = 0."""
        return 0.0, float("nan"), 0.0

    # ---------------------------------------------------------------- outputs
    def flight_outputs(self, t: float, x: _F64) -> FlightOutputs:
        """:class:`flight_sim.outputs.FlightOutputs` in vacuum (airspeed = ground speed, Mach, q̄
        NaN)."""
        return flight_outputs(x)

    def specific_force_frd_mps2(self, t: float, x: _F64, u: _F64) -> _F64:
        """Specific force in FRD [m/s²] (from :meth:`rhs`)."""
        return specific_force_from_rhs(self, t, x, u, self._xdot)

    def check_validity(self, x: _F64) -> ValidityReport:
        """No data range: always valid."""
        return ALWAYS_VALID

    # ---------------------------------------------------------------- limits and initial condition
    def channel_limits(self, neutral: Sequence[float] | _F64) -> tuple[ChannelLimits, ...]:
        """Unbounded limits of every input (none here; a subclass with inputs inherits this)."""
        return unbounded_limits(self.INPUT_NAMES, neutral)

    def initial_state_and_inputs(self, ic: InitialCondition) -> tuple[_F64, _F64]:
        """``ic.state`` (kind "state"), or at rest at ``ic.altitude_m`` (default 0) and heading; u0
        = zeros."""
        u0 = np.zeros(len(self.INPUT_NAMES))
        if ic.kind == "state":
            return checked_state(self.STATE_NAMES, ic.state), u0
        x0 = np.zeros(self.N_STATES)
        h = 0.0 if np.isnan(ic.altitude_m) else ic.altitude_m
        x0[rigid_body.POS_NED] = (0.0, 0.0, -h)
        x0[rigid_body.QUAT] = frames.quat_from_euler(0.0, 0.0, ic.heading_rad)
        return x0, u0
