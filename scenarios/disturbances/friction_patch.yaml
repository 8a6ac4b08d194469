# paper_path_bullet.yaml over a slippery patch (friction 0.2 against the model's 0.9) that
# covers the straight leg from [4, 2.5] to [7, 2.5] between x = 4.8 m and x = 6.2 m.
name: paper_path_friction_patch
duration_s: 115
seed: 1
robot:
  backend: bullet
  model: ../../models/pioneer3dx.yaml
  # starts off the formation point (-0.41, -0.21, 0 deg) so the reaching phase shows
  initial_pose: {x_m: -0.8, y_m: -0.5, theta_deg: 20}
reference:
  type: waypoints
  waypoints_m: [[0, 0], [3, 0], [4, 2.5], [7, 2.5], [10, 0.5], [10, 5], [6, 6], [2, 5.5], [0, 3]]
  v_max_mps: 0.5
  a_max_mps2: 0.3
  w_max_radps: 1.0
  # the virtual robot's w changes at most 0.5 rad/s^2: the follower, 0.3 m behind at -135 deg,
  # swings through the corners faster than the leader and the firmware turns at most 100 deg/s
  # and 100 deg/s^2; at 1 rad/s^2 the paper's gains lose the formation (README)
  alpha_max_radps2: 0.5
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
  dir: ../../runs/paper_path_friction_patch
disturbances:
  - {type: friction_patch, polygon_m: [[4.8, 1.5], [6.2, 1.5], [6.2, 3.5], [4.8, 3.5]],
     friction: 0.2, lateral_friction: 0.2}
