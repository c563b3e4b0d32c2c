# Gains of the seed 001 minidrone (config/vehicles/minidrone.yaml).
# Pole placement follows the seed: inner settling 4.6/(zeta omega_n) ~ 0.7 s, position T_y = 5 s (k4 = 0.2).
vehicle: minidrone
description: "Seed 001 hover autopilot: pole placement (default) and LQR (Bryson weights)"
method: pole_placement            # pole_placement | lqr
pole_placement:
  attitude: {zeta: 0.7, omega_n_radps: 10.0}   # roll & pitch: 4.6/(0.7*10) = 0.66 s (seed: ~0.7 s)
  velocity_time_constant_s: 0.3                 # T_v [s] -> k3 = k2/(g T_v); between inner and outer loops
  position_time_constant_s: 5.0                 # T_y [s] -> k4 = 1/T_y = 0.2 (seed)
  altitude: {zeta: 0.8, omega_n_radps: 3.0}
  yaw: {zeta: 0.8, omega_n_radps: 4.0}
lqr:
  # Bryson's rule: Q = diag(1/max_state^2), R = 1/max_input^2.
  longitudinal: {max_state: [0.5, 0.5, 0.3, 2.0], max_input: 2.0e-3}   # (x m, u m/s, theta rad, q rad/s), M_c N m
  lateral: {max_state: [0.5, 0.5, 0.3, 2.0], max_input: 2.0e-3}        # (y m, v m/s, phi rad, p rad/s), L_c N m
  vertical: {max_state: [0.2, 0.5], max_input: 0.3}                      # (z m, w m/s), Z_c N
  spin: {max_state: [0.2, 1.0], max_input: 1.0e-3}                       # (psi rad, r rad/s), N_c N m
limits:
  max_tilt_deg: 30.0             # [deg] roll/pitch command limit
  max_speed_mps: 2.0             # [m/s] per heading-frame axis
  max_vertical_speed_mps: 1.5    # [m/s] climb/sink
