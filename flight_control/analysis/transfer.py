"""Transfer functions, the seed's normalized forms, static gains and step information.

Transfer functions, step responses, step information and root loci come from python-control
(``control`` 0.10.2); this module adds named selection from a
:class:`~flight_control.analysis.linear_model.LinearModel`, the seed-000 "K (T s + 1) /
(s²/ω² + 2ξ s/ω + 1)" form and step information on a fine time grid.

Seed form (seed 000, "Calculus of the transfer function q/δm" and "α/δm", "Γz/δm")::

    G(s) = K · (1 + n1 s + n2 s² + …) / (1 + d1 s + d2 s²)        (constant terms normalized to 1)
    K = G(0),  ω = 1/√d2,  ξ = d1 ω / 2
    first-order numerator:   T = n1                    (q/δm: K3 (T_α s + 1))
    second-order numerator:  τ_z = n1, ω_z = 1/√(−n2)  (Γz/δm: K1 (−s²/ω_z² + τ_z s + 1))

Step information: the 5 % and 2 % settling times need a fine time grid (python-control's default
grid is too coarse for them); :func:`step_info` uses ``dt = 1 ms`` by default, as the seed's
``step(TaDm_tf, [0:0.001:20])``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:  # not at run time: it loads flight_sim.linearize and its compiled kernels
    from flight_control.analysis.linear_model import LinearModel

# python-control ships no type information: its StateSpace and TransferFunction objects are Any.


def _control() -> Any:
    import control

    return control


def state_space(model: LinearModel, output: str | int, input_: str | int) -> Any:
    """SISO python-control ``StateSpace`` from ``input_`` to ``output`` (names or indices).

    ``output`` may name an output of the model or, when it is not one, a state (C row = unit
    vector).
    """
    control = _control()
    j = model.input_index(input_)
    if isinstance(output, str) and output not in (model.y_names or ()):
        i = model.state_index(output)
        c = np.zeros((1, model.n_states))
        c[0, i] = 1.0
        d = np.zeros((1, 1))
    else:
        k = model.output_index(output)
        c = np.asarray(model.C)[k : k + 1, :]
        d = np.asarray(model.D)[k : k + 1, j : j + 1]
    return control.ss(model.A, model.B[:, j : j + 1], c, d)


def transfer_function(
    model: LinearModel,
    output: str | int,
    input_: str | int,
    minimal: bool = False,
    tol: float = 1e-9,
) -> Any:
    """SISO python-control ``TransferFunction`` output/input (``minreal`` when ``minimal``).

    Coefficients below 1e-10 of the largest one (ss2tf round-off) are set to zero, so a zero or a
    pole at the origin is exact.
    """
    control = _control()
    g = control.ss2tf(state_space(model, output, input_))
    num, den = (
        np.atleast_1d(np.squeeze(np.asarray(c, dtype=float))) for c in (g.num[0][0], g.den[0][0])
    )
    # round-off residue of ss2tf (e.g. 1e-18 for a true zero at s = 0) is set to zero, relative
    # 1e-10
    num = np.where(np.abs(num) < 1e-10 * np.max(np.abs(num), initial=0.0), 0.0, num)
    den = np.where(np.abs(den) < 1e-10 * np.max(np.abs(den)), 0.0, den)
    g = control.tf(num, den)
    if minimal:
        g = control.minreal(g, tol=tol, verbose=False)
    return g


def static_gain(
    model_or_tf: Any, output: str | int | None = None, input_: str | int | None = None
) -> float:
    """Static (DC) gain G(0) (python-control ``dcgain``); inf/nan for a pole at the origin."""
    control = _control()
    if output is None:
        g = model_or_tf
    elif input_ is None:
        raise ValueError("static_gain: name the input as well as the output")
    else:
        g = state_space(model_or_tf, output, input_)
    return float(np.real(control.dcgain(g)))


@dataclass(frozen=True)
class SeedForm:
    """G(s) = K · N(s) / D(s) with N(0) = D(0) = 1 (seed 000 form, see module docstring).

    gain : K = G(0)
    numerator, denominator : normalized coefficients, ascending powers (first entry 1)
    wn_radps, zeta : ω and ξ of a second-order denominator (nan otherwise)
    time_constant_s : T of a first-order numerator (nan otherwise)
    tau_z_s, omega_z_radps : τ_z and ω_z of a second-order numerator (nan otherwise; ω_z is nan
        when n2 > 0, i.e. complex zeros)
    """

    gain: float
    numerator: tuple[float, ...]
    denominator: tuple[float, ...]
    wn_radps: float
    zeta: float
    time_constant_s: float
    tau_z_s: float
    omega_z_radps: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (non-finite values as None): gain, numerator, denominator, wn, zeta, T,
        tau_z, omega_z."""

        def fin(v: float) -> float | None:
            return None if not math.isfinite(v) else float(v)

        return {
            "gain": fin(self.gain),
            "numerator": [float(c) for c in self.numerator],
            "denominator": [float(c) for c in self.denominator],
            "wn": fin(self.wn_radps),
            "zeta": fin(self.zeta),
            "T": fin(self.time_constant_s),
            "tau_z": fin(self.tau_z_s),
            "omega_z": fin(self.omega_z_radps),
        }


def _coeffs(tf: Any) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    num = np.atleast_1d(np.squeeze(np.asarray(tf.num[0][0], dtype=float)))
    den = np.atleast_1d(np.squeeze(np.asarray(tf.den[0][0], dtype=float)))
    num = np.trim_zeros(
        np.where(np.abs(num) < 1e-12 * max(1.0, np.max(np.abs(num))), 0.0, num), "f"
    )
    return (num if num.size else np.zeros(1)), den


def seed_form(tf: Any) -> SeedForm:
    """:class:`SeedForm` of a SISO transfer function (ValueError if G(0) is not finite/nonzero)."""
    num, den = _coeffs(tf)
    n0, d0 = num[-1], den[-1]
    if d0 == 0.0 or n0 == 0.0:
        raise ValueError(
            "seed form needs nonzero constant terms in numerator and denominator "
            "(no pole or zero at the origin); reduce the model first"
        )
    n = tuple(float(c) for c in (num / n0)[::-1])
    d = tuple(float(c) for c in (den / d0)[::-1])
    wn = zeta = t = tau = wz = math.nan
    if len(d) == 3 and d[2] > 0:
        wn = 1.0 / math.sqrt(d[2])
        zeta = d[1] * wn / 2.0
    if len(n) == 2:
        t = n[1]
    if len(n) == 3:
        tau = n[1]
        wz = 1.0 / math.sqrt(-n[2]) if n[2] < 0 else math.nan
    return SeedForm(float(n0 / d0), n, d, wn, zeta, t, tau, wz)


@dataclass(frozen=True)
class StepInfo:
    """Step-response figures (python-control ``step_info`` on a fine grid).

    overshoot_pct [%], rise_time_s (10–90 %), settling_5pct_s, settling_2pct_s, peak, peak_time_s,
    steady_state (final value), dt_s (grid step used), t_final_s.
    """

    overshoot_pct: float
    rise_time_s: float
    settling_5pct_s: float
    settling_2pct_s: float
    peak: float
    peak_time_s: float
    steady_state: float
    dt_s: float
    t_final_s: float

    def to_dict(self) -> dict[str, float]:
        """Every field as a float."""
        return {k: float(v) for k, v in self.__dict__.items()}


def default_t_final(sys: Any) -> float:
    """10 time constants of the slowest stable pole [s], clipped to [1, 2000] s."""
    control = _control()
    poles = np.asarray(control.poles(sys))
    stable = [-p.real for p in poles if p.real < -1e-12]
    slow = min(stable) if stable else 0.1
    return float(min(max(10.0 / slow, 1.0), 2000.0))


def step_info(sys: Any, t_final_s: float | None = None, dt_s: float = 1e-3) -> StepInfo:
    """:class:`StepInfo` of a SISO system on ``np.arange(0, t_final, dt)``.

    ``t_final_s`` defaults to 10 time constants of the slowest stable pole (at least 1 s, at most
    2000 s).  The final value is G(0) for a stable system.
    """
    control = _control()
    if t_final_s is None:
        t_final_s = default_t_final(sys)
    t = np.arange(0.0, t_final_s + 0.5 * dt_s, dt_s)
    i5 = control.step_info(sys, timepts=t, SettlingTimeThreshold=0.05)
    i2 = control.step_info(sys, timepts=t, SettlingTimeThreshold=0.02)
    return StepInfo(
        float(i5["Overshoot"]),
        float(i5["RiseTime"]),
        float(i5["SettlingTime"]),
        float(i2["SettlingTime"]),
        float(i5["Peak"]),
        float(i5["PeakTime"]),
        float(i5["SteadyStateValue"]),
        float(dt_s),
        float(t_final_s),
    )


def step_response(
    sys: Any, t_final_s: float, dt_s: float = 1e-3
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """(t [s], y) of the unit step response on a fine grid (python-control ``step_response``)."""
    control = _control()
    t = np.arange(0.0, t_final_s + 0.5 * dt_s, dt_s)
    r = control.step_response(sys, timepts=t)
    return np.asarray(r.time), np.asarray(r.outputs).reshape(-1)


def poles_zeros(sys: Any) -> tuple[npt.NDArray[np.complex128], npt.NDArray[np.complex128]]:
    """(poles, zeros) as complex arrays (python-control)."""
    control = _control()
    return np.asarray(control.poles(sys)), np.asarray(control.zeros(sys))


def root_locus(
    sys: Any, gains: npt.ArrayLike | None = None
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.complex128]]:
    """Root-locus branches: ``(gains (k,), roots (k, n))`` from python-control
    ``root_locus_map``."""
    control = _control()
    data = control.root_locus_map(sys, gains=gains)
    return np.asarray(data.gains), np.asarray(data.loci)
