"""The composite fixed-wing autopilot (:mod:`flight_control.autopilot`): every loop of one
aircraft, with bumpless mode switches, :class:`FixedWingAutopilot`."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from flight_control.autopilot.gains_file import AutopilotGains
from flight_control.autopilot.loops import (
    AirspeedHold,
    AltitudeHold,
    HeadingHold,
    PitchHold,
    RollAutopilot,
    YawDamper,
)


@dataclass(frozen=True)
class AircraftMeasurement:
    """What the autopilot reads each sample (SI; Euler angles 3-2-1 of FRD from NED).

    Attributes: theta_rad, phi_rad, psi_rad; p_radps, q_radps, r_radps (FRD); altitude_m (=
    −z_ned); hdot_mps (climb rate = −ż_ned); airspeed_mps; beta_rad (sideslip, positive: air from
    the right).
    """

    theta_rad: float
    phi_rad: float
    psi_rad: float
    p_radps: float
    q_radps: float
    r_radps: float
    altitude_m: float
    hdot_mps: float
    airspeed_mps: float
    beta_rad: float = 0.0

    @property
    def theta_rate_radps(self) -> float:
        """θ̇ = q cos φ − r sin φ [rad/s] (3-2-1 Euler kinematics)."""
        return self.q_radps * math.cos(self.phi_rad) - self.r_radps * math.sin(self.phi_rad)


@dataclass(frozen=True)
class AutopilotReference:
    """Targets; ``None`` selects the lower mode (e.g. ``altitude_m=None`` → hold ``theta_rad``)."""

    theta_rad: float = 0.0
    phi_rad: float = 0.0
    altitude_m: float | None = None
    psi_rad: float | None = None
    airspeed_mps: float | None = None


@dataclass(frozen=True)
class ControlCommand:
    """Actuator commands in :data:`CONTROL_NAMES` order: δe, δa, δr [rad], throttle [0, 1]."""

    elevator_rad: float
    aileron_rad: float
    rudder_rad: float
    throttle: float

    def to_array(self) -> npt.NDArray[np.float64]:
        """``[δe, δa, δr, throttle]`` (rad, rad, rad, -), shape (4,)."""
        return np.array([self.elevator_rad, self.aileron_rad, self.rudder_rad, self.throttle])

    @classmethod
    def from_array(cls, u: Sequence[float] | npt.NDArray[np.float64]) -> ControlCommand:
        """Inverse of :meth:`to_array`."""
        return cls(float(u[0]), float(u[1]), float(u[2]), float(u[3]))


class FixedWingAutopilot:
    """The full loop set for one aircraft: pitch hold (+ altitude hold), roll (+ heading hold), yaw
    damper, auto-throttle.  ``update(meas, ref) -> ControlCommand``.

    Parameters
    ----------
    gains : AutopilotGains
    trim : ControlCommand
        Trim actuator values: the loops' outputs are centred on them and start from them
        (bumpless).
    yaw_damper : bool          engage the yaw damper
    airspeed_hold : bool       engage the auto-throttle (else throttle stays at trim)
    """

    def __init__(
        self,
        gains: AutopilotGains,
        trim: ControlCommand,
        yaw_damper: bool = True,
        airspeed_hold: bool = False,
    ) -> None:
        dt = gains.dt_s
        self.gains = gains
        self.trim = trim
        self.pitch = PitchHold(gains.pitch_hold, dt)
        self.pitch.set_trim(trim.elevator_rad)
        self.altitude = AltitudeHold(gains.altitude_hold, dt)
        # Lateral loops only when the gain file designs them (missile_m08: longitudinal only).
        self.roll = RollAutopilot(gains.roll, dt) if gains.roll is not None else None
        if self.roll is not None:
            self.roll.set_trim(trim.aileron_rad)
        self.heading = (
            HeadingHold(gains.heading_hold, dt) if gains.heading_hold is not None else None
        )
        self.yaw = (
            YawDamper(gains.yaw_damper, dt)
            if yaw_damper and gains.yaw_damper is not None
            else None
        )
        if self.yaw is not None:
            self.yaw.set_trim(trim.rudder_rad)
        if airspeed_hold and gains.airspeed_hold is None:
            raise ValueError(
                f"airspeed hold requested but the gains of {gains.vehicle} have no airspeed_hold "
                "section"
            )
        self.speed = AirspeedHold(gains.airspeed_hold, dt) if airspeed_hold else None
        self._engaged = False
        self._alt_mode: bool | None = None
        self._hdg_mode: bool | None = None

    def _engage(self, m: AircraftMeasurement, ref: AutopilotReference) -> None:
        """Engage every loop holding the present state (setpoints = measurements, outputs = trim),
        so no loop carries an offset; the reference is then followed from the next sample on."""
        t = self.trim
        self.altitude.engage(m.altitude_m, m.altitude_m, m.hdot_mps, m.theta_rad)
        self.pitch.engage(m.theta_rad, m.theta_rad, t.elevator_rad, m.theta_rate_radps)
        if self.heading is not None:
            self.heading.engage(m.psi_rad, m.psi_rad, m.phi_rad)
        if self.roll is not None:
            self.roll.engage(m.phi_rad, m.p_radps, m.phi_rad, t.aileron_rad)
        if self.yaw is not None:
            self.yaw.engage(m.r_radps, t.rudder_rad, m.beta_rad)
        if self.speed is not None:
            self.speed.engage(m.airspeed_mps, m.airspeed_mps, t.throttle)
        if ref.psi_rad is not None and self.heading is None:
            raise ValueError(
                f"heading hold requested but the gains of {self.gains.vehicle} have none"
            )
        self._alt_mode, self._hdg_mode = ref.altitude_m is not None, ref.psi_rad is not None
        self._engaged = True

    def update(self, m: AircraftMeasurement, ref: AutopilotReference) -> ControlCommand:
        """One sample at ``gains.rate_hz``: measurement → actuator command (mode switches are
        bumpless)."""
        if not self._engaged:
            self._engage(m, ref)
        if (ref.altitude_m is not None) != self._alt_mode:
            if ref.altitude_m is not None:  # bumpless: start from the present θ, then follow h_ref
                self.altitude.engage(m.altitude_m, m.altitude_m, m.hdot_mps, m.theta_rad)
            self._alt_mode = ref.altitude_m is not None
        if (ref.psi_rad is not None) != self._hdg_mode:
            if ref.psi_rad is not None:
                if self.heading is None:
                    raise ValueError(
                        f"heading hold requested but the gains of {self.gains.vehicle} have none"
                    )
                self.heading.engage(m.psi_rad, m.psi_rad, m.phi_rad)
            self._hdg_mode = ref.psi_rad is not None
        theta_ref = (
            self.altitude.update(m.altitude_m, ref.altitude_m, m.hdot_mps)
            if self._alt_mode and ref.altitude_m is not None
            else ref.theta_rad
        )
        de = self.pitch.update(m.theta_rad, theta_ref, m.theta_rate_radps)
        phi_ref = (
            self.heading.update(m.psi_rad, ref.psi_rad)
            if self._hdg_mode and self.heading is not None and ref.psi_rad is not None
            else ref.phi_rad
        )
        da = (
            self.roll.update(m.phi_rad, m.p_radps, phi_ref)
            if self.roll is not None
            else self.trim.aileron_rad
        )
        dr = (
            self.yaw.update(m.r_radps, m.beta_rad)
            if self.yaw is not None
            else self.trim.rudder_rad
        )
        if self.speed is not None and ref.airspeed_mps is not None:
            dt_ = self.speed.update(m.airspeed_mps, ref.airspeed_mps)
        else:
            dt_ = self.trim.throttle
        return ControlCommand(de, da, dr, dt_)
