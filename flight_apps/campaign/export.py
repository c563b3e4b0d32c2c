"""A campaign run written out as an ordinary scenario that ``fly`` replays through the ROS node
suite: ``<dir>/scenario.yaml`` naming ``<dir>/vehicle.yaml`` (the dispersed vehicle file) and, for
each controller, its dispersed gains file ``<dir>/gains_<name>.yaml``; the dispersed initial
condition and wind go into its ``simulator`` section, the sensor seed into its ``sensors``
section, the environment settings into its ``environment`` section, and a controller on the
sensors reads the dispersed vehicle file's sensor rates (``sensor_vehicle``).  So a failure found
offline is debugged with the real nodes and a bag (``fly <dir>/scenario.yaml --log-dir …``).

The quadrotor controller keeps its ``vehicle`` parameter (the nominal file it designs on), as on
the campaign path.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml

from flight_apps.campaign.apply import (
    ENVIRONMENT_TARGETS,
    SENSOR_SEED,
    RunInputs,
    dispersed_files,
)
from flight_apps.campaign.offline import controller_gains_file
from flight_apps.campaign.sensed import sensor_settings
from flight_sim.config import load_yaml, resolve


def export_run(inputs: RunInputs, run: int, out_dir: str | Path) -> Path:
    """Write run ``run`` of the campaign of ``inputs`` as a scenario under ``out_dir``; returns
    the scenario file's path."""
    out = Path(out_dir).resolve()
    out.mkdir(parents=True, exist_ok=True)
    scenario = inputs.scenario
    values = inputs.values(inputs.campaign.draws(run))
    vehicle, gains, overrides = dispersed_files(inputs, values)
    (out / "vehicle.yaml").write_text(yaml.safe_dump(vehicle, sort_keys=False))
    doc: dict[str, Any] = copy.deepcopy(load_yaml(resolve(inputs.campaign.scenario, "scenarios")))
    doc["name"] = f"{scenario.name}_run{run}"
    doc["description"] = (
        f"run {run} of campaign {inputs.campaign.name} (seed {inputs.campaign.seed}): "
        + ", ".join(f"{k} = {v:.6g}" for k, v in values.items())
    )
    doc["vehicle"] = str(out / "vehicle.yaml")
    written: dict[str, str] = {}
    own_vehicle = resolve(scenario.vehicle, "vehicles")
    for k, spec in enumerate(scenario.controllers):
        sensed = sensor_settings(spec)
        if sensed is not None and resolve(sensed["sensor_vehicle"], "vehicles") == own_vehicle:
            # a controller on the sensors waits for the rates of its sensor_vehicle file: the
            # dispersed copy, as on the campaign path
            params = doc["controllers"][k].setdefault("parameters", {})
            params["sensor_vehicle"] = str(out / "vehicle.yaml")
        name = controller_gains_file(spec)
        key = name or next((n for n in gains if n.startswith("quad_")), "")
        if key not in gains:
            continue
        if key not in written:
            path = out / f"gains_{len(written)}_{Path(key).stem}.yaml"
            path.write_text(yaml.safe_dump(gains[key], sort_keys=False))
            written[key] = str(path)
        doc["controllers"][k].setdefault("parameters", {})["gains_file"] = written[key]
    sim = doc.setdefault("simulator", {})
    for param, v in overrides.items():
        if param == SENSOR_SEED:
            doc.setdefault("sensors", {})["seed"] = int(v)
        elif param in ENVIRONMENT_TARGETS:
            doc.setdefault("environment", {})[ENVIRONMENT_TARGETS[param].key] = v
        elif param == "wind_ned_mps":
            if any(w != 0.0 for w in v) or "wind_ned_mps" in sim:
                sim["wind_ned_mps"] = [float(w) for w in v]
        else:
            sim.setdefault("initial", {"kind": "trim"})[param.removeprefix("initial.")] = v
    path = out / "scenario.yaml"
    path.write_text(
        f"# Run {run} of campaign {inputs.campaign.source}, written by flight-campaign --export.\n"
        + yaml.safe_dump(doc, sort_keys=False)
    )
    return path
