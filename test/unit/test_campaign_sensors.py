"""Sensor dispersions in campaigns (flight_apps.campaign.sensed, docs/campaigns.md "Targets"): a
campaign of a scenario whose controllers fly on the sensors (``state_source: sensors``) with zero
dispersion reproduces the single scenario's metrics exactly, and a dispersed sensor parameter
reaches the run.

References: the single scenario flown by :func:`flight_apps.campaign.offline.fly_offline` (the
campaign path with no campaign), and its independent offline twin in
test/unit/test_sensor_fusion.py (``fly_on_sensors``: suite, estimator and laws wired by hand, the
GNSS truth by the flat mapping of ``truth_from_flat_state``); the exported run is an ordinary
scenario whose vehicle file carries the dispersed value (the file the simulator node and the
controllers' ``sensor_vehicle`` read), flown again.
"""

import textwrap

import pytest

from flight_apps.campaign import sensed
from flight_apps.campaign.apply import RunInputs, metric_key
from flight_apps.campaign.export import export_run
from flight_apps.campaign.offline import fly_offline
from flight_apps.campaign.spec import load_campaign
from flight_control.nodes.sensor_inputs import ORDER
from flight_sim import scenario as sc
from flight_sim.config import ConfigError, config_dir, load_yaml
from test_sensor_fusion import fly_on_sensors

SCENARIO = "b747_bank_turn_sensors"
GYRO_NOISE = "sensors.imu.gyro_noise_density_radps_rthz"


def _campaign(tmp_path, dispersions, runs=1, seed=1, scenario=SCENARIO):
    p = tmp_path / "c.yaml"
    body = f"name: t_sensors\nscenario: {scenario}\nruns: {runs}\nseed: {seed}\ndispersions:\n"
    p.write_text(body + textwrap.indent(textwrap.dedent(dispersions).strip("\n"), "  ") + "\n")
    return load_campaign(p)


def _metrics(row):
    return {k: m["value"] for k, m in row["metrics"].items()}


def _values(metrics):
    return {metric_key(m): m.value for m in metrics}


def test_the_estimator_order_is_the_nodes():
    assert sensed.ORDER == ORDER


def test_zero_dispersion_reproduces_the_sensor_scenario_exactly(tmp_path):
    # "zero dispersion": every sensor value scaled by exactly 1, the seed set to the nominal 1
    c = _campaign(
        tmp_path,
        f"""
        - {{target: {GYRO_NOISE}, apply: scale, dist: choice, values: [1.0]}}
        - {{target: sensors.baro.offset_sigma_pa, apply: scale, dist: choice, values: [1.0]}}
        - {{target: sensors.seed, dist: choice, values: [1]}}
        """,
    )
    row = RunInputs(c).fly(0)
    assert row["error"] == "" and row["halted"] == ""
    assert row["path"] == "controllers on the sensors (no compiled estimator)"
    single = fly_offline(sc.load_scenario(SCENARIO))
    assert _metrics(row) == _values(single.metrics)  # bit for bit
    # and the hand-wired twin: the same numbers but for the GNSS truth's flat mapping, which
    # rounds differently (measured: 3e-16 relative in |β|max)
    twin, halted = fly_on_sensors(config_dir() / "scenarios" / f"{SCENARIO}.yaml", 1)
    assert not halted
    for m in twin:
        assert _metrics(row)[metric_key(m)] == pytest.approx(m.value, rel=1e-9, abs=1e-12)
    # the scenario's published acceptance (docs/sensors.md: bank in 8.91 s, out 8.59 s, 0.61°)
    assert row["passed"]


def test_a_dispersed_sensor_parameter_reaches_the_run(tmp_path):
    """Thirty times the ADIS16470's rate-noise density (0.24 °/s/√Hz: 1.7 °/s per 100 Hz
    sample) goes straight into the roll loop's p feedback and the attitude filter's integral:
    the bank step must get worse (the roll-out's settling time and the roll-in's overshoot grow).
    Ten times the vanes' offset σ puts a larger β offset into the estimator's ω × V_air (the
    gravity direction it aligns with), so the true |β|max of the turn grows."""
    nominal = _values(fly_offline(sc.load_scenario(SCENARIO)).metrics)
    c = _campaign(
        tmp_path, f"- {{target: {GYRO_NOISE}, apply: scale, dist: choice, values: [30]}}"
    )
    inputs = RunInputs(c)
    row = inputs.fly(0)
    assert row["error"] == ""
    assert row["params"][GYRO_NOISE] == pytest.approx(30.0 * 1.3962634e-04, rel=1e-15)
    got = _metrics(row)
    assert got["roll_out.settling_time"] > nominal["roll_out.settling_time"] + 1.0
    assert got["bank_in.overshoot"] > nominal["bank_in.overshoot"] + 0.5
    # the exported run carries the value in its vehicle file (what the simulator node and the
    # controllers' sensor_vehicle read) and flies to the same metrics
    path = export_run(inputs, 0, tmp_path / "run0")
    doc = load_yaml(path)
    vehicle = load_yaml(tmp_path / "run0" / "vehicle.yaml")
    assert vehicle["sensors"]["imu"]["gyro_noise_density_radps_rthz"] == pytest.approx(
        30.0 * 1.3962634e-04, rel=1e-15
    )
    assert all(
        c["parameters"]["sensor_vehicle"] == str(tmp_path / "run0" / "vehicle.yaml")
        for c in doc["controllers"]
    )
    assert _values(fly_offline(sc.load_scenario(path)).metrics) == got

    c = _campaign(
        tmp_path,
        """
        - {target: sensors.vanes.offset_sigma_deg, apply: scale, dist: choice, values: [10.0]}
        """,
    )
    got = _metrics(RunInputs(c).fly(0))
    assert got["sideslip.max_abs"] > nominal["sideslip.max_abs"] + 0.02  # rad: ~1.1°


def test_the_sensor_seed_reaches_the_run_and_the_exported_scenario(tmp_path):
    c = _campaign(tmp_path, "- {target: sensors.seed, dist: choice, values: [3.4]}")
    inputs = RunInputs(c)
    row = inputs.fly(0)
    assert row["params"]["sensors.seed"] == 3.0  # rounded to the whole seed
    scen = sc.load_scenario(SCENARIO)
    alone = fly_offline(scen, simulator_overrides={"sensors.seed": 3})
    assert _metrics(row) == _values(alone.metrics)
    assert _metrics(row) != _values(fly_offline(scen).metrics)  # seed 1's
    path = export_run(inputs, 0, tmp_path / "run0")
    assert dict(sc.load_scenario(path).simulator_parameters)["sensors.seed"] == 3


@pytest.mark.parametrize(
    "target, scenario, text",
    [
        ("sensors.imu.no_such_key", SCENARIO, "no setting 'no_such_key' of sensors.imu"),
        ("sensors.lidar.rate_hz", SCENARIO, "no sensor 'lidar'"),
        ("sensors.imu", SCENARIO, "sensors targets are sensors.seed or sensors.<sensor>.<key>"),
        ("sensors.seed", "b747_bank_turn", "no controller of the scenario flies on the sensors"),
    ],
)
def test_bad_sensor_targets_are_refused_naming_file_and_key(tmp_path, target, scenario, text):
    with pytest.raises(ConfigError) as e:
        c = _campaign(
            tmp_path,
            f"- {{target: {target}, dist: normal, mean: 1.0, std: 0.1}}",
            scenario=scenario,
        )
        RunInputs(c)
    assert "c.yaml: dispersions[0]" in str(e.value) and text in str(e.value)


def test_a_sensor_rate_the_frame_cannot_carry_fails_that_run_with_the_reason(tmp_path):
    c = _campaign(tmp_path, "- {target: sensors.baro.rate_hz, dist: choice, values: [30.0]}")
    row = RunInputs(c).fly(0)
    assert not row["passed"]
    assert "sensors.baro.rate_hz" in row["error"] and "not a multiple" in row["error"]
