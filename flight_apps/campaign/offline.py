"""Fly a scenario without ROS: the simulator core, the controller laws and the launcher's setpoint
and recording rules in one process, frame by frame (the campaign path; the node suite is
:mod:`flight_apps.fly`).

One lockstep frame k (t_k = k · frame period), as the node suite runs it (docs/ARCHITECTURE.md,
"One lockstep frame"):

1. the frame's state is "published": its :class:`~flight_sim.scenario.Recording` row is the
   launcher's (Euler angles, body rates and NED position from the state, air data from
   :meth:`flight_sim.sim_builder.BuiltSimulation.outputs`); the first row fixes the setpoint
   offsets (``offset_from``);
2. each controller due at k steps on the :class:`~flight_control.nodes.controller_sample.Sample`
   of the frame (state, air data V_a/α/β, applied actuators) with the setpoints it holds: none
   at frame 0 (the launcher publishes the setpoints of t_1 while answering frame 0), the
   schedule's value at t_k + offsets from frame 1 on; its answer stamped t_k goes through
   :meth:`flight_sim.simulation.Simulation.command` (admission, hold, limits);
3. :meth:`flight_sim.run_control.RunControl.advance_frame` integrates the frame and applies the
   halt rules (divergence, validity range, ground contact); a halt ends the recording there, and
   criteria whose window is not covered are *not evaluated* (as with ``fly``).

The run ends with the frame at ``duration_s`` (the simulator's ``stop_at_s``).  Differences from
the node suite: the recorded Euler angles and position are computed from the NED/FRD state, not
from ``odom`` after the NED→ENU→NED round trip (a rounding difference of order 1e-16 rad).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from flight_apps.campaign import laws
from flight_apps.campaign.sensed import SensedInputs, on_sensors
from flight_control.autopilot import load_gains
from flight_control.nodes.controller_sample import sample_from_state
from flight_control.settings import CONTROLLER
from flight_sim import frames
from flight_sim import scenario as sc
from flight_sim import simulator_declarations as decl
from flight_sim.config import resolve
from flight_sim.earth_declarations import EARTH, EarthSettings
from flight_sim.environment.builder import EnvironmentSettings
from flight_sim.environment_declarations import ENVIRONMENT
from flight_sim.initial_condition import InitialCondition
from flight_sim.plant import Plant
from flight_sim.sensors.declarations import RUN as SENSOR_RUN
from flight_sim.sensors.suite import SuiteSpec
from flight_sim.sim_builder import build_simulation
from flight_sim.simtime import ns_from_s
from flight_sim.simulator_settings import SimulatorSettings

_I = sc.SIGNAL_INDEX


@dataclass(frozen=True)
class OfflineRun:
    """What one offline run produced.

    Attributes
    ----------
    recording : flight_sim.scenario.Recording   one row per frame, t = 0 … end
    metrics : list of flight_sim.scenario.Metric  every criterion's figures (``evaluate``)
    halted : str                                  why the simulator stopped early, or ''
    """

    recording: sc.Recording
    metrics: list[sc.Metric]
    halted: str = ""
    offsets: Mapping[str, npt.NDArray[np.float64]] = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        return sc.all_passed(self.metrics) and not self.halted


def simulator_parameters(
    scenario: sc.Scenario, overrides: Mapping[str, Any] | None = None
) -> dict[str, Any]:
    """The simulator node's parameter values for ``scenario`` (declared defaults, then the
    scenario's ``simulator`` section, then ``overrides``: ``{parameter name: value}``)."""
    p = {
        s.param: s.param_default()
        for s in (*decl.SIMULATOR, *decl.INITIAL, *EARTH, *ENVIRONMENT, *SENSOR_RUN)
    }
    p.update(dict(scenario.simulator_parameters))
    p.update(overrides or {})
    if not p["initial.state"] or list(p["initial.state"]) == [0.0]:
        p["initial.state"] = []
    return p


def settings_for(
    scenario: sc.Scenario, overrides: Mapping[str, Any] | None = None
) -> SimulatorSettings:
    """The :class:`SimulatorSettings` the launcher gives the simulator for ``scenario`` (lockstep,
    every lockstep controller a participant, stop at ``duration_s``)."""
    p = simulator_parameters(scenario, overrides)
    return SimulatorSettings(
        vehicle=scenario.vehicle,
        rate_hz=float(p["rate_hz"]),
        publish_every=int(p["publish_every"]),
        mode="lockstep",
        command_timeout_s=float(p["command_timeout_s"]),
        lockstep_controllers=tuple(c.participant for c in scenario.controllers if c.lockstep),
        initial=InitialCondition.from_parameters(p),
        wind_ned_mps=tuple(float(v) for v in p["wind_ned_mps"]),
        stop_at_s=float(scenario.duration_s),
        earth=EarthSettings.from_parameters(p),
        environment=EnvironmentSettings.from_parameters(p),
    )


def controller_gains_file(spec: sc.ControllerSpec) -> str:
    """The gains file a controller of the scenario loads (its ``gains_file`` parameter, else the
    node's default: ``b747_autopilot``, or ``''`` = ``quad_<vehicle>`` for quad_controller)."""
    params = dict(spec.parameters)
    if "gains_file" in params:
        return str(params["gains_file"])
    return "" if spec.executable == "quad_controller" else str(CONTROLLER["gains_file"].default)


#: Per process: (resolved gains file, mtime, size) -> loaded gains (nominal files of a campaign,
#: read by every run; the gains objects are immutable).
_GAINS: dict[tuple[str, int, int], Any] = {}


def _load_gains_cached(name: str) -> Any:
    path = resolve(name, "gains")
    st = path.stat()
    key = (str(path), st.st_mtime_ns, st.st_size)
    gains = _GAINS.get(key)
    if gains is None:
        if len(_GAINS) > 64:
            _GAINS.clear()
        gains = _GAINS[key] = load_gains(path)
    return gains


def build_controllers(
    scenario: sc.Scenario, gains_paths: Mapping[str, Any] | None = None
) -> list[laws.OfflineController]:
    """One :class:`~flight_apps.campaign.laws.OfflineController` per controller of ``scenario``.

    ``gains_paths``: gains file name (as the scenario names it) -> file to load instead, or the
    loaded :class:`~flight_control.autopilot.AutopilotGains` to use (a
    dispersed copy).  Raises ValueError naming the controller for what the campaign path cannot
    fly (a user's own command, a remapped topic)."""
    gains_paths = gains_paths or {}
    out = []
    for spec in scenario.controllers:
        if spec.command or spec.executable not in laws.LAWS:
            raise ValueError(
                f"controller {spec.name}: only the package's controllers fly offline "
                f"({', '.join(laws.LAWS)}), not {spec.executable or ' '.join(spec.command)!r}"
            )
        if spec.params_file or spec.remap:
            raise ValueError(f"controller {spec.name}: params_file and remap do not fly offline")
        params = dict(spec.parameters)
        name = controller_gains_file(spec)
        given = gains_paths.get(name, name)
        path = given if isinstance(given, str) else f"dispersed copy of {name}"
        if spec.executable == "quad_controller":
            gains: Any = laws.quad_controller(params, path)
            default_rate = 100.0
        else:
            # a loaded (dispersed) gains object as it is; a file once per process and content
            gains = given if not isinstance(given, str) else _load_gains_cached(given)
            default_rate = gains.rate_hz
        rate = float(params.get("rate_hz", default_rate))
        law = laws.make_law(spec.executable, gains, 1.0 / rate, params, path)
        engaged = bool(params.get("engaged", CONTROLLER["engaged"].default))
        out.append(laws.OfflineController(spec.name, law, rate, engaged))
    return out


def _signals(x: npt.NDArray[np.float64], out: Any, row: npt.NDArray[np.float64]) -> None:
    """The launcher's recorded signals of state ``x`` and outputs ``out`` into ``row``."""
    row[_I["phi_rad"] : _I["phi_rad"] + 3] = frames.euler_from_quat(x[3:7])
    row[_I["p_radps"] : _I["p_radps"] + 3] = x[10:13]
    for name in (
        "airspeed_mps",
        "alpha_rad",
        "beta_rad",
        "mach",
        "qbar_pa",
        "altitude_m",
        "gamma_rad",
        "chi_rad",
    ):
        row[_I[name]] = getattr(out, name)
    row[_I["north_m"]], row[_I["east_m"]], row[_I["down_m"]] = x[0], x[1], x[2]


class OfflineFlight:
    """One scenario on the campaign path, frame by frame (module docstring): :meth:`frame` flies
    one lockstep frame, :meth:`result` evaluates the criteria on what was recorded.  The parts
    (``built``, ``controllers``, ``held`` setpoints, ``offsets``, the recording arrays ``ts``,
    ``data``, ``xs`` and the frame count ``k``) are public for the compiled path
    (:mod:`flight_apps.campaign.compiled`), which takes over after frame 0.

    Parameters: as :func:`fly_offline`.
    """

    def __init__(
        self,
        scenario: sc.Scenario,
        *,
        plant: Plant | None = None,
        gains_paths: Mapping[str, Any] | None = None,
        simulator_overrides: Mapping[str, Any] | None = None,
        sensor_spec: SuiteSpec | None = None,
    ) -> None:
        self.scenario = scenario
        settings = settings_for(scenario, simulator_overrides)
        self.built = built = build_simulation(settings, plant=plant)
        self.sim, self.rc = built.sim, built.run_control
        self.controllers = build_controllers(scenario, gains_paths)
        #: the sensor suite and estimators when a controller flies on the sensors, else None
        self.sensed: SensedInputs | None = None
        if on_sensors(scenario):
            seed = simulator_parameters(scenario, simulator_overrides)[SENSOR_RUN["seed"].param]
            self.sensed = SensedInputs(
                scenario, sensor_spec, int(seed), self.sim.frame_ns, built.geodetic
            )
        self.end_ns = ns_from_s(scenario.duration_s)
        # the loop ends at the first frame at or after the end (the simulator's stop_at_s)
        self.n_frames = -(-self.end_ns // self.sim.frame_ns) + 1
        self.ts = np.zeros(self.n_frames)
        self.data = np.full((self.n_frames, len(sc.SIGNAL_NAMES)), np.nan)
        self.xs = np.zeros((self.n_frames, 13))
        self.offsets: dict[str, npt.NDArray[np.float64]] = {}
        self.held: dict[str, Any] = {}
        # a controller subscribes ``setpoint/<its setpoint name>`` (relative names)
        self.setpoint_keys = [
            (s, s.topic.lstrip("/").removeprefix("setpoint/")) for s in scenario.setpoints
        ]
        self.halted = ""
        self.k = 0
        self.done = False

    def frame(self) -> bool:
        """Fly one frame (record it, step the due controllers, advance); False once the run is
        over (the end frame recorded, or a halt)."""
        sim, k = self.sim, self.k
        t_ns = sim.t_ns
        x = sim.x
        out = self.built.outputs()
        _signals(x, out, self.data[k])
        self.ts[k] = t_ns * 1e-9
        self.xs[k] = x[:13]
        if k == 0:
            self.offsets = {s.name: s.offsets(self.data[0]) for s in self.scenario.setpoints}
        else:
            for s, key in self.setpoint_keys:
                v = s.value_at(t_ns * 1e-9, self.offsets[s.name])
                self.held[key] = float(v[0]) if v.size == 1 else v
        self.k = k + 1
        if t_ns >= self.end_ns:
            self.done = True
            return False
        xl = [float(v) for v in x[:13]]
        air = {key: float(getattr(out, key)) for key in ("airspeed_mps", "alpha_rad", "beta_rad")}
        act = {ch: float(u) for ch, u in zip(sim.input_names, sim.u_applied, strict=True)}
        sensed = self.sensed
        if sensed is not None:  # the simulator publishes the frame's samples before aero/state
            sensed.frame(t_ns, sim, out)
        sample = None
        for i, c in enumerate(self.controllers):
            if c.due(t_ns):
                own = None if sensed is None else sensed.sample(i, t_ns, act)
                if own is None and sample is None:
                    sample = sample_from_state(t_ns, xl, air, act)
                values = c.step(own if own is not None else sample, self.held)
                sim.command(c.name, c.channels, values, t_ns)
        if not sim.can_advance():
            raise RuntimeError(f"lockstep frame at t = {t_ns * 1e-9:.3f} s not complete")
        reason = self.rc.advance_frame(0.0)
        if reason:
            self.halted = reason
            self.done = True
            return False
        return True

    def result(self) -> OfflineRun:
        """The recording so far and the criteria evaluated on it."""
        k = self.k
        rec = sc.Recording(self.ts[:k], self.data[:k], self.xs[:k])
        metrics = sc.evaluate(self.scenario, rec, self.offsets)
        return OfflineRun(rec, metrics, self.halted, self.offsets)


def fly_offline(
    scenario: sc.Scenario,
    *,
    plant: Plant | None = None,
    gains_paths: Mapping[str, Any] | None = None,
    simulator_overrides: Mapping[str, Any] | None = None,
    sensor_spec: SuiteSpec | None = None,
) -> OfflineRun:
    """Fly ``scenario`` on the campaign path (module docstring) and evaluate its criteria.

    Parameters
    ----------
    scenario : flight_sim.scenario.Scenario
    plant : flight_sim.plant.Plant, optional   instead of loading ``scenario.vehicle``
    gains_paths : {gains file name: path}      dispersed gains files (see
                                               :func:`build_controllers`)
    simulator_overrides : {parameter: value}   simulator node parameters (``initial.*``,
                                               ``wind_ned_mps``, ``sensors.seed``)
    sensor_spec : SuiteSpec, optional          the vehicle's sensors instead of its file's (a
                                               dispersed copy); used when a controller flies
                                               on the sensors (:mod:`~flight_apps.campaign.
                                               sensed`)
    """
    flight = OfflineFlight(
        scenario,
        plant=plant,
        gains_paths=gains_paths,
        simulator_overrides=simulator_overrides,
        sensor_spec=sensor_spec,
    )
    while flight.frame():
        continue  # frame() flies one frame; False once the run is over
    return flight.result()
