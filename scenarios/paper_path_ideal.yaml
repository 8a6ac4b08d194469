# The paper's idealised case: its experiment (paper_path.yaml) on the ideal unicycle of eq. (1),
# with no firmware (`firmware: ideal`: no ramps, no caps) and the reference as first planned
# (no angular-acceleration limit). This is what the paper's 2-D simulation assumes; the real
# Pioneer's firmware cannot follow it (README, "The paper's gains on the real firmware").
name: paper_path_ideal
duration_s: 75
seed: 1
robot:
  backend: kinematic
  model: ../models/pioneer3dx.yaml
  # starts off the formation point (-0.41, -0.21, 0 deg) so the reaching phase shows
  initial_pose: {x_m: -0.8, y_m: -0.5, theta_deg: 20}
  firmware: ideal
reference:
  type: waypoints
  waypoints_m: [[0, 0], [3, 0], [4, 2.5], [7, 2.5], [10, 0.5], [10, 5], [6, 6], [2, 5.5], [0, 3]]
  v_max_mps: 0.5
  a_max_mps2: 0.3
  w_max_radps: 1.0
formation: {Lh_d_m: 0.3, phi_d_deg: -135}
controller:
  type: stsmc
  period_s: 0.1
  d_m: 0.2
  ke: [1.25, 0.35]
  k: [0.05, 0.1, 0.004, 0.005]
  integral_init: zero
  # the Pioneer's wheel speed at its ~1.2 m/s top speed (models/pioneer3dx.yaml)
  limits: {wheel_max_radps: 12.3}
metrics:
  transient_s: 10
output:
  dir: ../runs/paper_path_ideal
