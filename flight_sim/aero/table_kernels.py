"""Compiled table lookup: the multilinear interpolation and the coefficient build-up of
:class:`flight_sim.aero.table_model.TableAeroModel` as scalar numba kernels over packed arrays.

One algorithm, two copies that must agree: the Python path (``Table.evaluate``,
``TableAeroModel.coefficients``) and these kernels do the same floating-point operations in the
same order (the interval search is Python's ``bisect_right``, the corners are summed in the order
of ``itertools.product((0, 1), repeat=n)``, each weight is built as ``w *= t`` or ``w *= 1 − t``
dimension by dimension, each term as ``gain · table · factor …`` left to right), so with numba's
strict floating point (no ``fastmath``, :mod:`flight_sim.jit`) the results agree to the last bit
on the machines we run; ``test/unit/test_f16_compiled.py`` checks them against each other to 1e-15
relative.

Packing (:func:`pack_tables`, :func:`pack_terms`): tables go into one float array of breakpoints
and one of values plus an int row per table (:data:`TI_COLS` columns: number of axes, clamp flag,
input index of each axis (:data:`flight_sim.aero.table_model.INPUTS` order), breakpoint offset and
count per axis, value offset, stride per axis); terms into an int row each (:data:`TERM_COLS`:
coefficient index, table index or −1, number of factors, factor indices
(:data:`flight_sim.aero.table_model.FACTORS` order)) and a float gain.  Up to
:data:`MAX_FACTORS` factors per term (the F-16 uses one).  An α̇ term (factor ``alpha_dot_hat``)
is packed under coefficient index 6 + i, its α̇ factor dropped: :func:`term_sums_py` from 0 gives
the coefficients at α̇ = 0, from 6 the sums ∂C_i/∂α̇ · 2V/c̄
(:meth:`~flight_sim.aero.table_model.TableAeroModel.alpha_dot_sensitivity`).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from flight_sim.aero.table_model import (
    ALPHA_DOT_FACTOR,
    COEFFICIENTS,
    FACTORS,
    INPUTS,
    Table,
    TableAeroModel,
)
from flight_sim.jit import jit

_F64 = npt.NDArray[np.float64]
_I64 = npt.NDArray[np.int64]

#: Columns of a packed axis row: input index (:data:`INPUTS` order), breakpoint offset, count,
#: clamp flag.
AX_INPUT, AX_BPOFF, AX_N, AX_CLAMP = range(4)
AX_COLS = 4
#: Columns of a packed table row: number of axes, axis index per dimension, stride per
#: dimension, value offset.
TI_NDIM, TI_AXIS, TI_STRIDE, TI_VALOFF = 0, 1, 4, 7
TI_COLS = 8
#: Columns of a packed term row.
TM_COEF, TM_TABLE, TM_NF, TM_F = 0, 1, 2, 3
MAX_FACTORS = 4
TERM_COLS = TM_F + MAX_FACTORS
#: Sizes of the input and factor vectors the kernels read.
N_INPUTS = len(INPUTS)
N_FACTORS = len(FACTORS)


#: Header of the packed int array: counts, then offsets of the axis, table and term rows (in
#: the int array) and of the breakpoints, values and gains (in the float array).
H_NAX, H_NTAB, H_NTERM, H_AROWS, H_TROWS, H_MROWS, H_BP, H_VAL, H_GAIN = range(9)
#: Then the index of the first term of each of the six coefficients, of their six α̇ sums, and
#: the end (13 entries).
H_CSTART = 9
N_HEADER = H_CSTART + 13


def pack(
    tables: list[Table],
    clamp: list[bool],
    model: TableAeroModel,
    int_base: int = 0,
    float_base: int = 0,
) -> tuple[_I64, _F64]:
    """``(ints, floats)``: the packed ``tables`` (``clamp[i]``: hold the edge outside table i's
    breakpoints) and the ``model``'s terms (module docstring).  The int part starts with the
    :data:`N_HEADER` header; offsets count from ``int_base`` / ``float_base``, where the caller
    places the two parts in its own arrays.  Raises ValueError for a term with more than
    :data:`MAX_FACTORS` factors.

    Axes with the same input, breakpoints and rule are packed once: the kernels find their cell
    once per evaluation for every table that uses them (the F-16's 30 tables have 6 axes)."""
    axis_rows: list[list[int]] = []
    axis_key: dict[tuple[int, bool, tuple[float, ...]], int] = {}
    rows = np.zeros((len(tables), TI_COLS), dtype=np.int64)
    bps: list[float] = []
    vals: list[float] = []
    for i, (tab, cl) in enumerate(zip(tables, clamp, strict=True)):
        rows[i, TI_NDIM] = len(tab.axes)
        for d, (axis, bp) in enumerate(zip(tab.axes, tab.breakpoints, strict=True)):
            key = (INPUTS.index(axis), bool(cl), tuple(float(b) for b in bp))
            if key not in axis_key:
                axis_key[key] = len(axis_rows)
                axis_rows.append([key[0], len(bps), bp.size, 1 if cl else 0])
                bps.extend(key[2])
            rows[i, TI_AXIS + d] = axis_key[key]
            rows[i, TI_STRIDE + d] = tab.strides[d]
        rows[i, TI_VALOFF] = len(vals)
        vals.extend(tab.flat_values)
    index = {id(t): i for i, t in enumerate(tables)}
    terms: list[list[int]] = []
    gains: list[float] = []
    for alpha_dot in (False, True):  # the α̇ sums after the six coefficients
        for c, name in enumerate(COEFFICIENTS):
            for term in model.terms[name]:
                if (ALPHA_DOT_FACTOR in term.factors) != alpha_dot:
                    continue
                factors = [f for f in term.factors if f != ALPHA_DOT_FACTOR]
                if len(factors) > MAX_FACTORS:
                    raise ValueError(
                        f"coefficient {name}: a term with {len(factors)} factors (the compiled "
                        f"path takes up to {MAX_FACTORS})"
                    )
                row = [c + 6 * alpha_dot, -1 if term.table is None else index[id(term.table)]]
                row += [len(factors)] + [FACTORS.index(f) for f in factors]
                row += [0] * (TERM_COLS - len(row))
                terms.append(row)
                gains.append(term.gain)
    axes = np.array(axis_rows, dtype=np.int64).reshape(-1, AX_COLS)
    # breakpoint and value offsets absolute in the float array
    axes[:, AX_BPOFF] += float_base
    rows[:, TI_VALOFF] += float_base + len(bps)
    head = np.zeros(N_HEADER, dtype=np.int64)
    head[H_NAX], head[H_NTAB], head[H_NTERM] = len(axis_rows), len(tables), len(terms)
    head[H_AROWS] = int_base + N_HEADER
    head[H_TROWS] = head[H_AROWS] + axes.size
    head[H_MROWS] = head[H_TROWS] + rows.size
    head[H_BP] = float_base
    head[H_VAL] = float_base + len(bps)
    head[H_GAIN] = float_base + len(bps) + len(vals)
    coef_of = [row[TM_COEF] for row in terms]
    for c in range(13):
        head[H_CSTART + c] = sum(1 for k in coef_of if k < c)
    ints = np.concatenate(
        [head, axes.ravel(), rows.ravel(), np.array(terms, dtype=np.int64).ravel()]
    )
    floats = np.array(bps + vals + gains, dtype=float)
    return ints.astype(np.int64), floats


def bisect_right_py(bp: _F64, off: int, n: int, x: float) -> int:
    """Python's ``bisect.bisect_right(bp[off:off+n], x)`` without the slice."""
    lo = 0
    hi = n
    while lo < hi:
        mid = (lo + hi) // 2
        if x < bp[off + mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


bisect_right = jit(bisect_right_py, inline=True)


def axis_cells_py(ip: _I64, h: int, fp: _F64, inputs: _F64, cells: _F64) -> _F64:
    """For each packed axis a (header at ``ip[h:]``): its interval index i (as a float), the
    fraction t and 1 − t into ``cells[3a : 3a + 3]`` (``table_model._cell_list``: the end interval
    outside the breakpoints, t clamped to [0, 1] with the clamp rule)."""
    o = ip[h + H_AROWS]
    for a in range(ip[h + H_NAX]):
        r = o + a * AX_COLS
        off = ip[r + AX_BPOFF]
        n = ip[r + AX_N]
        x = inputs[ip[r + AX_INPUT]]
        i = bisect_right(fp, off, n, x) - 1
        if i < 0:
            i = 0
        if i > n - 2:
            i = n - 2
        lo = fp[off + i]
        hi = fp[off + i + 1]
        t = (x - lo) / (hi - lo)
        if ip[r + AX_CLAMP] != 0:
            t = min(max(t, 0.0), 1.0)
        cells[3 * a] = i
        cells[3 * a + 1] = t
        cells[3 * a + 2] = 1.0 - t
    return cells


axis_cells = jit(axis_cells_py, inline=True)


def table_eval_py(k: int, ip: _I64, h: int, fp: _F64, cells: _F64) -> float:
    """Multilinear interpolation of packed table ``k`` from the axis cells of
    :func:`axis_cells_py` (:meth:`flight_sim.aero.table_model.Table.evaluate`: the corners summed
    in ``itertools.product`` order, each weight built axis by axis, the same operations)."""
    r = ip[h + H_TROWS] + k * TI_COLS
    nd = ip[r + TI_NDIM]
    voff = ip[r + TI_VALOFF]
    a0 = 3 * ip[r + TI_AXIS]
    i0 = int(cells[a0])
    t0 = cells[a0 + 1]
    u0 = cells[a0 + 2]
    s0 = ip[r + TI_STRIDE]
    if nd == 1:
        return u0 * fp[voff + i0 * s0] + t0 * fp[voff + (i0 + 1) * s0]
    a1 = 3 * ip[r + TI_AXIS + 1]
    i1 = int(cells[a1])
    t1 = cells[a1 + 1]
    u1 = cells[a1 + 2]
    s1 = ip[r + TI_STRIDE + 1]
    b = voff + i0 * s0 + i1 * s1
    if nd == 2:
        total = (u0 * u1) * fp[b]
        total += (u0 * t1) * fp[b + s1]
        total += (t0 * u1) * fp[b + s0]
        total += (t0 * t1) * fp[b + s0 + s1]
        return total
    a2 = 3 * ip[r + TI_AXIS + 2]
    i2 = int(cells[a2])
    t2 = cells[a2 + 1]
    u2 = cells[a2 + 2]
    s2 = ip[r + TI_STRIDE + 2]
    b += i2 * s2
    total = 0.0
    for corner in range(8):
        c0 = corner >> 2
        c1 = (corner >> 1) & 1
        c2 = corner & 1
        w = (t0 if c0 else u0) * (t1 if c1 else u1) * (t2 if c2 else u2)
        total += w * fp[b + c0 * s0 + c1 * s1 + c2 * s2]
    return total


table_eval = jit(table_eval_py, inline=True)


def term_sums_py(
    ip: _I64, h: int, fp: _F64, factors: _F64, cells: _F64, first: int, out: _F64
) -> _F64:
    """Σ gain · table · Π factors of the packed coefficients ``first`` … ``first + 5`` into
    ``out`` (6,) (0: the six coefficients at α̇ = 0, 6: their α̇ sums; module docstring), tables
    from the axis cells of :func:`axis_cells_py`; ``factors`` in :data:`FACTORS` order."""
    o = ip[h + H_MROWS]
    g = ip[h + H_GAIN]
    for c in range(6):
        total = 0.0  # a local sum (in a register), the terms of coefficient c in file order
        for j in range(ip[h + H_CSTART + first + c], ip[h + H_CSTART + first + c + 1]):
            r = o + j * TERM_COLS
            value = fp[g + j]
            k = ip[r + TM_TABLE]
            if k >= 0:
                value *= table_eval(k, ip, h, fp, cells)
            for f in range(ip[r + TM_NF]):
                value *= factors[ip[r + TM_F + f]]
            total += value
        out[c] = total
    return out


term_sums = jit(term_sums_py, inline=True)


def table_coefficients_py(
    ip: _I64, h: int, fp: _F64, factors: _F64, cells: _F64, coef_out: _F64
) -> _F64:
    """The six body-axis coefficients (C_X, C_Y, C_Z, C_l, C_m, C_n) about the moment reference
    point at α̇ = 0 into ``coef_out`` (6,) (:meth:`TableAeroModel.coefficients` before its CG
    transfer): :func:`term_sums_py` from 0."""
    return term_sums(ip, h, fp, factors, cells, 0, coef_out)


table_coefficients = jit(table_coefficients_py)


def model_coefficients(
    model: TableAeroModel, inputs: _F64, factors: _F64
) -> npt.NDArray[np.float64]:
    """C_X … C_n (6,) of ``model`` about its reference point by the compiled kernels, at
    ``inputs`` (:data:`INPUTS` order) and ``factors`` (:data:`FACTORS` order); for tests and
    one-off use (packs the model on every call)."""
    tables = model.tables()
    ints, floats = pack(tables, [model.out_of_range == "clamp"] * len(tables), model)
    cells = np.zeros(3 * int(ints[H_NAX]))
    fl = np.ascontiguousarray(floats)
    ip = np.ascontiguousarray(ints)
    axis_cells(ip, 0, fl, np.asarray(inputs, dtype=float), cells)
    return table_coefficients(ip, 0, fl, np.asarray(factors, dtype=float), cells, np.zeros(6))


def table_value(table: Table, inputs: _F64, clamp: bool = False) -> float:
    """One table by the compiled kernels at ``inputs`` (:data:`INPUTS` order; tests)."""
    dummy = TableAeroModel(s_ref_m2=1.0, b_ref_m=1.0, c_ref_m=1.0, x_ref_m=0.0, terms={})
    ints, floats = pack([table], [clamp], dummy)
    cells = np.zeros(3 * int(ints[H_NAX]))
    fl = np.ascontiguousarray(floats)
    ip = np.ascontiguousarray(ints)
    axis_cells(ip, 0, fl, np.asarray(inputs, dtype=float), cells)
    return float(table_eval(0, ip, 0, fl, cells))
