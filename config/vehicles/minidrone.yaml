# Minidrone (~70 g, Parrot-Mambo class), the vehicle of seed 001's quadrotor hover design.
# Only I_x comes from the seed; every other value is ASSUMED (marked) to complete a consistent
# ~70 g vehicle: thrust-to-weight ~2, hover at ~70 % of max rotor speed.
type: quadrotor
name: minidrone
description: "Seed 001 minidrone, completed with assumed values for a ~70 g X-configuration quadrotor"
sources: "seed 001 (I_x = 7e-5 kg m^2); all other entries assumed, see comments"
mass_kg: 0.068                 # [kg] ASSUMED (Parrot Mambo class ~63-70 g)
inertia_kgm2:
  ixx: 7.0e-5                  # [kg m^2] seed 001, "I_x = 7 x 10^-5 kg m^2"
  iyy: 7.0e-5                  # [kg m^2] ASSUMED = I_x (symmetric X frame, as the seed assumes)
  izz: 1.2e-4                  # [kg m^2] ASSUMED (flat frame: I_z ~ 1.7 I_x)
arm_m: 0.0625                  # [m] ASSUMED centre-to-hub distance d
k_f: 3.7e-8                    # [N/(rad/s)^2] ASSUMED: 0.333 N per rotor at omega_max -> T/W = 2.0
k_m_m: 0.02                    # [m] ASSUMED torque/thrust ratio k_m (small props: 0.01-0.03 m)
motor_time_constant_s: 0.02    # [s] ASSUMED first-order motor lag
omega_min_radps: 0.0           # [rad/s] ASSUMED
omega_max_radps: 3000.0        # [rad/s] ASSUMED
drag_nu_kgpm: 3.1e-3           # [kg/m] ASSUMED nu = 1/2 rho C_D A, C_D = 1, A = 0.005 m^2 (seed's D = nu V_a^2)
drag_mu_kgm2: 1.3e-7           # [kg m^2] ASSUMED mu ~ rho C_D A_arm l^3, A_arm = 5e-4 m^2, l = 0.06 m (seed's drag moment)
