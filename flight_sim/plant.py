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

Integration: ``flight_sim.integrate.RK4(plant.rhs, len(plant.STATE_NAMES), plant.post_step)``.  A plant
may also offer a compiled whole-step kernel (see :mod:`flight_sim._kernels`); :class:`ConstantForcePlant`
does, as :meth:`ConstantForcePlant.step`.

:class:`ConstantForcePlant` is the simplest plant: a rigid body under a constant body-axes force and
moment.  It is used by the benchmark and by tests of the rigid-body core.
"""
import numpy as np

from flight_sim import _kernels, rigid_body
from flight_sim.constants import G0


class ConstantForcePlant:
    """Rigid body with a constant FRD force [N] and moment [N m] plus gravity; no inputs.

    Parameters
    ----------
    mass_props : rigid_body.MassProperties
    force_frd : array (3,)
        Non-gravity force at the CG [N], FRD, constant.
    moment_frd : array (3,)
        Moment about the CG [N m], FRD, constant.
    g : float
        Gravity [m/s²] along +z_ned (>= 0).
    """

    STATE_NAMES = rigid_body.STATE_NAMES
    STATE_UNITS = rigid_body.STATE_UNITS
    INPUT_NAMES = ()
    INPUT_UNITS = ()

    def __init__(self, mass_props, force_frd=(0.0, 0.0, 0.0), moment_frd=(0.0, 0.0, 0.0), g=G0):
        force = np.array(force_frd, dtype=float)
        moment = np.array(moment_frd, dtype=float)
        if force.shape != (3,) or not np.all(np.isfinite(force)):
            raise ValueError(f"force_frd must be 3 finite numbers [N], got {force_frd!r}")
        if moment.shape != (3,) or not np.all(np.isfinite(moment)):
            raise ValueError(f"moment_frd must be 3 finite numbers [N m], got {moment_frd!r}")
        if not (np.isfinite(g) and g >= 0.0):
            raise ValueError(f"g must be a finite number >= 0 [m/s^2], got {g!r}")
        self.mass_props = mass_props
        self.force_frd = force
        self.moment_frd = moment
        self.g = float(g)
        #: Parameter tuple of the kernels ``_kernels.constant_force_rhs`` / ``rk4_constant_force_step``.
        self.kernel_params = (force, moment, float(mass_props.mass_kg), mass_props.inertia_frd_kgm2,
                              mass_props.inertia_inv, self.g)
        self._work = _kernels.rk4_work(rigid_body.N_STATES)
        self._no_input = np.zeros(0)

    def rhs(self, t, x, u, out):
        """ẋ of the 13-entry state into ``out`` (``t`` [s] and ``u`` unused)."""
        return _kernels.constant_force_rhs(t, x, self._no_input, self.kernel_params, out)

    def post_step(self, x):
        """Renormalize the attitude quaternion in place."""
        rigid_body.normalize_quaternion(x)

    def step(self, t, x, dt):
        """One RK4 step of ``x`` (float64, (13,)) in place from t to t + dt [s], compiled; returns x.

        Same algorithm and results as ``integrate.RK4(self.rhs, 13, self.post_step).step`` (to
        round-off), without per-stage Python overhead.
        """
        return _kernels.rk4_constant_force_step(t, x, self._no_input, self.kernel_params, dt, self._work)

    def run(self, t0, x, dt, n_steps):
        """``n_steps`` RK4 steps of ``x`` in place from t0 [s] (compiled loop); returns x."""
        return _kernels.rk4_constant_force_run(t0, x, self._no_input, self.kernel_params, dt,
                                               int(n_steps), self._work)
