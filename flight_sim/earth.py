"""The Earth's shape and rotation: WGS-84, geodetic ↔ ECEF, the local NED frame.

Frames (docs/earth.md):

* ``ecef``: Earth-centred, Earth-fixed; x through latitude 0, longitude 0; z through the north pole
  (the rotation axis); y completes the right-handed set (through 0°, 90° E).  It rotates with the
  Earth at ``omega_radps`` about z relative to the inertial frame ``eci``.
* ``eci``: Earth-centred inertial, coincident with ``ecef`` at t = 0 (the NESC check cases'
  convention, NASA/TM-2015-218675): ``r_eci = R3(-ω t) r_ecef``.
* ``ned``: local geodetic north-east-down at a point: z along the inward ellipsoid normal (geodetic
  latitude φ), x north, y east.  Over a flat Earth (``flight_sim.frames``) it is the world frame.

Geodetic coordinates: latitude φ (geodetic, positive north), longitude λ (positive east), height h
above the ellipsoid along its normal [m].  All angles in radians.

Sources: NIMA TR8350.2, "Department of Defense World Geodetic System 1984", 3rd ed., amendment 2
(2004), Tables 3.1 and 3.3 (defining and derived constants); the forward conversion is that of
IOGP/EPSG Guidance Note 7-2 (method 9602); the inverse is Heikkinen's closed form (M. Heikkinen,
"Geschlossene Formeln zur Berechnung räumlicher geodätischer Koordinaten aus rechtwinkligen
Koordinaten", Z. Vermess. 107, 1982), in the arrangement of J. Zhu, "Conversion of Earth-centered
Earth-fixed coordinates to geodetic coordinates", IEEE Trans. Aerosp. Electron. Syst. 30(3), 1994.
It is exact (no iteration); its error is round-off, below 1e-14 rad and 1e-8 m (1e-7 m at 10,000
km) for heights from -10 km to 10,000 km (``test/unit/test_earth.py``: round trips), and it holds
for every point more than ~45 km from the Earth's centre (where its intermediate G = p² + (1 − e²)
z² − e² (a² − b²) stays positive).
"""

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from flight_sim.frames import rot2, rot3
from flight_sim.jit import jit

#: WGS-84 semi-major axis a [m] (TR8350.2, Table 3.1, defining parameter).
WGS84_A_M = 6_378_137.0
#: WGS-84 inverse flattening 1/f [-] (TR8350.2, Table 3.1).
WGS84_INV_F_ND = 298.257223563
#: WGS-84 angular velocity of the Earth ω_E [rad/s] (TR8350.2, Table 3.1; the NESC cases use
#: 0.004178073 deg/s = 7.2921151e-5 rad/s, the same value to its printed digits).
WGS84_OMEGA_RADPS = 7.292115e-5
#: WGS-84 Earth's gravitational constant GM (atmosphere included) [m^3/s^2] (TR8350.2, Table 3.1).
#: The NESC case-1 data (Atmos_01_sim_01.csv, ``localGravity_ft_s2`` at t = 0) agree with the J2
#: field of these constants to 1.4e-8 relative (``test/unit/test_gravity.py``).
WGS84_GM_M3PS2 = 3.986004418e14
#: Second zonal harmonic J2 [-] = -sqrt(5) C̄20 with the WGS-84 ellipsoid's (normal field's)
#: C̄20 = -0.484166774985e-3 (TR8350.2 ch. 3): 1.08262982e-3, the value the NESC check cases use
#: (simupy-flight's ``earth_J2_constant``).  EGM96's C̄20 = -0.484165371736e-3 would give
#: 1.0826267e-3.
WGS84_J2_ND = 1.08262982e-3


@dataclass(frozen=True)
class Ellipsoid:
    """An oblate ellipsoid of revolution (a sphere when ``flattening_nd`` is 0).

    Parameters
    ----------
    a_m : float
        Semi-major (equatorial) axis [m], > 0.
    flattening_nd : float
        Flattening f = (a - b) / a [-], in [0, 1).
    """

    a_m: float
    flattening_nd: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.a_m) and self.a_m > 0.0):
            raise ValueError(f"Ellipsoid.a_m must be finite and > 0 m, got {self.a_m!r}")
        if not (math.isfinite(self.flattening_nd) and 0.0 <= self.flattening_nd < 1.0):
            raise ValueError(
                f"Ellipsoid.flattening_nd must be in [0, 1), got {self.flattening_nd!r}"
            )

    @property
    def b_m(self) -> float:
        """Semi-minor (polar) axis b = a (1 - f) [m]."""
        return self.a_m * (1.0 - self.flattening_nd)

    @property
    def e2_nd(self) -> float:
        """First eccentricity squared e² = f (2 - f) [-]."""
        return self.flattening_nd * (2.0 - self.flattening_nd)

    @property
    def ep2_nd(self) -> float:
        """Second eccentricity squared e'² = (a² - b²) / b² [-]."""
        b = self.b_m
        return (self.a_m**2 - b**2) / b**2

    def prime_vertical_radius_m(self, lat_rad: float) -> float:
        """Radius of curvature in the prime vertical N(φ) = a / sqrt(1 - e² sin²φ) [m]
        (TR8350.2, ch. 4)."""
        return self.a_m / math.sqrt(1.0 - self.e2_nd * math.sin(lat_rad) ** 2)

    def meridian_radius_m(self, lat_rad: float) -> float:
        """Radius of curvature in the meridian M(φ) = a (1 - e²) / (1 - e² sin²φ)^1.5 [m]."""
        e2 = self.e2_nd
        return self.a_m * (1.0 - e2) / (1.0 - e2 * math.sin(lat_rad) ** 2) ** 1.5


#: The WGS-84 ellipsoid.
WGS84 = Ellipsoid(WGS84_A_M, 1.0 / WGS84_INV_F_ND)


def sphere(radius_m: float = WGS84_A_M) -> Ellipsoid:
    """A spherical Earth of radius ``radius_m`` [m] (the NESC cases 4 and 5 use a = 6378137 m)."""
    return Ellipsoid(radius_m, 0.0)


def ecef_from_geodetic(
    lat_rad: float, lon_rad: float, h_m: float, ellipsoid: Ellipsoid = WGS84
) -> npt.NDArray[np.float64]:
    """ECEF position [m], shape (3,), of a geodetic point (IOGP/EPSG GN 7-2, method 9602).

    x = (N + h) cos φ cos λ, y = (N + h) cos φ sin λ, z = (N (1 - e²) + h) sin φ.
    """
    n = ellipsoid.prime_vertical_radius_m(lat_rad)
    cos_lat = math.cos(lat_rad)
    return np.array(
        [
            (n + h_m) * cos_lat * math.cos(lon_rad),
            (n + h_m) * cos_lat * math.sin(lon_rad),
            (n * (1.0 - ellipsoid.e2_nd) + h_m) * math.sin(lat_rad),
        ]
    )


#: Below this distance from the Earth's centre [m] Heikkinen's form is not valid (G ≤ 0 near the
#: centre; 45 km > sqrt(e² (a² - b²)) ≈ 43 km for WGS-84).
MIN_RADIUS_M = 45_000.0


def geodetic_from_ecef(
    r_ecef_m: npt.ArrayLike, ellipsoid: Ellipsoid = WGS84
) -> tuple[float, float, float]:
    """Geodetic (latitude [rad], longitude [rad], height [m]) of an ECEF position [m], shape (3,).

    Heikkinen's closed form (Zhu 1994; module docstring): exact up to round-off.
    Longitude in (-π, π]; on the polar axis it is 0.

    Raises
    ------
    ValueError
        If the point is not finite or lies within ``MIN_RADIUS_M`` of the centre.
    """
    x, y, z = (float(c) for c in np.asarray(r_ecef_m, dtype=float))
    if not all(math.isfinite(c) for c in (x, y, z)):
        raise ValueError(f"geodetic_from_ecef: position not finite: {(x, y, z)!r}")
    if math.sqrt(x * x + y * y + z * z) < MIN_RADIUS_M:
        raise ValueError(
            f"geodetic_from_ecef: position {(x, y, z)!r} m lies within {MIN_RADIUS_M} m of the"
            " Earth's centre"
        )
    return heikkinen(x, y, z, ellipsoid.a_m, ellipsoid.b_m, ellipsoid.e2_nd, ellipsoid.ep2_nd)


def heikkinen_py(
    x: float, y: float, z: float, a: float, b: float, e2: float, ep2: float
) -> tuple[float, float, float]:
    """Geodetic (latitude [rad], longitude [rad], height [m]) of the ECEF point (x, y, z) [m] on
    the ellipsoid of axes ``a``, ``b`` [m], eccentricities squared ``e2``, ``ep2`` [-].

    Heikkinen's closed form (module docstring); no checks (:func:`geodetic_from_ecef` checks):
    the one copy that the Python API and the compiled round-Earth step
    (:mod:`flight_sim.round_earth_kernels`) both run.
    """
    p2 = x * x + y * y
    p = math.sqrt(p2)
    f_ = 54.0 * b * b * z * z
    g = p2 + (1.0 - e2) * z * z - e2 * (a * a - b * b)
    c = e2 * e2 * f_ * p2 / g**3
    s = (1.0 + c + math.sqrt(c * c + 2.0 * c)) ** (1.0 / 3.0)
    k = s + 1.0 + 1.0 / s
    big_p = f_ / (3.0 * k * k * g * g)
    q = math.sqrt(1.0 + 2.0 * e2 * e2 * big_p)
    r0_sq = (
        0.5 * a * a * (1.0 + 1.0 / q)
        - big_p * (1.0 - e2) * z * z / (q * (1.0 + q))
        - 0.5 * big_p * p2
    )
    r0 = -big_p * e2 * p / (1.0 + q) + math.sqrt(max(r0_sq, 0.0))
    dp = p - e2 * r0
    u = math.sqrt(dp * dp + z * z)
    v = math.sqrt(dp * dp + (1.0 - e2) * z * z)
    z0 = b * b * z / (a * v)
    h = u * (1.0 - b * b / (a * v))
    lat = math.atan2(z + ep2 * z0, p)
    lon = math.atan2(y, x) if p > 0.0 else 0.0
    return lat, lon, h


#: Compiled :func:`heikkinen_py` (numba, cached; the function itself without numba).
heikkinen = jit(heikkinen_py, inline=True)


def dcm_ned_from_ecef(lat_rad: float, lon_rad: float) -> npt.NDArray[np.float64]:
    """Rotation matrix C_ned_ecef, shape (3, 3): ECEF components → local NED components.

    ``C = R2(-φ - π/2) R3(λ)`` (Stevens, Lewis & Johnson, "Aircraft Control and Simulation",
    3rd ed., ch. 1, with geodetic latitude):

        [[-sinφ cosλ, -sinφ sinλ,  cosφ],
         [   -sinλ,       cosλ,      0 ],
         [-cosφ cosλ, -cosφ sinλ, -sinφ]]
    """
    return rot2(-lat_rad - 0.5 * math.pi) @ rot3(lon_rad)


def dcm_ecef_from_eci(
    t_s: float, omega_radps: float = WGS84_OMEGA_RADPS
) -> npt.NDArray[np.float64]:
    """Rotation matrix C_ecef_eci, shape (3, 3), at time t [s]: ``R3(ω t)``.

    ECI coincides with ECEF at t = 0; ``omega_radps`` [rad/s] about z."""
    return rot3(omega_radps * t_s)


def geodetic_from_flat_ned(
    origin_lat_rad: float,
    origin_lon_rad: float,
    pos_ned_m: npt.NDArray[np.float64],
    ellipsoid: Ellipsoid = WGS84,
) -> tuple[float, float, float]:
    """(lat [rad], lon [rad], h [m]) of a flat-Earth NED position (the first three entries of
    ``pos_ned_m`` [m]; a whole flat state may be passed) whose origin is at (origin_lat,
    origin_lon) on the ellipsoid, h = 0 there.

    The flat frame is laid tangent to the ellipsoid at the origin: lat = lat0 + x_n / M(lat0),
    lon = lon0 + y_e / (N(lat0) cos lat0) (wrapped to [-π, π]), h = −z_d, with the meridian and
    prime-vertical radii M, N (:class:`Ellipsoid`).  The flat Earth's own approximation, exact at
    the origin; it keeps h equal to the flat simulation's altitude, so that baro and GNSS agree (a
    tangent-plane projection would put h d²/2R above it: 18 m after 15 km).  Used for the flat
    simulation's ``truth/navsat`` and by its GNSS model (flight_sim.sensors)."""
    m = ellipsoid.meridian_radius_m(origin_lat_rad)
    # the cosine is floored so that an origin at a pole gives a finite (meaningless) longitude
    cos_lat = max(math.cos(origin_lat_rad), 1e-12)
    n_cos = ellipsoid.prime_vertical_radius_m(origin_lat_rad) * cos_lat
    lat = origin_lat_rad + float(pos_ned_m[0]) / m
    lon = origin_lon_rad + float(pos_ned_m[1]) / n_cos
    return lat, math.remainder(lon, 2.0 * math.pi), -float(pos_ned_m[2])


def flat_ned_from_geodetic(
    origin_lat_rad: float,
    origin_lon_rad: float,
    lat_rad: float,
    lon_rad: float,
    h_m: float,
    ellipsoid: Ellipsoid = WGS84,
) -> tuple[float, float, float]:
    """The inverse of :func:`geodetic_from_flat_ned`: flat-Earth NED position [m] of a geodetic
    point (lat, lon [rad], h [m]); the longitude difference is taken across ±π."""
    m = ellipsoid.meridian_radius_m(origin_lat_rad)
    n = ellipsoid.prime_vertical_radius_m(origin_lat_rad)
    dlon = math.remainder(lon_rad - origin_lon_rad, 2.0 * math.pi)
    return (lat_rad - origin_lat_rad) * m, dlon * n * math.cos(origin_lat_rad), -h_m
