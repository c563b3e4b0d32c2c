# X500 quadrotor (config/vehicles/x500.yaml, pole-placement gains config/gains/quad_x500.yaml) hovering at
# 10 m climbs 1 m.  Designed vertical loop: zeta 0.8, omega_n 2.5 rad/s, settling 4.6/(zeta omega_n) =
# 2.3 s (seed 001's estimate); overshoot exp(-pi zeta/sqrt(1-zeta^2)) = 1.5 %.
# Offline (flight_control.quadrotor, 100 Hz) the step is inside +-2 % after 1.5 s, overshoot 1.3 %.
name: quad_hover_step
description: "1 m climb from a 10 m hover"
source: "seed 001 hover pole placement; gains file design"
vehicle: x500
mode: lockstep
duration_s: 5.0
simulator:
  rate_hz: 100.0
  initial: {kind: trim, altitude_m: 10.0}
controllers:
  - executable: quad_controller
    parameters: {vehicle: x500, gains_file: quad_x500}
setpoints:
  - name: position
    topic: /setpoint/position       # geometry_msgs/PointStamped, NED [m]
    type: point
    frame_id: ned
    offset_from: [north_m, east_m, down_m]
    schedule:
      - {kind: hold, duration_s: 0.5}
      - {kind: step, value: [0.0, 0.0, -1.0]}
criteria:
  - {name: climb_1m, kind: step, signal: down_m, setpoint: position, component: 2, at_s: 0.5, until_s: 5.0,
     band_pct: 2.0, overshoot_pct_max: 5.0, settling_time_s_max: 2.3}
  - {name: north_held, kind: max_abs, signal: north_m, relative: true, max_abs: 0.05}
  - {name: east_held, kind: max_abs, signal: east_m, relative: true, max_abs: 0.05}
