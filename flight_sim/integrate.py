"""Fixed-step integration (deterministic steps for the simulator and lockstep runs).

The right-hand side has the signature ``f(t, x, u, out) -> out``: it writes ẋ into ``out``
(shape of x) and returns it.  :class:`RK4` keeps its stage buffers, so a step allocates no arrays
of its own (the right-hand side may still allocate inside).

For plants whose right-hand side is itself a compiled kernel ``rhs(t, x, u, params, out)``,
:func:`make_kernel_step` (from :mod:`flight_sim._kernels`) builds a compiled RK4 step with the same
algorithm, used by :meth:`flight_sim.plant.ConstantForcePlant.step`.
"""
import numpy as np

from flight_sim import _kernels
from flight_sim._kernels import make_rk4_step as make_kernel_step, rk4_work  # noqa: F401  (re-export)


class RK4:
    """Classical 4th-order Runge-Kutta with zero-order hold on the input ``u`` over the step.

    Parameters
    ----------
    rhs : callable
        ``rhs(t, x, u, out)``; writes ẋ into ``out``.
    n_states : int
    post_step : callable, optional
        ``post_step(x)`` applied in place after each step (e.g. quaternion renormalization).
    """

    def __init__(self, rhs, n_states, post_step=None):
        if not callable(rhs):
            raise TypeError(f"rhs must be callable rhs(t, x, u, out), got {rhs!r}")
        if int(n_states) < 1:
            raise ValueError(f"n_states must be >= 1, got {n_states!r}")
        if post_step is not None and not callable(post_step):
            raise TypeError(f"post_step must be callable post_step(x) or None, got {post_step!r}")
        self.rhs = rhs
        self.n = int(n_states)
        self.post_step = post_step
        self._k1 = np.empty(self.n)
        self._k2 = np.empty(self.n)
        self._k3 = np.empty(self.n)
        self._k4 = np.empty(self.n)
        self._xs = np.empty(self.n)
        #: Use the compiled stage helpers (when numba is available and x is float64, as the buffers are).
        self._compiled = _kernels.HAVE_NUMBA

    def step(self, t, x, u, dt):
        """Advance ``x`` (float64 ndarray (n_states,)) in place from t to t + dt [s]; returns ``x``.

        ``u`` is held constant over the step (zero-order hold).  ``dt`` must be > 0.
        """
        if not dt > 0.0:
            raise ValueError(f"dt must be > 0 s, got {dt!r}")
        k1, k2, k3, k4, xs = self._k1, self._k2, self._k3, self._k4, self._xs
        h2 = 0.5 * dt
        rhs = self.rhs
        if self._compiled:
            # Compiled element-wise helpers (one call instead of two ufunc calls per stage; same rounding).
            stage, combine = _kernels.rk4_stage, _kernels.rk4_combine
            rhs(t, x, u, k1)
            stage(xs, x, h2, k1)
            rhs(t + h2, xs, u, k2)
            stage(xs, x, h2, k2)
            rhs(t + h2, xs, u, k3)
            stage(xs, x, dt, k3)
            rhs(t + dt, xs, u, k4)
            combine(x, dt, k1, k2, k3, k4)
        else:
            rhs(t, x, u, k1)
            np.multiply(k1, h2, out=xs)
            xs += x
            rhs(t + h2, xs, u, k2)
            np.multiply(k2, h2, out=xs)
            xs += x
            rhs(t + h2, xs, u, k3)
            np.multiply(k3, dt, out=xs)
            xs += x
            rhs(t + dt, xs, u, k4)
            # x += dt/6 (k1 + 2 (k2 + k3) + k4)
            k2 += k3
            k2 *= 2.0
            k2 += k1
            k2 += k4
            k2 *= dt / 6.0
            x += k2
        if self.post_step is not None:
            self.post_step(x)
        return x
