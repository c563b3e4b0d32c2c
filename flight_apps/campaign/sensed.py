"""Controllers on the sensors in a campaign run (``state_source: sensors``, docs/sensors.md): the
simulator's sensor suite measured from each frame's truth and fed to the controllers' estimators
the way the node suite does it, without ROS.

In the node suite, per frame t_k:

1. the simulator measures the samples due at t_k (:meth:`flight_sim.sensors.suite.SensorSuite.
   measure`) from the frame's truth (:func:`flight_sim.sensors.suite.truth_from_state` of the
   state, the specific force when an IMU sample is due, the flight outputs and the simulation's
   geodetic position, ``BuiltSimulation.geodetic``) and publishes them just before
   ``aero/state`` (:mod:`flight_sim.nodes.sensors_publisher`);
2. each controller node on sensors (:mod:`flight_control.nodes.sensor_inputs`) parses them
   (FLU → FRD, ENU → NED: sign flips and permutations, exact; the fix's latitude and longitude
   through degrees and back, which this module repeats), feeds them to its
   :class:`flight_control.sensor_fusion.SensorFusion` in :data:`~flight_control.nodes.
   sensor_inputs.ORDER` (every frame, due or not) and steps on the estimate
   (``SensorInputs.sample``).

Here the measurement is made once per frame and given to one estimator per distinct controller
setting (``sensor_vehicle`` file, ``attitude_tau_s``, ``altitude_tau_s``, ``earth.origin_*``):
controllers with the same settings have estimators fed the same samples in the same order, so
one estimator gives each of them the very numbers its own would.  A reading the nodes would
refuse (non-finite) is left out, as the node leaves it out.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from flight_control.nodes.controller_sample import sample_from_state
from flight_control.sensor_fusion import SensorFusion
from flight_control.sensor_settings import SENSOR_INPUTS, SENSOR_ORIGIN
from flight_sim import scenario as sc
from flight_sim.config import ConfigReader, resolve
from flight_sim.sensors.suite import (
    SensorSuite,
    SuiteSpec,
    read_sensors_section,
    truth_from_state,
)

#: The order in which a frame's samples enter an estimator: the nodes'
#: (flight_control.nodes.sensor_inputs.ORDER, a ROS adapter this application layer does not
#: import; test/unit/test_campaign_sensors.py checks the two agree).
ORDER = ("baro", "pitot", "vanes", "mag", "gnss_fix", "gnss_vel", "imu")

#: Per process: (resolved vehicle file, mtime, size) -> its SuiteSpec (None: no sensors).
_SPECS: dict[tuple[str, int, int], SuiteSpec | None] = {}


def suite_spec_of_file(vehicle: str | Path) -> SuiteSpec | None:
    """The ``sensors`` section of a vehicle file (stem or path), cached per process and
    content."""
    path = resolve(vehicle, "vehicles")
    st = path.stat()
    key = (str(path), st.st_mtime_ns, st.st_size)
    if key not in _SPECS:
        if len(_SPECS) > 64:
            _SPECS.clear()
        r = ConfigReader.from_file(path)
        _SPECS[key] = read_sensors_section(r.section("sensors", None), str(path))
    return _SPECS[key]


def suite_spec_of_mapping(vehicle: Mapping[str, Any], source: str) -> SuiteSpec | None:
    """The ``sensors`` section of a vehicle mapping (a dispersed copy), validated by the
    declarations (errors name ``source`` and the key)."""
    r = ConfigReader(dict(vehicle), source)
    return read_sensors_section(r.section("sensors", None), source)


def sensor_settings(spec: sc.ControllerSpec) -> dict[str, Any] | None:
    """A controller's sensor-input settings (its parameters over the declared defaults), or None
    when it flies on the truth."""
    params = dict(spec.parameters)
    values = {s.name: s.check(params.get(s.param, s.param_default())) for s in SENSOR_INPUTS}
    if values["state_source"] != "sensors":
        return None
    values.update({s.name: s.check(params.get(s.param, s.param_default())) for s in SENSOR_ORIGIN})
    return values


def on_sensors(scenario: sc.Scenario) -> bool:
    """True when a controller of ``scenario`` flies on the sensors."""
    return any(sensor_settings(c) is not None for c in scenario.controllers)


class SensedInputs:
    """The sensor suite of a run and its controllers' estimators (module docstring).

    Parameters
    ----------
    scenario : flight_sim.scenario.Scenario
    suite_spec : SuiteSpec or None   the simulator's sensors (the run's vehicle, dispersed or not);
                                     None: the scenario's vehicle file
    seed : int                       the simulator's ``sensors.seed``
    frame_ns : int                   the simulator's frame [ns] (every period a multiple of it)
    geodetic : callable              ``BuiltSimulation.geodetic``

    Raises ValueError naming the file and key for a vehicle without the sensors an estimator
    needs, or a period or latency that is no multiple of the frame (the simulator's start-up
    error).
    """

    def __init__(
        self,
        scenario: sc.Scenario,
        suite_spec: SuiteSpec | None,
        seed: int,
        frame_ns: int,
        geodetic: Any,
    ) -> None:
        vehicle_path = resolve(scenario.vehicle, "vehicles")
        spec = suite_spec if suite_spec is not None else suite_spec_of_file(vehicle_path)
        if spec is None:
            raise ValueError(
                f"vehicle {scenario.vehicle!r} has no sensors section, but a controller flies on "
                "the sensors (state_source: sensors)"
            )
        spec.check_frame(frame_ns)
        self.suite = SensorSuite(spec, int(seed))
        self.geodetic = geodetic
        self.fusions: list[SensorFusion] = []
        #: per controller of the scenario: index into fusions, or -1 (truth)
        self.which: list[int] = []
        #: per fusion: the sensors its controller subscribes (its sensor_vehicle's parts)
        self.parts: list[frozenset[str]] = []
        keys: dict[tuple[Any, ...], int] = {}
        for c in scenario.controllers:
            s = sensor_settings(c)
            if s is None:
                self.which.append(-1)
                continue
            own = resolve(s["sensor_vehicle"], "vehicles")
            # the controller reads its sensor_vehicle file; the scenario's own vehicle is the
            # run's (dispersed) copy, which an exported run names in sensor_vehicle
            cspec = spec if own == vehicle_path else suite_spec_of_file(own)
            if cspec is None or not {"imu", "baro", "pitot", "gnss"} <= set(cspec.parts):
                raise ValueError(
                    f"controller {c.name}: sensor_vehicle {s['sensor_vehicle']!r}: its vehicle "
                    "file needs a sensors section with imu, baro, pitot and gnss "
                    "(state_source: sensors)"
                )
            key = (
                id(cspec),
                s["attitude_tau_s"],
                s["altitude_tau_s"],
                s["origin_lat_rad"],
                s["origin_lon_rad"],
            )
            if key not in keys:
                keys[key] = len(self.fusions)
                self.fusions.append(
                    SensorFusion(
                        cspec.parts["imu"]["rate_hz"],
                        cspec.parts["gnss"]["rate_hz"],
                        cspec.parts["gnss"]["latency_s"],
                        s["origin_lat_rad"],
                        s["origin_lon_rad"],
                        s["attitude_tau_s"],
                        s["altitude_tau_s"],
                    )
                )
                self.parts.append(frozenset(cspec.parts))
            self.which.append(keys[key])
        self.wanted = frozenset().union(*self.parts) & frozenset(spec.parts)
        #: samples left out because the node would refuse them (non-finite)
        self.refused = 0
        self._samples = {}

    def frame(self, t_ns: int, sim: Any, out: Any) -> None:
        """Measure the samples of frame ``t_ns`` (state ``sim.x``, outputs ``out``) and feed
        them to every estimator (module docstring, steps 1-2)."""
        imu_due = "imu" in self.wanted and any(n == "imu" for n, _ in self.suite.spec.due(t_ns))
        f_frd = sim.specific_force_frd() if imu_due else None
        truth = truth_from_state(sim.x, f_frd, out, self.geodetic(sim.x))
        got = self._parse(self.suite.measure(t_ns, truth, self.wanted))
        self._samples: dict[int, Any] = {}
        for fusion, parts in zip(self.fusions, self.parts, strict=True):
            _feed(fusion, got, parts)

    def _parse(self, readings: Mapping[str, tuple[int, Any]]) -> dict[str, tuple[float, Any]]:
        """The readings as a node's parsers give them: {slot: (stamp [s], value)}."""
        got: dict[str, tuple[float, Any]] = {}
        for name, (stamp_ns, r) in readings.items():
            t_s = stamp_ns * 1e-9
            if name == "gnss":
                lat, lon, h, v_ned = r
                # NavSatFix carries degrees (sensors_publisher), the node converts back
                fix = (math.radians(math.degrees(lat)), math.radians(math.degrees(lon)), float(h))
                vel = [float(c) for c in v_ned]
                if all(math.isfinite(v) for v in fix) and abs(math.degrees(lat)) <= 90.0:
                    got["gnss_fix"] = (t_s, fix)
                else:
                    self.refused += 1
                if all(math.isfinite(v) for v in vel):
                    got["gnss_vel"] = (t_s, vel)
                else:
                    self.refused += 1
                continue
            flat = _flat(r)
            if all(math.isfinite(v) for v in flat):
                got[name] = (t_s, r)
            else:
                self.refused += 1
        return got

    def sample(self, index: int, t_ns: int, act: Mapping[str, float]) -> Any:
        """The :class:`~flight_control.nodes.controller_sample.Sample` controller ``index`` of
        the scenario steps on (its estimate), or None when it flies on the truth."""
        j = self.which[index]
        if j < 0:
            return None
        got = self._samples.get(j)
        if got is None:  # one Sample per estimator and frame, as the truth's is shared
            xs, air = self.fusions[j].state()
            got = self._samples[j] = sample_from_state(t_ns, xs, air, act)
        return got


def _flat(r: Any) -> list[float]:
    if isinstance(r, (int, float)):
        return [float(r)]
    out: list[float] = []
    for v in r:
        out.extend(_flat(v) if not isinstance(v, (int, float)) else [float(v)])
    return out


def _feed(
    fusion: SensorFusion, got: Mapping[str, tuple[float, Any]], parts: Sequence[str]
) -> None:
    """One frame's samples into ``fusion`` in :data:`ORDER` (``SensorInputs._try``)."""
    fix = got.get("gnss_fix")
    for slot in ORDER:
        name = "gnss" if slot.startswith("gnss") else slot
        entry = got.get(slot)
        if entry is None or name not in parts:
            continue
        t_s, r = entry
        if slot == "imu":
            gyro, accel = r
            fusion.imu(t_s, [float(c) for c in gyro], [float(c) for c in accel])
        elif slot == "gnss_vel":
            if fix is not None:
                fusion.gnss(t_s, *fix[1], r)
        elif slot == "vanes":
            fusion.vanes(float(r[0]), float(r[1]))
        elif slot == "baro":
            fusion.baro(t_s, float(r))
        elif slot == "pitot":
            fusion.pitot(float(r))
        elif slot == "mag":
            fusion.mag([float(c) for c in r])
