"""Named linear state-space models ``ẋ = A x + B u, y = C x + D u`` and their YAML files.

A :class:`LinearModel` carries parallel name/unit tuples for states, inputs and outputs (JSBSim's
linearization output style), so analysis tools find states by name
instead of by position (``alpha_rad``, ``q_radps``, ``beta_rad`` ...; on the command line
without the unit suffix, :func:`resolve_name`).  Reference models live in ``config/models/*.yaml``
(format in :func:`load_model`); ``config/models/seed000_printed.yaml`` is the seed-000 printed A
and B.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable
from dataclasses import replace
from typing import Any

import numpy as np

from flight_sim.config import ConfigError, ConfigReader, resolve
from flight_sim.constants import G0_MPS2

# The one definition of the linear model lives in the plant layer (flight_sim must not import
# flight_control); re-exported here for the analysis tools and their users.
from flight_sim.linear_model import STATE_KINDS, LinearModel, state_kind

__all__ = [
    "STATE_KINDS",
    "UNIT_SUFFIXES",
    "LinearModel",
    "as_linear_model",
    "load_model",
    "resolve_name",
    "state_kind",
]

#: Unit suffixes a user may leave off a state, output or input name on the command line
#: (``alpha`` for ``alpha_rad``, ``q`` for ``q_radps``, ``V`` for ``V_mps`` or ``V_rel``).
UNIT_SUFFIXES = ("_radps", "_rad", "_mps2", "_mps", "_m", "_rel")


def resolve_name(name: object, names: Iterable[str], what: str = "state") -> str:
    """The entry of ``names`` that the user's ``name`` means: ``name`` itself, else the one entry
    that is ``name`` plus a unit suffix of :data:`UNIT_SUFFIXES`.

    Every command-line path that takes state, output or input names resolves them here, so that
    ``--states alpha,q --output q`` names ``alpha_rad``, ``q_radps`` in every model.

    Raises
    ------
    KeyError
        ``name`` is unknown, or ambiguous (two entries differ from it by a unit suffix); the
        message lists the valid names.
    """
    name = str(name).strip()
    names = tuple(names)
    if name in names:
        return name
    hits = [n for n in names if any(n == name + suffix for suffix in UNIT_SUFFIXES)]
    if len(hits) == 1:
        return hits[0]
    valid = ", ".join(names)
    if hits:
        raise KeyError(
            f"{what} {name!r} is ambiguous: it may mean {', '.join(hits)} (valid {what}s: {valid})"
        )
    raise KeyError(f"no {what} {name!r} (valid {what}s: {valid})")


def _names_units(reader: ConfigReader, key: str) -> tuple[tuple[str, ...], tuple[str, ...]]:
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


def _read_matrix(reader: ConfigReader, key: str, rows: int, cols: int) -> np.ndarray:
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


def load_model(name_or_path: str | os.PathLike[str]) -> LinearModel:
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
    g = r.number("g_mps2", G0_MPS2, min=0.0, min_exclusive=True)
    x_names, x_units = _names_units(r, "states")
    u_names, u_units = _names_units(r, "inputs")
    y_names, y_units = _names_units(r, "outputs") if r.has("outputs") else (None, None)
    n, m = len(x_names), len(u_names)
    a = _read_matrix(r, "A", n, n)
    b = _read_matrix(r, "B", n, m)
    c: np.ndarray | None = None
    d: np.ndarray | None = None
    if y_names is not None:
        c = _read_matrix(r, "C", len(y_names), n)
        d = _read_matrix(r, "D", len(y_names), m) if r.has("D") else np.zeros((len(y_names), m))
    r.finish()
    try:
        return LinearModel(
            a,
            b,
            c,
            d,
            x_names,
            x_units,
            u_names,
            y_names,
            u_units=u_units,
            y_units=y_units,
            name=name,
            provenance=provenance,
            airspeed_mps=airspeed,
            g_mps2=g,
        )
    except ValueError as exc:
        raise ConfigError(path, None, str(exc)) from None


def as_linear_model(
    model: Any,
    *,
    name: str | None = None,
    airspeed_mps: float | None = None,
    g_mps2: float | None = None,
) -> LinearModel:
    """A :class:`LinearModel` ready for the analysis tools, from a :class:`LinearModel` or any
    object with ``A, B, x_names, x_units, u_names`` (optional ``C, D, y_names, y_units, u_units,
    x0, description``).

    * A model without outputs (``y_names`` empty, e.g.
      :func:`flight_sim.linearize.etkin_longitudinal`) gets C = I: its outputs are its states.
    * ``name`` defaults to the model's ``name``, else its ``description``; ``provenance`` likewise.
    * ``airspeed_mps`` [m/s] defaults to the model's, else, for a 12-state Euler model (``u_mps,
      v_mps, w_mps`` among the states) with an operating point ``x0``, to |(u0, v0, w0)| (or
      ``V_mps``); ``g_mps2`` [m/s²] defaults to the model's (standard gravity when not set).

    A :class:`LinearModel` that already has outputs, a name and nothing to change is returned as
    is.
    """
    if not isinstance(model, LinearModel):
        y_names = tuple(getattr(model, "y_names", ()) or ())
        model = LinearModel(
            np.asarray(model.A, dtype=float),
            np.asarray(model.B, dtype=float),
            np.asarray(model.C, dtype=float) if y_names else np.zeros((0, len(model.x_names))),
            np.asarray(model.D, dtype=float) if y_names else np.zeros((0, len(model.u_names))),
            tuple(model.x_names),
            tuple(model.x_units),
            tuple(model.u_names),
            y_names,
            u_units=tuple(getattr(model, "u_units", ("",) * len(model.u_names))),
            y_units=tuple(getattr(model, "y_units", ())) or None,
            x0=getattr(model, "x0", None),
            description=getattr(model, "description", ""),
        )
    changes: dict[str, Any] = {}
    if model.n_outputs == 0:
        changes.update(C=None, D=None, y_names=None, y_units=None, y0=None)
    if name:
        changes["name"] = name
    elif not model.name and model.description:
        changes["name"] = model.description
    if not model.provenance and model.description:
        changes["provenance"] = model.description
    if airspeed_mps is None and model.airspeed_mps is None:
        x_names, x0 = model.x_names, model.x0
        if "u_mps" in x_names:
            vel = np.array(
                [x0[x_names.index(s)] for s in ("u_mps", "v_mps", "w_mps") if s in x_names]
            )
            airspeed_mps = float(np.linalg.norm(vel)) or None
        elif "V_mps" in x_names:
            airspeed_mps = float(x0[x_names.index("V_mps")]) or None
    if airspeed_mps is not None:
        changes["airspeed_mps"] = airspeed_mps
    if g_mps2:
        changes["g_mps2"] = g_mps2
    return replace(model, **changes) if changes else model
