"""The sensor models: pure numpy functions of (truth, sample index, seed); SI units, frames named.
Size: six small models that share the error pipeline (scale, offset, noise, saturation,
quantization) and the draw scheme; one file keeps the pipeline in one place.

Every model's sample n (taken at t_n = n / rate) is a pure function of the truth at t_n, the seed
and n (:mod:`flight_sim.sensors.draws`); the IMU's bias random walk is the sum of the walk's draws
up to n, caught up in blocks when samples were skipped.  Error pipeline, per axis (the order real
parts apply it: the sensing element, then the converter):

    y = Q(sat((I + S + M) x + b + σ n))

with S = diag of the scale-factor errors, M the off-diagonal axis misalignments (small angles),
b the offset (a turn-on bias plus, for the IMU, a random walk), σ n the white noise, sat a clip
to ±range and Q rounding to the quantization step.  White noise given as a one-sided density D
(datasheets: °/s/√Hz, µg/√Hz) is sampled at σ = D sqrt(rate / 2), the noise of a signal band-
limited to the output's Nyquist frequency (an ADIS16470 at 100 Hz averages its 2 kHz samples).
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

from flight_sim import earth
from flight_sim.atmosphere import us76_scalar
from flight_sim.constants import (
    EARTH_RADIUS_US76_M,
    G0_MPS2,
    GAMMA_AIR_ND,
    P0_SL_PA,
    US76_MAX_ALTITUDE_M,
    US76_MIN_ALTITUDE_M,
)
from flight_sim.kernels import quat_dcm_frd_from_ned_py
from flight_sim.sensors.draws import Draws, constants

Vec = npt.NDArray[np.float64]


class SensorModel(Protocol):
    """The contract of a sensor model (test/unit/test_sensors.py checks every one of
    :data:`flight_sim.sensors.suite.MODELS`): built from its settings ``p`` (the sensor's
    :mod:`flight_sim.sensors.declarations` group, SI) and the run's seed; ``measure(n, *truth)``
    is a pure function of (seed, n, truth) for each sample index n >= 0 (the IMU's random walk
    included), the truth arguments in SI and the frames its docstring names."""

    p: dict

    def __init__(self, p: dict, seed: int) -> None: ...

    def measure(self, n: int, *truth: Any) -> Any: ...


# Stream numbers (one per sensor and purpose; never reuse one).
_IMU_NOISE, _IMU_WALK, _IMU_CONST = 10, 11, 12
_GNSS_NOISE = 20
_BARO_NOISE, _BARO_CONST = 30, 31
_PITOT_NOISE, _PITOT_CONST = 40, 41
_MAG_NOISE, _MAG_CONST = 50, 51
_VANES_NOISE, _VANES_CONST = 60, 61


def _error_matrix(scale: Vec, misalign: Vec) -> Vec:
    """I + diag(scale) + off-diagonal misalignments (xy, xz, yx, yz, zx, zy) [-]."""
    m = np.eye(3) + np.diag(scale)
    m[0, 1], m[0, 2], m[1, 0], m[1, 2], m[2, 0], m[2, 1] = misalign
    return m


def white_sigma(density: float, rate_hz: float) -> float:
    """Per-sample σ of white noise of one-sided density ``density`` [unit/√Hz] sampled at
    ``rate_hz``, band-limited to the Nyquist frequency: σ = density sqrt(rate / 2)."""
    return density * math.sqrt(rate_hz / 2.0)


# ---------------------------------------------------------------------------------------- IMU
class ImuModel:
    """Gyro and accelerometer, FRD axes: ``measure(n, omega_frd_radps, f_frd_mps2)`` ->
    (gyro [rad/s], accel [m/s²], specific force: level flight reads f_z ≈ −g in FRD).

    ``p``: the :data:`flight_sim.sensors.declarations.IMU` values (dict, SI)."""

    def __init__(self, p: dict, seed: int) -> None:
        self.p = p
        c = constants(seed, _IMU_CONST, 24)
        self.m_gyro = _error_matrix(
            c[6:9] * p["gyro_scale_sigma_nd"], c[12:18] * p["gyro_misalign_sigma_rad"]
        )
        self.m_accel = _error_matrix(
            c[9:12] * p["accel_scale_sigma_nd"], c[18:24] * p["accel_misalign_sigma_rad"]
        )
        self.bias0 = np.concatenate(
            (c[0:3] * p["gyro_bias_sigma_radps"], c[3:6] * p["accel_bias_sigma_mps2"])
        )
        rate = p["rate_hz"]
        self.sigma = np.array(
            [white_sigma(p["gyro_noise_density_radps_rthz"], rate)] * 3
            + [white_sigma(p["accel_noise_density_mps2_rthz"], rate)] * 3
        )
        dt = 1.0 / rate
        self.walk_sigma = np.array(
            [p["gyro_bias_walk_radps_rts"] * math.sqrt(dt)] * 3
            + [p["accel_bias_walk_mps2_rts"] * math.sqrt(dt)] * 3
        )
        self._noise = Draws(seed, _IMU_NOISE, 6)
        self._walk = Draws(seed, _IMU_WALK, 6)
        self._m_gyro = self.m_gyro.ravel().tolist()
        self._m_accel = self.m_accel.ravel().tolist()
        self._sigma = self.sigma.tolist()
        self._n = 0
        self._bias = self.bias0.copy()

    def bias_at(self, n: int) -> Vec:
        """The bias (gyro [rad/s] ×3, accel [m/s²] ×3) of sample n: b_n = b_0 + K sqrt(dt) Σ_{i<n}
        w_i (:meth:`flight_sim.sensors.draws.Draws.prefix_sum`: the same bits whether the samples
        before n were measured or not)."""
        if n != self._n:
            self._bias = self.bias0 + self.walk_sigma * self._walk.prefix_sum(n)
            self._n = n
        return self._bias

    def measure(self, n: int, omega_frd_radps: Vec, f_frd_mps2: Vec) -> tuple[Vec, Vec]:
        p = self.p
        b = self.bias_at(n).tolist()
        z = self._noise.row(n).tolist()
        s = self._sigma
        g = _apply(self._m_gyro, omega_frd_radps, b, z, s, 0)
        a = _apply(self._m_accel, f_frd_mps2, b, z, s, 3)
        g = _sat_quant(g, p["gyro_range_radps"], p["gyro_lsb_radps"])
        a = _sat_quant(a, p["accel_range_mps2"], p["accel_lsb_mps2"])
        return np.array(g), np.array(a)


def _apply(m, x, b, z, s, k):
    """(I + S + M) x + b + σ z for axes k..k+2 of b, z, σ, in floats (numpy's per-call cost on
    3-vectors is ten times the arithmetic)."""
    x0, x1, x2 = float(x[0]), float(x[1]), float(x[2])
    return [
        m[3 * i] * x0 + m[3 * i + 1] * x1 + m[3 * i + 2] * x2 + b[k + i] + s[k + i] * z[k + i]
        for i in range(3)
    ]


def _sat_quant(y, limit, lsb):
    """Clip to ±limit, then round to the step ``lsb`` (0: no rounding)."""
    y = [min(max(v, -limit), limit) for v in y]
    return [round(v / lsb) * lsb for v in y] if lsb > 0.0 else y


# ---------------------------------------------------------------------------------------- GNSS
class GnssModel:
    """``measure(n, lat_rad, lon_rad, h_m, v_ned_mps)`` -> (lat, lon, h, v_ned): position errors
    north/east σ_h and down σ_v [m], velocity σ_vel per NED axis [m/s], white at the fix rate.
    Works from the truth geodetic position, whether a round-Earth plant gives it or
    :func:`flight_sim.earth.geodetic_from_flat_ned` makes it from the flat-Earth state."""

    def __init__(self, p: dict, seed: int) -> None:
        self.p = p
        self.sigma = np.array(
            [p["horizontal_sigma_m"]] * 2 + [p["vertical_sigma_m"]] + [p["velocity_sigma_mps"]] * 3
        )
        self._noise = Draws(seed, _GNSS_NOISE, 6)

    def measure(
        self, n: int, lat_rad: float, lon_rad: float, h_m: float, v_ned_mps: Vec
    ) -> tuple[float, float, float, Vec]:
        e = self.sigma * self._noise.row(n)
        wgs = earth.WGS84
        lat = lat_rad + e[0] / (wgs.meridian_radius_m(lat_rad) + h_m)
        lon = lon_rad + e[1] / ((wgs.prime_vertical_radius_m(lat_rad) + h_m) * math.cos(lat_rad))
        return lat, lon, h_m - e[2], np.asarray(v_ned_mps, dtype=float) + e[3:]


# ------------------------------------------------------------------------- barometer, pitot
class BaroModel:
    """Static pressure ``measure(n, p_pa) -> p [Pa]``: offset (per run), noise, saturation to
    [min_pa, max_pa], quantization."""

    def __init__(self, p: dict, seed: int) -> None:
        self.p = p
        self.offset_pa = float(constants(seed, _BARO_CONST, 1)[0]) * p["offset_sigma_pa"]
        self._noise = Draws(seed, _BARO_NOISE, 1)

    def measure(self, n: int, p_pa: float) -> float:
        p = self.p
        y = p_pa + self.offset_pa + p["noise_sigma_pa"] * float(self._noise.row(n)[0])
        y = min(max(y, p["min_pa"]), p["max_pa"])
        return round(y / p["lsb_pa"]) * p["lsb_pa"] if p["lsb_pa"] > 0.0 else y


def impact_pressure_pa(p_static_pa: float, mach: float, gamma: float = GAMMA_AIR_ND) -> float:
    """Pitot impact pressure q_c = p_t − p [Pa] at Mach ``mach``: subsonic isentropic
    p_t/p = (1 + (γ−1)/2 M²)^(γ/(γ−1)); supersonic, the total pressure behind the normal shock at
    the probe (Rayleigh pitot formula, NACA Report 1135 eq. 100)."""
    m2 = mach * mach
    if mach <= 1.0:
        ratio = (1.0 + 0.5 * (gamma - 1.0) * m2) ** (gamma / (gamma - 1.0))
    else:
        ratio = ((gamma + 1.0) * m2 / 2.0) ** (gamma / (gamma - 1.0)) * (
            (gamma + 1.0) / (2.0 * gamma * m2 - (gamma - 1.0))
        ) ** (1.0 / (gamma - 1.0))
    return p_static_pa * (ratio - 1.0)


def mach_from_impact_pressure(
    qc_pa: float, p_static_pa: float, gamma: float = GAMMA_AIR_ND
) -> float:
    """Subsonic inverse of :func:`impact_pressure_pa`: M = sqrt(2/(γ−1) ((q_c/p + 1)^((γ−1)/γ) −
    1)); 0 for q_c ≤ 0."""
    if qc_pa <= 0.0:
        return 0.0
    return math.sqrt(
        2.0 / (gamma - 1.0) * ((qc_pa / p_static_pa + 1.0) ** ((gamma - 1.0) / gamma) - 1.0)
    )


class PitotModel:
    """Differential pressure ``measure(n, qc_pa) -> q_c [Pa]`` (positive: pitot above static):
    offset (per run), noise, saturation ±range_pa, quantization (the MS4525DO's 14-bit counts
    over 80 % of the span)."""

    def __init__(self, p: dict, seed: int) -> None:
        self.p = p
        self.offset_pa = float(constants(seed, _PITOT_CONST, 1)[0]) * p["offset_sigma_pa"]
        self._noise = Draws(seed, _PITOT_NOISE, 1)

    def measure(self, n: int, qc_pa: float) -> float:
        p = self.p
        y = qc_pa + self.offset_pa + p["noise_sigma_pa"] * float(self._noise.row(n)[0])
        y = min(max(y, -p["range_pa"]), p["range_pa"])
        return round(y / p["lsb_pa"]) * p["lsb_pa"] if p["lsb_pa"] > 0.0 else y


# ---------------------------------------------------------------------------- magnetometer
#: IGRF-13 degree-1 Gauss coefficients for 2020.0 [T] (Alken et al., "International Geomagnetic
#: Reference Field: the thirteenth generation", Earth Planets Space 73:49, 2021, Table 2):
#: g(1,0) = −29404.8 nT, g(1,1) = −1450.9 nT, h(1,1) = 4652.5 nT.  The dipole's moment lies along
#: −(g11, h11, g10) in ECEF.
IGRF13_DIPOLE_T = np.array([-1450.9e-9, 4652.5e-9, -29404.8e-9])
#: The IGRF reference radius a = 6371.2 km.
IGRF_RADIUS_M = 6371.2e3


def dipole_field_ecef_t(r_ecef_m: Vec, g_t: Vec = IGRF13_DIPOLE_T) -> Vec:
    """Centred-dipole flux density [T] in ECEF at ``r_ecef_m``: with the potential
    V = a³ (g·r)/r³ (the n = 1 terms of the IGRF expansion, g = (g11, h11, g10)),
    B = −∇V = (a/r)³ (3 (g·r̂) r̂ − g).  At the north pole B = 2 g10 (a/r)³ ẑ (pointing down),
    at the equator (λ = 0) its z component is −g10 (pointing north)."""
    r = float(np.linalg.norm(r_ecef_m))
    rhat = np.asarray(r_ecef_m, dtype=float) / r
    return (IGRF_RADIUS_M / r) ** 3 * (3.0 * float(g_t @ rhat) * rhat - g_t)


def dipole_field_ned_t(lat_rad: float, lon_rad: float, h_m: float) -> Vec:
    """Centred-dipole flux density [T] in the local NED frame at a geodetic point (WGS-84):
    :func:`dipole_field_ecef_t` rotated by :func:`flight_sim.earth.dcm_ned_from_ecef` (written
    out in floats: this runs every magnetometer sample)."""
    wgs = earth.WGS84
    n = wgs.prime_vertical_radius_m(lat_rad)
    sl, cl = math.sin(lat_rad), math.cos(lat_rad)
    so, co = math.sin(lon_rad), math.cos(lon_rad)
    rx, ry, rz = (n + h_m) * cl * co, (n + h_m) * cl * so, (n * (1.0 - wgs.e2_nd) + h_m) * sl
    r = math.sqrt(rx * rx + ry * ry + rz * rz)
    ux, uy, uz = rx / r, ry / r, rz / r
    gx, gy, gz = (float(c) for c in IGRF13_DIPOLE_T)
    k = (IGRF_RADIUS_M / r) ** 3
    dot3 = 3.0 * (gx * ux + gy * uy + gz * uz)
    bx, by, bz = k * (dot3 * ux - gx), k * (dot3 * uy - gy), k * (dot3 * uz - gz)
    # rows of dcm_ned_from_ecef: north, east, down
    return np.array(
        [
            -sl * co * bx - sl * so * by + cl * bz,
            -so * bx + co * by,
            -cl * co * bx - cl * so * by - sl * bz,
        ]
    )


class MagModel:
    """``measure(n, b_frd_t) -> B_frd [T]``: scale error, offset (per run), noise, saturation,
    quantization."""

    def __init__(self, p: dict, seed: int) -> None:
        self.p = p
        c = constants(seed, _MAG_CONST, 6)
        self.scale = 1.0 + c[:3] * p["scale_sigma_nd"]
        self.offset_t = c[3:] * p["offset_sigma_t"]
        self._noise = Draws(seed, _MAG_NOISE, 3)
        self._scale = self.scale.tolist()
        self._offset = self.offset_t.tolist()

    def measure(self, n: int, b_frd_t: Vec) -> Vec:
        p = self.p
        z = self._noise.row(n).tolist()
        sig = p["noise_sigma_t"]
        y = [self._scale[i] * float(b_frd_t[i]) + self._offset[i] + sig * z[i] for i in range(3)]
        return np.array(_sat_quant(y, p["range_t"], p["lsb_t"]))


def body_field_t(quat_frd_from_ned: Vec, b_ned_t: Vec) -> Vec:
    """The field in FRD of NED components: R_E^B b (:func:`flight_sim.frames.dcm_frd_from_ned`,
    its float kernel)."""
    w, x, y, z = (float(c) for c in quat_frd_from_ned)
    r = quat_dcm_frd_from_ned_py(w, x, y, z)
    b0, b1, b2 = (float(c) for c in b_ned_t)
    return np.array([r[3 * i] * b0 + r[3 * i + 1] * b1 + r[3 * i + 2] * b2 for i in range(3)])


# ------------------------------------------------------------------------------------ vanes
class VanesModel:
    """``measure(n, alpha_rad, beta_rad) -> (α, β) [rad]`` of the vanes (α = atan2(w_a, u_a),
    β = asin(v_a/V_a), positive β: air from the right): offset (per run), noise, stops ±range,
    encoder quantization."""

    def __init__(self, p: dict, seed: int) -> None:
        self.p = p
        self.offset_rad = constants(seed, _VANES_CONST, 2) * p["offset_sigma_rad"]
        self._noise = Draws(seed, _VANES_NOISE, 2)
        self._offset = self.offset_rad.tolist()

    def measure(self, n: int, alpha_rad: float, beta_rad: float) -> tuple[float, float]:
        p = self.p
        z = self._noise.row(n).tolist()
        sig = p["noise_sigma_rad"]
        y = [alpha_rad + self._offset[0] + sig * z[0], beta_rad + self._offset[1] + sig * z[1]]
        a, b = _sat_quant(y, p["range_rad"], p["lsb_rad"])
        return a, b


def pressure_altitude_m(p_pa: float) -> float:
    """Geometric altitude [m] at which the US76 static pressure is ``p_pa`` (Newton on
    dp/dh = −ρ g, g = g0 (r0/(r0 + h))² (US76 eq. 17), from a 7 km scale-height guess; the step
    is below 1e-6 m after at most 5 iterations over −5..86 km); NaN outside the model's range."""
    if not p_pa > 0.0:
        return math.nan
    h = -7000.0 * math.log(p_pa / P0_SL_PA)
    for _ in range(12):
        h = min(max(h, US76_MIN_ALTITUDE_M), US76_MAX_ALTITUDE_M)
        _, p, rho, _ = us76_scalar(h)
        g = G0_MPS2 * (EARTH_RADIUS_US76_M / (EARTH_RADIUS_US76_M + h)) ** 2
        step = (p - p_pa) / (rho * g)
        h += step
        if abs(step) < 1e-6:
            break
    return h if US76_MIN_ALTITUDE_M <= h <= US76_MAX_ALTITUDE_M else math.nan
