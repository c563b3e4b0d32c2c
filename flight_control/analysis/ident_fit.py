"""Estimators behind ``flight-analyze bag identify`` (pure numpy/scipy; no bag, no ROS).

Equation-error model, one row per sample interval k and one column per identified state::

    y_k = θᵀ φ_k + ε_k,     y_k = ẋ_S (finite difference),  φ_k = [x_S, u_I, 1]

* :func:`least_squares` — ordinary least squares.  Consistent when ε is uncorrelated with φ: open
  loop and an equation error that is white or small.  In closed loop the commands follow the
  state, u ≈ −K x + (exogenous part), so the u and x columns are nearly collinear and any equation
  error (noise, turbulence, nonlinear terms) leaks into A and B, amplified by that collinearity.
* :func:`instrumental_variables` — generalized (two-stage) IV, θ = (Φ̂ᵀΦ)⁻¹ Φ̂ᵀ Y with
  Φ̂ = P_Z Φ the projection of the regressors on the instruments Z (Söderström & Stoica, *System
  Identification*, 1989, ch. 8; Ljung, *System Identification*, 2nd ed. 1999, §7.6).  Consistent
  whenever Z is uncorrelated with ε and correlated with φ (E[z φᵀ] of full column rank), also in
  closed loop, when Z is built from exogenous signals only (setpoints, an injected excitation):
  :func:`exogenous_instruments`.
* :func:`feedback_test` — do the recorded commands follow the state?  Partial R² of the current
  state in a regression of u_k on its own past and the state (a Granger-type test, Ljung §13.4
  "Testing for feedback"): in open loop u_k is exogenous, and the state at t_k (determined by
  earlier inputs) predicts nothing of u_k that u's own past does not; with a controller
  u_k = f(x_k, x_k−1, …, u_k−1, …) it predicts most of it.

Uncertainty: the covariance of θ is the sandwich H⁻¹ S H⁻ᵀ with S the heteroskedasticity- and
autocorrelation-consistent (HAC) estimate of Σ_k (ε_k ⊗ φ̂_k) with a Bartlett kernel (Newey &
West, Econometrica 55, 1987) and the bandwidth of Andrews' AR(1) plug-in rule (Andrews,
Econometrica 59, 1991, eq. 6.4): the residuals of recorded flights are strongly autocorrelated
(smooth model error), and the textbook σ²(ΦᵀΦ)⁻¹ would understate the spread by the square root
of the correlation length.  The modal figures' intervals come from draws of θ from N(θ̂, Cov)
(:func:`modal_uncertainty`).  These are statistical intervals: the bias of a linear model fitted
to nonlinear data (it grows with the manoeuvre amplitude) is not in them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Fit:
    """A fitted equation-error model.

    Attributes
    ----------
    theta : (p, n)  coefficients, column j for output j (rows: regressors)
    cov : (n·p, n·p)  covariance of ``theta.T.ravel()`` (output-major: all of output 0 first)
    residuals : (N, n)
    bandwidth : int  HAC bandwidth [samples]
    """

    theta: Array
    cov: Array
    residuals: Array
    bandwidth: int

    def standard_errors(self) -> Array:
        """(p, n) standard errors of ``theta``."""
        p, n = self.theta.shape
        return np.sqrt(np.maximum(np.diag(self.cov), 0.0)).reshape(n, p).T


def _scale(m: Array) -> Array:
    """Column scales (RMS, 1 for zero columns) that make lstsq and QR well conditioned."""
    s = np.sqrt(np.mean(m * m, axis=0))
    return np.where(s > 0, s, 1.0)


def andrews_bandwidth(g: Array) -> int:
    """Bartlett-kernel bandwidth [samples] by Andrews' AR(1) plug-in rule (1991, eq. 6.4):
    α = Σ 4ρ²σ⁴/((1−ρ)⁶(1+ρ)²) / Σ σ⁴/(1−ρ)⁴, L = 1.1447 (α N)^{1/3}; ρ per column, clipped to
    0.97 (a unit root has no finite long-run variance), L ≤ N/4."""
    n = len(g)
    if n < 8:
        return 0
    g = g - g.mean(axis=0)
    num = den = 0.0
    for c in g.T:
        v0 = float(c @ c)
        if v0 <= 0:
            continue
        rho = min(max(float(c[1:] @ c[:-1]) / v0, -0.97), 0.97)
        s2 = v0 / n * (1 - rho * rho)
        num += 4 * rho * rho * s2 * s2 / ((1 - rho) ** 6 * (1 + rho) ** 2)
        den += s2 * s2 / (1 - rho) ** 4
    if den == 0:
        return 0
    return int(min(n // 4, math.floor(1.1447 * (num / den * n) ** (1 / 3))))


def hac(g: Array, bandwidth: int) -> Array:
    """Σ_{|l|≤L} (1 − |l|/(L+1)) Γ_l, Γ_l = Σ_k g_k g_{k−l}ᵀ (Bartlett weights, Newey–West).

    Computed as MᵀM/(L+1) with M the full moving sums of L+1 consecutive g_k: each pair
    (g_i, g_j) falls in L+1−|i−j| common windows, which are the Bartlett weights times L+1, so
    the result is exact and costs one product instead of L (12 states, 10⁴ samples, L = 300:
    0.2 s instead of a minute)."""
    width = bandwidth + 1
    p = g.shape[1]
    padded = np.vstack([np.zeros((width, p)), g, np.zeros((bandwidth, p))])
    cs = np.cumsum(padded, axis=0)
    m = cs[width:] - cs[:-width]
    return (m.T @ m) / width


def _fit(phi_hat: Array, phi: Array, y: Array) -> Fit:
    """θ = (Φ̂ᵀΦ)⁻¹ Φ̂ᵀ Y with the HAC sandwich covariance (Φ̂ = Φ: least squares)."""
    sc = _scale(phi)
    ph, pp = phi_hat / sc, phi / sc
    h = ph.T @ pp
    theta_s = np.linalg.lstsq(h, ph.T @ y, rcond=None)[0]
    resid = y - pp @ theta_s
    n_out, p = y.shape[1], phi.shape[1]
    g = np.hstack([resid[:, [j]] * ph for j in range(n_out)])  # ε_k ⊗ φ̂_k, output-major
    bw = andrews_bandwidth(g)
    s = hac(g, bw) * len(y) / max(len(y) - p, 1)
    h_inv = np.linalg.pinv(h)
    blk = np.kron(np.eye(n_out), h_inv)
    cov_s = blk @ s @ blk.T
    d = np.tile(1.0 / sc, n_out)
    return Fit(theta_s / sc[:, None], cov_s * np.outer(d, d), resid, bw)


def least_squares(phi: Array, y: Array) -> Fit:
    """Ordinary least squares of ``y`` (N, n) on ``phi`` (N, p), HAC covariance."""
    return _fit(phi, phi, y)


def instrumental_variables(phi: Array, y: Array, z: Array) -> Fit:
    """Two-stage IV of ``y`` on ``phi`` with instruments ``z`` (N, q ≥ p), HAC covariance."""
    zs = z / _scale(z)
    coef = np.linalg.lstsq(zs, phi, rcond=None)[0]
    return _fit(zs @ coef, phi, y)


def canonical_correlations(a: Array, b: Array) -> Array:
    """Canonical correlations of the (centred) columns of ``a`` and ``b``, largest first; the
    smallest one of regressors vs instruments measures the weakest identified direction."""

    def basis(m):
        m = m - m.mean(axis=0)
        m = m[:, np.sqrt(np.mean(m * m, axis=0)) > 0]
        if m.shape[1] == 0:
            return m
        u, s, _ = np.linalg.svd(m / _scale(m), full_matrices=False)
        return u[:, s > s[0] * 1e-10]

    qa, qb = basis(a), basis(b)
    if qa.shape[1] < a.shape[1] or qb.shape[1] == 0:
        # a regressor that is constant or a combination of others: not identifiable at all
        pad = a.shape[1] - qa.shape[1]
        cc: Array = (
            np.linalg.svd(qa.T @ qb, compute_uv=False)
            if qa.shape[1] and qb.shape[1]
            else np.zeros(0)
        )
        return np.concatenate([cc, np.zeros(pad)])
    return np.clip(np.linalg.svd(qa.T @ qb, compute_uv=False), 0.0, 1.0)


def lagged(m: Array, lag: int) -> Array:
    """``m`` delayed by ``lag`` rows, the first rows repeating row 0 (held initial value)."""
    if lag == 0:
        return m
    return np.vstack([np.repeat(m[:1], lag, axis=0), m[:-lag]])


PREDICTABLE = 1e-24
"""Share of an input's variance left by its own past (and the exogenous signals) below which the
feedback test has nothing to test (a pure sine, a ramp: exact recursions of their own past), set
at rounding level (a smooth controller output leaves ~1e-10 of its variance, measured on the
bank-turn bag's rudder)."""


def _residual(reg: Array, target: Array) -> Array:
    sc = _scale(reg)
    return target - (reg / sc) @ np.linalg.lstsq(reg / sc, target, rcond=None)[0]


def feedback_test(u: Array, x: Array, s: Array | None = None, lags: int = 2) -> Array:
    """Partial R² (per input column) of the states x_k … x_k−lags in the regression of u_k on
    u_k−1 … u_k−lags, the exogenous signals s_k … s_k−lags, x_k … x_k−lags and a constant: the
    share of what u's own past and the exogenous signals leave unexplained that the state
    explains, in the median of the squared residuals (1 − med r_full² / med r_own²), after
    leaving out the samples whose full-regression residual exceeds 10 median absolute
    residuals: a setpoint step that was not recorded leaves a few large residuals at its
    instants, which would dominate a sum of squares and hide the feedback everywhere else
    (the bank-turn bag's aileron, saturated for seconds after each step: 0.04 by sums without
    the setpoint, 0.94 so).  ≈ 0 for an exogenous input, → 1 for feedback.

    ``u`` (N, m): the input applied over sample interval k (decided at t_k); ``x`` (N, n): the
    state at t_k (every state a controller might use); ``s`` (N, r): setpoints or other
    exogenous signals held at t_k (a setpoint step enters the command directly: without it, the
    step would dominate the part of u that its past does not explain).  Inputs that never
    change, or that their own past predicts to within :data:`PREDICTABLE`, give 0.
    """
    ones = np.ones((len(u), 1))
    s_cols = [] if s is None or s.shape[1] == 0 else [lagged(s, k) for k in range(lags + 1)]
    own = np.hstack([lagged(u, k) for k in range(1, lags + 1)] + s_cols + [ones])
    full = np.hstack([own] + [lagged(x, k) for k in range(lags + 1)])
    out = np.zeros(u.shape[1])
    for j in range(u.shape[1]):
        target = u[:, j] - u[:, j].mean()
        sst = float(target @ target)
        if sst == 0:
            continue
        # one trimming pass: the instants of an unrecorded setpoint step are outliers of the
        # full regression, and left in they pull its coefficients off everywhere else
        r_full = _residual(full, target)
        mad = float(np.median(np.abs(r_full)))
        rows = np.abs(r_full) <= 10 * mad if mad > 0 else np.ones(len(target), bool)
        med = [float(np.median(_residual(reg[rows], target[rows]) ** 2)) for reg in (own, full)]
        if med[0] > PREDICTABLE * sst / len(target):
            out[j] = max(0.0, 1.0 - med[1] / med[0])
    return out


def exogenous_instruments(s: Array, dt_s: float, span_s: float, n_filters: int = 6) -> Array:
    """Instruments from exogenous signals ``s`` (N, r), sampled every ``dt_s`` [s]: each signal,
    its first-order low-pass versions with time constants spaced geometrically from 2 dt to
    span/4, the same number of delayed copies (delays 2 dt … span/4), and a constant.

    Responses of a linear closed loop to s are combinations of such filtered and delayed copies,
    so these correlate with the regressors; built from s alone they are uncorrelated with the
    equation error whenever s is (setpoints decided before the flight, an injected excitation).
    """
    lo, hi = 2 * dt_s, max(span_s / 4, 4 * dt_s)
    taus = np.geomspace(lo, hi, n_filters)
    cols = [s]
    for tau in taus:
        a = math.exp(-dt_s / tau)
        f = np.empty_like(s)
        f[0] = s[0]
        for k in range(1, len(s)):
            f[k] = a * f[k - 1] + (1 - a) * s[k - 1]
        cols.append(f)
    for tau in taus:
        cols.append(lagged(s, max(1, round(tau / dt_s))))
    return np.hstack(cols + [np.ones((len(s), 1))])


def sorted_eigenvalues(a: Array) -> npt.NDArray[np.complex128]:
    """Eigenvalues of ``a`` (complex) sorted by real, then imaginary part."""
    e = np.asarray(np.linalg.eigvals(a), complex)
    return e[np.lexsort((e.imag, e.real))]


def modal_uncertainty(
    fit: Fit, n_states: int, rng: np.random.Generator, draws: int = 400
) -> list[dict[str, Any]]:
    """Eigenvalues of the identified A with ω_n, ζ and their 95 % intervals (2.5/97.5
    percentiles over ``draws`` samples of θ ~ N(θ̂, Cov), each draw's eigenvalues matched to the
    nominal ones by the assignment of least total distance)."""
    from scipy.optimize import linear_sum_assignment

    p, n = fit.theta.shape
    a_of = lambda th: th[:n_states].T  # noqa: E731 - (p, n) θ → A (n, n)
    nominal = sorted_eigenvalues(a_of(fit.theta))
    vec = fit.theta.T.ravel()
    # N(θ̂, Cov) by the symmetric square root; rounding leaves eigenvalues of order −1e-20,
    # clipped to 0
    lam_c, vec_c = np.linalg.eigh(0.5 * (fit.cov + fit.cov.T))
    root = vec_c * np.sqrt(np.clip(lam_c, 0.0, None))
    samples = vec + rng.standard_normal((draws, len(vec))) @ root.T
    lam = np.empty((draws, n_states), complex)
    for i, v in enumerate(samples):
        e = np.linalg.eigvals(a_of(v.reshape(n, p).T))
        r, c = linear_sum_assignment(np.abs(nominal[:, None] - e[None, :]))
        lam[i, r] = e[c]
    out = []
    for k, z in enumerate(nominal):
        wn_s = np.abs(lam[:, k])
        zeta_s = -lam[:, k].real / np.where(wn_s > 0, wn_s, 1.0)
        wn = abs(z)
        entry: dict[str, Any] = {
            "re": float(z.real),
            "im": float(z.imag),
            "re_95": [float(v) for v in np.percentile(lam[:, k].real, [2.5, 97.5])],
            "natural_frequency_radps": float(wn),
            "natural_frequency_95": [float(v) for v in np.percentile(wn_s, [2.5, 97.5])],
        }
        if z.imag != 0:
            entry["damping"] = float(-z.real / wn)
            entry["damping_95"] = [float(v) for v in np.percentile(zeta_s, [2.5, 97.5])]
        out.append(entry)
    return out


def z_scores(estimate: Array, reference: Array, se: Array) -> Array:
    """(estimate − reference)/SE, NaN where SE is 0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(se > 0, (estimate - reference) / se, np.nan)


def eigenvalues(a: Array) -> list[dict[str, float]]:
    """Eigenvalues of ``a`` sorted by real, then imaginary part, as {re, im}."""
    return [{"re": float(z.real), "im": float(z.imag)} for z in sorted_eigenvalues(a)]


def matched_relative_error(
    identified: Sequence[complex] | npt.NDArray[np.complex128],
    reference: Sequence[complex] | npt.NDArray[np.complex128],
) -> list[float]:
    """|λ_id − λ_ref| / |λ_ref| per reference eigenvalue, pairs matched by least total
    distance."""
    from scipy.optimize import linear_sum_assignment

    a, b = np.asarray(identified, complex), np.asarray(reference, complex)
    r, c = linear_sum_assignment(np.abs(b[:, None] - a[None, :]))
    out = np.empty(len(b))
    out[r] = np.abs(a[c] - b[r]) / np.maximum(np.abs(b[r]), 1e-300)
    return [float(v) for v in out]
