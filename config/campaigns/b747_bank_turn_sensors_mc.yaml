# Monte Carlo of the 747 bank turn flown on the sensors (config/scenarios/b747_bank_turn_sensors.yaml): every
# controller closes its loops on the estimate of flight_control.sensor_fusion (docs/sensors.md). Dispersed:
# the sensor seed (a new draw of every turn-on bias, scale factor, misalignment and noise sequence per run),
# the part figures the estimate is most sensitive to, and mass and roll damping as in b747_bank_turn_mc.
# Dispersion sizes [A]: assumed (a part's figures spread over its batch: noise densities 0.7-1.5 x the data
# sheet's typical value, the 3-sigma turn-on limits 0.5-1.5 x); not from a published sensor population.
name: b747_bank_turn_sensors_mc
description: "30 deg bank turn on the sensors over sensor seed, part figures, mass and roll damping"
source: "scenario b747_bank_turn_sensors; dispersion sizes assumed [A]"
scenario: b747_bank_turn_sensors
runs: 100
seed: 20261219
dispersions:
  # the simulator's sensors.seed (rounded to a whole number): biases, scale factors and noise of the run
  - {target: sensors.seed, dist: uniform, low: 0.0, high: 1000000000.0}
  - {target: sensors.imu.gyro_noise_density_radps_rthz, apply: scale, dist: uniform, low: 0.7, high: 1.5}
  - {target: sensors.imu.gyro_bias_sigma_radps, apply: scale, dist: uniform, low: 0.5, high: 1.5}
  - {target: sensors.imu.accel_noise_density_mps2_rthz, apply: scale, dist: uniform, low: 0.7, high: 1.5}
  - {target: sensors.imu.accel_scale_sigma_nd, apply: scale, dist: uniform, low: 0.5, high: 1.5}
  - {target: sensors.pitot.offset_sigma_pa, apply: scale, dist: uniform, low: 0.5, high: 1.5}
  - {target: sensors.vanes.offset_sigma_deg, apply: scale, dist: uniform, low: 0.5, high: 1.5}
  - {target: sensors.gnss.horizontal_sigma_m, apply: scale, dist: uniform, low: 0.7, high: 1.5}
  - {target: vehicle.mass_kg, apply: scale, dist: normal, mean: 1.0, std: 0.03}
  - {target: vehicle.aero.Cl_p, apply: scale, dist: truncated_normal, mean: 1.0, std: 0.1, low: 0.7, high: 1.3}
