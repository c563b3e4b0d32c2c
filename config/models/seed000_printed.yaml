# Seed 000 ("Control of aircraft — flight mechanics", J.-P. Nouaille, 2023), numerical application
# (1000 kg, Mach 0.8, 500 m): the state matrices EXACTLY AS PRINTED on the "State matrices" page.
# This is a reference model, not the vehicle: its m_alpha = -13.2258 and m_deltam = -13.735 are the
# table-based values (-32.26, -33.51) times l_ref = 0.41 (docs/seed000_findings.md).  The vehicle file
# config/vehicles/missile_m08.yaml follows the table instead.  The seed's modes, transfer functions,
# static gains and settling times were computed from these matrices, so the analysis tools reproduce
# them from this file.
name: seed000_printed
description: "Seed-000 longitudinal model (V_rel, gamma_rad, alpha_rad, q_radps, theta_rad, z_m) as printed"
provenance: "Seed 000 numerical application, page 'State matrices' (A 6x6, B 6x1), delta_tau = 0"
airspeed_mps: 270.6795          # A[z, gamma] = V_eq as printed
g_mps2: 9.81                    # seed: g0 = 9.81 m/s^2
states:
  - {name: V_rel, unit: "-", doc: "relative speed deviation dV/V_eq"}
  - {name: gamma_rad, unit: rad, doc: "flight-path angle"}
  - {name: alpha_rad, unit: rad, doc: "incidence"}
  - {name: q_radps, unit: rad/s, doc: "pitch rate"}
  - {name: theta_rad, unit: rad, doc: "pitch angle"}
  - {name: z_m, unit: m, doc: "altitude, positive up"}
inputs:
  - {name: elevator, unit: rad, doc: "delta_m, equivalent pitch fin deflection (positive: nose-down moment)"}
outputs:
  - {name: V_rel, unit: "-"}
  - {name: gamma_rad, unit: rad}
  - {name: alpha_rad, unit: rad}
  - {name: q_radps, unit: rad/s}
  - {name: theta_rad, unit: rad}
  - {name: z_m, unit: m}
  # Gamma_z = -V_eq (Z_alpha alpha + Z_deltam delta_m) (seed "transfer function for acceleration"):
  # acceleration along the aerodynamic z axis (down), with Z_alpha = 0.7884, Z_deltam = 0.1798.
  - {name: gamma_z_mps2, unit: m/s^2, doc: "normal acceleration along z_a (positive down), seed formula"}
A:
  - [-0.0146, -0.0362, -0.0011, 0.0, 0.0, 0.0]
  - [0.0716, 0.0, 0.7884, 0.0, 0.0, 0.0]
  - [-0.0716, 0.0, -0.7884, 1.0, 0.0, 0.0]
  - [0.0, 0.0, -13.2258, -0.7808, 0.0, 0.0]
  - [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]
  - [0.0, 270.6795, 0.0, 0.0, 0.0, 0.0]
B:
  - [0.0]
  - [0.1798]
  - [-0.1798]
  - [-13.735]
  - [0.0]
  - [0.0]
C:
  - [1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  - [0.0, 1.0, 0.0, 0.0, 0.0, 0.0]
  - [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]
  - [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]
  - [0.0, 0.0, 0.0, 0.0, 1.0, 0.0]
  - [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
  - [0.0, 0.0, -213.4037, 0.0, 0.0, 0.0]    # -270.6795 * 0.7884
D:
  - [0.0]
  - [0.0]
  - [0.0]
  - [0.0]
  - [0.0]
  - [0.0]
  - [-48.6682]                              # -270.6795 * 0.1798
