# Autopilot gains for b747_cruise (Boeing 747, 40,000 ft, M 0.8), loaded by flight_control.autopilot.load_gains.
# Sign conventions (flight_sim/aero/base.py): +elevator = trailing edge down (nose down), +aileron = right
# aileron down (roll left), +rudder = trailing edge left (nose left).  Gains in SI/radian units; keys ending
# in _deg / _degps are degrees / degrees per second, converted on load.
# [S1] seed 001 "Designing a Pitch-Hold Controller" / "Designing a Roll Controller" (course notes)
# [D]  chosen by flight_control.design.design_b747 on the seed's linear model and checked on the 6-DOF plant
#      (docs/autopilot.md shows the root loci / scans)
# [A]  assumed limit (typical transport aircraft; not from the seed)
vehicle: b747_cruise
rate_hz: 100.0               # controller rate (also the offline runner's step)
source: "seed 001 autopilot designs; roll/turn-coordination, altitude, heading and speed loops in docs/autopilot.md"
pitch_hold:
  k: -0.5                    # [S1] K of J = K(1 + 1/s + s); K < 0 because +elevator pitches the nose down
  variant: PID               # [S1] P | PI | PID
  integral_per_s: 1.0        # [S1] the "1/s" term of J
  derivative_s: 1.0          # [S1] the "s" term of J (flown on the measured theta rate)
  elevator_limit_deg: 15.0   # [A] autopilot authority around trim
pitch_sas:
  k_theta: -0.5              # [S1] "k_theta = -0.5 proportional feedback"
  k_q: -1.0                  # [S1] "from root locus choose k_q = -1"
  elevator_limit_deg: 15.0   # [A]
yaw_damper:
  k_r: -1.9                  # [S1] "choose k_r = -1.9"; with +rudder = nose-left moment this damps (autopilot.py)
  washout_omega0_radps: 0.1  # [S1] "choose omega_0 = 0.1"
  k_beta: 2.0                # [D] sideslip-to-rudder turn coordination (seed: none); keeps |beta| < 1 deg in a 30 deg roll
  rudder_limit_deg: 10.0     # [A] yaw-damper authority
roll:
  k_p: -3.0                  # [D] seed -1 (tau 1.73 s, pure roll); -3 gives tau 1.16 s and a faster bank capture
  k_phi: 1.5                 # [S1] outer loop
  ki_phi_per_s2: 0.05        # [D] outer integral: a steady turn needs steady aileron (seed P loop leaves ~2 % bank error)
  p_ref_limit_degps: 10.0    # [A] commanded roll-rate limit
  phi_ref_limit_deg: 35.0    # [A]
  aileron_limit_deg: 20.0    # [A] = the vehicle file's aileron limit
altitude_hold:
  k_h_radpm: 0.0007          # [D] largest k_h keeping every closed-loop pair at zeta >= 0.3 (with auto-throttle)
  k_hdot_radpmps: 0.0035     # [D] k_hdot = 5 s * k_h
  theta_ref_min_deg: -5.0    # [A] commanded pitch limits
  theta_ref_max_deg: 8.0     # [A]
heading_hold:
  k_psi: 2.0                 # [D] a 15 deg heading error asks for the 30 deg bank limit
  phi_ref_limit_deg: 30.0    # [A] commanded bank limit
airspeed_hold:
  k_v_per_mps: 0.1           # [D] auto-throttle; needed by altitude hold (elevator-only altitude hold is unstable here)
  ki_v_per_m: 0.01           # [D]
