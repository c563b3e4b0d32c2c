# Monte Carlo of the 747 bank turn (config/scenarios/b747_bank_turn.yaml): mass, inertia, the lateral
# derivatives that set the roll mode and the Dutch roll, the roll gains, the initial altitude and a side wind.
# Dispersion sizes [A]: assumed, typical of a flight-control verification plan (3 % mass, 3 % inertia,
# 10-20 % lateral derivatives, 10 % gains); they are not from a published 747 uncertainty model.
name: b747_bank_turn_mc
description: "30 deg bank turn over mass, inertia, lateral-derivative, gain and wind dispersions"
source: "scenario b747_bank_turn; dispersion sizes assumed [A]"
scenario: b747_bank_turn
runs: 200
seed: 20261218
dispersions:
  - {target: vehicle.mass_kg, apply: scale, dist: normal, mean: 1.0, std: 0.03}
  # the three moments move together (fuel and payload spread along the fuselage) [A]; strongly
  # correlated because the 747's I_xx + I_yy exceeds I_zz by only 3.4 % and the vehicle loader refuses
  # a body that breaks that triangle inequality (independent 5 % draws broke it in 43 of 200 runs)
  - dist: correlated
    members:
      - {target: vehicle.inertia.ixx_kgm2, apply: scale, mean: 1.0, std: 0.03}
      - {target: vehicle.inertia.iyy_kgm2, apply: scale, mean: 1.0, std: 0.03}
      - {target: vehicle.inertia.izz_kgm2, apply: scale, mean: 1.0, std: 0.03}
    correlation: [[1.0, 0.9, 0.9], [0.9, 1.0, 0.9], [0.9, 0.9, 1.0]]
  - {target: vehicle.aero.Cl_p, apply: scale, dist: truncated_normal, mean: 1.0, std: 0.1, low: 0.7, high: 1.3}
  - {target: vehicle.aero.Cl_da, apply: scale, dist: uniform, low: 0.85, high: 1.15}
  - {target: vehicle.aero.Cn_beta, apply: scale, dist: uniform, low: 0.8, high: 1.2}
  - {target: vehicle.aero.Cl_beta, apply: scale, dist: uniform, low: 0.8, high: 1.2}
  - {target: gains.roll.k_p, apply: scale, dist: uniform, low: 0.9, high: 1.1}
  - {target: initial.altitude_m, dist: truncated_normal, mean: 12192.0, std: 150.0, low: 11800.0, high: 12600.0}
  - {target: wind.east_mps, dist: choice, values: [0.0, 5.0, 10.0], weights: [0.5, 0.3, 0.2]}
