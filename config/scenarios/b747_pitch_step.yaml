# 747 pitch-attitude hold (PID of seed 001, J = K(1 + 1/s + s), K = -0.5): +2 deg step from trim.
# Acceptance value: issue 5 "pitch step steady-state error < 0.05 deg", here over the last 5 s of 30 s
# (offline, flight_control.offline with the same gains, the PID response is inside 0.05 deg from 21 s on,
# overshoot 37 %); overshoot < 60 % (the seed's PI design shows 53 % on the linear model; the PID is lower).
name: b747_pitch_step
description: "+2 deg pitch-attitude step, PID pitch hold"
source: "issue 5 acceptance values; seed 001 pitch-hold design"
vehicle: b747_cruise
mode: lockstep
duration_s: 30.0
simulator:
  rate_hz: 100.0
  initial: {kind: trim}
controllers:
  - executable: pitch_hold
    parameters: {gains_file: b747_autopilot}
setpoints:
  - name: pitch
    topic: /setpoint/pitch          # std_msgs/Float64 [rad]
    type: float64
    offset_from: theta_rad
    schedule:
      - {kind: hold, duration_s: 1.0}
      - {kind: step, value_deg: 2.0}
criteria:
  - {name: pitch_step, kind: step, signal: theta_rad, setpoint: pitch, at_s: 1.0, until_s: 30.0,
     final_window_s: 5.0, steady_state_error_max_deg: 0.05, overshoot_pct_max: 60.0}
