"""Any flat plant flown over a round (spherical or WGS-84), rotating or fixed Earth; the Earth
settings record; the geodetic position of a state for ``truth/navsat``.

:class:`RoundEarthPlant` wraps a flat plant (:class:`flight_sim.plant.Plant`: the fixed wings, the
quadrotor, ...): its state is the flat plant's own, whose first 13 entries become the *view* of the
round-Earth state in the local NED frame, followed by the 13 ECEF states of
:mod:`flight_sim.round_earth` (layout, equations and the way the flat plant's loads are used:
:mod:`flight_sim.round_earth_kernels`).  Earth-relative and inertial velocities are kept apart:
the state carries the velocity relative to the Earth (ECEF components, and in FRD in the view);
:meth:`RoundEarthPlant.inertial_velocity_ecef_mps` gives v + ω_E × r.

The layout depends on the wrapped plant (its extra states come before the ECEF block), so the
names are instance attributes: the plant contract test, which discovers classes by a class-level
``STATE_NAMES`` and whose free-fall checks hold over a flat Earth only, does not pick this class
up; ``test/unit/test_round_earth_plant.py`` checks it against the protocol and the inertial-frame
physics instead.

Initial condition: the flat plant's trim (or given view state) at the origin's tangent plane is
placed over the Earth: horizontal position along the tangent plane, ``z_d_m = −h``, attitude
relative to the local NED frame, velocity relative to the Earth; for a trim, the body rates get
the rate of the local NED frame (Earth rate plus transport rate) added, so the attitude relative
to the local horizon holds as it does over the flat Earth.  A fixed wing's wings-level straight
trim is then solved again on the round Earth for θ, elevator and throttle
(:mod:`flight_sim.round_earth_trim`): the flat trim lacks the centripetal relief v²/(R + h) (0.09 %
of g for the 747, which then climbed 24 m in its first minute).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any, cast

import numpy as np
import numpy.typing as npt

from flight_sim import frames, rigid_body, round_earth
from flight_sim import round_earth_kernels as rek
from flight_sim.earth import (
    WGS84,
    WGS84_A_M,
    WGS84_OMEGA_RADPS,
    Ellipsoid,
    dcm_ned_from_ecef,
    ecef_from_geodetic,
    geodetic_from_ecef,
    geodetic_from_flat_ned,
    sphere,
)
from flight_sim.earth_declarations import EarthSettings
from flight_sim.fixed_wing import FixedWingPlant
from flight_sim.gravity import (
    ConstantGravitation,
    GravitationModel,
    InverseSquareGravitation,
    J2Gravitation,
    centrifugal_ecef_mps2,
)
from flight_sim.initial_condition import InitialCondition
from flight_sim.integrate import RK4
from flight_sim.kernels import rk4_work
from flight_sim.limits import ChannelLimits
from flight_sim.outputs import FlightOutputs
from flight_sim.plant import Plant, Validity
from flight_sim.round_earth_trim import trim_level_from

_F64 = npt.NDArray[np.float64]


def ellipsoid_of(earth: EarthSettings) -> Ellipsoid:
    """WGS-84, or the sphere of radius a (the NESC spherical cases' convention)."""
    return sphere(WGS84_A_M) if earth.model == "sphere" else WGS84


def gravitation_of(earth: EarthSettings, g_flat_mps2: float) -> GravitationModel:
    """The gravitation model of ``earth`` (``auto``: inverse-square on the sphere, J2 on WGS-84);
    ``constant`` uses the flat plant's g [m/s²]."""
    name = earth.gravity
    if name == "auto":
        name = {"sphere": "inverse_square", "wgs84": "j2"}.get(earth.model, "constant")
    if name == "constant":
        return ConstantGravitation(g_flat_mps2)
    if name == "inverse_square":
        return InverseSquareGravitation()
    return J2Gravitation()


def flat_geodetic(
    origin_lat_rad: float, origin_lon_rad: float
) -> Callable[[_F64], tuple[float, float, float]]:
    """``geodetic(x)``: (lat [rad], lon [rad], h [m]) of a flat-Earth state ``x``, the flat frame
    laid tangent to WGS-84 at the origin (:func:`flight_sim.earth.geodetic_from_flat_ned`)."""

    def geodetic(x: _F64) -> tuple[float, float, float]:
        return geodetic_from_flat_ned(origin_lat_rad, origin_lon_rad, x)

    return geodetic


class RoundEarthPlant:
    """A flat plant flown over a round Earth (module docstring).

    Parameters
    ----------
    inner : flight_sim.plant.Plant
        The flat plant whose loads (aerodynamics, thrust, rotors) are flown.
    earth : EarthSettings
        A round Earth (``model`` sphere or wgs84).
    level_trim : bool
        A fixed wing (inputs elevator, throttle): a wings-level straight trim is solved again on
        the round Earth (:func:`flight_sim.round_earth_trim.trim_level_from`; module docstring).
    """

    def __init__(self, inner: Plant, earth: EarthSettings, level_trim: bool = False) -> None:
        if not earth.is_round:
            raise ValueError(f"RoundEarthPlant needs a round Earth, got earth.model {earth.model}")
        self.inner = inner
        self.earth = earth
        self.ellipsoid = ellipsoid_of(earth)
        self.gravitation = gravitation_of(earth, inner.g_mps2)
        self.omega_radps = WGS84_OMEGA_RADPS if earth.rotating else 0.0
        n = inner.N_STATES
        self._n_inner = n
        self.STATE_NAMES = tuple(inner.STATE_NAMES) + round_earth.STATE_NAMES
        self.STATE_UNITS = tuple(inner.STATE_UNITS) + round_earth.STATE_UNITS
        self.INPUT_NAMES = inner.INPUT_NAMES
        self.INPUT_UNITS = inner.INPUT_UNITS
        self.N_STATES = n + round_earth.N_STATES
        lat0, lon0 = earth.origin_lat_rad, earth.origin_lon_rad
        self._r0 = ecef_from_geodetic(lat0, lon0, 0.0, self.ellipsoid)
        self._c0 = dcm_ned_from_ecef(lat0, lon0)
        e = np.zeros(rek.N_EARTH)
        el = self.ellipsoid
        e[[rek.E_A, rek.E_B, rek.E_E2, rek.E_EP2]] = (el.a_m, el.b_m, el.e2_nd, el.ep2_nd)
        e[rek.E_OMEGA] = self.omega_radps
        code, gm, ga, j2, g0 = self.gravitation.kernel_args()
        e[[rek.E_GCODE, rek.E_GM, rek.E_GA, rek.E_J2, rek.E_G0]] = (code, gm, ga, j2, g0)
        e[rek.E_GFLAT] = inner.g_mps2
        e[rek.E_NIN] = n
        e[rek.E_LAT0], e[rek.E_LON0] = lat0, lon0
        e[rek.E_R0 : rek.E_R0 + 3] = self._r0
        e[rek.E_C0 : rek.E_C0 + 9] = self._c0.ravel()
        e[rek.E_J : rek.E_J + 9] = inner.mass_props.inertia_frd_kgm2.ravel()
        e[rek.E_JI : rek.E_JI + 9] = inner.mass_props.inertia_inv.ravel()
        self._e = e
        self._work = np.zeros(2 * n + 3)
        self._xdot = np.zeros(self.N_STATES)
        self._rk4_work = rk4_work(self.N_STATES)
        # The stability-derivative fixed wing has a compiled flat right-hand side: the whole
        # round-Earth step is then one compiled call (round_earth_kernels.re_sd_rk4_step); every
        # other plant goes through its Python rhs.
        self._compiled = (
            isinstance(inner, FixedWingPlant) and inner.compiled_kernel == "stability_derivative"
        )
        inner_rhs = inner.rhs
        self._inner_rhs = lambda t, x, u, _params, out: inner_rhs(t, x, u, out)
        self._rhs_py = getattr(rek.round_earth_rhs, "py_func", rek.round_earth_rhs)
        self._stepper: RK4 | None = None
        self._level_trim = level_trim

    # ---------------------------------------------------------------- layout helpers
    @property
    def n_inner(self) -> int:
        """Number of states of the wrapped flat plant (the view and its extras)."""
        return self._n_inner

    @property
    def extra_state_names(self) -> tuple[str, ...]:
        """The wrapped plant's own extra states (after the 13 of the view, before the ECEF
        block)."""
        return tuple(self.inner.STATE_NAMES[rigid_body.N_STATES :])

    @property
    def mass_props(self) -> rigid_body.MassProperties:
        return self.inner.mass_props

    @property
    def has_compiled_step(self) -> bool:
        """True when :meth:`step` is one compiled call (the stability-derivative fixed wing)."""
        return self._compiled

    # ---------------------------------------------------------------- dynamics
    def rhs(self, t: float, x: _F64, u: _F64, out: _F64) -> _F64:
        """ẋ (N_STATES,) into ``out`` (:func:`flight_sim.round_earth_kernels.round_earth_rhs`)."""
        if self._compiled:
            params = (self.inner_kernel_params(), self._e, self._work)
            return rek.re_sd_rhs(t, x, u, params, out)
        return self._rhs_py(self._inner_rhs, t, x, u, None, self._e, self._work, out)

    def inner_kernel_params(self) -> Any:
        """The wrapped fixed wing's kernel parameters (they hold its wind; read each call)."""
        assert isinstance(self.inner, FixedWingPlant)
        return self.inner.kernel_params()

    def post_step(self, x: _F64) -> None:
        """Renormalize the ECEF quaternion, recompute the view from the ECEF state."""
        rek.round_earth_post(x, self._e)

    def step(self, t: float, x: _F64, u: _F64, dt: float) -> _F64:
        """One RK4 step of ``x`` in place from t to t + dt [s], then :meth:`post_step`."""
        if self._compiled:
            params = (self.inner_kernel_params(), self._e, self._work)
            return rek.re_sd_rk4_step(t, x, u, params, dt, self._rk4_work)
        if self._stepper is None:
            self._stepper = RK4(self.rhs, self.N_STATES, self.post_step)
        return self._stepper.step(t, x, u, dt)

    # ---------------------------------------------------------------- environment
    @property
    def g_mps2(self) -> float:
        """Gravity [m/s²] (gravitation + centrifugal) at the origin, the magnitude."""
        g = self.gravitation.gravitation_ecef_mps2(self._r0) + centrifugal_ecef_mps2(
            self._r0, self.omega_radps
        )
        return float(np.linalg.norm(g))

    def wind_ned_mps(self, t: float) -> _F64:
        """The wrapped plant's wind, local NED [m/s]."""
        return self.inner.wind_ned_mps(t)

    def set_wind_ned_mps(self, wind_ned_mps: npt.ArrayLike) -> None:
        """Steady wind in the local NED frame [m/s] (the wrapped plant's)."""
        self.inner.set_wind_ned_mps(wind_ned_mps)

    def atmosphere(self, altitude_m: float) -> tuple[float, float, float]:
        """The wrapped plant's atmosphere at geodetic height ``altitude_m`` [m]."""
        return self.inner.atmosphere(altitude_m)

    # ---------------------------------------------------------------- outputs
    def flight_outputs(self, t: float, x: _F64) -> FlightOutputs:
        """The wrapped plant's outputs of the view (altitude = geodetic height)."""
        return self.inner.flight_outputs(t, x[: self._n_inner])

    def specific_force_frd_mps2(self, t: float, x: _F64, u: _F64) -> _F64:
        """Non-gravity force / mass, FRD [m/s²]: the wrapped plant's loads as :meth:`rhs` flies
        them (rates relative to the Earth)."""
        self.rhs(t, x, u, self._xdot)
        return self._work[2 * self._n_inner : 2 * self._n_inner + 3].copy()

    def check_validity(self, x: _F64) -> Validity:
        """The wrapped plant's validity at the view state."""
        return self.inner.check_validity(x[: self._n_inner])

    def geodetic(self, x: _F64) -> tuple[float, float, float]:
        """(latitude [rad], longitude [rad], height above the ellipsoid [m]) of state ``x``."""
        return geodetic_from_ecef(x[self._n_inner : self._n_inner + 3], self.ellipsoid)

    def ecef_state(self, x: _F64) -> _F64:
        """The 13 round-Earth states (:mod:`flight_sim.round_earth` layout), a view into ``x``."""
        return x[self._n_inner : self._n_inner + round_earth.N_STATES]

    def inertial_velocity_ecef_mps(self, x: _F64) -> _F64:
        """Inertial velocity of the CG, ECEF components [m/s]: v + ω_E × r."""
        return round_earth.inertial_velocity_ecef_mps(self.ecef_state(x), self.omega_radps)

    # ---------------------------------------------------------------- limits and initial state
    def channel_limits(self, neutral: Sequence[float] | _F64) -> tuple[ChannelLimits, ...]:
        return self.inner.channel_limits(neutral)

    def initial_state_and_inputs(self, ic: InitialCondition) -> tuple[_F64, _F64]:
        """The wrapped plant's trim (or the given state) placed over the Earth (module
        docstring).  A given state may be the flat plant's (the view and its extras, n entries)
        or this plant's whole state (the ECEF block is then the truth)."""
        if ic.kind == "state" and len(ic.state) == self.N_STATES:
            x = np.array(ic.state, dtype=float)
            if not np.all(np.isfinite(x)):
                raise ValueError("initial.state: every entry must be finite")
            _, u0 = self.inner.initial_state_and_inputs(InitialCondition())
            self.post_step(x)
            return x, u0
        xv, u0 = self.inner.initial_state_and_inputs(ic)
        if self._level_trim and _wings_level_straight(ic):
            c_frd_ned = frames.dcm_frd_from_ned(xv[rigid_body.QUAT])
            v_ned = c_frd_ned.T @ xv[rigid_body.VEL_FRD]
            psi = frames.euler_from_quat(xv[rigid_body.QUAT])[2]
            tr = trim_level_from(self, xv, u0, -float(xv[2]), v_ned, psi)
            return tr.state, tr.inputs
        return self.state_from_view(xv, add_frame_rate=ic.kind != "state"), u0

    def state_from_view(self, xv: _F64, add_frame_rate: bool = True) -> _F64:
        """The whole state for a flat-layout state ``xv`` (n,) (module docstring)."""
        n = self._n_inner
        xv = np.asarray(xv, dtype=float)
        if xv.shape != (n,):
            raise ValueError(f"a view state has {n} entries, got {xv.shape}")
        tangent = self._r0 + self._c0[:2].T @ xv[:2]
        lat, lon, _ = geodetic_from_ecef(tangent, self.ellipsoid)
        h = -float(xv[2])
        c_ned_ecef = dcm_ned_from_ecef(lat, lon)
        quat_ned_frd = xv[rigid_body.QUAT] / np.linalg.norm(xv[rigid_body.QUAT])
        omega = np.array(xv[rigid_body.OMEGA_FRD], dtype=float)
        if add_frame_rate:
            c_frd_ned = frames.dcm_frd_from_ned(quat_ned_frd)
            v_ned = c_frd_ned.T @ xv[rigid_body.VEL_FRD]
            el = self.ellipsoid
            n_h = el.prime_vertical_radius_m(lat) + h
            m_h = el.meridian_radius_m(lat) + h
            w = self.omega_radps
            frame_rate_ned = np.array(
                [
                    w * math.cos(lat) + v_ned[1] / n_h,
                    -v_ned[0] / m_h,
                    -w * math.sin(lat) - v_ned[1] * math.tan(lat) / n_h,
                ]
            )
            omega = omega + c_frd_ned @ frame_rate_ned
        x = np.zeros(self.N_STATES)
        x[:n] = xv
        ecef = round_earth.state_from_geodetic(lat, lon, h, ellipsoid=self.ellipsoid)
        quat_ecef_ned = frames.quat_from_dcm(c_ned_ecef.T)
        ecef[round_earth.QUAT_ECEF] = frames.quat_multiply(quat_ecef_ned, quat_ned_frd)
        c_ecef_frd = frames.dcm_ned_from_frd(ecef[round_earth.QUAT_ECEF])
        ecef[round_earth.VEL_ECEF] = c_ecef_frd @ xv[rigid_body.VEL_FRD]
        ecef[round_earth.OMEGA_FRD] = omega
        x[n:] = ecef
        self.post_step(x)
        return x

    def __repr__(self) -> str:
        return (
            f"RoundEarthPlant({self.inner!r}, earth={self.earth.model}, "
            f"rotating={self.earth.rotating}, gravity={type(self.gravitation).__name__})"
        )


def _wings_level_straight(ic: InitialCondition) -> bool:
    """A trim request for straight, wings-level flight without sideslip or pull-up."""
    return (
        ic.kind == "trim"
        and ic.bank_rad == 0.0
        and ic.turn_rate_radps == 0.0
        and ic.sideslip_rad == 0.0
        and math.isnan(ic.load_factor)
    )


def plant_for_earth(plant: Plant, earth: EarthSettings, level_trim: bool = False) -> Plant:
    """``plant`` itself over the flat Earth, else the :class:`RoundEarthPlant` flying it
    (``level_trim``: a fixed wing, :class:`RoundEarthPlant`)."""
    if earth.model in ("flat", "vehicle"):
        return plant
    # The protocol declares the layout as class variables; this plant's depends on the wrapped
    # one, so it holds them per instance (module docstring): the same members at run time.
    return cast(Plant, RoundEarthPlant(plant, earth, level_trim))
