# Gains of the X500 class 2 kg quadrotor (config/vehicles/x500.yaml).
vehicle: x500
description: "X500 hover autopilot: pole placement (default) and LQR (Bryson weights)"
method: pole_placement
pole_placement:
  attitude: {zeta: 0.7, omega_n_radps: 8.0}    # 4.6/(0.7*8) = 0.82 s
  velocity_time_constant_s: 0.4
  position_time_constant_s: 5.0                 # k4 = 0.2 (seed)
  altitude: {zeta: 0.8, omega_n_radps: 2.5}
  yaw: {zeta: 0.8, omega_n_radps: 2.0}
lqr:
  longitudinal: {max_state: [0.5, 0.5, 0.3, 2.0], max_input: 1.0}
  lateral: {max_state: [0.5, 0.5, 0.3, 2.0], max_input: 1.0}
  vertical: {max_state: [0.2, 0.5], max_input: 8.0}
  spin: {max_state: [0.2, 1.0], max_input: 0.3}
limits:
  max_tilt_deg: 30.0             # [deg] roll/pitch command limit
  max_speed_mps: 3.0             # [m/s] per heading-frame axis
  max_vertical_speed_mps: 2.0    # [m/s] climb/sink
