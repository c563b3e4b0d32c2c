"""Rigid-body 6-DOF equations of motion over a flat Earth (seed 001, "General equations of motion").

State layout (flat ``np.ndarray``, 13 entries; attitude as a unit quaternion, see ``frames``):

=====  ===================  =========  =========================================================
index  name                 unit       meaning
=====  ===================  =========  =========================================================
0..2   pos_ned              m          position of the CG in NED (north, east, down)
3..6   quat_frd_from_ned    -          attitude [w, x, y, z] of FRD relative to NED
7..9   vel_frd              m/s        velocity of the CG relative to Earth, FRD components (u, v, w)
10..12 omega_frd            rad/s      body rates relative to Earth (inertial, flat Earth) (p, q, r)
=====  ===================  =========  =========================================================

The seeds' 12-state form (x, y, z, φ, θ, ψ, u, v, w, p, q, r) is available through
:func:`euler_state_from_state` / :func:`state_from_euler_state`; trim and linearization use it.

Equations (seed 001), F and M the non-gravity force [N] and moment about the CG [N m] in FRD:

* ṗ_ned = R_B^E v_frd
* q̇ = ½ q ⊗ [0, ω] + k (1 − |q|²) q      (the last term keeps |q| = 1 against round-off)
* v̇_frd = F/m + R_E^B [0, 0, g] − ω × v
* ω̇ = J⁻¹ (M − ω × J ω)

With J having only the I_xz product (symmetric aircraft), ``J⁻¹ (M − ω × Jω)`` is exactly the seed's
Γ1..Γ8 form (ṗ = Γ1 pq − Γ2 qr + Γ3 L + Γ4 N, q̇ = Γ5 pr − Γ6 (p² − r²) + M/J_y,
ṙ = Γ7 pq − Γ1 qr + Γ4 L + Γ8 N); :func:`gamma_coefficients` gives them and a test checks the
equivalence.  The general matrix form also accepts I_xy and I_yz.

Inertia sign convention: products of inertia are I_xz = ∫ x z dm (Etkin's and Beard & McLain's); the
tensor is J = [[I_x, −I_xy, −I_xz], [−I_xy, I_y, −I_yz], [−I_xz, −I_yz, I_z]].
"""
from dataclasses import dataclass

import numpy as np

from flight_sim import frames
from flight_sim.constants import G0

STATE_NAMES = ("x_n", "y_e", "z_d", "q0", "q1", "q2", "q3", "u", "v", "w", "p", "q", "r")
STATE_UNITS = ("m", "m", "m", "-", "-", "-", "-", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s")
N_STATES = 13
POS_NED = slice(0, 3)
QUAT = slice(3, 7)
VEL_FRD = slice(7, 10)
OMEGA_FRD = slice(10, 13)

#: The seeds' 12-state Euler-angle layout, used by trim and linearization.
EULER_STATE_NAMES = ("x_n", "y_e", "z_d", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
EULER_STATE_UNITS = ("m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s")
EULER = slice(3, 6)

#: Gain of the quaternion-norm restoring term [1/s]; small against any body rate of interest.
QUAT_NORM_GAIN = 1.0


def inertia_tensor(ixx, iyy, izz, ixz=0.0, ixy=0.0, iyz=0.0):
    """Inertia tensor J [kg m²] in FRD from moments and products (products = ∫ x z dm etc.)."""
    return np.array([[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]], dtype=float)


def gamma_coefficients(ixx, iyy, izz, ixz):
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
    inertia_frd_kgm2: np.ndarray

    def __post_init__(self):
        if not (np.isfinite(self.mass_kg) and self.mass_kg > 0.0):
            raise ValueError(f"mass_kg must be a finite positive number, got {self.mass_kg!r}")
        j = np.asarray(self.inertia_frd_kgm2, dtype=float)
        if j.shape != (3, 3) or not np.all(np.isfinite(j)):
            raise ValueError("inertia_frd_kgm2 must be a finite 3x3 matrix")
        if not np.allclose(j, j.T):
            raise ValueError("inertia_frd_kgm2 must be symmetric")
        if np.min(np.linalg.eigvalsh(j)) <= 0.0:
            raise ValueError("inertia_frd_kgm2 must be positive definite")
        object.__setattr__(self, "inertia_frd_kgm2", j)
        object.__setattr__(self, "_inertia_inv", np.linalg.inv(j))

    @property
    def inertia_inv(self):
        """J⁻¹ [1/(kg m²)], computed once."""
        return self._inertia_inv


def derivatives(x, force_frd, moment_frd, mass_props, g=G0, out=None):
    """Time derivative of the 13-entry rigid-body state.

    Parameters
    ----------
    x : ndarray (13,)
        State, layout in the module docstring.
    force_frd : array (3,)
        Non-gravity external force at the CG [N], FRD.
    moment_frd : array (3,)
        External moment about the CG [N m], FRD.
    mass_props : MassProperties
    g : float
        Gravity [m/s²], along +z_ned.
    out : ndarray (13,), optional
        Written in place and returned when given.
    """
    if out is None:
        out = np.empty(N_STATES)
    q0, q1, q2, q3 = x[3], x[4], x[5], x[6]
    u, v, w = x[7], x[8], x[9]
    p, q, r = x[10], x[11], x[12]
    # R_E^B (NED -> FRD) from the quaternion; R_B^E is its transpose.
    r11 = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3
    r12 = 2.0 * (q1 * q2 + q0 * q3)
    r13 = 2.0 * (q1 * q3 - q0 * q2)
    r21 = 2.0 * (q1 * q2 - q0 * q3)
    r22 = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3
    r23 = 2.0 * (q2 * q3 + q0 * q1)
    r31 = 2.0 * (q1 * q3 + q0 * q2)
    r32 = 2.0 * (q2 * q3 - q0 * q1)
    r33 = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3
    # Position: ṗ_ned = R_B^E v_frd.
    out[0] = r11 * u + r21 * v + r31 * w
    out[1] = r12 * u + r22 * v + r32 * w
    out[2] = r13 * u + r23 * v + r33 * w
    # Quaternion kinematics with norm restoring term.
    k = QUAT_NORM_GAIN * (1.0 - (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3))
    out[3] = 0.5 * (-p * q1 - q * q2 - r * q3) + k * q0
    out[4] = 0.5 * (p * q0 + r * q2 - q * q3) + k * q1
    out[5] = 0.5 * (q * q0 - r * q1 + p * q3) + k * q2
    out[6] = 0.5 * (r * q0 + q * q1 - p * q2) + k * q3
    # Translation: v̇ = F/m + g_frd − ω × v.
    inv_m = 1.0 / mass_props.mass_kg
    out[7] = force_frd[0] * inv_m + g * r13 - (q * w - r * v)
    out[8] = force_frd[1] * inv_m + g * r23 - (r * u - p * w)
    out[9] = force_frd[2] * inv_m + g * r33 - (p * v - q * u)
    # Rotation: ω̇ = J⁻¹ (M − ω × J ω).
    j = mass_props.inertia_frd_kgm2
    hx = j[0, 0] * p + j[0, 1] * q + j[0, 2] * r
    hy = j[1, 0] * p + j[1, 1] * q + j[1, 2] * r
    hz = j[2, 0] * p + j[2, 1] * q + j[2, 2] * r
    mx = moment_frd[0] - (q * hz - r * hy)
    my = moment_frd[1] - (r * hx - p * hz)
    mz = moment_frd[2] - (p * hy - q * hx)
    ji = mass_props.inertia_inv
    out[10] = ji[0, 0] * mx + ji[0, 1] * my + ji[0, 2] * mz
    out[11] = ji[1, 0] * mx + ji[1, 1] * my + ji[1, 2] * mz
    out[12] = ji[2, 0] * mx + ji[2, 1] * my + ji[2, 2] * mz
    return out


def euler_state_from_state(x):
    """13-entry quaternion state -> the seeds' 12-entry Euler state (x, y, z, φ, θ, ψ, u, v, w, p, q, r)."""
    xe = np.empty(12)
    xe[0:3] = x[POS_NED]
    xe[3:6] = frames.euler_from_quat(x[QUAT])
    xe[6:12] = x[7:13]
    return xe


def state_from_euler_state(xe):
    """The seeds' 12-entry Euler state -> 13-entry quaternion state."""
    x = np.empty(N_STATES)
    x[POS_NED] = xe[0:3]
    x[QUAT] = frames.quat_from_euler(xe[3], xe[4], xe[5])
    x[7:13] = xe[6:12]
    return x


def normalize_quaternion(x):
    """Renormalize the quaternion of state ``x`` in place (call after each integration step)."""
    x[QUAT] /= np.sqrt(x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6])
    return x


@dataclass(frozen=True)
class RigidBodyState:
    """Named view of a 13-entry state, for the API (not for the hot path)."""

    pos_ned_m: np.ndarray
    quat_frd_from_ned: np.ndarray
    vel_frd_mps: np.ndarray
    omega_frd_radps: np.ndarray

    def to_array(self):
        return np.concatenate([self.pos_ned_m, self.quat_frd_from_ned, self.vel_frd_mps, self.omega_frd_radps]).astype(float)

    @classmethod
    def from_array(cls, x):
        x = np.asarray(x, dtype=float)
        if x.shape[0] < N_STATES:
            raise ValueError(f"state must have at least {N_STATES} entries, got {x.shape[0]}")
        return cls(x[POS_NED].copy(), x[QUAT].copy(), x[VEL_FRD].copy(), x[OMEGA_FRD].copy())

    @property
    def euler_rad(self):
        """(φ, θ, ψ) [rad], 3-2-1."""
        return frames.euler_from_quat(self.quat_frd_from_ned)
