# Identification of the velocity response (docs/identify.md): open loop (controller.feedback:
# none), the command is the velocity profile below, sent every 0.1 s through the real firmware
# to the Bullet robot. Steps of several sizes on v and on w alone and together (the coupling
# terms need both), each held 4 s (seven of the slowest published time constants, 0.56 s), all
# within the firmware's caps (1.0 m/s, 1.745 rad/s). Then:
#   twistbench run scenarios/identify/steps.yaml && twistbench identify runs/identify_steps
# Another robot: --set robot.backend=mujoco (or kinematic, dynamic; arcos with robot.arcos).
name: identify_steps
duration_s: 68
seed: 1
robot:
  backend: bullet
  model: ../../models/pioneer3dx.yaml
reference:
  type: velocity_profile
  knots:            # [t_s, v_mps, w_radps]; two knots at one time: a step
    - [0, 0, 0]
    - [2, 0, 0]
    - [2, 0.1, 0]
    - [6, 0.1, 0]
    - [6, 0, 0]
    - [10, 0, 0]
    - [10, 0.3, 0]
    - [14, 0.3, 0]
    - [14, 0.15, 0]
    - [18, 0.15, 0]
    - [18, 0, 0.3]
    - [22, 0, 0.3]
    - [22, 0, -0.6]
    - [26, 0, -0.6]
    - [26, 0, 0]
    - [30, 0, 0]
    - [30, 0.2, 0.5]
    - [34, 0.2, 0.5]
    - [34, 0.4, -0.3]
    - [38, 0.4, -0.3]
    - [38, 0.1, 0.8]
    - [42, 0.1, 0.8]
    - [42, 0.25, 0]
    - [46, 0.25, 0]
    - [46, 0.05, -0.2]
    - [50, 0.05, -0.2]
    - [50, 0.35, 0.4]
    - [54, 0.35, 0.4]
    - [54, 0, 0]
    - [58, 0, 0]
    - [58, 0.2, -0.5]
    - [62, 0.2, -0.5]
    - [62, 0, 0]
controller:
  type: fl
  period_s: 0.1
  feedback: none
output:
  dir: ../../runs/identify_steps
