# Monte Carlo of the X500's 1 m climb (config/scenarios/quad_hover_step.yaml): mass (payload), inertia,
# thrust coefficient, motor lag and a steady wind; the controller keeps its nominal design (the node's
# quad_controller designs on the nominal vehicle file).  Sizes [A] assumed.
name: quad_hover_step_mc
description: "1 m climb over payload, inertia, thrust-coefficient, motor-lag and wind dispersions"
source: "scenario quad_hover_step; dispersion sizes assumed [A]"
scenario: quad_hover_step
runs: 100
seed: 5
dispersions:
  - {target: vehicle.mass_kg, apply: scale, dist: truncated_normal, mean: 1.0, std: 0.05, low: 0.9, high: 1.15}
  - {target: vehicle.inertia_kgm2.ixx, apply: scale, dist: uniform, low: 0.9, high: 1.1}
  - {target: vehicle.k_f, apply: scale, dist: normal, mean: 1.0, std: 0.03}
  - {target: vehicle.motor_time_constant_s, apply: set, dist: choice, values: [0.0125, 0.01875, 0.025]}
  - {target: wind.north_mps, dist: uniform, low: -2.0, high: 2.0}
