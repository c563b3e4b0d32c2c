"""Turbulent runs on the compiled closed loop (flight_control.autopilot.compiled_loop.env_update,
flight_apps.campaign.compiled): the same dispersed turbulent run through the compiled path and
through the reference path (the frame-by-frame campaign path: the simulator core with
flight_sim.environment.air_mass.AirMassPlant and its TurbulenceField, what the simulator node
steps) gives the same recordings and metrics; turbulence dispersions reach the run.

Tolerance: the compiled environment update performs the reference's operations in its order
with one exception, the wind's R · gust product, which numpy's matmul rounds with fused
multiply-adds on this machine (measured: fma(a2, g2, fma(a1, g1, a0 g0)) for 100 % of 9,000
random rows) and the compiled copy with separate products and sums: ≤ 1 ulp per wind component
and step.  Signals are compared at 1e-12 relative to each signal's scale (measured 2026-12-18 on
the shipped scenario: 4.5e-16; states 2.7e-12 m in a 1.0e4 m position), metrics at 1e-9 relative
(measured: bit-equal but for the last bit of |β|max in 2 of 3 dispersed runs).
"""

import numpy as np
import pytest

from flight_apps.campaign import compiled as cp
from flight_apps.campaign.apply import RunInputs
from flight_apps.campaign.offline import fly_offline
from flight_apps.campaign.spec import load_campaign
from flight_sim import scenario as sc
from flight_sim.config import ConfigError

SCENARIO = "b747_bank_turn_turbulence"


def _close_runs(fast, ref):
    assert fast.recording.t_s.shape == ref.recording.t_s.shape
    np.testing.assert_array_equal(fast.recording.t_s, ref.recording.t_s)
    scale = np.maximum(1.0, np.nanmax(np.abs(ref.recording.data), axis=0))
    err = np.nanmax(np.abs(fast.recording.data - ref.recording.data), axis=0) / scale
    assert float(err.max()) < 1e-12, dict(zip(sc.SIGNAL_NAMES, err, strict=True))
    for a, b in zip(fast.metrics, ref.metrics, strict=True):
        assert (a.criterion, a.metric, a.passed) == (b.criterion, b.metric, b.passed)
        assert a.value == pytest.approx(b.value, rel=1e-9, abs=1e-12), (a, b)


def _count_checks(monkeypatch):
    calls = []
    orig = cp._retune_check

    def counted(field, a):
        orig(field, a)
        calls.append(field.retunes)  # filters made again in this run so far

    monkeypatch.setattr(cp, "_retune_check", counted)
    return calls


def test_the_turbulent_scenario_flies_on_the_compiled_loop(monkeypatch):
    calls = _count_checks(monkeypatch)
    scen = sc.load_scenario(SCENARIO)
    fast, path = cp.fly_fast(scen)
    assert path == "compiled"
    # the field's condition check ran in Python between compiled stretches (the resume path)
    assert len(calls) > 0
    _close_runs(fast, fly_offline(scen))


def test_dispersed_turbulent_runs_agree_with_the_reference_path(tmp_path, monkeypatch):
    calls = _count_checks(monkeypatch)
    p = tmp_path / "c.yaml"
    p.write_text(
        "name: t_turb\nscenario: b747_bank_turn_turbulence\nruns: 3\nseed: 5\ndispersions:\n"
        "  - {target: environment.turbulence_seed, dist: uniform, low: 0.0, high: 1000000.0}\n"
        "  - {target: environment.turbulence_w20_mps, dist: uniform, low: 5.0, high: 25.0}\n"
        "  - {target: vehicle.mass_kg, apply: scale, dist: normal, mean: 1.0, std: 0.03}\n"
        "  - {target: gains.roll.k_p, apply: scale, dist: uniform, low: 0.9, high: 1.1}\n"
        "  - {target: wind.east_mps, dist: uniform, low: 0.0, high: 10.0}\n"
        "  - {target: initial.altitude_m, dist: uniform, low: 150.0, high: 600.0}\n"
    )
    c = load_campaign(p)
    inputs = RunInputs(c)
    for run in range(3):
        row = inputs.fly(run)
        assert row["path"] == "compiled" and row["error"] == ""
        assert row["params"]["environment.turbulence_seed"] == int(
            row["params"]["environment.turbulence_seed"]
        )
        values = inputs.values(c.draws(run))
        from flight_apps.campaign.apply import dispersed_files

        vehicle, gains, overrides = dispersed_files(inputs, values)
        plant = inputs._plant(vehicle)
        fast, _ = cp.fly_fast(inputs.scenario, plant=plant, simulator_overrides=overrides)
        ref = fly_offline(
            inputs.scenario, plant=inputs._plant(vehicle), simulator_overrides=overrides
        )
        _close_runs(fast, ref)
    # the condition checks ran, and at low altitude (the scales move with height) some made the
    # filters again: the compiled loop continued on the new filters
    assert len(calls) > 0 and max(calls) > 0


def test_turbulence_dispersions_reach_the_run(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text(
        "name: t_turb\nscenario: b747_bank_turn_turbulence\nruns: 1\nseed: 5\ndispersions:\n"
        "  - {target: environment.turbulence_seed, dist: choice, values: [77.2]}\n"
    )
    row = RunInputs(load_campaign(p)).fly(0)
    assert row["params"]["environment.turbulence_seed"] == 77.0
    scen = sc.load_scenario(SCENARIO)
    alone = fly_offline(scen, simulator_overrides={"environment.turbulence_seed": 77})
    nominal = fly_offline(scen)  # seed 14
    got = {k: m["value"] for k, m in row["metrics"].items()}
    for m in alone.metrics:
        assert got[f"{m.criterion}.{m.metric}"] == pytest.approx(m.value, rel=1e-9, abs=1e-12)
    assert [m.value for m in alone.metrics] != [m.value for m in nominal.metrics]


@pytest.mark.parametrize(
    "entry, text",
    [
        ("{target: environment.no_such, dist: normal, mean: 1.0, std: 0.1}", "not a numeric"),
        (
            "{target: environment.turbulence_w20_mps, apply: scale, dist: normal, mean: 1.0, "
            "std: 0.1}",
            "apply scale needs the scenario to give environment.turbulence_w20_mps",
        ),
    ],
)
def test_bad_environment_targets_are_refused(tmp_path, entry, text):
    p = tmp_path / "c.yaml"
    p.write_text(f"name: t\nscenario: {SCENARIO}\nruns: 1\nseed: 1\ndispersions:\n  - {entry}\n")
    with pytest.raises(ConfigError) as e:
        RunInputs(load_campaign(p))
    assert "c.yaml: dispersions[0].target" in str(e.value) and text in str(e.value)


@pytest.mark.parametrize("n_rows", [10, 1000])
def test_take_noise_is_the_fields_own_stream(n_rows):
    """The rows the compiled loop takes are the rows the field's samples would have used: the
    generator's stream after the start draw (numpy fills arrays in order, so blocks of any size
    give the same numbers), and the field's own samples go on after them."""
    from flight_sim.environment.turbulence import TurbulenceField, turbulence_step

    field = TurbulenceField("dryden", 59.6, 0.01, 3, "moderate")
    field.sample(0.0, 1000.0, 200.0)  # the start state and the first row of a 256-row block
    n = field.filters.n_states
    ref = np.random.default_rng(3)
    ref.standard_normal(n)
    stream = ref.standard_normal((n_rows + 300, n))
    np.testing.assert_array_equal(field.take_noise(n_rows), stream[1 : 1 + n_rows])
    # the next sample steps the filters (their compiled step) with the next row of the stream
    x = field.x.copy()
    field.sample(0.01, 1000.0, 200.0)
    f = field.filters
    turbulence_step(x, f.phi, f.gain, stream[1 + n_rows], f.c, np.zeros(6), np.zeros(n))
    np.testing.assert_array_equal(field.x, x)
