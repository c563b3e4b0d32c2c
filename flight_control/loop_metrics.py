"""Metrics of a closed loop: named modes, eigenvalue damping/frequency, gain/phase margins
(:class:`LoopAnalysis`) and root-locus data, for the loops of :mod:`flight_control.closed_loop`."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import control
import numpy as np
import numpy.typing as npt

from flight_control.analysis.linear_model import LinearModel
from flight_control.analysis.modes import Mode
from flight_control.analysis.modes import modes as analysis_modes
from flight_control.statespace import as_statespace, clean_tf


def named_modes(sys: Any) -> list[Mode]:
    """Modes of a (closed-loop) state-space system named by participation factors with the analysis
    tools (:func:`flight_control.analysis.modes.modes`): "short period", "phugoid", "dutch roll",
    "roll subsidence", "spiral", ...; controller states (washout, integrators) count as unknown
    kinds."""
    sys = as_statespace(sys)
    n = sys.nstates
    lm = LinearModel(
        sys.A, sys.B, None, None, tuple(sys.state_labels), ("",) * n, tuple(sys.input_labels)
    )
    return analysis_modes(lm)


def find_named_mode(sys: Any, name: str) -> Mode:
    """The first mode of ``sys`` called ``name`` (KeyError listing the names found)."""
    ms = named_modes(sys)
    for m in ms:
        if m.name == name:
            return m
    raise KeyError(f"no mode named {name!r} (found: {', '.join(m.name for m in ms)})")


def modes(a: npt.ArrayLike) -> list[tuple[complex, float, float]]:
    """Eigenvalues of ``a`` with damping ζ and natural frequency ω_n [rad/s], sorted by ω_n.

    Returns a list of ``(eigenvalue, zeta, omega_n)``; one entry per complex pair (positive
    imaginary part) and per real eigenvalue.
    """
    ev = np.linalg.eigvals(np.asarray(a, dtype=float))
    out: list[tuple[complex, float, float]] = []
    for e in ev:
        if e.imag < -1e-12:
            continue
        wn = abs(e)
        out.append((complex(e), -e.real / wn if wn > 0 else 1.0, wn))
    return sorted(out, key=lambda m: m[2])


def oscillatory_modes(a: npt.ArrayLike) -> list[tuple[complex, float, float]]:
    """Only the complex pairs of :func:`modes`."""
    return [m for m in modes(a) if abs(m[0].imag) > 1e-9]


@dataclass(frozen=True)
class LoopAnalysis:
    """Result of one closed-loop analysis.

    Attributes
    ----------
    name : str
    closed_loop : control.StateSpace or TransferFunction   reference → controlled output
    loop_tf : control.TransferFunction   L(s) broken at the actuator (negative feedback convention)
    poles : ndarray                      closed-loop poles [rad/s]
    gain_margin : float                  [-] (inf when the phase never crosses −180°)
    phase_margin_deg : float             [deg]
    gain_crossover_radps, phase_crossover_radps : float
    dc_gain : float                      closed-loop steady-state gain output/reference
    """

    name: str
    closed_loop: object
    loop_tf: object
    poles: npt.NDArray[np.complex128]
    gain_margin: float
    phase_margin_deg: float
    phase_crossover_radps: float
    gain_crossover_radps: float
    dc_gain: float

    def step_info(
        self, t_final_s: float, settling_threshold: float = 0.02, n: int = 4001
    ) -> dict[str, float]:
        """``control.step_info`` of the closed loop over [0, t_final_s] (2 % settling by
        default)."""
        t = np.linspace(0.0, t_final_s, n)
        return control.step_info(self.closed_loop, T=t, SettlingTimeThreshold=settling_threshold)

    def step_response(
        self, t_final_s: float, n: int = 4001
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """(t [s], y) of the closed loop's unit step response over [0, t_final_s]."""
        t = np.linspace(0.0, t_final_s, n)
        resp = control.step_response(self.closed_loop, T=t)
        return np.asarray(resp.time), np.asarray(np.squeeze(resp.outputs))

    @property
    def min_damping(self) -> float:
        """Smallest damping ratio among the closed-loop oscillatory poles (1 if none)."""
        z = [-p.real / abs(p) for p in self.poles if abs(p.imag) > 1e-9]
        return min(z) if z else 1.0


def _margins(loop_tf):
    gm, pm, wpc, wgc = control.margin(loop_tf)
    return float(gm), float(pm), float(wpc), float(wgc)


def analyse_loop(name: str, cl: Any, loop_tf: Any) -> LoopAnalysis:
    """The :class:`LoopAnalysis` of closed loop ``cl`` (reference → output) and loop transfer
    ``loop_tf``."""
    poles = np.sort_complex(control.poles(cl))
    gm, pm, wpc, wgc = _margins(loop_tf)
    return LoopAnalysis(
        name, cl, loop_tf, poles, gm, pm, wpc, wgc, float(np.squeeze(control.dcgain(cl)))
    )


def root_locus(open_loop_tf: Any, gains: npt.ArrayLike) -> npt.NDArray[np.complex128]:
    """Closed-loop poles of 1 + k G(s) = 0 for each k in ``gains`` (seed 001 "TFs and Root Loci").

    Returns an array (len(gains), n) of roots of den(s) + k num(s), each row sorted.
    """
    g = clean_tf(open_loop_tf)
    num = np.atleast_1d(np.squeeze(g.num[0][0])).astype(float)
    den = np.atleast_1d(np.squeeze(g.den[0][0])).astype(float)
    num = np.concatenate([np.zeros(den.size - num.size), num])
    return np.array([np.sort_complex(np.roots(den + k * num)) for k in np.atleast_1d(gains)])
