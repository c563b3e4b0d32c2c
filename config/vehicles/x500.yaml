# Holybro X500 (V2) class ~2 kg quadrotor, from the PX4 Gazebo (gz) model x500 / x500_base
# (PX4-Autopilot Tools/simulation/gz/models, model.sdf): mass, inertia, motorConstant,
# momentConstant, maxRotVelocity, timeConstantUp/Down, rotor poses (+-0.174, +-0.174) m.
type: quadrotor
name: x500
description: "Holybro X500 class 2 kg quadrotor (PX4 gz x500 model values)"
sources: "PX4-Autopilot gz models x500 and x500_base model.sdf; drag values assumed"
mass_kg: 2.0                   # [kg] PX4 gz x500_base <mass>
inertia_kgm2:
  ixx: 0.02166666666666667     # [kg m^2] PX4 gz x500_base
  iyy: 0.02166666666666667     # [kg m^2] PX4 gz x500_base
  izz: 0.04000000000000001     # [kg m^2] PX4 gz x500_base
arm_m: 0.2460732               # [m] sqrt(2) * 0.174 (PX4 gz rotor poses at (+-0.174, +-0.174))
k_f: 8.54858e-6                # [N/(rad/s)^2] PX4 gz motorConstant
k_m_m: 0.016                   # [m] PX4 gz momentConstant (torque = momentConstant * thrust)
motor_time_constant_s: 0.01875 # [s] mean of PX4 gz timeConstantUp 0.0125 s and timeConstantDown 0.025 s
omega_min_radps: 0.0           # [rad/s] ASSUMED
omega_max_radps: 1000.0        # [rad/s] PX4 gz maxRotVelocity
drag_nu_kgpm: 0.037            # [kg/m] ASSUMED nu = 1/2 rho C_D A, C_D = 1, A = 0.06 m^2
drag_mu_kgm2: 1.0e-4           # [kg m^2] ASSUMED rotational drag
