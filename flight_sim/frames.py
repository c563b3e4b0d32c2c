"""Frames, rotations and attitude.

Conventions (seed 001, "Frames" and "3-2-1 rotation"):

* Earth frame NED (x north, y east, z down), flat Earth; body frame FRD (x forward, y right, z down).
* Euler angles 3-2-1: yaw ψ about z, then pitch θ about the new y, then roll φ about the new x.
  ``R_E^B = R1(φ) R2(θ) R3(ψ)`` maps a vector's NED components to its FRD components
  (``dcm_frd_from_ned``); ``R_B^E = (R_E^B)^T``.
* Quaternion component order is **scalar first**: ``q = [q0, q1, q2, q3] = [w, x, y, z]``, the attitude of
  FRD relative to NED (the rotation that carries the NED axes onto the FRD axes).  This is the one place
  the order is stated.
* Attitude is integrated as a unit quaternion, never as Euler angles: Euler kinematics (the matrix T) are
  singular at θ = ±90°, and users fly loops and vertical climbs.  Euler angles are outputs only.
* ROS (REP-103): world ENU (x east, y north, z up), body FLU (x forward, y left, z up).
  ``enu = P ned`` with P = [[0,1,0],[1,0,0],[0,0,-1]]; ``flu = S frd`` with S = diag(1,-1,-1).
"""
import math

import numpy as np

# ----------------------------------------------------------------------------------------------
# Elementary rotations (seed 001: R1, R2, R3 are frame rotations, passive).


def rot1(phi):
    """Frame rotation about x by ``phi`` [rad]: components in the old frame -> new frame."""
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def rot2(theta):
    """Frame rotation about y by ``theta`` [rad]."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def rot3(psi):
    """Frame rotation about z by ``psi`` [rad]."""
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def dcm_frd_from_ned_euler(phi, theta, psi):
    """R_E^B = R1(φ) R2(θ) R3(ψ) (seed 001): NED components -> FRD components.  Angles [rad]."""
    return rot1(phi) @ rot2(theta) @ rot3(psi)


# ----------------------------------------------------------------------------------------------
# Quaternions (scalar first, FRD relative to NED).


def quat_from_euler(phi, theta, psi):
    """Unit quaternion [w, x, y, z] of the 3-2-1 Euler angles (φ, θ, ψ) [rad]."""
    cr, sr = math.cos(0.5 * phi), math.sin(0.5 * phi)
    cp, sp = math.cos(0.5 * theta), math.sin(0.5 * theta)
    cy, sy = math.cos(0.5 * psi), math.sin(0.5 * psi)
    return np.array([
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ])


def euler_from_quat(q):
    """3-2-1 Euler angles (φ, θ, ψ) [rad] of a quaternion [w, x, y, z].

    θ in [-π/2, π/2]; at the singularity (|θ| = 90°) φ and ψ are not separable and ψ absorbs the sum.
    """
    w, x, y, z = q
    n = w * w + x * x + y * y + z * z
    sin_theta = 2.0 * (w * y - x * z) / n
    sin_theta = min(1.0, max(-1.0, sin_theta))
    theta = math.asin(sin_theta)
    phi = math.atan2(2.0 * (w * x + y * z), w * w - x * x - y * y + z * z)
    psi = math.atan2(2.0 * (w * z + x * y), w * w + x * x - y * y - z * z)
    return phi, theta, psi


def dcm_frd_from_ned(q):
    """R_E^B of a unit quaternion [w, x, y, z]: NED components -> FRD components (3x3)."""
    w, x, y, z = q
    return np.array([
        [w * w + x * x - y * y - z * z, 2.0 * (x * y + w * z), 2.0 * (x * z - w * y)],
        [2.0 * (x * y - w * z), w * w - x * x + y * y - z * z, 2.0 * (y * z + w * x)],
        [2.0 * (x * z + w * y), 2.0 * (y * z - w * x), w * w - x * x - y * y + z * z],
    ])


def dcm_ned_from_frd(q):
    """R_B^E = (R_E^B)^T: FRD components -> NED components (3x3)."""
    return dcm_frd_from_ned(q).T


def quat_multiply(a, b):
    """Hamilton product a ⊗ b of two quaternions [w, x, y, z]."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ])


def euler_rates_matrix(phi, theta):
    """Attitude influence matrix T (seed 001): [φ̇, θ̇, ψ̇] = T(φ, θ) [p, q, r].  Singular at θ = ±90°."""
    sp, cp = math.sin(phi), math.cos(phi)
    tt, ct = math.tan(theta), math.cos(theta)
    return np.array([[1.0, sp * tt, cp * tt], [0.0, cp, -sp], [0.0, sp / ct, cp / ct]])
