# A second path for the held-out check of scenarios/tune/: the velocity profile of
# scenarios/step_turn.yaml (straight, a step into a 0.2 rad/s turn, straight again) on the
# Bullet robot with the real firmware, with the same errors and push as
# paper_path_bullet_push.yaml. The tune never runs it: gains that only fit the paper's path show
# here.
name: step_turn_bullet_push
duration_s: 60
seed: 1
robot:
  backend: bullet
  model: ../../../models/pioneer3dx.yaml
  initial_pose: {x_m: -0.9, y_m: -0.5, theta_deg: 15}
reference:
  type: velocity_profile
  initial_pose: {x_m: 0, y_m: 0, theta_deg: 0}
  knots: [[0, 0.3, 0], [10, 0.3, 0], [10.4, 0.3, 0.2], [25, 0.3, 0.2], [25.4, 0.3, 0]]
formation: {Lh_d_m: 0.3, phi_d_deg: -135}
controller:
  type: stsmc
  period_s: 0.1
  d_m: 0.2
  ke: [1.25, 0.35]
  k: [0.05, 0.1, 0.004, 0.005]
  K: [0.1, 0.1]
  integral_init: zero
  limits: {wheel_max_radps: 12.3}
metrics:
  transient_s: 10
parameter_errors:
  wheel_radius: {relative: 0}
  mass: {relative: 0}
disturbances:
  - {type: force, start_s: 30, duration_s: 0.2, profile: pulse, frame: body, force_n: [0, 0, 0],
     point_m: [-0.06, 0, 0.16]}
