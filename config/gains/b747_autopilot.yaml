# Autopilot gains for b747_cruise (Boeing 747, 40,000 ft, M 0.8).  Loaded by flight_control.autopilot.load_gains.
# Sign conventions of flight_sim/aero/base.py: +elevator = trailing edge down (nose down), +aileron = right
# aileron down (roll left), +rudder = trailing edge left (nose left).  Gains are in SI/radian units; keys
# ending in _deg / _degps are degrees / degrees per second, converted on load.
# [S1] seed 001 "Designing a Pitch-Hold Controller" / "Designing a Roll Controller" (course notes)
# [D]  chosen by flight_control.design.design_b747 on the seed's linear model (docs/autopilot.md)
# [A]  assumed limit (typical transport aircraft; not from the seed)
vehicle: b747_cruise
rate_hz: 100.0              # controller rate (also the offline runner's step)
source: "seed 001 autopilot designs; outer loops designed in docs/autopilot.md"
pitch_hold:
  k: -0.5                   # [S1] K of J = K(1 + 1/s + s); K < 0 since +elevator pitches nose down
  variant: PID              # [S1] P | PI | PID
  integral_per_s: 1.0       # [S1] the "1/s" term of J
  derivative_s: 1.0         # [S1] the "s" term of J (uses the measured theta rate)
  elevator_limit_deg: 15.0  # [A] authority around trim given to the autopilot
pitch_sas:
  k_theta: -0.5             # [S1] "k_theta = -0.5 proportional feedback"
  k_q: -1.0                 # [S1] "from root locus choose k_q = -1"
  elevator_limit_deg: 15.0  # [A]
yaw_damper:
  k_r: -1.9                 # [S1] "choose k_r = -1.9"; with +rudder = nose-left moment this damps (see autopilot.py)
  washout_omega0_radps: 0.1 # [S1] "choose omega_0 = 0.1"
  rudder_limit_deg: 10.0    # [A] yaw-damper authority
roll:
  k_p: -1.0                 # [S1] inner loop, k_p < 0 since +aileron rolls left
  k_phi: 1.5                # [S1] outer loop
  p_ref_limit_degps: 6.0    # [A] commanded roll rate limit (passenger comfort)
  phi_ref_limit_deg: 35.0   # [A]
  aileron_limit_deg: 20.0   # [A]
altitude_hold:
  k_h_radpm: 0.0005         # [D]
  k_hdot_radpmps: 0.005     # [D]
  theta_ref_min_deg: -5.0   # [A] commanded pitch limits
  theta_ref_max_deg: 8.0    # [A]
heading_hold:
  k_psi: 1.0                # [D]
  phi_ref_limit_deg: 30.0   # [A] commanded bank limit
airspeed_hold:
  k_v_per_mps: 0.05         # [D]
  ki_v_per_m: 0.005         # [D]
