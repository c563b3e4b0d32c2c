"""Table-lookup aerodynamic model: body-axis coefficients built up from tables of α, β, Mach and
control deflections (1-D to 3-D) and damping tables of α, the form NASA wind-tunnel data (e.g.
Nguyen et al., NASA TP-1538, 1979) and JSBSim files come in.

Size: over 400 lines because the vehicle-file loader of the ``tables`` / ``coefficients``
sections lives beside the model it builds: the loader's checks (axis keys, shapes, unused tables)
are the model's invariants, kept in one place.

Build-up
--------
Each of the six body-axis coefficients (C_X, C_Y, C_Z, C_l, C_m, C_n) is a sum of terms::

    C_i = Σ_k  gain_k · T_k(inputs) · Π_j f_kj

where ``T_k`` is a table (omitted: 1) and ``f_kj`` are factors from :data:`FACTORS`:

* ``alpha``, ``beta`` [rad], ``elevator``, ``aileron``, ``rudder`` [rad] (signs of
  :mod:`flight_sim.aero.base`), ``mach`` [-];
* ``sign_beta`` (+1 for β ≥ 0, −1 below: the odd-in-β tables of Stevens & Lewis, given over |β|),
  ``one_minus_beta_sq`` = 1 − β² [β in rad];
* ``p_hat = p b / (2 V)``, ``q_hat = q c̄ / (2 V)``, ``r_hat = r b / (2 V)`` (body rates [rad/s]
  in FRD; 0 at V = 0, where q̄ = 0 anyway);
* ``alpha_dot_hat = α̇ c̄ / (2 V)`` (α̇ [rad/s]; the C_Lα̇, C_mα̇ damping of NASA and JSBSim data,
  e.g. a C_mα̇(α) table).  A term with it is an *α̇ term*: the force becomes affine in α̇, which
  the plant solves exactly (:mod:`flight_sim.fixed_wing`, "The α̇ terms");
  :meth:`TableAeroModel.alpha_dot_sensitivity` gives the force and moment per unit α̇.  An α̇ term
  takes the factor once, and its table and other factors depend on air data only (α, β, |β|,
  Mach, altitude; no deflection, no rate), so the sensitivity is a function of the air data.

Table inputs (:data:`INPUTS`) are ``alpha``, ``beta``, ``abs_beta`` (|β|), ``elevator``,
``aileron``, ``rudder`` [rad], ``mach`` [-] and ``altitude`` [m].  Forces and moments (body
axes, FRD)::

    F = q̄ S (C_X, C_Y, C_Z),     M_ref = q̄ S (b C_l, c̄ C_m, b C_n)

about the moment reference point ``x_ref_m``; about the current CG ``x_cg_m`` (both on the body x
axis, positive forward from one datum) ``M = M_ref + d × F`` with ``d = (x_ref − x_cg, 0, 0)``,
i.e. ΔC_m = −(d/c̄) C_Z and ΔC_n = (d/b) C_Y.  With ``x = −x̄ c̄`` from the MAC leading edge this is
Stevens & Lewis's ``C_m + C_Z (x_cg,ref − x_cg)`` and ``C_n − C_Y (x_cg,ref − x_cg) c̄ / b``
(2nd ed., Section 3.6, subroutine F16).

Interpolation and range
-----------------------
Multilinear interpolation on the tables' breakpoints (linear in each axis, as the book's table
subroutines do).  Outside the breakpoints ``out_of_range`` decides: ``extrapolate`` (default) uses
the end interval's slope, exactly what the book's index arithmetic does (its ``K`` is held to the
end cells and ``DA`` may exceed 1); ``clamp`` holds the edge value.  Either way the model's
:attr:`TableAeroModel.validity` is the α, β and Mach span of its tables, so
:meth:`flight_sim.fixed_wing.FixedWingPlant.check_validity` reports every state outside the data
(control deflections are bounded by the actuators; :meth:`TableAeroModel.range_violations` names
any deflection outside its tables too).

Speed: this is the Python path (docs/f16.md: ~0.1 to 0.17 ms per right-hand side for the F-16); the
compiled twin of the interpolation and build-up is :mod:`flight_sim.aero.table_kernels` (same
operations, same order: it agrees to rounding), used by the table plants of
:mod:`flight_sim.fixed_wing_table` with every engine (and by
:class:`flight_sim.fixed_wing_power_lag.PowerLagFixedWingPlant`).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field
from itertools import product

import numpy as np
import numpy.typing as npt

from flight_sim import vehicle_declarations as vd
from flight_sim.aero.base import AILERON, ELEVATOR, RUDDER, AirData
from flight_sim.config import ConfigReader
from flight_sim.fixed_wing_data import ValidityRange

#: Table inputs; angles in rad, altitude in m (geometric, −z_ned).
INPUTS = ("alpha", "beta", "abs_beta", "mach", "elevator", "aileron", "rudder", "altitude")
#: Vehicle-file axis key of each input: angles in degrees (converted on load), Mach, altitude [m].
AXIS_KEYS = {a: f"{a}_deg" for a in INPUTS if a not in ("mach", "altitude")} | {
    "mach": "mach",
    "altitude": "altitude_m",
}
_INPUT_OF_KEY = {k: a for a, k in AXIS_KEYS.items()}
#: Factors a term may multiply its table by (module docstring).
FACTORS = (
    "alpha",
    "beta",
    "mach",
    "elevator",
    "aileron",
    "rudder",
    "sign_beta",
    "one_minus_beta_sq",
    "p_hat",
    "q_hat",
    "r_hat",
    "alpha_dot_hat",
)
#: The factor that makes a term an α̇ term (module docstring).
ALPHA_DOT_FACTOR = "alpha_dot_hat"
#: What an α̇ term's table axes and other factors may be: air data only (module docstring).
ALPHA_DOT_TERM_INPUTS = ("alpha", "beta", "abs_beta", "mach", "altitude")
ALPHA_DOT_TERM_FACTORS = ("alpha", "beta", "mach", "sign_beta", "one_minus_beta_sq")
#: The six body-axis coefficients, in the order of :meth:`TableAeroModel.coefficients`.
COEFFICIENTS = ("cx", "cy", "cz", "cl", "cm", "cn")
OUT_OF_RANGE = ("extrapolate", "clamp")


@dataclass(frozen=True)
class Table:
    """A 1-D to 3-D table on a rectilinear grid.

    Attributes
    ----------
    name : str
    axes : tuple of str             inputs (:data:`INPUTS`), one per dimension
    breakpoints : tuple of ndarray  strictly increasing, ≥ 2 each [rad, or - for Mach]
    values : ndarray                shape ``tuple(len(b) for b in breakpoints)`` [-]
    """

    name: str
    axes: tuple[str, ...]
    breakpoints: tuple[npt.NDArray[np.float64], ...]
    values: npt.NDArray[np.float64]
    _bp_lists: tuple[list[float], ...] = field(init=False, repr=False, compare=False, default=())
    _flat: list[float] = field(init=False, repr=False, compare=False, default_factory=list)
    _strides: tuple[int, ...] = field(init=False, repr=False, compare=False, default=())

    def __post_init__(self) -> None:
        if not 1 <= len(self.axes) <= 3:
            raise ValueError(f"table {self.name}: 1 to 3 axes, got {len(self.axes)}")
        if len(self.breakpoints) != len(self.axes):
            raise ValueError(f"table {self.name}: one breakpoint list per axis")
        for axis, bp in zip(self.axes, self.breakpoints, strict=True):
            if axis not in INPUTS:
                raise ValueError(f"table {self.name}: unknown axis {axis!r} (one of {INPUTS})")
            if bp.ndim != 1 or bp.size < 2 or not np.all(np.isfinite(bp)):
                raise ValueError(f"table {self.name}: axis {axis} needs >= 2 finite breakpoints")
            if not np.all(np.diff(bp) > 0.0):
                raise ValueError(f"table {self.name}: axis {axis} breakpoints must increase")
        shape = tuple(bp.size for bp in self.breakpoints)
        if self.values.shape != shape:
            raise ValueError(
                f"table {self.name}: values have shape {self.values.shape}, the breakpoints "
                f"need {shape} (first index = first axis)"
            )
        if not np.all(np.isfinite(self.values)):
            raise ValueError(f"table {self.name}: values must be finite")
        # plain-float copies for the per-call lookups (bisect and indexing on lists, not arrays)
        object.__setattr__(self, "_bp_lists", tuple(bp.tolist() for bp in self.breakpoints))
        object.__setattr__(self, "_flat", self.values.ravel().tolist())
        strides = []
        acc = 1
        for n in reversed(shape):
            strides.append(acc)
            acc *= n
        object.__setattr__(self, "_strides", tuple(reversed(strides)))

    @property
    def strides(self) -> tuple[int, ...]:
        """Stride of each axis in :attr:`flat_values` (C order: the last axis varies fastest)."""
        return self._strides

    @property
    def flat_values(self) -> list[float]:
        """The values in C order as plain floats (a copy)."""
        return list(self._flat)

    def evaluate(self, inputs: dict[str, float], clamp: bool = False) -> float:
        """Multilinear interpolation at ``inputs`` (name → value [rad or -]); beyond the
        breakpoints linear extrapolation from the end interval, or the edge value if ``clamp``."""
        pairs = zip(self.axes, self._bp_lists, strict=True)
        cells = [_cell_list(bp, inputs[a], clamp) for a, bp in pairs]
        flat, strides = self._flat, self._strides
        total = 0.0
        for corner in product((0, 1), repeat=len(cells)):
            w = 1.0
            k = 0
            for (i, t), c, stride in zip(cells, corner, strides, strict=True):
                w *= t if c else 1.0 - t
                k += (i + c) * stride
            total += w * flat[k]
        return total


def cell(breakpoints: npt.NDArray[np.float64], x: float, clamp: bool) -> tuple[int, float]:
    """(i, t): the interval ``[b_i, b_i+1]`` used for ``x`` (the end one outside the table) and
    the fraction ``t = (x − b_i) / (b_i+1 − b_i)`` (outside [0, 1] when extrapolating)."""
    return _cell_list(breakpoints.tolist(), x, clamp)


def _cell_list(bp: list[float], x: float, clamp: bool) -> tuple[int, float]:
    i = min(max(bisect.bisect_right(bp, x) - 1, 0), len(bp) - 2)
    lo, hi = bp[i], bp[i + 1]
    t = (x - lo) / (hi - lo)
    if clamp:
        t = min(max(t, 0.0), 1.0)
    return i, t


@dataclass(frozen=True)
class Term:
    """One term ``gain · table(inputs) · Π factors`` of a coefficient (table None: 1)."""

    table: Table | None
    factors: tuple[str, ...] = ()
    gain: float = 1.0

    def __post_init__(self) -> None:
        for f in self.factors:
            if f not in FACTORS:
                raise ValueError(f"unknown factor {f!r} (one of {', '.join(FACTORS)})")
        if not math.isfinite(self.gain):
            raise ValueError(f"gain must be finite, got {self.gain!r}")


_NO_CONTROLS = np.zeros(4)


def _check_alpha_dot_term(coefficient: str, term: Term) -> None:
    """ValueError naming the coefficient unless an α̇ term takes its factor once and depends on
    air data only (module docstring); other terms pass."""
    n = term.factors.count(ALPHA_DOT_FACTOR)
    if n == 0:
        return
    where = f"coefficient {coefficient}: a term with {ALPHA_DOT_FACTOR}"
    if n > 1:
        raise ValueError(f"{where} takes it once (the force must be affine in alpha-dot)")
    other = [f for f in term.factors if f != ALPHA_DOT_FACTOR and f not in ALPHA_DOT_TERM_FACTORS]
    if other:
        raise ValueError(
            f"{where} may have the factors {', '.join(ALPHA_DOT_TERM_FACTORS)} besides it, "
            f"got {', '.join(other)}"
        )
    if term.table is not None:
        bad = [a for a in term.table.axes if a not in ALPHA_DOT_TERM_INPUTS]
        if bad:
            raise ValueError(
                f"{where}: its table {term.table.name} may have the axes "
                f"{', '.join(ALPHA_DOT_TERM_INPUTS)} only, got {', '.join(bad)}"
            )


class TableAeroModel:
    """Table-lookup aerodynamics (an :class:`~flight_sim.aero.base.AeroModel`).

    Parameters
    ----------
    s_ref_m2, b_ref_m, c_ref_m : reference area [m²], span [m], mean aerodynamic chord [m]
    x_ref_m : moment reference point on the body x axis, positive forward [m]
    terms : dict  coefficient name (:data:`COEFFICIENTS`) → tuple of :class:`Term`
    x_cg_m : current CG on the body x axis, positive forward, same datum [m] (None: x_ref_m)
    out_of_range : "extrapolate" | "clamp"   (module docstring)
    """

    def __init__(
        self,
        *,
        s_ref_m2: float,
        b_ref_m: float,
        c_ref_m: float,
        x_ref_m: float,
        terms: dict[str, tuple[Term, ...]],
        x_cg_m: float | None = None,
        out_of_range: str = "extrapolate",
    ) -> None:
        for name, v in (("s_ref_m2", s_ref_m2), ("b_ref_m", b_ref_m), ("c_ref_m", c_ref_m)):
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"TableAeroModel.{name} must be > 0, got {v!r}")
        if out_of_range not in OUT_OF_RANGE:
            raise ValueError(f"out_of_range must be one of {OUT_OF_RANGE}, got {out_of_range!r}")
        unknown = set(terms) - set(COEFFICIENTS)
        if unknown:
            raise ValueError(f"unknown coefficient(s) {sorted(unknown)} (one of {COEFFICIENTS})")
        self.s_ref_m2 = float(s_ref_m2)
        self.b_ref_m = float(b_ref_m)
        self.c_ref_m = float(c_ref_m)
        self.x_ref_m = float(x_ref_m)
        self.x_cg_m = self.x_ref_m if x_cg_m is None else float(x_cg_m)
        self.out_of_range = out_of_range
        self.terms = {c: tuple(terms.get(c, ())) for c in COEFFICIENTS}
        for c in COEFFICIENTS:
            for term in self.terms[c]:
                _check_alpha_dot_term(c, term)
        # the α̇ terms apart (coefficients: at α̇ = 0; alpha_dot_sensitivity: per unit α̇)
        self._static_terms = {
            c: tuple(t for t in self.terms[c] if ALPHA_DOT_FACTOR not in t.factors)
            for c in COEFFICIENTS
        }
        self._alpha_dot_terms = {
            c: tuple(t for t in self.terms[c] if ALPHA_DOT_FACTOR in t.factors)
            for c in COEFFICIENTS
        }
        self.validity = self._table_range()

    @property
    def has_alpha_dot_terms(self) -> bool:
        """True when a term has the ``alpha_dot_hat`` factor (the plant then solves α̇)."""
        return any(self._alpha_dot_terms.values())

    def with_cg(self, x_cg_m: float) -> TableAeroModel:
        """A copy with the current CG at ``x_cg_m`` [m, body x, positive forward]."""
        return TableAeroModel(
            s_ref_m2=self.s_ref_m2,
            b_ref_m=self.b_ref_m,
            c_ref_m=self.c_ref_m,
            x_ref_m=self.x_ref_m,
            terms=self.terms,
            x_cg_m=x_cg_m,
            out_of_range=self.out_of_range,
        )

    def tables(self) -> list[Table]:
        """Every distinct table the terms use."""
        seen: dict[int, Table] = {}
        for terms in self.terms.values():
            for t in terms:
                if t.table is not None:
                    seen.setdefault(id(t.table), t.table)
        return list(seen.values())

    def _span(self, axes: tuple[str, ...]) -> tuple[float, float] | None:
        lo, hi = -math.inf, math.inf
        found = False
        for tab in self.tables():
            for a, bp in zip(tab.axes, tab.breakpoints, strict=True):
                if a in axes:
                    found = True
                    if a == "abs_beta":
                        lo, hi = max(lo, -float(bp[-1])), min(hi, float(bp[-1]))
                    else:
                        lo, hi = max(lo, float(bp[0])), min(hi, float(bp[-1]))
        return (lo, hi) if found else None

    def _table_range(self) -> ValidityRange:
        """α, β, Mach span of the tables (an axis no table uses: ±π in α, ±π/2 in β, Mach 0–10)."""
        alpha = self._span(("alpha",)) or (-math.pi, math.pi)
        beta = self._span(("beta", "abs_beta")) or (-math.pi / 2, math.pi / 2)
        mach = self._span(("mach",)) or (0.0, 10.0)
        return ValidityRange(alpha[0], alpha[1], beta[0], beta[1], max(mach[0], 0.0), mach[1])

    def range_violations(self, air: AirData, controls: npt.NDArray[np.float64]) -> list[str]:
        """Text of every table axis whose input lies outside its breakpoints (deflections
        included); what the model does there is ``out_of_range``."""
        inputs = self._inputs(air, controls)
        out = []
        for tab in self.tables():
            for a, bp in zip(tab.axes, tab.breakpoints, strict=True):
                x = inputs[a]
                if not float(bp[0]) <= x <= float(bp[-1]):
                    scale = 1.0 if a in ("mach", "altitude") else 180.0 / math.pi
                    unit = {"mach": "", "altitude": " m"}.get(a, " deg")
                    out.append(
                        f"table {tab.name}: {a} {x * scale:.3g}{unit} outside "
                        f"[{bp[0] * scale:.3g}, {bp[-1] * scale:.3g}]{unit} ({self.out_of_range})"
                    )
        return out

    @staticmethod
    def _inputs(air: AirData, controls: npt.NDArray[np.float64]) -> dict[str, float]:
        beta = float(air.beta_rad)
        return {
            "alpha": float(air.alpha_rad),
            "beta": beta,
            "abs_beta": abs(beta),
            "mach": float(air.mach),
            "elevator": float(controls[ELEVATOR]),
            "aileron": float(controls[AILERON]),
            "rudder": float(controls[RUDDER]),
            "altitude": float(air.altitude_m),
        }

    def coefficients(
        self,
        air: AirData,
        omega_frd_radps: npt.NDArray[np.float64],
        controls: npt.NDArray[np.float64],
    ) -> tuple[float, float, float, float, float, float]:
        """(C_X, C_Y, C_Z, C_l, C_m, C_n) [-] in body axes, moments about the **current CG**."""
        inputs = self._inputs(air, controls)
        v = float(air.airspeed_mps)
        k_b = self.b_ref_m / (2.0 * v) if v > 1e-6 else 0.0
        k_c = self.c_ref_m / (2.0 * v) if v > 1e-6 else 0.0
        factors = dict(inputs)
        beta = inputs["beta"]
        factors["sign_beta"] = 1.0 if beta >= 0.0 else -1.0
        factors["one_minus_beta_sq"] = 1.0 - beta * beta
        factors["p_hat"] = float(omega_frd_radps[0]) * k_b
        factors["q_hat"] = float(omega_frd_radps[1]) * k_c
        factors["r_hat"] = float(omega_frd_radps[2]) * k_b
        clamp = self.out_of_range == "clamp"
        c = []
        for name in COEFFICIENTS:
            total = 0.0
            for term in self._static_terms[name]:
                value = term.gain
                if term.table is not None:
                    value *= term.table.evaluate(inputs, clamp)
                for f in term.factors:
                    value *= factors[f]
                total += value
            c.append(total)
        cx, cy, cz, cl, cm, cn = c
        d = self.x_ref_m - self.x_cg_m  # reference point ahead of the CG [m]
        cm += -d / self.c_ref_m * cz
        cn += d / self.b_ref_m * cy
        return cx, cy, cz, cl, cm, cn

    def alpha_dot_sensitivity(
        self, air: AirData
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """``(dforce_frd (3,) [N s/rad], dmoment_frd (3,) [N m s/rad])``: force and moment about
        the current CG per unit α̇ [rad/s] from the α̇ terms (zeros without any).

        ∂C_i/∂α̇ = c̄/(2V) Σ gain · T(air data) · Π (other factors) over the α̇ terms of C_i, then
        the CG transfer and q̄ S (b, c̄, b) as :meth:`forces_moments_frd`; 0 at V = 0.  The
        compiled kernel (:func:`flight_sim.fixed_wing_table.tab_plant_rhs_py`) does the same
        operations in the same order."""
        v = float(air.airspeed_mps)
        k_c = self.c_ref_m / (2.0 * v) if v > 1e-6 else 0.0
        inputs = self._inputs(air, _NO_CONTROLS)
        factors = dict(inputs)
        beta = inputs["beta"]
        factors["sign_beta"] = 1.0 if beta >= 0.0 else -1.0
        factors["one_minus_beta_sq"] = 1.0 - beta * beta
        clamp = self.out_of_range == "clamp"
        s = []
        for name in COEFFICIENTS:
            total = 0.0
            for term in self._alpha_dot_terms[name]:
                value = term.gain
                if term.table is not None:
                    value *= term.table.evaluate(inputs, clamp)
                for f in term.factors:
                    if f != ALPHA_DOT_FACTOR:
                        value *= factors[f]
                total += value
            s.append(total * k_c)
        dcx, dcy, dcz, dcl, dcm, dcn = s
        d = self.x_ref_m - self.x_cg_m
        dcm += -d / self.c_ref_m * dcz
        dcn += d / self.b_ref_m * dcy
        qs = float(air.qbar_pa) * self.s_ref_m2
        return (
            np.array([qs * dcx, qs * dcy, qs * dcz]),
            np.array([qs * self.b_ref_m * dcl, qs * self.c_ref_m * dcm, qs * self.b_ref_m * dcn]),
        )

    def forces_moments_frd(
        self,
        air: AirData,
        omega_frd_radps: npt.NDArray[np.float64],
        controls: npt.NDArray[np.float64],
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """Aerodynamic force [N] and moment about the current CG [N m], both FRD, at α̇ = 0 (the
        plant adds the α̇ terms: :meth:`alpha_dot_sensitivity`; module docstring)."""
        cx, cy, cz, cl, cm, cn = self.coefficients(air, omega_frd_radps, controls)
        qs = float(air.qbar_pa) * self.s_ref_m2
        force = np.array([qs * cx, qs * cy, qs * cz])
        moment = np.array([qs * self.b_ref_m * cl, qs * self.c_ref_m * cm, qs * self.b_ref_m * cn])
        return force, moment


# ------------------------------------------------------------------------------- vehicle file
def _number_list(r: ConfigReader, key: str) -> npt.NDArray[np.float64]:
    value = r.raw(key)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise r.error(key, f"must be a list of numbers, got {value!r}") from None
    if arr.ndim != 1 or not np.all(np.isfinite(arr)):
        raise r.error(key, "must be a flat list of finite numbers")
    return arr


def _load_table(name: str, r: ConfigReader) -> Table:
    axes_raw = r.raw("axes")
    if not isinstance(axes_raw, list) or not all(isinstance(a, str) for a in axes_raw):
        raise r.error(
            "axes", f"must be a list of axis keys (e.g. [alpha_deg, mach]), got {axes_raw!r}"
        )
    axes, breakpoints = [], []
    for key in axes_raw:
        base = _INPUT_OF_KEY.get(key)
        if base is None:
            raise r.error(
                "axes", f"unknown axis key {key!r} (one of {', '.join(AXIS_KEYS.values())})"
            )
        bp = _number_list(r, key)
        axes.append(base)
        breakpoints.append(np.radians(bp) if key.endswith("_deg") else bp)
    values_raw = r.raw("values")
    try:
        values = np.asarray(values_raw, dtype=float)
    except (TypeError, ValueError):
        raise r.error("values", "must be a (nested) list of numbers, one level per axis") from None
    r.raw("source", "")  # citation text, kept in the file
    r.finish()
    try:
        return Table(name, tuple(axes), tuple(breakpoints), values)
    except ValueError as exc:
        raise r.error(None, str(exc)) from None


def load(reader: ConfigReader) -> TableAeroModel:
    """Build a :class:`TableAeroModel` from the ``aero`` section of a vehicle file
    (``model: table``; example and key reference: ``config/vehicles/f16.yaml``, docs/f16.md).

    Keys: ``s_ref_m2``, ``b_ref_m``, ``c_ref_m``, ``x_ref_m``, optional ``x_cg_m``,
    ``out_of_range`` (declared in :data:`flight_sim.vehicle_declarations.TABLE_AERO`);
    ``tables`` {name: {``axes``: [``alpha_deg``, ``elevator_deg``, ...], one breakpoint list per
    axis key, ``values`` (nested, first index = first axis), optional ``source``}};
    ``coefficients`` {cx|cy|cz|cl|cm|cn: list of terms {``table`` (name, optional), ``factors``
    (list, optional), ``gain`` (optional, default 1)}}.  Unknown keys and unused tables are
    refused; every error names file and key.
    """
    reader.string("model", choices=("table",))
    group = vd.TABLE_AERO
    kw = {s.name: vd.read(s, reader) for s in group if s.name != "x_cg_m"}
    kw["x_cg_m"] = vd.read(group["x_cg_m"], reader, None)
    tables_r = reader.section("tables")
    tables = {name: _load_table(name, tables_r.section(name)) for name in list(tables_r.data)}
    tables_r.finish()
    coef_r = reader.section("coefficients")
    terms: dict[str, tuple[Term, ...]] = {}
    used: set[str] = set()
    for cname in list(coef_r.data):
        if cname not in COEFFICIENTS:
            raise coef_r.error(cname, f"unknown coefficient (one of {', '.join(COEFFICIENTS)})")
        raw = coef_r.raw(cname)
        if not isinstance(raw, list):
            raise coef_r.error(cname, "must be a list of terms {table, factors, gain}")
        out = []
        for i, item in enumerate(raw):
            tr = ConfigReader(item, reader.file, coef_r.key(f"{cname}[{i}]"))
            tname = tr.raw("table", None)
            if tname is not None and tname not in tables:
                raise tr.error("table", f"no table named {tname!r} under tables")
            factors = tr.raw("factors", [])
            if not isinstance(factors, list) or any(f not in FACTORS for f in factors):
                raise tr.error("factors", f"must be a list of {', '.join(FACTORS)}")
            gain = tr.number("gain", 1.0)
            tr.finish()
            if tname is not None:
                used.add(tname)
            out.append(Term(None if tname is None else tables[tname], tuple(factors), gain))
        terms[cname] = tuple(out)
    coef_r.finish()
    unused = sorted(set(tables) - used)
    if unused:
        raise tables_r.error(unused[0], "table is not used by any coefficient")
    reader.finish()
    try:
        return TableAeroModel(terms=terms, **kw)
    except ValueError as exc:
        raise reader.error(None, str(exc)) from None
