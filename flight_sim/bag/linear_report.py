"""The linear-model JSON document of the ``~/linearize`` service (pure; no ROS import).

:func:`linear_model_document` turns ``ẋ = A x + B u, y = C x + D u`` (with names and units) and the
trim point into a JSON-ready mapping::

    {"format": "flight_stack.linear_model/1",
     "vehicle": ..., "trim_spec": ..., "trim": {"state": {name: value}, "input": {...}, ...},
     "state_names": [...], "state_units": [...], "input_names": [...], "input_units": [...],
     "output_names": [...], "output_units": [...],
     "A": [[...]], "B": [[...]], "C": [[...]], "D": [[...]],
     "eigenvalues": [{"re": ..., "im": ...}, ...],
     "modes": [{"name": "short period", "eigenvalue": {"re", "im"}, "damping": ζ,
                "natural_frequency_radps": ω_n, "period_s": T, "time_constant_s": τ,
                "time_to_half_s" | "time_to_double_s": ..., "dominant_states": [...]}, ...]}

Mode quantities (seed 001, "modes" of the 747 models): for an eigenvalue λ = σ ± jω_d,
ω_n = |λ|, ζ = −σ/ω_n, period T = 2π/ω_d, time constant τ = −1/σ, time to half (σ < 0) or to
double (σ > 0) amplitude ln 2/|σ|.

Mode names (a heuristic, documented here because eigenvectors carry no names): each eigenvector is
split into its *longitudinal* part (states u, w, q, θ, α, V, γ, x, z, h) and *lateral* part
(v, β, p, r, φ, ψ, y) by the squared magnitude of its components.  For a symmetric-flight fixed-wing
model the two parts decouple exactly, so the split does not depend on units.  Longitudinal
oscillatory pairs: the fastest is the *short period*, the slowest the *phugoid*; lateral
oscillatory pair: *dutch roll*; lateral real modes: the fastest *roll subsidence*, the slowest
non-zero *spiral*; |λ| below ``zero_tol`` is *neutral* (a kinematic integrator such as heading or
position).  Anything else is named by kind and dominant state ("oscillatory (u, x_n)").
"""
import json
import math
from dataclasses import dataclass

import numpy as np

FORMAT = "flight_stack.linear_model/1"
LONGITUDINAL = frozenset({"u", "w", "q", "theta", "alpha", "V", "v_tas", "gamma", "x_n", "z_d", "h", "z",
                          "airspeed", "V_mps", "alpha_rad", "theta_rad", "gamma_rad", "q_radps",
                          "u_mps", "w_mps", "h_m", "z_m", "x_m", "altitude"})
LATERAL = frozenset({"v", "beta", "p", "r", "phi", "psi", "y_e", "beta_rad", "p_radps", "r_radps",
                     "phi_rad", "psi_rad", "v_mps", "y_m"})


class LinearizeRequestError(ValueError):
    """A ``~/linearize`` request cannot be answered; the message is the reason sent back."""


@dataclass(frozen=True)
class _NoState:
    """Marker: linearization about the current state was asked before any state arrived."""


NO_STATE = _NoState()


def _matrix(m, rows, cols, name):
    a = np.atleast_2d(np.asarray(m, dtype=float))
    if a.size == 0:
        a = np.zeros((rows, cols))
    if a.shape != (rows, cols):
        raise ValueError(f"{name} has shape {a.shape}, expected ({rows}, {cols})")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} has non-finite entries")
    return a


def mode_properties(lam):
    """Damping, natural frequency [rad/s], period [s], time constant [s] of eigenvalue ``lam``."""
    sigma, wd = float(np.real(lam)), float(abs(np.imag(lam)))
    wn = math.hypot(sigma, wd)
    out = {"eigenvalue": {"re": sigma, "im": wd if np.imag(lam) >= 0 else -wd},
           "natural_frequency_radps": wn,
           "damping": (-sigma / wn) if wn > 0 else None,
           "period_s": (2 * math.pi / wd) if wd > 0 else None,
           "time_constant_s": (-1.0 / sigma) if sigma != 0 else None}
    if sigma < 0:
        out["time_to_half_s"] = math.log(2) / -sigma
    elif sigma > 0:
        out["time_to_double_s"] = math.log(2) / sigma
    return out


def _base(name):
    return name.split("_")[0] if name not in LONGITUDINAL | LATERAL else name


def name_modes(a, state_names, zero_tol=1e-6):
    """Eigen-analysis of ``a`` with named modes (see module docstring); one entry per conjugate pair."""
    a = np.asarray(a, dtype=float)
    lam, vec = np.linalg.eig(a)
    long_mask = np.array([n in LONGITUDINAL or _base(n) in LONGITUDINAL for n in state_names])
    lat_mask = np.array([n in LATERAL or _base(n) in LATERAL for n in state_names])
    entries = []
    for i, li in enumerate(lam):
        if li.imag < -1e-12 * max(1.0, abs(li)):
            continue                                   # the conjugate is reported
        v = np.abs(vec[:, i]) ** 2
        total = v.sum() or 1.0
        e_long, e_lat = v[long_mask].sum() / total, v[lat_mask].sum() / total
        order = np.argsort(-v)
        dominant = [state_names[k] for k in order[:3] if v[k] > 0.05 * v[order[0]]]
        kind = "oscillatory" if abs(li.imag) > 1e-12 * max(1.0, abs(li)) else "real"
        group = "longitudinal" if e_long > 0.9 else "lateral" if e_lat > 0.9 else "coupled"
        entries.append({"lam": li, "kind": kind, "group": group, "dominant": dominant})
    for e in entries:
        e["name"] = None
        if abs(e["lam"]) < zero_tol:
            e["name"] = f"neutral ({', '.join(e['dominant'])})"

    def pick(group, kind):
        return sorted((e for e in entries if e["name"] is None and e["group"] == group and e["kind"] == kind),
                      key=lambda e: abs(e["lam"]))

    lo = pick("longitudinal", "oscillatory")
    if len(lo) >= 2:
        lo[-1]["name"], lo[0]["name"] = "short period", "phugoid"
    la = pick("lateral", "oscillatory")
    if la:
        la[-1]["name"] = "dutch roll"
    lr = pick("lateral", "real")
    if len(lr) >= 2:
        lr[-1]["name"], lr[0]["name"] = "roll subsidence", "spiral"
    out = []
    for e in entries:
        name = e["name"] or f"{e['kind']} ({', '.join(e['dominant'])})"
        out.append({"name": name, **mode_properties(e["lam"]), "dominant_states": e["dominant"],
                    "group": e["group"]})
    out.sort(key=lambda m: -m["natural_frequency_radps"])
    return lam, out


def linear_model_document(a, b, state_names, input_names, *, c=None, d=None, output_names=None,
                          state_units=None, input_units=None, output_units=None,
                          trim_state=None, trim_input=None, trim_info=None,
                          vehicle="", trim_spec="", zero_tol=1e-6):
    """Build the JSON-ready document of a linear model (see module docstring).

    Parameters
    ----------
    a : array (n, n), b : array (n, m)
        ẋ = A x + B u about the trim point, SI units (rad, m, s).
    state_names, input_names : sequence of str
    c : array (p, n), d : array (p, m), optional
        Output equation; default y = x (C = I, D = 0, outputs named as the states).
    state_units, input_units, output_units : sequence of str, optional
    trim_state : array (n,), trim_input : array (m,), optional
        The operating point.
    trim_info : dict, optional
        JSON-serializable extra trim facts (residual norm, iterations, flight condition).
    vehicle, trim_spec : str
        What was linearized (names as given in the request).

    Returns
    -------
    dict
    """
    state_names, input_names = list(state_names), list(input_names)
    n, m = len(state_names), len(input_names)
    a = _matrix(a, n, n, "A")
    b = _matrix(b, n, m, "B")
    if c is None:
        c = np.eye(n)
        output_names = list(state_names) if output_names is None else list(output_names)
        output_units = list(state_units) if output_units is None and state_units is not None else output_units
    output_names = list(output_names) if output_names is not None else [f"y{i}" for i in range(np.shape(c)[0])]
    p = len(output_names)
    c = _matrix(c, p, n, "C")
    d = _matrix(np.zeros((p, m)) if d is None else d, p, m, "D")
    lam, modes = name_modes(a, state_names, zero_tol)
    order = np.lexsort((np.imag(lam), np.real(lam)))
    doc = {
        "format": FORMAT,
        "vehicle": str(vehicle),
        "trim_spec": str(trim_spec),
        "trim": {
            "state": dict(zip(state_names, map(float, trim_state))) if trim_state is not None else None,
            "input": dict(zip(input_names, map(float, trim_input))) if trim_input is not None else None,
            **(trim_info or {}),
        },
        "state_names": state_names, "state_units": list(state_units or [""] * n),
        "input_names": input_names, "input_units": list(input_units or [""] * m),
        "output_names": output_names, "output_units": list(output_units or [""] * p),
        "A": a.tolist(), "B": b.tolist(), "C": c.tolist(), "D": d.tolist(),
        "eigenvalues": [{"re": float(l.real), "im": float(l.imag)} for l in lam[order]],
        "modes": modes,
    }
    return doc


def to_json(doc):
    """Compact, deterministic JSON text of a document (NaN refused)."""
    return json.dumps(doc, sort_keys=False, separators=(",", ":"), allow_nan=False)


def matrices(doc):
    """``(A, B, C, D)`` as arrays from a document (e.g. parsed from the service answer)."""
    return tuple(np.asarray(doc[k], dtype=float).reshape(len(doc[r]), len(doc[c]))
                 for k, r, c in (("A", "state_names", "state_names"), ("B", "state_names", "input_names"),
                                 ("C", "output_names", "state_names"), ("D", "output_names", "input_names")))


def linearize_request(vehicle, trim, current_state=None):
    """Answer a ``~/linearize`` request: trim ``vehicle`` per ``trim`` and linearize (see analysis node)."""
    if not vehicle:
        raise LinearizeRequestError("no vehicle: set the 'vehicle' parameter of the analysis node")
    raise LinearizeRequestError("linearization backend not available yet")
