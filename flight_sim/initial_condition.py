"""Initial condition of a simulation run: a trim request or a full state (plants turn it into x0,
u0)."""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from flight_sim import rigid_body
from flight_sim.simulator_declarations import IC_KINDS, INITIAL


@dataclass(frozen=True)
class InitialCondition:
    """Initial condition of a run: a trim request or a full state.

    Attributes
    ----------
    kind : "trim" | "state"
    airspeed_mps : float   trim airspeed [m/s]; NaN = use ``mach`` or the vehicle's default
    mach : float           trim Mach [-]; NaN = use ``airspeed_mps`` or the vehicle's default
    altitude_m : float     trim altitude [m] (−z_ned); NaN = vehicle default (quadrotor: 0)
    bank_rad : float       bank of a steady coordinated turn [rad] (0: wings level)
    flight_path_rad : float  flight-path angle γ [rad] (the guess when ``solve_for == "gamma"``)
    heading_rad : float    initial heading ψ [rad] from north, positive east
    turn_rate_radps : float  turn rate of a steady coordinated turn [rad/s] (0: not given; not
                           with a bank)
    sideslip_rad : float   sideslip of a steady straight sideslip [rad] (0: symmetric)
    load_factor : float    load factor of a wings-level pull-up [-]; NaN = straight flight
    throttle : float       fixed throttle [-] (a glide: 0); NaN = the trim solves for it
    solve_for : str        "auto" | "throttle" | "gamma" | "airspeed" (``TrimSpec.solve_for``)
    state : tuple          the full plant state (``kind == "state"``), plant ``STATE_NAMES`` order

    The trim fields are those of :class:`flight_sim.trim.TrimSpec` (docs/trim.md); the plant checks
    their combination when it trims.
    """

    kind: str = "trim"
    airspeed_mps: float = math.nan
    mach: float = math.nan
    altitude_m: float = math.nan
    bank_rad: float = 0.0
    flight_path_rad: float = 0.0
    heading_rad: float = 0.0
    turn_rate_radps: float = 0.0
    sideslip_rad: float = 0.0
    load_factor: float = math.nan
    throttle: float = math.nan
    solve_for: str = "auto"
    state: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if self.kind not in IC_KINDS:
            raise ValueError(f"initial.kind {self.kind!r} is not one of {', '.join(IC_KINDS)}")
        if self.kind == "state" and not self.state:
            raise ValueError("initial.kind = state needs initial.state (the full plant state)")
        if not math.isnan(self.airspeed_mps) and not math.isnan(self.mach):
            raise ValueError("give initial.airspeed_mps or initial.mach, not both")
        for (
            s
        ) in INITIAL:  # the declared limits (flight_sim.simulator_declarations); NaN = not given
            if s.kind == "float" and not math.isnan(getattr(self, s.name)):
                s.check(getattr(self, s.name), "initial")
        INITIAL["solve_for"].check(self.solve_for, "initial")
        if self.bank_rad != 0.0 and self.turn_rate_radps != 0.0:
            raise ValueError("give initial.bank_deg or initial.turn_rate_degps, not both")

    @classmethod
    def from_values(
        cls,
        *,
        kind: str = "trim",
        airspeed_mps: float = 0.0,
        mach: float = 0.0,
        altitude_m: float = -1.0,
        bank_deg: float = 0.0,
        flight_path_deg: float = 0.0,
        heading_deg: float = 0.0,
        turn_rate_degps: float = 0.0,
        sideslip_deg: float = 0.0,
        load_factor: float = 0.0,
        throttle: float = -1.0,
        solve_for: str = "auto",
        state: Iterable[float] = (),
    ) -> InitialCondition:
        """From node-parameter values, where 0 (speeds, load factor) and −1 (altitude, throttle)
        mean "not given" (the vehicle default, or the trim solves for it)."""
        return cls(
            kind=kind,
            airspeed_mps=airspeed_mps if airspeed_mps > 0 else math.nan,
            mach=mach if mach > 0 else math.nan,
            altitude_m=altitude_m if altitude_m >= 0 else math.nan,
            bank_rad=math.radians(bank_deg),
            flight_path_rad=math.radians(flight_path_deg),
            heading_rad=math.radians(heading_deg),
            turn_rate_radps=math.radians(turn_rate_degps),
            sideslip_rad=math.radians(sideslip_deg),
            load_factor=load_factor if load_factor > 0 else math.nan,
            throttle=throttle if throttle >= 0 else math.nan,
            solve_for=solve_for,
            state=tuple(float(v) for v in state),
        )

    @classmethod
    def from_parameters(cls, values: Mapping[str, Any]) -> InitialCondition:
        """From the simulator node's parameter values ``{"initial.<file key>": value}`` (every
        setting of :data:`flight_sim.simulator_declarations.INITIAL`; absent ones take their
        "not given" value)."""
        kw = {s.key: values[s.param] for s in INITIAL if s.param in values and s.key != "state"}
        state = tuple(values.get("initial.state") or ())
        kw["state"] = () if state == tuple(INITIAL["state"].unset) else state
        return cls.from_values(**kw)

    @property
    def gives_flight_path(self) -> bool:
        """True when the flight-path group (γ, fixed throttle, solve_for) is given; else a
        vehicle's nominal condition supplies it (docs/trim.md)."""
        return (
            self.flight_path_rad != 0.0
            or not math.isnan(self.throttle)
            or self.solve_for != "auto"
        )

    def trim_keywords(self) -> dict[str, Any]:
        """The :class:`flight_sim.trim.TrimSpec` keywords of this condition apart from speed and
        altitude (γ, heading, turn, sideslip, pull-up, fixed throttle)."""
        return {
            "gamma_rad": self.flight_path_rad,
            "heading_rad": self.heading_rad,
            "bank_rad": self.bank_rad if self.bank_rad != 0.0 else None,
            "turn_rate_radps": self.turn_rate_radps if self.turn_rate_radps != 0.0 else None,
            "sideslip_rad": self.sideslip_rad,
            "load_factor": None if math.isnan(self.load_factor) else self.load_factor,
            "throttle": None if math.isnan(self.throttle) else self.throttle,
            "solve_for": self.solve_for,
        }


def checked_state(
    state_names: Iterable[str], state: Sequence[float] | npt.NDArray[np.float64]
) -> npt.NDArray[np.float64]:
    """``state`` as a float64 array (n,) after checks: n finite numbers, entries 3..6 a quaternion
    of norm in (0.5, 2) (renormalized on return).  Raises ValueError naming what is wrong."""
    x = np.array(state, dtype=float)
    names = tuple(state_names)
    if x.shape != (len(names),) or not np.all(np.isfinite(x)):
        raise ValueError(
            f"initial.state must be {len(names)} finite numbers ({', '.join(names)}), got "
            f"{len(state)}"
        )
    quat = x[rigid_body.QUAT]
    nq = float(np.linalg.norm(quat))
    if not 0.5 < nq < 2.0:
        raise ValueError(
            f"initial.state quaternion (entries 3..6) has norm {nq:g}; expected a unit quaternion"
        )
    x[rigid_body.QUAT] = quat / nq
    return x
