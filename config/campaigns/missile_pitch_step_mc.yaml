# Monte Carlo of the seed-000 missile's +2 deg pitch step (config/scenarios/missile_pitch_step.yaml): mass,
# roll inertia, static margin and control power, the pitch-hold gain.  Sizes [A] assumed.
name: missile_pitch_step_mc
description: "+2 deg pitch step over mass, inertia, aerodynamic and gain dispersions"
source: "scenario missile_pitch_step; dispersion sizes assumed [A]"
scenario: missile_pitch_step
runs: 100
seed: 16
dispersions:
  - {target: vehicle.mass_kg, apply: scale, dist: normal, mean: 1.0, std: 0.02}
  # roll inertia only: I_yy = I_zz (cruciform) with I_xx = 30 leaves I_yy no room under the triangle
  # inequality I_xx + I_zz >= I_yy that the vehicle loader enforces
  - {target: vehicle.inertia.ixx_kgm2, apply: scale, dist: normal, mean: 1.0, std: 0.05}
  - dist: correlated                       # lift slope and fin effectiveness share the same Mach error [A]
    members:
      - {target: vehicle.aero.cz_alpha, apply: scale, mean: 1.0, std: 0.05}
      - {target: vehicle.aero.cz_deltam, apply: scale, mean: 1.0, std: 0.08}
    correlation: [[1.0, 0.5], [0.5, 1.0]]
  - {target: vehicle.aero.x_m, apply: add, dist: uniform, low: -0.05, high: 0.05}
  - {target: gains.pitch_hold.k, apply: scale, dist: uniform, low: 0.9, high: 1.1}
