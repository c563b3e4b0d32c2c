"""Campaign files (flight_apps.campaign.spec): the distributions against scipy, the draws of run i
depending only on (seed, i), and one-line errors naming the file and the key.

References: the distributions' own definitions in scipy.stats (norm, truncnorm, uniform), checked
with the Kolmogorov–Smirnov test at significance 1e-3 (a correct sampler fails it once in a
thousand seeds; the seeds are fixed, so the test is deterministic); the sample correlation of n
draws has standard error (1 − ρ²)/√n (Fisher), checked at 5 standard errors.
"""

import math
import textwrap
from dataclasses import replace

import numpy as np
import pytest
from scipy import stats

from flight_apps.campaign.apply import RunInputs
from flight_apps.campaign.spec import load_campaign, truncated_normal
from flight_sim.config import ConfigError

N = 4000


def _write(tmp_path, body, name="c.yaml"):
    p = tmp_path / name
    p.write_text(body)
    return p


def _campaign(tmp_path, dispersions, runs=N, seed=7, scenario="missile_pitch_step"):
    body = f"name: t\nscenario: {scenario}\nruns: {runs}\nseed: {seed}\ndispersions:\n"
    body += textwrap.indent(textwrap.dedent(dispersions).strip("\n"), "  ") + "\n"
    return load_campaign(_write(tmp_path, body))


def _draws(c, target):
    return np.array([c.draws(i)[target] for i in range(c.runs)])


def test_normal_uniform_truncated_normal_follow_scipy(tmp_path):
    c = _campaign(
        tmp_path,
        """
        - {target: vehicle.mass_kg, dist: normal, mean: 1000.0, std: 20.0}
        - {target: vehicle.aero.x_m, dist: uniform, low: -0.8, high: -0.6}
        - {target: vehicle.aero.cz_alpha, dist: truncated_normal, mean: 37.0, std: 2.0,
           low: 35.0, high: 42.0}
        """,
    )
    d = _draws(c, "vehicle.mass_kg")
    assert stats.kstest(d, stats.norm(1000.0, 20.0).cdf).pvalue > 1e-3
    d = _draws(c, "vehicle.aero.x_m")
    assert stats.kstest(d, stats.uniform(-0.8, 0.2).cdf).pvalue > 1e-3
    assert d.min() >= -0.8 and d.max() < -0.6
    d = _draws(c, "vehicle.aero.cz_alpha")
    tn = stats.truncnorm((35.0 - 37.0) / 2.0, (42.0 - 37.0) / 2.0, loc=37.0, scale=2.0)
    assert stats.kstest(d, tn.cdf).pvalue > 1e-3
    assert d.min() >= 35.0 and d.max() <= 42.0
    # a sampler that ignores the truncation fails the same test (the test can fail)
    assert stats.kstest(np.random.default_rng(1).normal(37.0, 2.0, N), tn.cdf).pvalue < 1e-3


def test_truncated_normal_quantile_matches_scipy():
    u = np.linspace(0.0, 0.999999, 101)
    for mean, std, low, high in (
        (0.0, 1.0, -1.0, 2.0),
        (37.0, 2.0, 41.0, 50.0),
        (1.0, 0.1, -5.0, 0.9),
    ):
        ref = stats.truncnorm.ppf(u, (low - mean) / std, (high - mean) / std, loc=mean, scale=std)
        got = [truncated_normal(v, mean, std, low, high) for v in u]
        np.testing.assert_allclose(got, ref, rtol=1e-9, atol=1e-9 * std)


def test_choice_frequencies_match_the_weights(tmp_path):
    c = _campaign(
        tmp_path,
        "- {target: wind.east_mps, dist: choice, values: [0, 5, 10], weights: [2, 1, 1]}",
    )
    d = _draws(c, "wind.east_mps")
    counts = [int(np.sum(d == v)) for v in (0.0, 5.0, 10.0)]
    assert sum(counts) == N
    # chi-square goodness of fit against p = (1/2, 1/4, 1/4)
    assert stats.chisquare(counts, [N / 2, N / 4, N / 4]).pvalue > 1e-3


def test_correlated_group_has_the_given_moments_and_correlation(tmp_path):
    c = _campaign(
        tmp_path,
        """
        - dist: correlated
          members:
            - {target: vehicle.aero.cz_alpha, apply: scale, mean: 1.0, std: 0.05}
            - {target: vehicle.aero.cz_deltam, apply: scale, mean: 1.0, std: 0.08}
            - {target: vehicle.mass_kg, apply: add, mean: 0.0, std: 10.0}
          correlation: [[1.0, 0.7, -0.3], [0.7, 1.0, 0.0], [-0.3, 0.0, 1.0]]
        """,
    )
    a = _draws(c, "vehicle.aero.cz_alpha")
    b = _draws(c, "vehicle.aero.cz_deltam")
    m = _draws(c, "vehicle.mass_kg")
    for x, mu, sd in ((a, 1.0, 0.05), (b, 1.0, 0.08), (m, 0.0, 10.0)):
        assert abs(x.mean() - mu) < 5 * sd / math.sqrt(N)
        assert abs(x.std(ddof=1) / sd - 1.0) < 5 / math.sqrt(2 * N)
        assert stats.kstest(x, stats.norm(mu, sd).cdf).pvalue > 1e-3
    for x, y, rho in ((a, b, 0.7), (a, m, -0.3), (b, m, 0.0)):
        r = np.corrcoef(x, y)[0, 1]
        assert abs(r - rho) < 5 * (1 - rho**2) / math.sqrt(N)


def test_run_i_draws_depend_only_on_seed_and_i(tmp_path):
    body = """
        - {target: vehicle.mass_kg, dist: normal, mean: 1000.0, std: 20.0}
        - {target: vehicle.aero.x_m, dist: uniform, low: -0.8, high: -0.6}
        """
    c = _campaign(tmp_path, body, runs=50)
    again = _campaign(tmp_path, body, runs=1000)  # more runs: run 17 unchanged
    assert c.draws(17) == again.draws(17)
    # appending a dispersion leaves the earlier ones' draws unchanged
    more = _campaign(
        tmp_path,
        textwrap.dedent(body) + "- {target: wind.north_mps, dist: uniform, low: 0, high: 1}",
        runs=50,
    )
    assert {k: more.draws(17)[k] for k in c.draws(17)} == c.draws(17)
    # another seed, another run: other draws
    assert _campaign(tmp_path, body, runs=50, seed=8).draws(17) != c.draws(17)
    assert c.draws(16) != c.draws(17)
    with pytest.raises(ValueError, match="run 50 out of range"):
        c.draws(50)


@pytest.mark.parametrize(
    "entry, key, text",
    [
        (
            "{target: vehicle.mass_kg, dist: gauss, mean: 1, std: 1}",
            "dispersions[0].dist",
            "gauss",
        ),
        ("{target: vehicle.mass_kg, dist: normal, mean: 1, std: -1}", "dispersions[0].std", "> 0"),
        (
            "{target: vehicle.mass_kg, dist: uniform, low: 2, high: 1}",
            "dispersions[0].high",
            "> low",
        ),
        ("{target: mass_kg, dist: normal, mean: 1, std: 1}", "dispersions[0].target", "kind"),
        ("{target: wind.up_mps, dist: normal, mean: 1, std: 1}", "dispersions[0].target", "wind"),
        (
            "{target: vehicle.mass_kg, dist: normal, mean: 1, std: 1, stdev: 2}",
            "dispersions[0]",
            "stdev",
        ),
        (
            "{target: vehicle.mass_kg, dist: choice, values: [1, 2], weights: [1]}",
            "dispersions[0].weights",
            "2 finite",
        ),
        (
            "{dist: correlated, members: [{target: vehicle.mass_kg, mean: 1, std: 1}, "
            "{target: vehicle.aero.x_m, mean: 1, std: 1}], correlation: [[1, 1.2], [1.2, 1]]}",
            "dispersions[0].correlation",
            "positive definite",
        ),
        (
            "{dist: correlated, members: [{target: vehicle.mass_kg, mean: 1, std: 1}, "
            "{target: vehicle.aero.x_m, mean: 1, std: 1}], correlation: [[1, 0.2], [0.3, 1]]}",
            "dispersions[0].correlation",
            "symmetric",
        ),
    ],
)
def test_bad_entries_are_refused_naming_file_and_key(tmp_path, entry, key, text):
    with pytest.raises(ConfigError) as err:
        _campaign(tmp_path, "- " + entry)
    msg = str(err.value)
    assert "\n" not in msg
    assert msg.startswith(str(tmp_path / "c.yaml")), msg
    assert err.value.key.startswith(key), msg
    assert text in msg, msg


def test_top_level_errors(tmp_path):
    for body, key in (
        ("name: t\nscenario: s\nruns: 0\nseed: 1\n", "runs"),
        ("name: t\nscenario: s\nruns: 2.5\nseed: 1\n", "runs"),
        ("name: t\nscenario: s\nruns: 2\nseed: -1\n", "seed"),
        ("name: t\nscenario: s\nruns: 2\nseed: 1\nrun: 3\n", None),
    ):
        with pytest.raises(ConfigError) as err:
            load_campaign(_write(tmp_path, body))
        if key:
            assert err.value.key == key, str(err.value)
        else:
            assert "run" in str(err.value)
    with pytest.raises(ConfigError, match="dispersed twice"):
        _campaign(
            tmp_path,
            """
            - {target: vehicle.mass_kg, dist: normal, mean: 1, std: 1}
            - {target: vehicle.mass_kg, dist: normal, mean: 1, std: 1}
            """,
        )


def test_targets_are_checked_against_the_scenario_files(tmp_path):
    for target, text in (
        ("vehicle.aero.no_such_key", "no number at that key"),
        ("vehicle.aero", "no number at that key"),
        ("gains.roll.k_p", "gains files"),  # the missile's gains file has no roll section
        ("initial.no_such", "not a numeric initial"),
    ):
        c = _campaign(tmp_path, f"- {{target: {target}, dist: normal, mean: 1, std: 1}}", runs=2)
        with pytest.raises(ConfigError) as err:
            RunInputs(c)
        assert err.value.key == "dispersions[0].target"
        assert text in str(err.value) and "\n" not in str(err.value)
    # scaling a value the scenario does not give (the vehicle's default altitude) is refused
    c = _campaign(
        tmp_path,
        "- {target: initial.altitude_m, apply: scale, dist: normal, mean: 1, std: 0.1}",
        runs=2,
    )
    with pytest.raises(ConfigError, match="needs the scenario to give initial.altitude_m"):
        RunInputs(c)


def test_shipped_campaigns_load_and_check():
    for name, scenario in (
        ("b747_bank_turn_mc", "b747_bank_turn"),
        ("missile_pitch_step_mc", "missile_pitch_step"),
        ("quad_hover_step_mc", "quad_hover_step"),
    ):
        c = load_campaign(name)
        assert c.scenario == scenario and c.runs >= 100
        RunInputs(replace(c, runs=1))
