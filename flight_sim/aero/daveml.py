"""A reader and evaluator of DAVE-ML 2.0 function files (``DAVEfunc``).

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
  ``neither`` (the default) / ``min`` / ``max`` / ``both`` says past which end of the breakpoints the
  table is extrapolated linearly instead of held at its end value; ``interpolate`` ``linear`` only);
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

Size: ~420 lines: the MathML operator table, the gridded-table interpolation and the check-case
reader belong to one format and are read together.
"""

from __future__ import annotations

import bisect
import math
import operator
import xml.etree.ElementTree as ET
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import reduce
from pathlib import Path

import numpy as np

MATHML = "{http://www.w3.org/1998/Math/MathML}"

Env = dict[str, float]
Expr = Callable[[Env], float]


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

    def __call__(self, values: Sequence[float]) -> float:
        """Multilinear interpolation at the input ``values`` (limited and held or extrapolated at
        the ends as the inputs say)."""
        base = 0
        axes: list[tuple[int, float]] = []  # (stride, fraction) of the axes that interpolate
        for spec, bps, stride, v in zip(
            self.inputs, self.breakpoints, self._strides, values, strict=True
        ):
            if spec.min_value is not None and v < spec.min_value:
                v = spec.min_value
            if spec.max_value is not None and v > spec.max_value:
                v = spec.max_value
            n = len(bps)
            if n == 1:
                continue
            if v <= bps[0] and not spec.extrapolate_low:
                v = bps[0]
            elif v >= bps[-1] and not spec.extrapolate_high:
                v = bps[-1]
            i = min(max(bisect.bisect_right(bps, v) - 1, 0), n - 2)
            base += i * stride
            axes.append((stride, (v - bps[i]) / (bps[i + 1] - bps[i])))
        flat = self._flat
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


def _bool(x: float) -> float:
    return 1.0 if x else 0.0


def _nary(fn: Callable[[float, float], float]) -> Callable[[list[float]], float]:
    return lambda a: reduce(fn, a)


def _minus(a: list[float]) -> float:
    return -a[0] if len(a) == 1 else a[0] - a[1]


def _relation(fn: Callable[[float, float], bool]) -> Callable[[list[float]], float]:
    return lambda a: _bool(all(fn(a[i], a[i + 1]) for i in range(len(a) - 1)))


#: MathML-2 content operators (element name -> function of the evaluated arguments)
OPERATORS: dict[str, Callable[[list[float]], float]] = {
    "plus": lambda a: math.fsum(a) if len(a) > 2 else (a[0] + a[1] if len(a) == 2 else a[0]),
    "minus": _minus,
    "times": _nary(operator.mul),
    "divide": lambda a: a[0] / a[1],
    "power": lambda a: a[0] ** a[1],
    "abs": lambda a: abs(a[0]),
    "sin": lambda a: math.sin(a[0]),
    "cos": lambda a: math.cos(a[0]),
    "tan": lambda a: math.tan(a[0]),
    "arcsin": lambda a: math.asin(a[0]),
    "arccos": lambda a: math.acos(a[0]),
    "arctan": lambda a: math.atan(a[0]),
    "sinh": lambda a: math.sinh(a[0]),
    "cosh": lambda a: math.cosh(a[0]),
    "tanh": lambda a: math.tanh(a[0]),
    "exp": lambda a: math.exp(a[0]),
    "ln": lambda a: math.log(a[0]),
    "floor": lambda a: float(math.floor(a[0])),
    "ceiling": lambda a: float(math.ceil(a[0])),
    "min": lambda a: min(a),
    "max": lambda a: max(a),
    "rem": lambda a: math.fmod(a[0], a[1]),
    "quotient": lambda a: float(math.trunc(a[0] / a[1])),
    "lt": _relation(operator.lt),
    "leq": _relation(operator.le),
    "gt": _relation(operator.gt),
    "geq": _relation(operator.ge),
    "eq": _relation(operator.eq),
    "neq": lambda a: _bool(a[0] != a[1]),
    "and": lambda a: _bool(all(a)),
    "or": lambda a: _bool(any(a)),
    "xor": lambda a: _bool(sum(1 for v in a if v) % 2 == 1),
    "not": lambda a: _bool(not a[0]),
}
CONSTANTS = {"pi": math.pi, "exponentiale": math.e, "true": 1.0, "false": 0.0}


class _MathCompiler:
    """MathML-2 content -> closure ``f(env) -> float``; collects the ``ci`` names it reads."""

    def __init__(self, where: str) -> None:
        self.where = where
        self.reads: set[str] = set()

    def fail(self, what: str) -> DaveMLError:
        return DaveMLError(f"{self.where}: {what}")

    def compile(self, e: ET.Element) -> Expr:
        tag = _local(e.tag)
        if tag == "ci":
            name = (e.text or "").strip()
            self.reads.add(name)
            return lambda env: env[name]
        if tag == "cn":
            return self._number(e)
        if tag in CONSTANTS:
            value = CONSTANTS[tag]
            return lambda env: value
        if tag == "piecewise":
            return self._piecewise(e)
        if tag == "apply":
            return self._apply(e)
        if tag == "semantics" and len(e):
            return self.compile(e[0])
        raise self.fail(f"MathML element <{tag}> is not supported")

    def _number(self, e: ET.Element) -> Expr:
        kind = e.get("type", "real")
        try:
            if kind == "e-notation":
                exponent = _child(e, "sep")
                mantissa = float((e.text or "").strip())
                power = float(((exponent.tail if exponent is not None else "") or "0").strip())
                value = mantissa * 10.0**power
            elif kind in ("real", "integer", "double"):
                value = float((e.text or "").strip())
            else:
                raise self.fail(f"<cn type={kind!r}> is not supported")
        except ValueError:
            raise self.fail(f"<cn> {e.text!r} is not a number") from None
        return lambda env: value

    def _piecewise(self, e: ET.Element) -> Expr:
        pieces: list[tuple[Expr, Expr]] = []
        otherwise: Expr | None = None
        for c in e:
            tag = _local(c.tag)
            if tag == "piece" and len(c) == 2:
                pieces.append((self.compile(c[0]), self.compile(c[1])))
            elif tag == "otherwise" and len(c) == 1:
                otherwise = self.compile(c[0])
            else:
                raise self.fail(f"<piecewise> holds <{tag}> with {len(c)} children")
        fallback = otherwise

        def piecewise(env: Env) -> float:
            for value, cond in pieces:
                if cond(env):
                    return value(env)
            if fallback is None:
                raise DaveMLError(f"{self.where}: no piece applies and no <otherwise>")
            return fallback(env)

        return piecewise

    def _apply(self, e: ET.Element) -> Expr:
        if not len(e):
            raise self.fail("empty <apply>")
        head, rest = e[0], list(e[1:])
        tag = _local(head.tag)
        if tag == "piecewise" and not rest:  # <apply><piecewise/></apply> as some files write it
            return self._piecewise(head)
        if tag == "csymbol":
            name = (head.text or "").strip()
            if name != "atan2" and not (head.get("definitionURL") or "").endswith("#atan2"):
                raise self.fail(f"csymbol {name!r} is not supported")
            fn: Callable[[list[float]], float] = lambda a: math.atan2(a[0], a[1])  # noqa: E731
        elif tag in ("log", "root"):
            qualifier = [c for c in rest if _local(c.tag) in ("logbase", "degree")]
            rest = [c for c in rest if c not in qualifier]
            base = self.compile(qualifier[0][0])({}) if qualifier else (10.0 if tag == "log" else 2)
            fn = (lambda a: math.log(a[0], base)) if tag == "log" else (lambda a: a[0] ** (1 / base))
        elif tag in OPERATORS:
            fn = OPERATORS[tag]
        else:
            raise self.fail(f"MathML operator <{tag}> is not supported")
        args = [self.compile(c) for c in rest]
        if not args:
            raise self.fail(f"<{tag}> without arguments")
        if len(args) == 1:
            a0 = args[0]
            return lambda env: fn([a0(env)])
        if len(args) == 2:
            a0, a1 = args
            return lambda env: fn([a0(env), a1(env)])
        return lambda env: fn([a(env) for a in args])


@dataclass
class DaveModel:
    """A DAVE-ML model: variables, functions, check cases (read by :func:`load`)."""

    source: str
    variables: dict[str, VariableDef]
    calculations: dict[str, tuple[Expr, frozenset[str]]]
    functions: dict[str, GriddedFunction]
    check_cases: list[StaticShot]
    order: list[str] = field(default_factory=list)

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
        ``outputs`` (varIDs); every other input keeps its ``initialValue``."""
        for vid in (*inputs, *outputs):
            if vid not in self.variables:
                raise DaveMLError(f"{self.source}: no variable with varID {vid!r}")
        given = tuple(inputs)
        steps: list[tuple[str, Callable[[Env], float] | None, float | None, float | None]] = []
        constants: Env = {}
        for vid in self.order:
            v = self.variables[vid]
            if vid in given:
                steps.append((vid, None, v.min_value, v.max_value))
                continue
            if vid in self.calculations:
                fn: Callable[[Env], float] = self.calculations[vid][0]
            elif vid in self.functions:
                f = self.functions[vid]
                names = tuple(i.var_id for i in f.inputs)
                fn = lambda env, f=f, names=names: f([env[n] for n in names])  # noqa: E731
            elif v.initial_value is not None:
                constants[vid] = _limit(v.initial_value, v.min_value, v.max_value)
                continue
            else:
                fn = _undefined(self.source, vid)
            steps.append((vid, fn, v.min_value, v.max_value))
        out_ids = tuple(outputs)

        def evaluate(values: Sequence[float]) -> list[float]:
            if len(values) != len(given):
                raise DaveMLError(f"{self.source}: {len(given)} inputs expected, got {len(values)}")
            env = dict(constants)
            env.update(zip(given, (float(v) for v in values), strict=True))
            for vid, fn, lo, hi in steps:
                value = env[vid] if fn is None else fn(env)
                if lo is not None and value < lo:
                    value = lo
                if hi is not None and value > hi:
                    value = hi
                env[vid] = value
            return [env[o] for o in out_ids]

        return evaluate

    def evaluate(self, inputs: Mapping[str, float]) -> dict[str, float]:
        """Every variable's value for the given inputs (by varID)."""
        names = list(inputs)
        values = self.evaluator(names, self.order)([inputs[n] for n in names])
        return dict(zip(self.order, values, strict=True))


def _limit(v: float, lo: float | None, hi: float | None) -> float:
    if lo is not None and v < lo:
        return lo
    if hi is not None and v > hi:
        return hi
    return v


def _undefined(source: str, vid: str) -> Callable[[Env], float]:
    def fail(env: Env) -> float:
        raise DaveMLError(f"{source}: variable {vid!r} has no value (no input, initialValue, "
                          "calculation or function)")  # fmt: skip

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
    calculations: dict[str, tuple[Expr, frozenset[str]]] = {}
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
            mc = _MathCompiler(where)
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
    model = DaveModel(source, variables, calculations, functions, [])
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
        raise DaveMLError(f"{where}: needs independentVarRef, dependentVarRef and functionDefn "
                          "(simple independentVarPts tables are not supported)")  # fmt: skip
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
        raise DaveMLError(f"{where}: dataTable has {data.size} values, breakpoints need "
                          f"{math.prod(shape)} {shape}")  # fmt: skip
    return GriddedFunction(name, tuple(inputs), dep.get("varID", ""), tuple(bps),
                           np.ascontiguousarray(data.reshape(shape)))  # fmt: skip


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
