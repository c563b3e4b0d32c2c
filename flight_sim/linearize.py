"""Numerical linearization: central-difference Jacobians of any ``f(x, u) -> ẋ``.

Vehicle-specific extraction (fixed-wing longitudinal / lateral forms, quadrotor hover subsystems)
builds on :func:`jacobians`.
"""
import numpy as np


def _steps(v, rel_step, abs_step):
    return np.maximum(abs_step, rel_step * np.abs(v))


def jacobians(f, x0, u0, rel_step=1e-6, abs_step=1e-6):
    """Central-difference Jacobians ``A = ∂f/∂x``, ``B = ∂f/∂u`` at (x0, u0).

    Parameters
    ----------
    f : callable ``f(x, u) -> ndarray (n,)``
    x0 : array (n,), u0 : array (m,)
    rel_step, abs_step : float or array
        Per-variable step ``h_i = max(abs_step_i, rel_step_i |v_i|)``.

    Returns
    -------
    A : ndarray (n, n), B : ndarray (n, m)
    """
    x0 = np.asarray(x0, dtype=float)
    u0 = np.asarray(u0, dtype=float)
    n, m = x0.size, u0.size
    hx = _steps(x0, rel_step, abs_step) * np.ones(n)
    hu = _steps(u0, rel_step, abs_step) * np.ones(m)
    a = np.empty((n, n))
    b = np.empty((n, m))
    for i in range(n):
        xp, xm = x0.copy(), x0.copy()
        xp[i] += hx[i]
        xm[i] -= hx[i]
        a[:, i] = (np.asarray(f(xp, u0)) - np.asarray(f(xm, u0))) / (2.0 * hx[i])
    for j in range(m):
        up, um = u0.copy(), u0.copy()
        up[j] += hu[j]
        um[j] -= hu[j]
        b[:, j] = (np.asarray(f(x0, up)) - np.asarray(f(x0, um))) / (2.0 * hu[j])
    return a, b


def jacobians_checked(f, x0, u0, rel_step=1e-6, abs_step=1e-6, factor=4.0):
    """:func:`jacobians` at two step sizes (h and h·factor); returns ``(A, B, max_abs_difference)``.

    The difference estimates the truncation/round-off error of the result.
    """
    a1, b1 = jacobians(f, x0, u0, rel_step, abs_step)
    a2, b2 = jacobians(f, x0, u0, rel_step * factor, abs_step * factor)
    diff = max(np.max(np.abs(a1 - a2), initial=0.0), np.max(np.abs(b1 - b2), initial=0.0))
    return a1, b1, diff
