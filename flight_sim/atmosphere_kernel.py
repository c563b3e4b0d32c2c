"""The plant's compiled US76 atmosphere: a piecewise-cubic table in geopotential altitude whose
nodes include every layer boundary, evaluated by one scalar kernel (:func:`us76_table_eval`).

Why a table and not the closed form in the kernel: the closed form needs a power (gradient layers)
or an exponential per call, 35 ns against 5 ns for a table lookup (measured 2026-12-18, numba, one
call; the 747's derivative is evaluated four times per RK4 step of ~1.3 µs).  This table costs one
division (h → H), a floor and two cubic polynomials.

Table (built once per process from the US76 layer formulas of :mod:`flight_sim.atmosphere`,
NOAA-S/T 76-1562 eqs. 18, 33a/33b, 42, 50):

* cells of :data:`TABLE_DH_M` = 250 m' of geopotential altitude H from :data:`TABLE_H0_M` =
  −6 000 m' to 85 000 m' (geometric −5 km … 86 km is H = −5 003.9 … 84 852 m'); every US76 layer
  base (0, 11, 20, 32, 47, 51, 71 km') is a multiple of 250 m', so no cell straddles a boundary
  and the kinks of ρ and a sit exactly on nodes;
* in each cell, with f = (H − H_k)/ΔH ∈ [0, 1): ρ by the cubic Hermite polynomial through the
  exact ρ and dρ/dH = −ρ (g0' M0/R* + L_M,b)/T_M at both ends (the layer of the cell used at both
  ends, so a boundary node is exact from both sides); a = sqrt(γ R* T_M / M0) the same way
  with its exact slope γ R* L_M,b / (2 a M0) (a square root per call cost more than a cubic);
  T_M = T_M,b + L_M,b (H − H_b) is linear in H inside a layer and stored exactly, so p = ρ R* T_M
  / M0 has ρ's error.

Accuracy (``test/unit/test_atmosphere.py``): relative error in ρ and p below 1.1e-8 over −5 …
86 km against :func:`flight_sim.atmosphere.us76` (Hermite bound ΔH⁴/384 / H_s⁴ ≈ 1e-8 for the
smallest scale height H_s ≈ 5.4 km at 86 km), in a below 1e-12; exact (1e-12) at the layer
boundaries.  The
former 10 m linear table reached 2.5e-5 at 11,019 m.

Outside −5 … 86 km the end cells' polynomials are extrapolated: the plant's
``check_validity`` reports the altitude (nothing is clipped silently).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from flight_sim.atmosphere import US76_P_BASE_PA, US76_T_BASE_K
from flight_sim.constants import (
    EARTH_RADIUS_US76_M,
    G0_MPS2,
    GAMMA_AIR_ND,
    M0_US76_KGPKMOL,
    R_STAR_US76_JPKMOLK,
    US76_H_BASE_M,
    US76_LAPSE_K_PER_M,
    US76_MAX_ALTITUDE_M,
    US76_MIN_ALTITUDE_M,
)
from flight_sim.jit import jit

_F64 = npt.NDArray[np.float64]

#: Geopotential cell size [m'] and table start [m'] (module docstring).
TABLE_DH_M = 250.0
TABLE_H0_M = -6000.0
TABLE_H1_M = 85000.0
TABLE_N_CELLS = int(round((TABLE_H1_M - TABLE_H0_M) / TABLE_DH_M))
#: Columns of a table row: ρ polynomial c0..c3 [kg/m³] in f, a polynomial c0..c3 [m/s], then
#: T_M = t0 + t1 f [K].
TABLE_COLUMNS = 10
#: Geometric altitude range of the standard [m] (what ``check_validity`` holds the plant to).
ALTITUDE_MIN_M = US76_MIN_ALTITUDE_M
ALTITUDE_MAX_M = US76_MAX_ALTITUDE_M

_GMR = G0_MPS2 * M0_US76_KGPKMOL / R_STAR_US76_JPKMOLK  # g0' M0 / R* [K/m']
_R_AIR = R_STAR_US76_JPKMOLK / M0_US76_KGPKMOL  # R* / M0 [J/(kg K)]
_GAMMA_R = GAMMA_AIR_ND * _R_AIR
_R0 = EARTH_RADIUS_US76_M
_INV_DH = 1.0 / TABLE_DH_M
_N_LAST = TABLE_N_CELLS - 1


def _layer_of(big_h: float) -> int:
    """US76 layer index 0..6 of geopotential altitude H [m'] (layer 0 continued below 0, layer 6
    above 84.852 km')."""
    b = 0
    for i in range(1, 7):
        if big_h >= US76_H_BASE_M[i]:
            b = i
    return b


def _hermite(y0: float, y1: float, d0: float, d1: float) -> tuple[float, float, float, float]:
    """Coefficients c0..c3 of the cubic in f ∈ [0, 1] with values y0, y1 and slopes d0, d1 (per
    unit f) at its ends."""
    return y0, d0, 3.0 * (y1 - y0) - 2.0 * d0 - d1, 2.0 * (y0 - y1) + d0 + d1


def _layer_rho_t(b: int, big_h: _F64) -> tuple[_F64, _F64, _F64]:
    """(ρ [kg/m³], T_M [K], dρ/dH [kg/m³/m']) of layer b's formulas (eqs. 33a/33b, 42) at H
    [m']."""
    dh = big_h - US76_H_BASE_M[b]
    lapse = US76_LAPSE_K_PER_M[b]
    t_b = US76_T_BASE_K[b]
    if lapse == 0.0:
        t_m = np.full_like(dh, t_b)
        p = US76_P_BASE_PA[b] * np.exp(-_GMR * dh / t_b)
    else:
        t_m = t_b + lapse * dh
        p = US76_P_BASE_PA[b] * (t_b / t_m) ** (_GMR / lapse)
    rho = p / (_R_AIR * t_m)
    return rho, t_m, -rho * (_GMR + lapse) / t_m


def build_table() -> _F64:
    """The (TABLE_N_CELLS, 6) float64 table of the module docstring (C-contiguous)."""
    tab = np.empty((TABLE_N_CELLS, TABLE_COLUMNS))
    for k in range(TABLE_N_CELLS):
        h0 = TABLE_H0_M + k * TABLE_DH_M
        b = _layer_of(h0 + 0.5 * TABLE_DH_M)
        rho, t_m, drho = _layer_rho_t(b, np.array([h0, h0 + TABLE_DH_M]))
        a = np.sqrt(_GAMMA_R * t_m)
        da = _GAMMA_R * US76_LAPSE_K_PER_M[b] / (2.0 * a)  # d sqrt(γ R T_M)/dH
        tab[k, 0:4] = _hermite(rho[0], rho[1], drho[0] * TABLE_DH_M, drho[1] * TABLE_DH_M)
        tab[k, 4:8] = _hermite(a[0], a[1], da[0] * TABLE_DH_M, da[1] * TABLE_DH_M)
        tab[k, 8:10] = (t_m[0], t_m[1] - t_m[0])
    return np.ascontiguousarray(tab)


_TABLE_CACHE: list[_F64] = []


def shared_table() -> _F64:
    """:func:`build_table` of this process, built once and shared by every plant (read only)."""
    if not _TABLE_CACHE:
        tab = build_table()
        tab.setflags(write=False)
        _TABLE_CACHE.append(tab)
    return _TABLE_CACHE[0]


def us76_table_eval_py(h_m: float, tab: _F64) -> tuple[float, float, float]:
    """(ρ [kg/m³], a [m/s], p [Pa]) of the US76 table ``tab`` (:func:`build_table`) at geometric
    altitude h [m].

    H = r0 h / (r0 + h) (US76 eq. 18); cell k = ⌊(H − H0)/ΔH⌋ (clamped to the table: outside −5 …
    86 km the end cells extrapolate); ρ = c0 + f (c1 + f (c2 + f c3)), a likewise,
    p = ρ R* T_M / M0 with T_M = t0 + t1 f.
    """
    big_h = _R0 * h_m / (_R0 + h_m)
    s = (big_h - TABLE_H0_M) * _INV_DH
    k = int(math.floor(s))
    if k < 0:
        k = 0
    elif k > _N_LAST:
        k = _N_LAST
    f = s - k
    rho = tab[k, 0] + f * (tab[k, 1] + f * (tab[k, 2] + f * tab[k, 3]))
    a = tab[k, 4] + f * (tab[k, 5] + f * (tab[k, 6] + f * tab[k, 7]))
    return rho, a, rho * _R_AIR * (tab[k, 8] + f * tab[k, 9])


#: Compiled twin (inlined into the plant kernels; the function itself without numba).
us76_table_eval = jit(us76_table_eval_py, inline=True)
