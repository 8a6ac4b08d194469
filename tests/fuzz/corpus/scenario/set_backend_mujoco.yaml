--set robot.firmware=ideal
--set robot.backend=mujoco
--set robot.sensors.gyro_bias_radps=0.01
# A velocity profile with quick changes in w: straight 10 s, a left arc of radius 1.5 m for 15 s,
# then straight again; w ramps at 0.5 rad/s^2 (0.4 s), which the firmware (RotAccel
# 1.745 rad/s^2) can follow. The robot starts about 0.6 m and 60 deg off its formation point.
name: step_turn
duration_s: 60
robot:
  backend: kinematic
  model: ../models/pioneer3dx.yaml
  initial_pose: {x_m: -0.9, y_m: -0.5, theta_deg: 15}
reference:
  type: velocity_profile
  initial_pose: {x_m: 0, y_m: 0, theta_deg: 0}
  knots: [[0, 0.3, 0], [10, 0.3, 0], [10.4, 0.3, 0.2], [25, 0.3, 0.2], [25.4, 0.3, 0]]
controller: {type: stsmc}
metrics: {transient_s: 40}
