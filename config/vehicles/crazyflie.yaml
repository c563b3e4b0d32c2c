# Bitcraze Crazyflie 2.x, parameters as published by rotorpy (rotorpy/vehicles/crazyflie_params.py,
# rotorpy 3.0.0), which cites: Forster, "System Identification of the Crazyflie 2.0 Nano Quadrocopter",
# ETH Zurich BSc thesis 2015 (k_f, k_m), and Eschmann et al. 2024, "Data-Driven System Identification of
# Quadrotors Subject to Motor Delays", arXiv:2404.07837 (motor time constant).
type: quadrotor
name: crazyflie
description: "Bitcraze Crazyflie 2.x nano quadrotor (same parameters as rotorpy's crazyflie, for the benchmark)"
sources: "rotorpy 3.0.0 crazyflie_params.py; Forster 2015 (inertia); Eschmann et al. 2024"
mass_kg: 0.03                  # [kg] rotorpy (Forster 2015 weighs 27 g without battery guard; rotorpy 30 g)
inertia_kgm2:
  # Inertia from Forster 2015 (measured).  rotorpy's (1.43e-5, 1.43e-5, 2.89e-5) violates the
  # triangle inequality I_x + I_y >= I_z of a real body and is refused by flight_sim.rigid_body.
  ixx: 1.395e-5                # [kg m^2] Forster 2015
  iyy: 1.436e-5                # [kg m^2] Forster 2015
  izz: 2.173e-5                # [kg m^2] Forster 2015
arm_m: 0.043                   # [m] rotorpy d (hub at d/sqrt(2) (+-1, +-1))
k_f: 2.3e-8                    # [N/(rad/s)^2] rotorpy k_eta (Forster 2015)
k_m_m: 0.033913                # [m] rotorpy k_m / k_eta = 7.8e-10 / 2.3e-8
motor_time_constant_s: 0.072   # [s] rotorpy tau_m (Eschmann et al. 2024)
omega_min_radps: 0.0           # [rad/s] rotorpy rotor_speed_min
omega_max_radps: 2500.0        # [rad/s] rotorpy rotor_speed_max (14.5 g thrust per rotor)
drag_nu_kgpm: 1.5e-3           # [kg/m] ASSUMED nu = 1/2 rho C_D A, C_D = 1, A = 0.0025 m^2 (rotorpy sets 0)
drag_mu_kgm2: 5.0e-8           # [kg m^2] ASSUMED rotational drag
