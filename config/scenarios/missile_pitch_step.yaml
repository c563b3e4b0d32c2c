# missile_m08 (seed 000: 1000 kg, M 0.8, 500 m) pitch-attitude hold with the gains designed on the seed's
# printed linear model (config/gains/missile_m08.yaml): +2 deg step.
# Acceptance: steady-state error < 0.05 deg from 12.5 s on, overshoot < 10 % (the offline 6-DOF test
# test_autopilot_nonlinear.py::test_missile_pitch_and_altitude_hold_6dof; linear design zeta_min 0.36).
name: missile_pitch_step
description: "+2 deg pitch step of the seed-000 missile"
source: "seed 000 vehicle; gains by flight_control.design.design_missile"
vehicle: missile_m08
mode: lockstep
duration_s: 16.0
simulator:
  rate_hz: 100.0
  initial: {kind: trim}
controllers:
  - executable: pitch_hold
    parameters: {gains_file: missile_m08}
setpoints:
  - name: pitch
    topic: /setpoint/pitch          # std_msgs/Float64 [rad]
    type: float64
    offset_from: theta_rad
    schedule:
      - {kind: hold, duration_s: 0.5}
      - {kind: step, value_deg: 2.0}
criteria:
  - {name: pitch_step, kind: step, signal: theta_rad, setpoint: pitch, at_s: 0.5, until_s: 16.0,
     final_window_s: 3.5, steady_state_error_max_deg: 0.05, overshoot_pct_max: 10.0}
