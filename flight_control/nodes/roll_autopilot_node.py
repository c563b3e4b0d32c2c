"""``roll_autopilot``: bank-angle hold, outer p_r = k_φ(φ_r − φ) on inner δa = k_p(p_r − p) (seed
001).

Subscribes ``setpoint/roll`` (std_msgs/Float64, φ_r [rad], positive right wing down); publishes
``aileron`` [rad] (positive right aileron down) on ``actuator_cmd``.  Gains: parameters ``roll.*``
(:class:`flight_control.autopilot.RollGains`).  Protocol:
:mod:`flight_control.nodes.controller_base`.
"""

from flight_control import autopilot as ap
from flight_control.nodes.controller_base import ControllerNode, SetpointDef, main_for


class RollAutopilotNode(ControllerNode):
    CHANNELS = ("aileron",)
    SETPOINTS = (SetpointDef("roll", "setpoint/roll", "rad"),)

    def __init__(self, **kwargs):
        super().__init__("roll_autopilot", **kwargs)

    def build_loops(self, dt_s):
        if self.gains.roll is None:
            raise ValueError(f"gains file {self.gains_file!r} has no roll section")
        self.loop = ap.RollAutopilot(self.gains.roll, dt_s)

    def gain_sections(self):
        return {"roll": (self.loop, self.gains.roll, ap.GAIN_GROUPS["roll"])}

    def set_trim(self, trims):
        self.loop.set_trim(trims[0])

    def _ref(self, setpoints):
        sp = setpoints["roll"]
        return self._hold if sp is None else sp

    def engage_loops(self, sample, setpoints, outputs):
        self._hold = sample.phi_rad
        self.loop.engage(sample.phi_rad, sample.p_radps, self._ref(setpoints), outputs[0])

    def compute(self, sample, setpoints):
        return (self.loop.update(sample.phi_rad, sample.p_radps, self._ref(setpoints)),)


def main(args=None):
    return main_for(RollAutopilotNode, args, "roll_autopilot")


if __name__ == "__main__":
    import sys

    sys.exit(main())
