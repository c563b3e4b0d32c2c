"""Hover linearization of the quadrotor (seed 001, "Quadrotor linear model").

The seed's 12-state Euler form ``x = (x, y, z, φ, θ, ψ, u, v, w, p, q, r)`` with the control wrench
``u = (Z_c, L_c, M_c, N_c)`` as input is linearized numerically (central differences,
:func:`flight_sim.linearize.jacobians`) at the hover trim ``x0 = 0`` (any position),
``u0 = (−m g, 0, 0, 0)``.

The seed derives (and the tests check) that at hover

* Δẋ_E = Δu, Δẏ_E = Δv, Δż_E = Δw; Δφ̇ = Δp, Δθ̇ = Δq, Δψ̇ = Δr;
* Δu̇ = −g Δθ, Δv̇ = g Δφ, Δẇ = ΔZ_c / m;
* Δṗ = ΔL_c / I_x, Δq̇ = ΔM_c / I_y, Δṙ = ΔN_c / I_z;
* the drag terms drop out: ∂(ν V_a v)/∂v = ν (V_a I + v vᵀ/V_a) → 0 as v → 0, and likewise for
  μ|ω|ω.

Seed transcription errors corrected here (derived again from the equations above): the seed's
second copy of the rate equations prints ``Δq̇ = −ΔM_c/I_y`` (sign dropped in extraction; its own
longitudinal block has ``+ΔM_c/I_y``), the lateral block prints ``q Δφ`` for ``g Δφ`` and
``I_u``/``I_r`` for ``I_y``/``I_x``.

The model decouples into four subsystems, each a :class:`LinearSubsystem`:

* longitudinal (x, u, θ, q) with input M_c,
* lateral (y, v, φ, p) with input L_c,
* vertical (z, w) with input Z_c,
* spin (ψ, r) with input N_c.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from flight_sim import frames, rigid_body
from flight_sim.linear_model import LinearModel
from flight_sim.linearize import jacobians
from flight_sim.quadrotor import QuadrotorPlant
from flight_sim.quadrotor_params import QuadrotorParams

EULER_STATE_NAMES = rigid_body.EULER_STATE_NAMES
EULER_STATE_UNITS = rigid_body.EULER_STATE_UNITS
WRENCH_NAMES = ("Z_c", "L_c", "M_c", "N_c")
WRENCH_UNITS = ("N", "N m", "N m", "N m")

#: (name, state indices into the 12-state Euler vector, input index into the wrench).
SUBSYSTEM_LAYOUT = (
    ("longitudinal", (0, 6, 4, 10), 2),
    ("lateral", (1, 7, 3, 9), 1),
    ("vertical", (2, 8), 0),
    ("spin", (5, 11), 3),
)


@dataclass(frozen=True)
class HoverModels:
    """The four decoupled hover subsystems (each a :class:`LinearModel` with one input)."""

    longitudinal: LinearModel
    lateral: LinearModel
    vertical: LinearModel
    spin: LinearModel


def euler_rhs(
    plant: QuadrotorPlant,
    xe: npt.NDArray[np.float64],
    wrench: npt.NDArray[np.float64],
    t: float = 0.0,
) -> npt.NDArray[np.float64]:
    """Seed 001's 12-state quadrotor EOM with the control wrench as input (drag and wind included).

    Parameters
    ----------
    plant : flight_sim.quadrotor.QuadrotorPlant
    xe : array (12,)  (x, y, z [m], φ, θ, ψ [rad], u, v, w [m/s], p, q, r [rad/s])
    wrench : array (4,)  (Z_c [N], L_c, M_c, N_c [N m])

    Returns
    -------
    ndarray (12,): the time derivative, Euler rates from ``T(φ, θ) ω`` (seed's attitude influence
    matrix).
    """
    x = rigid_body.state_from_euler_state(np.asarray(xe, dtype=float))
    force, moment = plant.forces_moments(t, x, wrench)
    d = rigid_body.derivatives(x, force, moment, plant.params.mass_props, plant.params.g_mps2)
    out = np.empty(12)
    out[0:3] = d[0:3]
    out[3:6] = frames.euler_rates_matrix(xe[3], xe[4]) @ x[10:13]
    out[6:12] = d[7:13]
    return out


def hover_trim(params: QuadrotorParams) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Hover trim (x0, u0): x0 = 0 (12,), u0 = (−m g, 0, 0, 0) (seed 001)."""
    return np.zeros(12), np.array([-params.mass_kg * params.g_mps2, 0.0, 0.0, 0.0])


def linearize_hover(plant: QuadrotorPlant, abs_step: float = 1e-6) -> LinearModel:
    """Numerical Jacobians of :func:`euler_rhs` at hover: the full 12-state :class:`LinearModel`.

    ``abs_step`` is the central-difference step (states are 0 at hover).  The quadratic drag terms
    leave a residue ν h / m (and μ h / I) on the velocity/rate diagonal that vanishes with h, which
    is the seed's result that drag drops out at hover.
    """
    x0, u0 = hover_trim(plant.params)
    a, b = jacobians(lambda x, u: euler_rhs(plant, x, u), x0, u0, abs_step=abs_step)
    return LinearModel(
        a,
        b,
        None,
        None,
        EULER_STATE_NAMES,
        EULER_STATE_UNITS,
        WRENCH_NAMES,
        u_units=WRENCH_UNITS,
        x0=x0,
        u0=u0,
        name="quadrotor hover",
        g_mps2=plant.params.g_mps2,
    )


def seed_hover_matrices(
    mass_kg: float, inertia_diag_kgm2: Sequence[float], g_mps2: float
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The seed's analytic hover A (12×12) and B (12×4) (module docstring), for comparison."""
    ix, iy, iz = inertia_diag_kgm2
    a = np.zeros((12, 12))
    for i in range(3):
        a[i, 6 + i] = 1.0  # position rates = velocities
        a[3 + i, 9 + i] = 1.0  # Euler rates = body rates
    a[6, 4] = -g_mps2  # u̇ = −g θ
    a[7, 3] = g_mps2  # v̇ = g φ
    b = np.zeros((12, 4))
    b[8, 0] = 1.0 / mass_kg
    b[9, 1] = 1.0 / ix
    b[10, 2] = 1.0 / iy
    b[11, 3] = 1.0 / iz
    return a, b


def decouple(model: LinearModel) -> HoverModels:
    """Split a 12-state hover :class:`LinearModel` into :class:`HoverModels` (seed's four
    subsystems).

    Raises ValueError if the model couples the subsystems (entries outside the blocks larger than
    1e-6 of the largest entry), i.e. if the point is not a hover.
    """
    a, b = model.A, model.B
    scale = max(np.max(np.abs(a)), np.max(np.abs(b)))
    mask_a = np.zeros_like(a, dtype=bool)
    mask_b = np.zeros_like(b, dtype=bool)
    parts = {}
    for name, idx, j in SUBSYSTEM_LAYOUT:
        ix = np.array(idx)
        mask_a[np.ix_(ix, ix)] = True
        mask_b[ix, j] = True
        parts[name] = model.submodel([model.x_names[i] for i in idx], [j], name=name)
    coupling = max(
        np.max(np.abs(np.where(mask_a, 0.0, a))), np.max(np.abs(np.where(mask_b, 0.0, b)))
    )
    if coupling > 1e-6 * scale:
        raise ValueError(
            f"model is not decoupled (largest off-block entry {coupling:.3g}); linearize at hover"
        )
    return HoverModels(**parts)


def hover_models(plant: QuadrotorPlant) -> HoverModels:
    """:class:`HoverModels` of a plant, from the numerical hover Jacobian."""
    return decouple(linearize_hover(plant))
