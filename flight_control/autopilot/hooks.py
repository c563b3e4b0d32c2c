"""The controller nodes' laws without ROS: one class per node (:data:`LAWS`), with the hooks the
node calls (``set_trim``, ``engage``, ``compute``, ``gain_sections``), and the nodes' stepping rule
(:class:`LawStepper`).

The controller nodes (:mod:`flight_control.nodes`) delegate their hooks to these classes
(:class:`flight_control.nodes.controller_law.LawHooks`) and the campaign path
(:mod:`flight_apps.campaign`) steps them directly, so both fly one copy of each law.

A *sample* is anything with the attributes of
:class:`flight_control.nodes.controller_sample.Sample`: ``t_ns``, the 13-entry state ``x``, the
Euler angles ``phi_rad``, ``theta_rad``, ``psi_rad`` [rad], the body rates ``p_radps``,
``q_radps``, ``r_radps`` [rad/s], ``altitude_m``, ``hdot_mps``, ``airspeed_mps``, ``alpha_rad``,
``beta_rad`` and the applied ``actuators`` {channel: value}.
*Setpoints* map each name of the law's ``SETPOINTS`` to its value (SI, radians) or None: not yet
received, which means "hold the value at engagement".
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from flight_control.autopilot.composite import AircraftMeasurement
from flight_control.autopilot.gains import GAIN_GROUPS
from flight_control.autopilot.loops import (
    AirspeedHold,
    AltitudeHold,
    HeadingHold,
    PitchHold,
    RollAutopilot,
    YawDamper,
)


def measurement(sample: Any) -> AircraftMeasurement:
    """:class:`AircraftMeasurement` of a sample (air data from the simulator; V_a = |v_frd| when
    the sample has no airspeed)."""
    va = (
        sample.airspeed_mps
        if math.isfinite(sample.airspeed_mps)
        else float(np.linalg.norm(sample.x[7:10]))
    )
    return AircraftMeasurement(
        theta_rad=sample.theta_rad,
        phi_rad=sample.phi_rad,
        psi_rad=sample.psi_rad,
        p_radps=sample.p_radps,
        q_radps=sample.q_radps,
        r_radps=sample.r_radps,
        altitude_m=sample.altitude_m,
        hdot_mps=sample.hdot_mps,
        airspeed_mps=va,
        beta_rad=sample.beta_rad,
    )


def _section(gains: Any, name: str, loop: Any) -> tuple[Any, Any, Any]:
    return (loop, getattr(gains, name), GAIN_GROUPS[name])


class RollLaw:
    """``roll_autopilot``: δa [rad] from φ_r (setpoint ``roll`` [rad], positive right wing down).

    Parameters (every law)
    ----------------------
    gains : flight_control.autopilot.AutopilotGainsFile   the loaded gains file
    dt_s : float                   the controller's sample time [s]
    params : {name: value}         the node's own parameters the law reads (here none)
    source : str                   the gains file's name, for the error messages
    """

    CHANNELS: tuple[str, ...] = ("aileron",)
    SETPOINTS: tuple[str, ...] = ("roll",)

    def __init__(
        self, gains: Any, dt_s: float, params: Mapping[str, Any] | None = None, source: str = ""
    ) -> None:
        if gains.roll is None:
            raise ValueError(f"gains file {source!r} has no roll section")
        self.gains = gains
        self.loop = RollAutopilot(gains.roll, dt_s)

    def gain_sections(self) -> dict[str, tuple[Any, Any, Any]]:
        return {"roll": _section(self.gains, "roll", self.loop)}

    def set_trim(self, trims: tuple[float, ...]) -> None:
        self.loop.set_trim(trims[0])

    def _ref(self, sp: Mapping[str, Any]) -> float:
        v = sp["roll"]
        return self.held_ref if v is None else v

    def engage(self, s: Any, sp: Mapping[str, Any], outputs: tuple[float, ...]) -> None:
        self.held_ref = s.phi_rad
        self.loop.engage(s.phi_rad, s.p_radps, self._ref(sp), outputs[0])

    def compute(self, s: Any, sp: Mapping[str, Any]) -> tuple[float, ...]:
        return (self.loop.update(s.phi_rad, s.p_radps, self._ref(sp)),)


class PitchLaw:
    """``pitch_hold``: δe [rad] from θ_r (setpoint ``pitch`` [rad]); the derivative on the
    measured θ̇ = q cos φ − r sin φ."""

    CHANNELS: tuple[str, ...] = ("elevator",)
    SETPOINTS: tuple[str, ...] = ("pitch",)

    def __init__(
        self, gains: Any, dt_s: float, params: Mapping[str, Any] | None = None, source: str = ""
    ) -> None:
        self.gains = gains
        self.loop = PitchHold(gains.pitch_hold, dt_s)

    def gain_sections(self) -> dict[str, tuple[Any, Any, Any]]:
        return {"pitch_hold": _section(self.gains, "pitch_hold", self.loop)}

    def set_trim(self, trims: tuple[float, ...]) -> None:
        self.loop.set_trim(trims[0])

    def _ref(self, sp: Mapping[str, Any]) -> float:
        v = sp["pitch"]
        return self.held_ref if v is None else v

    def engage(self, s: Any, sp: Mapping[str, Any], outputs: tuple[float, ...]) -> None:
        m = measurement(s)
        self.held_ref = m.theta_rad
        self.loop.engage(m.theta_rad, self._ref(sp), outputs[0], m.theta_rate_radps)

    def compute(self, s: Any, sp: Mapping[str, Any]) -> tuple[float, ...]:
        m = measurement(s)
        return (self.loop.update(m.theta_rad, self._ref(sp), m.theta_rate_radps),)


class YawDamperLaw:
    """``yaw_damper``: δr [rad] from r [rad/s] (washout) and β [rad]; no setpoint."""

    CHANNELS: tuple[str, ...] = ("rudder",)
    SETPOINTS: tuple[str, ...] = ()

    def __init__(
        self, gains: Any, dt_s: float, params: Mapping[str, Any] | None = None, source: str = ""
    ) -> None:
        if gains.yaw_damper is None:
            raise ValueError(f"gains file {source!r} has no yaw_damper section")
        self.gains = gains
        self.loop = YawDamper(gains.yaw_damper, dt_s)

    def gain_sections(self) -> dict[str, tuple[Any, Any, Any]]:
        return {"yaw_damper": _section(self.gains, "yaw_damper", self.loop)}

    def set_trim(self, trims: tuple[float, ...]) -> None:
        self.loop.set_trim(trims[0])

    def engage(self, s: Any, sp: Mapping[str, Any], outputs: tuple[float, ...]) -> None:
        self.loop.engage(s.r_radps, outputs[0], s.beta_rad)

    def compute(self, s: Any, sp: Mapping[str, Any]) -> tuple[float, ...]:
        return (self.loop.update(s.r_radps, s.beta_rad),)


class AltitudeLaw:
    """``altitude_hold``: δe [rad] (and throttle [0..1] with ``params['airspeed_hold']``, default
    true) from h_r [m] (setpoint ``altitude``) and V_r [m/s] (setpoint ``airspeed``)."""

    def __init__(
        self, gains: Any, dt_s: float, params: Mapping[str, Any] | None = None, source: str = ""
    ) -> None:
        self.speed_hold = bool((params or {}).get("airspeed_hold", True))
        if self.speed_hold and gains.airspeed_hold is None:
            raise ValueError(
                f"gains file {source!r} has no airspeed_hold section (set airspeed_hold:=false)"
            )
        self.gains = gains
        self.CHANNELS: tuple[str, ...] = (
            ("elevator", "throttle") if self.speed_hold else ("elevator",)
        )
        self.SETPOINTS: tuple[str, ...] = (
            ("altitude", "airspeed") if self.speed_hold else ("altitude",)
        )
        self.altitude = AltitudeHold(gains.altitude_hold, dt_s)
        self.pitch = PitchHold(gains.pitch_hold, dt_s)
        self.speed = AirspeedHold(gains.airspeed_hold, dt_s) if self.speed_hold else None

    def gain_sections(self) -> dict[str, tuple[Any, Any, Any]]:
        out = {
            "altitude_hold": _section(self.gains, "altitude_hold", self.altitude),
            "pitch_hold": _section(self.gains, "pitch_hold", self.pitch),
        }
        if self.speed is not None:
            out["airspeed_hold"] = _section(self.gains, "airspeed_hold", self.speed)
        return out

    def set_trim(self, trims: tuple[float, ...]) -> None:
        self.pitch.set_trim(trims[0])

    def _refs(self, sp: Mapping[str, Any]) -> tuple[float, float]:
        h, v = sp["altitude"], sp.get("airspeed")
        return (self.held_altitude_m if h is None else h), (
            self.held_airspeed_mps if v is None else v
        )

    def engage(self, s: Any, sp: Mapping[str, Any], outputs: tuple[float, ...]) -> None:
        m = measurement(s)
        self.held_altitude_m, self.held_airspeed_mps = m.altitude_m, m.airspeed_mps
        h_ref, v_ref = self._refs(sp)
        # bumpless: θ_r starts at the present θ, δe and throttle at their present positions
        self.altitude.engage(m.altitude_m, h_ref, m.hdot_mps, m.theta_rad)
        self.pitch.engage(m.theta_rad, m.theta_rad, outputs[0], m.theta_rate_radps)
        if self.speed is not None:
            self.speed.engage(m.airspeed_mps, v_ref, outputs[1])

    def compute(self, s: Any, sp: Mapping[str, Any]) -> tuple[float, ...]:
        m = measurement(s)
        h_ref, v_ref = self._refs(sp)
        theta_ref = self.altitude.update(m.altitude_m, h_ref, m.hdot_mps)
        de = self.pitch.update(m.theta_rad, theta_ref, m.theta_rate_radps)
        if self.speed is None:
            return (de,)
        return de, self.speed.update(m.airspeed_mps, v_ref)


class HeadingLaw:
    """``heading_hold``: δa [rad] from ψ_r (setpoint ``heading`` [rad], from north, positive
    east) through the roll autopilot; the error is wrapped to (−π, π]."""

    CHANNELS: tuple[str, ...] = ("aileron",)
    SETPOINTS: tuple[str, ...] = ("heading",)

    def __init__(
        self, gains: Any, dt_s: float, params: Mapping[str, Any] | None = None, source: str = ""
    ) -> None:
        if gains.heading_hold is None or gains.roll is None:
            raise ValueError(f"gains file {source!r} needs heading_hold and roll sections")
        self.gains = gains
        self.heading = HeadingHold(gains.heading_hold, dt_s)
        self.roll = RollAutopilot(gains.roll, dt_s)

    def gain_sections(self) -> dict[str, tuple[Any, Any, Any]]:
        return {
            "heading_hold": _section(self.gains, "heading_hold", self.heading),
            "roll": _section(self.gains, "roll", self.roll),
        }

    def set_trim(self, trims: tuple[float, ...]) -> None:
        self.roll.set_trim(trims[0])

    def _ref(self, sp: Mapping[str, Any]) -> float:
        v = sp["heading"]
        return self.held_ref if v is None else v

    def engage(self, s: Any, sp: Mapping[str, Any], outputs: tuple[float, ...]) -> None:
        self.held_ref = s.psi_rad
        # bumpless from the present bank toward the held heading setpoint (not from "no error":
        # that would step φ_r at the next sample)
        self.heading.engage(s.psi_rad, self._ref(sp), s.phi_rad)
        self.roll.engage(s.phi_rad, s.p_radps, s.phi_rad, outputs[0])

    def compute(self, s: Any, sp: Mapping[str, Any]) -> tuple[float, ...]:
        phi_ref = self.heading.update(s.psi_rad, self._ref(sp))
        return (self.roll.update(s.phi_rad, s.p_radps, phi_ref),)


class QuadLaw:
    """``quad_controller``: rotor speeds [rad/s] from the NED position [m] and yaw [rad]
    setpoints.

    ``controller_of()`` returns the present :class:`flight_control.quadrotor.QuadrotorController`
    (the node re-designs it on a live tuning change).  The law is memoryless: trim and dt do not
    enter (the allocation knows the hover speed; rotor limits are the plant's).
    """

    CHANNELS: tuple[str, ...] = tuple(f"rotor_{i}" for i in range(4))
    SETPOINTS: tuple[str, ...] = ("position", "yaw")

    def __init__(self, controller_of: Callable[[], Any]) -> None:
        # imported here, not at the top: the quadrotor package loads numba kernels and its design
        # code (scipy), which the fixed-wing controller processes never use (half their start-up)
        from flight_control.quadrotor.controller import QuadSetpoint

        self.controller_of = controller_of
        self._setpoint_type = QuadSetpoint

    def set_trim(self, trims: tuple[float, ...]) -> None:
        """Nothing to centre (class docstring)."""

    def engage(self, s: Any, sp: Mapping[str, Any], outputs: tuple[float, ...]) -> None:
        self._hold_pos = s.x[0:3].copy()
        self._hold_yaw = s.psi_rad

    def compute(self, s: Any, sp: Mapping[str, Any]) -> tuple[float, ...]:
        pos, yaw = sp["position"], sp["yaw"]
        target = self._setpoint_type(
            tuple(self._hold_pos if pos is None else pos), self._hold_yaw if yaw is None else yaw
        )
        x = np.zeros(17)
        x[:13] = s.x
        return tuple(self.controller_of().step(s.t_ns * 1e-9, x, target))


#: Executable name -> law class of the fixed-wing controller nodes (``setup.py``); the quadrotor's
#: :class:`QuadLaw` is built from its designed controller.
LAWS: dict[str, type] = {
    "roll_autopilot": RollLaw,
    "pitch_hold": PitchLaw,
    "yaw_damper": YawDamperLaw,
    "altitude_hold": AltitudeLaw,
    "heading_hold": HeadingLaw,
}


class LawStepper:
    """The controller node's stepping rule (``ControllerNode._step``) around one law, without the
    transport: the trim of the channels is the applied value of the first sample, the loops
    engage bumplessly at the first engaged step from the applied values, a non-finite answer is
    replaced by the last one (or the trim), and disengaged the stepper answers the trim.  The
    node steps on the first sample of each of its periods (:meth:`due`).

    Parameters
    ----------
    law : a law of this module, constructed
    period_ns : int        the controller's period (1/rate_hz) [ns]
    engaged : bool         the node's ``engaged`` parameter
    """

    def __init__(self, law: Any, period_ns: int, engaged: bool = True) -> None:
        self.law = law
        self.channels: tuple[str, ...] = tuple(law.CHANNELS)
        self.setpoint_names: tuple[str, ...] = tuple(law.SETPOINTS)
        self.period_ns = int(period_ns)
        self.engaged = bool(engaged)
        self.reset()

    def reset(self) -> None:
        """Back to "no sample yet" (a simulator reset: sim time went back)."""
        self.last_ns: int | None = None
        self.trim: tuple[float, ...] | None = None
        self.loops_engaged = False
        self.last_answer: tuple[float, ...] | None = None
        self.nonfinite = 0  # answers replaced because the law gave a non-finite value

    def due(self, t_ns: int) -> bool:
        """True when the node steps on the sample stamped ``t_ns`` (first sample of a period)."""
        last = self.last_ns
        return last is None or t_ns // self.period_ns > last // self.period_ns

    def step(self, s: Any, setpoints: Mapping[str, Any]) -> tuple[float, ...]:
        """The answer to sample ``s`` (call when :meth:`due`); ``setpoints``: name -> value or
        None.  Raises what the law raises (the node counts it and holds)."""
        if self.trim is None:
            self.trim = tuple(s.actuators.get(ch, 0.0) for ch in self.channels)
            self.law.set_trim(self.trim)
        if self.engaged:
            if not self.loops_engaged:
                outputs = tuple(
                    s.actuators.get(ch, t) for ch, t in zip(self.channels, self.trim, strict=True)
                )
                self.law.engage(s, setpoints, outputs)
                self.loops_engaged = True
            values = tuple(float(v) for v in self.law.compute(s, setpoints))
            if not all(math.isfinite(v) for v in values):
                self.nonfinite += 1
                values = self.last_answer if self.last_answer is not None else self.trim
        else:
            values = self.trim
        self.last_ns = s.t_ns
        self.last_answer = values
        return values
