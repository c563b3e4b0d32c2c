"""``yaw_damper``: washout yaw damper δr = δr_trim − k_r W(s) r − k_β β, W = s/(s + ω0) (seed 001).

No setpoint; reads r from ``odom`` and β from ``aero/air_data``; publishes ``rudder`` [rad]
(positive trailing edge left) on ``actuator_cmd``.  Gains: parameters ``yaw_damper.*``
(:class:`flight_control.autopilot.YawDamperGains`).  Protocol:
:mod:`flight_control.nodes.controller_base`.
"""

from flight_control import autopilot as ap
from flight_control.nodes.controller_base import ControllerNode, main_for


class YawDamperNode(ControllerNode):
    CHANNELS = ("rudder",)
    SETPOINTS = ()

    def __init__(self, **kwargs):
        super().__init__("yaw_damper", **kwargs)

    def build_loops(self, dt_s):
        if self.gains.yaw_damper is None:
            raise ValueError(f"gains file {self.gains_file!r} has no yaw_damper section")
        self.loop = ap.YawDamper(self.gains.yaw_damper, dt_s)

    def gain_sections(self):
        return {"yaw_damper": (self.loop, self.gains.yaw_damper, ap.GAIN_GROUPS["yaw_damper"])}

    def set_trim(self, trims):
        self.loop.set_trim(trims[0])

    def engage_loops(self, sample, setpoints, outputs):
        self.loop.engage(sample.r_radps, outputs[0], sample.beta_rad)

    def compute(self, sample, setpoints):
        return (self.loop.update(sample.r_radps, sample.beta_rad),)


def main(args=None):
    return main_for(YawDamperNode, args, "yaw_damper")


if __name__ == "__main__":
    import sys

    sys.exit(main())
