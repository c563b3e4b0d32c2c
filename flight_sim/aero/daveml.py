"""A reader and evaluator of DAVE-ML 2.0 function files (``DAVEfunc``).

Size: ~630 lines: the MathML-to-Python compiler, the gridded-table interpolation and the check-case
reader belong to one format and are read together.

DAVE-ML (ANSI/AIAA S-119-2011, "Flight Dynamic Model Exchange using XML"; the element reference at
daveml.org) states a model as named variables (``variableDef``), each a constant
(``initialValue``), an input (``isInput``), the output of a table function (``function``:
``independentVarRef`` inputs, a ``griddedTableDef`` over ``breakpointDef`` axes, linear
interpolation) or a MathML-2 content expression (``calculation``).  What is read here:

* ``variableDef`` with ``initialValue``, ``minValue`` / ``maxValue`` (the value is limited to them,
  S-119 §"variableDef"), ``isInput`` / ``isOutput``, ``calculation``;
* ``breakpointDef`` (``bpVals``, comma or space separated);
* ``griddedTableDef`` (``breakpointRefs``: the first ``bpRef`` is the first independent variable;
  ``dataTable`` stored with the *last* breakpoint varying fastest) inside a ``functionDefn`` or at
  top level through ``griddedTableRef``;
* ``function`` with ``independentVarRef`` (``min`` / ``max`` limit the input; ``extrapolate``
  ``neither`` (the default) / ``min`` / ``max`` / ``both`` says past which end of the breakpoints
  the table is extrapolated linearly instead of held at its end value; ``interpolate`` ``linear``
  only);
* MathML-2 content: ``apply`` with ``plus minus times divide power abs sin cos tan arcsin arccos
  arctan sinh cosh tanh exp ln log root floor ceiling min max rem quotient``, the relations ``lt
  leq gt geq eq neq``, ``and or not xor``, ``piecewise`` / ``piece`` / ``otherwise``, ``ci``,
  ``cn`` (``e-notation`` with ``sep``), ``pi`` / ``exponentiale`` / ``true`` / ``false``, and the
  DAVE-ML ``csymbol`` ``atan2`` (``atan2(y, x)``);
* ``checkData`` / ``staticShot`` (``checkInputs``, ``internalValues``, ``checkOutputs`` with
  ``tol``): the file's own check cases, by ``signalName`` (the variable's ``name``) or ``varID``.

Anything else in a calculation or a function (ungridded tables, other interpolations) is refused
with one line naming the file, the variable and the element.  Evaluation is by a plan compiled
once: the variables in dependency order, each a closure over the previous values
(:meth:`DaveModel.evaluator`).
"""

from __future__ import annotations

import bisect
import math
import xml.etree.ElementTree as ET
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import cast

import numpy as np

MATHML = "{http://www.w3.org/1998/Math/MathML}"


class DaveMLError(ValueError):
    """A DAVE-ML file that cannot be read or evaluated (message names file and element)."""


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _children(elem: ET.Element, name: str) -> list[ET.Element]:
    return [c for c in elem if _local(c.tag) == name]


def _child(elem: ET.Element, name: str) -> ET.Element | None:
    found = _children(elem, name)
    return found[0] if found else None


def _numbers(text: str | None, where: str) -> list[float]:
    try:
        return [float(v) for v in (text or "").replace(",", " ").split()]
    except ValueError as exc:
        raise DaveMLError(f"{where}: not a list of numbers ({exc})") from None


@dataclass(frozen=True)
class VariableDef:
    """One ``variableDef``: ``var_id``, ``name``, ``units``; ``initial_value`` (None: none), the
    limits ``min_value`` / ``max_value`` (None: none), ``is_input`` / ``is_output``."""

    var_id: str
    name: str
    units: str
    initial_value: float | None
    min_value: float | None
    max_value: float | None
    is_input: bool
    is_output: bool


@dataclass(frozen=True)
class TableInput:
    """One ``independentVarRef``: the input ``var_id``, its limits and which ends extrapolate."""

    var_id: str
    min_value: float | None
    max_value: float | None
    extrapolate_low: bool
    extrapolate_high: bool


@dataclass(frozen=True)
class GriddedFunction:
    """A ``function`` over a ``griddedTableDef``: inputs, output ``var_id``, breakpoints (one
    sequence per input, ascending) and the data (shape: the breakpoint counts)."""

    name: str
    inputs: tuple[TableInput, ...]
    output: str
    breakpoints: tuple[tuple[float, ...], ...]
    data: np.ndarray
    _flat: list[float] = field(init=False, repr=False, compare=False)
    _strides: list[int] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        # plain lists: this runs in every right-hand side, and numpy's per-element access costs
        # more than the arithmetic
        strides = [s // self.data.itemsize for s in self.data.strides]
        object.__setattr__(self, "_flat", [float(v) for v in self.data.ravel()])
        object.__setattr__(self, "_strides", strides)

    def _axis(self, d: int, v: float) -> tuple[int, float]:
        """(lower breakpoint index, fraction) of input ``d`` at value ``v``."""
        spec, bps = self.inputs[d], self.breakpoints[d]
        if spec.min_value is not None and v < spec.min_value:
            v = spec.min_value
        if spec.max_value is not None and v > spec.max_value:
            v = spec.max_value
        n = len(bps)
        if n == 1:
            return 0, 0.0
        if v <= bps[0] and not spec.extrapolate_low:
            return 0, 0.0
        if v >= bps[-1] and not spec.extrapolate_high:
            return n - 2, 1.0
        i = min(max(bisect.bisect_right(bps, v) - 1, 0), n - 2)
        return i, (v - bps[i]) / (bps[i + 1] - bps[i])

    def __call__(self, values: Sequence[float]) -> float:
        """Multilinear interpolation at the input ``values`` (limited and held or extrapolated at
        the ends as the inputs say)."""
        flat = self._flat
        if len(values) == 1 and len(self.breakpoints[0]) > 1:
            i, f = self._axis(0, values[0])
            return flat[i] + f * (flat[i + 1] - flat[i])
        if len(values) == 2 and len(self.breakpoints[0]) > 1 and len(self.breakpoints[1]) > 1:
            i, f = self._axis(0, values[0])
            j, g = self._axis(1, values[1])
            k = i * self._strides[0] + j
            k2 = k + self._strides[0]
            lo = flat[k] + g * (flat[k + 1] - flat[k])
            hi = flat[k2] + g * (flat[k2 + 1] - flat[k2])
            return lo + f * (hi - lo)
        base = 0
        axes: list[tuple[int, float]] = []  # (stride, fraction) of the axes that interpolate
        for d, (bps, stride) in enumerate(zip(self.breakpoints, self._strides, strict=True)):
            if len(bps) == 1:
                continue
            i, f = self._axis(d, values[d])
            base += i * stride
            axes.append((stride, f))
        total = 0.0
        for corner in range(1 << len(axes)):
            weight = 1.0
            index = base
            for d, (stride, f) in enumerate(axes):
                if corner >> d & 1:
                    weight *= f
                    index += stride
                else:
                    weight *= 1.0 - f
            if weight != 0.0:
                total += weight * flat[index]
        return total


@dataclass(frozen=True)
class StaticShot:
    """One ``staticShot`` check case: inputs and internal values by ``var_id``; outputs by
    ``var_id`` as (value, tolerance)."""

    name: str
    inputs: dict[str, float]
    internal: dict[str, float]
    outputs: dict[str, tuple[float, float]]


#: MathML-2 content operators -> Python source of their application to argument sources
#: (each a parenthesized expression); relations and logic give Python bools, which arithmetic
#: reads as 1 and 0
_FUNCTIONS = {
    "abs": "abs",
    "sin": "_m.sin",
    "cos": "_m.cos",
    "tan": "_m.tan",
    "arcsin": "_m.asin",
    "arccos": "_m.acos",
    "arctan": "_m.atan",
    "sinh": "_m.sinh",
    "cosh": "_m.cosh",
    "tanh": "_m.tanh",
    "exp": "_m.exp",
    "ln": "_m.log",
    "min": "min",
    "max": "max",
    "rem": "_m.fmod",
}
_INFIX = {"plus": " + ", "times": " * ", "and": " and ", "or": " or "}
_RELATIONS = {"lt": " < ", "leq": " <= ", "gt": " > ", "geq": " >= ", "eq": " == ", "neq": " != "}
CONSTANTS = {"pi": math.pi, "exponentiale": math.e, "true": 1.0, "false": 0.0}


def _operator_source(tag: str, a: list[str]) -> str | None:
    """Python source of operator ``tag`` applied to sources ``a``; None when unknown."""
    if tag in _INFIX:
        return "(" + _INFIX[tag].join(a) + ")"
    if tag in _RELATIONS:  # chained: a < b < c
        return "(" + _RELATIONS[tag].join(a) + ")"
    if tag in _FUNCTIONS:
        return f"{_FUNCTIONS[tag]}({', '.join(a)})"
    if tag == "minus":
        return f"(-{a[0]})" if len(a) == 1 else f"({a[0]} - {a[1]})"
    if tag == "divide":
        return f"({a[0]} / {a[1]})"
    if tag == "power":
        return f"({a[0]} ** {a[1]})"
    if tag in ("floor", "ceiling"):
        return f"float(_m.{'floor' if tag == 'floor' else 'ceil'}({a[0]}))"
    if tag == "quotient":
        return f"float(_m.trunc({a[0]} / {a[1]}))"
    if tag == "xor":
        return f"(sum(1 for _x in ({', '.join(a)},) if _x) % 2 == 1)"
    if tag == "not":
        return f"(not {a[0]})"
    return None


class _MathCompiler:
    """MathML-2 content -> a Python expression (source text) over the variables' identifiers
    (``ident(varID)``); collects the ``ci`` names it reads.  Compiled with the other variables
    into one function by :meth:`DaveModel.evaluator` (one straight-line function is what makes the
    evaluation fast enough for a right-hand side)."""

    def __init__(self, where: str, ident: Callable[[str], str]) -> None:
        self.where = where
        self.ident = ident
        self.reads: set[str] = set()

    def fail(self, what: str) -> DaveMLError:
        return DaveMLError(f"{self.where}: {what}")

    def compile(self, e: ET.Element) -> str:
        tag = _local(e.tag)
        if tag == "ci":
            name = (e.text or "").strip()
            self.reads.add(name)
            return self.ident(name)
        if tag == "cn":
            return repr(self._number(e))
        if tag in CONSTANTS:
            return repr(CONSTANTS[tag])
        if tag == "piecewise":
            return self._piecewise(e)
        if tag == "apply":
            return self._apply(e)
        if tag == "semantics" and len(e):
            return self.compile(e[0])
        raise self.fail(f"MathML element <{tag}> is not supported")

    def _number(self, e: ET.Element) -> float:
        kind = e.get("type", "real")
        try:
            if kind == "e-notation":
                exponent = _child(e, "sep")
                mantissa = float((e.text or "").strip())
                power = float(((exponent.tail if exponent is not None else "") or "0").strip())
                return mantissa * 10.0**power
            if kind in ("real", "integer", "double"):
                return float((e.text or "").strip())
        except ValueError:
            raise self.fail(f"<cn> {e.text!r} is not a number") from None
        raise self.fail(f"<cn type={kind!r}> is not supported")

    def _piecewise(self, e: ET.Element) -> str:
        pieces: list[tuple[str, str]] = []
        otherwise = f"_no_piece({self.where!r})"
        for c in e:
            tag = _local(c.tag)
            if tag == "piece" and len(c) == 2:
                pieces.append((self.compile(c[0]), self.compile(c[1])))
            elif tag == "otherwise" and len(c) == 1:
                otherwise = self.compile(c[0])
            else:
                raise self.fail(f"<piecewise> holds <{tag}> with {len(c)} children")
        out = otherwise
        for value, cond in reversed(pieces):
            out = f"({value} if {cond} else {out})"
        return out

    def _apply(self, e: ET.Element) -> str:
        if not len(e):
            raise self.fail("empty <apply>")
        head, rest = e[0], list(e[1:])
        tag = _local(head.tag)
        if tag == "piecewise" and not rest:  # <apply><piecewise/></apply> as some files write it
            return self._piecewise(head)
        qualifier = [c for c in rest if _local(c.tag) in ("logbase", "degree")]
        args = [self.compile(c) for c in rest if c not in qualifier]
        if not args:
            raise self.fail(f"<{tag}> without arguments")
        if tag == "csymbol":
            name = (head.text or "").strip()
            if name != "atan2" and not (head.get("definitionURL") or "").endswith("#atan2"):
                raise self.fail(f"csymbol {name!r} is not supported")
            return f"_m.atan2({args[0]}, {args[1]})"
        if tag in ("log", "root"):
            base = (
                self.compile(qualifier[0][0]) if qualifier else ("10.0" if tag == "log" else "2.0")
            )
            return (
                f"_m.log({args[0]}, {base})" if tag == "log" else f"({args[0]} ** (1.0 / {base}))"
            )
        out = _operator_source(tag, args)
        if out is None:
            raise self.fail(f"MathML operator <{tag}> is not supported")
        return out


def _no_piece(where: str) -> float:
    raise DaveMLError(f"{where}: no piece applies and no <otherwise>")


@dataclass
class DaveModel:
    """A DAVE-ML model: variables, functions, check cases (read by :func:`load`)."""

    source: str
    variables: dict[str, VariableDef]
    calculations: dict[str, tuple[str, frozenset[str]]]
    functions: dict[str, GriddedFunction]
    check_cases: list[StaticShot]
    order: list[str] = field(default_factory=list)
    #: varID -> the Python identifier of the variable in the compiled evaluator
    idents: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.order = self._dependency_order()

    def by_name(self, name: str) -> VariableDef:
        """The variable whose ``name`` (or ``varID``) is ``name``; DaveMLError otherwise."""
        if name in self.variables:
            return self.variables[name]
        for v in self.variables.values():
            if v.name == name:
                return v
        raise DaveMLError(f"{self.source}: no variable named {name!r}")

    def _dependency_order(self) -> list[str]:
        deps: dict[str, frozenset[str]] = {}
        for vid in self.variables:
            if vid in self.calculations:
                deps[vid] = self.calculations[vid][1]
            elif vid in self.functions:
                deps[vid] = frozenset(i.var_id for i in self.functions[vid].inputs)
            else:
                deps[vid] = frozenset()
        for vid, ds in deps.items():
            for d in ds:
                if d not in self.variables:
                    raise DaveMLError(f"{self.source}: variable {vid!r} reads undefined {d!r}")
        order: list[str] = []
        state: dict[str, int] = {}

        def visit(vid: str, path: tuple[str, ...]) -> None:
            if state.get(vid) == 2:
                return
            if state.get(vid) == 1:
                raise DaveMLError(f"{self.source}: circular definition {' -> '.join(path)}")
            state[vid] = 1
            for d in sorted(deps[vid]):
                visit(d, (*path, d))
            state[vid] = 2
            order.append(vid)

        for vid in self.variables:
            visit(vid, (vid,))
        return order

    def evaluator(
        self, inputs: Sequence[str], outputs: Sequence[str]
    ) -> Callable[[Sequence[float]], list[float]]:
        """A function of the values of ``inputs`` (varIDs, in this order) returning those of
        ``outputs`` (varIDs); every other input keeps its ``initialValue``.

        The model becomes the source of one Python function (the variables in dependency order,
        each limited to its minValue / maxValue), compiled once.
        """
        for vid in (*inputs, *outputs):
            if vid not in self.variables:
                raise DaveMLError(f"{self.source}: no variable with varID {vid!r}")
        given = tuple(inputs)
        names = {vid: self.idents[vid] for vid in self.variables}
        lines = [
            "def _evaluate(_values):",
            f"    if len(_values) != {len(given)}:",
            f"        raise _Error({self.source!r} + ': {len(given)} inputs expected, got '"
            " + str(len(_values)))",
        ]
        if given:
            lines.append(f"    ({', '.join(names[v] for v in given)},) = _values")
        scope: dict[str, object] = {"_m": math, "_Error": DaveMLError, "_no_piece": _no_piece}
        for vid in self.order:
            v = self.variables[vid]
            x = names[vid]
            if vid in given:
                expr = f"float({x})"
            elif vid in self.calculations:
                expr = self.calculations[vid][0]
            elif vid in self.functions:
                f = self.functions[vid]
                scope[f"_t_{x}"] = f
                expr = f"_t_{x}(({''.join(names[i.var_id] + ', ' for i in f.inputs)}))"
            elif v.initial_value is not None:
                expr = repr(float(v.initial_value))
            else:
                scope[f"_u_{x}"] = _undefined(self.source, vid)
                expr = f"_u_{x}()"
            lines.append(f"    {x} = {expr}")
            if v.min_value is not None:
                lines.append(f"    if {x} < {v.min_value!r}: {x} = {v.min_value!r}")
            if v.max_value is not None:
                lines.append(f"    if {x} > {v.max_value!r}: {x} = {v.max_value!r}")
        lines.append(f"    return [{', '.join(names[o] for o in outputs)}]")
        exec(compile("\n".join(lines), f"<DAVE-ML {self.source}>", "exec"), scope)  # noqa: S102
        return cast(Callable[[Sequence[float]], list[float]], scope["_evaluate"])

    def evaluate(self, inputs: Mapping[str, float]) -> dict[str, float]:
        """Every variable's value for the given inputs (by varID)."""
        names = list(inputs)
        values = self.evaluator(names, self.order)([inputs[n] for n in names])
        return dict(zip(self.order, values, strict=True))


def _undefined(source: str, vid: str) -> Callable[[], float]:
    def fail() -> float:
        raise DaveMLError(
            f"{source}: variable {vid!r} has no value (no input, initialValue, "
            "calculation or function)"
        )

    return fail


def _optional_float(e: ET.Element, key: str, where: str) -> float | None:
    text = e.get(key)
    if text is None or not text.strip():
        return None
    try:
        return float(text)
    except ValueError:
        raise DaveMLError(f"{where}: {key}={text!r} is not a number") from None


def load(path: str | Path) -> DaveModel:
    """Read the DAVE-ML file at ``path``."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise DaveMLError(f"{p}: cannot read ({exc.strerror})") from None
    return parse(text, str(p))


def parse(text: str, source: str = "<string>") -> DaveModel:
    """Read a DAVE-ML document from ``text`` (``source`` names it in messages)."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise DaveMLError(f"{source}: not XML ({exc})") from None
    if _local(root.tag) != "DAVEfunc":
        raise DaveMLError(f"{source}: root element is <{_local(root.tag)}>, not <DAVEfunc>")
    variables: dict[str, VariableDef] = {}
    calculations: dict[str, tuple[str, frozenset[str]]] = {}
    idents: dict[str, str] = {}

    def ident(vid: str) -> str:
        if vid not in idents:
            idents[vid] = f"v{len(idents)}_" + "".join(c if c.isalnum() else "_" for c in vid)
        return idents[vid]

    for e in _children(root, "variableDef"):
        vid = e.get("varID") or ""
        where = f"{source}: variableDef {vid!r}"
        if not vid or vid in variables:
            raise DaveMLError(f"{where}: missing or repeated varID")
        variables[vid] = VariableDef(
            vid,
            e.get("name", vid),
            e.get("units", ""),
            _optional_float(e, "initialValue", where),
            _optional_float(e, "minValue", where),
            _optional_float(e, "maxValue", where),
            _child(e, "isInput") is not None,
            _child(e, "isOutput") is not None,
        )
        calc = _child(e, "calculation")
        if calc is not None:
            math_el = next((c for c in calc if _local(c.tag) == "math"), None)
            if math_el is None or len(math_el) != 1:
                raise DaveMLError(f"{where}: <calculation> needs one <math> with one expression")
            mc = _MathCompiler(where, ident)
            calculations[vid] = (mc.compile(math_el[0]), frozenset(mc.reads))
    breakpoints = {
        e.get("bpID", ""): tuple(_numbers(_child_text(e, "bpVals"), f"{source}: {e.get('bpID')}"))
        for e in _children(root, "breakpointDef")
    }
    tables = {e.get("gtID", ""): e for e in _children(root, "griddedTableDef")}
    functions: dict[str, GriddedFunction] = {}
    for e in _children(root, "function"):
        f = _function(e, source, breakpoints, tables)
        if f.output not in variables:
            raise DaveMLError(f"{source}: function {f.name!r} writes undefined {f.output!r}")
        if f.output in calculations or f.output in functions:
            raise DaveMLError(f"{source}: variable {f.output!r} is defined twice")
        functions[f.output] = f
    for vid in variables:
        ident(vid)
    model = DaveModel(source, variables, calculations, functions, [], idents=idents)
    check = _child(root, "checkData")
    if check is not None:
        model.check_cases = [_static_shot(s, model) for s in _children(check, "staticShot")]
    return model


def _child_text(e: ET.Element, name: str) -> str | None:
    c = _child(e, name)
    return None if c is None else c.text


def _function(
    e: ET.Element,
    source: str,
    breakpoints: Mapping[str, tuple[float, ...]],
    tables: Mapping[str, ET.Element],
) -> GriddedFunction:
    name = e.get("name", "")
    where = f"{source}: function {name!r}"
    inputs = []
    for ref in _children(e, "independentVarRef"):
        interp = ref.get("interpolate", "linear")
        if interp != "linear":
            raise DaveMLError(f"{where}: interpolate={interp!r} is not supported (linear only)")
        extra = ref.get("extrapolate", "neither")
        if extra not in ("neither", "min", "max", "both"):
            raise DaveMLError(f"{where}: extrapolate={extra!r} is not a DAVE-ML value")
        inputs.append(
            TableInput(
                ref.get("varID", ""),
                _optional_float(ref, "min", where),
                _optional_float(ref, "max", where),
                extra in ("min", "both"),
                extra in ("max", "both"),
            )
        )
    dep = _child(e, "dependentVarRef")
    defn = _child(e, "functionDefn")
    if dep is None or defn is None or not inputs:
        raise DaveMLError(
            f"{where}: needs independentVarRef, dependentVarRef and functionDefn "
            "(simple independentVarPts tables are not supported)"
        )
    table = _child(defn, "griddedTableDef")
    if table is None:
        ref_el = _child(defn, "griddedTableRef")
        table = tables.get(ref_el.get("gtID", "")) if ref_el is not None else None
    if table is None:
        raise DaveMLError(f"{where}: no griddedTableDef (ungridded tables are not supported)")
    bp_ids = [b.get("bpID", "") for b in table.iter() if _local(b.tag) == "bpRef"]
    if len(bp_ids) != len(inputs):
        raise DaveMLError(f"{where}: {len(inputs)} inputs but {len(bp_ids)} breakpoint sets")
    bps = []
    for b in bp_ids:
        if b not in breakpoints:
            raise DaveMLError(f"{where}: undefined breakpointDef {b!r}")
        if any(y <= x for x, y in zip(breakpoints[b], breakpoints[b][1:], strict=False)):
            raise DaveMLError(f"{where}: breakpoints {b!r} are not strictly ascending")
        bps.append(breakpoints[b])
    data = np.array(_numbers(_child_text(table, "dataTable"), f"{where}: dataTable"))
    shape = tuple(len(b) for b in bps)
    if data.size != math.prod(shape):
        raise DaveMLError(
            f"{where}: dataTable has {data.size} values, breakpoints need "
            f"{math.prod(shape)} {shape}"
        )
    return GriddedFunction(
        name,
        tuple(inputs),
        dep.get("varID", ""),
        tuple(bps),
        np.ascontiguousarray(data.reshape(shape)),
    )


def _static_shot(e: ET.Element, model: DaveModel) -> StaticShot:
    name = e.get("name", "")

    def signals(section: str) -> list[tuple[str, float, float | None]]:
        block = _child(e, section)
        out: list[tuple[str, float, float | None]] = []
        if block is None:
            return out
        for s in _children(block, "signal"):
            key = (_child_text(s, "varID") or "").strip() or (_child_text(s, "signalName") or "")
            vid = model.by_name(key.strip()).var_id
            where = f"{model.source}: staticShot {name!r} signal {key.strip()!r}"
            value = _numbers(_child_text(s, "signalValue"), where)
            tol = _numbers(_child_text(s, "tol"), where) if _child(s, "tol") is not None else []
            if len(value) != 1:
                raise DaveMLError(f"{where}: one signalValue expected")
            out.append((vid, value[0], tol[0] if tol else None))
        return out

    return StaticShot(
        name,
        {k: v for k, v, _ in signals("checkInputs")},
        {k: v for k, v, _ in signals("internalValues")},
        {k: (v, t if t is not None else 0.0) for k, v, t in signals("checkOutputs")},
    )
