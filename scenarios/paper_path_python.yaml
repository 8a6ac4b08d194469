# The paper's experiment (paper_path.yaml) with a control law written in Python: laws/pi_s.py,
# proportional-integral on s (STSMC without its discontinuous terms), given what a built-in law
# is given each period. The other laws' keys stay, so that a study's `controllers` list can put
# stsmc and smc beside it on this file (studies/python_law.yaml).
name: paper_path_python
duration_s: 115
seed: 1
robot:
  backend: kinematic
  model: ../models/pioneer3dx.yaml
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
  type: python
  python:
    module: laws/pi_s.py
    class: PiS
    params: {kp: 0.1, ki: 0.005}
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
  dir: ../runs/paper_path_python
