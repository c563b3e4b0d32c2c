"""Rigid-body 6-DOF equations of motion over a flat Earth (seed 001, "General equations of
motion").

State layout (flat ``np.ndarray``, 13 entries; attitude as a unit quaternion, see ``frames``):

======  =================  =====  ===============================================================
index   name               unit   meaning
======  =================  =====  ===============================================================
0..2    pos_ned            m      position of the CG in NED (north, east, down)
3..6    quat_frd_from_ned  -      attitude [w, x, y, z] of FRD relative to NED
7..9    vel_frd            m/s    velocity of the CG relative to Earth, FRD components (u, v, w)
10..12  omega_frd          rad/s  body rates relative to Earth (inertial, flat Earth) (p, q, r)
======  =================  =====  ===============================================================

The seeds' 12-state form (x, y, z, φ, θ, ψ, u, v, w, p, q, r) is available through
:func:`euler_state_from_state` / :func:`state_from_euler_state`; trim and linearization use it.

Equations (seed 001), F and M the non-gravity force [N] and moment about the CG [N m] in FRD:

* ṗ_ned = R_B^E v_frd
* q̇ = ½ q ⊗ [0, ω] + k (1 − |q|²) q      (the last term keeps |q| = 1 against round-off)
* v̇_frd = F/m + R_E^B [0, 0, g] − ω × v
* ω̇ = J⁻¹ (M − ω × J ω)

With J having only the I_xz product (symmetric aircraft), ``J⁻¹ (M − ω × Jω)`` is exactly the
seed's Γ1..Γ8 form (ṗ = Γ1 pq − Γ2 qr + Γ3 L + Γ4 N, q̇ = Γ5 pr − Γ6 (p² − r²) + M/J_y,
ṙ = Γ7 pq − Γ1 qr + Γ4 L + Γ8 N); :func:`gamma_coefficients` gives them and a test checks the
equivalence.  The general matrix form also accepts I_xy and I_yz.

Seed erratum (re-derived): seed 001 prints ṙ = Γ7 pq − Γ8 qr and the first entry of J⁻¹ as ``I_z``.
Inverting J = [[I_x, 0, −I_xz], [0, I_y, 0], [−I_xz, 0, I_z]] gives J⁻¹ = [[I_z/Γ, 0, I_xz/Γ],
[0, 1/I_y, 0], [I_xz/Γ, 0, I_x/Γ]], and expanding J⁻¹ (−ω × Jω) gives the r-row coefficient of qr
as −Γ1 (the same Γ1 as in ṗ), not −Γ8 (Beard & McLain, "Small Unmanned Aircraft", eq. 3.17,
agrees). The code implements the matrix form; the Γ form is the test's cross-check.

Speed: :func:`derivatives` runs the compiled kernel of :mod:`flight_sim.kernels` when numba is
installed (its pure-Python source, :func:`derivatives_reference`, is what the physics tests
integrate).

Inertia sign convention: products of inertia are I_xz = ∫ x z dm (Etkin's and Beard & McLain's);
the tensor is J = [[I_x, −I_xy, −I_xz], [−I_xy, I_y, −I_yz], [−I_xz, −I_yz, I_z]].
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from flight_sim import frames, kernels
from flight_sim.constants import G0_MPS2

STATE_NAMES = (
    "x_n_m",
    "y_e_m",
    "z_d_m",
    "quat_w",
    "quat_x",
    "quat_y",
    "quat_z",
    "u_mps",
    "v_mps",
    "w_mps",
    "p_radps",
    "q_radps",
    "r_radps",
)
STATE_UNITS = ("m", "m", "m", "-", "-", "-", "-", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s")
N_STATES = 13
POS_NED = slice(0, 3)
QUAT = slice(3, 7)
VEL_FRD = slice(7, 10)
OMEGA_FRD = slice(10, 13)

#: The seeds' 12-state Euler-angle layout, used by trim and linearization.
EULER_STATE_NAMES = (
    "x_n_m",
    "y_e_m",
    "z_d_m",
    "phi_rad",
    "theta_rad",
    "psi_rad",
    "u_mps",
    "v_mps",
    "w_mps",
    "p_radps",
    "q_radps",
    "r_radps",
)
EULER_STATE_UNITS = (
    "m",
    "m",
    "m",
    "rad",
    "rad",
    "rad",
    "m/s",
    "m/s",
    "m/s",
    "rad/s",
    "rad/s",
    "rad/s",
)
EULER = slice(3, 6)

#: Gain of the quaternion-norm restoring term [1/s]; small against any body rate of interest.
QUAT_NORM_GAIN_PER_S = kernels.QUAT_NORM_GAIN_PER_S


def inertia_tensor(
    ixx: float, iyy: float, izz: float, ixz: float = 0.0, ixy: float = 0.0, iyz: float = 0.0
) -> npt.NDArray[np.float64]:
    """Inertia tensor J [kg m²] in FRD from moments and products (products = ∫ x z dm etc.)."""
    return np.array([[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]], dtype=float)


def gamma_coefficients(ixx: float, iyy: float, izz: float, ixz: float) -> tuple[float, ...]:
    """The seed's Γ1..Γ8 (seed 001, Γ = J_x J_z − J_xz²), returned as a tuple (Γ1, ..., Γ8)."""
    g = ixx * izz - ixz * ixz
    return (
        ixz * (ixx - iyy + izz) / g,
        (izz * (izz - iyy) + ixz * ixz) / g,
        izz / g,
        ixz / g,
        (izz - ixx) / iyy,
        ixz / iyy,
        ((ixx - iyy) * ixx + ixz * ixz) / g,
        ixx / g,
    )


@dataclass(frozen=True)
class MassProperties:
    """Mass [kg] and inertia tensor about the CG in FRD [kg m²]; validated on construction."""

    mass_kg: float
    inertia_frd_kgm2: npt.NDArray[np.float64]
    if TYPE_CHECKING:  # set in __post_init__, not a constructor argument
        _inertia_inv: npt.NDArray[np.float64] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not (np.isfinite(self.mass_kg) and self.mass_kg > 0.0):
            raise ValueError(f"mass_kg must be a finite positive number, got {self.mass_kg!r}")
        j = np.asarray(self.inertia_frd_kgm2, dtype=float)
        if j.shape != (3, 3) or not np.all(np.isfinite(j)):
            raise ValueError("inertia_frd_kgm2 must be a finite 3x3 matrix")
        if not np.allclose(j, j.T):
            raise ValueError("inertia_frd_kgm2 must be symmetric")
        principal = np.linalg.eigvalsh(j)
        if principal[0] <= 0.0:
            raise ValueError(
                f"inertia_frd_kgm2 must be positive definite, principal moments {principal}"
            )
        # A real mass distribution has I1 + I2 >= I3 for its principal moments (sorted ascending).
        if principal[0] + principal[1] < principal[2] * (1.0 - 1e-9):
            raise ValueError(
                f"inertia_frd_kgm2 violates the triangle inequality I1 + I2 >= I3 of a real body, "
                f"principal moments {principal}"
            )
        object.__setattr__(self, "inertia_frd_kgm2", j)
        object.__setattr__(self, "_inertia_inv", np.linalg.inv(j))

    @property
    def inertia_inv(self) -> npt.NDArray[np.float64]:
        """J⁻¹ [1/(kg m²)], computed once."""
        return self._inertia_inv


def derivatives(
    x: npt.NDArray[np.float64],
    force_frd: frames.VectorLike,
    moment_frd: frames.VectorLike,
    mass_props: MassProperties,
    g: float = G0_MPS2,
    out: npt.NDArray[np.float64] | None = None,
) -> npt.NDArray[np.float64]:
    """Time derivative of the 13-entry rigid-body state (seed 001, general equations of motion).

    Parameters
    ----------
    x : ndarray (>= 13,)
        State, layout in the module docstring.  Entries past 13 (a vehicle's own states) are
        ignored.
    force_frd : array (3,)
        Non-gravity external force at the CG [N], FRD (x forward, y right, z down).
    moment_frd : array (3,)
        External moment about the CG [N m], FRD (L roll right wing down, M pitch nose up, N yaw
        nose right positive).
    mass_props : MassProperties
    g : float
        Gravity [m/s²], along +z_ned (down).  ``constants.G0_MPS2`` by default; the seeds use 9.81.
    out : ndarray (>= 13,), optional
        Written in place (entries 0..12 only) and returned when given.

    Returns
    -------
    ndarray
        ``out`` (or a new (13,) array) holding ṗ_ned [m/s], q̇ [1/s], v̇_frd [m/s²], ω̇_frd [rad/s²].

    Notes
    -----
    Runs the compiled kernel :func:`flight_sim.kernels.rigid_body_derivatives` when numba is
    available (the pure-Python source is ``rigid_body_derivatives_py``, the reference the tests
    use).
    """
    if out is None:
        out = np.empty(N_STATES)
    return kernels.rigid_body_derivatives(
        _as_f64(x),
        _as_f64(force_frd),
        _as_f64(moment_frd),
        float(mass_props.mass_kg),
        mass_props.inertia_frd_kgm2,
        mass_props.inertia_inv,
        float(g),
        out,
    )


def derivatives_reference(
    x: npt.ArrayLike,
    force_frd: frames.VectorLike,
    moment_frd: frames.VectorLike,
    mass_props: MassProperties,
    g: float = G0_MPS2,
    out: npt.NDArray[np.float64] | None = None,
) -> npt.NDArray[np.float64]:
    """Same as :func:`derivatives`, always through the pure-Python/numpy source (never
    compiled)."""
    if out is None:
        out = np.empty(N_STATES)
    return kernels.rigid_body_derivatives_py(
        np.asarray(x, dtype=float),
        np.asarray(force_frd, dtype=float),
        np.asarray(moment_frd, dtype=float),
        float(mass_props.mass_kg),
        mass_props.inertia_frd_kgm2,
        mass_props.inertia_inv,
        float(g),
        out,
    )


def _as_f64(a: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """``a`` itself when already a float64 ndarray (hot path), else a float64 copy."""
    if type(a) is np.ndarray and a.dtype == np.float64:
        return a
    return np.asarray(a, dtype=np.float64)


def gravity_frd(
    quat_frd_from_ned: frames.VectorLike, g: float = G0_MPS2
) -> npt.NDArray[np.float64]:
    """Gravity acceleration [m/s²] in FRD: R_E^B [0, 0, g] (the third column of R_E^B times g)."""
    qw, qx, qy, qz = (float(c) for c in quat_frd_from_ned)
    dcm = kernels.quat_dcm_frd_from_ned_py(qw, qx, qy, qz)
    return g * np.array([dcm[2], dcm[5], dcm[8]])


def kinetic_energy(x: npt.NDArray[np.float64], mass_props: MassProperties) -> float:
    """Kinetic energy [J]: ½ m |v|² + ½ ωᵀ J ω (translation relative to Earth plus rotation)."""
    v = np.asarray(x[VEL_FRD], dtype=float)
    w = np.asarray(x[OMEGA_FRD], dtype=float)
    return 0.5 * mass_props.mass_kg * float(v @ v) + 0.5 * float(
        w @ mass_props.inertia_frd_kgm2 @ w
    )


def angular_momentum_ned(
    x: npt.NDArray[np.float64], mass_props: MassProperties
) -> npt.NDArray[np.float64]:
    """Angular momentum about the CG [kg m²/s] in NED components: R_B^E J ω (flat Earth =
    inertial)."""
    h_frd = mass_props.inertia_frd_kgm2 @ np.asarray(x[OMEGA_FRD], dtype=float)
    return frames.dcm_ned_from_frd(x[QUAT]) @ h_frd


def euler_state_from_state(x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """13-entry quaternion state -> the seeds' 12-entry Euler state (x, y, z, φ, θ, ψ, u, v, w, p,
    q, r)."""
    xe = np.empty(12)
    xe[0:3] = x[POS_NED]
    xe[3:6] = frames.euler_from_quat(x[QUAT])
    xe[6:12] = x[7:13]
    return xe


def state_from_euler_state(
    xe: Sequence[float] | npt.NDArray[np.float64],
) -> npt.NDArray[np.float64]:
    """The seeds' 12-entry Euler state -> 13-entry quaternion state."""
    x = np.empty(N_STATES)
    x[POS_NED] = xe[0:3]
    x[QUAT] = frames.quat_from_euler(xe[3], xe[4], xe[5])
    x[7:13] = xe[6:12]
    return x


def normalize_quaternion(x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Renormalize the quaternion ``x[3:7]`` of state ``x`` in place (after each integration
    step)."""
    if type(x) is np.ndarray and x.dtype == np.float64:
        return kernels.normalize_quaternion(x)
    return kernels.normalize_quaternion_py(x)


@dataclass(frozen=True)
class RigidBodyState:
    """Named view of a 13-entry state, for the API (not for the hot path)."""

    pos_ned_m: npt.NDArray[np.float64]
    quat_frd_from_ned: npt.NDArray[np.float64]
    vel_frd_mps: npt.NDArray[np.float64]
    omega_frd_radps: npt.NDArray[np.float64]

    def to_array(self) -> npt.NDArray[np.float64]:
        """The flat 13-entry state (layout in the module docstring)."""
        return np.concatenate(
            [self.pos_ned_m, self.quat_frd_from_ned, self.vel_frd_mps, self.omega_frd_radps]
        ).astype(float)

    def __post_init__(self) -> None:
        for name, n in (
            ("pos_ned_m", 3),
            ("quat_frd_from_ned", 4),
            ("vel_frd_mps", 3),
            ("omega_frd_radps", 3),
        ):
            a = np.asarray(getattr(self, name), dtype=float)
            if a.shape != (n,) or not np.all(np.isfinite(a)):
                raise ValueError(f"{name} must be {n} finite numbers, got {getattr(self, name)!r}")
            object.__setattr__(self, name, a)
        norm = float(np.linalg.norm(self.quat_frd_from_ned))
        if abs(norm - 1.0) > 1e-6:
            raise ValueError(
                f"quat_frd_from_ned must be a unit quaternion [w, x, y, z], norm is {norm}"
            )

    @classmethod
    def from_array(cls, x: npt.ArrayLike) -> RigidBodyState:
        """Named view of the first 13 entries of a flat state."""
        x = np.asarray(x, dtype=float)
        if x.shape[0] < N_STATES:
            raise ValueError(f"state must have at least {N_STATES} entries, got {x.shape[0]}")
        return cls(x[POS_NED].copy(), x[QUAT].copy(), x[VEL_FRD].copy(), x[OMEGA_FRD].copy())

    @property
    def euler_rad(self) -> tuple[float, float, float]:
        """(φ, θ, ψ) [rad], 3-2-1."""
        return frames.euler_from_quat(self.quat_frd_from_ned)
