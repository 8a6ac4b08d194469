# A short run on mujoco with a physics disturbance of each kind and every parameter error, the
# plant fuzz target's seed.
name: disturbed_mujoco
duration_s: 5
robot:
  backend: mujoco
  model: ../models/pioneer3dx.yaml
  initial_pose: {x_m: -0.4, y_m: -0.2, theta_deg: 10}
reference:
  type: velocity_profile
  initial_pose: {x_m: 0, y_m: 0, theta_deg: 0}
  knots: [[0, 0.3, 0], [2, 0.3, 0.2]]
controller: {type: stsmc}
metrics: {transient_s: 1}
parameter_errors:
  wheel_radius: {relative: 0.02}
  track: {absolute_m: -0.01}
  mass: {relative: -0.5}
  inertia: {relative: 0.3}
disturbances:
  - {type: force, start_s: 0.05, duration_s: 0.1, profile: pulse, force_n: [0, 40, 0], point_m: [0, 0, 0.16]}
  - {type: friction_patch, polygon_m: [[-1, -1], [1, -1], [1, 1], [-1, 1]], friction: 0.2}
  - {type: payload, mass_kg: 5, offset_m: [0.1, 0, 0.2]}
  - {type: motor_failure, wheel: left, start_s: 0.1}
