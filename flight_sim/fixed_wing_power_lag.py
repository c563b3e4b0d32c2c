"""Fixed wing with the engine power as a state: :class:`PowerLagFixedWingPlant`, the plant the
vehicle file builds for ``propulsion.model: power_lag`` (the Stevens & Lewis F-16), and its
compiled right-hand side and RK4 step for table-lookup aerodynamics.

State: the 13 rigid-body states of :mod:`flight_sim.rigid_body` and ``engine_power_pct`` P [%]
(the book's 13th state POW, "Aircraft Control and Simulation", 2nd ed., Section 3.6).  The thrust
uses P from the state; ``Ṗ = (P₂ − P)/τ`` with the book's rate rules (PDOT, RTAU, gearing TGEAR:
:mod:`flight_sim.propulsion_power_lag`) is the 14th derivative.  Trim puts P at its equilibrium
P_c(δt) (:meth:`PowerLagFixedWingPlant.complete_state`), linearization carries it as a named state
(:func:`flight_sim.linearize.linearize`), ``state`` initial conditions give it as the 14th entry.

Compiled path (TableAeroModel, α̇ terms or not): the table kernel of
:mod:`flight_sim.fixed_wing_table` with the engine-power state (:func:`tpl_plant_rhs` is
:func:`~flight_sim.fixed_wing_table.tab_plant_rhs`): air data (steady wind; the book's ADC
atmosphere or the US76 table, then the density / sound-speed overrides), the table build-up
(:mod:`flight_sim.aero.table_kernels`), the CG transfer, thrust at P, the engine's gyroscopic
moment, the rigid body, the exact α̇ solve when the tables have α̇ terms, and Ṗ;
:func:`tpl_rk4_step` is the shared RK4 step (:func:`flight_sim.kernels.rk4_step`) over it.  Its
operations are those of the Python path (``FixedWingPlant._rhs_generic`` with
``TableAeroModel.coefficients`` and ``PowerLagEngine``) in the same order, so the two agree to
rounding (``test/unit/test_f16_compiled.py``).  Another aero model with this engine takes the
Python path and says so in one warning line.

Speed (docs/f16.md): one step 2.7 µs of CPU compiled against 0.35 ms on the Python path.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np
import numpy.typing as npt

from flight_sim import fixed_wing_table as fwt
from flight_sim import frames, rigid_body
from flight_sim.aero.base import THROTTLE
from flight_sim.aero.table_model import Table
from flight_sim.fixed_wing import FixedWingPlant
from flight_sim.propulsion_power_lag import PowerLagEngine

_F64 = npt.NDArray[np.float64]

#: Name, unit and index of the engine state.
POWER_STATE_NAME = "engine_power_pct"
POWER = rigid_body.N_STATES
N_STATES_POWER = rigid_body.N_STATES + 1
assert POWER == fwt.POWER

#: The compiled right-hand side, RK4 step and run of this plant: the table kernels of
#: :mod:`flight_sim.fixed_wing_table` with the engine-power state (one copy for every engine).
tpl_plant_rhs_py = fwt.tab_plant_rhs_py
tpl_plant_rhs = fwt.tab_plant_rhs
tpl_rk4_step = fwt.tab_rk4_step
tpl_rk4_run = fwt.tab_rk4_run
tpl_rk4_step_py = fwt.tab_rk4_step_py


def _zero_thrust(engine: PowerLagEngine) -> PowerLagEngine:
    """The engine with all three thrust tables zero (the free body's: no force, same state)."""

    def zero(tab: Table) -> Table:
        return Table(tab.name, tab.axes, tab.breakpoints, np.zeros_like(tab.values))

    return PowerLagEngine(
        zero(engine.idle),
        zero(engine.mil),
        zero(engine.max),
        engine.throttle_break,
        engine.gear_low_pct,
        engine.gear_high_pct,
        engine.gear_high_offset_pct,
        engine.throttle_min,
        engine.throttle_max,
        engine.angular_momentum_kgm2ps,
    )


class PowerLagFixedWingPlant(FixedWingPlant):
    """:class:`~flight_sim.fixed_wing.FixedWingPlant` whose engine power P [%] is the 14th state
    (module docstring).  Same parameters; ``propulsion`` must be a
    :class:`~flight_sim.propulsion_power_lag.PowerLagEngine` without a held power.  ``compiled``
    False forces the Python path (the reference of the tests)."""

    STATE_NAMES: ClassVar[tuple[str, ...]] = rigid_body.STATE_NAMES + (POWER_STATE_NAME,)
    STATE_UNITS: ClassVar[tuple[str, ...]] = rigid_body.STATE_UNITS + ("%",)
    N_STATES: ClassVar[int] = N_STATES_POWER

    def __init__(self, *, compiled: bool = True, **kw: object) -> None:
        engine = kw.get("propulsion")
        if not isinstance(engine, PowerLagEngine):
            raise ValueError("PowerLagFixedWingPlant needs a PowerLagEngine (propulsion)")
        if engine.fixed_power_pct is not None:
            raise ValueError(
                "PowerLagFixedWingPlant: the engine power is a state; give it in the state "
                "(engine_power_pct), not as a held power"
            )
        self.engine: PowerLagEngine = engine
        super().__init__(compiled=compiled, **kw)  # type: ignore[arg-type]

    def _pack_table(self, compiled: bool) -> fwt.TableParams | None:
        """The table kernel with the engine power as the 14th state (None on the Python path)."""
        return fwt.compiled_params_or_none(self, compiled, power_state=True)

    def rhs(self, t: float, x: _F64, u: _F64, out: _F64) -> _F64:
        """Write ẋ (14,) into ``out`` for state ``x`` (14,) and deflections ``u`` (4,)."""
        if self._table is not None:
            return tpl_plant_rhs(t, x, u, self._table, out)
        self._rhs_generic(x, u, out)
        out[POWER] = self.engine.power_rate_pctps(
            float(x[POWER]), self.engine.commanded_power_pct(float(u[THROTTLE]))
        )
        return out

    # -------------------------------------------------------------- engine state
    def _propulsion_forces_moments(self, x, air, u):
        """Thrust at the state's power P = x[13] [%] (not the throttle's P_c)."""
        thrust = self.engine.thrust_n(float(x[POWER]), air.altitude_m, air.mach)
        return np.array([thrust, 0.0, 0.0]), np.zeros(3)

    def complete_state(self, x_rigid: _F64, u: _F64) -> _F64:
        """The 14 states: ``x_rigid[:13]`` and P = P_c(δt) [%], the lag's equilibrium (Ṗ = 0)."""
        x = np.empty(self.N_STATES)
        x[:13] = x_rigid[:13]
        x[POWER] = self.engine.commanded_power_pct(float(u[THROTTLE]))
        return x

    def free_body(self) -> tuple[PowerLagFixedWingPlant, _F64, _F64]:
        """Contract-test hook: a copy in vacuum (density 1e-30 kg/m³, US76 a) whose thrust tables
        are zero and whose engine has no angular momentum, so gravity is the only force; the power
        state still follows its lag.  ``(plant, x (14,), u (4,))``."""
        plant = PowerLagFixedWingPlant(
            name=self.name,
            mass_props=self.mass_props,
            aero=self.aero,
            propulsion=_zero_thrust(self.engine),
            actuators=self.actuators,
            validity=self.validity,
            g_mps2=self.g_mps2,
            density_override_kgpm3=1e-30,
            nominal=self.nominal,
            source=self.source,
            compiled=self._compiled_requested,
        )
        x = np.zeros(self.N_STATES)
        x[rigid_body.POS_NED] = (10.0, -20.0, -5000.0)
        x[rigid_body.QUAT] = frames.quat_from_euler(0.2, 0.05, 0.5)
        x[rigid_body.VEL_FRD] = (150.0, 3.0, 8.0)
        x[rigid_body.OMEGA_FRD] = (0.2, -0.1, 0.3)
        x[POWER] = 0.0
        return plant, x, np.zeros(4)
