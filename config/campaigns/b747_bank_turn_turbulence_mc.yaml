# Monte Carlo of the 747 bank turn in moderate Dryden turbulence (config/scenarios/b747_bank_turn_turbulence.yaml):
# a new turbulence seed per run (the gust sequence), mass, roll damping, the roll gain and a side wind.
# Dispersion sizes [A]: as b747_bank_turn_mc (assumed; not from a published 747 uncertainty model).
name: b747_bank_turn_turbulence_mc
description: "30 deg bank turn in moderate Dryden turbulence over turbulence seed, mass, Cl_p, gain and wind"
source: "scenario b747_bank_turn_turbulence; dispersion sizes assumed [A]"
scenario: b747_bank_turn_turbulence
runs: 200
seed: 20261220
dispersions:
  # the simulator's environment.turbulence_seed (rounded to a whole number): the run's gust sequence
  - {target: environment.turbulence_seed, dist: uniform, low: 0.0, high: 1000000000.0}
  - {target: vehicle.mass_kg, apply: scale, dist: normal, mean: 1.0, std: 0.03}
  - {target: vehicle.aero.Cl_p, apply: scale, dist: truncated_normal, mean: 1.0, std: 0.1, low: 0.7, high: 1.3}
  - {target: gains.roll.k_p, apply: scale, dist: uniform, low: 0.9, high: 1.1}
  - {target: wind.east_mps, dist: choice, values: [0.0, 5.0, 10.0], weights: [0.5, 0.3, 0.2]}
