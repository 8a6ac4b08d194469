# Identification with the largest steps the firmware ramps (docs/identify.md): v to 0.8 m/s and
# back, w to +-1.5 rad/s, each held 6 s: every step takes the ramps seconds (0.8 m/s at
# TransAccel 0.3 m/s^2: 2.7 s), so a first-order fit sees the ramps' lag, which grows with the
# step. Compare with steps.yaml (steps of 0.1 .. 0.4 m/s) on the same robot.
name: identify_steps_large
duration_s: 62
seed: 1
robot:
  backend: bullet
  model: ../../models/pioneer3dx.yaml
reference:
  type: velocity_profile
  knots:
    - [0, 0, 0]
    - [2, 0, 0]
    - [2, 0.8, 0]
    - [8, 0.8, 0]
    - [8, 0, 0]
    - [14, 0, 0]
    - [14, 0, 1.5]
    - [20, 0, 1.5]
    - [20, 0, -1.5]
    - [26, 0, -1.5]
    - [26, 0.6, 1.0]
    - [32, 0.6, 1.0]
    - [32, 0.1, -1.2]
    - [38, 0.1, -1.2]
    - [38, 0.7, 0.3]
    - [44, 0.7, 0.3]
    - [44, 0, 0]
    - [50, 0, 0]
    - [50, 0.5, -0.8]
    - [56, 0.5, -0.8]
    - [56, 0, 0]
controller:
  type: fl
  period_s: 0.1
  feedback: none
output:
  dir: ../../runs/identify_steps_large
