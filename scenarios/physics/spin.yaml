# A validation manoeuvre of the physics convergence study (tools/physics_convergence.py,
# docs/physics_convergence.md): the virtual robot spins in place at 1 rad/s: the follower, 0.3 m away at -135 deg, circles it at 0.3 m/s; the Bullet robot
# with the real firmware under the paper's STSMC, started on its formation point.
name: physics_spin
duration_s: 14
seed: 1
robot:
  backend: bullet
  model: ../../models/pioneer3dx.yaml
  initial_pose: {x_m: -0.412132, y_m: -0.212132, theta_deg: 0}
reference:
  type: velocity_profile
  knots: [[0, 0, 0], [2, 0, 1.0], [14, 0, 1.0]]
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
