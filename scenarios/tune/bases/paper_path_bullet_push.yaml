# The paper's path on the Bullet robot with the real firmware (paper_path_bullet.yaml), with the
# two things a tune must hold up against: a plant that is not the model (the wheel radius and the
# mass, drawn by the studies beside this file) and a sideways push of 0.2 s at 30 s (its force
# drawn too). The values here are the nominal ones: no error, no push.
name: paper_path_bullet_push
duration_s: 115
seed: 1
robot:
  backend: bullet
  model: ../../../models/pioneer3dx.yaml
  initial_pose: {x_m: -0.8, y_m: -0.5, theta_deg: 20}
reference:
  type: waypoints
  waypoints_m: [[0, 0], [3, 0], [4, 2.5], [7, 2.5], [10, 0.5], [10, 5], [6, 6], [2, 5.5], [0, 3]]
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
