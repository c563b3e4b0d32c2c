"""The project's one named linear model: :class:`LinearModel` (A, B, C, D with state, input and
output names and units and the operating point), and :func:`state_kind`, which recognizes the
physical kind of a state name.  Produced by :mod:`flight_sim.linearize` and
:mod:`flight_sim.quadrotor_linear`; ``flight_control.analysis.linear_model`` re-exports it for the
analysis tools.
Size: one dataclass whose validation, index lookups and sub-model methods all keep the names,
units and operating point consistent with the matrices.
"""

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from flight_sim.constants import G0_MPS2

#: Recognized state names (lower case, after stripping prefixes/suffixes) → physical kind.
STATE_KINDS = {
    "v": "speed_or_sideslip",
    "u": "speed",
    "vt": "speed",
    "airspeed": "speed",
    "v_hat": "sideslip",
    "u_hat": "speed",
    "v_rel": "speed",
    "v_norm": "speed",
    "alpha": "alpha",
    "w": "alpha",
    "w_hat": "alpha",
    "aoa": "alpha",
    "q": "q",
    "theta": "theta",
    "gamma": "gamma",
    "z": "altitude",
    "h": "altitude",
    "altitude": "altitude",
    "z_d": "altitude",
    "z_ned": "altitude",
    "beta": "sideslip",
    "p": "p",
    "r": "r",
    "phi": "phi",
    "psi": "psi",
    "x": "position",
    "y": "position",
    "x_n": "position",
    "y_e": "position",
    "y_e_m": "position",
}
_PREFIXES = ("delta_", "d_")
_SUFFIXES = ("_radps", "_rad", "_mps2", "_mps", "_m", "_deg", "_rel")


def _base_name(name):
    """``name`` in lower case without its unit suffix (``"alpha_rad"`` -> ``"alpha"``, ``"V_mps"``
    -> ``"v"``)."""
    n = name.strip().lower()
    for suf in _SUFFIXES:
        if n.endswith(suf) and len(n) > len(suf):
            return n[: -len(suf)]
    return n


def state_kind(name: str, all_names: Sequence[str] = ()) -> str | None:
    """Physical kind of a state name (``speed``, ``alpha``, ``q``, ``theta``, ``gamma``,
    ``altitude``, ``sideslip``, ``p``, ``r``, ``phi``, ``psi``, ``position``) or ``None`` when not
    recognized.

    ``V`` is the seed-000 speed in a longitudinal model and the side velocity ``v`` in a lateral
    one: the other names of the model (``all_names``) decide (with ``u`` present, or in a model
    with ``p``/``r`` and no ``alpha``/``w``/``gamma``, it is the side velocity).
    """
    n = _base_name(name)
    for pre in _PREFIXES:
        if n.startswith(pre):
            n = n[len(pre) :]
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
            kind = (
                "sideslip"
                if ({"p", "r"} & others) and not ({"alpha", "w", "gamma"} & others)
                else "speed"
            )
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
    """``ẋ = A x + B u``, ``y = C x + D u`` about an operating point, with named, unit-carrying
    axes.

    The one linear-model class of the project: the linearizers (:func:`linearize`,
    :func:`seed000_longitudinal`, :func:`flight_sim.quadrotor_linear.linearize_hover`) return it
    and the analysis tools (``flight_control.analysis``, which re-exports it) consume it.  States
    are perturbations about ``x0`` in SI units and radians (JSBSim's linearization style: parallel
    ``x_names``/``x_units``).  Build it with keywords past ``u_names``.

    Attributes
    ----------
    A (n, n), B (n, m), C (p, n), D (p, m) : ndarray (read-only)
        ``C=None`` means C = I (outputs = states, ``y_names`` default the state names) and
        ``D=None`` means zeros.  An explicit C needs ``y_names`` (``()`` with a (0, n) C: no
        outputs).
    x_names, x_units : tuples (n,) of state names and units
    u_names : tuple (m,) of input names
    y_names : tuple (p,) of output names (None: the state names, with C = I)
    u_units, y_units : optional tuples of units (defaults: "" / the state units with C = I)
    name, provenance : what the model is and where its numbers come from
    airspeed_mps : trim airspeed u0 / V_eq [m/s] (for nondimensional phasors and Lanchester), or
        None
    g_mps2 : gravity used by the model [m/s²] (for the Lanchester phugoid)
    x0, u0, y0 : ndarray (n,), (m,), (p,)
        Operating point (zeros when not given).
    description : str
        The linearizer's account (vehicle, trim, density used).
    step_error : float
        Largest relative disagreement of the Jacobians at two step sizes (0 if not applicable).

    ``a``, ``b``, ``c``, ``d`` are lower-case aliases of ``A`` .. ``D``.
    """

    # The fields that may be given as None (or as any array-like / sequence) are typed Any: after
    # __post_init__ every one holds an ndarray or a tuple of str, which is how they are read.
    A: np.ndarray
    B: np.ndarray
    C: Any
    D: Any
    x_names: tuple
    x_units: tuple
    u_names: tuple
    y_names: Any = None
    u_units: Any = None
    y_units: Any = None
    name: str = ""
    provenance: str = ""
    airspeed_mps: float | None = None
    g_mps2: float = G0_MPS2
    x0: Any = None
    u0: Any = None
    y0: Any = None
    description: str = ""
    step_error: float = 0.0

    def __post_init__(self) -> None:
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
            raise ValueError(
                f"LinearModel: need {n} state names and units, got {len(x_names)} and "
                f"{len(x_units)}"
            )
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
            raise ValueError(
                f"LinearModel: need {p} output names and units, got {len(y_names)} and "
                f"{len(y_units)}"
            )
        u_units = ("",) * m if self.u_units is None else tuple(str(s) for s in self.u_units)
        if len(u_units) != m:
            raise ValueError(f"LinearModel: need {m} input units, got {len(u_units)}")
        set_("x_names", x_names)
        set_("x_units", x_units)
        set_("u_names", u_names)
        set_("u_units", u_units)
        set_("y_names", y_names)
        set_("y_units", tuple(str(s) for s in y_units))
        if self.airspeed_mps is not None and not (
            math.isfinite(self.airspeed_mps) and self.airspeed_mps > 0
        ):
            raise ValueError(
                f"LinearModel: airspeed_mps must be > 0 or None, got {self.airspeed_mps!r}"
            )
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
    def n_states(self) -> int:
        return self.A.shape[0]

    @property
    def n_inputs(self) -> int:
        return self.B.shape[1]

    @property
    def n_outputs(self) -> int:
        return self.C.shape[0]

    def kinds(self) -> tuple[str | None, ...]:
        """:func:`state_kind` of every state (tuple, ``None`` for unrecognized names)."""
        return tuple(state_kind(n, self.x_names) for n in self.x_names)

    def index(self, state_name: str) -> int:
        """Index of a state by its exact name (ValueError when absent)."""
        return self.x_names.index(state_name)

    def state_index(self, name: str) -> int:
        """Index of a state by exact name, else by kind (``"alpha"`` finds ``w``); KeyError names
        the choices."""
        if name in self.x_names:
            return self.x_names.index(name)
        want = state_kind(name, self.x_names) or name
        for i, k in enumerate(self.kinds()):
            if k == want:
                return i
        raise KeyError(
            f"{self.name or 'model'}: no state {name!r} (states: {', '.join(self.x_names)})"
        )

    def has_state(self, name: str) -> bool:
        try:
            self.state_index(name)
            return True
        except KeyError:
            return False

    def input_index(self, name: str | int) -> int:
        """Index of an input by name (or an integer index); KeyError names the choices."""
        if isinstance(name, int):
            if not 0 <= name < self.n_inputs:
                raise KeyError(f"input index {name} out of range (0..{self.n_inputs - 1})")
            return name
        if name in self.u_names:
            return self.u_names.index(name)
        raise KeyError(
            f"{self.name or 'model'}: no input {name!r} (inputs: {', '.join(self.u_names)})"
        )

    def output_index(self, name: str | int) -> int:
        """Index of an output by name (or an integer index); KeyError names the choices."""
        if isinstance(name, int):
            return name
        if name in self.y_names:
            return self.y_names.index(name)
        raise KeyError(
            f"{self.name or 'model'}: no output {name!r} (outputs: {', '.join(self.y_names)})"
        )

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of A [1/s], sorted by real part then imaginary part."""
        ev = np.linalg.eigvals(self.A)
        return ev[np.lexsort((ev.imag, ev.real))]

    # ------------------------------------------------------------------ derived models
    def _same_context(self):
        return {
            "name": self.name,
            "provenance": self.provenance,
            "airspeed_mps": self.airspeed_mps,
            "g_mps2": self.g_mps2,
            "step_error": self.step_error,
        }

    def subsystem(
        self,
        states: Sequence[str],
        inputs: Sequence[str] | None = None,
        outputs: Sequence[str] | None = None,
        description: str | None = None,
    ) -> "LinearModel":
        """Reduced model on the exactly named states/inputs/outputs (rows and columns picked, no
        residualization); ``outputs=None`` keeps no outputs (a (0, k) C)."""
        inputs = self.u_names if inputs is None else tuple(inputs)
        outputs = () if outputs is None else tuple(outputs)
        ix = [self.x_names.index(s) for s in states]
        iu = [self.u_names.index(s) for s in inputs]
        iy = [self.y_names.index(s) for s in outputs]
        return LinearModel(
            self.A[np.ix_(ix, ix)],
            self.B[np.ix_(ix, iu)],
            self.C[np.ix_(iy, ix)],
            self.D[np.ix_(iy, iu)],
            tuple(states),
            tuple(self.x_units[i] for i in ix),
            tuple(inputs),
            outputs,
            u_units=tuple(self.u_units[i] for i in iu),
            y_units=tuple(self.y_units[i] for i in iy),
            x0=self.x0[ix],
            u0=self.u0[iu],
            y0=self.y0[iy],
            description=description if description is not None else self.description,
            **self._same_context(),
        )

    def submodel(
        self,
        states: Sequence[str],
        inputs: Sequence[str | int] | None = None,
        name: str | None = None,
    ) -> "LinearModel":
        """The model restricted to the states named or by kind (and inputs); outputs become those
        states.

        This is the seeds' "neglect the coupling" reduction: rows and columns of the other states
        are dropped (e.g. the short-period block ``submodel(["alpha", "q"])``).
        """
        idx = [self.state_index(s) for s in states]
        jdx = (
            list(range(self.n_inputs)) if inputs is None else [self.input_index(u) for u in inputs]
        )
        ctx = self._same_context()
        ctx["name"] = name or f"{self.name}[{','.join(self.x_names[i] for i in idx)}]"
        return LinearModel(
            self.A[np.ix_(idx, idx)],
            self.B[np.ix_(idx, jdx)],
            None,
            None,
            tuple(self.x_names[i] for i in idx),
            tuple(self.x_units[i] for i in idx),
            tuple(self.u_names[j] for j in jdx),
            u_units=tuple(self.u_units[j] for j in jdx),
            x0=self.x0[idx],
            u0=self.u0[jdx],
            y0=self.x0[idx],
            description=self.description,
            **ctx,
        )

    def with_outputs(
        self,
        C: npt.ArrayLike | None,
        D: npt.ArrayLike | None,
        y_names: Sequence[str],
        y_units: Sequence[str] | None = None,
    ) -> "LinearModel":
        """The same dynamics with other outputs (operating-point outputs y0 unknown: zeros)."""
        return LinearModel(
            self.A,
            self.B,
            C,
            D,
            self.x_names,
            self.x_units,
            self.u_names,
            y_names,
            u_units=self.u_units,
            y_units=y_units,
            x0=self.x0,
            u0=self.u0,
            description=self.description,
            **self._same_context(),
        )

    def to_ss(self) -> Any:
        """python-control ``StateSpace`` with the names attached."""
        import control

        return control.ss(
            self.A,
            self.B,
            self.C,
            self.D,
            states=list(self.x_names),
            inputs=list(self.u_names),
            outputs=list(self.y_names),
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain-Python document (for ``--json``)."""
        return {
            "name": self.name,
            "provenance": self.provenance,
            "states": [
                {"name": n, "unit": u} for n, u in zip(self.x_names, self.x_units, strict=True)
            ],
            "inputs": [
                {"name": n, "unit": u} for n, u in zip(self.u_names, self.u_units, strict=True)
            ],
            "outputs": [
                {"name": n, "unit": u} for n, u in zip(self.y_names, self.y_units, strict=True)
            ],
            "A": self.A.tolist(),
            "B": self.B.tolist(),
            "C": self.C.tolist(),
            "D": self.D.tolist(),
            "airspeed_mps": self.airspeed_mps,
            "g_mps2": self.g_mps2,
        }
