# 747 altitude hold (+100 m) and heading hold (+30 deg) at once, auto-throttle holding the airspeed at
# engagement (setpoint/airspeed is not published),
# yaw damper on.  Offline (flight_control.offline, same gains) the pair settles in 41 s (altitude, +-5 m)
# and 41 s (heading, +-1.5 deg) with no overshoot, |beta| 0.6 deg, airspeed within 1.3 m/s.
# Limits: issue 5's climb criteria (overshoot < 5 %), |beta| < 2 deg, airspeed within 5 m/s; settling
# times at 45 s (the offline figure + 10 %, for the one-frame delay of the node chain).
name: b747_altitude_heading
description: "+100 m altitude and +30 deg heading steps together"
source: "issue 5 acceptance values; offline runs of the same loops (docs/autopilot.md)"
vehicle: b747_cruise
mode: lockstep
duration_s: 60.0
simulator:
  rate_hz: 100.0
  initial: {kind: trim}
controllers:
  - executable: altitude_hold      # altitude -> theta_r on its inner pitch hold (elevator) + auto-throttle
    parameters: {gains_file: b747_autopilot}
  - executable: heading_hold       # heading -> phi_r on its inner roll autopilot (aileron)
    parameters: {gains_file: b747_autopilot}
  - executable: yaw_damper         # rudder
    parameters: {gains_file: b747_autopilot}
setpoints:
  - name: altitude
    topic: /setpoint/altitude       # std_msgs/Float64 [m]
    type: float64
    offset_from: altitude_m
    schedule:
      - {kind: hold, duration_s: 1.0}
      - {kind: step, value: 100.0}
  - name: heading
    topic: /setpoint/heading        # std_msgs/Float64 [rad]
    type: float64
    offset_from: psi_rad
    schedule:
      - {kind: hold, duration_s: 1.0}
      - {kind: step, value_deg: 30.0}
criteria:
  - {name: climb, kind: step, signal: altitude_m, setpoint: altitude, at_s: 1.0, until_s: 60.0, band: 5.0,
     overshoot_pct_max: 5.0, settling_time_s_max: 45.0}
  - {name: turn, kind: step, signal: psi_rad, setpoint: heading, at_s: 1.0, until_s: 60.0, band_deg: 1.5,
     overshoot_pct_max: 10.0, settling_time_s_max: 45.0}
  - {name: sideslip, kind: max_abs, signal: beta_rad, max_abs_deg: 2.0}
  - {name: airspeed, kind: max_abs, signal: airspeed_mps, relative: true, max_abs: 5.0}
