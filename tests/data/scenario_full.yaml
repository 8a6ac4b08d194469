# a valid scenario that sets every key (tests/sim/scenario_loader_test.cpp)
name: full_scenario-1.0
duration_s: 80
seed: 18446744073709551615
physics_rate_hz: 500
divergence_Lh_e_m: 20
robot:
  backend: kinematic
  model: ../../models/pioneer3dx.yaml
  initial_pose: {x_m: 0.5, y_m: -0.25, theta_deg: 90}
reference:
  type: waypoints
  waypoints_m: [[0, 0], [2, 0], [2, 2]]
  v_max_mps: 0.4
  a_max_mps2: 0.2
  w_max_radps: 0.8
  a_lat_max_mps2: 0.5
  ds_m: 0.01
formation: {Lh_d_m: 0.5, phi_d_deg: -90}
controller:
  type: smc_bl
  period_s: 0.05
  d_m: 0.15
  ke: [1.0, 0.5]
  k: [0.1, 0.2, 0.01, 0.02]
  K: [0.3, 0.4]
  boundary_layer: [0.1, 0.2]
  integral_init: cancel_initial_error
  limits: {v_max_mps: 1.2, w_max_radps: 3, wheel_max_radps: 12}
metrics:
  transient_s: 5
  settling_band: [0.01, 0.02]
  reaching_band: [0.03, 0.04]
  dwell_s: 1.5
output: {dir: runs/full}
