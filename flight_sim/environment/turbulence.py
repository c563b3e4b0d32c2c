"""Continuous turbulence: the Dryden and von Karman forms of MIL-F-8785C 3.7.2 / MIL-HDBK-1797,
as forming filters driven by seeded white noise, discretized exactly.
Size: the analytic spectra, the filters, their discretization, the compiled step and the field
object are one model; the spectra are here because the filters are made from them and the tests
compare the two.

Spectra (one-sided, per rad/s of temporal frequency omega = Omega V, so that
``integral_0^inf Phi(omega) d omega = sigma^2``; Taylor's frozen field at airspeed V [m/s])::

    Dryden       Phi_u = sigma_u^2 2 L_u / (pi V) / (1 + (L_u omega / V)^2)
                 Phi_v = sigma_v^2 L_v / (pi V) (1 + 3 (L_v omega / V)^2)
                                              / (1 + (L_v omega / V)^2)^2
    von Karman   Phi_u = sigma_u^2 2 L_u / (pi V) / (1 + (1.339 L_u omega / V)^2)^(5/6)
                 Phi_v = sigma_v^2 L_v / (pi V) (1 + 8/3 (1.339 L_v omega / V)^2)
                                              / (1 + (1.339 L_v omega / V)^2)^(11/6)
    (w as v with L_w, sigma_w; MIL-F-8785C Table IV)
    p_g          Phi_p = sigma_w^2 0.8 / (V L_w) (pi L_w / (4 b))^(1/3)
                                              / (1 + (4 b omega / (pi V))^2)
    q_g          Phi_q = (omega / V)^2 / (1 + (4 b omega / (pi V))^2) Phi_w
    r_g          Phi_r = (omega / V)^2 / (1 + (3 b omega / (pi V))^2) Phi_v

with b the wingspan [m].  The rate forms are MIL-F-8785C's Dryden ones; they are used with both
velocity forms (MIL-HDBK-1797 does the same; the von Karman q_g and r_g are the filters below
applied to the von Karman w_g and v_g).

Forming filters (|H(j omega)|^2 = Phi(omega) for unit-intensity noise as defined below)::

    Dryden       H_u = sigma_u sqrt(2 L_u / (pi V)) / (1 + T_u s)                     T = L / V
                 H_v = sigma_v sqrt(L_v / (pi V)) (1 + sqrt(3) T_v s) / (1 + T_v s)^2
    von Karman   H_u = sigma_u sqrt(2 L_u / (pi V)) (1 + 0.25 T_u s)
                                                  / (1 + 1.357 T_u s + 0.1987 (T_u s)^2)
                 H_v = sigma_v sqrt(L_v / (pi V)) (1 + 2.7478 T_v s + 0.3398 (T_v s)^2)
                       / (1 + 2.9958 T_v s + 1.9754 (T_v s)^2 + 0.1539 (T_v s)^3)
    p_g          H_p = sigma_w sqrt(0.8 / V) (pi / (4 b))^(1/6) / (L_w^(1/3) (1 + 4 b s / (pi V)))
    q_g          H_q = -(s / V) / (1 + 4 b s / (pi V)) H_w        (same noise as w_g)
    r_g          H_r = +(s / V) / (1 + 3 b s / (pi V)) H_v        (same noise as v_g)

The von Karman filters are the rational approximations of MIL-HDBK-1797 (Appendix A, 4.9.2;
written there with its half lengths, 2 L_v(1797) = L_v here; also MATLAB's von Karman blocks).
Measured here (test_turbulence.py): within 0.15 dB (u) and 0.20 dB (v, w) of the exact spectrum
for L omega / V <= 10, 0.93 / 0.49 dB to 30.5 (always below it there), diverging to -5.9 /
-5.3 dB at 1000 (the omega^-2 tail of the filter against the spectrum's omega^-5/3); their
variance is 0.9687 sigma_u^2 and 0.9623 sigma_v^2 (the missing tail).  The gains are kept as
published, so the spectrum in the band is right and the variance is 3-4 % low;
:func:`filter_variance` gives the exact figure.

Signs: the gust rates are the angular velocity of the air mass (aerodynamic rates = omega - rates):
a field w_g(x) frozen in the air and flown through in +x gives, at a station x ahead of the CG,
w_g + x dw_g/dx, the effect of a pitch rate q = -dw_g/dx; with dw_g/dx = (dw_g/dt) / V this is
q_g = -(s/V) w_g, and likewise r_g = +(s/V) v_g and p_g = +dw_g/dy (MIL-F-8785C 3.7.2.2's
definitions with this project's FRD signs).

Discretization: for each noise channel the block (A, B) is discretized exactly over dt by Van
Loan's method (C. F. Van Loan, "Computing integrals involving the matrix exponential", IEEE TAC
23(3), 1978): Phi = e^(A dt), Q_d = integral_0^dt e^(A s) B q B^T e^(A^T s) ds, with the
continuous noise intensity q = pi (autocorrelation pi delta(tau): then the one-sided PSD of the
output is |H|^2).  x_{k+1} = Phi x_k + G z_k, G G^T = Q_d, z_k ~ N(0, I) from a seeded
``numpy.random.Generator``; the samples y_k = C x_k then have exactly the autocovariance of the
continuous process at the sample times (no D term: every filter is strictly proper).  The start is
drawn from the stationary covariance (solution of A P + P A^T + pi B B^T = 0), so a run has no
transient.  The field holds y_k over [k dt, (k+1) dt) (the RK4 stages of one step see one value).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from flight_sim.environment.turbulence_scales import MODELS, TurbulenceScales, mil_f_8785c_scales
from flight_sim.jit import jit

_F64 = npt.NDArray[np.float64]

#: Output order of the filters and of :meth:`TurbulenceField.sample`.
COMPONENTS = ("u", "v", "w", "p", "q", "r")
OUTPUT_NAMES = ("u_g_mps", "v_g_mps", "w_g_mps", "p_g_radps", "q_g_radps", "r_g_radps")
#: Intensity of the continuous driving noise (module docstring).
NOISE_INTENSITY = math.pi
#: Airspeed floor [m/s] of the frozen-field filters (they need V > 0); a hovering vehicle sees the
#: turbulence of a 1 m/s pass through the field.
MIN_AIRSPEED_MPS = 1.0
#: von Karman constant of MIL-F-8785C Table IV.
VK_A = 1.339


def _check_common(airspeed_mps: float, wingspan_m: float) -> None:
    if not (math.isfinite(airspeed_mps) and airspeed_mps > 0.0):
        raise ValueError(f"airspeed must be finite and > 0 m/s, got {airspeed_mps!r}")
    if not (math.isfinite(wingspan_m) and wingspan_m > 0.0):
        raise ValueError(f"wingspan must be finite and > 0 m, got {wingspan_m!r}")


def analytic_psd(
    component: str,
    omega_radps: npt.ArrayLike,
    scales: TurbulenceScales,
    airspeed_mps: float,
    wingspan_m: float,
    model: str = "dryden",
) -> _F64:
    """One-sided PSD [(m/s)^2 or (rad/s)^2 per rad/s] of ``component`` (one of
    :data:`COMPONENTS`) at temporal frequencies ``omega_radps`` (module docstring; exact spectra,
    not the filters)."""
    _check_common(airspeed_mps, wingspan_m)
    w = np.asarray(omega_radps, dtype=float)
    v_a, b = airspeed_mps, wingspan_m

    def lateral(sigma: float, length: float) -> _F64:
        x = length * w / v_a
        if model == "dryden":
            return sigma**2 * length / (math.pi * v_a) * (1 + 3 * x**2) / (1 + x**2) ** 2
        y = (VK_A * x) ** 2
        return sigma**2 * length / (math.pi * v_a) * (1 + 8.0 / 3.0 * y) / (1 + y) ** (11.0 / 6.0)

    if model not in MODELS:
        raise ValueError(f"turbulence model {model!r} is not one of {', '.join(MODELS)}")
    if component == "u":
        x = scales.length_u_m * w / v_a
        base = scales.sigma_u_mps**2 * 2 * scales.length_u_m / (math.pi * v_a)
        if model == "dryden":
            return np.asarray(base / (1 + x**2))
        return np.asarray(base / (1 + (VK_A * x) ** 2) ** (5.0 / 6.0))
    if component == "v":
        return lateral(scales.sigma_v_mps, scales.length_v_m)
    if component == "w":
        return lateral(scales.sigma_w_mps, scales.length_w_m)
    if component == "p":
        lw = scales.length_w_m
        k = scales.sigma_w_mps**2 * 0.8 / (v_a * lw) * (math.pi * lw / (4 * b)) ** (1.0 / 3.0)
        return np.asarray(k / (1 + (4 * b * w / (math.pi * v_a)) ** 2))
    if component == "q":
        g = (w / v_a) ** 2 / (1 + (4 * b * w / (math.pi * v_a)) ** 2)
        return np.asarray(g * lateral(scales.sigma_w_mps, scales.length_w_m))
    if component == "r":
        g = (w / v_a) ** 2 / (1 + (3 * b * w / (math.pi * v_a)) ** 2)
        return np.asarray(g * lateral(scales.sigma_v_mps, scales.length_v_m))
    raise ValueError(f"turbulence component {component!r} is not one of {', '.join(COMPONENTS)}")


def _ss(num: list[float], den: list[float]) -> tuple[_F64, _F64, _F64]:
    """(A, B, C) of a strictly proper SISO transfer function num/den (highest power first),
    observable-canonical-free: the controllable canonical form, built by hand (no D)."""
    den_a = np.asarray(den, dtype=float)
    num_a = np.asarray(num, dtype=float) / den_a[0]
    den_a = den_a / den_a[0]
    n = len(den_a) - 1
    num_a = np.concatenate([np.zeros(n - len(num_a)), num_a])  # length n: s^(n-1) ... s^0
    a = np.zeros((n, n))
    a[0, :] = -den_a[1:]
    if n > 1:
        a[1:, :-1] = np.eye(n - 1)
    b = np.zeros((n, 1))
    b[0, 0] = 1.0
    c = num_a.reshape(1, n)
    return a, b, c


@dataclass(frozen=True)
class TurbulenceFilters:
    """The continuous forming filters and their exact discretization at ``dt_s``.

    Attributes
    ----------
    a, b, c : arrays (n, n), (n, 4), (6, n)   continuous model x' = A x + B n, y = C x; noise
                                              inputs (n_u, n_v, n_w, n_p) of intensity pi;
                                              outputs :data:`OUTPUT_NAMES`
    phi, gain : arrays (n, n)                 x_{k+1} = phi x_k + gain z_k, z_k ~ N(0, I_n)
    p_stationary : array (n, n)               stationary state covariance
    dt_s, airspeed_mps, wingspan_m : float
    model : str
    scales : TurbulenceScales
    """

    a: _F64
    b: _F64
    c: _F64
    phi: _F64
    gain: _F64
    p_stationary: _F64
    dt_s: float
    airspeed_mps: float
    wingspan_m: float
    model: str
    scales: TurbulenceScales = field(repr=False)

    @property
    def n_states(self) -> int:
        return int(self.a.shape[0])


def _sqrt_psd(m: _F64) -> _F64:
    """A factor G with G G^T = m for a symmetric positive semi-definite m (eigen-decomposition:
    Cholesky fails on the singular blocks of a zero-intensity component)."""
    vals, vecs = np.linalg.eigh(0.5 * (m + m.T))
    return np.asarray(vecs * np.sqrt(np.clip(vals, 0.0, None)))


def build_filters(
    scales: TurbulenceScales,
    airspeed_mps: float,
    wingspan_m: float,
    dt_s: float,
    model: str = "dryden",
) -> TurbulenceFilters:
    """The forming filters of ``model`` at ``airspeed_mps`` [m/s] (floored at
    :data:`MIN_AIRSPEED_MPS`), wingspan [m], discretized exactly over ``dt_s`` [s] (module
    docstring)."""
    # imported here: a simulator without turbulence never builds filters, and scipy.linalg's
    # import is a tenth of its process start-up
    import scipy.linalg

    if model not in MODELS:
        raise ValueError(f"turbulence model {model!r} is not one of {', '.join(MODELS)}")
    if not (math.isfinite(dt_s) and dt_s > 0.0):
        raise ValueError(f"turbulence dt must be finite and > 0 s, got {dt_s!r}")
    v_a = max(float(airspeed_mps), MIN_AIRSPEED_MPS)
    _check_common(v_a, wingspan_m)
    b = float(wingspan_m)
    s = scales

    def longitudinal() -> tuple[list[float], list[float]]:
        tau = s.length_u_m / v_a
        k = s.sigma_u_mps * math.sqrt(2 * s.length_u_m / (math.pi * v_a))
        if model == "dryden":
            return [k], [tau, 1.0]
        return [k * 0.25 * tau, k], [0.1987 * tau**2, 1.357 * tau, 1.0]

    def lateral(sigma: float, length: float) -> tuple[list[float], list[float]]:
        tau = length / v_a
        k = sigma * math.sqrt(length / (math.pi * v_a))
        if model == "dryden":
            return [k * math.sqrt(3.0) * tau, k], [tau**2, 2 * tau, 1.0]
        return (
            [k * 0.3398 * tau**2, k * 2.7478 * tau, k],
            [0.1539 * tau**3, 1.9754 * tau**2, 2.9958 * tau, 1.0],
        )

    def with_rate(
        abc: tuple[_F64, _F64, _F64], lag_s: float, sign: float
    ) -> tuple[_F64, _F64, _F64]:
        """Append the rate filter sign (s/V)/(1 + lag s) on the block's output: x_f' = (y -
        x_f)/lag, rate = sign (y - x_f) / (lag V)."""
        a0, b0, c0 = abc
        n = a0.shape[0]
        a1 = np.zeros((n + 1, n + 1))
        a1[:n, :n] = a0
        a1[n, :n] = c0[0] / lag_s
        a1[n, n] = -1.0 / lag_s
        b1 = np.vstack([b0, [[0.0]]])
        c1 = np.zeros((2, n + 1))
        c1[0, :n] = c0[0]
        c1[1, :n] = sign * c0[0] / (lag_s * v_a)
        c1[1, n] = -sign / (lag_s * v_a)
        return a1, b1, c1

    lw = s.length_w_m
    kp = s.sigma_w_mps * math.sqrt(0.8 / v_a) * (math.pi / (4 * b)) ** (1 / 6) / lw ** (1 / 3)
    blocks = [
        (_ss(*longitudinal()), (0,)),
        (with_rate(_ss(*lateral(s.sigma_v_mps, s.length_v_m)), 3 * b / (math.pi * v_a), 1.0),
         (1, 5)),
        (with_rate(_ss(*lateral(s.sigma_w_mps, lw)), 4 * b / (math.pi * v_a), -1.0), (2, 4)),
        (_ss([kp], [4 * b / (math.pi * v_a), 1.0]), (3,)),
    ]  # fmt: skip
    n = sum(blk[0][0].shape[0] for blk in blocks)
    a = np.zeros((n, n))
    bm = np.zeros((n, 4))
    c = np.zeros((6, n))
    phi = np.zeros((n, n))
    gain = np.zeros((n, n))
    i0 = 0
    for j, ((ai, bi, ci), rows) in enumerate(blocks):
        ni = ai.shape[0]
        sl = slice(i0, i0 + ni)
        a[sl, sl] = ai
        bm[sl, j] = bi[:, 0]
        for r, row in enumerate(rows):
            c[row, sl] = ci[r]
        # Van Loan: expm([[-A, B q B^T], [0, A^T]] dt) = [[., Phi^-1 Q_d], [0, Phi^T]].
        m = np.zeros((2 * ni, 2 * ni))
        m[:ni, :ni] = -ai
        m[:ni, ni:] = NOISE_INTENSITY * (bi @ bi.T)
        m[ni:, ni:] = ai.T
        e = scipy.linalg.expm(m * dt_s)
        phi_i = e[ni:, ni:].T
        qd = phi_i @ e[:ni, ni:]
        phi[sl, sl] = phi_i
        gain[sl, sl] = _sqrt_psd(qd)
        i0 += ni
    p_inf = scipy.linalg.solve_continuous_lyapunov(a, -NOISE_INTENSITY * (bm @ bm.T))
    return TurbulenceFilters(
        a=a,
        b=bm,
        c=c,
        phi=phi,
        gain=gain,
        p_stationary=0.5 * (p_inf + p_inf.T),
        dt_s=float(dt_s),
        airspeed_mps=v_a,
        wingspan_m=b,
        model=model,
        scales=scales,
    )


#: Per process: the filters made so far, by their exact arguments (a campaign's runs start at the
#: same condition: ``build_filters`` is scipy's ``expm`` of the Van Loan blocks, ~30 ms a call on
#: a loaded machine, the largest part of a compiled turbulent run).
_FILTERS: dict[tuple[object, ...], TurbulenceFilters] = {}


def filters_cached(
    scales: TurbulenceScales,
    airspeed_mps: float,
    wingspan_m: float,
    dt_s: float,
    model: str = "dryden",
) -> TurbulenceFilters:
    """:func:`build_filters` of the same arguments, made once per process (the same object: its
    arrays are read-only)."""
    key = (scales, float(airspeed_mps), float(wingspan_m), float(dt_s), model)
    f = _FILTERS.get(key)
    if f is None:
        if len(_FILTERS) > 256:
            _FILTERS.clear()
        f = build_filters(scales, airspeed_mps, wingspan_m, dt_s, model)
        for a in (f.a, f.b, f.c, f.phi, f.gain, f.p_stationary):
            a.setflags(write=False)
        _FILTERS[key] = f
    return f


def filter_variance(filters: TurbulenceFilters) -> _F64:
    """Stationary variances (6,) of the filter outputs (:data:`OUTPUT_NAMES`): diag(C P C^T)."""
    return np.asarray(np.diag(filters.c @ filters.p_stationary @ filters.c.T))


# ---------------------------------------------------------------------------- compiled kernels
def _turbulence_step(
    x: _F64, phi: _F64, gain: _F64, z: _F64, c: _F64, y: _F64, work: _F64
) -> None:
    """One sample: y = C x_k (6,), then x <- phi x + gain z in place (work (n,) scratch)."""
    n = x.shape[0]
    for i in range(c.shape[0]):
        acc = 0.0
        for j in range(n):
            acc += c[i, j] * x[j]
        y[i] = acc
    for i in range(n):
        acc = 0.0
        for j in range(n):
            acc += phi[i, j] * x[j] + gain[i, j] * z[j]
        work[i] = acc
    for i in range(n):
        x[i] = work[i]


turbulence_step = jit(_turbulence_step)


def _turbulence_run(
    x: _F64, phi: _F64, gain: _F64, z_block: _F64, c: _F64, y_block: _F64, work: _F64
) -> None:
    """``z_block.shape[0]`` samples of :func:`turbulence_step`; y_block (k, 6) receives them."""
    for k in range(z_block.shape[0]):
        turbulence_step(x, phi, gain, z_block[k], c, y_block[k], work)


turbulence_run = jit(_turbulence_run)


class TurbulenceField:
    """Seeded continuous turbulence along the flight path: gust velocities [m/s] and the gust
    rates [rad/s] of :data:`OUTPUT_NAMES`, sampled every ``dt_s`` and held in between.

    The filters are made for the altitude and airspeed of the first sample and made again (state
    kept) when either moves the scales or the airspeed by more than ``retune_fraction``; a run
    with the same seed, dt and flight condition sequence is bit-identical (the noise is drawn in
    blocks of ``block_steps``, which does not change the stream).

    Parameters
    ----------
    model : str            ``dryden`` | ``von_karman``
    wingspan_m : float     b [m] of the rate filters
    dt_s : float           sample interval [s] (the plant step, or a multiple of it)
    seed : int             seed of the ``numpy.random.Generator`` (PCG64)
    severity : str         ``light`` | ``moderate`` | ``severe``
    w20_mps, exceedance : float, optional  overrides (:func:`mil_f_8785c_scales`)
    scales : TurbulenceScales, optional    fixed intensities and lengths (no altitude schedule)
    retune_fraction : float   relative change that re-makes the filters (> 0)
    """

    def __init__(
        self,
        model: str,
        wingspan_m: float,
        dt_s: float,
        seed: int,
        severity: str = "light",
        w20_mps: float | None = None,
        exceedance: float | None = None,
        scales: TurbulenceScales | None = None,
        retune_fraction: float = 0.05,
        block_steps: int = 256,
    ) -> None:
        if model not in MODELS:
            raise ValueError(f"turbulence model {model!r} is not one of {', '.join(MODELS)}")
        if not (math.isfinite(retune_fraction) and retune_fraction > 0.0):
            raise ValueError(f"retune_fraction must be > 0, got {retune_fraction!r}")
        if block_steps < 1:
            raise ValueError(f"block_steps must be >= 1, got {block_steps!r}")
        _check_common(1.0, wingspan_m)
        if not (math.isfinite(dt_s) and dt_s > 0.0):
            raise ValueError(f"turbulence dt must be finite and > 0 s, got {dt_s!r}")
        self.model = model
        self.wingspan_m = float(wingspan_m)
        self.dt_s = float(dt_s)
        self.seed = int(seed)
        self.severity = severity
        self.w20_mps = w20_mps
        self.exceedance = exceedance
        self.fixed_scales = scales
        self.retune_fraction = float(retune_fraction)
        self.block_steps = int(block_steps)
        if scales is None:  # checks the severity and overrides now, not at the first sample
            mil_f_8785c_scales(0.0, severity, model, w20_mps, exceedance)
        self.reset()

    def reset(self, seed: int | None = None) -> None:
        """Back to before the first sample (same seed unless ``seed`` is given)."""
        if seed is not None:
            self.seed = int(seed)
        self.rng = np.random.default_rng(self.seed)
        self.filters: TurbulenceFilters | None = None
        self.x: _F64 = np.zeros(0)
        self.k_next = 0  # index of the next sample to compute
        self.y = np.zeros(6)
        self._z = np.zeros((0, 0))
        self._z_used = 0
        self._work = np.zeros(0)
        self.retunes = 0
        self._checked = (math.nan, math.nan)

    def scales_at(self, altitude_m: float) -> TurbulenceScales:
        """The intensities and lengths at ``altitude_m`` [m] above ground."""
        if self.fixed_scales is not None:
            return self.fixed_scales
        return mil_f_8785c_scales(
            max(altitude_m, 0.0), self.severity, self.model, self.w20_mps, self.exceedance
        )

    def _needs_retune(self, scales: TurbulenceScales, airspeed_mps: float) -> bool:
        f = self.filters
        assert f is not None
        tol = self.retune_fraction

        def moved(new: float, old: float) -> bool:
            return abs(new - old) > tol * max(abs(old), 1e-9)

        v_new = max(airspeed_mps, MIN_AIRSPEED_MPS)
        old = f.scales
        return moved(v_new, f.airspeed_mps) or any(
            moved(getattr(scales, k), getattr(old, k))
            for k in ("sigma_u_mps", "sigma_v_mps", "sigma_w_mps", "length_u_m", "length_w_m")
        )

    def _noise(self) -> _F64:
        n = self.x.shape[0]
        if self._z_used >= self._z.shape[0]:
            self._z = self.rng.standard_normal((self.block_steps, n))
            self._z_used = 0
        z = self._z[self._z_used]
        self._z_used += 1
        return z

    def _moved(self, altitude_m: float, airspeed_mps: float) -> bool:
        """True when the condition left the last checked one by a tenth of the retune fraction
        (altitude relative to at least 10 m): the scales are recomputed only then (they cost
        more than the filter step)."""
        tol = 0.1 * self.retune_fraction
        return abs(altitude_m - self._checked[0]) > tol * max(abs(self._checked[0]), 10.0) or abs(
            airspeed_mps - self._checked[1]
        ) > tol * max(self._checked[1], MIN_AIRSPEED_MPS)

    def _advance(self, altitude_m: float, airspeed_mps: float) -> None:
        if self.filters is None:
            scales = self.scales_at(altitude_m)
            self.filters = filters_cached(
                scales, airspeed_mps, self.wingspan_m, self.dt_s, self.model
            )
            n = self.filters.n_states
            self._work = np.zeros(n)
            self.x = _sqrt_psd(self.filters.p_stationary) @ self.rng.standard_normal(n)
            self._checked = (altitude_m, airspeed_mps)
        elif self._moved(altitude_m, airspeed_mps):
            self.check_condition(altitude_m, airspeed_mps)
        f = self.filters
        turbulence_step(self.x, f.phi, f.gain, self._noise(), f.c, self.y, self._work)
        self.k_next += 1

    @property
    def checked(self) -> tuple[float, float]:
        """(altitude [m], airspeed [m/s]) of the last condition check (NaN before the first
        sample)."""
        return self._checked

    def check_condition(self, altitude_m: float, airspeed_mps: float) -> bool:
        """The check a sample makes when the condition moved (:meth:`_moved`): the condition
        noted, the scales at ``altitude_m``, the filters made again (state kept) when the scales
        or the airspeed moved by more than ``retune_fraction``; True when they were.  Also called
        by a compiled loop that steps the filters itself (flight_apps.campaign.compiled)."""
        self._checked = (altitude_m, airspeed_mps)
        scales = self.scales_at(altitude_m)
        if not self._needs_retune(scales, airspeed_mps):
            return False
        self.filters = filters_cached(scales, airspeed_mps, self.wingspan_m, self.dt_s, self.model)
        self.retunes += 1
        return True

    def take_noise(self, n_rows: int) -> _F64:
        """The next ``n_rows`` rows (n_rows, n_states) of the noise stream, consumed: the rest of
        the current block, then new rows of the generator (the stream is the same whatever the
        block sizes).  For a compiled loop that steps the filters itself; the field's own samples
        continue after them."""
        if self.filters is None:
            raise ValueError("take_noise: no filters yet (before the first sample)")
        n = self.filters.n_states
        rest = self._z[self._z_used :]
        self._z, self._z_used = np.zeros((0, n)), 0
        if rest.shape[0] >= n_rows:
            self._z, self._z_used = rest, n_rows
            return rest[:n_rows].copy()
        return np.concatenate([rest, self.rng.standard_normal((n_rows - rest.shape[0], n))])

    def sample(self, t_s: float, altitude_m: float, airspeed_mps: float) -> _F64:
        """(u_g, v_g, w_g [m/s], p_g, q_g, r_g [rad/s]) (6,) held over the sample interval that
        contains ``t_s`` [s]; advances the filters to it (``t_s`` must not go back before the
        last sample: :meth:`reset` for a new run)."""
        if not math.isfinite(t_s) or t_s < 0.0:
            raise ValueError(f"turbulence time must be finite and >= 0 s, got {t_s!r}")
        # The RK4 stages at k dt + dt come as floats from integer ns: round within 1e-9 of a step.
        k = int(math.floor(t_s / self.dt_s + 1e-9))
        if k < self.k_next - 1:
            raise ValueError(
                f"turbulence time {t_s!r} s is before the last sample "
                f"({(self.k_next - 1) * self.dt_s!r} s); reset() starts a new run"
            )
        while self.k_next <= k:
            self._advance(altitude_m, airspeed_mps)
        return self.y.copy()

    def run(self, n_samples: int, altitude_m: float, airspeed_mps: float) -> _F64:
        """The next ``n_samples`` samples (n_samples, 6) at a fixed flight condition, through the
        compiled loop: the same numbers, from the same noise stream, as ``n_samples`` calls of
        :meth:`sample` at successive sample times (no retune inside a run)."""
        if n_samples < 0:
            raise ValueError(f"n_samples must be >= 0, got {n_samples!r}")
        out = np.empty((n_samples, 6))
        if n_samples == 0:
            return out
        self._advance(altitude_m, airspeed_mps)  # makes the filters (and retunes) as sample() does
        out[0] = self.y
        f = self.filters
        assert f is not None
        i = 1
        while i < n_samples:
            if self._z_used >= self._z.shape[0]:
                # Larger blocks than sample() draws: the stream is the same (filled in order).
                rows = max(self.block_steps, min(n_samples - i, 65536))
                self._z = self.rng.standard_normal((rows, f.n_states))
                self._z_used = 0
            m = min(n_samples - i, self._z.shape[0] - self._z_used)
            z = self._z[self._z_used : self._z_used + m]
            turbulence_run(self.x, f.phi, f.gain, z, f.c, out[i : i + m], self._work)
            self._z_used += m
            i += m
        self.y = out[-1].copy()
        self.k_next += n_samples - 1
        return out

    def gust_velocity_mps(self, t_s: float, altitude_m: float, airspeed_mps: float) -> _F64:
        """(u_g, v_g, w_g) [m/s] (3,) in the turbulence frame
        (:mod:`flight_sim.environment.wind`)."""
        return self.sample(t_s, altitude_m, airspeed_mps)[:3]

    def gust_rates_frd_radps(self, t_s: float, altitude_m: float, airspeed_mps: float) -> _F64:
        """(p_g, q_g, r_g) [rad/s] (3,), FRD: the angular velocity of the air mass."""
        return self.sample(t_s, altitude_m, airspeed_mps)[3:]
