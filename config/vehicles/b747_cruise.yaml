# Boeing 747 at h = 40,000 ft (12,192 m), M = 0.8, u0 = 774 ft/s = 235.9 m/s, steady level flight.
# Stability-derivative model of seed 001 (flight_sim/aero/stability_derivative_model.py).  SI, radians.
#
# Sources:
#   [E]  Etkin & Reid, "Dynamics of Flight: Stability and Control", 3rd ed. (Wiley 1996): Table 6.1
#        (longitudinal), Table 6.5 (lateral), chapter-7 control derivatives, flight condition and mass data,
#        as transcribed in ../shared/reference/b747_etkin.yaml (itself from Heffley & Jewell, NASA CR-2144).
#   [C]  computed here from [E] entries; the formula is on the line.  Conversion at alpha0 = theta0 = 0,
#        constant thrust (seed 001 Table 5.1): CL_alpha = -(Cz_alpha + CD0), CD_alpha = CL0 - Cx_alpha,
#        K = CD_alpha / (2 CL_alpha (CL0 - CL_min)), dCL/dM = -Cz_u/M0, dCD/dM = -(Cx_u + 2 CD0)/M0,
#        dCm/dM = Cm_u/M0 (flight_sim.aero.stability_derivative_model.from_etkin_derivatives).
#   [CF] course-file convention (MIT 16.333 / Stanford AA271a), see the reference file.
#   [A]  assumed by us (not in the sources): physically plausible, used only for limits.
# Body axes of this model = Etkin's stability axes at the reference condition (x along the trim velocity).
# The reference data use Etkin's density 0.3045 kg/m^3 (US76 gives 0.3027 at 40,000 ft, 0.6 % lower):
# the override below is what reproduces the seed's A_lon, B_lon, A_lat.  Remove the `atmosphere`
# section to fly in the US76 atmosphere.
type: fixed_wing
name: b747_cruise
mass_kg: 288660.55         # [C] W / g = 2.83176e6 N / 9.81 m/s^2 (W = 636,636 lb [E])
g_mps2: 9.81               # [E] g used by Etkin's and the seed's 747 numbers (the seed's A_lon has -32.2 ft/s^2)
inertia:                   # [E] stability axes, kg m^2
  ixx_kgm2: 2.47e+7
  iyy_kgm2: 4.49e+7
  izz_kgm2: 6.73e+7
  ixz_kgm2: -2.12e+6      # [E] Etkin's I_zx = integral of z x dm (negative); same convention as flight_sim.rigid_body
atmosphere:
  density_override_kgpm3: 0.3045   # [E] Etkin's density at 40,000 ft (see header)
nominal:
  altitude_m: 12192.0      # [E] 40,000 ft
  airspeed_mps: 235.9      # [E] u0 = 774 ft/s
aero:
  model: stability_derivative
  s_ref_m2: 511.0          # [E] S = 5500 ft^2
  cbar_m: 8.324            # [E] c = 27.31 ft
  span_m: 59.64            # [E] b = 195.68 ft
  mach_ref: 0.7994724      # [C] u0 / a_US76(12,192 m) = 235.9 / 295.07: Mach of the reference condition in our
                           #     atmosphere (Etkin: M = 0.8), so the *_mach terms vanish at the reference trim
  CL0: 0.65406718          # [C] CW0 = W/(0.5 rho u0^2 S) = 2.83176e6/(0.5*0.3045*235.9^2*511) (Etkin: 0.654; theta0 = 0)
  CL_alpha: 4.877          # [C] -(Cz_alpha + CD0) = 4.920 - 0.043   (Cz_alpha = -4.920 [E])
  CL_mach: 0.132588        # [C] -Cz_u / M0 = 0.1060 / 0.79947        (Cz_u = -0.1060 [E])
  CL_q: 5.921              # [C] -Cz_q                                (Cz_q = -5.921 [E]), per q_hat = q c/(2V)
  CL_alphadot: -5.896      # [C] -Cz_alphadot (Cz_alphadot = +5.896 [E], positive: Z_wdot > 0), per alphadot c/(2V)
  CL_de: 0.3648            # [C] -Cz_de                               (Cz_de = -0.3648 [E])
  CD_min: 0.0138461        # [C] CD0 - K CL0^2 = 0.043 - 0.0681478 * 0.654067^2   (CD0 = 0.043 [E])
  K_polar: 0.0681478       # [C] (CL0 - Cx_alpha) / (2 CL_alpha CL0) = (0.654067 - 0.2193) / (2 * 4.877 * 0.654067)
  CL_min: 0.0              # [A] symmetric polar (any CL_min with the K above reproduces Cx_alpha)
  CD_mach: 0.0275182       # [C] -(Cx_u + 2 CD0) / M0 = (0.1080 - 0.086) / 0.79947   (Cx_u = -0.1080 [E])
  CD_de: 3.818e-6          # [C] -Cx_de                               (Cx_de = -3.818e-6 [E])
  Cm0: 0.0                 # [E] trimmed at delta_e = 0 in the reference condition (Etkin's deltas are perturbations)
  Cm_alpha: -1.023         # [E]
  Cm_mach: 0.130461        # [C] Cm_u / M0 = 0.1043 / 0.79947         (Cm_u = 0.1043 [E])
  Cm_q: -23.92             # [E]
  Cm_alphadot: -6.314      # [E]
  Cm_de: -1.444            # [E]
  CY_beta: -0.8771         # [E]
  CY_p: 0.0                # [E]
  CY_r: 0.0                # [E]
  CY_da: 0.0               # [E]
  CY_dr: 0.1146            # [E]
  Cl_beta: -0.2797         # [E]
  Cl_p: -0.3295            # [E]
  Cl_r: 0.3040             # [E]
  Cl_da: -1.368e-2         # [E] positive delta_a = right aileron down -> negative roll
  Cl_dr: 6.976e-3          # [E]
  Cn_beta: 0.1946          # [E]
  Cn_p: -0.04073           # [E]
  Cn_r: -0.2737            # [E]
  Cn_da: -1.973e-4         # [E]
  Cn_dr: -0.1257           # [E]
propulsion:
  model: throttle
  max_thrust_n: 849528.0   # [CF] X_dp = 0.3 m g per unit throttle: 0.3 * 2.83176e6 N (seed B_lon du/d(delta_t) = 9.66 ft/s^2)
  rho_ref_kgpm3: 0.3045    # [A] T_max is given at the reference density
  density_exponent: 0.0    # [CF] Z_dp = M_dp = 0 and constant thrust (C_Tu = -2 CT0); no altitude lapse assumed
  offset_z_m: 0.0          # [CF] M_dp = 0: thrust line through the CG
actuators:                 # [A] typical transport-aircraft values, not from Etkin
  elevator: {min_deg: -22.0, max_deg: 17.0, rate_deg_s: 37.0}
  aileron: {min_deg: -20.0, max_deg: 20.0, rate_deg_s: 40.0}
  rudder: {min_deg: -25.0, max_deg: 25.0, rate_deg_s: 50.0}
  throttle: {min: 0.0, max: 1.0, rate_per_s: 0.5}
validity:                  # [A] linear derivative data about M = 0.8: keep to small angles and nearby Mach
  alpha_min_deg: -5.0
  alpha_max_deg: 12.0
  beta_min_deg: -10.0
  beta_max_deg: 10.0
  mach_min: 0.5
  mach_max: 0.9
