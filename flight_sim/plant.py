"""The plant interface every vehicle model implements, consumed by the integrator, trim,
linearization, the simulator node and the benchmarks.

A plant is an object with:

* ``STATE_NAMES``, ``STATE_UNITS``: tuples naming the flat state vector.  The first 13 entries are
  always the rigid-body state of :mod:`flight_sim.rigid_body`; a vehicle may append its own states
  (e.g. rotor speeds).
* ``INPUT_NAMES``, ``INPUT_UNITS``: tuples naming the input vector ``u`` (e.g. ``elevator`` [rad],
  ``throttle`` [-] or ``rotor_0`` [rad/s]).
* ``rhs(t, x, u, out) -> out``: writes ẋ into ``out``; pure in (t, x, u) given the plant's parameters.
* ``post_step(x)``: in-place fix-up after an integration step (quaternion renormalization).
* ``initial_state()`` or trim functions in :mod:`flight_sim.trim` produce starting states.

:class:`ConstantForcePlant` is the simplest plant: a rigid body under a constant body-axes force and
moment.  It is used by the benchmark and by tests of the rigid-body core.
"""
import numpy as np

from flight_sim import rigid_body
from flight_sim.constants import G0


class ConstantForcePlant:
    """Rigid body with a constant FRD force [N] and moment [N m] plus gravity; no inputs."""

    STATE_NAMES = rigid_body.STATE_NAMES
    STATE_UNITS = rigid_body.STATE_UNITS
    INPUT_NAMES = ()
    INPUT_UNITS = ()

    def __init__(self, mass_props, force_frd=(0.0, 0.0, 0.0), moment_frd=(0.0, 0.0, 0.0), g=G0):
        self.mass_props = mass_props
        self.force_frd = np.asarray(force_frd, dtype=float)
        self.moment_frd = np.asarray(moment_frd, dtype=float)
        self.g = float(g)

    def rhs(self, t, x, u, out):
        return rigid_body.derivatives(x, self.force_frd, self.moment_frd, self.mass_props, self.g, out)

    def post_step(self, x):
        rigid_body.normalize_quaternion(x)
