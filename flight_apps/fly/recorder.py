"""The launcher's record of the run: one row per frame stamp joining ``aero/air_data`` and
``odom``.

The Euler angles and body rates of a row are computed from ``odom``'s quaternion and twist (the
same numbers ``aero/euler_ned`` / ``aero/rates_frd`` carry), so two state topics make a complete
sample.
"""

import numpy as np

from flight_ros import ros_convert as rc
from flight_sim import frames
from flight_sim import scenario as sc

#: Parts of a complete lockstep sample (bit per state topic).
AIR, ODOM = 1, 2
COMPLETE = AIR | ODOM


class SampleRecorder:
    """Rows ``t_ns -> [mask, signals (len SIGNAL_NAMES), x (13)]`` filled from the state messages.

    ``on_complete(t_ns, signals)`` is called after every message that leaves the row of its frame
    complete (again when the simulator re-offers a frame: the lockstep answer is then sent again).
    """

    def __init__(self, on_complete):
        self.on_complete = on_complete
        self.rows = {}
        self.done_ns = set()

    def _row(self, t_ns):
        row = self.rows.get(t_ns)
        if row is None:
            if t_ns in self.done_ns:
                return None
            row = [0, np.full(len(sc.SIGNAL_NAMES), np.nan), np.full(13, np.nan)]
            self.rows[t_ns] = row
        return row

    def on_air(self, msg):
        """``aero/air_data`` (JointState: names :data:`flight_ros.ros_convert.AIR_DATA_NAMES`)."""
        t_ns = rc.stamp_to_ns(msg.header.stamp)
        row = self._row(t_ns)
        if row is None:
            return
        idx = sc.SIGNAL_INDEX
        for name, value in zip(msg.name, msg.position, strict=False):
            if name in idx:
                row[1][idx[name]] = value
        row[0] |= AIR
        self._maybe_complete(t_ns, row)

    def on_odom(self, msg):
        """``odom`` (ENU/FLU): the NED/FRD state, its Euler angles, body rates and position."""
        t_ns = rc.stamp_to_ns(msg.header.stamp)
        row = self._row(t_ns)
        if row is None:
            return
        x = rc.odometry_to_state(msg, row[2])
        i = sc.SIGNAL_INDEX
        sig = row[1]
        sig[i["phi_rad"] : i["phi_rad"] + 3] = frames.euler_from_quat(x[3:7])
        sig[i["p_radps"] : i["p_radps"] + 3] = x[10:13]
        sig[i["north_m"]], sig[i["east_m"]], sig[i["down_m"]] = x[0], x[1], x[2]
        row[0] |= ODOM
        self._maybe_complete(t_ns, row)

    def _maybe_complete(self, t_ns, row):
        if row[0] == COMPLETE:
            self.on_complete(t_ns, row[1])

    def complete_stamps(self):
        """Stamps [ns] of the complete rows, in order."""
        return sorted(t for t, row in self.rows.items() if row[0] == COMPLETE)

    def recording(self, end_ns):
        """The complete rows up to ``end_ns`` as a :class:`flight_sim.scenario.Recording`."""
        ts = [t for t in self.complete_stamps() if t <= end_ns]
        if not ts:
            return sc.Recording(
                np.zeros(0), np.zeros((0, len(sc.SIGNAL_NAMES))), np.zeros((0, 13))
            )
        return sc.Recording(
            np.array(ts) * 1e-9,
            np.array([self.rows[t][1] for t in ts]),
            np.array([self.rows[t][2] for t in ts]),
        )
