"""Numerical linearization: central-difference Jacobians of any ``f(x, u) -> ẋ``.

Vehicle-specific extraction (fixed-wing longitudinal / lateral forms, quadrotor hover subsystems)
builds on :func:`jacobians`.  Fixed wing (issue 3, section 3): :func:`linearize` (12-state Euler
Jacobians of the full model at a :class:`flight_sim.trim.TrimPoint`, C/D for named outputs),
:func:`etkin_longitudinal`, :func:`etkin_lateral`, :func:`seed000_longitudinal`,
:func:`seed000_reduced`, :func:`seed000_short_period` and :meth:`LinearModel.subsystem` for the reduced models.
:class:`LinearModel` is the project's one named linear model (the analysis tools re-export it from
``flight_control.analysis.linear_model``; ``as_linear_model`` there gives a model without outputs C = I).
"""
import math
from dataclasses import dataclass, replace

import numpy as np

from flight_sim import frames, rigid_body
from flight_sim.constants import G0_MPS2


def _steps(v, rel_step, abs_step):
    return np.maximum(abs_step, rel_step * np.abs(v))


def jacobians(f, x0, u0, rel_step=1e-6, abs_step=1e-6):
    """Central-difference Jacobians ``A = ∂f/∂x``, ``B = ∂f/∂u`` at (x0, u0).

    Parameters
    ----------
    f : callable ``f(x, u) -> ndarray (n,)``
    x0 : array (n,), u0 : array (m,)
    rel_step, abs_step : float or array
        Per-variable step ``h_i = max(abs_step_i, rel_step_i |v_i|)``.

    Returns
    -------
    A : ndarray (n, n), B : ndarray (n, m)
    """
    x0 = np.asarray(x0, dtype=float)
    u0 = np.asarray(u0, dtype=float)
    hx = _steps(x0, rel_step, abs_step) * np.ones(x0.size)
    hu = _steps(u0, rel_step, abs_step) * np.ones(u0.size)
    return _jac(lambda x, u: np.asarray(f(x, u)), x0, u0, hx, hu, x0.size)


def jacobians_checked(f, x0, u0, rel_step=1e-6, abs_step=1e-6, factor=4.0):
    """:func:`jacobians` at two step sizes (h and h·factor); returns ``(A, B, max_abs_difference)``.

    The difference estimates the truncation/round-off error of the result.
    """
    a1, b1 = jacobians(f, x0, u0, rel_step, abs_step)
    a2, b2 = jacobians(f, x0, u0, rel_step * factor, abs_step * factor)
    diff = max(np.max(np.abs(a1 - a2), initial=0.0), np.max(np.abs(b1 - b2), initial=0.0))
    return a1, b1, diff


# ----------------------------------------------------------------------------------------------
# Fixed-wing forms (issue 3, section 3).
#
# The full model is differentiated in the seeds' 12-entry Euler state (x, y, z, φ, θ, ψ, u, v, w, p, q, r)
# with inputs (δe, δa, δr, δt); the Etkin and seed-000 forms are extracted from it.


#: Per-variable scale of the Euler state and of the inputs; the step is ``scale * step`` (step ~ 1e-5).
_EULER_SCALE = np.array([100.0, 100.0, 100.0, 1.0, 1.0, 1.0, 10.0, 10.0, 10.0, 1.0, 1.0, 1.0])
_INPUT_SCALE = np.array([1.0, 1.0, 1.0, 1.0])
DEFAULT_STEP = 1e-5
#: Largest accepted relative disagreement between the Jacobians at h and 4h.
JACOBIAN_TOL = 1e-5

#: Outputs available for C/D: name -> unit.
OUTPUT_UNITS = {
    "airspeed_mps": "m/s", "alpha_rad": "rad", "beta_rad": "rad", "gamma_rad": "rad", "gamma_z_mps2": "m/s^2",
    "n_z": "-", "altitude_m": "m", "phi_rad": "rad", "theta_rad": "rad", "psi_rad": "rad", "p_radps": "rad/s",
    "q_radps": "rad/s", "r_radps": "rad/s",
}


# ----------------------------------------------------------------------------------------------
# The named linear model (the one definition; ``flight_control.analysis.linear_model`` re-exports it).

#: Recognized state names (lower case, after stripping prefixes/suffixes) → physical kind.
STATE_KINDS = {
    "v": "speed_or_sideslip", "u": "speed", "vt": "speed", "airspeed": "speed", "v_hat": "sideslip",
    "u_hat": "speed", "v_rel": "speed", "v_norm": "speed",
    "alpha": "alpha", "w": "alpha", "w_hat": "alpha", "aoa": "alpha",
    "q": "q", "theta": "theta", "gamma": "gamma",
    "z": "altitude", "h": "altitude", "altitude": "altitude", "z_d": "altitude", "z_ned": "altitude",
    "beta": "sideslip", "p": "p", "r": "r", "phi": "phi", "psi": "psi",
    "x": "position", "y": "position", "x_n": "position", "y_e": "position", "y_e_m": "position",
}
_PREFIXES = ("delta_", "d_")
_SUFFIXES = ("_radps", "_rad", "_mps2", "_mps", "_m", "_deg", "_rel")


def _base_name(name):
    """``name`` in lower case without its unit suffix (``"alpha_rad"`` -> ``"alpha"``, ``"V_mps"`` -> ``"v"``)."""
    n = name.strip().lower()
    for suf in _SUFFIXES:
        if n.endswith(suf) and len(n) > len(suf):
            return n[: -len(suf)]
    return n


def state_kind(name, all_names=()):
    """Physical kind of a state name (``speed``, ``alpha``, ``q``, ``theta``, ``gamma``, ``altitude``,
    ``sideslip``, ``p``, ``r``, ``phi``, ``psi``, ``position``) or ``None`` when not recognized.

    ``V`` is the seed-000 speed in a longitudinal model and the side velocity ``v`` in a lateral
    one: the other names of the model (``all_names``) decide (with ``u`` present, or in a model with
    ``p``/``r`` and no ``alpha``/``w``/``gamma``, it is the side velocity).
    """
    n = _base_name(name)
    for pre in _PREFIXES:
        if n.startswith(pre):
            n = n[len(pre):]
    for suf in _SUFFIXES:
        if n.endswith(suf) and n[: -len(suf)] in STATE_KINDS:
            n = n[: -len(suf)]
    if n[:1] in ("Δ", "δ"):
        n = n[1:]
    elif n not in STATE_KINDS and n[:1] == "d" and n[1:] in STATE_KINDS:  # "dtheta", "du"
        n = n[1:]
    kind = STATE_KINDS.get(n)
    if kind == "speed_or_sideslip":
        others = {_base_name(o) for o in all_names}
        if "u" in others:  # body velocities (u, v, w): v is the side velocity
            kind = "sideslip"
        else:
            kind = "sideslip" if ({"p", "r"} & others) and not ({"alpha", "w", "gamma"} & others) else "speed"
    return kind


def _matrix(value, rows, cols, what):
    a = np.array(value, dtype=float)
    if a.ndim == 1 and rows == 1:
        a = a.reshape(1, -1)
    if a.ndim == 1 and cols == 1:
        a = a.reshape(-1, 1)
    if a.size == 0 and rows * cols == 0:
        a = a.reshape(rows, cols)
    if a.shape != (rows, cols):
        raise ValueError(f"LinearModel: {what} must be {rows}x{cols}, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"LinearModel: {what} has non-finite entries")
    a.setflags(write=False)
    return a


def _vector(value, size, what):
    v = np.zeros(size) if value is None else np.array(value, dtype=float).reshape(size)
    if v.shape != (size,):
        raise ValueError(f"LinearModel: {what} must have {size} entries, got shape {v.shape}")
    v.setflags(write=False)
    return v


@dataclass(frozen=True)
class LinearModel:
    """``ẋ = A x + B u``, ``y = C x + D u`` about an operating point, with named, unit-carrying axes.

    The one linear-model class of the project: the linearizers (:func:`linearize`,
    :func:`seed000_longitudinal`, :func:`flight_sim.quadrotor_linear.linearize_hover`) return it and the
    analysis tools (``flight_control.analysis``, which re-exports it) consume it.  States are
    perturbations about ``x0`` in SI units and radians (JSBSim's linearization style: parallel
    ``x_names``/``x_units``).  Build it with keywords past ``u_names``.

    Attributes
    ----------
    A (n, n), B (n, m), C (p, n), D (p, m) : ndarray (read-only)
        ``C=None`` means C = I (outputs = states, ``y_names`` default the state names) and ``D=None``
        means zeros.  An explicit C needs ``y_names`` (``()`` with a (0, n) C: no outputs).
    x_names, x_units : tuples (n,) of state names and units
    u_names : tuple (m,) of input names
    y_names : tuple (p,) of output names (None: the state names, with C = I)
    u_units, y_units : optional tuples of units (defaults: "" / the state units with C = I)
    name, provenance : what the model is and where its numbers come from
    airspeed_mps : trim airspeed u0 / V_eq [m/s] (for nondimensional phasors and Lanchester), or None
    g_mps2 : gravity used by the model [m/s²] (for the Lanchester phugoid)
    x0, u0, y0 : ndarray (n,), (m,), (p,)
        Operating point (zeros when not given).
    description : str
        The linearizer's account (vehicle, trim, density used).
    step_error : float
        Largest relative disagreement of the Jacobians at two step sizes (0 if not applicable).

    ``a``, ``b``, ``c``, ``d`` are lower-case aliases of ``A`` .. ``D``.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray | None
    D: np.ndarray | None
    x_names: tuple
    x_units: tuple
    u_names: tuple
    y_names: tuple | None = None
    u_units: tuple | None = None
    y_units: tuple | None = None
    name: str = ""
    provenance: str = ""
    airspeed_mps: float | None = None
    g_mps2: float = G0_MPS2
    x0: np.ndarray | None = None
    u0: np.ndarray | None = None
    y0: np.ndarray | None = None
    description: str = ""
    step_error: float = 0.0

    def __post_init__(self):
        a = np.asarray(self.A, dtype=float)
        if a.ndim != 2 or a.shape[0] != a.shape[1]:
            raise ValueError(f"LinearModel: A must be square, got shape {a.shape}")
        n = a.shape[0]
        b = np.asarray(self.B, dtype=float)
        m = b.shape[1] if b.ndim == 2 else 1
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731 (frozen dataclass set-up)
        set_("A", _matrix(a, n, n, "A"))
        set_("B", _matrix(b, n, m, "B"))
        x_names = tuple(str(s) for s in self.x_names)
        x_units = tuple(str(s) for s in self.x_units)
        u_names = tuple(str(s) for s in self.u_names)
        if len(x_names) != n or len(x_units) != n:
            raise ValueError(f"LinearModel: need {n} state names and units, got {len(x_names)} and {len(x_units)}")
        if len(set(x_names)) != n:
            raise ValueError(f"LinearModel: state names must be unique, got {x_names}")
        if len(u_names) != m:
            raise ValueError(f"LinearModel: need {m} input names, got {len(u_names)}")
        if self.C is None:
            c = np.eye(n)
            y_names = x_names if self.y_names is None else tuple(self.y_names)
            y_units = x_units if self.y_units is None else tuple(self.y_units)
        else:
            c = np.asarray(self.C, dtype=float)
            if c.ndim == 1 and c.size:
                c = c.reshape(1, -1)
            if self.y_names is None:
                raise ValueError("LinearModel: y_names are required with an explicit C")
            y_names = tuple(str(s) for s in self.y_names)
            y_units = ("",) * len(y_names) if self.y_units is None else tuple(self.y_units)
            if c.size == 0:
                c = c.reshape(len(y_names), n)
        p = c.shape[0]
        set_("C", _matrix(c, p, n, "C"))
        set_("D", _matrix(np.zeros((p, m)) if self.D is None else self.D, p, m, "D"))
        if len(y_names) != p or len(y_units) != p:
            raise ValueError(f"LinearModel: need {p} output names and units, got {len(y_names)} and {len(y_units)}")
        u_units = ("",) * m if self.u_units is None else tuple(str(s) for s in self.u_units)
        if len(u_units) != m:
            raise ValueError(f"LinearModel: need {m} input units, got {len(u_units)}")
        set_("x_names", x_names)
        set_("x_units", x_units)
        set_("u_names", u_names)
        set_("u_units", u_units)
        set_("y_names", y_names)
        set_("y_units", tuple(str(s) for s in y_units))
        if self.airspeed_mps is not None and not (math.isfinite(self.airspeed_mps) and self.airspeed_mps > 0):
            raise ValueError(f"LinearModel: airspeed_mps must be > 0 or None, got {self.airspeed_mps!r}")
        if not (math.isfinite(self.g_mps2) and self.g_mps2 > 0):
            raise ValueError(f"LinearModel: g_mps2 must be > 0, got {self.g_mps2!r}")
        set_("x0", _vector(self.x0, n, "x0"))
        set_("u0", _vector(self.u0, m, "u0"))
        set_("y0", _vector(self.y0, p, "y0"))

    # ------------------------------------------------------------------ aliases, sizes and names
    a = property(lambda self: self.A)
    b = property(lambda self: self.B)
    c = property(lambda self: self.C)
    d = property(lambda self: self.D)

    @property
    def n_states(self):
        return self.A.shape[0]

    @property
    def n_inputs(self):
        return self.B.shape[1]

    @property
    def n_outputs(self):
        return self.C.shape[0]

    def kinds(self):
        """:func:`state_kind` of every state (tuple, ``None`` for unrecognized names)."""
        return tuple(state_kind(n, self.x_names) for n in self.x_names)

    def index(self, state_name):
        """Index of a state by its exact name (ValueError when absent)."""
        return self.x_names.index(state_name)

    def state_index(self, name):
        """Index of a state by exact name, else by kind (``"alpha"`` finds ``w``); KeyError names the choices."""
        if name in self.x_names:
            return self.x_names.index(name)
        want = state_kind(name, self.x_names) or name
        for i, k in enumerate(self.kinds()):
            if k == want:
                return i
        raise KeyError(f"{self.name or 'model'}: no state {name!r} (states: {', '.join(self.x_names)})")

    def has_state(self, name):
        try:
            self.state_index(name)
            return True
        except KeyError:
            return False

    def input_index(self, name):
        """Index of an input by name (or an integer index); KeyError names the choices."""
        if isinstance(name, int):
            if not 0 <= name < self.n_inputs:
                raise KeyError(f"input index {name} out of range (0..{self.n_inputs - 1})")
            return name
        if name in self.u_names:
            return self.u_names.index(name)
        raise KeyError(f"{self.name or 'model'}: no input {name!r} (inputs: {', '.join(self.u_names)})")

    def output_index(self, name):
        """Index of an output by name (or an integer index); KeyError names the choices."""
        if isinstance(name, int):
            return name
        if name in self.y_names:
            return self.y_names.index(name)
        raise KeyError(f"{self.name or 'model'}: no output {name!r} (outputs: {', '.join(self.y_names)})")

    def eigenvalues(self):
        """Eigenvalues of A [1/s], sorted by real part then imaginary part."""
        ev = np.linalg.eigvals(self.A)
        return ev[np.lexsort((ev.imag, ev.real))]

    # ------------------------------------------------------------------ derived models
    def _same_context(self):
        return {"name": self.name, "provenance": self.provenance, "airspeed_mps": self.airspeed_mps,
                "g_mps2": self.g_mps2, "step_error": self.step_error}

    def subsystem(self, states, inputs=None, outputs=None, description=None):
        """Reduced model on the exactly named states/inputs/outputs (rows and columns picked, no
        residualization); ``outputs=None`` keeps no outputs (a (0, k) C)."""
        inputs = self.u_names if inputs is None else tuple(inputs)
        outputs = () if outputs is None else tuple(outputs)
        ix = [self.x_names.index(s) for s in states]
        iu = [self.u_names.index(s) for s in inputs]
        iy = [self.y_names.index(s) for s in outputs]
        return LinearModel(self.A[np.ix_(ix, ix)], self.B[np.ix_(ix, iu)], self.C[np.ix_(iy, ix)],
                           self.D[np.ix_(iy, iu)], tuple(states), tuple(self.x_units[i] for i in ix),
                           tuple(inputs), outputs, u_units=tuple(self.u_units[i] for i in iu),
                           y_units=tuple(self.y_units[i] for i in iy), x0=self.x0[ix], u0=self.u0[iu],
                           y0=self.y0[iy], description=description if description is not None else self.description,
                           **self._same_context())

    def submodel(self, states, inputs=None, name=None):
        """The model restricted to the states named or by kind (and inputs); outputs become those states.

        This is the seeds' "neglect the coupling" reduction: rows and columns of the other states
        are dropped (e.g. the short-period block ``submodel(["alpha", "q"])``).
        """
        idx = [self.state_index(s) for s in states]
        jdx = list(range(self.n_inputs)) if inputs is None else [self.input_index(u) for u in inputs]
        ctx = self._same_context()
        ctx["name"] = name or f"{self.name}[{','.join(self.x_names[i] for i in idx)}]"
        return LinearModel(self.A[np.ix_(idx, idx)], self.B[np.ix_(idx, jdx)], None, None,
                           tuple(self.x_names[i] for i in idx), tuple(self.x_units[i] for i in idx),
                           tuple(self.u_names[j] for j in jdx), u_units=tuple(self.u_units[j] for j in jdx),
                           x0=self.x0[idx], u0=self.u0[jdx], y0=self.x0[idx], description=self.description, **ctx)

    def with_outputs(self, C, D, y_names, y_units=None):
        """The same dynamics with other outputs (operating-point outputs y0 unknown: zeros)."""
        return LinearModel(self.A, self.B, C, D, self.x_names, self.x_units, self.u_names, y_names,
                           u_units=self.u_units, y_units=y_units, x0=self.x0, u0=self.u0,
                           description=self.description, **self._same_context())

    def to_ss(self):
        """python-control ``StateSpace`` with the names attached."""
        import control

        return control.ss(self.A, self.B, self.C, self.D, states=list(self.x_names),
                          inputs=list(self.u_names), outputs=list(self.y_names))

    def to_dict(self):
        """Plain-Python document (for ``--json``)."""
        return {
            "name": self.name, "provenance": self.provenance,
            "states": [{"name": n, "unit": u} for n, u in zip(self.x_names, self.x_units)],
            "inputs": [{"name": n, "unit": u} for n, u in zip(self.u_names, self.u_units)],
            "outputs": [{"name": n, "unit": u} for n, u in zip(self.y_names, self.y_units)],
            "A": self.A.tolist(), "B": self.B.tolist(), "C": self.C.tolist(), "D": self.D.tolist(),
            "airspeed_mps": self.airspeed_mps, "g_mps2": self.g_mps2,
        }


def euler_rhs(plant, xe, u, t=0.0, extra=None):
    """Derivative of the seeds' 12-entry Euler state (x, y, z, φ, θ, ψ, u, v, w, p, q, r) of a 13-state plant.

    Position and velocity/rate rows are the plant's; the attitude rows are (φ̇, θ̇, ψ̇) = T(φ, θ) ω
    (seed 001).  ``extra`` are the plant's states past the 13 rigid-body ones (held at their values).
    """
    x = rigid_body.state_from_euler_state(xe)
    if extra is not None:
        x = np.concatenate([x, extra])
    xd = plant.rhs(t, x, np.asarray(u, dtype=float), np.empty(x.size))
    out = np.empty(12)
    out[0:3] = xd[0:3]
    out[3:6] = frames.euler_rates_matrix(xe[3], xe[4]) @ xe[9:12]
    out[6:12] = xd[7:13]
    return out


def fixed_wing_outputs(plant, xe, u, names):
    """Output vector for ``names`` (keys of :data:`OUTPUT_UNITS`) at Euler state ``xe`` and inputs ``u``.

    ``gamma_rad`` = air-relative flight-path angle asin(−v_air,d / V_a); ``gamma_z_mps2`` = Γ_z of seed 000: the
    non-gravity specific force along the wind-axis z (down) [m/s²] (its perturbation is −V Δγ̇ in
    level flight); ``n_z`` = −F_z/(m g) with F_z the non-gravity body-z force.
    """
    x = rigid_body.state_from_euler_state(xe)
    air = plant.air_data(x)
    y = np.empty(len(names))
    need_force = any(n in ("gamma_z_mps2", "n_z") for n in names)
    if need_force:
        force, _, _ = plant.forces_moments(x, np.asarray(u, dtype=float))
    for i, n in enumerate(names):
        if n == "airspeed_mps":
            y[i] = air.airspeed_mps
        elif n == "alpha_rad":
            y[i] = air.alpha_rad
        elif n == "beta_rad":
            y[i] = air.beta_rad
        elif n == "gamma_rad":
            v_ned = frames.dcm_ned_from_frd(x[3:7]) @ air.v_air_frd_mps
            y[i] = math.asin(max(-1.0, min(1.0, -v_ned[2] / air.airspeed_mps)))
        elif n == "gamma_z_mps2":
            # Wind-axis z in FRD is (−sin α, 0, cos α) (the β rotation is about that axis).
            ca, sa = math.cos(air.alpha_rad), math.sin(air.alpha_rad)
            y[i] = (-sa * force[0] + ca * force[2]) / plant.mass_props.mass_kg
        elif n == "n_z":
            y[i] = -force[2] / (plant.mass_props.mass_kg * plant.g_mps2)
        elif n == "altitude_m":
            y[i] = -xe[2]
        elif n in ("phi_rad", "theta_rad", "psi_rad"):
            y[i] = xe[3 + ("phi_rad", "theta_rad", "psi_rad").index(n)]
        elif n in ("p_radps", "q_radps", "r_radps"):
            y[i] = xe[9 + ("p_radps", "q_radps", "r_radps").index(n)]
        else:
            raise ValueError(f"unknown output {n!r} (known: {', '.join(OUTPUT_UNITS)})")
    return y


def _column_rel_diff(a1, a2):
    """Largest entry-wise disagreement relative to each row's magnitude (robust to mixed units)."""
    worst = 0.0
    for i in range(a1.shape[0]):
        scale = max(np.max(np.abs(a1[i]), initial=0.0), np.max(np.abs(a2[i]), initial=0.0))
        if scale > 1e-12:
            worst = max(worst, float(np.max(np.abs(a1[i] - a2[i])) / scale))
    return worst


def linearize(plant, point, outputs=("airspeed_mps", "alpha_rad", "beta_rad", "gamma_rad", "gamma_z_mps2", "n_z"), step=DEFAULT_STEP,
              check=True):
    """Numerical linearization of the full nonlinear fixed-wing model at a trim point.

    Central differences in the seeds' 12-entry Euler state and the 4 inputs, step per variable
    ``step * scale`` (positions 1 mm, angles and rates 1e−5, velocities 1e−4 m/s, inputs 1e−5); the
    accuracy is checked by repeating with 4× the step: the largest row-relative disagreement is stored
    in ``step_error`` and must stay below :data:`JACOBIAN_TOL` (else ``ValueError``) when ``check``.

    Parameters
    ----------
    plant : FixedWingPlant
    point : flight_sim.trim.TrimPoint
    outputs : sequence of str   keys of :data:`OUTPUT_UNITS` for C/D

    Returns
    -------
    LinearModel  states ``rigid_body.EULER_STATE_NAMES``, inputs ``plant.INPUT_NAMES``
    """
    xe0 = np.array(point.euler_state, dtype=float)
    u0 = np.array(point.controls, dtype=float)
    outputs = tuple(outputs)
    for n in outputs:
        if n not in OUTPUT_UNITS:
            raise ValueError(f"unknown output {n!r} (known: {', '.join(OUTPUT_UNITS)})")
    f = lambda xe, u: euler_rhs(plant, xe, u)  # noqa: E731
    g = lambda xe, u: fixed_wing_outputs(plant, xe, u, outputs)  # noqa: E731
    hx, hu = step * _EULER_SCALE, step * _INPUT_SCALE
    a, b = _jac(f, xe0, u0, hx, hu, 12)
    c, d = _jac(g, xe0, u0, hx, hu, len(outputs)) if outputs else (np.zeros((0, 12)), np.zeros((0, 4)))
    err = 0.0
    if check:
        a4, b4 = _jac(f, xe0, u0, 4.0 * hx, 4.0 * hu, 12)
        err = max(_column_rel_diff(a, a4), _column_rel_diff(b, b4))
        if outputs:
            c4, d4 = _jac(g, xe0, u0, 4.0 * hx, 4.0 * hu, len(outputs))
            err = max(err, _column_rel_diff(c, c4), _column_rel_diff(d, d4))
        if err > JACOBIAN_TOL:
            raise ValueError(f"Jacobian not converged: steps h and 4h disagree by {err:.2e} (> {JACOBIAN_TOL:g}); "
                             "the model is not smooth at this point (a saturation or a validity edge?)")
    rho = plant.density_override_kgpm3
    rho_txt = f"rho override {rho:g} kg/m^3" if rho is not None else "US76 density"
    desc = f"{plant.name} linearized at {point.spec.describe()} ({rho_txt})"
    y0 = fixed_wing_outputs(plant, xe0, u0, outputs) if outputs else np.zeros(0)
    return LinearModel(a, b, c, d, rigid_body.EULER_STATE_NAMES, rigid_body.EULER_STATE_UNITS,
                       tuple(plant.INPUT_NAMES), outputs, u_units=tuple(plant.INPUT_UNITS),
                       y_units=tuple(OUTPUT_UNITS[n] for n in outputs), x0=xe0, u0=u0, y0=y0,
                       description=desc, step_error=err)


def _jac(f, x0, u0, hx, hu, p):
    """Central differences of ``f(x, u) -> (p,)`` at (x0, u0) with per-variable steps ``hx`` (n,), ``hu`` (m,);
    returns (∂f/∂x (p, n), ∂f/∂u (p, m))."""
    n, m = x0.size, u0.size
    a = np.empty((p, n))
    b = np.empty((p, m))
    for i in range(n):
        xp, xm = x0.copy(), x0.copy()
        xp[i] += hx[i]
        xm[i] -= hx[i]
        a[:, i] = (f(xp, u0) - f(xm, u0)) / (2.0 * hx[i])
    for j in range(m):
        up, um = u0.copy(), u0.copy()
        up[j] += hu[j]
        um[j] -= hu[j]
        b[:, j] = (f(x0, up) - f(x0, um)) / (2.0 * hu[j])
    return a, b


#: Etkin's longitudinal (u, w, q, θ) and lateral (v, p, r, φ, ψ, y) forms and their inputs.
ETKIN_LON_STATES = ("u_mps", "w_mps", "q_radps", "theta_rad")
ETKIN_LON_INPUTS = ("elevator", "throttle")
ETKIN_LAT_STATES = ("v_mps", "p_radps", "r_radps", "phi_rad", "psi_rad", "y_e_m")
ETKIN_LAT_INPUTS = ("aileron", "rudder")


def etkin_longitudinal(model, stability_axes=True):
    """Etkin's eq. (4.9,18) form: states (Δu, Δw, Δq, Δθ), inputs (Δδe, Δδt), from a 12-state model.

    Rows/columns are picked from the full Jacobian (no approximation: the α̇ coupling is already in it,
    i.e. the ẇ row equals Etkin's Z/(m − Z_ẇ) and the q̇ row carries M_ẇ).  With ``stability_axes``
    (Etkin's choice) (Δu, Δw) are re-expressed in the stability axes of the trim, rotated from the
    body axes by the trim α0 about y: u_s = u cos α0 + w sin α0, w_s = −u sin α0 + w cos α0 (θ_s = θ − α0
    differs by a constant, so Δθ and Δq are unchanged); A_s = T A T⁻¹, B_s = T B.  For ``b747_cruise``
    at its reference condition α0 ≈ 0 and both choices coincide.
    """
    sub = model.subsystem(ETKIN_LON_STATES, ETKIN_LON_INPUTS)
    if not stability_axes:
        return model.subsystem(ETKIN_LON_STATES, ETKIN_LON_INPUTS, description=model.description + "; Etkin longitudinal (body axes)")
    i_u, i_w = model.x_names.index("u_mps"), model.x_names.index("w_mps")
    alpha0 = math.atan2(model.x0[i_w], model.x0[i_u])
    ca, sa = math.cos(alpha0), math.sin(alpha0)
    t = np.eye(4)
    t[0:2, 0:2] = [[ca, sa], [-sa, ca]]
    ti = t.T.copy()
    x0 = t @ sub.x0
    desc = model.description + f"; Etkin longitudinal (stability axes, alpha0 = {math.degrees(alpha0):.4f} deg)"
    return replace(sub, A=t @ sub.a @ ti, B=t @ sub.b, x0=x0, description=desc)


def etkin_lateral(model, with_heading_position=True):
    """Etkin's lateral form: states (Δv, Δp, Δr, Δφ[, Δψ, Δy_E]), inputs (Δδa, Δδr) (seed 001 "Augmented
    state-space dynamics matrix": ψ̇ = r sec θ0, ẏ_E = u0 cos θ0 ψ + v).  ``with_heading_position=False``
    gives the 4-state (v, p, r, φ) model."""
    states = ETKIN_LAT_STATES if with_heading_position else ETKIN_LAT_STATES[:4]
    return model.subsystem(states, ETKIN_LAT_INPUTS, description=model.description + "; Etkin lateral")


SEED000_STATES = ("V_mps", "gamma_rad", "alpha_rad", "q_radps", "theta_rad", "z_m")
SEED000_UNITS = ("m/s", "rad", "rad", "rad/s", "rad", "m")


def seed000_jacobians(plant, s0, controls, step=DEFAULT_STEP, xe_ref=None):
    """Central-difference Jacobians of a fixed-wing plant in the seed-000 state (V, γ, α, q, θ, z).

    Parameters
    ----------
    plant : FixedWingPlant (still air)
    s0 : array (6,)   operating point V [m/s], γ [rad], α [rad], q [rad/s], θ [rad], z = altitude [m]
    controls : array (4,)   plant inputs (elevator, aileron, rudder [rad], throttle [-]) at the point;
        the seed's inputs (δm, δτ) are entries 0 and 3
    step : float      relative step (per-state scale V 10, angles 1, z 100; inputs 1)
    xe_ref : array (12,), optional   Euler state supplying x, y, ψ (default zeros: at the origin, heading north)

    Returns
    -------
    A (6, 6), B (6, 2), step_error (h vs 4h row-relative disagreement), (δm, δτ) at the point.

    The composite map (module docstring of :func:`seed000_longitudinal`): (V, γ, α, q, θ, z) → body
    state (u = V cos α, w = V sin α, pitch attitude γ + α, q, altitude z) → full nonlinear ẋ →
    (V̇ = (u u̇ + w ẇ)/V, γ̇ = θ̇ − α̇, α̇ = (u ẇ − w u̇)/V², q̇, q, −ż_ned); the θ column is zero.
    """
    wind = plant.wind_ned_mps(0.0)
    if np.any(wind != 0.0):
        raise ValueError("seed-000 longitudinal form assumes still air (the plant has a wind)")
    xe_ref = np.zeros(12) if xe_ref is None else np.array(xe_ref, dtype=float)
    u_full0 = np.array(controls, dtype=float)

    def to_euler(s):
        v, gam, alpha, q, _theta, z = s
        xe = xe_ref.copy()
        xe[2] = -z
        xe[4] = gam + alpha
        xe[6] = v * math.cos(alpha)
        xe[7] = 0.0
        xe[8] = v * math.sin(alpha)
        xe[9:12] = (0.0, q, 0.0)
        return xe

    def f(s, ulon):
        u = u_full0.copy()
        u[0] = ulon[0]
        u[3] = ulon[1]
        xe = to_euler(s)
        d = euler_rhs(plant, xe, u)
        uu, ww = xe[6], xe[8]
        v2 = uu * uu + ww * ww
        vdot = (uu * d[6] + ww * d[8]) / math.sqrt(v2)
        adot = (uu * d[8] - ww * d[6]) / v2
        return np.array([vdot, d[4] - adot, adot, d[10], s[3], -d[2]])

    s0 = np.array(s0, dtype=float)
    ulon0 = np.array([u_full0[0], u_full0[3]])
    hs = step * np.array([10.0, 1.0, 1.0, 1.0, 1.0, 100.0])
    hu = step * np.ones(2)
    a, b = _jac(f, s0, ulon0, hs, hu, 6)
    a4, b4 = _jac(f, s0, ulon0, 4.0 * hs, 4.0 * hu, 6)
    err = max(_column_rel_diff(a, a4), _column_rel_diff(b, b4))
    return a, b, err, ulon0


def seed000_longitudinal(plant, point, step=DEFAULT_STEP):
    """Seed-000 longitudinal form: states (V, γ, α, q, θ, z) with z the altitude, inputs (δm, δτ).

    The seed writes the longitudinal equations in aerodynamic axes (V̇, γ̇, α̇ = q − γ̇, q̇, θ̇ = q,
    ż = V sin γ) with forces depending on (V, α) and gravity on γ; θ enters no equation but θ̇ = q.  We
    reproduce that structure exactly by differentiating the composite map
    (V, γ, α, q, θ, z) → body state (u = V cos α, w = V sin α, pitch attitude γ + α, q, altitude z)
    → full nonlinear ẋ → (V̇ = (u u̇ + w ẇ)/V, γ̇ = θ̇ − α̇, α̇ = (u ẇ − w u̇)/V², q̇, q, −ż_ned),
    so the θ column is zero as in the seed.  Wings-level, zero-sideslip trims only.  The seed's
    coefficients follow as X_V = −A[V,V], X_γ = −A[V,γ], X_α = −A[V,α], Z_V = A[γ,V], Z_α = A[γ,α],
    m_α = A[q,α], m_q = A[q,q], Z_δm = B[γ,δm], m_δm = B[q,δm] (:func:`seed000_coefficients`).
    """
    if abs(point.phi_rad) > 1e-9 or abs(point.beta_rad) > 1e-9 or abs(point.turn_rate_radps) > 1e-12:
        raise ValueError("seed-000 longitudinal form needs a wings-level, zero-sideslip, straight trim")
    xe_ref = np.array(point.euler_state, dtype=float)
    s0 = np.array([point.airspeed_mps, point.gamma_rad, point.alpha_rad, 0.0, point.theta_rad, -xe_ref[2]])
    a, b, err, ulon0 = seed000_jacobians(plant, s0, np.array(point.controls, dtype=float), step, xe_ref)
    rho = plant.density_override_kgpm3
    rho_txt = f"rho override {rho:g} kg/m^3" if rho is not None else "US76 density"
    desc = f"{plant.name} seed-000 longitudinal at {point.spec.describe()} ({rho_txt})"
    return LinearModel(a, b, np.zeros((0, 6)), np.zeros((0, 2)), SEED000_STATES, SEED000_UNITS,
                       ("elevator", "throttle"), (), u_units=("rad", "-"), y_units=(), x0=s0, u0=ulon0,
                       description=desc, step_error=err)


def seed000_coefficients(model):
    """The seed-000 coefficients (X_V, X_γ, X_α, Z_V, Z_α, Z_δm, m_α, m_q, m_δm) of a
    :func:`seed000_longitudinal` model, as a dict (units: 1/s, m/s², m/s², 1/m, 1/s, 1/s, 1/s², 1/s, 1/s²)."""
    a, b = model.a, model.b
    iv, ig, ia, iq = (model.x_names.index(s) for s in ("V_mps", "gamma_rad", "alpha_rad", "q_radps"))
    return {"X_V": -a[iv, iv], "X_gamma": -a[iv, ig], "X_alpha": -a[iv, ia], "Z_V": a[ig, iv],
            "Z_alpha": a[ig, ia], "Z_deltam": b[ig, 0], "m_alpha": a[iq, ia], "m_q": a[iq, iq],
            "m_deltam": b[iq, 0]}


def seed000_reduced(model):
    """The seed-000 reduced 4-state longitudinal model (V, γ, α, q): drops θ (enters no equation) and z."""
    return model.subsystem(("V_mps", "gamma_rad", "alpha_rad", "q_radps"), description=model.description + "; reduced (V, gamma, alpha, q)")


def seed000_short_period(model):
    """The seed's short-period ("incidence oscillations") 2×2 model (α, q) with input δm: rows and
    columns of α and q of the seed-000 form (seed 000: α̇ = −Z_α α + q − Z_δm δm, q̇ = m_α α + m_q q + m_δm δm)."""
    return model.subsystem(("alpha_rad", "q_radps"), ("elevator",), description=model.description + "; short period (alpha, q)")
