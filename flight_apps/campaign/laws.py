"""The controller laws of the scenario executables, stepped without ROS (the campaign path).

Each class mirrors the hooks of one controller node (``build_loops``, ``set_trim``,
``engage_loops``, ``compute`` of :mod:`flight_control.nodes`): the same loop objects of the control
core (:mod:`flight_control.autopilot`, :mod:`flight_control.quadrotor`) fed with the same
:class:`flight_control.nodes.controller_sample.Sample`, so a dispersed run flies the laws the node
suite flies.  The node modules themselves import rclpy, which the campaign workers do without.

:class:`OfflineController` is the node's stepping rule (``ControllerNode._step``): the trim of its
channels is the applied actuator value of the first sample, the loops engage bumplessly at the
first step from that value, a setpoint not yet received means "hold the value at engagement", and
the node steps on the first sample of each of its periods (decimation).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from flight_control import autopilot as ap
from flight_control import quadrotor as qc
from flight_control.nodes.controller_sample import Sample, measurement
from flight_control.settings import CONTROLLER
from flight_sim.simtime import NS_PER_S


class RollLaw:
    """``roll_autopilot``: δa from φ_r (setpoint ``roll`` [rad])."""

    CHANNELS = ("aileron",)
    SETPOINTS = ("roll",)

    def __init__(self, gains: Any, dt_s: float, params: Mapping[str, Any]) -> None:
        if gains.roll is None:
            raise ValueError("gains file has no roll section")
        self.loop = ap.RollAutopilot(gains.roll, dt_s)

    def set_trim(self, trims):
        self.loop.set_trim(trims[0])

    def _ref(self, sp):
        return self._hold if sp["roll"] is None else sp["roll"]

    def engage(self, s: Sample, sp, outputs):
        self._hold = s.phi_rad
        self.loop.engage(s.phi_rad, s.p_radps, self._ref(sp), outputs[0])

    def compute(self, s: Sample, sp):
        return (self.loop.update(s.phi_rad, s.p_radps, self._ref(sp)),)


class PitchLaw:
    """``pitch_hold``: δe from θ_r (setpoint ``pitch`` [rad])."""

    CHANNELS = ("elevator",)
    SETPOINTS = ("pitch",)

    def __init__(self, gains: Any, dt_s: float, params: Mapping[str, Any]) -> None:
        self.loop = ap.PitchHold(gains.pitch_hold, dt_s)

    def set_trim(self, trims):
        self.loop.set_trim(trims[0])

    def _ref(self, sp):
        return self._hold if sp["pitch"] is None else sp["pitch"]

    def engage(self, s: Sample, sp, outputs):
        m = measurement(s)
        self._hold = m.theta_rad
        self.loop.engage(m.theta_rad, self._ref(sp), outputs[0], m.theta_rate_radps)

    def compute(self, s: Sample, sp):
        m = measurement(s)
        return (self.loop.update(m.theta_rad, self._ref(sp), m.theta_rate_radps),)


class YawDamperLaw:
    """``yaw_damper``: δr from r and β (no setpoint)."""

    CHANNELS = ("rudder",)
    SETPOINTS = ()

    def __init__(self, gains: Any, dt_s: float, params: Mapping[str, Any]) -> None:
        if gains.yaw_damper is None:
            raise ValueError("gains file has no yaw_damper section")
        self.loop = ap.YawDamper(gains.yaw_damper, dt_s)

    def set_trim(self, trims):
        self.loop.set_trim(trims[0])

    def engage(self, s: Sample, sp, outputs):
        self.loop.engage(s.r_radps, outputs[0], s.beta_rad)

    def compute(self, s: Sample, sp):
        return (self.loop.update(s.r_radps, s.beta_rad),)


class AltitudeLaw:
    """``altitude_hold``: δe (and throttle with ``airspeed_hold``) from h_r [m], V_r [m/s]."""

    def __init__(self, gains: Any, dt_s: float, params: Mapping[str, Any]) -> None:
        self.speed_hold = bool(params.get("airspeed_hold", True))
        if self.speed_hold and gains.airspeed_hold is None:
            raise ValueError("gains file has no airspeed_hold section (set airspeed_hold: false)")
        self.CHANNELS = ("elevator", "throttle") if self.speed_hold else ("elevator",)
        self.SETPOINTS = ("altitude", "airspeed") if self.speed_hold else ("altitude",)
        self.altitude = ap.AltitudeHold(gains.altitude_hold, dt_s)
        self.pitch = ap.PitchHold(gains.pitch_hold, dt_s)
        self.speed = ap.AirspeedHold(gains.airspeed_hold, dt_s) if self.speed_hold else None

    def set_trim(self, trims):
        self.pitch.set_trim(trims[0])

    def _refs(self, sp):
        h, v = sp["altitude"], sp.get("airspeed")
        return (self._hold_h if h is None else h), (self._hold_v if v is None else v)

    def engage(self, s: Sample, sp, outputs):
        m = measurement(s)
        self._hold_h, self._hold_v = m.altitude_m, m.airspeed_mps
        h_ref, v_ref = self._refs(sp)
        self.altitude.engage(m.altitude_m, h_ref, m.hdot_mps, m.theta_rad)
        self.pitch.engage(m.theta_rad, m.theta_rad, outputs[0], m.theta_rate_radps)
        if self.speed is not None:
            self.speed.engage(m.airspeed_mps, v_ref, outputs[1])

    def compute(self, s: Sample, sp):
        m = measurement(s)
        h_ref, v_ref = self._refs(sp)
        theta_ref = self.altitude.update(m.altitude_m, h_ref, m.hdot_mps)
        de = self.pitch.update(m.theta_rad, theta_ref, m.theta_rate_radps)
        if self.speed is None:
            return (de,)
        return de, self.speed.update(m.airspeed_mps, v_ref)


class HeadingLaw:
    """``heading_hold``: δa from ψ_r (setpoint ``heading`` [rad]) through the roll loop."""

    CHANNELS = ("aileron",)
    SETPOINTS = ("heading",)

    def __init__(self, gains: Any, dt_s: float, params: Mapping[str, Any]) -> None:
        if gains.heading_hold is None or gains.roll is None:
            raise ValueError("gains file needs heading_hold and roll sections")
        self.heading = ap.HeadingHold(gains.heading_hold, dt_s)
        self.roll = ap.RollAutopilot(gains.roll, dt_s)

    def set_trim(self, trims):
        self.roll.set_trim(trims[0])

    def _ref(self, sp):
        return self._hold if sp["heading"] is None else sp["heading"]

    def engage(self, s: Sample, sp, outputs):
        self._hold = s.psi_rad
        self.heading.engage(s.psi_rad, self._ref(sp), s.phi_rad)
        self.roll.engage(s.phi_rad, s.p_radps, s.phi_rad, outputs[0])

    def compute(self, s: Sample, sp):
        phi_ref = self.heading.update(s.psi_rad, self._ref(sp))
        return (self.roll.update(s.phi_rad, s.p_radps, phi_ref),)


class QuadLaw:
    """``quad_controller``: rotor speeds [rad/s] from the NED position [m] and yaw [rad] setpoints;
    gains designed on the controller's own vehicle file (parameter ``vehicle``), as the node does:
    a dispersed plant is flown by the nominal design."""

    CHANNELS = tuple(f"rotor_{i}" for i in range(4))
    SETPOINTS = ("position", "yaw")

    def __init__(self, gains: Any, dt_s: float, params: Mapping[str, Any]) -> None:
        self.controller = gains  # built by :func:`quad_controller` (design done once per run)

    def set_trim(self, trims):
        """The allocation knows the hover speed; rotor limits are the plant's."""

    def engage(self, s: Sample, sp, outputs):
        self._hold_pos = s.x[0:3].copy()
        self._hold_yaw = s.psi_rad

    def compute(self, s: Sample, sp):
        pos, yaw = sp["position"], sp["yaw"]
        target = qc.QuadSetpoint(
            tuple(self._hold_pos if pos is None else pos), self._hold_yaw if yaw is None else yaw
        )
        x = np.zeros(17)
        x[:13] = s.x
        return tuple(self.controller.step(s.t_ns * 1e-9, x, target))


#: executable name -> law class (the controller nodes of ``setup.py``).
LAWS: dict[str, type] = {
    "roll_autopilot": RollLaw,
    "pitch_hold": PitchLaw,
    "yaw_damper": YawDamperLaw,
    "altitude_hold": AltitudeLaw,
    "heading_hold": HeadingLaw,
    "quad_controller": QuadLaw,
}


def quad_controller(params: Mapping[str, Any], gains_file: str | None) -> Any:
    """The quad_controller node's :class:`flight_control.quadrotor.QuadrotorController`: design on
    the vehicle file ``params['vehicle']`` (default x500) with the gains file (default
    ``quad_<vehicle name>``) and ``params['method']`` (default the file's)."""
    _plant, controller, _report = qc.controller_from_files(
        str(params.get("vehicle", "x500")), gains_file or None, params.get("method") or None
    )
    return controller


class OfflineController:
    """One controller process of a scenario, stepped as ``ControllerNode._step`` steps it.

    Parameters
    ----------
    name : str                  participant name (the scenario's controller name)
    law : one of :data:`LAWS`'s classes, constructed
    rate_hz : float             the node's ``rate_hz`` (default: the gains file's)
    engaged : bool              the node's ``engaged`` parameter
    """

    def __init__(self, name: str, law: Any, rate_hz: float, engaged: bool = True) -> None:
        CONTROLLER["rate_hz"].check(rate_hz)
        self.name = name
        self.law = law
        self.channels = tuple(law.CHANNELS)
        self.setpoint_names = tuple(law.SETPOINTS)
        self.period_ns = int(round(NS_PER_S / rate_hz))
        self.engaged = engaged
        self._last_ns: int | None = None
        self._trim: tuple[float, ...] | None = None
        self._engaged_loops = False
        self.last_answer: tuple[float, ...] | None = None

    def due(self, t_ns: int) -> bool:
        """True when the node steps on the sample stamped ``t_ns`` (first sample of a period)."""
        last = self._last_ns
        return last is None or t_ns // self.period_ns > last // self.period_ns

    def step(self, s: Sample, setpoints: Mapping[str, Any]) -> tuple[float, ...]:
        """The answer to sample ``s`` (call only when :meth:`due`); ``setpoints``: name -> value
        or None (not yet received)."""
        sp = {k: setpoints.get(k) for k in self.setpoint_names}
        if self._trim is None:
            self._trim = tuple(s.actuators.get(ch, 0.0) for ch in self.channels)
            self.law.set_trim(self._trim)
        if self.engaged:
            if not self._engaged_loops:
                outputs = tuple(
                    s.actuators.get(ch, t) for ch, t in zip(self.channels, self._trim, strict=True)
                )
                self.law.engage(s, sp, outputs)
                self._engaged_loops = True
            values = tuple(float(v) for v in self.law.compute(s, sp))
            if not all(math.isfinite(v) for v in values):
                values = self.last_answer if self.last_answer is not None else self._trim
        else:
            values = self._trim
        self._last_ns = s.t_ns
        self.last_answer = values
        return values
