# A test problem for `twistbench tune` with a known optimum (tests/study/tune_test.cpp): the ideal
# unicycle follows a virtual robot along a straight line at constant speed in the paper's formation (Lh_d 0.3 m,
# phi_d -135 deg, d 0.2 m). Started on its formation point, the robot's errors are zero at t = 0
# and, the model being exact, stay zero; anywhere else they are not. The formation point of the
# virtual robot at (0, 0) heading 0: h = 0.3 (cos -135 deg, sin -135 deg) = (-0.212132, -0.212132),
# the robot's centre d = 0.2 m behind h: (-0.412132, -0.212132), heading 0.
name: line_ideal
duration_s: 8
seed: 1
robot:
  backend: kinematic
  model: ../../../models/pioneer3dx.yaml
  initial_pose: {x_m: -0.8, y_m: -0.5, theta_deg: 0}
  firmware: ideal
reference:
  # at 0.3 m/s from t = 0: the sampled law's feed-forward is exact on a constant (v, w)
  type: velocity_profile
  knots: [[0, 0.3, 0]]
formation: {Lh_d_m: 0.3, phi_d_deg: -135}
controller:
  type: stsmc
  period_s: 0.1
  d_m: 0.2
  ke: [1.25, 0.35]
  k: [0.05, 0.1, 0.004, 0.005]
  integral_init: zero
metrics:
  transient_s: 0
