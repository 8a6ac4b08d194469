# A validation manoeuvre of the physics convergence study (tools/physics_convergence.py,
# docs/physics_convergence.md): a circle of 1 m radius at 0.4 m/s; the Bullet robot
# with the real firmware under the paper's STSMC, started on its formation point.
name: physics_circle
duration_s: 14
seed: 1
robot:
  backend: bullet
  model: ../../models/pioneer3dx.yaml
  initial_pose: {x_m: -0.412132, y_m: -0.212132, theta_deg: 0}
reference:
  type: velocity_profile
  knots: [[0, 0, 0], [1.5, 0.4, 0.4], [14, 0.4, 0.4]]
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
  transient_s: 0
