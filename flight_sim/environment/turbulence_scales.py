"""Turbulence intensities and scale lengths by altitude and severity (MIL-F-8785C 3.7.2,
MIL-HDBK-1797 Appendix A 4.9.2 / 5.9.2).

Low altitude (h < 1000 ft above ground; MIL-F-8785C 3.7.2.3, Figs. 10 and 11)::

    L_w = h,   L_u = L_v = h / (0.177 + 0.000823 h)^1.2        [ft]
    sigma_w = 0.1 W20,   sigma_u / sigma_w = sigma_v / sigma_w = 1 / (0.177 + 0.000823 h)^0.4

with W20 the wind speed at 20 ft: light 15 kt, moderate 30 kt, severe 45 kt (MIL-F-8785C 3.7.2.3;
MIL-HDBK-1797 Fig. 267).  h is limited below at 10 ft (the formulas give L -> 0 at the ground).

Medium/high altitude (h > 2000 ft; MIL-F-8785C 3.7.2.1): L_u = L_v = L_w = 1750 ft (Dryden) or
2500 ft (von Karman); sigma_u = sigma_v = sigma_w read from the probability-of-exceedance curves of
MIL-F-8785C Fig. 7 (= MIL-HDBK-1797 Fig. 266), tabulated below at the altitudes the figure's
curves break at; light = 10^-2, moderate = 10^-3, severe = 10^-5 (MIL-F-8785C 3.7.2.1).  Linear in
altitude between the table's points.

Between 1000 and 2000 ft every sigma and L is linear in altitude between the low-altitude value at
1000 ft and the medium/high-altitude value at 2000 ft (MIL-HDBK-1797 Fig. 266's note; the same
blending MIL-F-8785C's users apply).

Scale lengths are MIL-F-8785C's (the von Karman lateral/vertical forms carry ``L_v`` and ``L_w``
themselves); MIL-HDBK-1797 writes the same spectra with half lengths (``2 L_v``, ``2 L_w``), which
is why its high-altitude Dryden table says ``L_v = L_w = 875 ft``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from flight_sim.constants import FT_M

#: One international knot [m/s] (1852 m per hour, exact).
KNOT_MPS = 1852.0 / 3600.0

SEVERITIES = ("light", "moderate", "severe")
MODELS = ("dryden", "von_karman")

#: W20, the wind speed at 20 ft [kt] by severity (MIL-F-8785C 3.7.2.3).
W20_KT = {"light": 15.0, "moderate": 30.0, "severe": 45.0}
#: Probability of exceedance of each severity at medium/high altitude (MIL-F-8785C 3.7.2.1).
EXCEEDANCE = {"light": 1.0e-2, "moderate": 1.0e-3, "severe": 1.0e-5}

#: Altitudes [ft] of the exceedance table (MIL-F-8785C Fig. 7 / MIL-HDBK-1797 Fig. 266).
POE_ALTITUDE_FT = (500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0,
                   65000.0, 75000.0, 80000.0)  # fmt: skip
#: sigma [ft/s] against altitude for each probability of exceedance (same figure; the numbers are
#: those JSBSim's FGWinds and MATLAB's turbulence blocks read off it, checked against each other).
POE_SIGMA_FTPS = {
    2.0e-1: (3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    1.0e-1: (4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    1.0e-2: (6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0),
    1.0e-3: (8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0),
    1.0e-4: (11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1),
    1.0e-5: (15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1),
    1.0e-6: (18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2),
}
#: Medium/high-altitude scale length [ft] (MIL-F-8785C 3.7.2.1).
HIGH_ALTITUDE_L_FT = {"dryden": 1750.0, "von_karman": 2500.0}
LOW_ALTITUDE_FT = 1000.0
HIGH_ALTITUDE_FT = 2000.0
MIN_ALTITUDE_FT = 10.0


@dataclass(frozen=True)
class TurbulenceScales:
    """RMS intensities [m/s] and scale lengths [m] of the three gust velocity components."""

    sigma_u_mps: float
    sigma_v_mps: float
    sigma_w_mps: float
    length_u_m: float
    length_v_m: float
    length_w_m: float

    def __post_init__(self) -> None:
        for name in ("sigma_u_mps", "sigma_v_mps", "sigma_w_mps"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0.0):
                raise ValueError(f"TurbulenceScales.{name} must be finite and >= 0, got {v!r}")
        for name in ("length_u_m", "length_v_m", "length_w_m"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"TurbulenceScales.{name} must be finite and > 0, got {v!r}")


def _low_altitude_ft(h_ft: float, w20_ftps: float) -> tuple[float, float, float, float]:
    """(sigma_u = sigma_v, sigma_w [ft/s], L_u = L_v, L_w [ft]) of MIL-F-8785C 3.7.2.3."""
    h = max(h_ft, MIN_ALTITUDE_FT)
    k = 0.177 + 0.000823 * h
    sigma_w = 0.1 * w20_ftps
    return sigma_w / k**0.4, sigma_w, h / k**1.2, h


def high_altitude_sigma_mps(altitude_m: float, exceedance: float) -> float:
    """sigma [m/s] of MIL-F-8785C Fig. 7 at ``altitude_m`` [m] for a probability of exceedance
    that the table holds (10^-1 ... 10^-6, 2 10^-1); linear in altitude, constant outside the
    table's altitudes."""
    if exceedance not in POE_SIGMA_FTPS:
        raise ValueError(
            f"probability of exceedance {exceedance!r} is not one of "
            f"{', '.join(f'{p:g}' for p in POE_SIGMA_FTPS)}"
        )
    h_ft = altitude_m / FT_M
    return float(np.interp(h_ft, POE_ALTITUDE_FT, POE_SIGMA_FTPS[exceedance])) * FT_M


def mil_f_8785c_scales(
    altitude_m: float,
    severity: str = "light",
    model: str = "dryden",
    w20_mps: float | None = None,
    exceedance: float | None = None,
) -> TurbulenceScales:
    """Intensities and scale lengths at ``altitude_m`` [m] above ground (module docstring).

    Parameters
    ----------
    altitude_m : float       height above ground [m] (>= 0; below 10 ft the 10 ft values)
    severity : str           ``light`` | ``moderate`` | ``severe``
    model : str              ``dryden`` | ``von_karman`` (only the high-altitude L differs)
    w20_mps : float, opt.    wind speed at 20 ft [m/s] in place of the severity's W20
    exceedance : float, opt. probability of exceedance in place of the severity's
    """
    if severity not in SEVERITIES:
        raise ValueError(f"turbulence severity {severity!r} is not one of {', '.join(SEVERITIES)}")
    if model not in MODELS:
        raise ValueError(f"turbulence model {model!r} is not one of {', '.join(MODELS)}")
    if not (math.isfinite(altitude_m) and altitude_m >= 0.0):
        raise ValueError(f"altitude above ground must be finite and >= 0 m, got {altitude_m!r}")
    w20 = W20_KT[severity] * KNOT_MPS if w20_mps is None else w20_mps
    if not (math.isfinite(w20) and w20 >= 0.0):
        raise ValueError(f"w20_mps must be finite and >= 0 m/s, got {w20_mps!r}")
    p = EXCEEDANCE[severity] if exceedance is None else exceedance
    if p not in POE_SIGMA_FTPS:
        raise ValueError(
            f"probability of exceedance {p!r} is not one of "
            f"{', '.join(f'{q:g}' for q in POE_SIGMA_FTPS)}"
        )
    h_ft = altitude_m / FT_M
    w20_ftps = w20 / FT_M

    def high(h: float) -> tuple[float, float, float, float]:
        s = high_altitude_sigma_mps(h * FT_M, p) / FT_M
        length = HIGH_ALTITUDE_L_FT[model]
        return s, s, length, length

    if h_ft <= LOW_ALTITUDE_FT:
        s_uv, s_w, l_uv, l_w = _low_altitude_ft(h_ft, w20_ftps)
    elif h_ft >= HIGH_ALTITUDE_FT:
        s_uv, s_w, l_uv, l_w = high(h_ft)
    else:
        f = (h_ft - LOW_ALTITUDE_FT) / (HIGH_ALTITUDE_FT - LOW_ALTITUDE_FT)
        lo = _low_altitude_ft(LOW_ALTITUDE_FT, w20_ftps)
        hi = high(HIGH_ALTITUDE_FT)
        s_uv, s_w, l_uv, l_w = (a + f * (b - a) for a, b in zip(lo, hi, strict=True))
    return TurbulenceScales(
        sigma_u_mps=s_uv * FT_M,
        sigma_v_mps=s_uv * FT_M,
        sigma_w_mps=s_w * FT_M,
        length_u_m=l_uv * FT_M,
        length_v_m=l_uv * FT_M,
        length_w_m=l_w * FT_M,
    )
