"""``altitude_hold``: altitude hold θ_r = f(h_r − h, ḣ) on an inner pitch hold, with the
auto-throttle.

The 747 gains file notes that elevator-only altitude hold is unstable at this condition
(docs/autopilot.md), so the node also drives ``throttle`` from the airspeed error unless the
parameter ``airspeed_hold`` is false.  Subscribes ``setpoint/altitude`` (std_msgs/Float64, h_r [m]
above the flat-Earth origin, = −z_ned) and ``setpoint/airspeed`` (std_msgs/Float64, V_r [m/s]); a
setpoint not received yet holds the value at engagement.  Publishes ``elevator`` [rad] and
``throttle`` [0..1] on ``actuator_cmd``.  Gains: ``altitude_hold.*``, ``pitch_hold.*``,
``airspeed_hold.*``.
"""

from flight_control import autopilot as ap
from flight_control.nodes import controller_base as cb
from flight_control.nodes.controller_sample import measurement
from flight_ros import parameters


class AltitudeHoldNode(cb.ControllerNode):
    CHANNELS = ("elevator", "throttle")
    SETPOINTS = (
        cb.SetpointDef("altitude", "setpoint/altitude", "m"),
        cb.SetpointDef("airspeed", "setpoint/airspeed", "m/s"),
    )

    def __init__(self, **kwargs):
        super().__init__("altitude_hold", **kwargs)

    def build_loops(self, dt_s):
        self.speed_hold = self.declare_parameter(
            "airspeed_hold",
            True,
            parameters.typed_descriptor(
                "also drive throttle from the airspeed error", "bool", True
            ),
        ).value
        if self.speed_hold and self.gains.airspeed_hold is None:
            raise ValueError(
                f"gains file {self.gains_file!r} has no airspeed_hold section (set "
                "airspeed_hold:=false)"
            )
        self.CHANNELS = ("elevator", "throttle") if self.speed_hold else ("elevator",)
        self.SETPOINTS = type(self).SETPOINTS if self.speed_hold else type(self).SETPOINTS[:1]
        self.altitude = ap.AltitudeHold(self.gains.altitude_hold, dt_s)
        self.pitch = ap.PitchHold(self.gains.pitch_hold, dt_s)
        self.speed = ap.AirspeedHold(self.gains.airspeed_hold, dt_s) if self.speed_hold else None

    def gain_sections(self):
        out = {
            "altitude_hold": (
                self.altitude,
                self.gains.altitude_hold,
                ap.GAIN_GROUPS["altitude_hold"],
            ),
            "pitch_hold": (self.pitch, self.gains.pitch_hold, ap.GAIN_GROUPS["pitch_hold"]),
        }
        if self.speed is not None:
            out["airspeed_hold"] = (
                self.speed,
                self.gains.airspeed_hold,
                ap.GAIN_GROUPS["airspeed_hold"],
            )
        return out

    def set_trim(self, trims):
        self.pitch.set_trim(trims[0])

    def _refs(self, setpoints):
        h = setpoints["altitude"]
        v = setpoints.get("airspeed")
        return (self._hold_h if h is None else h), (self._hold_v if v is None else v)

    def engage_loops(self, sample, setpoints, outputs):
        m = measurement(sample)
        self._hold_h, self._hold_v = m.altitude_m, m.airspeed_mps
        h_ref, v_ref = self._refs(setpoints)
        # Bumpless: θ_r starts at the present θ, δe and throttle at their present positions.
        self.altitude.engage(m.altitude_m, h_ref, m.hdot_mps, m.theta_rad)
        self.pitch.engage(m.theta_rad, m.theta_rad, outputs[0], m.theta_rate_radps)
        if self.speed is not None:
            self.speed.engage(m.airspeed_mps, v_ref, outputs[1])

    def compute(self, sample, setpoints):
        m = measurement(sample)
        h_ref, v_ref = self._refs(setpoints)
        theta_ref = self.altitude.update(m.altitude_m, h_ref, m.hdot_mps)
        de = self.pitch.update(m.theta_rad, theta_ref, m.theta_rate_radps)
        if self.speed is None:
            return (de,)
        return de, self.speed.update(m.airspeed_mps, v_ref)


def main(args=None):
    return cb.main_for(AltitudeHoldNode, args, "altitude_hold")


if __name__ == "__main__":
    import sys

    sys.exit(main())
