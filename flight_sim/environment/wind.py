"""Wind: steady wind with a boundary-layer shear profile, discrete 1-cosine gusts and continuous
turbulence, added up into the wind the plant hooks ask for.

Frames and signs: wind is the velocity of the air mass over ground, NED [m/s] (the direction the
air moves *to*; ``V_air = V - W``).  Height above ground h = -z_d [m] (flat Earth, ground at
z_d = 0).

Shear (profile factor f(h) applied to the horizontal steady wind given at the reference height):

* logarithmic, MIL-F-8785C 3.7.2.3 (MIL-HDBK-1797 Appendix A 4.9.3):
  ``u(h) = u_ref ln(h / z0) / ln(h_ref / z0)``, h_ref = 20 ft, z0 = 0.15 ft for Category C flight
  phases (terminal: take-off, approach, landing) and 2.0 ft otherwise; 0 for h <= z0;
* power law (the wind-engineering form, e.g. IEC 61400-1 6.3.1.2 with alpha = 0.2; alpha = 1/7
  over open country): ``u(h) = u_ref (h / h_ref)^alpha``; 0 for h <= 0.

Discrete gust, MIL-F-8785C 3.7.3 (MIL-HDBK-1797 Appendix A 4.9.4), along the distance x [m]
flown into it: ``v = (V_m / 2)(1 - cos(pi x / d_m))``; the full gust (``shape="full"``, the
form of the brief and of FAR 25.341's tuned gust with d_m the gradient distance H) over
0 <= x <= 2 d_m and 0 outside; the ramp (``shape="ramp"``, MIL-F-8785C Fig. 8) holds V_m for
x > d_m.  x = airspeed (t - t_start): the gust is frozen in the air mass and met at the current
airspeed.

Turbulence (:class:`flight_sim.environment.turbulence.TurbulenceField`) is given in the turbulence
frame; :meth:`WindModel.wind_ned_mps` turns it into NED with the body DCM when one is given (the
MIL-F-8785C medium/high-altitude convention: u_g, v_g, w_g along the body axes), else with the
mean-wind frame (x along the horizontal mean wind at the vehicle, north in calm air; y 90 deg to
its right; z down: the low-altitude convention of MIL-F-8785C 3.7.2.3).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from flight_sim.constants import FT_M
from flight_sim.environment.turbulence import TurbulenceField

_F64 = npt.NDArray[np.float64]

SHEAR_MODELS = ("none", "log", "power")
GUST_SHAPES = ("full", "ramp")
#: MIL-F-8785C's reference height and roughness lengths [m].
H_REF_20FT_M = 20.0 * FT_M
Z0_CATEGORY_C_M = 0.15 * FT_M
Z0_OTHER_M = 2.0 * FT_M


def _finite(name: str, value: float, positive: bool = False) -> None:
    if not math.isfinite(value) or (positive and value <= 0.0):
        raise ValueError(f"{name} must be finite{' and > 0' if positive else ''}, got {value!r}")


@dataclass(frozen=True)
class ShearProfile:
    """Boundary-layer profile factor f(h) (module docstring): ``log`` (``z0_m``) or ``power``
    (``exponent``), 1 at ``h_ref_m``; ``none`` is 1 everywhere."""

    model: str = "none"
    h_ref_m: float = H_REF_20FT_M
    z0_m: float = Z0_OTHER_M
    exponent: float = 1.0 / 7.0

    def __post_init__(self) -> None:
        if self.model not in SHEAR_MODELS:
            raise ValueError(f"shear model {self.model!r} is not one of {', '.join(SHEAR_MODELS)}")
        _finite("shear h_ref_m", self.h_ref_m, positive=True)
        _finite("shear z0_m", self.z0_m, positive=True)
        _finite("shear exponent", self.exponent)
        if self.model == "log" and self.z0_m >= self.h_ref_m:
            raise ValueError(f"shear z0_m {self.z0_m!r} must be below h_ref_m {self.h_ref_m!r}")
        if self.model == "power" and not 0.0 <= self.exponent <= 1.0:
            raise ValueError(f"shear exponent must be in [0, 1], got {self.exponent!r}")

    def factor(self, height_m: float) -> float:
        """u(h) / u_ref at ``height_m`` [m] above ground."""
        if self.model == "none":
            return 1.0
        if self.model == "log":
            if height_m <= self.z0_m:
                return 0.0
            return math.log(height_m / self.z0_m) / math.log(self.h_ref_m / self.z0_m)
        return 0.0 if height_m <= 0.0 else (height_m / self.h_ref_m) ** self.exponent


@dataclass(frozen=True)
class OneMinusCosineGust:
    """A discrete gust (module docstring): amplitude V_m as a NED vector [m/s], length d_m [m]
    (half the full gust; the ramp's rise), met at ``start_s`` [s]."""

    amplitude_ned_mps: tuple[float, float, float]
    length_m: float
    start_s: float = 0.0
    shape: str = "full"

    def __post_init__(self) -> None:
        amp = tuple(float(v) for v in self.amplitude_ned_mps)
        if len(amp) != 3 or not all(math.isfinite(v) for v in amp):
            raise ValueError(f"gust amplitude must be 3 finite numbers [m/s], got {amp!r}")
        object.__setattr__(self, "amplitude_ned_mps", amp)
        _finite("gust length_m", self.length_m, positive=True)
        _finite("gust start_s", self.start_s)
        if self.shape not in GUST_SHAPES:
            raise ValueError(f"gust shape {self.shape!r} is not one of {', '.join(GUST_SHAPES)}")

    def profile(self, distance_m: float) -> float:
        """v / V_m at ``distance_m`` [m] into the gust."""
        d = self.length_m
        if distance_m <= 0.0:
            return 0.0
        if self.shape == "ramp" and distance_m >= d:
            return 1.0
        if distance_m >= 2.0 * d:
            return 0.0
        return 0.5 * (1.0 - math.cos(math.pi * distance_m / d))

    def wind_ned_mps(self, t_s: float, airspeed_mps: float) -> _F64:
        """The gust's wind, NED [m/s] (3,), at ``t_s`` [s] met at ``airspeed_mps`` [m/s]."""
        f = self.profile(airspeed_mps * (t_s - self.start_s))
        return np.array(self.amplitude_ned_mps) * f


def mean_wind_frame_dcm(mean_wind_ned_mps: _F64) -> _F64:
    """DCM (3, 3) from the mean-wind turbulence frame to NED (module docstring)."""
    n, e = float(mean_wind_ned_mps[0]), float(mean_wind_ned_mps[1])
    psi = math.atan2(e, n) if math.hypot(n, e) > 0.0 else 0.0
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class WindModel:
    """Steady wind, shear, gusts and turbulence together (module docstring).

    Parameters
    ----------
    steady_ned_mps : array (3,)   wind at the reference height, NED [m/s] (the shear scales its
                                  horizontal part; the vertical part is kept as given)
    shear : ShearProfile
    gusts : sequence of OneMinusCosineGust
    turbulence : TurbulenceField or None
    """

    def __init__(
        self,
        steady_ned_mps: npt.ArrayLike = (0.0, 0.0, 0.0),
        shear: ShearProfile | None = None,
        gusts: Sequence[OneMinusCosineGust] = (),
        turbulence: TurbulenceField | None = None,
    ) -> None:
        w = np.array(steady_ned_mps, dtype=float)
        if w.shape != (3,) or not np.all(np.isfinite(w)):
            raise ValueError(f"steady wind must be 3 finite numbers [m/s], got {steady_ned_mps!r}")
        self.steady_ned_mps = w
        self.shear = shear or ShearProfile()
        self.gusts = tuple(gusts)
        self.turbulence = turbulence

    def mean_wind_ned_mps(self, height_m: float) -> _F64:
        """Steady wind with the shear factor at ``height_m`` [m] above ground, NED [m/s] (3,)."""
        out = self.steady_ned_mps.copy()
        out[:2] *= self.shear.factor(height_m)
        return out

    def wind_ned_mps(
        self,
        t_s: float,
        position_ned_m: npt.ArrayLike,
        airspeed_mps: float,
        dcm_ned_from_frd: _F64 | None = None,
    ) -> _F64:
        """The wind at the vehicle, NED [m/s] (3,): mean wind + gusts + turbulence.

        ``position_ned_m`` (3,) [m] gives the height (-z_d); ``airspeed_mps`` [m/s] drives the
        gusts and the turbulence filters; ``dcm_ned_from_frd`` (3, 3), when given, resolves the
        turbulence from body axes (else from the mean-wind frame)."""
        pos = np.asarray(position_ned_m, dtype=float)
        height = -float(pos[2])
        mean = self.mean_wind_ned_mps(height)
        out = mean.copy()
        for g in self.gusts:
            out += g.wind_ned_mps(t_s, airspeed_mps)
        if self.turbulence is not None:
            gust = self.turbulence.gust_velocity_mps(t_s, height, airspeed_mps)
            dcm = mean_wind_frame_dcm(mean) if dcm_ned_from_frd is None else dcm_ned_from_frd
            out += dcm @ gust
        return out

    def gust_rates_frd_radps(
        self, t_s: float, position_ned_m: npt.ArrayLike, airspeed_mps: float
    ) -> _F64:
        """Turbulence angular rates (p_g, q_g, r_g), FRD [rad/s] (3,); zero without turbulence."""
        if self.turbulence is None:
            return np.zeros(3)
        height = -float(np.asarray(position_ned_m, dtype=float)[2])
        return self.turbulence.gust_rates_frd_radps(t_s, height, airspeed_mps)
