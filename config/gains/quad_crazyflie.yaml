# Gains of the Crazyflie 2.x (config/vehicles/crazyflie.yaml).  Its slow motors (tau_m = 0.072 s)
# leave less phase margin than the minidrone's, so the attitude loop is slower (omega_n = 6 rad/s).
vehicle: crazyflie
description: "Crazyflie 2.x hover autopilot: pole placement (default) and LQR (Bryson weights)"
method: pole_placement
pole_placement:
  attitude: {zeta: 0.7, omega_n_radps: 6.0}    # 4.6/(0.7*6) = 1.1 s
  velocity_time_constant_s: 0.5
  position_time_constant_s: 5.0                 # k4 = 0.2 (seed)
  altitude: {zeta: 0.8, omega_n_radps: 2.5}
  yaw: {zeta: 0.8, omega_n_radps: 3.0}
lqr:
  longitudinal: {max_state: [0.5, 0.5, 0.3, 2.0], max_input: 3.0e-4}
  lateral: {max_state: [0.5, 0.5, 0.3, 2.0], max_input: 3.0e-4}
  vertical: {max_state: [0.2, 0.5], max_input: 0.1}
  spin: {max_state: [0.2, 1.0], max_input: 2.0e-4}
limits:
  max_tilt_deg: 30.0             # [deg] roll/pitch command limit
  max_speed_mps: 2.0             # [m/s] per heading-frame axis
  max_vertical_speed_mps: 1.5    # [m/s] climb/sink
