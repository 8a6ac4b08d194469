# A drawn path (scenarios/path_family.yaml) on the Bullet robot with the real firmware, with what
# a robustness study draws: the wheel radius and the mass that are not the model's, and a
# sideways push of 0.2 s at 30 s. The values here are the nominal ones: no error, no push.
name: path_family_bullet_push
duration_s: 100
seed: 1
robot:
  backend: bullet
  model: ../../../models/pioneer3dx.yaml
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
