"""Statistics of a campaign's results: pass rates with Clopper–Pearson intervals, percentiles of
each metric, Spearman rank correlation of each metric with each dispersed parameter.

* Clopper–Pearson ("exact") interval for k passes in n runs at confidence 1 − α:
  lower = B(α/2; k, n − k + 1), upper = B(1 − α/2; k + 1, n − k), B the beta quantile
  (Clopper & Pearson, Biometrika 26, 1934; lower = 0 at k = 0, upper = 1 at k = n).  Its coverage
  is at least 1 − α for every true rate.
* Percentiles: ``numpy.percentile`` with linear interpolation (Hyndman & Fan type 7, numpy's
  default) over the finite values; a run whose metric is not finite (a step never settled) counts
  as +inf, so a percentile that reaches it is reported as inf.
* Spearman's ρ: ``scipy.stats.spearmanr`` over the runs with a finite metric (average ranks for
  ties); None when fewer than 3 runs or a constant column.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy import stats

PERCENTILES = (50.0, 95.0, 99.0)


@dataclass(frozen=True)
class PassRate:
    """k passes of n runs, the estimate k/n and its two-sided Clopper–Pearson interval."""

    passes: int
    runs: int
    rate: float
    lower: float
    upper: float
    confidence: float


def clopper_pearson(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Two-sided Clopper–Pearson interval (lower, upper) of a binomial proportion (module
    docstring)."""
    if not (0 <= k <= n and n >= 1):
        raise ValueError(f"need 0 <= k <= n and n >= 1, got k={k}, n={n}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")
    alpha = 1.0 - confidence
    lower = 0.0 if k == 0 else float(stats.beta.ppf(alpha / 2.0, k, n - k + 1))
    upper = 1.0 if k == n else float(stats.beta.ppf(1.0 - alpha / 2.0, k + 1, n - k))
    return lower, upper


def pass_rate(passed: Sequence[bool], confidence: float = 0.95) -> PassRate:
    """:class:`PassRate` of a sequence of pass/fail outcomes."""
    n = len(passed)
    k = int(sum(bool(p) for p in passed))
    lo, hi = clopper_pearson(k, n, confidence)
    return PassRate(k, n, k / n, lo, hi, confidence)


def percentiles(values: Iterable[float | None]) -> dict[str, float]:
    """P50, P95, P99 and max of ``values`` (None / nan = not finite: counted as +inf)."""
    v = np.array([math.inf if x is None or not math.isfinite(x) else x for x in values], float)
    if v.size == 0:
        return {k: math.nan for k in ("p50", "p95", "p99", "max")}
    finite = np.isfinite(v)
    out = {}
    for p in PERCENTILES:
        if finite.all():
            out[f"p{p:g}"] = float(np.percentile(v, p))
        else:
            # linear interpolation with +inf: any percentile whose bracket reaches an inf is inf
            s = np.sort(v)
            h = (v.size - 1) * p / 100.0
            lo, hi = int(math.floor(h)), int(math.ceil(h))
            out[f"p{p:g}"] = (
                float(s[lo] + (h - lo) * (s[hi] - s[lo])) if np.isfinite(s[hi]) else math.inf
            )
    out["max"] = float(v.max())
    return out


def spearman(x: Sequence[float], y: Sequence[float | None]) -> float | None:
    """Spearman's ρ of ``y`` against ``x`` over the pairs with a finite ``y`` (module
    docstring)."""
    pairs = [(a, b) for a, b in zip(x, y, strict=True) if b is not None and math.isfinite(b)]
    if len(pairs) < 3:
        return None
    xa = np.array([p[0] for p in pairs])
    ya = np.array([p[1] for p in pairs])
    if np.all(xa == xa[0]) or np.all(ya == ya[0]):
        return None
    return float(stats.spearmanr(xa, ya).statistic)


def summarize(
    rows: Sequence[Mapping[str, Any]], parameters: Sequence[str], confidence: float = 0.95
) -> dict[str, Any]:
    """The statistics of a campaign's result rows (:func:`flight_apps.campaign.apply.result_row`).

    Returns ``{"runs", "passed": PassRate (every criterion, no halt, no error), "errors",
    "criteria": {criterion: PassRate}, "metrics": {criterion.metric: {"unit", "limit",
    "percentiles", "spearman": {parameter: ρ}}}}``; a criterion passes in a run when none of its
    evaluated metrics failed and the run neither halted nor failed to start.
    """
    rows = sorted(rows, key=lambda r: r["run"])
    out: dict[str, Any] = {"runs": len(rows), "confidence": confidence}
    if not rows:
        return out
    out["passed"] = pass_rate([r["passed"] for r in rows], confidence)
    out["errors"] = sum(1 for r in rows if r["error"])
    out["halted"] = sum(1 for r in rows if r["halted"])
    keys: list[str] = []
    for r in rows:
        for k in r["metrics"]:
            if k not in keys:
                keys.append(k)
    criteria: dict[str, list[bool]] = {}
    for k in keys:
        criteria.setdefault(k.split(".", 1)[0], [])
    for r in rows:
        bad_run = bool(r["error"] or r["halted"])
        for c in criteria:
            mets = [m for k, m in r["metrics"].items() if k.split(".", 1)[0] == c]
            ok = not bad_run and bool(mets) and all(m["passed"] is not False for m in mets)
            criteria[c].append(ok)
    out["criteria"] = {c: pass_rate(v, confidence) for c, v in criteria.items()}
    metrics = {}
    for k in keys:
        have = [r for r in rows if k in r["metrics"]]  # runs that evaluated it
        vals = [r["metrics"][k]["value"] for r in have]
        first = have[0]["metrics"][k]
        metrics[k] = {
            "unit": first["unit"],
            "limit": first["limit"],
            "percentiles": percentiles(vals),
            "spearman": {p: spearman([r["params"][p] for r in have], vals) for p in parameters},
        }
    out["metrics"] = metrics
    return out
