"""General numerical trim of the full nonlinear fixed-wing model (scipy.optimize.least_squares).
Size: spec, residuals, bounds, initial guess and result of one least-squares problem, tied
together by the layout of its unknowns (``_layout`` / ``_unpack``).

Trim conditions (:class:`TrimSpec`), all at a given airspeed V_a [m/s], altitude h [m] and
air-relative flight-path angle γ [rad] (γ > 0 climbing), heading ψ [rad]:

* **straight** flight (level when γ = 0, steady climb/descent otherwise) at a given sideslip β
  (default 0: symmetric flight).  With β ≠ 0 this is the seed's **steady sideslip** (seed 001,
  "Steady Sideslip": Y + m g sin φ = 0, L = 0, N = 0 solved for δr, δa, φ; here the full nonlinear
  equations, so the seed's linear ratios δr/β, δa/β, φ/β are the small-β limit).
* **coordinated turn** at a given turn rate ω = ψ̇ [rad/s] *or* bank angle φ [rad] (seed 001,
  "Coordinated Turn": the angular velocity is constant and vertical, ω_frd = ω (−sin θ, sin φ cos
  θ, cos φ cos θ); no aerodynamic side force, i.e. zero lateral specific force f_y = Y/m = 0 — the
  ball is centred).  For level turns the seed derives tan φ = ω u0/g and n = sec φ; the tests check
  these.

Unknowns and equations.  The state is built from (α, β, φ, θ, ω): body air velocity
(V cos α cos β, V sin β, V sin α cos β) plus the steady wind in FRD, body rates from ω as above,
position (0, 0, −h).  The residuals are the six rigid-body accelerations (u̇, v̇, ẇ [m/s²] scaled by
1/g; ṗ, q̇, ṙ [rad/s²]), the flight-path constraint γ_a(state) − γ, and for a turn f_y/g.  Free
variables: straight — α, θ, φ, δe, δa, δr, δt (7 = 7 equations); turn — α, β, θ, φ or ω, δe, δa,
δr, δt (8 = 8).  The controls are bounded by the actuator limits
(:class:`flight_sim.fixed_wing.ActuatorLimits`).

A trim that cannot be reached is never returned as a point: :func:`solve_trim` gives a
:class:`TrimResult` with ``ok = False`` and a reason naming the saturated control and its limit
(e.g. "elevator saturates at -22.0 deg (lower limit)"), the data-range limit left (α, β, Mach), or
the residual left; :func:`trim` raises :class:`TrimError` with that reason.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.optimize import least_squares

from flight_sim import frames, rigid_body
from flight_sim.aero.base import CONTROL_NAMES, CONTROL_UNITS
from flight_sim.simulator_declarations import INITIAL, TRIM_ALTITUDE_M

#: Largest scaled residual accepted as a trim (accelerations / g, angular accelerations [rad/s²], γ
#: [rad]).
RESIDUAL_TOL = 1e-8

#: The plant trim works on: a :class:`flight_sim.fixed_wing.FixedWingPlant` (not imported here:
#: ``fixed_wing`` imports this module, and the layer test forbids the cycle even for type
#: checking).
FixedWingLike = Any


class TrimError(RuntimeError):
    """No trim at the requested condition; ``reason`` says why."""

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(reason)


def _finite(
    name: str,
    value: object,
    lo: float | None = None,
    hi: float | None = None,
    lo_exclusive: bool = False,
) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number, got {value!r}")
    if lo is not None and (value < lo or (lo_exclusive and value == lo)):
        raise ValueError(
            f"{name} = {value!r} out of range (allowed: {'(' if lo_exclusive else '['}{lo:g}, "
            f"{hi if hi is not None else 'inf'}])"
        )
    if hi is not None and value > hi:
        raise ValueError(
            f"{name} = {value!r} out of range (allowed: [{lo if lo is not None else '-inf'}, "
            f"{hi:g}])"
        )


@dataclass(frozen=True)
class TrimSpec:
    """What to trim for (SI, radians).

    Attributes
    ----------
    airspeed_mps : float      V_a > 0 [m/s]
    altitude_m : float        h [m]
    gamma_rad : float         air-relative flight-path angle [rad], |γ| < 60°
    heading_rad : float       ψ [rad] (initial, for a turn)
    sideslip_rad : float      β [rad] of straight flight (steady sideslip); |β| < 30°; 0 =
                              symmetric
    turn_rate_radps : float or None   ω = ψ̇ [rad/s] of a coordinated turn (> 0 right turn)
    bank_rad : float or None  φ [rad] of a coordinated turn (> 0 right wing down), |φ| < 80°

    At most one of ``turn_rate_radps`` / ``bank_rad``; a turn has ``sideslip_rad = 0`` (its β is an
    unknown).
    """

    airspeed_mps: float
    altitude_m: float
    gamma_rad: float = 0.0
    heading_rad: float = 0.0
    sideslip_rad: float = 0.0
    turn_rate_radps: float | None = None
    bank_rad: float | None = None

    def __post_init__(self) -> None:
        _finite("airspeed_mps", self.airspeed_mps, 0.0, None, lo_exclusive=True)
        _finite("altitude_m", self.altitude_m, TRIM_ALTITUDE_M.min, TRIM_ALTITUDE_M.max)
        _finite("gamma_rad", self.gamma_rad, -math.radians(60.0), math.radians(60.0))
        _finite("heading_rad", self.heading_rad)
        _finite("sideslip_rad", self.sideslip_rad, -math.radians(30.0), math.radians(30.0))
        if self.turn_rate_radps is not None and self.bank_rad is not None:
            raise ValueError("give turn_rate_radps or bank_rad, not both")
        if self.turn_rate_radps is not None:
            _finite("turn_rate_radps", self.turn_rate_radps, -1.0, 1.0)
        if self.bank_rad is not None:
            _finite(
                "bank_rad", self.bank_rad, INITIAL["bank_rad"].min, INITIAL["bank_rad"].max
            )  # the simulator's
        if self.is_turn and self.sideslip_rad != 0.0:
            raise ValueError(
                "a coordinated turn has no prescribed sideslip (sideslip_rad must be 0)"
            )

    @property
    def is_turn(self) -> bool:
        return self.turn_rate_radps is not None or self.bank_rad is not None

    @property
    def kind(self) -> str:
        """'turn', 'sideslip' or 'straight'."""
        if self.is_turn:
            return "turn"
        return "sideslip" if self.sideslip_rad != 0.0 else "straight"

    def describe(self) -> str:
        s = (
            f"V = {self.airspeed_mps:.2f} m/s, h = {self.altitude_m:.0f} m, "
            f"gamma = {math.degrees(self.gamma_rad):.2f} deg"
        )
        if self.turn_rate_radps is not None:
            s += f", turn rate {math.degrees(self.turn_rate_radps):.3f} deg/s"
        if self.bank_rad is not None:
            s += f", bank {math.degrees(self.bank_rad):.2f} deg"
        if self.sideslip_rad:
            s += f", sideslip {math.degrees(self.sideslip_rad):.2f} deg"
        return s


@dataclass(frozen=True)
class TrimPoint:
    """A trimmed flight condition.

    Attributes
    ----------
    spec : TrimSpec
    state : ndarray (13,)        rigid-body state (quaternion form, :mod:`flight_sim.rigid_body`)
    euler_state : ndarray (12,)  seeds' Euler form (x, y, z, φ, θ, ψ, u, v, w, p, q, r)
    controls : ndarray (4,)      δe, δa, δr [rad], δt [-] (:data:`CONTROL_NAMES`)
    alpha_rad, beta_rad : float  [rad]
    phi_rad, theta_rad, psi_rad : float  Euler angles [rad]
    gamma_rad : float            air-relative flight-path angle [rad]
    turn_rate_radps : float      ψ̇ [rad/s]
    airspeed_mps, mach, qbar_pa, rho_kgpm3 : float   air data; ρ as used (override or US76)
    density_override_kgpm3 : float or None
    load_factor : float          n = −F_z/(m g), F_z the non-gravity body-z force [-]
    residual : float             max |scaled residual| (see module docstring)
    """

    spec: TrimSpec
    state: npt.NDArray[np.float64]
    euler_state: npt.NDArray[np.float64]
    controls: npt.NDArray[np.float64]
    alpha_rad: float
    beta_rad: float
    phi_rad: float
    theta_rad: float
    psi_rad: float
    gamma_rad: float
    turn_rate_radps: float
    airspeed_mps: float
    mach: float
    qbar_pa: float
    rho_kgpm3: float
    density_override_kgpm3: float | None
    load_factor: float
    residual: float

    def __post_init__(self) -> None:
        for name in ("state", "euler_state", "controls"):
            a = np.array(getattr(self, name), dtype=float)
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    def summary(self) -> str:
        """Readable multi-line description (degrees for humans)."""
        lines = [f"trim: {self.spec.describe()}"]
        lines.append(
            f"  alpha {math.degrees(self.alpha_rad):8.4f} deg   beta "
            f"{math.degrees(self.beta_rad):8.4f} deg   "
            f"theta {math.degrees(self.theta_rad):8.4f} deg   phi "
            f"{math.degrees(self.phi_rad):8.4f} deg"
        )
        for i, (name, unit) in enumerate(zip(CONTROL_NAMES, CONTROL_UNITS, strict=True)):
            v = self.controls[i]
            lines.append(
                f"  {name:9s} {math.degrees(v):10.4f} deg"
                if unit == "rad"
                else f"  {name:9s} {v:10.5f}"
            )
        rho_src = "override" if self.density_override_kgpm3 is not None else "US76"
        lines.append(
            f"  Mach {self.mach:.4f}  qbar {self.qbar_pa:.1f} Pa  rho {self.rho_kgpm3:.5f} kg/m^3 "
            f"({rho_src})  "
            f"n {self.load_factor:.4f}  residual {self.residual:.2e}"
        )
        return "\n".join(lines)


@dataclass(frozen=True)
class TrimResult:
    """Outcome of :func:`solve_trim`: ``point`` when ``ok``, else ``reason``."""

    ok: bool
    reason: str
    point: TrimPoint | None = None


def _build_state(plant, spec, alpha, beta, phi, theta, omega):
    v = spec.airspeed_mps
    xe = np.zeros(12)
    xe[2] = -spec.altitude_m
    xe[3] = phi
    xe[4] = theta
    xe[5] = spec.heading_rad
    ca, sa, cb, sb = math.cos(alpha), math.sin(alpha), math.cos(beta), math.sin(beta)
    v_air = np.array([v * ca * cb, v * sb, v * sa * cb])
    wind = plant.wind_ned_mps(0.0)
    dcm = frames.dcm_frd_from_ned_euler(phi, theta, spec.heading_rad)
    xe[6:9] = v_air + dcm @ wind
    xe[9] = -omega * math.sin(theta)
    xe[10] = omega * math.sin(phi) * math.cos(theta)
    xe[11] = omega * math.cos(phi) * math.cos(theta)
    return xe, dcm, v_air


def _layout(spec):
    """Names of the free variables for this spec."""
    if not spec.is_turn:
        return ("alpha", "theta", "phi", "elevator", "aileron", "rudder", "throttle")
    third = "phi" if spec.turn_rate_radps is not None else "omega"
    return ("alpha", "beta", "theta", third, "elevator", "aileron", "rudder", "throttle")


def _unpack(spec, names, z):
    d = dict(zip(names, z, strict=True))
    alpha = d["alpha"]
    theta = d["theta"]
    if spec.is_turn:
        beta = d["beta"]
        if spec.turn_rate_radps is not None:
            omega, phi = spec.turn_rate_radps, d["phi"]
        else:
            omega, phi = d["omega"], spec.bank_rad
    else:
        beta, omega, phi = spec.sideslip_rad, 0.0, d["phi"]
    u = np.array([d["elevator"], d["aileron"], d["rudder"], d["throttle"]])
    return alpha, beta, phi, theta, omega, u


def _residuals(plant, spec, names, z, xdot):
    alpha, beta, phi, theta, omega, u = _unpack(spec, names, z)
    xe, dcm, v_air = _build_state(plant, spec, alpha, beta, phi, theta, omega)
    x = rigid_body.state_from_euler_state(xe)
    plant.rhs(0.0, x, u, xdot)
    g = plant.g_mps2
    res = [xdot[7] / g, xdot[8] / g, xdot[9] / g, xdot[10], xdot[11], xdot[12]]
    v_air_ned = dcm.T @ v_air
    res.append(math.asin(max(-1.0, min(1.0, -v_air_ned[2] / spec.airspeed_mps))) - spec.gamma_rad)
    if spec.is_turn:
        # Lateral specific force f_y = v̇ + (r u − p w) − g_y  (non-gravity side force / m).
        f_y = xdot[8] + (xe[11] * xe[6] - xe[9] * xe[8]) - g * dcm[1, 2]
        res.append(f_y / g)
    return np.array(res)


def _bounds(plant, names):
    act = plant.actuators
    lo, hi = [], []
    wide = {
        "alpha": (-math.radians(30.0), math.radians(30.0)),
        "beta": (-math.radians(30.0), math.radians(30.0)),
        "theta": (-math.radians(85.0), math.radians(85.0)),
        "phi": (-math.radians(85.0), math.radians(85.0)),
        "omega": (-1.0, 1.0),
    }
    for n in names:
        if n in CONTROL_NAMES:
            i = CONTROL_NAMES.index(n)
            lo.append(act.lower[i])
            hi.append(act.upper[i])
        else:
            lo.append(wide[n][0])
            hi.append(wide[n][1])
    return np.array(lo), np.array(hi)


def _initial_guess(plant, spec, names, lo, hi):
    g = plant.g_mps2
    v = spec.airspeed_mps
    if spec.turn_rate_radps is not None:
        phi = math.atan(spec.turn_rate_radps * v / g)
        omega = spec.turn_rate_radps
    elif spec.bank_rad is not None:
        phi = spec.bank_rad
        omega = g * math.tan(phi) / v
    else:
        phi, omega = 0.0, 0.0
    alpha = math.radians(2.0)
    guess = {
        "alpha": alpha,
        "beta": 0.0,
        "theta": spec.gamma_rad + alpha,
        "phi": phi,
        "omega": omega,
        "elevator": 0.0,
        "aileron": 0.0,
        "rudder": 0.0,
        "throttle": 0.5,
    }
    z0 = np.array([guess[n] for n in names])
    # Keep the guess strictly inside the bounds.
    span = hi - lo
    return np.minimum(np.maximum(z0, lo + 0.01 * span), hi - 0.01 * span)


def _saturation_reason(plant, names, z, lo, hi):
    msgs = []
    for i, n in enumerate(names):
        tol = 1e-6 * max(1.0, hi[i] - lo[i])
        if n in CONTROL_NAMES:
            unit_rad = CONTROL_UNITS[CONTROL_NAMES.index(n)] == "rad"
            for bound, which in ((lo[i], "lower"), (hi[i], "upper")):
                if abs(z[i] - bound) <= tol:
                    val = f"{math.degrees(bound):.1f} deg" if unit_rad else f"{bound:g}"
                    msgs.append(f"{n} saturates at {val} ({which} limit)")
        else:
            for bound in (lo[i], hi[i]):
                if abs(z[i] - bound) <= tol:
                    val = f"{math.degrees(bound):.1f} deg" if n != "omega" else f"{bound:g} rad/s"
                    msgs.append(f"{n} reaches the trim search bound {val}")
    return msgs


def solve_trim(
    plant: FixedWingLike,
    spec: TrimSpec,
    *,
    tol: float = RESIDUAL_TOL,
    initial: dict[str, float] | None = None,
) -> TrimResult:
    """Trim ``plant`` (a :class:`flight_sim.fixed_wing.FixedWingPlant`) for ``spec``.

    Parameters
    ----------
    plant : FixedWingPlant (or any plant with ``rhs``, ``g``, ``actuators``, ``validity``,
        ``air_data``)
    spec : TrimSpec
    tol : float     accepted max |scaled residual|
    initial : dict, optional   starting values by free-variable name (``alpha``, ``theta``, ...)

    Returns
    -------
    TrimResult  (``ok`` with ``point``, or not ``ok`` with ``reason`` — never a wrong point)
    """
    names = _layout(spec)
    lo, hi = _bounds(plant, names)
    z0 = _initial_guess(plant, spec, names, lo, hi)
    if initial:
        for k, v in initial.items():
            if k not in names:
                raise ValueError(
                    f"initial: unknown trim variable {k!r} (free here: {', '.join(names)})"
                )
            z0[names.index(k)] = min(max(float(v), lo[names.index(k)]), hi[names.index(k)])
    xdot = np.empty(len(plant.STATE_NAMES))
    fun = lambda z: _residuals(plant, spec, names, z, xdot)  # noqa: E731
    where = (
        f"{spec.describe()} (Mach {spec.airspeed_mps / plant.atmosphere(spec.altitude_m)[1]:.3f})"
    )
    try:
        sol = least_squares(
            fun,
            z0,
            bounds=(lo, hi),
            method="trf",
            xtol=1e-15,
            ftol=1e-15,
            gtol=1e-15,
            max_nfev=400 * len(names),
            x_scale=np.maximum(hi - lo, 1e-3) * 0.1,
        )
    except (ValueError, FloatingPointError, ZeroDivisionError) as exc:
        return TrimResult(False, f"trim at {where}: the model could not be evaluated ({exc})")
    z = sol.x
    res = fun(z)
    worst = float(np.max(np.abs(res)))
    if not np.isfinite(worst) or worst > tol:
        sat = _saturation_reason(plant, names, z, lo, hi)
        if sat:
            reason = f"trim not reachable at {where}: " + "; ".join(sat)
        else:
            reason = (
                f"trim not found at {where}: residual {worst:.3g} left "
                f"(no control saturated; {sol.message})"
            )
        return TrimResult(False, reason)
    alpha, beta, phi, theta, omega, u = _unpack(spec, names, z)
    xe, dcm, v_air = _build_state(plant, spec, alpha, beta, phi, theta, omega)
    x = rigid_body.state_from_euler_state(xe)
    status = plant.check_validity(x)
    if not status.ok:
        return TrimResult(
            False, f"trim at {where} leaves the model's data range: " + "; ".join(status.reasons)
        )
    air = plant.air_data(x)
    force, _, _ = plant.forces_moments(x, u)
    load_factor = -force[2] / (plant.mass_props.mass_kg * plant.g_mps2)
    v_air_ned = dcm.T @ v_air
    gamma = math.asin(-v_air_ned[2] / spec.airspeed_mps)
    point = TrimPoint(
        spec=spec,
        state=x,
        euler_state=xe,
        controls=u,
        alpha_rad=alpha,
        beta_rad=air.beta_rad,
        phi_rad=phi,
        theta_rad=theta,
        psi_rad=spec.heading_rad,
        gamma_rad=gamma,
        turn_rate_radps=omega,
        airspeed_mps=air.airspeed_mps,
        mach=air.mach,
        qbar_pa=air.qbar_pa,
        rho_kgpm3=air.rho_kgpm3,
        density_override_kgpm3=plant.density_override_kgpm3,
        load_factor=float(load_factor),
        residual=worst,
    )
    return TrimResult(True, "", point)


def spec_from_mach(plant: FixedWingLike, mach: float, altitude_m: float, **kw: Any) -> TrimSpec:
    """A :class:`TrimSpec` at Mach ``mach`` [-] and altitude [m]: V = M a(h) with the plant's US76
    a."""
    _finite("mach", mach, 0.0, None, lo_exclusive=True)
    return TrimSpec(
        airspeed_mps=mach * plant.atmosphere(altitude_m)[1], altitude_m=altitude_m, **kw
    )


def trim(plant: FixedWingLike, spec: TrimSpec | None = None, **spec_kw: Any) -> TrimPoint:
    """:func:`solve_trim` returning the :class:`TrimPoint` or raising :class:`TrimError` (reason
    inside).

    ``trim(plant, TrimSpec(...))`` or ``trim(plant, airspeed_mps=..., altitude_m=..., ...)``; with
    neither, the plant's nominal condition (``plant.nominal``) in straight and level flight.
    """
    if spec is None:
        if not spec_kw:
            nominal = plant.nominal
            if nominal is None:
                raise ValueError(
                    "no trim condition given and the vehicle file has no 'nominal' section"
                )
            spec_kw = {"airspeed_mps": nominal.airspeed_mps, "altitude_m": nominal.altitude_m}
        spec = TrimSpec(**spec_kw)
    elif spec_kw:
        raise ValueError("give a TrimSpec or keyword arguments, not both")
    result = solve_trim(plant, spec)
    if not result.ok:
        raise TrimError(result.reason)
    assert result.point is not None  # ok results carry their point
    return result.point


def steady_sideslip_ratios(
    *,
    y_v: float,
    l_v: float,
    n_v: float,
    y_dr: float,
    l_dr: float,
    n_dr: float,
    l_da: float,
    n_da: float,
    mg: float,
    u0: float,
    y_da: float = 0.0,
) -> tuple[float, ...]:
    """The seed's linear steady-sideslip solve (seed 001 "Steady Sideslip", Etkin eq. 7.8,4).

    Solves
    ``[[Y_δr, Y_δa, m g], [L_δr, L_δa, 0], [N_δr, N_δa, 0]] [δr, δa, φ]ᵀ = −[Y_v, L_v, N_v]ᵀ v``
    (dimensional derivatives, any consistent unit system; ``mg`` the weight, ``u0`` the speed) and
    returns ``(δr/β, δa/β, φ/β)`` with β = v/u0 [rad/rad].  The nonlinear :func:`solve_trim` with
    ``sideslip_rad`` tends to these ratios as β → 0.
    """
    a = np.array([[y_dr, y_da, mg], [l_dr, l_da, 0.0], [n_dr, n_da, 0.0]], dtype=float)
    rhs = -np.array([y_v, l_v, n_v], dtype=float)
    per_v = np.linalg.solve(a, rhs)
    return tuple(float(v) * u0 for v in per_v)
