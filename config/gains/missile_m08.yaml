# Longitudinal autopilot gains for missile_m08 (seed 000: 1000 kg, Mach 0.8, 500 m), loaded by
# flight_control.autopilot.load_gains.  Sign: +elevator (delta_m) = nose-down moment (m_deltam = -13.735 1/s^2).
# [D] chosen by flight_control.design.design_missile on seed 000's printed A, B (config/models/seed000_printed.yaml)
#     with the analysis tools (modes named by participation factors, root-locus scans); docs/autopilot.md.
# [A] assumed limit.
# Lateral loops are not designed: seed 000 gives no lateral data.
vehicle: missile_m08
rate_hz: 100.0
source: "flight_control.design.design_missile on seed 000's printed linear model"
pitch_hold:
  k: -2.75                   # [D] largest |K| with all closed-loop pairs zeta >= 0.35 and phase margin >= 45 deg
  variant: PID
  integral_per_s: 0.2        # [D] integral corner a decade below the pitch crossover
  derivative_s: 0.1090909    # [D] = k_q / K: the pitch-rate damper inside the PID (k_q = -0.3 s)
  elevator_limit_deg: 20.0   # [A]
pitch_sas:
  k_theta: -2.75             # [D] = K
  k_q: -0.3                  # [D] root locus: short period zeta 0.211 -> 0.70
  elevator_limit_deg: 20.0   # [A]
altitude_hold:
  k_h_radpm: 0.00175         # [D] largest k_h with zeta >= 0.33 and phase margin >= 45 deg
  k_hdot_radpmps: 0.00175    # [D] k_hdot = 1 s * k_h
  theta_ref_min_deg: -10.0   # [A]
  theta_ref_max_deg: 10.0    # [A]
