"""PNG plots of the linear analysis (matplotlib, Agg backend: no display needed).

Each function writes one file and returns its path.
"""
import math
from pathlib import Path

import numpy as np


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _safe(name):
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name)


def _save(plt, fig, ax, path, title):
    """Title, grid, tight layout; write ``path`` (PNG, 100 dpi), close the figure; returns the Path."""
    ax.set_title(title)
    ax.grid(True, which="both")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def step_plot(t_s, y, path, *, title, ylabel, info=None):
    """Step response y(t) with the ±5 % band around the final value and the 5 % settling time."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t_s, y, lw=1.5, label="step response")
    if info is not None and math.isfinite(info.steady_state):
        yf = info.steady_state
        for k, style in ((1.0, "k--"), (1.05, "k:"), (0.95, "k:")):
            ax.plot([t_s[0], t_s[-1]], [k * yf, k * yf], style, lw=0.8)
        if math.isfinite(info.settling_5pct_s):
            ax.axvline(info.settling_5pct_s, color="r", lw=0.8)
            ax.annotate(f"5 % settling {info.settling_5pct_s:.2f} s", (info.settling_5pct_s, yf),
                        textcoords="offset points", xytext=(5, 10), color="r")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    return _save(plt, fig, ax, path, title)


def pole_zero_plot(poles, zeros, path, *, title):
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


def phasor_plot(names, vector, path, *, title):
    """Eigenvector components as arrows in the complex plane (seed 001 phasor plot)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5, 5))
    vec = np.asarray(vector, complex)
    m = max(1e-12, float(np.max(np.abs(vec))))
    for n, z in zip(names, vec):
        ax.annotate("", xy=(z.real, z.imag), xytext=(0, 0), arrowprops=dict(arrowstyle="->", lw=1.5))
        ax.text(z.real, z.imag, f" {n} ({abs(z):.3g}∠{math.degrees(np.angle(z)):.0f}°)", fontsize=8)
    ax.set_xlim(-1.3 * m, 1.3 * m)
    ax.set_ylim(-1.3 * m, 1.3 * m)
    ax.set_aspect("equal")
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    return _save(plt, fig, ax, path, title)


def file_name(directory, *parts):
    """``directory/<parts joined by _>.png`` with unsafe characters replaced; creates the directory."""
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    return d / (_safe("_".join(parts)) + ".png")
