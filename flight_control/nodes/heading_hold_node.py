"""``heading_hold``: heading hold φ_r = k_ψ wrap(ψ_r − ψ) on the roll autopilot (seed 001 loops).

Subscribes ``setpoint/heading`` (std_msgs/Float64, ψ_r [rad] from north, positive east); the error
is wrapped to (−π, π] so the aircraft turns the short way.  Publishes ``aileron`` [rad] on
``actuator_cmd``.  Gains: ``heading_hold.*`` and ``roll.*``.
"""

from flight_control import autopilot as ap
from flight_control.nodes import controller_base as cb


class HeadingHoldNode(cb.ControllerNode):
    CHANNELS = ("aileron",)
    SETPOINTS = (cb.SetpointDef("heading", "setpoint/heading", "rad"),)

    def __init__(self, **kwargs):
        super().__init__("heading_hold", **kwargs)

    def build_loops(self, dt_s):
        if self.gains.heading_hold is None or self.gains.roll is None:
            raise ValueError(
                f"gains file {self.gains_file!r} needs heading_hold and roll sections"
            )
        self.heading = ap.HeadingHold(self.gains.heading_hold, dt_s)
        self.roll = ap.RollAutopilot(self.gains.roll, dt_s)

    def gain_sections(self):
        return {
            "heading_hold": (
                self.heading,
                self.gains.heading_hold,
                ap.GAIN_GROUPS["heading_hold"],
            ),
            "roll": (self.roll, self.gains.roll, ap.GAIN_GROUPS["roll"]),
        }

    def set_trim(self, trims):
        self.roll.set_trim(trims[0])

    def _ref(self, setpoints):
        sp = setpoints["heading"]
        return self._hold if sp is None else sp

    def engage_loops(self, sample, setpoints, outputs):
        self._hold = sample.psi_rad
        # bumpless from the present bank toward the held heading setpoint (not from "no error":
        # that would step φ_r at the next sample)
        self.heading.engage(sample.psi_rad, self._ref(setpoints), sample.phi_rad)
        self.roll.engage(sample.phi_rad, sample.p_radps, sample.phi_rad, outputs[0])

    def compute(self, sample, setpoints):
        phi_ref = self.heading.update(sample.psi_rad, self._ref(setpoints))
        return (self.roll.update(sample.phi_rad, sample.p_radps, phi_ref),)


def main(args=None):
    return cb.main_for(HeadingHoldNode, args, "heading_hold")


if __name__ == "__main__":
    import sys

    sys.exit(main())
