# missile_m08 pitch hold (gains config/gains/missile_m08.yaml) flown through the other schedule kinds:
# a +-1 deg doublet (1 s each way, the classic identification input; logged with --log-dir it is the
# input of `flight-analyze bag identify`), then a 2 deg ramp over 4 s, then hold.
# Criteria: the attitude follows the ramp within 0.5 deg (a type-1 loop with integral action lags a ramp
# by a bounded error) and is within 0.05 deg of the final value from 11 s after the ramp's end (issue 5's
# steady-state figure; the 2 deg step of missile_pitch_step needs 12 s: the integral corner is 0.2 1/s,
# and after the ramp the integral's slow tail peaks at 0.075 deg 5 s after the ramp's end); the doublet's
# peak response stays under 1.1 deg (the 10 % overshoot limit of the step, applied to the 1 deg pulse).
name: missile_pitch_doublet
description: "pitch doublet, ramp and hold of the seed-000 missile"
source: "seed 000 vehicle; gains by flight_control.design.design_missile"
vehicle: missile_m08
mode: lockstep
duration_s: 24.0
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
      - {kind: doublet, amplitude_deg: 1.0, duration_s: 2.0}
      - {kind: hold, duration_s: 2.5}
      - {kind: ramp, value_deg: 2.0, duration_s: 4.0}
      - {kind: hold}
criteria:
  - {name: doublet_peak, kind: max_abs, signal: theta_rad, relative: true, from_s: 0.0, until_s: 5.0,
     max_abs_deg: 1.1}
  - {name: ramp_tracking, kind: track, signal: theta_rad, setpoint: pitch, from_s: 5.0, until_s: 9.0,
     max_error_max_deg: 0.5}
  - {name: final_hold, kind: track, signal: theta_rad, setpoint: pitch, from_s: 20.0, until_s: 24.0,
     max_error_max_deg: 0.05}
