"""PNG plots of the linear analysis (matplotlib, Agg backend: no display needed).
Size: one module for every figure of ``flight-analyze`` so that they share one look (title
wrapped inside the figure, every axis with its quantity and unit, ζ guide lines on the s-plane).

Each function writes one file and returns its path.  Axis labels name the quantity and its unit
("Re λ [1/s]", "time [s]", "α/δm [rad/rad]"); titles are wrapped to the figure width so that none
is cut off.
"""

from __future__ import annotations

import math
import os
import textwrap
from collections.abc import Sequence
from dataclasses import dataclass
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


def _wrap(fig: Any, title: str, width_in: float | None = None) -> str:
    """``title`` wrapped to the figure's width (about 11 characters per inch at 10 pt)."""
    w = width_in if width_in is not None else fig.get_size_inches()[0]
    return "\n".join(textwrap.wrap(title, max(20, int(11 * w)))) or title


def _save(plt: Any, fig: Any, ax: Any, path: str | os.PathLike[str], title: str) -> Path:
    """Title (wrapped inside the figure), grid, tight layout; write ``path`` (PNG, 100 dpi),
    close the figure; returns the Path.  ``ax`` None: ``title`` is the figure's suptitle."""
    if ax is None:
        fig.suptitle(_wrap(fig, title), fontsize=11)
    else:
        ax.set_title(_wrap(fig, title, ax.get_position().width * fig.get_size_inches()[0]),
                     fontsize=10)
        ax.grid(True, which="both")
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 0.94) if ax is None else None)
    out = Path(path)
    # bbox "tight": legends placed below an axis (phasors) are inside the image, not cut off
    fig.savefig(out, dpi=100, bbox_inches="tight", pad_inches=0.15)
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


@dataclass(frozen=True)
class StepSeries:
    """One curve of :func:`step_overlay_plot`: label ("α/δm"), t [s], y, unit of y per unit
    input ("rad/rad"), its step info (final value, 5 % settling) or None."""

    label: str
    t_s: Any
    y: Any
    unit: str = ""
    info: StepInfo | None = None


def step_overlay_plot(
    series: Sequence[StepSeries], path: str | os.PathLike[str], *, title: str
) -> Path:
    """Unit step responses on one axis (seed 000 ``stepalphaq``: α/δm and q/δm together), each with
    its final value (dashed), its ±5 % band (dotted) and its 5 % settling time marked (■ and
    value), in the curve's colour.  The y label lists the quantities with their units."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    labels = []
    for k, sr in enumerate(series):
        colour = f"C{k}"
        t = np.asarray(sr.t_s)
        y = np.asarray(sr.y)
        ax.plot(t, y, color=colour, lw=1.8, label=sr.label)
        labels.append(f"{sr.label} [{sr.unit}]" if sr.unit else sr.label)
        info = sr.info
        if info is None or not math.isfinite(info.steady_state):
            continue
        yf = info.steady_state
        ax.plot([t[0], t[-1]], [yf, yf], "--", color=colour, lw=0.8)
        for band in (1.05, 0.95):
            ax.plot([t[0], t[-1]], [band * yf, band * yf], ":", color=colour, lw=0.9)
        ts = info.settling_5pct_s
        if math.isfinite(ts):
            yts = float(np.interp(ts, t, y))
            ax.plot([ts], [yts], "s", color=colour, ms=6)
            ax.annotate(
                f"{ts:.2f} s",
                (ts, yts),
                textcoords="offset points",
                xytext=(6, -14 if yf < 0 else 8),
                color=colour,
                fontsize=9,
            )
    ax.plot([], [], "k:", lw=0.9, label="±5 % of the final value")
    ax.plot([], [], "ks", ms=6, label="5 % settling time")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(" & ".join(labels) if len(labels) < 3 else "output per unit input")
    ax.minorticks_on()
    ax.legend(fontsize=9, loc="best")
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


#: Phasor panels: states grouped by unit so that positions [m] and speeds [m/s] (hundreds of
#: times an angle's component in a 747 eigenvector) do not hide the angles and rates.
_PHASOR_GROUPS = (
    ("angles and normalized speeds", ("rad", "-", "")),
    ("angular rates", ("rad/s",)),
    ("speeds", ("m/s", "ft/s")),
    ("positions", ("m", "ft")),
)


def phasor_plot(
    names: Sequence[str],
    vector: npt.ArrayLike,
    path: str | os.PathLike[str],
    *,
    title: str,
    units: Sequence[str] | None = None,
) -> Path:
    """Eigenvector components as arrows in the complex plane (seed 001 phasor plot).

    The components are drawn in one panel per unit group (:data:`_PHASOR_GROUPS`; each panel its
    own scale, its largest magnitude in its title) and labelled in the legend, "name |v| ∠ phase",
    so no label sits on another.  ``units`` defaults to one group for all.
    """
    plt = _plt()
    vec = np.asarray(vector, complex)
    units = list(units) if units is not None else [""] * vec.size
    groups = []
    for label, members in _PHASOR_GROUPS:
        idx = [i for i, u in enumerate(units) if u in members]
        if idx and float(np.max(np.abs(vec[idx]))) > 0.0:
            groups.append((label, idx))
    other = [i for i, u in enumerate(units) if not any(u in m for _, m in _PHASOR_GROUPS)]
    if other:
        groups.append(("other", other))
    if not groups:
        groups = [("components", list(range(vec.size)))]
    fig, axs = plt.subplots(1, len(groups), figsize=(4.6 * len(groups), 5.2), squeeze=False)
    for ax, (label, idx) in zip(axs[0], groups, strict=True):
        m = max(1e-12, float(np.max(np.abs(vec[idx]))))
        zero = [names[i] for i in idx if abs(vec[i]) < 1e-9 * m]
        for k_colour, i in enumerate(i for i in idx if abs(vec[i]) >= 1e-9 * m):
            z = vec[i]
            colour = f"C{k_colour % 10}"
            ax.annotate(
                "",
                xy=(z.real, z.imag),
                xytext=(0, 0),
                arrowprops=dict(arrowstyle="->", lw=1.8, color=colour),
            )
            ax.plot(
                [],
                [],
                color=colour,
                lw=1.8,
                label=f"{names[i]}  {abs(z):.3g} ∠ {math.degrees(np.angle(z)):.0f}°",
            )
        ax.set_xlim(-1.25 * m, 1.25 * m)
        ax.set_ylim(-1.25 * m, 1.25 * m)
        ax.set_aspect("equal")
        ax.axhline(0, color="k", lw=0.5)
        ax.axvline(0, color="k", lw=0.5)
        unit = ", ".join(sorted({units[i] or "-" for i in idx}))
        ax.set_xlabel(f"real part [{unit}]")
        ax.set_ylabel(f"imaginary part [{unit}]")
        if zero:
            ax.plot([], [], " ", label=f"≈ 0: {', '.join(zero)}")
        ax.set_title(f"{label} (largest {m:.3g})", fontsize=9)
        ax.grid(True)
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(0.0, -0.14), ncol=1, frameon=False)
    return _save(plt, fig, None, path, title)


def file_name(directory: str | os.PathLike[str], *parts: str) -> Path:
    """``directory/<parts joined by _>.png`` with unsafe characters replaced; creates the
    directory."""
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    return d / (_safe("_".join(parts)) + ".png")
