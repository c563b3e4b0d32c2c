"""PNG plots of the linear analysis (matplotlib, Agg backend: no display needed).

Each function writes one file and returns its path.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from flight_control.analysis.transfer import StepInfo


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def _save(plt: Any, fig: Any, ax: Any, path: str | os.PathLike[str], title: str) -> Path:
    """Title, grid, tight layout; write ``path`` (PNG, 100 dpi), close the figure; returns the
    Path."""
    ax.set_title(title)
    ax.grid(True, which="both")
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=100)
    plt.close(fig)
    return out


def step_plot(
    t_s: npt.ArrayLike,
    y: npt.ArrayLike,
    path: str | os.PathLike[str],
    *,
    title: str,
    ylabel: str,
    info: StepInfo | None = None,
) -> Path:
    """Step response y(t) with the ±5 % band around the final value and the 5 % settling time."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4))
    t_s = np.asarray(t_s)
    ax.plot(t_s, y, lw=1.5, label="step response")
    if info is not None and math.isfinite(info.steady_state):
        yf = info.steady_state
        for k, style in ((1.0, "k--"), (1.05, "k:"), (0.95, "k:")):
            ax.plot([t_s[0], t_s[-1]], [k * yf, k * yf], style, lw=0.8)
        if math.isfinite(info.settling_5pct_s):
            ax.axvline(info.settling_5pct_s, color="r", lw=0.8)
            ax.annotate(
                f"5 % settling {info.settling_5pct_s:.2f} s",
                (info.settling_5pct_s, yf),
                textcoords="offset points",
                xytext=(5, 10),
                color="r",
            )
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    return _save(plt, fig, ax, path, title)


def pole_zero_plot(
    poles: npt.ArrayLike, zeros: npt.ArrayLike, path: str | os.PathLike[str], *, title: str
) -> Path:
    """Pole-zero map (x poles, o zeros) with constant-damping guide lines ζ = 0.2, 0.5, 0.7."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 5))
    poles, zeros = np.asarray(poles, complex), np.asarray(zeros, complex)
    ax.plot(poles.real, poles.imag, "x", ms=9, mew=2, label="poles")
    if zeros.size:
        ax.plot(zeros.real, zeros.imag, "o", ms=8, mfc="none", mew=1.5, label="zeros")
    pts = np.concatenate([poles, zeros]) if zeros.size else poles
    r = max(1e-3, float(np.max(np.abs(pts))) * 1.2) if pts.size else 1.0
    for zeta in (0.2, 0.5, 0.7):
        ang = math.acos(zeta)
        ax.plot([0, -r * math.cos(ang)], [0, r * math.sin(ang)], "k:", lw=0.6)
        ax.plot([0, -r * math.cos(ang)], [0, -r * math.sin(ang)], "k:", lw=0.6)
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    ax.set_xlabel("Re [1/s]")
    ax.set_ylabel("Im [rad/s]")
    ax.legend()
    return _save(plt, fig, ax, path, title)


def phasor_plot(
    names: Sequence[str], vector: npt.ArrayLike, path: str | os.PathLike[str], *, title: str
) -> Path:
    """Eigenvector components as arrows in the complex plane (seed 001 phasor plot)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 5))
    vec = np.asarray(vector, complex)
    m = max(1e-12, float(np.max(np.abs(vec))))
    for n, z in zip(names, vec, strict=True):
        ax.annotate(
            "", xy=(z.real, z.imag), xytext=(0, 0), arrowprops=dict(arrowstyle="->", lw=1.5)
        )
        ax.text(
            z.real, z.imag, f" {n} ({abs(z):.3g}∠{math.degrees(np.angle(z)):.0f}°)", fontsize=8
        )
    ax.set_xlim(-1.3 * m, 1.3 * m)
    ax.set_ylim(-1.3 * m, 1.3 * m)
    ax.set_aspect("equal")
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    return _save(plt, fig, ax, path, title)


def file_name(directory: str | os.PathLike[str], *parts: str) -> Path:
    """``directory/<parts joined by _>.png`` with unsafe characters replaced; creates the
    directory."""
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    return d / (_safe("_".join(parts)) + ".png")
