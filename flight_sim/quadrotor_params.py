"""Quadrotor parameters and geometry: state and input layout, the X rotor layout, the mixer and its
inverse (seed 001, "Control forces and moments") and :class:`QuadrotorParams`.  Conventions (rotor
numbering, spin directions, mixer rows) are those of the :mod:`flight_sim.quadrotor` docstring."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from flight_sim import rigid_body
from flight_sim.constants import G0_MPS2

N_ROTORS = 4
STATE_NAMES = rigid_body.STATE_NAMES + tuple(f"omega_rotor_{i}_radps" for i in range(N_ROTORS))
STATE_UNITS = rigid_body.STATE_UNITS + ("rad/s",) * N_ROTORS
N_STATES = len(STATE_NAMES)
ROTOR_SPEED = slice(13, 13 + N_ROTORS)
INPUT_NAMES = tuple(f"rotor_{i}" for i in range(N_ROTORS))
INPUT_UNITS = ("rad/s",) * N_ROTORS
#: Wrench layout of the mixer, the seed's control vector.
WRENCH_NAMES = ("Z_c", "L_c", "M_c", "N_c")
WRENCH_UNITS = ("N", "N m", "N m", "N m")

#: Spin direction of each rotor seen from above: +1 clockwise (spin vector +z_frd), −1
#: counter-clockwise.
X_SPIN = (1, -1, 1, -1)
#: Unit-arm X positions (x_frd, y_frd) of rotors 0..3, multiplied by d/√2.
X_SIGNS = ((1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0))

#: Largest acceptable condition number of the mixer; beyond it the allocation is treated as
#: singular.
MIXER_MAX_COND = 1e8


#: A float64 array (state, inputs, parameters); the shapes are in each docstring.
_F64 = npt.NDArray[np.float64]


def x_layout(arm_m: float) -> tuple[tuple[float, float], ...]:
    """Rotor positions ((x, y) FRD [m], ...) of the seed's X configuration with arm ``arm_m``
    [m]."""
    a = arm_m / math.sqrt(2.0)
    return tuple((sx * a, sy * a) for sx, sy in X_SIGNS)


def mixer_matrix(
    rotor_xy_frd_m: Sequence[Sequence[float]], spin: Sequence[float], k_m_m: float
) -> _F64:
    """Control allocation M (4×4): ``[Z_c, L_c, M_c, N_c] = M · f`` (seed 001).

    Parameters
    ----------
    rotor_xy_frd_m : sequence of 4 (x, y) [m]
        Rotor hub positions in FRD relative to the CG (rotor plane through the CG).
    spin : sequence of 4 of ±1
        +1 clockwise seen from above (reaction yaw torque −k_m f), −1 counter-clockwise.
    k_m_m : float
        Torque-to-thrust ratio k_m = τ/f [m].

    Returns
    -------
    ndarray (4, 4); rows Z_c [N], L_c, M_c, N_c [N m] per newton of rotor thrust.
    """
    m = np.empty((4, N_ROTORS))
    for i, ((x, y), s) in enumerate(zip(rotor_xy_frd_m, spin, strict=True)):
        m[0, i] = -1.0
        m[1, i] = -y
        m[2, i] = x
        m[3, i] = -s * k_m_m
    return m


def mixer_inverse_x(arm_m: float, k_m_m: float) -> _F64:
    """Analytic inverse of the X mixer: ``f = M⁻¹ [Z_c, L_c, M_c, N_c]`` (the seed's "invert"
    step).

    The rows of the sign pattern are orthogonal, so ``M⁻¹ = ¼ · Mᵀ`` with each row of M divided by
    its squared scale: ``f_i = ¼ (−Z_c − y_i/a² L_c + x_i/a² M_c − s_i N_c / k_m)`` with a = d/√2.
    """
    a = arm_m / math.sqrt(2.0)
    inv = np.empty((N_ROTORS, 4))
    for i, ((sx, sy), s) in enumerate(zip(X_SIGNS, X_SPIN, strict=True)):
        inv[i] = 0.25 * np.array([-1.0, -sy / a, sx / a, -s / k_m_m])
    return inv


@dataclass(frozen=True)
class QuadrotorParams:
    """Physical parameters of a quadrotor; validated on construction.

    Attributes
    ----------
    name : str
    mass_kg : float
        Mass [kg], > 0.
    inertia_diag_kgm2 : tuple (I_x, I_y, I_z)
        Principal moments of inertia about the CG in FRD [kg m²], each > 0 (products are zero).
    arm_m : float
        Distance CG → rotor hub d [m], > 0 (X layout: rotors at d/√2 (±1, ±1)).
    k_f : float
        Thrust coefficient [N/(rad/s)²], f = k_f ω², > 0.
    k_m_m : float
        Torque-to-thrust ratio [m], τ = k_m f, > 0.
    motor_time_constant_s : float
        First-order motor lag τ_m [s], > 0.
    omega_min_radps, omega_max_radps : float
        Rotor speed limits [rad/s], 0 ≤ min < max.
    drag_nu_kgpm : float
        Translational drag ν [kg/m] (force −ν V_a v_a), ≥ 0.
    drag_mu_kgm2 : float
        Rotational drag μ [N m/(rad/s)² = kg m²] (moment −μ|ω|ω), ≥ 0.
    rotor_xy_frd_m : tuple of 4 (x, y), optional
        Rotor positions [m]; default the X layout from ``arm_m``.
    spin : tuple of 4 of ±1, optional
        Spin directions (see :data:`X_SPIN`); default X_SPIN.
    g_mps2 : float
        Gravity [m/s²].
    """

    name: str
    mass_kg: float
    inertia_diag_kgm2: tuple[float, float, float]
    arm_m: float
    k_f: float
    k_m_m: float
    motor_time_constant_s: float
    omega_min_radps: float
    omega_max_radps: float
    drag_nu_kgpm: float = 0.0
    drag_mu_kgm2: float = 0.0
    #: None: the X layout of ``arm_m`` (:func:`x_layout`), filled in by ``__post_init__``.
    rotor_xy_frd_m: tuple[tuple[float, float], ...] | None = None
    spin: tuple[float, ...] = X_SPIN
    g_mps2: float = G0_MPS2
    mixer: _F64 = field(init=False, repr=False, compare=False)
    mixer_inv: _F64 = field(init=False, repr=False, compare=False)
    mass_props: rigid_body.MassProperties = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        def positive(name: str, value: float, allow_zero: bool = False) -> None:
            ok = np.isfinite(value) and (value >= 0.0 if allow_zero else value > 0.0)
            if not ok:
                rng = "[0, inf)" if allow_zero else "(0, inf)"
                raise ValueError(f"{name} must be finite and in {rng}, got {value!r}")

        positive("mass_kg", self.mass_kg)
        inertia = tuple(float(v) for v in self.inertia_diag_kgm2)
        if len(inertia) != 3:
            raise ValueError("inertia_diag_kgm2 must have 3 entries (I_x, I_y, I_z)")
        for axis, value in zip("xyz", inertia, strict=True):
            positive(f"I_{axis}", value)
        object.__setattr__(self, "inertia_diag_kgm2", inertia)
        positive("arm_m", self.arm_m)
        positive("k_f", self.k_f)
        positive("k_m_m", self.k_m_m)
        positive("motor_time_constant_s", self.motor_time_constant_s)
        positive("omega_min_radps", self.omega_min_radps, allow_zero=True)
        positive("omega_max_radps", self.omega_max_radps)
        if not self.omega_max_radps > self.omega_min_radps:
            raise ValueError(
                f"omega_max_radps ({self.omega_max_radps}) must exceed "
                f"omega_min_radps ({self.omega_min_radps})"
            )
        positive("drag_nu_kgpm", self.drag_nu_kgpm, allow_zero=True)
        positive("drag_mu_kgm2", self.drag_mu_kgm2, allow_zero=True)
        positive("g_mps2", self.g_mps2)
        xy = x_layout(self.arm_m) if self.rotor_xy_frd_m is None else self.rotor_xy_frd_m
        xy = tuple((float(p[0]), float(p[1])) for p in xy)
        if len(xy) != N_ROTORS or not np.all(np.isfinite(xy)):
            raise ValueError("rotor_xy_frd_m must hold 4 finite (x, y) pairs")
        spin = tuple(int(s) for s in self.spin)
        if len(spin) != N_ROTORS or any(s not in (-1, 1) for s in spin):
            raise ValueError(f"spin must be 4 entries of +1 (CW) or -1 (CCW), got {self.spin!r}")
        object.__setattr__(self, "rotor_xy_frd_m", xy)
        object.__setattr__(self, "spin", spin)
        mixer = mixer_matrix(xy, spin, self.k_m_m)
        cond = np.linalg.cond(mixer)
        if not np.isfinite(cond) or cond > MIXER_MAX_COND:
            raise ValueError(
                f"mixer is not invertible (condition number {cond:.3g} > {MIXER_MAX_COND:g}): "
                "rotor positions and spin directions must give independent Z, L, M, N"
            )
        object.__setattr__(self, "mixer", mixer)
        object.__setattr__(self, "mixer_inv", np.linalg.inv(mixer))
        object.__setattr__(
            self,
            "mass_props",
            rigid_body.MassProperties(self.mass_kg, rigid_body.inertia_tensor(*inertia)),
        )
        if self.hover_omega_radps >= self.omega_max_radps:
            raise ValueError(
                f"cannot hover: hover rotor speed {self.hover_omega_radps:.1f} rad/s reaches "
                f"omega_max_radps {self.omega_max_radps}"
            )

    @property
    def thrust_min_n(self) -> float:
        """Smallest thrust of one rotor [N] (at omega_min)."""
        return self.k_f * self.omega_min_radps**2

    @property
    def thrust_max_n(self) -> float:
        """Largest thrust of one rotor [N] (at omega_max)."""
        return self.k_f * self.omega_max_radps**2

    @property
    def hover_thrust_n(self) -> float:
        """Thrust per rotor at hover [N], m g / 4."""
        return self.mass_kg * self.g_mps2 / N_ROTORS

    @property
    def hover_omega_radps(self) -> float:
        """Rotor speed at hover [rad/s], sqrt(m g / (4 k_f))."""
        return math.sqrt(self.hover_thrust_n / self.k_f)
