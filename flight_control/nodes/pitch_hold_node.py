"""``pitch_hold``: pitch-attitude hold δe = K(1 + k_i/s + k_d s)(θ_r − θ) (seed 001), one process.

Subscribes ``setpoint/pitch`` (std_msgs/Float64, θ_r [rad], 3-2-1 Euler pitch of FRD w.r.t. NED);
publishes ``elevator`` [rad] (positive trailing edge down) on ``actuator_cmd``.  Gains: parameters
``pitch_hold.*`` (:class:`flight_control.autopilot.PitchHoldGains`).  Protocol:
:mod:`flight_control.nodes.controller_base`.
"""

from flight_control import autopilot as ap
from flight_control.nodes.controller_base import ControllerNode, SetpointDef, main_for
from flight_control.nodes.controller_sample import measurement


class PitchHoldNode(ControllerNode):
    CHANNELS = ("elevator",)
    SETPOINTS = (SetpointDef("pitch", "setpoint/pitch", "rad"),)

    def __init__(self, **kwargs):
        super().__init__("pitch_hold", **kwargs)

    def build_loops(self, dt_s):
        self.loop = ap.PitchHold(self.gains.pitch_hold, dt_s)

    def gain_sections(self):
        return {"pitch_hold": (self.loop, self.gains.pitch_hold, ap.GAIN_GROUPS["pitch_hold"])}

    def set_trim(self, trims):
        self.loop.set_trim(trims[0])

    def _ref(self, sample, setpoints):
        sp = setpoints["pitch"]
        return self._hold if sp is None else sp

    def engage_loops(self, sample, setpoints, outputs):
        m = measurement(sample)
        self._hold = m.theta_rad
        self.loop.engage(m.theta_rad, self._ref(sample, setpoints), outputs[0], m.theta_rate_radps)

    def compute(self, sample, setpoints):
        m = measurement(sample)
        return (self.loop.update(m.theta_rad, self._ref(sample, setpoints), m.theta_rate_radps),)


def main(args=None):
    return main_for(PitchHoldNode, args, "pitch_hold")


if __name__ == "__main__":
    import sys

    sys.exit(main())
