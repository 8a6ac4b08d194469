# The paper's scenario on a path it has never seen: a path drawn from a family of paths with
# sharp turns (reference.path_family), planned with the paper's limits, the paper's gains and
# formation, the kinematic robot behind the real firmware. A study sweeps
# reference.path_family.path_seed (and family) to ask a question over many paths
# (scenarios/claims/paths_*.yaml).
name: path_family
duration_s: 100
seed: 1
robot:
  backend: kinematic
  model: ../models/pioneer3dx.yaml
  # off the formation point (-0.41, -0.21, 0 deg) as on the paper's path
  initial_pose: {x_m: -0.8, y_m: -0.5, theta_deg: 20}
reference:
  type: waypoints
  path_family: {family: turns, path_seed: 1, legs: 6, leg_m: [1.5, 3.0], turn_deg: [60, 150]}
  v_max_mps: 0.5
  a_max_mps2: 0.3
  w_max_radps: 1.0
  alpha_max_radps2: 0.5
formation: {Lh_d_m: 0.3, phi_d_deg: -135}
controller:
  type: stsmc
  period_s: 0.1
  d_m: 0.2
  ke: [1.25, 0.35]
  k: [0.05, 0.1, 0.004, 0.005]
  integral_init: zero
  limits: {wheel_max_radps: 12.3}
metrics:
  transient_s: 10
output:
  dir: ../runs/path_family
