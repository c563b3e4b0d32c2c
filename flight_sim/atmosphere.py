"""U.S. Standard Atmosphere 1976 (US76), lower atmosphere, and gravity.

Reference: NOAA/NASA/USAF, "U.S. Standard Atmosphere, 1976", NOAA-S/T 76-1562 (NASA-TM-X-74335),
Part 1 (defining constants Table 2, layers Table 4, molecular-weight ratio Table 8) and Part 4
(Table I, the tables the tests compare against).  Seed 000 uses "US standard atmosphere 76".

Model (all SI; h geometric altitude [m], H geopotential altitude [m']):

* geopotential conversion (US76 eq. 18): ``H = r0 h / (r0 + h)``, r0 = 6 356 766 m;
* seven layers b = 0..6 with base heights H_b and linear molecular-scale temperature
  ``T_M = T_M,b + L_M,b (H − H_b)`` (Table 4: lapse −6.5, 0, +1.0, +2.8, 0, −2.8, −2.0 K/km' from
  0, 11, 20, 32, 47, 51, 71 km'; top 84.852 km' = 86 km geometric);
* pressure (eqs. 33a/33b): ``p = p_b (T_M,b / T_M)^(g0' M0 / (R* L_M,b))`` in gradient layers,
  ``p = p_b exp(−g0' M0 (H − H_b) / (R* T_M,b))`` in isothermal ones; p_b follows from p0 = 101 325
  Pa layer by layer;
* density (eq. 42) ``ρ = p M0 / (R* T_M)``; speed of sound (eq. 50) ``a = sqrt(γ R* T_M / M0)``;
* kinetic temperature ``T = T_M`` below 80 km and ``T = T_M (M/M0)`` from 80 to 86 km with M/M0
  from Table 8 (linear in h between its 0.5 km rows; 0.999579 at 86 km gives T = 186.87 K);
* dynamic viscosity, Sutherland's law (eq. 51): ``μ = β T^1.5 / (T + S)``, β = 1.458e-6 kg/(s m
  K^½), S = 110.4 K;
* gravity (eq. 17): ``g = g0 (r0 / (r0 + h))²``.  The seeds use a constant g0 = 9.81 m/s²
  (``constants.G0_SEED_MPS2``); :func:`gravity` offers both.

Range: −5 km ≤ h ≤ 86 km (the standard's lower atmosphere; the issue asks for 0..86 km, the
standard defines layer 0 down to −5 km).  Outside it, or on NaN, a :class:`ValueError` names the
bad value.

Two entry points: :func:`us76` (scalar or array in, :class:`AtmosphereState` out, vectorized) and
:func:`us76_scalar` (float in, a tuple of floats out, pure ``math``: no array allocation, for the
simulator's per-step call).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from flight_sim.constants import (
    EARTH_RADIUS_US76_M,
    G0_MPS2,
    GAMMA_AIR_ND,
    M0_US76_KGPKMOL,
    P0_SL_PA,
    R_STAR_US76_JPKMOLK,
    SUTHERLAND_BETA_KGPMSK05,
    SUTHERLAND_S_K,
    T0_SL_K,
    US76_H_BASE_M,
    US76_LAPSE_K_PER_M,
    US76_MAX_ALTITUDE_M,
    US76_MIN_ALTITUDE_M,
)

#: g0' M0 / R* [K/m'], the hydrostatic constant of eqs. 33a/33b.
_GMR = G0_MPS2 * M0_US76_KGPKMOL / R_STAR_US76_JPKMOLK
#: R* / M0 [J/(kg K)].
_R_AIR = R_STAR_US76_JPKMOLK / M0_US76_KGPKMOL

#: Table 8: geometric altitude [m] and molecular-weight ratio M/M0 from 80 to 86 km.
US76_TABLE8_H_M = (
    80_000.0,
    80_500.0,
    81_000.0,
    81_500.0,
    82_000.0,
    82_500.0,
    83_000.0,
    83_500.0,
    84_000.0,
    84_500.0,
    85_000.0,
    85_500.0,
    86_000.0,
)
US76_TABLE8_M_RATIO = (
    1.000000,
    0.999996,
    0.999989,
    0.999971,
    0.999941,
    0.999909,
    0.999870,
    0.999829,
    0.999786,
    0.999741,
    0.999694,
    0.999641,
    0.999579,
)


#: A scalar [unit] or an array of them (what :func:`us76` gives for a scalar or an array altitude).
FloatOrArray = float | npt.NDArray[np.float64]


def _layer_bases():
    """Molecular-scale temperature [K] and pressure [Pa] at each layer base (from T0, p0 and Table
    4)."""
    t_base = [T0_SL_K]
    p_base = [P0_SL_PA]
    for b in range(6):
        lapse = US76_LAPSE_K_PER_M[b]
        dh = US76_H_BASE_M[b + 1] - US76_H_BASE_M[b]
        tb, pb = t_base[b], p_base[b]
        if lapse == 0.0:
            t_next = tb
            p_next = pb * math.exp(-_GMR * dh / tb)
        else:
            t_next = tb + lapse * dh
            p_next = pb * (tb / t_next) ** (_GMR / lapse)
        t_base.append(t_next)
        p_base.append(p_next)
    return tuple(t_base), tuple(p_base)


#: T_M,b [K] and p_b [Pa] of layers 0..6 (Table 4: 288.15, 216.65, 216.65, 228.65, 270.65, 270.65,
#: 214.65 K; 101 325, 22 632.06, 5 474.889, 868.0187, 110.9063, 66.93887, 3.956420 Pa).
US76_T_BASE_K, US76_P_BASE_PA = _layer_bases()

_H_BASE = np.array(US76_H_BASE_M[:7])
_LAPSE = np.array(US76_LAPSE_K_PER_M)
_T_BASE = np.array(US76_T_BASE_K)
_P_BASE = np.array(US76_P_BASE_PA)
_ISOTHERMAL = _LAPSE == 0.0
# Exponent g0' M0 / (R* L) of the gradient layers (unused where isothermal).
_EXPONENT = np.where(_ISOTHERMAL, 0.0, _GMR / np.where(_ISOTHERMAL, 1.0, _LAPSE))
_T8_H = np.array(US76_TABLE8_H_M)
_T8_M = np.array(US76_TABLE8_M_RATIO)


@dataclass(frozen=True)
class AtmosphereState:
    """US76 properties at one or more geometric altitudes (floats for a scalar input, else arrays).

    Attributes
    ----------
    h_m : geometric altitude [m]
    H_m : geopotential altitude [m']
    T : kinetic temperature [K]
    T_M : molecular-scale temperature [K] (= T below 80 km)
    p : pressure [Pa]
    rho : density [kg/m³]
    a : speed of sound [m/s]
    mu : dynamic viscosity [Pa s]
    g : acceleration of gravity g0 (r0/(r0+h))² [m/s²]
    """

    h_m: FloatOrArray
    H_m: FloatOrArray
    T: FloatOrArray
    T_M: FloatOrArray
    p: FloatOrArray
    rho: FloatOrArray
    a: FloatOrArray
    mu: FloatOrArray
    g: FloatOrArray

    @property
    def nu(self) -> FloatOrArray:
        """Kinematic viscosity μ/ρ [m²/s]."""
        return self.mu / self.rho

    @property
    def theta(self) -> FloatOrArray:
        """Temperature ratio T/T0 [-]."""
        return self.T / T0_SL_K

    @property
    def delta(self) -> FloatOrArray:
        """Pressure ratio p/p0 [-]."""
        return self.p / P0_SL_PA

    @property
    def sigma(self) -> FloatOrArray:
        """Density ratio ρ/ρ0 [-], ρ0 = p0 M0 / (R* T0) = 1.2250 kg/m³."""
        return self.rho / (P0_SL_PA / (_R_AIR * T0_SL_K))


def geopotential_altitude(h_m: FloatOrArray) -> FloatOrArray:
    """Geopotential altitude H [m'] of geometric altitude h [m] (US76 eq. 18), scalar or array."""
    return EARTH_RADIUS_US76_M * h_m / (EARTH_RADIUS_US76_M + h_m)


def geometric_altitude(geopotential_m: FloatOrArray) -> FloatOrArray:
    """Geometric altitude h [m] of geopotential altitude H [m'] (inverse of eq. 18)."""
    return EARTH_RADIUS_US76_M * geopotential_m / (EARTH_RADIUS_US76_M - geopotential_m)


def gravity(
    h_m: npt.ArrayLike, model: str = "inverse_square", g0: float = G0_MPS2
) -> FloatOrArray:
    """Acceleration of gravity [m/s²] at geometric altitude h [m].

    Parameters
    ----------
    h_m : float or array
        Geometric altitude [m] (> −r0).
    model : {"inverse_square", "constant"}
        ``"inverse_square"``: g0 (r0/(r0+h))² (US76 eq. 17); ``"constant"``: g0 at every altitude
        (the seeds' flat-Earth assumption; pass ``g0=constants.G0_SEED_MPS2`` for their 9.81 m/s²).
    g0 : float
        Sea-level gravity [m/s²] (> 0), default 9.80665.
    """
    if not (np.isfinite(g0) and g0 > 0.0):
        raise ValueError(f"g0 must be a finite positive number [m/s^2], got {g0!r}")
    h = np.asarray(h_m, dtype=float)
    if np.any(np.isnan(h)) or np.any(h <= -EARTH_RADIUS_US76_M):
        raise ValueError(
            f"gravity: altitude must be a number > -{EARTH_RADIUS_US76_M} m, got {h_m!r}"
        )
    if model == "inverse_square":
        out = g0 * (EARTH_RADIUS_US76_M / (EARTH_RADIUS_US76_M + h)) ** 2
    elif model == "constant":
        out = np.full_like(h, g0)
    else:
        raise ValueError(f"gravity: model must be 'inverse_square' or 'constant', got {model!r}")
    return float(out) if out.ndim == 0 else out


def _check_range(h):
    """Raise ValueError unless every entry of the float array ``h`` is within the US76 range."""
    if np.any(np.isnan(h)):
        raise ValueError("us76: altitude is NaN")
    lo, hi = float(np.min(h)), float(np.max(h))
    if lo < US76_MIN_ALTITUDE_M or hi > US76_MAX_ALTITUDE_M:
        bad = lo if lo < US76_MIN_ALTITUDE_M else hi
        raise ValueError(
            f"us76: geometric altitude {bad!r} m is outside the US76 lower atmosphere "
            f"[{US76_MIN_ALTITUDE_M:.0f}, {US76_MAX_ALTITUDE_M:.0f}] m"
        )


def us76(h_m: npt.ArrayLike) -> AtmosphereState:
    """US Standard Atmosphere 1976 at geometric altitude(s) h [m], vectorized.

    Parameters
    ----------
    h_m : float or array_like
        Geometric altitude above mean sea level [m], −5 000 ≤ h ≤ 86 000.

    Returns
    -------
    AtmosphereState
        ``T`` [K], ``p`` [Pa], ``rho`` [kg/m³], ``a`` [m/s], ``mu`` [Pa s], ``g`` [m/s²], ``H_m``
        [m'], ``T_M`` [K]; floats for a scalar ``h_m``, arrays of its shape otherwise.

    Raises
    ------
    ValueError
        On NaN or an altitude outside [−5 km, 86 km].
    """
    h = np.asarray(h_m, dtype=float)
    _check_range(h)
    H = geopotential_altitude(h)
    b = np.clip(np.searchsorted(_H_BASE, H, side="right") - 1, 0, 6)
    dH = H - _H_BASE[b]
    t_base = _T_BASE[b]
    t_m = t_base + _LAPSE[b] * dH
    iso = _ISOTHERMAL[b]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        p_grad = _P_BASE[b] * (t_base / t_m) ** _EXPONENT[b]
        p_iso = _P_BASE[b] * np.exp(-_GMR * dH / t_base)
    p = np.where(iso, p_iso, p_grad)
    m_ratio = np.interp(h, _T8_H, _T8_M, left=1.0, right=_T8_M[-1])
    t = t_m * m_ratio
    rho = p / (_R_AIR * t_m)
    a = np.sqrt(GAMMA_AIR_ND * _R_AIR * t_m)
    mu = SUTHERLAND_BETA_KGPMSK05 * t**1.5 / (t + SUTHERLAND_S_K)
    g = G0_MPS2 * (EARTH_RADIUS_US76_M / (EARTH_RADIUS_US76_M + h)) ** 2
    if h.ndim == 0:
        return AtmosphereState(
            float(h),
            float(H),
            float(t),
            float(t_m),
            float(p),
            float(rho),
            float(a),
            float(mu),
            float(g),
        )
    return AtmosphereState(h, H, t, t_m, p, rho, a, mu, g)


def us76_scalar(h_m: float) -> tuple[float, float, float, float]:
    """Fast scalar US76: ``(T [K], p [Pa], rho [kg/m³], a [m/s])`` at geometric altitude h [m].

    Same model and results as :func:`us76` (to round-off) using only ``math`` on Python floats: no
    numpy array is created.  For the simulator's per-step air data.

    Raises
    ------
    ValueError
        On NaN or an altitude outside [−5 km, 86 km].
    """
    h = float(h_m)
    if not (US76_MIN_ALTITUDE_M <= h <= US76_MAX_ALTITUDE_M):  # also catches NaN
        raise ValueError(
            f"us76: geometric altitude {h_m!r} m is NaN or outside the US76 lower atmosphere "
            f"[{US76_MIN_ALTITUDE_M:.0f}, {US76_MAX_ALTITUDE_M:.0f}] m"
        )
    H = EARTH_RADIUS_US76_M * h / (EARTH_RADIUS_US76_M + h)
    b = 6
    for i in range(1, 7):
        if H < US76_H_BASE_M[i]:
            b = i - 1
            break
    t_base = US76_T_BASE_K[b]
    lapse = US76_LAPSE_K_PER_M[b]
    dH = H - US76_H_BASE_M[b]
    if lapse == 0.0:
        t_m = t_base
        p = US76_P_BASE_PA[b] * math.exp(-_GMR * dH / t_base)
    else:
        t_m = t_base + lapse * dH
        p = US76_P_BASE_PA[b] * (t_base / t_m) ** (_GMR / lapse)
    t = t_m
    if h > US76_TABLE8_H_M[0]:
        k = min(int((h - US76_TABLE8_H_M[0]) / 500.0), 11)
        f = (h - US76_TABLE8_H_M[k]) / 500.0
        t = t_m * (
            US76_TABLE8_M_RATIO[k] + f * (US76_TABLE8_M_RATIO[k + 1] - US76_TABLE8_M_RATIO[k])
        )
    return t, p, p / (_R_AIR * t_m), math.sqrt(GAMMA_AIR_ND * _R_AIR * t_m)
