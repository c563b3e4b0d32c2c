"""Scenarios: what ``fly SCENARIO.yaml`` runs, the setpoint schedules it drives and the acceptance
criteria it checks.  Pure (no ROS import); the launcher is :mod:`flight_apps.fly`.

A scenario file (``config/scenarios/<name>.yaml``, loaded by :func:`load_scenario`) names

* the vehicle, the mode (``lockstep`` | ``realtime``), the duration [s] of sim time and the
  simulator's rate / initial condition (``simulator`` section; keys map onto the simulator node's
  parameters);
* the controller nodes to start (``controllers``): an executable of this package
  (``roll_autopilot`` …) or a full command (a user's own controller), its node name, ROS
  parameters, an optional params file, and whether the simulator waits for it in lockstep
  (``lockstep_rate_hz``);
* logging on/off (the ``analysis`` node records an MCAP bag; ``fly --log-dir`` also turns it on);
* the setpoint schedules (``setpoints``), one per setpoint topic;
* the acceptance criteria (``criteria``), evaluated on the samples the launcher records.

Signals
-------
The launcher records, per published frame (stamp t_k), the signals of :data:`SIGNAL_NAMES`: Euler
angles φ, θ, ψ of FRD w.r.t. NED [rad] and body rates p, q, r in FRD [rad/s] (from ``odom``: the
values ``aero/euler_ned`` / ``aero/rates_frd`` carry), air data (``aero/air_data``: V_a [m/s], α, β
[rad], Mach [-], q̄ [Pa], altitude [m], γ, χ [rad]) and the NED position of the CG [m] (from
``odom``, ENU converted back to NED).  Names end in their unit; thresholds of signals in radians
are written in degrees in YAML (keys ending ``_deg``).

The schedule and criterion definitions are written out in the docstrings of their modules.

The package's modules by job: :mod:`~flight_sim.scenario.schedules` (signals, setpoint schedules),
:mod:`~flight_sim.scenario.criteria` (acceptance criteria, their evaluation and table),
:mod:`~flight_sim.scenario.spec` (the validated scenario) and :mod:`~flight_sim.scenario.loading`
(reading and validating a file).
"""

from flight_sim.scenario.criteria import (
    CRITERION_KINDS,
    Criterion,
    Metric,
    Recording,
    all_passed,
    evaluate,
    format_table,
    step_metrics,
)
from flight_sim.scenario.loading import load_scenario
from flight_sim.scenario.schedules import (
    SEGMENT_KINDS,
    SETPOINT_TYPES,
    SIGNAL_INDEX,
    SIGNAL_NAMES,
    SIGNAL_UNITS,
    Schedule,
    Segment,
    SetpointSpec,
    is_angular,
)
from flight_sim.scenario.spec import MAX_DURATION_S, MODES, SCENARIO, ControllerSpec, Scenario

load = load_scenario

__all__ = [
    "SCENARIO",
    "CRITERION_KINDS",
    "MAX_DURATION_S",
    "MODES",
    "SEGMENT_KINDS",
    "SETPOINT_TYPES",
    "SIGNAL_INDEX",
    "SIGNAL_NAMES",
    "SIGNAL_UNITS",
    "ControllerSpec",
    "Criterion",
    "Metric",
    "Recording",
    "Scenario",
    "Schedule",
    "Segment",
    "SetpointSpec",
    "all_passed",
    "evaluate",
    "format_table",
    "is_angular",
    "load_scenario",
    "step_metrics",
]
