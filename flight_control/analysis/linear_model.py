"""Named linear state-space models ``ẋ = A x + B u, y = C x + D u`` and their YAML files.

A :class:`LinearModel` carries parallel name/unit tuples for states, inputs and outputs (JSBSim's
linearization output style), so analysis tools find states by name (``alpha``, ``q``, ``beta`` ...)
instead of by position.  Reference models live in ``config/models/*.yaml`` (format in
:func:`load_model`); ``config/models/seed000_printed.yaml`` is the seed-000 printed A and B.
"""
from dataclasses import dataclass
import math

import numpy as np

from flight_sim.config import ConfigError, ConfigReader, resolve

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
_SUFFIXES = ("_radps", "_rad", "_mps", "_m", "_deg")


def state_kind(name, all_names=()):
    """Physical kind of a state name (``speed``, ``alpha``, ``q``, ``theta``, ``gamma``, ``altitude``,
    ``sideslip``, ``p``, ``r``, ``phi``, ``psi``, ``position``) or ``None`` when not recognized.

    ``V`` is the seed-000 speed in a longitudinal model and the side velocity ``v`` in a lateral
    one: the other names of the model (``all_names``) decide (with ``u`` present, or in a model with
    ``p``/``r`` and no ``alpha``/``w``/``gamma``, it is the side velocity).
    """
    n = name.strip().lower()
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
        others = {o.strip().lower() for o in all_names}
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
    if a.shape != (rows, cols):
        raise ValueError(f"LinearModel: {what} must be {rows}x{cols}, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"LinearModel: {what} has non-finite entries")
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class LinearModel:
    """Linear time-invariant model with named states, inputs and outputs.

    Attributes
    ----------
    A (n, n), B (n, m), C (p, n), D (p, m) : ndarray; ``C=None`` means C = I (outputs = states) and
        ``D=None`` means zeros
    x_names, x_units : tuples (n,) of state names and units
    u_names : tuple (m,) of input names
    y_names : tuple (p,) of output names (None: the state names, with C = I)
    u_units, y_units : optional tuples of units (defaults: "" / the state units)
    name, provenance : description of the model and where it comes from
    airspeed_mps : trim airspeed u0 / V_eq [m/s] (for nondimensional phasors and Lanchester), or None
    g_mps2 : gravity used by the model [m/s²] (for the Lanchester phugoid)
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
    g_mps2: float = 9.80665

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
            if c.ndim == 1:
                c = c.reshape(1, -1)
            if self.y_names is None:
                raise ValueError("LinearModel: y_names are required with an explicit C")
            y_names = tuple(str(s) for s in self.y_names)
            y_units = ("",) * len(y_names) if self.y_units is None else tuple(self.y_units)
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

    # ------------------------------------------------------------------ sizes and names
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
        """Index of an output by name, else of the state of that name/kind through C = I rows."""
        if isinstance(name, int):
            return name
        if name in self.y_names:
            return self.y_names.index(name)
        raise KeyError(f"{self.name or 'model'}: no output {name!r} (outputs: {', '.join(self.y_names)})")

    # ------------------------------------------------------------------ derived models
    def submodel(self, states, inputs=None, name=None):
        """The model restricted to the named states (and inputs); outputs become those states.

        This is the seeds' "neglect the coupling" reduction: rows and columns of the other states
        are dropped (e.g. the short-period block ``submodel(["alpha", "q"])``).
        """
        idx = [self.state_index(s) for s in states]
        jdx = list(range(self.n_inputs)) if inputs is None else [self.input_index(u) for u in inputs]
        return LinearModel(self.A[np.ix_(idx, idx)], self.B[np.ix_(idx, jdx)], None, None,
                           tuple(self.x_names[i] for i in idx), tuple(self.x_units[i] for i in idx),
                           tuple(self.u_names[j] for j in jdx), u_units=tuple(self.u_units[j] for j in jdx),
                           name=name or f"{self.name}[{','.join(self.x_names[i] for i in idx)}]",
                           provenance=self.provenance, airspeed_mps=self.airspeed_mps, g_mps2=self.g_mps2)

    def with_outputs(self, C, D, y_names, y_units=None):
        """The same dynamics with other outputs."""
        return LinearModel(self.A, self.B, C, D, self.x_names, self.x_units, self.u_names, y_names,
                           u_units=self.u_units, y_units=y_units, name=self.name, provenance=self.provenance,
                           airspeed_mps=self.airspeed_mps, g_mps2=self.g_mps2)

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


def _names_units(reader, key, required=True):
    if not reader.has(key) and not required:
        return None, None
    items = reader.raw(key)
    if not isinstance(items, list) or not items:
        raise reader.error(key, "must be a non-empty list of {name, unit} mappings")
    names, units = [], []
    for i, item in enumerate(items):
        r = ConfigReader(item, reader.file, reader.key(f"{key}[{i}]"))
        names.append(r.string("name"))
        units.append(r.string("unit", ""))
        r.string("doc", "")
        r.finish()
    return tuple(names), tuple(units)


def _read_matrix(reader, key, rows, cols):
    value = reader.raw(key)
    if not isinstance(value, list) or len(value) != rows:
        raise reader.error(key, f"must be a list of {rows} rows")
    out = np.empty((rows, cols))
    for i, row in enumerate(value):
        if not isinstance(row, list) or len(row) != cols:
            raise reader.error(f"{key}[{i}]", f"must be a list of {cols} numbers")
        for j, v in enumerate(row):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise reader.error(f"{key}[{i}][{j}]", f"must be a finite number, got {v!r}")
            out[i, j] = float(v)
    return out


def load_model(name_or_path):
    """Load ``config/models/<name>.yaml`` (or a path) into a :class:`LinearModel`.

    File format::

        name: seed000_printed
        provenance: "where the numbers come from"
        airspeed_mps: 270.6795        # optional
        g_mps2: 9.81                  # optional
        states:  [{name: V, unit: "-", doc: "..."}, ...]
        inputs:  [{name: elevator, unit: rad}]
        outputs: [{name: gamma_z, unit: m/s^2}]   # optional, with C and D
        A: [[...], ...]               # n x n
        B: [[...], ...]               # n x m
        C: [[...]]                    # p x n (only with outputs)
        D: [[...]]                    # p x m (only with outputs)

    Errors name the file and key (:class:`~flight_sim.config.ConfigError`).
    """
    path = resolve(name_or_path, "models")
    r = ConfigReader.from_file(path)
    name = r.string("name")
    provenance = r.string("provenance", "")
    r.string("description", "")
    airspeed = r.number("airspeed_mps", None, min=0.0, min_exclusive=True)
    g = r.number("g_mps2", 9.80665, min=0.0, min_exclusive=True)
    x_names, x_units = _names_units(r, "states")
    u_names, u_units = _names_units(r, "inputs")
    y_names, y_units = _names_units(r, "outputs", required=False)
    n, m = len(x_names), len(u_names)
    a = _read_matrix(r, "A", n, n)
    b = _read_matrix(r, "B", n, m)
    c = d = None
    if y_names is not None:
        c = _read_matrix(r, "C", len(y_names), n)
        d = _read_matrix(r, "D", len(y_names), m) if r.has("D") else np.zeros((len(y_names), m))
    r.finish()
    try:
        return LinearModel(a, b, c, d, x_names, x_units, u_names, y_names, u_units=u_units, y_units=y_units,
                           name=name, provenance=provenance, airspeed_mps=airspeed, g_mps2=g)
    except ValueError as exc:
        raise ConfigError(path, None, str(exc)) from None


def as_linear_model(model, *, name=None, airspeed_mps=None, g_mps2=None):
    """A :class:`LinearModel` from any object with ``A, B, C, D, x_names, x_units, u_names, y_names``
    (e.g. :class:`flight_sim.linearize.LinearModel`); a :class:`LinearModel` is returned unchanged.

    For a 12-state Euler model (``u, v, w`` among the states) with an operating point ``x0`` the
    airspeed defaults to |(u0, v0, w0)|.
    """
    if isinstance(model, LinearModel):
        return model
    x_names = tuple(model.x_names)
    y_names = tuple(getattr(model, "y_names", ()) or ())
    c = np.asarray(model.C, dtype=float) if y_names else None
    d = np.asarray(model.D, dtype=float) if y_names else None
    if airspeed_mps is None:
        x0 = getattr(model, "x0", None)
        if x0 is not None and len(x0) == len(x_names) and "u" in x_names:
            vel = np.array([x0[x_names.index(s)] for s in ("u", "v", "w") if s in x_names])
            airspeed_mps = float(np.linalg.norm(vel)) or None
        elif x0 is not None and len(x0) == len(x_names) and "V" in x_names and getattr(model, "x_units", ())[x_names.index("V")] == "m/s":
            airspeed_mps = float(x0[x_names.index("V")]) or None
    return LinearModel(np.asarray(model.A, dtype=float), np.asarray(model.B, dtype=float), c, d, x_names,
                       tuple(model.x_units), tuple(model.u_names), y_names or None,
                       u_units=tuple(getattr(model, "u_units", ("",) * len(model.u_names))),
                       y_units=tuple(getattr(model, "y_units", ())) or None,
                       name=name or getattr(model, "description", ""), provenance=getattr(model, "description", ""),
                       airspeed_mps=airspeed_mps, g_mps2=g_mps2 or 9.80665)
