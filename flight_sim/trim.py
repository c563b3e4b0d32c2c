"""General numerical trim of the full nonlinear fixed-wing model (scipy.optimize.least_squares).
Size: spec, residuals, bounds, initial guess and result of one least-squares problem, tied
together by the layout of its unknowns (``_layout`` / ``_unpack``).

Trim conditions (:class:`TrimSpec`; docs/trim.md), all at a given airspeed V_a [m/s] (or Mach, via
:func:`spec_from_mach`), altitude h [m] and air-relative flight-path angle γ [rad] (γ > 0
climbing), heading ψ [rad]:

* **straight** flight (level when γ = 0, steady climb/descent otherwise) at a given sideslip β
  (default 0: symmetric flight).  With β ≠ 0 this is the seed's **steady sideslip** (seed 001,
  "Steady Sideslip": Y + m g sin φ = 0, L = 0, N = 0 solved for δr, δa, φ; here the full nonlinear
  equations, so the seed's linear ratios δr/β, δa/β, φ/β are the small-β limit).
* **coordinated turn** at a given turn rate ω = ψ̇ [rad/s] *or* bank angle φ [rad] (seed 001,
  "Coordinated Turn": the angular velocity is constant and vertical, ω_frd = ω (−sin θ, sin φ cos
  θ, cos φ cos θ); no aerodynamic side force, i.e. zero lateral specific force f_y = Y/m = 0 — the
  ball is centred).  For level turns the seed derives tan φ = ω u0/g and n = sec φ; the tests check
  these.
* **pull-up** at a load factor n (wings level, the instant the flight path passes γ): body rate
  q = γ̇ = (n − cos γ) g / V, ω_frd = (0, q, 0) (Stevens & Lewis, "Aircraft Control and
  Simulation", 3rd ed., §3.6 "pull-up" trim; Etkin's steady pull-up at γ = 0: q = (n − 1) g/V);
  the accelerations u̇, ẇ, q̇ vanish at that instant.
* **glide or fixed throttle**: ``throttle`` holds δt (e.g. 0, the idle glide) and frees either γ
  (``solve_for="gamma"``, the default then: the glide angle at the given speed) or V
  (``solve_for="airspeed"``: the speed at the given γ); a trim whose throttle would leave its
  limits names that limit and, where a glide is possible, the γ the aircraft flies with the
  throttle held there.

Unknowns and equations.  The state is built from (α, β, φ, θ, ω, q, V, γ): body air velocity
(V cos α cos β, V sin β, V sin α cos β) plus the steady wind in FRD, body rates from ω (turn) or q
(pull-up) as above, position (0, 0, −h).  The residuals are the six rigid-body accelerations (u̇,
v̇, ẇ [m/s²] scaled by 1/g; ṗ, q̇, ṙ [rad/s²]), the flight-path constraint γ_a(state) − γ, and for
a turn f_y/g.  Free variables: straight and pull-up — α, θ, φ, δe, δa, δr, δt (7 = 7 equations);
turn — α, β, θ, φ or ω, δe, δa, δr, δt (8 = 8); a fixed throttle swaps δt for γ or V.  The
controls are bounded by the actuator limits (:class:`flight_sim.fixed_wing.ActuatorLimits`).

A trim that cannot be reached is never returned as a point: :func:`solve_trim` gives a
:class:`TrimResult` with ``ok = False`` and a reason naming the saturated control and its limit
(e.g. "elevator saturates at -22.0 deg (lower limit)"), the data-range limit left (α, β, Mach), or
the residual left; :func:`trim` raises :class:`TrimError` with that reason.  The seed's linear
estimate (Cramer's rule) is :func:`flight_sim.trim_linear.linear_trim`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import numpy.typing as npt

from flight_sim import frames, rigid_body, trim_kernels
from flight_sim.aero.base import CONTROL_NAMES, CONTROL_UNITS, THROTTLE
from flight_sim.simulator_declarations import INITIAL, SOLVE_FOR, TRIM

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


def _declared(setting: Any, value: object) -> None:
    """Check a TrimSpec field against its declaration (flight_sim.simulator_declarations.TRIM)."""
    lo, hi = setting.bounds()
    _finite(setting.name, value, lo, hi, lo_exclusive=setting.min_exclusive)


@dataclass(frozen=True)
class TrimSpec:
    """What to trim for (SI, radians); limits from :data:`flight_sim.simulator_declarations.TRIM`.

    Attributes
    ----------
    airspeed_mps : float      V_a > 0 [m/s] (with ``solve_for="airspeed"``: the first guess)
    altitude_m : float        h [m], −5 km … 86 km (US76)
    gamma_rad : float         air-relative flight-path angle [rad], |γ| ≤ 60° (with
                              ``solve_for="gamma"``: the first guess)
    heading_rad : float       ψ [rad] (initial, for a turn)
    sideslip_rad : float      β [rad] of straight flight (steady sideslip); |β| ≤ 30°; 0 =
                              symmetric
    turn_rate_radps : float or None   ω = ψ̇ [rad/s] of a coordinated turn (> 0 right turn)
    bank_rad : float or None  φ [rad] of a coordinated turn (> 0 right wing down), |φ| ≤ 80°
    load_factor : float or None  n [-] of a wings-level pull-up, 0 < n ≤ 10 (module docstring)
    throttle : float or None  fixed throttle δt [-] (None: the trim solves for it)
    solve_for : str           "throttle" | "gamma" | "airspeed" (or "auto": throttle, or gamma
                              when ``throttle`` is given)

    At most one of ``turn_rate_radps`` / ``bank_rad``; a turn has ``sideslip_rad = 0`` (its β is an
    unknown); a pull-up is wings level, symmetric and not a turn.
    """

    airspeed_mps: float
    altitude_m: float
    gamma_rad: float = 0.0
    heading_rad: float = 0.0
    sideslip_rad: float = 0.0
    turn_rate_radps: float | None = None
    bank_rad: float | None = None
    load_factor: float | None = None
    throttle: float | None = None
    solve_for: str = "auto"

    def __post_init__(self) -> None:
        _finite("airspeed_mps", self.airspeed_mps, 0.0, None, lo_exclusive=True)
        _declared(TRIM["altitude_m"], self.altitude_m)
        _declared(TRIM["gamma_rad"], self.gamma_rad)
        _finite("heading_rad", self.heading_rad)
        _declared(TRIM["sideslip_rad"], self.sideslip_rad)
        if self.turn_rate_radps is not None and self.bank_rad is not None:
            raise ValueError("give turn_rate_radps or bank_rad, not both")
        if self.turn_rate_radps is not None:
            _declared(TRIM["turn_rate_radps"], self.turn_rate_radps)
        if self.bank_rad is not None:
            _finite(
                "bank_rad", self.bank_rad, INITIAL["bank_rad"].min, INITIAL["bank_rad"].max
            )  # the simulator's
        if self.is_turn and self.sideslip_rad != 0.0:
            raise ValueError(
                "a coordinated turn has no prescribed sideslip (sideslip_rad must be 0)"
            )
        if self.load_factor is not None:
            _declared(TRIM["load_factor"], self.load_factor)
            if self.is_turn or self.sideslip_rad != 0.0:
                raise ValueError(
                    "load_factor is a wings-level pull-up: not with a turn (bank_rad, "
                    "turn_rate_radps) or a sideslip"
                )
        if self.throttle is not None:
            _declared(TRIM["throttle"], self.throttle)
        if self.solve_for not in SOLVE_FOR:
            raise ValueError(
                f"solve_for must be one of {', '.join(SOLVE_FOR)}, got {self.solve_for!r}"
            )
        if self.solve_for == "auto":
            object.__setattr__(self, "solve_for", "throttle" if self.throttle is None else "gamma")
        if self.solve_for == "throttle" and self.throttle is not None:
            raise ValueError(
                "a fixed throttle frees gamma or the airspeed (solve_for='gamma' or 'airspeed'), "
                "not the throttle"
            )
        if self.solve_for != "throttle" and self.throttle is None:
            raise ValueError(
                f"solve_for={self.solve_for!r} needs a fixed throttle (throttle=...): with the "
                "throttle free, gamma and the airspeed are both given"
            )

    @property
    def is_turn(self) -> bool:
        return self.turn_rate_radps is not None or self.bank_rad is not None

    @property
    def kind(self) -> str:
        """'turn', 'pull-up', 'sideslip' or 'straight'."""
        if self.is_turn:
            return "turn"
        if self.load_factor is not None:
            return "pull-up"
        return "sideslip" if self.sideslip_rad != 0.0 else "straight"

    def describe(self) -> str:
        v = f"{self.airspeed_mps:.2f} m/s" + (" (guess)" if self.solve_for == "airspeed" else "")
        gam = f"{math.degrees(self.gamma_rad):.2f} deg" + (
            " (guess)" if self.solve_for == "gamma" else ""
        )
        s = f"V = {v}, h = {self.altitude_m:.0f} m, gamma = {gam}"
        if self.turn_rate_radps is not None:
            s += f", turn rate {math.degrees(self.turn_rate_radps):.3f} deg/s"
        if self.bank_rad is not None:
            s += f", bank {math.degrees(self.bank_rad):.2f} deg"
        if self.sideslip_rad:
            s += f", sideslip {math.degrees(self.sideslip_rad):.2f} deg"
        if self.load_factor is not None:
            s += f", pull-up n = {self.load_factor:.3f}"
        if self.throttle is not None:
            s += f", throttle held at {self.throttle:g} (solving for {self.solve_for})"
        return s


@dataclass(frozen=True)
class TrimPoint:
    """A trimmed flight condition.

    Attributes
    ----------
    spec : TrimSpec
    state : ndarray (N_STATES,)  plant state (quaternion form, :mod:`flight_sim.rigid_body`; states
                                 past the 13 rigid-body ones at equilibrium, e.g. engine power)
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
    atmosphere_note : str        the plant's atmosphere: US76, or its density / sound-speed
                                 overrides (``FixedWingPlant.atmosphere_note``)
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
    atmosphere_note: str = ""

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
        rho_src = (
            "override"
            if self.density_override_kgpm3 is not None
            else (self.atmosphere_note or "US76")
        )
        lines.append(
            f"  V {self.airspeed_mps:.3f} m/s  gamma {math.degrees(self.gamma_rad):.4f} deg  "
            f"turn rate {math.degrees(self.turn_rate_radps):.4f} deg/s  "
            f"q {math.degrees(float(self.euler_state[10])):.4f} deg/s"
        )
        lines.append(
            f"  Mach {self.mach:.4f}  qbar {self.qbar_pa:.1f} Pa  rho {self.rho_kgpm3:.5f} kg/m^3 "
            f"({rho_src})  "
            f"n {self.load_factor:.4f}  residual {self.residual:.2e}"
        )
        if self.atmosphere_note and self.atmosphere_note != "US76":
            lines.append(f"  atmosphere: {self.atmosphere_note}")
        return "\n".join(lines)


@dataclass(frozen=True)
class TrimResult:
    """Outcome of :func:`solve_trim`: ``point`` when ``ok``, else ``reason``."""

    ok: bool
    reason: str
    point: TrimPoint | None = None


@dataclass(frozen=True)
class _Vars:
    """One value of the trim unknowns, with the given quantities filled in (SI, radians)."""

    alpha: float
    beta: float
    phi: float
    theta: float
    omega: float  # turn rate ψ̇ [rad/s]
    v: float  # airspeed [m/s]
    gamma: float  # flight-path angle [rad]
    controls: npt.NDArray[np.float64]


def _pull_up_rate(plant, spec, v, gamma):
    """q = γ̇ = (n − cos γ) g / V [rad/s] of a wings-level pull-up (module docstring); 0 when the
    spec is not one."""
    if spec.load_factor is None:
        return 0.0
    return (spec.load_factor - math.cos(gamma)) * plant.g_mps2 / v


def _build_state(plant, spec, var):
    v = var.v
    phi, theta, omega = var.phi, var.theta, var.omega
    xe = np.zeros(12)
    xe[2] = -spec.altitude_m
    xe[3] = phi
    xe[4] = theta
    xe[5] = spec.heading_rad
    ca, sa = math.cos(var.alpha), math.sin(var.alpha)
    cb, sb = math.cos(var.beta), math.sin(var.beta)
    v_air = np.array([v * ca * cb, v * sb, v * sa * cb])
    wind = plant.wind_ned_mps(0.0)
    dcm = frames.dcm_frd_from_ned_euler(phi, theta, spec.heading_rad)
    xe[6:9] = v_air + dcm @ wind
    xe[9] = -omega * math.sin(theta)
    xe[10] = omega * math.sin(phi) * math.cos(theta) + _pull_up_rate(plant, spec, v, var.gamma)
    xe[11] = omega * math.cos(phi) * math.cos(theta)
    return xe, dcm, v_air


def _layout(spec):
    """Names of the free variables for this spec."""
    if not spec.is_turn:
        names = ["alpha", "theta", "phi", "elevator", "aileron", "rudder", "throttle"]
    else:
        third = "phi" if spec.turn_rate_radps is not None else "omega"
        names = ["alpha", "beta", "theta", third, "elevator", "aileron", "rudder", "throttle"]
    if spec.throttle is not None:
        names[names.index("throttle")] = "gamma" if spec.solve_for == "gamma" else "airspeed"
    return tuple(names)


def _unpack(spec, names, z):
    d = dict(zip(names, z, strict=True))
    if spec.is_turn:
        beta = d["beta"]
        if spec.turn_rate_radps is not None:
            omega, phi = spec.turn_rate_radps, d["phi"]
        else:
            omega, phi = d["omega"], spec.bank_rad
    else:
        beta, omega, phi = spec.sideslip_rad, 0.0, d["phi"]
    throttle = d["throttle"] if spec.throttle is None else spec.throttle
    u = np.array([d["elevator"], d["aileron"], d["rudder"], throttle])
    return _Vars(
        alpha=d["alpha"],
        beta=beta,
        phi=phi,
        theta=d["theta"],
        omega=omega,
        v=d.get("airspeed", spec.airspeed_mps),
        gamma=d.get("gamma", spec.gamma_rad),
        controls=u,
    )


def _residuals(plant, spec, names, z, xdot):
    var = _unpack(spec, names, z)
    xe, dcm, v_air = _build_state(plant, spec, var)
    x = plant.complete_state(rigid_body.state_from_euler_state(xe), var.controls)
    plant.rhs(0.0, x, var.controls, xdot)
    g = plant.g_mps2
    res = [xdot[7] / g, xdot[8] / g, xdot[9] / g, xdot[10], xdot[11], xdot[12]]
    v_air_ned = dcm.T @ v_air
    res.append(math.asin(max(-1.0, min(1.0, -v_air_ned[2] / var.v))) - var.gamma)
    if spec.is_turn:
        # Lateral specific force f_y = v̇ + (r u − p w) − g_y  (non-gravity side force / m).
        f_y = xdot[8] + (xe[11] * xe[6] - xe[9] * xe[8]) - g * dcm[1, 2]
        res.append(f_y / g)
    return np.array(res)


#: The α search bound [rad] for a model without data past it; a table model whose data reach
#: further (the F-16's to 45°) is searched to its data's span plus :data:`ALPHA_DATA_MARGIN_RAD`
#: (the book trims it at 45.6° at 130 ft/s, extrapolating its last α interval).
ALPHA_BOUND_RAD = math.radians(30.0)
ALPHA_DATA_MARGIN_RAD = math.radians(5.0)


def _alpha_bounds(plant):
    """(lo, hi) [rad] of the α search: ±:data:`ALPHA_BOUND_RAD`, widened to the aero data's α span
    (``plant.aero.validity``) plus :data:`ALPHA_DATA_MARGIN_RAD` where that is wider, never past
    ±80° (a trim there is not one a fixed wing flies)."""
    lo, hi = -ALPHA_BOUND_RAD, ALPHA_BOUND_RAD
    validity = getattr(getattr(plant, "aero", None), "validity", None)
    a_min = getattr(validity, "alpha_min_rad", None)
    a_max = getattr(validity, "alpha_max_rad", None)
    cap = math.radians(80.0)
    if a_min is not None and math.isfinite(a_min) and a_min > -cap:
        lo = min(lo, max(a_min - ALPHA_DATA_MARGIN_RAD, -cap))
    if a_max is not None and math.isfinite(a_max) and a_max < cap:
        hi = max(hi, min(a_max + ALPHA_DATA_MARGIN_RAD, cap))
    return lo, hi


def _bounds(plant, spec, names):
    act = plant.actuators
    lo, hi = [], []
    gamma = TRIM["gamma_rad"]
    wide = {
        "alpha": _alpha_bounds(plant),
        "beta": (-math.radians(30.0), math.radians(30.0)),
        "theta": (-math.radians(85.0), math.radians(85.0)),
        "phi": (-math.radians(85.0), math.radians(85.0)),
        "omega": (-1.0, 1.0),
        "gamma": (gamma.min, gamma.max),
        # A speed search from a third to three times the guess: beyond that the guess is not one.
        "airspeed": (spec.airspeed_mps / 3.0, 3.0 * spec.airspeed_mps),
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
        "gamma": spec.gamma_rad,
        "airspeed": v,
    }
    z0 = np.array([guess[n] for n in names])
    # Keep the guess strictly inside the bounds.
    span = hi - lo
    return np.minimum(np.maximum(z0, lo + 0.01 * span), hi - 0.01 * span)


def _saturation_reason(plant, names, z, lo, hi):
    """(messages, names of the saturated controls) for the unknowns at a bound."""
    msgs, saturated = [], []
    for i, n in enumerate(names):
        tol = 1e-6 * max(1.0, hi[i] - lo[i])
        if n in CONTROL_NAMES:
            unit_rad = CONTROL_UNITS[CONTROL_NAMES.index(n)] == "rad"
            for bound, which in ((lo[i], "lower"), (hi[i], "upper")):
                if abs(z[i] - bound) <= tol:
                    val = f"{math.degrees(bound):.1f} deg" if unit_rad else f"{bound:g}"
                    msgs.append(f"{n} saturates at {val} ({which} limit)")
                    saturated.append((n, float(bound)))
        else:
            for bound in (lo[i], hi[i]):
                if abs(z[i] - bound) <= tol:
                    if n == "omega":
                        val = f"{bound:g} rad/s"
                    elif n == "airspeed":
                        val = f"{bound:.1f} m/s"
                    else:
                        val = f"{math.degrees(bound):.1f} deg"
                    msgs.append(f"{n} reaches the trim search bound {val}")
    return msgs, saturated


def _held_throttle_hint(plant, spec, throttle):
    """With the throttle held at a limit it saturated at: the γ the aircraft flies there, as a
    clause for the failure reason ("" when that trim fails too)."""
    try:
        alt = replace(spec, throttle=throttle, solve_for="gamma")
    except ValueError:
        return ""
    r = solve_trim(plant, alt)
    if not r.ok or r.point is None:
        return ""
    return (
        f"; with the throttle held at {throttle:g} the steady flight path at this speed is "
        f"gamma = {math.degrees(r.point.gamma_rad):.2f} deg (a held throttle frees gamma: "
        f"TrimSpec(throttle={throttle:g}), --throttle {throttle:g}, initial.throttle: "
        f"{throttle:g}; solve_for airspeed frees the speed instead)"
    )


def _where(plant, spec):
    """The trim condition for a message: the spec and its Mach."""
    return (
        f"{spec.describe()} (Mach {spec.airspeed_mps / plant.atmosphere(spec.altitude_m)[1]:.3f})"
    )


def _compiled_solve(plant, spec, names, z0, lo, hi, x_scale, tol, fun):
    """(The trim unknowns, their Python residuals) from the compiled Newton solve
    (:mod:`flight_sim.trim_kernels`) for a plant whose right-hand side is the stability-derivative
    kernel, or None: another plant, or a
    solve that did not end where the least-squares path would return the same root (residual
    within ``tol`` by the Python residuals ``fun``, every unknown off its bounds by more than the
    saturation test's margin of :func:`_saturation_reason`)."""
    compiled_sd = getattr(plant, "compiled_kernel", "") == "stability_derivative"
    params = plant.kernel_params() if compiled_sd else None
    # the base class's rhs is the kernel for a compiled plant (a subclass may add states or terms)
    rhs = getattr(type(plant), "rhs", None)
    if (
        params is None
        or len(plant.STATE_NAMES) != 13
        or getattr(rhs, "__qualname__", "") != "FixedWingPlant.rhs"
    ):
        return None
    slot = np.full(len(trim_kernels.VARS), -1, dtype=np.int64)
    for i, n in enumerate(names):
        slot[trim_kernels.VARS.index(n)] = i
    given = np.zeros(len(trim_kernels.VARS))
    if spec.is_turn:
        if spec.turn_rate_radps is not None:
            given[trim_kernels.VARS.index("omega")] = spec.turn_rate_radps
        else:
            given[trim_kernels.VARS.index("phi")] = spec.bank_rad
    else:
        given[trim_kernels.VARS.index("beta")] = spec.sideslip_rad
    given[trim_kernels.VARS.index("throttle")] = 0.0 if spec.throttle is None else spec.throttle
    given[trim_kernels.VARS.index("gamma")] = spec.gamma_rad
    given[trim_kernels.VARS.index("airspeed")] = spec.airspeed_mps
    spec_f = np.array(
        [
            spec.altitude_m,
            spec.heading_rad,
            plant.g_mps2,
            math.nan if spec.load_factor is None else spec.load_factor,
            1.0 if spec.is_turn else 0.0,
        ]
    )
    wind = np.ascontiguousarray(plant.wind_ned_mps(0.0), dtype=float)
    z = np.array(z0, dtype=float)
    try:
        outcome, _ = trim_kernels.trim_newton(
            z, lo, hi, x_scale, slot, given, spec_f, wind, params
        )
    except (ValueError, FloatingPointError, ZeroDivisionError, np.linalg.LinAlgError):
        return None
    if outcome != trim_kernels.CONVERGED or not np.all(np.isfinite(z)):
        return None
    margin = 1e-6 * np.maximum(1.0, hi - lo)
    if np.any(z - lo <= margin) or np.any(hi - z <= margin):
        return None
    res = fun(z)
    if not float(np.max(np.abs(res))) <= tol:
        return None
    return z, res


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
    lo, hi = _bounds(plant, spec, names)
    if spec.throttle is not None:
        t_lo, t_hi = plant.actuators.lower[THROTTLE], plant.actuators.upper[THROTTLE]
        if not t_lo <= spec.throttle <= t_hi:
            return TrimResult(
                False,
                f"throttle {spec.throttle:g} is outside the vehicle's throttle limits "
                f"[{t_lo:g}, {t_hi:g}]",
            )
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
    x_scale = np.maximum(hi - lo, 1e-3) * 0.1
    fast = _compiled_solve(plant, spec, names, z0, lo, hi, x_scale, tol, fun)
    if fast is not None:
        where = ""  # only failures name the condition
        z, res = fast
        worst = float(np.max(np.abs(res)))
    else:
        where = _where(plant, spec)
        # imported here: a simulator that trims by the compiled Newton solve never needs scipy's
        # optimizer, whose import is a third of its process start-up
        from scipy.optimize import least_squares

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
                x_scale=x_scale,
            )
        except (ValueError, FloatingPointError, ZeroDivisionError) as exc:
            return TrimResult(False, f"trim at {where}: the model could not be evaluated ({exc})")
        z = sol.x
        res = fun(z)
        worst = float(np.max(np.abs(res)))
    if not np.isfinite(worst) or worst > tol:
        sat, saturated = _saturation_reason(plant, names, z, lo, hi)
        if sat:
            reason = f"trim not reachable at {where}: " + "; ".join(sat)
            held = [b for n, b in saturated if n == "throttle"]
            if held and spec.throttle is None:
                reason += _held_throttle_hint(plant, spec, held[0])
        else:
            reason = (
                f"trim not found at {where}: residual {worst:.3g} left "
                f"(no control saturated; {sol.message})"
            )
        return TrimResult(False, reason)
    var = _unpack(spec, names, z)
    u = var.controls
    xe, dcm, v_air = _build_state(plant, spec, var)
    x = plant.complete_state(rigid_body.state_from_euler_state(xe), u)
    status = plant.check_validity(x)
    if not status.ok:
        return TrimResult(
            False,
            f"trim at {where or _where(plant, spec)} leaves the model's data range: "
            + "; ".join(status.reasons),
        )
    air = plant.air_data(x)
    force, _, _ = plant.forces_moments(x, u)
    load_factor = -force[2] / (plant.mass_props.mass_kg * plant.g_mps2)
    v_air_ned = dcm.T @ v_air
    gamma = math.asin(-v_air_ned[2] / var.v)
    point = TrimPoint(
        spec=spec,
        state=x,
        euler_state=xe,
        controls=u,
        alpha_rad=var.alpha,
        beta_rad=air.beta_rad,
        phi_rad=var.phi,
        theta_rad=var.theta,
        psi_rad=spec.heading_rad,
        gamma_rad=gamma,
        turn_rate_radps=var.omega,
        airspeed_mps=air.airspeed_mps,
        mach=air.mach,
        qbar_pa=air.qbar_pa,
        rho_kgpm3=air.rho_kgpm3,
        density_override_kgpm3=plant.density_override_kgpm3,
        load_factor=float(load_factor),
        residual=worst,
        atmosphere_note=plant.atmosphere_note(),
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
    neither, the plant's nominal condition (``plant.nominal``: speed, altitude and its flight-path
    group γ, throttle, solve_for), straight and wings level.
    """
    if spec is None:
        if not spec_kw:
            nominal = plant.nominal
            if nominal is None:
                raise ValueError(
                    "no trim condition given and the vehicle file has no 'nominal' section"
                )
            spec_kw = {
                "airspeed_mps": nominal.airspeed_mps,
                "altitude_m": nominal.altitude_m,
                **nominal.flight_path_keywords(),
            }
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
