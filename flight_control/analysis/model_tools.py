"""Model reductions and extra outputs for the analysis commands (seed 000 / seed 001 forms).

* :func:`reduce`: the seeds' "neglect the coupling" reduction to named states, keeping the outputs
  that depend on the kept states only (Γz/δm on the (α, q) block);
* :func:`flow_angle_outputs`: Δα and Δγ outputs on a body-axis longitudinal model (γ on the
  ``etkin-lon`` form).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # not at run time: it loads flight_sim.linearize and its compiled kernels
    from flight_control.analysis.linear_model import LinearModel


def reduce(model: LinearModel, states: Sequence[str]) -> LinearModel:
    """``model`` restricted to ``states`` (names, unit suffix optional:
    :func:`~flight_control.analysis.linear_model.resolve_name`), keeping each output of the model
    that depends on the kept states only, after the states (C = I above it): the seed's
    Γz = −V(Z_α α + Z_δm δm) survives the reduction to the (α, q) block.

    Raises KeyError (unknown state) or ValueError (no state named).
    """
    from flight_control.analysis.linear_model import resolve_name

    names = [resolve_name(s, model.x_names) for s in states if str(s).strip()]
    if not names:
        raise ValueError("no state named")
    sub = model.submodel(names)
    if not model.n_outputs:
        return sub
    idx = [model.state_index(n) for n in names]
    rest = [i for i in range(model.n_states) if i not in idx]
    c, d = np.asarray(model.C), np.asarray(model.D)
    keep = [
        k
        for k, y in enumerate(model.y_names)
        if y not in sub.x_names and not np.any(c[k, rest]) and np.any(c[k, idx])
    ]
    if not keep:
        return sub
    y_units = model.y_units or ("",) * model.n_outputs
    return sub.with_outputs(
        np.vstack([np.eye(sub.n_states), c[np.ix_(keep, idx)]]),
        np.vstack([np.zeros((sub.n_states, sub.n_inputs)), d[keep, :]]),
        tuple(sub.x_names) + tuple(model.y_names[k] for k in keep),
        tuple(sub.x_units) + tuple(y_units[k] for k in keep),
    )


def flow_angle_outputs(model: LinearModel) -> LinearModel:
    """``model`` (body-axis u, w, θ among its states, e.g. ``--form etkin-lon`` or ``full``) with
    the outputs Δα and Δγ added after the states (C = I above them):

        Δα = (u0 Δw − w0 Δu) / (u0² + w0²)   (linearized α = atan(w/u))
        Δγ = Δθ − Δα                          (γ = θ − α, wings level, seed 000 "Kinematics")

    A model without those states is returned unchanged.
    """
    names = model.x_names
    if (
        not all(n in names for n in ("u_mps", "w_mps", "theta_rad"))
        or model.n_outputs
        and any(y in ("alpha_rad", "gamma_rad") for y in model.y_names)
    ):
        return model
    iu, iw, ith = (names.index(n) for n in ("u_mps", "w_mps", "theta_rad"))
    u0, w0 = float(model.x0[iu]), float(model.x0[iw])
    v2 = u0 * u0 + w0 * w0
    if v2 <= 0.0:
        return model
    alpha = np.zeros(model.n_states)
    alpha[iw], alpha[iu] = u0 / v2, -w0 / v2
    gamma = -alpha
    gamma[ith] += 1.0
    n, m = model.n_states, model.n_inputs
    return model.with_outputs(
        np.vstack([np.eye(n), alpha, gamma]),
        np.zeros((n + 2, m)),
        tuple(names) + ("alpha_rad", "gamma_rad"),
        tuple(model.x_units) + ("rad", "rad"),
    )
