"""Campaign statistics (flight_apps.campaign.stats) against scipy and by simulation.

References: ``scipy.stats.binomtest(...).proportion_ci(method="exact")`` (the Clopper–Pearson
interval); the published 95 % interval for 0 of 10 successes, [0, 0.3085] (Clopper & Pearson 1934;
the "rule of three" bound 3/n is its approximation); ``numpy.percentile`` (linear, type 7);
``scipy.stats.spearmanr``; for a bivariate normal with correlation ρ, Spearman's ρ_s =
(6/π) asin(ρ/2) (Pearson 1907; Kendall & Stuart).
"""

import math

import numpy as np
import pytest
from scipy import stats

from flight_apps.campaign import stats as cs


@pytest.mark.parametrize("n", [1, 7, 50, 1000])
def test_clopper_pearson_matches_scipy_exact_interval(n):
    for k in sorted({0, 1, n // 3, n // 2, n - 1, n}):
        if k < 0:
            continue
        for conf in (0.9, 0.95, 0.99):
            ref = stats.binomtest(k, n).proportion_ci(confidence_level=conf, method="exact")
            lo, hi = cs.clopper_pearson(k, n, conf)
            assert lo == pytest.approx(ref.low, abs=1e-12)
            assert hi == pytest.approx(ref.high, abs=1e-12)


def test_clopper_pearson_published_value_and_bad_input():
    lo, hi = cs.clopper_pearson(0, 10, 0.95)
    assert lo == 0.0 and hi == pytest.approx(0.3085, abs=5e-5)
    for k, n, c in ((3, 2, 0.95), (-1, 5, 0.95), (0, 0, 0.95), (1, 5, 1.0)):
        with pytest.raises(ValueError):
            cs.clopper_pearson(k, n, c)


def test_clopper_pearson_coverage_by_simulation():
    """Coverage of the 95 % interval >= 0.95 at every true rate (Clopper–Pearson is conservative),
    within the binomial tolerance of the simulation: 3 standard errors of a proportion 0.95 over
    the trials.  The Wald interval p ± 1.96 √(p(1−p)/n) fails the same check at p = 0.02 (its
    known undercoverage near 0 and 1), so the check can fail."""
    rng = np.random.default_rng(20261218)
    n, trials, conf = 40, 4000, 0.95
    tol = 3.0 * math.sqrt(conf * (1 - conf) / trials)
    table = [cs.clopper_pearson(k, n, conf) for k in range(n + 1)]
    for p in (0.02, 0.1, 0.3, 0.5, 0.8, 0.97):
        ks = rng.binomial(n, p, trials)
        covered = np.mean([table[k][0] <= p <= table[k][1] for k in ks])
        assert covered >= conf - tol, (p, covered)
    ks = rng.binomial(n, 0.02, trials)
    wald = [abs(k / n - 0.02) <= 1.96 * math.sqrt(k / n * (1 - k / n) / n) for k in ks]
    assert np.mean(wald) < conf - tol


def test_percentiles_match_numpy_and_count_inf():
    rng = np.random.default_rng(3)
    x = rng.lognormal(0.0, 1.0, 997)
    got = cs.percentiles(list(x))
    for p in (50, 95, 99):
        assert got[f"p{p}"] == pytest.approx(np.percentile(x, p), rel=1e-12)
        assert got[f"p{p}"] == pytest.approx(stats.scoreatpercentile(x, p), rel=1e-12)
    assert got["max"] == x.max()
    # the median of a lognormal(0, 1) is e^0 = 1 (3 % at n ~ 1000: 1.2533 sigma/sqrt(n) ~ 4 %)
    assert got["p50"] == pytest.approx(1.0, rel=0.12)
    # 2 of 100 runs never settled (None): P99 and max are inf, P50 and P95 finite
    vals = [float(v) for v in range(98)] + [None, None]
    got = cs.percentiles(vals)
    assert got["p50"] == pytest.approx(np.percentile(np.arange(100.0), 50))
    assert math.isfinite(got["p95"]) and math.isinf(got["p99"]) and math.isinf(got["max"])


def test_spearman_matches_scipy_and_the_normal_relation():
    rng = np.random.default_rng(11)
    n, rho = 20000, 0.6
    z = rng.multivariate_normal([0, 0], [[1, rho], [rho, 1]], n)
    got = cs.spearman(list(z[:, 0]), list(z[:, 1]))
    assert got == pytest.approx(stats.spearmanr(z[:, 0], z[:, 1]).statistic, abs=1e-12)
    # sampling sd of Spearman's rho ~ (1 - rho_s^2)/sqrt(n) * ~1.06: 5 sd = 0.025
    assert got == pytest.approx(6.0 / math.pi * math.asin(rho / 2.0), abs=0.025)
    # monotone, non-linear: 1; failed metrics (None) dropped; constant column: None
    x = list(np.linspace(0.1, 3.0, 30))
    assert cs.spearman(x, [math.exp(v) for v in x]) == pytest.approx(1.0)
    assert cs.spearman(x, [None] * 28 + [1.0, 2.0]) is None
    assert cs.spearman([1.0] * 30, x) is None


def _row(run, passed, value, param, error=""):
    return {
        "run": run,
        "params": {"p": param},
        "metrics": {}
        if error
        else {"c.m": {"value": value, "limit": 1.0, "unit": "s", "passed": passed}},
        "passed": passed and not error,
        "halted": "",
        "error": error,
        "wall_s": 0.0,
    }


def test_summarize_pass_rates_and_metrics():
    rows = [_row(i, i % 4 != 0, 0.1 * i, float(i)) for i in range(20)]
    rows.append(_row(20, False, None, 20.0, error="ConfigError: x"))
    s = cs.summarize(rows, ["p"])
    assert s["runs"] == 21 and s["errors"] == 1
    c = s["criteria"]["c"]
    assert (c.passes, c.runs) == (15, 21)  # the refused run counts as a failure
    lo, hi = cs.clopper_pearson(15, 21)
    assert (c.lower, c.upper) == (lo, hi)
    m = s["metrics"]["c.m"]
    assert m["percentiles"]["max"] == pytest.approx(1.9)
    assert m["spearman"]["p"] == pytest.approx(1.0)
