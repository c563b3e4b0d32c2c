"""Named-state access to linear models for the closed-loop analyses
(:mod:`flight_control.closed_loop`).

A ``control.StateSpace`` whose states and inputs carry names (see :func:`as_statespace`), looked up
by name, reduced to one input/output transfer function, or augmented with the altitude
``altitude_m`` [m] or the heading ``psi_rad`` [rad].  Named states and signs as in
:mod:`flight_control.closed_loop`.
"""

from collections.abc import Collection
from typing import Any

import control
import numpy as np

# python-control ships no type information: its StateSpace and TransferFunction objects are Any
# here.


def as_statespace(model: Any) -> Any:
    """A ``control.StateSpace`` from a StateSpace, or from a
    :class:`flight_sim.linear_model.LinearModel` (``A``, ``B``, state names ``x_names``, input
    names ``u_names``)."""
    if isinstance(model, control.StateSpace):
        return model
    a = np.asarray(model.A, dtype=float)
    b = np.asarray(model.B, dtype=float)
    xs, us = model.x_names, model.u_names
    # Analyses here read states, not outputs: the state-space form always has outputs = states.
    return control.ss(
        a,
        b,
        np.eye(a.shape[0]),
        np.zeros((a.shape[0], b.shape[1])),
        states=list(xs),
        inputs=list(us),
        outputs=list(xs),
    )


def drop_states(sys: Any, names: Collection[str]) -> Any:
    """The model without the named states (rows and columns removed; for states nothing else
    depends on, such as the altitude z of seed 000, whose pole at 0 would otherwise stay in every
    closed loop)."""
    sys = as_statespace(sys)
    keep = [i for i, s in enumerate(sys.state_labels) if s not in names]
    xs = [sys.state_labels[i] for i in keep]
    return control.ss(
        sys.A[np.ix_(keep, keep)],
        sys.B[keep, :],
        np.eye(len(keep)),
        0.0,
        states=xs,
        inputs=list(sys.input_labels),
        outputs=xs,
    )


def _idx(labels, name, what):
    try:
        return list(labels).index(name)
    except ValueError:
        raise KeyError(f"{what} {name!r} not in model (has: {', '.join(labels)})") from None


def state_index(sys: Any, name: str) -> int:
    """Index of the named state (KeyError listing the states)."""
    return _idx(sys.state_labels, name, "state")


def input_index(sys: Any, name: str) -> int:
    """Index of the named input (KeyError listing the inputs)."""
    return _idx(sys.input_labels, name, "input")


def clean_tf(tf: Any, rel_tol: float = 1e-9) -> Any:
    """Drop numerically-zero leading numerator coefficients (a 1e-16 s³ term from ss2tf would add a
    spurious zero at ~1e15 rad/s)."""
    num = np.atleast_1d(np.squeeze(tf.num[0][0])).astype(float)
    den = np.atleast_1d(np.squeeze(tf.den[0][0])).astype(float)
    scale = max(np.max(np.abs(num)), 1e-300)
    while num.size > 1 and abs(num[0]) < rel_tol * scale:
        num = num[1:]
    return control.tf(num, den)


def siso_tf(sys: Any, input_name: str, state_name: str) -> Any:
    """Transfer function from a named input to a named state (output = that state)."""
    sys = as_statespace(sys)
    i, j = input_index(sys, input_name), state_index(sys, state_name)
    c = np.zeros((1, sys.nstates))
    c[0, j] = 1.0
    return clean_tf(control.ss2tf(control.ss(sys.A, sys.B[:, [i]], c, 0.0)))


def augment_lon_altitude(lon: Any, u0_mps: float) -> Any:
    """Add ``altitude_m`` h [m]: ḣ = u0 sin θ − w cos θ ≈ u0 θ − w at θ0 = 0 (level trim, stability
    axes)."""
    lon = as_statespace(lon)
    n = lon.nstates
    a = np.zeros((n + 1, n + 1))
    a[:n, :n] = lon.A
    a[n, state_index(lon, "theta_rad")] = u0_mps
    a[n, state_index(lon, "w_mps")] = -1.0
    b = np.vstack([lon.B, np.zeros((1, lon.ninputs))])
    names = list(lon.state_labels) + ["altitude_m"]
    return control.ss(
        a, b, np.eye(n + 1), 0.0, states=names, inputs=list(lon.input_labels), outputs=names
    )


def augment_lat_heading(lat: Any, theta0_rad: float = 0.0) -> Any:
    """Add ``psi_rad`` ψ [rad]: ψ̇ = r sec θ0 (seed 001 "Augmented State Space Dynamics
    Matrix")."""
    lat = as_statespace(lat)
    n = lat.nstates
    a = np.zeros((n + 1, n + 1))
    a[:n, :n] = lat.A
    a[n, state_index(lat, "r_radps")] = 1.0 / np.cos(theta0_rad)
    b = np.vstack([lat.B, np.zeros((1, lat.ninputs))])
    names = list(lat.state_labels) + ["psi_rad"]
    return control.ss(
        a, b, np.eye(n + 1), 0.0, states=names, inputs=list(lat.input_labels), outputs=names
    )
