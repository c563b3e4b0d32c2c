"""Gain design of the quadrotor autopilot (:mod:`flight_control.quadrotor`): pole placement and LQR
on the hover models of :mod:`flight_sim.quadrotor_linear`, with the closed-loop eigenvalue report.

The laws and the design rules are written out in the package docstring.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from flight_sim.quadrotor_linear import hover_models
from flight_sim.settings import Setting, SettingGroup

if TYPE_CHECKING:
    from flight_sim.linearize import LinearModel
    from flight_sim.quadrotor import QuadrotorPlant
    from flight_sim.quadrotor_linear import HoverModels
    from flight_sim.quadrotor_params import QuadrotorParams

METHODS: tuple[str, ...] = ("pole_placement", "lqr")

#: Least decay rate a designed hover loop must have [1/s] (its slowest pole's real part ≤ −this):
#: a tenth of the slowest pole a valid spec can ask for (k4 = 1/T with T ≤ 1000 s, POLE_PLACEMENT),
#: so a marginal loop (a pole at ≈ 0 or right of it) is refused, not flown.
MIN_DECAY_PER_S = 1.0e-4


def _check_positive(name: str, value: float) -> None:
    """Raise ValueError naming ``name`` unless ``value`` is a finite number > 0."""
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} must be a finite positive number, got {value!r}")


#: A second-order loop's specification (the gains files' ``attitude``/``altitude``/``yaw``
#: mappings).  ω_n up to 100 rad/s: the quad_controller node's bound (the files had none); the
#: fastest shipped loop is 10 rad/s.
LOOP = SettingGroup(
    "quadrotor gains: pole_placement.<loop>",
    "One second-order loop (attitude, altitude, yaw).",
    (
        Setting("zeta", "-", "damping ratio ζ", None, min=0.0, min_exclusive=True, max=2.0),
        Setting(
            "omega_n_radps",
            "rad/s",
            "natural frequency ω_n",
            None,
            min=0.0,
            min_exclusive=True,
            max=100.0,
        ),
    ),
)

#: The horizontal loops' time constants (the node's upper bounds, the files had none: shipped 0.3-5
#: s).
POLE_PLACEMENT = SettingGroup(
    "quadrotor gains: pole_placement",
    "Time constants of the horizontal loops.",
    (
        Setting(
            "velocity_time_constant_s",
            "s",
            "T_v of the horizontal velocity loops (sets k3)",
            None,
            min=0.0,
            min_exclusive=True,
            max=100.0,
        ),
        Setting(
            "position_time_constant_s",
            "s",
            "T of the horizontal position loops, k4 = 1/T (seed: 5 s)",
            None,
            min=0.0,
            min_exclusive=True,
            max=1000.0,
        ),
    ),
)


@dataclass(frozen=True)
class LoopSpec:
    """Second-order loop specification: damping ratio ζ [-] in (0, 2] and natural frequency ω_n
    [rad/s]."""

    zeta: float
    omega_n_radps: float

    def __post_init__(self) -> None:
        LOOP.check(self)

    def poles(self) -> npt.NDArray[np.inexact[Any]]:
        """The two closed-loop poles [1/s] of λ² + 2ζω_n λ + ω_n² = 0."""
        return np.roots([1.0, 2.0 * self.zeta * self.omega_n_radps, self.omega_n_radps**2])

    @property
    def settling_time_s(self) -> float:
        """Seed's 1 % settling estimate 4.6 / (ζ ω_n) [s]."""
        return 4.6 / (self.zeta * self.omega_n_radps)


@dataclass(frozen=True)
class PolePlacementSpec:
    """Pole-placement specification of all loops.

    Attributes
    ----------
    attitude : LoopSpec
        Roll and pitch inner loops (φ, p) and (θ, q).
    velocity_time_constant_s : float
        T_v [s] of the horizontal velocity loops (sets k3).
    position_time_constant_s : float
        T [s] of the horizontal position loops, k4 = 1/T (seed: 5 s).
    altitude, yaw : LoopSpec
    """

    attitude: LoopSpec
    velocity_time_constant_s: float
    position_time_constant_s: float
    altitude: LoopSpec
    yaw: LoopSpec

    def __post_init__(self) -> None:
        POLE_PLACEMENT.check(self)


@dataclass(frozen=True)
class BrysonWeights:
    """LQR weights by Bryson's rule for one subsystem: largest acceptable state deviations and
    input."""

    max_state: tuple[float, ...]
    max_input: float

    def __post_init__(self) -> None:
        for i, v in enumerate(self.max_state):
            _check_positive(f"max_state[{i}]", v)
        _check_positive("max_input", self.max_input)
        object.__setattr__(self, "max_state", tuple(float(v) for v in self.max_state))

    @property
    def Q(self) -> npt.NDArray[np.float64]:
        """State weight diag(1/x_max²)."""
        return np.diag([1.0 / v**2 for v in self.max_state])

    @property
    def R(self) -> npt.NDArray[np.float64]:
        """Input weight [[1/u_max²]]."""
        return np.array([[1.0 / self.max_input**2]])


@dataclass(frozen=True)
class LqrSpec:
    """Bryson weights of the four hover subsystems (state orders as in
    :mod:`flight_sim.quadrotor_linear`)."""

    longitudinal: BrysonWeights
    lateral: BrysonWeights
    vertical: BrysonWeights
    spin: BrysonWeights

    def __post_init__(self) -> None:
        for name, n in (("longitudinal", 4), ("lateral", 4), ("vertical", 2), ("spin", 2)):
            if len(getattr(self, name).max_state) != n:
                raise ValueError(f"{name}.max_state must have {n} entries")


@dataclass(frozen=True)
class QuadGains:
    """State-feedback gains of the four loops (``Δu = −K Δx`` on the hover models).

    k_lon : (4,) on (x [m], u [m/s], θ [rad], q [rad/s]) → M_c [N m]
    k_lat : (4,) on (y, v, φ, p) → L_c [N m]
    k_vert : (2,) on (z [m], w [m/s]) → Z_c [N]
    k_spin : (2,) on (ψ [rad], r [rad/s]) → N_c [N m]
    """

    method: str
    k_lon: tuple[float, ...]
    k_lat: tuple[float, ...]
    k_vert: tuple[float, ...]
    k_spin: tuple[float, ...]

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise ValueError(f"method must be one of {METHODS}, got {self.method!r}")
        for name, n in (("k_lon", 4), ("k_lat", 4), ("k_vert", 2), ("k_spin", 2)):
            k = tuple(float(v) for v in np.ravel(getattr(self, name)))
            if len(k) != n or not all(math.isfinite(v) for v in k):
                raise ValueError(f"{name} must hold {n} finite numbers, got {k!r}")
            object.__setattr__(self, name, k)
        # The attitude gains must be stabilising (the nonlinear law divides by them).
        if not (
            self.k_lat[2] > 0 and self.k_lat[3] > 0 and self.k_lon[2] > 0 and self.k_lon[3] > 0
        ):
            raise ValueError("attitude gains k2, k1 (k_lat[2:], k_lon[2:]) must be positive")


@dataclass(frozen=True)
class LoopReport:
    """One subsystem: designed poles and the eigenvalues of A − BK on its hover model [1/s]."""

    name: str
    designed_poles: npt.NDArray[np.complex128]
    closed_loop_poles: npt.NDArray[np.complex128]
    A_cl: npt.NDArray[np.float64]


@dataclass(frozen=True)
class DesignReport:
    """Result of :func:`design`: gains, per-loop pole report, the settling-time predictions of the
    seed."""

    gains: QuadGains
    loops: tuple[LoopReport, ...]
    attitude_poles_roll: npt.NDArray[np.complex128]
    attitude_poles_pitch: npt.NDArray[np.complex128]
    inner_settling_time_s: float
    outer_settling_time_s: float

    def loop(self, name: str) -> LoopReport:
        """The report of subsystem ``name`` (``longitudinal``, ``lateral``, ``vertical``,
        ``spin``)."""
        for r in self.loops:
            if r.name == name:
                return r
        raise KeyError(name)


def sort_poles(poles: npt.ArrayLike) -> npt.NDArray[np.complex128]:
    """Poles sorted by real part, then imaginary part (a stable order for comparisons)."""
    poles = np.asarray(poles, dtype=complex)
    return poles[np.lexsort((poles.imag, poles.real))]


def pole_placement_gains(params: QuadrotorParams, spec: PolePlacementSpec) -> QuadGains:
    """Seed 001 pole-placement gains of all loops (module docstring) as :class:`QuadGains`."""
    ix, iy, iz = params.inertia_diag_kgm2
    g, m = params.g_mps2, params.mass_kg
    zeta, wn = spec.attitude.zeta, spec.attitude.omega_n_radps
    k4 = 1.0 / spec.position_time_constant_s
    tv = spec.velocity_time_constant_s

    def axis(inertia: float) -> tuple[float, float, float]:
        k1 = 2.0 * zeta * wn * inertia
        k2 = wn * wn * inertia
        k3 = k2 / (g * tv)
        return k1, k2, k3

    k1x, k2x, k3x = axis(ix)
    k1y, k2y, k3y = axis(iy)
    za, wa = spec.altitude.zeta, spec.altitude.omega_n_radps
    zy, wy = spec.yaw.zeta, spec.yaw.omega_n_radps
    return QuadGains(
        method="pole_placement",
        k_lon=(-k3y * k4, -k3y, k2y, k1y),
        k_lat=(k3x * k4, k3x, k2x, k1x),
        k_vert=(m * wa * wa, 2.0 * za * wa * m),
        k_spin=(iz * wy * wy, 2.0 * zy * wy * iz),
    )


def lqr_gains(models: HoverModels, spec: LqrSpec) -> QuadGains:
    """LQR gains (python-control ``lqr``) on the decoupled hover models; returns
    :class:`QuadGains`."""
    import control

    ks: dict[str, tuple[float, ...]] = {}
    for name in ("longitudinal", "lateral", "vertical", "spin"):
        model, w = getattr(models, name), getattr(spec, name)
        k, _, _ = control.lqr(model.A, model.B, w.Q, w.R)
        ks[name] = tuple(float(v) for v in np.asarray(k).ravel())
    return QuadGains("lqr", ks["longitudinal"], ks["lateral"], ks["vertical"], ks["spin"])


def closed_loop(
    model: LinearModel, k: Sequence[float] | npt.NDArray[np.float64]
) -> npt.NDArray[np.float64]:
    """A − B K of a one-input hover subsystem; ``k`` (n,)."""
    return model.A - model.B @ np.asarray(k, dtype=float).reshape(1, -1)


def design(plant: QuadrotorPlant, method: str, spec: PolePlacementSpec | LqrSpec) -> DesignReport:
    """Design the gains and report the closed-loop eigenvalues of A − BK on the hover models.

    Parameters
    ----------
    plant : flight_sim.quadrotor.QuadrotorPlant
    method : "pole_placement" (spec: :class:`PolePlacementSpec`) or "lqr" (spec: :class:`LqrSpec`)

    Returns
    -------
    DesignReport
        For pole placement, a loop's ``designed_poles`` are the seed's targets: the attitude pair,
        −1/T_v and −1/T for the horizontal loops, the (ζ, ω_n) pairs for altitude and yaw.  For LQR
        they are the LQR closed-loop poles.  ``attitude_poles_roll/pitch`` are the eigenvalues of
        the (φ, p) / (θ, q) inner loops alone (exactly the attitude spec's poles under pole
        placement).
    """
    models = hover_models(plant)
    designed: dict[str, npt.NDArray[np.inexact[Any]]] | None
    if method == "pole_placement":
        if not isinstance(spec, PolePlacementSpec):
            raise TypeError("pole_placement needs a PolePlacementSpec")
        gains = pole_placement_gains(plant.params, spec)
        att = spec.attitude.poles()
        horizontal = np.concatenate(
            [att, [-1.0 / spec.velocity_time_constant_s, -1.0 / spec.position_time_constant_s]]
        )
        designed = {
            "longitudinal": horizontal,
            "lateral": horizontal,
            "vertical": spec.altitude.poles(),
            "spin": spec.yaw.poles(),
        }
        inner_ts = spec.attitude.settling_time_s
        outer_ts = 5.0 * spec.position_time_constant_s
    elif method == "lqr":
        if not isinstance(spec, LqrSpec):
            raise TypeError("lqr needs an LqrSpec")
        gains = lqr_gains(models, spec)
        designed = None
        inner_ts = outer_ts = float("nan")
    else:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    loops = []
    for name, k in (
        ("longitudinal", gains.k_lon),
        ("lateral", gains.k_lat),
        ("vertical", gains.k_vert),
        ("spin", gains.k_spin),
    ):
        a_cl = closed_loop(getattr(models, name), k)
        cl = sort_poles(np.linalg.eigvals(a_cl))
        loops.append(LoopReport(name, sort_poles(designed[name]) if designed else cl, cl, a_cl))
    # Inner attitude loops alone: states (φ, p) and (θ, q) are entries 2, 3 of the 4-state models.
    roll = sort_poles(
        np.linalg.eigvals(closed_loop(_sub(models.lateral, (2, 3)), gains.k_lat[2:]))
    )
    pitch = sort_poles(
        np.linalg.eigvals(closed_loop(_sub(models.longitudinal, (2, 3)), gains.k_lon[2:]))
    )
    # The seed's pole placement assumes the attitude loop much faster than the velocity loop
    # (k3 = k2/(g T_v) treats it as instantaneous).  When it is not, the realised poles of A − BK
    # leave the designed ones and cross into the right half plane: on the x500 (T_v = 0.4 s) at
    # attitude ω_n ≤ 2 rad/s (pair 0.018 ± 1.88i at 2, 0.24 ± 0.75i at 0.5: the quad_controller
    # parameter `tuning.attitude_omega_n_radps 0.5` flew 18 m into the ground).  Refuse such a
    # design: every pole must have a real part ≤ −MIN_DECAY_PER_S.
    for r in loops:
        worst = r.closed_loop_poles[np.argmax(r.closed_loop_poles.real)]
        if worst.real > -MIN_DECAY_PER_S:
            raise ValueError(
                f"the {r.name} closed loop on the hover model is not stable (pole "
                f"{worst.real:.3g}{worst.imag:+.3g}i 1/s, need a real part <= "
                f"-{MIN_DECAY_PER_S:g}): the attitude loop must be much faster than the velocity "
                "loop (raise attitude omega_n or velocity_time_constant_s)"
            )
    if method == "lqr":
        slow = max(r.closed_loop_poles.real.max() for r in loops[:2])
        fast = max(roll.real.max(), pitch.real.max())
        inner_ts, outer_ts = 4.6 / -fast, 4.6 / -slow
    return DesignReport(gains, tuple(loops), roll, pitch, inner_ts, outer_ts)


def _sub(model: LinearModel, idx: Sequence[int]) -> LinearModel:
    """The model on the states at positions ``idx`` (all inputs kept)."""
    return model.submodel([model.x_names[i] for i in idx])
