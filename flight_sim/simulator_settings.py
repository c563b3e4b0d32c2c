"""The simulator's settings record (what the simulator node configures), validated on construction."""
import math
from dataclasses import dataclass, field

from flight_sim.initial_condition import InitialCondition
from flight_sim.lockstep import MODES


@dataclass(frozen=True)
class SimulatorSettings:
    """Everything the simulator node configures (validated in ``__post_init__``)."""

    vehicle: str = "b747_cruise"
    rate_hz: float = 100.0
    publish_every: int = 1
    mode: str = "lockstep"
    command_timeout_s: float = 0.5
    lockstep_controllers: tuple = ()
    initial: InitialCondition = field(default_factory=InitialCondition)
    wind_ned_mps: tuple = (0.0, 0.0, 0.0)
    stop_at_s: float = 0.0

    def __post_init__(self):
        if not self.vehicle:
            raise ValueError("vehicle must name a vehicle file")
        if self.mode not in MODES:
            raise ValueError(f"mode {self.mode!r} is not one of {', '.join(MODES)}")
        if len(self.wind_ned_mps) != 3 or not all(math.isfinite(w) for w in self.wind_ned_mps):
            raise ValueError(f"wind_ned_mps must be 3 finite numbers [m/s], got {self.wind_ned_mps!r}")
        if not (self.stop_at_s >= 0.0 and math.isfinite(self.stop_at_s)):
            raise ValueError(f"stop_at_s must be >= 0, got {self.stop_at_s!r}")
