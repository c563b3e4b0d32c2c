"""The launcher's record of the run: one row per frame stamp, read from the simulator's
``aero/state`` (one message per frame that carries everything the criteria and the plots need).

``aero/state`` is a sensor_msgs/JointState (docs/topics.md): the 13-entry rigid-body state in
NED/FRD (``x_n_m`` … ``r_radps``), the air data (``airspeed_mps`` … ``chi_rad``), the 3-2-1 Euler
angles (``phi_rad theta_rad psi_rad``) and one ``applied_<channel>`` per plant input (the command
the plant applied, after limits).  The message is taken serialized and read straight from its CDR
bytes (:class:`flight_ros.cdr_joint_state.CachedNamesReader`): rclpy's conversion of a JointState
with 30+ names, and the two topics (``aero/air_data`` and ``odom``) this module used to join, cost
the launcher ~1.5 ms of CPU per frame, more than the simulator (b747_bank_turn: 6.8 s of CPU for
4,101 frames against the simulator's 5.3 s), and the launcher answers every lockstep frame.

No numba or physics import here: the launcher's own start-up competes with its children's for the
two cores.
"""

import numpy as np

from flight_ros.cdr_joint_state import CachedNamesReader
from flight_sim import scenario as sc

#: Message entry read for each recorded signal (:data:`flight_sim.scenario.SIGNAL_NAMES`): the same
#: name, except the NED position, which ``aero/state`` carries as the state's first entries.
SOURCE_OF_SIGNAL = {"north_m": "x_n_m", "east_m": "y_e_m", "down_m": "z_d_m"}
#: Entries of the rigid-body state at the head of ``aero/state`` (flight_sim.rigid_body layout).
STATE_SIZE = 13
#: Prefix of the applied-command entries of ``aero/state``.
APPLIED_PREFIX = "applied_"


class StateLayout:
    """Indices into the ``position`` values of one ``aero/state`` name list."""

    def __init__(self, names):
        index = {n: i for i, n in enumerate(names)}
        missing = [s for s in sc.SIGNAL_NAMES if SOURCE_OF_SIGNAL.get(s, s) not in index]
        if missing or len(names) < STATE_SIZE:
            raise ValueError(f"aero/state lacks {', '.join(missing) or 'the 13 states'}")
        self.signals = np.array([index[SOURCE_OF_SIGNAL.get(s, s)] for s in sc.SIGNAL_NAMES])
        self.inputs = np.array(
            [i for i, n in enumerate(names) if n.startswith(APPLIED_PREFIX)], dtype=int
        )
        self.input_names = tuple(names[i][len(APPLIED_PREFIX) :] for i in self.inputs)


class SampleRecorder:
    """Rows ``t_ns -> (signals (len SIGNAL_NAMES), x (13), applied inputs)`` from ``aero/state``.

    ``on_complete(t_ns, signals)`` is called for every sample (again when the simulator re-offers a
    frame: the lockstep answer is then sent again).  Messages that cannot be read are counted in
    ``unreadable``, never raised.
    """

    def __init__(self, on_complete):
        self.on_complete = on_complete
        self.rows = {}
        self.unreadable = 0
        self._reader = CachedNamesReader()
        self._names = None
        self._layout = None

    def on_state(self, data):
        """Serialized ``aero/state`` (bytes)."""
        fields = self._reader.parse(data)
        if fields is None:
            self.unreadable += 1
            return
        t_ns, _frame_id, names, positions = fields
        if names is not self._names:
            try:
                layout = StateLayout(names)
            except ValueError:
                self.unreadable += 1
                return
            if self._layout is not None and layout.input_names != self._layout.input_names:
                self.unreadable += 1  # another plant on the topic: not this run's simulator
                return
            self._names, self._layout = names, layout
        if len(positions) != len(names):
            self.unreadable += 1
            return
        values = np.asarray(positions)
        signals = values[self._layout.signals]
        if t_ns not in self.rows:
            self.rows[t_ns] = (signals, values[:STATE_SIZE], values[self._layout.inputs])
        self.on_complete(t_ns, signals)

    @property
    def input_names(self):
        """Names of the plant inputs (``applied_<name>`` entries), () before the first sample."""
        return self._layout.input_names if self._layout is not None else ()

    def complete_stamps(self):
        """Stamps [ns] of the recorded rows, in order."""
        return sorted(self.rows)

    def recording(self, end_ns):
        """The rows up to ``end_ns`` as a :class:`flight_sim.scenario.Recording`."""
        ts = [t for t in self.complete_stamps() if t <= end_ns]
        n_in = len(self.input_names)
        if not ts:
            return sc.Recording(
                np.zeros(0),
                np.zeros((0, len(sc.SIGNAL_NAMES))),
                np.zeros((0, STATE_SIZE)),
                np.zeros((0, n_in)),
                self.input_names,
            )
        return sc.Recording(
            np.array(ts) * 1e-9,
            np.array([self.rows[t][0] for t in ts]),
            np.array([self.rows[t][1] for t in ts]),
            np.array([self.rows[t][2] for t in ts]).reshape(len(ts), n_in),
            self.input_names,
        )
