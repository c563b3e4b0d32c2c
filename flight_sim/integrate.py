"""Fixed-step integration (deterministic steps for the simulator and lockstep runs).

The right-hand side has the signature ``f(t, x, u, out) -> out``: it writes ẋ into ``out``
(shape of x) and returns it.  :class:`RK4` keeps its stage buffers, so a step allocates no arrays
of its own (the right-hand side may still allocate inside).

:class:`RK4` runs the project's one RK4 step, :func:`flight_sim.kernels.rk4_step` in its
interpreted form (its stage updates compiled when numba is available); the plants' compiled whole
steps run the same function compiled over their kernel right-hand sides.  :func:`make_kernel_step`
builds such a step for a kernel ``rhs(t, x, u, params, out)`` given at run time.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from flight_sim import kernels

# make_kernel_step, rk4_work: part of this module's API (the kernel-step factory and its scratch).
from flight_sim.kernels import make_rk4_step as make_kernel_step
from flight_sim.kernels import rk4_work

__all__ = ["RK4", "make_kernel_step", "rk4_work"]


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

    def __init__(
        self,
        rhs: Callable[..., npt.NDArray[np.float64]],
        n_states: int,
        post_step: Callable[[npt.NDArray[np.float64]], object] | None = None,
    ) -> None:
        if not callable(rhs):
            raise TypeError(f"rhs must be callable rhs(t, x, u, out), got {rhs!r}")
        if int(n_states) < 1:
            raise ValueError(f"n_states must be >= 1, got {n_states!r}")
        if post_step is not None and not callable(post_step):
            raise TypeError(f"post_step must be callable post_step(x) or None, got {post_step!r}")
        self.rhs = rhs
        self.n = int(n_states)
        self.post_step = post_step
        #: Stage buffers (k1, k2, k3, k4, stage state): the same arrays at every step.
        self._work = tuple(np.empty(self.n) for _ in range(5))
        #: The RK4 step (the shared step in its interpreted form: stage updates compiled).
        self._step = kernels.rk4_step_interpreted

    def step(
        self, t: float, x: npt.NDArray[np.float64], u: npt.NDArray[np.float64], dt: float
    ) -> npt.NDArray[np.float64]:
        """Advance ``x`` (float64 ndarray (n_states,)) in place from t to t + dt [s]; returns
        ``x``.

        ``u`` is held constant over the step (zero-order hold).  ``dt`` must be > 0.
        """
        if not dt > 0.0:
            raise ValueError(f"dt must be > 0 s, got {dt!r}")
        self._step(self.rhs, t, x, u, None, dt, self._work)
        if self.post_step is not None:
            self.post_step(x)
        return x
