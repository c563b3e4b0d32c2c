"""Autopilot loops of seed 001 (Boeing 747 at Mach 0.8, 40,000 ft) as pure discrete-time
controllers.

Every loop is a small class with the same interface, used identically by the ROS controller nodes,
by :mod:`flight_control.offline` and by the tests:

* ``Loop(gains, dt_s)``: ``gains`` a frozen, validated dataclass; ``dt_s`` the sample time [s];
* ``update(...) -> float``: one sample, SI in and out (rad, rad/s, m, m/s; throttle fraction);
* ``reset()``, ``engage(...)`` / ``disengage()`` (bumpless transfer: the first engaged output
  equals the output the actuator had), ``set_gains(**changes) -> GainChange`` (validated; refused
  with a reason and nothing changed);
* class constants ``CHANNEL`` (the actuator finally driven: one of :data:`CONTROL_NAMES`) and
  ``OUTPUT`` (what :meth:`update` returns: an actuator command or the setpoint of an inner loop).

Sign conventions (those of :mod:`flight_sim.aero.base`): positive δe trailing edge down (nose-down
moment), positive δa right aileron down (left-wing-down roll, L_δa < 0), positive δr trailing edge
left (nose-left yaw, N_δr < 0); θ, φ, ψ are the 3-2-1 Euler angles of FRD from NED, p, q, r FRD
body rates.

Loops and the seed's gains
--------------------------
* :class:`PitchHold`  δe = J(s) (θ_r − θ), J = K (1 + k_i/s + k_d s): P (K), PI (K(1 + 1/s)) and
  PID (K(1 + 1/s + s)), K = −0.5 (seed 001 "Designing a Pitch-Hold Controller"; the slide's PID
  line "K(1 + 1/s + 1/s²)" is a transcription slip: the chosen law printed under it is K(1 + 1/s +
  s)).  K < 0 because δe > 0 pitches the nose down.
* :class:`PitchSAS`   δe = −k_θ (θ − θ_r) − k_q q, k_θ = −0.5, k_q = −1 (seed: "from root locus
  choose k_q = −1"); damps the phugoid to ζ ≈ 0.9 and the short period to ζ ≈ 0.7 on the seed's
  A_lon.
* :class:`YawDamper`  δr = −k_r W(s) r, W(s) = s/(s + ω0), ω0 = 0.1 rad/s, k_r = −1.9.  Sign check
  against the model: with k_r < 0 a yaw rate r > 0 (nose right) gives δr > 0, i.e. trailing edge
  left, whose moment N_δr δr < 0 (B_lat ṙ/δr = −0.4859 1/s² in the course file) opposes r: it is a
  damper.  The seed's remark "in a steady right turn r > 0 and δr > 0" is the rudder fighting the
  turn, which the washout removes (W(0) = 0).
* :class:`RollRateLoop`  δa = k_p (p_r − p), k_p = −1 (k_p < 0 because L_δa < 0): pure-roll closed
  loop k_p L_δa/(s − L_p + k_p L_δa), gain 0.248, τ = 1.73 s (seed: ≈ 0.25, ≈ 1.75 s).
* :class:`RollAttitudeLoop`  p_r = k_φ (φ_r − φ), k_φ = 1.5 (seed's outer loop, k_φ > 0), p_r
  limited. :class:`RollAutopilot` chains the two and limits φ_r.
* :class:`AltitudeHold` (θ_r from the altitude error, limited to [θ_min, θ_max]),
  :class:`HeadingHold` (φ_r from the wrapped heading error, limited to ±φ_max) and
  :class:`AirspeedHold` (throttle from the airspeed error) are the outer loops users expect; their
  gains are chosen in :mod:`flight_control.design` and ``docs/autopilot.md``.

Modules by job: :mod:`~flight_control.autopilot.gains` (gains dataclasses),
:mod:`~flight_control.autopilot.loops` (the loops), :mod:`~flight_control.autopilot.gains_file`
(gains files) and :mod:`~flight_control.autopilot.composite` (the full autopilot of one aircraft).
"""

from flight_control.autopilot.composite import (
    AircraftMeasurement,
    AutopilotReference,
    ControlCommand,
    FixedWingAutopilot,
)
from flight_control.autopilot.gains import (
    AIRSPEED_HOLD,
    ALTITUDE_HOLD,
    GAIN_GROUPS,
    HEADING_HOLD,
    PITCH_HOLD,
    PITCH_SAS,
    PITCH_VARIANTS,
    ROLL,
    YAW_DAMPER,
    AirspeedHoldGains,
    AltitudeHoldGains,
    HeadingHoldGains,
    PitchHoldGains,
    PitchSASGains,
    RollGains,
    YawDamperGains,
)
from flight_control.autopilot.gains_file import AutopilotGains, load_gains
from flight_control.autopilot.loops import (
    AILERON,
    ELEVATOR,
    LOOP_CLASSES,
    RUDDER,
    THROTTLE,
    AirspeedHold,
    AltitudeHold,
    HeadingHold,
    PitchHold,
    PitchSAS,
    RollAttitudeLoop,
    RollAutopilot,
    RollRateLoop,
    YawDamper,
)

__all__ = [
    "AILERON",
    "AIRSPEED_HOLD",
    "ALTITUDE_HOLD",
    "ELEVATOR",
    "GAIN_GROUPS",
    "HEADING_HOLD",
    "LOOP_CLASSES",
    "PITCH_HOLD",
    "PITCH_SAS",
    "PITCH_VARIANTS",
    "ROLL",
    "RUDDER",
    "THROTTLE",
    "YAW_DAMPER",
    "AircraftMeasurement",
    "AirspeedHold",
    "AirspeedHoldGains",
    "AltitudeHold",
    "AltitudeHoldGains",
    "AutopilotGains",
    "AutopilotReference",
    "ControlCommand",
    "FixedWingAutopilot",
    "HeadingHold",
    "HeadingHoldGains",
    "PitchHold",
    "PitchHoldGains",
    "PitchSAS",
    "PitchSASGains",
    "RollAttitudeLoop",
    "RollAutopilot",
    "RollGains",
    "RollRateLoop",
    "YawDamper",
    "YawDamperGains",
    "load_gains",
]
