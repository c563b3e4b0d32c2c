# Seed 000 ("Control of aircraft — flight mechanics", J.-P. Nouaille, 2023), numerical application:
# a 1000 kg tail-controlled vehicle at Mach 0.8, 500 m.  Values marked [S000] are the seed's table;
# values marked [ASSUMED] are not in the seed and were chosen (physically sensible, reasoning given)
# so that the vehicle flies in 6-DOF.  Lengths along the body x axis are measured from the nose tip,
# positive forward (the seed's x_G = -4.10 m is 4.10 m behind the nose).
# Trim at the seed's condition: flight-analyze trim --vehicle missile_m08 (US76), add --density 1.170
# for the seed's rho.  See docs/seed000_findings.md for the m_alpha/m_deltam finding.
type: fixed_wing
name: missile_m08
mass_kg: 1000.0                 # [S000] m
g_mps2: 9.81                    # [S000] "flat earth with constant acceleration of gravity g0 = 9.81"
inertia:
  ixx_kgm2: 30.0                # [ASSUMED] slender body, ~0.41 m diameter: m r^2 / 2 ~ 21, rounded up for fins
  iyy_kgm2: 4552.0              # [S000] I_YY
  izz_kgm2: 4552.0              # [ASSUMED] cruciform symmetry: I_zz = I_yy
  ixz_kgm2: 0.0                 # [ASSUMED] principal axes (seed: "aircraft axes are the inertial principal axes")
nominal:
  altitude_m: 500.0             # [S000] z
  airspeed_mps: 270.695804      # [S000] M = 0.8 times US76 a(500 m) = 338.369755 m/s
aero:
  model: coefficient
  s_ref_m2: 0.132               # [S000] S_ref
  l_ref_m: 0.41                 # [S000] l_ref
  cz_alpha: 37.34               # [S000] C_z_alpha [1/rad]
  cz_deltam: 8.60               # [S000] C_z_deltam [1/rad]
  alpha0_deg: 0.0               # [S000] alpha_0 (incidence for null lift and null fin deflection)
  cm0: 0.0                      # [S000] delta_m0 = 0 deg (deflection at equilibrium for null lift) => C_m0 = 0
  cx0: 0.350                    # [S000] C_x0
  k_polar: 0.00024976           # [S000] k, C_x = C_x0 + k C_z^2
  x_m: -0.696                   # [S000] X = x_F - x_G [m] (static margin X/l_ref = -1.697 cal, stable)
  y_m: -3.139                   # [S000] Y = x_Fdm - x_G [m]
  cm_q: -1011.0                 # [S000] Cm_q (multiplies l_ref q / V)
  x_ref_m: -4.10                # [S000] x_G: the table's CG is the moment reference point
  # Lateral-directional set [ASSUMED]: cruciform symmetry of a tail-controlled body maps the pitch data
  # onto yaw: C_Y_beta = -C_z_alpha, C_Y_deltan = +C_z_deltam (rudder TE left -> force to the right),
  # C_n_beta = (X/l_ref) C_Y_beta = +63.39, C_n_deltan = (Y/l_ref) C_Y_deltan = -65.84, C_n_r = Cm_q.
  cy_beta: -37.34
  cy_deltan: 8.60
  cn_beta: 63.39
  cn_deltan: -65.84
  cn_r: -1011.0
  # Roll [ASSUMED]: damping C_l_p = -30 gives L_p = Q S l^2 C_lp / (I_xx V) ~ -3.5 1/s at trim;
  # aileron C_l_deltal = -1.0 (base.py sign: positive aileron, negative roll moment) gives ~100 deg/s
  # steady roll rate per 5 deg; a small C_l_beta = -0.1 has the sign the seeds list as stable.
  cl_p: -30.0
  cl_deltal: -1.0
  cl_beta: -0.1
propulsion:
  model: rocket                 # [S000] F = q_e(tau) g0 ISP + (P_e - P_a) A_e
  isp_s: 250.0                  # [ASSUMED] solid sustainer
  mass_flow_min_kgps: 0.0       # [ASSUMED]
  mass_flow_max_kgps: 2.0       # [ASSUMED] 4.9 kN at full throttle; F_eq = 1986 N needs tau ~ 0.41
  exit_pressure_pa: 95000.0     # [ASSUMED] near-adapted nozzle at 500 m (P_a = 95 461 Pa)
  exit_area_m2: 0.01            # [ASSUMED]
  g0_mps2: 9.81                 # [S000] g0 in the ISP definition
actuators:
  elevator: {min_deg: -25.0, max_deg: 25.0, rate_deg_s: 300.0}   # [ASSUMED] fin limits
  aileron: {min_deg: -25.0, max_deg: 25.0, rate_deg_s: 300.0}    # [ASSUMED]
  rudder: {min_deg: -25.0, max_deg: 25.0, rate_deg_s: 300.0}     # [ASSUMED]
  throttle: {min: 0.0, max: 1.0, rate_per_s: 2.0}                # [ASSUMED]
validity:
  # [ASSUMED] the seed's coefficients are a linearization at Mach 0.8; keep to small angles and a Mach band
  alpha_min_deg: -15.0
  alpha_max_deg: 15.0
  beta_min_deg: -15.0
  beta_max_deg: 15.0
  mach_min: 0.5
  mach_max: 1.0
