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
        ax.set_title(
            _wrap(fig, title, ax.get_position().width * fig.get_size_inches()[0]), fontsize=10
        )
        ax.grid(True, which="major")
        ax.grid(True, which="minor", alpha=0.25, lw=0.5)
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
    if len(series) > 2:  # seed 000 "step response of the decoupled system": one panel each
        return _step_panels(plt, series, path, title)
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


def _step_panels(plt: Any, series: Sequence[StepSeries], path: Any, title: str) -> Path:
    rows = (len(series) + 1) // 2
    fig, axs = plt.subplots(rows, 2, figsize=(11, 3.0 * rows + 0.8), squeeze=False)
    for k, ax in enumerate(axs.flat):
        if k >= len(series):
            ax.set_visible(False)
            continue
        sr = series[k]
        t, y = np.asarray(sr.t_s), np.asarray(sr.y)
        ax.plot(t, y, color=f"C{k}", lw=1.6)
        info = sr.info
        if info is not None and math.isfinite(info.steady_state):
            yf = info.steady_state
            ax.plot([t[0], t[-1]], [yf, yf], "k--", lw=0.8)
            for band in (1.05, 0.95):
                ax.plot([t[0], t[-1]], [band * yf, band * yf], "k:", lw=0.8)
            if math.isfinite(info.settling_5pct_s):
                ts = info.settling_5pct_s
                ax.plot([ts], [float(np.interp(ts, t, y))], "ks", ms=5)
                ax.set_title(f"{sr.label}: 5 % settling {ts:.3g} s", fontsize=9)
            else:
                ax.set_title(sr.label, fontsize=9)
        else:
            ax.set_title(sr.label, fontsize=9)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"{sr.label} [{sr.unit}]" if sr.unit else sr.label)
        ax.grid(True)
    return _save(plt, fig, None, path, title)


def pole_zero_plot(
    poles: npt.ArrayLike,
    zeros: npt.ArrayLike,
    path: str | os.PathLike[str],
    *,
    title: str,
    labels: Sequence[tuple[complex, str]] = (),
) -> Path:
    """Pole-zero map (x poles, o zeros) with constant-damping guide lines ζ = 0.2, 0.5, 0.7;
    ``labels`` (pole, text) name poles (the modes' names)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 5))
    poles, zeros = np.asarray(poles, complex), np.asarray(zeros, complex)
    ax.plot(poles.real, poles.imag, "x", ms=9, mew=2, label="poles")
    if zeros.size:
        ax.plot(zeros.real, zeros.imag, "o", ms=8, mfc="none", mew=1.5, label="zeros")
    pts = np.concatenate([poles, zeros]) if zeros.size else poles
    r = max(1e-3, float(np.max(np.abs(pts))) * 1.2) if pts.size else 1.0
    _zeta_lines(ax, r)
    for k, (p, text) in enumerate(labels):
        ax.annotate(
            text,
            (p.real, p.imag),
            textcoords="offset points",
            xytext=(-8, 8 + 10 * (k % 2)),
            ha="right",
            fontsize=8,
            color="C3",
        )
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    ax.set_xlabel("Re λ [1/s]")
    ax.set_ylabel("Im λ [rad/s]")
    ax.legend(loc="lower left", fontsize=8)
    return _save(plt, fig, ax, path, title)


#: Phasor panels: states grouped by unit so that positions [m] and speeds [m/s] (hundreds of
#: times an angle's component in a 747 eigenvector) do not hide the angles and rates.
_PHASOR_GROUPS = (
    ("angles and normalized speeds", ("rad", "-", "")),
    ("angular rates", ("rad/s",)),
    ("speeds", ("m/s", "ft/s")),
    ("positions", ("m", "ft")),
)


def phasor_groups(units: Sequence[str], vector: npt.ArrayLike) -> list[tuple[str, list[int]]]:
    """The panels of :func:`phasor_plot`: ``[(label, component indices)]`` by unit group
    (:data:`_PHASOR_GROUPS`, all-zero groups left out, unknown units in "other")."""
    vec = np.asarray(vector, complex)
    groups = []
    for label, members in _PHASOR_GROUPS:
        idx = [i for i, u in enumerate(units) if u in members]
        if idx and float(np.max(np.abs(vec[idx]))) > 0.0:
            groups.append((label, idx))
    other = [i for i, u in enumerate(units) if not any(u in m for _, m in _PHASOR_GROUPS)]
    if other:
        groups.append(("other", other))
    return groups or [("components", list(range(vec.size)))]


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
    groups = phasor_groups(units, vec)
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


def _zeta_lines(ax: Any, r: float) -> None:
    for zeta in (0.2, 0.5, 0.7):
        ang = math.acos(zeta)
        for sgn in (1, -1):
            ax.plot([0, -r * math.cos(ang)], [0, sgn * r * math.sin(ang)], "k:", lw=0.6)
        ax.annotate(
            f"ζ={zeta}",
            (-r * math.cos(ang) * 0.9, r * math.sin(ang) * 0.9),
            fontsize=7,
            color="0.4",
        )


def root_locus_plot(
    branches: npt.ArrayLike,
    open_loop_poles: npt.ArrayLike,
    zeros: npt.ArrayLike,
    design_poles: npt.ArrayLike,
    path: str | os.PathLike[str],
    *,
    title: str,
) -> Path:
    """Root locus: branches (gains × n) as dots, open-loop poles ×, zeros ○, the closed-loop
    poles at the design gain ★; the view spans the poles and zeros (far branches clipped)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(7.5, 6))
    br = np.asarray(branches, complex)
    olp, zs = np.asarray(open_loop_poles, complex), np.asarray(zeros, complex)
    dp = np.asarray(design_poles, complex)
    ax.plot(br.real.ravel(), br.imag.ravel(), ".", ms=1.5, color="C0", label="locus")
    ax.plot(olp.real, olp.imag, "kx", ms=9, mew=2, label="open-loop poles")
    if zs.size:
        ax.plot(zs.real, zs.imag, "o", ms=8, mfc="none", mec="k", mew=1.5, label="zeros")
    ax.plot(dp.real, dp.imag, "r*", ms=13, label="closed loop at the design gain")
    pts = np.concatenate([olp, zs, dp])
    r = max(1e-3, float(np.max(np.abs(pts)))) * 1.25
    _zeta_lines(ax, r)
    ax.set_xlim(-r, max(0.15 * r, float(np.max(pts.real)) + 0.1 * r))
    ax.set_ylim(-r, r)
    ax.axhline(0, color="k", lw=0.5)
    ax.axvline(0, color="k", lw=0.5)
    ax.set_xlabel("Re λ [1/s]")
    ax.set_ylabel("Im λ [rad/s]")
    ax.legend(fontsize=8, loc="upper left")
    return _save(plt, fig, ax, path, title)


def bode_plot(
    w_radps: npt.ArrayLike,
    mag: npt.ArrayLike,
    phase_rad: npt.ArrayLike,
    margins: dict[str, float],
    path: str | os.PathLike[str],
    *,
    title: str,
) -> Path:
    """Bode plot |L(jω)| [dB] and arg L(jω) [deg] against ω [rad/s] with the gain margin (at the
    phase crossover) and the phase margin (at the gain crossover) drawn."""
    plt = _plt()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    w = np.asarray(w_radps)
    db = 20.0 * np.log10(np.maximum(np.asarray(mag), 1e-300))
    ph = np.degrees(np.asarray(phase_rad))
    # the phase branch nearest to −180° at the crossover (np.unwrap may start one turn off)
    ph = ph - 360.0 * np.round((np.median(ph) + 180.0) / 360.0) if ph.size else ph
    a1.semilogx(w, db, lw=1.6)
    a1.axhline(0.0, color="k", lw=0.7)
    a2.semilogx(w, ph, lw=1.6)
    a2.axhline(-180.0, color="k", lw=0.7)
    wpc, wgc = margins["phase_crossover_radps"], margins["gain_crossover_radps"]
    gm_db, pm = margins["gain_margin_db"], margins["phase_margin_deg"]
    if math.isfinite(wpc) and math.isfinite(gm_db):
        a1.plot([wpc, wpc], [0.0, -gm_db], "r-", lw=2)
        a1.annotate(
            f"GM {gm_db:.1f} dB at {wpc:.3g} rad/s",
            (wpc, -gm_db / 2),
            color="r",
            textcoords="offset points",
            xytext=(6, 0),
            fontsize=9,
        )
    if math.isfinite(wgc) and math.isfinite(pm):
        a2.plot([wgc, wgc], [-180.0, -180.0 + pm], "g-", lw=2)
        a2.annotate(
            f"PM {pm:.1f}° at {wgc:.3g} rad/s",
            (wgc, -180.0 + pm / 2),
            color="g",
            textcoords="offset points",
            xytext=(6, 0),
            fontsize=9,
        )
    a1.set_ylabel("|L(jω)| [dB]")
    a2.set_ylabel("arg L(jω) [deg]")
    a2.set_xlabel("ω [rad/s]")
    for ax in (a1, a2):
        ax.grid(True, which="both")
    return _save(plt, fig, None, path, title)


def response_plot(
    t_s: npt.ArrayLike,
    x: npt.ArrayLike,
    names: Sequence[str],
    units: Sequence[str],
    path: str | os.PathLike[str],
    *,
    title: str,
    t_half_s: float = math.inf,
) -> Path:
    """Free response x(t) (states × time), one panel per unit, with t_½ marked."""
    plt = _plt()
    xs = np.asarray(x)
    groups: dict[str, list[int]] = {}
    for i, u in enumerate(units):
        if float(np.max(np.abs(xs[i]))) > 1e-9 * float(np.max(np.abs(xs))):
            groups.setdefault(u or "-", []).append(i)
    fig, axs = plt.subplots(
        len(groups), 1, figsize=(8, 2.4 * len(groups) + 0.8), sharex=True, squeeze=False
    )
    for ax, (unit, idx) in zip(axs[:, 0], groups.items(), strict=True):
        for i in idx:
            ax.plot(t_s, xs[i], lw=1.5, label=names[i])
        if math.isfinite(t_half_s):
            ax.axvline(t_half_s, color="k", ls=":", lw=0.8)
        ax.set_ylabel(f"[{unit}]")
        ax.legend(fontsize=8, loc="upper right")
        ax.grid(True)
    axs[-1, 0].set_xlabel(
        "time [s]" + (f"   (dotted: t½ = {t_half_s:.3g} s)" if math.isfinite(t_half_s) else "")
    )
    return _save(plt, fig, None, path, title)


def atmosphere_plot(
    h_m: npt.ArrayLike,
    t_k: npt.ArrayLike,
    p_pa: npt.ArrayLike,
    rho_kgpm3: npt.ArrayLike,
    a_mps: npt.ArrayLike,
    path: str | os.PathLike[str],
) -> Path:
    """US76 temperature, pressure, density and speed of sound against altitude (altitude up)."""
    plt = _plt()
    fig, axs = plt.subplots(1, 4, figsize=(13, 4.8), sharey=True)
    h_km = np.asarray(h_m) / 1000.0
    for ax, v, lab in zip(
        axs,
        (t_k, np.asarray(p_pa) / 1000.0, rho_kgpm3, a_mps),
        ("temperature T [K]", "pressure p [kPa]", "density ρ [kg/m³]", "speed of sound a [m/s]"),
        strict=True,
    ):
        ax.plot(v, h_km, lw=1.6)
        ax.set_xlabel(lab)
        ax.grid(True)
    axs[0].set_ylabel("geometric altitude h [km]")
    return _save(plt, fig, None, path, "US Standard Atmosphere 1976")


def file_name(directory: str | os.PathLike[str], *parts: str) -> Path:
    """``directory/<parts joined by _>.png`` with unsafe characters replaced; creates the
    directory."""
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    return d / (_safe("_".join(parts)) + ".png")
